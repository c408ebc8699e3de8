//! 3D targets in the viewer (issue 12, DESIGN §11): a mesh (`.obj`, `.stl`) or a built-in solid
//! (`box`, `cylinder`) planned by [`plan_spatial_with_problem`] on the worker thread, shown in
//! the central area by [`super::view3d`], with this module's inspector on the right.
//!
//! 1. [`analyse_spatial`] plans with a [`GenerationCollector`] as the recorder: every
//!    [`GenerationReport`] the spatial GA's [`SpatialGaRun::report`] produced while it ran
//!    (`step()` by `step()`, through Algorithm 1's finger counts and both phases), and the
//!    problem it planned on, so other finger sets of the same pivots can be evaluated;
//! 2. [`Space`] holds the loaded solid, the analysis, the selected generation and the 3D view
//!    (camera, selected face); [`Space::refresh`] builds what the stage shows: the object,
//!    pivots and hull up to the C-space stage, at the search stage the selected generation's
//!    best set evaluated by [`SpatialProblem::evaluate`], and from the plan stage on the plan;
//! 3. [`inspector3d`]: the stage's numbers, Algorithm 1's attempts, the GA's generations (first,
//!    previous, next, last, play, a slider and the best margin per generation), the fingers, the
//!    certified margin `b`, `b_pair`, scatter, winding and the finger hull's faces (select one to
//!    draw its three C-obstacles and their deepest common point).
//!
//! [`SpatialGaRun::report`]: caging_planner::spatial::ga::SpatialGaRun::report

use super::analysis::GenerationCollector;
use super::palette;
use super::panels::Command;
use super::session::ShapeSource;
use super::stepper::ViewStage;
use super::view3d::{Face3, Scene3d, View3d};
use caging_planner::search::ga::{GenerationReport, Phase};
use caging_planner::search::CancelFlag;
use caging_planner::spatial::etplanning::{plan_spatial_with_problem, SpatialParams, SpatialPlan};
use caging_planner::spatial::evaluation::{SetEvaluation3, Verdict};
use caging_planner::spatial::margin::SpatialProblem;
use caging_planner::spatial::mesh::Solid;
use egui::Ui;
use egui_plot::{Legend, Line, Plot, VLine};

/// A 3D plan and what the viewer shows around it.
pub struct SpatialAnalysis {
    /// Everything the planner reported.
    pub plan: SpatialPlan,
    /// The problem planned on (hull, pivots, depth caches).
    pub problem: SpatialProblem,
    /// Every GA generation reported, in order (empty when no attempt used the GA).
    pub generations: Vec<GenerationReport>,
    /// The plan's scene (object, hull, pivots, the plan's fingers and faces).
    pub scene: Scene3d,
}

/// Plans `solid` with `params`; `on_generation` reports GA progress, `cancel` stops it (the
/// planner's "planning cancelled" error).
pub fn analyse_spatial(
    solid: &Solid,
    params: &SpatialParams,
    on_generation: Option<Box<dyn Fn(usize) + Send>>,
    cancel: CancelFlag,
) -> Result<SpatialAnalysis, String> {
    let mut rec = GenerationCollector::new(on_generation, cancel);
    let (plan, problem) =
        plan_spatial_with_problem(solid, params, &mut rec).map_err(|e| e.to_string())?;
    let scene = Scene3d::from_plan(solid, &plan);
    Ok(SpatialAnalysis {
        plan,
        problem,
        generations: rec.generations,
        scene,
    })
}

/// What the central view shows now.
pub struct Shown {
    key: (ViewStage, usize),
    /// The scene drawn.
    pub scene: Scene3d,
    /// At the search stage: the generation's best set, evaluated.
    pub evaluation: Option<SetEvaluation3>,
}

/// The open 3D target.
pub struct Space {
    /// Where it came from.
    pub source: ShapeSource,
    /// The solid (the last one that loaded).
    pub solid: Solid,
    /// The plan, once computed.
    pub analysis: Option<SpatialAnalysis>,
    /// Why the last plan failed (bad parameters).
    pub plan_error: Option<String>,
    /// Selected GA generation.
    pub generation: usize,
    /// Camera and selected face.
    pub view: View3d,
    shown: Option<Shown>,
}

impl Space {
    /// A target not planned yet.
    pub fn new(source: ShapeSource, solid: Solid) -> Self {
        Self {
            source,
            solid,
            analysis: None,
            plan_error: None,
            generation: 0,
            view: View3d::default(),
            shown: None,
        }
    }

    /// Installs a finished analysis (or its error); shows the last generation.
    pub fn install(&mut self, result: Result<SpatialAnalysis, String>) {
        match result {
            Ok(a) => {
                self.generation = a.generations.len().saturating_sub(1);
                self.analysis = Some(a);
                self.plan_error = None;
                self.view.selected = None;
                self.shown = None;
            }
            Err(e) => self.plan_error = Some(e),
        }
    }

    /// Number of GA generations.
    pub fn generation_count(&self) -> usize {
        self.analysis.as_ref().map_or(0, |a| a.generations.len())
    }

    /// Selects generation `g` (clamped).
    pub fn set_generation(&mut self, g: usize) {
        self.generation = g.min(self.generation_count().saturating_sub(1));
    }

    /// Builds what `stage` shows (cached until the stage, generation or plan change).
    pub fn refresh(&mut self, stage: ViewStage) -> Option<&Shown> {
        let a = self.analysis.as_ref()?;
        let g = self.generation.min(a.generations.len().saturating_sub(1));
        let key = (stage, g);
        if self.shown.as_ref().is_none_or(|s| s.key != key) {
            let shown = match (stage, a.generations.get(g)) {
                (ViewStage::Search, Some(rep)) => {
                    let e = a.problem.evaluate(&rep.best);
                    let pivots = a.problem.pivots();
                    let fingers = rep.best.iter().map(|&i| pivots[i].position).collect();
                    let edges = e.edges.iter().map(|x| x.fingers).collect();
                    let faces = e
                        .faces
                        .iter()
                        .map(|f| Face3 {
                            fingers: f.fingers,
                            depth: f.depth,
                            point: f.point,
                        })
                        .collect();
                    Shown {
                        key,
                        scene: a.scene.with_fingers(fingers, edges, faces),
                        evaluation: Some(e),
                    }
                }
                _ => Shown {
                    key,
                    scene: a.scene.for_stage(stage),
                    evaluation: None,
                },
            };
            if self
                .view
                .selected
                .is_some_and(|i| i >= shown.scene.faces.len())
            {
                self.view.selected = None;
            }
            self.shown = Some(shown);
        }
        self.shown.as_ref()
    }

    /// What is shown (after [`Space::refresh`]).
    pub fn shown(&self) -> Option<&Shown> {
        self.shown.as_ref()
    }

    /// The central view: the 3D scene with orbit, zoom and face picking.
    pub fn central(&mut self, ui: &mut Ui, stage: ViewStage, busy: bool) {
        if self.refresh(stage).is_none() {
            ui.centered_and_justified(|ui| {
                ui.label(match (&self.plan_error, busy) {
                    (Some(e), _) => format!("Cannot plan {}: {e}", self.source.label()),
                    (None, true) => format!("planning {} …", self.source.label()),
                    (None, false) => format!("{} is not planned yet", self.source.label()),
                });
            });
            return;
        }
        let Some(shown) = self.shown.as_ref() else {
            return;
        };
        self.view.ui(ui, &shown.scene);
    }
}

/// What a stage shows for a 3D target.
pub fn describe3d(stage: ViewStage) -> &'static str {
    match stage {
        ViewStage::Boundary => "The mesh, shaded (drag: orbit, scroll: zoom).",
        ViewStage::Pivots => "N pivots spread evenly over the hull's surface (farthest-point choice among area-weighted seeded candidates), with their facets' normals.",
        ViewStage::Hull => "The convex hull the fingers are planned on (a non-convex mesh is planned on its hull).",
        ViewStage::Cspace => "Finger l's C-obstacle is O_l = p_l − A ⊕ B(r), the object mirrored and centred on the finger; pair slacks are depths in D = A ⊕ (−A) ⊕ B(2r). Select a face of the finger hull to draw three obstacles.",
        ViewStage::Search => "Algorithm 1's attempts (gmax, τ per finger count) and the GA's generations: the view shows the selected generation's best set with its finger hull.",
        ViewStage::Plan => "The chosen fingers (spheres), their hull, and for a selected face its three C-obstacles and their deepest common point c (the object moved by c is drawn faintly).",
        ViewStage::Research | ViewStage::Verify | ViewStage::Replay => "The pocket re-search, the SE(2) verifier and the physics replay are planar; the 3D plan is shown.",
    }
}

/// Draws the inspector of a 3D target for `stage`.
pub fn inspector3d(
    ui: &mut Ui,
    space: &Space,
    stage: ViewStage,
    playing: bool,
    show_timings: bool,
    commands: &mut Vec<Command>,
) {
    ui.heading(format!("Stage: {}", stage.name()));
    ui.label(describe3d(stage));
    ui.separator();
    if let Some(e) = &space.plan_error {
        ui.colored_label(palette::LIMITING, format!("Cannot plan: {e}"));
    }
    let Some(a) = space.analysis.as_ref() else {
        return;
    };
    let p = &a.plan;
    let u = &p.object.units;
    match stage {
        ViewStage::Boundary => {
            ui.label(format!(
                "{}: {} vertices, {} triangles ({u})",
                p.object.name,
                space.solid.points().len(),
                space.solid.triangles().len()
            ));
        }
        ViewStage::Pivots => {
            ui.label(format!(
                "{} pivots, finger radius {} {u}",
                p.pivots.len(),
                p.hull.finger_radius
            ));
        }
        ViewStage::Hull | ViewStage::Cspace => {
            ui.label(format!(
                "hull: {} vertices, {} facets; {}",
                p.hull.vertices.len(),
                p.hull.planes.len(),
                match (p.object.convex, p.object.solidity) {
                    (true, _) => "convex".to_string(),
                    (false, Some(s)) =>
                        format!("not convex (solidity {s:.3}): planned on its convex hull"),
                    (false, None) => "not convex: planned on its convex hull".to_string(),
                }
            ));
            ui.label(format!(
                "inradius {:.6} {u}, surface scale π w̄ = {:.6} {u}",
                p.hull.inradius, p.hull.surface_scale
            ));
        }
        ViewStage::Search => {
            attempts(ui, p, show_timings);
            generations(ui, space, a, playing, commands);
        }
        ViewStage::Research | ViewStage::Plan | ViewStage::Verify | ViewStage::Replay => {
            plan_summary(ui, space, a, commands);
        }
    }
    if show_timings {
        ui.label(format!("planned in {:.1} ms", p.timing_ms.total));
    }
}

fn attempts(ui: &mut Ui, p: &SpatialPlan, show_timings: bool) {
    ui.strong("Algorithm 1");
    egui::Grid::new("attempts3d").striped(true).show(ui, |ui| {
        for h in ["n", "solver", "gmax", "τ", "result"] {
            ui.label(h);
        }
        if show_timings {
            ui.label("ms");
        }
        ui.end_row();
        for t in &p.attempts {
            ui.label(t.fingers.to_string());
            ui.label(t.solver.name());
            ui.label(t.global_max.map_or("–".into(), |g| format!("{g:.6}")));
            ui.label(t.tau.map_or("–".into(), |x| format!("{x:.6}")));
            ui.label(match (t.accepted, t.global_max) {
                (true, _) => "accepted",
                (false, None) => "no certified set",
                (false, Some(_)) => "below τ: more fingers",
            });
            if show_timings {
                ui.label(format!("{:.1}", t.millis));
            }
            ui.end_row();
        }
    });
}

fn generations(
    ui: &mut Ui,
    space: &Space,
    a: &SpatialAnalysis,
    playing: bool,
    commands: &mut Vec<Command>,
) {
    ui.separator();
    ui.strong("GA generations");
    if a.generations.is_empty() {
        ui.label("No attempt used the GA (solver exhaustive, or few pivots with auto); pick solver `ga` to step its generations.");
        return;
    }
    let last = a.generations.len() - 1;
    let g = space.generation.min(last);
    super::panels::generation_controls(ui, g, last, playing, commands);
    let rep = &a.generations[g];
    let phase = match rep.phase {
        Phase::MaxMargin => "largest margin".to_string(),
        Phase::MinScatter { threshold } => format!("least scatter above τ = {threshold:.6}"),
    };
    ui.label(format!(
        "generation {g} of {last}: {} fingers, {phase}, phase generation {}",
        rep.fingers, rep.generation
    ));
    ui.label(format!(
        "best margin {:.6}, mean {:.6}, diversity {:.2}",
        rep.best_margin, rep.mean_margin, rep.diversity
    ));
    let best: Vec<String> = rep.best.iter().map(usize::to_string).collect();
    ui.label(format!("best set: pivots {}", best.join(" ")));
    if let Some(e) = space.shown().and_then(|s| s.evaluation.as_ref()) {
        ui.label(match e.margin {
            Some(m) => format!("best set's certified margin b = {m:.6}"),
            None => format!("best set not certified: {}", verdict(&e.verdict)),
        });
        faces(
            ui,
            space,
            &e.faces
                .iter()
                .map(|f| (f.fingers, f.depth, f.point))
                .collect::<Vec<_>>(),
            commands,
        );
    }
    let line: Vec<[f64; 2]> = a
        .generations
        .iter()
        .enumerate()
        .filter(|(_, r)| r.best_margin.is_finite())
        .map(|(k, r)| [k as f64, r.best_margin])
        .collect();
    Plot::new("ga_plot_3d")
        .height(160.0)
        .legend(Legend::default())
        .x_axis_label("generation")
        .show(ui, |p| {
            p.line(Line::new("best margin", line));
            p.vline(VLine::new("shown", g as f64));
        });
}

fn verdict(v: &Verdict) -> String {
    match v {
        Verdict::Certified => "certified".into(),
        Verdict::Degenerate { defect } => format!("degenerate finger hull ({defect:?})"),
        Verdict::NoClosure => "no closure (the normals do not positively span space)".into(),
        Verdict::ShallowFace => "a face's three obstacles have no common interior".into(),
        Verdict::NoWinding => "the certificate surface does not wind around the origin".into(),
    }
}

fn plan_summary(ui: &mut Ui, space: &Space, a: &SpatialAnalysis, commands: &mut Vec<Command>) {
    let p = &a.plan;
    let u = &p.object.units;
    let Some(r) = &p.result else {
        let why = p
            .no_cage
            .as_ref()
            .map_or("no certified set".into(), |w| format!("{w:?}"));
        ui.colored_label(palette::LIMITING, format!("no cage: {why}"));
        return;
    };
    ui.strong(format!("certified margin b = {:.6} {u}", r.margin));
    ui.label(match r.margin_pair {
        Some(m) => format!("pairwise margin b_pair = {m:.6} {u} (the paper's; not a proof in 3D)"),
        None => "pairwise margin b_pair: none".into(),
    });
    ui.label(format!(
        "scatter {:.6} {u}, τ = {:.6} {u}, winding {}",
        r.scatter,
        r.tau,
        r.winding.map_or("–".into(), |w| w.to_string())
    ));
    ui.separator();
    ui.strong(format!("{} fingers", r.fingers.len()));
    egui::Grid::new("fingers3d").striped(true).show(ui, |ui| {
        for h in ["k", "pivot", "centre", "normal"] {
            ui.label(h);
        }
        ui.end_row();
        for (k, f) in r.fingers.iter().enumerate() {
            let [cr, cg, cb, _] = caging_planner::rrd::finger_color(k);
            ui.colored_label(egui::Color32::from_rgb(cr, cg, cb), k.to_string());
            ui.label(f.pivot.to_string());
            ui.label(format!(
                "({:.4}, {:.4}, {:.4})",
                f.position.x, f.position.y, f.position.z
            ));
            ui.label(format!(
                "({:.3}, {:.3}, {:.3})",
                f.normal.x, f.normal.y, f.normal.z
            ));
            ui.end_row();
        }
    });
    ui.separator();
    let list: Vec<_> = r
        .faces
        .iter()
        .map(|f| (f.fingers, f.depth, f.point))
        .collect();
    faces(ui, space, &list, commands);
}

/// The finger hull's faces, selectable: the selected face's deepest common point.
fn faces(
    ui: &mut Ui,
    space: &Space,
    list: &[([usize; 3], f64, caging_planner::spatial::Vec3)],
    commands: &mut Vec<Command>,
) {
    ui.strong(format!("finger hull: {} faces (click one)", list.len()));
    for (i, (f, depth, _)) in list.iter().enumerate() {
        let on = space.view.selected == Some(i);
        let text = format!(
            "face {i}: fingers {} {} {}, t = {depth:.6}",
            f[0], f[1], f[2]
        );
        if ui.selectable_label(on, text).clicked() {
            commands.push(Command::SelectFace((!on).then_some(i)));
        }
    }
    if let Some((f, depth, c)) = space.view.selected.and_then(|i| list.get(i)) {
        ui.label(format!(
            "fingers {} {} {}: deepest common point c = ({:.5}, {:.5}, {:.5}), depth {depth:.6}",
            f[0], f[1], f[2], c.x, c.y, c.z
        ));
    }
}
