//! End-to-end suite (issue 4): runs `caging plan … --save` in-process through
//! `caging_app::cli::run`, reads the `.rrd` files back with Rerun's own reader and checks them
//! against DESIGN §5 and the plan's JSON. One module per scenario; the helpers they share are
//! here. The command as a process (exit codes, killed runs) is tested next to the binary, in
//! `app/tests/app/process.rs`.

/// The writes are atomic: bad input leaves nothing, a file is complete under its name.
mod atomic;
/// Bad input, exit codes and the JSON contract of `caging plan` (issue 2).
mod cli;
/// Concave recordings: pockets and re-searched fingers.
mod concave;
/// The `caging.plan/1` JSON contract, margins recomputed from it.
mod contract;
/// A seeded corpus of mutated real inputs through `caging plan` (issue 13).
mod corpus;
/// Depth frames through the CLI (issue 11).
mod depth;
/// Same input and seed, same content.
mod determinism;
/// The GA's generations in a recording.
mod ga;
/// Plan recordings: layout and agreement with the JSON.
mod layout;
/// `caging plan … --dim 3` (issue 12): the plan3d JSON, the table, bad meshes, 3D recordings.
mod plan3d;
/// Replay recordings.
mod replay;
/// The sample recordings.
mod samples;
/// `--save` on every headless subcommand.
mod save;
/// `caging verify` and `caging plan --verify` (issue 9).
mod verify;

use caging_e2e::rrd::{Recording, Row};
use caging_e2e::{caging, dist, json_xy, workspace_root, TempDir};
use caging_planner::plan::{plan_with_recorder, PlanParams};
use caging_planner::recorder::{Recorder, Stage};
use caging_planner::rrd::{finger_color, RrdRecorder};
use caging_planner::search::ga::GenerationReport;
use caging_planner::search::SolverKind;
use rerun::dataframe::external::arrow::array::Array as _;
use rerun::external::re_log_types::TimeType;
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The static entities of every plan recording (DESIGN §5).
pub(crate) const STATIC_ENTITIES: [&str; 6] = [
    "shape/outline",
    "shape/hull",
    "shape/boundary",
    "shape/normals",
    "pivots",
    "cspace/difference_body",
];
/// The per-generation entities of a GA run.
pub(crate) const SEARCH_ENTITIES: [&str; 5] = [
    "search/best_margin",
    "search/mean_margin",
    "search/best_scatter",
    "search/fingers",
    "search/population",
];

/// Inputs from `assets/` used by the suite: outline JSON (polygon, circle, concave), the Shape
/// Structure Dataset's JSON and a mask.
fn asset_outlines() -> Vec<PathBuf> {
    [
        "shapes/rectangle.json",
        "shapes/cylinder.json",
        "shapes/mug.json",
        "shapes/fa_cog.json",
        "shape-structure/cup-1.json",
        "masks/horse.png",
    ]
    .iter()
    .map(|f| workspace_root().join("assets").join(f))
    .collect()
}

/// `caging plan SHAPE --json --save F ARGS…`, asserting exit 0; returns the JSON and the recording.
fn plan_saved(dir: &TempDir, shape: &str, extra: &[&str]) -> (Value, Recording, PathBuf) {
    let file = dir.join(&format!(
        "{}.rrd",
        Path::new(shape).file_stem().unwrap().to_string_lossy()
    ));
    let mut args = vec!["plan", shape, "--json", "--save", file.to_str().unwrap()];
    args.extend_from_slice(extra);
    let out = caging(&args);
    assert_eq!(
        out.code, 0,
        "{shape}: exit {}, stderr: {}",
        out.code, out.stderr
    );
    let rec = Recording::read(&file).unwrap_or_else(|e| panic!("{shape}: {e}"));
    (out.json(), rec, file)
}

fn scale(json: &Value) -> f64 {
    json["shape"]["boundary_length"].as_f64().unwrap()
}

/// f32 storage of coordinates: agreement to a millionth of the boundary length.
fn close(a: [f32; 2], b: [f64; 2], scale: f64) -> bool {
    (f64::from(a[0]) - b[0]).abs() <= 1e-6 * scale && (f64::from(a[1]) - b[1]).abs() <= 1e-6 * scale
}
