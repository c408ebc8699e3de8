//! The certified SE(2) cage verifier (DESIGN §6.2): for disc fingers around the *true* object
//! (convex or concave, holes ignored) and a start pose, decide whether the object can escape by
//! translating and rotating, and produce a checked escape path when it can.
//!
//! Steps (one module each):
//! 1. [`object`]: the true object `A`, its reference point `c` (hull centroid), `ρ`, and its
//!    offsets `A ⊕ B(r ∓ δ)` polygonised on the sound side (inscribed for the upper graph,
//!    circumscribed for the lower one), computed once per graph in the object frame.
//! 2. [`slices`]: in slice `θ_k = θ_0 + kΔθ` the obstacles `O_i = p_i − c − R(θ_k)(A' − c)`, their
//!    union (`i_overlay`, on an integer grid) and its cells: the holes of the union (bounded) and
//!    the single unbounded *outside* cell.
//! 3. [`graph`]: the two-sided slice graph, built lazily as a breadth-first search reaches slices.
//!    Cells of slices `k` and `k ± 1` are joined where they overlap with positive area.
//!    *Caged* when the start's upper component holds no outside cell; *escapes* when the start's
//!    lower cell reaches an outside cell; otherwise `M` is doubled up to a limit.
//! 4. [`path`]: the escape path through the lower chain (translations inside cells through a
//!    constrained triangulation, rotations inside overlaps), checked free with parry.
//! 5. [`margins`]: the offset margins `d_t`, `d*` and `ω* = d*/b` by bisection between certified
//!    verdicts.

mod graph;
pub mod margins;
pub mod object;
mod path;
mod slices;
mod view;

pub use margins::{offset_margins, Bracket, OffsetMargins};
pub use object::TrueObject;
pub use view::{slice_view, SliceView};

use crate::kernel::Vec2;
use serde::{Deserialize, Serialize};
use std::sync::atomic::AtomicBool;

/// Fewest orientation slices `M` the verifier accepts.
pub const MIN_SLICES: usize = 4;

/// Tunables of the verifier. Lengths are relative to `ρ` (the object's radius about its
/// reference point, fingers included), so one set of defaults serves metres and pixels alike.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct VerifyParams {
    /// Number of orientation slices `M` of the first attempt (DESIGN §6.2 default 360: a slice
    /// every degree, `δ ≈ 0.0087 ρ`).
    pub slices: usize,
    /// Refinement limit: an undecided verdict doubles `M` while it stays at most this (2880,
    /// three doublings: `δ ≈ 0.0011 ρ`).
    pub max_slices: usize,
    /// Room beyond the obstacles, relative to `ρ`, of the box whose corners end escape paths
    /// (0.5: the final pose clears the fingers' hull by at least `ρ/2`).
    pub box_margin: f64,
    /// Largest sagitta of a polygonised arc, relative to `ρ` (1e-3: a tenth of `δ` at 360
    /// slices; coarser arcs only widen the undecided band, never break soundness).
    pub arc_tolerance: f64,
    /// Douglas–Peucker tolerance of the obstacles, relative to `ρ` (5e-4; each side then gives
    /// up at most `3σ` of tightness for a few times fewer vertices; 0 keeps every vertex).
    pub simplify_tolerance: f64,
    /// Bisection stops when each boundary of a margin is bracketed within this, relative to `ρ`
    /// (2e-3: a quarter of `δ` at 360 slices, below which the undecided band dominates).
    pub bisection_tolerance: f64,
    /// Most verdicts one bisection may spend (40).
    pub bisection_max_steps: usize,
    /// Escape paths are checked with parry at a point displacement `|Δt| + ρ|Δθ|` of at most this
    /// fraction of `δ` (0.5; with `δ = 0`, of the arc tolerance).
    pub path_check_step: f64,
}

impl Default for VerifyParams {
    fn default() -> Self {
        Self {
            slices: 360,
            max_slices: 2880,
            box_margin: 0.5,
            arc_tolerance: 1e-3,
            simplify_tolerance: 5e-4,
            bisection_tolerance: 2e-3,
            bisection_max_steps: 40,
            path_check_step: 0.5,
        }
    }
}

/// One invalid verifier parameter.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParamProblem {
    /// `slices` below 4.
    #[error("slices must be at least 4 (got {0})")]
    TooFewSlices(usize),
    /// `max_slices` below `slices`.
    #[error("max_slices ({max}) must be at least slices ({slices})")]
    MaxBelowSlices {
        /// `slices`.
        slices: usize,
        /// `max_slices`.
        max: usize,
    },
    /// A relative length that must be positive (or, for `simplify_tolerance`, non-negative) and
    /// finite is not.
    #[error("{name} must be positive and finite (got {value})")]
    NotPositive {
        /// Field name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// `bisection_max_steps` is zero.
    #[error("bisection_max_steps must be at least 1")]
    NoBisectionSteps,
}

impl VerifyParams {
    /// Checks every field, listing every problem at once.
    pub fn validate(&self) -> Result<(), VerifyError> {
        let mut problems = Vec::new();
        if self.slices < MIN_SLICES {
            problems.push(ParamProblem::TooFewSlices(self.slices));
        }
        if self.max_slices < self.slices {
            problems.push(ParamProblem::MaxBelowSlices {
                slices: self.slices,
                max: self.max_slices,
            });
        }
        for (name, value) in [
            ("box_margin", self.box_margin),
            ("arc_tolerance", self.arc_tolerance),
            ("bisection_tolerance", self.bisection_tolerance),
            ("path_check_step", self.path_check_step),
        ] {
            if !(value.is_finite() && value > 0.0) {
                problems.push(ParamProblem::NotPositive { name, value });
            }
        }
        if !(self.simplify_tolerance.is_finite() && self.simplify_tolerance >= 0.0) {
            problems.push(ParamProblem::NotPositive {
                name: "simplify_tolerance",
                value: self.simplify_tolerance,
            });
        }
        if self.bisection_max_steps == 0 {
            problems.push(ParamProblem::NoBisectionSteps);
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(VerifyError::Params(problems))
        }
    }
}

/// A pose of the object: rotation `theta` about the reference point `c`, then translation
/// `(x, y)`; the object occupies `c + (x, y) + R(θ)(A − c)` (DESIGN §9).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Translation along x.
    pub x: f64,
    /// Translation along y.
    pub y: f64,
    /// Rotation (radians, CCW) about the reference point.
    pub theta: f64,
}

impl Pose {
    /// A pose from its three coordinates.
    pub fn new(x: f64, y: f64, theta: f64) -> Self {
        Self { x, y, theta }
    }

    /// The translation part.
    pub fn t(&self) -> Vec2 {
        Vec2::new(self.x, self.y)
    }

    fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }
}

/// The verdict of one verification.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "verdict")]
pub enum Verdict {
    /// Certified: no motion in SE(2) (or in translation, for [`translational`]) takes the object
    /// out of the fingers' hull.
    Caged,
    /// Certified: `path` is a free motion from the start to a pose clear of the fingers' hull;
    /// waypoints are joined by straight lines in `(x, y, θ)`, every pose checked with parry.
    Escapes {
        /// Waypoints, the first the start pose.
        path: Vec<Pose>,
    },
    /// Neither side certified up to the refinement limit.
    Undecided {
        /// The largest `M` tried.
        slices: usize,
        /// Cells of the start's upper component seen at that `M` (it reached outside).
        upper_cells: usize,
        /// Cells of the start's lower component at that `M` (none reached outside); 0 when the
        /// start lies within `δ` of a finger, so the lower graph has no start cell.
        lower_cells: usize,
    },
    /// A finger disc overlaps the object at the start pose (touching is not overlap).
    Collides {
        /// Index of the first overlapping finger.
        finger: usize,
    },
}

impl Verdict {
    /// `"caged"`, `"escapes"`, `"undecided"` or `"collides"` (DESIGN §9's `verify.verdict`).
    pub fn name(&self) -> &'static str {
        match self {
            Verdict::Caged => "caged",
            Verdict::Escapes { .. } => "escapes",
            Verdict::Undecided { .. } => "undecided",
            Verdict::Collides { .. } => "collides",
        }
    }

    /// Whether the verdict certifies a cage.
    pub fn is_caged(&self) -> bool {
        matches!(self, Verdict::Caged)
    }

    /// Whether the verdict certifies an escape.
    pub fn escapes(&self) -> bool {
        matches!(self, Verdict::Escapes { .. })
    }
}

/// A verdict without its escape path: which side (if any) the slice graphs certify. The cage
/// side is the very computation of [`Verdict::Caged`] (the upper graph); an escape is the lower
/// graph reaching outside, whose chain of cells is a free path by construction (DESIGN §6.2), but
/// it is not built into waypoints nor checked with parry. The concave re-search uses it: it only
/// accepts `Caged`, so skipping the path never certifies anything.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Decision {
    /// Certified caged (upper graph exhausted).
    Caged,
    /// Certified escaping (lower graph reached outside), path not built.
    Escapes,
    /// Neither, up to the refinement limit.
    Undecided,
    /// A finger overlaps the object at the start pose.
    Collides,
}

/// The result of [`Verifier::decide`].
#[derive(Clone, Debug, PartialEq)]
pub struct Decided {
    /// What the graphs certify.
    pub decision: Decision,
    /// `M` of the attempt that decided (the last one tried when undecided); 1 for one slice.
    pub slices: usize,
    /// Work done.
    pub stats: SearchStats,
}

/// Work done by one verification (all attempts at every `M`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SearchStats {
    /// Slices whose obstacles and cells were computed (both graphs, every attempt).
    pub slices_built: usize,
    /// Cells visited in upper graphs.
    pub upper_cells: usize,
    /// Cells visited in lower graphs.
    pub lower_cells: usize,
    /// Attempts made (1 + refinements).
    pub attempts: usize,
}

/// The result of one verification.
#[derive(Clone, Debug, PartialEq)]
pub struct Verification {
    /// The verdict.
    pub verdict: Verdict,
    /// `M` of the attempt that decided (the last one tried when undecided); 1 for one slice.
    pub slices: usize,
    /// `δ = 2ρ sin(Δθ/4)` at that `M` (0 for one slice).
    pub delta: f64,
    /// The reference point `c` poses rotate about.
    pub reference_point: Vec2,
    /// `ρ = max_{a ∈ A_r} |a − c|`.
    pub rho: f64,
    /// Work done.
    pub stats: SearchStats,
}

/// Why a verification could not run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum VerifyError {
    /// Fewer than two fingers.
    #[error("at least two fingers are needed (got {0})")]
    TooFewFingers(usize),
    /// A finger centre, the radius or the pose is not finite, or the radius is negative.
    #[error("non-finite or negative input: {0}")]
    BadInput(String),
    /// Invalid parameters (every problem listed).
    #[error("invalid verifier parameters: {}", list(.0))]
    Params(Vec<ParamProblem>),
    /// The problem does not fit the integer grid of the polygon library.
    #[error("the fingers are too far apart for the overlay grid ({0})")]
    OutOfRange(String),
    /// The cancellation flag was raised.
    #[error("verification cancelled")]
    Cancelled,
    /// The call's slice budget ([`Verifier::decide_budgeted`]) ran out before a verdict.
    #[error("slice budget exhausted before a verdict")]
    SliceBudget,
    /// An escape path failed its parry check: a bug in the verifier, never returned as a path.
    #[error("internal error: escape path not free at pose {pose:?} (finger {finger})")]
    PathCheckFailed {
        /// The first pose that failed.
        pose: Pose,
        /// The finger it overlaps.
        finger: usize,
    },
    /// No translation inside a cell of the escape chain was found: a bug in the verifier.
    #[error("internal error: no path inside a cell of slice {slice}")]
    PathNotFound {
        /// The slice index.
        slice: usize,
    },
    /// Margins need one unit normal per finger.
    #[error("offset margins need one normal per finger ({fingers} fingers, {normals} normals)")]
    NormalsMismatch {
        /// Number of fingers.
        fingers: usize,
        /// Number of normals.
        normals: usize,
    },
}

fn list(p: &[ParamProblem]) -> String {
    p.iter()
        .map(|p| p.to_string())
        .collect::<Vec<_>>()
        .join("; ")
}

/// Which graph a computation serves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) enum Side {
    /// Obstacles shrunk by `δ`: free space over-approximated (certifies cages).
    Upper,
    /// Obstacles grown by `δ`: free space under-approximated (certifies escapes).
    Lower,
}

/// SE(2) verdict for `fingers` (disc centres) of radius `finger_radius` around `object` at
/// `start` (DESIGN §6.2). A disc object is rotation-invariant and uses one slice (`δ = 0`).
pub fn verify(
    object: &TrueObject,
    fingers: &[Vec2],
    finger_radius: f64,
    start: Pose,
    params: &VerifyParams,
) -> Result<Verification, VerifyError> {
    Verifier::new(object, finger_radius, params)?.verify(fingers, start, None)
}

/// [`verify`] that polls `cancel` once per slice and returns [`VerifyError::Cancelled`] when it
/// is raised (for the viewer's background thread).
pub fn verify_with_cancel(
    object: &TrueObject,
    fingers: &[Vec2],
    finger_radius: f64,
    start: Pose,
    params: &VerifyParams,
    cancel: &AtomicBool,
) -> Result<Verification, VerifyError> {
    Verifier::new(object, finger_radius, params)?.verify(fingers, start, Some(cancel))
}

/// The translational verdict (rotation fixed at `start.theta`: one slice, `δ = 0`), the model
/// of DESIGN §2's margin; an escape path only translates.
pub fn translational(
    object: &TrueObject,
    fingers: &[Vec2],
    finger_radius: f64,
    start: Pose,
    params: &VerifyParams,
) -> Result<Verification, VerifyError> {
    Verifier::new(object, finger_radius, params)?.translational(fingers, start, None)
}

/// A verifier for one object and finger radius: keeps the object's offsets between calls, so
/// a bisection over finger positions pays for them once.
#[derive(Debug)]
pub struct Verifier<'a> {
    object: &'a TrueObject,
    radius: f64,
    params: VerifyParams,
    offsets: object::OffsetCache,
}

impl<'a> Verifier<'a> {
    /// A verifier for `object` with fingers of radius `finger_radius`.
    pub fn new(
        object: &'a TrueObject,
        finger_radius: f64,
        params: &VerifyParams,
    ) -> Result<Self, VerifyError> {
        params.validate()?;
        if !(finger_radius.is_finite() && finger_radius >= 0.0) {
            return Err(VerifyError::BadInput(format!(
                "finger radius {finger_radius}"
            )));
        }
        Ok(Self {
            object,
            radius: finger_radius,
            params: params.clone(),
            offsets: object::OffsetCache::default(),
        })
    }

    /// The parameters in use.
    pub fn params(&self) -> &VerifyParams {
        &self.params
    }

    /// `ρ` for this finger radius.
    pub fn rho(&self) -> f64 {
        self.object.rho(self.radius)
    }

    /// The SE(2) verdict (see [`verify`]).
    pub fn verify(
        &mut self,
        fingers: &[Vec2],
        start: Pose,
        cancel: Option<&AtomicBool>,
    ) -> Result<Verification, VerifyError> {
        let one_slice = self.object.is_disc();
        graph::decide(self, fingers, start, cancel, one_slice)
    }

    /// [`Decision`] of the SE(2) verdict (`translational`: rotation fixed, one slice), with the
    /// same refinement as [`Verifier::verify`] but no escape path: the cage side is decided by
    /// exactly the computation of [`Verifier::verify`] (same verdict bits), only cheaper when
    /// the set is not caged.
    pub fn decide(
        &mut self,
        fingers: &[Vec2],
        start: Pose,
        translational: bool,
    ) -> Result<Decided, VerifyError> {
        let max = self.params.max_slices;
        self.decide_within(fingers, start, translational, max)
    }

    /// [`Verifier::decide`] refining `M` only while it stays at most `max_slices` (at most
    /// `params.max_slices`; `params.slices` or less: no refinement). One verifier then serves a
    /// search's unrefined and refined verdicts and computes each offset once.
    pub fn decide_within(
        &mut self,
        fingers: &[Vec2],
        start: Pose,
        translational: bool,
        max_slices: usize,
    ) -> Result<Decided, VerifyError> {
        self.decide_budgeted(fingers, start, translational, max_slices, usize::MAX)
    }

    /// [`Verifier::decide_within`] building at most `budget` slices in all (refinements
    /// included): beyond, [`VerifyError::SliceBudget`]. A budget bounds a call's work in a
    /// unit that does not depend on the machine (the concave re-search's slice caps).
    pub fn decide_budgeted(
        &mut self,
        fingers: &[Vec2],
        start: Pose,
        translational: bool,
        max_slices: usize,
        budget: usize,
    ) -> Result<Decided, VerifyError> {
        let one_slice = translational || self.object.is_disc();
        let max = max_slices.min(self.params.max_slices);
        graph::classify(self, fingers, start, one_slice, None, max, budget)
    }

    /// One SE(2) attempt at exactly `slices` rotations (no refinement), building at most
    /// `budget` slices: the verdict the refinement of [`Verifier::decide`] reaches at that `M`
    /// (the same grid), so a caller can refine several sets level by level.
    pub fn decide_at(
        &mut self,
        fingers: &[Vec2],
        start: Pose,
        slices: usize,
        budget: usize,
    ) -> Result<Decided, VerifyError> {
        let one_slice = self.object.is_disc();
        graph::classify(
            self,
            fingers,
            start,
            one_slice,
            Some(slices),
            slices,
            budget,
        )
    }

    /// The translational verdict (see [`translational`]).
    pub fn translational(
        &mut self,
        fingers: &[Vec2],
        start: Pose,
        cancel: Option<&AtomicBool>,
    ) -> Result<Verification, VerifyError> {
        graph::decide(self, fingers, start, cancel, true)
    }
}

/// Checks the inputs every entry point shares.
pub(crate) fn check_input(fingers: &[Vec2], start: Pose) -> Result<(), VerifyError> {
    if fingers.len() < 2 {
        return Err(VerifyError::TooFewFingers(fingers.len()));
    }
    if let Some((i, p)) = fingers
        .iter()
        .enumerate()
        .find(|(_, p)| !(p.x.is_finite() && p.y.is_finite()))
    {
        return Err(VerifyError::BadInput(format!(
            "finger {i} at ({}, {})",
            p.x, p.y
        )));
    }
    if !start.is_finite() {
        return Err(VerifyError::BadInput(format!("start pose {start:?}")));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_params_are_valid_and_bad_ones_are_all_listed() {
        assert!(VerifyParams::default().validate().is_ok());
        let bad = VerifyParams {
            slices: 2,
            max_slices: 1,
            arc_tolerance: f64::NAN,
            bisection_max_steps: 0,
            ..VerifyParams::default()
        };
        match bad.validate() {
            Err(VerifyError::Params(p)) => assert_eq!(p.len(), 4, "{p:?}"),
            other => panic!("expected params error, got {other:?}"),
        }
    }

    #[test]
    fn params_round_trip_through_json_with_defaults_filled_in() {
        let p: VerifyParams = serde_json::from_str(r#"{"slices": 720}"#).unwrap();
        assert_eq!(p.slices, 720);
        assert_eq!(p.max_slices, VerifyParams::default().max_slices);
        let s = serde_json::to_string(&p).unwrap();
        assert_eq!(serde_json::from_str::<VerifyParams>(&s).unwrap(), p);
    }
}
