//! Binary masks: the outer contour of the largest 4-connected object component, traced along
//! pixel edges (crack following).
//!
//! The contour runs through pixel corners, one point per pixel edge, so its length in pixels
//! equals its point count (the paper's Table 1 counts boundary points this way) and its convex
//! hull is exactly the hull of the component's pixel squares. Coordinates are pixels with the
//! y axis pointing up (`y = height − row`), so the image is not mirrored.

use super::{InputError, Shape};
use crate::kernel::Vec2;
use std::path::Path;

/// Limits of mask reading.
#[derive(Clone, Debug, PartialEq)]
pub struct MaskParams {
    /// Largest accepted image, in pixels (width × height). Default 64 Mpx.
    pub max_pixels: u64,
    /// Smallest component worth outlining, in pixels. Default 4 (a 2×2 blob).
    pub min_component_pixels: usize,
}

impl Default for MaskParams {
    fn default() -> Self {
        Self {
            max_pixels: 64 * 1024 * 1024,
            min_component_pixels: 4,
        }
    }
}

/// A binary image: `true` = object.
#[derive(Clone, Debug, PartialEq)]
pub struct Mask {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Row-major pixels, row 0 at the top.
    pub pixels: Vec<bool>,
}

impl Mask {
    /// Whether pixel `(col, row)` is set (outside the image is background).
    pub fn get(&self, col: i64, row: i64) -> bool {
        col >= 0
            && row >= 0
            && (col as usize) < self.width
            && (row as usize) < self.height
            && self.pixels[row as usize * self.width + col as usize]
    }
}

/// Decodes a PNG (any colour type; non-zero luminance or alpha-weighted value = object) and
/// outlines its largest component.
pub fn shape_from_mask_png(
    path: &Path,
    bytes: &[u8],
    params: &MaskParams,
) -> Result<Shape, InputError> {
    let reader =
        image::ImageReader::with_format(std::io::Cursor::new(bytes), image::ImageFormat::Png);
    let (w, h) = reader.into_dimensions().map_err(|e| InputError::Image {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    if (w as u64) * (h as u64) > params.max_pixels {
        return Err(InputError::ImageTooLarge {
            path: path.to_path_buf(),
            width: w,
            height: h,
            limit: params.max_pixels,
        });
    }
    let img = image::load_from_memory_with_format(bytes, image::ImageFormat::Png).map_err(|e| {
        InputError::Image {
            path: path.to_path_buf(),
            message: e.to_string(),
        }
    })?;
    let luma = img.to_luma_alpha16();
    let mask = Mask {
        width: w as usize,
        height: h as usize,
        pixels: luma.pixels().map(|p| p.0[0] > 0 && p.0[1] > 0).collect(),
    };
    let name = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("mask")
        .to_string();
    shape_from_mask(path, &name, &mask, params)
}

/// Outlines the largest component of `mask` as a traced polygon shape (units `px`).
pub fn shape_from_mask(
    path: &Path,
    name: &str,
    mask: &Mask,
    params: &MaskParams,
) -> Result<Shape, InputError> {
    let empty = |message: String| InputError::EmptyMask {
        path: path.to_path_buf(),
        message,
    };
    let (labels, sizes) = label_components(mask);
    let Some((best, &size)) = sizes
        .iter()
        .enumerate()
        .max_by_key(|&(i, s)| (*s, std::cmp::Reverse(i)))
    else {
        return Err(empty(format!(
            "no object pixel in the {}×{} image",
            mask.width, mask.height
        )));
    };
    if size < params.min_component_pixels {
        return Err(empty(format!(
            "the largest component has {size} pixels (at least {} needed)",
            params.min_component_pixels
        )));
    }
    let contour = trace_outer_contour(mask, &labels, best as u32 + 1);
    Shape::polygon_from(path, name, "px", &contour, &[], true)
}

/// 4-connected component labels (0 = background, k ≥ 1 = component k) and component sizes.
fn label_components(mask: &Mask) -> (Vec<u32>, Vec<usize>) {
    let (w, h) = (mask.width, mask.height);
    let mut labels = vec![0u32; w * h];
    let mut sizes = Vec::new();
    let mut stack = Vec::new();
    for start in 0..w * h {
        if !mask.pixels[start] || labels[start] != 0 {
            continue;
        }
        let label = sizes.len() as u32 + 1;
        let mut size = 0usize;
        labels[start] = label;
        stack.push(start);
        while let Some(i) = stack.pop() {
            size += 1;
            let (c, r) = (i % w, i / w);
            let mut visit = |j: usize| {
                if mask.pixels[j] && labels[j] == 0 {
                    labels[j] = label;
                    stack.push(j);
                }
            };
            if c > 0 {
                visit(i - 1);
            }
            if c + 1 < w {
                visit(i + 1);
            }
            if r > 0 {
                visit(i - w);
            }
            if r + 1 < h {
                visit(i + w);
            }
        }
        sizes.push(size);
    }
    (labels, sizes)
}

/// Crack-follows the outer boundary of component `label`, keeping the object on the right
/// (image frame, y down), starting at the top-left corner of its first pixel in raster order.
fn trace_outer_contour(mask: &Mask, labels: &[u32], label: u32) -> Vec<Vec2> {
    let w = mask.width as i64;
    let inside = |c: i64, r: i64| {
        c >= 0 && r >= 0 && c < w && r < mask.height as i64 && labels[(r * w + c) as usize] == label
    };
    let first = labels
        .iter()
        .position(|&l| l == label)
        .expect("component exists") as i64;
    let start = (first % w, first / w);
    let start_dir = (1i64, 0i64);
    let (mut v, mut d) = (start, start_dir);
    let mut out = Vec::new();
    loop {
        out.push(Vec2::new(v.0 as f64, (mask.height as i64 - v.1) as f64));
        v = (v.0 + d.0, v.1 + d.1);
        // Pixels ahead of corner `v`: right (object side) and left of the heading.
        let right = (-d.1, d.0);
        let ahead_right = (v.0 + (d.0 + right.0 - 1) / 2, v.1 + (d.1 + right.1 - 1) / 2);
        let ahead_left = (v.0 + (d.0 - right.0 - 1) / 2, v.1 + (d.1 - right.1 - 1) / 2);
        d = if !inside(ahead_right.0, ahead_right.1) {
            right
        } else if inside(ahead_left.0, ahead_left.1) {
            (d.1, -d.0)
        } else {
            d
        };
        if v == start && d == start_dir {
            break;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::Outline;

    fn mask_from(rows: &[&str]) -> Mask {
        Mask {
            width: rows[0].len(),
            height: rows.len(),
            pixels: rows
                .iter()
                .flat_map(|r| r.chars().map(|c| c == '#'))
                .collect(),
        }
    }

    #[test]
    fn a_rectangle_traces_to_its_pixel_outline() {
        let m = mask_from(&["......", ".####.", ".####.", "......"]);
        let s = shape_from_mask(Path::new("m.png"), "m", &m, &MaskParams::default()).unwrap();
        let Outline::Polygon { outer, .. } = s.outline() else {
            panic!()
        };
        assert_eq!(
            outer.len(),
            12,
            "perimeter of a 4×2 block is 12 pixel edges"
        );
        assert_eq!(s.area(), 8.0);
        assert_eq!(crate::kernel::closed_length(outer), 12.0);
    }

    #[test]
    fn the_largest_component_wins_and_holes_are_ignored() {
        let m = mask_from(&["#.......", "..#####.", "..#...#.", "..#####."]);
        let s = shape_from_mask(Path::new("m.png"), "m", &m, &MaskParams::default()).unwrap();
        assert_eq!(
            s.area(),
            15.0,
            "outer contour of the 5×3 ring encloses its hole"
        );
    }

    #[test]
    fn an_empty_mask_is_an_error() {
        let m = mask_from(&["....", "...."]);
        let e = shape_from_mask(Path::new("e.png"), "e", &m, &MaskParams::default()).unwrap_err();
        assert!(e.to_string().contains("e.png: empty mask"), "{e}");
    }

    #[test]
    fn diagonal_pixels_are_separate_components() {
        let m = mask_from(&["###...", "###...", "###...", "...##.", "...##."]);
        let s = shape_from_mask(Path::new("m.png"), "m", &m, &MaskParams::default()).unwrap();
        assert_eq!(s.area(), 9.0);
    }
}
