//! Replay budgets (issue 5), measured, never asserted on time: one replay ≤ 50 ms; the full
//! Table 2 (3 targets × 5 ω × 50 trials) ≤ 30 s on the 2-core machine. Each bench also checks
//! the known answer, so a fast wrong replay does not pass for a fast right one.

use caging_planner::input::builtin;
use caging_planner::plan::{plan, PlanParams};
use caging_planner::replay::experiment::{table2, Table2Params};
use caging_planner::replay::{replay, PerceptionError, ReplayOutcome, ReplayParams};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;

fn one_replay(c: &mut Criterion) {
    let report = plan(
        &builtin::polygon(),
        &PlanParams {
            finger_radius: 0.01,
            ..PlanParams::default()
        },
    )
    .unwrap();
    let quiet = ReplayParams {
        omega: 0.125,
        probes: caging_planner::replay::ProbeParams::none(),
        ..ReplayParams::default()
    };
    let r = replay(&report, &quiet, &mut ()).unwrap();
    assert!(
        matches!(r.outcome, ReplayOutcome::Immobilised { .. }),
        "{}",
        r.outcome
    );
    let disturbed = ReplayParams {
        omega: 0.125,
        error: PerceptionError::table2(),
        seed: 3,
        ..ReplayParams::default()
    };
    let r = replay(&report, &disturbed, &mut ()).unwrap();
    assert!(!r.outcome.escaped(), "{}", r.outcome);
    let mut g = c.benchmark_group("replay");
    g.bench_function("polygon ω=1/8 quiet", |b| {
        b.iter(|| replay(black_box(&report), &quiet, &mut ()).unwrap())
    });
    g.bench_function("polygon ω=1/8 disturbed", |b| {
        b.iter(|| replay(black_box(&report), &disturbed, &mut ()).unwrap())
    });
    g.finish();
}

fn full_table2(c: &mut Criterion) {
    let params = Table2Params::default();
    let rows = table2(&params).unwrap();
    assert_eq!(rows.len(), 3);
    for row in &rows {
        assert!(row.cells.iter().all(|c| c.tally.trials == 50));
        assert!(
            row.cells.last().unwrap().tally.pass(),
            "{} at ω = 1/10",
            row.target
        );
    }
    let mut g = c.benchmark_group("table2");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(1))
        .measurement_time(Duration::from_secs(1));
    g.bench_function("50 trials per cell, all cores", |b| {
        b.iter(|| table2(black_box(&params)).unwrap())
    });
    g.finish();
}

criterion_group!(benches, one_replay, full_table2);
criterion_main!(benches);
