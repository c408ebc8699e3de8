//! Side and top panels. Each draws widgets and pushes [`Command`]s; the app applies them after
//! the frame, so no panel mutates the session while it is being drawn.

use super::export::ExportKind;
use super::session::{shape_list, ShapeSource};
use super::state::Settings;
use super::stepper::ViewStage;
use caging_planner::kernel::Vec2;
use caging_planner::margin::ScatterKind;
use caging_planner::search::SolverKind;
use caging_planner::tau::TauRule;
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

/// The shape list, the file dialog button and the drop hint.
pub fn shapes_panel(ui: &mut Ui, current: &ShapeSource, commands: &mut Vec<Command>) {
    ui.heading("Shape");
    for s in shape_list() {
        if ui.selectable_label(&s == current, s.label()).clicked() {
            commands.push(Command::Open(s));
        }
    }
    if ui.button("Open file…").clicked() {
        commands.push(Command::OpenFileDialog);
    }
    ui.small("or drop a .json outline or .png mask on the window");
}

/// The planner's parameters ([`caging_planner::plan::PlanParams`]); returns whether any changed.
pub fn params_panel(ui: &mut Ui, settings: &mut Settings) -> bool {
    let p = &mut settings.params;
    let before = p.clone();
    ui.heading("Parameters");
    egui::Grid::new("params").num_columns(2).show(ui, |ui| {
        let l = ui.label("pivots N");
        ui.add(DragValue::new(&mut p.pivots).range(3..=20_000).speed(1))
            .labelled_by(l.id);
        ui.end_row();
        let l = ui.label("min fingers");
        ui.add(DragValue::new(&mut p.min_fingers).range(3..=6))
            .labelled_by(l.id);
        ui.end_row();
        let l = ui.label("max fingers");
        ui.add(DragValue::new(&mut p.max_fingers).range(3..=6))
            .labelled_by(l.id);
        ui.end_row();
        let l = ui.label("finger radius");
        ui.add(
            DragValue::new(&mut p.finger_radius)
                .range(0.0..=f64::MAX)
                .speed(0.0005)
                .max_decimals(5),
        )
        .labelled_by(l.id);
        ui.end_row();
        let l = ui.label("solver");
        egui::ComboBox::from_id_salt("solver")
            .selected_text(p.solver.name())
            .show_ui(ui, |ui| {
                for k in [
                    SolverKind::Auto,
                    SolverKind::Exact,
                    SolverKind::Exhaustive,
                    SolverKind::Ga,
                ] {
                    ui.selectable_value(&mut p.solver, k, k.name());
                }
            })
            .response
            .labelled_by(l.id);
        ui.end_row();
        let l = ui.label("scatter");
        egui::ComboBox::from_id_salt("scatter")
            .selected_text(match p.scatter {
                ScatterKind::Perimeter => "perimeter",
                ScatterKind::PairwiseSum => "pairwise sum",
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut p.scatter, ScatterKind::Perimeter, "perimeter");
                ui.selectable_value(&mut p.scatter, ScatterKind::PairwiseSum, "pairwise sum");
            })
            .response
            .labelled_by(l.id);
        ui.end_row();
        let l = ui.label("seed");
        ui.add(DragValue::new(&mut p.seed)).labelled_by(l.id);
        ui.end_row();
    });
    tau_rule(ui, &mut p.tau);
    if p.solver.resolve(p.pivots) == SolverKind::Ga {
        egui::CollapsingHeader::new("GA")
            .default_open(true)
            .show(ui, |ui| {
                egui::Grid::new("ga").num_columns(2).show(ui, |ui| {
                    let l = ui.label("population");
                    ui.add(DragValue::new(&mut p.ga_population).range(4..=10_000))
                        .labelled_by(l.id);
                    ui.end_row();
                    let l = ui.label("generations");
                    ui.add(DragValue::new(&mut p.ga_generations).range(1..=100_000))
                        .labelled_by(l.id);
                    ui.end_row();
                    let l = ui.label("stagnation");
                    ui.add(DragValue::new(&mut p.ga_stagnation).range(1..=100_000))
                        .labelled_by(l.id);
                    ui.end_row();
                    let l = ui.label("crossover rate");
                    ui.add(
                        DragValue::new(&mut p.ga_crossover_rate)
                            .range(0.0..=1.0)
                            .speed(0.01),
                    )
                    .labelled_by(l.id);
                    ui.end_row();
                    let l = ui.label("mutation rate");
                    ui.add(
                        DragValue::new(&mut p.ga_mutation_rate)
                            .range(0.0..=1.0)
                            .speed(0.01),
                    )
                    .labelled_by(l.id);
                    ui.end_row();
                });
            });
    }
    if ui.button("Defaults").clicked() {
        *p = Default::default();
    }
    *p != before
}

fn tau_rule(ui: &mut Ui, tau: &mut TauRule) {
    let paper = matches!(tau, TauRule::Paper { .. });
    ui.horizontal(|ui| {
        ui.label("τ rule");
        if ui.selectable_label(!paper, "default").clicked() && paper {
            *tau = TauRule::default();
        }
        if ui.selectable_label(paper, "paper").clicked() && !paper {
            *tau = TauRule::Paper { px_per_unit: None };
        }
    });
    match tau {
        TauRule::Relative {
            alpha,
            min_fraction,
        } => {
            ui.horizontal(|ui| {
                let l = ui.label("α");
                ui.add(DragValue::new(alpha).range(0.0..=0.99).speed(0.01))
                    .labelled_by(l.id);
                let l = ui.label("min fraction");
                ui.add(DragValue::new(min_fraction).range(0.0..=1.0).speed(0.001))
                    .labelled_by(l.id);
            });
        }
        TauRule::Paper { px_per_unit } => {
            let mut custom = px_per_unit.is_some();
            ui.horizontal(|ui| {
                let l = ui.checkbox(&mut custom, "px per unit");
                if custom {
                    let v = px_per_unit.get_or_insert(525.0);
                    ui.add(DragValue::new(v).range(1e-6..=1e9))
                        .labelled_by(l.id);
                } else {
                    *px_per_unit = None;
                    ui.weak("(from the units)");
                }
            });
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
