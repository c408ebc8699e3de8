//! Concave budget (issue 10), measured, never asserted on time: a concave plan with the pocket
//! re-search and its certification on the true object at 48 pivots ≤ 100 ms (offset margins
//! `d_t`, `d*` measured separately: they bisect with tens of verdicts). Each bench checks first
//! that the plan is certified.
//!
//! `cargo bench -p caging-planner --bench concave -- --warm-up-time 1 --measurement-time 3`

use caging_planner::input::load_shape;
use caging_planner::plan::{plan, PlanParams};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::path::Path;

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for name in [
        "concave/hammer-2",
        "concave/fork-2",
        "concave/dejavu_E",
        "shapes/fa_cog",
    ] {
        let shape = load_shape(&root.join(format!("assets/{name}.json"))).expect("asset");
        let mut params = PlanParams::default();
        params.concave.margins = false;
        let r = plan(&shape, &params).expect("plan");
        assert!(
            r.concave.as_ref().is_some_and(|c| c.certified),
            "{name}: certified"
        );
        c.bench_function(
            &format!("concave plan + certification, 48 pivots: {name}"),
            |b| b.iter(|| plan(black_box(&shape), black_box(&params)).expect("plan")),
        );
        let with = PlanParams::default();
        c.bench_function(&format!("concave plan + d_t + d*: {name}"), |b| {
            b.iter(|| plan(black_box(&shape), black_box(&with)).expect("plan"))
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
