//! The boundary cloud (DESIGN §2): ordered boundary points of the object with outward normals.
//!
//! Polygon input gets exact normals (a vertex gets the bisector of its two edge normals);
//! outlines traced from pixels get K-curvature normals: for offsets `k1 < k2` along the cloud the
//! chord `p[i+k] − p[i−k]` is turned clockwise, and the two unit normals are averaged.

use crate::input::{Outline, Shape};
use crate::kernel::{edge_normal, Vec2};

/// Parameters of the boundary cloud.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct BoundaryParams {
    /// Smaller K-curvature offset, in cloud points (default 3).
    pub k1: usize,
    /// Larger K-curvature offset, in cloud points (default 9); must exceed `k1`.
    pub k2: usize,
    /// Vertices used to draw an exact circle (default 96, DESIGN §2).
    pub circle_vertices: usize,
}

impl Default for BoundaryParams {
    fn default() -> Self {
        Self {
            k1: 3,
            k2: 9,
            circle_vertices: 96,
        }
    }
}

/// How the normals of a cloud were estimated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalEstimate {
    /// Exact edge normals and vertex bisectors.
    Exact,
    /// K-curvature with the two offsets.
    KCurvature {
        /// Smaller offset.
        k1: usize,
        /// Larger offset.
        k2: usize,
    },
}

/// Ordered boundary points (CCW) with outward unit normals.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundaryCloud {
    /// Points, CCW, element 0 at the first input vertex.
    pub points: Vec<Vec2>,
    /// Outward unit normal of each point.
    pub normals: Vec<Vec2>,
    /// How the normals were obtained.
    pub estimate: NormalEstimate,
}

impl BoundaryCloud {
    /// The cloud of a validated shape.
    pub fn of_shape(shape: &Shape, params: &BoundaryParams) -> Self {
        match shape.outline() {
            Outline::Circle { center, .. } => {
                let points = shape.outer_polygon(params.circle_vertices);
                let normals = points.iter().map(|p| (p - center).normalize()).collect();
                Self {
                    points,
                    normals,
                    estimate: NormalEstimate::Exact,
                }
            }
            Outline::Polygon {
                outer,
                traced: false,
                ..
            } => Self::exact(outer.clone()),
            Outline::Polygon {
                outer,
                traced: true,
                ..
            } => Self::k_curvature(outer.clone(), params.k1, params.k2),
        }
    }

    /// Exact normals of a CCW polygon: edge normals, bisectors at vertices.
    pub fn exact(points: Vec<Vec2>) -> Self {
        let n = points.len();
        let normals = (0..n)
            .map(|i| {
                let prev = edge_normal(points[(i + n - 1) % n], points[i]);
                let next = edge_normal(points[i], points[(i + 1) % n]);
                bisector(prev, next)
            })
            .collect();
        Self {
            points,
            normals,
            estimate: NormalEstimate::Exact,
        }
    }

    /// K-curvature normals of a CCW cloud with offsets `k1 < k2` (clamped to the cloud size).
    pub fn k_curvature(points: Vec<Vec2>, k1: usize, k2: usize) -> Self {
        let n = points.len();
        let k2 = k2.clamp(1, (n - 1) / 2).max(1);
        let k1 = k1.clamp(1, k2);
        let chord_normal = |i: usize, k: usize| {
            let d = points[(i + k) % n] - points[(i + n - k % n) % n];
            let v = Vec2::new(d.y, -d.x);
            let len = v.norm();
            if len > 0.0 {
                v / len
            } else {
                Vec2::zeros()
            }
        };
        let normals = (0..n)
            .map(|i| {
                let s = chord_normal(i, k1) + chord_normal(i, k2);
                let len = s.norm();
                if len > 0.0 {
                    s / len
                } else {
                    edge_normal(points[i], points[(i + 1) % n])
                }
            })
            .collect();
        Self {
            points,
            normals,
            estimate: NormalEstimate::KCurvature { k1, k2 },
        }
    }

    /// Length of the closed boundary polyline.
    pub fn length(&self) -> f64 {
        crate::kernel::closed_length(&self.points)
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether the cloud has no point (never for a validated shape).
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
}

/// The unit bisector of two unit normals (the first one if they are opposite).
pub fn bisector(a: Vec2, b: Vec2) -> Vec2 {
    let s = a + b;
    let len = s.norm();
    if len > crate::kernel::BISECTOR_MIN_NORM {
        s / len
    } else {
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_normals_are_bisectors() {
        let v = Vec2::new;
        let c = BoundaryCloud::exact(vec![v(0., 0.), v(1., 0.), v(1., 1.), v(0., 1.)]);
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert!((c.normals[0] - v(-s, -s)).norm() < 1e-15);
        assert!((c.normals[2] - v(s, s)).norm() < 1e-15);
    }

    #[test]
    fn k_curvature_on_a_circle_is_radial() {
        let pts: Vec<Vec2> = (0..200)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / 200.0;
                Vec2::new(t.cos(), t.sin()) * 10.0
            })
            .collect();
        let c = BoundaryCloud::k_curvature(pts.clone(), 3, 9);
        for (p, n) in pts.iter().zip(&c.normals) {
            assert!((p.normalize() - n).norm() < 1e-9);
        }
    }
}
