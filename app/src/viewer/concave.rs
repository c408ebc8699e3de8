//! The paper's Fig. 6 for concave targets: the pockets shaded under their bridges, the hull
//! plan's fingers and the re-searched fingers in two colours with an arrow from where each
//! started, and the text of what was certified on the true object. (The original boundary and
//! the hull are drawn by the canvas in their own colours.)
//!
//! The `research` stage shows the search over pocket candidates itself, from the planner's
//! trace ([`caging_planner::concave::Research::trials`], the combinations in the order the
//! search met them, each with its fate): per re-searched hull plan, per bridged finger the
//! candidates tried, and combination by combination what became of it; the canvas draws the
//! current combination.

use super::canvas::ToScreen;
use super::panels::Command;
use super::session::Session;
use caging_planner::concave::{ConcaveReport, Fate, Research, Trial};
use caging_planner::plan::{PlanOutcome, PlanReport};
use caging_planner::Vec2;
use egui::{epaint::Mesh, Color32, Painter, RichText, Shape, Stroke, Ui};

/// Pockets, fill.
pub const POCKET_FILL: Color32 = Color32::from_rgba_premultiplied(0, 60, 70, 90);
/// Pockets, the bridge across each.
pub const BRIDGE: Color32 = Color32::from_rgb(0, 200, 220);
/// Where the hull plan put a finger.
pub const HULL_FINGER: Color32 = Color32::from_rgb(120, 160, 255);
/// A finger re-searched into a pocket.
pub const RESEARCHED: Color32 = Color32::from_rgb(255, 0, 200);
/// A finger left touching air.
pub const AIR: Color32 = Color32::from_rgb(255, 70, 70);

/// A pocket candidate not in the current combination.
pub const CANDIDATE: Color32 = Color32::from_rgb(0, 150, 165);
/// A combination that escapes (or is not in equilibrium, or collides).
pub const REJECTED: Color32 = Color32::from_rgb(255, 150, 60);
/// A combination neither certified nor refuted.
pub const UNDECIDED: Color32 = Color32::from_rgb(230, 220, 80);
/// A combination never verified.
pub const NOT_TRIED: Color32 = Color32::from_gray(150);

/// The colour of a fate (the chosen set is drawn as a re-searched finger).
pub fn fate_color(f: &Fate) -> Color32 {
    match f {
        Fate::Chosen { .. } => RESEARCHED,
        Fate::Undecided { .. } | Fate::Translates { undecided: true } => UNDECIDED,
        Fate::NotTried => NOT_TRIED,
        _ => REJECTED,
    }
}

/// A fate in words, with its slicing.
pub fn fate_text(f: &Fate) -> String {
    match f {
        Fate::Escapes { slices } | Fate::Undecided { slices } | Fate::Chosen { slices }
            if *slices > 0 =>
        {
            format!("{} (M = {slices})", f.name())
        }
        _ => f.name().to_string(),
    }
}

/// The re-search shown: `session.research` clamped to those of the report.
pub fn shown_research(r: &PlanReport, index: usize) -> Option<(usize, &(usize, Research))> {
    let c = r.concave.as_ref()?;
    let i = index.min(c.researches.len().checked_sub(1)?);
    Some((i, &c.researches[i]))
}

/// The finger centres of `trial` of `research`: the hull plan's, the movable fingers at
/// their candidates.
pub fn trial_positions(c: &ConcaveReport, research: &Research, trial: &Trial) -> Vec<Vec2> {
    let mut pos: Vec<Vec2> = research.fingers.iter().map(|f| f.started_at).collect();
    for (j, &k) in research.movable.iter().enumerate() {
        let f = &research.fingers[k];
        if let Some(cand) = f
            .pocket
            .and_then(|p| c.candidates.get(p))
            .and_then(|l| l.get(trial.choice[j]))
        {
            pos[k] = cand.position;
        }
    }
    pos
}

/// The research stage's canvas: every candidate of the pockets of the bridged fingers, the
/// current combination's fingers (moved ones in the fate's colour, with an arrow from their
/// hull position), the others where the hull plan put them.
pub fn paint_trial(painter: &Painter, t: &ToScreen, r: &PlanReport, research: usize, trial: usize) {
    let Some(c) = r.concave.as_ref() else {
        return;
    };
    let Some((_, (_, res))) = shown_research(r, research) else {
        return;
    };
    for &k in &res.movable {
        if let Some(list) = res.fingers[k].pocket.and_then(|p| c.candidates.get(p)) {
            for cand in list {
                painter.circle_filled(t.to_screen(cand.position), 2.0, CANDIDATE);
            }
        }
    }
    let radius = (r.pivots.finger_radius as f32 * t.scale).max(5.0);
    let Some(tr) = res
        .trials
        .get(trial.min(res.trials.len().saturating_sub(1)))
    else {
        for f in &res.fingers {
            painter.circle_stroke(t.to_screen(f.started_at), radius, Stroke::new(2.0, AIR));
        }
        return;
    };
    let pos = trial_positions(c, res, tr);
    let colour = fate_color(&tr.fate);
    for (k, f) in res.fingers.iter().enumerate() {
        let end = t.to_screen(pos[k]);
        if res.movable.contains(&k) {
            let start = t.to_screen(f.started_at);
            painter.circle_stroke(start, 5.0, Stroke::new(1.5, HULL_FINGER));
            painter.arrow(start, end - start, Stroke::new(1.0, colour));
            painter.circle_filled(end, radius, colour.gamma_multiply(0.5));
            painter.circle_stroke(end, radius, Stroke::new(2.0, colour));
        } else {
            let c = if f.on_object { HULL_FINGER } else { AIR };
            painter.circle_stroke(end, radius, Stroke::new(2.0, c));
        }
    }
}

/// The research stage's panel: the hull plans re-searched, per bridged finger its candidates,
/// and the combinations one by one (slider and list) with their fates.
pub fn research_panel(ui: &mut Ui, session: &Session, commands: &mut Vec<Command>) {
    let Some(a) = session.analysis.as_ref() else {
        return;
    };
    let r = &a.report;
    let Some(c) = r.concave.as_ref() else {
        ui.label("A convex target: planned on its hull, nothing to re-search.");
        return;
    };
    if c.researches.is_empty() {
        ui.label(format!("No hull plan was re-searched: {}", c.note));
        return;
    }
    let Some((ri, (n, res))) = shown_research(r, session.research) else {
        return;
    };
    ui.horizontal(|ui| {
        ui.label("hull plan");
        for (i, (fingers, rr)) in c.researches.iter().enumerate() {
            let label = format!(
                "{fingers} fingers{}",
                if rr.certified { ", certified" } else { "" }
            );
            if ui.selectable_label(i == ri, label).clicked() {
                commands.push(Command::SetTrial {
                    research: i,
                    trial: 0,
                });
            }
        }
    });
    ui.label(format!(
        "{n} fingers: {} combinations, {} in equilibrium, {} verifier calls ({} SE(2)), {}",
        res.combinations,
        res.in_equilibrium,
        res.verifications,
        res.se2_verifications,
        if res.certified {
            "certified".to_string()
        } else {
            res.note.clone().unwrap_or_default()
        }
    ));
    if res.capped {
        ui.colored_label(REJECTED, "the verifier cap stopped this search");
    }
    if res.movable.is_empty() {
        ui.label(if res.air.is_empty() {
            "every finger of the hull plan touches the object: nothing to re-search"
        } else {
            "the fingers touching air have no pocket candidates"
        });
    }
    ui.separator();
    ui.strong("Bridged fingers and their candidates");
    for (j, &k) in res.movable.iter().enumerate() {
        let f = &res.fingers[k];
        let total = f
            .pocket
            .and_then(|p| c.candidates.get(p))
            .map_or(0, Vec::len);
        let mut tried: Vec<usize> = res
            .trials
            .iter()
            .filter(|t| !matches!(t.fate, Fate::NotTried | Fate::NotInEquilibrium))
            .map(|t| t.choice[j])
            .collect();
        tried.sort_unstable();
        tried.dedup();
        ui.label(format!(
            "finger {k} (pocket {}): {total} candidates, {} verified: {}",
            f.pocket.map_or("–".into(), |p| p.to_string()),
            tried.len(),
            tried
                .iter()
                .map(|i| i.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    if res.trials.is_empty() {
        return;
    }
    ui.separator();
    let last = res.trials.len() - 1;
    let mut ti = session.trial.min(last);
    ui.horizontal(|ui| {
        if ui.button("<").clicked() && ti > 0 {
            commands.push(Command::SetTrial {
                research: ri,
                trial: ti - 1,
            });
        }
        if ui
            .add(egui::Slider::new(&mut ti, 0..=last).text("combination"))
            .changed()
        {
            commands.push(Command::SetTrial {
                research: ri,
                trial: ti,
            });
        }
        if ui.button(">").clicked() && ti < last {
            commands.push(Command::SetTrial {
                research: ri,
                trial: ti + 1,
            });
        }
    });
    let tr = &res.trials[ti];
    ui.label(
        RichText::new(format!(
            "combination {ti}: {}{}",
            fate_text(&tr.fate),
            if tr.refined { ", refined" } else { "" }
        ))
        .color(fate_color(&tr.fate))
        .strong(),
    );
    ui.label(format!(
        "candidates {:?}, scatter {:.6} {}",
        tr.choice,
        tr.scatter,
        r.shape.units()
    ));
    egui::ScrollArea::vertical()
        .max_height(260.0)
        .show(ui, |ui| {
            egui::Grid::new("trials").striped(true).show(ui, |ui| {
                ui.label("#");
                ui.label("candidates");
                ui.label("scatter");
                ui.label("fate");
                ui.end_row();
                for (i, t) in res.trials.iter().enumerate().take(TRIAL_ROWS) {
                    if ui.selectable_label(i == ti, i.to_string()).clicked() {
                        commands.push(Command::SetTrial {
                            research: ri,
                            trial: i,
                        });
                    }
                    ui.label(format!("{:?}", t.choice));
                    ui.label(format!("{:.6}", t.scatter));
                    ui.colored_label(fate_color(&t.fate), fate_text(&t.fate));
                    ui.end_row();
                }
            });
            if res.trials.len() > TRIAL_ROWS {
                ui.label(format!(
                    "… {} more (the slider reaches them)",
                    res.trials.len() - TRIAL_ROWS
                ));
            }
        });
}

/// Rows of the combination list (the slider reaches every combination).
pub const TRIAL_ROWS: usize = 200;

/// Triangles of a simple polygon by ear clipping (either orientation).
fn triangulate(p: &[Vec2]) -> Vec<[usize; 3]> {
    let n = p.len();
    if n < 3 {
        return Vec::new();
    }
    let area: f64 = (0..n)
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % n]);
            a.x * b.y - b.x * a.y
        })
        .sum();
    let s = area.signum();
    let cross = |a: Vec2, b: Vec2, c: Vec2| s * ((b - a).x * (c - a).y - (b - a).y * (c - a).x);
    let mut idx: Vec<usize> = (0..n).collect();
    let mut out = Vec::new();
    let mut guard = 0;
    while idx.len() > 3 && guard < 4 * n * n {
        guard += 1;
        let m = idx.len();
        let mut clipped = false;
        for k in 0..m {
            let (i0, i1, i2) = (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
            let (a, b, c) = (p[i0], p[i1], p[i2]);
            if cross(a, b, c) <= 0.0 {
                continue;
            }
            let inside = idx.iter().any(|&j| {
                j != i0
                    && j != i1
                    && j != i2
                    // On the ear's boundary counts as inside: a reflex vertex on the
                    // diagonal would otherwise let the ear cut through the polygon.
                    && cross(a, b, p[j]) >= 0.0
                    && cross(b, c, p[j]) >= 0.0
                    && cross(c, a, p[j]) >= 0.0
            });
            if !inside {
                out.push([i0, i1, i2]);
                idx.remove(k);
                clipped = true;
                break;
            }
        }
        if !clipped {
            break;
        }
    }
    if idx.len() == 3 {
        out.push([idx[0], idx[1], idx[2]]);
    }
    out
}

/// Paints the pockets (shaded, bridge drawn) of `c`.
pub fn paint_pockets(painter: &Painter, t: &ToScreen, c: &ConcaveReport) {
    for p in &c.pockets {
        let mut mesh = Mesh::default();
        for q in &p.boundary {
            mesh.colored_vertex(t.to_screen(*q), POCKET_FILL);
        }
        for [a, b, d] in triangulate(&p.boundary) {
            mesh.add_triangle(a as u32, b as u32, d as u32);
        }
        painter.add(Shape::mesh(mesh));
        painter.line_segment(
            [t.to_screen(p.bridge[0]), t.to_screen(p.bridge[1])],
            Stroke::new(1.0, BRIDGE),
        );
    }
}

/// Paints the hull fingers and the re-searched ones with an arrow from where each started.
pub fn paint_researched(painter: &Painter, t: &ToScreen, r: &PlanReport) {
    let PlanOutcome::Caged(plan) = &r.outcome else {
        return;
    };
    for f in &plan.fingers {
        let start = t.to_screen(r.pivots.list[f.pivot].position);
        let end = t.to_screen(f.position);
        if f.researched {
            painter.circle_stroke(start, 5.0, Stroke::new(1.5, HULL_FINGER));
            painter.arrow(start, end - start, Stroke::new(1.5, RESEARCHED));
            painter.circle_stroke(end, 7.0, Stroke::new(2.0, RESEARCHED));
        } else if !f.on_object {
            painter.circle_stroke(end, 7.0, Stroke::new(2.0, AIR));
        }
    }
}

/// The plan text of a concave target: what was certified on the true object, and its margins.
pub fn summary(r: &PlanReport) -> Option<String> {
    let c = r.concave.as_ref()?;
    let u = r.shape.units();
    let f = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.6} {u}"));
    let m = c.margins.as_ref();
    Some(format!(
        "{}\nb_hull {} (the hull's); true object: d_t {}, d* {}",
        c.note,
        f(c.b_hull),
        f(m.and_then(|m| m.d_t.as_ref()).map(|b| b.caged)),
        f(m.and_then(|m| m.d_star.as_ref()).map(|b| b.caged)),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_l_is_cut_into_four_triangles() {
        let l = [
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 2.0),
            Vec2::new(0.0, 2.0),
        ];
        let tris = triangulate(&l);
        assert_eq!(tris.len(), 4);
        let area: f64 = tris
            .iter()
            .map(|[a, b, c]| {
                let (a, b, c) = (l[*a], l[*b], l[*c]);
                0.5 * ((b - a).x * (c - a).y - (b - a).y * (c - a).x).abs()
            })
            .sum();
        assert!((area - 3.0).abs() < 1e-12);
    }
}
