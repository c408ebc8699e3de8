//! Every tunable of the depth pipeline (DESIGN §8), with units and a reason per field.
//!
//! Thresholds are metric and scale with the sensor's depth noise `σ(z) = σ₀ + σ₂·z²` (metres at
//! depth `z` metres): nothing is tuned to one camera pose or one frame. The defaults describe a
//! Kinect v1 (structured light, σ ≈ 1.5 mm · z²/m², Khoshelham & Elberink 2012); a quieter
//! sensor only makes them conservative.

use serde::{Deserialize, Serialize};

/// Segmentation (DESIGN §8, steps 1–3): noise model, plane fit, region growing, filters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SegmentParams {
    /// Seed of RANSAC's samples (same seed ⇒ bit-identical plane and objects).
    pub seed: u64,
    /// `σ₀`, metres: the depth noise floor (quantisation of millimetre PNGs, ToF jitter).
    /// Default 1 mm.
    pub noise_floor_m: f64,
    /// `σ₂`, 1/metre: the quadratic growth of depth noise of triangulating sensors. Default
    /// 0.0015 (Kinect v1: 1.5 mm at 1 m, 3.75 cm at 5 m).
    pub noise_quadratic_per_m: f64,
    /// RANSAC hypotheses (plane through three sampled points). Default 200: the plane holds
    /// ≥ 20 % of the pixels, so 200 tries miss it with probability < (1 − 0.2³)^200 ≈ 0.2 %.
    pub ransac_iterations: usize,
    /// Valid pixels sampled (with replacement) to score hypotheses. Default 4000: the score
    /// of a plane holding fraction `f` then errs by about `√(f/4000)` ≈ 1 %, and scoring costs
    /// ~1 ms instead of ~70 ms on all 300 k pixels.
    pub ransac_samples: usize,
    /// A pixel is on the plane when `|height| < plane_inlier_sigmas · σ(z)`. Default 3 (99.7 %
    /// of a Gaussian surface's noise).
    pub plane_inlier_sigmas: f64,
    /// Measure the noise on the plane and widen every σ-based threshold when the sensor is
    /// noisier than the model (default `true`: the same defaults then serve a quieter or a
    /// noisier sensor, and a slightly curved support).
    pub adapt_noise: bool,
    /// Pixels within this many σ(z) of the plane measure the noise (default 10: wide enough
    /// for a sensor several times noisier than the model, far below object heights).
    pub noise_probe_sigmas: f64,
    /// Least-squares refits on the inliers after RANSAC. Default 2 (the inlier set settles).
    pub refit_iterations: usize,
    /// The refits use every `refit_stride`-th row and column. Default 2: a quarter of a VGA
    /// frame's ~200 k inliers still pins the plane to `σ/√N` ≈ 0.01 mm, at a quarter of the
    /// cost (the final inlier count and RMS use every pixel).
    pub refit_stride: usize,
    /// Smallest fraction of the valid pixels on the plane for it to count as the support.
    /// Default 0.1: below that the "plane" is a side of some object.
    pub min_plane_fraction: f64,
    /// Object pixels lie above the plane by more than `object_height_sigmas · σ(z)`. Default 4
    /// (beyond the plane's 3σ band, so floor noise does not grow into objects).
    pub object_height_sigmas: f64,
    /// ... and by more than this, metres. Default 0.01: a thing lower than 1 cm is part of the
    /// support for a gripper closing above it (paper, carpet, a plate's rim shadow).
    pub min_object_height_m: f64,
    /// Depth continuity: neighbours are one surface while
    /// `|Δz| ≤ (z/f)·tan(max_incidence) + jump_sigmas·σ(z)`, i.e. a surface seen at up to this
    /// angle from its normal, in degrees. Default 80° (steeper surfaces are not seen reliably
    /// by any depth sensor).
    pub max_incidence_deg: f64,
    /// Noise allowance of the depth-continuity test, in σ (default 3, the inlier band).
    pub jump_sigmas: f64,
    /// Half-size of the central differences giving each pixel's normal, pixels. Default 2:
    /// a 5-pixel baseline averages the sensor's depth quantisation.
    pub normal_half_window_px: usize,
    /// Normal continuity: neighbours across a *concave* crease whose normals differ by more
    /// than this, in degrees, are different objects (convex edges, like a box's, never cut).
    /// Default 60° (two objects touching meet at a crease; noise on one surface stays below).
    pub max_concave_angle_deg: f64,
    /// Make concave-crease pixels a barrier to growth (found between pixels a normal half
    /// window apart, so a fold that the smoothed normals blend is still seen). Default `false`:
    /// it separates objects touching at a fold (oblique views of boxes side by side), but it
    /// also cuts an object's own concave folds (the Kinect frame's detergent bottle loses its
    /// handle), so it is opt-in; the edge test above always applies.
    pub crease_barrier: bool,
    /// Grow regions over 8 neighbours (`true`, default: diagonal pixels of one object stay
    /// together) or 4.
    pub eight_connected: bool,
    /// Smallest object, as visible surface area in m² (`Σ z²/(fx·fy)` over its pixels).
    /// Default 5 cm² = 5e-4: smaller regions are noise or too small to cage.
    pub min_object_area_m2: f64,
    /// Smallest object in pixels (default 50: fewer cannot be outlined meaningfully).
    pub min_object_pixels: usize,
    /// Width of the frame's border band, as a fraction of the image's smaller side: a region
    /// touching the image edge, or an unread pixel joined to the edge by unread pixels within
    /// this band (the sensor's dead margin), is cut by the border. Default 0.1 (48 px at
    /// 640×480: a registered Kinect v1 frame has a dead margin of up to ~40 px, skewed), so
    /// that a dropout deep inside the image does not make its neighbours "cut".
    pub border_band_fraction: f64,
}

impl Default for SegmentParams {
    fn default() -> Self {
        Self {
            seed: 0,
            noise_floor_m: 0.001,
            noise_quadratic_per_m: 0.0015,
            ransac_iterations: 200,
            ransac_samples: 4000,
            plane_inlier_sigmas: 3.0,
            adapt_noise: true,
            noise_probe_sigmas: 10.0,
            refit_iterations: 2,
            refit_stride: 2,
            min_plane_fraction: 0.1,
            object_height_sigmas: 4.0,
            min_object_height_m: 0.01,
            max_incidence_deg: 80.0,
            jump_sigmas: 3.0,
            normal_half_window_px: 2,
            max_concave_angle_deg: 60.0,
            crease_barrier: false,
            eight_connected: true,
            min_object_area_m2: 5e-4,
            min_object_pixels: 50,
            border_band_fraction: 0.1,
        }
    }
}

/// Footprint (DESIGN §8, step 4): rasterisation of the projected points and its outline.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct FootprintParams {
    /// Raster cell size in the table frame, metres. Default 0.002 (2 mm: finer than a Kinect
    /// pixel at 1 m, ~1.9 mm, and than a finger's placement error).
    pub resolution_m: f64,
    /// Extra closing radius, in cells, on top of half the projected pixel spacing that joins
    /// neighbouring points. Default 1 (rounding of the projected positions).
    pub extra_closing_cells: usize,
    /// Largest stretch of a pixel's projected spacing on the plane, `1/cos` of the angle
    /// between its ray and the normal (default 10, i.e. rays up to ~84° from the normal): a
    /// ray grazing the plane would otherwise ask for an unbounded closing.
    pub max_spacing_stretch: f64,
    /// Douglas–Peucker tolerance of the traced outline, in cells. Default 1: removes the
    /// raster's staircase, keeps real corners.
    pub simplify_cells: f64,
    /// Largest raster side, cells (default 4096: an 8 m object at 2 mm; bounds memory).
    pub max_cells: usize,
    /// Largest closing radius, cells (default 64: 128 mm at 2 mm cells; a Kinect's pixels,
    /// 1.9 mm apart per metre of depth, are 15 mm apart at its 8 m range, a closing of 5 cells
    /// with `extra_closing_cells`, and 152 mm on a surface seen at the steepest
    /// `max_spacing_stretch`, 39 cells). Points farther apart than that cannot be
    /// joined into one footprint: an error naming their spacing, instead of a closing whose
    /// cost grows with the square of the radius over the whole raster.
    pub max_closing_cells: usize,
}

impl Default for FootprintParams {
    fn default() -> Self {
        Self {
            resolution_m: 0.002,
            extra_closing_cells: 1,
            max_spacing_stretch: 10.0,
            simplify_cells: 1.0,
            max_cells: 4096,
            max_closing_cells: 64,
        }
    }
}

/// One out-of-range parameter.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ParamProblem {
    /// The field (`segment.noise_floor_m`, …).
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// The accepted range.
    pub expected: &'static str,
}

/// Parameters out of range: every problem at once.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("bad depth parameters: {}", list(.problems))]
pub struct DepthParamsError {
    /// All problems found.
    pub problems: Vec<ParamProblem>,
}

fn list(p: &[ParamProblem]) -> String {
    p.iter()
        .map(|p| format!("{} = {} (expected {})", p.field, p.value, p.expected))
        .collect::<Vec<_>>()
        .join("; ")
}

/// Collects problems: `check(field, value, ok, expected)`.
struct Checker(Vec<ParamProblem>);

impl Checker {
    fn check(&mut self, field: &'static str, value: f64, ok: bool, expected: &'static str) {
        if !(ok && value.is_finite()) {
            self.0.push(ParamProblem {
                field,
                value,
                expected,
            });
        }
    }
}

impl SegmentParams {
    /// These parameters with the noise model scaled by `k` (the measured noise scale).
    pub fn with_noise_scale(&self, k: f64) -> Self {
        Self {
            noise_floor_m: self.noise_floor_m * k,
            noise_quadratic_per_m: self.noise_quadratic_per_m * k,
            ..self.clone()
        }
    }

    /// The depth noise `σ(z) = σ₀ + σ₂·z²`, metres, at depth `z` metres.
    #[inline]
    pub fn sigma(&self, z: f64) -> f64 {
        self.noise_floor_m + self.noise_quadratic_per_m * z * z
    }

    /// Checks every range, reporting all problems.
    pub fn validate(&self) -> Result<(), DepthParamsError> {
        let mut c = Checker(Vec::new());
        self.check(&mut c);
        done(c)
    }

    fn check(&self, c: &mut Checker) {
        let s = self;
        c.check(
            "segment.noise_floor_m",
            s.noise_floor_m,
            s.noise_floor_m > 0.0,
            "> 0",
        );
        let q = s.noise_quadratic_per_m;
        c.check("segment.noise_quadratic_per_m", q, q >= 0.0, "≥ 0");
        let n = s.ransac_iterations as f64;
        c.check(
            "segment.ransac_iterations",
            n,
            (1.0..=1e6).contains(&n),
            "1..=1000000",
        );
        let n = s.ransac_samples as f64;
        c.check(
            "segment.ransac_samples",
            n,
            (3.0..=1e7).contains(&n),
            "3..=10000000",
        );
        let v = s.plane_inlier_sigmas;
        c.check("segment.plane_inlier_sigmas", v, v > 0.0, "> 0");
        let v = s.refit_iterations as f64;
        c.check("segment.refit_iterations", v, v <= 100.0, "0..=100");
        let v = s.noise_probe_sigmas;
        c.check("segment.noise_probe_sigmas", v, v > 0.0, "> 0");
        let v = s.refit_stride as f64;
        c.check(
            "segment.refit_stride",
            v,
            (1.0..=64.0).contains(&v),
            "1..=64",
        );
        let v = s.min_plane_fraction;
        c.check(
            "segment.min_plane_fraction",
            v,
            v > 0.0 && v <= 1.0,
            "in (0, 1]",
        );
        let v = s.object_height_sigmas;
        c.check("segment.object_height_sigmas", v, v >= 0.0, "≥ 0");
        let v = s.min_object_height_m;
        c.check("segment.min_object_height_m", v, v > 0.0, "> 0");
        let v = s.max_incidence_deg;
        c.check(
            "segment.max_incidence_deg",
            v,
            v > 0.0 && v < 90.0,
            "in (0, 90)",
        );
        c.check(
            "segment.jump_sigmas",
            s.jump_sigmas,
            s.jump_sigmas >= 0.0,
            "≥ 0",
        );
        let v = s.normal_half_window_px as f64;
        c.check(
            "segment.normal_half_window_px",
            v,
            (1.0..=32.0).contains(&v),
            "1..=32",
        );
        let v = s.max_concave_angle_deg;
        c.check(
            "segment.max_concave_angle_deg",
            v,
            v > 0.0 && v <= 180.0,
            "in (0, 180]",
        );
        let v = s.min_object_area_m2;
        c.check("segment.min_object_area_m2", v, v >= 0.0, "≥ 0");
        let v = s.min_object_pixels as f64;
        c.check("segment.min_object_pixels", v, v >= 1.0, "≥ 1");
        let v = s.border_band_fraction;
        c.check(
            "segment.border_band_fraction",
            v,
            (0.0..=0.5).contains(&v),
            "in [0, 0.5]",
        );
    }
}

impl FootprintParams {
    /// Checks every range, reporting all problems.
    pub fn validate(&self) -> Result<(), DepthParamsError> {
        let mut c = Checker(Vec::new());
        self.check(&mut c);
        done(c)
    }

    fn check(&self, c: &mut Checker) {
        let r = self.resolution_m;
        c.check(
            "footprint.resolution_m",
            r,
            r > 0.0 && r <= 1.0,
            "in (0, 1] metres",
        );
        let v = self.extra_closing_cells as f64;
        c.check("footprint.extra_closing_cells", v, v <= 64.0, "0..=64");
        let v = self.max_spacing_stretch;
        c.check("footprint.max_spacing_stretch", v, v >= 1.0, "≥ 1");
        let v = self.simplify_cells;
        c.check("footprint.simplify_cells", v, v >= 0.0, "≥ 0");
        let v = self.max_cells as f64;
        c.check(
            "footprint.max_cells",
            v,
            (8.0..=65536.0).contains(&v),
            "8..=65536",
        );
        let v = self.max_closing_cells as f64;
        c.check(
            "footprint.max_closing_cells",
            v,
            (1.0..=1024.0).contains(&v),
            "1..=1024",
        );
    }
}

fn done(c: Checker) -> Result<(), DepthParamsError> {
    if c.0.is_empty() {
        Ok(())
    } else {
        Err(DepthParamsError { problems: c.0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_every_problem_is_listed() {
        assert!(SegmentParams::default().validate().is_ok());
        assert!(FootprintParams::default().validate().is_ok());
        let bad = SegmentParams {
            noise_floor_m: -1.0,
            max_incidence_deg: 95.0,
            min_plane_fraction: f64::NAN,
            ..SegmentParams::default()
        };
        let e = bad.validate().unwrap_err();
        let fields: Vec<_> = e.problems.iter().map(|p| p.field).collect();
        assert_eq!(
            fields,
            [
                "segment.noise_floor_m",
                "segment.min_plane_fraction",
                "segment.max_incidence_deg"
            ]
        );
        assert!(e
            .to_string()
            .contains("segment.max_incidence_deg = 95 (expected in (0, 90))"));
    }

    #[test]
    fn params_round_trip_through_json_and_missing_fields_take_defaults() {
        let p: SegmentParams = serde_json::from_str(r#"{"seed": 7}"#).unwrap();
        assert_eq!(
            p,
            SegmentParams {
                seed: 7,
                ..SegmentParams::default()
            }
        );
        let f = FootprintParams::default();
        let back: FootprintParams =
            serde_json::from_str(&serde_json::to_string(&f).unwrap()).unwrap();
        assert_eq!(back, f);
    }
}
