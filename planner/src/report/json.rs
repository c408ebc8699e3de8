//! The `caging.plan/1` JSON (DESIGN §9) as serde types: [`plan_json`] builds it from a
//! [`PlanReport`], and the same types read a plan file back (`caging verify --plan`), so the
//! schema is written down once.
//!
//! Self-consistency: `hull` and `hull_exact` describe the *planning body* — the object's hull
//! grown by the finger radius `r` (core and radius, the radius including `r`) — whose
//! difference body gave every margin: `e(i, j)` is the signed depth of `p_j − p_i` in
//! `hull_exact ⊕ −hull_exact`, finger positions are centres on its boundary. The object's own
//! hull is `object_hull`.

use crate::etplanning::Attempt;
use crate::hull::RoundedConvex;
use crate::kernel::{Vec2, DRAW_SAMPLING_REL_ERROR};
use crate::margin::ScatterKind;
use crate::plan::{PlanOutcome, PlanReport};
use crate::tau::TauRule;
use serde::{Deserialize, Serialize};

/// JSON schema name of [`plan_json`].
pub const PLAN_SCHEMA: &str = "caging.plan/1";

/// A point or vector as `[x, y]`.
pub type Xy = [f64; 2];

fn xy(v: Vec2) -> Xy {
    [v.x, v.y]
}

/// The whole `caging.plan/1` object.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanJson {
    /// Always [`PLAN_SCHEMA`].
    pub schema: String,
    /// The shape planned.
    pub shape: ShapeJson,
    /// The parameters that matter for reading the plan.
    pub params: ParamsJson,
    /// The planning body's boundary as a polygon (rounded parts sampled), CCW.
    pub hull: Vec<Xy>,
    /// The planning body exactly: a convex core grown by `radius` (including the finger radius).
    pub hull_exact: BodyJson,
    /// The object's own convex hull (before growing by the finger radius).
    pub object_hull: BodyJson,
    /// Pivots in CCW order.
    pub pivots: Vec<PivotJson>,
    /// Algorithm 1's attempts.
    pub attempts: Vec<AttemptJson>,
    /// The plan, or `null` when no cage was found.
    pub result: Option<ResultJson>,
    /// Why there is no cage (absent when there is one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub no_cage: Option<NoCageJson>,
    /// The concave stage (DESIGN §4): absent for convex targets.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub concave: Option<ConcaveJson>,
    /// Stage timings in milliseconds.
    pub timing_ms: TimingJson,
    /// The certified SE(2) verification (`caging plan --verify`), absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub verify: Option<super::verify::VerifyJson>,
}

/// `shape`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShapeJson {
    /// Name.
    pub name: String,
    /// Length unit.
    pub units: String,
    /// Whether the target counts as convex.
    pub convex: bool,
    /// Object area / hull area.
    pub solidity: f64,
    /// Points of the boundary cloud.
    pub boundary_points: usize,
    /// Length of the boundary cloud.
    pub boundary_length: f64,
}

/// `params`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParamsJson {
    /// Pivot count.
    pub pivots: usize,
    /// First finger count tried.
    pub min_fingers: usize,
    /// Last finger count tried.
    pub max_fingers: usize,
    /// The solver that ran (`auto` resolved).
    pub solver: String,
    /// Seed.
    pub seed: u64,
    /// Finger radius.
    pub finger_radius: f64,
    /// The τ rule.
    pub tau_rule: TauRule,
    /// The scatter minimised.
    pub scatter: ScatterKind,
}

/// A convex body: `core` (CCW) grown by `radius`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BodyJson {
    /// Core vertices, CCW (one vertex for a disc).
    pub core: Vec<Xy>,
    /// Radius the core is grown by.
    pub radius: f64,
}

impl BodyJson {
    fn of(b: &RoundedConvex) -> Self {
        Self {
            core: b.core.iter().copied().map(xy).collect(),
            radius: b.radius,
        }
    }

    /// The body as a [`RoundedConvex`].
    pub fn body(&self) -> RoundedConvex {
        RoundedConvex {
            core: self.core.iter().map(|p| Vec2::new(p[0], p[1])).collect(),
            radius: self.radius,
        }
    }
}

/// One pivot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PivotJson {
    /// Finger centre at contact.
    pub position: Xy,
    /// Outward unit normal.
    pub normal: Xy,
    /// Contact point on the object's hull.
    pub contact: Xy,
}

/// One attempt of Algorithm 1.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AttemptJson {
    /// Finger count.
    pub fingers: usize,
    /// `gmax_n` (`null` without closure).
    pub global_max: Option<f64>,
    /// A set attaining it.
    pub best_set: Option<Vec<usize>>,
    /// `τ_n`.
    pub tau: Option<f64>,
    /// The absolute part of `τ_n`.
    pub tau_abs: Option<f64>,
    /// `τ_n²` in px² (paper rule).
    pub tau_px2: Option<f64>,
    /// Whether the plan uses this finger count.
    pub accepted: bool,
    /// Why its hull plan was not accepted (concave targets), absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// Wall time, ms.
    pub ms: f64,
}

impl AttemptJson {
    fn of(a: &Attempt) -> Self {
        Self {
            fingers: a.fingers,
            global_max: a.global_max,
            best_set: a.best_set.clone(),
            tau: a.threshold.map(|t| t.tau),
            tau_abs: a.threshold.map(|t| t.tau_abs),
            tau_px2: a.threshold.and_then(|t| t.tau_px2),
            accepted: a.accepted,
            note: a.note.clone(),
            ms: a.millis,
        }
    }
}

/// One planned finger.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FingerJson {
    /// Index into `pivots`.
    pub pivot: usize,
    /// Finger centre.
    pub position: Xy,
    /// Contact point.
    pub contact: Xy,
    /// Outward normal.
    pub normal: Xy,
    /// Finger margin `a_k` of the finger as placed, in the hull's difference body (the length
    /// of its breaking segment). For a re-searched concave plan: at the moved fingers, the hull
    /// model's number, not a certified tolerance (that is `concave.d_t` / `concave.d_star`).
    pub margin: f64,
    /// Concave targets only: the hull plan's `a_k` at the pivot the finger started from
    /// (`result.margin` is `b_hull`, the least of these).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hull_margin: Option<f64>,
    /// Whether the concave re-search moved it into a pocket.
    #[serde(default)]
    pub researched: bool,
    /// Whether its contact lies on the true object.
    #[serde(default = "yes")]
    pub on_object: bool,
}

fn yes() -> bool {
    true
}

/// One pocket of a concave target.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PocketJson {
    /// The bridging hull edge, CCW.
    pub bridge: [Xy; 2],
    /// The stretch of true boundary under it, CCW from `bridge[0]` to `bridge[1]`.
    pub boundary: Vec<Xy>,
    /// Its largest distance from the bridge.
    pub depth: f64,
}

/// `concave`: the re-search and what was certified on the true object (DESIGN §4).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConcaveJson {
    /// Object area / hull area.
    pub solidity: f64,
    /// The pockets.
    pub pockets: Vec<PocketJson>,
    /// The hull plan's margin (`null` without a hull plan).
    pub b_hull: Option<f64>,
    /// Translational offset margin of the true object (`null` when not certified).
    pub d_t: Option<f64>,
    /// SE(2) offset margin of the true object (`null` when not certified).
    pub d_star: Option<f64>,
    /// Whether `result.fingers` are certified caged on the true object.
    pub certified: bool,
    /// Where each finger of `result` started on the hull, in order.
    pub hull_fingers: Vec<Xy>,
    /// What happened, in words.
    pub note: String,
    /// Re-search and certification time, ms.
    pub ms: f64,
}

/// `result`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ResultJson {
    /// Fingers, CCW.
    pub fingers: Vec<FingerJson>,
    /// Breaking margin `b`.
    pub margin: f64,
    /// Scatter.
    pub scatter: f64,
    /// `τ` of the accepted attempt.
    pub tau: f64,
    /// `gmax` of the accepted attempt.
    pub global_max: f64,
    /// Neighbour pair slacks (pair `k` joins finger `k` and `k + 1`).
    pub pair_slacks: Vec<f64>,
    /// The pair with the least slack.
    pub limiting_pair: usize,
}

/// `no_cage`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NoCageJson {
    /// Why, in words.
    pub reason: String,
    /// The best set over all attempts.
    pub best_set: Option<Vec<usize>>,
    /// Its margin.
    pub best_margin: Option<f64>,
}

/// `timing_ms`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimingJson {
    /// Whole pipeline.
    pub total: f64,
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
}

/// The `caging.plan/1` object of a report.
pub fn plan_json(r: &PlanReport) -> PlanJson {
    let body = r.convexified.hull.grown(r.params.finger_radius);
    let (result, no_cage) = match &r.outcome {
        PlanOutcome::Caged(p) => (
            Some(ResultJson {
                fingers: p
                    .fingers
                    .iter()
                    .map(|f| FingerJson {
                        pivot: f.pivot,
                        position: xy(f.position),
                        contact: xy(f.contact),
                        normal: xy(f.normal),
                        margin: f.margin,
                        hull_margin: r.concave.as_ref().map(|_| f.hull_margin),
                        researched: f.researched,
                        on_object: f.on_object,
                    })
                    .collect(),
                margin: p.margin,
                scatter: p.scatter,
                tau: p.tau,
                global_max: p.global_max,
                pair_slacks: p.evaluation.pair_slacks.clone(),
                limiting_pair: p.evaluation.limiting_pair,
            }),
            None,
        ),
        PlanOutcome::NoCage { best, reason } => (
            None,
            Some(NoCageJson {
                reason: reason.to_string(),
                best_set: best.as_ref().map(|b| b.0.clone()),
                best_margin: best.as_ref().map(|b| b.1),
            }),
        ),
    };
    let concave = r.concave.as_ref().map(|c| {
        let bracket = |f: fn(&crate::verify::OffsetMargins) -> Option<&crate::verify::Bracket>| {
            c.margins.as_ref().and_then(f).map(|b| b.caged)
        };
        ConcaveJson {
            solidity: c.solidity,
            pockets: c
                .pockets
                .iter()
                .map(|p| PocketJson {
                    bridge: [xy(p.bridge[0]), xy(p.bridge[1])],
                    boundary: p.boundary.iter().copied().map(xy).collect(),
                    depth: p.depth,
                })
                .collect(),
            b_hull: c.b_hull,
            d_t: bracket(|m| m.d_t.as_ref()),
            d_star: bracket(|m| m.d_star.as_ref()),
            certified: c.certified,
            hull_fingers: match &r.outcome {
                PlanOutcome::Caged(p) => p
                    .fingers
                    .iter()
                    .map(|f| xy(r.pivots.list[f.pivot].position))
                    .collect(),
                PlanOutcome::NoCage { .. } => Vec::new(),
            },
            note: c.note.clone(),
            ms: c.millis + c.margins_millis,
        }
    });
    let t = &r.timing;
    PlanJson {
        schema: PLAN_SCHEMA.into(),
        shape: ShapeJson {
            name: r.shape.name().into(),
            units: r.shape.units().to_string(),
            convex: r.convexified.convex,
            solidity: r.convexified.solidity,
            boundary_points: r.cloud.len(),
            boundary_length: r.cloud.length(),
        },
        params: ParamsJson {
            pivots: r.params.pivots,
            min_fingers: r.params.min_fingers,
            max_fingers: r.params.max_fingers,
            solver: r.solver.name().into(),
            seed: r.params.seed,
            finger_radius: r.params.finger_radius,
            tau_rule: r.params.tau.clone(),
            scatter: r.params.scatter,
        },
        hull: body
            .sampled(DRAW_SAMPLING_REL_ERROR * body.perimeter())
            .into_iter()
            .map(xy)
            .collect(),
        hull_exact: BodyJson::of(&body),
        object_hull: BodyJson::of(&r.convexified.hull),
        pivots: r
            .pivots
            .list
            .iter()
            .map(|p| PivotJson {
                position: xy(p.position),
                normal: xy(p.normal),
                contact: xy(p.contact),
            })
            .collect(),
        attempts: r.attempts.iter().map(AttemptJson::of).collect(),
        result,
        no_cage,
        concave,
        timing_ms: TimingJson {
            total: t.total,
            boundary: t.boundary,
            convexify: t.convexify,
            pivots: t.pivots,
            cspace: t.cspace,
            search: t.search,
        },
        verify: None,
    }
}
