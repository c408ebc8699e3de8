//! The replay player: runs the planner's physics replay ([`caging_planner::replay::replay`]) on
//! the current plan off the UI thread, then plays, pauses and scrubs its frames.
//!
//! The replay needs fingers of positive radius; when the plan has point fingers the replay plans
//! again with the replay's finger radius first, exactly as `caging replay` does.

use caging_planner::input::Shape;
use caging_planner::plan::{plan, PlanParams};
use caging_planner::recorder::ReplayFrame;
use caging_planner::replay::{
    replay, verdict_text, PerceptionError, ReplayOutcome, ReplayParams, ReplayResult,
};
use serde::{Deserialize, Serialize};

/// The replay's controls (persisted).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ReplayControls {
    /// Initial offset as a fraction of the margin (paper's ω).
    pub omega: f64,
    /// Largest translation error, as a fraction of the object's size.
    pub translation: f64,
    /// Largest rotation error, degrees.
    pub rotation_deg: f64,
    /// Largest relative scale error.
    pub scale: f64,
    /// Seed of the error and the probes.
    pub seed: u64,
    /// Playback speed (simulated seconds per second).
    pub speed: f32,
}

impl Default for ReplayControls {
    fn default() -> Self {
        Self {
            omega: 0.125,
            translation: 0.0,
            rotation_deg: 0.0,
            scale: 0.0,
            seed: 0,
            speed: 1.0,
        }
    }
}

/// A finished replay.
#[derive(Clone, Debug)]
pub struct ReplayRun {
    /// What the planner's replay returned.
    pub result: ReplayResult,
    /// Its verdict sentence.
    pub verdict: String,
    /// Finger radius used.
    pub finger_radius: f64,
    /// Whether the plan was made again with that radius.
    pub replanned: bool,
}

impl ReplayRun {
    /// The last frame at or before `t`.
    pub fn frame_at(&self, t: f64) -> Option<&ReplayFrame> {
        let f = &self.result.frames;
        let i = f.partition_point(|x| x.time <= t);
        f.get(i.saturating_sub(1))
    }

    /// Whether the object escaped.
    pub fn escaped(&self) -> bool {
        matches!(self.result.outcome, ReplayOutcome::Escaped { .. })
    }
}

/// The replay parameters of `controls` for `shape`.
pub fn replay_params(shape: &Shape, plan_radius: f64, c: &ReplayControls) -> ReplayParams {
    let k = caging_planner::replay::length_scale(shape);
    let mut p = ReplayParams::default().scaled(k);
    if plan_radius > 0.0 {
        p.finger_radius = plan_radius;
    }
    p.omega = c.omega;
    p.seed = c.seed;
    p.error = PerceptionError {
        max_translation: c.translation * 0.1 * k,
        max_rotation: c.rotation_deg.to_radians(),
        max_scale: c.scale,
    };
    p
}

/// Plans (with the replay's finger radius when the plan has none) and replays.
pub fn run(shape: &Shape, params: &PlanParams, c: &ReplayControls) -> Result<ReplayRun, String> {
    let rp = replay_params(shape, params.finger_radius, c);
    let replanned = params.finger_radius <= 0.0;
    let params = PlanParams {
        finger_radius: rp.finger_radius,
        ..params.clone()
    };
    let report = plan(shape, &params).map_err(|e| e.to_string())?;
    let result = replay(&report, &rp, &mut ()).map_err(|e| e.to_string())?;
    let verdict = verdict_text(&result, &rp);
    Ok(ReplayRun {
        result,
        verdict,
        finger_radius: rp.finger_radius,
        replanned,
    })
}
