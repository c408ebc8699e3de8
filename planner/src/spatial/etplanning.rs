//! Algorithm 1 (etPlanning) for spatial targets (paper §4; DESIGN §3, §11) and the 3D plan.
//!
//! For `n = n_min … n_max` (within 4 … 6):
//! 1. `gmax_n = max b(F)` over certified `n`-sets (the search's max-margin question);
//! 2. `τ_n = max(α · gmax_n, τ_abs)` by the 2D [`TauRule`], with the hull's surface scale
//!    `π w̄` (the mean perimeter of its shadows, [`Polytope::surface_scale`]) in place of the
//!    hull perimeter (and of the boundary length for the paper preset);
//! 3. no set with `b > τ_n + MARGIN_REL_TOL · scale`: try `n + 1`;
//! 4. otherwise the plan is the least-scatter set among them.
//!
//! [`plan_spatial`] runs the whole pipeline: hull → pivots → problem (difference body, depth
//! caches) → Algorithm 1 → [`SpatialPlan`], a serialisable report holding every number a
//! reader needs to recompute the margins (hull planes, pivots, faces with their deepest points).

use super::ga::{SpatialGa, SpatialGaParams};
use super::margin::SpatialProblem;
use super::mesh::{MeshError, Solid};
use super::pivots::{sample_pivots, PivotParams};
use super::polytope::Polytope;
pub use super::report::{
    Attempt3, Finger3, HullInfo, ObjectInfo, SpatialPlan, SpatialResult, Timing3,
};
use super::search::{Exhaustive, SpatialSearch, SpatialSolver};
use crate::etplanning::{Attempt, NoCageReason, Selection};
use crate::kernel::MARGIN_REL_TOL;
use crate::recorder::Recorder;
use crate::search::MaxMargin;
use crate::tau::{TauContext, TauError, TauRule};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Smallest and largest finger counts in 3D (the paper's 4 to 6).
pub const SPATIAL_FINGERS: std::ops::RangeInclusive<usize> = 4..=6;

/// Pivot counts a 3D plan accepts.
pub const SPATIAL_PIVOTS: std::ops::RangeInclusive<usize> = 4..=20_000;

/// Every tunable of a 3D plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SpatialParams {
    /// Pivot rule (default 200 pivots).
    pub pivots: PivotParams,
    /// First finger count tried (default 4, the fewest that can cage in 3D).
    pub min_fingers: usize,
    /// Last finger count tried (default 6, the paper's upper bound).
    pub max_fingers: usize,
    /// Search (default `auto`: exhaustive up to 200,000 sets per finger count, GA beyond).
    pub solver: SpatialSolver,
    /// Seed of the pivot sampling and of the GA (default 0).
    pub seed: u64,
    /// Finger sphere radius `r ≥ 0`, in the mesh's units (default 0: point fingers).
    pub finger_radius: f64,
    /// The τ rule (default: the scale-free relative rule, on the surface scale `π w̄`).
    pub tau: TauRule,
    /// The GA (seeded by [`SpatialParams::seed`]: one seed per plan).
    pub ga: SpatialGaParams,
}

impl Default for SpatialParams {
    fn default() -> Self {
        Self {
            pivots: PivotParams::default(),
            min_fingers: 4,
            max_fingers: 6,
            solver: SpatialSolver::Auto,
            seed: 0,
            finger_radius: 0.0,
            tau: TauRule::default(),
            ga: SpatialGaParams::default(),
        }
    }
}

/// Why a 3D plan could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum SpatialPlanError {
    /// Parameters out of range (every problem listed).
    #[error("bad parameters: {}", .0.join("; "))]
    Params(Vec<String>),
    /// The τ rule cannot be applied.
    #[error(transparent)]
    Tau(#[from] TauError),
    /// The hull could not be built.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// The recorder asked the search to stop (the viewer's Esc).
    #[error("planning cancelled")]
    Cancelled,
}

impl SpatialParams {
    /// Every range problem (empty when the parameters are usable).
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        if !SPATIAL_PIVOTS.contains(&self.pivots.count) {
            out.push(format!(
                "pivot count {} must be between {} and {}",
                self.pivots.count,
                SPATIAL_PIVOTS.start(),
                SPATIAL_PIVOTS.end()
            ));
        }
        if self.pivots.candidates_per_pivot == 0 {
            out.push("candidates per pivot must be ≥ 1".into());
        }
        let (lo, hi) = (self.min_fingers, self.max_fingers);
        if !(SPATIAL_FINGERS.contains(&lo) && SPATIAL_FINGERS.contains(&hi) && lo <= hi) {
            out.push(format!(
                "finger counts {lo}..{hi} must satisfy 4 ≤ min ≤ max ≤ 6"
            ));
        }
        if hi > self.pivots.count {
            out.push(format!("{hi} fingers need at least as many pivots"));
        }
        if !(self.finger_radius.is_finite() && self.finger_radius >= 0.0) {
            out.push(format!("finger radius {} must be ≥ 0", self.finger_radius));
        }
        out.extend(self.ga.problems());
        out
    }

    /// Checks everything before any work.
    pub fn validate(&self, solid: &Solid) -> Result<(), SpatialPlanError> {
        let p = self.problems();
        if !p.is_empty() {
            return Err(SpatialPlanError::Params(p));
        }
        self.tau.validate(solid.units())?;
        Ok(())
    }
}

/// The τ context of a polytope: its surface scale as both lengths.
pub fn tau_context(a: &Polytope, units: &crate::units::Units) -> TauContext {
    TauContext {
        boundary_length: a.surface_scale(),
        hull_perimeter: a.surface_scale(),
        units: units.clone(),
    }
}

/// Runs Algorithm 1 on `problem`; records every attempt. Stops with
/// [`SpatialPlanError::Cancelled`] once `rec` is cancelled (polled by the searches between
/// generations and every few thousand sets).
pub fn et_planning_spatial(
    problem: &SpatialProblem,
    params: &SpatialParams,
    ctx: &TauContext,
    rec: &mut dyn Recorder,
) -> Result<(Vec<Attempt3>, Selection), SpatialPlanError> {
    let tol = MARGIN_REL_TOL * problem.polytope().surface_scale();
    let mut ga = SpatialGa::new(params.ga.clone(), params.seed);
    let mut attempts = Vec::new();
    let mut best_overall: Option<(MaxMargin, f64)> = None;
    for n in params.min_fingers..=params.max_fingers {
        let start = Instant::now();
        let kind = params.solver.resolve(problem.pivots().len(), n);
        let solver: &mut dyn SpatialSearch = match kind {
            SpatialSolver::Ga => &mut ga,
            _ => &mut Exhaustive,
        };
        let max = solver.max_margin(problem, n, rec);
        if rec.cancelled() {
            return Err(SpatialPlanError::Cancelled);
        }
        let mut chosen = None;
        let mut threshold = None;
        if let Some(m) = &max {
            let t = params.tau.threshold(m.margin, ctx)?;
            if m.margin > t.tau + tol {
                chosen = solver.min_scatter(problem, n, t.tau + tol, rec);
                if rec.cancelled() {
                    return Err(SpatialPlanError::Cancelled);
                }
            }
            if best_overall
                .as_ref()
                .is_none_or(|(b, _)| m.margin > b.margin)
            {
                best_overall = Some((m.clone(), t.tau));
            }
            threshold = Some(t);
        }
        let millis = start.elapsed().as_secs_f64() * 1e3;
        rec.attempt(&Attempt {
            fingers: n,
            global_max: max.as_ref().map(|m| m.margin),
            best_set: max.as_ref().map(|m| m.fingers.clone()),
            threshold,
            accepted: chosen.is_some(),
            chosen: chosen.clone(),
            millis,
            note: None,
        });
        attempts.push(Attempt3 {
            fingers: n,
            solver: kind,
            global_max: max.as_ref().map(|m| m.margin),
            best_set: max.map(|m| m.fingers),
            tau: threshold.map(|t| t.tau),
            tau_abs: threshold.map(|t| t.tau_abs),
            accepted: chosen.is_some(),
            millis,
        });
        if let Some(chosen) = chosen {
            let attempt = attempts.len() - 1;
            return Ok((attempts, Selection::Caged { chosen, attempt }));
        }
    }
    let selection = match best_overall {
        None => Selection::NoCage {
            best: None,
            reason: NoCageReason::NoClosure,
        },
        Some((best, tau)) => Selection::NoCage {
            reason: NoCageReason::BelowThreshold {
                best_margin: best.margin,
                tau,
                fingers: best.fingers.len(),
            },
            best: Some(best),
        },
    };
    Ok((attempts, selection))
}

/// The plan's result for a chosen set.
fn result(problem: &SpatialProblem, set: &[usize], tau: f64) -> Option<SpatialResult> {
    let e = problem.evaluate(set);
    let fingers = set
        .iter()
        .map(|&i| {
            let p = problem.pivots()[i];
            Finger3 {
                pivot: i,
                position: p.position,
                contact: p.contact,
                normal: p.normal,
            }
        })
        .collect();
    Some(SpatialResult {
        fingers,
        margin: e.margin?,
        margin_pair: e.margin_pair,
        scatter: e.scatter,
        tau,
        faces: e.faces,
        edges: e.edges,
        winding: e.winding,
    })
}

/// Plans fingers around `solid` (its hull): DESIGN §11's pipeline and Algorithm 1.
pub fn plan_spatial(
    solid: &Solid,
    params: &SpatialParams,
    rec: &mut dyn Recorder,
) -> Result<SpatialPlan, SpatialPlanError> {
    plan_spatial_with_problem(solid, params, rec).map(|(plan, _)| plan)
}

/// [`plan_spatial`], also returning the problem it planned on (hull, pivots and the depth
/// caches), so that a caller can evaluate other finger sets of the same pivots, e.g. the
/// best set of each GA generation (the viewer does).
pub fn plan_spatial_with_problem(
    solid: &Solid,
    params: &SpatialParams,
    rec: &mut dyn Recorder,
) -> Result<(SpatialPlan, SpatialProblem), SpatialPlanError> {
    let start = Instant::now();
    params.validate(solid)?;
    let hulled = Polytope::of_solid(solid)?;
    let a = hulled.polytope;
    let r = params.finger_radius;
    let pivots = sample_pivots(&a, r, &params.pivots, params.seed);
    let problem = SpatialProblem::new(a, r, pivots);
    let prepared = start.elapsed().as_secs_f64() * 1e3;
    let ctx = tau_context(problem.polytope(), solid.units());
    let (attempts, selection) = et_planning_spatial(&problem, params, &ctx, rec)?;
    let (result, no_cage) = match selection {
        Selection::Caged { chosen, attempt } => {
            let tau = attempts[attempt].tau.unwrap_or(0.0);
            (result(&problem, &chosen.fingers, tau), None)
        }
        Selection::NoCage { reason, .. } => (None, Some(reason)),
    };
    let a = problem.polytope();
    let total = start.elapsed().as_secs_f64() * 1e3;
    let plan = SpatialPlan {
        object: ObjectInfo {
            name: solid.name().to_string(),
            units: solid.units().to_string(),
            source: solid.source().clone(),
            convex: hulled.convex,
            solidity: hulled.solidity,
            planned_on_hull: !hulled.convex,
        },
        params: params.clone(),
        hull: HullInfo {
            vertices: a.vertices().to_vec(),
            faces: a.triangles().to_vec(),
            planes: a.facets().to_vec(),
            finger_radius: r,
            centre: a.centre(),
            inradius: a.inradius(),
            surface_scale: a.surface_scale(),
        },
        pivots: problem.pivots().to_vec(),
        attempts,
        result,
        no_cage,
        timing_ms: Timing3 {
            prepare: prepared,
            search: total - prepared,
            total,
        },
    };
    rec.spatial_plan(solid, &plan);
    Ok((plan, problem))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::etplanning::AttemptObserver;
    use crate::search::ga::GenerationReport;
    use crate::search::SearchObserver;

    /// Cancels after `after` generation reports.
    struct CancelAfter {
        after: usize,
        seen: usize,
    }
    impl SearchObserver for CancelAfter {
        fn generation(&mut self, _: &GenerationReport) {
            self.seen += 1;
        }
        fn cancelled(&self) -> bool {
            self.seen >= self.after
        }
    }
    impl AttemptObserver for CancelAfter {}
    impl Recorder for CancelAfter {}

    /// The viewer's Esc: a cancelled recorder stops the GA between generations and the
    /// exhaustive search within a few thousand sets (here `C(300, 6)` ≈ 10¹³ sets, which would
    /// not finish), and the plan is the typed `Cancelled` error.
    #[test]
    fn a_cancelled_recorder_stops_the_ga_and_the_exhaustive_search() {
        let cube = Solid::cuboid(1.0, 1.0, 1.0).unwrap();
        let mut ga = SpatialParams {
            solver: SpatialSolver::Ga,
            ..SpatialParams::default()
        };
        ga.ga.generations = 1_000_000;
        ga.ga.stagnation = 1_000_000;
        let mut rec = CancelAfter { after: 5, seen: 0 };
        let err = plan_spatial(&cube, &ga, &mut rec).unwrap_err();
        assert!(matches!(err, SpatialPlanError::Cancelled), "{err}");
        assert_eq!(
            rec.seen, 5,
            "stopped at the first poll after the fifth generation"
        );
        let exhaustive = SpatialParams {
            pivots: PivotParams {
                count: 300,
                ..PivotParams::default()
            },
            min_fingers: 6,
            solver: SpatialSolver::Exhaustive,
            ..SpatialParams::default()
        };
        let mut rec = CancelAfter { after: 0, seen: 0 };
        let err = plan_spatial(&cube, &exhaustive, &mut rec).unwrap_err();
        assert_eq!(err.to_string(), "planning cancelled");
    }
}
