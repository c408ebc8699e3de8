//! Breaking margins (paper §3, Lemma 1; DESIGN §2): finger margins `a_k`, the breaking margin
//! `b = min_k a_k`, closure, scatter, and the breaking segments.
//!
//! For fingers `f_1, …, f_n` in CCW order with cyclic neighbours:
//! 1. `a_k = min(e(f_{k−1}, f_k), e(f_k, f_{k+1}))`: how far finger `k` can move, the others
//!    fixed, before its C-obstacle separates from a neighbour's;
//! 2. `b = min_k a_k`, the minimum slack over cyclic neighbour pairs;
//! 3. closure: the normals positively span the plane (every cyclic gap between sorted normal
//!    angles is `< π`); a set without closure has no margin;
//! 4. scatter: the finger polygon's perimeter, or the sum of all pairwise distances.

use crate::cspace::PairTable;
use crate::hull::RoundedConvex;
use crate::kernel::{gap_below_half_turn, Vec2};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Which scatter the plan minimises (DESIGN §2).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScatterKind {
    /// Perimeter of the finger polygon (default).
    #[default]
    Perimeter,
    /// Sum of all pairwise finger distances (equal to the perimeter for three fingers).
    PairwiseSum,
}

/// Everything about one finger set.
#[derive(Clone, Debug, PartialEq)]
pub struct SetEvaluation {
    /// Finger margins `a_k`, in finger order.
    pub finger_margins: Vec<f64>,
    /// Pair slacks `e(f_k, f_{k+1})`, in finger order (pair `k` joins finger `k` and `k + 1`).
    pub pair_slacks: Vec<f64>,
    /// Whether the normals positively span the plane.
    pub closure: bool,
    /// Breaking margin `b` (`None` without closure).
    pub margin: Option<f64>,
    /// Index of the limiting pair (the neighbour pair with the least slack).
    pub limiting_pair: usize,
    /// Scatter.
    pub scatter: f64,
}

/// Whether unit normals positively span the plane: every cyclic gap between their sorted
/// angles is below π (DESIGN §2). Needs at least three normals.
pub fn closure(normals: &[Vec2]) -> bool {
    if normals.len() < 3 {
        return false;
    }
    let mut a: Vec<f64> = normals.iter().map(|n| n.y.atan2(n.x)).collect();
    a.sort_by(f64::total_cmp);
    let wrap = a[0] + TAU - a[a.len() - 1];
    gap_below_half_turn(wrap) && a.windows(2).all(|w| gap_below_half_turn(w[1] - w[0]))
}

/// Scatter of finger positions in CCW order.
pub fn scatter(positions: &[Vec2], kind: ScatterKind) -> f64 {
    let n = positions.len();
    match kind {
        ScatterKind::Perimeter => {
            let mut s = 0.0;
            for k in 0..n {
                s += (positions[(k + 1) % n] - positions[k]).norm();
            }
            s
        }
        ScatterKind::PairwiseSum => {
            let mut s = 0.0;
            for k in 1..n {
                for a in 0..k {
                    s += (positions[k] - positions[a]).norm();
                }
            }
            s
        }
    }
}

/// Scatter of a pivot set from the table, summed in the same order as [`scatter`].
pub fn table_scatter(table: &PairTable, fingers: &[usize], kind: ScatterKind) -> f64 {
    let n = fingers.len();
    let mut s = 0.0;
    match kind {
        ScatterKind::Perimeter => {
            for k in 0..n {
                s += table.dist(fingers[k], fingers[(k + 1) % n]);
            }
        }
        ScatterKind::PairwiseSum => {
            for k in 1..n {
                for a in 0..k {
                    s += table.dist(fingers[a], fingers[k]);
                }
            }
        }
    }
    s
}

/// Margins from neighbour pair slacks (`pair[k]` joins finger `k` and `k + 1`).
fn assemble(pair_slacks: Vec<f64>, closure: bool, scatter: f64) -> SetEvaluation {
    let n = pair_slacks.len();
    let finger_margins = (0..n)
        .map(|k| pair_slacks[(k + n - 1) % n].min(pair_slacks[k]))
        .collect();
    let limiting_pair = (0..n)
        .min_by(|&a, &b| pair_slacks[a].total_cmp(&pair_slacks[b]))
        .unwrap_or(0);
    let margin = closure.then(|| pair_slacks[limiting_pair]);
    SetEvaluation {
        finger_margins,
        pair_slacks,
        closure,
        margin,
        limiting_pair,
        scatter,
    }
}

/// Evaluates a set of pivot indices in CCW order (strictly increasing) from the table.
pub fn evaluate_pivot_set(
    table: &PairTable,
    fingers: &[usize],
    kind: ScatterKind,
) -> SetEvaluation {
    let n = fingers.len();
    let pairs: Vec<f64> = (0..n)
        .map(|k| table.slack(fingers[k], fingers[(k + 1) % n]))
        .collect();
    let closure = n >= 3
        && (0..n).all(|k| gap_below_half_turn(table.turning(fingers[k], fingers[(k + 1) % n])));
    assemble(pairs, closure, table_scatter(table, fingers, kind))
}

/// Evaluates free finger positions (in CCW order) with their normals against the difference
/// body `d`: the teaching mode's dragged fingers.
pub fn evaluate_positions(
    d: &RoundedConvex,
    positions: &[Vec2],
    normals: &[Vec2],
    kind: ScatterKind,
) -> SetEvaluation {
    let n = positions.len();
    let pairs = (0..n)
        .map(|k| d.depth(positions[(k + 1) % n] - positions[k]))
        .collect();
    assemble(pairs, closure(normals), scatter(positions, kind))
}

/// The breaking segment of finger `k` (DESIGN §2, the paper's white segment): from `p_k` to the
/// nearest point of `∂(CC(p_{k−1}) ∩ CC(p_{k+1}))`; its length is `|a_k|`.
pub fn breaking_segment(d: &RoundedConvex, prev: Vec2, p: Vec2, next: Vec2) -> (Vec2, Vec2) {
    let to_prev = d.depth(p - prev);
    let to_next = d.depth(p - next);
    let q = if to_prev <= to_next {
        prev + d.nearest_boundary_point(p - prev)
    } else {
        next + d.nearest_boundary_point(p - next)
    };
    (p, q)
}

/// Breaking segments of all fingers of a CCW set.
pub fn breaking_segments(d: &RoundedConvex, positions: &[Vec2]) -> Vec<(Vec2, Vec2)> {
    let n = positions.len();
    (0..n)
        .map(|k| {
            breaking_segment(
                d,
                positions[(k + n - 1) % n],
                positions[k],
                positions[(k + 1) % n],
            )
        })
        .collect()
}
