//! The planning pipeline (DESIGN §1): outline → boundary cloud → convexify → pivots → C/CC
//! space → search → Algorithm 1 → plan, each stage reported to a [`Recorder`].
//!
//! [`plan`] returns a [`PlanReport`] holding every intermediate value, so the viewer, the JSON
//! report and the recordings all show what the planner actually used.

use crate::boundary::{BoundaryCloud, BoundaryParams};
use crate::convexify::{douglas_peucker_ring, ConvexifyParams};
use crate::cspace::{cc_intersection, PairTable};
use crate::etplanning::{et_planning, Attempt, EtParams, NoCageReason, Selection};
use crate::hull::{convex_hull, RoundedConvex};
use crate::input::{Outline, Shape};
use crate::kernel::Vec2;
use crate::margin::{
    breaking_segments, evaluate_pivot_set, evaluate_positions, ScatterKind, SetEvaluation,
};
use crate::pivots::{resample_pivots, Pivots};
use crate::record::Recorder;
use crate::search::exact::Exact;
use crate::search::exhaustive::Exhaustive;
use crate::search::ga::{Ga, GaParams};
use crate::search::{SetSearch, SolverKind};
use crate::tau::{TauContext, TauError, TauRule};
use std::time::Instant;

/// Every tunable of one plan, with the defaults of DESIGN §2–3.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanParams {
    /// Pivot count `N` (default 48, the paper's).
    pub pivots: usize,
    /// First finger count tried (default 3).
    pub min_fingers: usize,
    /// Last finger count tried (default 4, at most 6).
    pub max_fingers: usize,
    /// Search over finger sets (default `auto`: exact up to 1200 pivots, GA beyond).
    pub solver: SolverKind,
    /// Seed of every random choice (the GA).
    pub seed: u64,
    /// Finger radius `r ≥ 0` in shape units (default 0: point fingers).
    pub finger_radius: f64,
    /// The τ rule (default: scale-free relative rule).
    pub tau: TauRule,
    /// Scatter minimised among candidates (default: perimeter).
    pub scatter: ScatterKind,
    /// Boundary cloud and normals.
    pub boundary: BoundaryParams,
    /// Simplification and the convexity test.
    pub convexify: ConvexifyParams,
    /// Genetic algorithm (used by `--solver ga`).
    pub ga: GaParams,
}

impl Default for PlanParams {
    fn default() -> Self {
        Self {
            pivots: 48,
            min_fingers: 3,
            max_fingers: 4,
            solver: SolverKind::Auto,
            seed: 0,
            finger_radius: 0.0,
            tau: TauRule::default(),
            scatter: ScatterKind::Perimeter,
            boundary: BoundaryParams::default(),
            convexify: ConvexifyParams::default(),
            ga: GaParams::default(),
        }
    }
}

/// Largest finger count the planner accepts.
pub const MAX_FINGERS: usize = 6;

/// Why a plan could not be computed (the input was valid; the parameters were not).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// A parameter is out of range.
    #[error("bad parameter: {0}")]
    Params(String),
    /// The τ rule cannot be applied to this shape.
    #[error(transparent)]
    Tau(#[from] TauError),
}

impl PlanParams {
    /// Checks ranges before any work.
    pub fn validate(&self, shape: &Shape) -> Result<(), PlanError> {
        let bad = |m: String| Err(PlanError::Params(m));
        if self.pivots < 3 || self.pivots > 20_000 {
            return bad(format!(
                "--pivots {} must be between 3 and 20000",
                self.pivots
            ));
        }
        if self.min_fingers < 3
            || self.max_fingers > MAX_FINGERS
            || self.min_fingers > self.max_fingers
        {
            return bad(format!(
                "finger counts {}..{} must satisfy 3 ≤ min ≤ max ≤ {MAX_FINGERS}",
                self.min_fingers, self.max_fingers
            ));
        }
        if self.max_fingers > self.pivots {
            return bad(format!(
                "{} fingers need at least as many pivots",
                self.max_fingers
            ));
        }
        if !(self.finger_radius.is_finite() && self.finger_radius >= 0.0) {
            return bad(format!(
                "--finger-radius {} must be ≥ 0",
                self.finger_radius
            ));
        }
        if self.boundary.k1 == 0 || self.boundary.k1 >= self.boundary.k2 {
            return bad(format!(
                "K-curvature offsets need 0 < k1 < k2 (got {} and {})",
                self.boundary.k1, self.boundary.k2
            ));
        }
        self.ga.validate().map_err(PlanError::Params)?;
        self.tau.validate(shape.units())?;
        Ok(())
    }
}

/// The convexification stage's result.
#[derive(Clone, Debug, PartialEq)]
pub struct Convexified {
    /// The simplified boundary (Douglas–Peucker), CCW.
    pub simplified: Vec<Vec2>,
    /// The planning body: the hull of the simplified boundary (a disc for circles).
    pub hull: RoundedConvex,
    /// Object area / hull area.
    pub solidity: f64,
    /// Whether the target counts as convex (`solidity ≥ min_solidity`).
    pub convex: bool,
}

/// One planned finger.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedFinger {
    /// Index into the pivots.
    pub pivot: usize,
    /// Finger centre at contact.
    pub position: Vec2,
    /// Contact point on the object.
    pub contact: Vec2,
    /// Outward normal at the contact.
    pub normal: Vec2,
    /// Finger margin `a_k`.
    pub margin: f64,
}

/// A cage: the chosen fingers and their numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Fingers in CCW order.
    pub fingers: Vec<PlannedFinger>,
    /// Breaking margin `b` (the tolerance).
    pub margin: f64,
    /// Scatter of the finger set.
    pub scatter: f64,
    /// Threshold `τ` of the accepted attempt.
    pub tau: f64,
    /// `gmax` of the accepted attempt.
    pub global_max: f64,
    /// Index of the accepted attempt.
    pub attempt: usize,
    /// Full evaluation (pair slacks, limiting pair).
    pub evaluation: SetEvaluation,
}

/// Outcome of planning.
#[derive(Clone, Debug, PartialEq)]
pub enum PlanOutcome {
    /// A cage was found.
    Caged(Plan),
    /// No cage: the best attempt (pivot indices and margin) and why.
    NoCage {
        /// The best set over all attempts.
        best: Option<(Vec<usize>, f64)>,
        /// Why no set passed.
        reason: NoCageReason,
    },
}

/// Time spent per stage, milliseconds.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Timing {
    /// Boundary cloud.
    pub boundary: f64,
    /// Convexify.
    pub convexify: f64,
    /// Pivots.
    pub pivots: f64,
    /// Difference body and pair table.
    pub cspace: f64,
    /// Algorithm 1 with its searches.
    pub search: f64,
    /// Whole pipeline.
    pub total: f64,
}

/// Everything one plan computed.
#[derive(Clone, Debug)]
pub struct PlanReport {
    /// The input shape.
    pub shape: Shape,
    /// Parameters used.
    pub params: PlanParams,
    /// The solver that ran (`auto` resolved).
    pub solver: SolverKind,
    /// Boundary cloud.
    pub cloud: BoundaryCloud,
    /// Convexification.
    pub convexified: Convexified,
    /// Pivots.
    pub pivots: Pivots,
    /// The difference body the margins are measured in: `hull ⊕ −hull ⊕ B(2r)`.
    pub difference_body: RoundedConvex,
    /// Pair table.
    pub table: PairTable,
    /// Algorithm 1's attempts.
    pub attempts: Vec<Attempt>,
    /// The result.
    pub outcome: PlanOutcome,
    /// Timings.
    pub timing: Timing,
}

impl PlanReport {
    /// The plan, when caged.
    pub fn plan(&self) -> Option<&Plan> {
        match &self.outcome {
            PlanOutcome::Caged(p) => Some(p),
            PlanOutcome::NoCage { .. } => None,
        }
    }

    /// Drawing geometry of the plan (CC regions, breaking segments), when caged.
    pub fn geometry(&self) -> Option<PlanGeometry> {
        self.plan().map(|p| {
            let pos: Vec<Vec2> = p.fingers.iter().map(|f| f.position).collect();
            let nor: Vec<Vec2> = p.fingers.iter().map(|f| f.normal).collect();
            PlanGeometry::new(
                &self.difference_body,
                &pos,
                &nor,
                self.pivots.finger_radius,
                self.params.scatter,
            )
        })
    }
}

/// What to draw for a finger configuration: CC regions, breaking segments, margins.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanGeometry {
    /// Finger centres, CCW.
    pub fingers: Vec<Vec2>,
    /// Finger normals.
    pub normals: Vec<Vec2>,
    /// Finger radius.
    pub finger_radius: f64,
    /// For finger `k`: `CC(p_{k−1}) ∩ CC(p_{k+1})` (empty when they do not meet).
    pub cc: Vec<Vec<Vec2>>,
    /// For finger `k`: its breaking segment.
    pub segments: Vec<(Vec2, Vec2)>,
    /// Margins, closure and scatter.
    pub evaluation: SetEvaluation,
}

impl PlanGeometry {
    /// Geometry of fingers at `positions` (CCW) with `normals`, against difference body `d`.
    pub fn new(
        d: &RoundedConvex,
        positions: &[Vec2],
        normals: &[Vec2],
        finger_radius: f64,
        kind: ScatterKind,
    ) -> Self {
        let n = positions.len();
        let err = 1e-3 * d.perimeter().max(f64::MIN_POSITIVE);
        let cc = (0..n)
            .map(|k| cc_intersection(d, positions[(k + n - 1) % n], positions[(k + 1) % n], err))
            .collect();
        Self {
            fingers: positions.to_vec(),
            normals: normals.to_vec(),
            finger_radius,
            cc,
            segments: breaking_segments(d, positions),
            evaluation: evaluate_positions(d, positions, normals, kind),
        }
    }
}

/// Plans `shape` with `params`, reporting nothing.
pub fn plan(shape: &Shape, params: &PlanParams) -> Result<PlanReport, PlanError> {
    plan_with_recorder(shape, params, &mut ())
}

/// Convexifies the boundary: simplification, hull and solidity.
pub fn convexify(shape: &Shape, cloud: &BoundaryCloud, params: &ConvexifyParams) -> Convexified {
    match shape.outline() {
        Outline::Circle { center, radius } => Convexified {
            simplified: cloud.points.clone(),
            hull: RoundedConvex::disc(*center, *radius),
            solidity: 1.0,
            convex: true,
        },
        Outline::Polygon { traced, .. } => {
            let eps = if *traced {
                params.traced_epsilon_px
            } else {
                params.polygon_epsilon_rel * bbox_diagonal(&cloud.points)
            };
            let simplified = douglas_peucker_ring(&cloud.points, eps);
            let core = convex_hull(&simplified);
            let hull_area = crate::kernel::signed_area(&core);
            let solidity = (shape.area() / hull_area).min(1.0);
            Convexified {
                simplified,
                hull: RoundedConvex::polygon(core),
                solidity,
                convex: solidity >= params.min_solidity,
            }
        }
    }
}

fn bbox_diagonal(points: &[Vec2]) -> f64 {
    let (mut lo, mut hi) = (points[0], points[0]);
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    (hi - lo).norm()
}


/// A solver instance for `kind` (resolved for `pivots`).
pub fn make_solver(kind: SolverKind, pivots: usize, params: &PlanParams) -> Box<dyn SetSearch> {
    match kind.resolve(pivots) {
        SolverKind::Exhaustive => Box::new(Exhaustive),
        SolverKind::Exact | SolverKind::Auto => Box::new(Exact),
        SolverKind::Ga => Box::new(Ga::new(GaParams {
            seed: params.seed,
            ..params.ga.clone()
        })),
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
    let (attempts, selection) = et_planning(&table, &et, &ctx, solver.as_mut(), rec)?;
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
