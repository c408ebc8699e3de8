//! The PCD text header: parsed line by line, then validated as a whole (step 1 of
//! [`super`]), every problem reported at once.

use super::MAX_POINTS;
use crate::input::InputError;
use std::path::Path;

/// Longest header read before giving up on finding its `DATA` line.
const MAX_HEADER_BYTES: usize = 64 * 1024;

/// How the data section is stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DataKind {
    /// One point per text line.
    Ascii,
    /// Point-major little-endian records.
    Binary,
    /// LZF-compressed field-major data.
    BinaryCompressed,
}

/// One field of the header (`FIELDS`/`SIZE`/`TYPE`/`COUNT`).
#[derive(Clone, Debug, PartialEq)]
pub struct PcdField {
    /// Name (`x`, `rgb`, …).
    pub name: String,
    /// Bytes per value.
    pub size: usize,
    /// `F` (float), `U` (unsigned) or `I` (signed).
    pub kind: char,
    /// Values per point.
    pub count: usize,
    /// Byte offset of the field in a point-major record (`count · size` bytes wide).
    pub offset: usize,
}

/// A validated PCD header.
#[derive(Clone, Debug, PartialEq)]
pub struct PcdHeader {
    /// `VERSION`.
    pub version: String,
    /// The fields, in file order.
    pub fields: Vec<PcdField>,
    /// Columns.
    pub width: usize,
    /// Rows (> 1: organised).
    pub height: usize,
    /// `VIEWPOINT`: `tx ty tz qw qx qy qz` (identity when absent).
    pub viewpoint: [f64; 7],
    /// `POINTS` (= width × height).
    pub points: usize,
    /// Data encoding.
    pub data: DataKind,
}

impl PcdHeader {
    /// Parses and validates the header of `bytes`; returns it and the data that follows.
    pub fn parse<'a>(origin: &Path, bytes: &'a [u8]) -> Result<(Self, &'a [u8]), InputError> {
        let bad = |message: String| InputError::PcdHeader {
            path: origin.to_path_buf(),
            message,
        };
        let mut raw = RawHeader::default();
        let mut pos = 0;
        while raw.data.is_none() {
            let rest = bytes.get(pos..).unwrap_or_default();
            let Some(end) = rest.iter().position(|&b| b == b'\n') else {
                return Err(bad("the header has no DATA line".into()));
            };
            if pos + end > MAX_HEADER_BYTES {
                return Err(bad(format!(
                    "no DATA line in the first {MAX_HEADER_BYTES} bytes"
                )));
            }
            let line = std::str::from_utf8(&rest[..end])
                .map_err(|_| bad(format!("header line at byte {pos} is not text")))?;
            raw.line(line.trim());
            pos += end + 1;
        }
        let header = raw.validate().map_err(|p| bad(p.join("; ")))?;
        Ok((header, bytes.get(pos..).unwrap_or_default()))
    }

    /// Bytes per point (the sum of every field's `count · size`).
    pub fn point_size(&self) -> usize {
        self.fields.iter().map(|f| f.count * f.size).sum()
    }

    /// The field called `name`.
    pub fn field(&self, name: &str) -> Option<&PcdField> {
        self.fields.iter().find(|f| f.name == name)
    }

    /// The packed colour field (`rgb` or `rgba`, 4 bytes, count 1), if any.
    pub fn colour_field(&self) -> Option<&PcdField> {
        self.fields
            .iter()
            .find(|f| (f.name == "rgb" || f.name == "rgba") && f.size == 4 && f.count == 1)
    }

    /// Index of field `name`'s first value in an ascii line.
    pub fn value_index(&self, name: &str) -> Option<usize> {
        let mut k = 0;
        for f in &self.fields {
            if f.name == name {
                return Some(k);
            }
            k += f.count;
        }
        None
    }
}

/// Header entries as written, before validation.
#[derive(Default)]
struct RawHeader {
    version: Option<String>,
    fields: Option<Vec<String>>,
    size: Option<Vec<String>>,
    kind: Option<Vec<String>>,
    count: Option<Vec<String>>,
    width: Option<String>,
    height: Option<String>,
    viewpoint: Option<Vec<String>>,
    points: Option<String>,
    data: Option<String>,
    unknown: Vec<String>,
}

impl RawHeader {
    fn line(&mut self, line: &str) {
        if line.is_empty() || line.starts_with('#') {
            return;
        }
        let mut it = line.split_whitespace();
        let key = it.next().unwrap_or_default().to_ascii_uppercase();
        let vals: Vec<String> = it.map(str::to_string).collect();
        let one = || vals.join(" ");
        match key.as_str() {
            "VERSION" => self.version = Some(one()),
            "FIELDS" => self.fields = Some(vals),
            "SIZE" => self.size = Some(vals),
            "TYPE" => self.kind = Some(vals),
            "COUNT" => self.count = Some(vals),
            "WIDTH" => self.width = Some(one()),
            "HEIGHT" => self.height = Some(one()),
            "VIEWPOINT" => self.viewpoint = Some(vals),
            "POINTS" => self.points = Some(one()),
            "DATA" => self.data = Some(one()),
            _ => self.unknown.push(key),
        }
    }

    /// The validated header, or every problem found.
    fn validate(self) -> Result<PcdHeader, Vec<String>> {
        let mut p = Vec::new();
        for k in &self.unknown {
            p.push(format!("unknown header entry `{k}`"));
        }
        let version = self.version.clone().unwrap_or_else(|| {
            p.push("missing VERSION".into());
            String::new()
        });
        let fields = self.fields_checked(&mut p);
        let int = |name: &str, v: &Option<String>, p: &mut Vec<String>| match v {
            None => {
                p.push(format!("missing {name}"));
                None
            }
            Some(s) => s.parse::<usize>().ok().or_else(|| {
                p.push(format!("{name} `{s}` is not a non-negative integer"));
                None
            }),
        };
        let width = int("WIDTH", &self.width, &mut p);
        let height = int("HEIGHT", &self.height, &mut p);
        let points = int("POINTS", &self.points, &mut p);
        let viewpoint = viewpoint(&self.viewpoint, &mut p);
        let data = match self.data.as_deref().map(str::to_ascii_lowercase).as_deref() {
            Some("ascii") => Some(DataKind::Ascii),
            Some("binary") => Some(DataKind::Binary),
            Some("binary_compressed") => Some(DataKind::BinaryCompressed),
            d => {
                p.push(format!("unknown DATA kind `{}`", d.unwrap_or_default()));
                None
            }
        };
        check_grid(width, height, points, &mut p);
        match (fields, width, height, points, data, p.is_empty()) {
            (Some(fields), Some(width), Some(height), Some(points), Some(data), true) => {
                Ok(PcdHeader {
                    version,
                    fields,
                    width,
                    height,
                    viewpoint,
                    points,
                    data,
                })
            }
            _ => Err(p),
        }
    }

    /// FIELDS, SIZE, TYPE and COUNT, one entry per field each, with x y z floats.
    fn fields_checked(&self, p: &mut Vec<String>) -> Option<Vec<PcdField>> {
        let Some(names) = &self.fields else {
            p.push("missing FIELDS".into());
            return None;
        };
        let n = names.len();
        let list = |name: &str, v: &Option<Vec<String>>, p: &mut Vec<String>| match v {
            None => {
                p.push(format!("missing {name}"));
                None
            }
            Some(v) if v.len() != n => {
                p.push(format!("{name} has {} entries for {n} fields", v.len()));
                None
            }
            Some(v) => Some(v.clone()),
        };
        let size = list("SIZE", &self.size, p);
        let kind = list("TYPE", &self.kind, p);
        let count = match &self.count {
            None => Some(vec!["1".to_string(); n]),
            c => list("COUNT", c, p),
        };
        let (size, kind, count) = (size?, kind?, count?);
        let mut offset = 0;
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            let f = field(&names[i], &size[i], &kind[i], &count[i], offset, p)?;
            offset += f.size * f.count;
            out.push(f);
        }
        for axis in ["x", "y", "z"] {
            match out.iter().find(|f| f.name == axis) {
                None => p.push(format!("no field `{axis}`")),
                Some(f) if f.kind != 'F' || f.count != 1 => p.push(format!(
                    "field `{axis}` must be one float (TYPE F, COUNT 1)"
                )),
                Some(_) => {}
            }
        }
        Some(out)
    }
}

fn field(
    name: &str,
    size: &str,
    kind: &str,
    count: &str,
    offset: usize,
    p: &mut Vec<String>,
) -> Option<PcdField> {
    let size_n = size
        .parse::<usize>()
        .ok()
        .filter(|s| [1, 2, 4, 8].contains(s));
    let kind_c = match kind {
        "F" | "U" | "I" => kind.chars().next(),
        _ => None,
    };
    let count_n = count
        .parse::<usize>()
        .ok()
        .filter(|&c| (1..=1024).contains(&c));
    let (Some(size), Some(kind), Some(count)) = (size_n, kind_c, count_n) else {
        p.push(format!(
            "field `{name}`: SIZE `{size}` (1, 2, 4 or 8), TYPE `{kind}` (F, U or I), \
             COUNT `{count}` (1..1024)"
        ));
        return None;
    };
    if kind == 'F' && size != 4 && size != 8 {
        p.push(format!(
            "field `{name}`: a float must be 4 or 8 bytes, not {size}"
        ));
        return None;
    }
    Some(PcdField {
        name: name.to_string(),
        size,
        kind,
        count,
        offset,
    })
}

fn viewpoint(v: &Option<Vec<String>>, p: &mut Vec<String>) -> [f64; 7] {
    let identity = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
    let Some(v) = v else { return identity };
    let nums: Vec<f64> = v.iter().filter_map(|s| s.parse::<f64>().ok()).collect();
    match <[f64; 7]>::try_from(nums.as_slice()) {
        Ok(a) if v.len() == 7 && a.iter().all(|x| x.is_finite()) => a,
        _ => {
            p.push(format!(
                "VIEWPOINT needs 7 numbers (tx ty tz qw qx qy qz), got `{}`",
                v.join(" ")
            ));
            identity
        }
    }
}

fn check_grid(w: Option<usize>, h: Option<usize>, n: Option<usize>, p: &mut Vec<String>) {
    let (Some(w), Some(h)) = (w, h) else { return };
    match w.checked_mul(h) {
        Some(wh) if wh > MAX_POINTS => {
            p.push(format!("{w}×{h} points exceed the limit of {MAX_POINTS}"))
        }
        Some(wh) if n.is_some_and(|n| n != wh) => p.push(format!(
            "POINTS {} ≠ WIDTH × HEIGHT = {wh}",
            n.unwrap_or_default()
        )),
        None => p.push(format!("{w}×{h} points overflow")),
        _ => {}
    }
    if h <= 1 {
        p.push(format!(
            "HEIGHT {h}: an unorganised cloud is not a depth frame"
        ));
    }
    if w == 0 {
        p.push("WIDTH 0".into());
    }
}
