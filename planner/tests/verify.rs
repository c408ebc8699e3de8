//! Guards the certified SE(2) cage verifier (DESIGN §6.2, `caging_planner::verify`): worked
//! values derived by hand (square, the paper's rectangle, a disc), agreement with the
//! translational margin of DESIGN §2 on random convex targets, a concave target, consistency
//! (paths re-checked independently and with parry contacts, refinement, invariance,
//! determinism) and bad input.

use caging_planner::hull::{convex_hull, RoundedConvex};
use caging_planner::input::{load_shape, Shape};
use caging_planner::kernel::{closest_on_segment, edge_normal, Vec2};
use caging_planner::margin::{evaluate_positions, ScatterKind};
use caging_planner::rng::Rng;
use caging_planner::verify::{
    self, offset_margins, slice_view, Pose, TrueObject, Verdict, VerifyError, VerifyParams,
};
use std::f64::consts::{PI, SQRT_2};

fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

fn square(l: f64) -> Shape {
    let h = l / 2.0;
    Shape::polygon("square", "m", vec![v(h, h), v(-h, h), v(-h, -h), v(h, -h)]).unwrap()
}

const AXES: [(f64, f64); 4] = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)];

/// Fingers of radius `r` at the square's edge midpoints pushed out by `d` (centres at
/// `L/2 + r + d`), with their outward normals.
fn square_fingers(l: f64, r: f64, d: f64) -> (Vec<Vec2>, Vec<Vec2>) {
    let n: Vec<Vec2> = AXES.iter().map(|&(x, y)| v(x, y)).collect();
    (n.iter().map(|n| n * (l / 2.0 + r + d)).collect(), n)
}

fn params_at(m: usize) -> VerifyParams {
    VerifyParams {
        slices: m,
        max_slices: m,
        ..VerifyParams::default()
    }
}

fn delta(rho: f64, m: usize) -> f64 {
    2.0 * rho * (PI / (2.0 * m as f64)).sin()
}

/// Independent of the verifier's parry check: brute-force signed distance from the polygon
/// `ring` (world frame) to `q` by point–segment distances and a winding count.
fn brute_clearance(ring: &[Vec2], q: Vec2, r: f64) -> f64 {
    let n = ring.len();
    let mut d = f64::INFINITY;
    let mut wind = 0i32;
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        d = d.min((q - closest_on_segment(q, a, b)).norm());
        let cross = (b - a).perp(&(q - a));
        if a.y <= q.y && b.y > q.y && cross > 0.0 {
            wind += 1;
        } else if a.y > q.y && b.y <= q.y && cross < 0.0 {
            wind -= 1;
        }
    }
    if wind != 0 {
        -d - r
    } else {
        d - r
    }
}

/// Re-checks a path at 10 samples per `δ` of point displacement with [`brute_clearance`];
/// returns the least clearance seen.
fn recheck(obj: &TrueObject, fingers: &[Vec2], r: f64, path: &[Pose], step: f64) -> f64 {
    let rho = obj.rho(r);
    let mut least = f64::INFINITY;
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b.t() - a.t()).norm() + rho * (b.theta - a.theta).abs();
        let n = (len / step).ceil().max(1.0) as usize;
        for i in 0..=n {
            let s = i as f64 / n as f64;
            let t = a.t() + (b.t() - a.t()) * s;
            let pose = Pose::new(t.x, t.y, a.theta + (b.theta - a.theta) * s);
            let ring = obj.outline_at(pose, 720);
            for &p in fingers {
                least = least.min(brute_clearance(&ring, p, r));
            }
        }
    }
    least
}

/// The escape path, or a panic naming the verdict.
fn path_of(out: &verify::Verification) -> &[Pose] {
    match &out.verdict {
        Verdict::Escapes { path } => path,
        other => panic!("expected an escape, got {other:?}"),
    }
}

/// The path ends clear of the fingers' hull: its last pose keeps the object farther than `r`
/// from the convex hull of the finger centres.
fn ends_clear(obj: &TrueObject, fingers: &[Vec2], r: f64, path: &[Pose]) {
    let last = *path.last().unwrap();
    let hull = RoundedConvex::polygon(convex_hull(fingers)).grown(r);
    for p in obj.outline_at(last, 64) {
        assert!(
            hull.depth(p) < 0.0,
            "end pose {last:?} touches the fingers' hull"
        );
    }
    assert_eq!(path[0], Pose::default());
}

/// Square of side `L`, fingers of radius `r` at the edge midpoints pushed out by `d`, finger
/// centres at distance `a = L/2 + r + d` from the centre. In translation the obstacles are the
/// square grown by `r` (cores `[a − L/2, a + L/2] × [−L/2, L/2]` and its quarter turns); the
/// cores of neighbours (at `(a, 0)`, `(0, a)`) are nearest at their corners `(a − L/2, L/2)` and
/// `(L/2, a − L/2)`, `√2 (a − L)` apart, so the obstacles overlap (the cell is closed) exactly
/// while `√2 (a − L) < 2r`, i.e. `d < L/2 + (√2 − 1) r`. With turning: to leave between two
/// neighbours (gap `√2 a − 2r` between the discs) the square needs a width no more than the gap;
/// its least width is `L` (edge-on, after a 45° turn, which the fingers at `a − r > L/√2`
/// allow), so it escapes exactly when `√2 a − 2r > L`, i.e. `d > (√2 − 1)(L/2 + r)`.
#[test]
fn square_verdicts_on_each_side_of_both_thresholds() {
    let (l, r) = (0.1, 0.01);
    let obj = TrueObject::new(&square(l));
    let p = VerifyParams::default();
    let rho = obj.rho(r);
    assert!((rho - (l / SQRT_2 + r)).abs() < 1e-15);
    let dl = delta(rho, 360);
    let d_t = l / 2.0 + (SQRT_2 - 1.0) * r;
    let d_star = (SQRT_2 - 1.0) * (l / 2.0 + r);
    let at = |d: f64, rotate: bool| {
        let (f, _) = square_fingers(l, r, d);
        let out = if rotate {
            verify::verify(&obj, &f, r, Pose::default(), &p)
        } else {
            verify::translational(&obj, &f, r, Pose::default(), &p)
        };
        (out.unwrap(), f)
    };
    // SE(2): 3δ on each side of d*.
    assert!(at(d_star - 3.0 * dl, true).0.verdict.is_caged());
    let (out, f) = at(d_star + 3.0 * dl, true);
    let path = path_of(&out);
    ends_clear(&obj, &f, r, path);
    assert!(recheck(&obj, &f, r, path, out.delta / 10.0) > -1e-9);
    assert!(
        path.iter().any(|q| q.theta.abs() > 0.3),
        "the escape must turn"
    );
    // Translation: the threshold is sharp up to the arc and simplification tolerances
    // (≤ 2.5e-3 ρ together), so 0.01 ρ on each side.
    assert!(at(d_t - 0.01 * rho, false).0.verdict.is_caged());
    let (out, f) = at(d_t + 0.01 * rho, false);
    let path = path_of(&out);
    assert!(path.iter().all(|q| q.theta == 0.0));
    ends_clear(&obj, &f, r, path);
    // Between the thresholds: caged in translation, escapes with rotation.
    assert!(at(0.04, false).0.verdict.is_caged());
    assert!(at(0.04, true).0.verdict.escapes());
}

/// The margins of the same square: `d_t = L/2 + (√2 − 1) r`, `d* = (√2 − 1)(L/2 + r)` and, with
/// `b = L/2 + r` (the depth of neighbouring finger centres in the difference body grown by 2r),
/// `ω* = √2 − 1`. The bracket of `d_t` holds the exact value and is narrower than 0.01 ρ (the
/// arc tolerance 1e-3 ρ plus three times the simplification 5e-4 ρ, on each side, plus the
/// bisection's 2e-3 ρ); that of `d*` holds it too and its lower end is within the undecided band
/// of 360 slices (3δ).
#[test]
fn square_margins_give_omega_star_root_two_minus_one() {
    let (l, r) = (0.1, 0.01);
    let obj = TrueObject::new(&square(l));
    let rho = obj.rho(r);
    let (f, n) = square_fingers(l, r, 0.0);
    let b = l / 2.0 + r;
    let m = offset_margins(
        &obj,
        &f,
        &n,
        r,
        Pose::default(),
        Some(b),
        &VerifyParams::default(),
    )
    .unwrap();
    let d_t = m.d_t.unwrap();
    let d_star = m.d_star.unwrap();
    let exact_t = l / 2.0 + (SQRT_2 - 1.0) * r;
    let exact_star = (SQRT_2 - 1.0) * b;
    let dl = delta(rho, 360);
    assert!(
        d_t.caged <= exact_t && exact_t <= d_t.escapes.unwrap(),
        "{d_t:?}"
    );
    assert!(d_t.escapes.unwrap() - d_t.caged < 0.01 * rho, "{d_t:?}");
    assert!(
        d_star.caged <= exact_star && exact_star <= d_star.escapes.unwrap(),
        "{d_star:?}"
    );
    assert!(exact_star - d_star.caged < 3.0 * dl, "{d_star:?}");
    let omega = m.omega_star.unwrap();
    assert!((omega - (SQRT_2 - 1.0)).abs() < 3.0 * dl / b, "{omega}");
}

/// The paper's rectangle (the 0.1 m square, r = 0.01 m, fingers at the edge midpoints, b =
/// 0.06 m): open at ω = 1/2 (d = 0.03 > d* ≈ 0.0249) and caged at ω = 1/4 (d = 0.015) — the
/// Table 2 row the random probes miss.
#[test]
fn paper_rectangle_is_open_at_half_and_caged_at_quarter() {
    let shape = caging_planner::input::builtin::rectangle();
    let obj = TrueObject::new(&shape);
    let r = 0.01;
    let b = 0.06;
    let p = VerifyParams::default();
    let (f, _) = square_fingers(0.1, r, 0.5 * b);
    assert!(verify::verify(&obj, &f, r, Pose::default(), &p)
        .unwrap()
        .verdict
        .escapes());
    let (f, _) = square_fingers(0.1, r, 0.25 * b);
    assert!(verify::verify(&obj, &f, r, Pose::default(), &p)
        .unwrap()
        .verdict
        .is_caged());
}

/// A disc of radius R with three fingers at 120°, centres at `a = R + r + d`: the disc leaves
/// between two fingers once their gap `√3 a − 2r` reaches its diameter `2R`, so
/// `d_t = (R + r)(2/√3 − 1)`; turning a disc changes nothing, so `d* = d_t` exactly (one slice).
#[test]
fn disc_d_star_equals_d_t() {
    let (rr, r) = (0.05, 0.01);
    let obj = TrueObject::new(&caging_planner::input::builtin::cylinder());
    let n: Vec<Vec2> = (0..3)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / 3.0 + 0.3;
            v(t.cos(), t.sin())
        })
        .collect();
    let f: Vec<Vec2> = n.iter().map(|n| n * (rr + r)).collect();
    let m = offset_margins(
        &obj,
        &f,
        &n,
        r,
        Pose::default(),
        None,
        &VerifyParams::default(),
    )
    .unwrap();
    let (d_t, d_star) = (m.d_t.unwrap(), m.d_star.unwrap());
    assert_eq!(d_t.caged.to_bits(), d_star.caged.to_bits());
    assert_eq!(d_t.escapes, d_star.escapes);
    let exact = (rr + r) * (2.0 / 3f64.sqrt() - 1.0);
    assert!(
        d_t.caged <= exact && exact <= d_t.escapes.unwrap(),
        "{d_t:?} vs {exact}"
    );
    assert!(d_t.escapes.unwrap() - d_t.caged < 0.01 * obj.rho(r));
}

/// A random convex polygon (hull of 6–12 points in a 5 cm disc) with `n` fingers on its edges'
/// midpoints (CCW), pushed out by random offsets, and their normals.
fn random_case(rng: &mut Rng, r: f64) -> (Shape, Vec<Vec2>, Vec<Vec2>) {
    let pts: Vec<Vec2> = (0..6 + rng.below(7))
        .map(|_| {
            let (t, s) = (rng.uniform(0.0, 2.0 * PI), 0.05 * rng.next_f64().sqrt());
            v(s * t.cos(), s * t.sin())
        })
        .collect();
    let hull = convex_hull(&pts);
    let k = hull.len();
    let count = 3 + rng.below(2).min(k - 3);
    let mut edges: Vec<usize> = (0..k).collect();
    for i in 0..count {
        let j = i + rng.below(k - i);
        edges.swap(i, j);
    }
    let mut chosen = edges[..count].to_vec();
    chosen.sort_unstable();
    let mut fingers = Vec::new();
    let mut normals = Vec::new();
    for e in chosen {
        let (a, b) = (hull[e], hull[(e + 1) % k]);
        let nrm = edge_normal(a, b);
        fingers.push((a + b) * 0.5 + nrm * (r + rng.uniform(0.0, 0.03)));
        normals.push(nrm);
    }
    (
        Shape::polygon("random", "m", hull).unwrap(),
        fingers,
        normals,
    )
}

/// DESIGN §2 for convex targets: translationally caged exactly when the fingers' breaking
/// margin `b` (pair slacks in the difference body grown by `2r`, with closure) is positive —
/// over seeded random polygons and finger sets, skipping `|b|` within the verifier's
/// tolerance.
#[test]
fn translational_verdict_agrees_with_the_margin_on_convex_targets() {
    let mut rng = Rng::new(20240917);
    let r = 0.005;
    let p = VerifyParams::default();
    let (mut caged, mut open) = (0, 0);
    for case in 0..40 {
        let (shape, f, n) = random_case(&mut rng, r);
        let obj = TrueObject::new(&shape);
        let hull = RoundedConvex::polygon(shape.outer_polygon(0));
        let d = hull.difference_body().grown(2.0 * r);
        let eval = evaluate_positions(&d, &f, &n, ScatterKind::Perimeter);
        let b = eval.margin.unwrap_or(f64::NEG_INFINITY);
        if b.abs() < 0.005 * obj.rho(r) {
            continue;
        }
        let out = verify::translational(&obj, &f, r, Pose::default(), &p).unwrap();
        assert_eq!(
            out.verdict.is_caged(),
            b > 0.0,
            "case {case}: b = {b}, {:?}",
            out.verdict
        );
        assert_eq!(out.verdict.escapes(), b < 0.0, "case {case}: b = {b}");
        if b > 0.0 {
            caged += 1;
        } else {
            open += 1;
        }
    }
    assert!(caged >= 5 && open >= 5, "{caged} caged, {open} open");
}

fn dejavu_c() -> Shape {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/shapes/dejavu_C.json");
    load_shape(&path).unwrap()
}

/// The C of DejaVu Sans Bold (1 em high): four fingers around its hull at the left, top and
/// bottom and across the mouth, 0.01 em clear of it (an escape is certified only from a start
/// more than `δ` from every finger). The hull margin says caged (`b > 0`), but the true C
/// escapes (turning as it slides); with the outer fingers touching and the mouth finger moved
/// into the C's cavity (0.005 em from its inner wall) the verifier certifies a cage.
#[test]
fn concave_c_hull_says_caged_but_it_escapes_and_a_finger_inside_cages_it() {
    let shape = dejavu_c();
    let obj = TrueObject::new(&shape);
    let ring = shape.outer_polygon(0);
    let hull = convex_hull(&ring);
    let (lo, hi) = ring
        .iter()
        .fold((ring[0], ring[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    let mid = (lo + hi) * 0.5;
    let r = 0.02;
    let c = r + 0.01;
    let f = vec![
        v(hi.x + c, mid.y),
        v(mid.x, hi.y + c),
        v(lo.x - c, mid.y),
        v(mid.x, lo.y - c),
    ];
    let n: Vec<Vec2> = AXES.iter().map(|&(x, y)| v(x, y)).collect();
    let d = RoundedConvex::polygon(hull)
        .difference_body()
        .grown(2.0 * r);
    let b = evaluate_positions(&d, &f, &n, ScatterKind::Perimeter)
        .margin
        .unwrap();
    assert!(b > 0.0, "hull margin {b}");
    let p = VerifyParams::default();
    let out = verify::verify(&obj, &f, r, Pose::default(), &p).unwrap();
    let path = path_of(&out);
    ends_clear(&obj, &f, r, path);
    assert!(recheck(&obj, &f, r, path, out.delta / 10.0) > -1e-9);
    // The outer fingers touching the C, and one inside the cavity, 0.005 em right of the inner
    // wall on the mouth's axis.
    let inner = inner_wall(&ring, mid);
    let g = vec![
        inner + v(r + 0.005, 0.0),
        v(mid.x, hi.y + r),
        v(lo.x - r, mid.y),
        v(mid.x, lo.y - r),
    ];
    let out = verify::verify(&obj, &g, r, Pose::default(), &p).unwrap();
    assert!(out.verdict.is_caged(), "{:?}", out.verdict);
}

/// The rightmost boundary point of `ring` on the horizontal line through `mid` left of the
/// mouth: the C's inner wall.
fn inner_wall(ring: &[Vec2], mid: Vec2) -> Vec2 {
    let n = ring.len();
    let mut best: Option<Vec2> = None;
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        if (a.y - mid.y) * (b.y - mid.y) < 0.0 {
            let x = a.x + (mid.y - a.y) * (b.x - a.x) / (b.y - a.y);
            let p = v(x, mid.y);
            if best.is_none_or(|q| x > q.x) {
                best = Some(p);
            }
        }
    }
    best.unwrap()
}

/// Replays an escape path as a kinematic motion in parry (object polygon as a convex polygon,
/// fingers as balls, world-frame poses — another code path than the verifier's check): no
/// sampled pose penetrates a finger.
#[test]
fn escape_path_replayed_with_parry_contacts_never_penetrates() {
    use parry2d::math::{Pose as PPose, Vector};
    use parry2d::shape::{Ball, ConvexPolygon};
    let (l, r) = (0.1, 0.01);
    let obj = TrueObject::new(&square(l));
    let (f, _) = square_fingers(l, r, 0.035);
    let out = verify::verify(&obj, &f, r, Pose::default(), &VerifyParams::default()).unwrap();
    let path = path_of(&out).to_vec();
    let poly: Vec<Vector> = square(l)
        .outer_polygon(0)
        .iter()
        .map(|p| Vector::new(p.x, p.y))
        .collect();
    let body = ConvexPolygon::from_convex_polyline(poly).unwrap();
    let ball = Ball::new(r);
    let c = obj.reference_point();
    let step = out.delta / 10.0;
    let rho = obj.rho(r);
    let mut deepest: f64 = 0.0;
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b.t() - a.t()).norm() + rho * (b.theta - a.theta).abs();
        let k = (len / step).ceil().max(1.0) as usize;
        for i in 0..=k {
            let s = i as f64 / k as f64;
            let t = a.t() + (b.t() - a.t()) * s;
            let th = a.theta + (b.theta - a.theta) * s;
            // x ↦ R(θ)x + (c + t − R(θ)c) places the object at pose (t, θ).
            let rc = caging_planner::hull::rotate(c, th);
            let pose = PPose::new(Vector::new(c.x + t.x - rc.x, c.y + t.y - rc.y), th);
            for p in &f {
                let fp = PPose::translation(p.x, p.y);
                if let Some(ct) = parry2d::query::contact(&pose, &body, &fp, &ball, 0.0).unwrap() {
                    deepest = deepest.min(ct.dist);
                }
            }
        }
    }
    assert!(deepest > -1e-9, "penetration {deepest}");
}

/// Near the SE(2) threshold of the square, the undecided verdicts at M = 90, 180, 360 (no
/// refinement) do not grow in number, and fall.
#[test]
fn undecided_shrinks_as_slices_grow() {
    let (l, r) = (0.1, 0.01);
    let obj = TrueObject::new(&square(l));
    let d_star = (SQRT_2 - 1.0) * (l / 2.0 + r);
    let dl = delta(obj.rho(r), 90);
    let mut rng = Rng::new(7);
    let ds: Vec<f64> = (0..8)
        .map(|_| d_star + rng.uniform(-1.5, 1.5) * dl)
        .collect();
    let count = |m: usize| {
        ds.iter()
            .filter(|&&d| {
                let (f, _) = square_fingers(l, r, d);
                let out = verify::verify(&obj, &f, r, Pose::default(), &params_at(m)).unwrap();
                matches!(out.verdict, Verdict::Undecided { .. })
            })
            .count()
    };
    let (a, b, c) = (count(90), count(180), count(360));
    assert!(
        a >= b && b >= c && c < a,
        "undecided at 90/180/360: {a} {b} {c}"
    );
}

/// Rotating and translating the whole problem (object and fingers) keeps the verdicts.
#[test]
fn verdicts_are_invariant_under_rigid_motions() {
    let (l, r) = (0.1, 0.01);
    let p = VerifyParams::default();
    let (phi, shift) = (0.7, v(0.3, -0.2));
    let map = |q: Vec2| caging_planner::hull::rotate(q, phi) + shift;
    let moved = square(l).mapped(map, 1.0).unwrap();
    for d in [0.01, 0.03, 0.06] {
        let (f, _) = square_fingers(l, r, d);
        let g: Vec<Vec2> = f.iter().map(|&q| map(q)).collect();
        let a = verify::verify(&TrueObject::new(&square(l)), &f, r, Pose::default(), &p).unwrap();
        let b = verify::verify(&TrueObject::new(&moved), &g, r, Pose::default(), &p).unwrap();
        assert_eq!(a.verdict.name(), b.verdict.name(), "d = {d}");
        assert!((map(a.reference_point) - b.reference_point).norm() < 1e-12);
    }
}

/// Same input and parameters: bit-identical verdicts and paths.
#[test]
fn seeded_runs_are_bit_identical() {
    let shape = dejavu_c();
    let obj = TrueObject::new(&shape);
    let r = 0.02;
    let ring = shape.outer_polygon(0);
    let (lo, hi) = ring
        .iter()
        .fold((ring[0], ring[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    let mid = (lo + hi) * 0.5;
    let c = r + 0.01;
    let f = vec![
        v(hi.x + c, mid.y),
        v(mid.x, hi.y + c),
        v(lo.x - c, mid.y),
        v(mid.x, lo.y - c),
    ];
    let run = || verify::verify(&obj, &f, r, Pose::default(), &VerifyParams::default()).unwrap();
    let (a, b) = (run(), run());
    let bits = |o: &verify::Verification| -> Vec<u64> {
        path_of(o)
            .iter()
            .flat_map(|q| [q.x.to_bits(), q.y.to_bits(), q.theta.to_bits()])
            .collect()
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(a.stats, b.stats);
}

#[test]
fn bad_input_is_reported() {
    let (l, r) = (0.1, 0.01);
    let obj = TrueObject::new(&square(l));
    let p = VerifyParams::default();
    let mut f = square_fingers(l, r, 0.0).0;
    f[2] = v(0.0, 0.01);
    let out = verify::verify(&obj, &f, r, Pose::default(), &p).unwrap();
    assert_eq!(out.verdict, Verdict::Collides { finger: 2 });
    // Touching is not overlap.
    let touching = square_fingers(l, r, 0.0).0;
    assert!(verify::verify(&obj, &touching, r, Pose::default(), &p)
        .unwrap()
        .verdict
        .is_caged());
    assert_eq!(
        verify::verify(&obj, &[v(1.0, 0.0)], r, Pose::default(), &p).unwrap_err(),
        VerifyError::TooFewFingers(1)
    );
    let nan = vec![v(f64::NAN, 0.0), v(1.0, 0.0)];
    assert!(matches!(
        verify::verify(&obj, &nan, r, Pose::default(), &p),
        Err(VerifyError::BadInput(_))
    ));
    assert!(matches!(
        verify::verify(&obj, &touching, r, Pose::new(0.0, f64::NAN, 0.0), &p),
        Err(VerifyError::BadInput(_))
    ));
    let bad = VerifyParams { slices: 1, ..p };
    assert!(matches!(
        verify::verify(&obj, &touching, r, Pose::default(), &bad),
        Err(VerifyError::Params(_))
    ));
}

/// The slice view of the caged square: four obstacles and a start cell around the origin.
#[test]
fn slice_view_shows_the_obstacles_and_the_start_cell() {
    let (l, r) = (0.1, 0.01);
    let obj = TrueObject::new(&square(l));
    let (f, _) = square_fingers(l, r, 0.01);
    let view = slice_view(&obj, &f, r, Pose::default(), 3, 360).unwrap();
    assert_eq!(view.obstacles.len(), 4);
    assert!((view.theta - 3.0 * 2.0 * PI / 360.0).abs() < 1e-15);
    let cell = view.start_cell.expect("the start has a bounded cell");
    assert!(cell[0].iter().all(|q| q.norm() < 0.05));
    assert!(!view.start_outside);
}

/// A start at contact: the square of side L between two fingers of radius r touching its left
/// and right edges (centres at `±(L/2 + r)`) can slide straight up, so it escapes, in SE(2) and
/// in translation. The start lies inside the lower graph's obstacles (they are grown by `δ`),
/// so the certificate must begin with a short translation away from the fingers, checked free.
/// The same square with four fingers touching its edges is caged (no translation or turn is
/// free at all).
#[test]
fn an_escape_is_certified_from_a_start_at_contact() {
    let (l, r) = (0.1, 0.01);
    let obj = TrueObject::new(&square(l));
    let (f4, _) = square_fingers(l, r, 0.0);
    let two = vec![f4[0], f4[2]];
    let p = VerifyParams::default();
    for out in [
        verify::verify(&obj, &two, r, Pose::default(), &p).unwrap(),
        verify::translational(&obj, &two, r, Pose::default(), &p).unwrap(),
    ] {
        let path = path_of(&out);
        ends_clear(&obj, &two, r, path);
        assert!(recheck(&obj, &two, r, path, out.delta.max(1e-4) / 10.0) > -1e-9);
    }
    let out = verify::verify(&obj, &f4, r, Pose::default(), &p).unwrap();
    assert!(out.verdict.is_caged(), "{:?}", out.verdict);
}

/// Consistency with physics (issue 9): across seeded finger sets — the planned fingers of the
/// Table 2 targets and of a concave letter, each finger pushed out by its own seeded offset
/// `ω_k b` (`ω_k ∈ [0, 0.8]`), straddling every target's `ω*` — a start the verifier certifies
/// as *caged* never escapes in the rapier replay while the fingers hold it and seeded escape
/// probes (impulses up to 0.3 m/s and 6 rad/s, eight per trial, three trials each) push the
/// object. The fingers do not contract (the replay ends with the hold), so the physics tests
/// exactly the configuration that was certified. The test also needs both verdicts to occur
/// (so it cannot pass vacuously) and checks that physics finds some of the certified escapes.
#[test]
fn a_certified_caged_start_never_escapes_under_rapier_probes() {
    use caging_planner::input::builtin;
    use caging_planner::plan::{plan, PlanParams};
    use caging_planner::replay::{
        replay_setup, FingerTarget, PerceptionError, ProbeParams, ReplayParams, ReplaySetup,
    };
    let r = 0.01;
    let letter = {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/shapes/dejavu_L.json");
        let s = load_shape(&path).unwrap();
        // Metres, about 0.1 m: the replay's defaults are for objects of that size.
        let outer = s.outer_polygon(0);
        let (lo, hi) = outer
            .iter()
            .fold((outer[0], outer[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        let k = 0.1 / (hi - lo).max();
        let c = (lo + hi) / 2.0;
        Shape::polygon("L", "m", outer.iter().map(|p| (p - c) * k).collect()).unwrap()
    };
    let shapes = [
        builtin::rectangle(),
        builtin::cylinder(),
        builtin::polygon(),
        letter,
    ];
    let hold = ReplayParams {
        omega: 0.0,
        finger_radius: r,
        hold_time: 2.0,
        max_time: 2.0,
        error: PerceptionError::none(),
        probes: ProbeParams {
            hold_probes: 8,
            contract_probes: 0,
            ..ProbeParams::default()
        },
        record_every: 0,
        ..ReplayParams::default()
    };
    let vp = VerifyParams::default();
    let mut rng = Rng::new(2026);
    let (mut caged, mut escapes, mut physics_escapes) = (0, 0, 0);
    for shape in &shapes {
        let report = plan(
            shape,
            &PlanParams {
                finger_radius: r,
                ..PlanParams::default()
            },
        )
        .unwrap();
        let p = report.plan().expect("a plan");
        let obj = TrueObject::new(shape);
        for _ in 0..12 {
            let centres: Vec<Vec2> = p
                .fingers
                .iter()
                .map(|f| f.position + f.normal * (rng.uniform(0.0, 0.8) * p.margin))
                .collect();
            let out = verify::verify(&obj, &centres, r, Pose::default(), &vp).unwrap();
            // The replay puts finger k at `contact + (r + ω b) n`; with ω = 0 that is the
            // verified centre when `contact = centre − r n`.
            let setup = ReplaySetup {
                shape: shape.clone(),
                fingers: centres
                    .iter()
                    .zip(&p.fingers)
                    .map(|(c, f)| FingerTarget {
                        contact: c - f.normal * r,
                        normal: f.normal,
                    })
                    .collect(),
                margin: p.margin,
            };
            let trials: Vec<bool> = (0..3)
                .map(|t| {
                    let params = ReplayParams {
                        seed: rng.next_u64() ^ t,
                        ..hold.clone()
                    };
                    let res = replay_setup(&setup, &params, &mut ()).unwrap();
                    for (a, b) in res.fingers_start.iter().zip(&centres) {
                        assert!((a - b).norm() < 1e-12, "{}: {a} vs {b}", shape.name());
                    }
                    res.outcome.escaped()
                })
                .collect();
            match out.verdict {
                Verdict::Caged => {
                    caged += 1;
                    assert!(
                        trials.iter().all(|&e| !e),
                        "{}: certified caged but escaped in rapier: {centres:?}",
                        shape.name()
                    );
                }
                Verdict::Escapes { .. } => {
                    escapes += 1;
                    physics_escapes += usize::from(trials.iter().any(|&e| e));
                }
                _ => {}
            }
        }
    }
    eprintln!("certified caged {caged}, escapes {escapes}; physics found {physics_escapes}");
    assert!(
        caged >= 10 && escapes >= 5,
        "caged {caged}, escapes {escapes}"
    );
    assert!(
        physics_escapes >= 1,
        "probes found none of {escapes} escapes"
    );
}
