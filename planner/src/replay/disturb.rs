//! Disturbances of a replay (issue 5): the perception error between the planned and the true
//! object, and the escape probes that push the object while the fingers hold and contract.
//!
//! A loose cage only shows itself when the object tries to leave; the probes make it try, in
//! many directions, with a seeded schedule so that a failing trial can be replayed exactly.

use super::{ReplayParams, ReplayProblem};
use crate::kernel::Vec2;
use crate::rng::Rng;
use std::f64::consts::TAU;

/// Bounds of the perception error; each trial draws its error uniformly within them.
/// Default: no error.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PerceptionError {
    /// Largest translation of the true object from the perceived one (shape units), drawn
    /// uniformly in the disc of this radius.
    pub max_translation: f64,
    /// Largest rotation about the centroid (radians), uniform in `[−max, max]`.
    pub max_rotation: f64,
    /// Largest relative scale error, uniform in `[−max, max]` (0.03: the true object is up to
    /// 3 % larger or smaller than perceived).
    pub max_scale: f64,
}

impl PerceptionError {
    /// No error.
    pub fn none() -> Self {
        Self::default()
    }

    /// The bounds used for the Table 2 experiment: 5 mm, 3°, 3 % — a depth camera at arm's
    /// length, for objects of about 0.1 m.
    pub fn table2() -> Self {
        Self {
            max_translation: 0.005,
            max_rotation: 3f64.to_radians(),
            max_scale: 0.03,
        }
    }

    /// Whether every bound is zero.
    pub fn is_none(&self) -> bool {
        self.max_translation == 0.0 && self.max_rotation == 0.0 && self.max_scale == 0.0
    }

    /// Pushes every out-of-range bound onto `problems`.
    pub(crate) fn check(&self, problems: &mut Vec<ReplayProblem>) {
        for (name, v) in [
            ("error.max_translation", self.max_translation),
            ("error.max_rotation", self.max_rotation),
            ("error.max_scale", self.max_scale),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                problems.push(ReplayProblem::Negative { name, value: v });
            }
        }
        if self.max_scale >= 0.5 {
            problems.push(ReplayProblem::NotBelow {
                name: "error.max_scale",
                value: self.max_scale,
                limit: 0.5,
            });
        }
    }
}

/// Escape probes: impulses on the object given as the velocity and spin they add (so they do
/// not depend on the object's mass), fired at seeded times in evenly spread directions with a
/// seeded offset.
#[derive(Clone, Debug, PartialEq)]
pub struct ProbeParams {
    /// Probes while the fingers hold the initial configuration, spread over the hold (default 4:
    /// four directions 90° apart).
    pub hold_probes: usize,
    /// Probes while the fingers contract, spread over the nominal contraction time (default 3).
    pub contract_probes: usize,
    /// Largest added speed (default 0.3 m/s: with the default damping the object would slide
    /// 0.15 m if nothing stopped it, more than enough to leave any gap).
    pub max_speed: f64,
    /// Smallest speed as a fraction of `max_speed` (default 0.5).
    pub min_speed_fraction: f64,
    /// Largest added spin, rad/s, uniform in `[−max, max]` (default 6: up to about 3 rad of
    /// free turning with the default damping).
    pub max_spin: f64,
    /// Duration over which each probe's velocity and spin are added, seconds (default 0: an
    /// instantaneous impulse). A positive duration makes each probe a sustained push (a
    /// constant force and torque) that keeps driving the object along fingers and into gaps.
    pub push_duration: f64,
}

impl Default for ProbeParams {
    fn default() -> Self {
        Self {
            hold_probes: 4,
            contract_probes: 3,
            max_speed: 0.3,
            min_speed_fraction: 0.5,
            max_spin: 6.0,
            push_duration: 0.0,
        }
    }
}

impl ProbeParams {
    /// No probes at all.
    pub fn none() -> Self {
        Self {
            hold_probes: 0,
            contract_probes: 0,
            ..Self::default()
        }
    }

    /// Total probe count.
    pub fn count(&self) -> usize {
        self.hold_probes + self.contract_probes
    }

    /// Pushes every out-of-range probe parameter onto `problems`.
    pub(crate) fn check(&self, problems: &mut Vec<ReplayProblem>) {
        for (name, v) in [
            ("probes.max_speed", self.max_speed),
            ("probes.max_spin", self.max_spin),
            ("probes.push_duration", self.push_duration),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                problems.push(ReplayProblem::Negative { name, value: v });
            }
        }
        if !(0.0..=1.0).contains(&self.min_speed_fraction) {
            problems.push(ReplayProblem::Outside {
                name: "probes.min_speed_fraction",
                value: self.min_speed_fraction,
                min: 0.0,
                max: 1.0,
            });
        }
        if self.count() > MAX_PROBES {
            problems.push(ReplayProblem::TooManyProbes {
                count: self.count(),
                max: MAX_PROBES,
            });
        }
    }
}

/// Most probes of one trial.
pub const MAX_PROBES: usize = 1000;

/// One probe: from `time` on, over `duration` (0: at once), the object's velocity gains
/// `velocity` and its spin gains `spin`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Probe {
    /// Simulated time, seconds.
    pub time: f64,
    /// Duration of the push, seconds (0: an impulse).
    pub duration: f64,
    /// Added linear velocity (shape units per second).
    pub velocity: Vec2,
    /// Added angular velocity (rad/s).
    pub spin: f64,
}

/// The disturbance of one trial, drawn from the seeded generator.
#[derive(Clone, Debug, PartialEq)]
pub struct Disturbance {
    /// Translation of the true object from the perceived one.
    pub translation: Vec2,
    /// Rotation about the centroid (radians).
    pub rotation: f64,
    /// Relative scale error (true size = perceived size × (1 + scale)).
    pub scale: f64,
    /// Probes in time order.
    pub probes: Vec<Probe>,
}

impl Disturbance {
    /// Draws the error and the probe schedule. Hold probes fire at `k · hold_time / n`, contract
    /// probes at `hold_time + (k + ½) · contraction_time / n`; the draw order is fixed, so a seed
    /// fixes everything.
    pub fn sample(params: &ReplayParams, contraction_time: f64, rng: &mut Rng) -> Self {
        let e = &params.error;
        let radius = e.max_translation * rng.next_f64().sqrt();
        let angle = rng.uniform(0.0, TAU);
        let translation = Vec2::new(angle.cos(), angle.sin()) * radius;
        let rotation = rng.uniform(-1.0, 1.0) * e.max_rotation;
        let scale = rng.uniform(-1.0, 1.0) * e.max_scale;
        let p = &params.probes;
        let mut probes = Vec::with_capacity(p.count());
        let mut spread = |n: usize, time: &dyn Fn(usize) -> f64, rng: &mut Rng| {
            let offset = rng.uniform(0.0, TAU);
            for k in 0..n {
                let dir = offset + TAU * k as f64 / n as f64;
                let speed = p.max_speed * rng.uniform(p.min_speed_fraction, 1.0);
                let spin = p.max_spin * rng.uniform(-1.0, 1.0);
                probes.push(Probe {
                    time: time(k),
                    duration: p.push_duration,
                    velocity: Vec2::new(dir.cos(), dir.sin()) * speed,
                    spin,
                });
            }
        };
        let (nh, nc) = (p.hold_probes, p.contract_probes);
        spread(nh, &|k| params.hold_time * k as f64 / nh as f64, rng);
        spread(
            nc,
            &|k| params.hold_time + (k as f64 + 0.5) * contraction_time / nc as f64,
            rng,
        );
        Self {
            translation,
            rotation,
            scale,
            probes,
        }
    }
}
