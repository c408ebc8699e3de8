//! The JSON shape formats: outline (`outer`/`holes`), circle, and the Shape Structure Dataset.

use super::{validate_ring, InputError, Outline, Shape};
use crate::kernel::Vec2;
use serde_json::Value;
use std::path::Path;

pub(super) fn parse_shape_json(path: &Path, text: &str) -> Result<Shape, InputError> {
    // Python's `json` writes NaN and infinities as bare tokens; read them as such so that
    // validation can say which point is not finite instead of "malformed JSON".
    let value: Value = serde_json::from_str(text)
        .or_else(|e| serde_json::from_str(&quote_nonfinite_tokens(text)).map_err(|_| e))
        .map_err(|e| InputError::Json {
            path: path.to_path_buf(),
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })?;
    let format = |message: String| InputError::Format {
        path: path.to_path_buf(),
        message,
    };
    let obj = value
        .as_object()
        .ok_or_else(|| format("the top level must be a JSON object".into()))?;
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("shape")
        .to_string();
    let name = obj
        .get("name")
        .and_then(Value::as_str)
        .map(str::to_string)
        .unwrap_or(stem);
    let units = obj
        .get("units")
        .and_then(Value::as_str)
        .unwrap_or("unit")
        .to_string();

    if let Some(circle) = obj.get("circle") {
        let center = circle
            .get("center")
            .ok_or_else(|| format("`circle` needs a `center`".into()))
            .and_then(|c| point(c).map_err(|m| format(format!("circle centre: {m}"))))?;
        let radius = circle
            .get("radius")
            .and_then(Value::as_f64)
            .ok_or_else(|| format("`circle` needs a numeric `radius`".into()))?;
        return Shape::circle(&name, &units, center, radius).map_err(|e| rename(e, path));
    }
    if let Some(outer) = obj.get("outer") {
        let outer = ring(outer).map_err(|m| format(format!("`outer`: {m}")))?;
        let outer = validate_ring(path, &outer)?;
        let mut holes = Vec::new();
        if let Some(hs) = obj.get("holes") {
            let hs = hs
                .as_array()
                .ok_or_else(|| format("`holes` must be an array of rings".into()))?;
            for (k, h) in hs.iter().enumerate() {
                let h = ring(h).map_err(|m| format(format!("hole {k}: {m}")))?;
                let mut h = validate_ring(path, &h)?;
                // Holes run clockwise (the interior of the object is on their left).
                h = super::validate::reversed_keep_first(h);
                holes.push(h);
            }
        }
        return Ok(Shape {
            name,
            units,
            outline: Outline::Polygon {
                outer,
                holes,
                traced: false,
            },
        });
    }
    if let Some(points) = obj.get("points") {
        // The 2D Shape Structure Dataset: {"points": [{"x", "y"}, …]}, unit square.
        let arr = points
            .as_array()
            .ok_or_else(|| format("`points` must be an array".into()))?;
        let mut pts = Vec::with_capacity(arr.len());
        for (i, p) in arr.iter().enumerate() {
            let x = p.get("x").and_then(Value::as_f64);
            let y = p.get("y").and_then(Value::as_f64);
            match (x, y) {
                (Some(x), Some(y)) => pts.push(Vec2::new(x, y)),
                _ => return Err(format(format!("point {i} needs numeric `x` and `y`"))),
            }
        }
        let outer = validate_ring(path, &pts)?;
        let units = obj
            .get("units")
            .and_then(Value::as_str)
            .unwrap_or("unit")
            .to_string();
        return Ok(Shape {
            name,
            units,
            outline: Outline::Polygon {
                outer,
                holes: Vec::new(),
                traced: false,
            },
        });
    }
    Err(format(
        "expected an `outer` ring, a `circle`, or dataset `points`".into(),
    ))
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
        assert_eq!(s.name, "sq");
        assert!(s.area() > 0.0);
        let c = parse_shape_json(p, r#"{"circle":{"center":[1,2],"radius":3}}"#).unwrap();
        assert!(matches!(c.outline, Outline::Circle { radius, .. } if radius == 3.0));
        let d = parse_shape_json(
            p,
            r#"{"points":[{"x":0,"y":0},{"x":1,"y":0},{"x":0,"y":1}]}"#,
        )
        .unwrap();
        assert_eq!(d.name, "t");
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
