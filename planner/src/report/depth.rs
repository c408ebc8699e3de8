//! The `depth` object of `caging plan FRAME --json` (DESIGN §8–§9, issue 11): what the depth
//! stage found (the plane, every object, the target) and the plan's fingers mapped back to 3D
//! points on the plane (camera frame) and to image pixels. The plan itself is the usual
//! `caging.plan/1` object; [`DepthPlanJson`] adds `depth` beside its fields.

use super::json::PlanJson;
use crate::depth::{DepthSummary, DepthTarget, MappedPoint};
use crate::kernel::Vec2;
use crate::outcome::PlanReport;
use serde::{Deserialize, Serialize};

/// How the target was outlined.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DepthMode {
    /// The footprint on the plane, metres in the table frame (DESIGN §8, step 4).
    Footprint,
    /// The target's mask in the image, pixels (the paper's mode, §8 step 5).
    Pixel,
}

/// One finger of the plan, mapped back.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DepthFingerJson {
    /// The finger's centre in the planned shape's units (`m` in the table frame, or `px`).
    pub position: [f64; 2],
    /// The point on the plane below it, camera frame, metres (`null` when the ray misses the
    /// plane or the intrinsics are unknown in pixel mode).
    pub camera: Option<[f64; 3]>,
    /// The image pixel `[col, row]` seeing it (pixel centres at integers), when known.
    pub pixel: Option<[f64; 2]>,
}

/// The `depth` object.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DepthJson {
    /// The frame's file.
    pub source: String,
    /// Outline mode.
    pub mode: DepthMode,
    /// Plane, table frame, intrinsics, size, objects, default target and target.
    #[serde(flatten)]
    pub summary: DepthSummary,
    /// Pixels in the target's mask (what `--mask-out` writes).
    pub target_mask_pixels: usize,
    /// Vertices of the planned outline.
    pub outline_points: usize,
    /// The fingers mapped back (empty without a cage).
    pub fingers: Vec<DepthFingerJson>,
}

/// `caging.plan/1` with the `depth` object beside its fields.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DepthPlanJson {
    /// The plan.
    #[serde(flatten)]
    pub plan: PlanJson,
    /// The depth stage.
    pub depth: DepthJson,
}

/// A planned point (shape units) mapped back to the camera frame and the image.
pub fn map_back(target: &DepthTarget, q: Vec2) -> Option<MappedPoint> {
    match &target.footprint {
        Some(f) => Some(f.frame.map_back(q, target.scene.intrinsics.as_ref())),
        None => target.scene.map_pixel_point(q),
    }
}

/// The `depth` object of a plan on `target`.
pub fn depth_json(target: &DepthTarget, report: &PlanReport) -> DepthJson {
    let fingers = report
        .plan()
        .map(|p| {
            p.fingers
                .iter()
                .map(|f| {
                    let m = map_back(target, f.position);
                    DepthFingerJson {
                        position: [f.position.x, f.position.y],
                        camera: m.map(|m| m.camera),
                        pixel: m.and_then(|m| m.pixel),
                    }
                })
                .collect()
        })
        .unwrap_or_default();
    DepthJson {
        source: target.scene.source.display().to_string(),
        mode: if target.footprint.is_some() {
            DepthMode::Footprint
        } else {
            DepthMode::Pixel
        },
        summary: target.scene.summary(Some(target.target)),
        target_mask_pixels: target.mask.pixels.iter().filter(|&&m| m).count(),
        outline_points: target.shape.outer_polygon(0).len(),
        fingers,
    }
}

/// `caging.plan/1` plus `depth`.
pub fn depth_plan_json(target: &DepthTarget, report: &PlanReport) -> DepthPlanJson {
    DepthPlanJson {
        plan: super::plan_json(report),
        depth: depth_json(target, report),
    }
}
