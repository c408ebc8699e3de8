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

// ----------------------------------------------------------------------------------------------
// The 3D target inside the main viewer: the shape list, the plan on the worker thread, the GA's
// generations stepped, faces selected, bad meshes.

use caging_app::viewer::panels::Command;
use caging_app::viewer::session::ShapeSource;
use caging_app::viewer::spatial::analyse_spatial;
use caging_app::viewer::state::Settings;
use caging_app::viewer::{ViewStage, ViewerApp};
use caging_planner::rng::Rng;
use caging_planner::search::ga::{GenerationReport, Phase};
use caging_planner::search::CancelFlag;
use caging_planner::spatial::ga::SpatialGaRun;
use caging_planner::spatial::margin::SpatialProblem;
use caging_planner::spatial::mesh::load_solid;
use caging_planner::spatial::pivots::sample_pivots;
use caging_planner::spatial::polytope::Polytope;
use caging_planner::spatial::search::SpatialSolver;
use egui_kittest::kittest::Queryable;
use std::path::PathBuf;

fn duck_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/meshes/duck.obj")
}

/// Small GA plans (60 pivots, the GA for every finger count) keep the UI tests quick.
fn ga_params() -> SpatialParams {
    SpatialParams {
        pivots: PivotParams {
            count: 60,
            ..PivotParams::default()
        },
        solver: SpatialSolver::Ga,
        seed: 7,
        ..SpatialParams::default()
    }
}

/// The GA's generations the viewer shows are the GA's own reports: the first phase's are what
/// [`SpatialGaRun::report`] and [`SpatialGaRun::step`] give on the same problem, seed and
/// parameters, generation by generation; and the last generation's best set is the plan
/// [`plan_spatial`] returns (an independent run with the no-op recorder).
#[test]
fn the_viewers_generations_are_the_ga_runs_reports_and_end_at_the_plan() {
    let solid = load_solid(&duck_path()).unwrap();
    let params = ga_params();
    let a = analyse_spatial(&solid, &params, None, CancelFlag::default()).unwrap();
    let gens = &a.generations;
    assert!(gens.len() > 10, "the GA ran: {} generations", gens.len());
    // The same problem, built as plan_spatial builds it, and the first phase stepped by hand.
    let poly = Polytope::of_solid(&solid).unwrap().polytope;
    let pivots = sample_pivots(&poly, params.finger_radius, &params.pivots, params.seed);
    let problem = SpatialProblem::new(poly, params.finger_radius, pivots);
    let mut run = SpatialGaRun::new(
        &problem,
        params.min_fingers,
        Phase::MaxMargin,
        &params.ga,
        Rng::new(params.seed),
        None,
    );
    let same = |x: &GenerationReport, y: &GenerationReport| {
        x.index == y.index
            && x.generation == y.generation
            && x.fingers == y.fingers
            && x.phase == y.phase
            && x.best == y.best
            && x.population == y.population
            && x.best_margin.to_bits() == y.best_margin.to_bits()
    };
    assert!(same(&run.report(), &gens[0]), "generation 0");
    let first_phase = 1 + gens[1..].iter().take_while(|r| r.generation > 0).count();
    assert!(first_phase > 2);
    for (k, g) in gens.iter().enumerate().take(first_phase).skip(1) {
        assert!(same(&run.step(), g), "generation {k}");
    }
    // The last generation's best is the plan's set, and equals an independent plan_spatial's.
    let plan = plan_spatial(&solid, &params, &mut ()).unwrap();
    let r = plan
        .result
        .as_ref()
        .expect("the duck is caged at 60 pivots");
    let set: Vec<usize> = r.fingers.iter().map(|f| f.pivot).collect();
    assert_eq!(gens.last().unwrap().best, set);
    assert_eq!(
        a.plan.result.as_ref().unwrap().margin.to_bits(),
        r.margin.to_bits()
    );
    assert!(matches!(
        gens.last().unwrap().phase,
        Phase::MinScatter { .. }
    ));
}

const SIZE: [f32; 2] = [1360.0, 860.0];

fn viewer(stage: ViewStage) -> Harness<'static, ViewerApp> {
    std::env::set_var("WGPU_BACKEND", "gl");
    let settings = Settings {
        stage,
        params3d: ga_params(),
        ..Settings::default()
    };
    let mut app = ViewerApp::new(settings, None);
    app.session.show_timings = false;
    let mut h = Harness::builder()
        .with_size(egui::vec2(SIZE[0], SIZE[1]))
        .build_eframe(|_cc| app);
    h.run_steps(2);
    h
}

/// Runs frames until the background 3D plan has been installed.
fn wait_for_plan(h: &mut Harness<'static, ViewerApp>) {
    let start = std::time::Instant::now();
    while h.state().busy()
        || h.state()
            .space
            .as_ref()
            .is_some_and(|s| s.analysis.is_none())
    {
        assert!(
            start.elapsed().as_secs() < 300,
            "the 3D plan did not finish"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
        h.run_steps(1);
    }
    h.run_steps(2);
}

/// The 3D analysis on show (a 3D target is open and planned).
fn analysis<'h>(
    h: &'h Harness<'static, ViewerApp>,
) -> &'h caging_app::viewer::spatial::SpatialAnalysis {
    h.state()
        .space
        .as_ref()
        .expect("a 3D target")
        .analysis
        .as_ref()
        .expect("a 3D plan")
}

/// Selecting a 3D asset in the shape list plans it on the worker thread; the margin shown is
/// `plan_spatial`'s; first/next/last step the GA's generations (the label, the best margin and
/// the fingers drawn follow, the last is the plan); a face of the finger hull selected in the
/// list is drawn with its deepest common point.
#[test]
fn a_3d_asset_is_planned_stepped_and_its_faces_selected_in_the_viewer() {
    let mut h = viewer(ViewStage::Plan);
    h.get_by_label("3D targets (meshes)").click();
    h.run_steps(2);
    h.get_by_label("duck.obj").click();
    h.run_steps(1);
    assert!(h.state().space.is_some(), "a 3D target is open");
    wait_for_plan(&mut h);
    let solid = load_solid(&duck_path()).unwrap();
    let expected = plan_spatial(&solid, &ga_params(), &mut ()).unwrap();
    let r = expected.result.as_ref().unwrap();
    {
        let space = h.state().space.as_ref().unwrap();
        assert_eq!(space.source, ShapeSource::File(duck_path()));
        let shown = space
            .analysis
            .as_ref()
            .unwrap()
            .plan
            .result
            .as_ref()
            .unwrap();
        assert_eq!(shown.margin.to_bits(), r.margin.to_bits());
        assert_eq!(shown.fingers, r.fingers);
    }
    let u = &expected.object.units;
    h.get_by_label(&format!("certified margin b = {:.6} {u}", r.margin));
    if let Some(bp) = r.margin_pair {
        h.get_by_label_contains(&format!("b_pair = {bp:.6} {u}"));
    }
    // The search stage: the GA's generations, from the last (the plan's) back to the first.
    h.get_by_label("search").click();
    h.run_steps(2);
    let gens = analysis(&h).generations.clone();
    let last = gens.len() - 1;
    let check = |h: &mut Harness<'static, ViewerApp>, g: usize| {
        let space = h.state().space.as_ref().unwrap();
        assert_eq!(space.generation, g);
        let shown = space.shown().expect("a scene");
        let pivots = &space.analysis.as_ref().unwrap().plan.pivots;
        let fingers: Vec<Vec3> = gens[g].best.iter().map(|&i| pivots[i].position).collect();
        assert_eq!(
            shown.scene.fingers, fingers,
            "the view shows generation {g}'s best"
        );
        h.get_by_label_contains(&format!(
            "generation {g} of {last}: {} fingers",
            gens[g].fingers
        ));
        h.get_by_label_contains(&format!("best margin {:.6}", gens[g].best_margin));
    };
    check(&mut h, last);
    h.get_by_label("first").click();
    h.run_steps(2);
    check(&mut h, 0);
    h.get_by_label("next").click();
    h.run_steps(2);
    check(&mut h, 1);
    h.get_by_label("next").click();
    h.run_steps(2);
    check(&mut h, 2);
    h.get_by_label("prev").click();
    h.run_steps(2);
    check(&mut h, 1);
    h.get_by_label("last").click();
    h.run_steps(2);
    check(&mut h, last);
    let set: Vec<usize> = r.fingers.iter().map(|f| f.pivot).collect();
    assert_eq!(gens[last].best, set, "the last generation is the plan");
    // A face of the plan's finger hull, selected in the list.
    h.get_by_label("plan").click();
    h.run_steps(2);
    assert_eq!(h.state().space.as_ref().unwrap().view.selected, None);
    h.get_by_label_contains("face 1: fingers").click();
    h.run_steps(2);
    assert_eq!(h.state().space.as_ref().unwrap().view.selected, Some(1));
    let f = &r.faces[1];
    h.get_by_label_contains(&format!(
        "deepest common point c = ({:.5}, {:.5}, {:.5}), depth {:.6}",
        f.point.x, f.point.y, f.point.z, f.depth
    ));
    // Back to a planar shape: the 2D viewer again.
    h.get_by_label("polygon").click();
    h.run_steps(3);
    assert!(h.state().space.is_none());
}

/// A mesh with no volume, opened in the viewer: the status bar shows the planner's error naming
/// the file, no panic, and the current target stays.
#[test]
fn a_bad_mesh_shows_its_error_and_keeps_the_current_target() {
    let dir = crate::TempDir::new("badmesh");
    let flat = dir.join("flat.obj");
    std::fs::write(
        &flat,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n",
    )
    .unwrap();
    let truncated = dir.join("truncated.stl");
    std::fs::write(
        &truncated,
        b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0",
    )
    .unwrap();
    let mut h = viewer(ViewStage::Plan);
    h.state_mut()
        .queue(Command::Open(ShapeSource::Solid("box".into())));
    h.run_steps(1);
    wait_for_plan(&mut h);
    for (path, name) in [(&flat, "flat.obj"), (&truncated, "truncated.stl")] {
        h.state_mut()
            .queue(Command::Open(ShapeSource::File(path.clone())));
        h.run_steps(3);
        let status = h.state().status.clone().expect("a status");
        assert!(status.error, "{status:?}");
        assert!(status.text.contains(name), "{}", status.text);
        h.get_by_label_contains(&format!("could not open {name}"));
        let space = h.state().space.as_ref().expect("the box stays");
        assert_eq!(space.source, ShapeSource::Solid("box".into()));
        assert!(space.analysis.is_some());
    }
}

/// A 3D plan runs off the UI thread and Esc cancels it: the planner's spatial GA stops (its
/// thread returns), the status says so and the previous plan stays.
#[test]
fn a_3d_plan_runs_in_the_background_and_esc_cancels_it() {
    let mut h = viewer(ViewStage::Search);
    h.state_mut()
        .queue(Command::Open(ShapeSource::Solid("box".into())));
    h.run_steps(1);
    wait_for_plan(&mut h);
    let before = analysis(&h).plan.clone();
    // A GA that never stops by itself: only Esc can end it.
    let params = &mut h.state_mut().settings.params3d;
    params.ga.generations = 1_000_000_000;
    params.ga.stagnation = 1_000_000_000;
    h.key_press(egui::Key::R);
    h.run_steps(3);
    assert!(h.state().busy(), "the 3D plan runs off the UI thread");
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
    assert!(!h.state().busy());
    h.get_by_label_contains("planning cancelled");
    let space = h.state().space.as_ref().unwrap();
    assert_eq!(
        space.analysis.as_ref().unwrap().plan,
        before,
        "the previous plan stays"
    );
    crate::wait_for_cancelled_plan(h.state());
}

/// A 3D target's exports: the plan JSON (`caging.plan3d/1`, the margin shown) and the 3D
/// recording (read back with Rerun's reader).
#[test]
fn a_3d_plan_exports_its_json_and_recording() {
    let dir = crate::TempDir::new("export3d");
    let mut h = viewer(ViewStage::Plan);
    // The 3D defaults (200 pivots): the box is caged.
    h.state_mut().settings.params3d = SpatialParams::default();
    h.state_mut()
        .queue(Command::Open(ShapeSource::Solid("box".into())));
    h.run_steps(1);
    wait_for_plan(&mut h);
    let margin = analysis(&h).plan.result.as_ref().unwrap().margin;
    let (json, rrd) = (dir.join("box.plan3d.json"), dir.join("box.rrd"));
    h.state_mut().queue(Command::Export(
        caging_app::viewer::export::ExportKind::PlanJson,
        json.clone(),
    ));
    h.state_mut().queue(Command::Export(
        caging_app::viewer::export::ExportKind::Recording,
        rrd.clone(),
    ));
    h.run_steps(2);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["schema"], "caging.plan3d/1");
    assert_eq!(v["result"]["margin"].as_f64(), Some(margin));
    let rec = crate::rrd::Recording::read(&rrd).expect("a recording");
    assert!(
        rec.entities().contains("world/object"),
        "{:?}",
        rec.entities()
    );
    assert!(rec.entities().contains("world/fingers"));
    assert_eq!(
        dir.files(),
        ["box.plan3d.json", "box.rrd"],
        "no temporary files"
    );
}
