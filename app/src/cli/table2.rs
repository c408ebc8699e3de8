//! `caging table2` (issue 5): the paper's Table 2, pass/fail per target and ω, replayed in
//! rapier beside the paper's verdicts.

use super::common::save_json;
use super::replay::replay_error;
use super::{CliError, CliResult, EXIT_OK};
use caging_planner::replay::default_threads;
use caging_planner::replay::experiment::{table2, Table2Params, Table2Row, PAPER_TABLE2};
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

/// The Table 2 text: ours beside the paper's.
pub fn table2_text(rows: &[Table2Row], params: &Table2Params) -> String {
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

/// The `caging.table2/1` JSON.
pub fn table2_json(rows: &[Table2Row]) -> Value {
    json!({
        "schema": "caging.table2/1",
        "rows": rows.iter().map(|r| json!({
            "target": r.target,
            "margin": r.margin,
            "cells": r.cells.iter().map(|c| json!({
                "omega": c.omega,
                "pass": c.tally.pass(),
                "success_rate": c.tally.success_rate(),
                "trials": c.tally.trials,
            })).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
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
    let cells: usize = rows.iter().map(|r| r.cells.len()).sum();
    writeln!(
        err,
        "table2: {} trials in {:.2} s on {} threads",
        cells * a.trials,
        t.elapsed().as_secs_f64(),
        params.threads
    )?;
    let doc = table2_json(&rows);
    if let Some(path) = &a.save {
        save_json(path, &doc)?;
    }
    if a.json {
        writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&doc).map_err(CliError::failure)?
        )?;
    } else {
        write!(out, "{}", table2_text(&rows, &params))?;
    }
    Ok(EXIT_OK)
}
