//! Physics replay (paper §6.1, DESIGN §1 "replay", §6–7): a plan is executed in rapier and
//! disturbed until it shows whether it really cages the object.
//!
//! One replay, step by step:
//! 1. **Object.** The shape's *true* outline becomes a dynamic rapier body lying on a top-down
//!    table (no gravity in the plane; planar friction with the table is modelled as linear and
//!    angular damping): an exact circle is a ball collider, a convex polygon a convex collider, a
//!    concave one a compound of convex pieces (ear clipping + Hertel–Mehlhorn). A
//!    [`PerceptionError`] moves, turns and scales the true object away from where the plan was
//!    made (the plan is computed on the *perceived* object; the fingers do not know the error).
//! 2. **Fingers.** Kinematic discs of radius `r`. Finger `k` targets its contact position
//!    `c_k + r·n_k` and starts at `c_k + (r + ω·b)·n_k`, `b` being the plan's breaking margin.
//!    Fingers are placed by coming in from far outside along their normal: a finger whose start
//!    would overlap the (mis-perceived) object stops at first contact instead (reported in
//!    [`ReplayResult::shifted_fingers`]).
//! 3. **Hold.** For `hold_time` the fingers keep the initial configuration while escape probes
//!    ([`ProbeParams`]: seeded velocity and spin impulses in many directions) push the object.
//! 4. **Contract.** Each finger moves inward along its normal at `contraction_speed`, never into
//!    the object (conservative advancement on the exact distance), and stops while it is in
//!    contact (gap ≤ `contact_tolerance`) or once it reaches its contact position (plus an
//!    optional `overtravel`). More probes fire while the fingers contract.
//! 5. **Verdict** ([`ReplayOutcome`]): *escaped* as soon as the object has left the finger
//!    polygon — its convex hull and the convex hull of the finger centres are separated by a line,
//!    so it can slide away without touching a finger (the centroid leaving the polygon is not
//!    enough: a three-finger cage lets the object turn about a finger, carrying its centroid
//!    outside while it is still caged); otherwise, once every finger has stopped and the object has been at rest for
//!    `settle_time` (or at `max_time`), *immobilised* when every finger touches it, else
//!    *stalled* (held loosely, not escaped).
//!
//! Every kept frame goes to [`Recorder::replay_frame`] and the verdict to
//! [`Recorder::replay_verdict`]. All randomness comes from [`Rng`] seeded with
//! [`ReplayParams::seed`]: the same seed gives a bit-identical replay.
//!
//! Experiments built on it live in [`experiment`] (the paper's Table 2, the resolution claim) and
//! [`render`] (rasterising a shape into a mask).

pub mod disturb;
pub mod experiment;
pub mod render;
pub mod scripted;
mod world;

pub use disturb::{Disturbance, PerceptionError, Probe, ProbeParams};
pub use scripted::push_along_path;

use crate::input::Shape;
use crate::kernel::Vec2;
use crate::plan::PlanReport;
use crate::recorder::{Recorder, ReplayFrame};
use crate::rng::Rng;
use world::World;

/// Every tunable of one replay. Lengths are in the shape's units; the defaults assume metres
/// and objects of about 0.1 m (the paper's Table 2 targets); [`ReplayParams::scaled`] adapts
/// them to other sizes.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayParams {
    /// Initial offset of the fingers as a fraction of the breaking margin `b` (paper's ω).
    /// Default 1/8, the value of the paper's Fig. 8.
    pub omega: f64,
    /// Finger radius (default 0.01 m: the paper's cylinder poles). Must be > 0.
    pub finger_radius: f64,
    /// Speed at which each finger contracts along its normal (default 0.05 m/s, a slow
    /// gripper closing).
    pub contraction_speed: f64,
    /// Physics time step (default 1/240 s: a finger moves 0.2 mm per step at the default speed).
    pub dt: f64,
    /// Hard limit on simulated time (default 10 s).
    pub max_time: f64,
    /// How long the fingers hold the initial configuration before contracting (default 1.2 s:
    /// room for the hold probes and for the object to come to rest between them).
    pub hold_time: f64,
    /// How long the object must stay at rest, all fingers stopped, before the verdict
    /// (default 0.25 s).
    pub settle_time: f64,
    /// Coulomb friction between fingers and object (default 0.3, plastic on wood).
    pub friction: f64,
    /// Linear damping of the object, 1/s: the table's planar friction (default 2).
    pub linear_damping: f64,
    /// Angular damping of the object, 1/s (default 2).
    pub angular_damping: f64,
    /// Mass per unit area of the object (default 25 kg/m²: wood, 0.05 m high).
    pub areal_density: f64,
    /// A finger touches the object when the gap is at most this (default 0.5 mm, more than one
    /// step of contraction so that a stopped finger is reliably seen as in contact).
    pub contact_tolerance: f64,
    /// The object is at rest below this speed (default 2 mm/s) …
    pub rest_speed: f64,
    /// … and this angular speed (default 0.02 rad/s).
    pub rest_spin: f64,
    /// How far past its planned contact position a finger may keep closing to find the object
    /// (default 0: it stops there, as in the paper).
    pub overtravel: f64,
    /// rapier's characteristic length (default 0.05 m); its penetration and prediction
    /// tolerances scale with it, so it must match the object's size.
    pub length_unit: f64,
    /// Perception error between the planned and the true object (default: none).
    pub error: PerceptionError,
    /// Escape probes (default: 4 while holding, 3 while contracting).
    pub probes: ProbeParams,
    /// Seed of the error and the probes.
    pub seed: u64,
    /// Keep one frame every this many steps (default 4, i.e. 60 frames per simulated second;
    /// 0 keeps only the first and the last frame).
    pub record_every: usize,
}

impl Default for ReplayParams {
    fn default() -> Self {
        Self {
            omega: 0.125,
            finger_radius: 0.01,
            contraction_speed: 0.05,
            dt: 1.0 / 240.0,
            max_time: 10.0,
            hold_time: 1.2,
            settle_time: 0.25,
            friction: 0.3,
            linear_damping: 2.0,
            angular_damping: 2.0,
            areal_density: 25.0,
            contact_tolerance: 5e-4,
            rest_speed: 2e-3,
            rest_spin: 0.02,
            overtravel: 0.0,
            length_unit: 0.05,
            error: PerceptionError::default(),
            probes: ProbeParams::default(),
            seed: 0,
            record_every: 4,
        }
    }
}

impl ReplayParams {
    /// These parameters with every length (and speed) multiplied by `k`: for objects `k` times
    /// the size of the defaults' 0.1 m, or in other units. Densities are per area and scale
    /// by `1/k²` so that masses stay the same.
    pub fn scaled(&self, k: f64) -> Self {
        Self {
            finger_radius: self.finger_radius * k,
            contraction_speed: self.contraction_speed * k,
            contact_tolerance: self.contact_tolerance * k,
            rest_speed: self.rest_speed * k,
            overtravel: self.overtravel * k,
            length_unit: self.length_unit * k,
            areal_density: self.areal_density / (k * k),
            error: PerceptionError {
                max_translation: self.error.max_translation * k,
                ..self.error.clone()
            },
            probes: ProbeParams {
                max_speed: self.probes.max_speed * k,
                ..self.probes.clone()
            },
            ..self.clone()
        }
    }

    /// Checks ranges before any work, reporting every problem at once.
    pub fn validate(&self) -> Result<(), ReplayError> {
        let mut problems = Vec::new();
        let positive = [
            ("finger_radius", self.finger_radius),
            ("contraction_speed", self.contraction_speed),
            ("dt", self.dt),
            ("max_time", self.max_time),
            ("areal_density", self.areal_density),
            ("contact_tolerance", self.contact_tolerance),
            ("length_unit", self.length_unit),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                problems.push(ReplayProblem::NotPositive { name, value: v });
            }
        }
        let non_negative = [
            ("omega", self.omega),
            ("hold_time", self.hold_time),
            ("settle_time", self.settle_time),
            ("friction", self.friction),
            ("linear_damping", self.linear_damping),
            ("angular_damping", self.angular_damping),
            ("rest_speed", self.rest_speed),
            ("rest_spin", self.rest_spin),
            ("overtravel", self.overtravel),
        ];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                problems.push(ReplayProblem::Negative { name, value: v });
            }
        }
        if self.omega >= 1.0 {
            // The paper's ω ∈ [0, 1): the fingers start inside the breaking margin.
            problems.push(ReplayProblem::NotBelow {
                name: "omega",
                value: self.omega,
                limit: 1.0,
            });
        }
        if self.dt > MAX_DT {
            problems.push(ReplayProblem::Above {
                name: "dt",
                value: self.dt,
                max: MAX_DT,
            });
        }
        self.error.check(&mut problems);
        self.probes.check(&mut problems);
        if problems.is_empty() {
            Ok(())
        } else {
            Err(ReplayError::Params(problems))
        }
    }
}

/// Coarsest physics step accepted, seconds.
pub const MAX_DT: f64 = 0.05;

/// One out-of-range replay parameter or input (validation reports all of them at once). Names
/// are the parameters' field paths (`omega`, `probes.max_speed`), not command-line flags.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ReplayProblem {
    /// Must be finite and > 0.
    #[error("{name} = {value} must be > 0")]
    NotPositive {
        /// Parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// Must be finite and ≥ 0.
    #[error("{name} = {value} must be ≥ 0")]
    Negative {
        /// Parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// Must be below `limit`.
    #[error("{name} = {value} must be < {limit}")]
    NotBelow {
        /// Parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Exclusive upper limit.
        limit: f64,
    },
    /// Must be at most `max`.
    #[error("{name} = {value} must be at most {max}")]
    Above {
        /// Parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Inclusive upper limit.
        max: f64,
    },
    /// Must lie in `[min, max]`.
    #[error("{name} = {value} must be in [{min}, {max}]")]
    Outside {
        /// Parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Smallest valid value.
        min: f64,
        /// Largest valid value.
        max: f64,
    },
    /// Too many probes in one trial.
    #[error("{count} probes is too many (at most {max})")]
    TooManyProbes {
        /// Probes asked for.
        count: usize,
        /// Most allowed.
        max: usize,
    },
    /// A replay needs at least two fingers.
    #[error("{0} fingers cannot cage anything")]
    TooFewFingers(usize),
    /// A scripted path with no waypoint or a non-finite pose (its waypoint count).
    #[error("an escape path needs at least one finite waypoint (got {0} waypoints, or a non-finite one)")]
    BadPath(usize),
    /// The experiment needs a metric shape.
    #[error("{shape}: the resolution experiment needs metric units (m, cm, mm), not {units}")]
    NotMetric {
        /// Shape name.
        shape: String,
        /// Its units.
        units: String,
    },
    /// The rendered mask would be too large.
    #[error("{px_per_unit} px per unit makes too large an image")]
    ImageTooLarge {
        /// Resolution asked for.
        px_per_unit: f64,
    },
}

fn join_problems(problems: &[ReplayProblem]) -> String {
    problems
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join("; ")
}

/// How a replay ended. Displacement is the distance the object's centroid moved from its true
/// initial pose, rotation the angle it turned (radians, counter-clockwise positive, unwrapped).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReplayOutcome {
    /// Every finger touches the object and the object is at rest inside the finger polygon.
    Immobilised {
        /// Final displacement.
        displacement: f64,
        /// Final rotation.
        rotation: f64,
    },
    /// The object left the finger polygon (its hull and the fingers' are separated by a line) at
    /// `time` (seconds of simulated time).
    Escaped {
        /// Displacement when it escaped.
        displacement: f64,
        /// Rotation when it escaped.
        rotation: f64,
        /// Simulated time of the escape.
        time: f64,
    },
    /// Neither: the object stayed inside the fingers but not every finger touches it (a loose
    /// cage), or it was still moving at `max_time`.
    Stalled {
        /// Final displacement.
        displacement: f64,
        /// Final rotation.
        rotation: f64,
    },
}

impl ReplayOutcome {
    /// Whether the object escaped (the trial failed).
    pub fn escaped(&self) -> bool {
        matches!(self, ReplayOutcome::Escaped { .. })
    }

    /// Lower-case name: `immobilised`, `escaped`, `stalled`.
    pub fn name(&self) -> &'static str {
        match self {
            ReplayOutcome::Immobilised { .. } => "immobilised",
            ReplayOutcome::Escaped { .. } => "escaped",
            ReplayOutcome::Stalled { .. } => "stalled",
        }
    }

    /// The object's displacement.
    pub fn displacement(&self) -> f64 {
        match *self {
            ReplayOutcome::Immobilised { displacement, .. }
            | ReplayOutcome::Escaped { displacement, .. }
            | ReplayOutcome::Stalled { displacement, .. } => displacement,
        }
    }

    /// The object's rotation.
    pub fn rotation(&self) -> f64 {
        match *self {
            ReplayOutcome::Immobilised { rotation, .. }
            | ReplayOutcome::Escaped { rotation, .. }
            | ReplayOutcome::Stalled { rotation, .. } => rotation,
        }
    }
}

impl std::fmt::Display for ReplayOutcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: displacement {:.4}, rotation {:.2}°",
            self.name(),
            self.displacement(),
            self.rotation().to_degrees()
        )?;
        if let ReplayOutcome::Escaped { time, .. } = self {
            write!(f, ", at t = {time:.3} s")?;
        }
        Ok(())
    }
}

/// Everything one replay produced.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayResult {
    /// The verdict.
    pub outcome: ReplayOutcome,
    /// Kept frames (see [`ReplayParams::record_every`]), in time order.
    pub frames: Vec<ReplayFrame>,
    /// The object's final pose in the shape frame: where its centroid is and its angle (rad).
    pub final_pose: (Vec2, f64),
    /// The object's true initial pose (perception error applied) in the same form.
    pub initial_pose: (Vec2, f64),
    /// The sampled perception error and probes.
    pub disturbance: Disturbance,
    /// Finger centres at the start of the hold.
    pub fingers_start: Vec<Vec2>,
    /// Finger centres at the end.
    pub fingers_final: Vec<Vec2>,
    /// Fingers whose start position overlapped the true object and were placed at first contact.
    pub shifted_fingers: Vec<usize>,
    /// Which fingers touch the object at the end.
    pub in_contact: Vec<bool>,
    /// The breaking margin `b` the offsets were measured in.
    pub margin: f64,
    /// Simulated time, seconds.
    pub sim_time: f64,
    /// Physics steps taken.
    pub steps: usize,
}

/// Why a replay could not run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ReplayError {
    /// The report has no plan (the planner found no cage).
    #[error("no plan to replay: the planner found no cage")]
    NoPlan,
    /// Parameters (or inputs) out of range: every problem found.
    #[error("bad replay parameters: {}", join_problems(.0))]
    Params(Vec<ReplayProblem>),
    /// The object's outline could not be turned into a collider.
    #[error("cannot build a physics body for {shape}: {reason}")]
    Collider {
        /// Shape name.
        shape: String,
        /// What went wrong.
        reason: String,
    },
    /// The planner failed inside an experiment.
    #[error("planning {shape} failed: {reason}")]
    Plan {
        /// Shape name.
        shape: String,
        /// The planner's error.
        reason: String,
    },
}

/// A planned finger as the replay needs it: where it should touch and the outward normal there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FingerTarget {
    /// Contact point on the (perceived) object.
    pub contact: Vec2,
    /// Outward unit normal at the contact.
    pub normal: Vec2,
}

/// What to replay: the true object, the fingers planned for it and the plan's margin.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplaySetup {
    /// The true object (its outline becomes the physics body).
    pub shape: Shape,
    /// The planned fingers, CCW.
    pub fingers: Vec<FingerTarget>,
    /// The plan's breaking margin `b` (shape units).
    pub margin: f64,
}

impl ReplaySetup {
    /// The setup of a plan report (the shape it was planned on is taken as the truth). A
    /// concave plan replays its re-searched fingers on the true outline, and its margin is the
    /// true object's translational offset margin `d_t` when it was certified (the hull's
    /// `b_hull` otherwise).
    pub fn from_report(report: &PlanReport) -> Result<Self, ReplayError> {
        let plan = report.plan().ok_or(ReplayError::NoPlan)?;
        let margin = report
            .concave
            .as_ref()
            .and_then(|c| c.margins.as_ref())
            .and_then(|m| m.d_t.as_ref())
            .map(|b| b.caged)
            .filter(|&d| d > 0.0)
            .unwrap_or(plan.margin);
        Ok(Self {
            shape: report.shape.clone(),
            fingers: plan
                .fingers
                .iter()
                .map(|f| FingerTarget {
                    contact: f.contact,
                    normal: f.normal,
                })
                .collect(),
            margin,
        })
    }
}

/// Replays the plan of `report` with `params`, sending every kept frame and the verdict to `rec`.
pub fn replay(
    report: &PlanReport,
    params: &ReplayParams,
    rec: &mut dyn Recorder,
) -> Result<ReplayResult, ReplayError> {
    replay_setup(&ReplaySetup::from_report(report)?, params, rec)
}

/// Replays `setup` with `params`, sending every kept frame and the verdict to `rec`.
pub fn replay_setup(
    setup: &ReplaySetup,
    params: &ReplayParams,
    rec: &mut dyn Recorder,
) -> Result<ReplayResult, ReplayError> {
    check_setup(setup, params)?;
    if !(setup.margin.is_finite() && setup.margin >= 0.0) {
        return Err(ReplayError::Params(vec![ReplayProblem::Negative {
            name: "margin",
            value: setup.margin,
        }]));
    }
    let mut rng = Rng::new(params.seed);
    let contraction_time = params.omega * setup.margin / params.contraction_speed;
    let disturbance = Disturbance::sample(params, contraction_time, &mut rng);
    run_checked(setup, params, &disturbance, rec)
}

/// Replays `setup` under a given disturbance instead of a sampled one (`params.error`,
/// `params.probes` and `params.seed` are not used): a scripted escape attempt, or a trial's
/// [`ReplayResult::disturbance`] replayed again.
pub fn replay_with_disturbance(
    setup: &ReplaySetup,
    params: &ReplayParams,
    disturbance: &Disturbance,
    rec: &mut dyn Recorder,
) -> Result<ReplayResult, ReplayError> {
    check_setup(setup, params)?;
    let mut sorted = disturbance.clone();
    sorted.probes.sort_by(|a, b| a.time.total_cmp(&b.time));
    run_checked(setup, params, &sorted, rec)
}

/// The checks every replay entry point makes: valid parameters and at least two fingers.
pub(crate) fn check_setup(setup: &ReplaySetup, params: &ReplayParams) -> Result<(), ReplayError> {
    params.validate()?;
    if setup.fingers.len() < 2 {
        return Err(ReplayError::Params(vec![ReplayProblem::TooFewFingers(
            setup.fingers.len(),
        )]));
    }
    Ok(())
}

fn run_checked(
    setup: &ReplaySetup,
    params: &ReplayParams,
    d: &Disturbance,
    rec: &mut dyn Recorder,
) -> Result<ReplayResult, ReplayError> {
    let mut world = World::new(setup, params, d)?;
    let result = world.run(params, d, rec);
    rec.replay_verdict(&verdict_text(&result, params));
    Ok(result)
}

/// The one-paragraph verdict sent to the recorder.
pub fn verdict_text(r: &ReplayResult, params: &ReplayParams) -> String {
    let touching = r.in_contact.iter().filter(|&&c| c).count();
    let mut s = format!(
        "{} (ω = {:.4}, b = {:.4}; {}/{} fingers in contact; {:.2} s simulated, {} steps; seed {})",
        r.outcome,
        params.omega,
        r.margin,
        touching,
        r.in_contact.len(),
        r.sim_time,
        r.steps,
        params.seed
    );
    if !r.shifted_fingers.is_empty() {
        s.push_str(&format!(
            "; fingers {:?} started at first contact",
            r.shifted_fingers
        ));
    }
    s
}

/// The seed of trial `index` of an experiment seeded with `seed`.
pub fn trial_seed(seed: u64, index: u64) -> u64 {
    Rng::substream(seed, index).next_u64()
}

/// Runs `trials` replays of `setup`, trial `i` with seed [`trial_seed`]`(params.seed, i)`, on up
/// to `threads` threads. The results are in trial order and do not depend on the scheduling.
/// Frames are not kept (`record_every` is overridden to 0).
pub fn replay_trials(
    setup: &ReplaySetup,
    params: &ReplayParams,
    trials: usize,
    threads: usize,
) -> Result<Vec<ReplayResult>, ReplayError> {
    params.validate()?;
    parallel_map(trials, threads, |i| {
        let p = ReplayParams {
            seed: trial_seed(params.seed, i as u64),
            record_every: 0,
            ..params.clone()
        };
        replay_setup(setup, &p, &mut ())
    })
    .into_iter()
    .collect()
}

/// `f(0), …, f(n − 1)` computed on up to `threads` scoped threads, returned in index order.
pub fn parallel_map<T: Send>(n: usize, threads: usize, f: impl Fn(usize) -> T + Sync) -> Vec<T> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let threads = threads.clamp(1, n.max(1));
    if threads == 1 {
        return (0..n).map(&f).collect();
    }
    let next = AtomicUsize::new(0);
    let mut slots: Vec<Option<T>> = (0..n).map(|_| None).collect();
    let parts: Vec<Vec<(usize, T)>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                s.spawn(|| {
                    let mut done = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        if i >= n {
                            break done;
                        }
                        done.push((i, f(i)));
                    }
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("replay worker panicked"))
            .collect()
    });
    for (i, v) in parts.into_iter().flatten() {
        slots[i] = Some(v);
    }
    slots
        .into_iter()
        .map(|v| v.expect("every index computed"))
        .collect()
}

/// Threads worth using on this machine (at least 1).
pub fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Whether the convex hulls of `a` and `b` are disjoint (a separating line exists). Used as the
/// escape test: once the object's hull and the finger polygon are separated by a line, the object
/// can slide away along its normal without touching any finger, so it is out of the cage.
pub(crate) fn hulls_disjoint(a: &[Vec2], b: &[Vec2]) -> bool {
    let (ha, hb) = (crate::hull::convex_hull(a), crate::hull::convex_hull(b));
    let separated_along = |poly: &[Vec2]| {
        let n = poly.len();
        (0..n).any(|i| {
            let e = poly[(i + 1) % n] - poly[i];
            let axis = Vec2::new(e.y, -e.x);
            let range = |p: &[Vec2]| {
                p.iter()
                    .map(|q| q.dot(&axis))
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), d| {
                        (lo.min(d), hi.max(d))
                    })
            };
            let ((alo, ahi), (blo, bhi)) = (range(&ha), range(&hb));
            ahi < blo || bhi < alo
        })
    };
    separated_along(&ha) || separated_along(&hb)
}

/// How much larger than the replay defaults' 0.1 m metre-scale object `shape` is, in its units
/// (metric units map exactly; other units by the outline's bounding box), for
/// [`ReplayParams::scaled`].
pub fn length_scale(shape: &Shape) -> f64 {
    match shape.units().metres_per_unit() {
        Some(metres) => 1.0 / metres,
        None => {
            let outer = shape.outer_polygon(8);
            let (mut lo, mut hi) = (outer[0], outer[0]);
            for p in &outer {
                lo = lo.inf(p);
                hi = hi.sup(p);
            }
            (hi - lo).max() / 0.1
        }
    }
}
