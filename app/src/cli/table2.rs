//! `caging table2` (issue 5): the paper's Table 2, pass/fail per target and ω, replayed in
//! rapier beside the paper's verdicts.

use super::common::emit_report;
use super::replay::replay_error;
use super::{CliError, CliResult, EXIT_OK};
use caging_planner::input::Shape;
use caging_planner::replay::experiment::{table2, Table2Params, Table2Row, PAPER_TABLE2};
use caging_planner::replay::{default_threads, parallel_map};
use caging_planner::Vec2;
use clap::Args;
use serde_json::{json, Value};
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `caging table2`.
#[derive(Args, Debug)]
pub struct Table2Args {
    /// Seeded disturbed trials per cell.
    #[arg(long, default_value_t = Table2Params::default().trials)]
    pub trials: usize,
    /// Master seed.
    #[arg(long, default_value_t = Table2Params::default().seed)]
    pub seed: u64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print `caging.table2/1` JSON.
    #[arg(long)]
    pub json: bool,
    /// Also write the `caging.table2/1` JSON to this file (atomically).
    #[arg(long, value_name = "FILE.json")]
    pub save: Option<PathBuf>,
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
    /// Per ω: for a certified escape, the physics outcome of the scripted push along its path
    /// (`escaped`, or `stalled` when rapier's contacts blocked it); `None` otherwise.
    pub pushes: Vec<Option<ScriptedPush>>,
    /// `ω*` (`None` when the plan is not certified caged at contact).
    pub omega_star: Option<f64>,
    /// `d*` and `d_t` (m).
    pub d_star: Option<f64>,
    /// Translational margin `d_t` (m).
    pub d_t: Option<f64>,
}

/// The physics outcome of a scripted push along a certified escape path.
#[derive(Clone, Debug)]
pub struct ScriptedPush {
    /// `escaped` or `stalled` (blocked).
    pub outcome: &'static str,
    /// Simulated time of the escape, or of the end of the push.
    pub time: f64,
    /// Waypoints of the path.
    pub waypoints: usize,
}

/// The certified column of Table 2: plans each target as `table2` does (same parameters, so the
/// same fingers) and verifies every ω cell's start and the contact margins.
pub fn table2_certified(params: &Table2Params) -> Result<Vec<Certified>, CliError> {
    use caging_planner::replay::{push_along_path, ReplayOutcome, ReplayParams, ReplaySetup};
    use caging_planner::report::{verify_plan, verify_report, VerifyInput};
    use caging_planner::verify::{Pose, TrueObject, Verdict, VerifyParams};
    let plan_params = caging_planner::plan::PlanParams {
        finger_radius: params.replay.finger_radius,
        ..params.plan.clone()
    };
    let vp = VerifyParams::default();
    let jobs: Vec<Shape> = caging_planner::replay::experiment::table2_targets();
    let rows = parallel_map(
        jobs.len(),
        params.threads,
        |t| -> Result<Certified, CliError> {
            let shape = &jobs[t];
            let report = caging_planner::plan::plan(shape, &plan_params)
                .map_err(|e| CliError::failure(format!("{}: {e}", shape.name())))?;
            let verified = verify_plan(&report, &vp, &mut ())
                .map_err(|e| CliError::failure(format!("{}: verify: {e}", shape.name())))?;
            let plan = report
                .plan()
                .ok_or_else(|| CliError::failure(format!("{}: no plan", shape.name())))?;
            let object = TrueObject::new(shape);
            let setup = ReplaySetup::from_report(&report).map_err(replay_error)?;
            let mut verdicts = Vec::new();
            let mut pushes = Vec::new();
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
                pushes.push(match &r.verification.verdict {
                    Verdict::Escapes { path } => {
                        let replay = ReplayParams {
                            omega: w,
                            ..params.replay.clone()
                        };
                        let res = push_along_path(&setup, &replay, &object, path, &mut ())
                            .map_err(replay_error)?;
                        let time = match res.outcome {
                            ReplayOutcome::Escaped { time, .. } => time,
                            _ => res.sim_time,
                        };
                        Some(ScriptedPush {
                            outcome: res.outcome.name(),
                            time,
                            waypoints: path.len(),
                        })
                    }
                    _ => None,
                });
            }
            let j = verified.map(|v| v.json);
            Ok(Certified {
                target: shape.name().to_string(),
                verdicts,
                pushes,
                omega_star: j.as_ref().and_then(|j| j.omega_star),
                d_star: j.as_ref().and_then(|j| j.d_star),
                d_t: j.as_ref().and_then(|j| j.d_t),
            })
        },
    );
    rows.into_iter().collect()
}

/// The Table 2 text: ours beside the paper's, with the certified SE(2) verdict of each cell's
/// undisturbed start and each target's `ω*` under the physics row.
pub fn table2_text(rows: &[Table2Row], params: &Table2Params, certified: &[Certified]) -> String {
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
            if c.pushes.iter().any(Option::is_some) {
                s.push_str(&format!("{:<12}{:>8}{:>9} ", "  pushed", "", ""));
                for p in &c.pushes {
                    let text = p.as_ref().map_or("-", |p| match p.outcome {
                        "escaped" => "out",
                        _ => "blocked",
                    });
                    s.push_str(&format!("{:>13}", format!("{text}     ")));
                }
                s.push('\n');
            }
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
                    "scripted_push": c.and_then(|c| c.pushes.get(k)).and_then(|p| p.as_ref()).map(|p| json!({
                        "outcome": p.outcome,
                        "time": p.time,
                        "waypoints": p.waypoints,
                    })),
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
    let doc = table2_json(&rows, &certified);
    emit_report(&doc, a.save.as_deref(), a.json, out, |o| {
        write!(o, "{}", table2_text(&rows, &params, &certified))
    })?;
    Ok(EXIT_OK)
}
