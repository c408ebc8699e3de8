//! The GA as a [`SetSearch`] for Algorithm 1: phases chained over the attempts, one seeded
//! random stream for the whole plan.

use super::{GaOutcome, GaParams, GaRun, Phase, Termination};
use crate::cspace::PairTable;
use crate::margin::ScatterKind;
use crate::rng::Rng;
use crate::search::{Cancelled, MaxMargin, MinScatter, SearchObserver, SetSearch};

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
    /// A GA solver with its random stream seeded by `seed`.
    pub fn new(params: GaParams, seed: u64) -> Self {
        let rng = Rng::new(seed);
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
        obs: &mut dyn SearchObserver,
    ) -> Result<Option<MaxMargin>, Cancelled> {
        if n < 3 || n > table.len() {
            return Ok(None);
        }
        let mut run = self.phase_run(table, n, Phase::MaxMargin, ScatterKind::Perimeter);
        let out = run.run(self.termination(), obs);
        if let GaOutcome::Cancelled { .. } = out {
            return Err(Cancelled);
        }
        self.stats
            .max_phase
            .push((n, out.found_at(), run.generation));
        self.finish(run, n);
        let (best, f) = out.best();
        Ok((f.closure_breaks == 0).then(|| MaxMargin {
            fingers: best.to_vec(),
            margin: f.margin,
        }))
    }

    fn min_scatter(
        &mut self,
        table: &PairTable,
        n: usize,
        threshold: f64,
        kind: ScatterKind,
        obs: &mut dyn SearchObserver,
    ) -> Result<Option<MinScatter>, Cancelled> {
        let mut run = self.phase_run(table, n, Phase::MinScatter { threshold }, kind);
        let out = run.run(self.termination(), obs);
        if let GaOutcome::Cancelled { .. } = out {
            return Err(Cancelled);
        }
        self.finish(run, n);
        let (best, f) = out.best();
        Ok(f.feasible(threshold).then(|| MinScatter {
            fingers: best.to_vec(),
            margin: f.margin,
            scatter: f.scatter,
        }))
    }
}
