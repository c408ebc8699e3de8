//! The eframe visual debugger (issue 6): step through a plan stage by stage, drag fingers in
//! teaching mode, inspect the GA and Algorithm 1's candidate set, export what is shown.
//!
//! It wraps `caging-planner` and never re-implements planner logic: every number on screen comes
//! from [`caging_planner::plan::plan_with_recorder`], [`caging_planner::plan::PlanGeometry`],
//! [`caging_planner::margin::evaluate_positions`] or [`caging_planner::search::exhaustive::candidates`].
//!
//! Layout (after the app habits of the project's STYLE page):
//! - [`state`]: the persisted [`state::Settings`] (parameters, layers, stage), apart from
//! - [`session`]: runtime data (the loaded shape, the plan, the teaching fingers, jobs), over
//!   [`analysis`] (a plan and what is shown around it, shared with [`teaching`]);
//! - [`panels`] draw widgets and return [`panels::Command`]s, applied after the frame by [`app`];
//! - [`canvas`]: the model in world coordinates with one `to_screen` transform;
//! - [`worker`]: long work (the GA at high resolution) off the UI thread, with progress;
//! - [`inspector`]: the right-hand panel (stage numbers, teaching verdict, GA plot, candidates);
//! - [`replay`]: the physics replay player ([`caging_planner::replay::replay`]);
//! - [`stepper`], [`teaching`], [`export`], [`screenshot`], [`file_dialog`], [`palette`];
//! - [`spatial`]: 3D targets (meshes, built-in solids): their plan on the worker thread, the
//!   GA's generations, the inspector; drawn in the central area by
//! - [`view3d`]: the 3D view of a spatial plan (orbit camera, painter's algorithm).
//!
//! Keyboard: Left/Right arrows step the stage, Space plays/pauses (GA generations, or the
//! replay on the replay stage), R re-plans, Esc cancels a background job. Canvas: drag empty
//! space to pan, scroll to zoom, double-click to fit, drag a finger to move it (Shift: off the
//! boundary), click a finger or pivot to select it.

pub mod analysis;
pub mod app;
pub mod canvas;
pub mod concave;
pub mod depth;
pub mod export;
pub mod file_dialog;
pub mod inspector;
pub mod palette;
pub mod panels;
pub mod replay;
pub mod screenshot;
pub mod session;
pub mod spatial;
pub mod state;
pub mod stepper;
pub mod teaching;
pub mod verify;
pub mod view3d;
pub mod worker;

pub use app::ViewerApp;
pub use screenshot::{screenshot, ScreenshotRequest};
pub use session::ShapeSource;
pub use stepper::ViewStage;

use caging_planner::plan::PlanParams;
use caging_planner::spatial::etplanning::SpatialParams;
use std::path::PathBuf;

/// Key of the persisted settings in eframe's storage.
pub const STORAGE_KEY: &str = "caging.viewer/1";

/// Opens the viewer on `shape` (a file or a built-in name; the built-in default when `None`).
pub fn open(shape: Option<PathBuf>) -> anyhow::Result<()> {
    open_at(shape, None, None, None)
}

/// Opens the viewer on `shape` (a planar shape, a mesh or a built-in solid) at `stage` (the
/// persisted stage when `None`) with `params` and `params3d` (the persisted parameters when
/// `None`).
pub fn open_at(
    shape: Option<PathBuf>,
    stage: Option<ViewStage>,
    params: Option<PlanParams>,
    params3d: Option<SpatialParams>,
) -> anyhow::Result<()> {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("caging — visual debugger")
            .with_inner_size([1360.0, 860.0])
            .with_drag_and_drop(true),
        ..Default::default()
    };
    eframe::run_native(
        "caging",
        options,
        Box::new(move |cc| {
            let mut app = ViewerApp::from_creation_context(cc, shape, params, params3d);
            if let Some(stage) = stage {
                app.settings.stage = stage;
            }
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| anyhow::anyhow!("cannot open the viewer window: {e}"))
}
