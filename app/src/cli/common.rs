//! Flags shared by the subcommands and the helpers that turn them into planner parameters.

use super::CliError;
use caging_planner::input::{builtin, load_shape, Shape};
use caging_planner::margin::ScatterKind;
use caging_planner::plan::{ParamProblem, PlanError, PlanParams};
use caging_planner::recorder::Recorder;
use caging_planner::rrd::RrdRecorder;
use caging_planner::search::SolverKind;
use caging_planner::tau::{TauError, TauRule};
use clap::Args;
use std::path::{Path, PathBuf};

/// The planner's parameters as flags (DESIGN §9).
#[derive(Args, Debug, Clone)]
pub struct PlanFlags {
    /// Pivot count N.
    #[arg(long, default_value_t = 48)]
    pub pivots: usize,
    /// First finger count tried.
    #[arg(long, default_value_t = 3)]
    pub min_fingers: usize,
    /// Last finger count tried (at most 6).
    #[arg(long, default_value_t = 4)]
    pub max_fingers: usize,
    /// Search: exhaustive, exact, ga, or auto (exact up to 1200 pivots, GA beyond).
    #[arg(long, default_value = "auto")]
    pub solver: String,
    /// Seed of the GA (and of every random choice).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Finger radius, in the shape's units (planning on the object grown by it).
    #[arg(long, default_value_t = 0.0)]
    pub finger_radius: f64,
    /// τ rule: `default` (scale-free) or `paper` (squared pixel margins).
    #[arg(long, default_value = "default")]
    pub tau_rule: String,
    /// Sensor resolution for `--tau-rule paper` (pixels per shape unit).
    #[arg(long)]
    pub px_per_unit: Option<f64>,
    /// Scatter: `perimeter` or `pairwise`.
    #[arg(long, default_value = "perimeter")]
    pub scatter: String,
    /// GA population.
    #[arg(long)]
    pub ga_population: Option<usize>,
    /// GA generations per phase.
    #[arg(long)]
    pub ga_generations: Option<usize>,
}

impl PlanFlags {
    /// The planner parameters these flags describe.
    pub fn to_params(&self) -> Result<PlanParams, CliError> {
        let solver = SolverKind::parse(&self.solver).ok_or_else(|| {
            CliError::input(format!(
                "--solver {}: expected exhaustive, exact, ga or auto",
                self.solver
            ))
        })?;
        let tau = match self.tau_rule.as_str() {
            "default" => TauRule::default(),
            "paper" => TauRule::Paper {
                px_per_unit: self.px_per_unit,
            },
            other => {
                return Err(CliError::input(format!(
                    "--tau-rule {other}: expected default or paper"
                )))
            }
        };
        let scatter = match self.scatter.as_str() {
            "perimeter" => ScatterKind::Perimeter,
            "pairwise" => ScatterKind::PairwiseSum,
            other => {
                return Err(CliError::input(format!(
                    "--scatter {other}: expected perimeter or pairwise"
                )))
            }
        };
        let mut p = PlanParams {
            pivots: self.pivots,
            min_fingers: self.min_fingers,
            max_fingers: self.max_fingers,
            solver,
            seed: self.seed,
            finger_radius: self.finger_radius,
            tau,
            scatter,
            ..PlanParams::default()
        };
        if let Some(n) = self.ga_population {
            p.ga.population = n;
        }
        if let Some(n) = self.ga_generations {
            p.ga.generations = n;
        }
        Ok(p)
    }
}

/// A planning error as the command line reports it: the planner's words (which name parameters,
/// not flags), the shape it was about, and the flag to use where one fixes it.
pub fn plan_error(shape: &str, e: &PlanError) -> CliError {
    let needs_resolution = matches!(e, PlanError::InvalidParams(ps) if ps.iter().any(|p| {
        matches!(p, ParamProblem::Tau(TauError::NeedsResolution(_)))
    }));
    let hint = if needs_resolution {
        " (pass --px-per-unit)"
    } else {
        ""
    };
    CliError::input(format!("{shape}: {e}{hint}"))
}

/// A shape argument: a file (`.json` outline/dataset, `.png` mask) or a built-in name
/// (`polygon`, `rectangle`, `cylinder`).
pub fn load_shape_arg(arg: &str) -> Result<Shape, CliError> {
    let path = Path::new(arg);
    if !path.exists() {
        if let Some(s) = builtin::by_name(arg) {
            return Ok(s);
        }
    }
    load_shape(path).map_err(CliError::input)
}

/// Runs `work` with a recorder: a Rerun file when `save` is given (written atomically: the file
/// appears under its name only when complete), otherwise the no-op recorder.
pub fn with_recorder<T>(
    save: Option<&PathBuf>,
    app_id: &str,
    work: impl FnOnce(&mut dyn Recorder) -> Result<T, CliError>,
) -> Result<T, CliError> {
    match save {
        None => work(&mut ()),
        Some(path) => {
            let mut rec = RrdRecorder::create(path, app_id).map_err(CliError::failure)?;
            let value = work(&mut rec)?;
            rec.finish().map_err(CliError::failure)?;
            Ok(value)
        }
    }
}
