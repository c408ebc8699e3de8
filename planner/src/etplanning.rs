//! Algorithm 1 of the paper (etPlanning), with the τ rule of DESIGN §3.
//!
//! For `n = n_min, n_min + 1, …, n_max`:
//! 1. `gmax_n = max b(F)` over all `n`-sets with closure;
//! 2. `τ_n = max(α · gmax_n, τ_abs)`; the candidate set is `𝒟_n = {F : b(F) > τ_n}`;
//! 3. if `𝒟_n` is empty (only when `gmax_n ≤ τ_abs`), try `n + 1`;
//! 4. otherwise the plan is `argmin_{F ∈ 𝒟_n} s(F)`; its margin lies in `(τ_n, gmax_n]`.
//!
//! A set passes only when `b > τ_n + MARGIN_REL_TOL · scale`, so margins that equal the
//! threshold mathematically are rejected whatever the rounding.

use crate::cspace::PairTable;
use crate::kernel::MARGIN_REL_TOL;
use crate::margin::ScatterKind;
use crate::search::{Cancelled, MaxMargin, MinScatter, SearchObserver, SetSearch};
use crate::tau::{TauContext, TauError, TauRule, Threshold};
use serde::Serialize;
use std::time::Instant;

/// One finger count tried by Algorithm 1.
#[derive(Clone, Debug, PartialEq)]
pub struct Attempt {
    /// Finger count `n`.
    pub fingers: usize,
    /// `gmax_n` (`None` when no `n`-set has closure).
    pub global_max: Option<f64>,
    /// A set attaining `gmax_n`.
    pub best_set: Option<Vec<usize>>,
    /// The threshold (absent when no set has closure).
    pub threshold: Option<Threshold>,
    /// Whether `𝒟_n` is non-empty, so the plan uses `n` fingers.
    pub accepted: bool,
    /// The least-scatter candidate, when accepted.
    pub chosen: Option<MinScatter>,
    /// Wall time of the attempt, in milliseconds.
    pub millis: f64,
    /// Why a hull plan of this attempt was not accepted (concave targets: no re-searched set
    /// certified on the true object), absent otherwise.
    pub note: Option<String>,
}

/// Why no cage was found.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum NoCageReason {
    /// No set of any tried size has closure (normals never positively span the plane).
    NoClosure,
    /// Some sets have closure, but no margin exceeds its threshold.
    BelowThreshold {
        /// Best margin over all attempts.
        best_margin: f64,
        /// Threshold of that attempt.
        tau: f64,
        /// Its finger count.
        fingers: usize,
    },
}

impl std::fmt::Display for NoCageReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NoCageReason::NoClosure => write!(f, "no finger set has closure"),
            NoCageReason::BelowThreshold {
                best_margin,
                tau,
                fingers,
            } => write!(
                f,
                "the best margin {best_margin:.6} ({fingers} fingers) does not exceed τ = {tau:.6}"
            ),
        }
    }
}

/// The result of Algorithm 1 on one pair table.
#[derive(Clone, Debug, PartialEq)]
pub enum Selection {
    /// A cage: the chosen set and the accepted attempt's index.
    Caged {
        /// The chosen set (margin in `(τ, gmax]`, least scatter).
        chosen: MinScatter,
        /// Index into the attempts.
        attempt: usize,
    },
    /// No cage; the best attempt and why.
    NoCage {
        /// The set with the best margin over all attempts, if any has closure.
        best: Option<MaxMargin>,
        /// Why.
        reason: NoCageReason,
    },
}

/// What Algorithm 1 reports while it runs: its attempts, and (as a [`SearchObserver`]) the
/// searches' generations and cancellation. `()` observes nothing.
pub trait AttemptObserver: SearchObserver {
    /// One attempt of Algorithm 1, when it is decided.
    fn attempt(&mut self, _attempt: &Attempt) {}
}

impl AttemptObserver for () {}

/// Why Algorithm 1 stopped without a selection.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EtError {
    /// The τ rule could not be applied.
    #[error(transparent)]
    Tau(#[from] TauError),
    /// The observer cancelled the search.
    #[error(transparent)]
    Cancelled(#[from] Cancelled),
}

/// Parameters of Algorithm 1.
#[derive(Clone, Debug, PartialEq)]
pub struct EtParams {
    /// Smallest finger count (≥ 3).
    pub min_fingers: usize,
    /// Largest finger count (≤ 6).
    pub max_fingers: usize,
    /// The τ rule.
    pub tau: TauRule,
    /// Scatter to minimise.
    pub scatter: ScatterKind,
}

/// Runs Algorithm 1 over the pair table with `solver`; records every attempt.
pub fn et_planning(
    table: &PairTable,
    params: &EtParams,
    ctx: &TauContext,
    solver: &mut dyn SetSearch,
    obs: &mut dyn AttemptObserver,
) -> Result<(Vec<Attempt>, Selection), EtError> {
    et_planning_gated(table, params, ctx, solver, obs, &mut |_| Ok(()))
}

/// Algorithm 1 where each attempt's least-scatter set must also pass `gate` (concave targets:
/// its re-searched set certified on the true object, DESIGN §4). A refused set leaves the
/// attempt not accepted, with the gate's reason as its note, and the next finger count is
/// tried. `et_planning` is this with a gate that accepts everything.
pub fn et_planning_gated(
    table: &PairTable,
    params: &EtParams,
    ctx: &TauContext,
    solver: &mut dyn SetSearch,
    obs: &mut dyn AttemptObserver,
    gate: &mut dyn FnMut(&MinScatter) -> Result<(), String>,
) -> Result<(Vec<Attempt>, Selection), EtError> {
    let tol = MARGIN_REL_TOL * table.scale();
    let mut attempts = Vec::new();
    let mut best_overall: Option<(MaxMargin, Threshold)> = None;
    for n in params.min_fingers..=params.max_fingers {
        let start = Instant::now();
        let max = solver.max_margin(table, n, obs)?;
        let mut attempt = Attempt {
            fingers: n,
            global_max: max.as_ref().map(|m| m.margin),
            best_set: max.as_ref().map(|m| m.fingers.clone()),
            threshold: None,
            accepted: false,
            chosen: None,
            millis: 0.0,
            note: None,
        };
        if let Some(max) = max {
            let threshold = params.tau.threshold(max.margin, ctx)?;
            attempt.threshold = Some(threshold);
            if max.margin > threshold.tau + tol {
                let chosen =
                    solver.min_scatter(table, n, threshold.tau + tol, params.scatter, obs)?;
                attempt.accepted = chosen.is_some();
                if let Some(c) = &chosen {
                    if let Err(note) = gate(c) {
                        attempt.accepted = false;
                        attempt.note = Some(note);
                    }
                }
                attempt.chosen = chosen;
            }
            let improves = best_overall
                .as_ref()
                .is_none_or(|(b, _)| max.margin > b.margin);
            if improves {
                best_overall = Some((max, threshold));
            }
        }
        attempt.millis = start.elapsed().as_secs_f64() * 1e3;
        obs.attempt(&attempt);
        let chosen = attempt.chosen.clone().filter(|_| attempt.accepted);
        attempts.push(attempt);
        if let Some(chosen) = chosen {
            let index = attempts.len() - 1;
            return Ok((
                attempts,
                Selection::Caged {
                    chosen,
                    attempt: index,
                },
            ));
        }
    }
    let selection = match best_overall {
        None => Selection::NoCage {
            best: None,
            reason: NoCageReason::NoClosure,
        },
        Some((best, t)) => Selection::NoCage {
            reason: NoCageReason::BelowThreshold {
                best_margin: best.margin,
                tau: t.tau,
                fingers: best.fingers.len(),
            },
            best: Some(best),
        },
    };
    Ok((attempts, selection))
}
