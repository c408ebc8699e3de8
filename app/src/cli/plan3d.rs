//! `caging plan MESH.obj|MESH.stl|box|cylinder --dim 3 [flags] [--json] [--save F]`: a 3D plan
//! (DESIGN §11, issue 12).
//!
//! 1. [`is_spatial`] decides from `--dim`, or else from the argument: a `.obj`/`.stl` file or
//!    the built-in `box` is 3D (`cylinder` is 2D unless `--dim 3`);
//! 2. the command line is parsed again with the 3D flags and defaults ([`Plan3dArgs`]: 200
//!    pivots, 4 to 6 fingers), so the 2D defaults never leak into a 3D plan;
//! 3. the mesh is read and validated (bad input: exit 2, one line naming the file), planned by
//!    [`plan_spatial`] on its convex hull, and printed as a table or `caging.plan3d/1`.

use super::plan::PlanArgs;
use super::{CliError, CliResult, EXIT_BAD_INPUT, EXIT_NO_CAGE, EXIT_OK};
use caging_planner::recorder::Recorder;
use caging_planner::report::{plan3d_json, plan3d_table};
use caging_planner::rrd::RrdRecorder;
use caging_planner::spatial::etplanning::{plan_spatial, SpatialParams, SpatialPlanError};
use caging_planner::spatial::mesh::{load_solid, Solid};
use caging_planner::spatial::pivots::PivotParams;
use caging_planner::spatial::search::SpatialSolver;
use caging_planner::tau::TauRule;
use clap::{Args, Parser, Subcommand};
use std::ffi::OsString;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Whether `caging plan` is asked for a 3D plan: `--dim 3`, or (without `--dim`) a mesh file
/// (`.obj`, `.stl`) or the built-in `box`.
pub fn is_spatial(args: &PlanArgs) -> bool {
    match args.dim {
        Some(d) => d == 3,
        None => is_mesh_arg(&args.shape),
    }
}

/// Whether `shape` names a mesh file (`.obj`, `.stl`) or the built-in `box`.
pub fn is_mesh_arg(shape: &str) -> bool {
    let path = Path::new(shape);
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    matches!(ext.as_deref(), Some("obj" | "stl")) || (shape == "box" && !path.exists())
}

#[derive(Parser, Debug)]
#[command(name = "caging")]
struct Cli3d {
    #[command(subcommand)]
    command: Command3d,
}

#[derive(Subcommand, Debug)]
enum Command3d {
    Plan(Plan3dArgs),
}

/// Arguments of `caging plan … --dim 3`, with the 3D defaults.
#[derive(Args, Debug)]
pub struct Plan3dArgs {
    /// Mesh file (.obj, .stl) or built-in name (box, cylinder).
    pub shape: String,
    /// Dimension (3 here).
    #[arg(long)]
    pub dim: Option<u8>,
    /// Pivot count N.
    #[arg(long, default_value_t = PivotParams::default().count)]
    pub pivots: usize,
    /// First finger count tried (4 to 6).
    #[arg(long, default_value_t = SpatialParams::default().min_fingers)]
    pub min_fingers: usize,
    /// Last finger count tried (4 to 6).
    #[arg(long, default_value_t = SpatialParams::default().max_fingers)]
    pub max_fingers: usize,
    /// Search: exhaustive, ga, or auto (exhaustive up to 200,000 sets per finger count).
    #[arg(long, default_value = "auto")]
    pub solver: String,
    /// Seed of the pivots and of the GA.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Finger sphere radius, in the mesh's units.
    #[arg(long, default_value_t = 0.0)]
    pub finger_radius: f64,
    /// τ rule: only `default` (scale-free, on the hull's surface scale) in 3D.
    #[arg(long, default_value = "default")]
    pub tau_rule: String,
    /// GA population.
    #[arg(long)]
    pub ga_population: Option<usize>,
    /// GA generations per phase.
    #[arg(long)]
    pub ga_generations: Option<usize>,
    /// Print the `caging.plan3d/1` JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Write a Rerun recording.
    #[arg(long, value_name = "FILE.rrd")]
    pub save: Option<PathBuf>,
}

impl Plan3dArgs {
    /// The planner parameters these flags describe.
    pub fn to_params(&self) -> Result<SpatialParams, CliError> {
        let solver = parse_solver(&self.solver)?;
        check_tau_rule(&self.tau_rule)?;
        let mut p = SpatialParams {
            pivots: PivotParams {
                count: self.pivots,
                ..PivotParams::default()
            },
            min_fingers: self.min_fingers,
            max_fingers: self.max_fingers,
            solver,
            seed: self.seed,
            finger_radius: self.finger_radius,
            tau: TauRule::default(),
            ..SpatialParams::default()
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

/// A mesh argument: a file (`.obj`, `.stl`) or a built-in name (`box`, `cylinder`).
pub fn load_solid_arg(arg: &str) -> Result<Solid, CliError> {
    let path = Path::new(arg);
    if !path.exists() {
        if let Some(s) = Solid::builtin(arg) {
            return Ok(s);
        }
    }
    load_solid(path).map_err(CliError::input)
}

/// Runs `caging plan … --dim 3` from the whole command line `argv`.
pub fn run(argv: &[OsString], out: &mut dyn Write) -> CliResult {
    let cli = Cli3d::try_parse_from(argv).map_err(|e| {
        let text = e.render().to_string();
        let line = text.lines().next().unwrap_or("bad arguments");
        CliError {
            code: EXIT_BAD_INPUT,
            message: format!("plan --dim 3: {}", line.trim_start_matches("error: ")),
        }
    })?;
    let Command3d::Plan(args) = cli.command;
    let solid = load_solid_arg(&args.shape)?;
    let params = args.to_params()?;
    let plan = with_spatial_recorder(args.save.as_deref(), |rec| {
        plan_spatial(&solid, &params, rec).map_err(|e| plan3d_error(&args.shape, &e))
    })?;
    if args.json {
        let text = serde_json::to_string_pretty(&plan3d_json(&plan)).map_err(CliError::failure)?;
        writeln!(out, "{text}")?;
    } else {
        write!(out, "{}", plan3d_table(&plan))?;
    }
    Ok(if plan.result.is_some() {
        EXIT_OK
    } else {
        EXIT_NO_CAGE
    })
}

/// The 3D parameters `caging view MESH` takes from the planner's flags (`PlanFlags`, whose
/// defaults are 2D): the 3D defaults, with the flags given applied; flags without a 3D meaning
/// (`--params`, `--scatter`, `--px-per-unit`, a τ rule other than `default`, `--solver exact`)
/// are bad input.
pub fn params_from_flags(f: &super::common::PlanFlags) -> Result<SpatialParams, CliError> {
    let not3d = |flag: &str| CliError::input(format!("{flag} does not apply to 3D targets"));
    if f.params.is_some() {
        return Err(not3d("--params"));
    }
    if f.scatter.is_some() {
        return Err(not3d("--scatter"));
    }
    if f.px_per_unit.is_some() {
        return Err(not3d("--px-per-unit"));
    }
    let mut p = SpatialParams::default();
    if let Some(n) = f.pivots {
        p.pivots.count = n;
    }
    if let Some(n) = f.min_fingers {
        p.min_fingers = n;
    }
    if let Some(n) = f.max_fingers {
        p.max_fingers = n;
    }
    if let Some(s) = &f.solver {
        p.solver = parse_solver(s)?;
    }
    if let Some(s) = f.seed {
        p.seed = s;
    }
    if let Some(r) = f.finger_radius {
        p.finger_radius = r;
    }
    if let Some(t) = &f.tau_rule {
        check_tau_rule(t)?;
    }
    if let Some(n) = f.ga_population {
        p.ga.population = n;
    }
    if let Some(n) = f.ga_generations {
        p.ga.generations = n;
    }
    Ok(p)
}

fn parse_solver(s: &str) -> Result<SpatialSolver, CliError> {
    SpatialSolver::parse(s).ok_or_else(|| {
        CliError::input(format!(
            "--solver {s}: expected exhaustive, ga or auto in 3D"
        ))
    })
}

fn check_tau_rule(t: &str) -> Result<(), CliError> {
    if t == "default" {
        Ok(())
    } else {
        Err(CliError::input(format!(
            "--tau-rule {t}: only `default` applies to 3D plans"
        )))
    }
}

/// Runs `work` with a recording when `save` is given (written atomically; a 3D plan gets the
/// 3D blueprint), otherwise with the no-op recorder.
pub(crate) fn with_spatial_recorder<T>(
    save: Option<&Path>,
    work: impl FnOnce(&mut dyn Recorder) -> Result<T, CliError>,
) -> Result<T, CliError> {
    match save {
        None => work(&mut ()),
        Some(path) => {
            let mut rec = RrdRecorder::create(path, "caging_plan3d").map_err(CliError::failure)?;
            let value = work(&mut rec)?;
            rec.finish().map_err(CliError::failure)?;
            Ok(value)
        }
    }
}

/// A planning error as the command line reports it (mesh errors already name the file).
pub(crate) fn plan3d_error(shape: &str, e: &SpatialPlanError) -> CliError {
    match e {
        SpatialPlanError::Mesh(m) => CliError::input(m),
        other => CliError::input(format!("{shape}: {other}")),
    }
}
