//! `caging resolution` (issue 5): plan from masks rendered at several resolutions, replay on
//! the true outline.

use super::common::{emit_report, load_shape_arg};
use super::replay::replay_error;
use super::{CliError, CliResult, EXIT_OK};
use caging_planner::input::Shape;
use caging_planner::replay::default_threads;
use caging_planner::replay::experiment::{resolution, ResolutionParams, ResolutionRow};
use caging_planner::replay::ReplayParams;
use clap::Args;
use serde_json::{json, Value};
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `caging resolution`.
#[derive(Args, Debug)]
pub struct ResolutionArgs {
    /// Shape file or built-in name (metric units: m, cm or mm).
    #[arg(default_value = "polygon")]
    pub shape: String,
    /// Resolutions, pixels per centimetre, comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = ResolutionParams::default().px_per_cm)]
    pub px_per_cm: Vec<f64>,
    /// Trials per resolution (each at its own seeded sub-pixel offset).
    #[arg(long, default_value_t = ResolutionParams::default().trials)]
    pub trials: usize,
    /// Initial finger offset as a fraction of the breaking margin (paper's ω).
    #[arg(long, default_value_t = ReplayParams::default().omega)]
    pub omega: f64,
    /// Master seed.
    #[arg(long, default_value_t = ResolutionParams::default().seed)]
    pub seed: u64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print `caging.resolution/1` JSON.
    #[arg(long)]
    pub json: bool,
    /// Also write the `caging.resolution/1` JSON to this file (atomically).
    #[arg(long, value_name = "FILE.json")]
    pub save: Option<PathBuf>,
}

fn resolution_text(shape: &Shape, rows: &[ResolutionRow], params: &ResolutionParams) -> String {
    let per_cm = shape.units().per_cm().unwrap_or(1.0);
    let outer = shape.outer_polygon(8);
    let width = outer.iter().map(|p| p.x).fold(f64::NEG_INFINITY, f64::max)
        - outer.iter().map(|p| p.x).fold(f64::INFINITY, f64::min);
    let mut s = format!(
        "resolution: {} ({:.1} cm wide), {} trials per resolution at seeded sub-pixel offsets; plan on the traced mask, replay on the true outline (ω = {}, probes {} + {}, finger radius {} {})\n",
        shape.name(),
        width / per_cm,
        params.trials,
        params.replay.omega,
        params.replay.probes.hold_probes,
        params.replay.probes.contract_probes,
        params.replay.finger_radius,
        shape.units()
    );
    s.push_str(&format!(
        "{:>7}{:>11}{:>12}{:>12}{:>9}{:>10}{:>13}{:>9}{:>9}\n",
        "px/cm",
        "px across",
        "boundary",
        "mean b",
        "planned",
        "success",
        "immobilised",
        "stalled",
        "escaped"
    ));
    for r in rows {
        let t = &r.tally;
        s.push_str(&format!(
            "{:>7}{:>11.1}{:>12.1}{:>12.5}{:>9}{:>9.0}%{:>13}{:>9}{:>9}\n",
            r.px_per_cm,
            width / per_cm * r.px_per_cm,
            r.boundary_points,
            r.mean_margin,
            format!("{}/{}", t.trials - t.unplanned, t.trials),
            100.0 * t.success_rate(),
            t.immobilised,
            t.stalled,
            t.escaped
        ));
    }
    s
}

/// The `caging.resolution/1` JSON.
fn resolution_json(shape: &Shape, omega: f64, rows: &[ResolutionRow]) -> Value {
    json!({
        "schema": "caging.resolution/1",
        "shape": {"name": shape.name(), "units": shape.units()},
        "omega": omega,
        "rows": rows.iter().map(|r| json!({
            "px_per_cm": r.px_per_cm,
            "boundary_points": r.boundary_points,
            "mean_margin": r.mean_margin,
            "trials": r.tally.trials,
            "planned": r.tally.trials - r.tally.unplanned,
            "success_rate": r.tally.success_rate(),
            "immobilised": r.tally.immobilised,
            "stalled": r.tally.stalled,
            "escaped": r.tally.escaped,
        })).collect::<Vec<_>>(),
    })
}

/// Runs `caging resolution`.
pub fn run_resolution(a: ResolutionArgs, out: &mut dyn Write, err: &mut dyn Write) -> CliResult {
    let shape = load_shape_arg(&a.shape)?;
    let Some(per_cm) = shape.units().per_cm() else {
        return Err(CliError::input(format!(
            "{}: the resolution experiment needs metric units (m, cm, mm), not {:?}",
            a.shape,
            shape.units()
        )));
    };
    if a.trials == 0 || a.px_per_cm.is_empty() {
        return Err(CliError::input(
            "--trials and --px-per-cm must not be empty",
        ));
    }
    let replay = ReplayParams {
        omega: a.omega,
        ..ReplayParams::default().scaled(per_cm / 0.01)
    };
    let params = ResolutionParams {
        px_per_cm: a.px_per_cm.clone(),
        trials: a.trials,
        replay,
        seed: a.seed,
        threads: a.threads.unwrap_or_else(default_threads),
        ..ResolutionParams::default()
    };
    let t = Instant::now();
    let rows = resolution(&shape, &params).map_err(replay_error)?;
    writeln!(
        err,
        "resolution: {} trials in {:.2} s",
        rows.len() * a.trials,
        t.elapsed().as_secs_f64()
    )?;
    let doc = resolution_json(&shape, a.omega, &rows);
    emit_report(&doc, a.save.as_deref(), a.json, out, |o| {
        write!(o, "{}", resolution_text(&shape, &rows, &params))
    })?;
    Ok(EXIT_OK)
}
