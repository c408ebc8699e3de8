//! `caging plan SHAPE [flags] [--json] [--save F]`.

use super::common::{load_shape_arg, plan_error, with_recorder, PlanFlags};
use super::{CliError, CliResult, EXIT_NO_CAGE, EXIT_OK};
use caging_planner::plan::plan_with_recorder;
use caging_planner::report::{plan_json, plan_table};
use clap::Args;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `caging plan`.
#[derive(Args, Debug)]
pub struct PlanArgs {
    /// Shape file (.json outline or dataset, .png mask; .obj/.stl mesh: 3D) or built-in name
    /// (polygon, rectangle, cylinder; box: 3D).
    #[arg(default_value = "polygon")]
    pub shape: String,
    /// 2 or 3; default: 3 for .obj/.stl meshes and `box`, else 2. In 3D the defaults are 200
    /// pivots and 4 to 6 fingers.
    #[arg(long, value_parser = clap::value_parser!(u8).range(2..=3))]
    pub dim: Option<u8>,
    #[command(flatten)]
    pub flags: PlanFlags,
    /// Print the `caging.plan/1` JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Write a Rerun recording of every stage.
    #[arg(long, value_name = "FILE.rrd")]
    pub save: Option<PathBuf>,
    #[command(flatten)]
    pub depth: super::depth::DepthFlags,
    /// Also certify the plan in SE(2) (DESIGN §6.2): adds the `verify` object and a table line.
    #[arg(long)]
    pub verify: bool,
}

/// Runs `caging plan`.
pub fn run(args: PlanArgs, out: &mut dyn Write) -> CliResult {
    if args.depth.is_depth(&args.shape) {
        let (f, d) = (&args.flags, &args.depth);
        return super::depth::run_plan(&args.shape, f, d, args.json, args.save.as_ref(), out);
    }
    args.depth.check_unused(&args.shape)?;
    let shape = load_shape_arg(&args.shape)?;
    let params = args.flags.to_params()?;
    let (report, verified) = with_recorder(args.save.as_ref(), "caging_plan", |rec| {
        let report =
            plan_with_recorder(&shape, &params, rec).map_err(|e| plan_error(&args.shape, &e))?;
        let verified = if args.verify {
            super::verify::verify_plan_json(&args.shape, &report, rec)?
        } else {
            None
        };
        Ok((report, verified))
    })?;
    if args.json {
        let mut json = plan_json(&report);
        json.verify = verified;
        let text = serde_json::to_string_pretty(&json).map_err(CliError::failure)?;
        writeln!(out, "{text}")?;
    } else {
        write!(out, "{}", plan_table(&report))?;
        if let Some(v) = &verified {
            writeln!(out, "{}", v.summary_line())?;
        }
    }
    Ok(if report.plan().is_some() {
        EXIT_OK
    } else {
        EXIT_NO_CAGE
    })
}
