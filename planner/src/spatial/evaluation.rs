//! What the margin evaluation of a spatial finger set produces ([`super::margin`]): the
//! searches' quick [`Score`] and the report's full [`SetEvaluation3`].

use super::adjacency::HullDefect;
use super::Vec3;
use serde::Serialize;

/// Why a set has no certified margin (or that it has one).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Verdict {
    /// Certified: closure, every face deeper than the tolerance, non-zero winding.
    Certified,
    /// The finger hull is degenerate.
    Degenerate {
        /// How.
        defect: HullDefect,
    },
    /// The normals do not positively span space.
    NoClosure,
    /// Some face's obstacles have no common interior.
    ShallowFace,
    /// The certificate surface does not wind around the origin (or the sum of solid angles
    /// is not near an integer).
    NoWinding,
}

/// The quick ranking the searches use; larger is better under [`Score::key`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Score {
    /// 0 degenerate, 1 no closure, 2 closure without certificate, 3 certified.
    pub tier: u8,
    /// Tier 1: closure depth; tier 2: least face depth (an upper bound where not computed
    /// exactly); tier 3: the certified margin `b`.
    pub value: f64,
    /// Scatter (`∞` for degenerate sets).
    pub scatter: f64,
    /// Tie-break among equal values: the sum of all face depths (tiers 2 and 3; `−∞` when not
    /// computed), so that a search on a plateau of the max–min is led to raise the other faces
    /// (a cheap stand-in for leximin order).
    pub spread: f64,
}

impl Score {
    /// The certified margin, if any.
    pub fn margin(&self) -> Option<f64> {
        (self.tier == 3).then_some(self.value)
    }

    /// Lexicographic rank key (tier, then value).
    pub fn key(&self) -> (u8, f64) {
        (self.tier, self.value)
    }

    /// Whether `self` ranks above `other` by margin (then by [`Score::spread`]).
    pub fn beats(&self, other: &Score) -> bool {
        self.tier > other.tier
            || (self.tier == other.tier
                && (self.value > other.value
                    || (self.value == other.value && self.spread > other.spread)))
    }
}

/// One face of the triangulated finger hull.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FaceDepth {
    /// Fingers (indices in the set), counter-clockwise from outside.
    pub fingers: [usize; 3],
    /// Triple depth `t` (attained at `point`).
    pub depth: f64,
    /// The deepest common point `c_ijk` of the three obstacles (translation space).
    pub point: Vec3,
}

/// One edge of the triangulated finger hull.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EdgeDepth {
    /// Fingers (indices in the set), `i < j`.
    pub fingers: [usize; 2],
    /// Pair slack `e(i, j)`.
    pub slack: f64,
    /// Depth of the deepest common point `c_ij` of the two obstacles.
    pub depth: f64,
    /// That point.
    pub point: Vec3,
}

/// Everything about one finger set.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SetEvaluation3 {
    /// Pivot indices, increasing.
    pub fingers: Vec<usize>,
    /// Certified or why not.
    pub verdict: Verdict,
    /// Closure margin of the normals (positive: closure).
    pub closure_depth: f64,
    /// Triangulated hull faces with their depths.
    pub faces: Vec<FaceDepth>,
    /// Triangulated hull edges with slacks and depths.
    pub edges: Vec<EdgeDepth>,
    /// Certified margin `b`.
    pub margin: Option<f64>,
    /// The paper's pairwise margin `b_pair` (when the hull exists and closure holds).
    pub margin_pair: Option<f64>,
    /// Winding number of the certificate surface (when every face is deeper than the
    /// tolerance, else `None`).
    pub winding: Option<i32>,
    /// Scatter: total length of the hull's geometric edges.
    pub scatter: f64,
}
