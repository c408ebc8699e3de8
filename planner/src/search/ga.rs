//! The paper's genetic algorithm over `n`-finger sets (paper §3.1, Algorithm 1's fitness).
//!
//! Genome: `n` distinct pivot indices in increasing (CCW) order. One attempt has two phases:
//! 1. **max margin**: fitness is the breaking margin `b` (sets without closure rank below every
//!    set with closure, by how many neighbour steps break it), giving the estimate of `gmax`;
//! 2. **min scatter**: sets with every neighbour slack above `τ` rank by least scatter (then
//!    larger margin); the others rank below them by how far their margin falls short.
//!
//! Each generation: elitism (the best `elitism` genomes by the phase's fitness, and always the
//! largest-margin genome, survive), tournament selection, crossover (the child draws its genes
//! from the union of both parents' genes) and mutation (a gene moves by a small offset, or
//! jumps anywhere, or the whole set turns by one offset), each followed by a repair that
//! restores `n` distinct increasing genes. The elites are then improved by a short local search
//! (each finger in turn moved to its best pivot between its two neighbours, the others fixed;
//! then neighbour pairs and the whole set shifted together by up to four pivots):
//! the "improved GA" of the paper's conclusion, which climbs the plateaus of a max–min fitness.
//! Everything random comes from one seeded [`Rng`], so a seed gives bit-identical runs.
//!
//! The search is steppable ([`GaRun::step`], [`GaRun::run`], [`GaRun::snapshot`]) so the viewer
//! can drive it one generation at a time.

use super::{MaxMargin, MinScatter, SetSearch};
use crate::cspace::PairTable;
use crate::margin::{table_scatter, ScatterKind};
use crate::record::Recorder;
use crate::rng::Rng;

/// Parameters of the genetic algorithm.
#[derive(Clone, Debug, PartialEq)]
pub struct GaParams {
    /// Genomes per generation (default 96).
    pub population: usize,
    /// Most generations per phase (default 150).
    pub generations: usize,
    /// Stop a phase after this many generations without improvement (default 30).
    pub stagnation: usize,
    /// Probability that a child is a crossover of two parents rather than a copy (default 0.9).
    pub crossover_rate: f64,
    /// Probability that each gene mutates (default 0.25).
    pub mutation_rate: f64,
    /// Probability that a mutation jumps anywhere instead of moving locally (default 0.1).
    pub jump_rate: f64,
    /// Tournament size (default 3).
    pub tournament: usize,
    /// Genomes kept into the next generation, improved by local search (default 4).
    pub elitism: usize,
    /// Share of the initial population seeded with evenly spaced sets (default 0.5).
    pub seeded_share: f64,
    /// Local-search passes over the elites per generation (default 4; 0 = plain GA).
    pub local_search: usize,
    /// Seed of the run.
    pub seed: u64,
}

impl Default for GaParams {
    fn default() -> Self {
        Self {
            population: 96,
            generations: 150,
            stagnation: 30,
            crossover_rate: 0.9,
            mutation_rate: 0.25,
            jump_rate: 0.1,
            tournament: 3,
            elitism: 4,
            seeded_share: 0.5,
            local_search: 4,
            seed: 0,
        }
    }
}

impl GaParams {
    /// Checks ranges.
    pub fn validate(&self) -> Result<(), String> {
        let p = |x: f64| x.is_finite() && (0.0..=1.0).contains(&x);
        if self.population < 4 {
            return Err(format!("GA population {} must be ≥ 4", self.population));
        }
        if self.generations == 0 || self.tournament == 0 || self.elitism >= self.population {
            return Err("GA needs generations ≥ 1, tournament ≥ 1 and elitism < population".into());
        }
        if !(p(self.crossover_rate)
            && p(self.mutation_rate)
            && p(self.jump_rate)
            && p(self.seeded_share))
        {
            return Err("GA rates must be in [0, 1]".into());
        }
        Ok(())
    }
}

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
    fn of(t: &PairTable, g: &[usize], kind: ScatterKind) -> Self {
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
            | GaOutcome::MaxGenerations { best, fitness, .. } => (best, *fitness),
        }
    }

    /// Generation of the first appearance of the best genome.
    pub fn found_at(&self) -> usize {
        match self {
            GaOutcome::Converged { found_at, .. } | GaOutcome::MaxGenerations { found_at, .. } => {
                *found_at
            }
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
    table: &'t PairTable,
    n: usize,
    params: GaParams,
    phase: Phase,
    kind: ScatterKind,
    rng: Rng,
    population: Vec<Vec<usize>>,
    fitness: Vec<Fitness>,
    generation: usize,
    best: (Vec<usize>, Fitness),
    found_at: usize,
    since_improvement: usize,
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

    fn seed_population(&mut self) -> Vec<Vec<usize>> {
        let size = self.table.len();
        let seeded = (self.params.population as f64 * self.params.seeded_share).round() as usize;
        (0..self.params.population)
            .map(|k| {
                let genes: Vec<usize> = if k < seeded {
                    let offset = self.rng.uniform(0.0, size as f64);
                    let jitter = 0.15 * size as f64 / self.n as f64;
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
    fn repair(&mut self, mut g: Vec<usize>) -> Vec<usize> {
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

    fn evaluate(&mut self) {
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

    fn tournament(&mut self) -> usize {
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

    fn crossover(&mut self, a: usize, b: usize) -> Vec<usize> {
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

    fn mutate(&mut self, g: &mut [usize]) {
        let size = self.table.len() as i64;
        let reach = (size / (4 * self.n as i64)).max(1);
        if self.rng.chance(self.params.mutation_rate / 2.0) {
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

    /// Coordinate ascent: each gene in turn moves to the best pivot strictly between its two
    /// neighbours (the others fixed), for at most `local_search` passes while that helps.
    fn local_search(&self, mut g: Vec<usize>, mut f: Fitness) -> Vec<usize> {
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
            for d in [-4i64, -3, -2, -1, 1, 2, 3, 4] {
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

    /// Runs until `term` and returns the outcome, reporting every generation to `rec`.
    pub fn run(&mut self, term: Termination, rec: &mut dyn Recorder) -> GaOutcome {
        rec.generation(&self.report());
        while self.generation < term.max_generations && self.since_improvement < term.stagnation {
            let r = self.step();
            rec.generation(&r);
        }
        let (best, fitness, generations, found_at) = (
            self.best.0.clone(),
            self.best.1,
            self.generation,
            self.found_at,
        );
        if self.since_improvement >= term.stagnation {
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

/// Statistics of the last GA phase (for `caging bench`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GaStats {
    /// Per attempt (finger count): generation at which the best margin was first found, and
    /// generations run in the max-margin phase.
    pub max_phase: Vec<(usize, usize, usize)>,
}

/// The GA as a [`SetSearch`] for Algorithm 1.
pub struct Ga {
    params: GaParams,
    rng: Rng,
    carry: Option<(usize, Vec<Vec<usize>>)>,
    generations: usize,
    /// Statistics of the runs so far.
    pub stats: GaStats,
}

impl Ga {
    /// A GA solver seeded with `params.seed`.
    pub fn new(params: GaParams) -> Self {
        let rng = Rng::new(params.seed);
        Self {
            params,
            rng,
            carry: None,
            generations: 0,
            stats: GaStats::default(),
        }
    }

    fn termination(&self) -> Termination {
        Termination {
            max_generations: self.params.generations,
            stagnation: self.params.stagnation,
        }
    }

    fn phase_run<'t>(
        &mut self,
        table: &'t PairTable,
        n: usize,
        phase: Phase,
        kind: ScatterKind,
    ) -> GaRun<'t> {
        let initial = self.carry.take().filter(|(m, _)| *m == n).map(|(_, p)| p);
        let mut run = GaRun::new(
            table,
            n,
            phase,
            kind,
            &self.params,
            self.rng.clone(),
            initial,
        );
        run.index_offset = self.generations;
        run
    }

    fn finish(&mut self, run: GaRun<'_>, n: usize) {
        self.generations += run.generation + 1;
        self.rng = run.rng();
        self.carry = Some((n, run.into_population()));
    }
}

impl SetSearch for Ga {
    fn name(&self) -> &'static str {
        "ga"
    }

    fn max_margin(
        &mut self,
        table: &PairTable,
        n: usize,
        rec: &mut dyn Recorder,
    ) -> Option<MaxMargin> {
        if n < 3 || n > table.len() {
            return None;
        }
        let mut run = self.phase_run(table, n, Phase::MaxMargin, ScatterKind::Perimeter);
        let out = run.run(self.termination(), rec);
        self.stats
            .max_phase
            .push((n, out.found_at(), run.generation));
        self.finish(run, n);
        let (best, f) = out.best();
        (f.closure_breaks == 0).then(|| MaxMargin {
            fingers: best.to_vec(),
            margin: f.margin,
        })
    }

    fn min_scatter(
        &mut self,
        table: &PairTable,
        n: usize,
        threshold: f64,
        kind: ScatterKind,
        rec: &mut dyn Recorder,
    ) -> Option<MinScatter> {
        let mut run = self.phase_run(table, n, Phase::MinScatter { threshold }, kind);
        let out = run.run(self.termination(), rec);
        self.finish(run, n);
        let (best, f) = out.best();
        f.feasible(threshold).then(|| MinScatter {
            fingers: best.to_vec(),
            margin: f.margin,
            scatter: f.scatter,
        })
    }
}
