//! The serialisable report of a 3D plan ([`super::etplanning::plan_spatial`]), the future
//! `caging.plan3d/1`: every number a reader needs to recompute the margins from the JSON and
//! the mesh (hull planes, pivots, the faces' deepest points and depths).

use super::etplanning::SpatialParams;
use super::margin::{EdgeDepth, FaceDepth};
use super::mesh::MeshSource;
use super::pivots::Pivot3;
use super::polytope::Facet;
use super::search::SpatialSolver;
use super::Vec3;
use crate::etplanning::NoCageReason;
use serde::Serialize;

/// One finger count tried.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Attempt3 {
    /// Finger count `n`.
    pub fingers: usize,
    /// The solver used.
    pub solver: SpatialSolver,
    /// `gmax_n` (none when no set is certified).
    pub global_max: Option<f64>,
    /// A set attaining it.
    pub best_set: Option<Vec<usize>>,
    /// `τ_n`.
    pub tau: Option<f64>,
    /// `τ_abs`.
    pub tau_abs: Option<f64>,
    /// Whether the plan uses `n` fingers.
    pub accepted: bool,
    /// Wall time, milliseconds.
    pub millis: f64,
}

/// A finger of the plan.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Finger3 {
    /// Pivot index.
    pub pivot: usize,
    /// Finger centre.
    pub position: Vec3,
    /// Contact point on the object.
    pub contact: Vec3,
    /// Outward normal at the contact.
    pub normal: Vec3,
}

/// The chosen set and its certificate.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpatialResult {
    /// The fingers (pivot order).
    pub fingers: Vec<Finger3>,
    /// Certified margin `b`.
    pub margin: f64,
    /// The paper's pairwise margin `b_pair`.
    pub margin_pair: Option<f64>,
    /// Scatter.
    pub scatter: f64,
    /// `τ` of the accepted attempt.
    pub tau: f64,
    /// Faces of the triangulated finger hull (`fingers` index [`SpatialResult::fingers`]).
    pub faces: Vec<FaceDepth>,
    /// Edges of the triangulated finger hull.
    pub edges: Vec<EdgeDepth>,
    /// Winding number of the certificate surface.
    pub winding: Option<i32>,
}

/// What the object is and how it was planned on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ObjectInfo {
    /// Name.
    pub name: String,
    /// Units of every length.
    pub units: String,
    /// Where it came from.
    pub source: MeshSource,
    /// Whether the mesh is convex (every vertex on its hull's boundary).
    pub convex: bool,
    /// Mesh volume / hull volume (closed meshes only).
    pub solidity: Option<f64>,
    /// Whether the plan is on the hull of a non-convex mesh.
    pub planned_on_hull: bool,
}

/// The planning body: `A ⊕ B(r)` with `A` given by its hull.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HullInfo {
    /// Hull vertices.
    pub vertices: Vec<Vec3>,
    /// Hull triangles, outward.
    pub faces: Vec<[usize; 3]>,
    /// Facet planes `n · y ≤ h` (the margins' H-representation).
    pub planes: Vec<Facet>,
    /// Finger radius `r` the body is grown by.
    pub finger_radius: f64,
    /// Deepest point and inradius of `A`.
    pub centre: Vec3,
    /// Inradius of `A`.
    pub inradius: f64,
    /// `π w̄`, the τ rule's length scale.
    pub surface_scale: f64,
}

/// Wall times, milliseconds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Timing3 {
    /// Hull, pivots and difference body.
    pub prepare: f64,
    /// Algorithm 1.
    pub search: f64,
    /// Everything.
    pub total: f64,
}

/// A whole 3D plan, serialisable (the future `caging.plan3d/1`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpatialPlan {
    /// The object.
    pub object: ObjectInfo,
    /// The parameters used.
    pub params: SpatialParams,
    /// The planning body.
    pub hull: HullInfo,
    /// The pivots (`result.fingers[].pivot` indexes them).
    pub pivots: Vec<Pivot3>,
    /// Algorithm 1's attempts.
    pub attempts: Vec<Attempt3>,
    /// The plan, or `None`.
    pub result: Option<SpatialResult>,
    /// Why there is no plan.
    pub no_cage: Option<NoCageReason>,
    /// Wall times.
    pub timing_ms: Timing3,
}
