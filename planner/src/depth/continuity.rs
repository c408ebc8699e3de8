//! Depth and normal continuity between neighbouring pixels (DESIGN §8, step 2): the test that
//! decides whether region growing may step from one object candidate to the next.
//!
//! 1. Depth: `|z_a − z_b|` within the mean of the two pixels' limits
//!    `z·tan(max_incidence_deg)/f + jump_sigmas · σ(z)`, times the pixel distance.
//! 2. Normals: no concave crease sharper than `max_concave_angle_deg`, judged between the
//!    farthest pixels up to a normal half window `s` behind `a` and beyond `b` that have
//!    normals: their stencils stay on their own side of a crease at `a–b`, where `a`'s and
//!    `b`'s own normals blend the two faces.
//! 3. Optionally (`crease_barrier`), the crease pixels themselves are taken out of the growth.

use super::normals::{concave_crease, crease_pixels, normals, NormalField};
use super::params::SegmentParams;
use crate::input::frame::{DepthFrame, Vec3};

/// What the continuity test needs, computed once per frame.
pub struct Continuity<'a> {
    points: &'a [Option<Vec3>],
    width: usize,
    height: usize,
    field: NormalField,
    /// Per candidate pixel: depth and its jump limit (NaN elsewhere, which joins nothing);
    /// `f32`: a micrometre of depth is far below any threshold, and half the memory.
    depth: Vec<f32>,
    limit: Vec<f32>,
    half: i64,
    cos_max: f64,
}

impl<'a> Continuity<'a> {
    /// The test for `candidate` pixels of `frame`; `pixel_angle` is `1/f`.
    pub fn new(
        frame: &'a DepthFrame,
        candidate: &[bool],
        pixel_angle: f64,
        params: &SegmentParams,
    ) -> Self {
        let slope = pixel_angle * params.max_incidence_deg.to_radians().tan();
        let jump = |z: f64| z * slope + params.jump_sigmas * params.sigma(z);
        let field = normals(frame, candidate, &jump, params.normal_half_window_px);
        let (depth, limit) = frame
            .points()
            .iter()
            .zip(candidate)
            .map(|(p, &c)| match p {
                Some(p) if c => (p.z as f32, jump(p.z) as f32),
                _ => (f32::NAN, f32::NAN),
            })
            .unzip();
        Self {
            points: frame.points(),
            width: frame.width(),
            height: frame.height(),
            field,
            depth,
            limit,
            half: params.normal_half_window_px as i64,
            cos_max: params.max_concave_angle_deg.to_radians().cos(),
        }
    }

    /// Whether growth may step from `a` to its neighbour `b = a + (dc, dr)`, `steps` pixels
    /// away (steps 1 and 2).
    pub fn joined(&self, a: usize, b: usize, (dc, dr): (i64, i64), steps: f64) -> bool {
        let (za, zb) = (self.depth[a], self.depth[b]);
        if (za - zb).abs() > steps as f32 * 0.5 * (self.limit[a] + self.limit[b]) {
            return false;
        }
        let (a, b) = (self.reach(a, (-dc, -dr)), self.reach(b, (dc, dr)));
        match (self.points[a], self.points[b]) {
            (Some(p), Some(q)) => !concave_crease(&self.field, a, b, &p, &q, self.cos_max),
            _ => false,
        }
    }

    /// The farthest pixel up to `half` steps from `from` along `(dc, dr)` with a normal.
    fn reach(&self, from: usize, (dc, dr): (i64, i64)) -> usize {
        let (w, h) = (self.width as i64, self.height as i64);
        let (c, r) = (from as i64 % w, from as i64 / w);
        (1..=self.half)
            .rev()
            .map(|k| (c + dc * k, r + dr * k))
            .filter(|&(c, r)| c >= 0 && r >= 0 && c < w && r < h)
            .map(|(c, r)| (r * w + c) as usize)
            .find(|&i| self.field.get(i).is_some())
            .unwrap_or(from)
    }

    /// `candidate` without its concave-crease pixels (step 3).
    pub fn without_creases(&self, frame: &DepthFrame, candidate: &[bool]) -> Vec<bool> {
        let limit = |i: usize| self.limit[i] as f64;
        let crease = crease_pixels(frame, &self.field, &limit, self.half as usize, self.cos_max);
        candidate
            .iter()
            .zip(&crease)
            .map(|(&c, &k)| c && !k)
            .collect()
    }
}
