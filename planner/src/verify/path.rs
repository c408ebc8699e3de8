//! The escape path through a chain of lower cells (DESIGN §6.2, step 4), and its parry check.
//!
//! 1. Walk the chain from the start: where the current point already lies in the next cell,
//!    rotate there; otherwise translate inside the current cell to the chain's rotation point
//!    (a point of the overlap of the two cells) and rotate there. Every pose of a lower cell is
//!    free for its slice's whole interval, so each rotation by `Δθ` is free.
//! 2. In the outside cell, translate to a corner of the problem box, where the object is clear
//!    of the convex hull of the finger discs by construction.
//! 3. A translation inside a cell is a straight segment when it crosses no boundary edge, else
//!    the midpoints of the shared edges of a constrained Delaunay triangulation of the cell
//!    (`spade`), found by a flood that never crosses a cell boundary.
//! 4. Every pose of the path is checked with parry at a point displacement `|Δt| + ρ|Δθ|` of at
//!    most the check step; a failure is a bug and is returned as an error, never as a path.

use super::graph::{Graph, Node, Setup};
use super::slices::{Location, Ring, Slice};
use super::{Pose, TrueObject, VerifyError};
use crate::kernel::{segments_intersect, Vec2, CONTACT_REL_TOL};
use spade::{ConstrainedDelaunayTriangulation, Point2, PositionInTriangulation, Triangulation};
use std::collections::{HashMap, VecDeque};
use std::f64::consts::TAU;
use std::sync::atomic::AtomicBool;

/// Where a translation inside a cell must end.
enum Target<'a> {
    /// At this grid-space point.
    Point([f64; 2]),
    /// At any of these box corners (grid space), the first four vertices of the triangulation.
    Corners(&'a [[f64; 2]; 4]),
}

/// The escape path of the chain ending at `nodes[goal]` (an outside cell), as poses.
pub(crate) fn escape_path(
    graph: &mut Graph,
    nodes: &[Node],
    goal: usize,
    start: Pose,
    setup: &Setup,
    cancel: Option<&AtomicBool>,
) -> Result<Vec<Pose>, VerifyError> {
    let mut chain = vec![goal];
    while let Some((p, _, _)) = nodes[*chain.last().unwrap_or(&0)].parent {
        chain.push(p);
    }
    chain.reverse();
    let m = graph.m();
    let step = TAU / m as f64;
    let grid = &setup.grid;
    let to_pose = |q: [f64; 2], theta: f64| {
        let t = grid.to_world(q);
        Pose::new(t.x, t.y, theta)
    };
    let mut poses = vec![start];
    let mut cur = setup.start;
    let mut theta = start.theta;
    for w in chain.windows(2) {
        let (from, to) = (&nodes[w[0]], &nodes[w[1]]);
        let Some((_, via, turn)) = to.parent else {
            continue;
        };
        if graph.slice(to.k, grid, cancel)?.locate(cur) != to.cell {
            let slice = graph.slice(from.k, grid, cancel)?;
            for q in cell_path(slice, from.cell, cur, Target::Point(via), setup)
                .ok_or(VerifyError::PathNotFound { slice: from.k })?
            {
                poses.push(to_pose(q, theta));
            }
            cur = via;
        }
        theta += f64::from(turn) * step;
        poses.push(to_pose(cur, theta));
    }
    let last = &nodes[goal];
    let slice = graph.slice(last.k, grid, cancel)?;
    for q in cell_path(
        slice,
        Location::Outside,
        cur,
        Target::Corners(&setup.corners),
        setup,
    )
    .ok_or(VerifyError::PathNotFound { slice: last.k })?
    {
        poses.push(to_pose(q, theta));
    }
    Ok(poses)
}

/// The boundary rings of a cell (the outside cell: every shape's outer contour).
fn rings_of(slice: &Slice, cell: Location) -> Vec<&Ring> {
    match cell {
        Location::Cell(i) => slice.cell_rings(i),
        _ => slice.outer_rings(),
    }
}

/// Whether the segment `a b` (grid space) crosses or touches no edge of `rings`.
fn segment_clear(rings: &[&Ring], a: [f64; 2], b: [f64; 2]) -> bool {
    let (a, b) = (Vec2::new(a[0], a[1]), Vec2::new(b[0], b[1]));
    rings.iter().all(|ring| {
        let n = ring.len();
        (0..n).all(|i| {
            let (p, q) = (ring[i], ring[(i + 1) % n]);
            let p = Vec2::new(f64::from(p.x), f64::from(p.y));
            let q = Vec2::new(f64::from(q.x), f64::from(q.y));
            !segments_intersect(a, b, p, q)
        })
    })
}

/// Points (after `a`) of a translation from `a` to the target inside `cell` of `slice`.
fn cell_path(
    slice: &Slice,
    cell: Location,
    a: [f64; 2],
    target: Target<'_>,
    setup: &Setup,
) -> Option<Vec<[f64; 2]>> {
    let rings = rings_of(slice, cell);
    let ends: Vec<[f64; 2]> = match &target {
        Target::Point(b) => vec![*b],
        Target::Corners(c) => c.to_vec(),
    };
    if let Some(b) = ends.iter().find(|&&b| segment_clear(&rings, a, b)) {
        return Some(vec![*b]);
    }
    let corners = match target {
        Target::Corners(_) => Some(&setup.corners),
        Target::Point(_) => None,
    };
    let pts = triangulated_path(&rings, corners, a, &ends)?;
    Some(shortcut(&rings, a, pts))
}

/// Drops waypoints the straight segment from an earlier one can skip (greedy, farthest first).
fn shortcut(rings: &[&Ring], a: [f64; 2], pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    let all: Vec<[f64; 2]> = std::iter::once(a).chain(pts).collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i + 1 < all.len() {
        let j = (i + 2..all.len())
            .rev()
            .find(|&j| segment_clear(rings, all[i], all[j]))
            .unwrap_or(i + 1);
        out.push(all[j]);
        i = j;
    }
    out
}

type Cdt = ConstrainedDelaunayTriangulation<Point2<f64>>;

/// The triangulation of the rings (and the box corners first, for the outside cell).
fn triangulate(rings: &[&Ring], corners: Option<&[[f64; 2]; 4]>) -> Option<Cdt> {
    let mut vertices: Vec<Point2<f64>> = Vec::new();
    let mut edges = Vec::new();
    if let Some(c) = corners {
        vertices.extend(c.iter().map(|p| Point2::new(p[0], p[1])));
    }
    for ring in rings {
        let base = vertices.len();
        let n = ring.len();
        vertices.extend(
            ring.iter()
                .map(|p| Point2::new(f64::from(p.x), f64::from(p.y))),
        );
        edges.extend((0..n).map(|i| [base + i, base + (i + 1) % n]));
    }
    Cdt::try_bulk_load_cdt(vertices, edges, |_| {}).ok()
}

/// The inner face holding `p`, if any.
fn face_at(cdt: &Cdt, p: [f64; 2]) -> Option<FixedFace> {
    match cdt.locate(Point2::new(p[0], p[1])) {
        PositionInTriangulation::OnFace(f) => Some(f),
        PositionInTriangulation::OnEdge(e) => {
            let e = cdt.directed_edge(e);
            e.face()
                .as_inner()
                .or(e.rev().face().as_inner())
                .map(|f| f.fix())
        }
        PositionInTriangulation::OnVertex(v) => cdt
            .vertex(v)
            .out_edges()
            .find_map(|e| e.face().as_inner())
            .map(|f| f.fix()),
        _ => None,
    }
}

type FixedFace = spade::handles::FixedFaceHandle<spade::handles::InnerTag>;

/// Flood from `a`'s face across unconstrained edges to a face holding an end (or, with
/// corners, touching one); the path is the shared edges' midpoints, then that end.
fn triangulated_path(
    rings: &[&Ring],
    corners: Option<&[[f64; 2]; 4]>,
    a: [f64; 2],
    ends: &[[f64; 2]],
) -> Option<Vec<[f64; 2]>> {
    let cdt = triangulate(rings, corners)?;
    let start = face_at(&cdt, a)?;
    let goals: Vec<(FixedFace, [f64; 2])> = ends
        .iter()
        .filter_map(|&b| face_at(&cdt, b).map(|f| (f, b)))
        .collect();
    let end_in = |f: FixedFace| -> Option<[f64; 2]> {
        if corners.is_some() {
            let face = cdt.face(f);
            return face
                .vertices()
                .iter()
                .find(|v| v.fix().index() < 4)
                .map(|v| [v.position().x, v.position().y]);
        }
        goals.iter().find(|(g, _)| *g == f).map(|(_, b)| *b)
    };
    let mut parent: HashMap<FixedFace, Option<(FixedFace, [f64; 2])>> = HashMap::new();
    parent.insert(start, None);
    let mut queue = VecDeque::from([start]);
    while let Some(f) = queue.pop_front() {
        if let Some(end) = end_in(f) {
            let mut pts = vec![end];
            let mut g = f;
            while let Some(&Some((p, mid))) = parent.get(&g) {
                pts.push(mid);
                g = p;
            }
            pts.reverse();
            return Some(pts);
        }
        for e in cdt.face(f).adjacent_edges() {
            if cdt.is_constraint_edge(e.as_undirected().fix()) {
                continue;
            }
            let Some(nf) = e.rev().face().as_inner() else {
                continue;
            };
            let nf = nf.fix();
            if let std::collections::hash_map::Entry::Vacant(slot) = parent.entry(nf) {
                let [p, q] = e.positions();
                slot.insert(Some((f, [(p.x + q.x) * 0.5, (p.y + q.y) * 0.5])));
                queue.push_back(nf);
            }
        }
    }
    None
}

/// Checks every pose of `path` free (parry, object polygon against the finger discs), sampled
/// at a point displacement `|Δt| + ρ|Δθ|` of at most `step`.
pub(crate) fn check_path(
    object: &TrueObject,
    fingers: &[Vec2],
    r: f64,
    path: &[Pose],
    step: f64,
    rho: f64,
) -> Result<(), VerifyError> {
    let tol = CONTACT_REL_TOL * rho;
    let check = |pose: Pose| match object.overlapping_finger(pose, fingers, r, tol) {
        Some(finger) => Err(VerifyError::PathCheckFailed { pose, finger }),
        None => Ok(()),
    };
    if let Some(&p) = path.first() {
        check(p)?;
    }
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b.t() - a.t()).norm() + rho * (b.theta - a.theta).abs();
        let n = (len / step).ceil().max(1.0) as usize;
        for i in 1..=n {
            let s = i as f64 / n as f64;
            let t = a.t() + (b.t() - a.t()) * s;
            check(Pose::new(t.x, t.y, a.theta + (b.theta - a.theta) * s))?;
        }
    }
    Ok(())
}
