//! Reading meshes from files ([`super::mesh`], step 1): Wavefront OBJ with `tobj` (the
//! vertices its faces use, triangulated; short `v`/`f` lines, which tobj would skip, are
//! reported as a truncated file) and STL with `stl_io` (ASCII or binary; corners merged when
//! bit-identical). Every failure is a [`MeshError`] naming the file.

use super::mesh::{MeshError, MeshSource, Solid};
use super::Vec3;
use crate::units::Units;
use std::path::Path;

/// Reads an OBJ or STL mesh (by extension) and validates it.
pub fn load_solid(path: &Path) -> Result<Solid, MeshError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let (points, triangles, source) = match ext.as_deref() {
        Some("obj") => {
            let (p, t) = read_obj(path)?;
            (p, t, MeshSource::Obj { path: path.into() })
        }
        Some("stl") => {
            let (p, t) = read_stl(path)?;
            (p, t, MeshSource::Stl { path: path.into() })
        }
        _ => return Err(MeshError::Unsupported { path: path.into() }),
    };
    let name = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("mesh")
        .to_string();
    Solid::new(&name, Units::metres(), source, points, triangles).map_err(|problems| {
        MeshError::Invalid {
            path: path.into(),
            problems,
        }
    })
}

type MeshData = (Vec<Vec3>, Vec<[usize; 3]>);

fn read_obj(path: &Path) -> Result<MeshData, MeshError> {
    // Fail on an unreadable file before tobj (whose errors carry no reason or line), and on
    // short `v`/`f` lines, which tobj skips silently (a file cut in the middle of a line).
    let bytes = std::fs::read(path).map_err(|source| MeshError::Io {
        path: path.into(),
        source,
    })?;
    check_obj_lines(&String::from_utf8_lossy(&bytes)).map_err(|message| MeshError::Malformed {
        path: path.into(),
        format: "OBJ",
        message,
    })?;
    let options = tobj::LoadOptions {
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
        ..tobj::LoadOptions::default()
    };
    let (models, _materials) =
        tobj::load_obj(path, &options).map_err(|e| MeshError::Malformed {
            path: path.into(),
            format: "OBJ",
            message: e.to_string(),
        })?;
    let mut points = Vec::new();
    let mut triangles = Vec::new();
    for m in &models {
        let base = points.len();
        points.extend(
            m.mesh
                .positions
                .chunks_exact(3)
                .map(|c| Vec3::new(c[0], c[1], c[2])),
        );
        triangles.extend(m.mesh.indices.chunks_exact(3).map(|t| {
            [
                base + t[0] as usize,
                base + t[1] as usize,
                base + t[2] as usize,
            ]
        }));
    }
    Ok((points, triangles))
}

/// Every `v` line needs three numbers, every `f` line three vertices.
fn check_obj_lines(text: &str) -> Result<(), String> {
    for (k, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        let (kind, rest) = (words.next(), words.collect::<Vec<_>>());
        let bad = match kind {
            Some("v") => rest.len() < 3 || rest[..3].iter().any(|w| w.parse::<f64>().is_err()),
            Some("f") => rest.len() < 3,
            _ => false,
        };
        if bad {
            return Err(format!(
                "line {}: `{}` is incomplete (truncated file?)",
                k + 1,
                line.trim()
            ));
        }
    }
    Ok(())
}

fn read_stl(path: &Path) -> Result<MeshData, MeshError> {
    let mut file = std::fs::File::open(path).map_err(|source| MeshError::Io {
        path: path.into(),
        source,
    })?;
    let mesh = stl_io::read_stl(&mut file).map_err(|e| MeshError::Malformed {
        path: path.into(),
        format: "STL",
        message: e.to_string(),
    })?;
    let points = mesh
        .vertices
        .iter()
        .map(|v| Vec3::new(v[0] as f64, v[1] as f64, v[2] as f64))
        .collect();
    let triangles = mesh.faces.iter().map(|f| f.vertices).collect();
    Ok((points, triangles))
}
