//! Frame budgets of the viewer (issue 6): the teaching-mode update per drag event and a full
//! re-plan at 48 pivots (budget 16 ms), and one canvas frame with every layer of a
//! 2,000-point boundary (budget 8 ms: egui layout + painting + tessellation, CPU side).
//! Each bench first asserts the known answer of what it measures.

use caging_app::viewer::analysis::analyse;
use caging_app::viewer::canvas::CanvasView;
use caging_app::viewer::session::{Session, ShapeSource};
use caging_app::viewer::state::Settings;
use caging_app::viewer::teaching::Fingers;
use caging_app::viewer::ViewStage;
use caging_planner::input::{builtin, Shape};
use caging_planner::kernel::Vec2;
use caging_planner::plan::{plan, PlanParams};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn drag_and_replan(c: &mut Criterion) {
    let shape = builtin::polygon();
    let params = PlanParams::default();
    let a = analyse(&shape, &params, None).unwrap();
    let margin = plan(&shape, &params).unwrap().plan().unwrap().margin;
    let mut fingers = Fingers::of_plan(&a).unwrap();
    assert_eq!(fingers.geometry.evaluation.margin, Some(margin));
    // Drag finger 0 back and forth over a short stretch of the boundary.
    let start = fingers.list[0].position;
    let mut k = 0;
    let mut i = 0u32;
    c.bench_function("drag_update_48_pivots", |b| {
        b.iter(|| {
            i = i.wrapping_add(1);
            let off = 0.004 * f64::from(i % 10) - 0.02;
            k = fingers.drag_to(&a, k, start + Vec2::new(off, off), true);
            black_box(fingers.geometry.evaluation.margin)
        })
    });
    c.bench_function("replan_48_pivots", |b| {
        b.iter(|| black_box(analyse(&shape, &params, None).unwrap()))
    });
}

/// A star-shaped outline with `n` vertices (concave, about 0.1 units across).
fn wobbly(n: usize) -> Shape {
    let pts = (0..n)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / n as f64;
            let r = 0.05 * (1.0 + 0.15 * (7.0 * t).sin());
            Vec2::new(r * t.cos(), r * t.sin())
        })
        .collect();
    Shape::polygon("wobbly", "m", pts).unwrap()
}

fn canvas_frame(c: &mut Criterion) {
    let shape = wobbly(2000);
    let mut session = Session::new(ShapeSource::Builtin("wobbly".into()), shape.clone());
    session.install(analyse(&shape, &PlanParams::default(), None));
    let a = session.analysis.as_ref().unwrap();
    assert_eq!(a.report.cloud.len(), 2000);
    assert!(session.fingers.is_some(), "the wobbly shape is caged");
    let settings = Settings {
        stage: ViewStage::Plan,
        ..Settings::default()
    };
    let ctx = egui::Context::default();
    let mut view = CanvasView::default();
    let input = || egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(1000.0, 800.0),
        )),
        ..Default::default()
    };
    let mut frame = || {
        let mut out = ctx.run_ui(input(), |ui| {
            let mut commands = Vec::new();
            view.show(ui, &session, &settings, &mut commands);
        });
        out.textures_delta.clear(); // no GPU here: the font atlas upload is not measured
        ctx.tessellate(out.shapes, out.pixels_per_point)
    };
    let meshes = frame();
    assert!(!meshes.is_empty());
    c.bench_function("canvas_frame_2000_points_all_layers", |b| {
        b.iter(|| black_box(frame()))
    });
}

/// The whole window (all panels and the canvas) through egui_kittest without a renderer.
fn app_frame(c: &mut Criterion) {
    let shape = wobbly(2000);
    let mut app = caging_app::viewer::ViewerApp::new(
        Settings {
            stage: ViewStage::Plan,
            ..Settings::default()
        },
        None,
    );
    app.session = Session::new(ShapeSource::Builtin("wobbly".into()), shape.clone());
    app.session
        .install(analyse(&shape, &PlanParams::default(), None));
    let mut h = egui_kittest::Harness::builder()
        .with_size(egui::vec2(1360.0, 860.0))
        .build_eframe(|_cc| app);
    h.run_steps(3);
    assert_eq!(h.state().session.shape.name(), "wobbly");
    c.bench_function("app_frame_2000_points_all_layers", |b| b.iter(|| h.step()));
}

criterion_group!(benches, drag_and_replan, canvas_frame, app_frame);
criterion_main!(benches);
