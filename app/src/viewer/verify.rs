//! The *verify* stage (issue 9, DESIGN §6.2): the certified SE(2) verdict of the shown fingers
//! around the *true* object (not its hull), computed off the UI thread, with a θ slider over the
//! slices (the obstacles `O_i(θ_k)` and the start's free cell) and, for an escape, the object
//! animated along its certified path.
//!
//! Every sentence here names its model: "certified SE(2)" (translations and rotations, the true
//! object), or "translational" for `d_t`.

use caging_planner::input::Shape;
use caging_planner::kernel::Vec2;
use caging_planner::recorder::Recorder;
use caging_planner::report::{verify_report, VerifyInput, VerifyJson};
use caging_planner::verify::{Pose, SliceView, TrueObject, Verifier, VerifyParams};

/// Most slices kept for the θ slider (the verdict may use more).
pub const MAX_SLIDER_SLICES: usize = 360;

/// What the verify stage verifies: the shown fingers, their normals and the plan's `b`.
#[derive(Clone, Debug)]
pub struct VerifyTask {
    /// The true object.
    pub shape: Shape,
    /// Finger centres.
    pub fingers: Vec<Vec2>,
    /// Their outward normals (the margins push along them).
    pub normals: Vec<Vec2>,
    /// Finger radius.
    pub finger_radius: f64,
    /// The translational breaking margin of the shown fingers, for `ω* = d*/b`.
    pub b: Option<f64>,
}

/// A finished verification, ready to draw.
#[derive(Clone, Debug)]
pub struct VerifyRun {
    /// DESIGN §9's `verify` object.
    pub json: VerifyJson,
    /// Slices for the θ slider (`min(M, 360)` of them, evenly spaced).
    pub slices: Vec<SliceView>,
    /// The object's outline at rest.
    pub outline_at_rest: Vec<Vec2>,
    /// The true object (to place it along the path).
    pub object: TrueObject,
}

impl VerifyRun {
    /// The verdict in words, naming its model.
    pub fn sentence(&self, units: &str) -> String {
        let j = &self.json;
        match j.verdict.as_str() {
            "caged" => format!(
                "Caged (certified SE(2): no translation or rotation of the true object escapes), checked at M = {} slices.",
                j.slices
            ),
            "escapes" => format!(
                "Escapes (certified SE(2)): the true object leaves along a checked path of {} waypoints.",
                j.escape_path.as_ref().map_or(0, Vec::len)
            ),
            "undecided" => format!(
                "Undecided (SE(2)): neither a cage nor an escape could be certified up to M = {} slices (δ = {:.6} {units}).",
                j.slices, j.delta
            ),
            other => format!("{other}: a finger overlaps the object at rest."),
        }
    }

    /// The margins in words (translational `d_t`, certified SE(2) `d*`, `ω*`).
    pub fn margins(&self, units: &str) -> Vec<String> {
        let f = |v: Option<f64>| v.map_or_else(|| "–".to_string(), |v| format!("{v:.6} {units}"));
        vec![
            format!("d_t (translational) = {}", f(self.json.d_t)),
            format!("d* (certified SE(2)) = {}", f(self.json.d_star)),
            format!(
                "ω* = d*/b = {}",
                self.json
                    .omega_star
                    .map_or_else(|| "–".to_string(), |w| format!("{w:.4}"))
            ),
        ]
    }

    /// The object's outline along the escape path at progress `s ∈ [0, 1]` (by waypoint
    /// count, linear between waypoints), or `None` without a path.
    pub fn outline_along_path(&self, s: f64) -> Option<Vec<Vec2>> {
        let path = self.json.path()?;
        if path.is_empty() {
            return None;
        }
        let x = s.clamp(0.0, 1.0) * (path.len() - 1) as f64;
        let i = (x.floor() as usize).min(path.len() - 1);
        let j = (i + 1).min(path.len() - 1);
        let u = x - i as f64;
        let (a, b) = (path[i], path[j]);
        let p = Pose::new(
            a.x + (b.x - a.x) * u,
            a.y + (b.y - a.y) * u,
            a.theta + (b.theta - a.theta) * u,
        );
        Some(self.object.outline_at(p, 96))
    }
}

/// Verifies `task` (the verdict, then the margins) and prepares the slider's slices.
pub fn run(task: &VerifyTask) -> Result<VerifyRun, String> {
    let object = TrueObject::new(&task.shape);
    let params = VerifyParams::default();
    let input = VerifyInput {
        object: &object,
        fingers: &task.fingers,
        normals: Some(&task.normals),
        finger_radius: task.finger_radius,
        pose: Pose::default(),
        b: task.b,
    };
    let rec: &mut dyn Recorder = &mut ();
    let report = verify_report(&input, &params, rec).map_err(|e| e.to_string())?;
    let m = report.json.slices.clamp(1, MAX_SLIDER_SLICES);
    let mut slices = Vec::new();
    if report.json.verdict != "collides" {
        let mut v =
            Verifier::new(&object, task.finger_radius, &params).map_err(|e| e.to_string())?;
        for k in 0..m {
            slices.push(
                v.slice_view(&task.fingers, Pose::default(), k, m)
                    .map_err(|e| e.to_string())?,
            );
        }
    }
    Ok(VerifyRun {
        json: report.json,
        slices,
        outline_at_rest: object.outline_at(Pose::default(), 96),
        object,
    })
}
