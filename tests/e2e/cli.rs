//! `caging plan` on bad input (DESIGN §8): one test per error class, each asserting the message
//! names the file and the problem, the exit code is 2, and nothing is written; plus the exit
//! codes of a plan (0) and of no cage (3), and the JSON contract's fields (DESIGN §9).

use std::path::{Path, PathBuf};

fn run(args: &[&str]) -> (i32, String, String) {
    let mut argv: Vec<std::ffi::OsString> = vec!["caging".into()];
    argv.extend(args.iter().map(|a| a.into()));
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = caging_app::cli::run(argv, &mut out, &mut err);
    (
        code,
        String::from_utf8_lossy(&out).into_owned(),
        String::from_utf8_lossy(&err).into_owned(),
    )
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("caging-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn assert_bad(file: &Path, problem: &str) {
    let save = file.with_extension("rrd");
    let (code, out, err) = run(&[
        "plan",
        file.to_str().unwrap(),
        "--save",
        save.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "exit code for {}: {err}", file.display());
    assert!(
        err.contains(&file.display().to_string()),
        "message names the file: {err}"
    );
    assert!(err.contains(problem), "message says `{problem}`: {err}");
    assert!(out.is_empty(), "no output on error: {out}");
    assert!(!save.exists(), "no recording is left behind");
    let tmp: Vec<_> = std::fs::read_dir(file.parent().unwrap())
        .unwrap()
        .flatten()
        .filter(|e| {
            e.path()
                .extension()
                .is_some_and(|x| x == "rrd" || x == "tmp")
        })
        .collect();
    assert!(tmp.is_empty(), "no partial files: {tmp:?}");
}

#[test]
fn every_bad_input_class_is_a_clear_error_with_exit_code_2() {
    let dir = scratch("bad");
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    assert_bad(
        &write("malformed.json", "{\"outer\": [[0, 0], [1, 0],"),
        "malformed JSON at line 1",
    );
    assert_bad(
        &write("two.json", r#"{"outer": [[0, 0], [1, 0], [0, 0]]}"#),
        "fewer than 3 distinct points",
    );
    assert_bad(
        &write(
            "flat.json",
            r#"{"outer": [[0, 0], [1, 1], [2, 2], [3, 3]]}"#,
        ),
        "zero area",
    );
    assert_bad(
        &write(
            "bowtie.json",
            r#"{"outer": [[0, 0], [1, 1], [1, 0], [0, 1]]}"#,
        ),
        "self-intersecting",
    );
    assert_bad(
        &write(
            "nan.json",
            r#"{"outer": [[0, 0], [NaN, 1], [1, 1], [1, 0]]}"#,
        ),
        "point 1 has a NaN",
    );
    assert_bad(
        &write("inf.json", r#"{"outer": [[0, 0], [Infinity, 1], [1, 1]]}"#),
        "infinite",
    );
    assert_bad(
        &write("notashape.json", r#"{"hello": 1}"#),
        "not a shape file",
    );
    assert_bad(&dir.join("missing.json"), "cannot read the file");
    let empty = dir.join("empty.png");
    image::GrayImage::new(16, 12).save(&empty).unwrap();
    assert_bad(&empty, "empty mask");
    assert_bad(
        &write("garbage.png", "not a png"),
        "cannot decode the image",
    );
}

#[test]
fn bad_parameters_are_exit_code_2() {
    let (code, _, err) = run(&["plan", "polygon", "--max-fingers", "9"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("finger counts"), "{err}");
    let (code, _, err) = run(&["plan", "polygon", "--solver", "magic"]);
    assert_eq!(code, 2);
    assert!(err.contains("--solver magic"), "{err}");
    // A glyph in `em` has no sensor resolution for the paper's pixel threshold.
    let mug = asset("assets/shapes/fa_mug.json");
    let (code, _, err) = run(&["plan", &mug, "--tau-rule", "paper"]);
    assert_eq!(code, 2);
    assert!(err.contains("--px-per-unit"), "{err}");
    // With a resolution the rule applies: coarse pixels make τ (in squared pixels) exceed the
    // best margin (no cage, exit 3), fine ones let the plan through (exit 0).
    let (code, out, err) = run(&["plan", &mug, "--tau-rule", "paper", "--px-per-unit", "0.5"]);
    assert_eq!(code, 3, "{err}");
    assert!(out.contains("does not exceed τ"), "{out}");
    let (code, _, err) = run(&["plan", &mug, "--tau-rule", "paper", "--px-per-unit", "1000"]);
    assert_eq!(code, 0, "{err}");
}

fn asset(rel: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(rel)
        .display()
        .to_string()
}

#[test]
fn plan_json_follows_the_contract() {
    let (code, out, err) = run(&["plan", &asset("assets/shapes/polygon.json"), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["schema"], "caging.plan/1");
    assert_eq!(v["shape"]["name"], "polygon");
    assert_eq!(v["shape"]["units"], "m");
    assert_eq!(v["shape"]["convex"], true);
    assert_eq!(v["params"]["pivots"], 48);
    assert_eq!(v["pivots"].as_array().unwrap().len(), 48);
    let fingers = v["result"]["fingers"].as_array().unwrap();
    assert!(fingers.len() >= 3);
    let margin = v["result"]["margin"].as_f64().unwrap();
    let min_a = fingers
        .iter()
        .map(|f| f["margin"].as_f64().unwrap())
        .fold(f64::INFINITY, f64::min);
    assert!((margin - min_a).abs() < 1e-15, "b = min_k a_k");
    let tau = v["result"]["tau"].as_f64().unwrap();
    assert!(margin > tau);
    for f in fingers {
        let p = f["pivot"].as_u64().unwrap() as usize;
        assert_eq!(
            f["position"], v["pivots"][p]["position"],
            "fingers[].pivot indexes pivots"
        );
    }
    let attempts = v["attempts"].as_array().unwrap();
    assert_eq!(attempts.last().unwrap()["accepted"], true);
    // Timings: the stages ran (the search and the C-space take measurable time), and they add
    // up to no more than the whole pipeline.
    let t = &v["timing_ms"];
    let total = t["total"].as_f64().unwrap();
    let stages: Vec<f64> = ["boundary", "convexify", "pivots", "cspace", "search"]
        .iter()
        .map(|k| t[*k].as_f64().unwrap_or_else(|| panic!("timing_ms.{k}")))
        .collect();
    assert!(stages.iter().all(|&x| x >= 0.0), "{t}");
    assert!(
        t["search"].as_f64().unwrap() > 0.0,
        "the search took time: {t}"
    );
    assert!(
        t["cspace"].as_f64().unwrap() > 0.0,
        "the C-space took time: {t}"
    );
    let sum: f64 = stages.iter().sum();
    assert!(
        total > 0.0 && sum <= total * (1.0 + 1e-9),
        "stages {sum} ms > total {total} ms"
    );
    assert!(v["hull"].as_array().unwrap().len() >= 3);
}

#[test]
fn no_cage_is_exit_code_3_with_a_null_result() {
    // A square with only 3 fingers allowed has best margin 0: never above τ.
    let (code, out, err) = run(&[
        "plan",
        &asset("assets/shapes/rectangle.json"),
        "--max-fingers",
        "3",
        "--json",
    ]);
    assert_eq!(code, 3, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["result"].is_null());
    assert!(v["no_cage"]["reason"]
        .as_str()
        .unwrap()
        .contains("does not exceed"));
}

/// The stored baseline of `planner/tests/golden` (plans of every asset, written before the
/// refactor of issue 13): what each asset must give under the default parameters.
fn golden_defaults() -> serde_json::Map<String, serde_json::Value> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../planner/tests/golden/plans.json");
    let text = std::fs::read_to_string(&path).expect("the golden baseline is in the repository");
    let v: serde_json::Value = serde_json::from_str(&text).expect("golden JSON");
    v["default"]
        .as_object()
        .expect("default parameter set")
        .clone()
}

#[test]
fn every_asset_plans_and_masks_are_read() {
    let golden = golden_defaults();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
    let mut checked = 0;
    let mut concave = 0;
    for sub in ["shapes", "shape-structure", "masks"] {
        for e in std::fs::read_dir(dir.join(sub)).unwrap().flatten() {
            let p = e.path();
            if !matches!(p.extension().and_then(|x| x.to_str()), Some("json" | "png")) {
                continue;
            }
            let key = format!("assets/{sub}/{}", p.file_name().unwrap().to_string_lossy());
            let expected = golden
                .get(&key)
                .unwrap_or_else(|| panic!("{key}: not in the golden baseline"));
            let caged = expected["no_cage"].is_null();
            let (code, out, err) = run(&["plan", p.to_str().unwrap(), "--json"]);
            assert_eq!(code, if caged { 0 } else { 3 }, "{key}: exit code: {err}");
            let v: serde_json::Value = serde_json::from_str(&out).unwrap();
            if caged && !v["concave"].is_null() {
                // Concave targets: the hull stage is compared bit for bit by the golden test;
                // Algorithm 1 now accepts a finger count only when its re-searched set is
                // certified on the true object, so the result may have more fingers.
                assert!(v["result"]["margin"].as_f64().is_some(), "{key}: margin");
                concave += 1;
            } else if caged {
                let (got, want) = (&v["result"]["margin"], &expected["result"]["margin"]);
                assert_eq!(got.as_f64(), want.as_f64(), "{key}: margin");
            } else {
                assert!(v["result"].is_null(), "{key}: no cage, null result");
            }
            checked += 1;
        }
    }
    assert_eq!(
        checked,
        golden.keys().filter(|k| k.starts_with("assets/")).count()
    );
    assert!(
        concave > 0 && concave < checked,
        "both convex and concave assets were planned: {concave} of {checked} concave"
    );
}

#[test]
fn exact_equals_exhaustive_on_every_asset_for_3_and_4_fingers() {
    use caging_planner::plan::{plan, PlanParams};
    use caging_planner::search::SolverKind;
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
    let mut checked = 0;
    for sub in ["shapes", "shape-structure", "masks"] {
        for e in std::fs::read_dir(dir.join(sub)).unwrap().flatten() {
            let Ok(shape) = caging_planner::input::load_shape(&e.path()) else {
                continue;
            };
            for n in [3, 4] {
                let p = |solver| PlanParams {
                    min_fingers: n,
                    max_fingers: n,
                    solver,
                    ..PlanParams::default()
                };
                let a = plan(&shape, &p(SolverKind::Exhaustive)).unwrap();
                let b = plan(&shape, &p(SolverKind::Exact)).unwrap();
                let key = |r: &caging_planner::plan::PlanReport| {
                    (
                        r.attempts[0].global_max.map(f64::to_bits),
                        r.plan().map(|p| (p.margin.to_bits(), p.scatter.to_bits())),
                    )
                };
                assert_eq!(key(&a), key(&b), "{} n={n}", e.path().display());
                checked += 1;
            }
        }
    }
    assert!(checked >= 2 * 30, "{checked}");
}

#[test]
fn params_file_sets_the_plan_and_flags_override_it() {
    let dir = scratch("params");
    let file = dir.join("p.json");
    std::fs::write(&file, r#"{"pivots": 36, "max_fingers": 5, "seed": 9}"#).unwrap();
    let f = file.to_str().unwrap();
    let (code, out, err) = run(&["plan", "polygon", "--params", f, "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["params"]["pivots"], 36, "from the file");
    assert_eq!(v["params"]["max_fingers"], 5, "from the file");
    assert_eq!(v["params"]["seed"], 9, "from the file");
    assert_eq!(
        v["params"]["min_fingers"], 3,
        "missing keys keep their defaults"
    );
    let (code, out, err) = run(&["plan", "polygon", "--params", f, "--pivots", "40", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["params"]["pivots"], 40, "the flag overrides the file");
    assert_eq!(v["params"]["max_fingers"], 5, "the rest of the file stays");
    // The file the viewer or a user saves: `PlanParams` itself round-trips.
    let full = dir.join("full.json");
    let params = caging_planner::plan::PlanParams {
        pivots: 30,
        ..Default::default()
    };
    std::fs::write(&full, serde_json::to_string(&params).unwrap()).unwrap();
    let (code, out, _) = run(&[
        "plan",
        "polygon",
        "--params",
        full.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["params"]["pivots"], 30);
    // Bad files: exit 2, one line naming the file, no recording.
    let save = dir.join("out.rrd");
    for (name, text) in [
        ("broken.json", "{\"pivots\": "),
        ("typed.json", "{\"pivots\": \"many\"}"),
        ("invalid.json", "{\"pivots\": 1}"),
    ] {
        let bad = dir.join(name);
        std::fs::write(&bad, text).unwrap();
        let (code, _, err) = run(&[
            "plan",
            "polygon",
            "--params",
            bad.to_str().unwrap(),
            "--save",
            save.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{name}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{name}: one line: {err}");
        if name != "invalid.json" {
            assert!(
                err.contains(name),
                "{name}: the error names the file: {err}"
            );
        }
        assert!(!save.exists(), "{name}: no recording");
    }
    let missing = dir.join("missing.json");
    let (code, _, err) = run(&["plan", "polygon", "--params", missing.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("missing.json"), "{err}");
}
