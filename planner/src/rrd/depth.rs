//! Depth frames in a recording (DESIGN §5: `depth/*` and `world/*`), in the camera frame
//! (x right, y down, z forward, metres; the recording's root is the camera):
//! - static: `depth/image` (Pinhole of the intrinsics + the DepthImage in mm), `depth/rgb`
//!   (Image), `depth/segmentation` (SegmentationImage: 0 none, `id + 1` object `id`),
//!   `depth/points` (Points3D of the scene, every [`POINT_STRIDE`]-th row and column, coloured by
//!   the RGB when there is one), `depth/plane` (LineStrips3D: a grid over the scene's extent on the
//!   support plane), `depth/target` (Points3D of the target's pixels, every
//!   [`TARGET_STRIDE`]-th row and column);
//! - on `stage` = plan: `world/object` (LineStrips3D: the planned outline on the plane),
//!   `world/fingers` (Points3D: the fingers on the plane) and `world/finger_hull`
//!   (LineStrips3D: the fingers joined in order).
//!
//! Size: a 640×480 frame records ≈ 19 k scene points and ≤ 1/4 of the target's pixels; the
//! images are raw (≈ 0.6 MB depth, 0.9 MB RGB, 0.6 MB segmentation).

use super::palette::finger_color;
use super::RrdRecorder;
use crate::depth::{DepthTarget, TableFrame};
use crate::input::frame::Vec3;
use crate::input::DepthFrame;
use crate::kernel::Vec2;
use crate::outcome::PlanReport;
use crate::recorder::Stage;
use crate::report::depth::map_back;
use rerun::datatypes::{ChannelDatatype, ImageFormat};
use rerun::{
    DepthImage, Image, LineStrips3D, Pinhole, Points3D, SegmentationImage, ViewCoordinates,
};

/// Scene points: every `POINT_STRIDE`-th row and column.
pub const POINT_STRIDE: usize = 4;
/// Target points: every `TARGET_STRIDE`-th row and column.
pub const TARGET_STRIDE: usize = 2;
/// Grid lines per side of `depth/plane`.
const PLANE_GRID: usize = 10;

/// Entity paths of this module.
pub mod paths {
    /// Pinhole + DepthImage.
    pub const IMAGE: &str = "depth/image";
    /// RGB image.
    pub const RGB: &str = "depth/rgb";
    /// Segmentation labels.
    pub const SEGMENTATION: &str = "depth/segmentation";
    /// Scene points.
    pub const POINTS: &str = "depth/points";
    /// Support plane grid.
    pub const PLANE: &str = "depth/plane";
    /// Target points.
    pub const TARGET: &str = "depth/target";
    /// Planned outline on the plane.
    pub const WORLD_OBJECT: &str = "world/object";
    /// Fingers on the plane.
    pub const WORLD_FINGERS: &str = "world/fingers";
    /// Fingers joined.
    pub const WORLD_FINGER_HULL: &str = "world/finger_hull";
}

fn f3(p: &Vec3) -> [f32; 3] {
    [p.x as f32, p.y as f32, p.z as f32]
}

/// Logs the frame and its segmentation (static `depth/*`).
pub fn log_scene(rec: &mut RrdRecorder, frame: &DepthFrame, t: &DepthTarget) {
    let (w, h) = (frame.width(), frame.height());
    let res = [w as u32, h as u32];
    let lg = &mut rec.logger;
    lg.emit_static("/", &ViewCoordinates::RDF());
    if let Some(k) = t.scene.intrinsics {
        // Rerun puts pixel corners at integers: centres (and so cx, cy) move by half a pixel.
        let pin = Pinhole::new([
            [k.fx as f32, 0.0, 0.0],
            [0.0, k.fy as f32, 0.0],
            [(k.cx + 0.5) as f32, (k.cy + 0.5) as f32, 1.0],
        ])
        .with_resolution([w as f32, h as f32]);
        lg.emit_static(paths::IMAGE, &pin);
    }
    let depth: Vec<u8> = frame
        .points()
        .iter()
        .flat_map(|p| {
            let mm = p.map_or(0.0, |p| (p.z * 1000.0).round().clamp(0.0, 65535.0));
            (mm as u16).to_le_bytes()
        })
        .collect();
    lg.emit_static(
        paths::IMAGE,
        &DepthImage::new(depth, ImageFormat::depth(res, ChannelDatatype::U16)).with_meter(1000.0),
    );
    if let Some(rgb) = frame.rgb() {
        let bytes: Vec<u8> = rgb.iter().flatten().copied().collect();
        lg.emit_static(paths::RGB, &Image::from_rgb24(bytes, res));
    }
    let labels: Vec<u8> = t
        .scene
        .segmentation
        .labels
        .iter()
        .flat_map(|&l| {
            let v = if l == crate::depth::segment::NO_LABEL {
                0
            } else {
                (l + 1).min(u16::MAX as u32) as u16
            };
            v.to_le_bytes()
        })
        .collect();
    lg.emit_static(
        paths::SEGMENTATION,
        &SegmentationImage::new(labels, ImageFormat::segmentation(res, ChannelDatatype::U16)),
    );
    let (mut pts, mut cols) = (Vec::new(), Vec::new());
    for r in (0..h).step_by(POINT_STRIDE) {
        for c in (0..w).step_by(POINT_STRIDE) {
            if let Some(p) = frame.point(c, r) {
                pts.push(f3(&p));
                cols.push(frame.rgb().map_or([200, 200, 200], |rgb| rgb[r * w + c]));
            }
        }
    }
    lg.emit_static(
        paths::POINTS,
        &Points3D::new(pts).with_colors(cols).with_radii([0.002f32]),
    );
    lg.emit_static(paths::PLANE, &plane_grid(frame, t));
    let mut target = Vec::new();
    for r in (0..h).step_by(TARGET_STRIDE) {
        for c in (0..w).step_by(TARGET_STRIDE) {
            if t.mask.pixels[r * w + c] {
                if let Some(p) = frame.point(c, r) {
                    target.push(f3(&p));
                }
            }
        }
    }
    lg.emit_static(
        paths::TARGET,
        &Points3D::new(target)
            .with_colors([[255u8, 40, 40]])
            .with_radii([0.0025f32]),
    );
}

/// A grid on the plane over the table-frame extent of the scene's points.
fn plane_grid(frame: &DepthFrame, t: &DepthTarget) -> LineStrips3D {
    let tf = TableFrame::of_plane(&t.scene.plane.plane);
    let (mut lo, mut hi) = (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY));
    for p in frame.points().iter().step_by(POINT_STRIDE).flatten() {
        let q = tf.to_table(p);
        lo = lo.inf(&q);
        hi = hi.sup(&q);
    }
    let mut strips = Vec::new();
    if lo.x.is_finite() && hi.x.is_finite() {
        for i in 0..=PLANE_GRID {
            let s = i as f64 / PLANE_GRID as f64;
            let u = lo.x + s * (hi.x - lo.x);
            let v = lo.y + s * (hi.y - lo.y);
            strips.push(vec![
                f3(&tf.to_camera(Vec2::new(u, lo.y))),
                f3(&tf.to_camera(Vec2::new(u, hi.y))),
            ]);
            strips.push(vec![
                f3(&tf.to_camera(Vec2::new(lo.x, v))),
                f3(&tf.to_camera(Vec2::new(hi.x, v))),
            ]);
        }
    }
    LineStrips3D::new(strips)
        .with_colors([[120u8, 160, 220]])
        .with_radii([0.0008f32])
}

/// Logs the planned outline and the fingers on the plane (`world/*`, stage = plan).
pub fn log_plan(rec: &mut RrdRecorder, t: &DepthTarget, report: &PlanReport) {
    let lg = &mut rec.logger;
    let to3 = |q: Vec2| {
        map_back(t, q).map(|m| [m.camera[0] as f32, m.camera[1] as f32, m.camera[2] as f32])
    };
    let mut outline: Vec<[f32; 3]> = t
        .shape
        .outer_polygon(64)
        .into_iter()
        .filter_map(to3)
        .collect();
    if let Some(&first) = outline.first() {
        outline.push(first);
    }
    lg.emit_stage(
        paths::WORLD_OBJECT,
        Stage::Plan,
        &LineStrips3D::new([outline])
            .with_colors([[255u8, 255, 255]])
            .with_radii([0.001f32]),
    );
    let Some(plan) = report.plan() else { return };
    let fingers: Vec<[f32; 3]> = plan
        .fingers
        .iter()
        .filter_map(|f| to3(f.position))
        .collect();
    let colors: Vec<[u8; 4]> = (0..fingers.len()).map(finger_color).collect();
    let radius = if t.footprint.is_some() && report.params.finger_radius > 0.0 {
        report.params.finger_radius as f32
    } else {
        0.006
    };
    let mut hull = fingers.clone();
    if let Some(&first) = hull.first() {
        hull.push(first);
    }
    lg.emit_stage(
        paths::WORLD_FINGERS,
        Stage::Plan,
        &Points3D::new(fingers)
            .with_colors(colors)
            .with_radii([radius]),
    );
    lg.emit_stage(
        paths::WORLD_FINGER_HULL,
        Stage::Plan,
        &LineStrips3D::new([hull])
            .with_colors([[250u8, 250, 120]])
            .with_radii([0.0008f32]),
    );
}
