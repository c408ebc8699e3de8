//! What one plan produced (DESIGN §1, §9): the chosen fingers, margins and scatter, every
//! intermediate stage, and the geometry to draw them. Plain data: the pipeline ([`crate::plan`])
//! fills it in, the recorders, the JSON report and the viewer read it.

use crate::boundary::BoundaryCloud;
use crate::concave::ConcaveReport;
use crate::convexify::Convexified;
use crate::cspace::{cc_intersection, PairTable};
use crate::etplanning::{Attempt, NoCageReason};
use crate::hull::RoundedConvex;
use crate::input::Shape;
use crate::kernel::{Vec2, CC_SAMPLING_REL_ERROR};
use crate::margin::{breaking_segments, evaluate_positions, ScatterKind, SetEvaluation};
use crate::params::PlanParams;
use crate::pivots::Pivots;
use crate::search::SolverKind;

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
    /// Finger margin `a_k` of the finger as placed (DESIGN §2, measured in the hull's
    /// difference body): the length of its breaking segment. For a re-searched concave plan it
    /// is evaluated at the moved fingers (the hull model's number there, not a certified
    /// tolerance: that is the true object's `d_t` / `d*`).
    pub margin: f64,
    /// The hull plan's `a_k` at the pivot the finger started from (equal to `margin` unless a
    /// concave re-search moved a finger of the set).
    pub hull_margin: f64,
    /// Whether the concave re-search moved it into a pocket (DESIGN §4).
    pub researched: bool,
    /// Whether its contact lies on the true object (always for convex targets; for concave
    /// ones, false when it stays on a bridge and touches air).
    pub on_object: bool,
}

/// A cage: the chosen fingers and their numbers. For a concave target the fingers are the
/// re-searched ones and `margin`, `tau`, `global_max` and `evaluation` are the hull plan's
/// (`b_hull`); the true object's margins are in [`PlanReport::concave`].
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
    /// The concave stage (pockets, re-search, certification), for concave targets.
    pub concave: Option<ConcaveReport>,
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
        let err = CC_SAMPLING_REL_ERROR * d.perimeter().max(f64::MIN_POSITIVE);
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
