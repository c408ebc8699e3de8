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
//! then neighbour pairs and the whole set shifted together by up to `local_shift` pivots):
//! the "improved GA" of the paper's conclusion, which climbs the plateaus of a max–min fitness.
//! Everything random comes from one seeded [`Rng`], so a seed gives bit-identical runs.
//!
//! The search is steppable ([`GaRun::step`], [`GaRun::run`], [`GaRun::snapshot`]) so the viewer
//! can drive it one generation at a time.
//!
//! Files: [`params`](GaParams), fitness and phases, the steppable run ([`GaRun`]), its
//! operators (seeding, selection, crossover, mutation, repair), the local search, and the
//! [`SetSearch`](super::SetSearch) adapter ([`Ga`]).

mod fitness;
mod local;
mod operators;
pub mod params;
mod run;
mod solver;

pub use fitness::{Fitness, Phase};
pub use params::{GaParams, GaProblem};
pub use run::{GaOutcome, GaRun, GaSnapshot, GenerationReport, Termination};
pub use solver::{Ga, GaStats};
