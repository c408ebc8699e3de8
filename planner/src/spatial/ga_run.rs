//! One running phase of the spatial GA ([`super::ga`]): population, scores (memoised),
//! selection, crossover, mutation, repair and the elites' local search, steppable.

use super::ga::{ranks_above, SpatialGaOutcome, SpatialGaParams, SpatialGaSnapshot};
use super::margin::{Score, SpatialProblem};
use crate::rng::Rng;
use crate::search::ga::{GenerationReport, Phase, Termination};
use crate::search::SearchObserver;
use std::collections::HashMap;

/// A running GA phase over one problem.
pub struct SpatialGaRun<'p> {
    problem: &'p SpatialProblem,
    n: usize,
    params: SpatialGaParams,
    phase: Phase,
    rng: Rng,
    near: Vec<Vec<usize>>,
    memo: HashMap<Vec<usize>, Score>,
    population: Vec<Vec<usize>>,
    scores: Vec<Score>,
    generation: usize,
    best: (Vec<usize>, Score),
    found_at: usize,
    since_improvement: usize,
    /// Generation counter offset over all phases (the recordings' `generation` timeline).
    pub index_offset: usize,
    /// Threads that score new genomes (scores are pure functions of the set, memoised in
    /// order, so the run does not depend on it).
    threads: usize,
}

/// Fewest new genomes worth starting threads for.
const PARALLEL_MIN: usize = 2;

/// Fewest hull facets for which scoring runs on several threads: a score costs a few depth
/// LPs over every facet, and below this (the box's 6, the cylinder's 98 facets) waking threads
/// costs more than it saves (measured with `--bench spatial`).
const PARALLEL_FACETS: usize = 256;

const WORST: Score = Score {
    tier: 0,
    value: f64::NEG_INFINITY,
    scatter: f64::INFINITY,
    spread: f64::NEG_INFINITY,
};

impl<'p> SpatialGaRun<'p> {
    /// A phase over `n`-sets, from `initial` (e.g. the previous phase's population) or a new
    /// seeded population.
    pub fn new(
        problem: &'p SpatialProblem,
        n: usize,
        phase: Phase,
        params: &SpatialGaParams,
        rng: Rng,
        initial: Option<Vec<Vec<usize>>>,
    ) -> Self {
        let mut run = Self {
            problem,
            n,
            params: params.clone(),
            phase,
            rng,
            near: nearest_pivots(problem, params.neighbours),
            memo: HashMap::new(),
            population: Vec::new(),
            scores: Vec::new(),
            generation: 0,
            best: (Vec::new(), WORST),
            found_at: 0,
            since_improvement: 0,
            index_offset: 0,
            threads: if problem.polytope().facets().len() >= PARALLEL_FACETS {
                crate::replay::default_threads()
            } else {
                1
            },
        };
        run.population = match initial {
            Some(p) if !p.is_empty() => p,
            _ => run.seed_population(),
        };
        run.evaluate();
        run
    }

    /// The run with `threads` scoring threads (at least 1); the same results for any count.
    pub fn with_threads(mut self, threads: usize) -> Self {
        self.threads = threads.max(1);
        self
    }

    /// Scores every set of `sets` not memoised yet, on the run's threads, and memoises them in
    /// the order given.
    fn score_all(&mut self, sets: &[Vec<usize>]) {
        let mut todo: Vec<&Vec<usize>> = sets
            .iter()
            .filter(|g| !self.memo.contains_key(*g))
            .collect();
        todo.sort_unstable();
        todo.dedup();
        let problem = self.problem;
        let threads = if todo.len() >= PARALLEL_MIN {
            self.threads
        } else {
            1
        };
        let fresh = crate::replay::parallel_map(todo.len(), threads, |k| {
            problem.score(todo[k], f64::NEG_INFINITY)
        });
        for (g, s) in todo.into_iter().zip(fresh) {
            self.memo.insert(g.clone(), s);
        }
    }

    fn score(&mut self, g: &[usize]) -> Score {
        if let Some(s) = self.memo.get(g) {
            return *s;
        }
        let s = self.problem.score(g, f64::NEG_INFINITY);
        self.memo.insert(g.to_vec(), s);
        s
    }

    fn above(&self, a: &Score, b: &Score) -> bool {
        ranks_above(self.problem, a, b, self.phase)
    }

    fn seed_population(&mut self) -> Vec<Vec<usize>> {
        let size = self.problem.pivots().len();
        (0..self.params.population)
            .map(|k| {
                let genes = if k % 2 == 0 {
                    self.spread_set()
                } else {
                    (0..self.n).map(|_| self.rng.below(size)).collect()
                };
                self.repair(genes)
            })
            .collect()
    }

    /// A random start, then repeatedly one of the three pivots farthest from those chosen.
    fn spread_set(&mut self) -> Vec<usize> {
        let piv = self.problem.pivots();
        let mut set = vec![self.rng.below(piv.len())];
        while set.len() < self.n.min(piv.len()) {
            let mut far: Vec<(f64, usize)> = (0..piv.len())
                .filter(|i| !set.contains(i))
                .map(|i| {
                    let d = set
                        .iter()
                        .map(|&j| (piv[i].contact - piv[j].contact).norm())
                        .fold(f64::INFINITY, f64::min);
                    (d, i)
                })
                .collect();
            far.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
            let pick = self.rng.below(far.len().min(3));
            set.push(far[pick].1);
        }
        set
    }

    fn repair(&mut self, mut g: Vec<usize>) -> Vec<usize> {
        g.sort_unstable();
        g.dedup();
        let size = self.problem.pivots().len();
        while g.len() < self.n {
            let x = self.rng.below(size);
            if let Err(pos) = g.binary_search(&x) {
                g.insert(pos, x);
            }
        }
        g
    }

    fn evaluate(&mut self) {
        let pop = std::mem::take(&mut self.population);
        self.score_all(&pop);
        self.scores = pop.iter().map(|g| self.score(g)).collect();
        self.population = pop;
        let mut improved = false;
        for k in 0..self.population.len() {
            if self.best.0.is_empty() || self.above(&self.scores[k], &self.best.1) {
                self.best = (self.population[k].clone(), self.scores[k]);
                improved = true;
            }
        }
        if improved {
            self.found_at = self.generation;
            self.since_improvement = 0;
        } else {
            self.since_improvement += 1;
        }
    }

    fn ranked(&self) -> Vec<usize> {
        let mut idx: Vec<usize> = (0..self.population.len()).collect();
        idx.sort_by(|&a, &b| {
            let (sa, sb) = (&self.scores[a], &self.scores[b]);
            if self.above(sa, sb) {
                std::cmp::Ordering::Less
            } else if self.above(sb, sa) {
                std::cmp::Ordering::Greater
            } else {
                a.cmp(&b)
            }
        });
        idx
    }

    fn tournament(&mut self) -> usize {
        let len = self.population.len();
        let mut best = self.rng.below(len);
        for _ in 1..self.params.tournament {
            let c = self.rng.below(len);
            if self.above(&self.scores[c], &self.scores[best]) {
                best = c;
            }
        }
        best
    }

    fn crossover(&mut self, a: usize, b: usize) -> Vec<usize> {
        let mut pool: Vec<usize> = self.population[a]
            .iter()
            .chain(&self.population[b])
            .copied()
            .collect();
        pool.sort_unstable();
        pool.dedup();
        for i in 0..self.n.min(pool.len()) {
            let j = i + self.rng.below(pool.len() - i);
            pool.swap(i, j);
        }
        pool.truncate(self.n);
        pool
    }

    fn mutate(&mut self, g: &mut [usize]) {
        let size = self.problem.pivots().len();
        for x in g.iter_mut() {
            if !self.rng.chance(self.params.mutation_rate) {
                continue;
            }
            let near = &self.near[*x];
            *x = if near.is_empty() || self.rng.chance(self.params.jump_rate) {
                self.rng.below(size)
            } else {
                near[self.rng.below(near.len())]
            };
        }
    }

    /// Each finger in turn moved to a better near pivot, the others fixed, while that helps.
    fn local_search(&mut self, mut g: Vec<usize>, mut s: Score) -> Vec<usize> {
        for _ in 0..self.params.local_search {
            let mut improved = false;
            for k in 0..self.n {
                // The moves of finger `k`, tried in order: the first improvement wins.
                let moves: Vec<Vec<usize>> = self.near[g[k]]
                    .iter()
                    .filter(|q| !g.contains(q))
                    .map(|&q| {
                        let mut c = g.clone();
                        c[k] = q;
                        c.sort_unstable();
                        c
                    })
                    .collect();
                // Scoring them all ahead is speculative (the moves after the first improvement
                // are not needed): worth it only when threads share the work.
                if self.threads > 1 {
                    self.score_all(&moves);
                }
                for c in moves {
                    let sc = self.score(&c);
                    if self.above(&sc, &s) {
                        (g, s) = (c, sc);
                        improved = true;
                        break;
                    }
                }
            }
            if !improved {
                break;
            }
        }
        g
    }

    /// Advances one generation and reports it.
    pub fn step(&mut self) -> GenerationReport {
        let ranked = self.ranked();
        let mut next: Vec<Vec<usize>> = Vec::with_capacity(self.params.population);
        for &i in ranked.iter().take(self.params.elitism) {
            let g = self.local_search(self.population[i].clone(), self.scores[i]);
            if !next.contains(&g) {
                next.push(g);
            }
        }
        let top = (0..self.population.len()).fold(0, |b, i| {
            if self.scores[i].beats(&self.scores[b]) {
                i
            } else {
                b
            }
        });
        if !next.contains(&self.population[top]) {
            next.push(self.population[top].clone());
        }
        while next.len() < self.params.population {
            let a = self.tournament();
            let mut child = if self.rng.chance(self.params.crossover_rate) {
                let b = self.tournament();
                self.crossover(a, b)
            } else {
                self.population[a].clone()
            };
            self.mutate(&mut child);
            let child = self.repair(child);
            next.push(child);
        }
        self.population = next;
        self.generation += 1;
        self.evaluate();
        self.report()
    }

    /// The current generation as a report.
    pub fn report(&self) -> GenerationReport {
        let margins: Vec<f64> = self.scores.iter().filter_map(Score::margin).collect();
        let mean = if margins.is_empty() {
            f64::NAN
        } else {
            margins.iter().sum::<f64>() / margins.len() as f64
        };
        let mut distinct = self.population.clone();
        distinct.sort();
        distinct.dedup();
        let best_scatter = match self.phase {
            Phase::MaxMargin => self.best.1.scatter,
            Phase::MinScatter { threshold } => match self.best.1.margin() {
                Some(m) if m > threshold => self.best.1.scatter,
                _ => f64::NAN,
            },
        };
        GenerationReport {
            index: self.index_offset + self.generation,
            generation: self.generation,
            fingers: self.n,
            phase: self.phase,
            best_margin: margins.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            mean_margin: mean,
            best_scatter,
            diversity: distinct.len() as f64 / self.population.len().max(1) as f64,
            best: self.best.0.clone(),
            population: self.population.clone(),
        }
    }

    /// Runs until `term` (or until `rec` is cancelled), reporting every generation to `rec`.
    pub fn run(&mut self, term: Termination, rec: &mut dyn SearchObserver) -> SpatialGaOutcome {
        rec.generation(&self.report());
        while self.generation < term.max_generations
            && self.since_improvement < term.stagnation
            && !rec.cancelled()
        {
            let r = self.step();
            rec.generation(&r);
        }
        let (best, generations, found_at) = (self.best.clone(), self.generation, self.found_at);
        if self.since_improvement >= term.stagnation {
            SpatialGaOutcome::Converged {
                best,
                generations,
                found_at,
            }
        } else {
            SpatialGaOutcome::MaxGenerations {
                best,
                generations,
                found_at,
            }
        }
    }

    /// The phase's state.
    pub fn snapshot(&self) -> SpatialGaSnapshot {
        SpatialGaSnapshot {
            generation: self.generation,
            phase: self.phase,
            population: self
                .population
                .iter()
                .cloned()
                .zip(self.scores.iter().copied())
                .collect(),
            best: self.best.clone(),
        }
    }

    /// Generations run so far in this phase.
    pub fn generation(&self) -> usize {
        self.generation
    }

    /// The random stream and the population, for a following phase.
    pub fn into_parts(self) -> (Rng, Vec<Vec<usize>>) {
        (self.rng, self.population)
    }
}

/// For each pivot, its `k` nearest other pivots (by contact distance; ties: lower index).
fn nearest_pivots(p: &SpatialProblem, k: usize) -> Vec<Vec<usize>> {
    let piv = p.pivots();
    (0..piv.len())
        .map(|i| {
            let mut d: Vec<(f64, usize)> = (0..piv.len())
                .filter(|&j| j != i)
                .map(|j| ((piv[i].contact - piv[j].contact).norm_squared(), j))
                .collect();
            d.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            d.into_iter().take(k).map(|(_, j)| j).collect()
        })
        .collect()
}
