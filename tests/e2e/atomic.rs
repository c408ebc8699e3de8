//! Recordings are written atomically: bad input leaves nothing, a file appears under its name
//! only when complete.

use super::*;

#[test]
fn bad_input_or_parameters_leave_no_file() {
    let dir = TempDir::new("bad");
    let malformed = dir.join("malformed.json");
    std::fs::write(&malformed, "{\"name\": \"x\", \"outer\": [[0, 0], [1, ").unwrap();
    let out_file = dir.join("out.rrd");
    let save = out_file.to_str().unwrap();
    let missing = dir.join("missing.json");
    let cases: Vec<Vec<&str>> = vec![
        vec!["plan", missing.to_str().unwrap(), "--save", save],
        vec!["plan", malformed.to_str().unwrap(), "--save", save],
        // Valid shape, bad parameter: the recorder exists when the planner refuses.
        vec!["plan", "polygon", "--pivots", "2", "--save", save],
        vec!["plan", "polygon", "--max-fingers", "9", "--save", save],
    ];
    for args in cases {
        let out = caging(&args);
        assert_eq!(out.code, 2, "{args:?}: exit code, stderr: {}", out.stderr);
        assert!(
            out.stderr.starts_with("caging: error: "),
            "{args:?}: one error line: {}",
            out.stderr
        );
        assert_eq!(
            dir.files(),
            ["malformed.json"],
            "{args:?}: no output or temporary file left"
        );
    }
    let nowhere = dir.join("no/such/dir/x.rrd");
    let out = caging(&["plan", "polygon", "--save", nowhere.to_str().unwrap()]);
    assert_eq!(out.code, 1, "unwritable recording: {}", out.stderr);
    assert!(
        out.stderr.contains("x.rrd"),
        "the error names the file: {}",
        out.stderr
    );
}

#[test]
fn a_recording_is_at_its_final_path_only_when_complete() {
    let dir = TempDir::new("atomic");
    let path = dir.join("plan.rrd");
    let mut rec = RrdRecorder::create(&path, "caging_test").unwrap();
    let temp = rec.temp_path().to_path_buf();
    assert_eq!(
        temp.parent(),
        path.parent(),
        "the temporary file is next to the final path"
    );
    assert!(temp
        .file_name()
        .unwrap()
        .to_string_lossy()
        .ends_with(".rrd.tmp"));
    let params = PlanParams {
        solver: SolverKind::Ga,
        ..PlanParams::default()
    };
    plan_with_recorder(
        &caging_planner::input::builtin::polygon(),
        &params,
        &mut rec,
    )
    .unwrap();
    assert!(
        temp.exists() && !path.exists(),
        "while writing, only the temporary file exists"
    );
    rec.finish().unwrap();
    assert!(
        path.exists() && !temp.exists(),
        "finished: renamed into place"
    );
    assert!(Recording::read(&path)
        .unwrap()
        .entities()
        .contains("plan/fingers"));

    let abandoned = dir.join("abandoned.rrd");
    let mut rec = RrdRecorder::create(&abandoned, "caging_test").unwrap();
    plan_with_recorder(
        &caging_planner::input::builtin::rectangle(),
        &PlanParams::default(),
        &mut rec,
    )
    .unwrap();
    drop(rec);
    assert_eq!(
        dir.files(),
        ["plan.rrd"],
        "an unfinished recording leaves nothing behind"
    );
}
