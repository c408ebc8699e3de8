//! The physics replay's recording: frames on `sim_time`, the plan and the simulation in one file.

use super::*;

/// The replay events (called by the physics replay) land on `sim_time` with the finger colours.
#[test]
fn replay_frames_are_recorded_on_sim_time() {
    use caging_planner::kernel::Vec2;
    use caging_planner::recorder::ReplayFrame;
    let dir = TempDir::new("replay");
    let path = dir.join("replay.rrd");
    let mut rec = RrdRecorder::create(&path, "caging_replay").unwrap();
    let square = [
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(1.0, 1.0),
        Vec2::new(0.0, 1.0),
    ];
    let times = [0.0, 0.25, 0.5];
    for &t in &times {
        let frame = ReplayFrame {
            time: t,
            object: square.iter().map(|p| p + Vec2::new(t, 0.0)).collect(),
            fingers: vec![
                Vec2::new(-0.5, 0.5),
                Vec2::new(1.5 + t, 0.5),
                Vec2::new(0.5, 1.5),
            ],
            finger_radius: 0.01,
        };
        rec.replay_frame(&frame);
    }
    rec.replay_verdict("caged: the object stayed inside the fingers");
    rec.finish().unwrap();
    let r = Recording::read(&path).unwrap();
    assert_eq!(
        r.timelines.get("sim_time"),
        Some(&TimeType::DurationNs),
        "sim_time is a duration"
    );
    let ns: Vec<i64> = times.iter().map(|t| (t * 1e9) as i64).collect();
    for e in ["sim/object", "sim/fingers"] {
        let rows = r.rows_of(e);
        assert_eq!(
            rows.iter()
                .map(|r| r.time("sim_time").unwrap())
                .collect::<Vec<_>>(),
            ns,
            "{e}: one row per frame"
        );
        assert!(
            rows.iter().all(|r| r.time("stage").is_none()),
            "{e}: only on sim_time"
        );
    }
    let last = r.rows_of("sim/fingers")[2];
    assert_eq!(last.positions()[1], [2.0, 0.5]);
    assert_eq!(
        last.colors("Points2D:colors"),
        (0..3).map(finger_color).collect::<Vec<_>>()
    );
    assert!((last.radii("Points2D:radii")[0] - 0.01).abs() < 1e-9);
    assert_eq!(
        r.rows_of("sim/object")[1].strips()[0].len(),
        5,
        "closed outline"
    );
    let verdict = r.only("sim/verdict");
    assert_eq!(verdict.time("stage"), Some(Stage::Replay.index()));
    assert_eq!(
        verdict.time("sim_time"),
        Some(ns[2]),
        "the verdict comes at the end of the replay"
    );
    assert_eq!(
        verdict.texts("TextLog:text"),
        vec!["caged: the object stayed inside the fingers".to_string()]
    );
}

/// `caging replay --save`: the plan and the physics replay of trial 0 in one recording.
#[test]
fn replay_recording_has_the_plan_and_the_simulation() {
    let dir = TempDir::new("replay_cli");
    let file = dir.join("replay.rrd");
    let out = caging(&[
        "replay",
        "rectangle",
        "--json",
        "--save",
        file.to_str().unwrap(),
    ]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let json = out.json();
    let n = json["fingers"].as_u64().unwrap() as usize;
    let rec = Recording::read(&file).unwrap();
    let found = rec.entities();
    for e in STATIC_ENTITIES.iter().chain(&[
        "plan/fingers",
        "plan/summary",
        "sim/object",
        "sim/fingers",
        "sim/verdict",
    ]) {
        assert!(found.contains(e), "replay recording lacks {e}");
    }
    assert_eq!(rec.timelines.get("sim_time"), Some(&TimeType::DurationNs));
    let frames = rec.rows_of("sim/fingers");
    assert!(frames.len() >= 2, "several replay frames");
    let times: Vec<i64> = frames
        .iter()
        .map(|r| r.time("sim_time").expect("on sim_time"))
        .collect();
    assert!(
        times.windows(2).all(|w| w[1] > w[0]),
        "frames in time order"
    );
    for f in &frames {
        assert_eq!(f.positions().len(), n, "every frame shows every finger");
        assert_eq!(
            f.colors("Points2D:colors"),
            (0..n).map(finger_color).collect::<Vec<_>>(),
            "finger colours"
        );
    }
    assert_eq!(
        rec.rows_of("sim/object").len(),
        frames.len(),
        "one object outline per frame"
    );
    let verdict = rec.only("sim/verdict");
    assert_eq!(verdict.time("stage"), Some(Stage::Replay.index()));
    assert_eq!(
        verdict.time("sim_time"),
        times.last().copied(),
        "the verdict closes the replay"
    );
    let outcome = json["trials"][0]["outcome"].as_str().unwrap();
    let text = verdict.texts("TextLog:text").concat();
    assert!(
        text.contains(outcome),
        "verdict {text:?} names the outcome {outcome}"
    );
}
