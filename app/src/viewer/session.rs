//! Runtime data of the viewer: the loaded shape, the plan with everything the planner reported,
//! the candidate table, the GA generations and the teaching fingers. Never persisted.
//!
//! What a plan gives the viewer ([`Analysis`]) lives in [`super::analysis`], which both this
//! module and [`super::teaching`] build on (neither imports the other's dependents).

use super::analysis::Analysis;
use super::teaching::Fingers;
use caging_planner::input::{builtin, load_shape, Shape};
use caging_planner::spatial::mesh::{load_solid, Solid};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Where a shape came from.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ShapeSource {
    /// A built-in shape by name (`polygon`, `rectangle`, `cylinder`).
    Builtin(String),
    /// A built-in 3D solid by name (`box`, `cylinder`: [`Solid::builtin`]).
    Solid(String),
    /// A file (`.json` outline / dataset, `.png` mask, `.pcd` depth frame; `.obj` / `.stl`
    /// meshes are 3D targets).
    File(PathBuf),
}

/// The names of the built-in 3D solids ([`Solid::builtin`]).
pub const SOLID_NAMES: [&str; 2] = ["box", "cylinder"];

/// Whether `path` is a mesh file (`.obj`, `.stl`, any case): a 3D target.
pub fn is_mesh_file(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("obj") || e.eq_ignore_ascii_case("stl"))
}

impl ShapeSource {
    /// A command-line argument: a file when it exists, else a built-in name (`box` is the
    /// built-in 3D solid; the other names the 2D built-ins, as for `caging plan`), else a file
    /// path (which then fails to load with a clear error).
    pub fn from_arg(arg: &Path) -> Self {
        match arg.to_str() {
            Some(name) if !arg.exists() && builtin::by_name(name).is_some() => {
                Self::Builtin(name.into())
            }
            Some(name) if !arg.exists() && Solid::builtin(name).is_some() => {
                Self::Solid(name.into())
            }
            _ => Self::File(arg.to_path_buf()),
        }
    }

    /// Whether this is a 3D target (a built-in solid or a mesh file).
    pub fn is_spatial(&self) -> bool {
        match self {
            Self::Solid(_) => true,
            Self::File(p) => is_mesh_file(p),
            Self::Builtin(_) => false,
        }
    }

    /// Loads the shape (2D sources only).
    pub fn load(&self) -> Result<Shape, String> {
        match self {
            Self::Builtin(name) => {
                builtin::by_name(name).ok_or_else(|| format!("no built-in shape `{name}`"))
            }
            Self::Solid(name) => Err(format!("`{name}` is a 3D solid, not a planar shape")),
            Self::File(path) if is_mesh_file(path) => Err(format!(
                "{} is a 3D mesh, not a planar shape",
                path.display()
            )),
            Self::File(path) if super::depth::is_depth_file(path) => {
                super::depth::DepthView::open(path, None).map(|v| v.shape())
            }
            Self::File(path) => load_shape(path).map_err(|e| e.to_string()),
        }
    }

    /// Loads the solid (3D sources only): errors name the file, as `caging plan` reports them.
    pub fn load_solid(&self) -> Result<Solid, String> {
        match self {
            Self::Solid(name) => {
                Solid::builtin(name).ok_or_else(|| format!("no built-in solid `{name}`"))
            }
            Self::File(path) if is_mesh_file(path) => load_solid(path).map_err(|e| e.to_string()),
            other => Err(format!("{} is not a 3D target", other.label())),
        }
    }

    /// Short label.
    pub fn label(&self) -> String {
        match self {
            Self::Builtin(n) => n.clone(),
            Self::Solid(n) => format!("{n} (3D)"),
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

/// The 3D targets offered in the list: the built-in solids, then `assets/meshes/*.obj|stl`
/// when present.
pub fn solid_list() -> Vec<ShapeSource> {
    let mut list: Vec<ShapeSource> = SOLID_NAMES
        .iter()
        .map(|n| ShapeSource::Solid((*n).into()))
        .collect();
    for dir in asset_dirs_of("meshes") {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        let mut files: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| is_mesh_file(p))
            .collect();
        files.sort();
        list.extend(files.into_iter().map(ShapeSource::File));
        break;
    }
    list
}

fn asset_dirs() -> Vec<PathBuf> {
    asset_dirs_of("shapes")
}

/// `assets/<name>` under the working directory, then under the workspace.
fn asset_dirs_of(name: &str) -> Vec<PathBuf> {
    vec![
        Path::new("assets").join(name),
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../assets")
            .join(name),
    ]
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
    /// The re-search shown by the research stage (index into the concave report's).
    pub research: usize,
    /// The combination of candidates shown by the research stage.
    pub trial: usize,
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
            research: 0,
            trial: 0,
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
                // The research stage opens on the plan's re-search, at its chosen set.
                let (research, trial) = a
                    .report
                    .concave
                    .as_ref()
                    .and_then(|c| {
                        let i = c.researches.iter().position(|(_, r)| r.certified)?;
                        let t = c.researches[i].1.trials.iter().position(|t| {
                            matches!(t.fate, caging_planner::concave::Fate::Chosen { .. })
                        })?;
                        Some((i, t))
                    })
                    .unwrap_or((0, 0));
                self.research = research;
                self.trial = trial;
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
