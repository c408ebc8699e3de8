//! Spatial objects (DESIGN §8, §11): triangle meshes read from Wavefront OBJ (`tobj`) or STL
//! (`stl_io`, ASCII or binary), and the built-in `box` and `cylinder`.
//!
//! 1. Read the file (by extension, case-insensitive); the reader's failures, including a
//!    truncated file, become [`MeshError`]s naming the file. OBJ: the vertices its faces use
//!    (`tobj`, triangulated); STL: every triangle's corners, merged when bit-identical.
//! 2. Validate once ([`Solid::new`]): every coordinate finite, at least four distinct points,
//!    not all on one plane (a mesh with no volume). Every problem is listed.
//! 3. The planner works on the validated [`Solid`]; its convex hull is
//!    [`Polytope::of_solid`](super::polytope::Polytope::of_solid).
//!
//! The built-in cylinder is a prism over a regular polygon *inscribed* in the circle, with
//! [`DEFAULT_CYLINDER_SIDES`] sides by default (its side faces are `R cos(π/V)` from the axis,
//! so margins come out lower than the round cylinder's by about the factor `1 − cos(π/V)`, as
//! for 2D discs, DESIGN §2).

use super::Vec3;
use crate::kernel::SPATIAL_PLANE_REL_TOL;
use crate::units::Units;
use serde::Serialize;
use std::path::PathBuf;

pub use super::mesh_io::load_solid;

/// Sides of the built-in cylinder's polygon (96, as the 2D disc's default): margins within
/// `1 − cos(π/96) ≈ 5.4·10⁻⁴` of the round cylinder's.
pub const DEFAULT_CYLINDER_SIDES: usize = 96;

/// Where a solid came from.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum MeshSource {
    /// A built-in shape.
    Builtin,
    /// A Wavefront OBJ file.
    Obj {
        /// The file.
        path: PathBuf,
    },
    /// An STL file.
    Stl {
        /// The file.
        path: PathBuf,
    },
}

/// One problem found while validating a mesh (all are reported at once).
#[derive(Clone, Debug, PartialEq)]
pub enum MeshProblem {
    /// Vertices with a NaN or infinite coordinate (the first few indices, and how many).
    NonFinite {
        /// Up to eight offending vertex indices.
        first: Vec<usize>,
        /// How many vertices are affected.
        count: usize,
    },
    /// Fewer than four distinct points.
    TooFewPoints {
        /// Distinct finite points found.
        found: usize,
    },
    /// All points lie on one plane (or line): the mesh has no volume.
    NoVolume {
        /// Largest distance of a point from the best plane found, in mesh units.
        thickness: f64,
    },
    /// A built-in shape's dimension is not a positive finite number.
    BadDimension {
        /// Which dimension.
        name: &'static str,
        /// Its value.
        value: f64,
    },
}

impl std::fmt::Display for MeshProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MeshProblem::NonFinite { first, count } => {
                write!(
                    f,
                    "{count} vertices have NaN or infinite coordinates (first: {first:?})"
                )
            }
            MeshProblem::TooFewPoints { found } => {
                write!(f, "fewer than 4 distinct points (found {found})")
            }
            MeshProblem::NoVolume { thickness } => write!(
                f,
                "the mesh has no volume: all points lie on one plane (thickness {thickness:e})"
            ),
            MeshProblem::BadDimension { name, value } => {
                write!(f, "the {name} {value} is not a positive number")
            }
        }
    }
}

/// Why a mesh could not be read; every variant names the file (or the built-in).
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The file could not be opened or read.
    #[error("{path}: cannot read the file: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The file is malformed or truncated (the reader's message).
    #[error("{path}: malformed or truncated {format} file: {message}")]
    Malformed {
        /// The file.
        path: PathBuf,
        /// `OBJ` or `STL`.
        format: &'static str,
        /// The reader's message.
        message: String,
    },
    /// The mesh failed validation; every problem found is listed.
    #[error("{path}: invalid mesh: {}", join(problems))]
    Invalid {
        /// The file (or `builtin:<name>`).
        path: PathBuf,
        /// All problems found.
        problems: Vec<MeshProblem>,
    },
    /// The file's extension is neither `.obj` nor `.stl`.
    #[error("{path}: unsupported mesh type (expected .obj or .stl)")]
    Unsupported {
        /// The file.
        path: PathBuf,
    },
    /// The convex hull could not be computed although the points have volume.
    #[error("{path}: the convex hull failed: {message}")]
    Hull {
        /// The file (or `builtin:<name>`).
        path: PathBuf,
        /// parry's message.
        message: String,
    },
}

fn join(problems: &[MeshProblem]) -> String {
    let v: Vec<String> = problems.iter().map(ToString::to_string).collect();
    v.join("; ")
}

/// A validated triangle mesh: finite points spanning space (at least four, not coplanar).
#[derive(Clone, Debug, PartialEq)]
pub struct Solid {
    name: String,
    units: Units,
    source: MeshSource,
    points: Vec<Vec3>,
    triangles: Vec<[usize; 3]>,
}

impl Solid {
    /// Validates `points` (triangles with an out-of-range index are dropped by the readers
    /// before this) and returns the solid, or every problem found.
    pub fn new(
        name: &str,
        units: Units,
        source: MeshSource,
        points: Vec<Vec3>,
        triangles: Vec<[usize; 3]>,
    ) -> Result<Self, Vec<MeshProblem>> {
        let problems = validate_points(&points);
        if !problems.is_empty() {
            return Err(problems);
        }
        let triangles = triangles
            .into_iter()
            .filter(|t| t.iter().all(|&i| i < points.len()))
            .collect();
        Ok(Self {
            name: name.to_string(),
            units,
            source,
            points,
            triangles,
        })
    }

    /// The built-in box with sides `a`, `b`, `c` along x, y, z, centred at the origin.
    pub fn cuboid(a: f64, b: f64, c: f64) -> Result<Self, MeshError> {
        let bad = dims_problems(&[("side a", a), ("side b", b), ("side c", c)]);
        if !bad.is_empty() {
            return Err(builtin_error("box", bad));
        }
        let h = Vec3::new(a, b, c) / 2.0;
        let points: Vec<Vec3> = (0..8)
            .map(|k| {
                let s = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
                Vec3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z)
            })
            .collect();
        let quads = [
            [0, 2, 6, 4],
            [1, 5, 7, 3],
            [0, 4, 5, 1],
            [2, 3, 7, 6],
            [0, 1, 3, 2],
            [4, 6, 7, 5],
        ];
        let triangles = quads
            .iter()
            .flat_map(|q| [[q[0], q[3], q[2]], [q[0], q[2], q[1]]])
            .collect();
        Self::new(
            "box",
            Units::metres(),
            MeshSource::Builtin,
            points,
            triangles,
        )
        .map_err(|p| builtin_error("box", p))
    }

    /// The built-in cylinder of `radius` and `height` (axis z, centred at the origin): a prism
    /// over the regular `sides`-gon inscribed in the circle, a vertex on the +x axis.
    pub fn cylinder(radius: f64, height: f64, sides: usize) -> Result<Self, MeshError> {
        let mut bad = dims_problems(&[("radius", radius), ("height", height)]);
        if sides < 3 {
            bad.push(MeshProblem::BadDimension {
                name: "number of sides (at least 3)",
                value: sides as f64,
            });
        }
        if !bad.is_empty() {
            return Err(builtin_error("cylinder", bad));
        }
        let mut points = Vec::with_capacity(2 * sides);
        for z in [-height / 2.0, height / 2.0] {
            for k in 0..sides {
                let a = std::f64::consts::TAU * k as f64 / sides as f64;
                points.push(Vec3::new(radius * a.cos(), radius * a.sin(), z));
            }
        }
        let mut triangles = Vec::new();
        for k in 0..sides {
            let k1 = (k + 1) % sides;
            triangles.push([k, k1, sides + k1]);
            triangles.push([k, sides + k1, sides + k]);
        }
        for k in 1..sides - 1 {
            triangles.push([0, k + 1, k]);
            triangles.push([sides, sides + k, sides + k + 1]);
        }
        Self::new(
            "cylinder",
            Units::metres(),
            MeshSource::Builtin,
            points,
            triangles,
        )
        .map_err(|p| builtin_error("cylinder", p))
    }

    /// A built-in by name: `box` (the paper's Table 2 rectangle made a 0.1 × 0.1 × 0.05 m box)
    /// or `cylinder` (radius 0.05 m, height 0.05 m: the paper's Table 2 cylinder and Fig. 5).
    pub fn builtin(name: &str) -> Option<Self> {
        match name {
            "box" => Self::cuboid(0.1, 0.1, 0.05).ok(),
            "cylinder" => Self::cylinder(0.05, 0.05, DEFAULT_CYLINDER_SIDES).ok(),
            _ => None,
        }
    }

    /// The solid's name (the file stem or the built-in's name).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Length units of the coordinates.
    pub fn units(&self) -> &Units {
        &self.units
    }

    /// Where it came from.
    pub fn source(&self) -> &MeshSource {
        &self.source
    }

    /// The mesh vertices.
    pub fn points(&self) -> &[Vec3] {
        &self.points
    }

    /// The mesh triangles (indices into [`Solid::points`]).
    pub fn triangles(&self) -> &[[usize; 3]] {
        &self.triangles
    }

    /// A path-like label for errors: the file, or `builtin:<name>`.
    pub fn label(&self) -> PathBuf {
        match &self.source {
            MeshSource::Obj { path } | MeshSource::Stl { path } => path.clone(),
            MeshSource::Builtin => PathBuf::from(format!("builtin:{}", self.name)),
        }
    }

    /// The same solid with every point mapped by `f` (rigid motions and scalings in tests).
    pub fn mapped(&self, f: impl Fn(Vec3) -> Vec3) -> Result<Self, Vec<MeshProblem>> {
        let points = self.points.iter().map(|&p| f(p)).collect();
        Self::new(
            &self.name,
            self.units.clone(),
            self.source.clone(),
            points,
            self.triangles.clone(),
        )
    }
}

fn dims_problems(dims: &[(&'static str, f64)]) -> Vec<MeshProblem> {
    dims.iter()
        .filter(|(_, v)| !(v.is_finite() && *v > 0.0))
        .map(|&(name, value)| MeshProblem::BadDimension { name, value })
        .collect()
}

fn builtin_error(name: &str, problems: Vec<MeshProblem>) -> MeshError {
    MeshError::Invalid {
        path: PathBuf::from(format!("builtin:{name}")),
        problems,
    }
}

/// Every problem of a point set: non-finite coordinates, too few points, no volume.
fn validate_points(points: &[Vec3]) -> Vec<MeshProblem> {
    let bad: Vec<usize> = (0..points.len())
        .filter(|&i| !points[i].iter().all(|c| c.is_finite()))
        .collect();
    let mut problems = Vec::new();
    if !bad.is_empty() {
        problems.push(MeshProblem::NonFinite {
            first: bad.iter().copied().take(8).collect(),
            count: bad.len(),
        });
    }
    let finite: Vec<Vec3> = points
        .iter()
        .copied()
        .filter(|p| p.iter().all(|c| c.is_finite()))
        .collect();
    let mut keys: Vec<[u64; 3]> = finite.iter().map(|p| p.map(f64::to_bits).into()).collect();
    keys.sort_unstable();
    keys.dedup();
    if keys.len() < 4 {
        problems.push(MeshProblem::TooFewPoints { found: keys.len() });
    } else if let Some(thickness) = flatness(&finite) {
        problems.push(MeshProblem::NoVolume { thickness });
    }
    problems
}

/// `Some(thickness)` when the points lie within `SPATIAL_PLANE_REL_TOL · diameter` of a plane
/// through three of them chosen far apart (extreme-point construction, as quickhull starts).
fn flatness(points: &[Vec3]) -> Option<f64> {
    let far = |from: &dyn Fn(&Vec3) -> f64| {
        points
            .iter()
            .copied()
            .max_by(|a, b| from(a).total_cmp(&from(b)))
    };
    let a = points.first().copied()?;
    let b = far(&|p| (p - a).norm())?;
    let c = far(&|p| (p - a).cross(&(b - a)).norm())?;
    let diameter = (b - a).norm();
    let n = (b - a).cross(&(c - a));
    let thickness = if n.norm() <= SPATIAL_PLANE_REL_TOL * diameter * diameter {
        0.0
    } else {
        let n = n.normalize();
        points
            .iter()
            .map(|p| n.dot(&(p - a)).abs())
            .fold(0.0, f64::max)
    };
    (thickness <= SPATIAL_PLANE_REL_TOL * diameter.max(f64::MIN_POSITIVE)).then_some(thickness)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtins_are_valid_and_centred() {
        let b = Solid::builtin("box").unwrap();
        assert_eq!(b.points().len(), 8);
        assert_eq!(b.triangles().len(), 12);
        let c = Solid::builtin("cylinder").unwrap();
        assert_eq!(c.points().len(), 2 * DEFAULT_CYLINDER_SIDES);
        let centroid: Vec3 = c.points().iter().sum::<Vec3>() / c.points().len() as f64;
        assert!(centroid.norm() < 1e-15);
        assert!(Solid::builtin("sphere").is_none());
    }

    #[test]
    fn bad_points_list_every_problem() {
        let nan = Vec3::new(f64::NAN, 0.0, 0.0);
        let flat: Vec<Vec3> = (0..6)
            .map(|k| Vec3::new(k as f64, (k * k) as f64, 0.0))
            .chain([nan])
            .collect();
        let p = Solid::new("t", Units::metres(), MeshSource::Builtin, flat, vec![]).unwrap_err();
        assert_eq!(p.len(), 2, "{p:?}");
        assert!(matches!(p[0], MeshProblem::NonFinite { count: 1, .. }));
        assert!(matches!(p[1], MeshProblem::NoVolume { .. }));
        let three = vec![Vec3::zeros(), Vec3::x(), Vec3::y(), Vec3::y()];
        let p = Solid::new("t", Units::metres(), MeshSource::Builtin, three, vec![]).unwrap_err();
        assert_eq!(p, vec![MeshProblem::TooFewPoints { found: 3 }]);
        assert!(Solid::cuboid(1.0, -1.0, f64::NAN).is_err());
        assert!(Solid::cylinder(1.0, 1.0, 2).is_err());
    }
}
