//! Exhaustive search over all `n`-sets of pivots with the pair table (the paper's baseline).
//!
//! Sets are enumerated depth-first in lexicographic order. A branch is cut only when no
//! completion can change the answer: for the maximum margin, when the running minimum slack is
//! already no better than the incumbent; for the least scatter, when a neighbour step fails the
//! threshold or closure, or the partial scatter already reaches the incumbent's.

use super::{better, check, Cancelled, MaxMargin, MinScatter, SearchObserver, SetSearch};
use crate::cspace::PairTable;
use crate::margin::{table_scatter, ScatterKind};

/// The exhaustive solver.
#[derive(Clone, Debug, Default)]
pub struct Exhaustive;

impl SetSearch for Exhaustive {
    fn name(&self) -> &'static str {
        "exhaustive"
    }

    fn max_margin(
        &mut self,
        table: &PairTable,
        n: usize,
        obs: &mut dyn SearchObserver,
    ) -> Result<Option<MaxMargin>, Cancelled> {
        max_margin(table, n, obs)
    }

    fn min_scatter(
        &mut self,
        table: &PairTable,
        n: usize,
        threshold: f64,
        kind: ScatterKind,
        obs: &mut dyn SearchObserver,
    ) -> Result<Option<MinScatter>, Cancelled> {
        min_scatter(table, n, threshold, kind, obs)
    }
}

/// The closure set with the largest breaking margin (the first in lexicographic order on ties).
pub fn max_margin(
    table: &PairTable,
    n: usize,
    obs: &dyn SearchObserver,
) -> Result<Option<MaxMargin>, Cancelled> {
    let size = table.len();
    if n < 3 || n > size {
        return Ok(None);
    }
    let mut set = vec![0usize; n];
    let mut best = (f64::NEG_INFINITY, Vec::new());
    for first in 0..=size - n {
        check(obs)?;
        set[0] = first;
        max_rec(table, n, 1, f64::INFINITY, &mut set, &mut best);
    }
    Ok((!best.1.is_empty()).then_some(MaxMargin {
        fingers: best.1,
        margin: best.0,
    }))
}

fn max_rec(
    t: &PairTable,
    n: usize,
    depth: usize,
    running: f64,
    set: &mut [usize],
    best: &mut (f64, Vec<usize>),
) {
    let last = set[depth - 1];
    for next in last + 1..=t.len() - (n - depth) {
        let m = running.min(t.weight(last, next));
        if m <= best.0 {
            continue;
        }
        set[depth] = next;
        if depth + 1 == n {
            let closed = m.min(t.weight(next, set[0]));
            if closed > best.0 {
                *best = (closed, set.to_vec());
            }
        } else {
            max_rec(t, n, depth + 1, m, set, best);
        }
    }
}

/// The least-scatter closure set whose neighbour slacks all exceed `threshold`.
pub fn min_scatter(
    table: &PairTable,
    n: usize,
    threshold: f64,
    kind: ScatterKind,
    obs: &dyn SearchObserver,
) -> Result<Option<MinScatter>, Cancelled> {
    let mut best: Option<MinScatter> = None;
    for_each_candidate(
        table,
        n,
        threshold,
        kind,
        obs,
        &mut |set, margin, scatter, bound| {
            let wins = match &best {
                None => true,
                Some(b) => better(table, scatter, margin, b.scatter, b.margin),
            };
            if wins {
                best = Some(MinScatter {
                    fingers: set.to_vec(),
                    margin,
                    scatter,
                });
            }
            *bound = best.as_ref().map_or(f64::INFINITY, |b| b.scatter);
        },
    )?;
    Ok(best)
}

/// Up to `limit` candidate sets (margin above `threshold`) with the least scatter, sorted by
/// scatter: Algorithm 1's candidate set `𝒟_n` as the viewer's table shows it.
pub fn candidates(
    table: &PairTable,
    n: usize,
    threshold: f64,
    kind: ScatterKind,
    limit: usize,
    obs: &dyn SearchObserver,
) -> Result<Vec<MinScatter>, Cancelled> {
    let mut out: Vec<MinScatter> = Vec::new();
    for_each_candidate(
        table,
        n,
        threshold,
        kind,
        obs,
        &mut |set, margin, scatter, bound| {
            out.push(MinScatter {
                fingers: set.to_vec(),
                margin,
                scatter,
            });
            if out.len() >= 2 * limit.max(1) {
                out.sort_by(|a, b| {
                    let (ka, kb) = (table.scatter_key(a.scatter), table.scatter_key(b.scatter));
                    ka.total_cmp(&kb).then(b.margin.total_cmp(&a.margin))
                });
                out.truncate(limit);
                *bound = out.last().map_or(f64::INFINITY, |c| c.scatter).next_up();
            }
        },
    )?;
    out.sort_by(|a, b| {
        let (ka, kb) = (table.scatter_key(a.scatter), table.scatter_key(b.scatter));
        ka.total_cmp(&kb).then(b.margin.total_cmp(&a.margin))
    });
    out.truncate(limit);
    Ok(out)
}

/// A candidate visitor: `(set, margin, scatter, bound)`; it may lower the bound to prune.
type Visitor<'v> = dyn FnMut(&[usize], f64, f64, &mut f64) + 'v;

/// Calls `visit(set, margin, scatter, bound)` for every candidate set in lexicographic order
/// whose partial scatter stays below `*bound` (the visitor may lower the bound to prune).
fn for_each_candidate(
    table: &PairTable,
    n: usize,
    threshold: f64,
    kind: ScatterKind,
    obs: &dyn SearchObserver,
    visit: &mut Visitor<'_>,
) -> Result<(), Cancelled> {
    let size = table.len();
    if n < 3 || n > size {
        return Ok(());
    }
    let mut set = vec![0usize; n];
    let mut bound = f64::INFINITY;
    let mut ctx = Ctx {
        t: table,
        n,
        threshold,
        kind,
        visit,
        bound: &mut bound,
    };
    for first in 0..=size - n {
        check(obs)?;
        set[0] = first;
        scatter_rec(&mut ctx, 1, f64::INFINITY, 0.0, &mut set);
    }
    Ok(())
}

struct Ctx<'a> {
    t: &'a PairTable,
    n: usize,
    threshold: f64,
    kind: ScatterKind,
    visit: &'a mut Visitor<'a>,
    bound: &'a mut f64,
}

fn scatter_rec(c: &mut Ctx<'_>, depth: usize, running: f64, partial: f64, set: &mut [usize]) {
    let last = set[depth - 1];
    for next in last + 1..=c.t.len() - (c.n - depth) {
        let w = c.t.weight(last, next);
        if w <= c.threshold {
            continue;
        }
        let added = match c.kind {
            ScatterKind::Perimeter => c.t.dist(last, next),
            ScatterKind::PairwiseSum => set[..depth].iter().map(|&a| c.t.dist(a, next)).sum(),
        };
        let partial = partial + added;
        // More positive distances follow below a non-leaf, so reaching the bound is final.
        if depth + 1 < c.n && partial >= *c.bound {
            continue;
        }
        set[depth] = next;
        let m = running.min(w);
        if depth + 1 == c.n {
            let wc = c.t.weight(next, set[0]);
            if wc <= c.threshold {
                continue;
            }
            // Recompute in the canonical order so every solver reports the same bits.
            let s = table_scatter(c.t, set, c.kind);
            if c.t.scatter_key(s) <= c.t.scatter_key(*c.bound) {
                (c.visit)(set, m.min(wc), s, c.bound);
            }
        } else {
            scatter_rec(c, depth + 1, m, partial, set);
        }
    }
}
