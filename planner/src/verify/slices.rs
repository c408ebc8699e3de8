//! One slice of the verifier (DESIGN §6.2, step 2): the obstacles `O_i(θ_k) = p_i − c + R(θ_k) Q`
//! on an integer grid, their union (`i_overlay`, non-zero fill) and its cells.
//!
//! 1. The grid: one power-of-two scale per verification, with the box of every obstacle inside
//!    `2^GRID_BITS` units, so coordinates and their products stay exact in `i32`/`f64`.
//! 2. The union's shapes: an outer contour (CCW) and holes (CW). The bounded cells are exactly
//!    the holes, minus the shapes nested inside them (*islands*); the rest of the plane is the
//!    single unbounded *outside* cell.
//! 3. Location: a point lies in the innermost contour containing it (smallest area): a hole is
//!    its cell, an outer contour means it is inside an obstacle, none means outside.
//! 4. Overlap with the next slice: `X \ U_{k±1}` for a cell `X`, each piece located by an
//!    interior point (a half-integer scanline through it, so no vertex lies on the line).

use super::object::Contours;
use super::VerifyError;
use crate::kernel::{Vec2, VERIFY_GRID_BITS};
use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay::{Overlay, ShapeType};
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::i_float::int::point::IntPoint;

/// An integer contour.
pub(crate) type Ring = Vec<IntPoint<i32>>;

/// The integer grid of one verification: `int = round((p − origin) · scale)`.
#[derive(Clone, Debug)]
pub(crate) struct Grid {
    origin: Vec2,
    scale: f64,
}

impl Grid {
    /// A grid whose `±2^GRID_BITS` range holds the box `[lo, hi]`.
    pub(crate) fn new(lo: Vec2, hi: Vec2) -> Result<Self, VerifyError> {
        let origin = (lo + hi) * 0.5;
        let half = ((hi - lo) * 0.5).amax();
        if !(half.is_finite() && half > 0.0) {
            return Err(VerifyError::OutOfRange(format!("box half-size {half}")));
        }
        let exp = (f64::from(1u32 << VERIFY_GRID_BITS) / half).log2().floor();
        if !(-1000.0..1000.0).contains(&exp) {
            return Err(VerifyError::OutOfRange(format!("box half-size {half}")));
        }
        Ok(Self {
            origin,
            scale: exp.exp2(),
        })
    }

    /// Length of one grid unit.
    pub(crate) fn unit(&self) -> f64 {
        1.0 / self.scale
    }

    /// The grid point nearest to `p`.
    pub(crate) fn to_int(&self, p: Vec2) -> IntPoint<i32> {
        let q = (p - self.origin) * self.scale;
        IntPoint::new(q.x.round() as i32, q.y.round() as i32)
    }

    /// A point of grid space (not necessarily a grid point) in world coordinates.
    pub(crate) fn to_world(&self, q: [f64; 2]) -> Vec2 {
        self.origin + Vec2::new(q[0], q[1]) / self.scale
    }

    /// A world point in grid space.
    pub(crate) fn to_space(&self, p: Vec2) -> [f64; 2] {
        let q = (p - self.origin) * self.scale;
        [q.x, q.y]
    }
}

/// Axis-aligned bounds of a contour, in grid units.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bounds {
    lo: [i32; 2],
    hi: [i32; 2],
}

impl Bounds {
    fn of(ring: &[IntPoint<i32>]) -> Self {
        let mut b = Bounds {
            lo: [i32::MAX; 2],
            hi: [i32::MIN; 2],
        };
        for p in ring {
            b.lo = [b.lo[0].min(p.x), b.lo[1].min(p.y)];
            b.hi = [b.hi[0].max(p.x), b.hi[1].max(p.y)];
        }
        b
    }

    fn contains(&self, q: [f64; 2]) -> bool {
        (0..2).all(|i| q[i] >= f64::from(self.lo[i]) && q[i] <= f64::from(self.hi[i]))
    }

    fn meets(&self, o: &Bounds) -> bool {
        (0..2).all(|i| self.lo[i] <= o.hi[i] && o.lo[i] <= self.hi[i])
    }
}

/// One contour of the union with what location needs.
#[derive(Clone, Debug)]
pub(crate) struct Contour {
    pub(crate) ring: Ring,
    shape: usize,
    hole: bool,
    bounds: Bounds,
    area: f64,
}

/// Where a point lies in a slice.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Location {
    /// In bounded cell `i` (index into [`Slice::cells`]).
    Cell(usize),
    /// In the unbounded outside cell.
    Outside,
    /// Inside an obstacle.
    Obstacle,
}

/// A bounded cell: a hole of the union minus the shapes nested in it.
#[derive(Clone, Debug)]
pub(crate) struct Cell {
    /// Index of the hole contour in [`Slice::contours`].
    pub(crate) hole: usize,
    /// Outer contours (indices into [`Slice::contours`]) of the shapes nested in the hole.
    pub(crate) islands: Vec<usize>,
}

/// The obstacles' union in one slice and its cells.
#[derive(Clone, Debug)]
pub(crate) struct Slice {
    /// All contours of the union, shape by shape (outer first).
    pub(crate) contours: Vec<Contour>,
    /// The bounded cells.
    pub(crate) cells: Vec<Cell>,
}

/// A reusable `i_overlay` engine (its buffers survive between slices).
pub(crate) struct Engine {
    overlay: Overlay<i32>,
}

impl std::fmt::Debug for Engine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Engine")
    }
}

impl Engine {
    pub(crate) fn new() -> Self {
        Self {
            overlay: Overlay::new(1024),
        }
    }
}

/// Finger `i`'s obstacle contours at `theta` on the grid: `rel_i + R(θ) Q`.
pub(crate) fn obstacle_rings(q: &Contours, rel: Vec2, theta: f64, grid: &Grid) -> Vec<Ring> {
    let (s, c) = theta.sin_cos();
    q.iter()
        .map(|ring| {
            ring.iter()
                .map(|v| grid.to_int(rel + Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y)))
                .collect()
        })
        .collect()
}

impl Slice {
    /// The union of the obstacles of `fingers` (positions relative to `c`) at `theta`.
    pub(crate) fn build(
        engine: &mut Engine,
        q: &Contours,
        fingers: &[Vec2],
        theta: f64,
        grid: &Grid,
    ) -> Self {
        let ov = &mut engine.overlay;
        ov.clear();
        for &rel in fingers {
            for ring in obstacle_rings(q, rel, theta, grid) {
                ov.add_contour(&ring, ShapeType::Subject);
            }
        }
        let shapes = ov.overlay(OverlayRule::Subject, FillRule::NonZero);
        Self::from_shapes(shapes)
    }

    fn from_shapes(shapes: Vec<Vec<Ring>>) -> Self {
        let mut contours = Vec::new();
        for (si, shape) in shapes.into_iter().enumerate() {
            for (ci, ring) in shape.into_iter().enumerate() {
                let bounds = Bounds::of(&ring);
                let area = ring_area(&ring).abs();
                contours.push(Contour {
                    ring,
                    shape: si,
                    hole: ci > 0,
                    bounds,
                    area,
                });
            }
        }
        let mut cells: Vec<Cell> = (0..contours.len())
            .filter(|&i| contours[i].hole)
            .map(|hole| Cell {
                hole,
                islands: Vec::new(),
            })
            .collect();
        // Islands: each outer contour goes to the innermost hole (of another shape) holding it.
        for i in 0..contours.len() {
            if contours[i].hole {
                continue;
            }
            let parent = cells
                .iter()
                .enumerate()
                .filter(|(_, c)| contours[c.hole].shape != contours[i].shape)
                .filter(|(_, c)| ring_holds_ring(&contours[c.hole], &contours[i]))
                .min_by(|a, b| contours[a.1.hole].area.total_cmp(&contours[b.1.hole].area))
                .map(|(k, _)| k);
            if let Some(k) = parent {
                cells[k].islands.push(i);
            }
        }
        Self { contours, cells }
    }

    /// Where the grid-space point `q` lies.
    pub(crate) fn locate(&self, q: [f64; 2]) -> Location {
        let inner = self
            .contours
            .iter()
            .enumerate()
            .filter(|(_, c)| c.bounds.contains(q) && ring_contains(&c.ring, q))
            .min_by(|a, b| a.1.area.total_cmp(&b.1.area));
        match inner {
            None => Location::Outside,
            Some((i, c)) if c.hole => self
                .cells
                .iter()
                .position(|cell| cell.hole == i)
                .map_or(Location::Obstacle, Location::Cell),
            Some(_) => Location::Obstacle,
        }
    }

    /// The boundary rings of cell `i` (the hole, then its islands).
    pub(crate) fn cell_rings(&self, i: usize) -> Vec<&Ring> {
        let cell = &self.cells[i];
        std::iter::once(cell.hole)
            .chain(cell.islands.iter().copied())
            .map(|k| &self.contours[k].ring)
            .collect()
    }

    /// The outer contours of every shape (the outside cell's boundary inside the box).
    pub(crate) fn outer_rings(&self) -> Vec<&Ring> {
        self.contours
            .iter()
            .filter(|c| !c.hole)
            .map(|c| &c.ring)
            .collect()
    }

    /// Interior points of the pieces of `cell ∖ other` (cell `cell` of this slice against the
    /// union of `other`), one per piece, in grid space.
    pub(crate) fn overlap_points(
        &self,
        cell: usize,
        other: &Slice,
        engine: &mut Engine,
    ) -> Vec<[f64; 2]> {
        let ov = &mut engine.overlay;
        ov.clear();
        let c = &self.cells[cell];
        let hole = &self.contours[c.hole];
        let mut ring = hole.ring.clone();
        ring.reverse();
        ov.add_contour(&ring, ShapeType::Subject);
        for &k in &c.islands {
            let mut ring = self.contours[k].ring.clone();
            ring.reverse();
            ov.add_contour(&ring, ShapeType::Subject);
        }
        let near = |b: &Bounds| b.meets(&hole.bounds);
        let mut shape_near = vec![false; other.contours.last().map_or(0, |c| c.shape + 1)];
        for oc in &other.contours {
            if !oc.hole && near(&oc.bounds) {
                shape_near[oc.shape] = true;
            }
        }
        for oc in &other.contours {
            if shape_near[oc.shape] && (!oc.hole || near(&oc.bounds)) {
                ov.add_contour(&oc.ring, ShapeType::Clip);
            }
        }
        let pieces = ov.overlay(OverlayRule::Difference, FillRule::NonZero);
        pieces.iter().filter_map(|p| interior_point(p)).collect()
    }
}

/// Twice-free signed area of an integer ring (positive when CCW).
pub(crate) fn ring_area(ring: &[IntPoint<i32>]) -> f64 {
    let n = ring.len();
    let mut twice: i128 = 0;
    for i in 0..n {
        let (p, q) = (ring[i], ring[(i + 1) % n]);
        twice += i128::from(p.x) * i128::from(q.y) - i128::from(q.x) * i128::from(p.y);
    }
    twice as f64 * 0.5
}

/// Even–odd containment of the grid-space point `q` in `ring` (crossings of a rightward ray).
pub(crate) fn ring_contains(ring: &[IntPoint<i32>], q: [f64; 2]) -> bool {
    let n = ring.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        let (ay, by) = (f64::from(a.y), f64::from(b.y));
        if (ay > q[1]) != (by > q[1]) {
            let (ax, bx) = (f64::from(a.x), f64::from(b.x));
            let x = ax + (q[1] - ay) * (bx - ax) / (by - ay);
            if q[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Whether contour `outer` encloses contour `inner` (contours of one union never cross or
/// share an edge): decided by the middle of `inner`'s first edge.
fn ring_holds_ring(outer: &Contour, inner: &Contour) -> bool {
    if !outer.bounds.meets(&inner.bounds) || inner.area >= outer.area {
        return false;
    }
    let r = &inner.ring;
    let (a, b) = (r[0], r[1 % r.len()]);
    let m = [
        (f64::from(a.x) + f64::from(b.x)) * 0.5,
        (f64::from(a.y) + f64::from(b.y)) * 0.5,
    ];
    ring_contains(&outer.ring, m)
}

/// A point strictly inside a piece (outer contour then holes): the middle of the widest span of
/// a half-integer horizontal line through the piece's middle.
pub(crate) fn interior_point(piece: &[Ring]) -> Option<[f64; 2]> {
    let outer = piece.first()?;
    let b = Bounds::of(outer);
    if b.hi[1] <= b.lo[1] {
        return None;
    }
    let y = ((f64::from(b.lo[1]) + f64::from(b.hi[1])) * 0.5).floor() + 0.5;
    let mut xs = Vec::new();
    for ring in piece {
        let n = ring.len();
        for i in 0..n {
            let (p, q) = (ring[i], ring[(i + 1) % n]);
            let (py, qy) = (f64::from(p.y), f64::from(q.y));
            if (py < y) != (qy < y) {
                let (px, qx) = (f64::from(p.x), f64::from(q.x));
                xs.push(px + (y - py) * (qx - px) / (qy - py));
            }
        }
    }
    xs.sort_by(f64::total_cmp);
    xs.chunks_exact(2)
        .max_by(|a, b| (a[1] - a[0]).total_cmp(&(b[1] - b[0])))
        .map(|s| [(s[0] + s[1]) * 0.5, y])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square_ring(cx: f64, cy: f64, h: f64) -> Vec<Vec2> {
        let v = Vec2::new;
        vec![
            v(cx - h, cy - h),
            v(cx + h, cy - h),
            v(cx + h, cy + h),
            v(cx - h, cy + h),
        ]
    }

    /// Four unit squares at (±1.5, 0), (0, ±1.5) of half-side 1 overlap pairwise at the
    /// corners and enclose one hole around the origin: `[-0.5, 0.5]²`.
    #[test]
    fn four_overlapping_squares_enclose_one_cell() {
        let grid = Grid::new(Vec2::new(-4.0, -4.0), Vec2::new(4.0, 4.0)).unwrap();
        let q = vec![square_ring(0.0, 0.0, 1.0)];
        let fingers = [
            Vec2::new(1.5, 0.0),
            Vec2::new(0.0, 1.5),
            Vec2::new(-1.5, 0.0),
            Vec2::new(0.0, -1.5),
        ];
        let mut e = Engine::new();
        let s = Slice::build(&mut e, &q, &fingers, 0.0, &grid);
        assert_eq!(s.cells.len(), 1);
        let hole_area = s.contours[s.cells[0].hole].area * grid.unit() * grid.unit();
        assert!((hole_area - 1.0).abs() < 1e-12, "{hole_area}");
        assert_eq!(s.locate(grid.to_space(Vec2::zeros())), Location::Cell(0));
        assert_eq!(
            s.locate(grid.to_space(Vec2::new(1.5, 0.0))),
            Location::Obstacle
        );
        assert_eq!(
            s.locate(grid.to_space(Vec2::new(3.0, 3.0))),
            Location::Outside
        );
        // Turned by 45°, the squares' corners point inwards: the cell shrinks but survives,
        // and it overlaps the upright one.
        let t = Slice::build(&mut e, &q, &fingers, 0.1, &grid);
        let pts = s.overlap_points(0, &t, &mut e);
        assert!(!pts.is_empty());
        assert!(pts.iter().all(|&p| t.locate(p) == Location::Cell(0)));
    }

    #[test]
    fn interior_point_avoids_the_hole() {
        let r = |pts: &[(i32, i32)]| pts.iter().map(|&(x, y)| IntPoint::new(x, y)).collect();
        let outer: Ring = r(&[(0, 0), (10, 0), (10, 10), (0, 10)]);
        let hole: Ring = r(&[(2, 2), (2, 8), (7, 8), (7, 2)]);
        let p = interior_point(&[outer.clone(), hole.clone()]).unwrap();
        assert!(
            ring_contains(&outer, p) && !ring_contains(&hole, p),
            "{p:?}"
        );
    }
}
