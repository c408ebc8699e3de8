//! The right-hand panel: what the current stage computed, the plan's numbers, the teaching
//! verdict, the GA's generations with a plot, and Algorithm 1's candidate table.

use super::palette;
use super::panels::Command;
use super::replay::ReplayControls;
use super::session::Session;
use super::state::Settings;
use super::stepper::ViewStage;
use super::teaching::FingerSource;
use caging_planner::plan::PlanOutcome;
use egui::{RichText, Ui};
use egui_plot::{Legend, Line, Plot, VLine};

/// Sort order of the candidate table.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SortKey {
    /// Least scatter first (Algorithm 1's order).
    #[default]
    Scatter,
    /// Largest margin first.
    Margin,
    /// Lexicographic by pivots.
    Pivots,
}

/// Candidate table sorting (runtime).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TableSort {
    /// Column.
    pub key: SortKey,
    /// Reversed.
    pub reversed: bool,
}

/// Draws the inspector for `stage`.
pub fn inspector(
    ui: &mut Ui,
    session: &Session,
    settings: &mut Settings,
    sort: &mut TableSort,
    playing: bool,
    busy: bool,
    commands: &mut Vec<Command>,
) {
    let stage = settings.stage;
    ui.heading(format!("Stage: {}", stage.name()));
    ui.label(stage.describe());
    ui.separator();
    if let Some(e) = &session.plan_error {
        ui.colored_label(palette::LIMITING, format!("Cannot plan: {e}"));
    }
    let Some(a) = session.analysis.as_ref() else {
        return;
    };
    let r = &a.report;
    let u = &r.shape.units();
    match stage {
        ViewStage::Boundary => {
            ui.label(format!(
                "{} boundary points, length {:.6} {u}",
                r.cloud.len(),
                r.cloud.length()
            ));
            ui.label(format!("normals: {:?}", r.cloud.estimate));
            timing(ui, session, r.timing.boundary);
        }
        ViewStage::Pivots => {
            ui.label(format!(
                "{} pivots, step {:.6} {u}, finger radius {}",
                r.pivots.len(),
                r.pivots.step,
                r.pivots.finger_radius
            ));
            timing(ui, session, r.timing.pivots);
        }
        ViewStage::Hull => {
            let c = &r.convexified;
            ui.label(format!(
                "{} target: solidity {:.4}; simplified to {} points, hull of {} vertices",
                if c.convex {
                    "convex"
                } else {
                    "concave (planned on its hull, re-searched on its pockets)"
                },
                c.solidity,
                c.simplified.len(),
                c.hull.core.len()
            ));
            timing(ui, session, r.timing.convexify);
        }
        ViewStage::Cspace => {
            let d = &r.difference_body;
            ui.label(format!(
                "D: {} core vertices, radius {:.6} {u}, perimeter {:.6} {u}",
                d.core.len(),
                d.radius,
                d.perimeter()
            ));
            if let Some(p) = r.pivots.list.get(session.selected_pivot) {
                ui.label(format!(
                    "CC region of pivot {} at ({:.4}, {:.4})",
                    session.selected_pivot, p.position.x, p.position.y
                ));
            }
            ui.label(format!("pair table {0} × {0}", r.table.len()));
            timing(ui, session, r.timing.cspace);
        }
        ViewStage::Search => {
            attempts(ui, session);
            generations(ui, session, playing, commands);
            candidate_table(ui, session, sort, commands);
        }
        ViewStage::Research => {
            super::concave::research_panel(ui, session, commands);
        }
        ViewStage::Plan => {
            plan_summary(ui, session);
            ui.separator();
            teaching(ui, session, commands);
        }
        ViewStage::Verify => {
            teaching(ui, session, commands);
            ui.separator();
            verify_panel(ui, session, u.as_str(), playing, busy, commands);
        }
        ViewStage::Replay => {
            plan_summary(ui, session);
            ui.separator();
            replay_panel(ui, session, &mut settings.replay, playing, busy, commands);
        }
    }
}

/// Wall time of a stage (hidden for reproducible screenshots).
fn timing(ui: &mut Ui, session: &Session, ms: f64) {
    if session.show_timings {
        ui.label(format!("computed in {ms:.3} ms"));
    }
}

fn attempts(ui: &mut Ui, session: &Session) {
    let Some(a) = session.analysis.as_ref() else {
        return;
    };
    ui.strong("Algorithm 1");
    egui::Grid::new("attempts").striped(true).show(ui, |ui| {
        ui.label("fingers");
        ui.label("gmax");
        ui.label("τ");
        ui.label("accepted");
        if session.show_timings {
            ui.label("ms");
        }
        ui.end_row();
        for t in &a.report.attempts {
            ui.label(t.fingers.to_string());
            ui.label(
                t.global_max
                    .map_or("no closure".into(), |g| format!("{g:.6}")),
            );
            ui.label(t.threshold.map_or("–".into(), |t| format!("{:.6}", t.tau)));
            ui.label(if t.accepted { "yes" } else { "no" });
            if session.show_timings {
                ui.label(format!("{:.2}", t.millis));
            }
            ui.end_row();
        }
    });
    ui.label(format!("solver {}", a.report.solver.name()));
    timing(ui, session, a.report.timing.search);
}

fn generations(ui: &mut Ui, session: &Session, playing: bool, commands: &mut Vec<Command>) {
    let Some(a) = session.analysis.as_ref() else {
        return;
    };
    ui.separator();
    ui.strong("GA generations");
    if a.generations.is_empty() {
        ui.label(format!(
            "The {} solver has no generations; pick solver `ga` to watch the GA.",
            a.report.solver.name()
        ));
        return;
    }
    let last = a.generations.len() - 1;
    let g = session.generation.min(last);
    super::panels::generation_controls(ui, g, last, playing, commands);
    let rep = &a.generations[g];
    let phase = match rep.phase {
        caging_planner::search::ga::Phase::MaxMargin => "largest margin".to_string(),
        caging_planner::search::ga::Phase::MinScatter { threshold } => {
            format!("least scatter above τ = {threshold:.6}")
        }
    };
    ui.label(format!(
        "{} fingers, {phase}: best margin {:.6}, mean {:.6}, diversity {:.2}",
        rep.fingers, rep.best_margin, rep.mean_margin, rep.diversity
    ));
    let best: Vec<[f64; 2]> = a
        .generations
        .iter()
        .filter(|r| r.best_margin.is_finite())
        .map(|r| [r.index as f64, r.best_margin])
        .collect();
    let mean: Vec<[f64; 2]> = a
        .generations
        .iter()
        .filter(|r| r.mean_margin.is_finite())
        .map(|r| [r.index as f64, r.mean_margin])
        .collect();
    Plot::new("ga_plot")
        .height(160.0)
        .legend(Legend::default())
        .x_axis_label("generation")
        .show(ui, |p| {
            p.line(Line::new("best margin", best));
            p.line(Line::new("mean margin", mean));
            p.vline(VLine::new("shown", rep.index as f64));
        });
}

fn candidate_table(
    ui: &mut Ui,
    session: &Session,
    sort: &mut TableSort,
    commands: &mut Vec<Command>,
) {
    let Some(a) = session.analysis.as_ref() else {
        return;
    };
    ui.separator();
    ui.strong("Candidate set D (margin > τ)");
    let rows = match &a.candidates {
        Ok(r) => r,
        Err(why) => {
            ui.label(why.as_str());
            return;
        }
    };
    ui.label(format!(
        "{} sets shown (least scatter first; click a row to show it)",
        rows.len()
    ));
    let mut order: Vec<usize> = (0..rows.len()).collect();
    match sort.key {
        SortKey::Scatter => {}
        SortKey::Margin => order.sort_by(|&x, &y| rows[y].margin.total_cmp(&rows[x].margin)),
        SortKey::Pivots => order.sort_by(|&x, &y| rows[x].fingers.cmp(&rows[y].fingers)),
    }
    if sort.reversed {
        order.reverse();
    }
    let header = |ui: &mut Ui, sort: &mut TableSort, key: SortKey, label: &str| {
        let arrow = if sort.key == key {
            if sort.reversed {
                " ^"
            } else {
                " v"
            }
        } else {
            ""
        };
        if ui.button(format!("{label}{arrow}")).clicked() {
            *sort = TableSort {
                key,
                reversed: sort.key == key && !sort.reversed,
            };
        }
    };
    egui::ScrollArea::vertical()
        .max_height(260.0)
        .id_salt("candidates")
        .show(ui, |ui| {
            egui::Grid::new("candidates_grid")
                .striped(true)
                .show(ui, |ui| {
                    header(ui, sort, SortKey::Pivots, "pivots");
                    header(ui, sort, SortKey::Margin, "margin");
                    header(ui, sort, SortKey::Scatter, "scatter");
                    ui.end_row();
                    for &i in &order {
                        let c = &rows[i];
                        let text = format!("{:?}", c.fingers);
                        if ui
                            .selectable_label(session.candidate == Some(i), text)
                            .clicked()
                        {
                            commands.push(Command::ShowCandidate(i));
                        }
                        ui.label(format!("{:.6}", c.margin));
                        ui.label(format!("{:.6}", c.scatter));
                        ui.end_row();
                    }
                });
        });
}

fn plan_summary(ui: &mut Ui, session: &Session) {
    let Some(a) = session.analysis.as_ref() else {
        return;
    };
    let r = &a.report;
    let u = &r.shape.units();
    match &r.outcome {
        PlanOutcome::Caged(p) => {
            ui.label(RichText::new(format!("plan margin b = {:.6} {u}", p.margin)).strong());
            ui.label(format!(
                "{} fingers, scatter {:.6} {u}, τ {:.6}, gmax {:.6}",
                p.fingers.len(),
                p.scatter,
                p.tau,
                p.global_max
            ));
            ui.label(format!("solver {}", r.solver.name()));
            if let Some(text) = super::concave::summary(r) {
                let certified = r.concave.as_ref().is_some_and(|c| c.certified);
                ui.colored_label(
                    if certified {
                        super::concave::RESEARCHED
                    } else {
                        palette::LIMITING
                    },
                    text,
                );
            }
            timing(ui, session, r.timing.total);
        }
        PlanOutcome::NoCage { reason, .. } => {
            ui.colored_label(palette::LIMITING, format!("No cage: {reason}"));
        }
    }
}

fn teaching(ui: &mut Ui, session: &Session, commands: &mut Vec<Command>) {
    let Some(f) = session.fingers.as_ref() else {
        return;
    };
    let u = &session.shape.units();
    ui.strong("Shown fingers");
    ui.label(match f.source {
        FingerSource::Plan => "the plan's fingers (drag one to move it)".to_string(),
        FingerSource::Candidate(i) => format!("candidate row {i}"),
        FingerSource::Dragged => "moved by hand".to_string(),
    });
    let e = &f.geometry.evaluation;
    ui.label(
        RichText::new(match e.margin {
            Some(m) => format!("shown margin b = {m:.6} {u}"),
            None => "shown margin: none (no closure)".to_string(),
        })
        .strong(),
    );
    ui.label(format!("closure: {}", if e.closure { "yes" } else { "no" }));
    let verdict = f.verdict();
    let color = if matches!(verdict, super::teaching::Verdict::Caged { .. }) {
        egui::Color32::LIGHT_GREEN
    } else {
        palette::LIMITING
    };
    ui.colored_label(color, verdict.sentence(u.as_str()));
    egui::Grid::new("finger_margins")
        .striped(true)
        .show(ui, |ui| {
            ui.label("finger");
            ui.label("a_k");
            ui.label("slack to next");
            ui.end_row();
            for (k, m) in e.finger_margins.iter().enumerate() {
                let limiting = k == e.limiting_pair;
                ui.colored_label(palette::finger_color(k), format!("finger {k}"));
                ui.label(format!("{m:.6}"));
                let s = RichText::new(format!("{:.6}", e.pair_slacks[k]));
                ui.label(if limiting {
                    s.color(palette::LIMITING).strong()
                } else {
                    s
                });
                ui.end_row();
            }
        });
    if f.source != FingerSource::Plan && ui.button("Reset to the plan").clicked() {
        commands.push(Command::ResetFingers);
    }
}

fn replay_panel(
    ui: &mut Ui,
    session: &Session,
    c: &mut ReplayControls,
    playing: bool,
    busy: bool,
    commands: &mut Vec<Command>,
) {
    ui.strong("Physics replay");
    egui::Grid::new("replay_controls")
        .num_columns(2)
        .show(ui, |ui| {
            let l = ui.label("ω (offset / b)");
            ui.add(egui::Slider::new(&mut c.omega, 0.0..=0.95))
                .labelled_by(l.id);
            ui.end_row();
            let l = ui.label("translation error (× size/10)");
            ui.add(egui::Slider::new(&mut c.translation, 0.0..=0.5))
                .labelled_by(l.id);
            ui.end_row();
            let l = ui.label("rotation error (°)");
            ui.add(egui::Slider::new(&mut c.rotation_deg, 0.0..=15.0))
                .labelled_by(l.id);
            ui.end_row();
            let l = ui.label("scale error");
            ui.add(egui::Slider::new(&mut c.scale, 0.0..=0.2))
                .labelled_by(l.id);
            ui.end_row();
            let l = ui.label("seed");
            ui.add(egui::DragValue::new(&mut c.seed)).labelled_by(l.id);
            ui.end_row();
        });
    if ui
        .add_enabled(
            !busy
                && session
                    .analysis
                    .as_ref()
                    .is_some_and(|a| a.report.plan().is_some()),
            egui::Button::new("Run replay"),
        )
        .clicked()
    {
        commands.push(Command::RunReplay);
    }
    match &session.replay {
        None => {
            ui.label(if busy { "replaying…" } else { "not run yet" });
        }
        Some(Err(e)) => {
            ui.colored_label(palette::LIMITING, format!("Replay failed: {e}"));
        }
        Some(Ok(run)) => {
            let color = if run.escaped() {
                palette::LIMITING
            } else {
                egui::Color32::LIGHT_GREEN
            };
            ui.colored_label(color, format!("verdict: {}", run.verdict));
            if run.replanned {
                ui.small(format!(
                    "planned again with fingers of radius {} (the replay needs real fingers)",
                    run.finger_radius
                ));
            }
            let end = run.result.frames.last().map_or(0.0, |f| f.time);
            let mut t = session.replay_time.min(end);
            ui.horizontal(|ui| {
                if ui
                    .button(if playing { "pause" } else { "play" })
                    .on_hover_text("Space")
                    .clicked()
                {
                    commands.push(Command::ToggleReplay);
                }
                let l = ui.label("time (s)");
                if ui
                    .add(egui::Slider::new(&mut t, 0.0..=end))
                    .labelled_by(l.id)
                    .changed()
                {
                    commands.push(Command::ScrubReplay(t));
                }
            });
            let l = ui.label("speed");
            ui.add(egui::Slider::new(&mut c.speed, 0.05..=4.0).logarithmic(true))
                .labelled_by(l.id);
            ui.label(format!(
                "{} frames, {} steps",
                run.result.frames.len(),
                run.result.steps
            ));
        }
    }
}

/// The verify stage: the certified SE(2) verdict of the shown fingers, its margins, the θ slider
/// and the escape path's player.
fn verify_panel(
    ui: &mut Ui,
    session: &Session,
    u: &str,
    playing: bool,
    busy: bool,
    commands: &mut Vec<Command>,
) {
    ui.strong("Certified SE(2) verifier (the true object, translations and rotations)");
    if ui
        .add_enabled(
            !busy && session.fingers.is_some(),
            egui::Button::new("Verify again"),
        )
        .clicked()
    {
        commands.push(Command::RunVerify);
    }
    match &session.verify {
        None => {
            ui.label(if busy {
                "verifying…"
            } else {
                "not verified yet"
            });
        }
        Some(Err(e)) => {
            ui.colored_label(palette::LIMITING, format!("Verification failed: {e}"));
        }
        Some(Ok(run)) => {
            let color = if run.json.verdict == "caged" {
                egui::Color32::LIGHT_GREEN
            } else {
                palette::LIMITING
            };
            ui.colored_label(color, RichText::new(run.sentence(u)).strong());
            for line in run.margins(u) {
                ui.label(line);
            }
            ui.label(format!(
                "M = {} slices, δ = {:.6} {u}, ρ = {:.6} {u}",
                run.json.slices, run.json.delta, run.json.rho
            ));
            timing(ui, session, run.json.ms);
            let n = run.slices.len();
            if n > 0 {
                let mut k = session.verify_slice.min(n - 1);
                let l = ui.label("slice k (θ_k)");
                if ui
                    .add(egui::Slider::new(&mut k, 0..=n - 1))
                    .labelled_by(l.id)
                    .changed()
                {
                    commands.push(Command::SetVerifySlice(k));
                }
                let s = &run.slices[k];
                ui.label(format!(
                    "θ = {:.2}°: {}",
                    s.theta.to_degrees(),
                    if s.start_outside {
                        "the start is in the unbounded free cell"
                    } else if s.start_cell.is_some() {
                        "the start's free cell is drawn in green"
                    } else {
                        "the start touches or lies in an obstacle here (fingers at contact)"
                    }
                ));
            }
            if run.json.escape_path.is_some() {
                let mut t = session.verify_progress;
                ui.horizontal(|ui| {
                    if ui
                        .button(if playing { "pause" } else { "play escape" })
                        .on_hover_text("Space")
                        .clicked()
                    {
                        commands.push(Command::ToggleVerifyPath);
                    }
                    let l = ui.label("along the path");
                    if ui
                        .add(egui::Slider::new(&mut t, 0.0..=1.0))
                        .labelled_by(l.id)
                        .changed()
                    {
                        commands.push(Command::ScrubVerifyPath(t));
                    }
                });
            }
        }
    }
}
