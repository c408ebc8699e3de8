//! Geometric predicates and tolerances, in one place.
//!
//! Every comparison that needs a tolerance goes through this module, so robustness is fixed
//! here and not with `1e-9` scattered through the algorithms (the habit of `geo`'s kernels).

use nalgebra::Vector2;

/// A point or vector in the plane, in the shape's units.
pub type Vec2 = Vector2<f64>;

/// Relative tolerance for lengths: two arc-length positions closer than
/// `LENGTH_REL_TOL * perimeter` are the same point (used to snap pivots onto vertices).
pub const LENGTH_REL_TOL: f64 = 1e-9;

/// Relative tolerance for margins: a finger set passes the threshold `τ` only when
/// `b > τ + MARGIN_REL_TOL * scale`, so that sets whose margin equals `τ` mathematically are
/// rejected whatever the rounding (rotating the input must not change the candidate set).
pub const MARGIN_REL_TOL: f64 = 1e-9;

/// Relative tolerance for scatter ties: scatters are compared on a grid of
/// `SCATTER_REL_TOL * scale`, so sets of equal scatter mathematically (a square's inscribed
/// rectangles all have perimeter `2√2 L`) tie whatever the rounding and the tie goes to the
/// larger margin, the same way for every orientation of the input.
pub const SCATTER_REL_TOL: f64 = 1e-11;

/// Relative tolerance of the zero-area test: an outline whose area is at most
/// `ZERO_AREA_REL_TOL · diagonal²` (bounding box) encloses nothing.
pub const ZERO_AREA_REL_TOL: f64 = 1e-12;

/// Relative tolerance of collinearity when a hull or Minkowski sum drops vertices: `b` lies on
/// `ac` when `orient2d(a, b, c) ≤ COLLINEAR_REL_TOL · |ac|²`.
pub const COLLINEAR_REL_TOL: f64 = 1e-14;

/// Shortest sum of two unit normals that still has a direction: two normals this close to
/// opposite have no bisector (the first one is kept).
pub const BISECTOR_MIN_NORM: f64 = 1e-12;

/// Relative tolerance of "this polygon is convex": its hull's area equals its own area to
/// within `CONVEX_AREA_REL_TOL · area`.
pub const CONVEX_AREA_REL_TOL: f64 = 1e-9;

/// Absolute tolerance, in seconds, of the physics replay's schedule comparisons (a probe or a
/// phase that starts "now" starts at this step despite the rounding of `t += dt`).
pub const TIME_TOL: f64 = 1e-12;

/// Relative tolerance of a finger's placement: a finger that stopped more than
/// `PLACEMENT_REL_TOL · (1 + s)` short of its start was shifted by the object.
pub const PLACEMENT_REL_TOL: f64 = 1e-12;

/// Chord error of rounded outlines sampled for drawing and for the JSON report's `hull`,
/// relative to the body's perimeter.
pub const DRAW_SAMPLING_REL_ERROR: f64 = 1e-4;

/// Chord error of the CC-region intersections clipped for drawing, relative to the difference
/// body's perimeter (coarser: they are clipped polygons, drawn once per plan).
pub const CC_SAMPLING_REL_ERROR: f64 = 1e-3;

/// Angular tolerance (radians) of the closure test: a cyclic gap counts as `< π` only when it is
/// below `π − ANGLE_TOL`, so that exactly opposite normals never make closure through rounding.
pub const ANGLE_TOL: f64 = 1e-9;

/// The verifier's contact tolerance, relative to the object radius `ρ`: a finger disc overlaps
/// the object only when it reaches deeper than `CONTACT_REL_TOL · ρ` (touching is free).
pub const CONTACT_REL_TOL: f64 = 1e-9;

/// Bits of the verifier's integer grid: the box of every obstacle fits in `±2^VERIFY_GRID_BITS`
/// units, two bits inside `i_overlay`'s conservative `i32` budget.
pub const VERIFY_GRID_BITS: u32 = 27;

/// Slack of the verifier's obstacles, in grid units: upper obstacles shrink and lower ones grow
/// by this much beyond `δ`, so rounding onto the grid (at most a few units) never breaks the
/// soundness of either side.
pub const VERIFY_SNAP_UNITS: f64 = 32.0;

/// Relative tolerance of a plane through three points (depth frames): the points are collinear
/// when `|(b − a) × (c − a)| ≤ PLANE_DEGENERATE_SIN · |b − a| · |c − a|` (the sine of their angle).
pub const PLANE_DEGENERATE_SIN: f64 = 1e-6;

/// 3D (`spatial`): relative tolerance, times the object's diameter, for "on the plane": hull
/// vertices of one facet, coplanar and collinear finger positions, flat meshes.
pub const SPATIAL_PLANE_REL_TOL: f64 = 1e-9;

/// 3D: two adjacent hull triangles are one facet when their unit normals' dot product exceeds
/// `1 − SPATIAL_COPLANAR_DOT_TOL` (about 1.4 µrad) and their vertices lie on the merged plane.
pub const SPATIAL_COPLANAR_DOT_TOL: f64 = 1e-12;

/// 3D: relative tolerance, times the object's diameter, of the depth LP's optimality test
/// (a constraint slack below `−SPATIAL_LP_REL_TOL · scale` is violated). Tighter values let
/// rounding in ill-conditioned bases (a smooth mesh's nearly parallel facets) stall the
/// simplex; the reported depth is the one attained at the point found, so it never overstates.
pub const SPATIAL_LP_REL_TOL: f64 = 1e-10;

/// 3D: smallest pivot element the depth LP's ratio test accepts (the basis matrix has unit
/// normals and ones as columns, so this is unitless).
pub const SPATIAL_LP_PIVOT_TOL: f64 = 1e-10;

/// 3D: a winding number counts only when the sum of solid angles is within this of an integer
/// multiple of 4π (relative to 4π).
pub const WINDING_TOL: f64 = 1e-6;

/// Twice the signed area of the triangle `(a, b, c)`: positive when `a → b → c` turns left (CCW).
#[inline]
pub fn orient2d(a: Vec2, b: Vec2, c: Vec2) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

/// The 2D cross product `a × b` (z of the 3D cross product).
#[inline]
pub fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The counter-clockwise angle from direction `a` to direction `b`, in `[0, 2π)`.
#[inline]
pub fn ccw_angle(a: Vec2, b: Vec2) -> f64 {
    let t = cross(a, b).atan2(a.dot(&b));
    if t < 0.0 {
        t + std::f64::consts::TAU
    } else {
        t
    }
}

/// The outward unit normal of the CCW edge `a → b` (the edge direction turned clockwise).
#[inline]
pub fn edge_normal(a: Vec2, b: Vec2) -> Vec2 {
    let d = b - a;
    Vec2::new(d.y, -d.x).normalize()
}

/// Whether a cyclic gap between normal angles is strictly less than a half turn.
#[inline]
pub fn gap_below_half_turn(gap: f64) -> bool {
    gap < std::f64::consts::PI - ANGLE_TOL
}

/// Signed area of a closed polygon (positive when CCW), by the shoelace formula.
pub fn signed_area(points: &[Vec2]) -> f64 {
    let n = points.len();
    let mut twice = 0.0;
    for i in 0..n {
        twice += cross(points[i], points[(i + 1) % n]);
    }
    0.5 * twice
}

/// Diagonal of the axis-aligned bounding box of `points` (0 for an empty slice).
pub fn bbox_diagonal(points: &[Vec2]) -> f64 {
    let Some(&first) = points.first() else {
        return 0.0;
    };
    let (mut lo, mut hi) = (first, first);
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    (hi - lo).norm()
}

/// Length of a closed polyline.
pub fn closed_length(points: &[Vec2]) -> f64 {
    let n = points.len();
    (0..n)
        .map(|i| (points[(i + 1) % n] - points[i]).norm())
        .sum()
}

/// Whether the closed segments `a0a1` and `b0b1` intersect (touching counts).
pub fn segments_intersect(a0: Vec2, a1: Vec2, b0: Vec2, b1: Vec2) -> bool {
    let d1 = orient2d(b0, b1, a0);
    let d2 = orient2d(b0, b1, a1);
    let d3 = orient2d(a0, a1, b0);
    let d4 = orient2d(a0, a1, b1);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |p: Vec2, q: Vec2, r: Vec2, d: f64| {
        d == 0.0
            && r.x >= p.x.min(q.x)
            && r.x <= p.x.max(q.x)
            && r.y >= p.y.min(q.y)
            && r.y <= p.y.max(q.y)
    };
    on(b0, b1, a0, d1) || on(b0, b1, a1, d2) || on(a0, a1, b0, d3) || on(a0, a1, b1, d4)
}

/// The point of segment `ab` nearest to `p`.
pub fn closest_on_segment(p: Vec2, a: Vec2, b: Vec2) -> Vec2 {
    let d = b - a;
    let len2 = d.norm_squared();
    if len2 == 0.0 {
        return a;
    }
    let t = ((p - a).dot(&d) / len2).clamp(0.0, 1.0);
    a + d * t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ccw_angle_covers_the_full_turn() {
        let x = Vec2::new(1.0, 0.0);
        assert!((ccw_angle(x, Vec2::new(0.0, 1.0)) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((ccw_angle(x, Vec2::new(0.0, -1.0)) - 1.5 * std::f64::consts::PI).abs() < 1e-15);
        assert_eq!(ccw_angle(x, x), 0.0);
    }

    #[test]
    fn segment_intersection_cases() {
        let v = Vec2::new;
        assert!(segments_intersect(
            v(0., 0.),
            v(1., 1.),
            v(0., 1.),
            v(1., 0.)
        ));
        assert!(!segments_intersect(
            v(0., 0.),
            v(1., 0.),
            v(0., 1.),
            v(1., 1.)
        ));
        assert!(segments_intersect(
            v(0., 0.),
            v(2., 0.),
            v(1., 0.),
            v(3., 0.)
        ));
        assert!(segments_intersect(
            v(0., 0.),
            v(1., 0.),
            v(1., 0.),
            v(1., 1.)
        ));
    }

    #[test]
    fn shoelace_orientation() {
        let v = Vec2::new;
        let sq = [v(0., 0.), v(1., 0.), v(1., 1.), v(0., 1.)];
        assert_eq!(signed_area(&sq), 1.0);
        let mut cw = sq;
        cw.reverse();
        assert_eq!(signed_area(&cw), -1.0);
        assert_eq!(closed_length(&sq), 4.0);
    }
}
