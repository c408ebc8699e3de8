//! Pivots (DESIGN §2): `N` candidate finger positions at equal arc length `step = perimeter / N`
//! along the boundary of the planning body, counter-clockwise, pivot 0 at the first input
//! vertex (projected onto the body's boundary when it is not on it).
//!
//! The planning body is convex, so its boundary is walked exactly: straight edges (offset by the
//! body's radius) and circular arcs around core vertices. A pivot that falls on a sharp vertex
//! (within [`LENGTH_REL_TOL`]) is snapped onto it and gets the bisector normal. Each pivot keeps
//! its *unwrapped* normal angle, which grows monotonically along the boundary by exactly 2π over
//! a turn; closure and the exact solver rely on it.

use crate::hull::{rotate, RoundedConvex};
use crate::kernel::{ccw_angle, closest_on_segment, edge_normal, Vec2, LENGTH_REL_TOL};
use std::f64::consts::TAU;

/// One candidate finger position.
#[derive(Clone, Debug, PartialEq)]
pub struct Pivot {
    /// Contact point on the object's (convex) boundary.
    pub contact: Vec2,
    /// Finger centre at contact: `contact + r · normal` for fingers of radius `r`.
    pub position: Vec2,
    /// Outward unit normal.
    pub normal: Vec2,
    /// Unwrapped normal angle: pivot 0's angle in `(−π, π]`, then non-decreasing, `< +2π` ahead.
    pub angle: f64,
    /// Arc length from pivot 0 along the boundary.
    pub arc: f64,
}

/// The pivots of one plan.
#[derive(Clone, Debug, PartialEq)]
pub struct Pivots {
    /// Pivots in CCW order.
    pub list: Vec<Pivot>,
    /// Arc-length spacing.
    pub step: f64,
    /// Finger radius the positions are offset by.
    pub finger_radius: f64,
}

impl Pivots {
    /// Number of pivots.
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// Whether there is no pivot.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// Finger centres.
    pub fn positions(&self) -> Vec<Vec2> {
        self.list.iter().map(|p| p.position).collect()
    }
}

/// One piece of a convex body's boundary.
#[derive(Clone, Debug)]
enum Piece {
    /// Arc around core vertex `center`, normals from `from` turning CCW by `sweep`.
    Arc {
        center: Vec2,
        from: Vec2,
        sweep: f64,
    },
    /// Straight edge `a → b` (already offset by the radius) with outward normal `normal`.
    Edge { a: Vec2, b: Vec2, normal: Vec2 },
}

/// Exact arc-length parametrisation of a [`RoundedConvex`] boundary.
#[derive(Clone, Debug)]
pub struct BoundaryWalk {
    pieces: Vec<(Piece, f64, f64, f64)>, // piece, start arc length, length, turning at start
    radius: f64,
    perimeter: f64,
}

impl BoundaryWalk {
    /// The walk of `body`, starting at core vertex 0 (a disc starts at angle 0).
    pub fn new(body: &RoundedConvex) -> Self {
        let (core, r) = (&body.core, body.radius);
        let n = core.len();
        let mut pieces = Vec::new();
        let (mut s, mut turn) = (0.0, 0.0);
        if n == 1 {
            pieces.push((
                Piece::Arc {
                    center: core[0],
                    from: Vec2::new(1.0, 0.0),
                    sweep: TAU,
                },
                0.0,
                TAU * r,
                0.0,
            ));
            return Self {
                pieces,
                radius: r,
                perimeter: TAU * r,
            };
        }
        for i in 0..n {
            let a = core[i];
            let b = core[(i + 1) % n];
            let prev = edge_normal(core[(i + n - 1) % n], a);
            let normal = edge_normal(a, b);
            let sweep = ccw_angle(prev, normal);
            pieces.push((
                Piece::Arc {
                    center: a,
                    from: prev,
                    sweep,
                },
                s,
                sweep * r,
                turn,
            ));
            s += sweep * r;
            turn += sweep;
            let len = (b - a).norm();
            pieces.push((
                Piece::Edge {
                    a: a + normal * r,
                    b: b + normal * r,
                    normal,
                },
                s,
                len,
                turn,
            ));
            s += len;
        }
        Self {
            pieces,
            radius: r,
            perimeter: s,
        }
    }

    /// Total boundary length.
    pub fn perimeter(&self) -> f64 {
        self.perimeter
    }

    /// Point, outward normal and turning (normal angle relative to the walk's start normal) at
    /// arc length `s ∈ [0, perimeter)`. Points within `LENGTH_REL_TOL · perimeter` of a sharp
    /// vertex are snapped onto it and get its bisector.
    pub fn at(&self, s: f64) -> (Vec2, Vec2, f64) {
        let tol = LENGTH_REL_TOL * self.perimeter;
        let s = s.rem_euclid(self.perimeter);
        // A sharp vertex (zero-length arc) within tolerance wins.
        for (piece, start, len, turn) in &self.pieces {
            if let Piece::Arc {
                center,
                from,
                sweep,
            } = piece
            {
                if *len == 0.0 {
                    let d = (s - start).abs().min(self.perimeter - (s - start).abs());
                    if d <= tol {
                        return (*center, rotate(*from, sweep / 2.0), turn + sweep / 2.0);
                    }
                }
            }
        }
        let k = self
            .pieces
            .iter()
            .rposition(|(_, start, len, _)| *start <= s && *len > 0.0)
            .unwrap_or(0);
        let (piece, start, len, turn) = &self.pieces[k];
        let t = ((s - start) / len).clamp(0.0, 1.0);
        match piece {
            Piece::Arc {
                center,
                from,
                sweep,
            } => {
                let n = rotate(*from, sweep * t);
                (center + n * self.radius, n, turn + sweep * t)
            }
            Piece::Edge { a, b, normal } => (a + (b - a) * t, *normal, *turn),
        }
    }

    /// Arc length of the boundary point nearest to `q`.
    pub fn project(&self, q: Vec2) -> f64 {
        let mut best = (f64::INFINITY, 0.0);
        for (piece, start, len, _) in &self.pieces {
            let (d, s) = match piece {
                Piece::Edge { a, b, .. } => {
                    let c = closest_on_segment(q, *a, *b);
                    ((q - c).norm(), start + (c - a).norm())
                }
                Piece::Arc {
                    center,
                    from,
                    sweep,
                } => {
                    let dir = q - center;
                    let ang = if dir.norm() > 0.0 {
                        ccw_angle(*from, dir)
                    } else {
                        0.0
                    };
                    if *len == 0.0 {
                        ((q - center).norm(), *start)
                    } else if ang <= *sweep {
                        (
                            ((q - center).norm() - self.radius).abs(),
                            start + ang * self.radius,
                        )
                    } else {
                        continue;
                    }
                }
            };
            if d < best.0 {
                best = (d, s);
            }
        }
        best.1
    }
}

/// `n` pivots along `body`, pivot 0 at the boundary point nearest to `first_vertex`, finger
/// centres offset by `finger_radius` along the normals.
pub fn resample_pivots(
    body: &RoundedConvex,
    first_vertex: Vec2,
    n: usize,
    finger_radius: f64,
) -> Pivots {
    let walk = BoundaryWalk::new(body);
    let perimeter = walk.perimeter();
    let step = perimeter / n as f64;
    let tol = LENGTH_REL_TOL * perimeter;
    let s0 = walk.project(first_vertex);
    let s0 = if s0 >= perimeter - tol { 0.0 } else { s0 };
    let (_, n0, turn0) = walk.at(s0);
    let angle0 = n0.y.atan2(n0.x);
    let list = (0..n)
        .map(|k| {
            let arc = step * k as f64;
            let s = s0 + arc;
            let (contact, normal, turn) = walk.at(s);
            let wrapped = s >= perimeter - tol;
            let angle = angle0 + turn - turn0 + if wrapped { TAU } else { 0.0 };
            Pivot {
                contact,
                position: contact + normal * finger_radius,
                normal,
                angle,
                arc,
            }
        })
        .collect();
    Pivots {
        list,
        step,
        finger_radius,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> RoundedConvex {
        let v = Vec2::new;
        RoundedConvex::polygon(vec![v(0., 0.), v(1., 0.), v(1., 1.), v(0., 1.)])
    }

    #[test]
    fn square_pivots_hit_vertices_and_midpoints() {
        let p = resample_pivots(&square(), Vec2::new(0.0, 0.0), 48, 0.0);
        assert_eq!(p.len(), 48);
        assert_eq!(p.list[12].contact, Vec2::new(1.0, 0.0));
        assert_eq!(p.list[24].contact, Vec2::new(1.0, 1.0));
        assert!((p.list[6].contact - Vec2::new(0.5, 0.0)).norm() < 1e-15);
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert!((p.list[12].normal - Vec2::new(s, -s)).norm() < 1e-15);
        for w in p.list.windows(2) {
            assert!(w[1].angle >= w[0].angle);
        }
        assert!(p.list[47].angle < p.list[0].angle + TAU);
    }

    #[test]
    fn disc_pivots_are_exact() {
        let d = RoundedConvex::disc(Vec2::zeros(), 2.0);
        let p = resample_pivots(&d, Vec2::new(2.0, 0.0), 8, 0.5);
        for (k, piv) in p.list.iter().enumerate() {
            let t = TAU * k as f64 / 8.0;
            let e = Vec2::new(t.cos(), t.sin());
            assert!((piv.contact - e * 2.0).norm() < 1e-14);
            assert!((piv.position - e * 2.5).norm() < 1e-14);
            assert!((piv.angle - t).abs() < 1e-14);
        }
    }

    #[test]
    fn pivot_zero_projects_onto_the_boundary() {
        let p = resample_pivots(&square(), Vec2::new(0.5, 0.1), 4, 0.0);
        assert!((p.list[0].contact - Vec2::new(0.5, 0.0)).norm() < 1e-15);
        assert_eq!(p.list[0].normal, Vec2::new(0.0, -1.0));
    }
}
