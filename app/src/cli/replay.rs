//! `caging replay`, `caging table2`, `caging resolution` (issue 5): the physics replay of
//! `caging_planner::replay` from the command line.

use super::common::{load_shape_arg, with_recorder, PlanFlags};
use super::{CliError, CliResult, EXIT_NO_CAGE, EXIT_OK};
use caging_planner::input::Shape;
use caging_planner::plan::plan_with_recorder;
use caging_planner::replay::experiment::{
    resolution, table2, ResolutionParams, ResolutionRow, Table2Params, Table2Row,
    Tally, PAPER_TABLE2,
};
use caging_planner::replay::{
    default_threads, parallel_map, replay, replay_setup, trial_seed, PerceptionError, ProbeParams,
    ReplayError, ReplayParams, ReplayResult, ReplaySetup,
};
use caging_planner::Vec2;
use clap::Args;
use serde_json::{json, Value};
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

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
    #[arg(long, default_value_t = 0.125)]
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

/// Arguments of `caging table2`.
#[derive(Args, Debug)]
pub struct Table2Args {
    /// Seeded disturbed trials per cell.
    #[arg(long, default_value_t = 50)]
    pub trials: usize,
    /// Master seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print `caging.table2/1` JSON.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `caging resolution`.
#[derive(Args, Debug)]
pub struct ResolutionArgs {
    /// Shape file or built-in name (metric units: m, cm or mm).
    #[arg(default_value = "polygon")]
    pub shape: String,
    /// Resolutions, pixels per centimetre, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "0.5,1,2,5,10")]
    pub px_per_cm: Vec<f64>,
    /// Trials per resolution (each at its own seeded sub-pixel offset).
    #[arg(long, default_value_t = 20)]
    pub trials: usize,
    /// Initial finger offset as a fraction of the breaking margin (paper's ω).
    #[arg(long, default_value_t = 0.125)]
    pub omega: f64,
    /// Master seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print `caging.resolution/1` JSON.
    #[arg(long)]
    pub json: bool,
}

fn replay_error(e: ReplayError) -> CliError {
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

/// Runs `caging replay`.
pub fn run_replay(a: ReplayArgs, out: &mut dyn Write) -> CliResult {
    let shape = load_shape_arg(&a.shape)?;
    if a.trials == 0 {
        return Err(CliError::input("--trials must be at least 1"));
    }
    let scale = caging_planner::replay::length_scale(&shape);
    let mut params = ReplayParams::default().scaled(scale);
    if a.flags.finger_radius > 0.0 {
        params.finger_radius = a.flags.finger_radius;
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
    let mut plan_params = a.flags.to_params()?;
    plan_params.finger_radius = params.finger_radius;
    let threads = a.threads.unwrap_or_else(default_threads);
    let seeds: Vec<u64> = (0..a.trials as u64)
        .map(|i| trial_seed(a.flags.seed, i))
        .collect();
    let (report, first) = with_recorder(a.save.as_ref(), "caging_replay", |rec| {
        let report = plan_with_recorder(&shape, &plan_params, rec)
            .map_err(|e| CliError::input(format!("{}: {e}", a.shape)))?;
        let first = replay(
            &report,
            &ReplayParams {
                seed: seeds[0],
                ..params.clone()
            },
            rec,
        )
        .map_err(replay_error)?;
        Ok((report, first))
    })?;
    let setup = ReplaySetup::from_report(&report).map_err(replay_error)?;
    let rest = parallel_map(a.trials - 1, threads, |i| {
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
    let tally = tally_of(results.iter());
    if a.json {
        let v = json!({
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
                "seed": a.flags.seed,
            },
            "trials": results.iter().zip(&seeds).map(|(r, &s)| trial_json(s, r)).collect::<Vec<_>>(),
            "success_rate": tally.success_rate(),
            "pass": tally.pass(),
        });
        writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&v).map_err(CliError::failure)?
        )?;
        return Ok(EXIT_OK);
    }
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
    for (i, (r, s)) in results.iter().zip(&seeds).enumerate() {
        writeln!(
            out,
            "trial {i} (seed {s}): {}",
            caging_planner::replay::verdict_text(
                r,
                &ReplayParams {
                    seed: *s,
                    ..params.clone()
                }
            )
        )?;
    }
    writeln!(out, "{}", tally_text(&tally))?;
    Ok(EXIT_OK)
}

fn omega_label(w: f64) -> String {
    let inv = 1.0 / w;
    if (inv - inv.round()).abs() < 1e-9 {
        format!("ω=1/{}", inv.round())
    } else {
        format!("ω={w}")
    }
}

/// The certified SE(2) verdicts of one Table 2 target (DESIGN §6.2): the undisturbed start
/// (object at rest, fingers at `ω·b` out along the plan's normals) per ω, and `ω* = d*/b`.
#[derive(Clone, Debug)]
pub struct Certified {
    /// Target name.
    pub target: String,
    /// Verdict name per ω (`caged`, `escapes`, `undecided`).
    pub verdicts: Vec<String>,
    /// `ω*` (`None` when the plan is not certified caged at contact).
    pub omega_star: Option<f64>,
    /// `d*` and `d_t` (m).
    pub d_star: Option<f64>,
    /// Translational margin `d_t` (m).
    pub d_t: Option<f64>,
}

/// The certified column of Table 2: plans each target as `table2` does (same parameters, so the
/// same fingers) and verifies every ω cell's start and the contact margins.
pub fn table2_certified(params: &Table2Params) -> Result<Vec<Certified>, CliError> {
    use caging_planner::report::{verify_plan, verify_report, VerifyInput};
    use caging_planner::verify::{Pose, TrueObject, VerifyParams};
    let plan_params = caging_planner::plan::PlanParams {
        finger_radius: params.replay.finger_radius,
        ..params.plan.clone()
    };
    let vp = VerifyParams::default();
    let jobs: Vec<Shape> = caging_planner::replay::experiment::table2_targets();
    let rows = parallel_map(jobs.len(), params.threads, |t| -> Result<Certified, CliError> {
        let shape = &jobs[t];
        let report = caging_planner::plan::plan(shape, &plan_params)
            .map_err(|e| CliError::failure(format!("{}: {e}", shape.name())))?;
        let verified = verify_plan(&report, &vp, &mut ())
            .map_err(|e| CliError::failure(format!("{}: verify: {e}", shape.name())))?;
        let plan = report
            .plan()
            .ok_or_else(|| CliError::failure(format!("{}: no plan", shape.name())))?;
        let object = TrueObject::new(shape);
        let mut verdicts = Vec::new();
        for &w in &params.omegas {
            let fingers: Vec<Vec2> = plan
                .fingers
                .iter()
                .map(|f| f.position + f.normal * (w * plan.margin))
                .collect();
            let input = VerifyInput {
                object: &object,
                fingers: &fingers,
                normals: None,
                finger_radius: plan_params.finger_radius,
                pose: Pose::default(),
                b: None,
            };
            let r = verify_report(&input, &vp, &mut ())
                .map_err(|e| CliError::failure(format!("{}: verify: {e}", shape.name())))?;
            verdicts.push(r.json.verdict);
        }
        let j = verified.map(|v| v.json);
        Ok(Certified {
            target: shape.name().to_string(),
            verdicts,
            omega_star: j.as_ref().and_then(|j| j.omega_star),
            d_star: j.as_ref().and_then(|j| j.d_star),
            d_t: j.as_ref().and_then(|j| j.d_t),
        })
    });
    rows.into_iter().collect()
}

/// The Table 2 text: ours beside the paper's, with the certified SE(2) verdict of each cell's undisturbed start and each
/// target's `ω*` under the physics row.
pub fn table2_text(
    rows: &[Table2Row],
    params: &Table2Params,
    certified: &[Certified],
) -> String {
    let e = &params.replay.error;
    let p = &params.replay.probes;
    let mut s = format!(
        "Table 2: {} seeded disturbed trials per cell (perception error ≤ {} m, {:.1}°, {:.0} %; probes {} while holding + {} while contracting); finger radius {} m\n",
        params.trials,
        e.max_translation,
        e.max_rotation.to_degrees(),
        100.0 * e.max_scale,
        p.hold_probes,
        p.contract_probes,
        params.replay.finger_radius
    );
    s.push_str(&format!("{:<12}{:>8}{:>9} ", "target", "fingers", "b (m)"));
    for &w in &params.omegas {
        s.push_str(&format!("{:>13}", omega_label(w)));
    }
    s.push('\n');
    for row in rows {
        s.push_str(&format!(
            "{:<12}{:>8}{:>9.4} ",
            row.target, row.fingers, row.margin
        ));
        for c in &row.cells {
            let verdict = if c.tally.pass() { "Pass" } else { "Fail" };
            s.push_str(&format!(
                "{:>13}",
                format!("{verdict} {:>3.0}%", 100.0 * c.tally.success_rate())
            ));
        }
        s.push('\n');
        if let Some(c) = certified.iter().find(|c| c.target == row.target) {
            let star = c
                .omega_star
                .map_or_else(|| "-".to_string(), |w| format!("{w:.3}"));
            s.push_str(&format!("{:<12}{:>8}{:>9} ", "  certified", "ω*", star));
            for v in &c.verdicts {
                s.push_str(&format!("{:>13}", format!("{v}     ")));
            }
            s.push('\n');
        }
        if let Some((_, b, passes)) = PAPER_TABLE2.iter().find(|(t, _, _)| *t == row.target) {
            s.push_str(&format!("{:<12}{:>8}{:>9.4} ", "  paper", "", b));
            for &w in &params.omegas {
                let k = caging_planner::replay::experiment::TABLE2_OMEGAS
                    .iter()
                    .position(|&o| (o - w).abs() < 1e-12);
                let text = k.map_or("-", |k| if passes[k] { "Pass" } else { "Fail" });
                s.push_str(&format!("{:>13}", format!("{text}     ")));
            }
            s.push('\n');
        }
    }
    s
}

/// The `caging.table2/1` JSON, with each cell's certified verdict (`certified`: the SE(2)
/// verdict of the undisturbed start) and each row's `omega_star`, `d_star`, `d_t`.
pub fn table2_json(rows: &[Table2Row], certified: &[Certified]) -> Value {
    json!({
        "schema": "caging.table2/1",
        "rows": rows.iter().map(|r| {
            let c = certified.iter().find(|c| c.target == r.target);
            json!({
                "target": r.target,
                "margin": r.margin,
                "omega_star": c.and_then(|c| c.omega_star),
                "d_star": c.and_then(|c| c.d_star),
                "d_t": c.and_then(|c| c.d_t),
                "cells": r.cells.iter().enumerate().map(|(k, cell)| json!({
                    "omega": cell.omega,
                    "pass": cell.tally.pass(),
                    "success_rate": cell.tally.success_rate(),
                    "trials": cell.tally.trials,
                    "certified": c.and_then(|c| c.verdicts.get(k)),
                })).collect::<Vec<_>>(),
            })
        }).collect::<Vec<_>>(),
    })
}

/// Runs `caging table2`.
pub fn run_table2(a: Table2Args, out: &mut dyn Write, err: &mut dyn Write) -> CliResult {
    if a.trials == 0 {
        return Err(CliError::input("--trials must be at least 1"));
    }
    let params = Table2Params {
        trials: a.trials,
        seed: a.seed,
        threads: a.threads.unwrap_or_else(default_threads),
        ..Table2Params::default()
    };
    let t = Instant::now();
    let rows = table2(&params).map_err(replay_error)?;
    let physics = t.elapsed().as_secs_f64();
    let certified = table2_certified(&params)?;
    let cells: usize = rows.iter().map(|r| r.cells.len()).sum();
    writeln!(
        err,
        "table2: {} trials in {physics:.2} s, certified column in {:.2} s, on {} threads",
        cells * a.trials,
        t.elapsed().as_secs_f64() - physics,
        params.threads
    )?;
    if a.json {
        writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&table2_json(&rows, &certified))
                .map_err(CliError::failure)?
        )?;
    } else {
        write!(out, "{}", table2_text(&rows, &params, &certified))?;
    }
    Ok(EXIT_OK)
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

/// Runs `caging resolution`.
pub fn run_resolution(a: ResolutionArgs, out: &mut dyn Write, err: &mut dyn Write) -> CliResult {
    let shape = load_shape_arg(&a.shape)?;
    let Some(per_cm) = shape.units().per_cm() else {
        return Err(CliError::input(format!(
            "{}: the resolution experiment needs metric units (m, cm, mm), not {:?}",
            a.shape, shape.units()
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
    if a.json {
        let v = json!({
            "schema": "caging.resolution/1",
            "shape": {"name": shape.name(), "units": shape.units()},
            "omega": a.omega,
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
        });
        writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&v).map_err(CliError::failure)?
        )?;
    } else {
        write!(out, "{}", resolution_text(&shape, &rows, &params))?;
    }
    Ok(EXIT_OK)
}
