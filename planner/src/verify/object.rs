//! The true object of the verifier (DESIGN §6.2, step 1): its outline (holes ignored; an exact
//! circle stays a disc), reference point `c` (the area centroid of its convex hull), radius
//! `ρ = max_{a ∈ A_r} |a − c|`, the parry clearance test, and its offsets.
//!
//! Offsets `A ⊕ B(s)` (an erosion when `s < 0`) are polygonised on a chosen side with the disc
//! replaced by a regular `K`-gon `P`: inscribed (`P ⊆ B(s)`, for the upper graph's shrunk
//! obstacles) or circumscribed (`P ⊇ B(s)`, for the lower graph's grown ones). Then
//! 1. dilation: `A ⊕ P = A ∪ ⋃_edges (e ⊕ P)`, each `e ⊕ P` the convex hull of two copies of `P`
//!    (for a convex `A`, directly the Minkowski sum of two convex polygons);
//! 2. erosion: `A ⊖ P = A \ ⋃_edges (e ⊕ P)`, with the sides swapped (removing more is smaller);
//!
//! both unions by `i_overlay`;
//! 3. simplification: Douglas–Peucker within `σ` keeps a closed curve within `2σ` of the
//!    original both ways (every removed chain and its chord bound a loop inside the chord's
//!    `σ`-capsule), so the upper side offsets by `s − 2σ` and the lower by `s + 2σ` first, and
//!    each stays on its side with fewer vertices (the slices' cost is linear in them).
//!
//! The result is stored reflected about `c` (`Q = c − A'`), so finger
//! `i`'s obstacle at `θ` is `p_i − c + R(θ) Q`: rotation commutes with offsetting, so each graph
//! offsets once and rotates per slice.

use super::Side;
use crate::hull::{convex_hull, minkowski_sum};
use crate::input::{Outline, Shape};
use crate::kernel::{closest_on_segment, orient2d, signed_area, Vec2};
use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::float::single::SingleFloatOverlay;
use parry2d::query::PointQuery;
use parry2d::shape::Polyline;
use std::f64::consts::{PI, TAU};
use std::sync::Arc;

/// Fewest vertices of the polygon standing in for a disc.
const MIN_DISC_VERTICES: usize = 8;
/// Most vertices of the polygon standing in for a disc.
const MAX_DISC_VERTICES: usize = 4096;

/// The object's outline as the verifier uses it.
#[derive(Clone, Debug)]
enum Body {
    Polygon {
        outer: Vec<Vec2>,
        boundary: Box<Polyline>,
        glam: Vec<parry2d::math::Vector>,
    },
    Disc {
        radius: f64,
    },
}

/// The true object: outline, reference point and extent, ready for the verifier.
#[derive(Clone, Debug)]
pub struct TrueObject {
    body: Body,
    reference: Vec2,
    extent: f64,
}

/// Contours of an offset, reflected about `c` (outer CCW, holes CW).
pub(crate) type Contours = Vec<Vec<Vec2>>;

impl TrueObject {
    /// The true object of `shape`: its outer polygon (holes ignored) or its exact disc.
    pub fn new(shape: &Shape) -> Self {
        match shape.outline() {
            Outline::Circle { center, radius } => Self {
                body: Body::Disc { radius: *radius },
                reference: *center,
                extent: *radius,
            },
            Outline::Polygon { outer, .. } => Self::polygon(outer.clone()),
        }
    }

    fn polygon(outer: Vec<Vec2>) -> Self {
        let reference = hull_centroid(&outer);
        let extent = outer
            .iter()
            .map(|p| (p - reference).norm())
            .fold(0.0, f64::max);
        let glam: Vec<_> = outer
            .iter()
            .map(|p| parry2d::math::Vector::new(p.x, p.y))
            .collect();
        let n = outer.len() as u32;
        let indices = (0..n).map(|i| [i, (i + 1) % n]).collect();
        let boundary = Box::new(Polyline::new(glam.clone(), Some(indices)));
        Self {
            body: Body::Polygon {
                outer,
                boundary,
                glam,
            },
            reference,
            extent,
        }
    }

    /// The reference point `c` (hull centroid; a disc's centre).
    pub fn reference_point(&self) -> Vec2 {
        self.reference
    }

    /// `ρ = max_{a ∈ A ⊕ B(r)} |a − c|` for fingers of radius `r`.
    pub fn rho(&self, finger_radius: f64) -> f64 {
        self.extent + finger_radius
    }

    /// Whether the object is a disc (rotation-invariant about `c`).
    pub fn is_disc(&self) -> bool {
        matches!(self.body, Body::Disc { .. })
    }

    /// The outline at `pose` (a disc sampled with `disc_vertices` vertices), for drawing.
    pub fn outline_at(&self, pose: super::Pose, disc_vertices: usize) -> Vec<Vec2> {
        let ring = match &self.body {
            Body::Polygon { outer, .. } => outer.clone(),
            Body::Disc { radius } => (0..disc_vertices.max(3))
                .map(|k| {
                    let t = TAU * k as f64 / disc_vertices.max(3) as f64;
                    self.reference + Vec2::new(t.cos(), t.sin()) * *radius
                })
                .collect(),
        };
        ring.iter().map(|&a| self.place(pose, a)).collect()
    }

    /// Where the object point `a` (object frame) is at `pose`.
    pub fn place(&self, pose: super::Pose, a: Vec2) -> Vec2 {
        self.reference + pose.t() + rotate(a - self.reference, pose.theta)
    }

    /// Signed distance from the object (at the identity pose) to `q`: negative inside, via
    /// parry's projection on the boundary polyline and its point-in-polygon test.
    pub fn signed_distance(&self, q: Vec2) -> f64 {
        match &self.body {
            Body::Disc { radius } => (q - self.reference).norm() - radius,
            Body::Polygon { boundary, glam, .. } => {
                let pt = parry2d::math::Vector::new(q.x, q.y);
                let proj = boundary.project_local_point(pt, false);
                let d = (proj.point - pt).length();
                if parry2d::utils::point_in_poly2d(pt, glam) {
                    -d
                } else {
                    d
                }
            }
        }
    }

    /// Clearance between the object at `pose` and a finger disc of radius `r` at `p`: negative
    /// when they overlap.
    pub fn clearance(&self, pose: super::Pose, p: Vec2, r: f64) -> f64 {
        let q = self.reference + rotate(p - self.reference - pose.t(), -pose.theta);
        self.signed_distance(q) - r
    }

    /// The first finger overlapping the object at `pose` by more than `tol` (touching is free).
    pub fn overlapping_finger(
        &self,
        pose: super::Pose,
        fingers: &[Vec2],
        r: f64,
        tol: f64,
    ) -> Option<usize> {
        fingers
            .iter()
            .position(|&p| self.clearance(pose, p, r) < -tol)
    }

    /// `A ⊕ B(s)` polygonised on `side` with arc sagitta at most `tol` and simplified within
    /// `sigma` (module doc, step 3), reflected about `c`.
    pub(crate) fn offset(&self, s: f64, side: Side, tol: f64, sigma: f64) -> Contours {
        let reflect = |v: &Vec2| self.reference - v;
        match &self.body {
            Body::Disc { radius } => {
                let rr = radius + s;
                if rr <= 0.0 {
                    return Vec::new();
                }
                let ring = disc_polygon(Vec2::zeros(), rr, tol, side == Side::Lower);
                vec![ring.iter().map(|v| -v).collect()]
            }
            Body::Polygon { outer, .. } => {
                let shift = match side {
                    Side::Upper => -2.0 * sigma,
                    Side::Lower => 2.0 * sigma,
                };
                offset_polygon(outer, s + shift, side, tol)
                    .iter()
                    .map(|c| simplify_ring(c, sigma))
                    .map(|c| c.iter().map(reflect).collect())
                    .collect()
            }
        }
    }
}

/// The exact bits of an offset's radius, its side, arc tolerance and simplification.
type OffsetKey = (u64, Side, u64, u64);

/// Offsets computed so far, keyed by the exact radius, side and tolerance.
#[derive(Debug, Default)]
pub(crate) struct OffsetCache {
    entries: Vec<(OffsetKey, Arc<Contours>)>,
}

impl OffsetCache {
    /// The offset of `object` by `s` on `side`, computed once.
    pub(crate) fn get(
        &mut self,
        object: &TrueObject,
        s: f64,
        side: Side,
        tol: f64,
        sigma: f64,
    ) -> Arc<Contours> {
        let key = (s.to_bits(), side, tol.to_bits(), sigma.to_bits());
        if let Some((_, c)) = self.entries.iter().find(|(k, _)| *k == key) {
            return c.clone();
        }
        let c = Arc::new(object.offset(s, side, tol, sigma));
        self.entries.push((key, c.clone()));
        c
    }
}

/// `v` turned counter-clockwise by `t`.
pub(crate) fn rotate(v: Vec2, t: f64) -> Vec2 {
    crate::hull::rotate(v, t)
}

/// Area centroid of the convex hull of `points`.
fn hull_centroid(points: &[Vec2]) -> Vec2 {
    let hull = convex_hull(points);
    let a = signed_area(&hull);
    if hull.len() < 3 || a.abs() <= 0.0 {
        return points.iter().sum::<Vec2>() / points.len().max(1) as f64;
    }
    let n = hull.len();
    let mut c = Vec2::zeros();
    for i in 0..n {
        let (p, q) = (hull[i], hull[(i + 1) % n]);
        c += (p + q) * crate::kernel::cross(p, q);
    }
    c / (6.0 * a)
}

/// Vertices of the regular polygon standing in for a disc of radius `s` with sagitta at most
/// `tol`: `K` with `s (1 − cos(π/K)) ≤ tol`.
fn disc_vertices(s: f64, tol: f64) -> usize {
    if tol >= s {
        return MIN_DISC_VERTICES;
    }
    let k = (PI / (1.0 - tol / s).acos()).ceil();
    (k as usize).clamp(MIN_DISC_VERTICES, MAX_DISC_VERTICES)
}

/// A regular polygon about `center` standing in for the disc `B(center, s)`: inscribed
/// (vertices on the circle, `⊆` the disc) or circumscribed (edges tangent, `⊇` the disc). CCW.
pub(crate) fn disc_polygon(center: Vec2, s: f64, tol: f64, circumscribed: bool) -> Vec<Vec2> {
    let k = disc_vertices(s, tol);
    let rr = if circumscribed {
        s / (PI / k as f64).cos()
    } else {
        s
    };
    (0..k)
        .map(|j| {
            let t = TAU * j as f64 / k as f64;
            center + Vec2::new(t.cos(), t.sin()) * rr
        })
        .collect()
}

/// `A ⊕ B(s)` of a CCW simple polygon, polygonised on `side` (see the module doc).
fn offset_polygon(outer: &[Vec2], s: f64, side: Side, tol: f64) -> Contours {
    if s == 0.0 {
        return vec![outer.to_vec()];
    }
    // Dilation: the upper side needs a subset (inscribed P); erosion removes the band, so the
    // upper side removes a superset (circumscribed P).
    let circumscribed = (side == Side::Lower) == (s > 0.0);
    let disc = disc_polygon(Vec2::zeros(), s.abs(), tol, circumscribed);
    if s > 0.0 && is_convex(outer) {
        // A convex object: the Minkowski sum of two convex polygons, in linear time.
        return vec![minkowski_sum(&convex_hull(outer), &disc)];
    }
    let n = outer.len();
    let bands: Vec<Vec<[f64; 2]>> = (0..n)
        .map(|i| {
            let (a, b) = (outer[i], outer[(i + 1) % n]);
            let pts: Vec<Vec2> = disc.iter().flat_map(|d| [a + d, b + d]).collect();
            convex_hull(&pts).iter().map(|p| [p.x, p.y]).collect()
        })
        .collect();
    let object: Vec<[f64; 2]> = outer.iter().map(|p| [p.x, p.y]).collect();
    let shapes = if s > 0.0 {
        let mut all = bands;
        all.push(object);
        all.overlay(
            &Vec::<[f64; 2]>::new(),
            OverlayRule::Union,
            FillRule::NonZero,
        )
    } else {
        vec![object].overlay(&bands, OverlayRule::Difference, FillRule::NonZero)
    };
    shapes
        .into_iter()
        .flatten()
        .map(|c| c.into_iter().map(|p| Vec2::new(p[0], p[1])).collect())
        .collect()
}

/// Whether a CCW ring turns left (or goes straight) at every vertex.
fn is_convex(ring: &[Vec2]) -> bool {
    let n = ring.len();
    (0..n).all(|i| orient2d(ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]) >= 0.0)
}

/// Douglas–Peucker of a closed ring within `sigma` (distance to the chord segment); a ring
/// that would keep fewer than three vertices is returned unchanged.
pub(crate) fn simplify_ring(ring: &[Vec2], sigma: f64) -> Vec<Vec2> {
    let n = ring.len();
    if sigma <= 0.0 || n < 4 {
        return ring.to_vec();
    }
    let far = (1..n)
        .max_by(|&a, &b| {
            (ring[a] - ring[0])
                .norm()
                .total_cmp(&(ring[b] - ring[0]).norm())
        })
        .unwrap_or(n / 2);
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[far] = true;
    let mut stack = vec![(0, far), (far, n)];
    while let Some((i, j)) = stack.pop() {
        let (a, b) = (ring[i], ring[j % n]);
        let worst = (i + 1..j)
            .map(|k| (k, (ring[k] - closest_on_segment(ring[k], a, b)).norm()))
            .max_by(|x, y| x.1.total_cmp(&y.1));
        if let Some((k, d)) = worst {
            if d > sigma {
                keep[k] = true;
                stack.push((i, k));
                stack.push((k, j));
            }
        }
    }
    let out: Vec<Vec2> = (0..n).filter(|&k| keep[k]).map(|k| ring[k]).collect();
    if out.len() < 3 {
        ring.to_vec()
    } else {
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(h: f64) -> Shape {
        let v = Vec2::new;
        Shape::polygon("sq", "m", vec![v(h, h), v(-h, h), v(-h, -h), v(h, -h)]).unwrap()
    }

    fn area(c: &Contours) -> f64 {
        c.iter().map(|r| signed_area(r)).sum()
    }

    #[test]
    fn reference_point_radius_and_clearance_of_a_square() {
        let o = TrueObject::new(&square(1.0));
        assert!(o.reference_point().norm() < 1e-15);
        assert!((o.rho(0.5) - (2f64.sqrt() + 0.5)).abs() < 1e-12);
        let pose = super::super::Pose::new(1.0, 0.0, 0.0);
        // Finger at x = 3 with radius 0.5: the square spans x ∈ [0, 2] → clearance 0.5.
        assert!((o.clearance(pose, Vec2::new(3.0, 0.0), 0.5) - 0.5).abs() < 1e-12);
        assert!(o.clearance(pose, Vec2::new(1.0, 0.0), 0.0) < 0.0);
    }

    #[test]
    fn offsets_bracket_the_exact_area_from_each_side() {
        // Area of the square of half-side 1 grown by s: 4 + 8s + πs²; eroded: (2 − 2s)².
        let o = TrueObject::new(&square(1.0));
        let tol = 1e-4;
        for s in [0.3, -0.3] {
            let exact = if s > 0.0 {
                4.0 + 8.0 * s + PI * s * s
            } else {
                (2.0 + 2.0 * s) * (2.0 + 2.0 * s)
            };
            let up = area(&o.offset(s, Side::Upper, tol, 1e-3));
            let lo = area(&o.offset(s, Side::Lower, tol, 1e-3));
            assert!(
                up <= exact + 1e-9 && lo >= exact - 1e-9,
                "s={s}: {up} {exact} {lo}"
            );
            assert!(lo - up < 5e-2, "s={s}: {up} {lo}");
        }
    }

    /// An L of three unit squares grown by `s`, bracketed from each side (the union path).
    #[test]
    fn concave_offsets_bracket_the_exact_area() {
        let v = Vec2::new;
        let l = Shape::polygon(
            "L",
            "m",
            vec![
                v(0., 0.),
                v(2., 0.),
                v(2., 1.),
                v(1., 1.),
                v(1., 2.),
                v(0., 2.),
            ],
        )
        .unwrap();
        let o = TrueObject::new(&l);
        let s = 0.2;
        // Grown L: area 3, perimeter 8, five convex corners adding a quarter disc each
        // (5πs²/4), and the reflex corner where the two edge bands overlap in an s × s square:
        // 3 + 8s + 5πs²/4 − s².
        let exact = 3.0 + 8.0 * s + 1.25 * PI * s * s - s * s;
        let up = area(&o.offset(s, Side::Upper, 1e-4, 0.0));
        let lo = area(&o.offset(s, Side::Lower, 1e-4, 0.0));
        assert!(
            up <= exact + 1e-9 && lo >= exact - 1e-9,
            "{up} {exact} {lo}"
        );
        assert!(lo - up < 1e-2, "{up} {lo}");
    }

    #[test]
    fn disc_polygons_are_inscribed_or_circumscribed() {
        let inner = disc_polygon(Vec2::zeros(), 1.0, 1e-3, false);
        let outer = disc_polygon(Vec2::zeros(), 1.0, 1e-3, true);
        assert!(signed_area(&inner) < PI && signed_area(&outer) > PI);
        let k = inner.len() as f64;
        assert!(1.0 - (PI / k).cos() <= 1e-3);
    }
}
