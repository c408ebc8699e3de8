//! Convex bodies: the convex hull of the object, the difference body `D = conv(A) ⊕ −conv(A)`,
//! and signed depth in them (DESIGN §2).
//!
//! A body is a convex polygon *core* grown by a disc of some *radius*: a polygon has radius 0,
//! an exact circle is a one-point core with radius `R`, and fingers of radius `r` grow a body by
//! `r` without any polygonisation. Minkowski sums stay exact in this form:
//! `(P ⊕ B(a)) ⊕ (Q ⊕ B(b)) = (P ⊕ Q) ⊕ B(a + b)`, and the signed depth of `x` in `P ⊕ B(ρ)` is
//! the signed depth in `P` plus `ρ`.

use crate::kernel::{closest_on_segment, cross, edge_normal, orient2d, Vec2};

/// A convex polygon core (CCW, strictly convex, or a single point) grown by a disc.
#[derive(Clone, Debug, PartialEq)]
pub struct RoundedConvex {
    /// Core vertices, CCW, no three collinear; one vertex for a disc.
    pub core: Vec<Vec2>,
    /// Radius of the disc the core is grown by (≥ 0).
    pub radius: f64,
}

/// The convex hull of `points`, CCW, without collinear or repeated vertices, starting at the hull
/// vertex nearest to `points[0]` in input order. Computed with parry's `convex_hull2_idx`.
pub fn convex_hull(points: &[Vec2]) -> Vec<Vec2> {
    let glam: Vec<parry2d::math::Vector> = points
        .iter()
        .map(|p| parry2d::math::Vector::new(p.x, p.y))
        .collect();
    let mut idx = parry2d::transformation::convex_hull_idx(&glam);
    // Keep the input's cyclic order: rotate so that the smallest input index comes first.
    if let Some(k) = idx
        .iter()
        .enumerate()
        .min_by_key(|(_, &i)| i)
        .map(|(k, _)| k)
    {
        idx.rotate_left(k);
    }
    let mut hull: Vec<Vec2> = idx.iter().map(|&i| points[i]).collect();
    if crate::kernel::signed_area(&hull) < 0.0 {
        hull[1..].reverse();
    }
    remove_collinear(hull)
}

/// Drops vertices that are repeated or lie on the segment between their neighbours.
fn remove_collinear(mut ring: Vec<Vec2>) -> Vec<Vec2> {
    let mut changed = true;
    while changed && ring.len() > 2 {
        changed = false;
        let n = ring.len();
        for i in 0..n {
            let (a, b, c) = (ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
            let scale = (c - a).norm().max((b - a).norm());
            if orient2d(a, b, c) <= crate::kernel::COLLINEAR_REL_TOL * scale * scale {
                ring.remove(i);
                changed = true;
                break;
            }
        }
    }
    ring
}

impl RoundedConvex {
    /// A convex polygon (radius 0). `core` must be CCW and strictly convex.
    pub fn polygon(core: Vec<Vec2>) -> Self {
        Self { core, radius: 0.0 }
    }

    /// A disc.
    pub fn disc(center: Vec2, radius: f64) -> Self {
        Self {
            core: vec![center],
            radius,
        }
    }

    /// The body grown by a disc of radius `r`.
    pub fn grown(&self, r: f64) -> Self {
        Self {
            core: self.core.clone(),
            radius: self.radius + r,
        }
    }

    /// Whether the core is a single point (the body is a disc).
    pub fn is_disc(&self) -> bool {
        self.core.len() == 1
    }

    /// The difference body `self ⊕ −self`, centrally symmetric about the origin.
    pub fn difference_body(&self) -> Self {
        let neg: Vec<Vec2> = self.core.iter().map(|p| -p).collect();
        Self {
            core: minkowski_sum(&self.core, &neg),
            radius: 2.0 * self.radius,
        }
    }

    /// Perimeter of the body's boundary.
    pub fn perimeter(&self) -> f64 {
        let core = if self.core.len() > 1 {
            crate::kernel::closed_length(&self.core)
        } else {
            0.0
        };
        core + std::f64::consts::TAU * self.radius
    }

    /// Signed depth of `x`: the distance to the boundary, positive inside, negative outside.
    pub fn depth(&self, x: Vec2) -> f64 {
        core_depth(&self.core, x) + self.radius
    }

    /// The boundary point nearest to `x`.
    pub fn nearest_boundary_point(&self, x: Vec2) -> Vec2 {
        let n = self.core.len();
        if n == 1 {
            let d = x - self.core[0];
            let len = d.norm();
            let dir = if len > 0.0 {
                d / len
            } else {
                Vec2::new(1.0, 0.0)
            };
            return self.core[0] + dir * self.radius;
        }
        let inside = (0..n).all(|i| orient2d(self.core[i], self.core[(i + 1) % n], x) >= 0.0);
        if inside {
            // Leave through the nearest edge line.
            let (e, depth) = (0..n)
                .map(|i| (i, line_depth(self.core[i], self.core[(i + 1) % n], x)))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("core has edges");
            let u = edge_normal(self.core[e], self.core[(e + 1) % n]);
            return x + u * (depth + self.radius);
        }
        let c = (0..n)
            .map(|i| closest_on_segment(x, self.core[i], self.core[(i + 1) % n]))
            .min_by(|a, b| (x - a).norm_squared().total_cmp(&(x - b).norm_squared()))
            .expect("core has edges");
        let d = x - c;
        let len = d.norm();
        if len > 0.0 {
            c + d * (self.radius / len)
        } else {
            c
        }
    }

    /// A polygon through the boundary for drawing and clipping: the core's vertices, with each
    /// rounded corner sampled so that the chord error is at most `max_error`.
    pub fn sampled(&self, max_error: f64) -> Vec<Vec2> {
        let n = self.core.len();
        if self.radius <= 0.0 {
            return self.core.clone();
        }
        let step = if max_error > 0.0 && max_error < self.radius {
            2.0 * (1.0 - max_error / self.radius).acos()
        } else {
            std::f64::consts::FRAC_PI_2
        };
        let mut out = Vec::new();
        for i in 0..n {
            let (from, sweep) = if n == 1 {
                (Vec2::new(1.0, 0.0), std::f64::consts::TAU)
            } else {
                let a = edge_normal(self.core[(i + n - 1) % n], self.core[i]);
                let b = edge_normal(self.core[i], self.core[(i + 1) % n]);
                (a, crate::kernel::ccw_angle(a, b))
            };
            let k = ((sweep / step).ceil() as usize).max(1);
            let last = if n == 1 { k - 1 } else { k };
            for j in 0..=last {
                let t = sweep * j as f64 / k as f64;
                let dir = rotate(from, t);
                out.push(self.core[i] + dir * self.radius);
            }
        }
        out
    }
}

/// `v` turned counter-clockwise by `t` radians.
pub fn rotate(v: Vec2, t: f64) -> Vec2 {
    let (s, c) = t.sin_cos();
    Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// Depth of `x` below the line of the CCW edge `a → b` (positive on the inner side).
#[inline]
fn line_depth(a: Vec2, b: Vec2, x: Vec2) -> f64 {
    let d = b - a;
    cross(d, x - a) / d.norm()
}

/// Signed depth in a convex core polygon (a point core: minus the distance to it).
fn core_depth(core: &[Vec2], x: Vec2) -> f64 {
    let n = core.len();
    if n == 1 {
        return -(x - core[0]).norm();
    }
    let mut depth = f64::INFINITY;
    for i in 0..n {
        depth = depth.min(line_depth(core[i], core[(i + 1) % n], x));
    }
    if depth >= 0.0 {
        return depth;
    }
    let mut d2 = f64::INFINITY;
    for i in 0..n {
        d2 = d2.min((x - closest_on_segment(x, core[i], core[(i + 1) % n])).norm_squared());
    }
    -d2.sqrt()
}

/// Minkowski sum of two convex CCW polygons by merging their edges in angular order.
pub fn minkowski_sum(p: &[Vec2], q: &[Vec2]) -> Vec<Vec2> {
    if p.len() == 1 {
        return q.iter().map(|v| v + p[0]).collect();
    }
    if q.len() == 1 {
        return p.iter().map(|v| v + q[0]).collect();
    }
    let lowest = |poly: &[Vec2]| {
        (0..poly.len())
            .min_by(|&a, &b| {
                poly[a]
                    .y
                    .total_cmp(&poly[b].y)
                    .then(poly[a].x.total_cmp(&poly[b].x))
            })
            .expect("non-empty")
    };
    let (i0, j0) = (lowest(p), lowest(q));
    let (n, m) = (p.len(), q.len());
    let (mut i, mut j) = (0, 0);
    let mut out = Vec::with_capacity(n + m);
    while i < n || j < m {
        out.push(p[(i0 + i) % n] + q[(j0 + j) % m]);
        let ep = p[(i0 + i + 1) % n] - p[(i0 + i) % n];
        let eq = q[(j0 + j + 1) % m] - q[(j0 + j) % m];
        let c = cross(ep, eq);
        if j >= m || (i < n && c > 0.0) {
            i += 1;
        } else if i >= n || c < 0.0 {
            j += 1;
        } else {
            i += 1;
            j += 1;
        }
    }
    remove_collinear(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> Vec2 {
        Vec2::new(x, y)
    }

    #[test]
    fn difference_body_of_a_square_is_the_doubled_square() {
        let sq = RoundedConvex::polygon(vec![v(0., 0.), v(1., 0.), v(1., 1.), v(0., 1.)]);
        let d = sq.difference_body();
        assert_eq!(d.core.len(), 4);
        for p in &d.core {
            assert_eq!(p.x.abs(), 1.0);
            assert_eq!(p.y.abs(), 1.0);
        }
        assert_eq!(d.depth(v(0., 0.)), 1.0);
        assert_eq!(d.depth(v(0.5, 0.5)), 0.5);
        assert!((d.depth(v(2., 2.)) + 2f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn difference_body_of_a_triangle_is_a_hexagon() {
        let t = RoundedConvex::polygon(vec![v(0., 0.), v(1., 0.), v(0., 1.)]);
        let d = t.difference_body();
        assert_eq!(d.core.len(), 6);
        assert!(crate::kernel::signed_area(&d.core) > 0.0);
        // Area of A ⊕ −A is 6 × area(A) for a triangle.
        assert!((crate::kernel::signed_area(&d.core) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn hull_drops_interior_and_collinear_points_and_keeps_the_start() {
        let pts = [
            v(0., 0.),
            v(0.5, 0.),
            v(1., 0.),
            v(0.5, 0.2),
            v(1., 1.),
            v(0., 1.),
        ];
        let h = convex_hull(&pts);
        assert_eq!(h, vec![v(0., 0.), v(1., 0.), v(1., 1.), v(0., 1.)]);
    }

    #[test]
    fn disc_depth_and_nearest_point() {
        let d = RoundedConvex::disc(v(0., 0.), 2.0);
        assert_eq!(d.depth(v(0.5, 0.)), 1.5);
        assert!((d.nearest_boundary_point(v(0., 3.)) - v(0., 2.)).norm() < 1e-15);
        assert!((d.perimeter() - 4.0 * std::f64::consts::PI).abs() < 1e-15);
    }

    #[test]
    fn rounded_polygon_depth_adds_the_radius() {
        let sq = RoundedConvex {
            core: vec![v(0., 0.), v(1., 0.), v(1., 1.), v(0., 1.)],
            radius: 0.5,
        };
        assert_eq!(sq.depth(v(0.5, 0.5)), 1.0);
        assert!((sq.depth(v(2., 2.)) - (0.5 - 2f64.sqrt())).abs() < 1e-15);
        let s = sq.sampled(1e-3);
        for p in s {
            assert!(sq.depth(p).abs() < 1e-12);
        }
    }
}
