//! Parameters of the genetic algorithm, with their documented defaults and validation.

use serde::{Deserialize, Serialize};

/// Parameters of the genetic algorithm. The seed is the plan's
/// ([`PlanParams::seed`](crate::plan::PlanParams::seed)): there is one seed per plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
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
    /// Probability that a child's whole set turns by one local offset, as a share of
    /// `mutation_rate` (default 0.5: a rotated cage keeps its shape, so half as likely as one
    /// gene moving).
    pub set_shift_share: f64,
    /// How far a local mutation moves a gene, as a fraction of the even spacing `N / n`
    /// (default 0.25: at most a quarter of the way to the next finger of an even set; at least
    /// one pivot).
    pub mutation_reach: f64,
    /// Tournament size (default 3).
    pub tournament: usize,
    /// Genomes kept into the next generation, improved by local search (default 4).
    pub elitism: usize,
    /// Share of the initial population seeded with evenly spaced sets (default 0.5).
    pub seeded_share: f64,
    /// Random offset of each gene of a seeded set, as a fraction of the even spacing `N / n`
    /// (default 0.15: near-even sets, not all congruent).
    pub seed_jitter: f64,
    /// Local-search passes over the elites per generation (default 4; 0 = plain GA).
    pub local_search: usize,
    /// Largest shift, in pivots, of the local search's coordinated moves (a neighbour pair or
    /// the whole set moved together; default 4: enough to cross the plateaus of a 48-pivot
    /// max–min fitness).
    pub local_shift: usize,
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
            set_shift_share: 0.5,
            mutation_reach: 0.25,
            tournament: 3,
            elitism: 4,
            seeded_share: 0.5,
            seed_jitter: 0.15,
            local_search: 4,
            local_shift: 4,
        }
    }
}

/// Smallest population the GA accepts.
pub const MIN_POPULATION: usize = 4;

/// One out-of-range GA parameter (validation reports all of them).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GaProblem {
    /// The population is too small to select from.
    #[error("GA population {0} must be at least {MIN_POPULATION}")]
    Population(usize),
    /// A count that must be positive is zero.
    #[error("GA {0} must be at least 1")]
    Zero(&'static str),
    /// Elitism keeps the whole population.
    #[error("GA elitism {elitism} must be below the population {population}")]
    Elitism {
        /// Elites kept.
        elitism: usize,
        /// Population.
        population: usize,
    },
    /// A probability or share outside `[0, 1]`.
    #[error("GA {name} {value} must be in [0, 1]")]
    Rate {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A fraction that must be finite and non-negative.
    #[error("GA {name} {value} must be a finite number ≥ 0")]
    Fraction {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
}

impl GaParams {
    /// Checks ranges, reporting every problem.
    pub fn validate(&self) -> Result<(), Vec<GaProblem>> {
        let mut problems = Vec::new();
        if self.population < MIN_POPULATION {
            problems.push(GaProblem::Population(self.population));
        }
        for (name, v) in [
            ("generations", self.generations),
            ("tournament", self.tournament),
        ] {
            if v == 0 {
                problems.push(GaProblem::Zero(name));
            }
        }
        if self.elitism >= self.population {
            problems.push(GaProblem::Elitism {
                elitism: self.elitism,
                population: self.population,
            });
        }
        for (name, value) in self.rates() {
            if !(value.is_finite() && (0.0..=1.0).contains(&value)) {
                problems.push(GaProblem::Rate { name, value });
            }
        }
        for (name, value) in [
            ("mutation_reach", self.mutation_reach),
            ("seed_jitter", self.seed_jitter),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                problems.push(GaProblem::Fraction { name, value });
            }
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(problems)
        }
    }

    fn rates(&self) -> [(&'static str, f64); 5] {
        [
            ("crossover_rate", self.crossover_rate),
            ("mutation_rate", self.mutation_rate),
            ("jump_rate", self.jump_rate),
            ("set_shift_share", self.set_shift_share),
            ("seeded_share", self.seeded_share),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_problem_is_reported() {
        let p = GaParams {
            population: 2,
            elitism: 3,
            mutation_rate: 1.5,
            seed_jitter: f64::NAN,
            ..GaParams::default()
        };
        let problems = p.validate().unwrap_err();
        assert_eq!(problems.len(), 4, "{problems:?}");
        assert!(GaParams::default().validate().is_ok());
    }
}
