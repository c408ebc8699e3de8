//! The eframe app: owns the persisted [`Settings`], the runtime [`Session`] and handles (job,
//! dialogs), draws the panels and applies their [`Command`]s after the frame.

use super::analysis::{analyse, analyse_cancellable, is_quick, Analysis};
use super::canvas::CanvasView;
use super::export::{self, ExportKind};
use super::file_dialog::FileDialog;
use super::inspector::{inspector, TableSort};
use super::panels::{self, Command};
use super::replay::{self, ReplayRun};
use super::session::{Session, ShapeSource};
use super::spatial::{self, Space, SpatialAnalysis};
use super::state::Settings;
use super::stepper::ViewStage;
use super::teaching::Fingers;
use super::verify::{self as verifier, VerifyRun, VerifyTask};
use super::worker::Job;
use super::STORAGE_KEY;
use caging_planner::input::builtin;
use std::path::PathBuf;
use std::sync::mpsc;

/// A message in the status bar.
#[derive(Clone, Debug, PartialEq)]
pub struct Status {
    /// Text.
    pub text: String,
    /// Whether it reports an error.
    pub error: bool,
}

/// The outcome of an export finished off the frame (the canvas PNG).
type ExportResult = Result<PathBuf, String>;

/// The viewer.
pub struct ViewerApp {
    /// Persisted settings.
    pub settings: Settings,
    /// Runtime data.
    pub session: Session,
    /// Canvas pan/zoom/drag.
    pub canvas: CanvasView,
    /// Last status message.
    pub status: Option<Status>,
    job: Option<(u64, Job<Result<Analysis, String>>)>,
    replay_job: Option<(u64, Job<Result<ReplayRun, String>>)>,
    /// Whether the last cancelled planning job's thread has returned (its planner stopped).
    cancelled_plan: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
    replay_playing: bool,
    verify_job: Option<(u64, Job<Result<VerifyRun, String>>)>,
    verify_playing: bool,
    verify_stale: bool,
    serial: u64,
    dirty: bool,
    playing: bool,
    play_clock: f32,
    sort: TableSort,
    dialog: FileDialog,
    export_folder: String,
    pending: Vec<Command>,
    screenshots: (mpsc::Sender<ExportResult>, mpsc::Receiver<ExportResult>),
    rerun: Option<PathBuf>,
    /// The open depth frame, when the shape is a depth frame's target.
    pub depth: Option<super::depth::DepthView>,
    /// The open 3D target, when the shape is a mesh or a built-in solid (the planar session
    /// then waits, hidden).
    pub space: Option<Space>,
    job3d: Option<(u64, Job<Result<SpatialAnalysis, String>>)>,
}

impl ViewerApp {
    /// A viewer with `settings` on `source` (the settings' shape when `None`). A shape that fails
    /// to load leaves the built-in polygon loaded and the error in the status bar.
    pub fn new(settings: Settings, source: Option<ShapeSource>) -> Self {
        Self::build(settings, source, None)
    }

    /// As [`Self::new`]; with `ctx`, a slow first plan (GA, many pivots) runs in the background.
    fn build(settings: Settings, source: Option<ShapeSource>, ctx: Option<&egui::Context>) -> Self {
        let source = source.unwrap_or_else(|| settings.shape.clone());
        let polygon = || Session::new(ShapeSource::Builtin("polygon".into()), builtin::polygon());
        let could_not = |e: String| Status {
            text: format!("could not open {}: {e}", source.label()),
            error: true,
        };
        let mut space = None;
        let (session, status) = if source.is_spatial() {
            match source.load_solid() {
                Ok(solid) => {
                    space = Some(Space::new(source.clone(), solid));
                    (polygon(), None)
                }
                Err(e) => (polygon(), Some(could_not(e))),
            }
        } else {
            match source.load() {
                Ok(shape) => (Session::new(source.clone(), shape), None),
                Err(e) => (polygon(), Some(could_not(e))),
            }
        };
        let mut app = Self {
            settings,
            session,
            canvas: CanvasView::default(),
            status,
            job: None,
            replay_job: None,
            cancelled_plan: None,
            replay_playing: false,
            verify_job: None,
            verify_playing: false,
            verify_stale: false,
            serial: 0,
            dirty: false,
            playing: false,
            play_clock: 0.0,
            sort: TableSort::default(),
            dialog: FileDialog::default(),
            export_folder: ".".into(),
            pending: Vec::new(),
            screenshots: mpsc::channel(),
            rerun: export::rerun_on_path(),
            depth: None,
            space,
            job3d: None,
        };
        app.depth = app.open_depth(&app.session.source.clone());
        app.settings.shape = app.current_source();
        app.replan(ctx);
        app
    }

    /// The source shown: the 3D target's when one is open, else the planar session's.
    pub fn current_source(&self) -> ShapeSource {
        match &self.space {
            Some(s) => s.source.clone(),
            None => self.session.source.clone(),
        }
    }

    /// The app eframe creates: settings from storage, `path` (a file or built-in name) and
    /// `params` and `params3d` (the command line's) if given.
    pub fn from_creation_context(
        cc: &eframe::CreationContext<'_>,
        path: Option<PathBuf>,
        params: Option<caging_planner::plan::PlanParams>,
        params3d: Option<caging_planner::spatial::etplanning::SpatialParams>,
    ) -> Self {
        let mut settings: Settings = cc
            .storage
            .and_then(|s| eframe::get_value(s, STORAGE_KEY))
            .unwrap_or_default();
        if let Some(p) = params {
            settings.params = p;
        }
        if let Some(p) = params3d {
            settings.params3d = p;
        }
        Self::build(
            settings,
            path.map(|p| ShapeSource::from_arg(&p)),
            Some(&cc.egui_ctx),
        )
    }

    /// Queues a command (as a panel would); it is applied at the end of the next frame.
    pub fn queue(&mut self, c: Command) {
        self.pending.push(c);
    }

    /// Whether a background job is running.
    pub fn busy(&self) -> bool {
        self.job.is_some()
            || self.replay_job.is_some()
            || self.verify_job.is_some()
            || self.job3d.is_some()
    }

    /// What the verify stage checks: the shown fingers (the plan's, a candidate's or dragged).
    fn verify_task(&self) -> Option<VerifyTask> {
        let a = self.session.analysis.as_ref()?;
        let f = self.session.fingers.as_ref()?;
        Some(VerifyTask {
            shape: self.session.shape.clone(),
            fingers: f.list.iter().map(|x| x.position).collect(),
            normals: f.list.iter().map(|x| x.normal).collect(),
            finger_radius: a.report.params.finger_radius,
            b: f.geometry.evaluation.margin,
        })
    }

    /// Verifies the shown fingers: in the background with `ctx`, else on this thread. A newer
    /// request replaces a running one (its result is dropped).
    fn run_verify(&mut self, ctx: Option<&egui::Context>) {
        self.verify_stale = false;
        self.verify_playing = false;
        self.session.verify_progress = 0.0;
        let Some(task) = self.verify_task() else {
            self.session.verify = None;
            return;
        };
        if let Some((_, job)) = self.verify_job.take() {
            job.cancel();
        }
        match ctx {
            Some(ctx) => {
                let job = Job::spawn("verifying (SE(2))", 0, ctx, move |_tick, _cancel| {
                    verifier::run(&task)
                });
                self.verify_job = Some((self.serial, job));
            }
            None => self.session.verify = Some(verifier::run(&task)),
        }
    }

    /// Starts a verification when the verify stage shows none (or the fingers moved and the
    /// drag ended: the debounce of teaching mode).
    fn maybe_verify(&mut self, ctx: Option<&egui::Context>) {
        if self.settings.stage != ViewStage::Verify || self.canvas.dragging.is_some() {
            return;
        }
        let idle = self.verify_job.is_none();
        if (self.session.verify.is_none() && idle) || self.verify_stale {
            self.run_verify(ctx);
        }
    }

    fn advance_verify(&mut self, ctx: &egui::Context) {
        if !self.verify_playing {
            return;
        }
        self.session.verify_progress += f64::from(ctx.input(|i| i.stable_dt)) * 0.25;
        if self.session.verify_progress >= 1.0 {
            self.session.verify_progress = 1.0;
            self.verify_playing = false;
        }
        ctx.request_repaint();
    }

    /// Whether the thread of the last cancelled planning job has returned (`None`: nothing
    /// was cancelled). Cancelling sets the job's [`caging_planner::search::CancelFlag`], so the
    /// planner stops instead of running to its end.
    pub fn cancelled_plan_stopped(&self) -> Option<bool> {
        self.cancelled_plan
            .as_ref()
            .map(|f| f.load(std::sync::atomic::Ordering::Acquire))
    }

    /// Plans the 3D target: as a background job with `ctx` (a GA at 200 pivots takes a second
    /// or more), else on this thread. A newer request cancels a running one.
    fn replan3d(&mut self, ctx: Option<&egui::Context>) {
        self.dirty = false;
        self.serial += 1;
        if let Some((_, job)) = self.job3d.take() {
            job.cancel();
            self.cancelled_plan = Some(job.finished());
        }
        let Some(space) = self.space.as_mut() else {
            return;
        };
        let params = self.settings.params3d.clone();
        match ctx {
            Some(ctx) => {
                let solid = space.solid.clone();
                let total = params.ga.generations
                    * 2
                    * (params.max_fingers + 1 - params.min_fingers.min(params.max_fingers));
                let job = Job::spawn("planning (3D)", total, ctx, move |tick, cancel| {
                    spatial::analyse_spatial(&solid, &params, Some(tick), cancel)
                });
                self.job3d = Some((self.serial, job));
            }
            None => {
                let result = spatial::analyse_spatial(
                    &space.solid,
                    &params,
                    None,
                    caging_planner::search::CancelFlag::default(),
                );
                space.install(result);
            }
        }
    }

    /// Plans the session's shape: on the UI thread when quick, else as a background job.
    fn replan(&mut self, ctx: Option<&egui::Context>) {
        if self.space.is_some() {
            return self.replan3d(ctx);
        }
        self.dirty = false;
        self.serial += 1;
        let params = self.settings.params.clone();
        if let Some((_, job)) = self.job.take() {
            job.cancel();
            self.cancelled_plan = Some(job.finished());
        }
        match ctx {
            Some(ctx) if !is_quick(&params) => {
                let shape = self.session.shape.clone();
                let total = params.ga.generations
                    * 2
                    * (params.max_fingers + 1 - params.min_fingers.min(params.max_fingers));
                let job = Job::spawn("planning", total, ctx, move |tick, cancel| {
                    analyse_cancellable(&shape, &params, Some(tick), cancel)
                });
                self.job = Some((self.serial, job));
            }
            _ => {
                let result = analyse(&self.session.shape, &params, None);
                self.session.install(result);
            }
        }
    }

    fn poll_job(&mut self) {
        if let Some((serial, job)) = &self.job3d {
            if let Some(result) = job.poll() {
                if let (true, Some(space)) = (*serial == self.serial, self.space.as_mut()) {
                    if let Err(e) = &result {
                        self.status = Some(Status {
                            text: format!("could not plan {}: {e}", space.source.label()),
                            error: true,
                        });
                    }
                    space.install(result);
                }
                self.job3d = None;
            }
        }
        if let Some((serial, job)) = &self.job {
            if let Some(result) = job.poll() {
                if *serial == self.serial {
                    self.session.install(result);
                }
                self.job = None;
            }
        }
        if let Some((serial, job)) = &self.replay_job {
            if let Some(result) = job.poll() {
                if *serial == self.serial {
                    self.session.replay_time = 0.0;
                    self.replay_playing = result.is_ok();
                    self.session.replay = Some(result);
                }
                self.replay_job = None;
            }
        }
        if let Some((serial, job)) = &self.verify_job {
            if let Some(result) = job.poll() {
                if *serial == self.serial {
                    let escapes = matches!(&result, Ok(r) if r.json.escape_path.is_some());
                    self.session.verify = Some(result);
                    self.session.verify_slice = 0;
                    self.session.verify_progress = 0.0;
                    self.verify_playing = escapes;
                }
                self.verify_job = None;
            }
        }
    }

    fn run_replay(&mut self, ctx: Option<&egui::Context>) {
        let (shape, params, controls) = (
            self.session.shape.clone(),
            self.settings.params.clone(),
            self.settings.replay.clone(),
        );
        self.session.replay = None;
        self.replay_playing = false;
        match ctx {
            Some(ctx) => {
                let job = Job::spawn("replaying", 0, ctx, move |_tick, _cancel| {
                    replay::run(&shape, &params, &controls)
                });
                self.replay_job = Some((self.serial, job));
            }
            None => self.session.replay = Some(replay::run(&shape, &params, &controls)),
        }
    }

    fn advance_replay(&mut self, ctx: &egui::Context) {
        if !self.replay_playing {
            return;
        }
        let Some(Ok(run)) = &self.session.replay else {
            return self.replay_playing = false;
        };
        let end = run.result.frames.last().map_or(0.0, |f| f.time);
        self.session.replay_time +=
            f64::from(ctx.input(|i| i.stable_dt) * self.settings.replay.speed);
        if self.session.replay_time >= end {
            self.session.replay_time = end;
            self.replay_playing = false;
        }
        ctx.request_repaint();
    }

    /// The depth view of `source` when it is a depth frame.
    fn open_depth(&self, source: &ShapeSource) -> Option<super::depth::DepthView> {
        match source {
            ShapeSource::File(p) if super::depth::is_depth_file(p) => {
                super::depth::DepthView::open(p, None).ok()
            }
            _ => None,
        }
    }

    /// Makes object `id` of the open depth frame the target and plans its footprint.
    fn pick_depth_object(&mut self, id: usize, ctx: Option<&egui::Context>) {
        let Some(view) = self.depth.as_mut() else {
            return;
        };
        match view.retarget(id) {
            Ok(()) => {
                let shape = view.shape();
                self.set_shape(self.session.source.clone(), shape, ctx);
                self.info(format!("target: object {id}"));
            }
            Err(e) => self.error(e),
        }
    }

    fn open(&mut self, source: ShapeSource, ctx: Option<&egui::Context>) {
        if source.is_spatial() {
            match source.load_solid() {
                Ok(solid) => {
                    self.depth = None;
                    if let Some((_, job)) = self.job.take() {
                        job.cancel();
                    }
                    self.note_opened(&source);
                    let camera = self.space.as_ref().map(|s| s.view.camera);
                    let mut space = Space::new(source, solid);
                    if let Some(c) = camera {
                        space.view.camera = c;
                    }
                    self.space = Some(space);
                    self.replan3d(ctx);
                }
                Err(e) => self.error(format!("could not open {}: {e}", source.label())),
            }
            return;
        }
        if let ShapeSource::File(p) = &source {
            if super::depth::is_depth_file(p) {
                match super::depth::DepthView::open(p, None) {
                    Ok(view) => {
                        let shape = view.shape();
                        self.depth = Some(view);
                        self.set_shape(source, shape, ctx);
                    }
                    Err(e) => self.error(format!("could not open {}: {e}", source.label())),
                }
                return;
            }
        }
        match source.load() {
            Ok(shape) => {
                self.depth = None;
                self.set_shape(source, shape, ctx);
            }
            Err(e) => self.error(format!("could not open {}: {e}", source.label())),
        }
    }

    /// The status line, the remembered shape and its folder, for a 2D or 3D target just opened.
    fn note_opened(&mut self, source: &ShapeSource) {
        self.status = Some(Status {
            text: format!("opened {}", source.label()),
            error: false,
        });
        self.settings.shape = source.clone();
        if let ShapeSource::File(p) = source {
            self.settings.last_folder = p.parent().map(PathBuf::from);
        }
    }

    fn set_shape(
        &mut self,
        source: ShapeSource,
        shape: caging_planner::input::Shape,
        ctx: Option<&egui::Context>,
    ) {
        self.note_opened(&source);
        if let Some((_, job)) = self.job3d.take() {
            job.cancel();
        }
        self.space = None;
        let show_timings = self.session.show_timings;
        self.session = Session::new(source, shape);
        self.session.show_timings = show_timings;
        self.canvas.refit();
        self.replan(ctx);
    }

    fn error(&mut self, text: String) {
        self.status = Some(Status { text, error: true });
    }

    fn info(&mut self, text: String) {
        self.status = Some(Status { text, error: false });
    }

    /// Applies one command.
    pub fn apply(&mut self, c: Command, ctx: Option<&egui::Context>) {
        match c {
            Command::Open(s) => self.open(s, ctx),
            Command::Replan => self.replan(ctx),
            Command::SetStage(s) => self.settings.stage = s,
            Command::Step(d) => self.settings.stage = self.settings.stage.step(d),
            Command::DragFinger { k, world, snap } => self.drag(k, world, snap),
            Command::SelectFinger(k) => self.session.selected_finger = k,
            Command::SelectPivot(i) => self.session.selected_pivot = i,
            Command::ShowCandidate(i) => self.show_candidate(i),
            Command::ResetFingers => {
                if let Some(a) = &self.session.analysis {
                    self.session.fingers = Fingers::of_plan(a);
                    self.session.candidate = None;
                }
            }
            Command::SetGeneration(g) => match self.space.as_mut() {
                Some(s) => s.set_generation(g),
                None => self.session.generation = g,
            },
            Command::SetTrial { research, trial } => {
                self.session.research = research;
                self.session.trial = trial;
            }
            Command::SelectFace(f) => {
                if let Some(s) = self.space.as_mut() {
                    s.view.selected = f;
                }
            }
            Command::TogglePlay => self.toggle_play(),
            Command::RunReplay => self.run_replay(ctx),
            Command::RunVerify => self.run_verify(ctx),
            Command::SetVerifySlice(k) => self.session.verify_slice = k,
            Command::ScrubVerifyPath(s) => {
                self.session.verify_progress = s.clamp(0.0, 1.0);
                self.verify_playing = false;
            }
            Command::ToggleVerifyPath => {
                if !self.verify_playing && self.session.verify_progress >= 1.0 {
                    self.session.verify_progress = 0.0;
                }
                self.verify_playing = !self.verify_playing;
            }
            Command::ToggleReplay => {
                if let Some(Ok(run)) = &self.session.replay {
                    let end = run.result.frames.last().map_or(0.0, |f| f.time);
                    if !self.replay_playing && self.session.replay_time >= end {
                        self.session.replay_time = 0.0;
                    }
                    self.replay_playing = !self.replay_playing;
                }
            }
            Command::ScrubReplay(t) => {
                self.session.replay_time = t;
                self.replay_playing = false;
            }
            Command::Export(kind, path) => self.export(kind, path, ctx),
            Command::OpenInRerun => self.open_in_rerun(),
            Command::CancelJob => {
                if let Some((_, job)) = self.job.take() {
                    job.cancel();
                    self.cancelled_plan = Some(job.finished());
                    self.info("planning cancelled; the previous plan stays".into());
                }
                if let Some((_, job)) = self.job3d.take() {
                    job.cancel();
                    self.cancelled_plan = Some(job.finished());
                    self.info("planning cancelled; the previous plan stays".into());
                }
                if let Some((_, job)) = self.replay_job.take() {
                    job.cancel();
                    self.info("replay cancelled".into());
                }
                if let Some((_, job)) = self.verify_job.take() {
                    job.cancel();
                    self.info("verification cancelled".into());
                }
            }
            Command::OpenFileDialog => self.dialog.show_at(self.settings.last_folder.as_deref()),
            Command::Refit => match self.space.as_mut() {
                Some(s) => s.view.camera = super::view3d::Camera::default(),
                None => self.canvas.refit(),
            },
        }
    }

    fn drag(&mut self, k: usize, world: caging_planner::kernel::Vec2, snap: bool) {
        let (Some(a), Some(f)) = (
            self.session.analysis.as_ref(),
            self.session.fingers.as_mut(),
        ) else {
            return;
        };
        if k >= f.len() {
            return;
        }
        let moved = f.drag_to(a, k, world, snap);
        self.verify_stale = true;
        self.session.verify = None;
        self.canvas.dragging = Some(moved);
        self.session.selected_finger = moved;
        self.session.candidate = None;
    }

    fn show_candidate(&mut self, i: usize) {
        let Some(a) = self.session.analysis.as_ref() else {
            return;
        };
        let Some(c) = a.candidates.as_ref().ok().and_then(|c| c.get(i)) else {
            return;
        };
        self.session.fingers = Some(Fingers::of_candidate(a, c, i));
        self.session.candidate = Some(i);
        self.settings.stage = ViewStage::Plan;
    }

    /// The GA generations shown (the 3D target's when one is open): their count and the
    /// selected one.
    fn generation_slot(&mut self) -> (usize, &mut usize) {
        match self.space.as_mut() {
            Some(s) => (s.generation_count(), &mut s.generation),
            None => (
                self.session
                    .analysis
                    .as_ref()
                    .map_or(0, |a| a.generations.len()),
                &mut self.session.generation,
            ),
        }
    }

    fn toggle_play(&mut self) {
        let playing = self.playing;
        let (n, g) = self.generation_slot();
        if n == 0 {
            self.playing = false;
            return;
        }
        if !playing && *g + 1 >= n {
            *g = 0;
        }
        self.playing = !playing;
    }

    fn export(&mut self, kind: ExportKind, path: PathBuf, ctx: Option<&egui::Context>) {
        if let Some(space) = &self.space {
            let result = match (&kind, &space.analysis) {
                (ExportKind::PlanJson, Some(a)) => {
                    let json = caging_planner::report::plan3d_json(&a.plan);
                    serde_json::to_string_pretty(&json)
                        .map_err(|e| e.to_string())
                        .and_then(|t| export::write_atomic(&path, t.as_bytes()))
                }
                (ExportKind::PlanJson, None) => Err("there is no plan to export".into()),
                (ExportKind::Recording, _) => {
                    export::export_recording3d(&space.solid, &self.settings.params3d, &path)
                }
                (ExportKind::CanvasPng, _) => {
                    Err("3D targets export their plan JSON and recording".into())
                }
            };
            return match result {
                Ok(()) => self.info(format!("wrote {}", path.display())),
                Err(e) => self.error(format!("export failed: {e}")),
            };
        }
        let result = match kind {
            ExportKind::PlanJson => match &self.session.analysis {
                Some(a) => export::export_plan_json(&a.report, &path),
                None => Err("there is no plan to export".into()),
            },
            ExportKind::Recording => {
                export::export_recording(&self.session.shape, &self.settings.params.clone(), &path)
            }
            ExportKind::CanvasPng => return self.export_png(path, ctx),
        };
        match result {
            Ok(()) => self.info(format!("wrote {}", path.display())),
            Err(e) => self.error(format!("export failed: {e}")),
        }
    }

    fn export_png(&mut self, path: PathBuf, ctx: Option<&egui::Context>) {
        let (Some(ctx), Some((rect, _))) = (ctx, self.canvas.last) else {
            return self.error("export failed: the canvas has not been drawn yet".into());
        };
        let tx = self.screenshots.0.clone();
        let ppp = ctx.pixels_per_point();
        let repaint = ctx.clone();
        ctx.request_screenshot(move |image| {
            let _ = tx.send(export::export_png(&image, rect, ppp, &path).map(|()| path));
            repaint.request_repaint();
        });
        self.info("capturing the canvas…".into());
    }

    fn open_in_rerun(&mut self) {
        let Some(rerun) = self.rerun.clone() else {
            return;
        };
        let path = std::env::temp_dir().join(format!(
            "caging-{}-{}.rrd",
            self.session.shape.name(),
            std::process::id()
        ));
        match export::export_recording(&self.session.shape, &self.settings.params.clone(), &path) {
            Ok(()) => match std::process::Command::new(&rerun).arg(&path).spawn() {
                Ok(_) => self.info(format!("opened {} in Rerun", path.display())),
                Err(e) => self.error(format!("could not start {}: {e}", rerun.display())),
            },
            Err(e) => self.error(format!("export failed: {e}")),
        }
    }

    fn shortcuts(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        ctx.input(|i| {
            if i.key_pressed(egui::Key::ArrowRight) {
                self.pending.push(Command::Step(1));
            }
            if i.key_pressed(egui::Key::ArrowLeft) {
                self.pending.push(Command::Step(-1));
            }
            if i.key_pressed(egui::Key::Space) {
                self.pending.push(match self.settings.stage {
                    ViewStage::Replay => Command::ToggleReplay,
                    ViewStage::Verify => Command::ToggleVerifyPath,
                    _ => Command::TogglePlay,
                });
            }
            if i.key_pressed(egui::Key::R) {
                self.pending.push(Command::Replan);
            }
            if i.key_pressed(egui::Key::Escape) {
                self.pending.push(Command::CancelJob);
            }
        });
    }

    fn dropped_files(&mut self, ctx: &egui::Context) {
        let dropped = ctx.input(|i| i.raw.dropped_files.clone());
        for f in dropped {
            self.pending
                .push(Command::Open(ShapeSource::File(f.path().to_path_buf())));
        }
    }

    fn advance_playback(&mut self, ctx: &egui::Context) {
        if !self.playing {
            return;
        }
        self.play_clock += ctx.input(|i| i.stable_dt) * self.settings.play_speed;
        let mut steps = 0;
        while self.play_clock >= 1.0 {
            self.play_clock -= 1.0;
            steps += 1;
        }
        let (n, g) = self.generation_slot();
        let mut stop = false;
        for _ in 0..steps {
            if *g + 1 < n {
                *g += 1;
            } else {
                stop = true;
            }
        }
        if stop {
            self.playing = false;
        }
        ctx.request_repaint();
    }

    fn status_bar(&mut self, ui: &mut egui::Ui, commands: &mut Vec<Command>) {
        ui.horizontal(|ui| {
            let plan = self
                .job
                .as_ref()
                .map(|(_, j)| {
                    (
                        j.label.clone(),
                        j.fraction(),
                        format!("{} generations · {:.1} s", j.ticks(), j.elapsed()),
                    )
                })
                .or_else(|| {
                    self.job3d.as_ref().map(|(_, j)| {
                        (
                            j.label.clone(),
                            j.fraction(),
                            format!("{} generations · {:.1} s", j.ticks(), j.elapsed()),
                        )
                    })
                });
            let replay = self.replay_job.as_ref().map(|(_, j)| {
                (
                    j.label.clone(),
                    j.fraction(),
                    format!("{:.1} s", j.elapsed()),
                )
            });
            let verify = self.verify_job.as_ref().map(|(_, j)| {
                (
                    j.label.clone(),
                    j.fraction(),
                    format!("{:.1} s", j.elapsed()),
                )
            });
            if let Some((label, fraction, detail)) = plan.or(replay).or(verify) {
                ui.spinner();
                let bar = match fraction {
                    Some(f) => egui::ProgressBar::new(f).show_percentage(),
                    None => egui::ProgressBar::new(0.0).animate(true),
                };
                ui.add(bar.desired_width(200.0));
                ui.label(format!("{label} · {detail}"));
                if ui.button("Cancel (Esc)").clicked() {
                    commands.push(Command::CancelJob);
                }
                ui.separator();
            }
            if let Some(s) = &self.status {
                let color = if s.error {
                    super::palette::LIMITING
                } else {
                    ui.visuals().text_color()
                };
                ui.colored_label(color, &s.text);
            }
        });
    }

    /// Draws one frame (the body of [`eframe::App::ui`], without the window frame).
    pub fn frame(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.poll_job();
        while let Ok(r) = self.screenshots.1.try_recv() {
            match r {
                Ok(p) => self.info(format!("wrote {}", p.display())),
                Err(e) => self.error(format!("export failed: {e}")),
            }
        }
        self.dropped_files(&ctx);
        self.shortcuts(&ctx);
        self.advance_playback(&ctx);
        self.advance_replay(&ctx);
        self.advance_verify(&ctx);
        if self.space.is_none() {
            self.maybe_verify(Some(&ctx));
        }
        let mut commands = std::mem::take(&mut self.pending);
        egui::Panel::top("stepper").show(ui, |ui| {
            panels::stepper_bar(ui, &self.settings, self.dirty, &mut commands);
        });
        egui::Panel::bottom("status").show(ui, |ui| self.status_bar(ui, &mut commands));
        if self.space.is_some() {
            self.frame3d(ui, &mut commands);
        } else {
            self.frame2d(ui, &ctx, &mut commands);
        }
        if let Some(p) = self.dialog.ui(&ctx) {
            commands.push(Command::Open(ShapeSource::File(p)));
        }
        for c in commands {
            self.apply(c, Some(&ctx));
        }
    }

    /// The side panels and the central 3D view of a 3D target.
    fn frame3d(&mut self, ui: &mut egui::Ui, commands: &mut Vec<Command>) {
        let Some(space) = self.space.as_mut() else {
            return;
        };
        let stage = self.settings.stage;
        egui::Panel::left("controls")
            .default_size(270.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    panels::shapes_panel(ui, &space.source, commands);
                    ui.separator();
                    if panels::params3d_panel(ui, &mut self.settings.params3d) {
                        self.dirty = true;
                    }
                    ui.separator();
                    ui.heading("Export");
                    ui.horizontal(|ui| {
                        let l = ui.label("folder");
                        ui.text_edit_singleline(&mut self.export_folder)
                            .labelled_by(l.id);
                    });
                    let path = |ext: &str| {
                        PathBuf::from(&self.export_folder)
                            .join(format!("{}.{ext}", space.solid.name()))
                    };
                    ui.horizontal_wrapped(|ui| {
                        if ui.button("Plan JSON (caging.plan3d/1)").clicked() {
                            commands
                                .push(Command::Export(ExportKind::PlanJson, path("plan3d.json")));
                        }
                        if ui.button("Recording .rrd").clicked() {
                            commands.push(Command::Export(ExportKind::Recording, path("rrd")));
                        }
                    });
                });
            });
        let show_timings = self.session.show_timings;
        let playing = self.playing;
        space.refresh(stage);
        egui::Panel::right("inspector")
            .default_size(380.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    spatial::inspector3d(ui, space, stage, playing, show_timings, commands);
                });
            });
        let busy = self.job3d.is_some();
        egui::CentralPanel::no_frame().show(ui, |ui| space.central(ui, stage, busy));
    }

    /// The side panels and the canvas of a planar shape.
    fn frame2d(&mut self, ui: &mut egui::Ui, ctx: &egui::Context, commands: &mut Vec<Command>) {
        egui::Panel::left("controls")
            .default_size(270.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    panels::shapes_panel(ui, &self.session.source, commands);
                    ui.separator();
                    if panels::params_panel(ui, &mut self.settings) {
                        if is_quick(&self.settings.params.clone()) {
                            commands.push(Command::Replan);
                        } else {
                            self.dirty = true;
                        }
                    }
                    ui.separator();
                    panels::layers_panel(ui, &mut self.settings);
                    ui.separator();
                    let stem = self.session.shape.name().to_string();
                    panels::export_panel(
                        ui,
                        &mut self.export_folder,
                        &stem,
                        self.rerun.is_some(),
                        commands,
                    );
                });
            });
        egui::Panel::right("inspector")
            .default_size(360.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    let playing = match self.settings.stage {
                        ViewStage::Replay => self.replay_playing,
                        ViewStage::Verify => self.verify_playing,
                        _ => self.playing,
                    };
                    let busy = match self.settings.stage {
                        ViewStage::Verify => self.verify_job.is_some(),
                        _ => self.replay_job.is_some(),
                    };
                    inspector(
                        ui,
                        &self.session,
                        &mut self.settings,
                        &mut self.sort,
                        playing,
                        busy,
                        commands,
                    );
                });
            });
        egui::CentralPanel::no_frame().show(ui, |ui| {
            self.canvas
                .show(ui, &self.session, &self.settings, commands);
        });
        if let Some(view) = self.depth.as_mut() {
            let fingers: Vec<caging_planner::kernel::Vec2> = self
                .session
                .fingers
                .as_ref()
                .map(|f| f.geometry.fingers.clone())
                .unwrap_or_default();
            if let Some(id) = view.ui(ctx, &fingers) {
                self.pick_depth_object(id, Some(ctx));
            }
        }
    }
}

impl eframe::App for ViewerApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.frame(ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, STORAGE_KEY, &self.settings);
    }
}
