//! The input boundary under a seeded corpus of mutated real inputs (issue 13's stable
//! counterpart of the fuzz targets in `fuzz/`): every asset, mutated thousands of ways (bytes
//! flipped, files cut short, numbers replaced by NaN, huge, tiny or non-numbers, characters
//! dropped or repeated, random masks), goes through the real command line
//! `caging plan FILE --json --save OUT.rrd`. None may panic; a rejected file exits 2 with one
//! line naming the file, and leaves no recording (final or temporary) behind.

use caging_e2e::{caging, workspace_root, TempDir};
use caging_planner::rng::Rng;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

/// Number tokens a mutation may put in place of a number.
const NUMBERS: [&str; 12] = [
    "NaN",
    "Infinity",
    "-Infinity",
    "1e308",
    "-1e308",
    "1e-320",
    "0",
    "-0",
    "\"1\"",
    "null",
    "[]",
    "12345678901234567890123",
];

fn assets_with(ext: &str) -> Vec<PathBuf> {
    let root = workspace_root();
    let mut files = Vec::new();
    for dir in ["assets/shapes", "assets/shape-structure", "assets/masks"] {
        let Ok(entries) = std::fs::read_dir(root.join(dir)) else {
            continue;
        };
        files.extend(
            entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|e| e == ext)),
        );
    }
    files.sort();
    assert!(!files.is_empty(), "no .{ext} assets found");
    files
}

/// Byte ranges of the number tokens of a JSON text.
fn number_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let c = text[i];
        if c == b'-' || c.is_ascii_digit() {
            let start = i;
            i += 1;
            while i < text.len()
                && matches!(text[i], b'0'..=b'9' | b'.' | b'e' | b'E' | b'+' | b'-')
            {
                i += 1;
            }
            spans.push((start, i));
        } else {
            i += 1;
        }
    }
    spans
}

fn mutate_json(original: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut b = original.to_vec();
    for _ in 0..1 + rng.below(3) {
        match rng.below(6) {
            0 => {
                let spans = number_spans(&b);
                if let Some(&(s, e)) = spans.get(rng.below(spans.len().max(1))) {
                    let token = NUMBERS[rng.below(NUMBERS.len())];
                    b.splice(s..e, token.bytes());
                }
            }
            1 => b.truncate(rng.below(b.len() + 1)),
            2 if !b.is_empty() => {
                let i = rng.below(b.len());
                b[i] ^= 1 << rng.below(8);
            }
            3 if !b.is_empty() => {
                b.remove(rng.below(b.len()));
            }
            4 if !b.is_empty() => {
                let i = rng.below(b.len());
                let j = (i + 1 + rng.below(64)).min(b.len());
                let piece: Vec<u8> = b[i..j].to_vec();
                b.splice(j..j, piece);
            }
            _ => {
                // Collapse a stretch of points onto one: repeated and collinear vertices.
                let spans = number_spans(&b);
                if spans.len() > 4 {
                    let k = rng.below(spans.len() - 2);
                    let value: Vec<u8> = b[spans[k].0..spans[k].1].to_vec();
                    let (s, e) = spans[k + 2];
                    b.splice(s..e, value);
                }
            }
        }
    }
    b
}

fn mutate_png(original: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut b = original.to_vec();
    match rng.below(3) {
        0 => b.truncate(rng.below(b.len() + 1)),
        1 => {
            for _ in 0..1 + rng.below(4) {
                let i = rng.below(b.len());
                b[i] ^= 1 << rng.below(8);
            }
        }
        _ => {
            // A valid PNG of random blobs: decodes, then tests components and tracing.
            let (w, h) = (1 + rng.below(40) as u32, 1 + rng.below(40) as u32);
            let density = rng.uniform(0.0, 1.0);
            let img = image::GrayImage::from_fn(w, h, |_, _| {
                image::Luma([if rng.chance(density) { 255 } else { 0 }])
            });
            let mut out = std::io::Cursor::new(Vec::new());
            img.write_to(&mut out, image::ImageFormat::Png)
                .expect("encode PNG");
            b = out.into_inner();
        }
    }
    b
}

/// Runs `caging plan` on `file` and checks the boundary's promises.
fn check(dir: &TempDir, file: &Path, case: &str) {
    let out = dir.join("out.rrd");
    let _ = std::fs::remove_file(&out);
    let args = [
        "plan",
        file.to_str().expect("utf-8 path"),
        "--json",
        "--pivots",
        "24",
        "--save",
        out.to_str().expect("utf-8 path"),
    ];
    let run = catch_unwind(AssertUnwindSafe(|| caging(&args)))
        .unwrap_or_else(|_| panic!("{case}: `caging plan` panicked"));
    match run.code {
        0 | 3 => assert!(out.exists(), "{case}: exit {} but no recording", run.code),
        2 => {
            let line = run.stderr.trim_end();
            assert!(!line.contains('\n'), "{case}: more than one line: {line}");
            assert!(line.contains(&*file.to_string_lossy()), "{case}: {line}");
            let left: Vec<String> = dir
                .files()
                .into_iter()
                .filter(|f| f.contains("rrd"))
                .collect();
            assert!(left.is_empty(), "{case}: rejected, but left {left:?}");
        }
        other => panic!("{case}: exit {other}: {}", run.stderr),
    }
}

#[test]
fn a_seeded_corpus_of_mutated_real_inputs_never_panics_and_leaves_no_output() {
    let dir = TempDir::new("corpus");
    let mut rng = Rng::new(13);
    let (mut runs, mut rejected) = (0usize, 0usize);
    let mut cases: Vec<(PathBuf, bool)> =
        assets_with("json").into_iter().map(|p| (p, true)).collect();
    cases.extend(assets_with("png").into_iter().map(|p| (p, false)));
    const PER_FILE: usize = 70;
    for (path, json) in &cases {
        let original = std::fs::read(path).expect("read asset");
        for k in 0..PER_FILE {
            let bytes = if *json {
                mutate_json(&original, &mut rng)
            } else {
                mutate_png(&original, &mut rng)
            };
            let name = format!("m{k}.{}", if *json { "json" } else { "png" });
            let file = dir.join(&name);
            std::fs::write(&file, &bytes).expect("write mutation");
            let case = format!("{} mutation {k}", path.display());
            check(&dir, &file, &case);
            runs += 1;
            rejected += usize::from(!dir.join("out.rrd").exists());
            let _ = std::fs::remove_file(&file);
        }
    }
    assert!(runs >= 2000, "only {runs} cases");
    // The corpus must reach both sides of the boundary: many rejections, and some survivors.
    assert!(
        rejected > runs / 4 && rejected < runs,
        "{rejected} of {runs} rejected"
    );
}
