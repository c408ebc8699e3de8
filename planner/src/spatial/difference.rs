//! The difference body `D = A ⊕ (−A)` and the pair slack `e(i, j)` (DESIGN §11, §2): the signed
//! depth of `p_j − p_i` in `D ⊕ B(2r)`, positive when the two fingers' C-obstacles overlap.
//!
//! 1. Facet normals of `D`: those of `A` and of `−A`, and one for every edge of `A` and edge of
//!    `−A` whose Gauss-map arcs cross (the arc of an edge is the set of normals of planes
//!    supporting `A` along it). Pairs are pruned by bounding boxes of the arcs. A superset of
//!    the true normals is harmless: see 3.
//! 2. Widths `w(u) = h_A(u) + h_A(−u) = h_D(u)` for each normal.
//! 3. For `d` inside `D`, `depth(d) = min_u (w(u) − u·d)` over the normals (every unit `u` gives
//!    an upper bound and the facet normals attain the minimum), exactly; outside, the depth is
//!    `−dist(d, D) = −dist(A, A + d)`, from parry's GJK distance between two copies of `A`.
//! 4. With finger radius `r`, `e = depth_D(d) + 2r` (offsetting by a ball shifts signed
//!    distances exactly).

use super::polytope::{to_glam, Polytope};
use super::Vec3;
use parry3d::shape::ConvexPolyhedron;

/// `D` as facet normals with their widths, and `A` for the separated case.
#[derive(Clone, Debug)]
pub struct DifferenceBody {
    normals: Vec<Vec3>,
    widths: Vec<f64>,
    radius: f64,
    shape: Option<ConvexPolyhedron>,
}

/// A Gauss-map arc: the normals between two facet normals, around the edge direction.
#[derive(Clone, Copy)]
struct Arc {
    a: Vec3,
    b: Vec3,
    dir: Vec3,
    lo: Vec3,
    hi: Vec3,
}

impl Arc {
    fn new(a: Vec3, b: Vec3, dir: Vec3) -> Self {
        let sag = 1.0 - (a.dot(&b).clamp(-1.0, 1.0).acos() / 2.0).cos() + 1e-12;
        Self {
            a,
            b,
            dir,
            lo: a.inf(&b).add_scalar(-sag),
            hi: a.sup(&b).add_scalar(sag),
        }
    }

    fn negated(&self) -> Self {
        Self::new(-self.a, -self.b, self.dir)
    }

    fn boxes_meet(&self, o: &Arc) -> bool {
        (0..3).all(|i| self.lo[i] <= o.hi[i] && o.lo[i] <= self.hi[i])
    }

    /// Whether the unit `s` (perpendicular to `dir`) lies on the arc, with a small margin.
    fn holds(&self, s: Vec3) -> bool {
        let ab = self.a.cross(&self.b);
        self.a.cross(&s).dot(&ab) >= -1e-12
            && s.cross(&self.b).dot(&ab) >= -1e-12
            && s.dot(&(self.a + self.b)) > 0.0
    }
}

impl DifferenceBody {
    /// `D ⊕ B(2r)` of the polytope `a` for fingers of radius `r`.
    pub fn new(a: &Polytope, r: f64) -> Self {
        let mut normals: Vec<Vec3> = a.facets().iter().map(|f| f.normal).collect();
        normals.extend(a.facets().iter().map(|f| -f.normal));
        let arcs: Vec<Arc> = a
            .edges()
            .iter()
            .filter_map(|e| {
                let [v0, v1] = e.vertices.map(|i| a.vertices()[i]);
                let dir = (v1 - v0).try_normalize(0.0)?;
                let [f0, f1] = e.facets.map(|f| a.facets()[f].normal);
                Some(Arc::new(f0, f1, dir))
            })
            .collect();
        let reflected: Vec<Arc> = arcs.iter().map(Arc::negated).collect();
        for e in &arcs {
            for f in reflected.iter().filter(|f| e.boxes_meet(f)) {
                let Some(u) = e.dir.cross(&f.dir).try_normalize(1e-12) else {
                    continue;
                };
                for s in [u, -u] {
                    if e.holds(s) && f.holds(s) {
                        normals.push(s);
                    }
                }
            }
        }
        let widths = normals
            .iter()
            .map(|&u| a.support(u) + a.support(-u))
            .collect();
        let points: Vec<parry3d::math::Vector> = a.vertices().iter().map(|&v| to_glam(v)).collect();
        let tris: Vec<[u32; 3]> = a.triangles().iter().map(|t| t.map(|i| i as u32)).collect();
        let shape = ConvexPolyhedron::from_convex_mesh(points.clone(), &tris)
            .or_else(|| ConvexPolyhedron::from_convex_hull(&points));
        Self {
            normals,
            widths,
            radius: 2.0 * r,
            shape,
        }
    }

    /// Number of candidate facet normals of `D`.
    pub fn normal_count(&self) -> usize {
        self.normals.len()
    }

    /// Signed depth of `d` in `D` (no finger radius).
    pub fn depth(&self, d: Vec3) -> f64 {
        let inside = self
            .normals
            .iter()
            .zip(&self.widths)
            .map(|(u, w)| w - u.dot(&d))
            .fold(f64::INFINITY, f64::min);
        if inside >= 0.0 {
            return inside;
        }
        let Some(shape) = &self.shape else {
            return inside; // an upper bound; parry could not build the shape
        };
        let pose = parry3d::math::Pose::from_translation(to_glam(d));
        match parry3d::query::distance(&parry3d::math::Pose::IDENTITY, shape, &pose, shape) {
            Ok(dist) => -dist.distance.max(-inside),
            Err(_) => inside,
        }
    }

    /// The pair slack `e(i, j)` for finger centres `p_i`, `p_j`: depth of `p_j − p_i` in
    /// `D ⊕ B(2r)`.
    pub fn slack(&self, p_i: Vec3, p_j: Vec3) -> f64 {
        self.depth(p_j - p_i) + self.radius
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::mesh::Solid;

    #[test]
    fn cube_difference_body_is_the_doubled_cube() {
        let a = Polytope::of_solid(&Solid::cuboid(1.0, 1.0, 1.0).unwrap())
            .unwrap()
            .polytope;
        let d = DifferenceBody::new(&a, 0.0);
        // Face centres +x and +y: d = (−1/2, 1/2, 0), D = [−1, 1]³: depth 1/2.
        let e = d.slack(Vec3::x() / 2.0, Vec3::y() / 2.0);
        assert!((e - 0.5).abs() < 1e-15, "{e}");
        // Outside along a diagonal: d = (2, 2, 0) is √2 from the corner (1, 1, 0).
        assert!((d.depth(Vec3::new(2.0, 2.0, 0.0)) + 2f64.sqrt()).abs() < 1e-9);
        let r = DifferenceBody::new(&a, 0.1);
        assert!((r.slack(Vec3::x() / 2.0, Vec3::y() / 2.0) - 0.7).abs() < 1e-15);
    }

    #[test]
    fn tetrahedron_difference_body_is_a_cuboctahedron() {
        // A = conv{(1,1,1), (1,−1,−1), (−1,1,−1), (−1,−1,1)}: D = conv of the twelve
        // permutations of (±2, ±2, 0), with squares at distance 2 and triangles at 4/√3.
        let v: Vec<Vec3> = [(1., 1., 1.), (1., -1., -1.), (-1., 1., -1.), (-1., -1., 1.)]
            .iter()
            .map(|&(x, y, z)| Vec3::new(x, y, z))
            .collect();
        let a =
            Polytope::from_convex_mesh(v, &[[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]]).unwrap();
        let d = DifferenceBody::new(&a, 0.0);
        assert!((d.depth(Vec3::zeros()) - 2.0).abs() < 1e-12);
        assert!((d.depth(Vec3::new(0.0, 2.0, 2.0) / 3.0) - 4.0 / 3.0).abs() < 1e-12);
        let diag = Vec3::repeat(1.0).normalize();
        assert!((d.depth(diag) - (4.0 / 3f64.sqrt() - 1.0)).abs() < 1e-12);
    }
}
