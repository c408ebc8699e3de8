//! `caging replay` (issue 5): the physics replay of `caging_planner::replay` from the command
//! line. `caging table2` and `caging resolution` live in `table2.rs` and `resolution.rs`.

use super::common::{load_shape_arg, with_recorder, PlanFlags};
use super::{CliError, CliResult, EXIT_NO_CAGE, EXIT_OK};
use caging_planner::input::Shape;
use caging_planner::plan::{plan_with_recorder, PlanParams};
use caging_planner::replay::experiment::Tally;
use caging_planner::replay::{
    default_threads, parallel_map, replay, replay_setup, trial_seed, PerceptionError, ProbeParams,
    ReplayError, ReplayParams, ReplayResult, ReplaySetup,
};
use caging_planner::Vec2;
use clap::Args;
use serde_json::{json, Value};
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `caging replay`.
#[derive(Args, Debug)]
pub struct ReplayArgs {
    /// Shape file or built-in name.
    #[arg(default_value = "polygon")]
    pub shape: String,
    /// Planner flags. `--finger-radius 0` (the default) plans and replays with the replay's
    /// default finger radius (0.01 m, scaled for shapes that are not in metres); `--seed` also
    /// seeds the replay trials.
    #[command(flatten)]
    pub flags: PlanFlags,
    /// Initial finger offset as a fraction of the breaking margin b (paper's ω, in [0, 1)).
    #[arg(long, default_value_t = ReplayParams::default().omega)]
    pub omega: f64,
    /// Number of seeded trials (trial i uses seed trial_seed(--seed, i)).
    #[arg(long, default_value_t = 1)]
    pub trials: usize,
    /// Perception error bounds `T,R,S`: translation (shape units), rotation (degrees), relative
    /// scale; or `table2` for the Table 2 bounds (5 mm, 3°, 3 %). Default: none.
    #[arg(long)]
    pub error: Option<String>,
    /// Disable the escape probes.
    #[arg(long)]
    pub no_probes: bool,
    /// Finger contraction speed (shape units per second).
    #[arg(long)]
    pub contraction_speed: Option<f64>,
    /// Worker threads for the trials (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print `caging.replay/1` JSON.
    #[arg(long)]
    pub json: bool,
    /// Write a Rerun recording of the plan and of trial 0.
    #[arg(long, value_name = "FILE.rrd")]
    pub save: Option<PathBuf>,
}

pub(super) fn replay_error(e: ReplayError) -> CliError {
    match e {
        ReplayError::NoPlan => CliError {
            code: EXIT_NO_CAGE,
            message: e.to_string(),
        },
        ReplayError::Params(_) => CliError::input(e),
        _ => CliError::failure(e),
    }
}

fn parse_error(text: &str, scale: f64) -> Result<PerceptionError, CliError> {
    if text == "table2" {
        let e = PerceptionError::table2();
        return Ok(PerceptionError {
            max_translation: e.max_translation * scale,
            ..e
        });
    }
    let parts: Vec<f64> = text.split(',').map(|p| p.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|_| {
        CliError::input(format!("--error {text}: expected T,R,S (translation, rotation in degrees, scale) or table2"))
    })?;
    let [t, r, s] = parts[..] else {
        return Err(CliError::input(format!(
            "--error {text}: expected three numbers T,R,S"
        )));
    };
    Ok(PerceptionError {
        max_translation: t,
        max_rotation: r.to_radians(),
        max_scale: s,
    })
}

fn xy(v: Vec2) -> Value {
    json!([v.x, v.y])
}

fn trial_json(seed: u64, r: &ReplayResult) -> Value {
    let time = match r.outcome {
        caging_planner::replay::ReplayOutcome::Escaped { time, .. } => Some(time),
        _ => None,
    };
    json!({
        "seed": seed,
        "outcome": r.outcome.name(),
        "displacement": r.outcome.displacement(),
        "rotation": r.outcome.rotation(),
        "escape_time": time,
        "final_pose": {"position": xy(r.final_pose.0), "angle": r.final_pose.1},
        "error": {"translation": xy(r.disturbance.translation), "rotation": r.disturbance.rotation, "scale": r.disturbance.scale},
        "fingers_in_contact": r.in_contact.iter().filter(|&&c| c).count(),
        "shifted_fingers": r.shifted_fingers,
        "sim_time": r.sim_time,
        "steps": r.steps,
    })
}

fn tally_of<'a>(results: impl Iterator<Item = &'a ReplayResult>) -> Tally {
    let mut t = Tally::default();
    for r in results {
        t.trials += 1;
        match r.outcome {
            caging_planner::replay::ReplayOutcome::Escaped { .. } => t.escaped += 1,
            caging_planner::replay::ReplayOutcome::Immobilised { .. } => t.immobilised += 1,
            caging_planner::replay::ReplayOutcome::Stalled { .. } => t.stalled += 1,
        }
    }
    t
}

fn tally_text(t: &Tally) -> String {
    format!(
        "success {}/{} ({:.1} %): immobilised {}, stalled {}, escaped {}{}",
        t.successes(),
        t.trials,
        100.0 * t.success_rate(),
        t.immobilised,
        t.stalled,
        t.escaped,
        if t.unplanned > 0 {
            format!(", no plan {}", t.unplanned)
        } else {
            String::new()
        }
    )
}

/// The replay parameters the flags describe, for `shape` (its length scale applied).
fn replay_params(
    a: &ReplayArgs,
    shape: &Shape,
    plan_params: &PlanParams,
) -> Result<ReplayParams, CliError> {
    let scale = caging_planner::replay::length_scale(shape);
    let mut params = ReplayParams::default().scaled(scale);
    if plan_params.finger_radius > 0.0 {
        params.finger_radius = plan_params.finger_radius;
    }
    params.omega = a.omega;
    if let Some(e) = &a.error {
        params.error = parse_error(e, scale)?;
    }
    if a.no_probes {
        params.probes = ProbeParams::none();
    }
    if let Some(v) = a.contraction_speed {
        params.contraction_speed = v;
    }
    params.validate().map_err(replay_error)?;
    Ok(params)
}

/// Plans and replays trial 0 with the recorder (so `--save` holds both), then the other trials
/// in parallel without one.
fn run_trials(
    a: &ReplayArgs,
    shape: &Shape,
    plan_params: &PlanParams,
    params: &ReplayParams,
    seeds: &[u64],
) -> Result<(ReplaySetup, Vec<ReplayResult>), CliError> {
    let (report, first) = with_recorder(a.save.as_ref(), "caging_replay", |rec| {
        let report = plan_with_recorder(shape, plan_params, rec)
            .map_err(|e| CliError::input(format!("{}: {e}", a.shape)))?;
        let trial0 = ReplayParams {
            seed: seeds[0],
            ..params.clone()
        };
        let first = replay(&report, &trial0, rec).map_err(replay_error)?;
        Ok((report, first))
    })?;
    let setup = ReplaySetup::from_report(&report).map_err(replay_error)?;
    let threads = a.threads.unwrap_or_else(default_threads);
    let rest = parallel_map(seeds.len() - 1, threads, |i| {
        replay_setup(
            &setup,
            &ReplayParams {
                seed: seeds[i + 1],
                record_every: 0,
                ..params.clone()
            },
            &mut (),
        )
    });
    let mut results = vec![first];
    for r in rest {
        results.push(r.map_err(replay_error)?);
    }
    Ok((setup, results))
}

/// The `caging.replay/1` JSON.
fn replay_json(
    shape: &Shape,
    setup: &ReplaySetup,
    params: &ReplayParams,
    seed: u64,
    results: &[ReplayResult],
    seeds: &[u64],
) -> Value {
    let tally = tally_of(results.iter());
    json!({
        "schema": "caging.replay/1",
        "shape": {"name": shape.name(), "units": shape.units()},
        "fingers": setup.fingers.len(),
        "margin": setup.margin,
        "params": {
            "omega": params.omega,
            "finger_radius": params.finger_radius,
            "contraction_speed": params.contraction_speed,
            "error": {"max_translation": params.error.max_translation, "max_rotation": params.error.max_rotation, "max_scale": params.error.max_scale},
            "probes": {"hold": params.probes.hold_probes, "contract": params.probes.contract_probes},
            "seed": seed,
        },
        "trials": results.iter().zip(seeds).map(|(r, &s)| trial_json(s, r)).collect::<Vec<_>>(),
        "success_rate": tally.success_rate(),
        "pass": tally.pass(),
    })
}

/// The replay as text: the setup, one verdict per trial, the tally.
fn write_replay_text(
    out: &mut dyn Write,
    shape: &Shape,
    setup: &ReplaySetup,
    params: &ReplayParams,
    results: &[ReplayResult],
    seeds: &[u64],
) -> std::io::Result<()> {
    let e = &params.error;
    writeln!(
        out,
        "{}: {} fingers, b = {:.5} {u}; ω = {} (fingers start {:.5} {u} out), finger radius {} {u}",
        shape.name(),
        setup.fingers.len(),
        setup.margin,
        params.omega,
        params.omega * setup.margin,
        params.finger_radius,
        u = shape.units()
    )?;
    writeln!(
        out,
        "perception error ≤ {} {}, {:.2}°, {:.1} %; probes: {} while holding, {} while contracting",
        e.max_translation,
        shape.units(),
        e.max_rotation.to_degrees(),
        100.0 * e.max_scale,
        params.probes.hold_probes,
        params.probes.contract_probes
    )?;
    for (i, (r, s)) in results.iter().zip(seeds).enumerate() {
        let trial = ReplayParams {
            seed: *s,
            ..params.clone()
        };
        let verdict = caging_planner::replay::verdict_text(r, &trial);
        writeln!(out, "trial {i} (seed {s}): {verdict}")?;
    }
    writeln!(out, "{}", tally_text(&tally_of(results.iter())))
}

/// Runs `caging replay`.
pub fn run_replay(a: ReplayArgs, out: &mut dyn Write) -> CliResult {
    let shape = load_shape_arg(&a.shape)?;
    if a.trials == 0 {
        return Err(CliError::input("--trials must be at least 1"));
    }
    let mut plan_params = a.flags.to_params()?;
    let params = replay_params(&a, &shape, &plan_params)?;
    plan_params.finger_radius = params.finger_radius;
    let seeds: Vec<u64> = (0..a.trials as u64)
        .map(|i| trial_seed(plan_params.seed, i))
        .collect();
    let (setup, results) = run_trials(&a, &shape, &plan_params, &params, &seeds)?;
    if a.json {
        let v = replay_json(&shape, &setup, &params, plan_params.seed, &results, &seeds);
        let text = serde_json::to_string_pretty(&v).map_err(CliError::failure)?;
        writeln!(out, "{text}")?;
    } else {
        write_replay_text(out, &shape, &setup, &params, &results, &seeds)?;
    }
    Ok(EXIT_OK)
}
