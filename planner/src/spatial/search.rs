//! Searches over spatial `n`-finger sets (DESIGN §11, §6): the two questions Algorithm 1 asks
//! for each finger count, with the 2D searches' answer types ([`MaxMargin`], [`MinScatter`])
//! and tie rules:
//! 1. `gmax_n`: the largest certified margin of any `n`-set ([`SpatialSearch::max_margin`];
//!    ties: the first set in lexicographic order);
//! 2. the least-scatter set whose certified margin exceeds a threshold
//!    ([`SpatialSearch::min_scatter`]; scatter compared on the tie grid, then the larger
//!    margin, then lexicographic order).
//!
//! Solvers: [`Exhaustive`] enumerates every set (cut only where that cannot change the answer:
//! a set's evaluation stops once it cannot beat the incumbent); [`super::ga::SpatialGa`] is the
//! genetic algorithm. No exact solver is known in 3D.

use super::margin::SpatialProblem;
use crate::search::SearchObserver;
use crate::search::{MaxMargin, MinScatter};
use serde::{Deserialize, Serialize};

/// What Algorithm 1 needs from a spatial solver.
pub trait SpatialSearch {
    /// Short name (`exhaustive`, `ga`).
    fn name(&self) -> &'static str;

    /// The certified `n`-set with the largest margin, if any set is certified.
    fn max_margin(
        &mut self,
        problem: &SpatialProblem,
        n: usize,
        rec: &mut dyn SearchObserver,
    ) -> Option<MaxMargin>;

    /// The certified `n`-set with margin above `threshold` and the least scatter.
    fn min_scatter(
        &mut self,
        problem: &SpatialProblem,
        n: usize,
        threshold: f64,
        rec: &mut dyn SearchObserver,
    ) -> Option<MinScatter>;
}

/// Which spatial solver Algorithm 1 uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpatialSolver {
    /// Every set.
    Exhaustive,
    /// The genetic algorithm.
    Ga,
    /// Exhaustive when `C(N, n)` ≤ [`AUTO_EXHAUSTIVE_SETS`], the GA beyond (per finger count).
    #[default]
    Auto,
}

/// Largest number of sets `auto` enumerates exhaustively (`C(40, 4)` = 91,390 is well inside).
pub const AUTO_EXHAUSTIVE_SETS: u64 = 200_000;

/// `C(n, k)`, saturating.
pub fn binomial(n: usize, k: usize) -> u64 {
    if k > n {
        return 0;
    }
    let k = k.min(n - k);
    (0..k).fold(1u64, |acc, i| {
        acc.saturating_mul((n - i) as u64) / (i as u64 + 1)
    })
}

impl SpatialSolver {
    /// Every solver, in the order the viewer lists them.
    pub const ALL: [Self; 3] = [Self::Auto, Self::Exhaustive, Self::Ga];

    /// The solver named `name` ([`Self::name`]).
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The name used in parameters and JSON.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Exhaustive => "exhaustive",
            Self::Ga => "ga",
            Self::Auto => "auto",
        }
    }

    /// The concrete solver for `pivots` pivots and `n` fingers.
    pub fn resolve(self, pivots: usize, n: usize) -> Self {
        match self {
            Self::Auto if binomial(pivots, n) <= AUTO_EXHAUSTIVE_SETS => Self::Exhaustive,
            Self::Auto => Self::Ga,
            other => other,
        }
    }
}

/// Calls `f` on every increasing `n`-subset of `0..size`, in lexicographic order.
pub fn for_each_set(size: usize, n: usize, f: &mut dyn FnMut(&[usize])) {
    for_each_set_until(size, n, &mut || false, f);
}

/// Sets between two polls of the observer's cancellation in the exhaustive searches.
const CANCEL_POLL_SETS: usize = 1 << 12;

/// [`for_each_set`], stopping early once `stop()` (polled every [`CANCEL_POLL_SETS`] sets)
/// says so; returns whether it stopped early.
pub fn for_each_set_until(
    size: usize,
    n: usize,
    stop: &mut dyn FnMut() -> bool,
    f: &mut dyn FnMut(&[usize]),
) -> bool {
    if n == 0 || n > size {
        return false;
    }
    let mut set: Vec<usize> = (0..n).collect();
    let mut count = 0usize;
    loop {
        count += 1;
        if count.is_multiple_of(CANCEL_POLL_SETS) && stop() {
            return true;
        }
        f(&set);
        let Some(i) = (0..n).rev().find(|&i| set[i] < size - n + i) else {
            return false;
        };
        set[i] += 1;
        for j in i + 1..n {
            set[j] = set[j - 1] + 1;
        }
    }
}

/// Whether `(scatter, margin)` beats the incumbent: less scatter on the tie grid, then larger
/// margin; equal values keep the incumbent.
pub(crate) fn better(p: &SpatialProblem, scatter: f64, margin: f64, best: &MinScatter) -> bool {
    let (a, b) = (p.scatter_key(scatter), p.scatter_key(best.scatter));
    a < b || (a == b && margin > best.margin)
}

/// The exhaustive solver.
#[derive(Clone, Debug, Default)]
pub struct Exhaustive;

impl SpatialSearch for Exhaustive {
    fn name(&self) -> &'static str {
        "exhaustive"
    }

    fn max_margin(
        &mut self,
        p: &SpatialProblem,
        n: usize,
        rec: &mut dyn SearchObserver,
    ) -> Option<MaxMargin> {
        max_margin_observed(p, n, rec)
    }

    fn min_scatter(
        &mut self,
        p: &SpatialProblem,
        n: usize,
        threshold: f64,
        rec: &mut dyn SearchObserver,
    ) -> Option<MinScatter> {
        min_scatter_observed(p, n, threshold, rec)
    }
}

/// The certified set with the largest margin (the first in lexicographic order on ties).
pub fn max_margin(p: &SpatialProblem, n: usize) -> Option<MaxMargin> {
    max_margin_observed(p, n, &mut ())
}

/// [`max_margin`], stopped early (with the best so far, which the caller discards) once
/// `rec` is cancelled.
pub fn max_margin_observed(
    p: &SpatialProblem,
    n: usize,
    rec: &mut dyn SearchObserver,
) -> Option<MaxMargin> {
    let mut best: Option<MaxMargin> = None;
    for_each_set_until(p.pivots().len(), n, &mut || rec.cancelled(), &mut |set| {
        let floor = best.as_ref().map_or(f64::NEG_INFINITY, |b| b.margin);
        if let Some(m) = p.score(set, floor).margin() {
            if m > floor {
                best = Some(MaxMargin {
                    fingers: set.to_vec(),
                    margin: m,
                });
            }
        }
    });
    best
}

/// The least-scatter certified set whose margin exceeds `threshold`.
pub fn min_scatter(p: &SpatialProblem, n: usize, threshold: f64) -> Option<MinScatter> {
    min_scatter_observed(p, n, threshold, &mut ())
}

/// [`min_scatter`], stopped early once `rec` is cancelled.
pub fn min_scatter_observed(
    p: &SpatialProblem,
    n: usize,
    threshold: f64,
    rec: &mut dyn SearchObserver,
) -> Option<MinScatter> {
    let mut best: Option<MinScatter> = None;
    for_each_set_until(p.pivots().len(), n, &mut || rec.cancelled(), &mut |set| {
        let Some(scatter) = p.scatter(set) else {
            return;
        };
        if best
            .as_ref()
            .is_some_and(|b| p.scatter_key(scatter) > p.scatter_key(b.scatter))
        {
            return;
        }
        let Some(margin) = p.score(set, threshold).margin().filter(|&m| m > threshold) else {
            return;
        };
        if best.as_ref().is_none_or(|b| better(p, scatter, margin, b)) {
            best = Some(MinScatter {
                fingers: set.to_vec(),
                margin,
                scatter,
            });
        }
    });
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subsets_in_lexicographic_order() {
        let mut all = Vec::new();
        for_each_set(5, 3, &mut |s| all.push(s.to_vec()));
        assert_eq!(all.len(), 10);
        assert_eq!(all[0], vec![0, 1, 2]);
        assert_eq!(all[9], vec![2, 3, 4]);
        assert!(all.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(binomial(40, 4), 91_390);
        assert_eq!(binomial(200, 6), 82_408_626_300);
        assert_eq!(
            SpatialSolver::Auto.resolve(40, 4),
            SpatialSolver::Exhaustive
        );
        assert_eq!(SpatialSolver::Auto.resolve(200, 4), SpatialSolver::Ga);
    }
}
