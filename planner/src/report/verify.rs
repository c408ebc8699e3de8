//! The `verify` object of DESIGN §9 (written by `caging verify` and `caging plan --verify`) as
//! serde types, and [`verify_report`], which runs the certified verdict and the offset margins
//! once for everyone who prints them (the command line, the viewer, the recordings).
//!
//! Fields of the contract: `verdict` (`caged`, `escapes`, `undecided`, `collides`), `fingers`
//! (the centres verified, after any offset), `finger_radius`, `pose` (`[x, y, θ]`: rotate the
//! object by `θ` about `reference_point`, then translate by `(x, y)`), `reference_point`,
//! `slices` (`M` of the deciding attempt), `delta` (`δ` at that `M`), `d_t`, `d_star`,
//! `omega_star` (`null` when the start is not certified caged, or without normals / `b`),
//! `escape_path` (`[[x, y, θ], …]` or `null`), `ms` (wall time of verdict and margins).

use super::json::Xy;
use crate::kernel::Vec2;
use crate::recorder::{Recorder, VerifyEvent};
use crate::verify::{
    offset_margins, Bracket, OffsetMargins, Pose, TrueObject, Verdict, Verification, Verifier,
    VerifyError, VerifyParams,
};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// A pose as `[x, y, θ]`.
pub type Xyt = [f64; 3];

fn xy(v: Vec2) -> Xy {
    [v.x, v.y]
}

fn xyt(p: &Pose) -> Xyt {
    [p.x, p.y, p.theta]
}

/// DESIGN §9's `verify` object.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VerifyJson {
    /// `caged`, `escapes`, `undecided` or `collides` (certified SE(2) model).
    pub verdict: String,
    /// The model of `verdict`: always `se2` (translations and rotations, certified).
    pub model: String,
    /// Finger centres verified (after any offset).
    pub fingers: Vec<Xy>,
    /// Finger radius.
    pub finger_radius: f64,
    /// Start pose `[x, y, θ]`.
    pub pose: Xyt,
    /// The point poses rotate about (hull centroid of the object).
    pub reference_point: Xy,
    /// `ρ`: the object's radius about the reference point, fingers included.
    pub rho: f64,
    /// `M` of the deciding attempt (the largest tried when undecided).
    pub slices: usize,
    /// `δ` at that `M`.
    pub delta: f64,
    /// Translational offset margin (largest offset certified caged with rotation fixed).
    pub d_t: Option<f64>,
    /// Smallest offset certified to escape in translation, when found.
    pub d_t_escapes: Option<f64>,
    /// SE(2) offset margin `d*`.
    pub d_star: Option<f64>,
    /// Smallest offset certified to escape in SE(2), when found.
    pub d_star_escapes: Option<f64>,
    /// `ω* = d*/b`, when the translational margin `b` of the plan is known.
    pub omega_star: Option<f64>,
    /// The certified escape path, or `null`.
    pub escape_path: Option<Vec<Xyt>>,
    /// The finger overlapping the object at the start (`collides` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub colliding_finger: Option<usize>,
    /// Wall time of the verdict and the margins, ms.
    pub ms: f64,
}

impl VerifyJson {
    /// The JSON of a verification, its margins (if computed) and its wall time.
    pub fn of(
        v: &Verification,
        fingers: &[Vec2],
        finger_radius: f64,
        pose: Pose,
        margins: Option<&OffsetMargins>,
        ms: f64,
    ) -> Self {
        let lo = |b: Option<&Bracket>| b.map(|b| b.caged);
        let hi = |b: Option<&Bracket>| b.and_then(|b| b.escapes);
        let d_t = margins.and_then(|m| m.d_t.as_ref());
        let d_star = margins.and_then(|m| m.d_star.as_ref());
        Self {
            verdict: v.verdict.name().into(),
            model: "se2".into(),
            fingers: fingers.iter().copied().map(xy).collect(),
            finger_radius,
            pose: xyt(&pose),
            reference_point: xy(v.reference_point),
            rho: v.rho,
            slices: v.slices,
            delta: v.delta,
            d_t: lo(d_t),
            d_t_escapes: hi(d_t),
            d_star: lo(d_star),
            d_star_escapes: hi(d_star),
            omega_star: margins.and_then(|m| m.omega_star),
            escape_path: match &v.verdict {
                Verdict::Escapes { path } => Some(path.iter().map(xyt).collect()),
                _ => None,
            },
            colliding_finger: match v.verdict {
                Verdict::Collides { finger } => Some(finger),
                _ => None,
            },
            ms,
        }
    }

    /// The escape path as poses.
    pub fn path(&self) -> Option<Vec<Pose>> {
        self.escape_path
            .as_ref()
            .map(|p| p.iter().map(|q| Pose::new(q[0], q[1], q[2])).collect())
    }

    /// One line for tables: the verdict, its model and the margins (no timing).
    pub fn summary_line(&self) -> String {
        let f = |v: Option<f64>| v.map_or_else(|| "-".to_string(), |v| format!("{v:.6}"));
        let verdict = match self.verdict.as_str() {
            "caged" => "caged (certified, SE(2): translations and rotations)".to_string(),
            "escapes" => format!(
                "escapes (certified, SE(2)): path of {} waypoints",
                self.escape_path.as_ref().map_or(0, Vec::len)
            ),
            "undecided" => format!("undecided (SE(2), up to M = {})", self.slices),
            other => other.to_string(),
        };
        format!(
            "verify: {verdict}; M = {}, δ = {:.6}; d_t = {}, d* = {}, ω* = {}",
            self.slices,
            self.delta,
            f(self.d_t),
            f(self.d_star),
            self.omega_star
                .map_or_else(|| "-".to_string(), |w| format!("{w:.4}")),
        )
    }
}

/// A verification with its margins.
#[derive(Clone, Debug)]
pub struct VerifyReport {
    /// The certified SE(2) verdict.
    pub verification: Verification,
    /// `d_t`, `d*`, `ω*` (`None` without normals or when the start collides).
    pub margins: Option<OffsetMargins>,
    /// The JSON of both.
    pub json: VerifyJson,
}

/// What [`verify_report`] checks.
#[derive(Clone, Copy, Debug)]
pub struct VerifyInput<'a> {
    /// The true object.
    pub object: &'a TrueObject,
    /// Finger centres (after any offset).
    pub fingers: &'a [Vec2],
    /// Outward directions the margins push the fingers along (one per finger), or `None` to
    /// skip the margins.
    pub normals: Option<&'a [Vec2]>,
    /// Finger radius.
    pub finger_radius: f64,
    /// Start pose.
    pub pose: Pose,
    /// The plan's translational breaking margin `b`, for `ω* = d*/b`.
    pub b: Option<f64>,
}

/// The SE(2) verdict of `input`, then (unless it collides) its offset margins, reported to
/// `rec` and as DESIGN §9's JSON.
pub fn verify_report(
    input: &VerifyInput<'_>,
    params: &VerifyParams,
    rec: &mut dyn Recorder,
) -> Result<VerifyReport, VerifyError> {
    let t0 = Instant::now();
    let mut verifier = Verifier::new(input.object, input.finger_radius, params)?;
    let verification = verifier.verify(input.fingers, input.pose, None)?;
    let margins = match (input.normals, &verification.verdict) {
        (_, Verdict::Collides { .. }) | (None, _) => None,
        (Some(n), _) => Some(offset_margins(
            input.object,
            input.fingers,
            n,
            input.finger_radius,
            input.pose,
            input.b,
            params,
        )?),
    };
    let ms = t0.elapsed().as_secs_f64() * 1e3;
    let json = VerifyJson::of(
        &verification,
        input.fingers,
        input.finger_radius,
        input.pose,
        margins.as_ref(),
        ms,
    );
    rec.verification(&VerifyEvent {
        object: input.object,
        fingers: input.fingers,
        finger_radius: input.finger_radius,
        start: input.pose,
        verification: &verification,
        margins: margins.as_ref(),
    });
    Ok(VerifyReport {
        verification,
        margins,
        json,
    })
}

/// Unit directions from the reference point to each finger: the push directions of the
/// margins when fingers are given without a plan's normals.
pub fn radial_normals(object: &TrueObject, fingers: &[Vec2]) -> Vec<Vec2> {
    let c = object.reference_point();
    fingers
        .iter()
        .map(|p| {
            let d = p - c;
            let n = d.norm();
            if n > 0.0 {
                d / n
            } else {
                Vec2::new(1.0, 0.0)
            }
        })
        .collect()
}

/// The certified verdict of a plan's fingers at contact around its true object, start pose 0,
/// margins along the plan's normals and `ω* = d*/b` (`None` when the plan found no cage).
pub fn verify_plan(
    report: &crate::outcome::PlanReport,
    params: &VerifyParams,
    rec: &mut dyn Recorder,
) -> Result<Option<VerifyReport>, VerifyError> {
    let Some(plan) = report.plan() else {
        return Ok(None);
    };
    let object = TrueObject::new(&report.shape);
    let fingers: Vec<Vec2> = plan.fingers.iter().map(|f| f.position).collect();
    let normals: Vec<Vec2> = plan.fingers.iter().map(|f| f.normal).collect();
    let input = VerifyInput {
        object: &object,
        fingers: &fingers,
        normals: Some(&normals),
        finger_radius: report.params.finger_radius,
        pose: Pose::default(),
        b: Some(plan.margin),
    };
    verify_report(&input, params, rec).map(Some)
}
