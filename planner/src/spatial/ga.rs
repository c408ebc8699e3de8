//! The genetic algorithm over spatial `n`-finger sets (paper §3.1 and §4; the 2D GA's design,
//! [`crate::search::ga`]: the same phases, [`Termination`], [`GenerationReport`]s through the
//! [`Recorder`], steppable with `step`, `run`, `snapshot`).
//!
//! Genome: `n` distinct pivot indices, increasing. Fitness: the certified margin's [`Score`]
//! (tiers: degenerate < no closure < uncertified < certified, then the value). Two phases per
//! finger count:
//! 1. **max margin**: rank by score; the estimate of `gmax_n`;
//! 2. **min scatter**: sets certified above `τ` rank by least scatter (tie grid), then larger
//!    margin; the others below them by score.
//!
//! Each generation: elitism (the best `elitism` genomes, and always the largest-margin one,
//! survive, improved by local search: each finger in turn moved to each of its `neighbours`
//! nearest pivots while that helps, at most `local_search` passes), tournament selection,
//! crossover (the child's genes drawn from the union of both parents'), mutation (a gene moves
//! to a random near pivot, or with `jump_rate` anywhere), and repair (sorted, distinct, filled
//! up at random). Half the first population is spread sets (farthest-point choices from a
//! random start), half random. Scores are memoised per run; everything random comes from one
//! seeded [`Rng`], so a seed gives bit-identical runs.

pub use super::ga_run::SpatialGaRun;
use super::margin::{Score, SpatialProblem};
use super::search::SpatialSearch;
use crate::rng::Rng;
use crate::search::ga::{Phase, Termination};
use crate::search::SearchObserver;
use crate::search::{MaxMargin, MinScatter};
use serde::{Deserialize, Serialize};

/// Smallest GA population a 3D plan accepts.
pub const SPATIAL_MIN_POPULATION: usize = 4;

/// Parameters of the spatial GA.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SpatialGaParams {
    /// Genomes per generation (default 64).
    pub population: usize,
    /// Most generations per phase (default 150).
    pub generations: usize,
    /// Generations without improvement that end a phase (default 30).
    pub stagnation: usize,
    /// Probability that a child is a crossover rather than a copy (default 0.9).
    pub crossover_rate: f64,
    /// Probability that each gene mutates (default 0.25).
    pub mutation_rate: f64,
    /// Probability that a mutation jumps anywhere instead of to a near pivot (default 0.15).
    pub jump_rate: f64,
    /// Tournament size (default 3).
    pub tournament: usize,
    /// Genomes kept and improved by local search each generation (default 3).
    pub elitism: usize,
    /// Near pivots a local move or mutation may go to (default 12: the pivots around one and
    /// the next ring).
    pub neighbours: usize,
    /// Local-search passes over each elite per generation (default 4; 0 = plain GA).
    pub local_search: usize,
}

impl Default for SpatialGaParams {
    fn default() -> Self {
        Self {
            population: 64,
            generations: 150,
            stagnation: 30,
            crossover_rate: 0.9,
            mutation_rate: 0.25,
            jump_rate: 0.15,
            tournament: 3,
            elitism: 3,
            neighbours: 12,
            local_search: 4,
        }
    }
}

impl SpatialGaParams {
    /// Every range problem, as messages.
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        let rate = |x: f64| x.is_finite() && (0.0..=1.0).contains(&x);
        if self.population < SPATIAL_MIN_POPULATION {
            out.push(format!(
                "GA population {} must be ≥ {SPATIAL_MIN_POPULATION}",
                self.population
            ));
        }
        if self.elitism >= self.population {
            out.push(format!(
                "GA elitism {} must be below the population",
                self.elitism
            ));
        }
        if self.generations == 0 || self.tournament == 0 || self.neighbours == 0 {
            out.push("GA generations, tournament and neighbours must be ≥ 1".into());
        }
        if ![self.crossover_rate, self.mutation_rate, self.jump_rate]
            .into_iter()
            .all(rate)
        {
            out.push("GA rates must be in [0, 1]".into());
        }
        out
    }

    /// The phases' termination.
    pub fn termination(&self) -> Termination {
        Termination {
            max_generations: self.generations,
            stagnation: self.stagnation,
        }
    }
}

/// Whether `a` ranks above `b` in `phase`.
pub fn ranks_above(p: &SpatialProblem, a: &Score, b: &Score, phase: Phase) -> bool {
    match phase {
        Phase::MaxMargin => a.beats(b),
        Phase::MinScatter { threshold } => {
            let fa = a.margin().is_some_and(|m| m > threshold);
            let fb = b.margin().is_some_and(|m| m > threshold);
            match (fa, fb) {
                (true, true) => {
                    let (ka, kb) = (p.scatter_key(a.scatter), p.scatter_key(b.scatter));
                    ka < kb || (ka == kb && a.value > b.value)
                }
                (true, false) => true,
                (false, true) => false,
                (false, false) => a.beats(b),
            }
        }
    }
}

/// How a phase ended.
#[derive(Clone, Debug, PartialEq)]
pub enum SpatialGaOutcome {
    /// No improvement for `stagnation` generations.
    Converged {
        /// Best genome and its score.
        best: (Vec<usize>, Score),
        /// Generations run.
        generations: usize,
        /// Generation at which the best was first found.
        found_at: usize,
    },
    /// The generation limit was reached.
    MaxGenerations {
        /// Best genome and its score.
        best: (Vec<usize>, Score),
        /// Generations run.
        generations: usize,
        /// Generation at which the best was first found.
        found_at: usize,
    },
}

impl SpatialGaOutcome {
    /// Best genome and score.
    pub fn best(&self) -> &(Vec<usize>, Score) {
        match self {
            Self::Converged { best, .. } | Self::MaxGenerations { best, .. } => best,
        }
    }
}

/// The state of a phase, for inspection.
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialGaSnapshot {
    /// Generation within the phase.
    pub generation: usize,
    /// Phase.
    pub phase: Phase,
    /// Population with scores.
    pub population: Vec<(Vec<usize>, Score)>,
    /// Best so far.
    pub best: (Vec<usize>, Score),
}

/// The GA as a [`SpatialSearch`]: the min-scatter phase continues from the max-margin phase's
/// population, and the random stream runs on through every phase.
pub struct SpatialGa {
    params: SpatialGaParams,
    rng: Rng,
    carry: Option<(usize, Vec<Vec<usize>>)>,
    generations: usize,
}

impl SpatialGa {
    /// A GA whose random stream is seeded with `seed` (the plan's).
    pub fn new(params: SpatialGaParams, seed: u64) -> Self {
        let rng = Rng::new(seed);
        Self {
            params,
            rng,
            carry: None,
            generations: 0,
        }
    }

    fn phase(
        &mut self,
        p: &SpatialProblem,
        n: usize,
        phase: Phase,
        rec: &mut dyn SearchObserver,
    ) -> (Vec<usize>, Score) {
        let initial = self.carry.take().filter(|(m, _)| *m == n).map(|(_, g)| g);
        let mut run = SpatialGaRun::new(p, n, phase, &self.params, self.rng.clone(), initial);
        run.index_offset = self.generations;
        let out = run.run(self.params.termination(), rec);
        self.generations += run.generation() + 1;
        let (rng, population) = run.into_parts();
        self.rng = rng;
        self.carry = Some((n, population));
        out.best().clone()
    }
}

impl SpatialSearch for SpatialGa {
    fn name(&self) -> &'static str {
        "ga"
    }

    fn max_margin(
        &mut self,
        p: &SpatialProblem,
        n: usize,
        rec: &mut dyn SearchObserver,
    ) -> Option<MaxMargin> {
        if n < 4 || n > p.pivots().len() {
            return None;
        }
        let (best, s) = self.phase(p, n, Phase::MaxMargin, rec);
        s.margin().map(|margin| MaxMargin {
            fingers: best,
            margin,
        })
    }

    fn min_scatter(
        &mut self,
        p: &SpatialProblem,
        n: usize,
        threshold: f64,
        rec: &mut dyn SearchObserver,
    ) -> Option<MinScatter> {
        let (best, s) = self.phase(p, n, Phase::MinScatter { threshold }, rec);
        s.margin()
            .filter(|&m| m > threshold)
            .map(|margin| MinScatter {
                fingers: best,
                margin,
                scatter: s.scatter,
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::ga::GenerationReport;
    use crate::spatial::mesh::Solid;
    use crate::spatial::pivots::{sample_pivots, PivotParams};
    use crate::spatial::polytope::Polytope;

    struct Count(Vec<GenerationReport>);
    impl SearchObserver for Count {
        fn generation(&mut self, r: &GenerationReport) {
            self.0.push(r.clone());
        }
    }

    fn problem() -> SpatialProblem {
        let a = Polytope::of_solid(&Solid::cuboid(1.0, 1.0, 1.0).unwrap())
            .unwrap()
            .polytope;
        let params = PivotParams {
            count: 36,
            ..PivotParams::default()
        };
        let pivots = sample_pivots(&a, 0.0, &params, 0);
        SpatialProblem::new(a, 0.0, pivots)
    }

    #[test]
    fn steppable_and_reported() {
        let p = problem();
        let params = SpatialGaParams::default();
        let mut run = SpatialGaRun::new(&p, 6, Phase::MaxMargin, &params, Rng::new(1), None);
        let r1 = run.step();
        let r2 = run.step();
        assert_eq!((r1.generation, r2.generation), (1, 2));
        assert!(
            r2.best_margin >= r1.best_margin,
            "the best margin never falls"
        );
        let snap = run.snapshot();
        assert_eq!(snap.generation, 2);
        assert_eq!(snap.population.len(), params.population);
        let mut rec = Count(Vec::new());
        let term = Termination {
            max_generations: 6,
            stagnation: 100,
        };
        let out = run.run(term, &mut rec);
        assert!(matches!(
            out,
            SpatialGaOutcome::MaxGenerations { generations: 6, .. }
        ));
        assert_eq!(
            rec.0.len(),
            5,
            "the current generation, then generations 3 to 6"
        );
        assert!(out.best().1.margin().is_some(), "a cube's 6-set is found");
    }
}
