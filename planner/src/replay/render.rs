//! Rasterising a shape into a binary [`Mask`] at a given resolution (DESIGN §6, the abstract's
//! resolution claim): a pixel is set when its centre lies inside the outline (and not in a hole).
//!
//! The mask is what a camera of that resolution would see; [`Raster`] maps the traced mask's
//! pixel coordinates (y up, as [`crate::input::mask`] returns them) back to the shape's units.

use crate::input::mask::Mask;
use crate::input::{Outline, Shape};
use crate::kernel::Vec2;

/// The pixel grid a shape was rendered on.
#[derive(Clone, Debug, PartialEq)]
pub struct Raster {
    /// Shape-frame position of pixel coordinate (0, 0) (the image's bottom-left corner).
    pub origin: Vec2,
    /// Pixels per shape unit.
    pub px_per_unit: f64,
    /// Image width and height, pixels.
    pub size: (usize, usize),
}

impl Raster {
    /// A traced point (pixels, y up) in shape units.
    pub fn to_shape(&self, p: Vec2) -> Vec2 {
        self.origin + p / self.px_per_unit
    }

    /// A shape-frame point in traced pixel coordinates.
    pub fn to_px(&self, p: Vec2) -> Vec2 {
        (p - self.origin) * self.px_per_unit
    }
}

/// Largest image [`rasterise`] makes, pixels.
pub const MAX_RASTER_PIXELS: usize = 16 * 1024 * 1024;

/// Renders `shape` at `px_per_unit`, shifted by `offset` pixels (sub-pixel placement of the object
/// in the camera's grid, each coordinate in `[0, 1)`), with `pad` background pixels around it.
/// Returns `None` when the image would exceed [`MAX_RASTER_PIXELS`] or the scale is not positive.
pub fn rasterise(
    shape: &Shape,
    px_per_unit: f64,
    offset: Vec2,
    pad: usize,
) -> Option<(Mask, Raster)> {
    if !(px_per_unit.is_finite() && px_per_unit > 0.0) {
        return None;
    }
    let outer = shape.outer_polygon(8);
    let (mut lo, mut hi) = (outer[0], outer[0]);
    for p in &outer {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let pad = pad as f64;
    let origin = lo - Vec2::new(pad + offset.x, pad + offset.y) / px_per_unit;
    let w = ((hi.x - origin.x) * px_per_unit + pad).ceil() as usize + 1;
    let h = ((hi.y - origin.y) * px_per_unit + pad).ceil() as usize + 1;
    if w.saturating_mul(h) > MAX_RASTER_PIXELS {
        return None;
    }
    let raster = Raster {
        origin,
        px_per_unit,
        size: (w, h),
    };
    let mut pixels = vec![false; w * h];
    for row in 0..h {
        for col in 0..w {
            let centre = raster.to_shape(Vec2::new(col as f64 + 0.5, (h - row) as f64 - 0.5));
            pixels[row * w + col] = contains(shape, centre);
        }
    }
    Some((
        Mask {
            width: w,
            height: h,
            pixels,
        },
        raster,
    ))
}

/// Whether `p` lies inside the shape (outer boundary, minus holes).
pub fn contains(shape: &Shape, p: Vec2) -> bool {
    match shape.outline() {
        Outline::Circle { center, radius } => (p - center).norm_squared() < radius * radius,
        Outline::Polygon { outer, holes, .. } => {
            inside_ring(outer, p) && !holes.iter().any(|h| inside_ring(h, p))
        }
    }
}

/// Even–odd crossing test.
fn inside_ring(ring: &[Vec2], p: Vec2) -> bool {
    let n = ring.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                inside = !inside;
            }
        }
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::builtin;

    #[test]
    fn a_square_covers_its_area_in_pixels() {
        let (mask, raster) =
            rasterise(&builtin::rectangle(), 100.0, Vec2::new(0.25, 0.25), 2).unwrap();
        let set = mask.pixels.iter().filter(|&&p| p).count();
        assert_eq!(set, 100, "0.1 m at 100 px/m is 10 × 10 pixels");
        let back = raster.to_shape(raster.to_px(Vec2::new(0.01, -0.02)));
        assert!((back - Vec2::new(0.01, -0.02)).norm() < 1e-15);
    }

    #[test]
    fn a_disc_covers_about_pi_r_squared() {
        let (mask, _) = rasterise(&builtin::cylinder(), 2000.0, Vec2::zeros(), 1).unwrap();
        let set = mask.pixels.iter().filter(|&&p| p).count() as f64;
        let expect = std::f64::consts::PI * 100.0 * 100.0;
        assert!((set - expect).abs() < 0.01 * expect, "{set} vs {expect}");
    }
}
