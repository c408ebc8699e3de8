//! The planning pipeline (DESIGN §1): outline → boundary cloud → convexify → pivots → C/CC
//! space → search → Algorithm 1 → plan, each stage reported to a [`Recorder`].
//!
//! [`plan`] returns a [`PlanReport`] holding every intermediate value, so the viewer, the JSON
//! report and the recordings all show what the planner actually used. The parameters live in
//! [`crate::params`] and the result types in [`crate::outcome`]; both are re-exported here.

pub use crate::outcome::{Plan, PlanGeometry, PlanOutcome, PlanReport, PlannedFinger, Timing};
pub use crate::params::{ParamProblem, PlanError, PlanParams, MAX_FINGERS};

use crate::boundary::BoundaryCloud;
use crate::concave::{research, ConcaveReport, ConcaveSetup, HullFinger, Research};
use crate::convexify::{convexify, Convexified};
use crate::cspace::PairTable;
use crate::etplanning::{et_planning, et_planning_gated, EtError, EtParams, Selection};
use crate::hull::RoundedConvex;
use crate::input::{Outline, Shape};
use crate::kernel::{bbox_diagonal, Vec2};
use crate::margin::{evaluate_pivot_set, evaluate_positions};
use crate::pivots::{resample_pivots, Pivots};
use crate::recorder::Recorder;
use crate::search::exact::Exact;
use crate::search::exhaustive::Exhaustive;
use crate::search::ga::Ga;
use crate::search::{MinScatter, SetSearch, SolverKind};
use crate::tau::TauContext;
use crate::verify::{offset_margins, Pose, Verifier, VerifyParams};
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
    let map_err = |e| match e {
        EtError::Cancelled(c) => PlanError::Cancelled(c),
        EtError::Tau(t) => PlanError::InvalidParams(vec![ParamProblem::Tau(t)]),
    };
    let concave_target = !convexified.convex
        && params.concave.research
        && matches!(shape.outline(), Outline::Polygon { .. });
    if !concave_target {
        let (attempts, selection) =
            et_planning(&table, &et, &ctx, solver.as_mut(), rec).map_err(map_err)?;
        timing.search = ms(t);
        let outcome = match selection {
            Selection::Caged { chosen, attempt } => PlanOutcome::Caged(hull_plan(
                &table, &pivots, &attempts, &chosen, attempt, params,
            )),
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
            concave: None,
        };
        rec.outcome(&report);
        return Ok(report);
    }

    // Concave target (DESIGN §4): every hull plan is re-searched and certified on the true object.
    let dp_epsilon = match shape.outline() {
        Outline::Polygon { traced: true, .. } => params.convexify.traced_epsilon_px,
        _ => params.convexify.polygon_epsilon_rel * bbox_diagonal(&cloud.points),
    };
    let setup = ConcaveSetup::new(
        shape,
        &cloud,
        &convexified.hull.core,
        pivots.step,
        params.finger_radius,
        dp_epsilon,
        &params.concave,
    );
    let c = &params.concave;
    let bad = |e: crate::verify::VerifyError| {
        PlanError::InvalidParams(vec![ParamProblem::Concave(e.to_string())])
    };
    // One verifier for every re-search of the plan: its offsets are computed once.
    let mut verifier =
        Verifier::new(&setup.object, params.finger_radius, &c.verify).map_err(bad)?;
    let mut researches: Vec<(usize, Research)> = Vec::new();
    let mut research_ms = 0.0;
    let mut plan_verifications = 0usize;
    let mut plan_slices = 0usize;
    let (mut attempts, selection) = {
        let mut gate = |c: &MinScatter| -> Result<(), String> {
            let t = Instant::now();
            let hull: Vec<HullFinger> = c
                .fingers
                .iter()
                .map(|&i| {
                    let p = &pivots.list[i];
                    HullFinger {
                        pivot: i,
                        contact: p.contact,
                        normal: p.normal,
                        position: p.position,
                    }
                })
                .collect();
            let mut rctx = research::Context {
                cloud: &cloud,
                pockets: &setup.pockets,
                candidates: &setup.candidates,
                verifier: &mut verifier,
                tolerance: setup.tolerance,
                scatter: params.scatter,
                budget: params
                    .concave
                    .max_plan_verifications
                    .saturating_sub(plan_verifications),
                slice_budget: params
                    .concave
                    .max_research_slices
                    .min(params.concave.max_plan_slices.saturating_sub(plan_slices)),
            };
            let r = research(&mut rctx, &hull, &params.concave);
            plan_verifications += r.verifications;
            plan_slices += r.slices_built;
            let verdict = if r.certified {
                Ok(())
            } else {
                Err(r.note.clone().unwrap_or_default())
            };
            researches.push((c.fingers.len(), r));
            research_ms += ms(t);
            verdict
        };
        et_planning_gated(&table, &et, &ctx, solver.as_mut(), rec, &mut gate).map_err(map_err)?
    };
    timing.search = ms(t);

    // Algorithm 1 on the hull alone, as the convex pipeline reports it.
    let first_hull = attempts.iter().position(|a| a.chosen.is_some());
    let hull_attempts: Vec<_> = attempts[..first_hull.map_or(attempts.len(), |i| i + 1)]
        .iter()
        .map(|a| {
            let mut a = a.clone();
            a.accepted = a.chosen.is_some();
            a.note = None;
            a
        })
        .collect();
    let hull_outcome = match first_hull {
        Some(i) => {
            let chosen = attempts[i].chosen.clone().expect("hull plan");
            PlanOutcome::Caged(hull_plan(&table, &pivots, &attempts, &chosen, i, params))
        }
        None => match &selection {
            Selection::NoCage { best, reason } => PlanOutcome::NoCage {
                best: best.as_ref().map(|b| (b.fingers.clone(), b.margin)),
                reason: reason.clone(),
            },
            Selection::Caged { .. } => unreachable!("a caged selection has a hull plan"),
        },
    };
    let (plan_attempt, certified) = match &selection {
        Selection::Caged { attempt, .. } => (Some(*attempt), true),
        Selection::NoCage { .. } => (first_hull, false),
    };
    let mut margins = None;
    let mut margins_millis = 0.0;
    let outcome = match plan_attempt {
        None => hull_outcome.clone(),
        Some(i) => {
            attempts[i].accepted = true;
            let chosen = attempts[i].chosen.clone().expect("hull plan");
            let mut plan = hull_plan(&table, &pivots, &attempts, &chosen, i, params);
            let research = &researches
                .iter()
                .find(|(n, _)| *n == chosen.fingers.len())
                .expect("every hull plan was re-searched")
                .1;
            for (f, r) in plan.fingers.iter_mut().zip(&research.fingers) {
                f.position = r.position;
                f.contact = r.contact;
                f.normal = r.normal;
                f.researched = r.researched;
                f.on_object = r.on_object;
            }
            plan.scatter = research.scatter;
            if research.fingers.iter().any(|f| f.researched) {
                // `a_k` of the fingers as placed, as `PlanReport::geometry` draws their breaking
                // segments (the hull plan's stay in `hull_margin`, `plan.margin` is `b_hull`).
                let pos: Vec<Vec2> = plan.fingers.iter().map(|f| f.position).collect();
                let nor: Vec<Vec2> = plan.fingers.iter().map(|f| f.normal).collect();
                let placed = evaluate_positions(&difference_body, &pos, &nor, params.scatter);
                for (f, a) in plan.fingers.iter_mut().zip(placed.finger_margins) {
                    f.margin = a;
                }
            }
            if certified && params.concave.margins {
                let t = Instant::now();
                let pos: Vec<Vec2> = plan.fingers.iter().map(|f| f.position).collect();
                let nor: Vec<Vec2> = plan.fingers.iter().map(|f| f.normal).collect();
                // Bisect at the slicing that certified the set (finer when it took refinement).
                let m = research.slices.max(params.concave.verify.slices);
                let vp = VerifyParams {
                    slices: m,
                    max_slices: m.max(params.concave.verify.max_slices),
                    ..params.concave.verify.clone()
                };
                margins = offset_margins(
                    &setup.object,
                    &pos,
                    &nor,
                    params.finger_radius,
                    Pose::default(),
                    Some(plan.margin),
                    &vp,
                )
                .ok();
                margins_millis = ms(t);
            }
            PlanOutcome::Caged(plan)
        }
    };
    let b_hull = match &outcome {
        PlanOutcome::Caged(p) => Some(p.margin),
        PlanOutcome::NoCage { .. } => None,
    };
    let note = concave_note(&outcome, &researches, certified, plan_attempt.is_some());
    let concave = ConcaveReport {
        solidity: convexified.solidity,
        pockets: setup.pockets.clone(),
        candidates: setup.candidates.clone(),
        tolerance: setup.tolerance,
        researches,
        b_hull,
        certified: certified && plan_attempt.is_some(),
        margins,
        note,
        hull_attempts,
        hull_outcome,
        millis: research_ms,
        margins_millis,
    };
    drop(verifier);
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
        concave: Some(concave),
    };
    rec.outcome(&report);
    Ok(report)
}

/// The plan of hull set `chosen` from attempt `attempt`.
fn hull_plan(
    table: &PairTable,
    pivots: &Pivots,
    attempts: &[crate::etplanning::Attempt],
    chosen: &MinScatter,
    attempt: usize,
    params: &PlanParams,
) -> Plan {
    let evaluation = evaluate_pivot_set(table, &chosen.fingers, params.scatter);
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
                hull_margin: margin,
                researched: false,
                on_object: true,
            }
        })
        .collect();
    let a = &attempts[attempt];
    Plan {
        fingers,
        margin: chosen.margin,
        scatter: chosen.scatter,
        tau: a.threshold.map_or(0.0, |t| t.tau),
        global_max: a.global_max.unwrap_or(chosen.margin),
        attempt,
        evaluation,
    }
}

/// What the concave stage says about the plan, in words.
fn concave_note(
    outcome: &PlanOutcome,
    researches: &[(usize, Research)],
    certified: bool,
    planned: bool,
) -> String {
    let PlanOutcome::Caged(p) = outcome else {
        return "no hull plan to re-search".into();
    };
    let moved: Vec<String> = p
        .fingers
        .iter()
        .enumerate()
        .filter(|(_, f)| f.researched)
        .map(|(k, _)| k.to_string())
        .collect();
    if certified && planned {
        let tried: Vec<String> = researches
            .iter()
            .filter(|(_, r)| !r.certified)
            .map(|(n, _)| n.to_string())
            .collect();
        format!(
            "{} fingers certified caged on the true object{}{}",
            p.fingers.len(),
            if moved.is_empty() {
                ", none re-searched".to_string()
            } else {
                format!(", re-searched in pockets: {}", moved.join(", "))
            },
            if tried.is_empty() {
                String::new()
            } else {
                format!(" (no certified set with {} fingers)", tried.join(", "))
            }
        )
    } else {
        let why: Vec<String> = researches
            .iter()
            .map(|(n, r)| format!("{n} fingers: {}", r.note.clone().unwrap_or_default()))
            .collect();
        format!(
            "not certified on the true object; hull plan kept ({})",
            why.join("; ")
        )
    }
}
