//! From a depth frame to a target outline (DESIGN §8; the paper's §6.3 Kinect stage).
//!
//! 1. [`plane`]: back-project the valid pixels, fit the support plane (seeded RANSAC, least
//!    squares on the inliers), normal towards the camera.
//! 2. [`segment`]: objects are connected regions above the plane (depth and normal continuity,
//!    minimum size); border-cut regions are flagged and are not targets.
//! 3. The target ([`DepthScene::target`]): by default the complete object nearest the camera
//!    (smallest median distance `|p|` of its points: the paper's "top target"), or object `K`.
//! 4. [`footprint`]: its points projected onto the plane, rasterised, traced — a polygon in
//!    metres in the table frame, with the maps back to 3D points and image pixels.
//! 5. Pixel mode ([`DepthScene::pixel_shape`]): the target's mask traced in pixels (`px`), for
//!    the paper's Table 1 and its τ preset in px².
//!
//! [`target_shape`] runs all of it; [`DepthSummary`] is its serialisable report.
//!
//! Choices where DESIGN §8 is silent:
//! - thresholds are multiples of a depth-noise model `σ(z)` ([`SegmentParams`]), widened by the
//!   noise measured on the plane when the sensor is noisier than the model;
//! - "nearest" is the smallest median range `|p|` of an object's points; ids follow it;
//! - a region is cut by the border when it touches the image edge or an unread area joined to
//!   it within a band (a sensor's dead margin);
//! - the footprint is what the camera saw, projected: from an oblique view only the visible
//!   side of an object projects (a box's or cylinder's top covers its whole footprint, a bottle
//!   seen from the side gives its front half); the raster puts it outward by about half a cell
//!   (1 mm at the default 2 mm) per side;
//! - the target mask is the object's silhouette: every hole filled (dropouts, a cup's floor
//!   seen through its opening, but also a tape roll's hole), as the planner plans the outer
//!   outline.

pub mod continuity;
pub mod footprint;
pub mod normals;
pub mod params;
pub mod plane;
pub mod raster;
pub mod segment;

pub use footprint::{Footprint, FootprintRaster, MappedPoint, TableFrame};
pub use params::{DepthParamsError, FootprintParams, ParamProblem, SegmentParams};
pub use plane::{Plane, PlaneFit};
pub use segment::{DepthObject, Segmentation};

use crate::input::frame::{DepthFrame, Intrinsics};
use crate::input::mask::{shape_from_mask, Mask, MaskParams};
use crate::input::{InputError, Shape};
use crate::kernel::Vec2;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Why a depth frame gave no target.
#[derive(Debug, thiserror::Error)]
pub enum DepthError {
    /// The frame is bad input (no valid pixel, no plane, no object, …).
    #[error(transparent)]
    Input(#[from] InputError),
    /// A parameter is out of range.
    #[error(transparent)]
    Params(#[from] DepthParamsError),
}

/// Everything the depth stage needs: segmentation, footprint, and which target in which mode.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct DepthParams {
    /// Steps 1–3.
    pub segment: SegmentParams,
    /// Step 4.
    pub footprint: FootprintParams,
    /// The target's id (`None`: the complete object nearest the camera).
    pub object: Option<usize>,
    /// Plan on the pixel outline (units `px`, step 5) instead of the metric footprint.
    pub pixel_mode: bool,
}

/// A segmented frame: the plane and the objects.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthScene {
    /// The frame's file.
    pub source: PathBuf,
    /// Intrinsics of the frame (given, or fitted from a PCD's points).
    pub intrinsics: Option<Intrinsics>,
    /// Angle one pixel subtends, radians (`1/√(fx·fy)`).
    pub pixel_angle: f64,
    /// The support plane.
    pub plane: PlaneFit,
    /// Labels and objects.
    pub segmentation: Segmentation,
}

/// Segments `frame` (steps 1–2).
pub fn analyse(frame: &DepthFrame, params: &SegmentParams) -> Result<DepthScene, DepthError> {
    params.validate()?;
    if frame.valid_count() == 0 {
        return Err(InputError::NoValidPixel {
            path: frame.source().to_path_buf(),
            width: frame.width(),
            height: frame.height(),
        }
        .into());
    }
    let pixel_angle = pixel_angle(frame)?;
    let plane = plane::fit_plane(frame, params)?;
    let scaled = params.with_noise_scale(plane.noise_scale);
    let segmentation = segment::segment(frame, &plane.plane, pixel_angle, &scaled);
    Ok(DepthScene {
        source: frame.source().to_path_buf(),
        intrinsics: frame.intrinsics(),
        pixel_angle,
        plane,
        segmentation,
    })
}

/// `1/√(fx·fy)` from the intrinsics, else the median angular step between horizontal
/// neighbours' rays.
fn pixel_angle(frame: &DepthFrame) -> Result<f64, InputError> {
    if let Some(k) = frame.intrinsics() {
        return Ok(1.0 / (k.fx * k.fy).sqrt());
    }
    let w = frame.width();
    let pts = frame.points();
    let mut steps: Vec<f64> = (1..pts.len())
        .filter(|i| i % w != 0)
        .filter_map(|i| match (pts[i - 1], pts[i]) {
            (Some(a), Some(b)) => Some((b.x / b.z - a.x / a.z).abs()),
            _ => None,
        })
        .collect();
    let a = segment::quantile(&mut steps, 0.5);
    if a.is_finite() && a > 0.0 {
        Ok(a)
    } else {
        Err(InputError::CorruptData {
            path: frame.source().to_path_buf(),
            message: "the points do not tell the pixel size (no intrinsics, no neighbours)".into(),
        })
    }
}

impl DepthScene {
    /// The objects, by id.
    pub fn objects(&self) -> &[DepthObject] {
        &self.segmentation.objects
    }

    /// The complete (not border-cut) object nearest the camera, if any.
    pub fn default_target(&self) -> Option<usize> {
        self.objects().iter().find(|o| !o.border).map(|o| o.id)
    }

    /// The target: object `id` when given (any object, border-cut or not), else the default.
    pub fn target(&self, id: Option<usize>) -> Result<usize, InputError> {
        let n = self.objects().len();
        match id {
            Some(id) if id < n => Ok(id),
            Some(id) => Err(InputError::NoSuchObject {
                path: self.source.clone(),
                id,
                count: n,
            }),
            None => self.default_target().ok_or_else(|| InputError::NoObject {
                path: self.source.clone(),
                message: if n == 0 {
                    "nothing stands above the support plane".into()
                } else {
                    format!("{n} objects above the plane, all cut by the image border")
                },
            }),
        }
    }

    /// The silhouette of object `id` at the frame's size: its pixels with every hole filled
    /// (sensor dropouts, and what is seen through an opening: a cup's floor below its rim),
    /// i.e. the region whose outer outline the planner uses. What `--mask-out` writes.
    pub fn mask(&self, id: usize) -> Mask {
        let mut m = self.segmentation.mask(id);
        raster::fill_holes(&mut m);
        m
    }

    /// The footprint of object `id` (step 4).
    pub fn footprint(
        &self,
        frame: &DepthFrame,
        id: usize,
        params: &FootprintParams,
    ) -> Result<Footprint, DepthError> {
        params.validate()?;
        let name = self.object_name(id);
        Ok(footprint::footprint(
            frame,
            &self.plane.plane,
            &self.mask(id),
            self.pixel_angle,
            &name,
            params,
        )?)
    }

    /// Object `id`'s mask traced in pixels (step 5): a traced shape in `px`, y up.
    pub fn pixel_shape(&self, id: usize) -> Result<Shape, InputError> {
        let m = raster::regularised(self.mask(id));
        let mp = MaskParams {
            min_component_pixels: 1,
            ..MaskParams::default()
        };
        shape_from_mask(&self.source, &self.object_name(id), &m, &mp)
    }

    /// A point of a pixel-mode outline (`px`, y up, pixel corners at integers, as the mask
    /// tracer writes them) mapped to the image pixel and, through the intrinsics, along its ray
    /// onto the plane. `None` without intrinsics or when the ray misses the plane.
    pub fn map_pixel_point(&self, q: Vec2) -> Option<MappedPoint> {
        let k = self.intrinsics?;
        let (col, row) = (q.x - 0.5, self.segmentation.height as f64 - q.y - 0.5);
        let ray = k.back_project(col, row, 1.0);
        let plane = &self.plane.plane;
        let along = plane.n().dot(&ray);
        let t = -plane.offset / along;
        if !(t.is_finite() && t > 0.0) {
            return None;
        }
        let p = ray * t;
        let table = TableFrame::of_plane(plane).to_table(&p);
        Some(MappedPoint {
            table: [table.x, table.y],
            camera: p.into(),
            pixel: Some([col, row]),
        })
    }

    fn object_name(&self, id: usize) -> String {
        let stem = self
            .source
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("frame");
        format!("{stem}#{id}")
    }

    /// The serialisable report, naming `target`.
    pub fn summary(&self, target: Option<usize>) -> DepthSummary {
        DepthSummary {
            plane: self.plane.clone(),
            table_frame: TableFrame::of_plane(&self.plane.plane),
            intrinsics: self.intrinsics,
            width: self.segmentation.width,
            height: self.segmentation.height,
            objects: self.objects().to_vec(),
            default_target: self.default_target(),
            target,
        }
    }
}

/// What the depth stage found, for the JSON report's `depth` object and the viewer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DepthSummary {
    /// The support plane and its fit.
    pub plane: PlaneFit,
    /// The table frame the footprint is in.
    pub table_frame: TableFrame,
    /// The intrinsics used, when known.
    pub intrinsics: Option<Intrinsics>,
    /// Frame width, pixels.
    pub width: usize,
    /// Frame height, pixels.
    pub height: usize,
    /// Every object, by id.
    pub objects: Vec<DepthObject>,
    /// The complete object nearest the camera.
    pub default_target: Option<usize>,
    /// The target planned.
    pub target: Option<usize>,
}

/// A mask as an 8-bit greyscale PNG of its size (255 = object, 0 = not): what `--mask-out`
/// writes, readable back by [`crate::input::load_shape`].
pub fn encode_mask_png(mask: &Mask) -> Result<Vec<u8>, image::ImageError> {
    let pixels = mask
        .pixels
        .iter()
        .map(|&m| if m { 255 } else { 0 })
        .collect();
    let (w, h) = (mask.width as u32, mask.height as u32);
    let img = image::GrayImage::from_raw(w, h, pixels).ok_or_else(|| {
        image::ImageError::Parameter(image::error::ParameterError::from_kind(
            image::error::ParameterErrorKind::DimensionMismatch,
        ))
    })?;
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png)?;
    Ok(out.into_inner())
}

/// The target of a frame, ready to plan.
#[derive(Clone, Debug)]
pub struct DepthTarget {
    /// The segmentation.
    pub scene: DepthScene,
    /// The target's id.
    pub target: usize,
    /// The target's pixels at the frame's size.
    pub mask: Mask,
    /// The metric footprint (`None` in pixel mode).
    pub footprint: Option<Footprint>,
    /// The shape to plan: the footprint's polygon (`m`) or the pixel outline (`px`).
    pub shape: Shape,
}

/// Steps 1–5: segment `frame`, pick the target, and outline it.
pub fn target_shape(frame: &DepthFrame, params: &DepthParams) -> Result<DepthTarget, DepthError> {
    params.footprint.validate()?;
    let scene = analyse(frame, &params.segment)?;
    let target = scene.target(params.object)?;
    let (footprint, shape) = if params.pixel_mode {
        (None, scene.pixel_shape(target)?)
    } else {
        let f = scene.footprint(frame, target, &params.footprint)?;
        let s = f.shape.clone();
        (Some(f), s)
    };
    Ok(DepthTarget {
        mask: scene.mask(target),
        scene,
        target,
        footprint,
        shape,
    })
}
