//! Concave targets (DESIGN §4, the paper's section 5): pockets, the re-search of hull fingers
//! that touch air on the pockets' own boundary, and certification on the *true* object.
//!
//! 1. Convexity test ([`crate::convexify`]): Douglas–Peucker (ε = `convexify.traced_epsilon_px`
//!    for traced outlines, `convexify.polygon_epsilon_rel` × size for exact polygons), its hull,
//!    and `solidity < convexify.min_solidity` (0.9) makes a target concave. These tunables stay
//!    in [`crate::convexify::ConvexifyParams`], which the convex pipeline already reads.
//! 2. [`pockets`]: every hull edge whose stretch of true boundary leaves it is a bridge.
//! 3. Algorithm 1 plans on the hull ([`crate::etplanning`]); each accepted hull plan is handed
//!    to [`research::research`]: fingers whose contact is on a bridge move to candidates on the
//!    pocket's boundary, the combinations in equilibrium are verified (SE(2), §6.2) in order of
//!    increasing scatter and the first certified caged is kept. When none is, Algorithm 1 notes
//!    why on the attempt and tries more fingers; when no finger count gives a certified set, the
//!    plan falls back to the first hull plan with its fingers marked as touching air.
//! 4. Honest margins: `b_hull` (the hull plan's margin) next to the true object's offset
//!    margins `d_t` and `d*` ([`crate::verify::offset_margins`]).
//!
//! Convex targets never enter this module: their plans are the hull plans, bit for bit.

pub mod pockets;
pub mod research;

pub use pockets::{pockets, Pocket};
pub use research::{research, Candidate, Fate, HullFinger, Research, ResearchedFinger, Trial};

use crate::boundary::BoundaryCloud;
use crate::etplanning::Attempt;
use crate::input::Shape;
use crate::kernel::{bbox_diagonal, Vec2};
use crate::outcome::PlanOutcome;
use crate::verify::{OffsetMargins, TrueObject, VerifyParams};
use serde::{Deserialize, Serialize};

/// Tunables of the concave re-search.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ConcaveParams {
    /// Whether concave targets are re-searched and certified (default true; false plans them on
    /// their hull only, as the convex pipeline does).
    pub research: bool,
    /// Spacing of the candidates along a pocket, relative to the pivot step (default 1: the
    /// paper's "candidates at the pivot step").
    pub candidate_step_rel: f64,
    /// Most combinations of candidates enumerated per hull plan (default 20,000); larger
    /// products are thinned evenly (every `s`-th candidate of each pocket).
    pub max_combinations: usize,
    /// Most verifier calls per hull plan (default 32; each combination costs one translational
    /// call and, when that is caged, one SE(2) call; checked before each combination, so a
    /// combination's two calls are never split).
    pub max_verifications: usize,
    /// Most verifier calls per plan, over every hull plan re-searched and the refinements
    /// (default 64). When it binds, the attempt's note says "verifier cap reached after K of
    /// the N re-searched sets" and the search moves on (or falls back to the hull plan): the
    /// cap bounds the worst-case time, never what counts as certified.
    pub max_plan_verifications: usize,
    /// Most verifier slices (the unit of the SE(2) verifier's work: one C-space slice built at
    /// one rotation, about 0.2 ms each on a 2-core machine) one hull plan's re-search may
    /// build (default 3,000). The verifier stops inside a call when it runs out (the set
    /// counts as undecided); the note then says "verifier cap reached", as for the call caps.
    /// Slices, not seconds: the cap is deterministic, so the same input gives the same plan on
    /// any machine. The default keeps every certification of the concave assets and the
    /// Shape Structure outlines (ray-4 needs 2,208 slices, the DejaVu C 1,355: caged only at
    /// fine rotation steps); 400 would bound the worst plan near 0.2 s but loses the C.
    pub max_research_slices: usize,
    /// Most verifier slices per plan, over every hull plan re-searched and the refinements
    /// (default 4,000): what is left after a re-search hit [`Self::max_research_slices`] goes
    /// to the next attempt (more fingers), which is often certified in a few slices.
    pub max_plan_slices: usize,
    /// A contact is on the object when it lies within this distance of the true outline,
    /// relative to the bounding-box diagonal (default 1e-9); traced outlines add the
    /// Douglas–Peucker ε (their hull edges follow the simplified outline).
    pub on_object_rel: f64,
    /// How many sets left undecided at `verify.slices` are verified again with refinement,
    /// when no set was certified at `verify.slices` (default 2): level by level, all of them
    /// at `2M`, those still undecided at `4M`, … up to `verify.max_slices`, least scatter first
    /// at each level (one verifier call per set and level; the same verdicts as refining each
    /// set in turn, without a set undecided at every level holding up one that certifies at
    /// the next: the C's certification went from 2,831 slices to 1,355). The first pass never
    /// refines, which bounds each call's cost; the offset margins never refine.
    pub refine_undecided: usize,
    /// Whether the certified plan's offset margins `d_t` and `d*` are computed (default true).
    pub margins: bool,
    /// The verifier's tunables (DESIGN §6.2 defaults).
    pub verify: VerifyParams,
}

impl Default for ConcaveParams {
    fn default() -> Self {
        Self {
            research: true,
            candidate_step_rel: 1.0,
            max_combinations: 20_000,
            max_verifications: 32,
            max_plan_verifications: 64,
            max_research_slices: 3000,
            max_plan_slices: 4000,
            on_object_rel: 1e-9,
            refine_undecided: 2,
            margins: true,
            verify: VerifyParams::default(),
        }
    }
}

/// What the concave stage did for one plan.
#[derive(Clone, Debug)]
pub struct ConcaveReport {
    /// Object area / hull area.
    pub solidity: f64,
    /// The pockets.
    pub pockets: Vec<Pocket>,
    /// Candidates of each pocket.
    pub candidates: Vec<Vec<Candidate>>,
    /// The on-object tolerance used.
    pub tolerance: f64,
    /// Every hull plan re-searched, by finger count (one per attempt that had a hull plan).
    pub researches: Vec<(usize, Research)>,
    /// The hull plan's margin `b_hull` of the plan's attempt (`None` without a hull plan).
    pub b_hull: Option<f64>,
    /// Whether the plan's fingers are certified caged on the true object.
    pub certified: bool,
    /// The true object's offset margins of the certified plan.
    pub margins: Option<OffsetMargins>,
    /// What happened, in words.
    pub note: String,
    /// Algorithm 1 on the hull alone: its attempts up to and including the first hull plan, as
    /// the convex pipeline reports them (the golden baseline of concave targets).
    pub hull_attempts: Vec<Attempt>,
    /// The hull plan Algorithm 1 alone would return.
    pub hull_outcome: PlanOutcome,
    /// Time of the re-search and certification, ms.
    pub millis: f64,
    /// Time of the offset margins, ms.
    pub margins_millis: f64,
}

impl ConcaveReport {
    /// The research of the plan (the certified one, or the fallback's).
    pub fn chosen(&self) -> Option<&Research> {
        self.researches
            .iter()
            .find(|(_, r)| r.certified)
            .or(self.researches.first())
            .map(|(_, r)| r)
    }
}

/// The fixed part of the concave stage for one target: pockets, candidates, the true object.
pub struct ConcaveSetup {
    /// The pockets.
    pub pockets: Vec<Pocket>,
    /// Candidates of each pocket.
    pub candidates: Vec<Vec<Candidate>>,
    /// The true object.
    pub object: TrueObject,
    /// The on-object tolerance.
    pub tolerance: f64,
}

impl ConcaveSetup {
    /// Pockets and candidates of `shape` (boundary `cloud`, hull `core`), candidates at
    /// `step × candidate_step_rel`, fingers of radius `r`; `dp_epsilon` is the Douglas–Peucker
    /// tolerance the hull was built with.
    pub fn new(
        shape: &Shape,
        cloud: &BoundaryCloud,
        core: &[Vec2],
        step: f64,
        r: f64,
        dp_epsilon: f64,
        params: &ConcaveParams,
    ) -> Self {
        let tolerance = params.on_object_rel * bbox_diagonal(&cloud.points) + dp_epsilon;
        let pockets = pockets(cloud, core, tolerance);
        let candidates = pockets
            .iter()
            .map(|p| {
                research::pocket_candidates(p, cloud.estimate, step * params.candidate_step_rel, r)
            })
            .collect();
        Self {
            pockets,
            candidates,
            object: TrueObject::new(shape),
            tolerance,
        }
    }
}
