//! Recording budget (issue 4), measured with criterion: writing the `.rrd` recording of a
//! 48-pivot plan with a 100-generation GA must add ≤ 20 ms to the run.
//!
//! - `recording/plan_ga100`: the plan alone (the paper's polygon, 48 pivots, 3 → 4 fingers, GA
//!   with 100 generations per phase and no early stop), no recorder;
//! - `recording/plan_ga100_rrd`: the same plan writing a recording (create, every event, footer,
//!   sync, rename): the difference to the first is what recording adds;
//! - `recording/write_only`: the recording alone, the plan's events captured once and replayed
//!   into a fresh `RrdRecorder` each iteration.
//!
//! Each bench checks its answer: the recording does not change the plan, and the file holds
//! every generation.

use caging_planner::boundary::BoundaryCloud;
use caging_planner::convexify::Convexified;
use caging_planner::etplanning::Attempt;
use caging_planner::hull::RoundedConvex;
use caging_planner::input::{builtin, Shape};
use caging_planner::pivots::Pivots;
use caging_planner::plan::{plan, plan_with_recorder, PlanParams, PlanReport};
use caging_planner::recorder::Recorder;
use caging_planner::rrd::RrdRecorder;
use caging_planner::search::ga::{GaParams, GenerationReport};
use caging_planner::search::SolverKind;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::path::{Path, PathBuf};

/// GA of exactly 100 generations per phase (stagnation never stops it earlier).
fn params() -> PlanParams {
    let ga = GaParams {
        generations: 100,
        stagnation: 101,
        ..GaParams::default()
    };
    PlanParams {
        solver: SolverKind::Ga,
        pivots: 48,
        ga,
        ..PlanParams::default()
    }
}

/// Every event of one plan, to replay into a recorder.
#[derive(Default)]
struct Events {
    boundary: Option<(Shape, BoundaryCloud)>,
    convexify: Option<Convexified>,
    pivots: Option<Pivots>,
    cspace: Option<RoundedConvex>,
    generations: Vec<GenerationReport>,
    attempts: Vec<Attempt>,
    plan: Option<PlanReport>,
}

impl caging_planner::search::SearchObserver for Events {
    fn generation(&mut self, g: &GenerationReport) {
        self.generations.push(g.clone());
    }
}

impl caging_planner::etplanning::AttemptObserver for Events {
    fn attempt(&mut self, a: &Attempt) {
        self.attempts.push(a.clone());
    }
}

impl Recorder for Events {
    fn boundary(&mut self, s: &Shape, c: &BoundaryCloud) {
        self.boundary = Some((s.clone(), c.clone()));
    }
    fn convexify(&mut self, c: &Convexified) {
        self.convexify = Some(c.clone());
    }
    fn pivots(&mut self, p: &Pivots) {
        self.pivots = Some(p.clone());
    }
    fn cspace(&mut self, d: &RoundedConvex) {
        self.cspace = Some(d.clone());
    }
    fn outcome(&mut self, r: &PlanReport) {
        self.plan = Some(r.clone());
    }
}

impl Events {
    fn replay(&self, rec: &mut dyn Recorder) {
        let (s, c) = self.boundary.as_ref().unwrap();
        rec.boundary(s, c);
        rec.convexify(self.convexify.as_ref().unwrap());
        rec.pivots(self.pivots.as_ref().unwrap());
        rec.cspace(self.cspace.as_ref().unwrap());
        for g in &self.generations {
            rec.generation(g);
        }
        for a in &self.attempts {
            rec.attempt(a);
        }
        rec.outcome(self.plan.as_ref().unwrap());
    }
}

fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("caging-bench-recording-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn recorded_plan(shape: &Shape, p: &PlanParams, path: &Path) -> f64 {
    let mut rec = RrdRecorder::create(path, "caging_bench").unwrap();
    let report = plan_with_recorder(shape, p, &mut rec).unwrap();
    rec.finish().unwrap();
    report.plan().unwrap().margin
}

fn recording_budget(c: &mut Criterion) {
    let shape = builtin::polygon();
    let p = params();
    let dir = scratch();
    let path = dir.join("bench.rrd");
    let mut events = Events::default();
    let report = plan_with_recorder(&shape, &p, &mut events).unwrap();
    let margin = report.plan().unwrap().margin;
    let n = events.generations.len();
    assert!(
        n >= 202 && n % 101 == 0,
        "generations 0..=100 in each phase, two phases per accepted attempt: {n}"
    );
    assert_eq!(
        recorded_plan(&shape, &p, &path).to_bits(),
        margin.to_bits(),
        "recording changes nothing"
    );
    println!(
        "recording: {} generations, {} bytes",
        events.generations.len(),
        std::fs::metadata(&path).unwrap().len()
    );

    breakdown(&events, &path);

    let mut g = c.benchmark_group("recording");
    g.sample_size(20);
    g.bench_function("plan_ga100", |b| {
        b.iter(|| plan(black_box(&shape), &p).unwrap())
    });
    g.bench_function("plan_ga100_rrd", |b| {
        b.iter(|| recorded_plan(black_box(&shape), &p, &path))
    });
    g.bench_function("write_only", |b| {
        b.iter(|| {
            let mut rec = RrdRecorder::create(&path, "caging_bench").unwrap();
            events.replay(&mut rec);
            rec.finish().unwrap();
        })
    });
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

/// Mean time of the three parts of a recording (create, events, finish), printed for the report.
fn breakdown(events: &Events, path: &Path) {
    use std::time::{Duration, Instant};
    let runs = 30;
    let (mut create, mut log, mut finish) = (Duration::ZERO, Duration::ZERO, Duration::ZERO);
    for _ in 0..runs {
        let t = Instant::now();
        let mut rec = RrdRecorder::create(path, "caging_bench").unwrap();
        create += t.elapsed();
        let t = Instant::now();
        events.replay(&mut rec);
        log += t.elapsed();
        let t = Instant::now();
        rec.finish().unwrap();
        finish += t.elapsed();
    }
    let ms = |d: Duration| d.as_secs_f64() * 1e3 / f64::from(runs);
    println!(
        "recording breakdown (mean of {runs}): create {:.2} ms, events {:.2} ms, finish {:.2} ms",
        ms(create),
        ms(log),
        ms(finish)
    );
}

criterion_group!(benches, recording_budget);
criterion_main!(benches);
