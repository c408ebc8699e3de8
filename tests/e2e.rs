//! End-to-end suite (issue 4): runs `caging plan … --save` (in-process through
//! `caging_app::cli::run`, and as a process for exit codes and killed runs), reads the `.rrd`
//! files back with Rerun's own reader and checks them against DESIGN §5 and the plan's JSON.

/// Bad input, exit codes and the JSON contract of `caging plan` (issue 2).
mod cli;
/// `caging verify` and `caging plan --verify` (issue 9).
mod verify_cli;

use caging_e2e::rrd::{Recording, Row};
use caging_e2e::{caging, dist, json_xy, workspace_root, Output, TempDir};
use caging_planner::plan::{plan_with_recorder, PlanParams};
use caging_planner::recorder::{Recorder, Stage};
use caging_planner::rrd::{finger_color, RrdRecorder};
use caging_planner::search::ga::GenerationReport;
use caging_planner::search::SolverKind;
use rerun::dataframe::external::arrow::array::Array as _;
use rerun::external::re_log_types::TimeType;
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The static entities of every plan recording (DESIGN §5).
const STATIC_ENTITIES: [&str; 6] = [
    "shape/outline",
    "shape/hull",
    "shape/boundary",
    "shape/normals",
    "pivots",
    "cspace/difference_body",
];
/// The per-generation entities of a GA run.
const SEARCH_ENTITIES: [&str; 5] = [
    "search/best_margin",
    "search/mean_margin",
    "search/best_scatter",
    "search/fingers",
    "search/population",
];

/// Shapes of the layout test: the built-in Table 2 targets and outlines from `assets/`.
fn layout_shapes() -> Vec<String> {
    let mut shapes: Vec<String> = ["polygon", "rectangle", "cylinder"]
        .map(String::from)
        .to_vec();
    shapes.extend(
        asset_outlines()
            .into_iter()
            .map(|p| p.to_string_lossy().into_owned()),
    );
    shapes
}

/// Inputs from `assets/` used by the suite: outline JSON (polygon, circle, concave), the Shape
/// Structure Dataset's JSON and a mask.
fn asset_outlines() -> Vec<PathBuf> {
    [
        "shapes/rectangle.json",
        "shapes/cylinder.json",
        "shapes/mug.json",
        "shapes/fa_cog.json",
        "shape-structure/cup-1.json",
        "masks/horse.png",
    ]
    .iter()
    .map(|f| workspace_root().join("assets").join(f))
    .collect()
}

/// `caging plan SHAPE --json --save F ARGS…`, asserting exit 0; returns the JSON and the recording.
fn plan_saved(dir: &TempDir, shape: &str, extra: &[&str]) -> (Value, Recording, PathBuf) {
    let file = dir.join(&format!(
        "{}.rrd",
        Path::new(shape).file_stem().unwrap().to_string_lossy()
    ));
    let mut args = vec!["plan", shape, "--json", "--save", file.to_str().unwrap()];
    args.extend_from_slice(extra);
    let out = caging(&args);
    assert_eq!(
        out.code, 0,
        "{shape}: exit {}, stderr: {}",
        out.code, out.stderr
    );
    let rec = Recording::read(&file).unwrap_or_else(|e| panic!("{shape}: {e}"));
    (out.json(), rec, file)
}

fn scale(json: &Value) -> f64 {
    json["shape"]["boundary_length"].as_f64().unwrap()
}

/// f32 storage of coordinates: agreement to a millionth of the boundary length.
fn close(a: [f32; 2], b: [f64; 2], scale: f64) -> bool {
    (f64::from(a[0]) - b[0]).abs() <= 1e-6 * scale && (f64::from(a[1]) - b[1]).abs() <= 1e-6 * scale
}

fn check_static(rec: &Recording, json: &Value, shape: &str) {
    for e in STATIC_ENTITIES {
        let row = rec.only(e);
        assert!(
            row.is_static && row.times.is_empty(),
            "{shape}: {e} must be static"
        );
    }
    let s = scale(json);
    let boundary_points = json["shape"]["boundary_points"].as_u64().unwrap() as usize;
    assert_eq!(
        rec.only("shape/boundary").positions().len(),
        boundary_points,
        "{shape}: boundary cloud"
    );
    assert_eq!(
        rec.only("shape/normals").vectors().len(),
        boundary_points,
        "{shape}: one normal per boundary point"
    );
    let hull = json["hull"].as_array().unwrap();
    let strips = rec.only("shape/hull").strips();
    assert_eq!(strips.len(), 1, "{shape}: one hull strip");
    assert_eq!(
        strips[0].len(),
        hull.len() + 1,
        "{shape}: hull strip is the JSON hull, closed"
    );
    assert!(
        strips[0]
            .iter()
            .zip(hull)
            .all(|(p, q)| close(*p, json_xy(q), s)),
        "{shape}: hull vertices"
    );
    let pivots = json["pivots"].as_array().unwrap();
    let row = rec.only("pivots");
    let positions = row.positions();
    assert_eq!(positions.len(), pivots.len(), "{shape}: pivot count");
    assert!(
        positions
            .iter()
            .zip(pivots)
            .all(|(p, q)| close(*p, json_xy(&q["position"]), s)),
        "{shape}: pivot positions"
    );
    let labels: Vec<String> = (0..pivots.len()).map(|i| i.to_string()).collect();
    assert_eq!(
        row.texts("Points2D:labels"),
        labels,
        "{shape}: pivot labels"
    );
    assert_eq!(
        rec.only("cspace/difference_body").strips().len(),
        1,
        "{shape}: difference body"
    );
    assert!(
        !rec.only("shape/outline").strips().is_empty(),
        "{shape}: outline"
    );
}

fn check_plan(rec: &Recording, json: &Value, shape: &str, finger_radius: f64) {
    let plan_stage = Stage::Plan.index();
    let result = &json["result"];
    let fingers = result["fingers"].as_array().unwrap();
    let n = fingers.len();
    let s = scale(json);
    for k in 0..n {
        let row = rec.only(&format!("cspace/cc/{k}"));
        assert_eq!(
            row.times,
            BTreeMap::from([("stage".to_string(), plan_stage)]),
            "{shape}: cspace/cc/{k} on stage"
        );
        assert_eq!(
            row.colors("LineStrips2D:colors"),
            vec![finger_color(k)],
            "{shape}: cspace/cc/{k} colour"
        );
        assert!(
            row.strips().len() <= 1,
            "{shape}: cspace/cc/{k} is one region"
        );
    }
    assert!(
        rec.rows_of(&format!("cspace/cc/{n}")).is_empty(),
        "{shape}: one CC region per finger, no more"
    );
    let palette: Vec<[u8; 4]> = (0..n).map(finger_color).collect();

    let segments = rec.only("margin/segments");
    assert_eq!(segments.time("stage"), Some(plan_stage));
    let strips = segments.strips();
    assert_eq!(strips.len(), n, "{shape}: one breaking segment per finger");
    for (k, (strip, f)) in strips.iter().zip(fingers).enumerate() {
        assert_eq!(strip.len(), 2, "{shape}: segment {k} has two ends");
        let margin = f["margin"].as_f64().unwrap();
        assert!(
            (dist(strip[0], strip[1]) - margin).abs() <= 1e-5 * s,
            "{shape}: segment {k} length vs a_k {margin}"
        );
        assert!(
            close(strip[0], json_xy(&f["position"]), s),
            "{shape}: segment {k} starts at finger {k}"
        );
    }
    assert_eq!(
        segments.colors("LineStrips2D:colors"),
        palette,
        "{shape}: segment colours"
    );

    let row = rec.only("plan/fingers");
    assert_eq!(row.time("stage"), Some(plan_stage));
    let positions = row.positions();
    assert_eq!(positions.len(), n, "{shape}: finger count");
    assert!(
        positions
            .iter()
            .zip(fingers)
            .all(|(p, f)| close(*p, json_xy(&f["position"]), s)),
        "{shape}: finger positions"
    );
    assert_eq!(
        row.colors("Points2D:colors"),
        palette,
        "{shape}: finger colours"
    );
    let radii = row.radii("Points2D:radii");
    assert_eq!(radii.len(), 1);
    if finger_radius > 0.0 {
        assert!(
            (f64::from(radii[0]) - finger_radius).abs() < 1e-7,
            "{shape}: radius = finger radius"
        );
    } else {
        assert!(
            radii[0] < 0.0,
            "{shape}: point fingers drawn with a UI-point marker"
        );
    }

    let summary = rec.only("plan/summary").texts("TextDocument:text").concat();
    let margin = format!("{:.6}", result["margin"].as_f64().unwrap());
    assert!(
        summary.contains(&format!("margin b = {margin}")),
        "{shape}: summary names margin {margin}:\n{summary}"
    );
    assert_eq!(
        rec.only("plan/summary").texts("TextDocument:media_type"),
        vec!["text/markdown".to_string()]
    );
}

fn check_log_and_blueprint(rec: &Recording, shape: &str) {
    let stages: BTreeSet<i64> = rec
        .rows_of("pipeline/log")
        .iter()
        .filter_map(|r| r.time("stage"))
        .collect();
    for st in [
        Stage::Boundary,
        Stage::Pivots,
        Stage::Convexify,
        Stage::Cspace,
        Stage::Search,
        Stage::Plan,
    ] {
        assert!(
            stages.contains(&st.index()),
            "{shape}: pipeline/log has no line for stage {}",
            st.name()
        );
    }
    assert_eq!(
        rec.timelines.get("stage"),
        Some(&TimeType::Sequence),
        "{shape}: stage is a sequence"
    );
    let views: BTreeSet<&str> = rec.blueprint_views.iter().map(String::as_str).collect();
    for v in ["2D", "TimeSeries", "TextLog", "TextDocument"] {
        assert!(
            views.contains(v),
            "{shape}: default blueprint lacks a {v} view (has {views:?})"
        );
    }
}

#[test]
fn plan_recordings_follow_the_layout_and_match_the_json() {
    let dir = TempDir::new("layout");
    for shape in layout_shapes() {
        let (json, rec, _) = plan_saved(&dir, &shape, &[]);
        assert_eq!(rec.app_id, "caging_plan");
        check_static(&rec, &json, &shape);
        check_plan(&rec, &json, &shape, 0.0);
        check_log_and_blueprint(&rec, &shape);
        let n = json["result"]["fingers"].as_array().unwrap().len();
        let mut expected: BTreeSet<String> =
            STATIC_ENTITIES.iter().map(|e| e.to_string()).collect();
        expected.extend((0..n).map(|k| format!("cspace/cc/{k}")));
        expected.extend(
            [
                "margin/segments",
                "plan/fingers",
                "plan/summary",
                "pipeline/log",
            ]
            .map(String::from),
        );
        let found: BTreeSet<String> = rec.entities().into_iter().map(String::from).collect();
        assert_eq!(found, expected, "{shape}: entities of an exact-solver plan");
    }
}

#[test]
fn finger_radius_is_the_drawn_radius() {
    let dir = TempDir::new("radius");
    let (json, rec, _) = plan_saved(&dir, "rectangle", &["--finger-radius", "0.004"]);
    check_plan(&rec, &json, "rectangle", 0.004);
}

/// Collects the GA generations the planner reports.
#[derive(Default)]
struct Generations(Vec<GenerationReport>);

impl caging_planner::search::SearchObserver for Generations {
    fn generation(&mut self, report: &GenerationReport) {
        self.0.push(report.clone());
    }
}
impl caging_planner::etplanning::AttemptObserver for Generations {}
impl Recorder for Generations {}

fn ga_generations(shape: &caging_planner::input::Shape, seed: u64) -> Vec<GenerationReport> {
    let mut g = Generations::default();
    let params = PlanParams {
        solver: SolverKind::Ga,
        seed,
        ..PlanParams::default()
    };
    plan_with_recorder(shape, &params, &mut g).expect("plan");
    g.0
}

fn by_generation<'a>(rec: &'a Recording, entity: &str) -> BTreeMap<i64, &'a Row> {
    let rows = rec.rows_of(entity);
    let map: BTreeMap<i64, &Row> = rows
        .iter()
        .map(|r| {
            assert_eq!(
                r.times.keys().collect::<Vec<_>>(),
                ["generation"],
                "{entity}: only on the generation timeline"
            );
            (r.time("generation").unwrap(), *r)
        })
        .collect();
    assert_eq!(map.len(), rows.len(), "{entity}: one row per generation");
    map
}

#[test]
fn ga_recording_has_one_row_per_generation_and_monotone_best_margin() {
    let dir = TempDir::new("ga");
    let seed = 3;
    let (json, rec, _) = plan_saved(
        &dir,
        "polygon",
        &["--solver", "ga", "--seed", &seed.to_string()],
    );
    let reports = ga_generations(&caging_planner::input::builtin::polygon(), seed);
    assert!(reports.len() > 10, "the GA ran");
    assert_eq!(rec.timelines.get("generation"), Some(&TimeType::Sequence));
    let indices: Vec<i64> = reports.iter().map(|r| r.index as i64).collect();
    assert_eq!(
        indices,
        (0..reports.len() as i64).collect::<Vec<_>>(),
        "generation indices count the whole search"
    );
    let fingers = by_generation(&rec, "search/fingers");
    let best = by_generation(&rec, "search/best_margin");
    for e in SEARCH_ENTITIES {
        let rows = by_generation(&rec, e);
        assert_eq!(
            rows.keys().copied().collect::<Vec<_>>(),
            indices,
            "{e}: one row per GA generation"
        );
    }
    let population = by_generation(&rec, "search/population");
    for r in &reports {
        let i = r.index as i64;
        assert_eq!(fingers[&i].scalar(), r.fingers as f64);
        let logged = best[&i].scalar();
        if r.best_margin.is_finite() {
            assert_eq!(logged, r.best_margin, "generation {i}: best margin");
        } else {
            assert!(
                logged.is_nan(),
                "generation {i}: no closure is logged as NaN"
            );
        }
        let points = population[&i];
        assert_eq!(
            points.positions().len(),
            r.population.len() * r.fingers,
            "generation {i}: population fingers"
        );
        let colors = points.colors("Points2D:colors");
        assert_eq!(
            colors[..r.fingers],
            (0..r.fingers).map(finger_color).collect::<Vec<_>>()[..],
            "population colours"
        );
    }
    // Elitism keeps the largest-margin genome: within an attempt the best margin never falls.
    let mut per_attempt: BTreeMap<u64, Vec<f64>> = BTreeMap::new();
    for (i, row) in &best {
        let n = fingers[i].scalar() as u64;
        let m = row.scalar();
        per_attempt
            .entry(n)
            .or_default()
            .push(if m.is_nan() { f64::NEG_INFINITY } else { m });
    }
    assert!(!per_attempt.is_empty());
    for (n, series) in &per_attempt {
        assert!(
            series.windows(2).all(|w| w[1] >= w[0]),
            "{n} fingers: best margin decreased: {series:?}"
        );
    }
    check_plan(&rec, &json, "polygon", 0.0);
    let found = rec.entities();
    for e in SEARCH_ENTITIES {
        assert!(found.contains(e), "GA recording lacks {e}");
    }
}

#[test]
fn same_input_and_seed_give_the_same_content() {
    let dir = TempDir::new("determinism");
    let run = |name: &str, seed: &str| {
        let file = dir.join(name);
        let out = caging(&[
            "plan",
            "cylinder",
            "--solver",
            "ga",
            "--seed",
            seed,
            "--save",
            file.to_str().unwrap(),
        ]);
        assert_eq!(out.code, 0, "{}", out.stderr);
        Recording::read(&file).unwrap().content()
    };
    let (a, b, c) = (run("a.rrd", "11"), run("b.rrd", "11"), run("c.rrd", "12"));
    assert!(a.len() > 100);
    assert_eq!(a.len(), b.len(), "same seed: same number of values");
    for (x, y) in a.iter().zip(&b) {
        assert_eq!((&x.0, &x.1, &x.2), (&y.0, &y.1, &y.2));
        assert!(
            x.3.to_data() == y.3.to_data(),
            "{} {:?} {}: values differ between two runs with the same seed",
            x.0,
            x.1,
            x.2
        );
    }
    let differs = a.len() != c.len()
        || a.iter().zip(&c).any(|(x, y)| {
            (&x.0, &x.1, &x.2) != (&y.0, &y.1, &y.2) || x.3.to_data() != y.3.to_data()
        });
    assert!(
        differs,
        "a different seed must change the recorded search (or the comparison is blind)"
    );
}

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

// ---- the command as a process ----

fn cli_process(args: &[&str], env: &[(&str, &str)]) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_caging-e2e-cli"));
    cmd.args(args).stdout(Stdio::piped()).stderr(Stdio::piped());
    for (k, v) in env {
        cmd.env(k, v);
    }
    cmd
}

fn run_process(args: &[&str], env: &[(&str, &str)]) -> Output {
    let out = cli_process(args, env).output().expect("spawn caging");
    Output {
        code: out.status.code().expect("exited normally"),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

#[test]
fn process_exit_codes_and_recordings_despite_rerun_off() {
    let dir = TempDir::new("process");
    let file = dir.join("p.rrd");
    let save = file.to_str().unwrap();
    let missing = dir.join("missing.json");
    let out = run_process(&["plan", missing.to_str().unwrap(), "--save", save], &[]);
    assert_eq!(out.code, 2, "{}", out.stderr);
    assert!(
        out.stderr.contains("missing.json"),
        "the error names the file: {}",
        out.stderr
    );
    assert!(dir.files().is_empty(), "bad input: no file");
    // `RERUN=off` disables Rerun's default sinks; an explicit --save must still be written.
    let out = run_process(&["plan", "rectangle", "--save", save], &[("RERUN", "off")]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert_eq!(dir.files(), ["p.rrd"]);
    let rec = Recording::read(&file).unwrap();
    assert!(rec.entities().contains("plan/fingers"));
    assert!(
        rec.blueprint_views.is_empty(),
        "Rerun 0.36.3 cannot build a blueprint under RERUN=off"
    );
    // A valid input without a cage: exit 3, and the recording explains it.
    let no_cage = dir.join("no_cage.rrd");
    let out = run_process(
        &[
            "plan",
            "rectangle",
            "--max-fingers",
            "3",
            "--save",
            no_cage.to_str().unwrap(),
        ],
        &[],
    );
    assert_eq!(out.code, 3, "{}", out.stderr);
    let rec = Recording::read(&no_cage).unwrap();
    let summary = rec.only("plan/summary").texts("TextDocument:text").concat();
    assert!(summary.contains("No cage"), "{summary}");
    assert!(
        !rec.entities().contains("plan/fingers") && !rec.entities().contains("margin/segments")
    );
    assert!(
        rec.blueprint_views.contains(&"2D".to_string()),
        "default blueprint"
    );
}

#[test]
fn a_killed_run_never_leaves_a_file_under_the_final_name() {
    let dir = TempDir::new("killed");
    let file = dir.join("slow.rrd");
    // A long GA run on a fine boundary: killed while it writes.
    let args = [
        "plan",
        "cylinder",
        "--pivots",
        "1500",
        "--solver",
        "ga",
        "--max-fingers",
        "6",
        "--save",
        file.to_str().unwrap(),
    ];
    let mut child = cli_process(&args, &[]).spawn().expect("spawn caging");
    let start = Instant::now();
    let temp_seen = loop {
        let temp = dir.files().into_iter().any(|f| f.ends_with(".rrd.tmp"));
        if temp || start.elapsed() > Duration::from_secs(60) || child.try_wait().unwrap().is_some()
        {
            break temp;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    std::thread::sleep(Duration::from_millis(200));
    let finished_early = child.try_wait().unwrap().is_some();
    eprintln!(
        "killed run: temporary file after {:?}, finished early: {finished_early}",
        start.elapsed()
    );
    child.kill().ok();
    child.wait().unwrap();
    assert!(temp_seen, "the run writes to a temporary file first");
    if finished_early {
        // Too fast to be killed mid-way: then the file must be complete.
        assert!(Recording::read(&file).is_ok());
    } else {
        assert!(
            !file.exists(),
            "killed mid-run: nothing under the final name"
        );
    }
}

// ---- samples ----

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

fn best_margin_is_monotone(rec: &Recording, name: &str) {
    let fingers = by_generation(rec, "search/fingers");
    let mut last: BTreeMap<u64, f64> = BTreeMap::new();
    for (i, row) in by_generation(rec, "search/best_margin") {
        let m = row.scalar();
        let m = if m.is_nan() { f64::NEG_INFINITY } else { m };
        let prev = last
            .insert(fingers[&i].scalar() as u64, m)
            .unwrap_or(f64::NEG_INFINITY);
        assert!(m >= prev, "{name}: best margin fell at generation {i}");
    }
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
