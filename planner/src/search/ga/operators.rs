//! The GA's operators: seeding, repair, tournament selection, crossover and mutation.

use super::GaRun;

impl GaRun<'_> {
    pub(super) fn seed_population(&mut self) -> Vec<Vec<usize>> {
        let size = self.table.len();
        let seeded = (self.params.population as f64 * self.params.seeded_share).round() as usize;
        (0..self.params.population)
            .map(|k| {
                let genes: Vec<usize> = if k < seeded {
                    let offset = self.rng.uniform(0.0, size as f64);
                    let jitter = self.params.seed_jitter * size as f64 / self.n as f64;
                    (0..self.n)
                        .map(|i| {
                            let x = offset
                                + (i * size) as f64 / self.n as f64
                                + self.rng.uniform(-jitter, jitter);
                            (x.rem_euclid(size as f64) as usize).min(size - 1)
                        })
                        .collect()
                } else {
                    (0..self.n).map(|_| self.rng.below(size)).collect()
                };
                self.repair(genes)
            })
            .collect()
    }

    /// Sorts, removes duplicates and fills up with random distinct pivots.
    pub(super) fn repair(&mut self, mut g: Vec<usize>) -> Vec<usize> {
        g.sort_unstable();
        g.dedup();
        while g.len() < self.n {
            let x = self.rng.below(self.table.len());
            if let Err(pos) = g.binary_search(&x) {
                g.insert(pos, x);
            }
        }
        g
    }

    pub(super) fn tournament(&mut self) -> usize {
        let len = self.population.len();
        let mut best = self.rng.below(len);
        for _ in 1..self.params.tournament {
            let c = self.rng.below(len);
            if self.fitness[c].beats(&self.fitness[best], self.phase) {
                best = c;
            }
        }
        best
    }

    pub(super) fn crossover(&mut self, a: usize, b: usize) -> Vec<usize> {
        let mut pool: Vec<usize> = self.population[a]
            .iter()
            .chain(&self.population[b])
            .copied()
            .collect();
        pool.sort_unstable();
        pool.dedup();
        // Draw n genes from the pool without replacement.
        for i in 0..self.n.min(pool.len()) {
            let j = i + self.rng.below(pool.len() - i);
            pool.swap(i, j);
        }
        pool.truncate(self.n);
        pool
    }

    pub(super) fn mutate(&mut self, g: &mut [usize]) {
        let size = self.table.len() as i64;
        let spacing = size as f64 / self.n as f64;
        let reach = ((self.params.mutation_reach * spacing).floor() as i64).max(1);
        if self
            .rng
            .chance(self.params.mutation_rate * self.params.set_shift_share)
        {
            let d = self.rng.below(2 * reach as usize + 1) as i64 - reach;
            for x in g.iter_mut() {
                *x = (*x as i64 + d).rem_euclid(size) as usize;
            }
        }
        for x in g.iter_mut() {
            if !self.rng.chance(self.params.mutation_rate) {
                continue;
            }
            *x = if self.rng.chance(self.params.jump_rate) {
                self.rng.below(size as usize)
            } else {
                let d = self.rng.below(2 * reach as usize + 1) as i64 - reach;
                (*x as i64 + d).rem_euclid(size) as usize
            };
        }
    }
}
