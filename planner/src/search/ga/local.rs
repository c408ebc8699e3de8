//! The local search on the elites: the "improved GA" of the paper's conclusion, which climbs
//! the plateaus of a max–min fitness.

use super::{Fitness, GaRun};

impl GaRun<'_> {
    /// Coordinate ascent: each gene in turn moves to the best pivot strictly between its two
    /// neighbours (the others fixed), for at most `local_search` passes while that helps.
    pub(super) fn local_search(&self, mut g: Vec<usize>, mut f: Fitness) -> Vec<usize> {
        let size = self.table.len();
        let n = self.n;
        for _ in 0..self.params.local_search {
            let mut improved = false;
            for k in 0..n {
                let (prev, next) = (g[(k + n - 1) % n], g[(k + 1) % n]);
                let span = (next + size - prev) % size;
                for step in 1..span.max(1) {
                    let x = (prev + step) % size;
                    if x == g[k] {
                        continue;
                    }
                    let mut c = g.clone();
                    c[k] = x;
                    c.sort_unstable();
                    let fc = Fitness::of(self.table, &c, self.kind);
                    if fc.beats(&f, self.phase) {
                        g = c;
                        f = fc;
                        improved = true;
                    }
                }
            }
            // Coordinated moves: a neighbour pair, or the whole set, shifted together.
            let w = self.params.local_shift as i64;
            for d in (-w..=w).filter(|&d| d != 0) {
                for k in 0..=n {
                    let mut c = g.clone();
                    let members: Vec<usize> = if k == n {
                        (0..n).collect()
                    } else {
                        vec![k, (k + 1) % n]
                    };
                    for &m in &members {
                        c[m] = (c[m] as i64 + d).rem_euclid(size as i64) as usize;
                    }
                    c.sort_unstable();
                    if c.windows(2).any(|w| w[0] == w[1]) {
                        continue;
                    }
                    let fc = Fitness::of(self.table, &c, self.kind);
                    if fc.beats(&f, self.phase) {
                        g = c;
                        f = fc;
                        improved = true;
                    }
                }
            }
            if !improved {
                break;
            }
        }
        g
    }
}
