//! Fitness of a genome and the two phases of one attempt.

use crate::cspace::PairTable;
use crate::margin::{table_scatter, ScatterKind};

/// What a phase optimises.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Phase {
    /// Maximise the breaking margin.
    MaxMargin,
    /// Minimise scatter among sets whose neighbour slacks exceed the threshold.
    MinScatter {
        /// The threshold `τ`.
        threshold: f64,
    },
}

/// Fitness of one genome (larger is better under [`Fitness::beats`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fitness {
    /// Breaking margin from the table (`min` neighbour weight; `−∞` without closure).
    pub margin: f64,
    /// Scatter.
    pub scatter: f64,
    /// Neighbour steps that break closure.
    pub closure_breaks: usize,
    /// Min neighbour slack ignoring closure.
    pub slack: f64,
    /// Scatter on the table's tie grid.
    pub scatter_key: f64,
}

impl Fitness {
    pub(super) fn of(t: &PairTable, g: &[usize], kind: ScatterKind) -> Self {
        let n = g.len();
        let (mut margin, mut slack, mut breaks) = (f64::INFINITY, f64::INFINITY, 0);
        for k in 0..n {
            let (a, b) = (g[k], g[(k + 1) % n]);
            let w = t.weight(a, b);
            margin = margin.min(w);
            slack = slack.min(t.slack(a, b));
            breaks += usize::from(w == f64::NEG_INFINITY);
        }
        let scatter = table_scatter(t, g, kind);
        Self {
            margin,
            scatter,
            closure_breaks: breaks,
            slack,
            scatter_key: t.scatter_key(scatter),
        }
    }

    /// Whether `self` ranks above `other` in `phase`.
    pub fn beats(&self, other: &Fitness, phase: Phase) -> bool {
        match phase {
            Phase::MaxMargin => {
                if self.closure_breaks != other.closure_breaks {
                    return self.closure_breaks < other.closure_breaks;
                }
                if self.closure_breaks > 0 {
                    return self.slack > other.slack;
                }
                self.margin > other.margin
            }
            Phase::MinScatter { threshold } => {
                let fa = self.feasible(threshold);
                let fb = other.feasible(threshold);
                match (fa, fb) {
                    (true, true) => {
                        let (a, b) = (self.scatter_key, other.scatter_key);
                        a < b || (a == b && self.margin > other.margin)
                    }
                    (true, false) => true,
                    (false, true) => false,
                    (false, false) => Fitness::beats(self, other, Phase::MaxMargin),
                }
            }
        }
    }

    /// Whether the genome is a candidate above `threshold`.
    pub fn feasible(&self, threshold: f64) -> bool {
        self.margin > threshold
    }
}
