//! The replay experiments: the paper's Table 2 (§6.1, DESIGN §7) and the abstract's resolution
//! claim (DESIGN §6).
//!
//! Table 2: each target is planned once (with the finger radius it is replayed with); for each ω
//! it is replayed in `trials` seeded disturbed trials (perception error and escape probes); a
//! cell passes when no trial escapes. Trial `i` uses the same seed at every ω of a target
//! (common random numbers), so the cells of a row differ only by ω.
//!
//! Resolution: for each resolution and trial the true object is rendered into a mask at a seeded
//! sub-pixel offset, traced, planned in pixels, and the plan (scaled back to the shape's units)
//! is replayed on the true outline. A trial succeeds when a cage was planned and the object did
//! not escape.

use super::render::rasterise;
use super::{
    parallel_map, replay_setup, trial_seed, FingerTarget, ReplayError, ReplayOutcome, ReplayParams,
    ReplayProblem, ReplaySetup,
};
use crate::input::mask::{shape_from_mask, MaskParams};
use crate::input::{builtin, Shape};
use crate::kernel::Vec2;
use crate::plan::{plan, PlanParams};
use crate::rng::Rng;
use std::path::Path;

/// The ω values of the paper's Table 2.
pub const TABLE2_OMEGAS: [f64; 5] = [1.0 / 2.0, 1.0 / 4.0, 1.0 / 6.0, 1.0 / 8.0, 1.0 / 10.0];

/// The paper's Table 2: target, its `b`, pass per ω of [`TABLE2_OMEGAS`].
pub const PAPER_TABLE2: [(&str, f64, [bool; 5]); 3] = [
    ("rectangle", 0.0155, [false, true, true, true, true]),
    ("cylinder", 0.0530, [false, true, true, true, true]),
    ("polygon", 0.0325, [false, false, false, true, true]),
];

/// Counts of outcomes over a set of trials.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tally {
    /// Trials run.
    pub trials: usize,
    /// Trials that escaped (failures).
    pub escaped: usize,
    /// Trials immobilised.
    pub immobilised: usize,
    /// Trials stalled (held loosely, not escaped).
    pub stalled: usize,
    /// Trials that could not be planned (resolution experiment only; failures).
    pub unplanned: usize,
}

impl Tally {
    fn add(&mut self, outcome: Option<&ReplayOutcome>) {
        self.trials += 1;
        match outcome {
            None => self.unplanned += 1,
            Some(ReplayOutcome::Escaped { .. }) => self.escaped += 1,
            Some(ReplayOutcome::Immobilised { .. }) => self.immobilised += 1,
            Some(ReplayOutcome::Stalled { .. }) => self.stalled += 1,
        }
    }

    /// Successful trials: planned and not escaped.
    pub fn successes(&self) -> usize {
        self.trials - self.escaped - self.unplanned
    }

    /// Fraction of successful trials (1 when there were none).
    pub fn success_rate(&self) -> f64 {
        if self.trials == 0 {
            1.0
        } else {
            self.successes() as f64 / self.trials as f64
        }
    }

    /// Whether every trial succeeded.
    pub fn pass(&self) -> bool {
        self.successes() == self.trials
    }
}

/// Parameters of the Table 2 experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct Table2Params {
    /// Trials per cell (default 50).
    pub trials: usize,
    /// ω values (default the paper's).
    pub omegas: Vec<f64>,
    /// Replay parameters; `omega` and `seed` are set per cell and trial. Default: the replay
    /// defaults with the [`super::PerceptionError::table2`] error bounds.
    pub replay: ReplayParams,
    /// Planner parameters; `finger_radius` is overridden by the replay's.
    pub plan: PlanParams,
    /// Master seed (default 0).
    pub seed: u64,
    /// Worker threads (default: all cores).
    pub threads: usize,
}

impl Default for Table2Params {
    fn default() -> Self {
        Self {
            trials: 50,
            omegas: TABLE2_OMEGAS.to_vec(),
            replay: ReplayParams {
                error: super::PerceptionError::table2(),
                ..ReplayParams::default()
            },
            plan: PlanParams::default(),
            seed: 0,
            threads: super::default_threads(),
        }
    }
}

/// One cell of Table 2.
#[derive(Clone, Debug, PartialEq)]
pub struct Table2Cell {
    /// ω.
    pub omega: f64,
    /// Outcomes of the trials.
    pub tally: Tally,
}

/// One row of Table 2.
#[derive(Clone, Debug, PartialEq)]
pub struct Table2Row {
    /// Target name.
    pub target: String,
    /// The plan's breaking margin `b` (m).
    pub margin: f64,
    /// Fingers planned.
    pub fingers: usize,
    /// Cells, in the order of [`Table2Params::omegas`].
    pub cells: Vec<Table2Cell>,
}

/// The three Table 2 targets (DESIGN §7), in the paper's row order.
pub fn table2_targets() -> Vec<Shape> {
    vec![
        builtin::rectangle(),
        builtin::cylinder(),
        builtin::polygon(),
    ]
}

/// Runs Table 2 on the paper's targets.
pub fn table2(params: &Table2Params) -> Result<Vec<Table2Row>, ReplayError> {
    table2_on(&table2_targets(), params)
}

/// Runs Table 2 on `targets`.
pub fn table2_on(targets: &[Shape], params: &Table2Params) -> Result<Vec<Table2Row>, ReplayError> {
    params.replay.validate()?;
    let plan_params = PlanParams {
        finger_radius: params.replay.finger_radius,
        ..params.plan.clone()
    };
    let mut setups = Vec::new();
    for shape in targets {
        let report = plan(shape, &plan_params).map_err(|e| ReplayError::Plan {
            shape: shape.name().to_string(),
            reason: e.to_string(),
        })?;
        setups.push(ReplaySetup::from_report(&report)?);
    }
    // One flat job list (target, ω, trial) so that both threads stay busy to the end.
    let (nt, nw, k) = (setups.len(), params.omegas.len(), params.trials);
    let outcomes = parallel_map(nt * nw * k, params.threads, |job| {
        let (t, rest) = (job / (nw * k), job % (nw * k));
        let (w, i) = (rest / k, rest % k);
        let target_seed = Rng::substream(params.seed, t as u64).next_u64();
        let p = ReplayParams {
            omega: params.omegas[w],
            seed: trial_seed(target_seed, i as u64),
            record_every: 0,
            ..params.replay.clone()
        };
        replay_setup(&setups[t], &p, &mut ()).map(|r| r.outcome)
    });
    let mut outcomes = outcomes.into_iter();
    let mut rows = Vec::new();
    for (shape, setup) in targets.iter().zip(&setups) {
        let mut cells = Vec::new();
        for &omega in &params.omegas {
            let mut tally = Tally::default();
            for _ in 0..k {
                let o = outcomes.next().expect("one outcome per job")?;
                tally.add(Some(&o));
            }
            cells.push(Table2Cell { omega, tally });
        }
        rows.push(Table2Row {
            target: shape.name().to_string(),
            margin: setup.margin,
            fingers: setup.fingers.len(),
            cells,
        });
    }
    Ok(rows)
}

/// Parameters of the resolution experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolutionParams {
    /// Resolutions, pixels per centimetre (default 0.5, 1, 2, 5, 10).
    pub px_per_cm: Vec<f64>,
    /// Trials per resolution (default 20), each at its own sub-pixel offset.
    pub trials: usize,
    /// Replay parameters (default: the replay defaults, ω = 1/8, probes, no extra perception
    /// error: the error is the rendering's). `seed` is set per trial.
    pub replay: ReplayParams,
    /// Planner parameters; `finger_radius` is set from the replay's, in pixels.
    pub plan: PlanParams,
    /// Whether a finger may close up to one pixel past its planned contact (default true: the
    /// contact is only known to within a pixel).
    pub overtravel_one_pixel: bool,
    /// Master seed (default 0).
    pub seed: u64,
    /// Worker threads (default: all cores).
    pub threads: usize,
}

impl Default for ResolutionParams {
    fn default() -> Self {
        Self {
            px_per_cm: vec![0.5, 1.0, 2.0, 5.0, 10.0],
            trials: 20,
            replay: ReplayParams::default(),
            plan: PlanParams::default(),
            overtravel_one_pixel: true,
            seed: 0,
            threads: super::default_threads(),
        }
    }
}

/// One row of the resolution experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolutionRow {
    /// Pixels per centimetre.
    pub px_per_cm: f64,
    /// Mean number of traced boundary points.
    pub boundary_points: f64,
    /// Mean planned margin, converted to shape units (over planned trials).
    pub mean_margin: f64,
    /// Outcomes.
    pub tally: Tally,
}

/// What one resolution trial produced: boundary points, margin (shape units), outcome.
type ResolutionTrial = (usize, Option<f64>, Option<ReplayOutcome>);

/// Runs the resolution experiment on `shape` (metric units).
pub fn resolution(
    shape: &Shape,
    params: &ResolutionParams,
) -> Result<Vec<ResolutionRow>, ReplayError> {
    params.replay.validate()?;
    let per_cm = shape.units().per_cm().ok_or_else(|| {
        ReplayError::Params(vec![ReplayProblem::NotMetric {
            shape: shape.name().to_string(),
            units: shape.units().to_string(),
        }])
    })?;
    let bad: Vec<ReplayProblem> = params
        .px_per_cm
        .iter()
        .filter(|r| !(r.is_finite() && **r > 0.0))
        .map(|&value| ReplayProblem::NotPositive {
            name: "px_per_cm",
            value,
        })
        .collect();
    if !bad.is_empty() {
        return Err(ReplayError::Params(bad));
    }
    let (nr, k) = (params.px_per_cm.len(), params.trials);
    let trials = parallel_map(nr * k, params.threads, |job| {
        let (ri, i) = (job / k, job % k);
        let px_per_unit = params.px_per_cm[ri] / per_cm;
        let seed = trial_seed(Rng::substream(params.seed, ri as u64).next_u64(), i as u64);
        resolution_trial(shape, px_per_unit, seed, params)
    });
    let mut rows = Vec::new();
    for (ri, &px_per_cm) in params.px_per_cm.iter().enumerate() {
        let mut tally = Tally::default();
        let (mut points, mut margin, mut planned) = (0usize, 0.0, 0usize);
        for trial in &trials[ri * k..(ri + 1) * k] {
            let (n, b, outcome) = trial.clone()?;
            points += n;
            if let Some(b) = b {
                margin += b;
                planned += 1;
            }
            tally.add(outcome.as_ref());
        }
        rows.push(ResolutionRow {
            px_per_cm,
            boundary_points: points as f64 / k.max(1) as f64,
            mean_margin: if planned > 0 {
                margin / planned as f64
            } else {
                0.0
            },
            tally,
        });
    }
    Ok(rows)
}

/// One resolution trial: render at a seeded offset, trace, plan in pixels, replay on the truth.
fn resolution_trial(
    shape: &Shape,
    px_per_unit: f64,
    seed: u64,
    params: &ResolutionParams,
) -> Result<ResolutionTrial, ReplayError> {
    let mut rng = Rng::new(seed);
    let offset = Vec2::new(rng.next_f64(), rng.next_f64());
    let Some((mask, raster)) = rasterise(shape, px_per_unit, offset, 2) else {
        return Err(ReplayError::Params(vec![ReplayProblem::ImageTooLarge {
            px_per_unit,
        }]));
    };
    let Ok(traced) = shape_from_mask(
        Path::new(shape.name()),
        shape.name(),
        &mask,
        &MaskParams {
            min_component_pixels: 1,
            ..MaskParams::default()
        },
    ) else {
        return Ok((0, None, None)); // nothing visible at this resolution: no plan
    };
    let points = traced.outer_polygon(0).len();
    let plan_params = PlanParams {
        finger_radius: params.replay.finger_radius * px_per_unit,
        ..params.plan.clone()
    };
    let Ok(report) = plan(&traced, &plan_params) else {
        return Ok((points, None, None));
    };
    let Some(p) = report.plan() else {
        return Ok((points, None, None));
    };
    let setup = ReplaySetup {
        shape: shape.clone(),
        fingers: p
            .fingers
            .iter()
            .map(|f| FingerTarget {
                contact: raster.to_shape(f.contact),
                normal: f.normal,
            })
            .collect(),
        margin: p.margin / px_per_unit,
    };
    let overtravel = if params.overtravel_one_pixel {
        1.0 / px_per_unit
    } else {
        params.replay.overtravel
    };
    let replay = ReplayParams {
        seed: rng.next_u64(),
        record_every: 0,
        overtravel,
        ..params.replay.clone()
    };
    let r = replay_setup(&setup, &replay, &mut ())?;
    Ok((points, Some(setup.margin), Some(r.outcome)))
}
