//! `caging export-samples [--out recordings/] [--assets assets/]`: regenerates the sample
//! recordings of `recordings/` (issue 4), one per Table 2 target and a few real outlines, each
//! planned with the GA so that the `generation` timeline is filled, and a physics replay (the
//! `sim_time` timeline). `recordings/README.md` says what each file shows.

use super::common::{load_shape_arg, with_recorder};
use super::{CliError, CliResult, EXIT_OK};
use caging_planner::plan::{plan_with_recorder, PlanParams};
use caging_planner::search::SolverKind;
use clap::Args;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Arguments of `caging export-samples`.
#[derive(Args, Debug)]
pub struct ExportArgs {
    /// Output folder (created if missing).
    #[arg(long, default_value = "recordings")]
    pub out: PathBuf,
    /// Folder the sample outlines are read from.
    #[arg(long, default_value = "assets")]
    pub assets: PathBuf,
}

/// One sample recording.
struct Sample {
    /// File written in the output folder.
    file: &'static str,
    /// Path relative to the assets folder.
    shape: &'static str,
    /// Finger radius, in the shape's units.
    finger_radius: f64,
}

/// Largest size of a committed sample (issue 4).
pub const MAX_SAMPLE_BYTES: u64 = 2 * 1024 * 1024;

/// The samples: the paper's three Table 2 targets, and real outlines (an outline JSON with a
/// pocket, a font glyph, a traced mask), all read from the assets folder.
const SAMPLES: &[Sample] = &[
    Sample {
        file: "rectangle.rrd",
        shape: "shapes/rectangle.json",
        finger_radius: 0.0,
    },
    Sample {
        file: "cylinder.rrd",
        shape: "shapes/cylinder.json",
        finger_radius: 0.0,
    },
    Sample {
        file: "polygon.rrd",
        shape: "shapes/polygon.json",
        finger_radius: 0.005,
    },
    Sample {
        file: "mug.rrd",
        shape: "shapes/mug.json",
        finger_radius: 0.0,
    },
    Sample {
        file: "duck.rrd",
        shape: "shapes/duck.json",
        finger_radius: 0.0,
    },
    Sample {
        file: "fa_cog.rrd",
        shape: "shapes/fa_cog.json",
        finger_radius: 0.0,
    },
    Sample {
        file: "horse_mask.rrd",
        shape: "masks/horse.png",
        finger_radius: 0.0,
    },
];

/// Replay samples: `caging replay INPUT --save FILE` (the plan, then trial 0 on `sim_time`).
const REPLAY_SAMPLES: &[(&str, &str)] = &[("rectangle_replay.rrd", "shapes/rectangle.json")];

/// Planner parameters of the samples: defaults with the GA, seed 0.
fn sample_params(s: &Sample) -> PlanParams {
    PlanParams {
        solver: SolverKind::Ga,
        seed: 0,
        finger_radius: s.finger_radius,
        ..PlanParams::default()
    }
}

fn shape_arg(assets: &Path, s: &Sample) -> String {
    assets.join(s.shape).to_string_lossy().into_owned()
}

/// Runs `caging export-samples`.
pub fn run(a: ExportArgs, out: &mut dyn Write, err: &mut dyn Write) -> CliResult {
    std::fs::create_dir_all(&a.out)
        .map_err(|e| CliError::failure(format!("{}: {e}", a.out.display())))?;
    for s in SAMPLES {
        let arg = shape_arg(&a.assets, s);
        let shape = load_shape_arg(&arg)?;
        let path = a.out.join(s.file);
        let report = with_recorder(Some(&path), "caging_sample", |rec| {
            plan_with_recorder(&shape, &sample_params(s), rec)
                .map_err(|e| CliError::input(format!("{arg}: {e}")))
        })?;
        let bytes = std::fs::metadata(&path)?.len();
        let margin = report.plan().map_or_else(
            || "no cage".to_string(),
            |p| format!("margin {:.6} {}", p.margin, shape.units()),
        );
        writeln!(
            out,
            "{}  {:>8} bytes  {} ({})",
            path.display(),
            bytes,
            arg,
            margin
        )?;
        check_size(&path, bytes)?;
    }
    for (file, input) in REPLAY_SAMPLES {
        let path = a.out.join(file);
        let arg = a.assets.join(input).to_string_lossy().into_owned();
        let argv = ["caging", "replay", &arg, "--save", &path.to_string_lossy()]
            .map(std::ffi::OsString::from)
            .to_vec();
        let mut text = Vec::new();
        let code = super::run(argv, &mut text, err);
        if code != EXIT_OK {
            return Err(CliError {
                code,
                message: format!("{}: the replay sample failed", path.display()),
            });
        }
        let bytes = std::fs::metadata(&path)?.len();
        writeln!(
            out,
            "{}  {:>8} bytes  {} (replay)",
            path.display(),
            bytes,
            arg
        )?;
        check_size(&path, bytes)?;
    }
    Ok(EXIT_OK)
}

fn check_size(path: &Path, bytes: u64) -> Result<(), CliError> {
    if bytes > MAX_SAMPLE_BYTES {
        return Err(CliError::failure(format!(
            "{}: {bytes} bytes, more than the {MAX_SAMPLE_BYTES} allowed for a sample",
            path.display()
        )));
    }
    Ok(())
}
