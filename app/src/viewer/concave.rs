//! The paper's Fig. 6 for concave targets: the pockets shaded under their bridges, the hull
//! plan's fingers and the re-searched fingers in two colours with an arrow from where each
//! started, and the text of what was certified on the true object. (The original boundary and
//! the hull are drawn by the canvas in their own colours.)

use super::canvas::ToScreen;
use caging_planner::concave::ConcaveReport;
use caging_planner::plan::{PlanOutcome, PlanReport};
use caging_planner::Vec2;
use egui::{epaint::Mesh, Color32, Painter, Shape, Stroke};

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
