//! The support plane (DESIGN §8, step 1): seeded RANSAC, then least squares on the inliers.
//!
//! 1. Draw `ransac_samples` valid pixels (seeded, with replacement); their inlier bands are
//!    `plane_inlier_sigmas · σ(z)`.
//! 2. `ransac_iterations` times: the plane through three of them (collinear triples skipped);
//!    keep the one with the most sampled inliers (the first on ties).
//! 3. `refit_iterations` times: the inliers among the valid pixels of every `refit_stride`-th
//!    row and column, and the total least squares plane through them (centroid and the
//!    covariance's smallest eigenvector); the final inlier count and RMS use every pixel.
//!    After the first refit the noise is measured on the plane (MAD of the sampled pixels'
//!    heights in units of `σ(z)`); when it exceeds the model (`adapt_noise`), every σ-based
//!    band from then on, and the segmentation's, is widened by that factor.
//! 4. Orient the normal towards the camera: `height(p) = n·p + offset`, `offset > 0` being the
//!    camera's height above the plane.

use super::params::SegmentParams;
use crate::input::frame::{DepthFrame, Vec3};
use crate::input::InputError;
use crate::kernel::PLANE_DEGENERATE_SIN;
use crate::rng::Rng;
use nalgebra::{Matrix3, SymmetricEigen};
use serde::{Deserialize, Serialize};

/// A plane `{p : n·p + offset = 0}` in the camera frame, `n` a unit vector towards the camera.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plane {
    /// Unit normal, camera frame, pointing to the camera's side.
    pub normal: [f64; 3],
    /// `offset` in `n·p + offset`: the camera's height above the plane, metres.
    pub offset: f64,
}

impl Plane {
    /// The unit normal as a vector.
    pub fn n(&self) -> Vec3 {
        Vec3::from(self.normal)
    }

    /// Signed height of `p` above the plane (positive on the camera's side), metres.
    #[inline]
    pub fn height(&self, p: &Vec3) -> f64 {
        self.normal[0] * p.x + self.normal[1] * p.y + self.normal[2] * p.z + self.offset
    }

    /// The orthogonal projection of `p` onto the plane.
    pub fn project(&self, p: &Vec3) -> Vec3 {
        p - self.n() * self.height(p)
    }

    /// The plane with normal `n` (any length > 0) through `c`, oriented towards the camera.
    fn through(n: Vec3, c: &Vec3) -> Option<Plane> {
        let n = n.try_normalize(0.0)?;
        let offset = -n.dot(c);
        let (n, offset) = if offset < 0.0 {
            (-n, -offset)
        } else {
            (n, offset)
        };
        Some(Plane {
            normal: n.into(),
            offset,
        })
    }
}

/// The fitted support plane and how well it fits.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlaneFit {
    /// The plane.
    pub plane: Plane,
    /// Valid pixels within the inlier band of the final plane.
    pub inliers: usize,
    /// Valid pixels of the frame.
    pub valid: usize,
    /// RMS height of the inliers above the plane, metres.
    pub rms_m: f64,
    /// The measured noise in units of the model's `σ(z)` (≥ 1; every σ-based threshold of the
    /// segmentation is multiplied by it).
    pub noise_scale: f64,
}

/// Fits the support plane of `frame` (step 1 of DESIGN §8).
pub fn fit_plane(frame: &DepthFrame, params: &SegmentParams) -> Result<PlaneFit, InputError> {
    let no_plane = |message: String| InputError::NoPlane {
        path: frame.source().to_path_buf(),
        message,
    };
    let points = frame.points();
    let valid: Vec<u32> = (0..points.len() as u32)
        .filter(|&i| points[i as usize].is_some())
        .collect();
    if valid.len() < 3 {
        return Err(no_plane(format!("{} valid pixels (3 needed)", valid.len())));
    }
    let mut rng = Rng::new(params.seed);
    let band = |p: &Vec3| params.plane_inlier_sigmas * params.sigma(p.z);
    let sample: Vec<(Vec3, f64)> = (0..params.ransac_samples)
        .filter_map(|_| points[valid[rng.below(valid.len())] as usize])
        .map(|p| (p, band(&p)))
        .collect();
    let mut best: Option<(usize, Plane)> = None;
    for _ in 0..params.ransac_iterations {
        let [a, b, c] = [0; 3].map(|_| sample[rng.below(sample.len())].0);
        let Some(h) = plane_through(&a, &b, &c) else {
            continue;
        };
        let score = sample
            .iter()
            .filter(|(p, t)| h.height(p).abs() < *t)
            .count();
        if best.is_none_or(|(s, _)| score > s) {
            best = Some((score, h));
        }
    }
    let need = params.min_plane_fraction * sample.len() as f64;
    let Some((score, mut plane)) = best.filter(|(s, _)| *s as f64 >= need) else {
        let got = best.map_or(0, |(s, _)| s);
        return Err(no_plane(format!(
            "the best plane holds {got} of {} sampled pixels ({} needed)",
            sample.len(),
            need.ceil()
        )));
    };
    debug_assert!(score > 0);
    let strided: Vec<Vec3> = strided_points(frame, params.refit_stride);
    let mut noise_scale = 1.0;
    for k in 0..params.refit_iterations.max(1) {
        let scaled = |p: &Vec3| noise_scale * band(p);
        if k < params.refit_iterations {
            match refit(&strided, &plane, &scaled) {
                Some(p) => plane = p,
                None => break,
            }
        }
        if k == 0 && params.adapt_noise {
            noise_scale = measured_noise_scale(&sample, &plane, params);
        }
    }
    let (inliers, rms_m) = inlier_stats(points, &plane, &|p: &Vec3| noise_scale * band(p));
    Ok(PlaneFit {
        plane,
        inliers,
        valid: valid.len(),
        rms_m,
        noise_scale,
    })
}

/// Step 3's noise check: `max(1, 1.4826 · median |height|/σ(z))` over the sampled pixels within
/// `noise_probe_sigmas · σ(z)` of the plane (the MAD estimate of the true noise in units of the
/// model's σ; objects lie far outside the probe band).
fn measured_noise_scale(sample: &[(Vec3, f64)], plane: &Plane, params: &SegmentParams) -> f64 {
    let mut r: Vec<f64> = sample
        .iter()
        .map(|(p, _)| plane.height(p).abs() / params.sigma(p.z))
        .filter(|r| *r < params.noise_probe_sigmas)
        .collect();
    let mad = super::segment::quantile(&mut r, 0.5);
    (MAD_TO_SIGMA * mad).max(1.0)
}

/// `σ = 1.4826 · MAD` for Gaussian noise.
const MAD_TO_SIGMA: f64 = 1.4826;

/// The plane through three points, or `None` when they are (nearly) collinear.
fn plane_through(a: &Vec3, b: &Vec3, c: &Vec3) -> Option<Plane> {
    let (u, v) = (b - a, c - a);
    let n = u.cross(&v);
    if n.norm() <= PLANE_DEGENERATE_SIN * u.norm() * v.norm() {
        return None;
    }
    Plane::through(n, a)
}

/// The valid points of every `stride`-th row and column.
fn strided_points(frame: &DepthFrame, stride: usize) -> Vec<Vec3> {
    let s = stride.max(1);
    (0..frame.height())
        .step_by(s)
        .flat_map(|r| {
            (0..frame.width())
                .step_by(s)
                .filter_map(move |c| frame.point(c, r))
        })
        .collect()
}

/// Total least squares plane of the points within `band` of `plane`.
fn refit(points: &[Vec3], plane: &Plane, band: &impl Fn(&Vec3) -> f64) -> Option<Plane> {
    let (mut n, mut sum, mut outer) = (0usize, Vec3::zeros(), Matrix3::zeros());
    for p in points.iter().filter(|p| plane.height(p).abs() < band(p)) {
        n += 1;
        sum += p;
        outer += p * p.transpose();
    }
    if n < 3 {
        return None;
    }
    let c = sum / n as f64;
    let cov = outer / n as f64 - c * c.transpose();
    let eig = SymmetricEigen::new(cov);
    let k = eig.eigenvalues.imin();
    Plane::through(eig.eigenvectors.column(k).into_owned(), &c)
}

fn inlier_stats(
    points: &[Option<Vec3>],
    plane: &Plane,
    band: &impl Fn(&Vec3) -> f64,
) -> (usize, f64) {
    let (mut n, mut ss) = (0usize, 0.0);
    for p in points.iter().flatten() {
        let h = plane.height(p);
        if h.abs() < band(p) {
            n += 1;
            ss += h * h;
        }
    }
    (n, if n > 0 { (ss / n as f64).sqrt() } else { 0.0 })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::frame::Intrinsics;
    use std::path::Path;

    /// A floor 1 m below a camera looking straight down (`z = 1`), with a 10 cm box on a
    /// quarter of it: the plane is `n = (0, 0, −1)`, offset 1, and the box is not on it.
    #[test]
    fn the_floor_is_found_despite_a_box_and_faces_the_camera() {
        let k = Intrinsics {
            fx: 100.0,
            fy: 100.0,
            cx: 31.5,
            cy: 23.5,
        };
        let depth: Vec<Option<f64>> = (0..64 * 48)
            .map(|i| Some(if i % 64 < 32 && i / 64 < 24 { 0.9 } else { 1.0 }))
            .collect();
        let f = DepthFrame::from_depth(Path::new("f"), 64, 48, &depth, k).unwrap();
        let fit = fit_plane(&f, &SegmentParams::default()).unwrap();
        let n = fit.plane.n();
        assert!((n - Vec3::new(0.0, 0.0, -1.0)).norm() < 1e-9, "{n}");
        assert!((fit.plane.offset - 1.0).abs() < 1e-9);
        assert_eq!(fit.inliers, 64 * 48 - 32 * 24);
        assert!(fit.rms_m < 1e-9);
    }

    #[test]
    fn collinear_points_make_no_plane() {
        let p = |x| Vec3::new(x, 2.0 * x, 1.0 + x);
        assert!(plane_through(&p(0.0), &p(1.0), &p(3.0)).is_none());
    }
}
