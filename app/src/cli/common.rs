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

/// `help` followed by the default the planner gives it, so the help shows the defaults of
/// [`PlanParams::default`] without typing them again.
fn with_default(help: &str, value: impl std::fmt::Display) -> String {
    format!("{help} [default: {value}]")
}

fn defaults() -> PlanParams {
    PlanParams::default()
}

/// The planner's parameters as flags (DESIGN §9). Every flag is optional: the parameters start
/// from `--params FILE.json` (a `PlanParams` JSON, missing keys at their defaults) or from
/// [`PlanParams::default`], and each flag given overrides its parameter.
#[derive(Args, Debug, Clone, Default, PartialEq)]
pub struct PlanFlags {
    /// A `PlanParams` JSON file (as `caging plan --json` prints under `params`, or the viewer
    /// saves); flags given on the command line override it.
    #[arg(long, value_name = "FILE.json")]
    pub params: Option<PathBuf>,
    #[arg(long, help = with_default("Pivot count N", defaults().pivots))]
    pub pivots: Option<usize>,
    #[arg(long, help = with_default("First finger count tried", defaults().min_fingers))]
    pub min_fingers: Option<usize>,
    #[arg(long, help = with_default("Last finger count tried (at most 6)", defaults().max_fingers))]
    pub max_fingers: Option<usize>,
    #[arg(long, help = with_default("Search: exhaustive, exact, ga, or auto (exact up to 1200 pivots, GA beyond)", defaults().solver.name()))]
    pub solver: Option<String>,
    #[arg(long, help = with_default("Seed of the GA (and of every random choice)", defaults().seed))]
    pub seed: Option<u64>,
    #[arg(long, help = with_default("Finger radius, in the shape's units (planning on the object grown by it)", defaults().finger_radius))]
    pub finger_radius: Option<f64>,
    /// τ rule: `default` (scale-free) or `paper` (squared pixel margins) [default: default].
    #[arg(long)]
    pub tau_rule: Option<String>,
    /// Sensor resolution for `--tau-rule paper` (pixels per shape unit).
    #[arg(long)]
    pub px_per_unit: Option<f64>,
    /// Scatter: `perimeter` or `pairwise` [default: perimeter].
    #[arg(long)]
    pub scatter: Option<String>,
    #[arg(long, help = with_default("GA population", defaults().ga.population))]
    pub ga_population: Option<usize>,
    #[arg(long, help = with_default("GA generations per phase", defaults().ga.generations))]
    pub ga_generations: Option<usize>,
}

/// Reads a `PlanParams` JSON file; a bad file is an input error naming it.
pub fn read_params(path: &Path) -> Result<PlanParams, CliError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        CliError::input(format!(
            "{}: cannot read the parameters: {e}",
            path.display()
        ))
    })?;
    serde_json::from_str(&text)
        .map_err(|e| CliError::input(format!("{}: not a PlanParams JSON: {e}", path.display())))
}

impl PlanFlags {
    /// The planner parameters these flags describe: `--params` (or the defaults), overridden by
    /// every flag given.
    pub fn to_params(&self) -> Result<PlanParams, CliError> {
        let mut p = match &self.params {
            Some(path) => read_params(path)?,
            None => PlanParams::default(),
        };
        if let Some(s) = &self.solver {
            p.solver = SolverKind::parse(s).ok_or_else(|| {
                CliError::input(format!(
                    "--solver {s}: expected exhaustive, exact, ga or auto"
                ))
            })?;
        }
        if let Some(rule) = &self.tau_rule {
            p.tau = match rule.as_str() {
                "default" => TauRule::default(),
                "paper" => TauRule::Paper { px_per_unit: None },
                other => {
                    return Err(CliError::input(format!(
                        "--tau-rule {other}: expected default or paper"
                    )))
                }
            };
        }
        if let (Some(px), TauRule::Paper { px_per_unit }) = (self.px_per_unit, &mut p.tau) {
            *px_per_unit = Some(px);
        }
        if let Some(s) = &self.scatter {
            p.scatter = match s.as_str() {
                "perimeter" => ScatterKind::Perimeter,
                "pairwise" => ScatterKind::PairwiseSum,
                other => {
                    return Err(CliError::input(format!(
                        "--scatter {other}: expected perimeter or pairwise"
                    )))
                }
            };
        }
        let set = |target: &mut usize, v: Option<usize>| {
            if let Some(v) = v {
                *target = v;
            }
        };
        set(&mut p.pivots, self.pivots);
        set(&mut p.min_fingers, self.min_fingers);
        set(&mut p.max_fingers, self.max_fingers);
        set(&mut p.ga.population, self.ga_population);
        set(&mut p.ga.generations, self.ga_generations);
        if let Some(s) = self.seed {
            p.seed = s;
        }
        if let Some(r) = self.finger_radius {
            p.finger_radius = r;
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

/// The output of a report subcommand (`bench`, `table2`, `resolution`): `doc` saved to `save`
/// when given, then printed as JSON with `json`, otherwise as the table `table` writes.
pub fn emit_report(
    doc: &serde_json::Value,
    save: Option<&Path>,
    json: bool,
    out: &mut dyn std::io::Write,
    table: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> Result<(), CliError> {
    if let Some(path) = save {
        save_json(path, doc)?;
    }
    if json {
        let text = serde_json::to_string_pretty(doc).map_err(CliError::failure)?;
        writeln!(out, "{text}")?;
    } else {
        table(out)?;
    }
    Ok(())
}

/// `--save FILE` of the report subcommands (`bench`, `table2`, `resolution`): the JSON document
/// `--json` prints, written atomically (a temporary file renamed into place when complete).
fn save_json(path: &Path, value: &serde_json::Value) -> Result<(), CliError> {
    let text = serde_json::to_string_pretty(value).map_err(CliError::failure)?;
    crate::viewer::export::write_atomic(path, format!("{text}\n").as_bytes())
        .map_err(CliError::failure)
}
