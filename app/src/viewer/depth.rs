//! Depth frames in the viewer (issue 11): open a `.pcd` or a 16-bit depth PNG (file dialog,
//! drag-and-drop, or the command line), see the RGB (or depth) with the segmentation overlaid in
//! a "Depth frame" window, click an object to make it the target; the usual stages then run on
//! its footprint, and the fingers shown on the canvas are drawn on the image too.
//!
//! A depth PNG is told from a mask PNG by its header (16-bit greyscale); it is read with the
//! Kinect v1 intrinsics and the `<stem>_rgb.png` beside a `<stem>_depth_mm.png` when there is
//! one.

use crate::cli::depth::{overlay_image, read_frame, target, DepthFlags};
use caging_planner::depth::DepthTarget;
use caging_planner::input::{DepthFrame, Shape};
use caging_planner::kernel::Vec2;
use std::path::{Path, PathBuf};

/// Whether `path` is a depth frame: a `.pcd`, or a PNG whose header says 16-bit greyscale.
pub fn is_depth_file(path: &Path) -> bool {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("pcd") => true,
        Some("png") => png_is_gray16(path),
        _ => false,
    }
}

/// IHDR: bytes 24 (bit depth) and 25 (colour type, 0 = greyscale) of a PNG.
fn png_is_gray16(path: &Path) -> bool {
    use std::io::Read;
    let mut head = [0u8; 26];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut head))
        .is_ok()
        && head.starts_with(b"\x89PNG\r\n\x1a\n")
        && head[24] == 16
        && head[25] == 0
}

/// The RGB image beside a depth PNG (`X_depth_mm.png` → `X_rgb.png`, `X.png` → `X_rgb.png`).
fn rgb_beside(path: &Path) -> Option<PathBuf> {
    let stem = path.file_stem()?.to_str()?;
    let base = stem.strip_suffix("_depth_mm").unwrap_or(stem);
    let rgb = path.with_file_name(format!("{base}_rgb.png"));
    rgb.exists().then_some(rgb)
}

/// A depth frame open in the viewer, with its current target.
pub struct DepthView {
    /// The frame's file.
    pub path: PathBuf,
    /// The frame.
    pub frame: DepthFrame,
    /// The segmentation and the current target (its footprint is the viewer's shape).
    pub target: DepthTarget,
    texture: Option<(egui::TextureHandle, Vec<Vec2>, usize)>,
}

impl DepthView {
    /// Reads and segments `path`, with object `object` (or the default) as the target.
    pub fn open(path: &Path, object: Option<usize>) -> Result<Self, String> {
        let is_png = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("png"));
        let flags = DepthFlags {
            depth: true,
            rgb: if is_png { rgb_beside(path) } else { None },
            object,
            ..DepthFlags::default()
        };
        let frame = read_frame(path, &flags).map_err(|e| e.message)?;
        let target = target(&frame, &flags).map_err(|e| e.message)?;
        Ok(Self {
            path: path.to_path_buf(),
            frame,
            target,
            texture: None,
        })
    }

    /// The shape to plan: the target's footprint.
    pub fn shape(&self) -> Shape {
        self.target.shape.clone()
    }

    /// Makes object `id` the target.
    pub fn retarget(&mut self, id: usize) -> Result<(), String> {
        let flags = DepthFlags {
            object: Some(id),
            ..DepthFlags::default()
        };
        self.target = target(&self.frame, &flags).map_err(|e| e.message)?;
        self.texture = None;
        Ok(())
    }

    /// The object under image pixel `(col, row)`.
    pub fn object_at(&self, col: usize, row: usize) -> Option<usize> {
        self.target.scene.segmentation.object_at(col, row)
    }

    /// The "Depth frame" window: the overlay with `fingers` (planned shape units); returns the
    /// object clicked, if any.
    pub fn ui(&mut self, ctx: &egui::Context, fingers: &[Vec2]) -> Option<usize> {
        let (w, h) = (self.frame.width(), self.frame.height());
        let stale = match &self.texture {
            Some((_, f, t)) => f.as_slice() != fingers || *t != self.target.target,
            None => true,
        };
        if stale {
            let img = overlay_image(&self.frame, &self.target, fingers);
            let color = egui::ColorImage::from_rgb([w, h], img.as_raw());
            let tex = ctx.load_texture("depth-frame", color, egui::TextureOptions::LINEAR);
            self.texture = Some((tex, fingers.to_vec(), self.target.target));
        }
        let (tex, _, _) = self.texture.as_ref()?;
        let mut clicked = None;
        let objects = self.target.scene.objects();
        egui::Window::new("Depth frame")
            .default_width(420.0)
            .show(ctx, |ui| {
                ui.label(format!(
                    "{} · {} objects · target {} (click an object to plan it)",
                    self.path
                        .file_name()
                        .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
                    objects.len(),
                    self.target.target
                ));
                let width = ui.available_width().clamp(200.0, 640.0);
                let size = egui::vec2(width, width * h as f32 / w as f32);
                let r = ui.add(
                    egui::Image::new((tex.id(), size))
                        .alt_text("depth frame")
                        .sense(egui::Sense::click()),
                );
                let to_pixel = |p: egui::Pos2| {
                    let q = (p - r.rect.min) / r.rect.size();
                    ((q.x * w as f32) as usize, (q.y * h as f32) as usize)
                };
                if let Some(p) = r.hover_pos() {
                    let (c, row) = to_pixel(p);
                    let text = match self.object_at(c, row) {
                        Some(id) => {
                            let o = &objects[id];
                            format!(
                                "object {id}: {} px, {:.3} m away{}",
                                o.pixels,
                                o.distance_m,
                                if o.border { ", cut by the border" } else { "" }
                            )
                        }
                        None => format!("pixel ({c}, {row}): no object"),
                    };
                    r.clone().on_hover_text(text);
                }
                if r.clicked() {
                    if let Some(p) = r.interact_pointer_pos() {
                        let (c, row) = to_pixel(p);
                        clicked = self.object_at(c, row);
                    }
                }
            });
        clicked.filter(|&id| id != self.target.target)
    }
}
