//! Export: the plan as `caging.plan/1` JSON ([`caging_planner::report::plan_json`]), the session
//! as a Rerun recording (the same sink as `--save`: [`caging_planner::rrd::RrdRecorder`]),
//! and the canvas as PNG. Files are written to a temporary name and renamed when complete.

use caging_planner::input::Shape;
use caging_planner::plan::{plan_with_recorder, PlanParams, PlanReport};
use caging_planner::report::plan_json;
use caging_planner::rrd::RrdRecorder;
use std::path::{Path, PathBuf};

/// What to export.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExportKind {
    /// `caging.plan/1` JSON.
    PlanJson,
    /// Rerun `.rrd` recording of every stage.
    Recording,
    /// The canvas as PNG.
    CanvasPng,
}

/// Writes `bytes` to `path` atomically (a temporary file in the same folder, then a rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let tmp = temp_name(path);
    std::fs::write(&tmp, bytes).map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        format!("{}: {e}", path.display())
    })
}

fn temp_name(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "export".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.partial"))
}

/// Writes the plan's JSON report.
pub fn export_plan_json(report: &PlanReport, path: &Path) -> Result<(), String> {
    let text = serde_json::to_string_pretty(&plan_json(report)).map_err(|e| e.to_string())?;
    write_atomic(path, text.as_bytes())
}

/// Plans `shape` again into a Rerun recording at `path` (every stage, as `caging plan --save`).
pub fn export_recording(shape: &Shape, params: &PlanParams, path: &Path) -> Result<(), String> {
    let mut rec = RrdRecorder::create(path, "caging").map_err(|e| e.to_string())?;
    plan_with_recorder(shape, params, &mut rec).map_err(|e| e.to_string())?;
    rec.finish().map_err(|e| e.to_string())
}

/// Plans `solid` again with a Rerun recorder and writes the 3D recording (`world/object`,
/// `world/fingers`, `world/finger_hull`, the certificate surface, the GA's scalars), atomically.
pub fn export_recording3d(
    solid: &caging_planner::spatial::mesh::Solid,
    params: &caging_planner::spatial::etplanning::SpatialParams,
    path: &Path,
) -> Result<(), String> {
    let mut rec = RrdRecorder::create(path, "caging_plan3d").map_err(|e| e.to_string())?;
    caging_planner::spatial::etplanning::plan_spatial(solid, params, &mut rec)
        .map_err(|e| e.to_string())?;
    rec.finish().map_err(|e| e.to_string())
}

/// Crops `image` (the whole window) to `rect` (points) and writes it as PNG.
pub fn export_png(
    image: &egui::ColorImage,
    rect: egui::Rect,
    pixels_per_point: f32,
    path: &Path,
) -> Result<(), String> {
    let crop = image.region(&rect, Some(pixels_per_point));
    let [w, h] = crop.size;
    let rgba: Vec<u8> = crop.pixels.iter().flat_map(|c| c.to_array()).collect();
    let img = image::RgbaImage::from_raw(w as u32, h as u32, rgba).ok_or("bad image size")?;
    let mut bytes = Vec::new();
    img.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )
    .map_err(|e| e.to_string())?;
    write_atomic(path, &bytes)
}

/// The `rerun` viewer on the PATH, if any.
pub fn rerun_on_path() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join("rerun"))
        .find(|p| p.is_file())
}
