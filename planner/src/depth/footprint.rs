//! The target's footprint (DESIGN §8, step 4) and the maps back to 3D and to pixels.
//!
//! 1. The table frame: origin at the foot of the camera on the plane (`−offset · n`), `x` the
//!    camera's x axis projected onto the plane (its y axis if x is nearly normal to it), `y =
//!    n × x`, so that seen from the camera the table frame is not mirrored.
//! 2. The target's points are projected onto the plane and binned into square cells of
//!    `resolution_m`.
//! 3. Gaps between projected pixels are closed (disc radius: half the 90th-percentile projected
//!    pixel spacing, plus `extra_closing_cells`), holes filled, diagonal pinches removed.
//! 4. The largest component's outer contour is traced (the mask tracer), mapped to metres and
//!    simplified (Douglas–Peucker, `simplify_cells`) into a polygon [`Shape`] in `m`.

use super::params::FootprintParams;
use super::plane::Plane;
use super::raster::{close, regularised};
use super::segment::quantile;
use crate::convexify::douglas_peucker_ring;
use crate::input::frame::{DepthFrame, Intrinsics, Vec3};
use crate::input::mask::{shape_from_mask, Mask, MaskParams};
use crate::input::{InputError, Shape};
use crate::kernel::Vec2;
use serde::{Deserialize, Serialize};

/// `|x_cam · n|` above which the camera's x axis is too close to the normal to define `x`.
const AXIS_NEARLY_NORMAL: f64 = 0.9;

/// A 2D frame on the plane: `p = origin + u·x_axis + v·y_axis` (camera frame, metres).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TableFrame {
    /// Origin on the plane (the camera's foot), camera frame.
    pub origin: [f64; 3],
    /// Unit x axis, camera frame.
    pub x_axis: [f64; 3],
    /// Unit y axis (`normal × x_axis`), camera frame.
    pub y_axis: [f64; 3],
    /// The plane's unit normal (towards the camera).
    pub normal: [f64; 3],
}

impl TableFrame {
    /// The table frame of `plane` (step 1).
    pub fn of_plane(plane: &Plane) -> Self {
        let n = plane.n();
        let pick = if Vec3::x().dot(&n).abs() < AXIS_NEARLY_NORMAL {
            Vec3::x()
        } else {
            Vec3::y()
        };
        let x = (pick - n * pick.dot(&n)).normalize();
        let y = n.cross(&x);
        Self {
            origin: (-n * plane.offset).into(),
            x_axis: x.into(),
            y_axis: y.into(),
            normal: n.into(),
        }
    }

    /// Table coordinates of the projection of camera-frame point `p` onto the plane.
    pub fn to_table(&self, p: &Vec3) -> Vec2 {
        let d = p - Vec3::from(self.origin);
        Vec2::new(
            d.dot(&Vec3::from(self.x_axis)),
            d.dot(&Vec3::from(self.y_axis)),
        )
    }

    /// The camera-frame point on the plane at table coordinates `q`.
    pub fn to_camera(&self, q: Vec2) -> Vec3 {
        Vec3::from(self.origin) + Vec3::from(self.x_axis) * q.x + Vec3::from(self.y_axis) * q.y
    }

    /// The image pixel `[col, row]` seeing the plane point at table coordinates `q`.
    pub fn to_pixel(&self, q: Vec2, k: &Intrinsics) -> Option<[f64; 2]> {
        k.project(&self.to_camera(q))
    }
}

/// A point of the plan mapped back: table frame, camera frame (on the plane), image pixel.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MappedPoint {
    /// Table-frame coordinates, metres.
    pub table: [f64; 2],
    /// The point on the plane, camera frame, metres.
    pub camera: [f64; 3],
    /// The image pixel `[col, row]` seeing it (pixel centres at integers), when the
    /// intrinsics are known and the point is in front of the camera.
    pub pixel: Option<[f64; 2]>,
}

impl TableFrame {
    /// Table point `q` mapped to the camera frame and, through `k`, to the image.
    pub fn map_back(&self, q: Vec2, k: Option<&Intrinsics>) -> MappedPoint {
        let p = self.to_camera(q);
        MappedPoint {
            table: [q.x, q.y],
            camera: p.into(),
            pixel: k.and_then(|k| k.project(&p)),
        }
    }
}

/// The raster of a footprint: cell `(col, row)` (row 0 at the top) covers table coordinates
/// `[u0 + col·r, u0 + (col+1)·r] × [v0 + (H−1−row)·r, v0 + (H−row)·r]`.
#[derive(Clone, Debug, PartialEq)]
pub struct FootprintRaster {
    /// The cells after closing and filling.
    pub mask: Mask,
    /// `(u0, v0)`: table coordinates of the raster's lower-left corner, metres.
    pub origin: Vec2,
    /// Cell size, metres.
    pub resolution_m: f64,
    /// Closing radius used, cells.
    pub closing_cells: usize,
}

/// The target's footprint: an outline in metres in the table frame.
#[derive(Clone, Debug)]
pub struct Footprint {
    /// The outline, a polygon in `m` (table frame), ready for [`crate::plan::plan`].
    pub shape: Shape,
    /// The table frame of the outline.
    pub frame: TableFrame,
    /// The raster it was traced from.
    pub raster: FootprintRaster,
    /// Points projected.
    pub points: usize,
}

/// The footprint of the pixels of `mask` in `frame` on `plane` (steps 2–4); `pixel_angle` is
/// the angle one pixel subtends (`1/f`).
pub fn footprint(
    frame: &DepthFrame,
    plane: &Plane,
    mask: &Mask,
    pixel_angle: f64,
    name: &str,
    params: &FootprintParams,
) -> Result<Footprint, InputError> {
    let tf = TableFrame::of_plane(plane);
    let n = plane.n();
    let (mut uv, mut spacing) = (Vec::new(), Vec::new());
    for (p, _) in frame.points().iter().zip(&mask.pixels).filter(|(_, &m)| m) {
        if let Some(p) = p {
            uv.push(tf.to_table(p));
            let cos = (n.dot(p) / p.norm())
                .abs()
                .max(1.0 / params.max_spacing_stretch);
            spacing.push(p.z * pixel_angle / cos);
        }
    }
    let no_object = |message: String| InputError::NoObject {
        path: frame.source().to_path_buf(),
        message,
    };
    if uv.len() < 3 {
        return Err(no_object(format!("the target has {} points", uv.len())));
    }
    let r = params.resolution_m;
    let gap = quantile(&mut spacing, 0.9);
    // In f64 first: a spacing of astronomical points must fail the limit, not wrap a cast.
    let needed = (0.5 * gap / r).ceil() + params.extra_closing_cells as f64;
    if needed.is_nan() || needed > params.max_closing_cells as f64 {
        return Err(no_object(format!(
            "the target's points are {gap:.3} m apart (90th percentile): joining them needs a \
             closing of {needed} cells, above {} (footprint.max_closing_cells)",
            params.max_closing_cells
        )));
    }
    let closing = needed as usize;
    let raster = rasterise(&uv, r, closing, params.max_cells).ok_or_else(|| {
        no_object(format!(
            "the footprint exceeds {} cells a side",
            params.max_cells
        ))
    })?;
    let shape = trace(frame, &raster, name, params)?;
    Ok(Footprint {
        shape,
        frame: tf,
        raster,
        points: uv.len(),
    })
}

fn rasterise(uv: &[Vec2], r: f64, closing: usize, max_cells: usize) -> Option<FootprintRaster> {
    let (mut lo, mut hi) = (uv[0], uv[0]);
    for q in uv {
        lo = lo.inf(q);
        hi = hi.sup(q);
    }
    let pad = closing + 2;
    // Sizes in f64 first: far-flung points must fail the limit, not overflow a cast.
    let cells = |d: f64| (d / r).floor() + (1 + 2 * pad) as f64;
    let (wf, hf) = (cells(hi.x - lo.x), cells(hi.y - lo.y));
    if !(wf <= max_cells as f64 && hf <= max_cells as f64) {
        return None;
    }
    let (w, h) = (wf as usize, hf as usize);
    let origin = lo - Vec2::repeat(pad as f64 * r);
    let mut pixels = vec![false; w * h];
    for q in uv {
        let c = (((q.x - origin.x) / r).floor() as usize).min(w - 1);
        let row = h - 1 - (((q.y - origin.y) / r).floor() as usize).min(h - 1);
        pixels[row * w + c] = true;
    }
    let mask = regularised(close(
        &Mask {
            width: w,
            height: h,
            pixels,
        },
        closing,
    ));
    Some(FootprintRaster {
        mask,
        origin,
        resolution_m: r,
        closing_cells: closing,
    })
}

/// Traces the raster and maps the contour to metres (simplified when that stays valid).
fn trace(
    frame: &DepthFrame,
    raster: &FootprintRaster,
    name: &str,
    params: &FootprintParams,
) -> Result<Shape, InputError> {
    let mp = MaskParams {
        min_component_pixels: 1,
        ..MaskParams::default()
    };
    let outer = shape_from_mask(frame.source(), name, &raster.mask, &mp)?.outer_polygon(0);
    let simplified = douglas_peucker_ring(&outer, params.simplify_cells);
    let to_m = |ring: &[Vec2]| -> Vec<Vec2> {
        ring.iter()
            .map(|p| raster.origin + p * raster.resolution_m)
            .collect()
    };
    Shape::polygon(name, "m", to_m(&simplified))
        .or_else(|_| Shape::polygon(name, "m", to_m(&outer)))
        .map_err(|e| match e {
            InputError::Invalid { problems, .. } => InputError::Invalid {
                path: frame.source().to_path_buf(),
                problems,
            },
            e => e,
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Footprint of a 2×2 frame `far.pcd` whose four points lie at `xs` on the x axis at depth
    /// `z`, all of them the target, on the plane `z = z + 1` seen from above.
    fn four_points(
        xs: [f64; 4],
        z: f64,
        pixel_angle: f64,
        params: &FootprintParams,
    ) -> Result<Footprint, InputError> {
        let pts = xs.map(|x| Some(Vec3::new(x, 0.0, z))).to_vec();
        let f = DepthFrame::new(std::path::Path::new("far.pcd"), 2, 2, pts, None, None).unwrap();
        let plane = Plane {
            normal: [0.0, 0.0, -1.0],
            offset: z + 1.0,
        };
        let mask = Mask {
            width: 2,
            height: 2,
            pixels: vec![true; 4],
        };
        footprint(&f, &plane, &mask, pixel_angle, "far", params)
    }

    /// Points a million kilometres apart ask for a raster beyond `max_cells`: an error, not
    /// an overflow.
    #[test]
    fn a_huge_footprint_is_refused() {
        let d = FootprintParams::default();
        let e = four_points([0.0, 1e9, 2e9, 3e9], 1.0, 1e-3, &d).unwrap_err();
        let e = e.to_string();
        assert!(
            e.starts_with("far.pcd: no object: the footprint exceeds 4096 cells"),
            "{e}"
        );
    }

    /// Points 200 m from the camera are about 0.34 m apart: joining them would need a closing
    /// of 86 cells over the whole raster; the footprint is refused, naming the spacing.
    #[test]
    fn points_too_sparse_to_join_are_refused() {
        let xs = [0.0, 0.34, 0.68, 1.02];
        let d = FootprintParams::default();
        let e = four_points(xs, 200.0, 1.7e-3, &d).unwrap_err().to_string();
        assert!(
            e.starts_with("far.pcd: no object: the target's points are 0.340 m apart"),
            "{e}"
        );
        assert!(e.contains("footprint.max_closing_cells"), "{e}");
        // Allowed a large enough closing, the same points give a footprint.
        let wide = FootprintParams {
            max_closing_cells: 128,
            ..d
        };
        assert!(four_points(xs, 200.0, 1.7e-3, &wide).is_ok());
    }

    /// An overhead camera 1 m above the floor (`n = (0, 0, −1)`): the table frame is the
    /// camera's x and −y axes (image right, image up), origin right below the camera.
    #[test]
    fn the_table_frame_of_an_overhead_camera_is_not_mirrored() {
        let tf = TableFrame::of_plane(&Plane {
            normal: [0.0, 0.0, -1.0],
            offset: 1.0,
        });
        assert_eq!(tf.origin, [0.0, 0.0, 1.0]);
        assert_eq!(tf.x_axis, [1.0, 0.0, 0.0]);
        assert_eq!(tf.y_axis, [0.0, -1.0, 0.0]);
        let p = Vec3::new(0.2, -0.1, 0.7);
        let q = tf.to_table(&p);
        assert!((q - Vec2::new(0.2, 0.1)).norm() < 1e-15);
        assert!((tf.to_camera(q) - Vec3::new(0.2, -0.1, 1.0)).norm() < 1e-15);
        let k = Intrinsics::KINECT_V1;
        let [u, v] = tf.to_pixel(q, &k).unwrap();
        assert!((u - (319.5 + 105.0)).abs() < 1e-9 && (v - (239.5 - 52.5)).abs() < 1e-9);
    }
}
