//! One slice for drawing (the viewer's θ slider, the recordings' `verify/obstacles` and
//! `verify/free_cell` on the `theta` timeline, DESIGN §5): the obstacles `O_i(θ_k)` and the
//! start's free cell there, from the exact (`δ = 0`) obstacles polygonised outward.

use super::graph::Setup;
use super::slices::{Location, Slice};
use super::{check_input, Pose, Side, TrueObject, Verifier, VerifyError, VerifyParams};
use crate::kernel::Vec2;
use std::f64::consts::TAU;

/// The obstacles and the start's cell of one slice, in translation space (`t`, the pose's
/// `(x, y)`; add the reference point to draw them where the reference point would be).
#[derive(Clone, Debug, PartialEq)]
pub struct SliceView {
    /// `θ_k = θ_0 + 2πk/M`.
    pub theta: f64,
    /// The contours of every finger's obstacle `O_i(θ_k) = p_i − c − R(θ_k)(A_r − c)`, finger by
    /// finger (outer contours CCW, holes CW).
    pub obstacles: Vec<Vec<Vec<Vec2>>>,
    /// The start translation's free cell: its boundary (the hole, then any islands), or `None`
    /// when the start translation is inside an obstacle or in the unbounded outside cell.
    pub start_cell: Option<Vec<Vec<Vec2>>>,
    /// Whether the start translation lies in the unbounded outside cell of this slice.
    pub start_outside: bool,
}

/// Slice `k` of `m` for fingers of radius `r` around `object`, starting at `start`.
pub fn slice_view(
    object: &TrueObject,
    fingers: &[Vec2],
    r: f64,
    start: Pose,
    k: usize,
    m: usize,
) -> Result<SliceView, VerifyError> {
    Verifier::new(object, r, &VerifyParams::default())?.slice_view(fingers, start, k, m)
}

impl Verifier<'_> {
    /// [`slice_view`] reusing this verifier's offsets (a θ slider pays for the offset once).
    pub fn slice_view(
        &mut self,
        fingers: &[Vec2],
        start: Pose,
        k: usize,
        m: usize,
    ) -> Result<SliceView, VerifyError> {
        check_input(fingers, start)?;
        let m = m.max(1);
        let theta = start.theta + TAU * (k % m) as f64 / m as f64;
        let setup = Setup::new(self, fingers, start, 0.0)?;
        let tol = self.params.arc_tolerance * self.rho();
        let q = self
            .offsets
            .get(self.object, self.radius, Side::Lower, tol, 0.0);
        let (s, c) = theta.sin_cos();
        let obstacles = setup
            .rel
            .iter()
            .map(|&rel| {
                q.iter()
                    .map(|ring| {
                        ring.iter()
                            .map(|v| rel + Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y))
                            .collect()
                    })
                    .collect()
            })
            .collect();
        let mut engine = super::slices::Engine::new();
        let slice = Slice::build(&mut engine, &q, &setup.rel, theta, &setup.grid);
        let loc = slice.locate(setup.start);
        let start_cell = match loc {
            Location::Cell(i) => Some(
                slice
                    .cell_rings(i)
                    .iter()
                    .map(|ring| {
                        ring.iter()
                            .map(|p| setup.grid.to_world([f64::from(p.x), f64::from(p.y)]))
                            .collect()
                    })
                    .collect(),
            ),
            _ => None,
        };
        Ok(SliceView {
            theta,
            obstacles,
            start_cell,
            start_outside: loc == Location::Outside,
        })
    }
}
