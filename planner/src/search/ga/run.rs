//! A steppable GA phase over one pair table: [`GaRun::step`], [`GaRun::run`],
//! [`GaRun::snapshot`] (OMPL's `solve(termination)` / `getPlannerData` habit).

use super::{Fitness, GaParams, Phase};
use crate::cspace::PairTable;
use crate::margin::ScatterKind;
use crate::rng::Rng;
use crate::search::SearchObserver;

/// One generation, as reported to the recorder and the viewer.
#[derive(Clone, Debug, PartialEq)]
pub struct GenerationReport {
    /// Generation number over the whole search (all attempts and phases): the recordings'
    /// `generation` timeline.
    pub index: usize,
    /// Generation within this phase.
    pub generation: usize,
    /// Finger count of the attempt.
    pub fingers: usize,
    /// Phase.
    pub phase: Phase,
    /// Largest margin in the population (non-decreasing: that genome is always kept).
    pub best_margin: f64,
    /// Mean margin over genomes with closure (`NaN` if none has closure).
    pub mean_margin: f64,
    /// Least scatter among candidates (phase 2), or the scatter of the best genome (phase 1).
    pub best_scatter: f64,
    /// Share of distinct genomes in the population.
    pub diversity: f64,
    /// The phase's best genome.
    pub best: Vec<usize>,
    /// The whole population.
    pub population: Vec<Vec<usize>>,
}

/// Termination of a phase.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Termination {
    /// Most generations.
    pub max_generations: usize,
    /// Generations without improvement before stopping.
    pub stagnation: usize,
}

/// How a phase ended.
#[derive(Clone, Debug, PartialEq)]
pub enum GaOutcome {
    /// No improvement for `stagnation` generations.
    Converged {
        /// Best genome.
        best: Vec<usize>,
        /// Its fitness.
        fitness: Fitness,
        /// Generations run.
        generations: usize,
        /// The generation at which the best was first found.
        found_at: usize,
    },
    /// The observer cancelled the search (the best so far is kept).
    Cancelled {
        /// Best genome.
        best: Vec<usize>,
        /// Its fitness.
        fitness: Fitness,
        /// Generations run.
        generations: usize,
        /// The generation at which the best was first found.
        found_at: usize,
    },
    /// The generation limit was reached.
    MaxGenerations {
        /// Best genome.
        best: Vec<usize>,
        /// Its fitness.
        fitness: Fitness,
        /// Generations run.
        generations: usize,
        /// The generation at which the best was first found.
        found_at: usize,
    },
}

impl GaOutcome {
    /// Best genome and fitness.
    pub fn best(&self) -> (&[usize], Fitness) {
        match self {
            GaOutcome::Converged { best, fitness, .. }
            | GaOutcome::Cancelled { best, fitness, .. }
            | GaOutcome::MaxGenerations { best, fitness, .. } => (best, *fitness),
        }
    }

    /// Generation of the first appearance of the best genome.
    pub fn found_at(&self) -> usize {
        match self {
            GaOutcome::Converged { found_at, .. }
            | GaOutcome::Cancelled { found_at, .. }
            | GaOutcome::MaxGenerations { found_at, .. } => *found_at,
        }
    }
}

/// The state of a GA phase, for inspection.
#[derive(Clone, Debug, PartialEq)]
pub struct GaSnapshot {
    /// Generation within the phase.
    pub generation: usize,
    /// Phase.
    pub phase: Phase,
    /// Population with fitness.
    pub population: Vec<(Vec<usize>, Fitness)>,
    /// Best so far.
    pub best: (Vec<usize>, Fitness),
}

/// A running GA phase over one pair table.
pub struct GaRun<'t> {
    pub(super) table: &'t PairTable,
    pub(super) n: usize,
    pub(super) params: GaParams,
    pub(super) phase: Phase,
    pub(super) kind: ScatterKind,
    pub(super) rng: Rng,
    pub(super) population: Vec<Vec<usize>>,
    pub(super) fitness: Vec<Fitness>,
    pub(super) generation: usize,
    pub(super) best: (Vec<usize>, Fitness),
    pub(super) found_at: usize,
    pub(super) since_improvement: usize,
    /// Global generation counter offset (for the recordings' timeline).
    pub index_offset: usize,
}

impl<'t> GaRun<'t> {
    /// A new phase with a seeded initial population (or `initial`, when given, e.g. the previous
    /// phase's population).
    pub fn new(
        table: &'t PairTable,
        n: usize,
        phase: Phase,
        kind: ScatterKind,
        params: &GaParams,
        rng: Rng,
        initial: Option<Vec<Vec<usize>>>,
    ) -> Self {
        let mut run = Self {
            table,
            n,
            params: params.clone(),
            phase,
            kind,
            rng,
            population: Vec::new(),
            fitness: Vec::new(),
            generation: 0,
            best: (
                Vec::new(),
                Fitness {
                    margin: f64::NEG_INFINITY,
                    scatter: f64::INFINITY,
                    closure_breaks: usize::MAX,
                    slack: f64::NEG_INFINITY,
                    scatter_key: f64::INFINITY,
                },
            ),
            found_at: 0,
            since_improvement: 0,
            index_offset: 0,
        };
        run.population = match initial {
            Some(p) if !p.is_empty() => p,
            _ => run.seed_population(),
        };
        run.evaluate();
        run
    }

    pub(super) fn evaluate(&mut self) {
        self.fitness = self
            .population
            .iter()
            .map(|g| Fitness::of(self.table, g, self.kind))
            .collect();
        let phase = self.phase;
        let mut improved = false;
        for (g, f) in self.population.iter().zip(&self.fitness) {
            if self.best.0.is_empty() || f.beats(&self.best.1, phase) {
                self.best = (g.clone(), *f);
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
        let phase = self.phase;
        idx.sort_by(|&a, &b| {
            let (fa, fb) = (&self.fitness[a], &self.fitness[b]);
            if fa.beats(fb, phase) {
                std::cmp::Ordering::Less
            } else if fb.beats(fa, phase) {
                std::cmp::Ordering::Greater
            } else {
                a.cmp(&b)
            }
        });
        idx
    }

    /// Advances one generation and reports it.
    pub fn step(&mut self) -> GenerationReport {
        let ranked = self.ranked();
        let mut next: Vec<Vec<usize>> = ranked
            .iter()
            .take(self.params.elitism)
            .map(|&i| self.local_search(self.population[i].clone(), self.fitness[i]))
            .collect();
        // The largest-margin genome always survives, so the population's best margin never falls.
        let top_margin = self.top_margin_index();
        if !next.contains(&self.population[top_margin]) {
            next.push(self.population[top_margin].clone());
        }
        while next.len() < self.params.population {
            let a = self.tournament();
            let child = if self.rng.chance(self.params.crossover_rate) {
                let b = self.tournament();
                self.crossover(a, b)
            } else {
                self.population[a].clone()
            };
            let mut child = child;
            self.mutate(&mut child);
            let child = self.repair(child);
            next.push(child);
        }
        self.population = next;
        self.generation += 1;
        self.evaluate();
        self.report()
    }

    fn top_margin_index(&self) -> usize {
        let mut best = 0;
        for i in 1..self.population.len() {
            if self.fitness[i].beats(&self.fitness[best], Phase::MaxMargin) {
                best = i;
            }
        }
        best
    }

    /// The current generation as a report.
    pub fn report(&self) -> GenerationReport {
        let with_closure: Vec<f64> = self
            .fitness
            .iter()
            .filter(|f| f.closure_breaks == 0)
            .map(|f| f.margin)
            .collect();
        let mean = if with_closure.is_empty() {
            f64::NAN
        } else {
            with_closure.iter().sum::<f64>() / with_closure.len() as f64
        };
        let best_margin = with_closure
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        let mut distinct = self.population.clone();
        distinct.sort();
        distinct.dedup();
        let best_scatter = match self.phase {
            Phase::MaxMargin => self.best.1.scatter,
            Phase::MinScatter { threshold } => {
                if self.best.1.feasible(threshold) {
                    self.best.1.scatter
                } else {
                    f64::NAN
                }
            }
        };
        GenerationReport {
            index: self.index_offset + self.generation,
            generation: self.generation,
            fingers: self.n,
            phase: self.phase,
            best_margin,
            mean_margin: mean,
            best_scatter,
            diversity: distinct.len() as f64 / self.population.len() as f64,
            best: self.best.0.clone(),
            population: self.population.clone(),
        }
    }

    /// Runs until `term` (or until `obs` cancels) and returns the outcome, reporting every
    /// generation to `obs`.
    pub fn run(&mut self, term: Termination, obs: &mut dyn SearchObserver) -> GaOutcome {
        obs.generation(&self.report());
        let mut cancelled = false;
        while self.generation < term.max_generations && self.since_improvement < term.stagnation {
            if obs.cancelled() {
                cancelled = true;
                break;
            }
            let r = self.step();
            obs.generation(&r);
        }
        let (best, fitness, generations, found_at) = (
            self.best.0.clone(),
            self.best.1,
            self.generation,
            self.found_at,
        );
        if cancelled {
            GaOutcome::Cancelled {
                best,
                fitness,
                generations,
                found_at,
            }
        } else if self.since_improvement >= term.stagnation {
            GaOutcome::Converged {
                best,
                fitness,
                generations,
                found_at,
            }
        } else {
            GaOutcome::MaxGenerations {
                best,
                fitness,
                generations,
                found_at,
            }
        }
    }

    /// The phase's state.
    pub fn snapshot(&self) -> GaSnapshot {
        GaSnapshot {
            generation: self.generation,
            phase: self.phase,
            population: self
                .population
                .iter()
                .cloned()
                .zip(self.fitness.iter().copied())
                .collect(),
            best: self.best.clone(),
        }
    }

    /// The population, for a following phase.
    pub fn into_population(self) -> Vec<Vec<usize>> {
        self.population
    }

    /// The random generator's state, for a following phase.
    pub fn rng(&self) -> Rng {
        self.rng.clone()
    }
}
