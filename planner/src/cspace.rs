//! C/CC space (DESIGN §2): CC regions `CC(p) = p + D` and the pair-slack table
//! `e(i, j) = depth of p_j − p_i in D` over all pivot pairs.
//!
//! A finger at `q` has a C-obstacle `q − A` that meets finger `i`'s (`p_i − A`) exactly when
//! `q ∈ CC(p_i)`; the slack says how far `q` may move, in the worst direction, before the two
//! separate. Because breaking margins and closure of a CCW finger set depend only on pairs of
//! neighbouring fingers, one table answers every set query in `O(n)`.

use crate::hull::RoundedConvex;
use crate::kernel::{gap_below_half_turn, Vec2, SCATTER_REL_TOL};
use crate::pivots::Pivots;
use std::f64::consts::TAU;

/// Precomputed pair quantities over `N` pivots (row-major `N × N`).
#[derive(Clone, Debug)]
pub struct PairTable {
    n: usize,
    slack: Vec<f64>,
    weight: Vec<f64>,
    dist: Vec<f64>,
    angles: Vec<f64>,
    scale: f64,
}

impl PairTable {
    /// The table of `pivots` against the difference body `d` (already grown by `2r` for fingers
    /// of radius `r`); `scale` is a length of the problem (the hull perimeter) for tolerances.
    pub fn new(d: &RoundedConvex, pivots: &Pivots, scale: f64) -> Self {
        let pos = pivots.positions();
        let angles: Vec<f64> = pivots.list.iter().map(|p| p.angle).collect();
        Self::from_fn(&pos, &angles, scale, |i, j| d.depth(pos[j] - pos[i]))
    }

    /// A table from positions, unwrapped normal angles (non-decreasing, spanning less than a
    /// turn) and any slack function; used for synthetic cases in tests and benchmarks.
    pub fn from_fn(
        positions: &[Vec2],
        angles: &[f64],
        scale: f64,
        slack: impl Fn(usize, usize) -> f64,
    ) -> Self {
        let n = positions.len();
        let mut t = Self {
            n,
            slack: vec![0.0; n * n],
            weight: vec![f64::NEG_INFINITY; n * n],
            dist: vec![0.0; n * n],
            angles: angles.to_vec(),
            scale,
        };
        for i in 0..n {
            for j in 0..n {
                let e = if i == j {
                    f64::NEG_INFINITY
                } else if j < i {
                    t.slack[j * n + i]
                } else {
                    slack(i, j)
                };
                t.slack[i * n + j] = e;
                t.dist[i * n + j] = (positions[j] - positions[i]).norm();
                if i != j && gap_below_half_turn(t.turning(i, j)) {
                    t.weight[i * n + j] = e;
                }
            }
        }
        t
    }

    /// Number of pivots.
    #[inline]
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether the table is empty.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Pair slack `e(i, j)` (symmetric).
    #[inline]
    pub fn slack(&self, i: usize, j: usize) -> f64 {
        self.slack[i * self.n + j]
    }

    /// Slack of the CCW neighbour step `i → j` when the normals turn by less than π along it,
    /// `−∞` otherwise: the weight of the step in max–min searches.
    #[inline]
    pub fn weight(&self, i: usize, j: usize) -> f64 {
        self.weight[i * self.n + j]
    }

    /// Distance between the finger centres of pivots `i` and `j`.
    #[inline]
    pub fn dist(&self, i: usize, j: usize) -> f64 {
        self.dist[i * self.n + j]
    }

    /// Row `i` of the weights (steps out of `i`).
    pub fn weight_row(&self, i: usize) -> &[f64] {
        &self.weight[i * self.n..(i + 1) * self.n]
    }

    /// How far the normal turns going CCW from pivot `i` to pivot `j` (in `[0, 2π)`), from the
    /// unwrapped angles; over a cyclic sequence of steps the turns add up to exactly 2π.
    #[inline]
    pub fn turning(&self, i: usize, j: usize) -> f64 {
        let t = self.angles[j] - self.angles[i];
        if j > i {
            t
        } else {
            t + TAU
        }
    }

    /// Scatter on the tie grid of [`SCATTER_REL_TOL`]: equal keys are equal scatters.
    #[inline]
    pub fn scatter_key(&self, scatter: f64) -> f64 {
        (scatter / (SCATTER_REL_TOL * self.scale)).round()
    }

    /// Length scale of the problem (for tolerances).
    pub fn scale(&self) -> f64 {
        self.scale
    }
}

/// The CC region `p + D` as a polygon (rounded corners sampled within `max_error`).
pub fn cc_region(d: &RoundedConvex, p: Vec2, max_error: f64) -> Vec<Vec2> {
    d.sampled(max_error).into_iter().map(|v| v + p).collect()
}

/// `CC(a) ∩ CC(b)` as a convex polygon (empty when they do not meet), clipped with parry.
pub fn cc_intersection(d: &RoundedConvex, a: Vec2, b: Vec2, max_error: f64) -> Vec<Vec2> {
    let to_glam = |v: &Vec2| parry2d::math::Vector::new(v.x, v.y);
    let pa: Vec<_> = cc_region(d, a, max_error).iter().map(to_glam).collect();
    let pb: Vec<_> = cc_region(d, b, max_error).iter().map(to_glam).collect();
    let mut out = Vec::new();
    parry2d::transformation::convex_polygons_intersection_points(&pa, &pb, &mut out);
    out.into_iter().map(|v| Vec2::new(v.x, v.y)).collect()
}
