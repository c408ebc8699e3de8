//! Concave targets (DESIGN §4, issue 10): the pocket re-search on real concave outlines,
//! certified on the true object.
//!
//! Every expectation is derived independently of the planner: distances to the true outline
//! from the shape's own polygon, closure from sorted normal angles, the cage from a fresh call
//! of the SE(2) verifier, hull contacts touching air from the pivots' distance to the outline.

use caging_planner::concave::ConcaveParams;
use caging_planner::input::{load_shape, Outline, Shape};
use caging_planner::kernel::{closest_on_segment, Vec2};
use caging_planner::plan::{plan, PlanOutcome, PlanParams, PlanReport};
use caging_planner::report::json::plan_json;
use caging_planner::verify::{self, Pose, TrueObject, VerifyParams};
use std::f64::consts::TAU;
use std::path::{Path, PathBuf};

const SHAPES: [&str; 6] = [
    "dejavu_C",
    "dejavu_L",
    "fa_mug",
    "fa_cutlery",
    "fa_cog",
    "skimage_horse",
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Every concave asset: the six of `assets/shapes` and all of `assets/concave`.
fn concave_assets() -> Vec<(String, Shape)> {
    let mut out: Vec<(String, Shape)> = SHAPES
        .iter()
        .map(|n| {
            let p = root().join(format!("assets/shapes/{n}.json"));
            (n.to_string(), load_shape(&p).expect("asset loads"))
        })
        .collect();
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("assets/concave"))
        .expect("assets/concave")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    assert_eq!(
        files.len(),
        14,
        "DejaVu U, E and twelve Shape Structure outlines"
    );
    for f in files {
        let name = f.file_stem().unwrap().to_string_lossy().to_string();
        out.push((name, load_shape(&f).expect("asset loads")));
    }
    out
}

fn outer(shape: &Shape) -> &[Vec2] {
    match shape.outline() {
        Outline::Polygon { outer, .. } => outer,
        Outline::Circle { .. } => panic!("a circle is convex"),
    }
}

fn traced(shape: &Shape) -> bool {
    matches!(shape.outline(), Outline::Polygon { traced: true, .. })
}

fn size(shape: &Shape) -> f64 {
    let o = outer(shape);
    let (mut lo, mut hi) = (o[0], o[0]);
    for p in o {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    (hi - lo).norm()
}

fn distance_to_outline(shape: &Shape, p: Vec2) -> f64 {
    let o = outer(shape);
    (0..o.len())
        .map(|i| (p - closest_on_segment(p, o[i], o[(i + 1) % o.len()])).norm())
        .fold(f64::INFINITY, f64::min)
}

/// Positive spanning, computed from the sorted normal angles (every gap below π).
fn positively_span(normals: &[Vec2]) -> bool {
    let mut a: Vec<f64> = normals.iter().map(|n| n.y.atan2(n.x)).collect();
    a.sort_by(f64::total_cmp);
    let mut gaps: Vec<f64> = a.windows(2).map(|w| w[1] - w[0]).collect();
    gaps.push(a[0] + TAU - a[a.len() - 1]);
    gaps.iter().all(|&g| g < std::f64::consts::PI - 1e-12)
}

fn fingers(r: &PlanReport) -> (Vec<Vec2>, Vec<Vec2>, Vec<Vec2>) {
    let p = r.plan().expect("a plan");
    (
        p.fingers.iter().map(|f| f.position).collect(),
        p.fingers.iter().map(|f| f.contact).collect(),
        p.fingers.iter().map(|f| f.normal).collect(),
    )
}

fn caged_on_true_object(shape: &Shape, positions: &[Vec2], r: f64) -> bool {
    let object = TrueObject::new(shape);
    verify::verify(
        &object,
        positions,
        r,
        Pose::default(),
        &VerifyParams::default(),
    )
    .expect("verifier runs")
    .verdict
    .is_caged()
}

#[test]
fn certified_concave_plans_touch_the_true_outline_span_the_plane_and_are_caged() {
    // The Font Awesome mug and cutlery have solidity 0.93: concave under a 0.95 criterion (no
    // other asset lies between 0.9 and 0.95).
    let mut params = PlanParams::default();
    params.convexify.min_solidity = 0.95;
    let mut certified = 0;
    let assets = concave_assets();
    for (name, shape) in &assets {
        let r = plan(shape, &params).unwrap_or_else(|e| panic!("{name}: {e}"));
        if name == "fa_mug" {
            // The mug's concavity is its handle's hole, which planning ignores (DESIGN §6.2:
            // holes ignored); its outer outline is convex to within 2 %.
            assert!(
                r.concave.is_none() && r.convexified.solidity > 0.98,
                "{name}"
            );
            continue;
        }
        let c = r
            .concave
            .as_ref()
            .unwrap_or_else(|| panic!("{name}: concave stage"));
        assert!(!r.convexified.convex, "{name} is concave");
        if !c.certified {
            continue;
        }
        certified += 1;
        let (pos, contacts, normals) = fingers(&r);
        let scale = size(shape);
        let p = r.plan().unwrap();
        for (k, (f, q)) in p.fingers.iter().zip(&contacts).enumerate() {
            let d = distance_to_outline(shape, *q);
            assert!(f.on_object, "{name} finger {k} on the object");
            // Re-searched contacts are points of the true outline; the kept ones of a traced
            // outline follow its Douglas–Peucker simplification (ε = 1 px).
            let tol = if f.researched || !traced(shape) {
                1e-9 * scale
            } else {
                1e-9 * scale + params.convexify.traced_epsilon_px
            };
            assert!(
                d <= tol,
                "{name} finger {k}: {d:e} from the outline (tol {tol:e})"
            );
        }
        assert!(positively_span(&normals), "{name}: normals {normals:?}");
        assert!(
            caged_on_true_object(shape, &pos, params.finger_radius),
            "{name}: the verifier does not certify the cage"
        );
        // Honest margins: the true object's d_t and d* exist, and d* ≤ d_t (rotation only
        // helps the object escape).
        let m = c.margins.as_ref().expect("margins");
        let dt = m.d_t.as_ref().expect("d_t").caged;
        let ds = m.d_star.as_ref().expect("d*").caged;
        let tol = 2.0 * params.concave.verify.bisection_tolerance * scale;
        assert!(ds <= dt + tol, "{name}: d* {ds} > d_t {dt}");
        assert!(c.b_hull.is_some_and(|b| b > 0.0), "{name}: b_hull");
    }
    assert!(
        certified * 3 >= assets.len() * 2,
        "only {certified} of {} concave assets certified",
        assets.len()
    );
}

#[test]
fn the_hull_plan_of_the_c_touches_air_and_the_researched_plan_does_not() {
    let shape = load_shape(&root().join("assets/shapes/dejavu_C.json")).unwrap();
    let params = PlanParams::default();
    let r = plan(&shape, &params).unwrap();
    let c = r.concave.as_ref().unwrap();
    let scale = size(&shape);
    let PlanOutcome::Caged(hull) = &c.hull_outcome else {
        panic!("the C has a hull plan")
    };
    let air = hull
        .fingers
        .iter()
        .filter(|f| distance_to_outline(&shape, f.contact) > 1e-6 * scale)
        .count();
    assert!(
        air > 0,
        "the hull plan of the C touches nothing only through bridges"
    );
    assert!(c.certified, "{}", c.note);
    let p = r.plan().unwrap();
    assert!(p.fingers.iter().any(|f| f.researched));
    for f in &p.fingers {
        assert!(distance_to_outline(&shape, f.contact) <= 1e-9 * scale);
    }
    // The JSON says the same.
    let j = serde_json::to_value(plan_json(&r)).unwrap();
    let jf = j["result"]["fingers"].as_array().unwrap();
    assert!(jf.iter().all(|f| f["on_object"] == true));
    assert!(jf.iter().any(|f| f["researched"] == true));
    assert_eq!(j["concave"]["certified"], true);
    assert!(j["concave"]["d_t"].as_f64().is_some());
    assert!(j["concave"]["d_star"].as_f64().is_some());
    assert!(j["concave"]["b_hull"].as_f64().is_some());
    assert!(!j["concave"]["pockets"].as_array().unwrap().is_empty());
}

#[test]
fn a_plan_whose_research_fails_says_so_and_tries_more_fingers() {
    // The U: no 3-finger re-search is certified (the attempt says why), 4 fingers are.
    let u = load_shape(&root().join("assets/concave/dejavu_U.json")).unwrap();
    let r = plan(&u, &PlanParams::default()).unwrap();
    let c = r.concave.as_ref().unwrap();
    assert_eq!(r.attempts.len(), 2);
    let a3 = &r.attempts[0];
    assert!(
        a3.chosen.is_some() && !a3.accepted,
        "the hull has a 3-finger plan, refused"
    );
    let note = a3.note.as_deref().expect("the refused attempt says why");
    assert!(
        note.contains("certified caged on the true object"),
        "{note}"
    );
    assert!(r.attempts[1].accepted && c.certified, "{}", c.note);
    let (pos, _, _) = fingers(&r);
    assert_eq!(pos.len(), 4);
    assert!(caged_on_true_object(&u, &pos, 0.0));
    // The JSON carries the note of the refused attempt.
    let j = serde_json::to_value(plan_json(&r)).unwrap();
    assert_eq!(j["attempts"][0]["note"].as_str(), Some(note));

    // The L: no finger count gives a certified set; the plan falls back to the hull plan and
    // names the finger that touches air.
    let l = load_shape(&root().join("assets/shapes/dejavu_L.json")).unwrap();
    let r = plan(&l, &PlanParams::default()).unwrap();
    let c = r.concave.as_ref().unwrap();
    assert!(!c.certified);
    assert!(
        r.attempts.iter().all(|a| a.note.is_some()),
        "every attempt says why"
    );
    let p = r.plan().expect("the hull plan is kept");
    let PlanOutcome::Caged(hull) = &c.hull_outcome else {
        panic!("hull plan")
    };
    assert_eq!(p.fingers.len(), hull.fingers.len());
    let scale = size(&l);
    for f in &p.fingers {
        let touches = distance_to_outline(&l, f.contact) <= 1e-9 * scale;
        assert_eq!(f.on_object, touches, "on_object matches the geometry");
        assert!(!f.researched);
    }
    assert!(p.fingers.iter().any(|f| !f.on_object));
    assert!(
        c.note.contains("not certified") && c.note.contains("touches air"),
        "{}",
        c.note
    );
    assert!(c.margins.is_none());
    let j = serde_json::to_value(plan_json(&r)).unwrap();
    assert_eq!(j["concave"]["certified"], false);
    assert!(j["concave"]["d_star"].is_null());
}

#[test]
fn without_research_a_concave_target_gets_its_hull_plan_bit_for_bit() {
    let shape = load_shape(&root().join("assets/concave/hammer-2.json")).unwrap();
    let on = plan(&shape, &PlanParams::default()).unwrap();
    let off = plan(
        &shape,
        &PlanParams {
            concave: ConcaveParams {
                research: false,
                ..ConcaveParams::default()
            },
            ..PlanParams::default()
        },
    )
    .unwrap();
    assert!(off.concave.is_none());
    assert_eq!(on.concave.as_ref().unwrap().hull_outcome, off.outcome);
    assert_eq!(
        on.concave.as_ref().unwrap().hull_attempts.len(),
        off.attempts.len()
    );
}

#[test]
fn concave_plans_are_deterministic() {
    let shape = load_shape(&root().join("assets/concave/key-2.json")).unwrap();
    let a = plan(&shape, &PlanParams::default()).unwrap();
    let b = plan(&shape, &PlanParams::default()).unwrap();
    assert_eq!(a.outcome, b.outcome);
    let (ca, cb) = (a.concave.unwrap(), b.concave.unwrap());
    assert_eq!(ca.margins, cb.margins);
    assert_eq!(ca.note, cb.note);
}

#[test]
fn pockets_of_the_u_hold_its_notch() {
    let shape = load_shape(&root().join("assets/concave/dejavu_U.json")).unwrap();
    let r = plan(&shape, &PlanParams::default()).unwrap();
    let c = r.concave.unwrap();
    // The U's notch is its deepest pocket: deeper than half its height.
    let o = outer(&shape);
    let (lo, hi) = o
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
            (l.min(p.y), h.max(p.y))
        });
    let deepest = c.pockets.iter().map(|p| p.depth).fold(0.0, f64::max);
    assert!(deepest > 0.5 * (hi - lo), "deepest pocket {deepest}");
    for p in &c.pockets {
        // Each pocket's stretch starts and ends on its bridge and lies on the outline.
        assert_eq!(p.boundary[0], p.bridge[0]);
        assert_eq!(*p.boundary.last().unwrap(), p.bridge[1]);
        for q in &p.boundary {
            assert!(distance_to_outline(&shape, *q) <= 1e-12);
        }
    }
}

/// The re-search's trace (the viewer's research stage reads it): one trial per combination
/// enumerated; the sets in equilibrium first, by increasing scatter; the verifier calls
/// counted by fate; exactly one chosen set, the plan's fingers; and every "not in
/// equilibrium" set fails closure, checked from its normals here.
#[test]
fn the_research_trace_accounts_for_every_combination_and_call() {
    use caging_planner::concave::Fate;
    for name in ["shapes/dejavu_C", "concave/dejavu_U", "concave/key-3"] {
        let shape = load_shape(&root().join(format!("assets/{name}.json"))).unwrap();
        let r = plan(&shape, &PlanParams::default()).unwrap();
        let c = r.concave.as_ref().unwrap();
        assert!(c.certified, "{name}: {}", c.note);
        for (n, res) in &c.researches {
            assert_eq!(res.trials.len(), res.combinations, "{name} {n}");
            let eq = res
                .trials
                .iter()
                .take_while(|t| t.fate != Fate::NotInEquilibrium)
                .count();
            assert_eq!(eq, res.in_equilibrium, "{name} {n}: equilibrium sets first");
            assert!(
                res.trials[..eq]
                    .windows(2)
                    .all(|w| w[0].scatter <= w[1].scatter),
                "{name} {n}: least scatter first"
            );
            let mut calls = 0;
            for t in &res.trials {
                let mut normals: Vec<Vec2> = res.fingers.iter().map(|f| f.normal).collect();
                for (j, &k) in res.movable.iter().enumerate() {
                    let p = res.fingers[k].pocket.unwrap();
                    normals[k] = c.candidates[p][t.choice[j]].normal;
                }
                assert_eq!(
                    t.fate == Fate::NotInEquilibrium,
                    !positively_span(&normals),
                    "{name} {n}: equilibrium of {:?}",
                    t.choice
                );
                calls += match t.fate {
                    Fate::NotInEquilibrium | Fate::NotTried => 0,
                    Fate::Translates { .. } => 1,
                    // A collision is found by the translational call (at contact it is).
                    Fate::Collides => 1,
                    Fate::Escapes { .. } | Fate::Undecided { .. } | Fate::Chosen { .. } => 2,
                } + t.refinement_calls;
                assert_eq!(t.refined, t.refinement_calls > 0, "{name} {n}");
            }
            assert_eq!(calls, res.verifications, "{name} {n}: verifier calls");
            let chosen: Vec<_> = res
                .trials
                .iter()
                .filter(|t| matches!(t.fate, Fate::Chosen { .. }))
                .collect();
            assert_eq!(chosen.len(), usize::from(res.certified), "{name} {n}");
            if let Some(t) = chosen.first() {
                for (j, &k) in res.movable.iter().enumerate() {
                    let p = res.fingers[k].pocket.unwrap();
                    assert_eq!(
                        res.fingers[k].position,
                        c.candidates[p][t.choice[j]].position
                    );
                }
                assert_eq!(t.scatter, res.scatter);
            }
        }
    }
}

/// Some attempt's note of `r` says a verifier cap bound.
fn assert_cap_noted(r: &caging_planner::plan::PlanReport) {
    let notes: Vec<_> = r
        .attempts
        .iter()
        .filter_map(|a| a.note.as_deref())
        .collect();
    assert!(
        notes
            .iter()
            .any(|n| n.contains("verifier cap reached after")),
        "{notes:?}"
    );
}

/// The verifier cap per plan binds honestly: with room for one call, the re-search stops after
/// one candidate (its translational and SE(2) calls are never split), says so, and the C (whose
/// sets need refinement) is not certified.
#[test]
fn the_plan_verifier_cap_is_reported_when_it_binds() {
    let shape = load_shape(&root().join("assets/shapes/dejavu_C.json")).unwrap();
    let mut params = PlanParams::default();
    params.concave.max_plan_verifications = 1;
    let r = plan(&shape, &params).unwrap();
    let c = r.concave.as_ref().unwrap();
    let total: usize = c.researches.iter().map(|(_, r)| r.verifications).sum();
    assert!(total <= 2, "{total} calls");
    assert!(
        !c.certified,
        "the C's first set is undecided at M = 360 and the cap leaves no refinement"
    );
    assert!(c.researches.iter().any(|(_, r)| r.capped));
    assert_cap_noted(&r);
    // Validation refuses a zero cap.
    params.concave.max_plan_verifications = 0;
    assert!(plan(&shape, &params).is_err());
}

/// The slice caps bind exactly, inside a verifier call too: the C needs about 2,800 slices to be
/// certified; with 50 per re-search and 80 per plan no re-search builds more than its share,
/// the plan's total stays within 80, the C is not certified, and the note says why.
#[test]
fn the_slice_caps_bind_inside_a_call_and_are_reported() {
    let shape = load_shape(&root().join("assets/shapes/dejavu_C.json")).unwrap();
    let mut params = PlanParams::default();
    params.concave.max_research_slices = 50;
    params.concave.max_plan_slices = 80;
    let r = plan(&shape, &params).unwrap();
    let c = r.concave.as_ref().unwrap();
    assert!(!c.certified, "the C needs far more than 80 slices");
    let spent: Vec<usize> = c.researches.iter().map(|(_, r)| r.slices_built).collect();
    assert!(spent.iter().all(|&s| s <= 50), "{spent:?}");
    assert!(spent.iter().sum::<usize>() <= 80, "{spent:?}");
    assert!(c.researches.iter().any(|(_, r)| r.capped), "{spent:?}");
    assert_cap_noted(&r);
    // With the defaults the same C is certified (the caps decide, nothing else).
    let r = plan(&shape, &PlanParams::default()).unwrap();
    assert!(r.concave.as_ref().unwrap().certified);
    // Validation refuses zero caps.
    params.concave.max_research_slices = 0;
    assert!(plan(&shape, &params).is_err());
}

/// The path-free verdict the re-search uses decides the cage side exactly as the full verifier
/// does (same upper graph), and its escapes are the verifier's escapes.
#[test]
fn decide_agrees_with_the_full_verifier() {
    use caging_planner::verify::{Decision, Verifier};
    let shape = load_shape(&root().join("assets/concave/dejavu_U.json")).unwrap();
    let r = plan(&shape, &PlanParams::default()).unwrap();
    let c = r.concave.as_ref().unwrap();
    let object = TrueObject::new(&shape);
    let vp = VerifyParams {
        max_slices: 360,
        ..VerifyParams::default()
    };
    let mut v = Verifier::new(&object, 0.0, &vp).unwrap();
    let mut checked = 0;
    for (_, res) in &c.researches {
        for t in res.trials.iter().take(6) {
            let mut pos: Vec<Vec2> = res.fingers.iter().map(|f| f.started_at).collect();
            for (j, &k) in res.movable.iter().enumerate() {
                let p = res.fingers[k].pocket.unwrap();
                pos[k] = c.candidates[p][t.choice[j]].position;
            }
            for translational in [true, false] {
                let d = v.decide(&pos, Pose::default(), translational).unwrap();
                let full = if translational {
                    v.translational(&pos, Pose::default(), None).unwrap()
                } else {
                    v.verify(&pos, Pose::default(), None).unwrap()
                };
                let expected = match full.verdict {
                    verify::Verdict::Caged => Decision::Caged,
                    verify::Verdict::Escapes { .. } => Decision::Escapes,
                    verify::Verdict::Undecided { .. } => Decision::Undecided,
                    verify::Verdict::Collides { .. } => Decision::Collides,
                };
                assert_eq!(
                    d.decision, expected,
                    "{:?} translational {translational}",
                    t.choice
                );
                assert_eq!(d.slices, full.slices);
                checked += 1;
            }
        }
    }
    assert!(checked >= 12, "{checked}");
}

/// An attempt at exactly `M` (`decide_at`, what the level-by-level refinement calls) gives the
/// verdict a refinement from `verify.slices` reaches at that `M`: on the C's re-searched sets,
/// undecided at 360, at 720 and 1440 alike; the C's certified set is one of them (caged at 720
/// and not at 360), so both outcomes occur.
#[test]
fn an_attempt_at_m_decides_as_the_refinement_reaching_m() {
    use caging_planner::concave::Fate;
    use caging_planner::verify::{Decision, Verifier};
    let shape = load_shape(&root().join("assets/shapes/dejavu_C.json")).unwrap();
    let r = plan(&shape, &PlanParams::default()).unwrap();
    let c = r.concave.as_ref().unwrap();
    let object = TrueObject::new(&shape);
    let mut v = Verifier::new(&object, 0.0, &VerifyParams::default()).unwrap();
    let mut seen = Vec::new();
    for (_, res) in &c.researches {
        let undecided = res
            .trials
            .iter()
            .filter(|t| matches!(t.fate, Fate::Undecided { .. } | Fate::Chosen { .. }))
            .take(4);
        for t in undecided {
            let mut pos: Vec<Vec2> = res.fingers.iter().map(|f| f.started_at).collect();
            for (j, &k) in res.movable.iter().enumerate() {
                let p = res.fingers[k].pocket.unwrap();
                pos[k] = c.candidates[p][t.choice[j]].position;
            }
            let first = v.decide_within(&pos, Pose::default(), false, 360).unwrap();
            if first.decision != Decision::Undecided {
                continue;
            }
            for m in [720, 1440] {
                let refined = v.decide_within(&pos, Pose::default(), false, m).unwrap();
                let at = v.decide_at(&pos, Pose::default(), m, usize::MAX).unwrap();
                if refined.slices == m {
                    assert_eq!(at.decision, refined.decision, "{:?} at M = {m}", t.choice);
                    assert_eq!(at.slices, m);
                    seen.push(at.decision);
                }
            }
        }
    }
    assert!(seen.contains(&Decision::Caged), "{seen:?}");
    assert!(seen.contains(&Decision::Undecided), "{seen:?}");
}

/// DejaVu C reports `d* = 0` (issue 10, open point 5), and that is right: its certified set
/// holds the C only at contact. The plan is certified caged at `d = 0` (checked again here); the
/// bisection finds no positive offset certified caged in SE(2), while the fingers pushed out by
/// the bracket's upper end let the C escape by a checked rotation-and-translation path; the
/// translational margin `d_t` is positive (translating alone, the C stays caged up to `d_t`).
/// Not a corner case of the bisection (its `d = 0` verdict is a real cage) nor contact (the
/// start is collision-free and every finger touches).
#[test]
fn the_c_is_caged_only_at_contact_so_its_d_star_is_zero() {
    let shape = load_shape(&root().join("assets/shapes/dejavu_C.json")).unwrap();
    let r = plan(&shape, &PlanParams::default()).unwrap();
    let c = r.concave.as_ref().unwrap();
    assert!(c.certified, "{}", c.note);
    let m = c.margins.as_ref().expect("margins");
    let ds = m.d_star.as_ref().expect("d* bracket");
    let dt = m.d_t.as_ref().expect("d_t bracket");
    let (pos, _, normals) = fingers(&r);
    let res = c.chosen().unwrap();
    let slices = res.slices.max(360);
    let vp = VerifyParams {
        slices,
        max_slices: slices,
        ..VerifyParams::default()
    };
    let object = TrueObject::new(&shape);
    eprintln!(
        "d* {ds:?} d_t {dt:?} slices {slices} rho {}",
        object.rho(0.0)
    );
    assert_eq!(ds.caged, 0.0, "{ds:?}");
    assert!(dt.caged > 0.0, "{dt:?}");
    let at = |d: f64| -> Vec<Vec2> { pos.iter().zip(&normals).map(|(p, n)| p + n * d).collect() };
    let v0 = verify::verify(&object, &at(0.0), 0.0, Pose::default(), &vp).unwrap();
    assert!(v0.verdict.is_caged(), "{:?}", v0.verdict);
    let e = ds.escapes.expect("a certified escape bounds d* from above");
    let ve = verify::verify(&object, &at(e), 0.0, Pose::default(), &vp).unwrap();
    assert!(ve.verdict.escapes(), "{:?}", ve.verdict);
    // The escape needs rotation: translating alone the C stays caged there.
    let te = verify::translational(&object, &at(e), 0.0, Pose::default(), &vp).unwrap();
    assert!(te.verdict.is_caged(), "{:?}", te.verdict);
    // The bracket is tight: the escape opens within 2 % of ρ (0.0059 of ρ = 0.43).
    assert!(e < 0.02 * object.rho(0.0), "{e}");
}
