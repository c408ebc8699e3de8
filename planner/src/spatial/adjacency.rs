//! Adjacency and closure of a finger set (DESIGN §11).
//!
//! Adjacency is the convex hull of the finger positions: its edges are the paper's "adjacent
//! neighbours", its faces the neighbour triples. For at most a handful of points the hull is
//! found by brute force, which makes degenerate positions explicit:
//! 1. every triple of non-collinear points spans a plane; it supports the hull when every
//!    point is on one side (within `tol`); the points on it form a facet;
//! 2. a facet with more than three points (fingers on one face of a box) is a convex polygon,
//!    ordered counter-clockwise seen from outside; its triangulation is left to the margin,
//!    which takes the best one ([`super::margin`]);
//! 3. every finger must be a corner of the hull (a finger inside a facet or on an edge of the
//!    others' hull has no neighbours of its own): otherwise the set is degenerate, as is a flat
//!    set; the facets must close up (each edge in exactly two facets, Euler `V − E + F = 2`).
//!
//! Closure: the normals positively span space exactly when the origin is interior to their
//! hull; [`closure_depth`] is the least distance from the origin to a supporting plane of that
//! hull (positive inside), and closure holds when it exceeds [`ANGLE_TOL`].

use super::Vec3;
use crate::kernel::ANGLE_TOL;
use serde::Serialize;

/// The hull of a finger set: polygonal facets and edges, in indices of the set.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FingerHull {
    /// Facets, counter-clockwise seen from outside, each starting at its smallest index.
    pub facets: Vec<Vec<usize>>,
    /// Geometric edges `[i, j]`, `i < j`, sorted.
    pub edges: Vec<[usize; 2]>,
}

/// Why a finger set has no usable hull.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, thiserror::Error)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum HullDefect {
    /// All fingers lie on one plane.
    #[error("the fingers are coplanar")]
    Flat,
    /// A finger is not a corner of the hull.
    #[error("finger {finger} is not a corner of the finger hull")]
    NotACorner {
        /// The finger (index in the set).
        finger: usize,
    },
    /// The facets found do not close up (near-degenerate positions).
    #[error("the finger hull's facets do not close up")]
    Inconsistent,
}

/// A supporting plane: the points on it (bit mask) and its outward unit normal and offset.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Plane {
    on: u32,
    normal: Vec3,
    offset: f64,
}

/// Supporting planes of `points` (at most 32), or `Err(plane)` when all lie on `plane`.
fn supporting_planes(points: &[Vec3], tol: f64) -> Result<Vec<Plane>, Option<Plane>> {
    let n = points.len().min(32);
    let all = if n == 32 { u32::MAX } else { (1u32 << n) - 1 };
    let mut planes: Vec<Plane> = Vec::new();
    let mut any = None;
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                let (a, b) = (points[j] - points[i], points[k] - points[i]);
                let m = a.cross(&b);
                if m.norm() <= tol * a.norm().max(b.norm()) {
                    continue;
                }
                let m = m.normalize();
                let mut d = [0.0f64; 32];
                for (dl, p) in d.iter_mut().zip(&points[..n]) {
                    *dl = m.dot(&(p - points[i]));
                }
                let d = &d[..n];
                let sign = if d.iter().all(|&x| x <= tol) {
                    1.0
                } else if d.iter().all(|&x| x >= -tol) {
                    -1.0
                } else {
                    continue;
                };
                let on = (0..n)
                    .filter(|&l| d[l].abs() <= tol)
                    .fold(0u32, |s, l| s | 1 << l);
                let plane = Plane {
                    on,
                    normal: m * sign,
                    offset: sign * m.dot(&points[i]),
                };
                any = Some(plane);
                if on == all {
                    return Err(Some(plane));
                }
                if planes.iter().all(|p| p.on != on) {
                    planes.push(plane);
                }
            }
        }
    }
    if planes.is_empty() {
        return Err(any);
    }
    Ok(planes)
}

/// The convex hull of finger positions (see the module doc); `tol` is a length.
pub fn finger_hull(points: &[Vec3], tol: f64) -> Result<FingerHull, HullDefect> {
    let planes = supporting_planes(points, tol).map_err(|_| HullDefect::Flat)?;
    let mut facets = Vec::with_capacity(planes.len());
    let mut corner = vec![false; points.len()];
    for p in &planes {
        let members: Vec<usize> = (0..points.len()).filter(|&l| p.on >> l & 1 == 1).collect();
        let poly = if let [i, j, k] = members[..] {
            let turn = (points[j] - points[i])
                .cross(&(points[k] - points[i]))
                .dot(&p.normal);
            if turn > 0.0 {
                vec![i, j, k]
            } else {
                vec![i, k, j]
            }
        } else {
            convex_polygon(points, &members, p.normal, tol)
        };
        poly.iter().for_each(|&l| corner[l] = true);
        facets.push(poly);
    }
    if let Some(finger) = corner.iter().position(|c| !c) {
        return Err(HullDefect::NotACorner { finger });
    }
    let mut directed: Vec<[usize; 2]> = facets
        .iter()
        .flat_map(|f| (0..f.len()).map(move |k| [f[k], f[(k + 1) % f.len()]]))
        .collect();
    directed.sort_unstable();
    let mut edges: Vec<[usize; 2]> = directed.iter().filter(|e| e[0] < e[1]).copied().collect();
    let reversed = directed.iter().filter(|e| e[0] > e[1]).count();
    let paired = edges
        .iter()
        .all(|e| directed.binary_search(&[e[1], e[0]]).is_ok());
    edges.dedup();
    let euler = points.len() + facets.len() == edges.len() + 2;
    if !(paired && reversed == edges.len() && directed.len() == 2 * edges.len() && euler) {
        return Err(HullDefect::Inconsistent);
    }
    facets.sort();
    Ok(FingerHull { facets, edges })
}

/// The corners of the coplanar points `members`, counter-clockwise about `normal`, starting at
/// the smallest index (Andrew's monotone chain; collinear points within `tol` are dropped).
fn convex_polygon(points: &[Vec3], members: &[usize], normal: Vec3, tol: f64) -> Vec<usize> {
    let u = (points[members[1]] - points[members[0]]).normalize();
    let v = normal.cross(&u);
    let uv = |l: usize| {
        let d = points[l] - points[members[0]];
        (d.dot(&u), d.dot(&v), l)
    };
    let mut pts: Vec<(f64, f64, usize)> = members.iter().map(|&l| uv(l)).collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    // Turn test: the distance of c from the line a→b (positive to the left), compared to tol.
    let left = |a: &(f64, f64, usize), b: &(f64, f64, usize), c: &(f64, f64, usize)| {
        let cross = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
        let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        cross > tol * len
    };
    let mut hull: Vec<(f64, f64, usize)> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &(f64, f64, usize)>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for p in iter {
            while hull.len() >= start + 2 && !left(&hull[hull.len() - 2], &hull[hull.len() - 1], p)
            {
                hull.pop();
            }
            hull.push(*p);
        }
        hull.pop();
    }
    let mut ids: Vec<usize> = hull.iter().map(|p| p.2).collect();
    if let Some(first) = ids
        .iter()
        .enumerate()
        .min_by_key(|(_, &l)| l)
        .map(|(k, _)| k)
    {
        ids.rotate_left(first);
    }
    ids
}

/// Signed closure margin of unit normals: the least distance from the origin to a supporting
/// plane of their hull, positive when the origin is inside (normals in one plane or one
/// half-space give zero or less).
pub fn closure_depth(normals: &[Vec3]) -> f64 {
    if normals.len() < 4 {
        return f64::NEG_INFINITY;
    }
    match supporting_planes(normals, ANGLE_TOL) {
        Ok(planes) => planes
            .iter()
            .map(|p| p.offset)
            .fold(f64::INFINITY, f64::min),
        Err(Some(flat)) => -flat.offset.abs(),
        Err(None) => f64::NEG_INFINITY,
    }
}

/// Whether the normals positively span space.
pub fn has_closure(normals: &[Vec3]) -> bool {
    closure_depth(normals) > ANGLE_TOL
}

#[cfg(test)]
mod tests {
    use super::*;

    fn octahedron() -> Vec<Vec3> {
        vec![
            Vec3::x(),
            -Vec3::x(),
            Vec3::y(),
            -Vec3::y(),
            Vec3::z(),
            -Vec3::z(),
        ]
    }

    #[test]
    fn octahedron_hull_and_closure() {
        let h = finger_hull(&octahedron(), 1e-12).unwrap();
        assert_eq!(h.facets.len(), 8);
        assert!(h.facets.iter().all(|f| f.len() == 3));
        assert_eq!(h.edges.len(), 12);
        assert!((closure_depth(&octahedron()) - 1.0 / 3f64.sqrt()).abs() < 1e-15);
        let mut five = octahedron();
        five.pop();
        assert!(!has_closure(&five), "no −z normal");
    }

    #[test]
    fn coplanar_fingers_make_polygon_facets() {
        // A square on z = 0 and an apex: a pyramid with one quadrilateral facet.
        let mut p = vec![
            Vec3::new(0., 0., 0.),
            Vec3::new(1., 0., 0.),
            Vec3::new(1., 1., 0.),
            Vec3::new(0., 1., 0.),
        ];
        p.push(Vec3::new(0.5, 0.5, 1.0));
        let h = finger_hull(&p, 1e-12).unwrap();
        assert_eq!(h.facets.len(), 5);
        assert!(h.facets.contains(&vec![0, 3, 2, 1]), "{:?}", h.facets);
        assert_eq!(h.edges.len(), 8);
        // The square's centre is not a corner.
        p.push(Vec3::new(0.5, 0.5, 0.0));
        assert_eq!(
            finger_hull(&p, 1e-12),
            Err(HullDefect::NotACorner { finger: 5 })
        );
        assert_eq!(finger_hull(&p[..4], 1e-12), Err(HullDefect::Flat));
    }

    #[test]
    fn duplicate_normals_and_half_spaces() {
        let n = vec![Vec3::x(), Vec3::x(), Vec3::y(), Vec3::z(), -Vec3::x()];
        assert!(closure_depth(&n) <= 0.0);
        let tetra: Vec<Vec3> = [(1., 1., 1.), (1., -1., -1.), (-1., 1., -1.), (-1., -1., 1.)]
            .iter()
            .map(|&(x, y, z)| Vec3::new(x, y, z).normalize())
            .collect();
        assert!((closure_depth(&tetra) - 1.0 / 3.0).abs() < 1e-15);
    }
}
