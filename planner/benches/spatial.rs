//! 3D planning budgets (issue 12), measured with criterion; each bench checks its answer.
//!
//! - `spatial/certified_margin_6_box`, `…_cylinder`: the certified margin (hull, closure, 8 face
//!   LPs, 12 edge LPs, winding number) of one 6-finger set at the face centres, cold caches
//!   (budget ≤ 50 µs);
//! - `spatial/plan_200_box`, `…_cylinder`, `…_duck`, `…_sphere_smooth`: `plan_spatial` at
//!   N = 200 pivots, n = 4 … 6, the GA (budget ≤ 1 s); duck (1,071 hull facets) and sphere
//!   (1,543) are the largest hulls of the assets;
//! - `spatial/triple_lp_sphere_smooth`: the core depth LP of 1,000 seeded pivot triples of the
//!   sphere (1,543 facets), one thread, no caches: the GA's inner cost on large hulls.

use caging_planner::spatial::depth::core;
use caging_planner::spatial::etplanning::{plan_spatial, SpatialParams};
use caging_planner::spatial::margin::SpatialProblem;
use caging_planner::spatial::mesh::{load_solid, Solid};
use caging_planner::spatial::pivots::{pivot_at, sample_pivots};
use caging_planner::spatial::polytope::Polytope;
use caging_planner::spatial::Vec3;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

/// Six fingers at the face centres of a box with half-sides `h`.
fn six(solid: &Solid, h: Vec3) -> SpatialProblem {
    let a = Polytope::of_solid(solid).unwrap().polytope;
    let dirs = [
        Vec3::x(),
        -Vec3::x(),
        Vec3::y(),
        -Vec3::y(),
        Vec3::z(),
        -Vec3::z(),
    ];
    let pivots = dirs
        .iter()
        .map(|d| pivot_at(&a, d.component_mul(&h), 0.0))
        .collect();
    SpatialProblem::new(a, 0.0, pivots)
}

fn certified_margin(c: &mut Criterion) {
    let l = 0.1;
    let cube = six(&Solid::cuboid(l, l, l).unwrap(), Vec3::repeat(l / 2.0));
    let set = [0, 1, 2, 3, 4, 5];
    assert!((cube.score(&set, f64::NEG_INFINITY).margin().unwrap() - l / 4.0).abs() < 1e-12);
    c.bench_function("spatial/certified_margin_6_box", |b| {
        b.iter(|| {
            cube.clear_cache();
            black_box(cube.score(black_box(&set), f64::NEG_INFINITY))
        })
    });
    // The cylinder's side fingers on side-face centres (96 sides: a vertex on +x, so the face
    // centres are at angles (k + 1/2)·2π/96; 24 of them are a quarter turn apart).
    let cyl = Solid::cylinder(0.05, 0.05, 96).unwrap();
    let a = Polytope::of_solid(&cyl).unwrap().polytope;
    let apothem = 0.05 * (std::f64::consts::PI / 96.0).cos();
    let side = |k: usize| {
        let t = (k as f64 + 0.5) * std::f64::consts::TAU / 96.0;
        Vec3::new(apothem * t.cos(), apothem * t.sin(), 0.0)
    };
    let contacts = [
        side(0),
        side(24),
        side(48),
        side(72),
        Vec3::z() * 0.025,
        -Vec3::z() * 0.025,
    ];
    let pivots = contacts.iter().map(|&c| pivot_at(&a, c, 0.0)).collect();
    let p = SpatialProblem::new(a, 0.0, pivots);
    let b = p.score(&set, f64::NEG_INFINITY).margin().unwrap();
    // min(H/4, ρ_Q) with H/4 = 0.0125 < R(1 − 1/√2) ≈ 0.0146 (see tests/spatial.rs).
    assert!((b - 0.0125).abs() < 1e-12, "{b}");
    c.bench_function("spatial/certified_margin_6_cylinder", |bch| {
        bch.iter(|| {
            p.clear_cache();
            black_box(p.score(black_box(&set), f64::NEG_INFINITY))
        })
    });
}

fn plan_200(c: &mut Criterion) {
    let params = SpatialParams::default();
    let mut g = c.benchmark_group("spatial");
    g.sample_size(10);
    let mesh = |name: &str| {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../assets/meshes")
            .join(format!("{name}.obj"));
        load_solid(&path).unwrap()
    };
    for name in ["box", "cylinder", "duck", "sphere_smooth"] {
        let solid = Solid::builtin(name).unwrap_or_else(|| mesh(name));
        let plan = plan_spatial(&solid, &params, &mut ()).unwrap();
        let r = plan.result.as_ref().expect("caged");
        assert!(r.margin > r.tau, "{name}: margin above τ");
        eprintln!(
            "{name}: {} fingers, b = {:.5}, b_pair = {:?}, scatter = {:.4}, {:.0} ms",
            r.fingers.len(),
            r.margin,
            r.margin_pair,
            r.scatter,
            plan.timing_ms.total
        );
        g.bench_function(format!("plan_200_{name}"), |b| {
            b.iter(|| plan_spatial(black_box(&solid), &params, &mut ()).unwrap())
        });
    }
    g.finish();
}

fn triple_lp(c: &mut Criterion) {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/meshes/sphere_smooth.obj");
    let solid = load_solid(&path).unwrap();
    let params = SpatialParams::default();
    let a = Polytope::of_solid(&solid).unwrap().polytope;
    let pivots = sample_pivots(&a, params.finger_radius, &params.pivots, params.seed);
    let mut rng = caging_planner::rng::Rng::new(11);
    let triples: Vec<[Vec3; 3]> = (0..1000)
        .map(|_| [0, 1, 2].map(|_| pivots[rng.below(pivots.len())].position))
        .collect();
    // The answers agree with microlp (the tests' oracle) on a sample.
    for t in triples.iter().take(50) {
        let (value, _) = core(&a, t);
        let beta: Vec<f64> = a
            .facets()
            .iter()
            .map(|f| {
                f.offset
                    - t.iter()
                        .map(|p| f.normal.dot(p))
                        .fold(f64::NEG_INFINITY, f64::max)
            })
            .collect();
        let (_, want) = a.lp().solve_with_microlp(&beta).unwrap();
        assert!(
            (value - want).abs() < 1e-7 * a.diameter(),
            "{value} vs {want}"
        );
    }
    c.bench_function("spatial/triple_lp_sphere_smooth", |b| {
        b.iter(|| {
            triples
                .iter()
                .map(|t| core(black_box(&a), t).0)
                .fold(f64::INFINITY, f64::min)
        })
    });
}

criterion_group!(benches, certified_margin, plan_200, triple_lp);
criterion_main!(benches);
