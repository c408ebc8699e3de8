//! The JSON shape formats: outline (`outer`/`holes`), circle, and the Shape Structure Dataset.

use super::{InputError, Shape};
use crate::kernel::Vec2;
use serde_json::Value;
use std::path::Path;

pub(super) fn parse_shape_json(path: &Path, text: &str) -> Result<Shape, InputError> {
    let value = parse_value(path, text)?;
    let obj = value
        .as_object()
        .ok_or_else(|| format_error(path, "the top level must be a JSON object".into()))?;
    let header = Header::of(path, obj);
    if let Some(circle) = obj.get("circle") {
        parse_circle(path, &header, circle)
    } else if let Some(outer) = obj.get("outer") {
        parse_outline(path, &header, outer, obj.get("holes"))
    } else if let Some(points) = obj.get("points") {
        parse_dataset(path, &header, points)
    } else {
        Err(format_error(
            path,
            "expected an `outer` ring, a `circle`, or dataset `points`".into(),
        ))
    }
}

/// Well-formed JSON, reading Python's bare `NaN` and infinities as such so that validation can
/// say which point is not finite instead of "malformed JSON".
fn parse_value(path: &Path, text: &str) -> Result<Value, InputError> {
    serde_json::from_str(text)
        .or_else(|e| serde_json::from_str(&quote_nonfinite_tokens(text)).map_err(|_| e))
        .map_err(|e| InputError::Json {
            path: path.to_path_buf(),
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })
}

fn format_error(path: &Path, message: String) -> InputError {
    InputError::Format {
        path: path.to_path_buf(),
        message,
    }
}

/// The name (default: the file stem) and units (default `unit`) every format may carry.
struct Header {
    name: String,
    units: String,
}

impl Header {
    fn of(path: &Path, obj: &serde_json::Map<String, Value>) -> Self {
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("shape");
        let text = |key: &str, default: &str| {
            obj.get(key)
                .and_then(Value::as_str)
                .unwrap_or(default)
                .to_string()
        };
        Self {
            name: text("name", stem),
            units: text("units", "unit"),
        }
    }
}

/// `{"circle": {"center": [x, y], "radius": r}}`.
fn parse_circle(path: &Path, h: &Header, circle: &Value) -> Result<Shape, InputError> {
    let center = circle
        .get("center")
        .ok_or_else(|| format_error(path, "`circle` needs a `center`".into()))
        .and_then(|c| {
            point(c).map_err(|m| format_error(path, format!("circle centre: {m}")))
        })?;
    let radius = circle
        .get("radius")
        .and_then(Value::as_f64)
        .ok_or_else(|| format_error(path, "`circle` needs a numeric `radius`".into()))?;
    Shape::circle(&h.name, &h.units, center, radius).map_err(|e| rename(e, path))
}

/// `{"outer": [[x, y], …], "holes": [[[x, y], …], …]}`.
fn parse_outline(
    path: &Path,
    h: &Header,
    outer: &Value,
    holes: Option<&Value>,
) -> Result<Shape, InputError> {
    let outer = ring(outer).map_err(|m| format_error(path, format!("`outer`: {m}")))?;
    let mut rings = Vec::new();
    if let Some(hs) = holes {
        let hs = hs
            .as_array()
            .ok_or_else(|| format_error(path, "`holes` must be an array of rings".into()))?;
        for (k, hole) in hs.iter().enumerate() {
            rings.push(ring(hole).map_err(|m| format_error(path, format!("hole {k}: {m}")))?);
        }
    }
    Shape::polygon_from(path, &h.name, &h.units, &outer, &rings, false)
}

/// The 2D Shape Structure Dataset: `{"points": [{"x", "y"}, …]}`, unit square.
fn parse_dataset(path: &Path, h: &Header, points: &Value) -> Result<Shape, InputError> {
    let arr = points
        .as_array()
        .ok_or_else(|| format_error(path, "`points` must be an array".into()))?;
    let mut pts = Vec::with_capacity(arr.len());
    for (i, p) in arr.iter().enumerate() {
        let x = p.get("x").and_then(Value::as_f64);
        let y = p.get("y").and_then(Value::as_f64);
        match (x, y) {
            (Some(x), Some(y)) => pts.push(Vec2::new(x, y)),
            _ => {
                return Err(format_error(
                    path,
                    format!("point {i} needs numeric `x` and `y`"),
                ))
            }
        }
    }
    Shape::polygon_from(path, &h.name, &h.units, &pts, &[], false)
}

fn rename(e: InputError, path: &Path) -> InputError {
    match e {
        InputError::Invalid { problems, .. } => InputError::Invalid {
            path: path.to_path_buf(),
            problems,
        },
        other => other,
    }
}

fn point(v: &Value) -> Result<Vec2, String> {
    let a = v.as_array().ok_or("a point must be an [x, y] array")?;
    if a.len() != 2 {
        return Err(format!(
            "a point must have 2 coordinates, found {}",
            a.len()
        ));
    }
    // JSON has no NaN; a null or string coordinate is a format error, not a NaN.
    Ok(Vec2::new(coordinate(&a[0])?, coordinate(&a[1])?))
}

fn coordinate(v: &Value) -> Result<f64, String> {
    match v {
        Value::Number(n) => n
            .as_f64()
            .ok_or_else(|| "coordinates must be numbers".into()),
        Value::String(s) if s == "NaN" => Ok(f64::NAN),
        Value::String(s) if s == "Infinity" => Ok(f64::INFINITY),
        Value::String(s) if s == "-Infinity" => Ok(f64::NEG_INFINITY),
        _ => Err("coordinates must be numbers".into()),
    }
}

/// Rewrites bare `NaN`, `Infinity` and `-Infinity` tokens (outside strings) as JSON strings.
fn quote_nonfinite_tokens(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 16);
    let mut in_string = false;
    let mut escaped = false;
    let mut rest = text;
    while let Some(c) = rest.chars().next() {
        if in_string {
            out.push(c);
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == '"' {
                in_string = false;
            }
            rest = &rest[c.len_utf8()..];
            continue;
        }
        let token = ["-Infinity", "Infinity", "NaN"]
            .into_iter()
            .find(|t| rest.starts_with(t));
        if let Some(t) = token {
            out.push('"');
            out.push_str(t);
            out.push('"');
            rest = &rest[t.len()..];
            continue;
        }
        if c == '"' {
            in_string = true;
        }
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    out
}

fn ring(v: &Value) -> Result<Vec<Vec2>, String> {
    let a = v
        .as_array()
        .ok_or("a ring must be an array of [x, y] points")?;
    a.iter()
        .enumerate()
        .map(|(i, p)| point(p).map_err(|m| format!("point {i}: {m}")))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_three_formats() {
        let p = Path::new("t.json");
        let s = parse_shape_json(
            p,
            r#"{"name":"sq","units":"m","outer":[[0,0],[0,1],[1,1],[1,0]]}"#,
        )
        .unwrap();
        assert_eq!(s.name(), "sq");
        assert!(s.area() > 0.0);
        let c = parse_shape_json(p, r#"{"circle":{"center":[1,2],"radius":3}}"#).unwrap();
        assert!(matches!(c.outline(), crate::input::Outline::Circle { radius, .. } if *radius == 3.0));
        let d = parse_shape_json(
            p,
            r#"{"points":[{"x":0,"y":0},{"x":1,"y":0},{"x":0,"y":1}]}"#,
        )
        .unwrap();
        assert_eq!(d.name(), "t");
    }

    #[test]
    fn python_nan_is_a_non_finite_point() {
        let e = parse_shape_json(Path::new("nan.json"), r#"{"outer":[[0,0],[NaN,1],[1,1]]}"#)
            .unwrap_err();
        assert!(e.to_string().contains("point 1 has a NaN"), "{e}");
    }

    #[test]
    fn malformed_json_names_the_position() {
        let e = parse_shape_json(Path::new("bad.json"), "{\"outer\": [[0,0],").unwrap_err();
        let m = e.to_string();
        assert!(m.starts_with("bad.json: malformed JSON at line 1"), "{m}");
    }
}
