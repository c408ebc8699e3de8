//! The exact solver: Algorithm 1's two questions answered without enumerating sets.
//!
//! Because a CCW finger set's breaking margin and closure depend only on its neighbour steps
//! (DESIGN §6), a set is a cycle `s = f_1 < f_2 < … < f_n` through the pair table, closed by the
//! step `f_n → s`, with step weights `w(i → j)` (slack, or `−∞` when the normals turn by π or
//! more). For every smallest index `s`:
//! 1. max–min: `best_k[j] = max_i min(best_{k−1}[i], w(i → j))` over `s < i < j`, then close with
//!    `w(j → s)`; starts whose best outgoing step cannot beat the incumbent are skipped;
//! 2. least scatter above `τ`: `cost_k[j] = min_i cost_{k−1}[i] + |p_j − p_i|` over steps with
//!    `w > τ` (ties to the larger running margin), closed with `|p_s − p_j|`.
//!
//! Both are `O(n · N³ / 6)` in the worst case with contiguous inner loops, against `O(N^n)` for
//! enumeration, and add the distances in the same order as [`crate::margin::table_scatter`], so
//! they return the same margin and the same scatter bits as exhaustive search. The pairwise-sum
//! scatter does not decompose over neighbours; for it (and `n ≥ 4`) the solver falls back to the
//! pruned enumeration.

use super::{
    better, check, exhaustive, Cancelled, MaxMargin, MinScatter, SearchObserver, SetSearch,
};
use crate::cspace::PairTable;
use crate::margin::ScatterKind;

/// The exact dynamic-programming solver.
#[derive(Clone, Debug, Default)]
pub struct Exact;

impl SetSearch for Exact {
    fn name(&self) -> &'static str {
        "exact"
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
        if kind == ScatterKind::PairwiseSum && n > 3 {
            return exhaustive::min_scatter(table, n, threshold, kind, obs);
        }
        min_scatter(table, n, threshold, obs)
    }
}

/// Incoming weights, transposed: `w[j * N + i] = w(i → j)`.
fn incoming_weights(t: &PairTable) -> Vec<f64> {
    let n = t.len();
    let mut w = vec![f64::NEG_INFINITY; n * n];
    for i in 0..n {
        for (j, &x) in t.weight_row(i).iter().enumerate() {
            w[j * n + i] = x;
        }
    }
    w
}

#[inline]
fn max_of(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

#[inline]
fn min_of(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

/// The largest breaking margin of any closure `n`-set, with one set attaining it.
///
/// Starts are visited in decreasing order of their best possible value (the better of their
/// best outgoing and incoming steps), after a lower bound from evenly spaced sets; a start
/// whose bound cannot beat the incumbent is skipped, and only path ends whose value still beats
/// it are extended.
pub fn max_margin(
    t: &PairTable,
    n: usize,
    obs: &dyn SearchObserver,
) -> Result<Option<MaxMargin>, Cancelled> {
    let size = t.len();
    if n < 3 || n > size {
        return Ok(None);
    }
    let win = incoming_weights(t);
    let (mut best, mut best_set) = evenly_spaced_bound(t, n);
    let mut starts: Vec<(f64, usize)> = (0..=size - n)
        .map(|s| {
            let out_best = t.weight_row(s)[s + 1..]
                .iter()
                .fold(f64::NEG_INFINITY, |a, &b| max_of(a, b));
            let in_best = win[s * size + s + 1..(s + 1) * size]
                .iter()
                .fold(f64::NEG_INFINITY, |a, &b| max_of(a, b));
            (min_of(out_best, in_best), s)
        })
        .collect();
    starts.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    // val[k][j]: best min-weight of a path s → … → j with k steps (k = 1..n−1).
    let mut val = vec![vec![f64::NEG_INFINITY; size]; n];
    for &(ub, s) in &starts {
        if ub <= best {
            break;
        }
        check(obs)?;
        let row = t.weight_row(s);
        val[1][s + 1..].copy_from_slice(&row[s + 1..]);
        for k in 2..n {
            let (done, rest) = val.split_at_mut(k);
            let (prev, cur) = (&done[k - 1], &mut rest[0]);
            let lo = s + k - 1;
            for j in s + k..=size - (n - k) {
                cur[j] = max_min_dot(&prev[lo..j], &win[j * size + lo..j * size + j]);
            }
        }
        for j in s + n - 1..size {
            let closed = min_of(val[n - 1][j], t.weight(j, s));
            if closed > best {
                best = closed;
                best_set = backtrack_max(t, &val, s, j, n);
            }
        }
    }
    Ok((!best_set.is_empty()).then_some(MaxMargin {
        fingers: best_set,
        margin: best,
    }))
}

/// `max_i min(a[i], b[i])`, in four independent lanes so the compiler can vectorise it.
#[inline]
fn max_min_dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [f64::NEG_INFINITY; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            acc[l] = max_of(acc[l], min_of(x[l], y[l]));
        }
    }
    let mut m = max_of(max_of(acc[0], acc[1]), max_of(acc[2], acc[3]));
    for (x, y) in ra.iter().zip(rb) {
        m = max_of(m, min_of(*x, *y));
    }
    m
}

/// `min_i prev[i] + row[i]` over the increasing indices `alive` below `row.len()`.
#[inline]
fn min_plus_dot(prev: &[f64], row: &[f64], alive: &[usize]) -> f64 {
    let end = alive.partition_point(|&i| i < row.len());
    let mut acc = [f64::INFINITY; 4];
    let chunks = alive[..end].chunks_exact(4);
    let rest = chunks.remainder();
    for c in chunks {
        for l in 0..4 {
            acc[l] = min_of(acc[l], prev[c[l]] + row[c[l]]);
        }
    }
    let mut m = min_of(min_of(acc[0], acc[1]), min_of(acc[2], acc[3]));
    for &i in rest {
        m = min_of(m, prev[i] + row[i]);
    }
    m
}

/// A lower bound from sets of `n` pivots spaced `N / n` apart, at every offset.
fn evenly_spaced_bound(t: &PairTable, n: usize) -> (f64, Vec<usize>) {
    let size = t.len();
    let mut best = (f64::NEG_INFINITY, Vec::new());
    for offset in 0..size.div_ceil(n) {
        let set: Vec<usize> = (0..n).map(|k| offset + k * size / n).collect();
        if set.windows(2).any(|w| w[0] >= w[1]) || set[n - 1] >= size {
            continue;
        }
        let b = (0..n)
            .map(|k| t.weight(set[k], set[(k + 1) % n]))
            .fold(f64::INFINITY, min_of);
        if b > best.0 {
            best = (b, set);
        }
    }
    best
}

/// Recovers a path attaining `val[n−1][last]` by matching values backwards.
fn backtrack_max(t: &PairTable, val: &[Vec<f64>], s: usize, last: usize, n: usize) -> Vec<usize> {
    let mut set = vec![0; n];
    set[0] = s;
    set[n - 1] = last;
    let mut j = last;
    for k in (2..n).rev() {
        let target = val[k][j];
        let i = (s + k - 1..j)
            .find(|&i| min_of(val[k - 1][i], t.weight(i, j)) == target)
            .expect("a predecessor attains the value");
        set[k - 1] = i;
        j = i;
    }
    set
}

/// The least-perimeter closure `n`-set whose neighbour slacks all exceed `threshold`.
pub fn min_scatter(
    t: &PairTable,
    n: usize,
    threshold: f64,
    obs: &dyn SearchObserver,
) -> Result<Option<MinScatter>, Cancelled> {
    let size = t.len();
    if n < 3 || n > size {
        return Ok(None);
    }
    let inf = f64::INFINITY;
    // Masked incoming distances: md[j * N + i] = |p_j − p_i| when w(i → j) > threshold.
    let mut md = vec![inf; size * size];
    for i in 0..size {
        for (j, &w) in t.weight_row(i).iter().enumerate() {
            if w > threshold {
                md[j * size + i] = t.dist(i, j);
            }
        }
    }
    let quantum = crate::kernel::SCATTER_REL_TOL * t.scale();
    let mut cost = vec![vec![inf; size]; n];
    let mut marg = vec![vec![f64::NEG_INFINITY; size]; n];
    let mut best: Option<MinScatter> = None;
    let mut alive: Vec<usize> = Vec::with_capacity(size);
    for s in 0..=size - n {
        check(obs)?;
        for j in s + 1..size {
            let ok = md[j * size + s] < inf;
            cost[1][j] = if ok { t.dist(s, j) } else { inf };
            marg[1][j] = if ok {
                t.weight(s, j)
            } else {
                f64::NEG_INFINITY
            };
        }
        // Partial paths that cannot reach the incumbent's tie cell are not extended.
        let bound = best.as_ref().map_or(inf, |b| b.scatter + 2.0 * quantum);
        for k in 2..n {
            let (done, rest) = cost.split_at_mut(k);
            let (prev, cur) = (&done[k - 1], &mut rest[0]);
            alive.clear();
            alive.extend((s + k - 1..size).filter(|&i| prev[i] < bound));
            for j in s + k..=size - (n - k) {
                let mj = &md[j * size..j * size + j];
                let mut c = min_plus_dot(prev, mj, &alive);
                // Among steps on the least tie-grid cost, keep the larger running margin (then
                // the lesser cost), as the exhaustive tie rule does for whole sets.
                let mut m = f64::NEG_INFINITY;
                if c < inf {
                    let key = t.scatter_key(c);
                    let near = c + 2.0 * quantum;
                    let mut cm = inf;
                    for &i in &alive {
                        if i >= j {
                            break;
                        }
                        let ci = prev[i] + mj[i];
                        if ci <= near && t.scatter_key(ci) == key {
                            let mi = min_of(marg[k - 1][i], t.weight(i, j));
                            if mi > m || (mi == m && ci < cm) {
                                m = mi;
                                cm = ci;
                            }
                        }
                    }
                    c = cm;
                }
                cur[j] = c;
                marg[k][j] = m;
            }
        }
        for j in s + n - 1..size {
            if cost[n - 1][j] == inf || md[s * size + j] == inf {
                continue;
            }
            let total = cost[n - 1][j] + t.dist(j, s);
            let margin = min_of(marg[n - 1][j], t.weight(j, s));
            let wins = best
                .as_ref()
                .is_none_or(|b| better(t, total, margin, b.scatter, b.margin));
            if wins {
                let fingers = backtrack_scatter(t, &cost, &marg, &md, s, j, n);
                best = Some(MinScatter {
                    fingers,
                    margin,
                    scatter: total,
                });
            }
        }
    }
    Ok(best)
}

fn backtrack_scatter(
    t: &PairTable,
    cost: &[Vec<f64>],
    marg: &[Vec<f64>],
    md: &[f64],
    s: usize,
    last: usize,
    n: usize,
) -> Vec<usize> {
    let size = t.len();
    let mut set = vec![0; n];
    set[0] = s;
    set[n - 1] = last;
    let mut j = last;
    for k in (2..n).rev() {
        let i = (s + k - 1..j)
            .find(|&i| {
                cost[k - 1][i] + md[j * size + i] == cost[k][j]
                    && min_of(marg[k - 1][i], t.weight(i, j)) == marg[k][j]
            })
            .expect("a predecessor attains the cost");
        set[k - 1] = i;
        j = i;
    }
    set
}
