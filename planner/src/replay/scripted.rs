//! A scripted push along a certified escape path (issue 9, DESIGN §6.2 and §7): the physics
//! check of an `escapes` verdict.
//!
//! The verifier's path is a list of poses `(x, y, θ)` of the object (translation, and rotation
//! about the verifier's reference point), joined by straight lines in `(x, y, θ)`, every pose on
//! it free. Here the fingers are placed as in a replay (step 2 of [`super`]: `ω·b` out along
//! their normals) and then **held still**; the object, a dynamic rapier body, is driven along
//! the path by a velocity servo:
//!
//! 1. the path is parametrised by its length `s = Σ |Δt| + ρ |Δθ|` (`ρ` the verifier's radius of
//!    the object about its reference point, so a turn costs what its farthest point travels) and
//!    travelled at the fingers' contraction speed `v`: the target pose at time `t` is the path's
//!    pose at `s = v t`;
//! 2. every step the object's velocity is set to what reaches the next step's target,
//!    `(target(t + dt) − pose) / dt`, clamped to `SERVO_SPEED_LIMIT · v` (in the same
//!    `|Δt| + ρ|Δθ|` measure), so a finger in the way stops the object instead of being tunnelled
//!    through: rapier's contacts, not the script, decide whether it passes;
//! 3. the verdict is the replay's: *escaped* once the object's hull and the finger polygon are
//!    separated by a line; otherwise, once the path's time plus `settle_time` has passed with the
//!    object not out, *stalled* (the push was blocked).
//!
//! A certified escape whose push is blocked means the physics and the certificate disagree; the
//! table shows it instead of hiding it.

use super::world::World;
use super::{Disturbance, ReplayError, ReplayParams, ReplayProblem, ReplayResult, ReplaySetup};
use crate::recorder::Recorder;
use crate::verify::{Pose, TrueObject};

/// The servo's speed limit, as a multiple of the path speed: room to catch up after a graze,
/// small enough that a step moves the object a fraction of a finger radius.
pub const SERVO_SPEED_LIMIT: f64 = 4.0;

/// A path sampled by length: cumulative `s` at each waypoint.
#[derive(Clone, Debug)]
pub(super) struct TimedPath {
    poses: Vec<Pose>,
    s: Vec<f64>,
    rho: f64,
}

impl TimedPath {
    fn new(poses: &[Pose], rho: f64) -> Self {
        let mut s = Vec::with_capacity(poses.len());
        let mut acc = 0.0;
        for (k, p) in poses.iter().enumerate() {
            if k > 0 {
                acc += pose_distance(&poses[k - 1], p, rho);
            }
            s.push(acc);
        }
        Self {
            poses: poses.to_vec(),
            s,
            rho,
        }
    }

    /// Total length.
    pub(super) fn length(&self) -> f64 {
        self.s.last().copied().unwrap_or(0.0)
    }

    /// `ρ` of the length measure.
    pub(super) fn rho(&self) -> f64 {
        self.rho
    }

    /// The pose at length `s` (clamped to the path).
    pub(super) fn at(&self, s: f64) -> Pose {
        let n = self.poses.len();
        if s <= 0.0 || n == 1 {
            return self.poses[0];
        }
        if s >= self.length() {
            return self.poses[n - 1];
        }
        let k = self.s.partition_point(|&x| x <= s).clamp(1, n - 1);
        let (a, b) = (self.poses[k - 1], self.poses[k]);
        let span = self.s[k] - self.s[k - 1];
        let f = if span > 0.0 {
            (s - self.s[k - 1]) / span
        } else {
            1.0
        };
        Pose::new(
            a.x + (b.x - a.x) * f,
            a.y + (b.y - a.y) * f,
            a.theta + (b.theta - a.theta) * f,
        )
    }
}

/// `|Δt| + ρ|Δθ|` between two poses.
pub(super) fn pose_distance(a: &Pose, b: &Pose, rho: f64) -> f64 {
    (b.x - a.x).hypot(b.y - a.y) + rho * (b.theta - a.theta).abs()
}

/// Pushes the true object of `setup` along `path` (poses of `object`, the verifier's model of
/// the same shape, the first one the start) with the fingers held at their replay start
/// (`params.omega`, no perception error, no probes). `finger_radius` is `params.finger_radius`.
pub fn push_along_path(
    setup: &ReplaySetup,
    params: &ReplayParams,
    object: &TrueObject,
    path: &[Pose],
    rec: &mut dyn Recorder,
) -> Result<ReplayResult, ReplayError> {
    super::check_setup(setup, params)?;
    let finite = |p: &Pose| p.x.is_finite() && p.y.is_finite() && p.theta.is_finite();
    if path.is_empty() || !path.iter().all(finite) {
        return Err(ReplayError::Params(vec![ReplayProblem::BadPath(
            path.len(),
        )]));
    }
    let still = Disturbance {
        translation: crate::kernel::Vec2::zeros(),
        rotation: 0.0,
        scale: 0.0,
        probes: Vec::new(),
    };
    let timed = TimedPath::new(path, object.rho(params.finger_radius));
    let mut world = World::new(setup, params, &still)?;
    world.set_pose_of(object, path[0]);
    let result = world.run_scripted(params, object, &timed, rec);
    rec.replay_verdict(&format!(
        "Scripted push along the certified escape path ({} waypoints, length {:.4}): {}.",
        path.len(),
        timed.length(),
        result.outcome
    ));
    Ok(result)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timed_path_interpolates_by_length() {
        let path = [
            Pose::new(0.0, 0.0, 0.0),
            Pose::new(1.0, 0.0, 0.0),
            Pose::new(1.0, 0.0, 0.5),
        ];
        let t = TimedPath::new(&path, 2.0);
        assert_eq!(t.length(), 2.0);
        assert_eq!(t.at(0.5), Pose::new(0.5, 0.0, 0.0));
        assert_eq!(t.at(1.5), Pose::new(1.0, 0.0, 0.25));
        assert_eq!(t.at(5.0), path[2]);
        assert_eq!(t.at(-1.0), path[0]);
    }
}
