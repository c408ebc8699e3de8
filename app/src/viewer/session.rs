//! Runtime data of the viewer: the loaded shape, the plan with everything the planner reported,
//! the candidate table, the GA generations and the teaching fingers. Never persisted.

use super::teaching::Fingers;
use caging_planner::input::{builtin, load_shape, Shape};
use caging_planner::kernel::MARGIN_REL_TOL;
use caging_planner::pivots::BoundaryWalk;
use caging_planner::plan::{plan_with_recorder, PlanParams, PlanReport};
use caging_planner::recorder::Recorder;
use caging_planner::search::exhaustive::candidates;
use caging_planner::search::ga::GenerationReport;
use caging_planner::search::{MinScatter, SolverKind};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Where a shape came from.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ShapeSource {
    /// A built-in shape by name (`polygon`, `rectangle`, `cylinder`).
    Builtin(String),
    /// A file (`.json` outline / dataset, `.png` mask).
    File(PathBuf),
}

impl ShapeSource {
    /// A command-line argument: a file when it exists, else a built-in name, else a file path
    /// (which then fails to load with a clear error).
    pub fn from_arg(arg: &Path) -> Self {
        match arg.to_str() {
            Some(name) if !arg.exists() && builtin::by_name(name).is_some() => {
                Self::Builtin(name.into())
            }
            _ => Self::File(arg.to_path_buf()),
        }
    }

    /// Loads the shape.
    pub fn load(&self) -> Result<Shape, String> {
        match self {
            Self::Builtin(name) => {
                builtin::by_name(name).ok_or_else(|| format!("no built-in shape `{name}`"))
            }
            Self::File(path) => load_shape(path).map_err(|e| e.to_string()),
        }
    }

    /// Short label.
    pub fn label(&self) -> String {
        match self {
            Self::Builtin(n) => n.clone(),
            Self::File(p) => p.file_name().map_or_else(
                || p.display().to_string(),
                |f| f.to_string_lossy().into_owned(),
            ),
        }
    }
}

/// The shapes offered in the list: the built-ins, then `assets/shapes/*.json` when present.
pub fn shape_list() -> Vec<ShapeSource> {
    let mut list: Vec<ShapeSource> = builtin::NAMES
        .iter()
        .map(|n| ShapeSource::Builtin((*n).into()))
        .collect();
    for dir in asset_dirs() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        let mut files: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "json" || e == "png"))
            .collect();
        files.sort();
        list.extend(files.into_iter().map(ShapeSource::File));
        break;
    }
    list
}

fn asset_dirs() -> Vec<PathBuf> {
    let mut dirs = vec![PathBuf::from("assets/shapes")];
    dirs.push(Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/shapes"));
    dirs
}

/// Collects the GA's generations (the `generation` timeline of the recordings).
#[derive(Default)]
pub struct GenerationCollector {
    /// Every generation reported, in order.
    pub generations: Vec<GenerationReport>,
    /// Called with the count so far (progress of a background job).
    pub on_generation: Option<Box<dyn Fn(usize) + Send>>,
}

impl caging_planner::search::SearchObserver for GenerationCollector {
    fn generation(&mut self, report: &GenerationReport) {
        self.generations.push(report.clone());
        if let Some(f) = &self.on_generation {
            f(self.generations.len());
        }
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
    let mut rec = GenerationCollector {
        generations: Vec::new(),
        on_generation,
    };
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

/// The loaded shape with its plan.
pub struct Session {
    /// Where the shape came from.
    pub source: ShapeSource,
    /// The shape (the last one that loaded).
    pub shape: Shape,
    /// The plan, when the parameters were valid.
    pub analysis: Option<Analysis>,
    /// Why the last plan failed (bad parameters).
    pub plan_error: Option<String>,
    /// The fingers shown: the plan's, a candidate's, or dragged.
    pub fingers: Option<Fingers>,
    /// Selected finger (its neighbours' CC regions are drawn).
    pub selected_finger: usize,
    /// Selected pivot (the C/CC stage draws its CC region).
    pub selected_pivot: usize,
    /// Selected GA generation.
    pub generation: usize,
    /// Selected candidate row, when its set is shown.
    pub candidate: Option<usize>,
    /// The last replay of the plan (or why it failed).
    pub replay: Option<Result<super::replay::ReplayRun, String>>,
    /// Replay playback time, simulated seconds.
    pub replay_time: f64,
    /// The last verification of the shown fingers (or why it failed).
    pub verify: Option<Result<super::verify::VerifyRun, String>>,
    /// The slice shown by the verify stage's θ slider.
    pub verify_slice: usize,
    /// Progress along the escape path, `[0, 1]`.
    pub verify_progress: f64,
    /// Whether wall times are shown (off for reproducible screenshots and snapshots).
    pub show_timings: bool,
}

impl Session {
    /// A session on `shape`, not planned yet.
    pub fn new(source: ShapeSource, shape: Shape) -> Self {
        Self {
            source,
            shape,
            analysis: None,
            plan_error: None,
            fingers: None,
            selected_finger: 0,
            selected_pivot: 0,
            generation: 0,
            candidate: None,
            replay: None,
            replay_time: 0.0,
            verify: None,
            verify_slice: 0,
            verify_progress: 0.0,
            show_timings: true,
        }
    }

    /// Installs a finished analysis (or its error) and shows the plan's fingers.
    pub fn install(&mut self, result: Result<Analysis, String>) {
        match result {
            Ok(a) => {
                self.fingers = Fingers::of_plan(&a);
                self.generation = a.generations.len().saturating_sub(1);
                self.selected_finger = self.selected_finger.min(
                    self.fingers
                        .as_ref()
                        .map_or(0, |f| f.len().saturating_sub(1)),
                );
                self.selected_pivot = self
                    .selected_pivot
                    .min(a.report.pivots.len().saturating_sub(1));
                self.candidate = None;
                self.plan_error = None;
                self.replay = None;
                self.replay_time = 0.0;
                self.verify = None;
                self.analysis = Some(a);
            }
            Err(e) => {
                self.plan_error = Some(e);
            }
        }
    }
}
