//! The winding-number certificate of a translational cage (DESIGN §11).
//!
//! Translations `t` of the object are free when no finger is inside the moved object, i.e.
//! `t ∉ int O_l` for every finger, `O_l = p_l − A ⊕ B(r)`; at contact the start `t = 0` lies on
//! the boundary of every `O_l`.
//!
//! Construction:
//! 1. triangulate the finger hull (faces `(i, j, k)` counter-clockwise from outside) and take
//!    its barycentric subdivision: for each face, six triangles `(v_i, m_ij, g)`,
//!    `(m_ij, v_j, g)`, … of vertex, edge midpoint and face centre;
//! 2. map `v_l ↦ c_l` (deepest point of `O_l`), `m_lm ↦ c_lm` (deepest point of `O_l ∩ O_m`),
//!    `g ↦ c_lmk` (deepest point of `O_l ∩ O_m ∩ O_k`), linearly on each triangle. The image
//!    `S` is a closed triangulated surface (the image of a sphere), and the triangle
//!    `(c_l, c_lm, c_lmk)` lies in the convex `O_l` (its three corners do);
//! 3. compute the winding number `w` of `S` around the origin: the sum of the triangles' signed
//!    solid angles (Van Oosterom–Strackee) over `4π`.
//!
//! **Why it proves a cage.** The signed depth in a convex set is concave, so every point of the
//! triangle `(c_l, c_lm, c_lmk)` is at depth at least `min(t_l, t_lm, t_lmk) = t_lmk` in `O_l`
//! (depths only fall as obstacles are added). With `b = min_faces t_lmk > 0`, every point of
//! `S` is at depth `≥ b` in some obstacle: `S ⊂ ∪ int O_l`, and `S` keeps distance `≥ b` from the
//! origin (which is on every `∂O_l`). The winding number is constant on each component of
//! `ℝ³ ∖ S` and zero far away; if `w(0) ≠ 0`, every path from the origin to infinity crosses `S`,
//! hence enters some `int O_l`: no free escape exists, the object is translationally caged.
//!
//! **Why it survives errors below `b`.** Move finger `l` by `δ_l` with `|δ_l| < b` (equivalently,
//! the object is displaced by less than `b`). Points at depth `≥ b` in `O_l` stay inside
//! `O_l + δ_l`, so the *same* surface `S` still lies in the moved obstacles' interiors, and
//! `w(0)` is unchanged: every free translation in the origin's component of `ℝ³ ∖ S` — which
//! contains the ball `B(0, b)`, so every object displacement below `b` — is caged. This is
//! DESIGN's claim, made precise: it guarantees the cage for every *free* start pose within `b`
//! (a start pose in collision is the fingers pressing into the object, which the certificate
//! does not describe).
//!
//! Remarks: `w` depends only on the finger set, not on which interior points are used (moving
//! the points within their convex regions never crosses the origin, so it is a homotopy in
//! `ℝ³ ∖ {0}`); and `b` is the best margin any surface of this combinatorics can have, since a
//! triangle meeting `c_lmk` lies in all three obstacles there.

use super::Vec3;
use crate::kernel::WINDING_TOL;
use serde::Serialize;

/// One triangle of the certificate surface and the finger whose obstacle holds it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CertificateTriangle {
    /// Corners `(c_l, c_lm, c_lmk)` or `(c_lm, c_m, c_lmk)`, oriented as the finger hull.
    pub corners: [Vec3; 3],
    /// The finger `l` with the triangle inside `O_l` (index in the set).
    pub finger: usize,
}

/// Signed solid angle of the triangle `(a, b, c)` seen from the origin, in `(−2π, 2π]`
/// (Van Oosterom & Strackee, 1983): `tan(Ω/2) = a·(b×c) / (|a||b||c| + (a·b)|c| + (a·c)|b| +
/// (b·c)|a|)`.
pub fn solid_angle(a: Vec3, b: Vec3, c: Vec3) -> f64 {
    let (la, lb, lc) = (a.norm(), b.norm(), c.norm());
    let num = a.dot(&b.cross(&c));
    let den = la * lb * lc + a.dot(&b) * lc + a.dot(&c) * lb + b.dot(&c) * la;
    2.0 * num.atan2(den)
}

/// The winding number of a closed triangulated surface around the origin, when the sum of
/// solid angles is within [`WINDING_TOL`] of a multiple of `4π` (else `None`: the origin is
/// on or too near the surface).
pub fn winding_number<'a>(triangles: impl IntoIterator<Item = &'a [Vec3; 3]>) -> Option<i32> {
    let sum: f64 = triangles
        .into_iter()
        .map(|t| solid_angle(t[0], t[1], t[2]))
        .sum();
    let w = sum / (4.0 * std::f64::consts::PI);
    let k = w.round();
    ((w - k).abs() <= WINDING_TOL && k.abs() < i32::MAX as f64).then_some(k as i32)
}

/// The certificate surface of a triangulated finger hull.
///
/// `faces` are finger triples (indices in the set) counter-clockwise from outside, with
/// `face_points[f]` the deepest point of face `f`'s three obstacles; `pair_point(l, m)` and
/// `single_point(l)` give the deepest points of two obstacles and of one.
pub fn surface(
    faces: &[[usize; 3]],
    face_points: &[Vec3],
    pair_point: &dyn Fn(usize, usize) -> Vec3,
    single_point: &dyn Fn(usize) -> Vec3,
) -> Vec<CertificateTriangle> {
    let mut out = Vec::with_capacity(6 * faces.len());
    for (face, &g) in faces.iter().zip(face_points) {
        for e in 0..3 {
            let (l, m) = (face[e], face[(e + 1) % 3]);
            let c_lm = pair_point(l, m);
            out.push(CertificateTriangle {
                corners: [single_point(l), c_lm, g],
                finger: l,
            });
            out.push(CertificateTriangle {
                corners: [c_lm, single_point(m), g],
                finger: m,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn octahedron_faces() -> (Vec<Vec3>, Vec<[usize; 3]>) {
        let v = vec![
            Vec3::x(),
            -Vec3::x(),
            Vec3::y(),
            -Vec3::y(),
            Vec3::z(),
            -Vec3::z(),
        ];
        let mut f = Vec::new();
        for (a, b) in [(0, 2), (2, 1), (1, 3), (3, 0)] {
            f.push([a, b, 4]);
            f.push([b, a, 5]);
        }
        (v, f)
    }

    #[test]
    fn octahedron_winds_once_around_inner_points_only() {
        let (v, f) = octahedron_faces();
        let tri =
            |shift: Vec3| -> Vec<[Vec3; 3]> { f.iter().map(|t| t.map(|i| v[i] - shift)).collect() };
        assert_eq!(winding_number(&tri(Vec3::zeros())), Some(1));
        assert_eq!(winding_number(&tri(Vec3::new(0.2, 0.1, 0.3))), Some(1));
        assert_eq!(winding_number(&tri(Vec3::new(2.0, 0.0, 0.0))), Some(0));
        let inverted: Vec<[Vec3; 3]> = tri(Vec3::zeros())
            .iter()
            .map(|t| [t[0], t[2], t[1]])
            .collect();
        assert_eq!(winding_number(&inverted), Some(-1));
    }

    #[test]
    fn subdivided_surface_has_the_hull_winding() {
        let (v, f) = octahedron_faces();
        let g: Vec<Vec3> = f
            .iter()
            .map(|t| (v[t[0]] + v[t[1]] + v[t[2]]) / 3.0)
            .collect();
        let s = surface(&f, &g, &|l, m| (v[l] + v[m]) / 2.0, &|l| v[l]);
        assert_eq!(s.len(), 48);
        assert_eq!(winding_number(s.iter().map(|t| &t.corners)), Some(1));
    }
}
