//! `--save` on every headless subcommand: `plan` and `replay` write a recording, `bench`,
//! `table2` and `resolution` their JSON document (the same `--json` prints), each written
//! atomically: complete under its name, nothing left behind on failure. (`view --screenshot
//! --save` renders, so it is tested with the viewer in `app/tests/app/process.rs`.)

use super::*;

/// Runs `args` with `--json --save FILE` and checks the file holds exactly what stdout printed.
fn saved_equals_printed(dir: &TempDir, name: &str, args: &[&str], schema: &str) {
    let file = dir.join(name);
    let mut all = args.to_vec();
    all.extend(["--json", "--save", file.to_str().unwrap()]);
    let out = caging(&all);
    assert_eq!(out.code, 0, "{args:?}: {}", out.stderr);
    let text = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{name}: {e}"));
    let saved: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(saved["schema"], schema, "{name}");
    assert_eq!(
        saved,
        out.json(),
        "{name}: the file is the printed document"
    );
}

#[test]
fn every_report_subcommand_saves_its_document() {
    let dir = TempDir::new("save");
    let shapes = TempDir::new("save-shapes");
    std::fs::copy(
        workspace_root().join("assets/shapes/polygon.json"),
        shapes.join("polygon.json"),
    )
    .unwrap();
    let folder = shapes.path().to_str().unwrap();
    saved_equals_printed(
        &dir,
        "bench.json",
        &["bench", folder, "--no-exhaustive"],
        "caging.bench/1",
    );
    saved_equals_printed(
        &dir,
        "table2.json",
        &["table2", "--trials", "1"],
        "caging.table2/1",
    );
    saved_equals_printed(
        &dir,
        "resolution.json",
        &["resolution", "--trials", "1", "--px-per-cm", "2"],
        "caging.resolution/1",
    );
    // Recordings: plan and replay.
    for (name, args) in [
        ("plan.rrd", vec!["plan", "rectangle"]),
        ("replay.rrd", vec!["replay", "rectangle"]),
    ] {
        let file = dir.join(name);
        let mut all = args.clone();
        all.extend(["--save", file.to_str().unwrap()]);
        let out = caging(&all);
        assert_eq!(out.code, 0, "{args:?}: {}", out.stderr);
        let rec = Recording::read(&file).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(rec.entities().contains("plan/fingers"), "{name}");
    }
    assert_eq!(
        dir.files(),
        [
            "bench.json",
            "plan.rrd",
            "replay.rrd",
            "resolution.json",
            "table2.json"
        ],
        "only finished files, no temporary ones"
    );
}

#[test]
fn a_save_that_cannot_be_written_fails_naming_the_file() {
    let dir = TempDir::new("save-fail");
    let nowhere = dir.join("no/such/dir/out.json");
    let save = nowhere.to_str().unwrap();
    for args in [
        vec!["table2", "--trials", "1", "--save", save],
        vec![
            "resolution",
            "--trials",
            "1",
            "--px-per-cm",
            "2",
            "--save",
            save,
        ],
    ] {
        let out = caging(&args);
        assert_eq!(out.code, 1, "{args:?}: {}", out.stderr);
        assert!(out.stderr.contains("out.json"), "{args:?}: {}", out.stderr);
    }
    // Bad input: exit 2 before anything is written.
    let out = caging(&[
        "table2",
        "--trials",
        "0",
        "--save",
        dir.join("t.json").to_str().unwrap(),
    ]);
    assert_eq!(out.code, 2, "{}", out.stderr);
    assert!(dir.files().is_empty(), "{:?}", dir.files());
}
