//! The planning pipeline (DESIGN §1): outline → boundary cloud → convexify → pivots → C/CC
//! space → search → Algorithm 1 → plan, each stage reported to a [`Recorder`].
//!
//! [`plan`] returns a [`PlanReport`] holding every intermediate value, so the viewer, the JSON
//! report and the recordings all show what the planner actually used. The parameters live in
//! [`crate::params`] and the result types in [`crate::outcome`]; both are re-exported here.

pub use crate::outcome::{Plan, PlanGeometry, PlanOutcome, PlanReport, PlannedFinger, Timing};
pub use crate::params::{ParamProblem, PlanError, PlanParams, MAX_FINGERS};

use crate::boundary::BoundaryCloud;
use crate::convexify::{convexify, Convexified};
use crate::cspace::PairTable;
use crate::etplanning::{et_planning, EtError, EtParams, Selection};
use crate::hull::RoundedConvex;
use crate::input::Shape;
use crate::margin::evaluate_pivot_set;
use crate::pivots::{resample_pivots, Pivots};
use crate::recorder::Recorder;
use crate::search::exact::Exact;
use crate::search::exhaustive::Exhaustive;
use crate::search::ga::Ga;
use crate::search::{SetSearch, SolverKind};
use crate::tau::TauContext;
use std::time::Instant;

/// Plans `shape` with `params`, reporting nothing.
pub fn plan(shape: &Shape, params: &PlanParams) -> Result<PlanReport, PlanError> {
    plan_with_recorder(shape, params, &mut ())
}

/// A solver instance for `kind` (resolved for `pivots`).
pub fn make_solver(kind: SolverKind, pivots: usize, params: &PlanParams) -> Box<dyn SetSearch> {
    match kind.resolve(pivots) {
        SolverKind::Exhaustive => Box::new(Exhaustive),
        SolverKind::Exact | SolverKind::Auto => Box::new(Exact),
        SolverKind::Ga => Box::new(Ga::new(params.ga.clone(), params.seed)),
    }
}

/// The stages before the search: boundary cloud, convexification, pivots, difference body and
/// pair table, each reported to `rec` and timed into `timing`.
#[derive(Clone, Debug)]
pub struct Prepared {
    /// Boundary cloud.
    pub cloud: BoundaryCloud,
    /// Convexification.
    pub convexified: Convexified,
    /// Pivots on the hull.
    pub pivots: Pivots,
    /// `hull ⊕ −hull ⊕ B(2r)`.
    pub difference_body: RoundedConvex,
    /// Pair table.
    pub table: PairTable,
}

impl Prepared {
    /// Algorithm 1's parameters for `params`.
    pub fn et_params(params: &PlanParams) -> EtParams {
        EtParams {
            min_fingers: params.min_fingers,
            max_fingers: params.max_fingers,
            tau: params.tau.clone(),
            scatter: params.scatter,
        }
    }

    /// What the τ rule needs to know about this object.
    pub fn tau_context(&self, shape: &Shape) -> TauContext {
        TauContext {
            boundary_length: self.cloud.length(),
            hull_perimeter: self.convexified.hull.perimeter(),
            units: shape.units().clone(),
        }
    }
}

/// Runs the stages before the search (parameters must be validated).
pub fn prepare(
    shape: &Shape,
    params: &PlanParams,
    rec: &mut dyn Recorder,
    timing: &mut Timing,
) -> Prepared {
    let ms = |t: Instant| t.elapsed().as_secs_f64() * 1e3;
    let t = Instant::now();
    let cloud = BoundaryCloud::of_shape(shape, &params.boundary);
    timing.boundary = ms(t);
    rec.boundary(shape, &cloud);

    let t = Instant::now();
    let convexified = convexify(shape, &cloud, &params.convexify);
    timing.convexify = ms(t);
    rec.convexify(&convexified);

    let t = Instant::now();
    let hull = &convexified.hull;
    let pivots = resample_pivots(
        hull,
        shape.first_vertex(),
        params.pivots,
        params.finger_radius,
    );
    timing.pivots = ms(t);
    rec.pivots(&pivots);

    let t = Instant::now();
    let difference_body = hull.difference_body().grown(2.0 * params.finger_radius);
    let table = PairTable::new(&difference_body, &pivots, hull.perimeter());
    timing.cspace = ms(t);
    rec.cspace(&difference_body);
    Prepared {
        cloud,
        convexified,
        pivots,
        difference_body,
        table,
    }
}

/// Plans `shape` with `params`, reporting every stage to `rec`.
pub fn plan_with_recorder(
    shape: &Shape,
    params: &PlanParams,
    rec: &mut dyn Recorder,
) -> Result<PlanReport, PlanError> {
    params.validate(shape)?;
    let t0 = Instant::now();
    let ms = |t: Instant| t.elapsed().as_secs_f64() * 1e3;
    let mut timing = Timing::default();
    let prep = prepare(shape, params, rec, &mut timing);
    let ctx = prep.tau_context(shape);
    let Prepared {
        cloud,
        convexified,
        pivots,
        difference_body,
        table,
    } = prep;

    let t = Instant::now();
    let solver_kind = params.solver.resolve(params.pivots);
    let mut solver = make_solver(solver_kind, params.pivots, params);
    let et = Prepared::et_params(params);
    let (attempts, selection) =
        et_planning(&table, &et, &ctx, solver.as_mut(), rec).map_err(|e| match e {
            EtError::Cancelled(c) => PlanError::Cancelled(c),
            EtError::Tau(t) => PlanError::InvalidParams(vec![ParamProblem::Tau(t)]),
        })?;
    timing.search = ms(t);

    let outcome = match selection {
        Selection::Caged { chosen, attempt } => {
            let evaluation = evaluate_pivot_set(&table, &chosen.fingers, params.scatter);
            let fingers = chosen
                .fingers
                .iter()
                .zip(&evaluation.finger_margins)
                .map(|(&i, &margin)| {
                    let p = &pivots.list[i];
                    PlannedFinger {
                        pivot: i,
                        position: p.position,
                        contact: p.contact,
                        normal: p.normal,
                        margin,
                    }
                })
                .collect();
            let a = &attempts[attempt];
            PlanOutcome::Caged(Plan {
                fingers,
                margin: chosen.margin,
                scatter: chosen.scatter,
                tau: a.threshold.map_or(0.0, |t| t.tau),
                global_max: a.global_max.unwrap_or(chosen.margin),
                attempt,
                evaluation,
            })
        }
        Selection::NoCage { best, reason } => PlanOutcome::NoCage {
            best: best.map(|b| (b.fingers, b.margin)),
            reason,
        },
    };
    timing.total = ms(t0);
    let report = PlanReport {
        shape: shape.clone(),
        params: params.clone(),
        solver: solver_kind,
        cloud,
        convexified,
        pivots,
        difference_body,
        table,
        attempts,
        outcome,
        timing,
    };
    rec.outcome(&report);
    Ok(report)
}
