//! The convex object `A` (DESIGN §11): the convex hull of a mesh as a polytope with both
//! representations the margins need.
//!
//! 1. Hull: parry's quickhull of the mesh points (a built-in shape is convex by construction
//!    and taken as it is), triangles oriented outward.
//! 2. Facets: adjacent triangles whose normals agree within
//!    [`SPATIAL_COPLANAR_DOT_TOL`](crate::kernel::SPATIAL_COPLANAR_DOT_TOL) are one facet
//!    `{y : n·y ≤ h}` (unit `n`, `h` the largest `n·v` over its vertices, so the H-polytope
//!    contains the hull); edges join two different facets.
//! 3. Measures: support `h_A(u)`, signed depth (plane slacks inside, `−distance` outside),
//!    the deepest point (Chebyshev centre) and inradius by the depth LP ([`super::lp`]), area,
//!    volume, and the mean width `w̄ = (1/4π) Σ_edges ℓ_e ψ_e` (`ψ_e` the exterior dihedral
//!    angle). `π w̄` is the mean perimeter of the object's shadows (Cauchy), the 3D stand-in for
//!    the 2D hull perimeter in the τ rule ([`Polytope::surface_scale`]).
//! 4. Convexity of the mesh: it is convex when every mesh point lies on the hull's boundary
//!    (within [`SPATIAL_PLANE_REL_TOL`] × diameter); a non-convex mesh is planned on its hull.

use super::lp::ChebyshevLp;
use super::mesh::{MeshError, MeshSource, Solid};
use super::Vec3;
use crate::kernel::{SPATIAL_COPLANAR_DOT_TOL, SPATIAL_PLANE_REL_TOL};
use parry3d::query::PointQuery;
use serde::Serialize;
use std::collections::HashMap;

/// A facet plane `{y : normal · y ≤ offset}` of the polytope.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Facet {
    /// Outward unit normal.
    pub normal: Vec3,
    /// Offset `h` (the support value in the normal's direction).
    pub offset: f64,
}

/// An edge between two facets.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct HullEdge {
    /// End points (vertex indices).
    pub vertices: [usize; 2],
    /// The two facets meeting there.
    pub facets: [usize; 2],
}

/// A convex polytope (the object's hull) with its facets, edges and measures.
#[derive(Clone, Debug, Serialize)]
pub struct Polytope {
    vertices: Vec<Vec3>,
    triangles: Vec<[usize; 3]>,
    triangle_facet: Vec<usize>,
    facets: Vec<Facet>,
    edges: Vec<HullEdge>,
    centre: Vec3,
    inradius: f64,
    diameter: f64,
    area: f64,
    volume: f64,
    mean_width: f64,
    #[serde(skip)]
    lp: ChebyshevLp,
}

/// The hull of a solid and what it says about the solid's convexity.
#[derive(Clone, Debug)]
pub struct Hulled {
    /// The convex polytope the planner works on.
    pub polytope: Polytope,
    /// Whether every mesh point lies on the hull's boundary.
    pub convex: bool,
    /// Mesh volume / hull volume, when the mesh is closed (every edge shared by two triangles).
    pub solidity: Option<f64>,
}

impl Polytope {
    /// The convex hull of `solid` (a built-in is convex and used as it is).
    pub fn of_solid(solid: &Solid) -> Result<Hulled, MeshError> {
        let fail = |message: String| MeshError::Hull {
            path: solid.label(),
            message,
        };
        let polytope = if *solid.source() == MeshSource::Builtin {
            Self::from_convex_mesh(solid.points().to_vec(), solid.triangles())
        } else {
            let glam: Vec<parry3d::math::Vector> =
                solid.points().iter().map(|p| to_glam(*p)).collect();
            let (v, t) = parry3d::transformation::try_convex_hull(&glam)
                .map_err(|e| fail(format!("{e:?}")))?;
            let v: Vec<Vec3> = v.into_iter().map(from_glam).collect();
            let t: Vec<[usize; 3]> = t.iter().map(|t| t.map(|i| i as usize)).collect();
            Self::from_convex_mesh(v, &t)
        }
        .map_err(fail)?;
        let tol = SPATIAL_PLANE_REL_TOL * polytope.diameter;
        let convex = solid
            .points()
            .iter()
            .all(|&p| polytope.depth_inside(p) <= tol);
        let solidity = mesh_volume(solid).map(|v| v / polytope.volume);
        Ok(Hulled {
            polytope,
            convex,
            solidity,
        })
    }

    /// A polytope from a closed convex triangle mesh (any consistent orientation).
    pub fn from_convex_mesh(points: Vec<Vec3>, triangles: &[[usize; 3]]) -> Result<Self, String> {
        let (vertices, mut triangles) = compact(points, triangles);
        if triangles.len() < 4 {
            return Err(format!("{} hull triangles", triangles.len()));
        }
        let inner: Vec3 = vertices.iter().sum::<Vec3>() / vertices.len() as f64;
        let signed: f64 = triangles
            .iter()
            .map(|t| tet_volume(&vertices, t, inner))
            .sum();
        if signed < 0.0 {
            triangles.iter_mut().for_each(|t| t.swap(1, 2));
        }
        let diameter = bbox_diagonal(&vertices);
        // Slivers (zero area within rounding) have no normal; dropping them leaves the facets.
        let sliver = (SPATIAL_PLANE_REL_TOL * diameter).powi(2);
        triangles.retain(|t| tri_normal(&vertices, t).norm() > sliver);
        let (triangle_facet, facets) = merge_facets(&vertices, &triangles);
        let edges = facet_edges(&triangles, &triangle_facet);
        let area = triangles
            .iter()
            .map(|t| tri_normal(&vertices, t).norm() / 2.0)
            .sum();
        let volume = signed.abs();
        let mean_width = mean_width(&vertices, &facets, &edges);
        let normals: Vec<Vec3> = facets.iter().map(|f| f.normal).collect();
        let offsets: Vec<f64> = facets.iter().map(|f| f.offset).collect();
        let lp = ChebyshevLp::new(&normals, &offsets, diameter).map_err(|e| e.to_string())?;
        let best = lp.solve(&offsets);
        Ok(Self {
            vertices,
            triangles,
            triangle_facet,
            facets,
            edges,
            centre: best.point,
            inradius: best.value,
            diameter,
            area,
            volume,
            mean_width,
            lp,
        })
    }

    /// Hull vertices.
    pub fn vertices(&self) -> &[Vec3] {
        &self.vertices
    }
    /// Hull triangles, outward (counter-clockwise seen from outside).
    pub fn triangles(&self) -> &[[usize; 3]] {
        &self.triangles
    }
    /// The facet each triangle belongs to.
    pub fn triangle_facet(&self) -> &[usize] {
        &self.triangle_facet
    }
    /// Facet planes.
    pub fn facets(&self) -> &[Facet] {
        &self.facets
    }
    /// Edges between facets.
    pub fn edges(&self) -> &[HullEdge] {
        &self.edges
    }
    /// The deepest point (Chebyshev centre).
    pub fn centre(&self) -> Vec3 {
        self.centre
    }
    /// Radius of the largest inscribed ball.
    pub fn inradius(&self) -> f64 {
        self.inradius
    }
    /// Diagonal of the bounding box: the length scale of tolerances.
    pub fn diameter(&self) -> f64 {
        self.diameter
    }
    /// Surface area.
    pub fn area(&self) -> f64 {
        self.area
    }
    /// Volume.
    pub fn volume(&self) -> f64 {
        self.volume
    }
    /// Mean width `w̄`.
    pub fn mean_width(&self) -> f64 {
        self.mean_width
    }
    /// `π w̄`: the mean perimeter of the shadows, the τ rule's length scale in 3D.
    pub fn surface_scale(&self) -> f64 {
        std::f64::consts::PI * self.mean_width
    }
    /// The depth LP of this polytope's facets.
    pub fn lp(&self) -> &ChebyshevLp {
        &self.lp
    }

    /// Support function `h_A(u) = max_v u·v`.
    pub fn support(&self, u: Vec3) -> f64 {
        self.vertices
            .iter()
            .map(|v| u.dot(v))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// `min_f (h_f − n_f·y)`: the depth of `y` when inside, an upper bound on it outside.
    pub fn depth_inside(&self, y: Vec3) -> f64 {
        self.facets
            .iter()
            .map(|f| f.offset - f.normal.dot(&y))
            .fold(f64::INFINITY, f64::min)
    }

    /// Euclidean distance from `y` to the polytope (0 inside), exact: the nearest hull
    /// triangle, projected with parry.
    pub fn distance(&self, y: Vec3) -> f64 {
        if self.depth_inside(y) >= 0.0 {
            return 0.0;
        }
        let q = to_glam(y);
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| to_glam(self.vertices[i]));
                parry3d::shape::Triangle::new(a, b, c).distance_to_local_point(q, false)
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Signed depth of `y`: positive inside (distance to the boundary), `−distance` outside.
    pub fn depth(&self, y: Vec3) -> f64 {
        let d = self.depth_inside(y);
        if d >= 0.0 {
            d
        } else {
            -self.distance(y)
        }
    }

    /// The outward normal at a boundary point: the normalised mean of the normals of the
    /// facets through it (within [`SPATIAL_PLANE_REL_TOL`] × diameter); a face point gets its
    /// facet's normal, an edge or vertex point a direction inside its normal cone.
    pub fn normal_at(&self, y: Vec3) -> Vec3 {
        let tol = SPATIAL_PLANE_REL_TOL * self.diameter;
        let sum: Vec3 = self
            .facets
            .iter()
            .filter(|f| (f.offset - f.normal.dot(&y)).abs() <= tol)
            .map(|f| f.normal)
            .sum();
        let n = sum.norm();
        if n > 0.0 {
            sum / n
        } else {
            // Not on the boundary: the normal of the nearest facet plane.
            self.facets
                .iter()
                .min_by(|a, b| {
                    (a.offset - a.normal.dot(&y))
                        .abs()
                        .total_cmp(&(b.offset - b.normal.dot(&y)).abs())
                })
                .map_or(Vec3::z(), |f| f.normal)
        }
    }
}

/// nalgebra → glam (parry's vector type).
pub(crate) fn to_glam(v: Vec3) -> parry3d::math::Vector {
    parry3d::math::Vector::new(v.x, v.y, v.z)
}

/// glam → nalgebra.
pub(crate) fn from_glam(v: parry3d::math::Vector) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

fn tri_normal(v: &[Vec3], t: &[usize; 3]) -> Vec3 {
    (v[t[1]] - v[t[0]]).cross(&(v[t[2]] - v[t[0]]))
}

fn tet_volume(v: &[Vec3], t: &[usize; 3], apex: Vec3) -> f64 {
    (v[t[0]] - apex).dot(&(v[t[1]] - apex).cross(&(v[t[2]] - apex))) / 6.0
}

fn bbox_diagonal(v: &[Vec3]) -> f64 {
    let lo = v.iter().fold(Vec3::repeat(f64::INFINITY), |a, p| a.inf(p));
    let hi = v
        .iter()
        .fold(Vec3::repeat(f64::NEG_INFINITY), |a, p| a.sup(p));
    (hi - lo).norm()
}

/// Keeps only the points the triangles use, re-indexed in first-use order.
fn compact(points: Vec<Vec3>, triangles: &[[usize; 3]]) -> (Vec<Vec3>, Vec<[usize; 3]>) {
    let mut map = vec![usize::MAX; points.len()];
    let mut out = Vec::new();
    let tris = triangles
        .iter()
        .filter(|t| t.iter().all(|&i| i < points.len()))
        .map(|t| {
            t.map(|i| {
                if map[i] == usize::MAX {
                    map[i] = out.len();
                    out.push(points[i]);
                }
                map[i]
            })
        })
        .filter(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
        .collect();
    (out, tris)
}

fn edge_map(triangles: &[[usize; 3]]) -> HashMap<(usize, usize), Vec<usize>> {
    let mut m: HashMap<(usize, usize), Vec<usize>> = HashMap::new();
    for (k, t) in triangles.iter().enumerate() {
        for e in 0..3 {
            let (a, b) = (t[e], t[(e + 1) % 3]);
            m.entry((a.min(b), a.max(b))).or_default().push(k);
        }
    }
    m
}

/// Groups adjacent near-coplanar triangles into facets (union–find, deterministic order).
fn merge_facets(v: &[Vec3], triangles: &[[usize; 3]]) -> (Vec<usize>, Vec<Facet>) {
    let normals: Vec<Vec3> = triangles.iter().map(|t| tri_normal(v, t)).collect();
    let unit: Vec<Vec3> = normals.iter().map(|n| n.normalize()).collect();
    let mut parent: Vec<usize> = (0..triangles.len()).collect();
    fn root(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    let mut edges: Vec<((usize, usize), Vec<usize>)> = edge_map(triangles).into_iter().collect();
    edges.sort_unstable();
    for (_, ts) in &edges {
        if let [a, b] = ts[..] {
            if unit[a].dot(&unit[b]) > 1.0 - SPATIAL_COPLANAR_DOT_TOL {
                let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
                parent[ra.max(rb)] = ra.min(rb);
            }
        }
    }
    let mut id = vec![usize::MAX; triangles.len()];
    let mut sums: Vec<Vec3> = Vec::new();
    let mut members: Vec<Vec<usize>> = Vec::new();
    for k in 0..triangles.len() {
        let r = root(&mut parent, k);
        if id[r] == usize::MAX {
            id[r] = sums.len();
            sums.push(Vec3::zeros());
            members.push(Vec::new());
        }
        id[k] = id[r];
        sums[id[k]] += normals[k];
        members[id[k]].push(k);
    }
    let facets = sums
        .iter()
        .zip(&members)
        .map(|(s, m)| {
            let normal = s.normalize();
            let offset = m
                .iter()
                .flat_map(|&k| triangles[k].iter().map(|&i| normal.dot(&v[i])))
                .fold(f64::NEG_INFINITY, f64::max);
            Facet { normal, offset }
        })
        .collect();
    (id, facets)
}

fn facet_edges(triangles: &[[usize; 3]], facet: &[usize]) -> Vec<HullEdge> {
    let mut edges: Vec<HullEdge> = edge_map(triangles)
        .into_iter()
        .filter_map(|((a, b), ts)| match ts[..] {
            [s, t] if facet[s] != facet[t] => Some(HullEdge {
                vertices: [a, b],
                facets: [facet[s], facet[t]],
            }),
            _ => None,
        })
        .collect();
    edges.sort_unstable_by_key(|e| e.vertices);
    edges
}

fn mean_width(v: &[Vec3], facets: &[Facet], edges: &[HullEdge]) -> f64 {
    let sum: f64 = edges
        .iter()
        .map(|e| {
            let (n1, n2) = (facets[e.facets[0]].normal, facets[e.facets[1]].normal);
            let psi = n1.cross(&n2).norm().atan2(n1.dot(&n2));
            (v[e.vertices[1]] - v[e.vertices[0]]).norm() * psi
        })
        .sum();
    sum / (4.0 * std::f64::consts::PI)
}

/// Volume of a closed mesh (every edge shared by exactly two triangles), else `None`.
fn mesh_volume(solid: &Solid) -> Option<f64> {
    let t = solid.triangles();
    if t.is_empty() || edge_map(t).values().any(|ts| ts.len() != 2) {
        return None;
    }
    let apex = solid.points().first().copied()?;
    Some(
        t.iter()
            .map(|t| tet_volume(solid.points(), t, apex))
            .sum::<f64>()
            .abs(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_measures() {
        let h = Polytope::of_solid(&Solid::cuboid(2.0, 3.0, 4.0).unwrap()).unwrap();
        let p = &h.polytope;
        assert!(h.convex);
        assert!((h.solidity.unwrap() - 1.0).abs() < 1e-12);
        assert_eq!(p.facets().len(), 6);
        assert_eq!(p.edges().len(), 12, "the box edges; no face diagonals");
        assert!((p.volume() - 24.0).abs() < 1e-12);
        assert!((p.area() - 52.0).abs() < 1e-12);
        // Mean width of a box: (a + b + c) / 2.
        assert!((p.mean_width() - 4.5).abs() < 1e-12);
        assert!((p.inradius() - 1.0).abs() < 1e-12);
        assert!((p.depth(Vec3::new(0.5, 0.0, 0.0)) - 0.5).abs() < 1e-12);
        assert!((p.depth(Vec3::new(2.0, 2.5, 0.0)) + 2f64.sqrt()).abs() < 1e-12);
        let edge = Vec3::new(1.0, 1.5, 0.0);
        let n = p.normal_at(edge);
        assert!((n - Vec3::new(1.0, 1.0, 0.0).normalize()).norm() < 1e-12);
    }
}
