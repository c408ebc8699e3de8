//! The 3D view (issue 12): a snapshot of the box's plan (object shaded, hull, pivots, finger
//! spheres, finger hull, a selected face with the object moved by its deepest point), the
//! camera's projection and orbit, and face picking.
//!
//! Rendering uses wgpu's GL backend (Mesa llvmpipe through EGL), so no GPU or display is needed.

use caging_app::viewer::view3d::{Camera, Scene3d, View3d};
use caging_planner::spatial::etplanning::{plan_spatial, SpatialParams};
use caging_planner::spatial::mesh::Solid;
use caging_planner::spatial::pivots::PivotParams;
use caging_planner::spatial::Vec3;
use egui_kittest::Harness;

fn box_scene() -> Scene3d {
    let solid = Solid::builtin("box").unwrap();
    let params = SpatialParams {
        pivots: PivotParams {
            count: 100,
            ..PivotParams::default()
        },
        ..SpatialParams::default()
    };
    let plan = plan_spatial(&solid, &params, &mut ()).unwrap();
    assert!(plan.result.is_some(), "the box is caged at 100 pivots");
    Scene3d::from_plan(&solid, &plan)
}

#[test]
fn the_scene_holds_the_plan() {
    let s = box_scene();
    assert_eq!(s.triangles.len(), 12);
    assert_eq!(
        s.hull_edges.len(),
        18,
        "twelve box edges and six face diagonals"
    );
    assert_eq!(s.pivots.len(), 100);
    assert_eq!(s.fingers.len(), 6);
    assert_eq!(s.faces.len(), 8);
    // The box's half-diagonal: (0.05, 0.05, 0.025).
    assert!((s.extent - (0.05f64.powi(2) * 2.0 + 0.025f64.powi(2)).sqrt()).abs() < 1e-12);
}

#[test]
fn the_camera_projects_the_centre_to_the_middle_and_orbits() {
    let s = box_scene();
    let rect = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(400.0, 300.0));
    let mut cam = Camera {
        yaw: 0.0,
        pitch: 0.0,
        zoom: 1.0,
    };
    assert_eq!(cam.project(rect, &s, s.centre).pos, rect.center());
    // Looking along +y with z up: +x is to the right, +z up; the ball of radius `extent`
    // fills half the shorter side.
    let right = cam.project(rect, &s, s.centre + Vec3::x() * s.extent);
    assert!((right.pos.x - 350.0).abs() < 1e-3 && (right.pos.y - 150.0).abs() < 1e-3);
    let up = cam.project(rect, &s, s.centre + Vec3::z() * s.extent);
    assert!((up.pos.y - 0.0).abs() < 1e-3);
    let far = cam.project(rect, &s, s.centre + Vec3::y());
    assert!(far.depth > 0.0, "+y is away from the viewer");
    cam.update(egui::vec2(0.0, 10_000.0), 0.0);
    assert!(cam.pitch < std::f32::consts::FRAC_PI_2, "pitch is clamped");
    cam.update(egui::Vec2::ZERO, 500.0);
    assert!(cam.zoom > 2.0);
}

#[test]
fn a_click_near_a_face_selects_it() {
    let s = box_scene();
    let rect = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(400.0, 300.0));
    let view = View3d::default();
    for (i, f) in s.faces.iter().enumerate() {
        let c = f.fingers.iter().map(|&l| s.fingers[l]).sum::<Vec3>() / 3.0;
        let at = view.camera.project(rect, &s, c).pos;
        let picked = view.pick(rect, &s, at).expect("a face under the pointer");
        let g = &s.faces[picked];
        let d = g.fingers.iter().map(|&l| s.fingers[l]).sum::<Vec3>() / 3.0;
        assert!(
            view.camera.project(rect, &s, d).pos.distance(at) <= 1e-3,
            "face {i}: picked {picked}, whose centroid projects to the same point"
        );
    }
    assert_eq!(view.pick(rect, &s, egui::pos2(-500.0, -500.0)), None);
}

#[test]
fn snapshot_of_the_box_plan() {
    std::env::set_var("WGPU_BACKEND", "gl");
    let scene = box_scene();
    let view = View3d {
        selected: Some(0),
        ..View3d::default()
    };
    let mut h = Harness::builder()
        .with_size(egui::vec2(640.0, 480.0))
        .wgpu()
        .build_ui_state(
            move |ui, v: &mut View3d| {
                v.ui(ui, &scene);
            },
            view,
        );
    h.run_steps(2);
    assert_eq!(h.state().selected, Some(0));
    h.snapshot("view3d_box");
}
