//! Organised PCL `.pcd` point clouds (DESIGN §8) → [`DepthFrame`].
//!
//! 1. The text header is read up to its `DATA` line and validated as a whole: `VERSION`,
//!    `FIELDS`, `SIZE`, `TYPE`, `COUNT` (optional, default 1), `WIDTH`, `HEIGHT`, `VIEWPOINT`
//!    (optional, default identity), `POINTS`, `DATA`; the per-field lists must have one entry
//!    per field, sizes and types must agree (`F` is 4 or 8 bytes), `WIDTH × HEIGHT = POINTS`,
//!    the cloud must be organised (`HEIGHT > 1`) and have fields `x y z`. Every problem found
//!    is reported at once.
//! 2. The data is decoded: `ascii` (one point a line), `binary` (point-major records) or
//!    `binary_compressed` (two little-endian `u32` sizes, then LZF-compressed field-major data,
//!    decompressed with the `lzf` crate). Short data is [`InputError::Truncated`].
//! 3. Each point becomes `Some(p)` when `x y z` are finite with `z > 0` (PCL writes NaN for "no
//!    reading"); `rgb`/`rgba` (packed `0x00RRGGBB` in 4 bytes, any type) become the colour.
//!
//! The points are taken in the camera's optical frame, as PCL's grabbers write them; the
//! `VIEWPOINT` is validated and returned but not applied. The frame's intrinsics are recovered
//! from the points ([`Intrinsics::fit`]) when they are those of a pinhole camera.

use super::frame::{DepthFrame, Intrinsics, Vec3};
use super::InputError;
use std::path::Path;

mod header;
pub use header::{DataKind, PcdField, PcdHeader};

/// Largest accepted cloud, in points: 16 M (4096 × 4096, beyond any depth camera; a frame
/// costs ~50 bytes a point in memory).
pub const MAX_POINTS: usize = 16 * 1024 * 1024;

/// Minimum valid points and largest RMS reprojection error (pixels) for the organised points
/// to count as a pinhole camera's (sub-pixel: PCL's grabbers back-project exactly).
const FIT_MIN_POINTS: usize = 100;
const FIT_MAX_RMS_PX: f64 = 0.5;

/// Reads an organised `.pcd` file.
pub fn read_pcd(path: &Path) -> Result<DepthFrame, InputError> {
    let bytes = std::fs::read(path).map_err(|source| InputError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_pcd(path, &bytes)
}

/// Parses an organised `.pcd` file from memory (`origin` names it in errors).
pub fn parse_pcd(origin: &Path, bytes: &[u8]) -> Result<DepthFrame, InputError> {
    let (header, data) = PcdHeader::parse(origin, bytes)?;
    let Cloud { points, rgb } = decode(origin, &header, data)?;
    let frame = DepthFrame::new(origin, header.width, header.height, points, rgb, None)
        .ok_or_else(|| InputError::CorruptData {
            path: origin.to_path_buf(),
            message: "the decoded points do not fill the organised grid".into(),
        })?;
    let k = Intrinsics::fit(&frame, FIT_MIN_POINTS, FIT_MAX_RMS_PX);
    Ok(frame.with_intrinsics(k))
}

/// The decoded points (`None`: no reading) and colours.
struct Cloud {
    points: Vec<Option<Vec3>>,
    rgb: Option<Vec<[u8; 3]>>,
}

/// Step 3: a point with finite `x y z` and `z > 0`, or no reading.
fn point(x: f64, y: f64, z: f64) -> Option<Vec3> {
    (x.is_finite() && y.is_finite() && z.is_finite() && z > 0.0).then(|| Vec3::new(x, y, z))
}

/// Packed `0x00RRGGBB` → `[r, g, b]`.
fn unpack(v: u32) -> [u8; 3] {
    [(v >> 16) as u8, (v >> 8) as u8, v as u8]
}

fn decode(origin: &Path, h: &PcdHeader, data: &[u8]) -> Result<Cloud, InputError> {
    match h.data {
        DataKind::Ascii => decode_ascii(origin, h, data),
        DataKind::Binary => {
            let need = h.points * h.point_size();
            if data.len() < need {
                return Err(truncated(origin, "binary data", need, data.len()));
            }
            Ok(assemble(h, |f, i| {
                &data[i * h.point_size() + f.offset..][..f.size]
            }))
        }
        DataKind::BinaryCompressed => {
            let raw = decompress(origin, h, data)?;
            let n = h.points;
            Ok(assemble(h, |f, i| {
                &raw[n * f.offset + i * f.size..][..f.size]
            }))
        }
    }
}

fn truncated(origin: &Path, what: &str, expected: usize, found: usize) -> InputError {
    InputError::Truncated {
        path: origin.to_path_buf(),
        what: what.into(),
        expected: expected as u64,
        found: found as u64,
    }
}

/// The points and colours, reading field `f` of point `i` through `at` (which returns exactly
/// `f.size` bytes; the header guarantees x, y, z are `F` of 4 or 8 bytes, count 1).
fn assemble<'a>(h: &PcdHeader, at: impl Fn(&PcdField, usize) -> &'a [u8]) -> Cloud {
    let (Some(fx), Some(fy), Some(fz)) = (h.field("x"), h.field("y"), h.field("z")) else {
        return Cloud {
            points: Vec::new(),
            rgb: None,
        };
    };
    let points = (0..h.points)
        .map(|i| {
            point(
                le_float(at(fx, i)),
                le_float(at(fy, i)),
                le_float(at(fz, i)),
            )
        })
        .collect();
    let rgb = h
        .colour_field()
        .map(|f| (0..h.points).map(|i| unpack(le_u32(at(f, i)))).collect());
    Cloud { points, rgb }
}

fn le_float(b: &[u8]) -> f64 {
    match *b {
        [a, b, c, d] => f32::from_le_bytes([a, b, c, d]) as f64,
        [a, b, c, d, e, f, g, h] => f64::from_le_bytes([a, b, c, d, e, f, g, h]),
        _ => f64::NAN,
    }
}

fn le_u32(b: &[u8]) -> u32 {
    match *b {
        [a, b, c, d] => u32::from_le_bytes([a, b, c, d]),
        _ => 0,
    }
}

/// `binary_compressed`: `u32` compressed size, `u32` uncompressed size, LZF data.
fn decompress(origin: &Path, h: &PcdHeader, data: &[u8]) -> Result<Vec<u8>, InputError> {
    let word = |k: usize| data.get(4 * k..4 * k + 4).map(le_u32).map(|v| v as usize);
    let (Some(packed), Some(unpacked)) = (word(0), word(1)) else {
        return Err(truncated(origin, "compressed-data sizes", 8, data.len()));
    };
    let need = h.points * h.point_size();
    if unpacked != need {
        return Err(InputError::PcdHeader {
            path: origin.to_path_buf(),
            message: format!(
                "the compressed data unpacks to {unpacked} bytes, but POINTS × point size is {need}"
            ),
        });
    }
    let body = &data[8..];
    if body.len() < packed {
        return Err(truncated(origin, "compressed data", packed, body.len()));
    }
    let raw = lzf::decompress(&body[..packed], unpacked).map_err(|e| InputError::CorruptData {
        path: origin.to_path_buf(),
        message: format!("LZF decompression failed: {e}"),
    })?;
    if raw.len() != need {
        return Err(truncated(origin, "decompressed data", need, raw.len()));
    }
    Ok(raw)
}

fn decode_ascii(origin: &Path, h: &PcdHeader, data: &[u8]) -> Result<Cloud, InputError> {
    let corrupt = |message: String| InputError::CorruptData {
        path: origin.to_path_buf(),
        message,
    };
    let text =
        std::str::from_utf8(data).map_err(|e| corrupt(format!("ascii data is not UTF-8: {e}")))?;
    let values: usize = h.fields.iter().map(|f| f.count).sum();
    let colour = h.colour_field();
    let index = |name: &str| h.value_index(name);
    let icol = colour.and_then(|f| index(&f.name));
    let (ix, iy, iz) = (index("x"), index("y"), index("z"));
    let mut cloud = Cloud {
        points: Vec::with_capacity(h.points),
        rgb: colour.map(|_| Vec::with_capacity(h.points)),
    };
    let lines = text.lines().filter(|l| !l.trim().is_empty());
    for (row, line) in lines.take(h.points).enumerate() {
        let tok: Vec<&str> = line.split_whitespace().collect();
        if tok.len() != values {
            let n = tok.len();
            return Err(corrupt(format!(
                "ascii point {row} has {n} values, the header {values}"
            )));
        }
        let num = |k: Option<usize>| -> Result<f64, InputError> {
            let t = k.and_then(|k| tok.get(k)).copied().unwrap_or("nan");
            parse_ascii(t)
                .ok_or_else(|| corrupt(format!("ascii point {row}: `{t}` is not a number")))
        };
        // A 4-byte float field holds what a binary file of the same cloud would: an `f32`.
        let single = |name: &str, v: f64| match h.field(name) {
            Some(f) if f.size == 4 => v as f32 as f64,
            _ => v,
        };
        let (x, y, z) = (
            single("x", num(ix)?),
            single("y", num(iy)?),
            single("z", num(iz)?),
        );
        cloud.points.push(point(x, y, z));
        if let (Some(out), Some(f)) = (cloud.rgb.as_mut(), colour) {
            out.push(unpack(ascii_colour(f, num(icol)?)));
        }
    }
    if cloud.points.len() < h.points {
        return Err(truncated(
            origin,
            "ascii data (in lines)",
            h.points,
            cloud.points.len(),
        ));
    }
    Ok(cloud)
}

fn parse_ascii(t: &str) -> Option<f64> {
    match t.to_ascii_lowercase().as_str() {
        "nan" | "-nan" => Some(f64::NAN),
        s => s.parse::<f64>().ok(),
    }
}

/// An ascii colour: an `F` field holds the packed bits as a float, `U`/`I` as an integer.
fn ascii_colour(f: &PcdField, v: f64) -> u32 {
    if f.kind == 'F' {
        (v as f32).to_bits()
    } else if v.is_finite() {
        v as i64 as u32
    } else {
        0
    }
}

#[cfg(test)]
mod tests;
