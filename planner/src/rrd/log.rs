//! One small `log_*` step per [`crate::recorder::Recorder`] event: turns the planner's plain data
//! into the archetypes of [`super::layout`] and sends them on the right timeline.

use super::blueprint::Contents;
use super::layout::{self as L, cc_entity};
use super::palette::{
    finger_color, BOUNDARY_COLOR, DIFFERENCE_BODY_COLOR, HULL_COLOR, OUTLINE_COLOR, PIVOT_COLOR,
};
use crate::boundary::BoundaryCloud;
use crate::convexify::Convexified;
use crate::etplanning::Attempt;
use crate::hull::RoundedConvex;
use crate::input::{Outline, Shape};
use crate::kernel::Vec2;
use crate::outcome::PlanGeometry;
use crate::pivots::Pivots;
use crate::recorder::{ReplayFrame, Stage};
use crate::search::ga::GenerationReport;
use rerun::components::{Radius, TextLogLevel};
use rerun::{
    Arrows2D, AsComponents, BarChart, LineStrips2D, Points2D, RecordingStream, Scalars,
    SerializedComponentColumn, TextDocument, TextLog, TimeColumn,
};

/// Normals are drawn this long, relative to the boundary's bounding-box diagonal.
const NORMAL_LENGTH_REL: f64 = 0.04;
/// Marker size of point fingers (`r = 0`), in UI points.
const POINT_FINGER_UI_RADIUS: f32 = 6.0;
/// Marker size of pivots and population fingers, in UI points.
const PIVOT_UI_RADIUS: f32 = 3.0;
/// Marker size of boundary points, in UI points.
const BOUNDARY_UI_RADIUS: f32 = 1.5;

/// Where on the timelines a row goes.
#[derive(Clone, Copy)]
pub(crate) enum When {
    Static,
    /// Slice index `k` on the `theta` timeline.
    Theta(i64),
    Stage(Stage),
    Sim(f64),
    StageSim(Stage, f64),
}

/// GA generations not sent yet: they go out as columns (one chunk per entity and burst of
/// generations), which costs a fraction of one `log` call per generation and entity.
#[derive(Default)]
struct Generations {
    index: Vec<i64>,
    best_margin: Vec<f64>,
    mean_margin: Vec<f64>,
    best_scatter: Vec<f64>,
    fingers: Vec<f64>,
    positions: Vec<[f32; 2]>,
    colors: Vec<[u8; 4]>,
    lengths: Vec<usize>,
}

/// The logging state of one recording.
pub(crate) struct Logger {
    stream: Option<RecordingStream>,
    error: Option<String>,
    units: String,
    pivots: Vec<[f32; 2]>,
    last_sim_time: Option<f64>,
    pending: Generations,
    /// Best margin of every generation logged so far (for `search/history`).
    history: Vec<f64>,
    /// A 3D plan was logged (`world/*`).
    pub(super) spatial: bool,
    /// The plan summary, logged again on `sim_time` when a replay follows.
    summary: Option<String>,
}

fn xy(v: &Vec2) -> [f32; 2] {
    [v.x as f32, v.y as f32]
}

fn closed(points: &[Vec2]) -> Vec<[f32; 2]> {
    let mut strip: Vec<[f32; 2]> = points.iter().map(xy).collect();
    if let Some(&first) = strip.first() {
        strip.push(first);
    }
    strip
}

fn sampled(body: &RoundedConvex) -> Vec<Vec2> {
    body.sampled(crate::kernel::DRAW_SAMPLING_REL_ERROR * body.perimeter())
}

/// Rerun radius of a finger: scene units, or a fixed marker for point fingers.
fn finger_radius(r: f64) -> Radius {
    if r > 0.0 {
        Radius::new_scene_units(r as f32)
    } else {
        Radius::new_ui_points(POINT_FINGER_UI_RADIUS)
    }
}

/// `−∞` (no genome with closure) is logged as NaN: a gap in the plot.
fn finite_or_nan(x: f64) -> f64 {
    if x.is_finite() {
        x
    } else {
        f64::NAN
    }
}

fn fmt_opt(x: Option<f64>) -> String {
    x.map_or_else(|| "–".into(), |v| format!("{v:.6}"))
}

impl Logger {
    pub(crate) fn new(stream: RecordingStream) -> Self {
        Self {
            stream: Some(stream),
            error: None,
            units: String::new(),
            pivots: Vec::new(),
            last_sim_time: None,
            pending: Generations::default(),
            history: Vec::new(),
            spatial: false,
            summary: None,
        }
    }

    /// The first logging error, if any.
    pub(crate) fn error(&self) -> Option<String> {
        self.error.clone()
    }

    /// Flushes everything logged so far into the sink.
    pub(crate) fn flush(&mut self) -> Result<(), String> {
        self.send_generations();
        if let Some(e) = &self.error {
            return Err(e.clone());
        }
        match &self.stream {
            Some(s) => s.flush_blocking().map_err(|e| e.to_string()),
            None => Err("the recording stream is closed".into()),
        }
    }

    /// Drops the stream (its threads stop; nothing more is written).
    /// The open stream, if any.
    pub(crate) fn stream(&self) -> Option<&RecordingStream> {
        self.stream.as_ref()
    }

    pub(crate) fn close(&mut self) {
        self.pending = Generations::default();
        self.stream.take();
    }

    pub(crate) fn emit(&mut self, entity: &str, when: When, arch: &dyn AsComponents) {
        self.send_generations();
        let Some(s) = &self.stream else { return };
        let result = match when {
            When::Static => s.log_static(entity, arch),
            When::Stage(stage) => {
                s.reset_time();
                s.set_time_sequence(L::STAGE, stage.index());
                s.log(entity, arch)
            }
            When::Theta(k) => {
                s.reset_time();
                s.set_time_sequence(L::THETA, k);
                s.log(entity, arch)
            }
            When::Sim(t) | When::StageSim(_, t) => {
                if !(t.is_finite() && t >= 0.0) {
                    self.error
                        .get_or_insert(format!("{entity}: sim time {t} is not a duration"));
                    return;
                }
                s.reset_time();
                if let When::StageSim(stage, _) = when {
                    s.set_time_sequence(L::STAGE, stage.index());
                }
                s.set_duration_secs(L::SIM_TIME, t);
                s.log(entity, arch)
            }
        };
        if let Err(e) = result {
            self.error.get_or_insert(format!("{entity}: {e}"));
        }
    }

    /// Logs `arch` at `entity` as static data (for the sibling `depth` module).
    pub(crate) fn emit_static(&mut self, entity: &str, arch: &dyn AsComponents) {
        self.emit(entity, When::Static, arch);
    }

    /// Logs `arch` at `entity` on the `stage` timeline.
    pub(crate) fn emit_stage(&mut self, entity: &str, stage: Stage, arch: &dyn AsComponents) {
        self.emit(entity, When::Stage(stage), arch);
    }

    pub(crate) fn text(&mut self, stage: Stage, level: &str, text: String) {
        self.emit(
            L::PIPELINE_LOG,
            When::Stage(stage),
            &TextLog::new(text).with_level(TextLogLevel::from(level)),
        );
    }

    pub(crate) fn boundary(&mut self, shape: &Shape, cloud: &BoundaryCloud) {
        self.units = shape.units().to_string();
        let outer = match shape.outline() {
            Outline::Polygon { outer, .. } => outer.clone(),
            Outline::Circle { .. } => shape.outer_polygon(cloud.len().max(3)),
        };
        let strips: Vec<Vec<[f32; 2]>> = std::iter::once(&outer)
            .chain(shape.holes())
            .map(|r| closed(r))
            .collect();
        self.emit(
            L::SHAPE_OUTLINE,
            When::Static,
            &LineStrips2D::new(strips).with_colors([OUTLINE_COLOR]),
        );
        let points: Vec<[f32; 2]> = cloud.points.iter().map(xy).collect();
        self.emit(
            L::SHAPE_BOUNDARY,
            When::Static,
            &Points2D::new(points.clone())
                .with_colors([BOUNDARY_COLOR])
                .with_radii([boundary_radius(&cloud.points)]),
        );
        // 4 % of the diagonal, but at most three point spacings: on a dense traced cloud the
        // arrows form a thin band along the outline instead of a smear.
        let len = (NORMAL_LENGTH_REL * bbox_diagonal(&cloud.points))
            .min(3.0 * mean_spacing(&cloud.points));
        let vectors: Vec<[f32; 2]> = cloud.normals.iter().map(|n| xy(&(n * len))).collect();
        self.emit(
            L::SHAPE_NORMALS,
            When::Static,
            &Arrows2D::from_vectors(vectors)
                .with_origins(points)
                .with_colors([BOUNDARY_COLOR]),
        );
        self.text(
            Stage::Boundary,
            TextLogLevel::INFO,
            format!(
                "boundary of `{}`: {} points, length {:.6} {}, normals {:?}",
                shape.name(),
                cloud.len(),
                cloud.length(),
                shape.units(),
                cloud.estimate
            ),
        );
    }

    pub(crate) fn convexify(&mut self, c: &Convexified) {
        let hull = sampled(&c.hull);
        self.emit(
            L::SHAPE_HULL,
            When::Static,
            &LineStrips2D::new([closed(&hull)]).with_colors([HULL_COLOR]),
        );
        self.text(
            Stage::Convexify,
            TextLogLevel::INFO,
            format!(
                "convexify: {} target, solidity {:.4}, {} simplified vertices, hull of {} vertices",
                if c.convex { "convex" } else { "concave" },
                c.solidity,
                c.simplified.len(),
                c.hull.core.len()
            ),
        );
    }

    pub(crate) fn pivots(&mut self, p: &Pivots) {
        self.pivots = p.list.iter().map(|q| xy(&q.position)).collect();
        let labels: Vec<String> = (0..p.len()).map(|i| i.to_string()).collect();
        self.emit(
            L::PIVOTS,
            When::Static,
            &Points2D::new(self.pivots.clone())
                .with_labels(labels)
                .with_colors([PIVOT_COLOR])
                .with_radii([Radius::new_ui_points(PIVOT_UI_RADIUS)]),
        );
        self.text(
            Stage::Pivots,
            TextLogLevel::INFO,
            format!(
                "pivots: {} at step {:.6} {}, finger radius {}",
                p.len(),
                p.step,
                self.units,
                p.finger_radius
            ),
        );
    }

    pub(crate) fn cspace(&mut self, d: &RoundedConvex) {
        self.emit(
            L::DIFFERENCE_BODY,
            When::Static,
            &LineStrips2D::new([closed(&sampled(d))]).with_colors([DIFFERENCE_BODY_COLOR]),
        );
        self.text(
            Stage::Cspace,
            TextLogLevel::INFO,
            format!(
                "cspace: difference body with {} core vertices, rounding radius {:.6}, perimeter {:.6} {}",
                d.core.len(),
                d.radius,
                d.perimeter(),
                self.units
            ),
        );
    }

    pub(crate) fn generation(&mut self, g: &GenerationReport) {
        self.history.push(finite_or_nan(g.best_margin));
        let p = &mut self.pending;
        p.index.push(g.index as i64);
        p.best_margin.push(finite_or_nan(g.best_margin));
        p.mean_margin.push(finite_or_nan(g.mean_margin));
        p.best_scatter.push(finite_or_nan(g.best_scatter));
        p.fingers.push(g.fingers as f64);
        let before = p.positions.len();
        for genome in &g.population {
            for (k, &i) in genome.iter().enumerate() {
                if let Some(&q) = self.pivots.get(i) {
                    p.positions.push(q);
                    p.colors.push(finger_color(k));
                }
            }
        }
        p.lengths.push(p.positions.len() - before);
    }

    /// Sends the buffered generations, one chunk per `search/*` entity.
    fn send_generations(&mut self) {
        let p = std::mem::take(&mut self.pending);
        let Some(s) = &self.stream else { return };
        if p.index.is_empty() {
            return;
        }
        let times = TimeColumn::new_sequence(L::GENERATION, p.index.clone());
        let scalars = [
            (L::SEARCH_BEST_MARGIN, p.best_margin),
            (L::SEARCH_MEAN_MARGIN, p.mean_margin),
            (L::SEARCH_BEST_SCATTER, p.best_scatter),
            (L::SEARCH_FINGERS, p.fingers),
        ];
        let mut result = Ok(());
        for (entity, values) in scalars {
            result = result.and_then(|()| {
                let columns = Scalars::new(values).columns_of_unit_batches()?;
                s.send_columns(entity, [times.clone()], columns)
            });
        }
        let rows = p.index.len();
        let population = || -> rerun::RecordingStreamResult<Vec<SerializedComponentColumn>> {
            let points = Points2D::update_fields()
                .with_positions(p.positions)
                .with_colors(p.colors)
                .columns(p.lengths)?;
            let radii = Points2D::update_fields()
                .with_radii(vec![Radius::new_ui_points(PIVOT_UI_RADIUS); rows])
                .columns_of_unit_batches()?;
            Ok(points.chain(radii).collect())
        };
        result = result.and_then(|()| s.send_columns(L::SEARCH_POPULATION, [times], population()?));
        if let Err(e) = result {
            self.error.get_or_insert(format!("search/*: {e}"));
        }
    }

    pub(crate) fn attempt(&mut self, a: &Attempt) {
        self.text(
            Stage::Search,
            TextLogLevel::INFO,
            format!(
                "attempt with {} fingers: gmax {}, τ {}, {}",
                a.fingers,
                fmt_opt(a.global_max),
                fmt_opt(a.threshold.map(|t| t.tau)),
                if a.accepted { "accepted" } else { "rejected" }
            ),
        );
    }

    /// The plan's drawing `g`, its margin `margin` (the plan's `b`) and summary.
    pub(crate) fn plan(&mut self, g: &PlanGeometry, margin: f64, summary: &str) {
        let when = When::Stage(Stage::Plan);
        let n = g.fingers.len();
        for (k, region) in g.cc.iter().enumerate() {
            let strips: Vec<Vec<[f32; 2]>> = if region.len() >= 2 {
                vec![closed(region)]
            } else {
                Vec::new()
            };
            self.emit(
                &cc_entity(k),
                when,
                &LineStrips2D::new(strips).with_colors([finger_color(k)]),
            );
        }
        let segments: Vec<Vec<[f32; 2]>> =
            g.segments.iter().map(|(a, b)| vec![xy(a), xy(b)]).collect();
        let labels: Vec<String> = g
            .evaluation
            .finger_margins
            .iter()
            .enumerate()
            .map(|(k, m)| format!("a_{k} = {m:.4}"))
            .collect();
        let colors: Vec<[u8; 4]> = (0..n).map(finger_color).collect();
        self.emit(
            L::MARGIN_SEGMENTS,
            when,
            &LineStrips2D::new(segments)
                .with_colors(colors.clone())
                .with_labels(labels),
        );
        let fingers: Vec<[f32; 2]> = g.fingers.iter().map(xy).collect();
        let names: Vec<String> = (0..n).map(|k| k.to_string()).collect();
        self.emit(
            L::PLAN_FINGERS,
            when,
            &Points2D::new(fingers)
                .with_radii([finger_radius(g.finger_radius)])
                .with_colors(colors)
                .with_labels(names),
        );
        self.emit(L::PLAN_SUMMARY, when, &TextDocument::from_markdown(summary));
        self.summary = Some(summary.to_owned());
        self.text(
            Stage::Plan,
            TextLogLevel::INFO,
            format!(
                "plan: {n} fingers, margin b = {margin:.6} {}, scatter {:.6}",
                self.units, g.evaluation.scatter
            ),
        );
    }

    pub(crate) fn no_cage(&mut self, summary: &str) {
        self.emit(
            L::PLAN_SUMMARY,
            When::Stage(Stage::Plan),
            &TextDocument::from_markdown(summary),
        );
        self.text(
            Stage::Plan,
            TextLogLevel::WARN,
            "plan: no cage found".into(),
        );
    }

    pub(crate) fn replay_frame(&mut self, f: &ReplayFrame) {
        let when = When::Sim(f.time);
        self.emit(
            L::SIM_OBJECT,
            when,
            &LineStrips2D::new([closed(&f.object)]).with_colors([OUTLINE_COLOR]),
        );
        let fingers: Vec<[f32; 2]> = f.fingers.iter().map(xy).collect();
        let colors: Vec<[u8; 4]> = (0..f.fingers.len()).map(finger_color).collect();
        self.emit(
            L::SIM_FINGERS,
            when,
            &Points2D::new(fingers)
                .with_radii([finger_radius(f.finger_radius)])
                .with_colors(colors),
        );
        self.last_sim_time = Some(self.last_sim_time.map_or(f.time, |t| t.max(f.time)));
    }

    /// Logs what is only known at the end (`search/history`) and says what the recording holds,
    /// for its default blueprint.
    pub(crate) fn wrap_up(&mut self) -> Contents {
        let history = std::mem::take(&mut self.history);
        if !history.is_empty() {
            self.emit(
                L::SEARCH_HISTORY,
                When::Stage(Stage::Search),
                &BarChart::new(history.as_slice()).with_color(finger_color(0)),
            );
        }
        let replay = self.last_sim_time.is_some();
        if let (true, Some(summary)) = (replay, self.summary.take()) {
            // The file opens on `sim_time`, where the stage-only summary would be empty.
            self.emit(
                L::PLAN_SUMMARY,
                When::StageSim(Stage::Replay, 0.0),
                &TextDocument::from_markdown(summary),
            );
        }
        Contents {
            generations: !history.is_empty(),
            replay,
            spatial: self.spatial,
        }
    }

    pub(crate) fn replay_verdict(&mut self, verdict: &str) {
        let when = When::StageSim(Stage::Replay, self.last_sim_time.unwrap_or(0.0));
        self.emit(
            L::SIM_VERDICT,
            when,
            &TextLog::new(verdict).with_level(TextLogLevel::from(TextLogLevel::INFO)),
        );
    }
}

/// Radius of the boundary points, in scene units, scaled to the cloud: a third of the mean
/// spacing of consecutive points (dense traced clouds draw as a thin line, not a smear), at most
/// 0.4 % of the bounding-box diagonal (sparse clouds keep dots of a sensible size); a UI-point
/// marker for a degenerate cloud.
fn boundary_radius(points: &[Vec2]) -> Radius {
    let r = (mean_spacing(points) / 3.0).min(0.004 * bbox_diagonal(points));
    if r.is_finite() && r > 0.0 {
        Radius::new_scene_units(r as f32)
    } else {
        Radius::new_ui_points(BOUNDARY_UI_RADIUS)
    }
}

/// Mean distance between consecutive points of a closed cloud (0 for fewer than two).
fn mean_spacing(points: &[Vec2]) -> f64 {
    let n = points.len();
    if n < 2 {
        return 0.0;
    }
    (0..n)
        .map(|i| (points[(i + 1) % n] - points[i]).norm())
        .sum::<f64>()
        / n as f64
}

fn bbox_diagonal(points: &[Vec2]) -> f64 {
    let Some(first) = points.first() else {
        return 0.0;
    };
    let (lo, hi) = points
        .iter()
        .fold((*first, *first), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    (hi - lo).norm()
}
