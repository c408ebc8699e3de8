//! Pockets (DESIGN §4, 2): every hull edge that is not part of `∂A` bridges a pocket, the
//! stretch of `∂A` between the edge's two ends.
//!
//! The hull is the hull of the Douglas–Peucker simplified boundary, whose vertices are boundary
//! points, so every hull vertex is a point of the true outline (the boundary cloud) and each hull
//! edge spans a stretch of it. The edge is a bridge when that stretch leaves it by more than the
//! on-object tolerance (its *depth*).

use crate::boundary::BoundaryCloud;
use crate::kernel::{closest_on_segment, Vec2};
use std::collections::HashMap;

/// One pocket of a concave target.
#[derive(Clone, Debug, PartialEq)]
pub struct Pocket {
    /// The hull edge bridging it, CCW (`bridge[0]` is where the stretch starts).
    pub bridge: [Vec2; 2],
    /// Index of the hull edge (`core[hull_edge] → core[hull_edge + 1]`).
    pub hull_edge: usize,
    /// Boundary-cloud index of the stretch's first point (`bridge[0]`).
    pub start: usize,
    /// Boundary-cloud index of the stretch's last point (`bridge[1]`), CCW after `start`.
    pub end: usize,
    /// The stretch of the true boundary, `start..=end` (wrapping), CCW.
    pub boundary: Vec<Vec2>,
    /// The true outward normals at those points (the cloud's: exact or K-curvature).
    pub normals: Vec<Vec2>,
    /// Largest distance of the stretch from the bridge.
    pub depth: f64,
}

impl Pocket {
    /// Length of the stretch of boundary.
    pub fn length(&self) -> f64 {
        self.boundary.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
    }
}

fn key(p: Vec2) -> (u64, u64) {
    (p.x.to_bits(), p.y.to_bits())
}

/// The index of the cloud point equal to `p` (the nearest one if none is equal).
fn cloud_index(map: &HashMap<(u64, u64), usize>, cloud: &[Vec2], p: Vec2) -> usize {
    map.get(&key(p)).copied().unwrap_or_else(|| {
        (0..cloud.len())
            .min_by(|&a, &b| {
                (cloud[a] - p)
                    .norm_squared()
                    .total_cmp(&(cloud[b] - p).norm_squared())
            })
            .unwrap_or(0)
    })
}

/// The pockets of the boundary `cloud` under the convex `hull` core (CCW): hull edges whose
/// stretch of boundary leaves them by more than `tolerance`.
pub fn pockets(cloud: &BoundaryCloud, hull: &[Vec2], tolerance: f64) -> Vec<Pocket> {
    let pts = &cloud.points;
    let n = pts.len();
    if hull.len() < 3 || n < 3 {
        return Vec::new();
    }
    let mut map = HashMap::with_capacity(n);
    for (i, p) in pts.iter().enumerate() {
        map.entry(key(*p)).or_insert(i);
    }
    let h = hull.len();
    let mut out = Vec::new();
    for k in 0..h {
        let (a, b) = (hull[k], hull[(k + 1) % h]);
        let (i0, i1) = (cloud_index(&map, pts, a), cloud_index(&map, pts, b));
        let span = (i1 + n - i0) % n;
        if span < 2 {
            continue;
        }
        let idx: Vec<usize> = (0..=span).map(|s| (i0 + s) % n).collect();
        let depth = idx
            .iter()
            .map(|&i| (pts[i] - closest_on_segment(pts[i], a, b)).norm())
            .fold(0.0, f64::max);
        if depth > tolerance {
            out.push(Pocket {
                bridge: [a, b],
                hull_edge: k,
                start: i0,
                end: i1,
                boundary: idx.iter().map(|&i| pts[i]).collect(),
                normals: idx.iter().map(|&i| cloud.normals[i]).collect(),
                depth,
            });
        }
    }
    out
}

/// Distance from `p` to the closed polyline `ring`.
pub fn distance_to_ring(ring: &[Vec2], p: Vec2) -> f64 {
    let n = ring.len();
    (0..n)
        .map(|i| (p - closest_on_segment(p, ring[i], ring[(i + 1) % n])).norm())
        .fold(f64::INFINITY, f64::min)
}

/// Distance from `p` to the segment `a b`.
pub fn distance_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    (p - closest_on_segment(p, a, b)).norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hull::convex_hull;

    #[test]
    fn a_u_has_one_pocket_as_deep_as_its_notch() {
        // A U: 3 wide, 3 tall, notch 1 wide and 2 deep from the top.
        let ring = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(3.0, 0.0),
            Vec2::new(3.0, 3.0),
            Vec2::new(2.0, 3.0),
            Vec2::new(2.0, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 3.0),
            Vec2::new(0.0, 3.0),
        ];
        let cloud = BoundaryCloud::exact(ring.clone());
        let hull = convex_hull(&ring);
        let p = pockets(&cloud, &hull, 1e-9);
        assert_eq!(p.len(), 1, "{p:?}");
        assert_eq!(p[0].bridge, [Vec2::new(3.0, 3.0), Vec2::new(0.0, 3.0)]);
        assert_eq!(p[0].boundary.len(), 6);
        assert!((p[0].depth - 2.0).abs() < 1e-12);
        // The notch's stretch (3,3)→(2,3)→(2,1)→(1,1)→(1,3)→(0,3): 1 + 2 + 1 + 2 + 1.
        assert!((p[0].length() - 7.0).abs() < 1e-12);
    }
}
