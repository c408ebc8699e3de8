//! Pivots on the object's surface (DESIGN §11): `N` candidate finger contacts spread evenly
//! over `∂A`, each with its outward normal; with finger radius `r` the finger centre is the
//! contact pushed out by `r` along the normal (a point of `∂(A ⊕ B(r))`).
//!
//! The rule (deterministic, seeded):
//! 1. candidates: `candidates_per_pivot · N` points, area-weighted and stratified: candidate `k`
//!    falls at cumulative area `(k + U_k) / M` of the hull triangles (in the polytope's triangle
//!    order), uniform inside its triangle (`U_k` and the barycentric coordinates from the
//!    project's [`Rng`] with the given seed);
//! 2. farthest-point selection: the first pivot is the candidate farthest from the object's
//!    deepest point (ties: the lower index), each next one the candidate farthest from all
//!    pivots chosen so far (Euclidean; ties: the lower index), so the pivots are spread with
//!    nearly equal spacing `≈ √(area / N)`;
//! 3. each pivot's normal is its facet's normal (a candidate lies inside a triangle with
//!    probability one; [`Polytope::normal_at`] defines one on edges and vertices).

use super::polytope::Polytope;
use super::Vec3;
use crate::rng::Rng;
use serde::{Deserialize, Serialize};

/// Parameters of the pivot rule.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PivotParams {
    /// Number of pivots `N` (default 200, DESIGN §11).
    pub count: usize,
    /// Candidates sampled per pivot before the farthest-point selection (default 24: enough
    /// for the spacing to vary by a few per cent, cheap at `N` = 200).
    pub candidates_per_pivot: usize,
}

impl Default for PivotParams {
    fn default() -> Self {
        Self {
            count: 200,
            candidates_per_pivot: 24,
        }
    }
}

/// One pivot.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Pivot3 {
    /// Finger centre at contact (on `∂(A ⊕ B(r))`).
    pub position: Vec3,
    /// The contact point on `∂A`.
    pub contact: Vec3,
    /// Outward unit normal.
    pub normal: Vec3,
    /// The hull facet the contact lies on.
    pub facet: usize,
}

/// Candidate contacts with their facets.
fn candidates(a: &Polytope, m: usize, rng: &mut Rng) -> Vec<(Vec3, usize)> {
    let v = a.vertices();
    let areas: Vec<f64> = a
        .triangles()
        .iter()
        .map(|t| (v[t[1]] - v[t[0]]).cross(&(v[t[2]] - v[t[0]])).norm() / 2.0)
        .collect();
    let mut cumulative = Vec::with_capacity(areas.len());
    let mut total = 0.0;
    for s in &areas {
        total += s;
        cumulative.push(total);
    }
    (0..m)
        .map(|k| {
            let target = (k as f64 + rng.next_f64()) / m as f64 * total;
            let t = cumulative
                .partition_point(|&c| c < target)
                .min(areas.len() - 1);
            let tri = a.triangles()[t];
            let (s1, s2) = (rng.next_f64().sqrt(), rng.next_f64());
            let p = v[tri[0]] * (1.0 - s1) + v[tri[1]] * (s1 * (1.0 - s2)) + v[tri[2]] * (s1 * s2);
            (p, a.triangle_facet()[t])
        })
        .collect()
}

/// The pivots of `a` for fingers of radius `r`, sampled with `seed` (see the module doc).
pub fn sample_pivots(a: &Polytope, r: f64, params: &PivotParams, seed: u64) -> Vec<Pivot3> {
    let n = params.count;
    if n == 0 || a.triangles().is_empty() {
        return Vec::new();
    }
    let mut rng = Rng::new(seed);
    let cand = candidates(a, n * params.candidates_per_pivot.max(1), &mut rng);
    let argmax = |d: &[f64]| {
        d.iter()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |b, (i, &x)| if x > b.1 { (i, x) } else { b },
            )
            .0
    };
    let centre = a.centre();
    let from_centre: Vec<f64> = cand
        .iter()
        .map(|(p, _)| (p - centre).norm_squared())
        .collect();
    let first = argmax(&from_centre);
    let mut dist: Vec<f64> = cand
        .iter()
        .map(|(p, _)| (p - cand[first].0).norm_squared())
        .collect();
    let mut chosen = vec![first];
    while chosen.len() < n.min(cand.len()) {
        let k = argmax(&dist);
        chosen.push(k);
        let pk = cand[k].0;
        for (d, (p, _)) in dist.iter_mut().zip(&cand) {
            *d = d.min((p - pk).norm_squared());
        }
    }
    chosen
        .into_iter()
        .map(|k| {
            let (contact, facet) = cand[k];
            let normal = a.facets()[facet].normal;
            Pivot3 {
                position: contact + normal * r,
                contact,
                normal,
                facet,
            }
        })
        .collect()
}

/// A finger at an arbitrary boundary point `contact` of `a` (e.g. a face centre in tests),
/// with the normal of [`Polytope::normal_at`].
pub fn pivot_at(a: &Polytope, contact: Vec3, r: f64) -> Pivot3 {
    let normal = a.normal_at(contact);
    let facet = a
        .facets()
        .iter()
        .enumerate()
        .min_by(|x, y| {
            x.1.normal
                .dot(&normal)
                .total_cmp(&y.1.normal.dot(&normal))
                .reverse()
        })
        .map_or(0, |(i, _)| i);
    Pivot3 {
        position: contact + normal * r,
        contact,
        normal,
        facet,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::mesh::Solid;

    #[test]
    fn pivots_cover_the_cube_evenly() {
        let a = Polytope::of_solid(&Solid::cuboid(1.0, 1.0, 1.0).unwrap())
            .unwrap()
            .polytope;
        let p = sample_pivots(&a, 0.0, &PivotParams::default(), 0);
        assert_eq!(p.len(), 200);
        let mut per_face = [0usize; 6];
        for q in &p {
            assert!(a.depth(q.contact).abs() < 1e-12, "on the surface");
            let f = a.facets()[q.facet];
            assert!((f.normal.dot(&q.contact) - f.offset).abs() < 1e-12);
            per_face[q.facet] += 1;
        }
        // 200 / 6 ≈ 33 per face.
        assert!(
            per_face.iter().all(|&c| (28..=39).contains(&c)),
            "{per_face:?}"
        );
        let again = sample_pivots(&a, 0.0, &PivotParams::default(), 0);
        assert_eq!(p, again, "deterministic");
    }
}
