//! 16-bit depth PNGs in millimetres (DESIGN §8) → [`DepthFrame`].
//!
//! 1. The PNG must be single-channel 16-bit (`L16`); anything else is
//!    [`InputError::BitDepth`] (an 8-bit image cannot hold millimetres).
//! 2. Pixel value `d` (mm) > 0 becomes the point `K⁻¹ (col, row, 1) · d / 1000` through the
//!    pinhole intrinsics `K` (default Kinect v1); `0` is no reading.
//! 3. An optional colour PNG of the same size becomes the frame's RGB.

use super::frame::{DepthFrame, Intrinsics};
use super::InputError;
use image::{DynamicImage, ImageFormat};
use std::path::Path;

/// Largest accepted image, in pixels: 16 M (4096 × 4096, beyond any depth camera; a frame
/// costs ~50 bytes a pixel in memory).
pub const MAX_PIXELS: u64 = 16 * 1024 * 1024;

/// Millimetres per metre.
const MM_PER_M: f64 = 1000.0;

/// Reads a depth PNG (and optionally its colour PNG) with intrinsics `k`.
pub fn read_depth_png(
    path: &Path,
    k: Intrinsics,
    rgb: Option<&Path>,
) -> Result<DepthFrame, InputError> {
    let frame = parse_depth_png(path, &read(path)?, k)?;
    match rgb {
        None => Ok(frame),
        Some(p) => attach_rgb(frame, p, &read(p)?),
    }
}

fn read(path: &Path) -> Result<Vec<u8>, InputError> {
    std::fs::read(path).map_err(|source| InputError::Io {
        path: path.to_path_buf(),
        source,
    })
}

fn decode(origin: &Path, bytes: &[u8]) -> Result<DynamicImage, InputError> {
    let image_err = |e: image::ImageError| InputError::Image {
        path: origin.to_path_buf(),
        message: e.to_string(),
    };
    let reader = image::ImageReader::with_format(std::io::Cursor::new(bytes), ImageFormat::Png);
    let (w, h) = reader.into_dimensions().map_err(image_err)?;
    if u64::from(w) * u64::from(h) > MAX_PIXELS {
        return Err(InputError::ImageTooLarge {
            path: origin.to_path_buf(),
            width: w,
            height: h,
            limit: MAX_PIXELS,
        });
    }
    image::load_from_memory_with_format(bytes, ImageFormat::Png).map_err(image_err)
}

/// Parses a 16-bit depth PNG from memory (`origin` names it in errors).
pub fn parse_depth_png(
    origin: &Path,
    bytes: &[u8],
    k: Intrinsics,
) -> Result<DepthFrame, InputError> {
    if !k.is_valid() {
        return Err(InputError::Format {
            path: origin.to_path_buf(),
            message: format!("intrinsics {k:?} need finite values and positive focal lengths"),
        });
    }
    let img = decode(origin, bytes)?;
    let DynamicImage::ImageLuma16(depth) = img else {
        return Err(InputError::BitDepth {
            path: origin.to_path_buf(),
            found: format!("{:?}", img.color()),
        });
    };
    let (w, h) = (depth.width() as usize, depth.height() as usize);
    let metres: Vec<Option<f64>> = depth
        .pixels()
        .map(|p| (p.0[0] > 0).then(|| f64::from(p.0[0]) / MM_PER_M))
        .collect();
    DepthFrame::from_depth(origin, w, h, &metres, k).ok_or_else(|| InputError::CorruptData {
        path: origin.to_path_buf(),
        message: "the decoded depth does not fill the image".into(),
    })
}

/// Adds the colour PNG `bytes` (read from `origin`) to `frame`; sizes must match.
pub fn attach_rgb(
    frame: DepthFrame,
    origin: &Path,
    bytes: &[u8],
) -> Result<DepthFrame, InputError> {
    let rgb = decode(origin, bytes)?.to_rgb8();
    let (w, h) = (frame.width() as u32, frame.height() as u32);
    if rgb.dimensions() != (w, h) {
        return Err(InputError::SizeMismatch {
            path: origin.to_path_buf(),
            width: w,
            height: h,
            found_width: rgb.width(),
            found_height: rgb.height(),
        });
    }
    let pixels = rgb.pixels().map(|p| p.0).collect();
    frame
        .with_rgb(pixels)
        .ok_or_else(|| InputError::CorruptData {
            path: origin.to_path_buf(),
            message: "the colour image does not fill the frame".into(),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn png(img: DynamicImage) -> Vec<u8> {
        let mut out = std::io::Cursor::new(Vec::new());
        img.write_to(&mut out, ImageFormat::Png).unwrap();
        out.into_inner()
    }

    /// Pixel (2, 1) at 1500 mm with `fx = fy = 500`, `cx = 2`, `cy = 0`: the point
    /// `(0, (1 − 0)·1.5/500, 1.5) = (0, 0.003, 1.5)`; zeros are no reading.
    #[test]
    fn millimetres_back_project_through_the_intrinsics() {
        let mut d = image::ImageBuffer::<image::Luma<u16>, _>::new(4, 3);
        d.put_pixel(2, 1, image::Luma([1500]));
        d.put_pixel(0, 0, image::Luma([700]));
        let k = Intrinsics {
            fx: 500.0,
            fy: 500.0,
            cx: 2.0,
            cy: 0.0,
        };
        let f = parse_depth_png(Path::new("d.png"), &png(DynamicImage::ImageLuma16(d)), k).unwrap();
        assert_eq!(f.valid_count(), 2);
        let p = f.point(2, 1).unwrap();
        assert!(p.x.abs() < 1e-15 && (p.y - 0.003).abs() < 1e-15 && p.z == 1.5);
        assert_eq!(f.intrinsics(), Some(k));
    }

    #[test]
    fn an_8_bit_png_is_the_wrong_bit_depth() {
        let img = DynamicImage::ImageLuma8(image::GrayImage::new(4, 3));
        let e = parse_depth_png(Path::new("d8.png"), &png(img), Intrinsics::default()).unwrap_err();
        assert!(matches!(e, InputError::BitDepth { .. }), "{e}");
        assert!(
            e.to_string().starts_with("d8.png: wrong pixel format L8"),
            "{e}"
        );
    }

    #[test]
    fn a_colour_image_of_another_size_is_refused() {
        let d = DynamicImage::ImageLuma16(image::ImageBuffer::new(4, 3));
        let f = parse_depth_png(Path::new("d.png"), &png(d), Intrinsics::default()).unwrap();
        let c = png(DynamicImage::ImageRgb8(image::RgbImage::new(5, 3)));
        let e = attach_rgb(f, Path::new("c.png"), &c).unwrap_err();
        assert!(
            e.to_string().contains("c.png: the colour image is 5×3"),
            "{e}"
        );
    }
}
