//! The observer of the pipeline (DESIGN §1, §5): every stage reports the plain data it produced
//! to a [`Recorder`], so the viewer and the `.rrd` recordings show exactly the values the planner
//! used. All methods default to doing nothing, and `()` is the no-op recorder.
//!
//! No recording format appears here; the Rerun sink lives in `crate::rrd` (feature `rerun`),
//! the viewer has its own. The searches see only their narrow part of this trait
//! ([`SearchObserver`]: generations and cancellation; [`AttemptObserver`]: Algorithm 1's
//! attempts), so nothing below the pipeline depends on this module, and this module depends
//! only on the data types of the stages below it.

use crate::boundary::BoundaryCloud;
use crate::convexify::Convexified;
use crate::etplanning::{Attempt, AttemptObserver};
use crate::hull::RoundedConvex;
use crate::input::Shape;
use crate::kernel::Vec2;
use crate::outcome::PlanReport;
use crate::pivots::Pivots;
use crate::search::ga::GenerationReport;
use crate::search::SearchObserver;
use crate::spatial::etplanning::SpatialPlan;
use crate::spatial::mesh::Solid;
use crate::verify::{OffsetMargins, Pose, TrueObject, Verification};

/// Pipeline stages, in the order the pipeline runs them; the `stage` timeline of the
/// recordings counts them, and the viewer steps through the same names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Stage {
    /// Boundary cloud and normals.
    Boundary,
    /// Simplification, hull and the convexity test.
    Convexify,
    /// Pivots at equal arc length on the hull.
    Pivots,
    /// Difference body and CC regions.
    Cspace,
    /// Search over finger sets (Algorithm 1's attempts, GA generations).
    Search,
    /// The chosen plan.
    Plan,
    /// Verification of the cage.
    Verify,
    /// Physics replay.
    Replay,
}

impl Stage {
    /// All stages in pipeline order.
    pub const ALL: [Stage; 8] = [
        Stage::Boundary,
        Stage::Convexify,
        Stage::Pivots,
        Stage::Cspace,
        Stage::Search,
        Stage::Plan,
        Stage::Verify,
        Stage::Replay,
    ];

    /// Position on the `stage` timeline.
    pub fn index(self) -> i64 {
        self as i64
    }

    /// The stage called `name` (as [`Stage::name`] spells it).
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Boundary => "boundary",
            Stage::Pivots => "pivots",
            Stage::Convexify => "convexify",
            Stage::Cspace => "cspace",
            Stage::Search => "search",
            Stage::Plan => "plan",
            Stage::Verify => "verify",
            Stage::Replay => "replay",
        }
    }
}

/// One frame of a physics replay (world coordinates).
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayFrame {
    /// Simulated time, seconds.
    pub time: f64,
    /// The object's outer outline at this instant.
    pub object: Vec<Vec2>,
    /// Finger centres.
    pub fingers: Vec<Vec2>,
    /// Finger radius.
    pub finger_radius: f64,
}

/// One certified verification (DESIGN §6.2): what the `verify/*` entities draw.
#[derive(Clone, Copy, Debug)]
pub struct VerifyEvent<'a> {
    /// The true object.
    pub object: &'a TrueObject,
    /// Finger centres verified.
    pub fingers: &'a [Vec2],
    /// Finger radius.
    pub finger_radius: f64,
    /// Start pose.
    pub start: Pose,
    /// The verdict and its resolution.
    pub verification: &'a Verification,
    /// The offset margins, when computed.
    pub margins: Option<&'a OffsetMargins>,
}

/// Receives what each stage produced (and, through its supertraits, every GA generation,
/// every attempt of Algorithm 1, and whether to cancel).
pub trait Recorder: AttemptObserver {
    /// The validated shape and its boundary cloud.
    fn boundary(&mut self, _shape: &Shape, _cloud: &BoundaryCloud) {}
    /// The planning hull (after simplification) and the convexity verdict.
    fn convexify(&mut self, _convexified: &Convexified) {}
    /// The pivots.
    fn pivots(&mut self, _pivots: &Pivots) {}
    /// The difference body the margins are measured in (grown by `2r`).
    fn cspace(&mut self, _difference_body: &RoundedConvex) {}
    /// The finished plan (or the reason there is none). Sinks that draw it derive what they
    /// need ([`PlanReport::geometry`], [`crate::report::summary_markdown`]), so a recorder that
    /// ignores it costs the planner nothing.
    fn outcome(&mut self, _report: &PlanReport) {}
    /// One replay frame.
    fn replay_frame(&mut self, _frame: &ReplayFrame) {}
    /// The replay's verdict.
    fn replay_verdict(&mut self, _verdict: &str) {}
    /// A finished 3D plan ([`crate::spatial::etplanning::plan_spatial`]) of `solid`.
    fn spatial_plan(&mut self, _solid: &Solid, _plan: &SpatialPlan) {}
    /// A certified verification of the cage.
    fn verification(&mut self, _event: &VerifyEvent<'_>) {}
}

impl Recorder for () {}

/// Sends every event to two recorders (e.g. a Rerun file and the viewer's collector); the
/// search is cancelled when either asks.
pub struct Tee<'a>(pub &'a mut dyn Recorder, pub &'a mut dyn Recorder);

impl SearchObserver for Tee<'_> {
    fn generation(&mut self, g: &GenerationReport) {
        self.0.generation(g);
        self.1.generation(g);
    }
    fn cancelled(&self) -> bool {
        self.0.cancelled() || self.1.cancelled()
    }
}

impl AttemptObserver for Tee<'_> {
    fn attempt(&mut self, a: &Attempt) {
        self.0.attempt(a);
        self.1.attempt(a);
    }
}

impl Recorder for Tee<'_> {
    fn boundary(&mut self, s: &Shape, c: &BoundaryCloud) {
        self.0.boundary(s, c);
        self.1.boundary(s, c);
    }
    fn convexify(&mut self, c: &Convexified) {
        self.0.convexify(c);
        self.1.convexify(c);
    }
    fn pivots(&mut self, p: &Pivots) {
        self.0.pivots(p);
        self.1.pivots(p);
    }
    fn cspace(&mut self, d: &RoundedConvex) {
        self.0.cspace(d);
        self.1.cspace(d);
    }
    fn outcome(&mut self, r: &PlanReport) {
        self.0.outcome(r);
        self.1.outcome(r);
    }
    fn replay_frame(&mut self, f: &ReplayFrame) {
        self.0.replay_frame(f);
        self.1.replay_frame(f);
    }
    fn replay_verdict(&mut self, v: &str) {
        self.0.replay_verdict(v);
        self.1.replay_verdict(v);
    }
    fn spatial_plan(&mut self, s: &Solid, p: &SpatialPlan) {
        self.0.spatial_plan(s, p);
        self.1.spatial_plan(s, p);
    }
    fn verification(&mut self, e: &VerifyEvent<'_>) {
        self.0.verification(e);
        self.1.verification(e);
    }
}
