//! Deepest common points of finger C-obstacles (DESIGN §11): for fingers `L` (one, two or
//! three of them) with centres `p_l`, `t(L) = max_x min_{l ∈ L} depth(x, O_l)` with
//! `O_l = p_l − A ⊕ B(r)`.
//!
//! 1. Core LP ([`super::lp`]): with `y = −x`, `x` lies in every `p_l − A` shrunk by `s` exactly
//!    when `n_f · y + s ≤ h_f − max_l n_f · p_l` for every facet; the LP gives the core value
//!    `c` and its point.
//! 2. `c ≥ 0`: the point lies in every core obstacle, where the depth in the rounded obstacle
//!    is the core depth plus `r`, so `t = c + r` exactly ([`DepthMethod::Lp`]).
//! 3. `c < 0`: the LP value overestimates (offsetting a polytope's planes grows it more than
//!    the Euclidean offset), so `t` is computed exactly as `r − min_x max_l dist(x, p_l − A)`,
//!    a small second-order cone programme solved with `clarabel` ([`DepthMethod::Socp`]); if
//!    clarabel fails, the value at the LP's point is used ([`DepthMethod::Bound`]).
//! 4. Whatever the method, the reported depth is the one *attained* at the reported point,
//!    evaluated exactly ([`depth_at`]): never more than the true `t`, and equal to it up to the
//!    solvers' tolerance (exact at an LP vertex).
//!
//! `c + r` is always an upper bound on `t` ([`upper_bound`]); the searches use it to reject a
//! set without the exact computation (a face with `c + r ≤ 0` can never certify).

use super::polytope::Polytope;
use super::Vec3;
use serde::Serialize;

/// How a depth was computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DepthMethod {
    /// The core LP (exact: its value is non-negative).
    Lp,
    /// The exact second-order cone programme (the core LP's value was negative).
    Socp,
    /// The value at the LP's point (a lower bound), because the SOCP failed.
    Bound,
}

/// The deepest common point of some obstacles.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Deepest {
    /// The point, in translation space (C-space of the object).
    pub point: Vec3,
    /// `min_l depth(point, O_l)`: the depth attained at `point`.
    pub depth: f64,
    /// How it was found.
    pub method: DepthMethod,
}

/// The exact `min_l depth(x, O_l)` at a point `x`.
pub fn depth_at(a: &Polytope, r: f64, centres: &[Vec3], x: Vec3) -> f64 {
    centres
        .iter()
        .map(|p| r + a.depth(p - x))
        .fold(f64::INFINITY, f64::min)
}

/// The core LP's value and point `(c, x)`: `c + r ≥ t` always, `= t` when `c ≥ 0`.
pub fn core(a: &Polytope, centres: &[Vec3]) -> (f64, Vec3) {
    let beta: Vec<f64> = a
        .facets()
        .iter()
        .map(|f| {
            let top = centres
                .iter()
                .map(|p| f.normal.dot(p))
                .fold(f64::NEG_INFINITY, f64::max);
            f.offset - top
        })
        .collect();
    let s = a.lp().solve(&beta);
    (s.value, -s.point)
}

/// [`core`] of three centres from their facet heights `n_f · p_l` (`heights[l][f]`, computed
/// as `facets[f].normal.dot(&p_l)`) and the facet offsets: the same LP offsets, bit for bit
/// (the same maximum in the same order), without the dot products.
pub fn core_from_heights(a: &Polytope, offsets: &[f64], heights: [&[f64]; 3]) -> (f64, Vec3) {
    let m = offsets.len();
    let [h0, h1, h2] = heights.map(|h| &h[..m]);
    let beta: Vec<f64> = (0..m)
        .map(|f| offsets[f] - f64::NEG_INFINITY.max(h0[f]).max(h1[f]).max(h2[f]))
        .collect();
    let s = a.lp().solve(&beta);
    (s.value, -s.point)
}

/// An upper bound on `t` (exact when the core is non-empty).
pub fn upper_bound(a: &Polytope, r: f64, centres: &[Vec3]) -> f64 {
    core(a, centres).0 + r
}

/// The deepest common point of the obstacles of fingers at `centres` (radius `r`).
pub fn deepest(a: &Polytope, r: f64, centres: &[Vec3]) -> Deepest {
    let (c, x) = core(a, centres);
    if c >= 0.0 {
        return Deepest {
            point: x,
            depth: c + r,
            method: DepthMethod::Lp,
        };
    }
    let at_lp = depth_at(a, r, centres, x);
    match socp(a, centres) {
        Some(y) => {
            let d = depth_at(a, r, centres, y);
            if d >= at_lp {
                return Deepest {
                    point: y,
                    depth: d,
                    method: DepthMethod::Socp,
                };
            }
            Deepest {
                point: x,
                depth: at_lp,
                method: DepthMethod::Socp,
            }
        }
        None => Deepest {
            point: x,
            depth: at_lp,
            method: DepthMethod::Bound,
        },
    }
}

/// `argmin_x max_l dist(x, p_l − A)` by clarabel, in units of the object's diameter:
/// variables `(x, a_1 … a_k, ρ)`, minimise `ρ` with `a_l ∈ A` and `|p_l − x − a_l| ≤ ρ`.
fn socp(a: &Polytope, centres: &[Vec3]) -> Option<Vec3> {
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::{
        DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
    };
    let k = centres.len();
    let unit = a.diameter();
    let nv = 3 + 3 * k + 1;
    let rho = nv - 1;
    let (mut rows, mut cols, mut vals, mut b) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut row = 0;
    for l in 0..k {
        for f in a.facets() {
            for i in 0..3 {
                rows.push(row);
                cols.push(3 + 3 * l + i);
                vals.push(f.normal[i]);
            }
            b.push(f.offset / unit);
            row += 1;
        }
    }
    for (l, p) in centres.iter().enumerate() {
        rows.push(row);
        cols.push(rho);
        vals.push(-1.0);
        b.push(0.0);
        row += 1;
        for i in 0..3 {
            rows.extend([row, row]);
            cols.extend([i, 3 + 3 * l + i]);
            vals.extend([1.0, 1.0]);
            b.push(p[i] / unit);
            row += 1;
        }
    }
    let mat = CscMatrix::new_from_triplets(row, nv, rows, cols, vals);
    let p = CscMatrix::zeros((nv, nv));
    let mut q = vec![0.0; nv];
    q[rho] = 1.0;
    let mut cones = vec![SupportedConeT::NonnegativeConeT(k * a.facets().len())];
    cones.extend((0..k).map(|_| SupportedConeT::SecondOrderConeT(4)));
    let settings = DefaultSettings {
        verbose: false,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p, &q, &mat, &b, &cones, settings).ok()?;
    solver.solve();
    let ok = matches!(
        solver.solution.status,
        SolverStatus::Solved | SolverStatus::AlmostSolved
    );
    let x = &solver.solution.x;
    (ok && x.len() == nv).then(|| Vec3::new(x[0], x[1], x[2]) * unit)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::mesh::Solid;

    fn cube() -> Polytope {
        Polytope::of_solid(&Solid::cuboid(1.0, 1.0, 1.0).unwrap())
            .unwrap()
            .polytope
    }

    #[test]
    fn cube_face_centre_triple() {
        // Fingers at the +x, +y, +z face centres: obstacles are unit cubes centred there,
        // meeting in [0, 1/2]³, whose inradius is 1/4 (DESIGN §11 worked value).
        let a = cube();
        let c = [Vec3::x() / 2.0, Vec3::y() / 2.0, Vec3::z() / 2.0];
        let d = deepest(&a, 0.0, &c);
        assert_eq!(d.method, DepthMethod::Lp);
        assert!((d.depth - 0.25).abs() < 1e-15);
        assert!((d.point - Vec3::repeat(0.25)).norm() < 1e-15);
        // Rounded fingers (r = 0.1): the same core, plus r.
        let c2: Vec<Vec3> = c.iter().map(|p| p * (1.2 / 1.0)).collect();
        let d2 = deepest(&a, 0.1, &c2);
        assert!((d2.depth - (deepest(&a, 0.0, &c2).depth + 0.1)).abs() < 1e-15);
    }

    #[test]
    fn separated_obstacles_use_the_exact_socp() {
        // Unit cubes centred at ±(1.5, 1.5, 0) are 1 apart in x and in y: the middle is √2 from
        // both, so t = −√2 exactly, while the LP's plane offsets give −1.
        let a = cube();
        let c = [Vec3::new(1.5, 1.5, 0.0), Vec3::new(-1.5, -1.5, 0.0)];
        let (lp, _) = core(&a, &c);
        assert!((lp + 1.0).abs() < 1e-12, "{lp}");
        let d = deepest(&a, 0.0, &c);
        assert_eq!(d.method, DepthMethod::Socp);
        assert!((d.depth + 2f64.sqrt()).abs() < 1e-6, "{d:?}");
        assert!(
            d.depth <= -2f64.sqrt() + 1e-12,
            "never above the true value"
        );
    }
}
