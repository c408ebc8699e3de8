//! A plan and what the viewer shows around it ([`Analysis`]): the planner's report, the GA's
//! generations, Algorithm 1's candidate table and the walk along the planning hull. Shared by
//! [`super::session`] (which holds the current one) and [`super::teaching`] (which moves fingers
//! over it); it depends on neither.

use caging_planner::input::Shape;
use caging_planner::kernel::MARGIN_REL_TOL;
use caging_planner::pivots::BoundaryWalk;
use caging_planner::plan::{plan_with_recorder, PlanParams, PlanReport};
use caging_planner::recorder::Recorder;
use caging_planner::search::exhaustive::candidates;
use caging_planner::search::ga::GenerationReport;
use caging_planner::search::{CancelFlag, MinScatter, SolverKind};

/// Collects the GA's generations (the `generation` timeline of the recordings).
#[derive(Default)]
pub struct GenerationCollector {
    /// Every generation reported, in order.
    pub generations: Vec<GenerationReport>,
    /// Called with the count so far (progress of a background job).
    pub on_generation: Option<Box<dyn Fn(usize) + Send>>,
    /// Set by the viewer's Esc: the planner's searches poll it and stop.
    pub cancel: CancelFlag,
}

impl GenerationCollector {
    /// A collector reporting its count to `on_generation` and stopping the searches when
    /// `cancel` is set.
    pub fn new(on_generation: Option<Box<dyn Fn(usize) + Send>>, cancel: CancelFlag) -> Self {
        Self {
            generations: Vec::new(),
            on_generation,
            cancel,
        }
    }
}

impl caging_planner::search::SearchObserver for GenerationCollector {
    fn generation(&mut self, report: &GenerationReport) {
        self.generations.push(report.clone());
        if let Some(f) = &self.on_generation {
            f(self.generations.len());
        }
    }

    fn cancelled(&self) -> bool {
        self.cancel.is_cancelled()
    }
}

impl caging_planner::etplanning::AttemptObserver for GenerationCollector {}

impl Recorder for GenerationCollector {}

/// Largest pivot count for which the candidate table is enumerated (exhaustively).
pub const CANDIDATE_PIVOT_LIMIT: usize = 120;
/// Rows kept in the candidate table.
pub const CANDIDATE_ROWS: usize = 500;

/// A plan and what the viewer shows around it.
pub struct Analysis {
    /// Everything the planner computed.
    pub report: PlanReport,
    /// GA generations (empty for the other solvers).
    pub generations: Vec<GenerationReport>,
    /// Algorithm 1's candidate set of the accepted attempt (least scatter first), or why not.
    pub candidates: Result<Vec<MinScatter>, String>,
    /// Walk along the planning hull (for dragging fingers).
    pub walk: BoundaryWalk,
}

/// Plans `shape` and gathers the candidate table; `on_generation` reports GA progress.
pub fn analyse(
    shape: &Shape,
    params: &PlanParams,
    on_generation: Option<Box<dyn Fn(usize) + Send>>,
) -> Result<Analysis, String> {
    analyse_cancellable(shape, params, on_generation, CancelFlag::default())
}

/// [`analyse`], stopped (with the planner's "cancelled" error) once `cancel` is set.
pub fn analyse_cancellable(
    shape: &Shape,
    params: &PlanParams,
    on_generation: Option<Box<dyn Fn(usize) + Send>>,
    cancel: CancelFlag,
) -> Result<Analysis, String> {
    let mut rec = GenerationCollector::new(on_generation, cancel);
    let report = plan_with_recorder(shape, params, &mut rec).map_err(|e| e.to_string())?;
    let candidates = candidate_table(&report);
    let walk = BoundaryWalk::new(&report.convexified.hull);
    Ok(Analysis {
        report,
        generations: rec.generations,
        candidates,
        walk,
    })
}

/// The candidate set `D_n = {F : b(F) > τ_n}` of the accepted attempt, from the planner's
/// exhaustive enumeration (with the same tolerance as Algorithm 1).
pub fn candidate_table(report: &PlanReport) -> Result<Vec<MinScatter>, String> {
    let plan = report.plan().ok_or("no cage, so no candidate set")?;
    if report.pivots.len() > CANDIDATE_PIVOT_LIMIT {
        return Err(format!(
            "the candidate table is enumerated up to {CANDIDATE_PIVOT_LIMIT} pivots"
        ));
    }
    let threshold = plan.tau + MARGIN_REL_TOL * report.table.scale();
    candidates(
        &report.table,
        plan.fingers.len(),
        threshold,
        report.params.scatter,
        CANDIDATE_ROWS,
        &(),
    )
    .map_err(|e| e.to_string())
}

/// Whether planning is quick enough to run on the UI thread (a few ms at 48 pivots).
pub fn is_quick(params: &PlanParams) -> bool {
    match params.solver.resolve(params.pivots) {
        SolverKind::Ga => false,
        SolverKind::Exhaustive => params.pivots <= 64,
        _ => params.pivots <= 400,
    }
}
