//! `caging verify SHAPE [--plan PLAN.json | --fingers x1,y1,…] [--finger-radius R]
//! [--offset D | --omega W] [--pose x,y,θ] [--slices M] [--json] [--save F]` (issue 9): the
//! certified SE(2) verdict (DESIGN §6.2) for fingers given directly or read from a plan, with the
//! offset margins `d_t`, `d*` and `ω*`, printed as a table or as DESIGN §9's `verify` object.
//!
//! Offsets push each finger out along its plan normal (`--offset D`: by `D`; `--omega W`: by
//! `W·b`, `b` the plan's breaking margin). Fingers given with `--fingers` are pushed (and their
//! margins measured) along the direction from the object's reference point to the finger.
//! Exit codes: 0 caged, 3 escapes or undecided, 2 bad input (fingers overlapping the object at
//! the start pose included: no output file is written then).

use super::common::{load_shape_arg, with_recorder};
use super::{CliError, CliResult, EXIT_NO_CAGE, EXIT_OK};
use caging_planner::report::json::PlanJson;
use caging_planner::report::{radial_normals, verify_report, VerifyInput, VerifyJson, PLAN_SCHEMA};
use caging_planner::verify::{Pose, TrueObject, Verdict, VerifyParams};
use caging_planner::Vec2;
use clap::Args;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Arguments of `caging verify`.
#[derive(Args, Debug)]
pub struct VerifyArgs {
    /// Shape file (.json outline or dataset, .png mask) or built-in name.
    pub shape: String,
    /// A plan from `caging plan --json` (schema caging.plan/1; edits allowed): its fingers,
    /// normals, finger radius and breaking margin.
    #[arg(long, value_name = "PLAN.json", conflicts_with = "fingers")]
    pub plan: Option<PathBuf>,
    /// Finger centres `x1,y1,x2,y2,…` in the shape's units.
    #[arg(long, value_name = "x1,y1,…", allow_hyphen_values = true)]
    pub fingers: Option<String>,
    /// Finger radius (default: the plan's, else 0).
    #[arg(long)]
    pub finger_radius: Option<f64>,
    /// Push every finger out by D along its normal before verifying.
    #[arg(long, conflicts_with = "omega", allow_hyphen_values = true)]
    pub offset: Option<f64>,
    /// Push every finger out by W·b (needs --plan: b is its breaking margin).
    #[arg(long)]
    pub omega: Option<f64>,
    /// Start pose `x,y,θ` (θ in radians, about the reference point). Default 0,0,0.
    #[arg(long, value_name = "x,y,θ", allow_hyphen_values = true)]
    pub pose: Option<String>,
    /// Orientation slices M of the first attempt (default 360).
    #[arg(long)]
    pub slices: Option<usize>,
    /// Print DESIGN §9's `verify` object (inside `{"schema": "caging.verify/1", …}`).
    #[arg(long)]
    pub json: bool,
    /// Write a Rerun recording of the verification (`verify/*` entities).
    #[arg(long, value_name = "FILE.rrd")]
    pub save: Option<PathBuf>,
}

/// Schema of `caging verify --json`.
pub const VERIFY_SCHEMA: &str = "caging.verify/1";

/// Fingers, normals, radius and `b` as read from a plan or the command line.
struct Placement {
    fingers: Vec<Vec2>,
    normals: Vec<Vec2>,
    radius: f64,
    b: Option<f64>,
}

fn numbers(flag: &str, text: &str) -> Result<Vec<f64>, CliError> {
    text.split(',')
        .map(|s| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    CliError::input(format!("{flag} {text}: {s:?} is not a finite number"))
                })
        })
        .collect()
}

/// Reads a plan file: a `caging.plan/1` object with a result.
pub fn read_plan(path: &Path) -> Result<PlanJson, CliError> {
    let name = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("{name}: cannot read the plan: {e}")))?;
    let value: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| CliError::input(format!("{name}: not a caging.plan/1 plan: {e}")))?;
    match value.get("schema").and_then(|s| s.as_str()) {
        Some(PLAN_SCHEMA) => {}
        Some(other) => {
            return Err(CliError::input(format!(
                "{name}: not a caging.plan/1 plan (schema {other:?})"
            )))
        }
        None => {
            return Err(CliError::input(format!(
                "{name}: not a caging.plan/1 plan (no \"schema\" field)"
            )))
        }
    }
    serde_json::from_value(value)
        .map_err(|e| CliError::input(format!("{name}: not a caging.plan/1 plan: {e}")))
}

fn placement(a: &VerifyArgs, object: &TrueObject) -> Result<Placement, CliError> {
    if let Some(path) = &a.plan {
        let plan = read_plan(path)?;
        let name = path.display();
        let result = plan.result.as_ref().ok_or_else(|| {
            CliError::input(format!("{name}: the plan has no cage (\"result\" is null)"))
        })?;
        let mut fingers = Vec::new();
        let mut normals = Vec::new();
        for (i, f) in result.fingers.iter().enumerate() {
            let p = Vec2::new(f.position[0], f.position[1]);
            let n = Vec2::new(f.normal[0], f.normal[1]);
            let len = n.norm();
            if !(p.x.is_finite() && p.y.is_finite() && len.is_finite() && len > 0.0) {
                return Err(CliError::input(format!(
                    "{name}: finger {i} has a non-finite position or a zero normal"
                )));
            }
            fingers.push(p);
            normals.push(n / len);
        }
        let radius = a.finger_radius.unwrap_or(plan.params.finger_radius);
        let b = result.margin;
        Ok(Placement {
            fingers,
            normals,
            radius,
            b: (b.is_finite() && b > 0.0).then_some(b),
        })
    } else if let Some(text) = &a.fingers {
        let v = numbers("--fingers", text)?;
        if v.len() % 2 != 0 {
            return Err(CliError::input(format!(
                "--fingers {text}: expected x,y pairs (got {} numbers)",
                v.len()
            )));
        }
        let fingers: Vec<Vec2> = v.chunks(2).map(|c| Vec2::new(c[0], c[1])).collect();
        let normals = radial_normals(object, &fingers);
        Ok(Placement {
            fingers,
            normals,
            radius: a.finger_radius.unwrap_or(0.0),
            b: None,
        })
    } else {
        Err(CliError::input(
            "verify: give the fingers with --plan PLAN.json or --fingers x1,y1,x2,y2,…",
        ))
    }
}

fn table(shape: &str, j: &VerifyJson) -> String {
    let mut s = format!(
        "verify {shape}: {} fingers, radius {}, start pose ({}, {}, {} rad) about ({:.6}, {:.6})\n",
        j.fingers.len(),
        j.finger_radius,
        j.pose[0],
        j.pose[1],
        j.pose[2],
        j.reference_point[0],
        j.reference_point[1]
    );
    for (i, f) in j.fingers.iter().enumerate() {
        s += &format!("  finger {i}: ({:.6}, {:.6})\n", f[0], f[1]);
    }
    s += &j.summary_line();
    s += &format!(" ({:.1} ms)\n", j.ms);
    if let Some(path) = &j.escape_path {
        s += "escape path (x, y, θ):\n";
        for p in path {
            s += &format!("  ({:.6}, {:.6}, {:.4})\n", p[0], p[1], p[2]);
        }
    }
    s
}

/// Runs `caging verify`.
pub fn run(a: VerifyArgs, out: &mut dyn Write) -> CliResult {
    let shape = load_shape_arg(&a.shape)?;
    let object = TrueObject::new(&shape);
    let mut p = placement(&a, &object)?;
    if p.fingers.len() < 2 {
        return Err(CliError::input(format!(
            "{}: at least two fingers are needed (got {})",
            a.plan
                .as_ref()
                .map_or_else(|| "--fingers".to_string(), |p| p.display().to_string()),
            p.fingers.len()
        )));
    }
    if !(p.radius.is_finite() && p.radius >= 0.0) {
        return Err(CliError::input(format!(
            "--finger-radius {}: must be finite and non-negative",
            p.radius
        )));
    }
    let offset = match (a.offset, a.omega) {
        (Some(d), _) => d,
        (None, Some(w)) => {
            let b = p.b.ok_or_else(|| {
                CliError::input("--omega needs a plan with a positive breaking margin (--plan)")
            })?;
            w * b
        }
        (None, None) => 0.0,
    };
    if !offset.is_finite() {
        return Err(CliError::input(format!("offset {offset}: not finite")));
    }
    for (f, n) in p.fingers.iter_mut().zip(&p.normals) {
        *f += n * offset;
    }
    let pose = match &a.pose {
        None => Pose::default(),
        Some(t) => {
            let v = numbers("--pose", t)?;
            if v.len() != 3 {
                return Err(CliError::input(format!("--pose {t}: expected x,y,θ")));
            }
            Pose::new(v[0], v[1], v[2])
        }
    };
    let mut params = VerifyParams::default();
    if let Some(m) = a.slices {
        params.slices = m;
        params.max_slices = params.max_slices.max(m);
    }
    let input = VerifyInput {
        object: &object,
        fingers: &p.fingers,
        normals: Some(&p.normals),
        finger_radius: p.radius,
        pose,
        b: p.b,
    };
    let report = with_recorder(a.save.as_ref(), "caging_verify", |rec| {
        let r = verify_report(&input, &params, rec)
            .map_err(|e| CliError::input(format!("{}: {e}", a.shape)))?;
        if let Verdict::Collides { finger } = r.verification.verdict {
            return Err(CliError::input(format!(
                "{}: finger {finger} at ({}, {}) overlaps the object at the start pose",
                a.shape, p.fingers[finger].x, p.fingers[finger].y
            )));
        }
        Ok(r)
    })?;
    if a.json {
        let value = serde_json::json!({
            "schema": VERIFY_SCHEMA,
            "shape": shape.name(),
            "verify": report.json,
        });
        let text = serde_json::to_string_pretty(&value).map_err(CliError::failure)?;
        writeln!(out, "{text}")?;
    } else {
        write!(out, "{}", table(&a.shape, &report.json))?;
    }
    Ok(if report.verification.verdict.is_caged() {
        EXIT_OK
    } else {
        EXIT_NO_CAGE
    })
}

/// `caging plan --verify`: the plan's certified verdict as DESIGN §9's `verify` object
/// (`None` without a cage); a plan whose fingers overlap the true object is bad input.
pub fn verify_plan_json(
    shape: &str,
    report: &caging_planner::plan::PlanReport,
    rec: &mut dyn caging_planner::recorder::Recorder,
) -> Result<Option<VerifyJson>, CliError> {
    let v = caging_planner::report::verify_plan(report, &VerifyParams::default(), rec)
        .map_err(|e| CliError::input(format!("{shape}: verify: {e}")))?;
    Ok(v.map(|r| r.json))
}
