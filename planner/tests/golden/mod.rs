//! Plans are bit-identical to the stored baseline on every asset.
//!
//! `plans.json` was written by the planner at commit 1db1163 (before the hardening refactor of
//! issue 13) for every asset and built-in shape under eight parameter sets: the defaults, each
//! solver, another seed and pivot count, finger radius, the paper's τ with pairwise scatter,
//! a strict τ that finds no cage, and 200 pivots with up to six fingers. This test plans the same
//! shapes with the same parameters and compares every decisive number by its bits: solidity, the
//! exact hull, the pivots, Algorithm 1's attempts, the chosen fingers, margins, scatter and τ, or
//! the no-cage reason. Any change to the planner's arithmetic shows up here.

use caging_planner::input::{builtin, load_shape, Shape};
use caging_planner::margin::ScatterKind;
use caging_planner::plan::{plan, PlanOutcome, PlanParams, PlanReport};
use caging_planner::search::SolverKind;
use caging_planner::tau::TauRule;
use serde_json::Value;
use std::path::Path;

fn assets() -> Vec<(String, Shape)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut shapes: Vec<(String, Shape)> = builtin::NAMES
        .iter()
        .map(|n| (n.to_string(), builtin::by_name(n).expect("built-in")))
        .collect();
    for dir in ["assets/shapes", "assets/shape-structure", "assets/masks"] {
        let mut files: Vec<_> = std::fs::read_dir(root.join(dir))
            .expect("assets folder")
            .map(|e| e.expect("dir entry").path())
            .filter(|f| matches!(f.extension().and_then(|e| e.to_str()), Some("json" | "png")))
            .collect();
        files.sort();
        for f in files {
            let rel = format!(
                "{dir}/{}",
                f.file_name().and_then(|n| n.to_str()).expect("name")
            );
            shapes.push((rel, load_shape(&f).expect("asset loads")));
        }
    }
    shapes
}

fn parameter_sets() -> Vec<(&'static str, PlanParams)> {
    let d = PlanParams::default;
    vec![
        ("default", d()),
        (
            "exhaustive",
            PlanParams {
                solver: SolverKind::Exhaustive,
                ..d()
            },
        ),
        (
            "ga",
            PlanParams {
                solver: SolverKind::Ga,
                ..d()
            },
        ),
        (
            "ga_seed7_pivots96",
            PlanParams {
                solver: SolverKind::Ga,
                seed: 7,
                pivots: 96,
                ..d()
            },
        ),
        ("radius", d()),
        (
            "paper_tau_pairwise",
            PlanParams {
                tau: TauRule::Paper {
                    px_per_unit: Some(300.0),
                },
                scatter: ScatterKind::PairwiseSum,
                max_fingers: 5,
                ..d()
            },
        ),
        (
            "strict_tau_n3",
            PlanParams {
                max_fingers: 3,
                tau: TauRule::Relative {
                    alpha: 0.5,
                    min_fraction: 0.1,
                },
                ..d()
            },
        ),
        (
            "pivots_200_n6",
            PlanParams {
                pivots: 200,
                min_fingers: 4,
                max_fingers: 6,
                ..d()
            },
        ),
    ]
}

/// 2 % of the shape's bounding-box size (the baseline's "radius" set).
fn two_percent(shape: &Shape) -> f64 {
    let outer = shape.outer_polygon(96);
    let (mut lo, mut hi) = (outer[0], outer[0]);
    for p in &outer {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    0.02 * (hi - lo).max()
}

fn num(v: &Value, what: &str) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("{what}: not a number: {v}"))
}

fn same(a: f64, expected: &Value, what: &str) {
    let e = num(expected, what);
    assert_eq!(
        a.to_bits(),
        e.to_bits(),
        "{what}: {a:e} differs from the baseline {e:e}"
    );
}

fn same_xy(a: caging_planner::Vec2, expected: &Value, what: &str) {
    same(a.x, &expected[0], &format!("{what}.x"));
    same(a.y, &expected[1], &format!("{what}.y"));
}

fn same_opt(a: Option<f64>, expected: &Value, what: &str) {
    match a {
        None => assert!(
            expected.is_null(),
            "{what}: missing, baseline has {expected}"
        ),
        Some(a) => same(a, expected, what),
    }
}

fn indices(v: &Value) -> Option<Vec<usize>> {
    v.as_array().map(|a| {
        a.iter()
            .map(|i| i.as_u64().expect("index") as usize)
            .collect()
    })
}

fn compare(r: &PlanReport, g: &Value, what: &str) {
    same(
        r.convexified.solidity,
        &g["solidity"],
        &format!("{what} solidity"),
    );
    assert_eq!(
        Some(r.convexified.convex),
        g["convex"].as_bool(),
        "{what} convex"
    );
    let hull = &r.convexified.hull;
    same(
        hull.radius,
        &g["hull_exact"]["radius"],
        &format!("{what} hull radius"),
    );
    let core = g["hull_exact"]["core"].as_array().expect("core");
    assert_eq!(hull.core.len(), core.len(), "{what} hull vertices");
    for (k, (p, e)) in hull.core.iter().zip(core).enumerate() {
        same_xy(*p, e, &format!("{what} hull[{k}]"));
    }
    if let Some(pivots) = g["pivot_positions"].as_array() {
        assert_eq!(r.pivots.len(), pivots.len(), "{what} pivots");
        for (k, (p, e)) in r.pivots.list.iter().zip(pivots).enumerate() {
            same_xy(p.position, e, &format!("{what} pivot {k}"));
        }
    }
    // A concave target is re-searched after Algorithm 1 on its hull; the hull stage alone (its
    // attempts up to the first hull plan, and that plan) must still match the baseline, and a
    // convex target has no concave stage at all.
    let (hull_attempts, hull_outcome) = match &r.concave {
        Some(c) => {
            assert!(
                !r.convexified.convex,
                "{what}: concave stage on a convex target"
            );
            (&c.hull_attempts, &c.hull_outcome)
        }
        None => {
            assert!(
                r.convexified.convex
                    || matches!(
                        r.shape.outline(),
                        caging_planner::input::Outline::Circle { .. }
                    ),
                "{what}: concave target without a concave stage"
            );
            (&r.attempts, &r.outcome)
        }
    };
    let attempts = g["attempts"].as_array().expect("attempts");
    assert_eq!(hull_attempts.len(), attempts.len(), "{what} attempts");
    for (a, e) in hull_attempts.iter().zip(attempts) {
        let w = format!("{what} attempt n={}", a.fingers);
        assert_eq!(Some(a.fingers as u64), e["fingers"].as_u64(), "{w}");
        same_opt(a.global_max, &e["global_max"], &format!("{w} gmax"));
        assert_eq!(a.best_set, indices(&e["best_set"]), "{w} best set");
        same_opt(a.threshold.map(|t| t.tau), &e["tau"], &format!("{w} tau"));
        same_opt(
            a.threshold.map(|t| t.tau_abs),
            &e["tau_abs"],
            &format!("{w} tau_abs"),
        );
        same_opt(
            a.threshold.and_then(|t| t.tau_px2),
            &e["tau_px2"],
            &format!("{w} tau_px2"),
        );
        assert_eq!(Some(a.accepted), e["accepted"].as_bool(), "{w} accepted");
    }
    match hull_outcome {
        PlanOutcome::Caged(p) => {
            let e = &g["result"];
            assert!(!e.is_null(), "{what}: caged now, no cage in the baseline");
            same(p.margin, &e["margin"], &format!("{what} margin"));
            same(p.scatter, &e["scatter"], &format!("{what} scatter"));
            same(p.tau, &e["tau"], &format!("{what} tau"));
            same(p.global_max, &e["global_max"], &format!("{what} gmax"));
            assert_eq!(
                Some(p.evaluation.limiting_pair as u64),
                e["limiting_pair"].as_u64(),
                "{what} limiting pair"
            );
            let slacks = e["pair_slacks"].as_array().expect("pair slacks");
            for (k, (s, es)) in p.evaluation.pair_slacks.iter().zip(slacks).enumerate() {
                same(*s, es, &format!("{what} pair slack {k}"));
            }
            let fingers = e["fingers"].as_array().expect("fingers");
            assert_eq!(p.fingers.len(), fingers.len(), "{what} finger count");
            for (k, (f, ef)) in p.fingers.iter().zip(fingers).enumerate() {
                let w = format!("{what} finger {k}");
                assert_eq!(Some(f.pivot as u64), ef["pivot"].as_u64(), "{w} pivot");
                same_xy(f.position, &ef["position"], &format!("{w} position"));
                same_xy(f.contact, &ef["contact"], &format!("{w} contact"));
                same_xy(f.normal, &ef["normal"], &format!("{w} normal"));
                same(f.margin, &ef["margin"], &format!("{w} margin"));
            }
        }
        PlanOutcome::NoCage { best, reason } => {
            let e = &g["no_cage"];
            assert!(
                g["result"].is_null(),
                "{what}: no cage now, caged in the baseline"
            );
            assert_eq!(
                Some(reason.to_string().as_str()),
                e["reason"].as_str(),
                "{what} reason"
            );
            assert_eq!(
                best.as_ref().map(|b| b.0.clone()),
                indices(&e["best_set"]),
                "{what}"
            );
            same_opt(
                best.as_ref().map(|b| b.1),
                &e["best_margin"],
                &format!("{what} best"),
            );
        }
    }
}

#[test]
fn plans_are_bit_identical_to_the_stored_baseline_on_every_asset() {
    let text = include_str!("plans.json");
    let golden: Value = serde_json::from_str(text).expect("baseline JSON");
    let shapes = assets();
    let mut checked = 0;
    for (set, params) in parameter_sets() {
        let per = &golden[set];
        assert!(per.is_object(), "baseline has no parameter set {set}");
        assert_eq!(
            per.as_object().map(|o| o.len()),
            Some(shapes.len()),
            "{set}: asset count"
        );
        for (name, shape) in &shapes {
            let mut params = params.clone();
            // The baseline holds the hull stage only; the true object's offset margins of a
            // concave plan are not part of it (and are the slow part).
            params.concave.margins = false;
            if set == "radius" {
                params.finger_radius = two_percent(shape);
            }
            let g = &per[name.as_str()];
            assert!(g.is_object(), "baseline has no {set}/{name}");
            same(
                params.finger_radius,
                &g["finger_radius"],
                &format!("{set}/{name} radius"),
            );
            let r = plan(shape, &params).unwrap_or_else(|e| panic!("{set}/{name}: {e}"));
            compare(&r, g, &format!("{set}/{name}"));
            checked += 1;
        }
    }
    assert_eq!(checked, 8 * shapes.len());
}
