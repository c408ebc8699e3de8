//! Inputs (DESIGN §8): outline JSON, the 2D Shape Structure Dataset's JSON, binary mask PNGs,
//! and depth frames (organised PCL `.pcd`, 16-bit depth PNG) for [`crate::depth`].
//!
//! Every reader validates once, here, and hands the rest of the planner a [`Shape`] whose outline
//! is a simple polygon in counter-clockwise order (or an exact circle). Invalid input becomes an
//! [`InputError`] naming the file and listing every problem; nothing downstream sees it.

pub mod depth_png;
mod error;
pub mod frame;
mod json;
pub mod mask;
pub mod pcd;
mod validate;

pub use crate::units::Units;
pub use error::{InputError, Problem};
pub use frame::{read_depth_frame, DepthFrame, Intrinsics};
pub use validate::validate_ring;

use crate::kernel::Vec2;
use std::path::Path;

/// The geometry of an object outline, validated.
#[derive(Clone, Debug, PartialEq)]
pub enum Outline {
    /// A simple polygon, counter-clockwise, no repeated consecutive points.
    Polygon {
        /// Outer boundary, CCW; element 0 is the first input vertex.
        outer: Vec<Vec2>,
        /// Holes (kept for drawing and the physics body; ignored by the planner).
        holes: Vec<Vec<Vec2>>,
        /// Whether the outline was traced from pixels (normals then come from K-curvature).
        traced: bool,
    },
    /// An exact disc (a cylinder seen from above).
    Circle {
        /// Centre.
        center: Vec2,
        /// Radius (> 0).
        radius: f64,
    },
}

/// A validated object, ready for planning.
///
/// Valid by construction: the fields are private and every constructor validates, so an
/// algorithm holding a `Shape` never sees a ring with fewer than three points, NaNs, zero area
/// or a self-intersection.
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    name: String,
    units: Units,
    outline: Outline,
}

impl Shape {
    /// A polygon shape from CCW or CW vertices, validated (the name is used in errors).
    pub fn polygon(name: &str, units: &str, points: Vec<Vec2>) -> Result<Self, InputError> {
        Self::polygon_with_holes(name, units, points, Vec::new())
    }

    /// A polygon with holes (either orientation each), validated; `name` names it in errors.
    pub fn polygon_with_holes(
        name: &str,
        units: &str,
        outer: Vec<Vec2>,
        holes: Vec<Vec<Vec2>>,
    ) -> Result<Self, InputError> {
        Self::polygon_from(Path::new(name), name, units, &outer, &holes, false)
    }

    /// An outline traced from pixels (normals then come from K-curvature), validated.
    pub fn traced(name: &str, units: &str, points: Vec<Vec2>) -> Result<Self, InputError> {
        Self::polygon_from(Path::new(name), name, units, &points, &[], true)
    }

    /// The general polygon constructor: errors name `origin` (the file the points came from).
    pub(crate) fn polygon_from(
        origin: &Path,
        name: &str,
        units: &str,
        outer: &[Vec2],
        holes: &[Vec<Vec2>],
        traced: bool,
    ) -> Result<Self, InputError> {
        let outer = validate_ring(origin, outer)?;
        let holes = holes
            .iter()
            .map(|h| validate_ring(origin, h).map(validate::reversed_keep_first))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            name: name.to_string(),
            units: Units::new(units),
            outline: Outline::Polygon {
                outer,
                holes,
                traced,
            },
        })
    }

    /// An exact circle.
    pub fn circle(name: &str, units: &str, center: Vec2, radius: f64) -> Result<Self, InputError> {
        if !(radius.is_finite() && radius > 0.0 && center.x.is_finite() && center.y.is_finite()) {
            return Err(InputError::Invalid {
                path: name.into(),
                problems: vec![Problem::BadRadius(radius)],
            });
        }
        Ok(Self {
            name: name.to_string(),
            units: Units::new(units),
            outline: Outline::Circle { center, radius },
        })
    }

    /// Display name (from the file or the built-in table).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Length unit of the coordinates.
    pub fn units(&self) -> &Units {
        &self.units
    }

    /// The validated outline.
    pub fn outline(&self) -> &Outline {
        &self.outline
    }

    /// The same shape under another name.
    pub fn renamed(mut self, name: &str) -> Self {
        self.name = name.to_string();
        self
    }

    /// The shape with every point mapped by `f` (a similarity: rotation, translation, uniform
    /// scale, reflection), validated again. A circle maps its centre and scales its radius by
    /// `scale`.
    pub fn mapped(&self, f: impl Fn(Vec2) -> Vec2, scale: f64) -> Result<Self, InputError> {
        match &self.outline {
            Outline::Polygon {
                outer,
                holes,
                traced,
            } => {
                let outer: Vec<Vec2> = outer.iter().map(|&p| f(p)).collect();
                let holes: Vec<Vec<Vec2>> = holes
                    .iter()
                    .map(|h| h.iter().map(|&p| f(p)).collect())
                    .collect();
                Self::polygon_from(
                    Path::new(&self.name),
                    &self.name,
                    self.units.as_str(),
                    &outer,
                    &holes,
                    *traced,
                )
            }
            Outline::Circle { center, radius } => Self::circle(
                &self.name,
                self.units.as_str(),
                f(*center),
                radius * scale.abs(),
            ),
        }
    }

    /// The outer boundary as a polygon (a circle is sampled with `circle_vertices` vertices,
    /// the first at angle 0).
    pub fn outer_polygon(&self, circle_vertices: usize) -> Vec<Vec2> {
        match &self.outline {
            Outline::Polygon { outer, .. } => outer.clone(),
            Outline::Circle { center, radius } => (0..circle_vertices.max(3))
                .map(|k| {
                    let t = std::f64::consts::TAU * k as f64 / circle_vertices.max(3) as f64;
                    center + Vec2::new(t.cos(), t.sin()) * *radius
                })
                .collect(),
        }
    }

    /// Holes of the outline (empty for circles and traced masks).
    pub fn holes(&self) -> &[Vec<Vec2>] {
        match &self.outline {
            Outline::Polygon { holes, .. } => holes,
            Outline::Circle { .. } => &[],
        }
    }

    /// Area enclosed by the outer boundary.
    pub fn area(&self) -> f64 {
        match &self.outline {
            Outline::Polygon { outer, .. } => crate::kernel::signed_area(outer),
            Outline::Circle { radius, .. } => std::f64::consts::PI * radius * radius,
        }
    }

    /// The first input vertex (pivot 0 is placed at its projection onto the hull; a circle's
    /// is at angle 0).
    pub fn first_vertex(&self) -> Vec2 {
        match &self.outline {
            Outline::Polygon { outer, .. } => outer[0],
            Outline::Circle { center, radius } => center + Vec2::new(*radius, 0.0),
        }
    }
}

/// Reads a shape file: `.json` (outline, circle or Shape Structure Dataset) or `.png` (mask).
pub fn load_shape(path: &Path) -> Result<Shape, InputError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("json") => {
            let text = std::fs::read_to_string(path).map_err(|source| InputError::Io {
                path: path.to_path_buf(),
                source,
            })?;
            json::parse_shape_json(path, &text)
        }
        Some("png") => {
            let bytes = std::fs::read(path).map_err(|source| InputError::Io {
                path: path.to_path_buf(),
                source,
            })?;
            mask::shape_from_mask_png(path, &bytes, &mask::MaskParams::default())
        }
        _ => {
            if !path.exists() {
                return Err(InputError::Io {
                    path: path.to_path_buf(),
                    source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
                });
            }
            Err(InputError::Unsupported {
                path: path.to_path_buf(),
            })
        }
    }
}

/// Parses shape JSON from memory (`origin` names it in errors).
pub fn parse_shape_json(origin: &Path, text: &str) -> Result<Shape, InputError> {
    json::parse_shape_json(origin, text)
}

/// The paper's three Table 2 targets (DESIGN §7), in metres.
pub mod builtin {
    use super::*;

    /// Names of the built-in shapes, in display order.
    pub const NAMES: [&str; 3] = ["polygon", "rectangle", "cylinder"];

    /// The paper's random polygon (the default shape).
    pub fn polygon() -> Shape {
        let v = |x, y| Vec2::new(x, y);
        let pts = vec![
            v(0.05, 0.05),
            v(0.06, -0.025),
            v(0.0, -0.05),
            v(-0.05, -0.025),
            v(0.025, 0.05),
        ];
        Shape::polygon("polygon", "m", pts).expect("built-in polygon is valid")
    }

    /// The paper's 0.1 m square.
    pub fn rectangle() -> Shape {
        let v = |x, y| Vec2::new(x, y);
        let pts = vec![
            v(0.05, 0.05),
            v(0.05, -0.05),
            v(-0.05, -0.05),
            v(-0.05, 0.05),
        ];
        Shape::polygon("rectangle", "m", pts).expect("built-in rectangle is valid")
    }

    /// The paper's cylinder of radius 0.05 m, as an exact circle.
    pub fn cylinder() -> Shape {
        Shape::circle("cylinder", "m", Vec2::zeros(), 0.05).expect("built-in cylinder is valid")
    }

    /// A built-in shape by name.
    pub fn by_name(name: &str) -> Option<Shape> {
        match name {
            "polygon" => Some(polygon()),
            "rectangle" => Some(rectangle()),
            "cylinder" => Some(cylinder()),
            _ => None,
        }
    }
}
