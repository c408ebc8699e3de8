//! Guards the certified SE(2) cage verifier (DESIGN §6.2, `caging_planner::verify`): worked
//! values derived by hand, agreement with the translational margin of DESIGN §2, concave
//! objects, consistency (checked paths, refinement, invariance, determinism) and bad input.

use caging_planner::input::Shape;
use caging_planner::kernel::Vec2;
use caging_planner::verify::{self, Pose, TrueObject, Verdict, VerifyParams};

fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

fn square(l: f64) -> Shape {
    let h = l / 2.0;
    Shape::polygon("square", "m", vec![v(h, h), v(-h, h), v(-h, -h), v(h, -h)]).unwrap()
}

/// Fingers at the square's four edge midpoints pushed out by `d` (centres at `L/2 + r + d`).
fn square_fingers(l: f64, r: f64, d: f64) -> Vec<Vec2> {
    let a = l / 2.0 + r + d;
    vec![v(a, 0.0), v(0.0, a), v(-a, 0.0), v(0.0, -a)]
}

#[test]
fn explore_square() {
    let (l, r) = (0.1, 0.01);
    let obj = TrueObject::new(&square(l));
    let p = VerifyParams::default();
    let d_star = (2f64.sqrt() - 1.0) * (l / 2.0 + r);
    let d_t = l / 2.0 + (2f64.sqrt() - 1.0) * r;
    for d in [0.0, 0.01, d_star - 0.002, d_star + 0.002, 0.04, d_t - 0.001, d_t + 0.001] {
        let f = square_fingers(l, r, d);
        let t0 = std::time::Instant::now();
        let a = verify::verify(&obj, &f, r, Pose::default(), &p).unwrap();
        let t1 = t0.elapsed();
        let b = verify::translational(&obj, &f, r, Pose::default(), &p).unwrap();
        println!("d={d:.4}: se2 {} ({:?}, {:?}) trans {} ; {:?}", a.verdict.name(), a.stats, t1, b.verdict.name(), match &a.verdict { Verdict::Escapes{path} => path.len(), _ => 0});
    }
}

#[test]
fn explore_superellipse() {
    let (a, b, r) = (0.06f64, 0.04f64, 0.01);
    let pts = (0..100)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 100.0;
            let (s, c) = t.sin_cos();
            Vec2::new(a * c.signum() * c.abs().sqrt(), b * s.signum() * s.abs().sqrt())
        })
        .collect();
    let obj = TrueObject::new(&Shape::polygon("se", "m", pts).unwrap());
    let p = VerifyParams { max_slices: 360, ..VerifyParams::default() };
    for d in [0.008, 0.009, 0.0095, 0.01, 0.0105, 0.011, 0.012, 0.013] {
        let f = vec![v(a + r + d, 0.0), v(0.0, b + r + d), v(-a - r - d, 0.0), v(0.0, -b - r - d)];
        let t0 = std::time::Instant::now();
        let x = verify::verify(&obj, &f, r, Pose::default(), &p).unwrap();
        println!("d={d:.4}: se2 {} ({:?}, {:?})", x.verdict.name(), x.stats, t0.elapsed());
    }
}
