//! `caging verify` and `caging plan --verify` (issue 9): worked verdicts of the paper's square
//! through the command line, the `verify` JSON object of DESIGN §9, a plan file read back, the
//! `verify/*` entities of a recording (DESIGN §5), and bad input (exit 2, one line, no file).
//!
//! Worked values (derived in `planner/tests/verify.rs`): the 0.1 m square with disc fingers of
//! radius r = 0.01 m at its edge midpoints, centres at `L/2 + r + d`, is caged in SE(2) exactly
//! while `d < (√2 − 1)(L/2 + r) ≈ 0.024853` and in translation while
//! `d < L/2 + (√2 − 1) r ≈ 0.054142`. The midpoint normals are radial from the centre, so
//! `--fingers` pushes them along the same normals, and from a start already pushed by `d` the
//! remaining margins are those thresholds minus `d`.

use caging_e2e::rrd::Recording;
use caging_e2e::{caging, TempDir};
use serde_json::Value;

const SE2_OPEN: f64 = 0.024_852_813_742_385_7; // (√2 − 1)(0.05 + 0.01)
const T_OPEN: f64 = 0.054_142_135_623_731; // 0.05 + (√2 − 1) 0.01

/// `x1,y1,…` of the four midpoint fingers pushed out by `d`.
fn square_fingers(d: f64) -> String {
    let a = 0.06 + d;
    format!("{a},0,0,{a},{},0,0,{}", -a, -a)
}

fn verify_json(args: &[&str]) -> (i32, Value) {
    let out = caging(args);
    let v = out.json();
    assert_eq!(v["schema"], "caging.verify/1", "{v}");
    (out.code, v["verify"].clone())
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn square_is_caged_at_a_quarter_and_escapes_at_a_half_with_the_contract_fields() {
    // ω = 1/4 of b = 0.06: d = 0.015 < 0.02485, caged (exit 0).
    let fingers = square_fingers(0.015);
    let (code, v) = verify_json(&[
        "verify",
        "rectangle",
        "--fingers",
        &fingers,
        "--finger-radius",
        "0.01",
        "--json",
    ]);
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["verdict"], "caged");
    assert!(v["escape_path"].is_null());
    for key in [
        "fingers",
        "finger_radius",
        "pose",
        "reference_point",
        "slices",
        "delta",
        "d_t",
        "d_star",
        "omega_star",
        "escape_path",
        "ms",
    ] {
        assert!(v.get(key).is_some(), "verify.{key} missing: {v}");
    }
    assert_eq!(v["fingers"].as_array().unwrap().len(), 4);
    assert_eq!(f(&v["fingers"][0][0]), 0.075);
    assert_eq!(f(&v["slices"]), 360.0);
    // δ = 2ρ sin(π/(2M)), ρ = half-diagonal + r.
    let rho = 0.05 * 2f64.sqrt() + 0.01;
    let delta = 2.0 * rho * (std::f64::consts::PI / 720.0).sin();
    assert!((f(&v["delta"]) - delta).abs() < 1e-12, "{v}");
    // Remaining margins from d = 0.015: d* ≈ 0.00985, d_t ≈ 0.03914 (brackets within 3δ).
    let d_star = f(&v["d_star"]);
    assert!(d_star <= SE2_OPEN - 0.015 + 1e-9 && d_star > SE2_OPEN - 0.015 - 3.0 * delta);
    let d_t = f(&v["d_t"]);
    assert!(
        d_t <= T_OPEN - 0.015 + 1e-9 && d_t > T_OPEN - 0.015 - 0.01 * rho,
        "{d_t}"
    );
    // No plan: no b, no ω*.
    assert!(v["omega_star"].is_null());

    // ω = 1/2: d = 0.03 > 0.02485, escapes (exit 3) along a path from the start pose.
    let fingers = square_fingers(0.03);
    let (code, v) = verify_json(&[
        "verify",
        "rectangle",
        "--fingers",
        &fingers,
        "--finger-radius",
        "0.01",
        "--json",
    ]);
    assert_eq!(code, 3, "{v}");
    assert_eq!(v["verdict"], "escapes");
    let path = v["escape_path"].as_array().unwrap();
    assert!(path.len() >= 2);
    assert_eq!(path[0], serde_json::json!([0.0, 0.0, 0.0]));
    // It ends clear of the fingers' hull (the square of half-diagonal 0.09·√2/… : farther than
    // the finger centres' reach 0.09 + the object's 0.0707 from the centre is enough).
    let last = &path[path.len() - 1];
    let reach = (f(&last[0]).powi(2) + f(&last[1]).powi(2)).sqrt();
    assert!(reach > 0.09 / 2f64.sqrt(), "{last}");
    // Turning matters here: some waypoint is rotated.
    assert!(path.iter().any(|p| f(&p[2]).abs() > 1e-6), "{path:?}");
    // The margins from an escaping start are not defined.
    assert!(v["d_star"].is_null());
}

#[test]
fn table_output_names_the_model_and_exit_codes_follow_the_verdict() {
    let fingers = square_fingers(0.015);
    let out = caging(&[
        "verify",
        "rectangle",
        "--fingers",
        &fingers,
        "--finger-radius",
        "0.01",
    ]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(
        out.stdout.contains("caged (certified, SE(2)"),
        "{}",
        out.stdout
    );
    // --offset pushes the same fingers out along their (radial) normals: 0.015 + 0.015 > d*.
    let out = caging(&[
        "verify",
        "rectangle",
        "--fingers",
        &fingers,
        "--finger-radius",
        "0.01",
        "--offset",
        "0.015",
    ]);
    assert_eq!(out.code, 3, "{}", out.stdout);
    assert!(
        out.stdout.contains("escapes (certified, SE(2))"),
        "{}",
        out.stdout
    );
    assert!(out.stdout.contains("escape path"), "{}", out.stdout);
}

#[test]
fn plan_verify_adds_the_object_and_a_plan_file_is_read_back() {
    let dir = TempDir::new("plan-verify");
    let out = caging(&[
        "plan",
        "rectangle",
        "--finger-radius",
        "0.01",
        "--json",
        "--verify",
    ]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let plan = out.json();
    let v = &plan["verify"];
    assert_eq!(v["verdict"], "caged", "{v}");
    let b = f(&plan["result"]["margin"]);
    let d_star = f(&v["d_star"]);
    assert!((f(&v["omega_star"]) - d_star / b).abs() < 1e-12);
    // The certified tolerance is below the translational one (turning only helps escape).
    assert!(d_star <= f(&v["d_t"]) + 1e-12, "{v}");
    // Fingers verified are the plan's, at contact.
    let fingers = plan["result"]["fingers"].as_array().unwrap();
    assert_eq!(v["fingers"].as_array().unwrap().len(), fingers.len());
    for (a, p) in v["fingers"].as_array().unwrap().iter().zip(fingers) {
        assert_eq!(a, &p["position"]);
    }
    // The plan file read back by `caging verify --plan` gives the same verdict and margins.
    let file = dir.join("plan.json");
    std::fs::write(&file, &out.stdout).unwrap();
    let (code, w) = verify_json(&[
        "verify",
        "rectangle",
        "--plan",
        file.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0);
    assert_eq!(w["verdict"], "caged");
    assert_eq!(w["d_star"], v["d_star"]);
    assert_eq!(w["omega_star"], v["omega_star"]);
    // Pushed out to ω = ω* + 0.1 along the plan's normals, the cage is open.
    let omega = format!("{}", f(&v["omega_star"]) + 0.1);
    let (code, w) = verify_json(&[
        "verify",
        "rectangle",
        "--plan",
        file.to_str().unwrap(),
        "--omega",
        &omega,
        "--json",
    ]);
    assert_eq!(code, 3, "{w}");
    assert_ne!(w["verdict"], "caged");
    // The table gets one verify line.
    let out = caging(&["plan", "rectangle", "--finger-radius", "0.01", "--verify"]);
    assert_eq!(
        out.stdout
            .lines()
            .filter(|l| l.starts_with("verify: "))
            .count(),
        1,
        "{}",
        out.stdout
    );
}

#[test]
fn a_verify_recording_has_the_theta_slices_the_path_and_the_verdict() {
    let dir = TempDir::new("verify-rrd");
    let rrd = dir.join("v.rrd");
    let fingers = square_fingers(0.03);
    let out = caging(&[
        "verify",
        "rectangle",
        "--fingers",
        &fingers,
        "--finger-radius",
        "0.01",
        "--json",
        "--save",
        rrd.to_str().unwrap(),
    ]);
    assert_eq!(out.code, 3, "{}", out.stderr);
    let v = out.json()["verify"].clone();
    let rec = Recording::read(&rrd).unwrap();
    let obstacles = rec.rows_of("verify/obstacles");
    assert_eq!(obstacles.len(), 360, "one row per slice");
    let ks: Vec<i64> = obstacles.iter().filter_map(|r| r.time("theta")).collect();
    assert_eq!(ks, (0..360).collect::<Vec<_>>());
    // Slice 0: four obstacles (one per finger, no holes), each the square grown by r and
    // reflected, centred on the finger: its centroid is the finger centre (reference point 0).
    let strips = obstacles[0].strips();
    assert_eq!(strips.len(), 4);
    for (s, p) in strips.iter().zip(v["fingers"].as_array().unwrap()) {
        let n = (s.len() - 1) as f32;
        let cx: f32 = s[..s.len() - 1].iter().map(|q| q[0]).sum::<f32>() / n;
        let cy: f32 = s[..s.len() - 1].iter().map(|q| q[1]).sum::<f32>() / n;
        assert!((cx - f(&p[0]) as f32).abs() < 2e-3 && (cy - f(&p[1]) as f32).abs() < 2e-3);
    }
    // The start (the origin) is in a bounded cell in slice 0: the cell strips surround it.
    let cell = rec.rows_of("verify/free_cell");
    assert_eq!(cell.len(), 360);
    assert!(!cell[0].strips().is_empty());
    // The path at stage verify: the JSON path's translations (reference point at the origin).
    let path = rec.only("verify/path");
    assert_eq!(path.time("stage"), Some(6));
    let track = &path.strips()[0];
    let json_path = v["escape_path"].as_array().unwrap();
    assert_eq!(track.len(), json_path.len());
    for (q, p) in track.iter().zip(json_path) {
        assert_eq!(q[0], f(&p[0]) as f32);
        assert_eq!(q[1], f(&p[1]) as f32);
    }
    let verdict = rec.only("verify/verdict");
    assert!(verdict.texts("TextLog:text")[0].contains("escapes"));
}

/// Bad input: one line naming the file (or flag) and the problem, exit 2, no output file.
fn assert_bad(args: &[&str], names: &str, problem: &str) {
    let dir = TempDir::new("verify-bad");
    let rrd = dir.join("out.rrd");
    let mut argv: Vec<&str> = args.to_vec();
    let rrd_s = rrd.to_str().unwrap().to_string();
    argv.extend(["--save", &rrd_s]);
    let out = caging(&argv);
    assert_eq!(out.code, 2, "{args:?}: {}", out.stderr);
    assert!(out.stdout.is_empty(), "{}", out.stdout);
    assert_eq!(out.stderr.trim_end().lines().count(), 1, "{}", out.stderr);
    assert!(out.stderr.contains(names), "names {names}: {}", out.stderr);
    assert!(
        out.stderr.contains(problem),
        "says {problem}: {}",
        out.stderr
    );
    assert!(dir.files().is_empty(), "no file left: {:?}", dir.files());
}

#[test]
fn bad_input_is_exit_2_with_one_line_and_no_file() {
    // A finger inside the object (Collides).
    assert_bad(
        &[
            "verify",
            "rectangle",
            "--fingers",
            "0.0,0.0,0.2,0.0",
            "--finger-radius",
            "0.01",
        ],
        "rectangle",
        "overlaps the object",
    );
    // Fewer than two fingers.
    assert_bad(
        &["verify", "rectangle", "--fingers", "0.2,0.0"],
        "--fingers",
        "at least two fingers",
    );
    // A plan path that is not a plan: a shape outline, and text that is not JSON.
    let dir = TempDir::new("not-a-plan");
    let shape = dir.join("shape.json");
    std::fs::write(&shape, r#"{"points": [[0,0],[1,0],[0,1]]}"#).unwrap();
    let s = shape.to_str().unwrap();
    assert_bad(
        &["verify", "rectangle", "--plan", s],
        s,
        "not a caging.plan/1 plan",
    );
    let junk = dir.join("junk.json");
    std::fs::write(&junk, "no json here").unwrap();
    let j = junk.to_str().unwrap();
    assert_bad(
        &["verify", "rectangle", "--plan", j],
        j,
        "not a caging.plan/1 plan",
    );
    // Odd coordinate count, --omega without a plan.
    assert_bad(
        &["verify", "rectangle", "--fingers", "0.2,0.0,0.1"],
        "--fingers",
        "x,y pairs",
    );
    assert_bad(
        &[
            "verify",
            "rectangle",
            "--fingers",
            "0.2,0,-0.2,0",
            "--omega",
            "0.5",
        ],
        "--omega",
        "plan",
    );
}

/// `caging table2`: every cell's certified verdict, and for each certified escape the physics
/// outcome of the scripted push along its path (issue 9). The rectangle at ω = 1/2 is the
/// worked case (`ω* = √2 − 1 < 1/2`): certified escapes, and the push takes it out in rapier;
/// caged cells get no push.
#[test]
fn table2_pushes_every_certified_escape_along_its_path() {
    let out = caging(&["table2", "--trials", "1", "--json"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let doc = out.json();
    let mut escapes = 0;
    for row in doc["rows"].as_array().unwrap() {
        for cell in row["cells"].as_array().unwrap() {
            let push = &cell["scripted_push"];
            match cell["certified"].as_str().unwrap() {
                "escapes" => {
                    escapes += 1;
                    assert_eq!(push["outcome"], "escaped", "{}: {cell}", row["target"]);
                    assert!(push["waypoints"].as_u64().unwrap() >= 2, "{cell}");
                    assert!(push["time"].as_f64().unwrap() > 0.0, "{cell}");
                }
                _ => assert!(push.is_null(), "{}: {cell}", row["target"]),
            }
        }
    }
    let rect = doc["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["target"] == "rectangle")
        .unwrap();
    assert_eq!(rect["cells"][0]["omega"], 0.5);
    assert_eq!(rect["cells"][0]["certified"], "escapes");
    assert!(escapes >= 1);
    let text = caging(&["table2", "--trials", "1"]).stdout;
    assert!(text.contains("  pushed"), "{text}");
}
