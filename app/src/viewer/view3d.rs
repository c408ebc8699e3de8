//! The 3D view of a spatial plan (issue 12, DESIGN §11): plain egui painting, no GPU code.
//!
//! 1. [`Scene3d::from_plan`] takes what to draw from the planner's [`SpatialPlan`] (the mesh,
//!    pivots, fingers, the triangulated finger hull and its faces' deepest points);
//! 2. [`Camera`] orbits the scene's centre (drag: yaw and pitch; scroll: zoom), with one
//!    orthographic `to_screen` transform ([`Camera::project`]);
//! 3. [`paint_scene`]: the object's front faces far to near (back faces culled, then the
//!    painter's algorithm for what a non-convex mesh overlaps), Lambert-shaded, then the hull's edges, the
//!    pivots, the finger spheres (discs of their projected radius) and the finger hull;
//! 4. a selected face draws its three fingers ringed, their three C-obstacles
//!    `O_l = p_l − A` (wireframes in the fingers' colours, in translation space drawn with the
//!    zero translation at the scene's centre: each is the object mirrored through its centre and
//!    centred on its finger) and their deepest common point `c` (a translation of the object
//!    at which each of the three fingers is `depth` inside it), with the object's hull moved by
//!    `c` faintly.
//!
//! The viewer ([`super::app`]) draws it in its central area for 3D targets; the stage picks
//! what is shown ([`Scene3d::for_stage`]).

use caging_planner::rrd::finger_color;
use caging_planner::spatial::etplanning::SpatialPlan;
use caging_planner::spatial::mesh::Solid;
use caging_planner::spatial::Vec3;
use egui::{Color32, Mesh, Painter, Pos2, Rect, Sense, Shape, Stroke, Ui};

/// Colour of the object before shading.
const OBJECT_RGB: [f32; 3] = [0.72, 0.74, 0.78];
/// Ambient share of the shading (the rest is Lambert's cosine).
const AMBIENT: f32 = 0.3;
/// Radians of orbit per point of drag.
const ORBIT_PER_POINT: f32 = 0.01;
/// Zoom factor per point of scroll.
const ZOOM_PER_POINT: f32 = 1.002;
/// Marker radius of pivots and point fingers, in points.
const PIVOT_POINTS: f32 = 1.5;
const POINT_FINGER_POINTS: f32 = 5.0;

/// One face of the finger hull with its deepest common point.
#[derive(Clone, Debug, PartialEq)]
pub struct Face3 {
    /// Fingers (indices into [`Scene3d::fingers`]).
    pub fingers: [usize; 3],
    /// Triple depth.
    pub depth: f64,
    /// Deepest common point (a translation of the object).
    pub point: Vec3,
}

/// What the 3D view draws, in the object's coordinates.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene3d {
    /// The object's triangles, oriented outward (counter-clockwise seen from outside).
    pub triangles: Vec<[Vec3; 3]>,
    /// Edges of the convex hull planned on.
    pub hull_edges: Vec<[Vec3; 2]>,
    /// Pivot positions.
    pub pivots: Vec<Vec3>,
    /// Finger centres.
    pub fingers: Vec<Vec3>,
    /// Finger radius (0: point fingers).
    pub finger_radius: f64,
    /// Edges of the finger hull (finger indices).
    pub finger_edges: Vec<[usize; 2]>,
    /// Faces of the finger hull.
    pub faces: Vec<Face3>,
    /// Centre the camera orbits (the middle of the hull's bounding box).
    pub centre: Vec3,
    /// Radius of a ball around `centre` holding everything.
    pub extent: f64,
}

impl Scene3d {
    /// The scene of a plan of `solid`.
    pub fn from_plan(solid: &Solid, plan: &SpatialPlan) -> Self {
        let p = solid.points();
        let mut triangles: Vec<[Vec3; 3]> =
            solid.triangles().iter().map(|t| t.map(|i| p[i])).collect();
        // Outward orientation (positive signed volume), so that back faces can be culled.
        let volume: f64 = triangles.iter().map(|t| t[0].dot(&t[1].cross(&t[2]))).sum();
        if volume < 0.0 {
            triangles.iter_mut().for_each(|t| t.swap(1, 2));
        }
        let v = &plan.hull.vertices;
        let mut edges: Vec<[usize; 2]> = plan
            .hull
            .faces
            .iter()
            .flat_map(|t| (0..3).map(move |k| sorted(t[k], t[(k + 1) % 3])))
            .collect();
        edges.sort_unstable();
        edges.dedup();
        // The middle of the hull's bounding box (the Chebyshev centre need not be unique).
        let (lo, hi) = v.iter().fold(
            (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY)),
            |(lo, hi), q| (lo.inf(q), hi.sup(q)),
        );
        let centre = (lo + hi) / 2.0;
        let r = plan.hull.finger_radius;
        let extent = v.iter().map(|q| (q - centre).norm()).fold(0.0, f64::max) + r;
        let (fingers, finger_edges, faces) = match &plan.result {
            Some(res) => (
                res.fingers.iter().map(|f| f.position).collect(),
                res.edges.iter().map(|e| e.fingers).collect(),
                res.faces
                    .iter()
                    .map(|f| Face3 {
                        fingers: f.fingers,
                        depth: f.depth,
                        point: f.point,
                    })
                    .collect(),
            ),
            None => Default::default(),
        };
        Self {
            triangles,
            hull_edges: edges.iter().map(|e| [v[e[0]], v[e[1]]]).collect(),
            pivots: plan.pivots.iter().map(|q| q.position).collect(),
            fingers,
            finger_radius: r,
            finger_edges,
            faces,
            centre,
            extent: extent.max(f64::MIN_POSITIVE),
        }
    }
}

impl Scene3d {
    /// The same object with other fingers: `fingers` (centres), the finger hull's `edges` and
    /// `faces` (from [`caging_planner::spatial::margin::SpatialProblem::evaluate`] of a set,
    /// e.g. a GA generation's best).
    pub fn with_fingers(
        &self,
        fingers: Vec<Vec3>,
        edges: Vec<[usize; 2]>,
        faces: Vec<Face3>,
    ) -> Self {
        Self {
            fingers,
            finger_edges: edges,
            faces,
            ..self.clone()
        }
    }

    /// What a pipeline stage shows of this scene: the object alone (boundary), then its pivots
    /// (pivots), then the hull it is planned on (hull, C-space); the fingers from the search on.
    pub fn for_stage(&self, stage: super::stepper::ViewStage) -> Self {
        use super::stepper::ViewStage as S;
        let mut s = self.clone();
        if stage < S::Search {
            s.fingers.clear();
            s.finger_edges.clear();
            s.faces.clear();
        }
        if stage < S::Hull {
            s.hull_edges.clear();
        }
        if stage < S::Pivots {
            s.pivots.clear();
        }
        s
    }
}

fn sorted(a: usize, b: usize) -> [usize; 2] {
    [a.min(b), a.max(b)]
}

/// An orbit camera: yaw about the vertical `z` axis, pitch above the horizon, zoom.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Radians about `z`.
    pub yaw: f32,
    /// Radians above the horizon, within ±π/2.
    pub pitch: f32,
    /// Scale factor (1: the scene's ball fills the view's shorter side).
    pub zoom: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            yaw: 0.6,
            pitch: 0.45,
            zoom: 1.0,
        }
    }
}

/// A projected point: screen position and depth (larger is farther).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projected {
    /// Screen position.
    pub pos: Pos2,
    /// Distance along the view direction.
    pub depth: f32,
}

impl Camera {
    /// View-space coordinates `(right, up, depth)` of `p` relative to `centre`.
    fn view(&self, p: Vec3, centre: Vec3) -> [f32; 3] {
        let d = p - centre;
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        let (x, y, z) = (d.x as f32, d.y as f32, d.z as f32);
        let right = cy * x + sy * y;
        let fwd = -sy * x + cy * y;
        // Looking forward and down by `pitch`: higher points are nearer.
        [right, cp * z + sp * fwd, cp * fwd - sp * z]
    }

    /// The viewing direction (away from the viewer) in world coordinates.
    fn forward(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        Vec3::new(f64::from(-cp * sy), f64::from(cp * cy), f64::from(-sp))
    }

    /// Points per scene unit in `rect` for a scene of `extent`.
    fn scale(&self, rect: Rect, extent: f64) -> f32 {
        0.5 * rect.width().min(rect.height()) * self.zoom / extent as f32
    }

    /// The screen position and depth of `p`.
    pub fn project(&self, rect: Rect, scene: &Scene3d, p: Vec3) -> Projected {
        let [r, u, d] = self.view(p, scene.centre);
        let s = self.scale(rect, scene.extent);
        Projected {
            pos: rect.center() + egui::vec2(r * s, -u * s),
            depth: d,
        }
    }

    /// Orbits by a drag of `delta` points and zooms by a scroll of `scroll` points.
    pub fn update(&mut self, delta: egui::Vec2, scroll: f32) {
        self.yaw -= delta.x * ORBIT_PER_POINT;
        let limit = std::f32::consts::FRAC_PI_2 - 1e-3;
        self.pitch = (self.pitch + delta.y * ORBIT_PER_POINT).clamp(-limit, limit);
        self.zoom = (self.zoom * ZOOM_PER_POINT.powf(scroll)).clamp(0.05, 50.0);
    }
}

/// Lambert shade of a triangle with view-space corners (light from the viewer, upper left).
fn shade(v: &[[f32; 3]; 3]) -> Color32 {
    let e1 = [v[1][0] - v[0][0], v[1][1] - v[0][1], v[1][2] - v[0][2]];
    let e2 = [v[2][0] - v[0][0], v[2][1] - v[0][1], v[2][2] - v[0][2]];
    let n = [
        e1[1] * e2[2] - e1[2] * e2[1],
        e1[2] * e2[0] - e1[0] * e2[2],
        e1[0] * e2[1] - e1[1] * e2[0],
    ];
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2])
        .sqrt()
        .max(f32::MIN_POSITIVE);
    let light = [-0.3f32, 0.5, -0.81];
    let cos = ((n[0] * light[0] + n[1] * light[1] + n[2] * light[2]) / len).abs();
    let k = AMBIENT + (1.0 - AMBIENT) * cos;
    let c = OBJECT_RGB.map(|x| (x * k * 255.0).round() as u8);
    Color32::from_rgb(c[0], c[1], c[2])
}

/// Paints `scene` into `rect`; returns how many object triangles were drawn (those facing the
/// viewer).
pub fn paint_scene(
    painter: &Painter,
    rect: Rect,
    cam: &Camera,
    scene: &Scene3d,
    selected: Option<usize>,
) -> usize {
    let s = cam.scale(rect, scene.extent);
    let to_screen = |v: [f32; 3]| rect.center() + egui::vec2(v[0] * s, -v[1] * s);
    let w = cam.forward();
    let mut tris: Vec<(f32, [[f32; 3]; 3])> = scene
        .triangles
        .iter()
        .filter(|t| (t[1] - t[0]).cross(&(t[2] - t[0])).dot(&w) < 0.0)
        .map(|t| {
            let v = t.map(|p| cam.view(p, scene.centre));
            ((v[0][2] + v[1][2] + v[2][2]) / 3.0, v)
        })
        .collect();
    // Far to near; ties in input order (a stable sort), so frames are reproducible.
    tris.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut mesh = Mesh::default();
    for (_, v) in &tris {
        let color = shade(v);
        let base = mesh.vertices.len() as u32;
        for corner in v {
            mesh.colored_vertex(to_screen(*corner), color);
        }
        mesh.add_triangle(base, base + 1, base + 2);
    }
    painter.add(Shape::mesh(mesh));
    let hull_stroke = Stroke::new(1.0, Color32::from_rgba_unmultiplied(255, 215, 0, 140));
    let p = |q: Vec3| cam.project(rect, scene, q).pos;
    for e in &scene.hull_edges {
        painter.line_segment([p(e[0]), p(e[1])], hull_stroke);
    }
    for &q in &scene.pivots {
        painter.circle_filled(p(q), PIVOT_POINTS, Color32::WHITE);
    }
    paint_fingers(painter, rect, cam, scene, selected);
    tris.len()
}

fn paint_fingers(
    painter: &Painter,
    rect: Rect,
    cam: &Camera,
    scene: &Scene3d,
    selected: Option<usize>,
) {
    let p = |q: Vec3| cam.project(rect, scene, q).pos;
    let edge = Stroke::new(1.5, Color32::from_rgb(255, 215, 0));
    for e in &scene.finger_edges {
        painter.line_segment([p(scene.fingers[e[0]]), p(scene.fingers[e[1]])], edge);
    }
    let radius = if scene.finger_radius > 0.0 {
        (scene.finger_radius as f32 * cam.scale(rect, scene.extent)).max(1.0)
    } else {
        POINT_FINGER_POINTS
    };
    for (k, &f) in scene.fingers.iter().enumerate() {
        let [r, g, b, _] = finger_color(k);
        painter.circle_filled(p(f), radius, Color32::from_rgb(r, g, b));
    }
    let Some(face) = selected.and_then(|i| scene.faces.get(i)) else {
        return;
    };
    let ring = Stroke::new(2.0, Color32::WHITE);
    for &l in &face.fingers {
        painter.circle_stroke(p(scene.fingers[l]), radius + 4.0, ring);
    }
    // The three C-obstacles O_l = p_l − A, in translation space with the zero translation at
    // the scene's centre.
    for &l in &face.fingers {
        let [r, g, b, _] = finger_color(l);
        let stroke = Stroke::new(1.0, Color32::from_rgba_unmultiplied(r, g, b, 150));
        let at = |v: Vec3| p(scene.centre + scene.fingers[l] - v);
        for e in &scene.hull_edges {
            painter.line_segment([at(e[0]), at(e[1])], stroke);
        }
    }
    // The object moved by the deepest common point: each of the three fingers is `depth`
    // inside it.
    let ghost = Stroke::new(1.0, Color32::from_rgba_unmultiplied(120, 200, 255, 90));
    for e in &scene.hull_edges {
        painter.line_segment([p(e[0] + face.point), p(e[1] + face.point)], ghost);
    }
    let c = p(scene.centre + face.point);
    painter.circle_filled(p(scene.centre), 2.5, Color32::WHITE);
    painter.circle_filled(c, 4.0, Color32::from_rgb(120, 200, 255));
    painter.text(
        c + egui::vec2(6.0, -6.0),
        egui::Align2::LEFT_BOTTOM,
        format!("t = {:.5}", face.depth),
        egui::FontId::monospace(12.0),
        Color32::WHITE,
    );
}

/// The 3D view's state: camera and selected face.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct View3d {
    /// The orbit camera.
    pub camera: Camera,
    /// The selected face of the finger hull (index into [`Scene3d::faces`]).
    pub selected: Option<usize>,
}

impl View3d {
    /// Draws the view filling the available space: drag orbits, scroll zooms, a click selects
    /// the face whose deepest point's moved centre is nearest (or clears the selection).
    pub fn ui(&mut self, ui: &mut Ui, scene: &Scene3d) -> egui::Response {
        let (response, painter) = ui.allocate_painter(ui.available_size(), Sense::click_and_drag());
        let rect = response.rect;
        let scroll = if response.hovered() {
            ui.input(|i| i.smooth_scroll_delta.y)
        } else {
            0.0
        };
        self.camera.update(response.drag_delta(), scroll);
        if response.clicked() {
            self.selected = response
                .interact_pointer_pos()
                .and_then(|at| self.pick(rect, scene, at));
        }
        painter.rect_filled(rect, 0.0, Color32::from_gray(24));
        paint_scene(&painter, rect, &self.camera, scene, self.selected);
        response
    }

    /// The face whose centroid of fingers projects nearest to `at` (within 30 points).
    pub fn pick(&self, rect: Rect, scene: &Scene3d, at: Pos2) -> Option<usize> {
        scene
            .faces
            .iter()
            .enumerate()
            .map(|(i, f)| {
                let c = f.fingers.iter().map(|&l| scene.fingers[l]).sum::<Vec3>() / 3.0;
                (i, self.camera.project(rect, scene, c).pos.distance(at))
            })
            .filter(|&(_, d)| d < 30.0)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    }
}
