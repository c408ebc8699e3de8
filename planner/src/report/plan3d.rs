//! The `caging.plan3d/1` JSON of a 3D plan (issue 12; DESIGN §9, §11) as serde types, and the
//! text table `caging plan … --dim 3` prints. [`plan3d_json`] builds it from a
//! [`SpatialPlan`]; the same types read it back, so the schema is written down once.
//!
//! Self-consistency: every margin lives in the planning body `A ⊕ B(r)`, `A` given by `hull`
//! (its vertices, outward triangles and facet planes `normal · y ≤ offset`) and `r` by
//! `hull.finger_radius`. Finger `l`'s C-obstacle is `O_l = p_l − A ⊕ B(r)`; a face
//! `{fingers: [i, j, k], depth, point}` of the result says that `point` lies at least `depth`
//! deep in `O_i`, `O_j` and `O_k` (with `i, j, k` indexing `result.fingers`); `margin` (the
//! certified `b`) is the least face depth, `margin_pair` (`b_pair`) the least pair slack
//! `e(i, j)` over the faces' edges, the depth of `p_j − p_i` in `A ⊕ (−A) ⊕ B(2r)`.

use crate::spatial::etplanning::{Attempt3, SpatialPlan, SpatialResult};
use crate::spatial::mesh::MeshSource;
use crate::spatial::Vec3;
use crate::tau::TauRule;
use serde::{Deserialize, Serialize};

/// JSON schema name of [`plan3d_json`].
pub const PLAN3D_SCHEMA: &str = "caging.plan3d/1";

/// A point or vector as `[x, y, z]`.
pub type Xyz = [f64; 3];

fn xyz(v: Vec3) -> Xyz {
    [v.x, v.y, v.z]
}

/// The whole `caging.plan3d/1` object.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan3dJson {
    /// Always [`PLAN3D_SCHEMA`].
    pub schema: String,
    /// The object planned.
    pub shape: Shape3dJson,
    /// The parameters used.
    pub params: Params3dJson,
    /// The object's convex hull `A` (the planning body is `A ⊕ B(finger_radius)`).
    pub hull: Hull3dJson,
    /// The pivots (`result.fingers[].pivot` indexes them).
    pub pivots: Vec<Pivot3Json>,
    /// Algorithm 1's attempts.
    pub attempts: Vec<Attempt3Json>,
    /// The plan, or `null` when no cage was found.
    pub result: Option<Result3dJson>,
    /// Why there is no cage (absent when there is one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub no_cage: Option<String>,
    /// Wall times in milliseconds.
    pub timing_ms: Timing3dJson,
}

/// `shape`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Shape3dJson {
    /// Name (file stem or built-in).
    pub name: String,
    /// Length unit.
    pub units: String,
    /// The file read (`null` for a built-in).
    pub file: Option<String>,
    /// Whether the mesh is convex.
    pub convex: bool,
    /// Whether the plan is on the hull of a non-convex mesh.
    pub planned_on_hull: bool,
    /// Mesh volume / hull volume (closed meshes only).
    pub solidity: Option<f64>,
}

/// `params`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Params3dJson {
    /// Pivot count `N`.
    pub pivots: usize,
    /// First finger count tried.
    pub min_fingers: usize,
    /// Last finger count tried.
    pub max_fingers: usize,
    /// The solver asked for (each attempt names the one that ran).
    pub solver: String,
    /// Seed.
    pub seed: u64,
    /// Finger sphere radius `r`.
    pub finger_radius: f64,
    /// The τ rule.
    pub tau_rule: TauRule,
}

/// A facet plane `normal · y ≤ offset` of `A`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plane3dJson {
    /// Outward unit normal.
    pub normal: Xyz,
    /// Offset.
    pub offset: f64,
}

/// `hull`: the convex polytope `A`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Hull3dJson {
    /// Vertices.
    pub vertices: Vec<Xyz>,
    /// Triangles (vertex indices), counter-clockwise seen from outside.
    pub faces: Vec<[usize; 3]>,
    /// Facet planes (coplanar triangles merged).
    pub planes: Vec<Plane3dJson>,
    /// The finger radius `r` the planning body adds.
    pub finger_radius: f64,
}

/// One pivot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pivot3Json {
    /// Finger centre at contact (on `∂(A ⊕ B(r))`).
    pub position: Xyz,
    /// Outward unit normal.
    pub normal: Xyz,
    /// Contact point on `∂A`.
    pub contact: Xyz,
}

/// One attempt of Algorithm 1.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Attempt3Json {
    /// Finger count.
    pub fingers: usize,
    /// The solver that ran.
    pub solver: String,
    /// `gmax_n` (`null` when no set is certified).
    pub global_max: Option<f64>,
    /// A set attaining it.
    pub best_set: Option<Vec<usize>>,
    /// `τ_n`.
    pub tau: Option<f64>,
    /// The absolute part of `τ_n`.
    pub tau_abs: Option<f64>,
    /// Whether the plan uses this finger count.
    pub accepted: bool,
    /// Wall time, ms.
    pub ms: f64,
}

/// One planned finger.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Finger3Json {
    /// Index into `pivots`.
    pub pivot: usize,
    /// Finger centre `p_l`.
    pub position: Xyz,
    /// Contact point on `∂A`.
    pub contact: Xyz,
    /// Outward normal.
    pub normal: Xyz,
}

/// One face of the triangulated finger hull.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Face3Json {
    /// Fingers (indices into `result.fingers`), counter-clockwise from outside.
    pub fingers: [usize; 3],
    /// Triple depth `t(i, j, k)`.
    pub depth: f64,
    /// The three obstacles' deepest common point (a translation of the object).
    pub point: Xyz,
}

/// One edge of the triangulated finger hull.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Edge3Json {
    /// Fingers (indices into `result.fingers`), `i < j`.
    pub fingers: [usize; 2],
    /// Pair slack `e(i, j)`.
    pub slack: f64,
    /// Depth of the two obstacles' deepest common point.
    pub depth: f64,
    /// That point.
    pub point: Xyz,
}

/// `result`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Result3dJson {
    /// The fingers, by pivot index.
    pub fingers: Vec<Finger3Json>,
    /// The certified margin `b` (least face depth).
    pub margin: f64,
    /// The paper's pairwise margin `b_pair` (least edge slack; not a proof in 3D).
    pub margin_pair: Option<f64>,
    /// Scatter: total length of the finger hull's edges.
    pub scatter: f64,
    /// `τ` of the accepted attempt.
    pub tau: f64,
    /// Faces of the triangulated finger hull.
    pub faces: Vec<Face3Json>,
    /// Edges of the triangulated finger hull.
    pub edges: Vec<Edge3Json>,
    /// Winding number of the certificate surface around the origin.
    pub winding: Option<i32>,
}

/// `timing_ms`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Timing3dJson {
    /// Hull, pivots and difference body.
    pub prepare: f64,
    /// Algorithm 1 with its searches.
    pub search: f64,
    /// Everything.
    pub total: f64,
}

fn attempt(a: &Attempt3) -> Attempt3Json {
    Attempt3Json {
        fingers: a.fingers,
        solver: a.solver.name().into(),
        global_max: a.global_max,
        best_set: a.best_set.clone(),
        tau: a.tau,
        tau_abs: a.tau_abs,
        accepted: a.accepted,
        ms: a.millis,
    }
}

fn result(r: &SpatialResult) -> Result3dJson {
    Result3dJson {
        fingers: r
            .fingers
            .iter()
            .map(|f| Finger3Json {
                pivot: f.pivot,
                position: xyz(f.position),
                contact: xyz(f.contact),
                normal: xyz(f.normal),
            })
            .collect(),
        margin: r.margin,
        margin_pair: r.margin_pair,
        scatter: r.scatter,
        tau: r.tau,
        faces: r
            .faces
            .iter()
            .map(|f| Face3Json {
                fingers: f.fingers,
                depth: f.depth,
                point: xyz(f.point),
            })
            .collect(),
        edges: r
            .edges
            .iter()
            .map(|e| Edge3Json {
                fingers: e.fingers,
                slack: e.slack,
                depth: e.depth,
                point: xyz(e.point),
            })
            .collect(),
        winding: r.winding,
    }
}

/// The file a solid was read from, if any.
pub fn source_file(source: &MeshSource) -> Option<String> {
    match source {
        MeshSource::Builtin => None,
        MeshSource::Obj { path } | MeshSource::Stl { path } => Some(path.display().to_string()),
    }
}

/// The `caging.plan3d/1` object of a plan.
pub fn plan3d_json(plan: &SpatialPlan) -> Plan3dJson {
    let p = &plan.params;
    Plan3dJson {
        schema: PLAN3D_SCHEMA.into(),
        shape: Shape3dJson {
            name: plan.object.name.clone(),
            units: plan.object.units.clone(),
            file: source_file(&plan.object.source),
            convex: plan.object.convex,
            planned_on_hull: plan.object.planned_on_hull,
            solidity: plan.object.solidity,
        },
        params: Params3dJson {
            pivots: p.pivots.count,
            min_fingers: p.min_fingers,
            max_fingers: p.max_fingers,
            solver: p.solver.name().into(),
            seed: p.seed,
            finger_radius: p.finger_radius,
            tau_rule: p.tau.clone(),
        },
        hull: Hull3dJson {
            vertices: plan.hull.vertices.iter().copied().map(xyz).collect(),
            faces: plan.hull.faces.clone(),
            planes: plan
                .hull
                .planes
                .iter()
                .map(|f| Plane3dJson {
                    normal: xyz(f.normal),
                    offset: f.offset,
                })
                .collect(),
            finger_radius: plan.hull.finger_radius,
        },
        pivots: plan
            .pivots
            .iter()
            .map(|q| Pivot3Json {
                position: xyz(q.position),
                normal: xyz(q.normal),
                contact: xyz(q.contact),
            })
            .collect(),
        attempts: plan.attempts.iter().map(attempt).collect(),
        result: plan.result.as_ref().map(result),
        no_cage: plan.no_cage.as_ref().map(ToString::to_string),
        timing_ms: Timing3dJson {
            prepare: plan.timing_ms.prepare,
            search: plan.timing_ms.search,
            total: plan.timing_ms.total,
        },
    }
}

/// The human-readable table `caging plan … --dim 3` prints.
pub fn plan3d_table(plan: &SpatialPlan) -> String {
    let u = &plan.object.units;
    let o = &plan.object;
    let kind = if o.convex {
        "convex".to_string()
    } else {
        match o.solidity {
            Some(s) => format!("not convex (solidity {s:.3}): planned on its convex hull"),
            None => "not convex: planned on its convex hull".to_string(),
        }
    };
    let from = source_file(&o.source).unwrap_or_else(|| "built-in".into());
    let mut s = format!("object     {} ({from}, {kind}, units {u})\n", o.name);
    s.push_str(&format!(
        "hull       {} vertices, {} facets, inradius {:.6} {u}\n",
        plan.hull.vertices.len(),
        plan.hull.planes.len(),
        plan.hull.inradius
    ));
    s.push_str(&format!(
        "pivots     {}, solver {}, finger radius {}\n\n",
        plan.pivots.len(),
        plan.params.solver.name(),
        plan.params.finger_radius
    ));
    s.push_str(&format!(
        "{:>8} {:>11} {:>14} {:>14} {:>9} {:>10}\n",
        "fingers", "solver", "gmax", "tau", "accepted", "ms"
    ));
    for a in &plan.attempts {
        s.push_str(&format!(
            "{:>8} {:>11} {:>14} {:>14} {:>9} {:>10.3}\n",
            a.fingers,
            a.solver.name(),
            a.global_max.map_or("none".into(), |g| format!("{g:.6}")),
            a.tau.map_or("-".into(), |t| format!("{t:.6}")),
            if a.accepted { "yes" } else { "no" },
            a.millis
        ));
    }
    match (&plan.result, &plan.no_cage) {
        (Some(r), _) => s.push_str(&result_table(r, u)),
        (None, Some(reason)) => s.push_str(&format!("\nno cage: {reason}\n")),
        (None, None) => s.push_str("\nno cage\n"),
    }
    s.push_str(&format!("time       {:.3} ms\n", plan.timing_ms.total));
    s
}

fn result_table(r: &SpatialResult, u: &str) -> String {
    let mut s = format!(
        "\n{:>6} {:>6} {:>11} {:>11} {:>11} {:>8} {:>8} {:>8}\n",
        "finger", "pivot", "x", "y", "z", "nx", "ny", "nz"
    );
    for (k, f) in r.fingers.iter().enumerate() {
        let (p, n) = (f.position, f.normal);
        s.push_str(&format!(
            "{k:>6} {:>6} {:>11.6} {:>11.6} {:>11.6} {:>8.4} {:>8.4} {:>8.4}\n",
            f.pivot, p.x, p.y, p.z, n.x, n.y, n.z
        ));
    }
    let pair = r.margin_pair.map_or("-".into(), |b| format!("{b:.6} {u}"));
    let winding = r.winding.map_or("-".into(), |w| w.to_string());
    s.push_str(&format!(
        "\nmargin b   {:.6} {u} (certified: {} faces, winding {winding}; τ {:.6})\n",
        r.margin,
        r.faces.len(),
        r.tau
    ));
    s.push_str(&format!(
        "b_pair     {pair} (the paper's pairwise margin)\n"
    ));
    s.push_str(&format!("scatter    {:.6} {u}\n", r.scatter));
    s
}
