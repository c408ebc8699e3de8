//! `caging view SHAPE --screenshot FILE.png [--stage S]`: one frame of the app rendered
//! (for a planar shape or a 3D target: a mesh or a built-in solid, planned before the frame)
//! offscreen with egui_kittest's wgpu renderer (no window, no display; set `WGPU_BACKEND=gl` to
//! use Mesa's llvmpipe through EGL on a machine without a GPU).

use super::app::ViewerApp;
use super::panels::Command;
use super::session::ShapeSource;
use super::state::Settings;
use super::stepper::ViewStage;
use caging_planner::plan::PlanParams;
use caging_planner::spatial::etplanning::SpatialParams;
use std::path::PathBuf;

/// `--face K` beyond the plan's faces (bad input: the caller exits 2).
#[derive(Debug)]
pub struct BadFace {
    /// The face asked for.
    pub face: usize,
    /// How many faces the plan has.
    pub faces: usize,
}

impl std::fmt::Display for BadFace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "--face {}: the plan's finger hull has {} faces",
            self.face, self.faces
        )
    }
}

impl std::error::Error for BadFace {}

/// What to render.
#[derive(Clone, Debug)]
pub struct ScreenshotRequest {
    /// The shape.
    pub source: ShapeSource,
    /// The stage shown.
    pub stage: ViewStage,
    /// The planner's parameters.
    pub params: PlanParams,
    /// The 3D planner's parameters (for a mesh or a built-in solid).
    pub params3d: SpatialParams,
    /// A 3D target's face of the finger hull to select (its C-obstacles drawn).
    pub face: Option<usize>,
    /// Output PNG.
    pub path: PathBuf,
    /// Window size in points.
    pub size: [f32; 2],
    /// Show wall times (off: the same input gives the same picture).
    pub show_timings: bool,
}

/// Renders one frame of a fresh viewer (default settings but the stage and parameters) and
/// writes it as PNG (atomically).
pub fn screenshot(req: &ScreenshotRequest) -> anyhow::Result<()> {
    let settings = Settings {
        stage: req.stage,
        params: req.params.clone(),
        params3d: req.params3d.clone(),
        ..Settings::default()
    };
    let mut app = ViewerApp::new(settings, Some(req.source.clone()));
    app.session.show_timings = req.show_timings;
    if let Some(s) = app.status.as_ref().filter(|s| s.error) {
        anyhow::bail!("{}", s.text);
    }
    if let Some(e) = app.space.as_ref().and_then(|s| s.plan_error.as_ref()) {
        anyhow::bail!("{}: {e}", req.source.label());
    }
    if let (Some(k), Some(space)) = (req.face, app.space.as_mut()) {
        let faces = space
            .analysis
            .as_ref()
            .and_then(|a| a.plan.result.as_ref())
            .map_or(0, |r| r.faces.len());
        if k >= faces {
            return Err(BadFace { face: k, faces }.into());
        }
        space.view.selected = Some(k);
    }
    if req.stage == ViewStage::Replay && app.space.is_none() {
        // Without a window the replay runs here, and the picture shows its last frame.
        app.apply(Command::RunReplay, None);
        match &app.session.replay {
            Some(Ok(run)) => {
                app.session.replay_time = run.result.frames.last().map_or(0.0, |f| f.time)
            }
            Some(Err(e)) => anyhow::bail!("replay failed: {e}"),
            None => {}
        }
    }
    if req.stage == ViewStage::Verify && app.space.is_none() {
        // Without a window the verifier runs here, and the picture shows its verdict.
        app.apply(Command::RunVerify, None);
        if let Some(Err(e)) = &app.session.verify {
            anyhow::bail!("verification failed: {e}");
        }
    }
    let mut harness = egui_kittest::Harness::builder()
        .with_size(egui::vec2(req.size[0], req.size[1]))
        .wgpu()
        .build_eframe(|_cc| app);
    // A few frames: the first lays out panels, the next ones settle their sizes.
    harness.run_steps(4);
    let image = harness
        .render()
        .map_err(|e| anyhow::anyhow!("rendering failed: {e}"))?;
    let mut bytes = Vec::new();
    image.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )?;
    super::export::write_atomic(&req.path, &bytes).map_err(|e| anyhow::anyhow!(e))
}
