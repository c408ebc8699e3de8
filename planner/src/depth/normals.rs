//! Surface normals of an organised frame (DESIGN §8, step 2's normal continuity).
//!
//! The normal at pixel `(c, r)` is `t_v × t_h`, from the horizontal tangent
//! `p(c + s, r) − p(c − s, r)` and the vertical one `p(c, r + s) − p(c, r − s)` (`s` the half
//! window), oriented towards the camera. A side whose neighbour is unread or beyond the depth
//! jump is replaced by the centre (a one-sided difference); with neither side, no normal.

use crate::input::frame::{DepthFrame, Vec3};

/// Unit normals of some pixels, stored as `f32` (NaN: not computed or undefined) to keep a
/// VGA field at 3.7 MB.
pub struct NormalField {
    normals: Vec<[f32; 3]>,
}

const NONE: [f32; 3] = [f32::NAN; 3];

impl NormalField {
    /// The normal of pixel `i`.
    #[inline]
    pub fn get(&self, i: usize) -> Option<Vec3> {
        let n = self.normals.get(i)?;
        (!n[0].is_nan()).then(|| Vec3::new(n[0] as f64, n[1] as f64, n[2] as f64))
    }
}

impl From<Vec<Option<Vec3>>> for NormalField {
    /// A field from given normals, pixel by pixel.
    fn from(normals: Vec<Option<Vec3>>) -> Self {
        let pack = |n: Option<Vec3>| n.map_or(NONE, |n| [n.x as f32, n.y as f32, n.z as f32]);
        Self {
            normals: normals.into_iter().map(pack).collect(),
        }
    }
}

/// Normals of the pixels where `wanted` is set; `jump(z)` is the largest depth step between
/// neighbouring pixels of one surface at depth `z`, and `half` the half window `s`.
pub fn normals(
    frame: &DepthFrame,
    wanted: &[bool],
    jump: &impl Fn(f64) -> f64,
    half: usize,
) -> NormalField {
    let w = frame.width();
    let normals = wanted
        .iter()
        .enumerate()
        .map(|(i, &want)| {
            if !want {
                return NONE;
            }
            let (c, r) = (i % w, i / w);
            normal_at(frame, c, r, jump, half)
                .map_or(NONE, |n| [n.x as f32, n.y as f32, n.z as f32])
        })
        .collect();
    NormalField { normals }
}

/// The unit normal at `(c, r)`, facing the camera.
fn normal_at(
    frame: &DepthFrame,
    c: usize,
    r: usize,
    jump: &impl Fn(f64) -> f64,
    half: usize,
) -> Option<Vec3> {
    let p = frame.point(c, r)?;
    let near = |q: Option<Vec3>| q.filter(|q| (q.z - p.z).abs() <= half as f64 * jump(p.z));
    let th = tangent(
        &p,
        near(frame.point(c + half, r)),
        near(back(c, half).and_then(|c| frame.point(c, r))),
    )?;
    let tv = tangent(
        &p,
        near(frame.point(c, r + half)),
        near(back(r, half).and_then(|r| frame.point(c, r))),
    )?;
    let n = tv.cross(&th).try_normalize(0.0)?;
    Some(if n.dot(&p) > 0.0 { -n } else { n })
}

/// Whether the surface folds through a concave crease sharper than `acos(cos_max)` between
/// neighbours `a` (at `p`) and `b` (at `q`): convex edges (normals diverging along `q − p`)
/// never cut.
pub fn concave_crease(
    f: &NormalField,
    a: usize,
    b: usize,
    p: &Vec3,
    q: &Vec3,
    cos_max: f64,
) -> bool {
    let (Some(na), Some(nb)) = (f.get(a), f.get(b)) else {
        return false;
    };
    na.dot(&nb) < cos_max && (nb - na).dot(&(q - p)) < 0.0
}

/// Pixels on a concave crease: for one of the four directions, the pixels `s` steps before and
/// after (depth-continuous with it within `s · limit(i)`, both with normals) fold concavely by
/// more than `acos(cos_max)`. Their stencils lie on either face, so the crease is found where
/// the pixel's own normal blends the faces; a band about `s` pixels wide results.
pub fn crease_pixels(
    frame: &DepthFrame,
    f: &NormalField,
    limit: &impl Fn(usize) -> f64,
    s: usize,
    cos_max: f64,
) -> Vec<bool> {
    let (w, h) = (frame.width() as i64, frame.height() as i64);
    let at = |c: i64, r: i64| (c >= 0 && r >= 0 && c < w && r < h).then(|| (r * w + c) as usize);
    let s = s as i64;
    (0..frame.points().len())
        .map(|i| {
            let Some(p) = frame.points()[i].filter(|_| f.get(i).is_some()) else {
                return false;
            };
            let (c, r) = (i as i64 % w, i as i64 / w);
            [(1, 0), (0, 1), (1, 1), (1, -1)].iter().any(|&(dc, dr)| {
                let (Some(a), Some(b)) = (at(c - dc * s, r - dr * s), at(c + dc * s, r + dr * s))
                else {
                    return false;
                };
                let near = |j: usize| {
                    frame.points()[j].filter(|q| (q.z - p.z).abs() <= 1.5 * s as f64 * limit(i))
                };
                match (near(a), near(b)) {
                    (Some(pa), Some(pb)) => concave_crease(f, a, b, &pa, &pb, cos_max),
                    _ => false,
                }
            })
        })
        .collect()
}

fn back(x: usize, s: usize) -> Option<usize> {
    x.checked_sub(s)
}

/// The tangent from the backward to the forward neighbour (the centre standing in for a
/// missing one).
fn tangent(p: &Vec3, fwd: Option<Vec3>, bwd: Option<Vec3>) -> Option<Vec3> {
    match (fwd, bwd) {
        (Some(f), Some(b)) => Some(f - b),
        (Some(f), None) => Some(f - p),
        (None, Some(b)) => Some(p - b),
        (None, None) => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::frame::Intrinsics;
    use std::path::Path;

    /// A box's convex edge never cuts; a V-groove (two faces folding towards the camera) at
    /// 90° cuts when the limit is below 90°, and not when it is above.
    #[test]
    fn only_concave_creases_cut() {
        let s = std::f64::consts::FRAC_1_SQRT_2;
        // Camera looks along +z; normals face it (−z). Neighbours p (left) and q (right).
        let (p, q) = (Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.01, 0.0, 1.0));
        let roof = NormalField::from(vec![
            Some(Vec3::new(-s, 0.0, -s)),
            Some(Vec3::new(s, 0.0, -s)),
        ]);
        let groove = NormalField::from(vec![
            Some(Vec3::new(s, 0.0, -s)),
            Some(Vec3::new(-s, 0.0, -s)),
        ]);
        let cos60 = 60f64.to_radians().cos();
        assert!(!concave_crease(&roof, 0, 1, &p, &q, cos60), "a convex edge");
        assert!(
            concave_crease(&groove, 0, 1, &p, &q, cos60),
            "a concave 90° fold"
        );
        assert!(!concave_crease(
            &groove,
            0,
            1,
            &p,
            &q,
            100f64.to_radians().cos()
        ));
    }

    /// A plane `z = 1 + 0.5·x` (tilted about the y axis) has normal `(0.5, 0, −1)/|·|` facing
    /// the camera, at every pixel, interior or on the image edge (to `f32` storage, 1e-6).
    #[test]
    fn a_tilted_plane_has_its_normal_everywhere() {
        let k = Intrinsics {
            fx: 50.0,
            fy: 50.0,
            cx: 10.0,
            cy: 10.0,
        };
        let (w, h) = (21, 21);
        // Ray (u, v, 1)·z meets z = 1 + 0.5 x = 1 + 0.5 u z  ⇒  z = 1 / (1 − 0.5 u).
        let depth: Vec<Option<f64>> = (0..w * h)
            .map(|i| Some(1.0 / (1.0 - 0.5 * ((i % w) as f64 - k.cx) / k.fx)))
            .collect();
        let f = DepthFrame::from_depth(Path::new("t"), w, h, &depth, k).unwrap();
        let field = normals(&f, &vec![true; w * h], &|z| z, 2);
        let want = Vec3::new(0.5, 0.0, -1.0).normalize();
        for i in 0..w * h {
            let n = field.get(i).unwrap();
            assert!((n - want).norm() < 1e-6, "pixel {i}: {n}");
        }
    }
}
