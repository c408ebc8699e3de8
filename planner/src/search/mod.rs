//! Searches over `n`-finger sets of pivots (DESIGN §6): the two questions Algorithm 1 asks of
//! every finger count `n`:
//! 1. `gmax_n`: the largest breaking margin of any set with closure ([`SetSearch::max_margin`]);
//! 2. the least-scatter set among those whose margin exceeds a threshold
//!    ([`SetSearch::min_scatter`]); ties go to the larger margin, then to the first set in
//!    lexicographic order.
//!
//! Solvers: [`exhaustive`] enumerates every set (pruned only where that cannot change the
//! answer), [`exact`] finds the same optimum with a cyclic path dynamic programme over the pair
//! table, and [`ga`] is the paper's genetic algorithm.

pub mod exact;
pub mod exhaustive;
pub mod ga;

use crate::cspace::PairTable;
use crate::margin::ScatterKind;
use ga::GenerationReport;
use serde::{Deserialize, Serialize};

/// What a search reports while it runs, and how it is stopped: the searches' narrow view of the
/// pipeline's [`Recorder`](crate::recorder::Recorder). `()` observes nothing and never cancels.
pub trait SearchObserver {
    /// One generation of a genetic search.
    fn generation(&mut self, _report: &GenerationReport) {}

    /// Whether the search should stop now (polled by every solver between units of work: a
    /// start index, a generation). A cancelled search returns [`Cancelled`].
    fn cancelled(&self) -> bool {
        false
    }
}

impl SearchObserver for () {}

/// A cancellation flag an observer can poll (the viewer's Esc sets it from the UI thread).
#[derive(Clone, Debug, Default)]
pub struct CancelFlag(std::sync::Arc<std::sync::atomic::AtomicBool>);

impl CancelFlag {
    /// Asks the search to stop.
    pub fn cancel(&self) {
        self.0.store(true, std::sync::atomic::Ordering::Relaxed);
    }

    /// Whether [`CancelFlag::cancel`] was called.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(std::sync::atomic::Ordering::Relaxed)
    }
}

impl SearchObserver for CancelFlag {
    fn cancelled(&self) -> bool {
        self.is_cancelled()
    }
}

/// The search was stopped by its observer before it finished.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("the search was cancelled")]
pub struct Cancelled;

/// `Err(Cancelled)` when the observer asks the search to stop.
#[inline]
pub(crate) fn check(obs: &dyn SearchObserver) -> Result<(), Cancelled> {
    if obs.cancelled() {
        Err(Cancelled)
    } else {
        Ok(())
    }
}

/// The set with the largest breaking margin.
#[derive(Clone, Debug, PartialEq)]
pub struct MaxMargin {
    /// Pivot indices, increasing.
    pub fingers: Vec<usize>,
    /// Its breaking margin (`gmax`).
    pub margin: f64,
}

/// The least-scatter set above a threshold.
#[derive(Clone, Debug, PartialEq)]
pub struct MinScatter {
    /// Pivot indices, increasing.
    pub fingers: Vec<usize>,
    /// Its breaking margin.
    pub margin: f64,
    /// Its scatter.
    pub scatter: f64,
}

/// What Algorithm 1 needs from a solver.
pub trait SetSearch {
    /// Short name (`exhaustive`, `exact`, `ga`).
    fn name(&self) -> &'static str;

    /// The closure set of `n` fingers with the largest breaking margin, if any set has closure.
    fn max_margin(
        &mut self,
        table: &PairTable,
        n: usize,
        obs: &mut dyn SearchObserver,
    ) -> Result<Option<MaxMargin>, Cancelled>;

    /// The closure set of `n` fingers whose every neighbour slack exceeds `threshold` with the
    /// least scatter (ties: larger margin, then lexicographic order).
    fn min_scatter(
        &mut self,
        table: &PairTable,
        n: usize,
        threshold: f64,
        kind: ScatterKind,
        obs: &mut dyn SearchObserver,
    ) -> Result<Option<MinScatter>, Cancelled>;
}

/// Which solver `caging plan --solver` uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolverKind {
    /// Every set, with a precomputed pair-slack table.
    Exhaustive,
    /// The exact dynamic programme.
    Exact,
    /// The paper's genetic algorithm.
    Ga,
    /// Exact up to [`AUTO_EXACT_LIMIT`] pivots, the GA beyond.
    #[default]
    Auto,
}

/// Largest pivot count for which `auto` picks the exact solver (about a second at `n = 4`).
pub const AUTO_EXACT_LIMIT: usize = 1200;

impl SolverKind {
    /// Parses `exhaustive|exact|ga|auto`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "exhaustive" => Some(Self::Exhaustive),
            "exact" => Some(Self::Exact),
            "ga" => Some(Self::Ga),
            "auto" => Some(Self::Auto),
            _ => None,
        }
    }

    /// The name used on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Self::Exhaustive => "exhaustive",
            Self::Exact => "exact",
            Self::Ga => "ga",
            Self::Auto => "auto",
        }
    }

    /// The concrete solver `auto` resolves to for `pivots` pivots.
    pub fn resolve(self, pivots: usize) -> Self {
        match self {
            Self::Auto if pivots <= AUTO_EXACT_LIMIT => Self::Exact,
            Self::Auto => Self::Ga,
            other => other,
        }
    }
}

/// Whether candidate `(scatter, margin)` beats the incumbent under the tie rule: less scatter
/// (compared on the table's tie grid, [`PairTable::scatter_key`]), then larger margin; equal
/// values keep the incumbent.
#[inline]
pub(crate) fn better(
    t: &PairTable,
    scatter: f64,
    margin: f64,
    best_scatter: f64,
    best_margin: f64,
) -> bool {
    let (a, b) = (t.scatter_key(scatter), t.scatter_key(best_scatter));
    a < b || (a == b && margin > best_margin)
}
