//! Verifier budgets (issue 9), measured, never asserted on time: one SE(2) verdict at M = 360
//! for 4 fingers around a 100-vertex object ≤ 20 ms (caged and escaping starts); `d*` by
//! bisection ≤ 300 ms. Each bench checks the known verdict first.
//!
//! The object is a 100-vertex superellipse `|x/a|⁴ + |y/b|⁴ = 1` (a = 0.06 m, b = 0.04 m); the
//! fingers (r = 0.01 m) sit on its axes, touching it, then pushed out by `d`.

use caging_planner::input::Shape;
use caging_planner::kernel::Vec2;
use caging_planner::verify::{self, offset_margins, Pose, TrueObject, VerifyParams};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;

const A: f64 = 0.06;
const B: f64 = 0.04;
const R: f64 = 0.01;

fn superellipse(n: usize) -> Shape {
    let pts = (0..n)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / n as f64;
            let (s, c) = t.sin_cos();
            Vec2::new(
                A * c.signum() * c.abs().sqrt(),
                B * s.signum() * s.abs().sqrt(),
            )
        })
        .collect();
    Shape::polygon("superellipse", "m", pts).unwrap()
}

fn fingers(d: f64) -> (Vec<Vec2>, Vec<Vec2>) {
    let normals = vec![
        Vec2::new(1.0, 0.0),
        Vec2::new(0.0, 1.0),
        Vec2::new(-1.0, 0.0),
        Vec2::new(0.0, -1.0),
    ];
    let p = [A, B, A, B]
        .iter()
        .zip(&normals)
        .map(|(e, n)| n * (e + R + d))
        .collect();
    (p, normals)
}

fn verdicts(c: &mut Criterion) {
    let obj = TrueObject::new(&superellipse(100));
    let params = VerifyParams::default();
    let mut g = c.benchmark_group("verify");
    g.measurement_time(Duration::from_secs(5)).sample_size(20);
    for (name, d, caged) in [("caged", 0.005, true), ("escapes", 0.03, false)] {
        let (f, _) = fingers(d);
        let out = verify::verify(&obj, &f, R, Pose::default(), &params).unwrap();
        assert_eq!(
            out.verdict.is_caged(),
            caged,
            "{name}: {:?}",
            out.verdict.name()
        );
        assert_eq!(
            out.verdict.escapes(),
            !caged,
            "{name}: {:?}",
            out.verdict.name()
        );
        eprintln!("{name}: {:?}", out.stats);
        g.bench_function(format!("verdict_m360_{name}"), |b| {
            b.iter(|| verify::verify(&obj, black_box(&f), R, Pose::default(), &params))
        });
    }
    g.finish();
}

fn margins(c: &mut Criterion) {
    let obj = TrueObject::new(&superellipse(100));
    let params = VerifyParams::default();
    let (f, n) = fingers(0.0);
    let m = offset_margins(&obj, &f, &n, R, Pose::default(), None, &params).unwrap();
    let d = m.d_star.as_ref().expect("caged at contact");
    eprintln!("d_t {:?}\nd* {:?}", m.d_t, m.d_star);
    assert!(d.caged > 0.0 && d.escapes.is_some());
    let mut g = c.benchmark_group("verify");
    g.measurement_time(Duration::from_secs(10)).sample_size(10);
    g.bench_function("offset_margins", |b| {
        b.iter(|| offset_margins(&obj, black_box(&f), &n, R, Pose::default(), None, &params))
    });
    g.finish();
}

criterion_group!(benches, verdicts, margins);
criterion_main!(benches);
