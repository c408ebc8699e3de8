//! `caging export-samples` and the committed samples of `recordings/`.

use super::*;
use crate::ga::best_margin_is_monotone;

#[test]
fn export_samples_writes_small_readable_recordings() {
    let dir = TempDir::new("export");
    let assets = workspace_root().join("assets");
    let out = caging(&[
        "export-samples",
        "--out",
        dir.path().to_str().unwrap(),
        "--assets",
        assets.to_str().unwrap(),
    ]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let files = dir.files();
    assert!(
        files.len() >= 3,
        "one sample per Table 2 target at least: {files:?}"
    );
    assert!(
        files.iter().all(|f| f.ends_with(".rrd")),
        "only finished recordings: {files:?}"
    );
    assert!(
        files.iter().any(|f| f.ends_with("_replay.rrd")),
        "a replay sample: {files:?}"
    );
    for f in files {
        check_sample(&dir.join(&f));
    }
}

fn check_sample(path: &Path) {
    let name = path.display();
    let bytes = std::fs::metadata(path).unwrap().len();
    assert!(bytes <= 2 * 1024 * 1024, "{name}: {bytes} bytes > 2 MB");
    let rec = Recording::read(path).unwrap_or_else(|e| panic!("{e}"));
    let found = rec.entities();
    for e in STATIC_ENTITIES
        .iter()
        .chain(&["plan/summary", "plan/fingers"])
    {
        assert!(found.contains(e), "{name}: no {e}");
    }
    let replay = path
        .file_stem()
        .unwrap()
        .to_string_lossy()
        .ends_with("_replay");
    let timed: &[&str] = if replay {
        &["sim/object", "sim/fingers", "sim/verdict"]
    } else {
        &SEARCH_ENTITIES
    };
    for e in timed {
        assert!(found.contains(e), "{name}: no {e}");
    }
    if !replay {
        best_margin_is_monotone(&rec, &name.to_string());
    }
    assert!(
        rec.blueprint_views.contains(&"2D".to_string()),
        "{name}: default blueprint"
    );
}

#[test]
fn committed_samples_are_small_and_readable() {
    let dir = workspace_root().join("recordings");
    let mut samples: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("recordings/ exists")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "rrd"))
        .collect();
    samples.sort();
    assert!(
        samples.len() >= 3,
        "recordings/ holds the samples of `caging export-samples`: {samples:?}"
    );
    for s in &samples {
        check_sample(s);
    }
}
