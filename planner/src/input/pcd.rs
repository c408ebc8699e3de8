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

/// Largest accepted cloud, in points (the same limit as masks: 64 M).
pub const MAX_POINTS: usize = 64 * 1024 * 1024;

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
    let columns = decode(origin, &header, data)?;
    let n = header.points;
    let mut points = Vec::with_capacity(n);
    let mut colours = columns.rgb.as_ref().map(|_| Vec::with_capacity(n));
    for i in 0..n {
        let p = Vec3::new(columns.x[i], columns.y[i], columns.z[i]);
        let ok = p.iter().all(|c| c.is_finite()) && p.z > 0.0;
        points.push(ok.then_some(p));
        if let (Some(out), Some(rgb)) = (colours.as_mut(), columns.rgb.as_ref()) {
            let v = rgb[i];
            out.push([(v >> 16) as u8, (v >> 8) as u8, v as u8]);
        }
    }
    let frame = DepthFrame::new(origin, header.width, header.height, points, colours, None)
        .ok_or_else(|| InputError::CorruptData {
            path: origin.to_path_buf(),
            message: "the decoded points do not fill the organised grid".into(),
        })?;
    let k = Intrinsics::fit(&frame, FIT_MIN_POINTS, FIT_MAX_RMS_PX);
    Ok(frame.with_intrinsics(k))
}

/// The decoded columns the frame needs.
struct Columns {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    rgb: Option<Vec<u32>>,
}

fn decode(origin: &Path, h: &PcdHeader, data: &[u8]) -> Result<Columns, InputError> {
    match h.data {
        DataKind::Ascii => decode_ascii(origin, h, data),
        DataKind::Binary => {
            let need = h.points * h.point_size();
            if data.len() < need {
                return Err(truncated(origin, "binary data", need, data.len()));
            }
            Ok(columns(h, |f, i| &data[i * h.point_size() + f.offset..][..f.size]))
        }
        DataKind::BinaryCompressed => {
            let raw = decompress(origin, h, data)?;
            let n = h.points;
            Ok(columns(h, |f, i| &raw[n * f.offset + i * f.size..][..f.size]))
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

/// The x, y, z and colour columns, reading field `f` of point `i` through `at` (which returns
/// exactly `f.size` bytes; the header guarantees x, y, z are `F` of 4 or 8 bytes, count 1).
fn columns<'a>(h: &PcdHeader, at: impl Fn(&PcdField, usize) -> &'a [u8]) -> Columns {
    let float = |name: &str| -> Vec<f64> {
        let f = h.field(name).expect("validated header has x y z");
        (0..h.points).map(|i| le_float(at(f, i))).collect()
    };
    let rgb = h
        .colour_field()
        .map(|f| (0..h.points).map(|i| le_u32(at(f, i))).collect());
    Columns {
        x: float("x"),
        y: float("y"),
        z: float("z"),
        rgb,
    }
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

fn decode_ascii(origin: &Path, h: &PcdHeader, data: &[u8]) -> Result<Columns, InputError> {
    let text = std::str::from_utf8(data).map_err(|e| InputError::CorruptData {
        path: origin.to_path_buf(),
        message: format!("ascii data is not UTF-8: {e}"),
    })?;
    let lines = text.lines().filter(|l| !l.trim().is_empty());
    let values: usize = h.fields.iter().map(|f| f.count).sum();
    let (ix, iy, iz) = (h.value_index("x"), h.value_index("y"), h.value_index("z"));
    let icol = h.colour_field().and_then(|f| h.value_index(&f.name));
    let mut c = Columns {
        x: Vec::with_capacity(h.points),
        y: Vec::with_capacity(h.points),
        z: Vec::with_capacity(h.points),
        rgb: icol.map(|_| Vec::with_capacity(h.points)),
    };
    for (row, line) in lines.take(h.points).enumerate() {
        let tok: Vec<&str> = line.split_whitespace().collect();
        if tok.len() != values {
            return Err(InputError::CorruptData {
                path: origin.to_path_buf(),
                message: format!(
                    "ascii point {row} has {} values, the header {values}",
                    tok.len()
                ),
            });
        }
        let num = |k: Option<usize>| -> Result<f64, InputError> {
            let t = k.and_then(|k| tok.get(k)).copied().unwrap_or("nan");
            parse_ascii(t).ok_or_else(|| InputError::CorruptData {
                path: origin.to_path_buf(),
                message: format!("ascii point {row}: `{t}` is not a number"),
            })
        };
        // A 4-byte float field holds what a binary file of the same cloud would: an `f32`.
        let single = |name: &str, v: f64| match h.field(name) {
            Some(f) if f.size == 4 => v as f32 as f64,
            _ => v,
        };
        c.x.push(single("x", num(ix)?));
        c.y.push(single("y", num(iy)?));
        c.z.push(single("z", num(iz)?));
        if let (Some(out), Some(f)) = (c.rgb.as_mut(), h.colour_field()) {
            out.push(ascii_colour(f, num(icol)?));
        }
    }
    if c.x.len() < h.points {
        return Err(truncated(origin, "ascii data (in lines)", h.points, c.x.len()));
    }
    Ok(c)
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
