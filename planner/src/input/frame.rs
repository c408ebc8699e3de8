//! Depth frames (DESIGN §8): an organised grid of optional 3D points in the camera frame.
//!
//! Both readers ([`super::pcd`] and [`super::depth_png`]) produce a [`DepthFrame`]: row-major
//! pixels, row 0 at the top, each either a point in metres in the camera's optical frame
//! (x right, y down, z forward) or no reading, with optional RGB and the pinhole intrinsics when
//! known. A PCD file carries no intrinsics; [`Intrinsics::fit`] recovers them from the organised
//! points themselves when they are those of a pinhole camera.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A point or vector in the camera frame, metres.
pub type Vec3 = Vector3<f64>;

/// Pinhole intrinsics in pixels: pixel `(u, v)` (column, row; pixel centres at integers) sees
/// the ray `((u − cx) / fx, (v − cy) / fy, 1)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Intrinsics {
    /// Focal length along x, pixels.
    pub fx: f64,
    /// Focal length along y, pixels.
    pub fy: f64,
    /// Principal point, column.
    pub cx: f64,
    /// Principal point, row.
    pub cy: f64,
}

impl Default for Intrinsics {
    /// Kinect v1 (DESIGN §8): `fx = fy = 525`, `cx = 319.5`, `cy = 239.5`.
    fn default() -> Self {
        Self::KINECT_V1
    }
}

impl Intrinsics {
    /// The Kinect v1 defaults of DESIGN §8.
    pub const KINECT_V1: Intrinsics = Intrinsics {
        fx: 525.0,
        fy: 525.0,
        cx: 319.5,
        cy: 239.5,
    };

    /// Whether every value is finite and the focal lengths are positive.
    pub fn is_valid(&self) -> bool {
        self.fx.is_finite()
            && self.fy.is_finite()
            && self.cx.is_finite()
            && self.cy.is_finite()
            && self.fx > 0.0
            && self.fy > 0.0
    }

    /// The camera-frame point of pixel `(col, row)` at depth `z` (along the optical axis).
    pub fn back_project(&self, col: f64, row: f64, z: f64) -> Vec3 {
        Vec3::new(
            (col - self.cx) * z / self.fx,
            (row - self.cy) * z / self.fy,
            z,
        )
    }

    /// The pixel `(col, row)` that sees camera-frame point `p` (`None` behind the camera).
    pub fn project(&self, p: &Vec3) -> Option<[f64; 2]> {
        (p.z > 0.0).then(|| [self.fx * p.x / p.z + self.cx, self.fy * p.y / p.z + self.cy])
    }

    /// Least-squares intrinsics from organised points (`u = fx·x/z + cx`, `v = fy·y/z + cy`),
    /// or `None` when fewer than `min_points` are valid, the fit is degenerate, or the points are
    /// not those of a pinhole camera (RMS reprojection error above `max_rms_px`).
    pub fn fit(frame: &DepthFrame, min_points: usize, max_rms_px: f64) -> Option<Intrinsics> {
        let (mut sx, mut sy) = (LineFit::default(), LineFit::default());
        // Every FIT_STRIDE-th row and column: ~20 k of a VGA frame's points fix four numbers.
        for r in (0..frame.height()).step_by(FIT_STRIDE) {
            for c in (0..frame.width()).step_by(FIT_STRIDE) {
                if let Some(p) = frame.point(c, r) {
                    sx.add(p.x / p.z, c as f64);
                    sy.add(p.y / p.z, r as f64);
                }
            }
        }
        if sx.n < min_points as f64 {
            return None;
        }
        let (fx, cx) = sx.solve()?;
        let (fy, cy) = sy.solve()?;
        let k = Intrinsics { fx, fy, cx, cy };
        let rms = (sx.sse(fx, cx) + sy.sse(fy, cy)) / (2.0 * sx.n);
        (k.is_valid() && rms.max(0.0).sqrt() <= max_rms_px).then_some(k)
    }
}

/// Row and column stride of the points [`Intrinsics::fit`] uses.
const FIT_STRIDE: usize = 4;

/// Running sums of a 1D least-squares line `y = a·x + b`.
#[derive(Default)]
struct LineFit {
    n: f64,
    x: f64,
    y: f64,
    xx: f64,
    xy: f64,
    yy: f64,
}

impl LineFit {
    fn add(&mut self, x: f64, y: f64) {
        self.n += 1.0;
        self.x += x;
        self.y += y;
        self.xx += x * x;
        self.xy += x * y;
        self.yy += y * y;
    }

    fn solve(&self) -> Option<(f64, f64)> {
        let det = self.n * self.xx - self.x * self.x;
        if det.abs() <= f64::EPSILON * self.n * self.xx || !det.is_finite() {
            return None;
        }
        let a = (self.n * self.xy - self.x * self.y) / det;
        Some((a, (self.y - a * self.x) / self.n))
    }

    /// Sum of squared residuals of `y − (a·x + b)`.
    fn sse(&self, a: f64, b: f64) -> f64 {
        self.yy - 2.0 * a * self.xy - 2.0 * b * self.y
            + a * a * self.xx
            + 2.0 * a * b * self.x
            + b * b * self.n
    }
}

/// Reads a depth frame by extension: `.pcd` (organised PCL cloud; its intrinsics are fitted
/// from the points) or `.png` (16-bit depth in mm, with intrinsics `k`), with an optional colour
/// PNG of the same size (which replaces a PCD's own colour).
pub fn read_depth_frame(
    path: &Path,
    k: Intrinsics,
    rgb: Option<&Path>,
) -> Result<DepthFrame, super::InputError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let frame = match ext.as_deref() {
        Some("pcd") => super::pcd::read_pcd(path)?,
        Some("png") => super::depth_png::read_depth_png(path, k, None)?,
        _ => {
            return Err(super::InputError::Unsupported {
                path: path.to_path_buf(),
            })
        }
    };
    if frame.valid_count() == 0 {
        return Err(super::InputError::NoValidPixel {
            path: path.to_path_buf(),
            width: frame.width(),
            height: frame.height(),
        });
    }
    match rgb {
        None => Ok(frame),
        Some(p) => {
            let bytes = std::fs::read(p).map_err(|source| super::InputError::Io {
                path: p.to_path_buf(),
                source,
            })?;
            super::depth_png::attach_rgb(frame, p, &bytes)
        }
    }
}

/// An organised depth frame: `width × height` optional camera-frame points (metres).
#[derive(Clone, Debug, PartialEq)]
pub struct DepthFrame {
    source: PathBuf,
    width: usize,
    height: usize,
    points: Vec<Option<Vec3>>,
    rgb: Option<Vec<[u8; 3]>>,
    intrinsics: Option<Intrinsics>,
}

impl DepthFrame {
    /// A frame from row-major points; `None` when the sizes disagree (`points` and `rgb` must
    /// hold `width × height` entries) or a point is not finite with `z > 0`.
    pub fn new(
        source: &Path,
        width: usize,
        height: usize,
        points: Vec<Option<Vec3>>,
        rgb: Option<Vec<[u8; 3]>>,
        intrinsics: Option<Intrinsics>,
    ) -> Option<Self> {
        let n = width.checked_mul(height)?;
        let finite = |p: &Vec3| p.iter().all(|c| c.is_finite()) && p.z > 0.0;
        if points.len() != n
            || rgb.as_ref().is_some_and(|c| c.len() != n)
            || points.iter().flatten().any(|p| !finite(p))
            || intrinsics.is_some_and(|k| !k.is_valid())
        {
            return None;
        }
        Some(Self {
            source: source.to_path_buf(),
            width,
            height,
            points,
            rgb,
            intrinsics,
        })
    }

    /// A frame from a depth image (metres along the optical axis, `None` = no reading) and its
    /// intrinsics.
    pub fn from_depth(
        source: &Path,
        width: usize,
        height: usize,
        depth: &[Option<f64>],
        intrinsics: Intrinsics,
    ) -> Option<Self> {
        if depth.len() != width.checked_mul(height)? {
            return None;
        }
        let points = depth
            .iter()
            .enumerate()
            .map(|(i, z)| {
                z.filter(|z| z.is_finite() && *z > 0.0)
                    .map(|z| intrinsics.back_project((i % width) as f64, (i / width) as f64, z))
            })
            .collect();
        Self::new(source, width, height, points, None, Some(intrinsics))
    }

    /// The file the frame was read from (named in errors).
    pub fn source(&self) -> &Path {
        &self.source
    }

    /// Width in pixels.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Row-major points (row 0 at the top).
    pub fn points(&self) -> &[Option<Vec3>] {
        &self.points
    }

    /// The point at `(col, row)`, if the pixel is inside and has a reading.
    pub fn point(&self, col: usize, row: usize) -> Option<Vec3> {
        if col < self.width && row < self.height {
            self.points.get(row * self.width + col).copied().flatten()
        } else {
            None
        }
    }

    /// Row-major RGB, when the frame has colour.
    pub fn rgb(&self) -> Option<&[[u8; 3]]> {
        self.rgb.as_deref()
    }

    /// Pinhole intrinsics, when known.
    pub fn intrinsics(&self) -> Option<Intrinsics> {
        self.intrinsics
    }

    /// Number of pixels with a reading.
    pub fn valid_count(&self) -> usize {
        self.points.iter().filter(|p| p.is_some()).count()
    }

    /// The same frame with colour (`None` when the size is not `width × height`).
    pub fn with_rgb(mut self, rgb: Vec<[u8; 3]>) -> Option<Self> {
        (rgb.len() == self.points.len()).then(|| {
            self.rgb = Some(rgb);
            self
        })
    }

    /// The same frame with intrinsics.
    pub fn with_intrinsics(mut self, k: Option<Intrinsics>) -> Self {
        self.intrinsics = k.filter(Intrinsics::is_valid);
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Back-projecting then projecting returns the pixel; `fit` recovers the intrinsics of a
    /// frame made with them (a tilted plane, so every pixel has a different depth).
    #[test]
    fn projection_round_trips_and_fit_recovers_intrinsics() {
        let k = Intrinsics {
            fx: 500.0,
            fy: 510.0,
            cx: 30.2,
            cy: 20.7,
        };
        let (w, h) = (64, 48);
        let depth: Vec<Option<f64>> = (0..w * h)
            .map(|i| Some(1.0 + 0.01 * (i % w) as f64 + 0.02 * (i / w) as f64))
            .collect();
        let f = DepthFrame::from_depth(Path::new("t"), w, h, &depth, k).unwrap();
        let p = f.point(10, 7).unwrap();
        let [u, v] = k.project(&p).unwrap();
        assert!((u - 10.0).abs() < 1e-12 && (v - 7.0).abs() < 1e-12);
        let fit = Intrinsics::fit(&f, 50, 1e-6).unwrap();
        for (a, b) in [
            (fit.fx, k.fx),
            (fit.fy, k.fy),
            (fit.cx, k.cx),
            (fit.cy, k.cy),
        ] {
            assert!((a - b).abs() < 1e-6, "{a} vs {b}");
        }
    }

    #[test]
    fn inconsistent_sizes_are_refused() {
        assert!(DepthFrame::new(Path::new("t"), 2, 2, vec![None; 3], None, None).is_none());
        let bad = vec![Some(Vec3::new(0.0, 0.0, -1.0)); 4];
        assert!(DepthFrame::new(Path::new("t"), 2, 2, bad, None, None).is_none());
    }
}
