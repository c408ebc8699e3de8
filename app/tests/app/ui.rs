//! Headless UI tests of the visual debugger (issue 6) with egui_kittest: the default shape's
//! plan margin is shown, the stepper walks every stage, dragging a finger changes the margin,
//! a bad file shows its error and keeps the last good shape, exports can be read back, and
//! snapshot images of the main views stay the same.
//!
//! Rendering uses wgpu's GL backend (Mesa llvmpipe through EGL), so no GPU or display is needed.

use caging_app::viewer::panels::Command;
use caging_app::viewer::state::Settings;
use caging_app::viewer::teaching::FingerSource;
use caging_app::viewer::{export::ExportKind, ViewStage, ViewerApp};
use caging_planner::input::builtin;
use caging_planner::plan::{plan, PlanParams};
use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;

const SIZE: [f32; 2] = [1360.0, 860.0];

static GL: std::sync::Once = std::sync::Once::new();

fn harness(stage: ViewStage, wgpu: bool) -> Harness<'static, ViewerApp> {
    // Every test here renders with wgpu's GL backend (llvmpipe through EGL on CI).
    GL.call_once(|| std::env::set_var("WGPU_BACKEND", "gl"));
    let settings = Settings {
        stage,
        ..Settings::default()
    };
    let mut app = ViewerApp::new(settings, None);
    app.session.show_timings = false;
    let builder = Harness::builder().with_size(egui::vec2(SIZE[0], SIZE[1]));
    let builder = if wgpu { builder.wgpu() } else { builder };
    let mut h = builder.build_eframe(|_cc| app);
    h.run_steps(3);
    h
}

fn expected_margin() -> f64 {
    plan(&builtin::polygon(), &PlanParams::default())
        .unwrap()
        .plan()
        .unwrap()
        .margin
}

#[test]
fn default_shape_shows_the_plan_margin() {
    let h = harness(ViewStage::Plan, false);
    let m = expected_margin();
    h.get_by_label_contains(&format!("plan margin b = {m:.6} m"));
    assert_eq!(h.state().session.shape.name(), "polygon");
}

#[test]
fn stepper_visits_every_stage() {
    let mut h = harness(ViewStage::Boundary, false);
    for (i, stage) in ViewStage::ALL.iter().enumerate() {
        if i > 0 {
            h.key_press(egui::Key::ArrowRight);
            h.run_steps(2);
        }
        assert_eq!(h.state().settings.stage, *stage);
        h.get_by_label(&format!("Stage: {}", stage.name()));
    }
    h.get_by_label("< back").click();
    h.run_steps(2);
    assert_eq!(h.state().settings.stage, ViewStage::Verify);
    h.get_by_label("boundary").click();
    h.run_steps(2);
    assert_eq!(h.state().settings.stage, ViewStage::Boundary);
}

#[test]
fn dragging_a_finger_changes_the_margin() {
    let mut h = harness(ViewStage::Plan, false);
    let before = h
        .state()
        .session
        .fingers
        .as_ref()
        .unwrap()
        .geometry
        .evaluation
        .margin
        .unwrap();
    let start = h
        .state()
        .canvas
        .finger_screen_pos(&h.state().session, 0)
        .expect("finger 0 drawn");
    h.hover_at(start);
    h.drag_at(start);
    h.run_steps(1);
    for step in 1..=10 {
        h.hover_at(start + egui::vec2(4.0 * step as f32, 3.0 * step as f32));
        h.run_steps(1);
    }
    let end = start + egui::vec2(40.0, 30.0);
    h.drop_at(end);
    h.run_steps(2);
    let f = h.state().session.fingers.as_ref().unwrap();
    assert_eq!(f.source, FingerSource::Dragged);
    let after = f.geometry.evaluation.margin;
    assert_ne!(
        after,
        Some(before),
        "the margin must change when a finger moves"
    );
    match after {
        Some(m) => drop(h.get_by_label_contains(&format!("shown margin b = {m:.6} m"))),
        None => drop(h.get_by_label_contains("shown margin: none (no closure)")),
    }
    h.get_by_label_contains(&format!("plan margin b = {before:.6} m"));
}

/// The verify stage runs the certified SE(2) verifier off the UI thread on the shown fingers; its
/// verdict is the planner's for the same plan (computed here independently through
/// `report::verify_plan`), every verdict sentence names its model, and the θ slider shows
/// the chosen slice.
#[test]
fn verify_stage_certifies_in_the_background_and_names_its_model() {
    let mut h = harness(ViewStage::Verify, false);
    let start = std::time::Instant::now();
    while h.state().busy() || h.state().session.verify.is_none() {
        assert!(
            start.elapsed().as_secs() < 300,
            "verification did not finish"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
        h.step();
    }
    h.run_steps(2);
    let run = h
        .state()
        .session
        .verify
        .clone()
        .expect("a verification")
        .expect("the verifier ran");
    let report = plan(&builtin::polygon(), &PlanParams::default()).unwrap();
    let expected = caging_planner::report::verify_plan(
        &report,
        &caging_planner::verify::VerifyParams::default(),
        &mut (),
    )
    .unwrap()
    .expect("the default shape has a plan");
    assert_eq!(run.json.verdict, expected.json.verdict);
    assert_eq!(run.json.d_star, expected.json.d_star);
    assert_eq!(run.json.escape_path, expected.json.escape_path);
    let sentence = run.sentence("m");
    assert!(sentence.contains("certified SE(2)") || sentence.contains("(SE(2))"));
    h.get_by_label_contains(&sentence);
    h.get_by_label_contains("d* (certified SE(2)) =");
    h.get_by_label_contains("d_t (translational) =");
    // The teaching verdict names its model too.
    h.get_by_label_contains("(translational model, on the convex hull)");
    assert_eq!(run.slices.len(), run.json.slices.min(360));
    h.state_mut().queue(Command::SetVerifySlice(90));
    h.run_steps(2);
    assert_eq!(h.state().session.verify_slice, 90);
    let theta = run.slices[90].theta.to_degrees();
    h.get_by_label_contains(&format!("θ = {theta:.2}°"));
    assert!((theta - 90.0 * 360.0 / run.slices.len() as f64).abs() < 1e-9);
}

#[test]
fn replay_runs_off_the_ui_thread_and_shows_its_verdict() {
    let mut h = harness(ViewStage::Replay, false);
    h.get_by_label("Run replay").click();
    h.run_steps(2);
    let start = std::time::Instant::now();
    while h.state().busy() {
        assert!(start.elapsed().as_secs() < 300, "replay did not finish");
        std::thread::sleep(std::time::Duration::from_millis(20));
        h.step();
    }
    h.run_steps(2);
    let run = h
        .state()
        .session
        .replay
        .clone()
        .expect("a replay")
        .expect("the replay ran");
    h.get_by_label_contains(&format!("verdict: {}", run.result.outcome.name()));
    // Scrub to the middle: the shown time follows.
    let mid = run.result.frames[run.result.frames.len() / 2].time;
    h.state_mut().queue(Command::ScrubReplay(mid));
    h.run_steps(2);
    assert_eq!(h.state().session.replay_time, mid);
}

#[test]
fn ga_generations_drive_the_slider_and_the_plot() {
    let mut settings = Settings {
        stage: ViewStage::Search,
        ..Settings::default()
    };
    settings.params.solver = caging_planner::search::SolverKind::Ga;
    let app = ViewerApp::new(settings, None);
    let n = app.session.analysis.as_ref().unwrap().generations.len();
    assert!(n > 1, "the GA reported its generations");
    let mut h = Harness::builder()
        .with_size(egui::vec2(SIZE[0], SIZE[1]))
        .build_eframe(|_cc| app);
    h.run_steps(3);
    h.get_by_label("GA generations");
    h.state_mut().queue(Command::SetGeneration(0));
    h.run_steps(2);
    assert_eq!(h.state().session.generation, 0);
    let g0 = &h.state().session.analysis.as_ref().unwrap().generations[0];
    h.get_by_label_contains(&format!("best margin {:.6}", g0.best_margin));
    // next / last / prev / first step through them.
    h.get_by_label("next").click();
    h.run_steps(2);
    assert_eq!(h.state().session.generation, 1);
    h.get_by_label("last").click();
    h.run_steps(2);
    assert_eq!(h.state().session.generation, n - 1);
    h.get_by_label("prev").click();
    h.run_steps(2);
    assert_eq!(h.state().session.generation, n - 2);
    h.get_by_label("first").click();
    h.run_steps(2);
    assert_eq!(h.state().session.generation, 0);
    // Playing advances the generation.
    h.state_mut().queue(Command::TogglePlay);
    h.run_steps(30);
    assert!(h.state().session.generation > 0);
}

#[test]
fn a_ga_replan_runs_in_the_background_and_can_be_cancelled() {
    let mut h = harness(ViewStage::Search, false);
    let before = h.state().session.analysis.as_ref().unwrap().report.solver;
    // A GA that never stops by itself (a billion generations, no stagnation stop): only Esc
    // can end it.
    let params = &mut h.state_mut().settings.params;
    params.solver = caging_planner::search::SolverKind::Ga;
    params.ga.generations = 1_000_000_000;
    params.ga.stagnation = 1_000_000_000;
    h.key_press(egui::Key::R);
    h.run_steps(3);
    assert!(h.state().busy(), "the GA plans off the UI thread");
    assert_eq!(h.state().cancelled_plan_stopped(), None);
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
    assert!(!h.state().busy());
    h.get_by_label_contains("planning cancelled");
    assert_eq!(
        h.state().session.analysis.as_ref().unwrap().report.solver,
        before,
        "the previous plan stays"
    );
    // Esc stopped the planner itself: the endless search's thread returns.
    crate::wait_for_cancelled_plan(h.state());
    // Re-plan with the default GA and wait: the GA's generations arrive.
    h.state_mut().settings.params.ga = Default::default();
    h.key_press(egui::Key::R);
    h.run_steps(1);
    let start = std::time::Instant::now();
    while h.state().busy() {
        assert!(start.elapsed().as_secs() < 300, "the GA did not finish");
        std::thread::sleep(std::time::Duration::from_millis(20));
        h.step();
    }
    let a = h.state().session.analysis.as_ref().unwrap();
    assert_eq!(a.report.solver, caging_planner::search::SolverKind::Ga);
    assert!(!a.generations.is_empty());
}

#[test]
fn clicking_a_candidate_row_shows_that_set() {
    let mut h = harness(ViewStage::Search, false);
    let rows = h
        .state()
        .session
        .analysis
        .as_ref()
        .unwrap()
        .candidates
        .clone()
        .unwrap();
    assert!(rows.len() > 3);
    h.get_by_label(&format!("{:?}", rows[2].fingers)).click();
    h.run_steps(2);
    let f = h.state().session.fingers.as_ref().unwrap();
    assert_eq!(f.source, FingerSource::Candidate(2));
    assert_eq!(h.state().settings.stage, ViewStage::Plan);
    let m = f.geometry.evaluation.margin.unwrap();
    assert!(
        (m - rows[2].margin).abs() < 1e-12,
        "the planner's margin of the shown set"
    );
    h.get_by_label_contains(&format!("shown margin b = {m:.6} m"));
}

#[test]
fn the_file_dialog_opens_a_typed_path() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/shapes/rectangle.json");
    assert!(
        path.exists(),
        "{}: the asset is in the repository",
        path.display()
    );
    let mut h = harness(ViewStage::Plan, false);
    h.get_by_label("Open file…").click();
    h.run_steps(4); // a new window is laid out invisibly on its first frame
    h.get_by_role_and_label(egui::accesskit::Role::TextInput, "path")
        .focus();
    h.run_steps(1);
    h.get_by_role_and_label(egui::accesskit::Role::TextInput, "path")
        .type_text(path.to_str().unwrap());
    h.run_steps(1);
    h.get_by_label("Open").click();
    h.run_steps(3);
    assert_eq!(
        h.state().session.source,
        caging_app::viewer::ShapeSource::File(path.clone())
    );
    assert!(h.state().session.analysis.is_some());
    h.get_by_label_contains("opened rectangle.json");
}

/// A file dropped on the window, as the native integration reports it.
#[derive(Debug)]
struct DroppedPath(std::path::PathBuf);

impl egui::DroppedFile for DroppedPath {
    fn path(&self) -> &std::path::Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

#[test]
fn a_bad_file_shows_its_error_and_keeps_the_shape() {
    let dir = std::env::temp_dir().join(format!("caging-ui-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("broken.json");
    std::fs::write(&bad, "{\"name\": \"x\", \"outer\": [[0, 0], [1, 0]]").unwrap();
    let mut h = harness(ViewStage::Plan, false);
    h.input_mut()
        .dropped_files
        .push(std::sync::Arc::new(DroppedPath(bad.clone())));
    h.run_steps(3);
    h.get_by_label_contains("could not open broken.json");
    assert_eq!(
        h.state().session.shape.name(),
        "polygon",
        "the last good shape stays"
    );
    assert!(h.state().session.analysis.is_some());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn plan_json_export_reads_back() {
    let dir = std::env::temp_dir().join(format!("caging-ui-json-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("polygon.plan.json");
    let mut h = harness(ViewStage::Plan, false);
    h.state_mut()
        .queue(Command::Export(ExportKind::PlanJson, path.clone()));
    h.run_steps(2);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(v["schema"], "caging.plan/1");
    // serde_json's default float parsing may differ from the written value in the last bit.
    let m = v["result"]["margin"].as_f64().unwrap();
    assert!(
        (m - expected_margin()).abs() <= 1e-15 * m.abs(),
        "{m} vs {}",
        expected_margin()
    );
    h.get_by_label_contains("wrote");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn recording_export_reads_back() {
    let dir = std::env::temp_dir().join(format!("caging-ui-rrd-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("polygon.rrd");
    let mut h = harness(ViewStage::Plan, false);
    h.state_mut()
        .queue(Command::Export(ExportKind::Recording, path.clone()));
    h.run_steps(2);
    let status = h.state().status.clone().unwrap();
    assert!(!status.error, "{}", status.text);
    assert!(std::fs::metadata(&path).unwrap().len() > 0);
    let entities = recorded_entities(&path);
    for e in [
        "shape/outline",
        "pivots",
        "cspace/difference_body",
        "plan/fingers",
        "plan/summary",
    ] {
        assert!(entities.contains(e), "{e} missing from {entities:?}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn canvas_png_export_writes_the_canvas() {
    let dir = std::env::temp_dir().join(format!("caging-ui-png-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("polygon.png");
    let mut h = harness(ViewStage::Plan, true);
    h.state_mut()
        .queue(Command::Export(ExportKind::CanvasPng, path.clone()));
    h.run_steps(4);
    let (rect, _) = h.state().canvas.last.unwrap();
    let img = image::open(&path).expect("the canvas PNG").to_rgba8();
    // The capture has the canvas size of its frame; the status line shown afterwards takes a
    // few pixels of height.
    assert_eq!(img.width(), rect.width().round() as u32);
    assert!(
        (img.height() as f32 - rect.height()).abs() <= 12.0,
        "{} vs {}",
        img.height(),
        rect.height()
    );
    h.get_by_label_contains("wrote");
    std::fs::remove_dir_all(&dir).ok();
}

/// Entity paths (without the leading `/`) of the recording store in an `.rrd` file, read with
/// Rerun's own reader.
fn recorded_entities(path: &std::path::Path) -> std::collections::BTreeSet<String> {
    use rerun::dataframe::external::re_query::StorageEngineLike as _;
    use rerun::dataframe::{ChunkStoreConfig, QueryEngine};
    let engines = QueryEngine::from_rrd_filepath(&ChunkStoreConfig::ALL_DISABLED, path).unwrap();
    let mut out = std::collections::BTreeSet::new();
    for (id, engine) in &engines {
        if id.kind() == rerun::StoreKind::Recording {
            engine.engine.with(|store, _| {
                for chunk in store.iter_physical_chunks() {
                    out.insert(
                        chunk
                            .entity_path()
                            .to_string()
                            .trim_start_matches('/')
                            .to_string(),
                    );
                }
            });
        }
    }
    out
}

fn snapshot(stage: ViewStage) {
    let mut h = harness(stage, true);
    h.snapshot(format!("viewer_{}", stage.name()));
}

#[test]
fn snapshot_boundary() {
    snapshot(ViewStage::Boundary);
}

#[test]
fn snapshot_cspace() {
    snapshot(ViewStage::Cspace);
}

#[test]
fn snapshot_search() {
    snapshot(ViewStage::Search);
}

#[test]
fn snapshot_plan() {
    snapshot(ViewStage::Plan);
}

#[test]
fn snapshot_verify() {
    let mut h = harness(ViewStage::Verify, true);
    let start = std::time::Instant::now();
    while h.state().busy() || h.state().session.verify.is_none() {
        assert!(
            start.elapsed().as_secs() < 300,
            "verification did not finish"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
        h.step();
    }
    h.run_steps(3);
    h.snapshot("viewer_verify");
}

/// The research stage (issue 10): a concave target's search over pocket candidates, from the
/// planner's own trace. It opens on the chosen combination, names its fate, and stepping
/// shows the combination before it, whose fate is the trace's.
#[test]
fn the_research_stage_steps_through_the_planners_combinations() {
    use caging_app::viewer::session::ShapeSource;
    use caging_planner::concave::Fate;
    GL.call_once(|| std::env::set_var("WGPU_BACKEND", "gl"));
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/concave/dejavu_U.json");
    let settings = Settings {
        stage: ViewStage::Research,
        ..Settings::default()
    };
    let mut app = ViewerApp::new(settings, Some(ShapeSource::File(path)));
    app.session.show_timings = false;
    let mut h = Harness::builder()
        .with_size(egui::vec2(SIZE[0], SIZE[1]))
        .build_eframe(|_cc| app);
    h.run_steps(3);
    let (t0, before) = {
        let s = &h.state().session;
        let c = s
            .analysis
            .as_ref()
            .unwrap()
            .report
            .concave
            .as_ref()
            .unwrap();
        let (_, res) = &c.researches[s.research];
        assert!(res.certified, "opens on the certified re-search");
        assert!(matches!(res.trials[s.trial].fate, Fate::Chosen { .. }));
        (s.trial, s.trial.checked_sub(1).map(|i| res.trials[i].fate))
    };
    h.get_by_label_contains(&format!("combination {t0}: certified caged, chosen"));
    if let Some(before) = before {
        h.get_by_label("<").click();
        h.run_steps(2);
        assert_eq!(h.state().session.trial, t0 - 1);
        h.get_by_label_contains(&format!(
            "combination {}: {}",
            t0 - 1,
            caging_app::viewer::concave::fate_text(&before)
        ));
    }
}
