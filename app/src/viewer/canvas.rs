//! The canvas: the model in world coordinates (the shape's units, y up) drawn through one
//! [`ToScreen`] transform, with pan (drag empty space), zoom (scroll, pinch), fit (double-click),
//! toggleable layers, hover read-outs and finger dragging (teaching mode).
//!
//! Drawing reads the session; interaction returns [`Command`]s the app applies after the frame.

use super::palette;
use super::panels::Command;
use super::session::Session;
use super::state::{Layers, Settings};
use super::stepper::ViewStage;
use caging_planner::cspace::cc_region;
use caging_planner::kernel::Vec2;
use egui::{Align2, Color32, FontId, Painter, Pos2, Rect, Sense, Shape, Stroke};

/// World → screen: `screen = rect centre + (p − centre) · scale`, y flipped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToScreen {
    /// Screen point of the view centre.
    pub origin: Pos2,
    /// World point at the view centre.
    pub center: Vec2,
    /// Pixels per world unit.
    pub scale: f32,
}

impl ToScreen {
    /// Screen position of world point `p`.
    pub fn to_screen(&self, p: Vec2) -> Pos2 {
        Pos2::new(
            self.origin.x + ((p.x - self.center.x) as f32) * self.scale,
            self.origin.y - ((p.y - self.center.y) as f32) * self.scale,
        )
    }

    /// World point under screen position `q`.
    pub fn to_world(&self, q: Pos2) -> Vec2 {
        Vec2::new(
            self.center.x + f64::from((q.x - self.origin.x) / self.scale),
            self.center.y - f64::from((q.y - self.origin.y) / self.scale),
        )
    }

    /// A world length in pixels.
    pub fn len(&self, l: f64) -> f32 {
        l as f32 * self.scale
    }
}

/// Pan/zoom and drag state of the canvas (runtime only).
#[derive(Clone, Debug, Default)]
pub struct CanvasView {
    /// World point at the centre, pixels per unit; `None` fits the shape on the next frame.
    pub view: Option<(Vec2, f32)>,
    /// Finger being dragged.
    pub dragging: Option<usize>,
    /// The transform of the last frame (tests and the PNG export use it).
    pub last: Option<(Rect, ToScreen)>,
}

/// Pick radius in pixels for hovering and grabbing.
const PICK_PX: f32 = 12.0;

impl CanvasView {
    /// Forgets the view so the next frame fits the shape.
    pub fn refit(&mut self) {
        self.view = None;
    }

    /// Screen position of finger `k` in the last frame.
    pub fn finger_screen_pos(&self, session: &Session, k: usize) -> Option<Pos2> {
        let (_, t) = self.last?;
        Some(t.to_screen(session.fingers.as_ref()?.list.get(k)?.position))
    }

    /// Draws the canvas in `ui`'s remaining space and handles its input.
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        session: &Session,
        settings: &Settings,
        commands: &mut Vec<Command>,
    ) {
        let rect = ui.available_rect_before_wrap();
        let response = ui.allocate_rect(rect, Sense::click_and_drag());
        let (center, scale) = *self.view.get_or_insert_with(|| fit(session, rect));
        let mut t = ToScreen {
            origin: rect.center(),
            center,
            scale,
        };
        self.interact(ui, &response, &mut t, session, settings, commands);
        self.view = Some((t.center, t.scale));
        self.last = Some((rect, t));
        let painter = ui.painter_at(rect);
        painter.rect_filled(rect, 0.0, Color32::from_gray(24));
        paint(&painter, &t, session, &settings.layers, settings.stage);
        if let Some(pos) = response.hover_pos() {
            if let Some(text) = hover_text(&t, session, settings, pos) {
                paint_tooltip(&painter, pos, &text);
            }
        }
        paint_legend(&painter, rect, session, settings);
    }

    fn interact(
        &mut self,
        ui: &egui::Ui,
        response: &egui::Response,
        t: &mut ToScreen,
        session: &Session,
        settings: &Settings,
        commands: &mut Vec<Command>,
    ) {
        let fingers_shown = settings.stage >= ViewStage::Plan && settings.layers.fingers;
        if response.drag_started_by(egui::PointerButton::Primary) && fingers_shown {
            if let Some(p) = response.interact_pointer_pos() {
                self.dragging = nearest_finger(t, session, p);
            }
        }
        if response.dragged() {
            match (self.dragging, response.interact_pointer_pos()) {
                (Some(k), Some(p)) => {
                    let shift = ui.input(|i| i.modifiers.shift);
                    commands.push(Command::DragFinger {
                        k,
                        world: t.to_world(p),
                        snap: settings.snap_to_boundary != shift,
                    });
                }
                _ => {
                    let d = response.drag_delta();
                    t.center.x -= f64::from(d.x / t.scale);
                    t.center.y += f64::from(d.y / t.scale);
                }
            }
        }
        if response.drag_stopped() {
            self.dragging = None;
        }
        if response.double_clicked() {
            let (c, s) = fit(session, response.rect);
            t.center = c;
            t.scale = s;
        } else if response.clicked() {
            if let Some(p) = response.interact_pointer_pos() {
                if let Some(k) = nearest_finger(t, session, p).filter(|_| fingers_shown) {
                    commands.push(Command::SelectFinger(k));
                } else if let Some(i) =
                    nearest_pivot(t, session, p).filter(|_| settings.stage >= ViewStage::Pivots)
                {
                    commands.push(Command::SelectPivot(i));
                }
            }
        }
        if response.hovered() {
            let (scroll, zoom, pointer) = ui.input(|i| {
                (
                    i.smooth_scroll_delta.y,
                    i.zoom_delta(),
                    i.pointer.hover_pos(),
                )
            });
            let factor = zoom * (scroll * 0.002).exp();
            if (factor - 1.0).abs() > 1e-4 {
                let anchor = pointer.unwrap_or(t.origin);
                let w = t.to_world(anchor);
                t.scale = (t.scale * factor).clamp(1e-3, 1e9);
                // Keep the world point under the pointer in place.
                let after = t.to_world(anchor);
                t.center += w - after;
            }
        }
    }
}

/// A view that shows the object with its CC regions' neighbourhood.
fn fit(session: &Session, rect: Rect) -> (Vec2, f32) {
    let pts = session.shape.outer_polygon(96);
    let (mut lo, mut hi) = (pts[0], pts[0]);
    for p in &pts {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let r = session
        .analysis
        .as_ref()
        .map_or(0.0, |a| a.report.params.finger_radius);
    let size = (hi - lo).add_scalar(2.0 * r);
    let scale = (rect.width() / size.x.max(1e-12) as f32)
        .min(rect.height() / size.y.max(1e-12) as f32)
        * 0.42;
    ((lo + hi) / 2.0, scale.max(1e-3))
}

fn nearest_finger(t: &ToScreen, session: &Session, p: Pos2) -> Option<usize> {
    let f = session.fingers.as_ref()?;
    nearest(f.list.iter().map(|f| t.to_screen(f.position)), p)
}

fn nearest_pivot(t: &ToScreen, session: &Session, p: Pos2) -> Option<usize> {
    let a = session.analysis.as_ref()?;
    nearest(
        a.report.pivots.list.iter().map(|q| t.to_screen(q.position)),
        p,
    )
}

fn nearest(points: impl Iterator<Item = Pos2>, p: Pos2) -> Option<usize> {
    points
        .enumerate()
        .map(|(i, q)| (i, q.distance(p)))
        .filter(|(_, d)| *d <= PICK_PX)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

fn closed(t: &ToScreen, pts: &[Vec2], stroke: Stroke) -> Shape {
    Shape::closed_line(pts.iter().map(|p| t.to_screen(*p)).collect(), stroke)
}

/// Paints every visible layer of `session` at `stage`.
pub fn paint(
    painter: &Painter,
    t: &ToScreen,
    session: &Session,
    layers: &Layers,
    stage: ViewStage,
) {
    let on = |flag: bool, from: ViewStage| flag && stage >= from;
    let shape = &session.shape;
    let analysis = session.analysis.as_ref();
    let err = analysis.map_or(1e-3, |a| {
        2e-3 * a.report.difference_body.perimeter().max(f64::MIN_POSITIVE)
    });

    if let Some(a) = analysis {
        let d = &a.report.difference_body;
        if on(layers.difference_body, ViewStage::Cspace) {
            painter.add(closed(
                t,
                &d.sampled(err),
                Stroke::new(1.0, palette::DIFFERENCE_BODY.gamma_multiply(0.6)),
            ));
            painter.text(
                t.to_screen(Vec2::zeros()),
                Align2::CENTER_CENTER,
                "D",
                FontId::proportional(12.0),
                palette::DIFFERENCE_BODY,
            );
        }
        if on(layers.cc, ViewStage::Cspace) && stage < ViewStage::Research {
            if let Some(p) = a.report.pivots.list.get(session.selected_pivot) {
                painter.add(closed(
                    t,
                    &cc_region(d, p.position, err),
                    Stroke::new(1.5, palette::CC),
                ));
            }
        }
        if on(layers.cc, ViewStage::Plan) && stage == ViewStage::Plan {
            paint_cc(painter, t, session, err);
        }
        if on(layers.hull, ViewStage::Hull) {
            let hull = &a.report.convexified.hull;
            painter.add(closed(
                t,
                &hull.sampled(err),
                Stroke::new(1.5, palette::HULL),
            ));
            if !a.report.convexified.convex {
                painter.add(closed(
                    t,
                    &a.report.convexified.simplified,
                    Stroke::new(1.0, palette::HULL.gamma_multiply(0.5)),
                ));
            }
        }
    }
    if on(layers.outline, ViewStage::Boundary) {
        painter.add(closed(
            t,
            &shape.outer_polygon(96),
            Stroke::new(2.0, palette::OUTLINE),
        ));
        for h in shape.holes() {
            painter.add(closed(t, h, Stroke::new(1.0, palette::OUTLINE)));
        }
    }
    let Some(a) = analysis else { return };
    let r = &a.report;
    if on(layers.cloud, ViewStage::Boundary) {
        for p in &r.cloud.points {
            painter.circle_filled(t.to_screen(*p), 1.5, palette::CLOUD);
        }
    }
    if on(layers.normals, ViewStage::Boundary) {
        let len = 18.0;
        let stroke = Stroke::new(1.0, palette::NORMALS);
        for (p, n) in r.cloud.points.iter().zip(&r.cloud.normals) {
            let s = t.to_screen(*p);
            painter.line_segment([s, s + egui::vec2(n.x as f32, -n.y as f32) * len], stroke);
        }
    }
    if on(layers.pivots, ViewStage::Pivots) {
        let every = (r.pivots.len() / 48).max(1);
        for (i, p) in r.pivots.list.iter().enumerate() {
            let s = t.to_screen(p.position);
            let selected = i == session.selected_pivot
                && stage < ViewStage::Research
                && stage >= ViewStage::Cspace;
            painter.circle_filled(
                s,
                if selected { 4.5 } else { 3.0 },
                if selected {
                    palette::CC
                } else {
                    palette::PIVOTS
                },
            );
            if on(layers.pivot_labels, ViewStage::Pivots) && i % every == 0 {
                let off = egui::vec2(p.normal.x as f32, -p.normal.y as f32) * 12.0;
                painter.text(
                    s + off,
                    Align2::CENTER_CENTER,
                    i.to_string(),
                    FontId::monospace(10.0),
                    palette::PIVOTS,
                );
            }
        }
    }
    if on(layers.population, ViewStage::Search) && stage == ViewStage::Search {
        paint_population(painter, t, session);
    }
    let replay = session
        .replay
        .as_ref()
        .and_then(|r| r.as_ref().ok())
        .filter(|_| stage == ViewStage::Replay);
    if let Some(c) = r
        .concave
        .as_ref()
        .filter(|_| on(layers.hull, ViewStage::Hull))
    {
        super::concave::paint_pockets(painter, t, c);
    }
    if stage == ViewStage::Research {
        super::concave::paint_trial(painter, t, r, session.research, session.trial);
    }
    if stage == ViewStage::Verify {
        paint_verify(painter, t, session);
    }
    match replay.and_then(|run| run.frame_at(session.replay_time)) {
        Some(frame) => paint_replay_frame(painter, t, frame),
        None if stage >= ViewStage::Plan => {
            paint_fingers(painter, t, session, layers);
            super::concave::paint_researched(painter, t, r);
        }
        None => {}
    }
}

fn paint_replay_frame(
    painter: &Painter,
    t: &ToScreen,
    frame: &caging_planner::recorder::ReplayFrame,
) {
    let pts: Vec<Pos2> = frame.object.iter().map(|p| t.to_screen(*p)).collect();
    painter.add(Shape::closed_line(
        pts,
        Stroke::new(2.5, Color32::from_rgb(255, 120, 200)),
    ));
    let radius = t.len(frame.finger_radius).max(3.0);
    for (k, p) in frame.fingers.iter().enumerate() {
        painter.circle_filled(t.to_screen(*p), radius, palette::finger_color(k));
    }
    painter.text(
        t.origin + egui::vec2(0.0, -t.origin.y + 40.0),
        Align2::CENTER_TOP,
        format!("t = {:.3} s", frame.time),
        FontId::monospace(13.0),
        Color32::WHITE,
    );
}

fn paint_cc(painter: &Painter, t: &ToScreen, session: &Session, err: f64) {
    let (Some(a), Some(f)) = (session.analysis.as_ref(), session.fingers.as_ref()) else {
        return;
    };
    let n = f.len();
    if n < 2 {
        return;
    }
    let k = session.selected_finger.min(n - 1);
    let d = &a.report.difference_body;
    for j in [(k + n - 1) % n, (k + 1) % n] {
        let c = palette::finger_color(j);
        painter.add(closed(
            t,
            &cc_region(d, f.list[j].position, err),
            Stroke::new(1.0, c.gamma_multiply(0.8)),
        ));
    }
    if let Some(cc) = f.geometry.cc.get(k).filter(|c| c.len() >= 3) {
        let pts: Vec<Pos2> = cc.iter().map(|p| t.to_screen(*p)).collect();
        let fill = palette::finger_color(k).gamma_multiply(0.18);
        painter.add(Shape::convex_polygon(
            pts,
            fill,
            Stroke::new(1.5, palette::finger_color(k)),
        ));
    }
}

fn paint_fingers(painter: &Painter, t: &ToScreen, session: &Session, layers: &Layers) {
    let Some(f) = session.fingers.as_ref() else {
        return;
    };
    let g = &f.geometry;
    let n = f.len();
    if layers.segments {
        for (a, b) in &g.segments {
            painter.line_segment(
                [t.to_screen(*a), t.to_screen(*b)],
                Stroke::new(2.0, palette::SEGMENTS),
            );
        }
    }
    if !layers.fingers || n == 0 {
        return;
    }
    let k = g.evaluation.limiting_pair;
    let (pa, pb) = (
        t.to_screen(f.list[k].position),
        t.to_screen(f.list[(k + 1) % n].position),
    );
    painter.add(Shape::dashed_line(
        &[pa, pb],
        Stroke::new(2.5, palette::LIMITING),
        8.0,
        5.0,
    ));
    let radius = t.len(g.finger_radius).max(6.0);
    for (i, finger) in f.list.iter().enumerate() {
        let s = t.to_screen(finger.position);
        painter.circle_filled(s, radius, palette::finger_color(i));
        let ring = if i == session.selected_finger {
            Color32::WHITE
        } else {
            Color32::BLACK
        };
        painter.circle_stroke(
            s,
            radius,
            Stroke::new(if finger.on_boundary { 1.5 } else { 3.0 }, ring),
        );
        painter.text(
            s,
            Align2::CENTER_CENTER,
            i.to_string(),
            FontId::proportional(11.0),
            Color32::BLACK,
        );
    }
}

fn paint_population(painter: &Painter, t: &ToScreen, session: &Session) {
    let Some(a) = session.analysis.as_ref() else {
        return;
    };
    let piv = &a.report.pivots.list;
    let Some(g) = a.generations.get(session.generation) else {
        // Not a GA: draw each attempt's gmax set (dashed, in the attempt's order).
        for at in &a.report.attempts {
            let Some(set) = &at.best_set else { continue };
            let pts: Vec<Pos2> = set
                .iter()
                .chain(set.first())
                .map(|&i| t.to_screen(piv[i].position))
                .collect();
            let c = if at.accepted {
                Color32::from_rgb(120, 160, 255)
            } else {
                Color32::from_gray(110)
            };
            painter.add(Shape::dashed_line(&pts, Stroke::new(1.5, c), 6.0, 4.0));
            for (k, p) in pts.iter().take(set.len()).enumerate() {
                painter.circle_filled(*p, 5.0, palette::finger_color(k));
            }
        }
        return;
    };
    // How many genomes use each pivot, drawn as a halo growing with the count.
    let mut count = vec![0usize; piv.len()];
    for genome in &g.population {
        for &i in genome {
            count[i] += 1;
        }
    }
    for (i, &c) in count.iter().enumerate().filter(|(_, c)| **c > 0) {
        let r = 3.0 + 9.0 * (c as f32 / g.population.len() as f32).sqrt();
        painter.circle_filled(
            t.to_screen(piv[i].position),
            r,
            Color32::from_rgba_unmultiplied(120, 160, 255, 70),
        );
    }
    let best: Vec<Pos2> = g
        .best
        .iter()
        .map(|&i| t.to_screen(piv[i].position))
        .collect();
    painter.add(Shape::closed_line(
        best.clone(),
        Stroke::new(1.5, Color32::from_rgb(120, 160, 255)),
    ));
    for (k, p) in best.iter().enumerate() {
        painter.circle_filled(*p, 5.0, palette::finger_color(k));
    }
}

fn hover_text(t: &ToScreen, session: &Session, settings: &Settings, pos: Pos2) -> Option<String> {
    let a = session.analysis.as_ref()?;
    let u = &session.shape.units();
    if settings.stage >= ViewStage::Plan && settings.layers.fingers {
        if let (Some(k), Some(f)) = (nearest_finger(t, session, pos), session.fingers.as_ref()) {
            let n = f.len();
            let e = &f.geometry.evaluation;
            let finger = &f.list[k];
            let pivot = finger
                .pivot
                .map_or("dragged".to_string(), |i| format!("pivot {i}"));
            return Some(format!(
                "finger {k} ({pivot})\nx = {:.6}, y = {:.6} {u}\nnormal {:.1}°\nmargin a_{k} = {:.6} {u}\nslack to {} = {:.6}, to {} = {:.6}",
                finger.position.x,
                finger.position.y,
                finger.normal.y.atan2(finger.normal.x).to_degrees(),
                e.finger_margins[k],
                (k + n - 1) % n,
                e.pair_slacks[(k + n - 1) % n],
                (k + 1) % n,
                e.pair_slacks[k],
            ));
        }
    }
    if settings.stage >= ViewStage::Pivots && settings.layers.pivots {
        if let Some(i) = nearest_pivot(t, session, pos) {
            let p = &a.report.pivots.list[i];
            return Some(format!(
                "pivot {i}\nx = {:.6}, y = {:.6} {u}\nnormal {:.1}°\narc {:.6} {u}",
                p.position.x,
                p.position.y,
                p.normal.y.atan2(p.normal.x).to_degrees(),
                p.arc
            ));
        }
    }
    let w = t.to_world(pos);
    Some(format!("({:.4}, {:.4}) {u}", w.x, w.y))
}

fn paint_tooltip(painter: &Painter, pos: Pos2, text: &str) {
    let galley = painter.layout_no_wrap(text.to_string(), FontId::monospace(12.0), Color32::WHITE);
    let at = pos + egui::vec2(16.0, 16.0);
    let r = Rect::from_min_size(at, galley.size()).expand(4.0);
    painter.rect_filled(r, 3.0, Color32::from_black_alpha(210));
    painter.galley(at, galley, Color32::WHITE);
}

fn paint_legend(painter: &Painter, rect: Rect, session: &Session, settings: &Settings) {
    let text = format!(
        "{} · stage {} ({}/{})",
        session.shape.name(),
        settings.stage.name(),
        settings.stage.index() + 1,
        ViewStage::ALL.len()
    );
    painter.text(
        rect.left_top() + egui::vec2(8.0, 8.0),
        Align2::LEFT_TOP,
        text,
        FontId::proportional(13.0),
        Color32::GRAY,
    );
}

/// The verify stage: slice `k`'s obstacles `O_i(θ_k)` (each finger's colour) and the start's
/// free cell (green), drawn at the reference point (a translation `t` at `c + t`), and the
/// object along its escape path (pink) when there is one.
fn paint_verify(painter: &Painter, t: &ToScreen, session: &Session) {
    let Some(Ok(run)) = &session.verify else {
        return;
    };
    let c = Vec2::new(run.json.reference_point[0], run.json.reference_point[1]);
    if let Some(s) = run
        .slices
        .get(session.verify_slice.min(run.slices.len().saturating_sub(1)))
    {
        for (i, rings) in s.obstacles.iter().enumerate() {
            let color = palette::finger_color(i).gamma_multiply(0.7);
            for ring in rings {
                let pts: Vec<Vec2> = ring.iter().map(|p| p + c).collect();
                painter.add(closed(t, &pts, Stroke::new(1.0, color)));
            }
        }
        for ring in s.start_cell.iter().flatten() {
            let pts: Vec<Vec2> = ring.iter().map(|p| p + c).collect();
            painter.add(closed(
                t,
                &pts,
                Stroke::new(2.0, Color32::from_rgb(60, 200, 110)),
            ));
        }
        painter.circle_filled(t.to_screen(c), 3.0, Color32::from_rgb(60, 200, 110));
    }
    if let Some(path) = run.json.escape_path.as_ref() {
        let track: Vec<Pos2> = path
            .iter()
            .map(|p| t.to_screen(Vec2::new(p[0], p[1]) + c))
            .collect();
        painter.add(Shape::line(
            track,
            Stroke::new(1.5, Color32::from_rgb(220, 60, 60)),
        ));
        if let Some(o) = run.outline_along_path(session.verify_progress) {
            painter.add(closed(
                t,
                &o,
                Stroke::new(2.5, Color32::from_rgb(255, 120, 200)),
            ));
        }
    }
}
