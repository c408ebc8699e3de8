//! The pipeline stepper: the stages the viewer walks through, each drawing what it added.
//!
//! boundary → pivots → hull → C/CC space → search → research → plan → verify → replay.

use serde::{Deserialize, Serialize};

/// A stage of the viewer's pipeline stepper.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum ViewStage {
    /// Outline, boundary cloud and normals.
    Boundary,
    /// Pivots at equal arc length.
    Pivots,
    /// Douglas–Peucker simplification and the convex hull planned on.
    Hull,
    /// The difference body `D` and CC regions.
    Cspace,
    /// Algorithm 1's attempts, the GA's generations, the candidate set.
    Search,
    /// Concave targets: the search over pocket candidates after each hull plan (DESIGN §4, 4).
    Research,
    /// The chosen fingers, their CC regions, breaking segments and margins.
    Plan,
    /// The certified SE(2) verdict of the shown fingers around the true object.
    Verify,
    /// The plan executed in rapier: fingers contract from ω·b outside.
    Replay,
}

impl ViewStage {
    /// Every stage in order.
    pub const ALL: [ViewStage; 9] = [
        ViewStage::Boundary,
        ViewStage::Pivots,
        ViewStage::Hull,
        ViewStage::Cspace,
        ViewStage::Search,
        ViewStage::Research,
        ViewStage::Plan,
        ViewStage::Verify,
        ViewStage::Replay,
    ];

    /// Name used by `--stage` and on the stepper buttons.
    pub fn name(self) -> &'static str {
        match self {
            ViewStage::Boundary => "boundary",
            ViewStage::Pivots => "pivots",
            ViewStage::Hull => "hull",
            ViewStage::Cspace => "cspace",
            ViewStage::Search => "search",
            ViewStage::Research => "research",
            ViewStage::Plan => "plan",
            ViewStage::Verify => "verify",
            ViewStage::Replay => "replay",
        }
    }

    /// Parses a stage name (`convexify` is accepted for `hull`, as in the recordings).
    pub fn parse(s: &str) -> Option<Self> {
        match s.to_ascii_lowercase().as_str() {
            "boundary" => Some(Self::Boundary),
            "pivots" => Some(Self::Pivots),
            "hull" | "convexify" => Some(Self::Hull),
            "cspace" | "c-space" | "cc" => Some(Self::Cspace),
            "search" => Some(Self::Search),
            "research" | "re-search" | "pockets" => Some(Self::Research),
            "plan" => Some(Self::Plan),
            "verify" => Some(Self::Verify),
            "replay" => Some(Self::Replay),
            _ => None,
        }
    }

    /// Position in [`Self::ALL`].
    pub fn index(self) -> usize {
        Self::ALL.iter().position(|s| *s == self).unwrap_or(0)
    }

    /// The stage `delta` steps away, clamped to the pipeline.
    pub fn step(self, delta: i32) -> Self {
        let i = (self.index() as i32 + delta).clamp(0, Self::ALL.len() as i32 - 1);
        Self::ALL[i as usize]
    }

    /// One sentence saying what this stage added.
    pub fn describe(self) -> &'static str {
        match self {
            ViewStage::Boundary => "The object's outline and its ordered boundary cloud with outward normals.",
            ViewStage::Pivots => "N candidate finger positions at equal arc length along the planning body, CCW from pivot 0.",
            ViewStage::Hull => "The boundary simplified (Douglas–Peucker) and its convex hull: the body the fingers are planned on.",
            ViewStage::Cspace => "The difference body D = conv(A) + (-conv(A)); CC(p) = p + D is the region where another finger's C-obstacle meets the one of the finger at p. Click a pivot to move its CC region.",
            ViewStage::Search => "Algorithm 1: gmax and τ per finger count; the GA's population per generation; the candidate set D (margin > τ) by scatter.",
            ViewStage::Research => "Concave targets: each hull plan's fingers that touch air are re-searched on their pocket's boundary; every combination of candidates, least scatter first, with its fate (not in equilibrium, escapes, undecided, certified caged and chosen). Step through them; the canvas draws the current one.",
            ViewStage::Plan => "The chosen cage: fingers, the CC regions of the selected finger's neighbours and their intersection, breaking segments. Drag a finger to see the margins change.",
            ViewStage::Verify => "The certified SE(2) verifier (translations and rotations of the true object, not its hull): the obstacles O_i(θ) per slice with the start's free cell, the verdict, d_t, d* and ω*, and an escape path when there is one.",
            ViewStage::Replay => "The plan executed in rapier (the planner's replay): fingers start ω·b outside along their normals and contract on the true object, moved by the perception error and pushed by escape probes.",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_steps_clamp() {
        for s in ViewStage::ALL {
            assert_eq!(ViewStage::parse(s.name()), Some(s));
        }
        assert_eq!(ViewStage::Boundary.step(-1), ViewStage::Boundary);
        assert_eq!(ViewStage::Replay.step(1), ViewStage::Replay);
        assert_eq!(ViewStage::Hull.step(2), ViewStage::Search);
    }
}
