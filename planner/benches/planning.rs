//! Planning budgets (issues 2 and 3), measured with criterion; each bench also checks its answer.
//!
//! - `plan/polygon_48_exhaustive`: the paper's polygon, 48 pivots, 3 → 4 fingers, exhaustive
//!   (budget ≤ 2 ms median);
//! - `exact/polygon_48_n4`: the exact solver's Algorithm 1 at 48 pivots, n ≤ 4 (≤ 1 ms);
//! - `exact/polygon_1000_n4`: exact max margin and least scatter at 1000 pivots, n = 4 (≤ 1 s);
//! - `ga/polygon_500_n4`: the GA's max-margin phase at 500 pivots, n = 4, which must reach 99 %
//!   of the exact optimum (≤ 100 ms).

use caging_planner::cspace::PairTable;
use caging_planner::input::builtin;
use caging_planner::pivots::resample_pivots;
use caging_planner::plan::{plan, PlanParams};
use caging_planner::search::ga::{Ga, GaParams};
use caging_planner::search::{exact, SetSearch, SolverKind};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn table(pivots: usize) -> PairTable {
    let shape = builtin::polygon();
    let hull = caging_planner::hull::RoundedConvex::polygon(caging_planner::hull::convex_hull(
        &shape.outer_polygon(96),
    ));
    let p = resample_pivots(&hull, shape.first_vertex(), pivots, 0.0);
    PairTable::new(&hull.difference_body(), &p, hull.perimeter())
}

fn plan_budget(c: &mut Criterion) {
    let shape = builtin::polygon();
    let exh = PlanParams {
        solver: SolverKind::Exhaustive,
        ..PlanParams::default()
    };
    let ex = PlanParams {
        solver: SolverKind::Exact,
        ..PlanParams::default()
    };
    let a = plan(&shape, &exh).unwrap();
    let b = plan(&shape, &ex).unwrap();
    assert_eq!(
        a.plan().unwrap().margin.to_bits(),
        b.plan().unwrap().margin.to_bits()
    );
    c.bench_function("plan/polygon_48_exhaustive", |bch| {
        bch.iter(|| plan(black_box(&shape), &exh).unwrap())
    });
    c.bench_function("exact/polygon_48_n4", |bch| {
        bch.iter(|| plan(black_box(&shape), &ex).unwrap())
    });
}

fn exact_1000(c: &mut Criterion) {
    let t = table(1000);
    let best = exact::max_margin(&t, 4, &()).unwrap().unwrap();
    assert!(best.margin > 0.0);
    let mut g = c.benchmark_group("exact");
    g.sample_size(10);
    g.bench_function("polygon_1000_n4", |bch| {
        bch.iter(|| {
            let m = exact::max_margin(black_box(&t), 4, &()).unwrap().unwrap();
            exact::min_scatter(&t, 4, 0.5 * m.margin, &())
                .unwrap()
                .unwrap()
        })
    });
    g.finish();
}

fn ga_500(c: &mut Criterion) {
    let t = table(500);
    let best = exact::max_margin(&t, 4, &()).unwrap().unwrap().margin;
    let got = Ga::new(GaParams::default(), 0)
        .max_margin(&t, 4, &mut ())
        .unwrap()
        .unwrap()
        .margin;
    assert!(got >= 0.99 * best, "GA reached {got} of {best}");
    let mut g = c.benchmark_group("ga");
    g.sample_size(20);
    g.bench_function("polygon_500_n4", |bch| {
        bch.iter(|| {
            Ga::new(GaParams::default(), 0)
                .max_margin(black_box(&t), 4, &mut ())
                .unwrap()
                .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, plan_budget, exact_1000, ga_500);
criterion_main!(benches);
