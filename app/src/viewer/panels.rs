//! Side and top panels. Each draws widgets and pushes [`Command`]s; the app applies them after
//! the frame, so no panel mutates the session while it is being drawn.

use super::export::ExportKind;
use super::session::{shape_list, solid_list, ShapeSource};
use super::state::Settings;
use super::stepper::ViewStage;
use caging_planner::kernel::Vec2;
use caging_planner::plan::PlanParams;
use caging_planner::search::SolverKind;
use caging_planner::spatial::etplanning::SpatialParams;
use caging_planner::spatial::search::SpatialSolver;
use caging_planner::tau::TauRule;
use caging_planner::tunables::{Choice, Tunable, TunableValue};
use egui::{DragValue, Ui};
use std::path::PathBuf;

/// What a panel asks the app to do after the frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Load a shape (the current one stays when it fails).
    Open(ShapeSource),
    /// Plan again with the current parameters.
    Replan,
    /// Show a stage.
    SetStage(ViewStage),
    /// Step the stage forward (+1) or back (−1).
    Step(i32),
    /// Move finger `k` to a world point.
    DragFinger {
        /// Finger index.
        k: usize,
        /// Pointer in world coordinates.
        world: Vec2,
        /// Keep it on the boundary.
        snap: bool,
    },
    /// Select a finger (its neighbours' CC regions are drawn).
    SelectFinger(usize),
    /// Select a pivot (the C/CC stage draws its CC region).
    SelectPivot(usize),
    /// Show a row of the candidate table.
    ShowCandidate(usize),
    /// Show the plan's fingers again.
    ResetFingers,
    /// Select a GA generation.
    SetGeneration(usize),
    /// Show combination `trial` of re-search `research` (the research stage).
    SetTrial {
        /// Index into the concave report's re-searches.
        research: usize,
        /// Index into its trials.
        trial: usize,
    },
    /// Select a face of a 3D plan's finger hull (its C-obstacles are drawn), or none.
    SelectFace(Option<usize>),
    /// Play / pause the generation playback.
    TogglePlay,
    /// Run the physics replay of the plan.
    RunReplay,
    /// Run the certified SE(2) verifier on the shown fingers (in the background).
    RunVerify,
    /// Show slice `k` of the verifier's θ slider.
    SetVerifySlice(usize),
    /// Show the object at this progress `[0, 1]` along the escape path (stops the animation).
    ScrubVerifyPath(f64),
    /// Play / pause the escape path animation.
    ToggleVerifyPath,
    /// Play / pause the replay.
    ToggleReplay,
    /// Show the replay at this simulated time.
    ScrubReplay(f64),
    /// Write a file.
    Export(ExportKind, PathBuf),
    /// Write a recording and open it in the Rerun viewer.
    OpenInRerun,
    /// Stop waiting for the background job.
    CancelJob,
    /// Open the file dialog.
    OpenFileDialog,
    /// Fit the shape in the canvas.
    Refit,
}

/// The stepper bar: one button per stage, back / forward, re-plan.
pub fn stepper_bar(ui: &mut Ui, settings: &Settings, dirty: bool, commands: &mut Vec<Command>) {
    ui.horizontal(|ui| {
        if ui
            .button("< back")
            .on_hover_text("previous stage (Left arrow)")
            .clicked()
        {
            commands.push(Command::Step(-1));
        }
        for (i, s) in ViewStage::ALL.iter().enumerate() {
            if i > 0 {
                ui.label(">");
            }
            if ui
                .selectable_label(settings.stage == *s, s.name())
                .clicked()
            {
                commands.push(Command::SetStage(*s));
            }
        }
        if ui
            .button("forward >")
            .on_hover_text("next stage (Right arrow)")
            .clicked()
        {
            commands.push(Command::Step(1));
        }
        ui.separator();
        let replan = egui::Button::new(if dirty {
            "Re-plan (R) *"
        } else {
            "Re-plan (R)"
        });
        if ui.add(replan).clicked() {
            commands.push(Command::Replan);
        }
        if ui.button("Fit view").clicked() {
            commands.push(Command::Refit);
        }
    });
}

/// The GA generation controls of the search stage (2D and 3D): first, previous, next, last,
/// play/pause (Space) and a slider over generations `0..=last`, `g` shown.
pub fn generation_controls(
    ui: &mut Ui,
    g: usize,
    last: usize,
    playing: bool,
    commands: &mut Vec<Command>,
) {
    ui.horizontal(|ui| {
        let mut go = |ui: &mut Ui, label: &str, hover: &str, to: usize| {
            if ui.button(label).on_hover_text(hover).clicked() {
                commands.push(Command::SetGeneration(to));
            }
        };
        go(ui, "first", "the first generation", 0);
        go(ui, "prev", "the previous generation", g.saturating_sub(1));
        go(ui, "next", "the next generation", (g + 1).min(last));
        go(ui, "last", "the last generation (the plan's)", last);
        if ui
            .button(if playing { "pause" } else { "play" })
            .on_hover_text("Space")
            .clicked()
        {
            commands.push(Command::TogglePlay);
        }
    });
    let mut shown = g;
    if ui
        .add(egui::Slider::new(&mut shown, 0..=last).text("generation"))
        .changed()
    {
        commands.push(Command::SetGeneration(shown));
    }
}

/// The shape list (planar shapes, then the 3D targets under their own header), the file
/// dialog button and the drop hint.
pub fn shapes_panel(ui: &mut Ui, current: &ShapeSource, commands: &mut Vec<Command>) {
    ui.heading("Shape");
    for s in shape_list() {
        if ui.selectable_label(&s == current, s.label()).clicked() {
            commands.push(Command::Open(s));
        }
    }
    egui::CollapsingHeader::new("3D targets (meshes)")
        .default_open(current.is_spatial())
        .show(ui, |ui| {
            for s in solid_list() {
                if ui.selectable_label(&s == current, s.label()).clicked() {
                    commands.push(Command::Open(s));
                }
            }
        });
    if ui.button("Open file…").clicked() {
        commands.push(Command::OpenFileDialog);
    }
    ui.small("or drop a .json outline, .png mask or .obj/.stl mesh on the window");
}

/// Sensor resolution a user starts from when switching the paper's τ rule from "from the
/// units" to an explicit value (pixels per shape unit; the Table 2 camera's, 525 px per metre
/// at 1 m).
const START_PX_PER_UNIT: f64 = 525.0;

/// The planner's parameters, generated from [`PlanParams::tunables`]: one widget per tunable,
/// grouped as the planner groups them, each limited to the range validation accepts, with the
/// tunable's documentation as its hover text. Returns whether any changed.
pub fn params_panel(ui: &mut Ui, settings: &mut Settings) -> bool {
    let p = &mut settings.params;
    let before = p.clone();
    ui.heading("Parameters");
    let ga_runs = p.solver.resolve(p.pivots) == SolverKind::Ga;
    tau_rule(ui, &mut p.tau);
    tunable_groups(ui, "params", p.tunables(), |group| {
        group == "plan" || group == "τ" || (group == "GA" && ga_runs)
    });
    if ui.button("Defaults").clicked() {
        *p = PlanParams::default();
    }
    *p != before
}

/// The 3D planner's parameters, generated from [`SpatialParams::tunables`] as the 2D panel is
/// from [`PlanParams::tunables`] (bounded by the ranges validation accepts). Returns whether
/// any changed.
pub fn params3d_panel(ui: &mut Ui, p: &mut SpatialParams) -> bool {
    let before = p.clone();
    ui.heading("3D parameters");
    let pivots = p.pivots.count;
    let ga_runs =
        (p.min_fingers..=p.max_fingers).any(|n| p.solver.resolve(pivots, n) == SpatialSolver::Ga);
    tunable_groups(ui, "params3d", p.tunables(), |group| {
        group == "plan" || group == "τ" || (group == "GA" && ga_runs)
    });
    if ui.button("Defaults").clicked() {
        *p = SpatialParams::default();
    }
    *p != before
}

/// Tunables grouped as the planner lists them, one collapsing grid per group (`open` says which
/// start open).
fn tunable_groups(
    ui: &mut Ui,
    salt: &'static str,
    tunables: Vec<Tunable<'_>>,
    open: impl Fn(&str) -> bool,
) {
    let mut groups: Vec<(&'static str, Vec<Tunable<'_>>)> = Vec::new();
    for t in tunables {
        match groups.last_mut() {
            Some((g, list)) if *g == t.group => list.push(t),
            _ => groups.push((t.group, vec![t])),
        }
    }
    for (group, list) in groups {
        egui::CollapsingHeader::new(format!("{group} parameters"))
            .id_salt((salt, group))
            .default_open(open(group))
            .show(ui, |ui| {
                egui::Grid::new((salt, group))
                    .num_columns(2)
                    .show(ui, |ui| {
                        for t in list {
                            tunable_row(ui, t);
                            ui.end_row();
                        }
                    });
            });
    }
}

/// One parameter: its name (hover: its documentation) and a widget bounded by its range.
fn tunable_row(ui: &mut Ui, t: Tunable<'_>) {
    let l = ui.label(t.name).on_hover_text(t.doc);
    let r = match t.value {
        TunableValue::Count { value, min, max } => {
            ui.add(DragValue::new(value).range(min..=max).speed(1))
        }
        TunableValue::Real { value, min, max } => {
            let speed = if max.is_finite() {
                (max - min) / 200.0
            } else {
                (value.abs() * 0.01).max(1e-4)
            };
            ui.add(
                DragValue::new(value)
                    .range(min..=max)
                    .speed(speed)
                    .max_decimals(6),
            )
        }
        TunableValue::Seed(value) => ui.add(DragValue::new(value)),
        TunableValue::Flag(value) => ui.checkbox(value, ""),
        TunableValue::Choice(c) => choice(ui, t.name, c),
    };
    r.on_hover_text(t.doc).labelled_by(l.id);
}

/// A combo box over a [`Choice`]'s options.
fn choice(ui: &mut Ui, id: &str, c: &mut dyn Choice) -> egui::Response {
    let options = c.options();
    let selected = c.selected();
    let mut pick = None;
    let r = egui::ComboBox::from_id_salt(id)
        .selected_text(options.get(selected).copied().unwrap_or(""))
        .show_ui(ui, |ui| {
            for (i, o) in options.iter().enumerate() {
                if ui.selectable_label(i == selected, *o).clicked() {
                    pick = Some(i);
                }
            }
        })
        .response;
    if let Some(i) = pick {
        c.select(i);
    }
    r
}

/// The τ rule (a [`Choice`] edited before the tunables are listed: switching it changes the
/// numbers listed), and for the paper's rule whether the resolution comes from the units.
fn tau_rule(ui: &mut Ui, tau: &mut TauRule) {
    ui.horizontal(|ui| {
        let l = ui.label("τ rule");
        choice(ui, "tau_rule", tau).labelled_by(l.id);
    });
    if let TauRule::Paper { px_per_unit } = tau {
        let mut custom = px_per_unit.is_some();
        ui.horizontal(|ui| {
            ui.checkbox(&mut custom, "explicit px per unit");
            if !custom {
                ui.weak("(from the units)");
            }
        });
        match (custom, px_per_unit.is_some()) {
            (true, false) => *px_per_unit = Some(START_PX_PER_UNIT),
            (false, true) => *px_per_unit = None,
            _ => {}
        }
    }
}

/// Layer toggles (a layer shows once the stepper reaches the stage that introduces it).
pub fn layers_panel(ui: &mut Ui, settings: &mut Settings) {
    ui.heading("Layers");
    let stage = settings.stage;
    for (label, from, flag) in settings.layers.table() {
        let text = if stage >= from {
            label.to_string()
        } else {
            format!("{label} (from {})", from.name())
        };
        ui.checkbox(flag, text);
    }
    ui.checkbox(
        &mut settings.snap_to_boundary,
        "drag fingers along the boundary (Shift: off it)",
    );
}

/// Export buttons: plan JSON, recording, canvas PNG, open in Rerun.
pub fn export_panel(
    ui: &mut Ui,
    folder: &mut String,
    stem: &str,
    rerun: bool,
    commands: &mut Vec<Command>,
) {
    ui.heading("Export");
    ui.horizontal(|ui| {
        let l = ui.label("folder");
        ui.text_edit_singleline(folder).labelled_by(l.id);
    });
    let path = |ext: &str| PathBuf::from(folder.as_str()).join(format!("{stem}.{ext}"));
    ui.horizontal_wrapped(|ui| {
        if ui.button("Plan JSON").clicked() {
            commands.push(Command::Export(ExportKind::PlanJson, path("plan.json")));
        }
        if ui.button("Recording .rrd").clicked() {
            commands.push(Command::Export(ExportKind::Recording, path("rrd")));
        }
        if ui.button("Canvas PNG").clicked() {
            commands.push(Command::Export(ExportKind::CanvasPng, path("png")));
        }
        if rerun && ui.button("Open in Rerun").clicked() {
            commands.push(Command::OpenInRerun);
        }
    });
}
