//! The two-sided slice graph and its search (DESIGN §6.2, step 3).
//!
//! 1. Check the start: a finger overlapping the object there is `Collides`.
//! 2. Upper graph (obstacles from `A ⊕ B(r − δ)`, inscribed arcs): breadth-first from the start's
//!    cell in slice 0, joining cell `X` of slice `k` to the cells of slices `k ± 1` that hold a
//!    piece of `X ∖ U_{k±1}`. Slices are built only when the search reaches them, and the search
//!    stops at the first outside cell. None reached: **caged**.
//! 3. Lower graph (obstacles from `A ⊕ B(r + δ)`, circumscribed arcs), the same search, run only
//!    when the upper one reached outside. An outside cell reached: **escapes**, with the chain of
//!    cells and a rotation point in each overlap (made into a path by [`super::path`]). A start
//!    inside a lower obstacle (within `δ` of a finger, e.g. touching it) first moves by one short
//!    translation, checked free with parry, to a nearby pose in a lower cell
//!    ([`lower_search`]); the path then begins with that translation.
//! 4. Otherwise double `M` (while `≤ max_slices`) and repeat; finally **undecided**.
//!
//! Both sides carry a slack of [`VERIFY_SNAP_UNITS`] grid units so that rounding onto the grid
//! never makes either side unsound.

use super::object::Contours;
use super::slices::{Engine, Grid, Location, Slice};
use super::VerifyError;
use super::{
    check_input, path, Decided, Decision, Pose, SearchStats, Side, Verdict, Verification, Verifier,
};
use crate::kernel::{Vec2, CONTACT_REL_TOL, VERIFY_SNAP_UNITS};
use std::collections::{HashMap, VecDeque};
use std::f64::consts::{PI, TAU};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// A node of a slice graph: a cell of one slice, reached from its parent by a rotation at `via`.
#[derive(Clone, Debug)]
pub(crate) struct Node {
    /// Slice index `k ∈ 0..M`.
    pub(crate) k: usize,
    /// The cell (never [`Location::Obstacle`]).
    pub(crate) cell: Location,
    /// The node it was reached from, the rotation point (grid space) and the turn (±1 slice).
    pub(crate) parent: Option<(usize, [f64; 2], i32)>,
}

/// How a search ended.
#[derive(Clone, Debug)]
pub(crate) enum Outcome {
    /// The start lies inside an obstacle of this graph.
    NoStart,
    /// An outside cell was reached: `nodes[goal]`, with parents back to the start.
    Reached {
        /// Every node created.
        nodes: Vec<Node>,
        /// The outside node.
        goal: usize,
    },
    /// The start's component has `cells` cells, none outside.
    Exhausted {
        /// Cells in the component.
        cells: usize,
    },
}

/// One side's slice graph at one `M`, its slices built lazily.
pub(crate) struct Graph {
    side: Side,
    m: usize,
    theta0: f64,
    q: Arc<Contours>,
    rel: Vec<Vec2>,
    slices: Vec<Option<Slice>>,
    engine: Engine,
    /// Slices built so far.
    pub(crate) built: usize,
    /// Most slices this graph may build ([`VerifyError::SliceBudget`] beyond).
    allowance: usize,
}

impl Graph {
    pub(crate) fn new(side: Side, m: usize, theta0: f64, q: Arc<Contours>, rel: Vec<Vec2>) -> Self {
        Self {
            side,
            m,
            theta0,
            q,
            rel,
            slices: vec![None; m],
            engine: Engine::new(),
            built: 0,
            allowance: usize::MAX,
        }
    }

    /// The graph, allowed to build at most `allowance` slices.
    fn with_allowance(mut self, allowance: usize) -> Self {
        self.allowance = allowance;
        self
    }

    /// `M`.
    pub(crate) fn m(&self) -> usize {
        self.m
    }

    /// `θ_k`.
    pub(crate) fn theta(&self, k: usize) -> f64 {
        self.theta0 + TAU * k as f64 / self.m as f64
    }

    /// Slice `k`, built on first use (polling `cancel`).
    pub(crate) fn slice(
        &mut self,
        k: usize,
        grid: &Grid,
        cancel: Option<&AtomicBool>,
    ) -> Result<&Slice, VerifyError> {
        if self.slices[k].is_none() {
            if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                return Err(VerifyError::Cancelled);
            }
            if self.built >= self.allowance {
                return Err(VerifyError::SliceBudget);
            }
            let theta = self.theta(k);
            let s = Slice::build(&mut self.engine, &self.q, &self.rel, theta, grid);
            self.slices[k] = Some(s);
            self.built += 1;
        }
        self.slices[k]
            .as_ref()
            .ok_or_else(|| VerifyError::OutOfRange("slice not built".into()))
    }

    /// Interior points of the pieces of cell `cell` of slice `k` outside the union of slice `k2`.
    fn overlap(
        &mut self,
        k: usize,
        cell: usize,
        k2: usize,
        grid: &Grid,
        cancel: Option<&AtomicBool>,
    ) -> Result<Vec<[f64; 2]>, VerifyError> {
        self.slice(k, grid, cancel)?;
        self.slice(k2, grid, cancel)?;
        let Graph { slices, engine, .. } = self;
        match (&slices[k], &slices[k2]) {
            (Some(a), Some(b)) => Ok(a.overlap_points(cell, b, engine)),
            _ => Err(VerifyError::OutOfRange("slice not built".into())),
        }
    }

    /// Breadth-first search from the start (grid space, slice 0) to an outside cell.
    pub(crate) fn search(
        &mut self,
        start: [f64; 2],
        grid: &Grid,
        cancel: Option<&AtomicBool>,
    ) -> Result<Outcome, VerifyError> {
        let first = self.slice(0, grid, cancel)?.locate(start);
        let root = Node {
            k: 0,
            cell: first,
            parent: None,
        };
        let mut nodes = vec![root];
        match first {
            Location::Obstacle => return Ok(Outcome::NoStart),
            Location::Outside => return Ok(Outcome::Reached { nodes, goal: 0 }),
            Location::Cell(_) => {}
        }
        let mut seen: HashMap<(usize, usize), ()> = HashMap::new();
        if let Location::Cell(i) = first {
            seen.insert((0, i), ());
        }
        let mut queue = VecDeque::from([0usize]);
        let turns: &[i32] = match self.m {
            1 => &[],
            2 => &[1],
            _ => &[1, -1],
        };
        while let Some(n) = queue.pop_front() {
            let (k, cell) = match nodes[n].cell {
                Location::Cell(i) => (nodes[n].k, i),
                _ => continue,
            };
            for &turn in turns {
                let k2 = (k as i64 + i64::from(turn)).rem_euclid(self.m as i64) as usize;
                for p in self.overlap(k, cell, k2, grid, cancel)? {
                    let loc = match self.slice(k2, grid, cancel)?.locate(p) {
                        // A piece inside an obstacle is rounding at a sliver: the upper side
                        // must not lose the connection, so it counts it as outside.
                        Location::Obstacle if self.side == Side::Upper => Location::Outside,
                        Location::Obstacle => continue,
                        l => l,
                    };
                    let node = Node {
                        k: k2,
                        cell: loc,
                        parent: Some((n, p, turn)),
                    };
                    match loc {
                        Location::Cell(j) => {
                            if seen.insert((k2, j), ()).is_none() {
                                nodes.push(node);
                                queue.push_back(nodes.len() - 1);
                            }
                        }
                        _ => {
                            nodes.push(node);
                            let goal = nodes.len() - 1;
                            return Ok(Outcome::Reached { nodes, goal });
                        }
                    }
                }
            }
        }
        Ok(Outcome::Exhausted { cells: nodes.len() })
    }
}

/// `δ = 2ρ sin(Δθ/4)` with `Δθ = 2π/M` (0 for one slice).
pub(crate) fn delta_for(rho: f64, m: usize) -> f64 {
    if m <= 1 {
        0.0
    } else {
        2.0 * rho * (PI / (2.0 * m as f64)).sin()
    }
}

/// The translation box of a problem: every obstacle and the start, with `pad` to spare.
fn problem_box(rel: &[Vec2], start: Vec2, pad: f64) -> (Vec2, Vec2) {
    let mut lo = start;
    let mut hi = start;
    for p in rel {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    (lo - Vec2::repeat(pad), hi + Vec2::repeat(pad))
}

/// Everything one verification shares between its attempts.
pub(crate) struct Setup {
    pub(crate) grid: Grid,
    pub(crate) rel: Vec<Vec2>,
    pub(crate) corners: [[f64; 2]; 4],
    pub(crate) start: [f64; 2],
    pub(crate) eps: f64,
}

impl Setup {
    pub(crate) fn new(
        v: &Verifier<'_>,
        fingers: &[Vec2],
        start: Pose,
        delta0: f64,
    ) -> Result<Self, VerifyError> {
        let c = v.object.reference_point();
        let rho = v.rho();
        let rel: Vec<Vec2> = fingers.iter().map(|p| p - c).collect();
        let pad = rho * (1.0 + v.params.box_margin) + delta0;
        let (lo, hi) = problem_box(&rel, start.t(), pad);
        let grid = Grid::new(lo, hi)?;
        let snap = |p: Vec2| {
            let q = grid.to_int(p);
            [f64::from(q.x), f64::from(q.y)]
        };
        let corners = [
            snap(lo),
            snap(Vec2::new(hi.x, lo.y)),
            snap(hi),
            snap(Vec2::new(lo.x, hi.y)),
        ];
        let eps = VERIFY_SNAP_UNITS * grid.unit();
        let start = grid.to_space(start.t());
        Ok(Self {
            grid,
            rel,
            corners,
            start,
            eps,
        })
    }
}

/// The verifier's decision procedure (module doc, steps 1–4). `one_slice`: rotation fixed.
pub(crate) fn decide(
    v: &mut Verifier<'_>,
    fingers: &[Vec2],
    start: Pose,
    cancel: Option<&AtomicBool>,
    one_slice: bool,
) -> Result<Verification, VerifyError> {
    check_input(fingers, start)?;
    let rho = v.rho();
    let mut m = if one_slice { 1 } else { v.params.slices };
    let mut out = Verification {
        verdict: Verdict::Caged,
        slices: m,
        delta: delta_for(rho, m),
        reference_point: v.object.reference_point(),
        rho,
        stats: SearchStats::default(),
    };
    let contact = CONTACT_REL_TOL * rho;
    if let Some(finger) = v
        .object
        .overlapping_finger(start, fingers, v.radius, contact)
    {
        out.verdict = Verdict::Collides { finger };
        return Ok(out);
    }
    let setup = Setup::new(v, fingers, start, out.delta)?;
    loop {
        out.slices = m;
        out.delta = delta_for(rho, m);
        out.verdict = attempt(v, &setup, start, m, cancel, &mut out.stats)?;
        let last = one_slice || m * 2 > v.params.max_slices;
        if last || !matches!(out.verdict, Verdict::Undecided { .. }) {
            return Ok(out);
        }
        m *= 2;
    }
}

/// [`decide`] without escape paths (see [`Decision`]): the same attempts and refinement, the
/// same upper graph (so the same cage verdicts), the lower graph's search but no path.
pub(crate) fn classify(
    v: &mut Verifier<'_>,
    fingers: &[Vec2],
    start: Pose,
    one_slice: bool,
    first: Option<usize>,
    max_slices: usize,
    budget: usize,
) -> Result<Decided, VerifyError> {
    check_input(fingers, start)?;
    let rho = v.rho();
    let base = if one_slice { 1 } else { v.params.slices };
    // The grid is the one of the unrefined attempt whatever `M` this call starts at, so an
    // attempt at `M` gives the same verdict here as inside a refinement from `params.slices`.
    let delta0 = delta_for(rho, base);
    let mut m = if one_slice { 1 } else { first.unwrap_or(base) };
    let mut out = Decided {
        decision: Decision::Caged,
        slices: m,
        stats: SearchStats::default(),
    };
    let contact = CONTACT_REL_TOL * rho;
    if v.object
        .overlapping_finger(start, fingers, v.radius, contact)
        .is_some()
    {
        out.decision = Decision::Collides;
        return Ok(out);
    }
    let setup = Setup::new(v, fingers, start, delta0)?;
    loop {
        out.slices = m;
        let left = budget.saturating_sub(out.stats.slices_built);
        out.decision = classify_attempt(v, &setup, start, m, left, &mut out.stats)?;
        let last = one_slice || m * 2 > max_slices;
        if last || out.decision != Decision::Undecided {
            return Ok(out);
        }
        m *= 2;
    }
}

/// One attempt of [`classify`]: [`attempt`] without the path.
fn classify_attempt(
    v: &mut Verifier<'_>,
    setup: &Setup,
    start: Pose,
    m: usize,
    budget: usize,
    stats: &mut SearchStats,
) -> Result<Decision, VerifyError> {
    Ok(match searches(v, setup, start, m, None, budget, stats)? {
        Searched::Caged => Decision::Caged,
        Searched::Lower { low, lower, .. } => {
            stats.slices_built += low.built;
            match lower {
                Outcome::Reached { .. } => Decision::Escapes,
                Outcome::Exhausted { .. } | Outcome::NoStart => Decision::Undecided,
            }
        }
    })
}

/// What one attempt's searches found: caged by the upper graph, or the lower graph's outcome.
enum Searched {
    /// The upper graph certified the cage.
    Caged,
    /// The upper graph reached outside (or had no start); the lower graph's search.
    Lower {
        low: Box<Graph>,
        lower: Outcome,
        nudged: Option<Pose>,
        upper_cells: usize,
    },
}

/// The graph of `side` at `M = m` slices: the obstacles of the object offset by the finger
/// radius shrunk (upper side) or grown (lower side) by the rotation allowance `delta` and the
/// snapping margin, with the offsets' arc and simplification tolerances.
fn side_graph(
    v: &mut Verifier<'_>,
    setup: &Setup,
    side: Side,
    m: usize,
    theta: f64,
    delta: f64,
) -> Graph {
    let rho = v.rho();
    let (tol, sigma) = (
        v.params.arc_tolerance * rho,
        v.params.simplify_tolerance * rho,
    );
    let offset = match side {
        Side::Upper => v.radius - delta - setup.eps,
        Side::Lower => v.radius + delta + setup.eps,
    };
    let q = v.offsets.get(v.object, offset, side, tol, sigma);
    Graph::new(side, m, theta, q, setup.rel.clone())
}

/// The searches of one attempt at `M` slices, shared by [`attempt`] and [`classify_attempt`]:
/// the upper graph, then (if it reached outside) the lower one, with their statistics (the
/// caller adds the lower graph's slices once it is done with it: a path builds more). The two
/// graphs build at most `budget` slices together ([`VerifyError::SliceBudget`] beyond).
fn searches(
    v: &mut Verifier<'_>,
    setup: &Setup,
    start: Pose,
    m: usize,
    cancel: Option<&AtomicBool>,
    budget: usize,
    stats: &mut SearchStats,
) -> Result<Searched, VerifyError> {
    stats.attempts += 1;
    let delta = delta_for(v.rho(), m);
    let mut up = side_graph(v, setup, Side::Upper, m, start.theta, delta).with_allowance(budget);
    let upper = up.search(setup.start, &setup.grid, cancel)?;
    stats.slices_built += up.built;
    let upper_cells = match upper {
        Outcome::Exhausted { cells } => {
            stats.upper_cells += cells;
            return Ok(Searched::Caged);
        }
        Outcome::Reached { ref nodes, .. } => nodes.len(),
        Outcome::NoStart => 0,
    };
    stats.upper_cells += upper_cells;
    let mut low = side_graph(v, setup, Side::Lower, m, start.theta, delta)
        .with_allowance(budget.saturating_sub(up.built));
    let (lower, nudged) = lower_search(v, &mut low, setup, start, delta, cancel)?;
    match &lower {
        Outcome::Reached { nodes, .. } => stats.lower_cells += nodes.len(),
        Outcome::Exhausted { cells } => stats.lower_cells += cells,
        Outcome::NoStart => {}
    }
    Ok(Searched::Lower {
        low: Box::new(low),
        lower,
        nudged,
        upper_cells,
    })
}

/// One attempt at `M` slices: the upper search, then (if needed) the lower one and the path.
fn attempt(
    v: &mut Verifier<'_>,
    setup: &Setup,
    start: Pose,
    m: usize,
    cancel: Option<&AtomicBool>,
    stats: &mut SearchStats,
) -> Result<Verdict, VerifyError> {
    let rho = v.rho();
    let delta = delta_for(rho, m);
    let tol = v.params.arc_tolerance * rho;
    let r = v.radius;
    let Searched::Lower {
        mut low,
        lower,
        nudged,
        upper_cells,
    } = searches(v, setup, start, m, cancel, usize::MAX, stats)?
    else {
        return Ok(Verdict::Caged);
    };
    let verdict = match lower {
        Outcome::Reached { nodes, goal } => {
            let path = match nudged {
                None => path::escape_path(&mut low, &nodes, goal, start, setup, cancel)?,
                Some(p) => {
                    let from = Setup {
                        grid: setup.grid.clone(),
                        rel: setup.rel.clone(),
                        corners: setup.corners,
                        start: setup.grid.to_space(p.t()),
                        eps: setup.eps,
                    };
                    let mut path = vec![start];
                    path.extend(path::escape_path(&mut low, &nodes, goal, p, &from, cancel)?);
                    path
                }
            };
            let step = if delta > 0.0 { delta } else { tol } * v.params.path_check_step;
            path::check_path(v.object, &setup_fingers(v, setup), r, &path, step, rho)?;
            Verdict::Escapes { path }
        }
        Outcome::Exhausted { cells } => Verdict::Undecided {
            slices: m,
            upper_cells,
            lower_cells: cells,
        },
        Outcome::NoStart => Verdict::Undecided {
            slices: m,
            upper_cells,
            lower_cells: 0,
        },
    };
    stats.slices_built += low.built;
    Ok(verdict)
}

/// Which one-sided question [`certify`] answers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Claim {
    /// Is the start certified caged (the upper graph alone)?
    Caged,
    /// Is an escape certified (the lower graph alone, without building the path)?
    Escapes,
}

/// One side of one attempt at `v.params.slices` (or one slice), without refinement: the
/// bisection's verdict, which needs only one of the two graphs.
pub(crate) fn certify(
    v: &mut Verifier<'_>,
    fingers: &[Vec2],
    start: Pose,
    one_slice: bool,
    claim: Claim,
) -> Result<bool, VerifyError> {
    check_input(fingers, start)?;
    let rho = v.rho();
    let m = if one_slice || v.object.is_disc() {
        1
    } else {
        v.params.slices
    };
    let delta = delta_for(rho, m);
    let contact = CONTACT_REL_TOL * rho;
    if v.object
        .overlapping_finger(start, fingers, v.radius, contact)
        .is_some()
    {
        return Ok(false);
    }
    let setup = Setup::new(v, fingers, start, delta)?;
    let side = match claim {
        Claim::Caged => Side::Upper,
        Claim::Escapes => Side::Lower,
    };
    let mut g = side_graph(v, &setup, side, m, start.theta, delta);
    let outcome = match claim {
        Claim::Caged => g.search(setup.start, &setup.grid, None)?,
        Claim::Escapes => lower_search(v, &mut g, &setup, start, delta, None)?.0,
    };
    Ok(matches!(
        (claim, outcome),
        (Claim::Caged, Outcome::Exhausted { .. }) | (Claim::Escapes, Outcome::Reached { .. })
    ))
}

/// The finger centres back in world coordinates.
fn setup_fingers(v: &Verifier<'_>, setup: &Setup) -> Vec<Vec2> {
    let c = v.object.reference_point();
    setup.rel.iter().map(|p| p + c).collect()
}

/// Directions tried per distance when the start lies inside a lower obstacle.
const NUDGE_DIRECTIONS: usize = 32;
/// The first distance tried, in units of the lower graph's growth `δ + ε` (at least the arc
/// tolerance); each next one doubles, up to [`NUDGE_REACH`] `ρ`.
const NUDGE_FIRST: f64 = 1.5;
/// The farthest distance tried, relative to `ρ` (a start pinched between fingers may have to
/// slide out along them, touching, until it is clear).
const NUDGE_REACH: f64 = 4.0;

/// The lower graph's search from the start or, when the start lies inside a lower obstacle
/// (within `δ` of a finger, e.g. at contact), from a pose nearby reached by one short
/// translation checked free with parry (the returned pose; the path then starts with that
/// translation). Candidates: `NUDGE_DIRECTIONS` directions at doubling distances from
/// `NUDGE_FIRST (δ + ε)` to `NUDGE_REACH ρ`, nearest first; each slice-0 cell is searched once, and the first that reaches outside wins.
fn lower_search(
    v: &Verifier<'_>,
    low: &mut Graph,
    setup: &Setup,
    start: Pose,
    delta: f64,
    cancel: Option<&AtomicBool>,
) -> Result<(Outcome, Option<Pose>), VerifyError> {
    let out = low.search(setup.start, &setup.grid, cancel)?;
    if !matches!(out, Outcome::NoStart) {
        return Ok((out, None));
    }
    let rho = v.rho();
    let tol = v.params.arc_tolerance * rho;
    let step = if delta > 0.0 { delta } else { tol } * v.params.path_check_step;
    let fingers = setup_fingers(v, setup);
    let base = (delta + setup.eps).max(tol);
    let mut tried = std::collections::HashSet::new();
    let mut last = Outcome::NoStart;
    let mut s = NUDGE_FIRST;
    while s * base <= NUDGE_REACH * rho {
        s *= 2.0;
        for j in 0..NUDGE_DIRECTIONS {
            let a = TAU * j as f64 / NUDGE_DIRECTIONS as f64;
            let t = start.t() + Vec2::new(a.cos(), a.sin()) * (0.5 * s * base);
            let p = Pose::new(t.x, t.y, start.theta);
            let g = setup.grid.to_space(t);
            let loc = low.slice(0, &setup.grid, cancel)?.locate(g);
            let key = match loc {
                Location::Obstacle => continue,
                Location::Outside => usize::MAX,
                Location::Cell(i) => i,
            };
            if tried.contains(&key)
                || path::check_path(v.object, &fingers, v.radius, &[start, p], step, rho).is_err()
            {
                continue;
            }
            tried.insert(key);
            match low.search(g, &setup.grid, cancel)? {
                reached @ Outcome::Reached { .. } => return Ok((reached, Some(p))),
                other => last = other,
            }
        }
    }
    Ok((last, None))
}
