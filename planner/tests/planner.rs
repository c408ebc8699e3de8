//! Planner integration tests: the worked values of DESIGN §2, an independent brute-force check
//! of the slack formula with parry, invariances, Algorithm 1's τ rule against the paper's
//! Table 1, and solver agreement.

use caging_planner::cspace::PairTable;
use caging_planner::hull::RoundedConvex;
use caging_planner::input::{builtin, Shape};
use caging_planner::margin::{closure, evaluate_pivot_set, ScatterKind};
use caging_planner::pivots::resample_pivots;
use caging_planner::plan::{plan, PlanParams, PlanReport};
use caging_planner::rng::Rng;
use caging_planner::search::{exact, exhaustive, SolverKind};
use caging_planner::Vec2;
use std::f64::consts::{PI, TAU};

mod golden;

fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

fn params(min: usize, max: usize, solver: SolverKind) -> PlanParams {
    PlanParams {
        min_fingers: min,
        max_fingers: max,
        solver,
        ..PlanParams::default()
    }
}

fn square(l: f64) -> Shape {
    Shape::polygon("square", "m", vec![v(0., 0.), v(l, 0.), v(l, l), v(0., l)]).unwrap()
}

fn regular_polygon(vertices: usize, r: f64) -> Shape {
    let pts = (0..vertices)
        .map(|k| {
            let t = TAU * k as f64 / vertices as f64;
            v(r * t.cos(), r * t.sin())
        })
        .collect();
    Shape::polygon("ngon", "m", pts).unwrap()
}

fn gmax(report: &PlanReport, n: usize) -> Option<f64> {
    report
        .attempts
        .iter()
        .find(|a| a.fingers == n)
        .and_then(|a| a.global_max)
}

#[test]
fn square_side_l_has_4_finger_margin_l_over_2_and_3_finger_margin_0() {
    for l in [1.0, 0.1, 37.5] {
        let r = plan(&square(l), &params(3, 4, SolverKind::Exhaustive)).unwrap();
        let g3 = gmax(&r, 3).unwrap();
        let g4 = gmax(&r, 4).unwrap();
        assert!(g3.abs() < 1e-9 * l, "3-finger gmax {g3}");
        assert!((g4 - l / 2.0).abs() < 1e-9 * l, "4-finger gmax {g4}");
        let p = r.plan().expect("square is caged with 4 fingers");
        assert_eq!(p.fingers.len(), 4);
        // The best set is the side midpoints (pivots 6, 18, 30, 42).
        let best = r.attempts[1].best_set.clone().unwrap();
        assert_eq!(best, vec![6, 18, 30, 42]);
    }
}

#[test]
fn exact_circle_margins_match_2r_one_minus_sin_pi_over_n() {
    for (n, radius) in [(3, 1.0), (4, 1.0), (3, 0.05), (4, 0.05), (6, 2.0)] {
        let c = Shape::circle("c", "m", v(0.3, -0.2), radius).unwrap();
        let r = plan(&c, &params(n, n, SolverKind::Exhaustive)).unwrap();
        let expect = 2.0 * radius * (1.0 - (PI / n as f64).sin());
        let g = gmax(&r, n).unwrap();
        assert!(
            (g - expect).abs() < 1e-9,
            "n={n} R={radius}: {g} vs {expect}"
        );
    }
}

#[test]
fn polygonal_circle_margins_are_lower_by_the_polygonisation_error() {
    for vertices in [96, 48, 240] {
        for n in [3, 4] {
            let r = plan(
                &regular_polygon(vertices, 1.0),
                &params(n, n, SolverKind::Exact),
            )
            .unwrap();
            let exact = 2.0 * (1.0 - (PI / n as f64).sin());
            let g = gmax(&r, n).unwrap();
            let rel = 1.0 - (PI / vertices as f64).cos();
            assert!(g <= exact + 1e-12, "polygon never beats the circle");
            assert!(
                g >= exact * (1.0 - 2.0 * rel) - 1e-12,
                "V={vertices} n={n}: {g} vs {exact}"
            );
        }
    }
}

/// Builds the C-obstacle of a point finger at `p` (`p − A`) as a parry convex polygon.
fn c_obstacle(hull: &[Vec2], p: Vec2) -> parry2d::shape::ConvexPolygon {
    let pts: Vec<_> = hull
        .iter()
        .map(|a| parry2d::math::Vector::new(p.x - a.x, p.y - a.y))
        .collect();
    parry2d::shape::ConvexPolygon::from_convex_hull(&pts).expect("non-degenerate")
}

/// Independent slack from parry's intersection test between the two C-obstacles: when they
/// overlap, the least translation of finger `j` (over 720 directions, by bisection) that
/// separates them; when they are apart, minus their distance. Discretising directions makes
/// this an upper bound within a relative `1/cos(π/720) − 1 ≈ 1e-5` of the true slack.
fn brute_force_slack(hull: &[Vec2], pi: Vec2, pj: Vec2) -> f64 {
    use parry2d::math::{Pose, Vector};
    let a = c_obstacle(hull, pi);
    let b = c_obstacle(hull, Vec2::zeros());
    let at = |q: Vec2| Pose::from_translation(Vector::new(q.x, q.y));
    let id = Pose::identity();
    if !parry2d::query::intersection_test(&id, &a, &at(pj), &b)
        .unwrap()
        .intersecting
    {
        return -parry2d::query::distance(&id, &a, &at(pj), &b)
            .unwrap()
            .distance;
    }
    let diam = 4.0 * hull.iter().map(|p| p.norm()).fold(0.0, f64::max) + 1.0;
    let mut best = f64::INFINITY;
    for k in 0..720 {
        let t = TAU * k as f64 / 720.0;
        let u = v(t.cos(), t.sin());
        let (mut lo, mut hi) = (0.0, diam.min(best));
        if parry2d::query::intersection_test(&id, &a, &at(pj + u * hi), &b)
            .unwrap()
            .intersecting
        {
            continue; // not separated within the current best
        }
        for _ in 0..50 {
            let mid = 0.5 * (lo + hi);
            if parry2d::query::intersection_test(&id, &a, &at(pj + u * mid), &b)
                .unwrap()
                .intersecting
            {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        best = best.min(hi);
    }
    best
}

fn random_convex_polygon(rng: &mut Rng) -> Vec<Vec2> {
    let k = 3 + rng.below(10);
    let pts: Vec<Vec2> = (0..k + 8)
        .map(|_| v(rng.uniform(-1.0, 1.0), rng.uniform(-0.6, 0.6)))
        .collect();
    caging_planner::hull::convex_hull(&pts)
}

#[test]
fn slack_formula_agrees_with_parry_c_obstacle_intersection() {
    let mut rng = Rng::new(2024);
    let mut checked = 0;
    for _ in 0..12 {
        let hull = random_convex_polygon(&mut rng);
        if hull.len() < 3 {
            continue;
        }
        let body = RoundedConvex::polygon(hull.clone());
        let d = body.difference_body();
        let pivots = resample_pivots(&body, hull[0], 36, 0.0);
        let table = PairTable::new(&d, &pivots, body.perimeter());
        for _ in 0..8 {
            let n = 3 + rng.below(3);
            let mut set: Vec<usize> = (0..n).map(|_| rng.below(36)).collect();
            set.sort_unstable();
            set.dedup();
            let eval = evaluate_pivot_set(&table, &set, ScatterKind::Perimeter);
            for k in 0..set.len() {
                let (i, j) = (set[k], set[(k + 1) % set.len()]);
                let ours = eval.pair_slacks[k];
                let brute =
                    brute_force_slack(&hull, pivots.list[i].position, pivots.list[j].position);
                let tol = 2e-5 * ours.abs() + 1e-7;
                assert!(
                    brute >= ours - 1e-7 && brute - ours <= tol,
                    "pair ({i},{j}): {ours} vs parry {brute}"
                );
                checked += 1;
            }
            // Closure by the unwrapped turning equals closure by sorted normal angles.
            let normals: Vec<Vec2> = set.iter().map(|&i| pivots.list[i].normal).collect();
            assert_eq!(
                eval.closure,
                set.len() >= 3 && closure(&normals),
                "set {set:?}"
            );
        }
    }
    assert!(checked > 200, "{checked} pairs");
}

#[test]
fn finger_radius_adds_twice_the_radius_to_slack_of_offset_centres() {
    // Planning on A ⊕ B(r): the grown square has side L + 2r at its flat parts, and the best
    // 4-finger margin is (L + 2r)/2 measured between finger centres.
    let (l, r) = (1.0, 0.1);
    let p = PlanParams {
        finger_radius: r,
        min_fingers: 4,
        ..params(4, 4, SolverKind::Exact)
    };
    let rep = plan(&square(l), &p).unwrap();
    assert!((gmax(&rep, 4).unwrap() - (l + 2.0 * r) / 2.0).abs() < 1e-9);
    let f = &rep.plan().unwrap().fingers[0];
    assert!(((f.position - f.contact).norm() - r).abs() < 1e-12);
}

fn transformed(shape: &Shape, f: impl Fn(Vec2) -> Vec2) -> Shape {
    let pts: Vec<Vec2> = shape.outer_polygon(96).into_iter().map(f).collect();
    Shape::polygon(shape.name(), shape.units().as_str(), pts).unwrap()
}

fn assert_equivalent(a: &PlanReport, b: &PlanReport, scale: f64, what: &str) {
    let (pa, pb) = (a.plan().unwrap(), b.plan().unwrap());
    assert_eq!(pa.fingers.len(), pb.fingers.len(), "{what}: finger count");
    assert!(
        (pa.margin * scale - pb.margin).abs() < 1e-9 * scale,
        "{what}: margin {} vs {}",
        pa.margin,
        pb.margin
    );
    assert!(
        (pa.scatter * scale - pb.scatter).abs() < 1e-9 * scale,
        "{what}: scatter"
    );
    for (x, y) in a.attempts.iter().zip(&b.attempts) {
        let (gx, gy) = (x.global_max.unwrap(), y.global_max.unwrap());
        assert!((gx * scale - gy).abs() < 1e-9 * scale, "{what}: gmax");
    }
}

#[test]
fn plans_are_invariant_under_rigid_motion_scaling_and_vertex_order() {
    let shapes = [
        builtin::polygon(),
        builtin::rectangle(),
        regular_polygon(7, 0.04),
    ];
    for shape in &shapes {
        let base = plan(shape, &PlanParams::default()).unwrap();
        let (s, c) = (0.7f64.sin(), 0.7f64.cos());
        let moved = transformed(shape, |p| {
            v(c * p.x - s * p.y + 3.0, s * p.x + c * p.y - 1.5)
        });
        assert_equivalent(
            &base,
            &plan(&moved, &PlanParams::default()).unwrap(),
            1.0,
            "rotation+translation",
        );
        let scaled = transformed(shape, |p| p * 2.5);
        assert_equivalent(
            &base,
            &plan(&scaled, &PlanParams::default()).unwrap(),
            2.5,
            "scaling",
        );
        let mut rev = shape.outer_polygon(96);
        rev[1..].reverse();
        let reversed = Shape::polygon("rev", "m", rev).unwrap();
        assert_equivalent(
            &base,
            &plan(&reversed, &PlanParams::default()).unwrap(),
            1.0,
            "reversed order",
        );
    }
}

#[test]
fn moving_pivot_zero_by_whole_steps_shifts_the_plan() {
    // The square's vertices sit 12 pivots apart: starting the outline at vertex k shifts every
    // pivot index by 12k and leaves the plan the same.
    let l = 1.0;
    let base = plan(&square(l), &PlanParams::default()).unwrap();
    let rotated = Shape::polygon("sq", "m", vec![v(l, 0.), v(l, l), v(0., l), v(0., 0.)]).unwrap();
    let shifted = plan(&rotated, &PlanParams::default()).unwrap();
    assert_equivalent(&base, &shifted, 1.0, "pivot 0 moved by 12 steps");
    // A collinear vertex inserted a whole number of steps along an edge, made the first vertex.
    let step = 4.0 * l / 48.0;
    let mid = Shape::polygon(
        "sq",
        "m",
        vec![v(5.0 * step, 0.), v(l, 0.), v(l, l), v(0., l), v(0., 0.)],
    )
    .unwrap();
    let r = plan(&mid, &PlanParams::default()).unwrap();
    assert_equivalent(&base, &r, 1.0, "pivot 0 moved by 5 steps");
    let mut a: Vec<usize> = base
        .plan()
        .unwrap()
        .fingers
        .iter()
        .map(|f| (f.pivot + 48 - 5) % 48)
        .collect();
    let mut b: Vec<usize> = r.plan().unwrap().fingers.iter().map(|f| f.pivot).collect();
    a.sort_unstable();
    b.sort_unstable();
    // The tie rule (equal scatter → larger margin) makes the choice unique: the midpoints.
    assert_eq!(a, b, "the same fingers, shifted by 5 pivots");
}

#[test]
fn paper_tau_rule_rejects_441_px2_at_1107_points_and_takes_4_fingers() {
    // A synthetic pair table over 48 pivots on a circle whose slack depends on index distance:
    // the best 3-set (spacing 16) has b = 21 px (441 px²) and the best 4-set (spacing 12) has
    // b = 45 px (2025 px²), as item 1 of the paper's Table 1.
    let n = 48;
    let pos: Vec<Vec2> = (0..n)
        .map(|k| {
            let t = TAU * k as f64 / n as f64;
            v(t.cos(), t.sin()) * 176.0
        })
        .collect();
    let ang: Vec<f64> = (0..n).map(|k| TAU * k as f64 / n as f64).collect();
    let slack = |d: usize| match d {
        0..=12 => 45.0 + (12 - d) as f64,
        13..=16 => 21.0 + 6.0 * (16 - d) as f64,
        _ => 21.0 - (d - 16) as f64,
    };
    let table = PairTable::from_fn(&pos, &ang, 1107.0, |i, j| {
        let d = (j + n - i) % n;
        slack(d.min(n - d))
    });
    let ctx = caging_planner::tau::TauContext {
        boundary_length: 1107.0,
        hull_perimeter: 1107.0,
        units: "px".into(),
    };
    let et = caging_planner::etplanning::EtParams {
        min_fingers: 3,
        max_fingers: 4,
        tau: caging_planner::tau::TauRule::Paper { px_per_unit: None },
        scatter: ScatterKind::Perimeter,
    };
    let (attempts, sel) = caging_planner::etplanning::et_planning(
        &table,
        &et,
        &ctx,
        &mut exhaustive::Exhaustive,
        &mut (),
    )
    .unwrap();
    assert_eq!(attempts[0].global_max, Some(21.0));
    assert_eq!(attempts[0].threshold.unwrap().tau_px2, Some(461.25));
    assert!(!attempts[0].accepted, "441 px² ≤ 461.25 px² is rejected");
    assert_eq!(attempts[1].global_max, Some(45.0));
    assert!(attempts[1].accepted);
    match sel {
        caging_planner::etplanning::Selection::Caged { chosen, attempt } => {
            assert_eq!(attempt, 1);
            assert_eq!(chosen.fingers.len(), 4);
            assert!(chosen.margin * chosen.margin > 506.25);
        }
        other => panic!("{other:?}"),
    }
    // A 347-point boundary: τ_abs = 144.58 px², and a 3-finger tolerance of 145 px² passes.
    let ctx = caging_planner::tau::TauContext {
        boundary_length: 347.0,
        hull_perimeter: 347.0,
        units: "px".into(),
    };
    let t = caging_planner::tau::TauRule::Paper { px_per_unit: None }
        .threshold(145f64.sqrt(), &ctx)
        .unwrap();
    assert!((t.tau_abs * t.tau_abs - 144.5833).abs() < 1e-3);
    assert!(145f64.sqrt() > t.tau);
}

#[test]
fn exact_solver_equals_exhaustive_on_random_polygons() {
    let mut rng = Rng::new(99);
    for case in 0..40 {
        let hull = random_convex_polygon(&mut rng);
        if hull.len() < 3 {
            continue;
        }
        let body = RoundedConvex::polygon(hull.clone());
        let d = body.difference_body();
        let pivots = resample_pivots(&body, hull[0], 30 + case % 7, 0.0);
        let table = PairTable::new(&d, &pivots, body.perimeter());
        for n in 3..=5 {
            let a = exhaustive::max_margin(&table, n, &()).unwrap();
            let b = exact::max_margin(&table, n, &()).unwrap();
            assert_eq!(
                a.as_ref().map(|m| m.margin.to_bits()),
                b.as_ref().map(|m| m.margin.to_bits()),
                "case {case} n {n}"
            );
            if let Some(m) = a {
                let thr = 0.5 * m.margin;
                let x = exhaustive::min_scatter(&table, n, thr, ScatterKind::Perimeter, &())
                    .unwrap()
                    .unwrap();
                let y = exact::min_scatter(&table, n, thr, &()).unwrap().unwrap();
                assert_eq!(
                    x.scatter.to_bits(),
                    y.scatter.to_bits(),
                    "case {case} n {n}"
                );
                assert_eq!(x.margin.to_bits(), y.margin.to_bits(), "case {case} n {n}");
            }
        }
    }
}

#[test]
fn ga_is_bit_identical_for_a_seed_and_differs_across_seeds() {
    let shape = builtin::polygon();
    let p = |seed| PlanParams {
        solver: SolverKind::Ga,
        seed,
        pivots: 96,
        ..PlanParams::default()
    };
    let a = plan(&shape, &p(7)).unwrap();
    let b = plan(&shape, &p(7)).unwrap();
    let bits = |r: &PlanReport| {
        let pl = r.plan().unwrap();
        (
            pl.fingers.iter().map(|f| f.pivot).collect::<Vec<_>>(),
            pl.margin.to_bits(),
            pl.scatter.to_bits(),
            r.attempts
                .iter()
                .map(|a| a.global_max.map(f64::to_bits))
                .collect::<Vec<_>>(),
        )
    };
    assert_eq!(bits(&a), bits(&b));
    // Another seed explores differently (its generation history differs even if the answer agrees).
    let mut rec_a = GenerationLog::default();
    let mut rec_c = GenerationLog::default();
    caging_planner::plan::plan_with_recorder(&shape, &p(7), &mut rec_a).unwrap();
    caging_planner::plan::plan_with_recorder(&shape, &p(8), &mut rec_c).unwrap();
    assert_ne!(rec_a.0, rec_c.0);
}

#[derive(Default)]
struct GenerationLog(Vec<(usize, Vec<Vec<usize>>)>);

impl caging_planner::search::SearchObserver for GenerationLog {
    fn generation(&mut self, g: &caging_planner::search::ga::GenerationReport) {
        self.0.push((g.index, g.population.clone()));
    }
}
impl caging_planner::etplanning::AttemptObserver for GenerationLog {}
impl caging_planner::recorder::Recorder for GenerationLog {}

#[test]
fn ga_genomes_stay_valid_and_its_best_margin_never_falls_within_an_attempt() {
    use caging_planner::search::ga::{GaParams, GaRun, Phase};
    let shape = builtin::polygon();
    let r = plan(
        &shape,
        &PlanParams {
            pivots: 200,
            ..PlanParams::default()
        },
    )
    .unwrap();
    let mut run = GaRun::new(
        &r.table,
        4,
        Phase::MaxMargin,
        ScatterKind::Perimeter,
        &GaParams::default(),
        Rng::new(3),
        None,
    );
    let mut last = f64::NEG_INFINITY;
    for _ in 0..60 {
        let g = run.step();
        for genome in &g.population {
            assert_eq!(genome.len(), 4);
            assert!(
                genome.windows(2).all(|w| w[0] < w[1]),
                "distinct, CCW: {genome:?}"
            );
            assert!(*genome.last().unwrap() < 200);
        }
        assert!(g.best_margin >= last, "elitism keeps the best margin");
        last = g.best_margin;
    }
    let best = exact::max_margin(&r.table, 4, &()).unwrap().unwrap().margin;
    assert!(last >= 0.99 * best, "GA {last} vs exact {best}");
    assert!(last <= best + 1e-15, "the GA never beats the exact optimum");
}

/// DESIGN §9: the JSON alone reproduces every margin, with and without finger radius. The
/// pair slack of neighbours `k, k+1` is the signed depth of `p_{k+1} − p_k` in the difference
/// body of `hull_exact` (whose radius includes `r`); the finger positions lie on its boundary;
/// `b` is the least pair slack; the JSON read back equals the JSON written.
#[test]
fn plan_json_reproduces_every_margin_from_the_file_alone() {
    use caging_planner::report::{plan_json, PlanJson};
    for (shape, r) in [
        (builtin::polygon(), 0.0),
        (builtin::polygon(), 0.01),
        (builtin::cylinder(), 0.02),
        (square(2.0), 0.3),
    ] {
        let p = PlanParams {
            finger_radius: r,
            ..PlanParams::default()
        };
        let report = plan(&shape, &p).unwrap();
        let json = plan_json(&report);
        let text = serde_json::to_string(&json).unwrap();
        let back: PlanJson = serde_json::from_str(&text).unwrap();
        assert_eq!(back, json, "{}: JSON round trip", shape.name());
        let body = back.hull_exact.body();
        assert_eq!(body.radius, back.object_hull.radius + r);
        let d = body.difference_body();
        let res = back.result.expect("caged");
        let n = res.fingers.len();
        let pos: Vec<Vec2> = res
            .fingers
            .iter()
            .map(|f| v(f.position[0], f.position[1]))
            .collect();
        for k in 0..n {
            let e = d.depth(pos[(k + 1) % n] - pos[k]);
            assert!(
                (e - res.pair_slacks[k]).abs() <= 1e-12 * body.perimeter(),
                "{} r={r}: pair {k}: {e} from the JSON, {} reported",
                shape.name(),
                res.pair_slacks[k]
            );
            assert!(
                body.depth(pos[k]).abs() <= 1e-12 * body.perimeter(),
                "finger on the body"
            );
        }
        let b = res
            .pair_slacks
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        assert_eq!(b, res.margin);
    }
}
