//! The rapier scene of one replay: the object body, the finger discs, and the stepping loop
//! (steps 1–5 of the module doc of [`super`]).

use super::scripted::{TimedPath, SERVO_SPEED_LIMIT};
use super::{
    hulls_disjoint, Disturbance, ReplayError, ReplayOutcome, ReplayParams, ReplayResult,
    ReplaySetup,
};
use crate::input::{Outline, Shape};
use crate::kernel::TIME_TOL;
use crate::kernel::{signed_area, Vec2};
use crate::recorder::{Recorder, ReplayFrame};
use crate::verify::{Pose as VPose, TrueObject};
use parry2d::shape::{Ball, Compound, TriMesh};
use rapier2d::prelude::{
    ColliderBuilder, ColliderHandle, PhysicsWorld, Pose, RigidBodyBuilder, RigidBodyHandle,
    SharedShape, Vector as RVec,
};

/// Vertices used to draw a circle in the frames.
const CIRCLE_FRAME_VERTICES: usize = 96;
/// Iteration cap of the conservative advancement that places a finger.
const PLACEMENT_ITERATIONS: usize = 500;

fn rv(v: Vec2) -> RVec {
    RVec::new(v.x, v.y)
}

fn nv(v: RVec) -> Vec2 {
    Vec2::new(v.x, v.y)
}

/// A finger: a kinematic disc that moves along the line `end + s · normal`.
struct Finger {
    body: RigidBodyHandle,
    end: Vec2,
    normal: Vec2,
    /// Current offset along the normal (0 at the planned contact position).
    s: f64,
}

impl Finger {
    fn centre(&self) -> Vec2 {
        self.end + self.normal * self.s
    }
}

/// The object's body frame: its area centroid, outline relative to it (scaled by the error).
struct ObjectModel {
    centroid: Vec2,
    local_outline: Vec<Vec2>,
    collider: SharedShape,
}

/// Area centroid of a CCW polygon.
fn polygon_centroid(p: &[Vec2]) -> Vec2 {
    let n = p.len();
    let (mut a, mut c) = (0.0, Vec2::zeros());
    for i in 0..n {
        let (u, v) = (p[i], p[(i + 1) % n]);
        let w = u.x * v.y - v.x * u.y;
        a += w;
        c += (u + v) * w;
    }
    c / (3.0 * a)
}

fn object_model(shape: &Shape, scale: f64) -> Result<ObjectModel, ReplayError> {
    let fail = |reason: &str| ReplayError::Collider {
        shape: shape.name().to_string(),
        reason: reason.to_string(),
    };
    let k = 1.0 + scale;
    let outline = shape.outer_polygon(CIRCLE_FRAME_VERTICES);
    let centroid = match shape.outline() {
        Outline::Circle { center, .. } => *center,
        Outline::Polygon { outer, .. } => polygon_centroid(outer),
    };
    let local_outline: Vec<Vec2> = outline.iter().map(|p| (p - centroid) * k).collect();
    let collider = match shape.outline() {
        Outline::Circle { radius, .. } => SharedShape::ball(radius * k),
        Outline::Polygon { .. } => {
            let pts: Vec<RVec> = local_outline.iter().map(|&p| rv(p)).collect();
            let hull = crate::hull::convex_hull(&local_outline);
            let area = signed_area(&local_outline);
            if (signed_area(&hull) - area).abs() <= crate::kernel::CONVEX_AREA_REL_TOL * area.abs()
            {
                SharedShape::convex_hull(&pts).ok_or_else(|| fail("degenerate convex hull"))?
            } else {
                let mesh = TriMesh::from_polygon(pts).ok_or_else(|| fail("ear clipping failed"))?;
                let compound = Compound::decompose_trimesh(&mesh)
                    .ok_or_else(|| fail("convex decomposition failed"))?;
                SharedShape::new(compound)
            }
        }
    };
    Ok(ObjectModel {
        centroid,
        local_outline,
        collider,
    })
}

/// The scene of one replay.
pub(super) struct World {
    pw: PhysicsWorld,
    object: RigidBodyHandle,
    object_collider: ColliderHandle,
    model: ObjectModel,
    fingers: Vec<Finger>,
    finger_ball: Ball,
    finger_radius: f64,
    initial_pose: (Vec2, f64),
    fingers_start: Vec<Vec2>,
    shifted: Vec<usize>,
    margin: f64,
}

impl World {
    /// Builds the object at its true pose and places the fingers (steps 1–2).
    pub(super) fn new(
        setup: &ReplaySetup,
        params: &ReplayParams,
        d: &Disturbance,
    ) -> Result<Self, ReplayError> {
        let model = object_model(&setup.shape, d.scale)?;
        let mut pw = PhysicsWorld::new();
        pw.gravity = RVec::ZERO;
        pw.integration_parameters.dt = params.dt;
        pw.integration_parameters.length_unit = params.length_unit;
        // A slowly moving kinematic finger pressing a resting body must not keep a stale contact.
        pw.integration_parameters.contact_recycling = false;
        let position = model.centroid + d.translation;
        let body = RigidBodyBuilder::dynamic()
            .pose(Pose::new(rv(position), d.rotation))
            .linear_damping(params.linear_damping)
            .angular_damping(params.angular_damping)
            .can_sleep(false);
        let collider = ColliderBuilder::new(model.collider.clone())
            .density(params.areal_density)
            .friction(params.friction)
            .restitution(0.0);
        let (object, object_collider) = pw.insert(body, collider);
        let mut world = Self {
            pw,
            object,
            object_collider,
            model,
            fingers: Vec::new(),
            finger_ball: Ball::new(params.finger_radius),
            finger_radius: params.finger_radius,
            initial_pose: (position, d.rotation),
            fingers_start: Vec::new(),
            shifted: Vec::new(),
            margin: setup.margin,
        };
        world.check_queries()?;
        world.place_fingers(setup, params);
        Ok(world)
    }

    fn check_queries(&self) -> Result<(), ReplayError> {
        let c = &self.pw.colliders[self.object_collider];
        parry2d::query::distance(&Pose::IDENTITY, &self.finger_ball, c.position(), c.shape())
            .map(|_| ())
            .map_err(|_| ReplayError::Collider {
                shape: "object".into(),
                reason: "distance query unsupported".into(),
            })
    }

    /// Gap between a finger disc centred at `p` and the object, at the object's current pose.
    fn gap(&self, p: Vec2) -> f64 {
        let c = &self.pw.colliders[self.object_collider];
        parry2d::query::distance(
            &Pose::from_translation(rv(p)),
            &self.finger_ball,
            c.position(),
            c.shape(),
        )
        .map_or(f64::INFINITY, |d| d.distance)
    }

    /// How deep a finger disc centred at `p` overlaps the object (0 when it does not).
    fn penetration(&self, p: Vec2) -> f64 {
        let c = &self.pw.colliders[self.object_collider];
        match parry2d::query::contact(
            &Pose::from_translation(rv(p)),
            &self.finger_ball,
            c.position(),
            c.shape(),
            0.0,
        ) {
            Ok(Some(contact)) => (-contact.dist).max(0.0),
            _ => 0.0,
        }
    }

    /// Step 2: each finger comes in from far outside along its normal to `ω·b`, stopping at first
    /// contact if the true object is in the way.
    fn place_fingers(&mut self, setup: &ReplaySetup, params: &ReplayParams) {
        let reach = self
            .model
            .local_outline
            .iter()
            .map(|p| p.norm())
            .fold(0.0, f64::max);
        let s0 = params.omega * setup.margin;
        let tol = params.contact_tolerance;
        for (k, f) in setup.fingers.iter().enumerate() {
            let end = f.contact + f.normal * params.finger_radius;
            let mut s = s0;
            if self.penetration(end + f.normal * s0) > 0.5 * tol {
                s = s0 + 4.0 * (reach + params.finger_radius) + (end - self.initial_pose.0).norm();
            }
            for _ in 0..PLACEMENT_ITERATIONS {
                let gap = self.gap(end + f.normal * s);
                let step = (s - s0).min((gap - 0.5 * tol).max(0.0));
                if gap <= tol || step <= 0.0 {
                    break;
                }
                s -= step;
            }
            if s > s0 + crate::kernel::PLACEMENT_REL_TOL * (1.0 + s0) {
                self.shifted.push(k);
            }
            let body =
                RigidBodyBuilder::kinematic_position_based().translation(rv(end + f.normal * s));
            let collider = ColliderBuilder::ball(params.finger_radius)
                .friction(params.friction)
                .restitution(0.0);
            let (handle, _) = self.pw.insert(body, collider);
            self.fingers.push(Finger {
                body: handle,
                end,
                normal: f.normal,
                s,
            });
        }
        self.fingers_start = self.fingers.iter().map(Finger::centre).collect();
    }

    fn object_pose(&self) -> (Vec2, f64) {
        let b = &self.pw.bodies[self.object];
        (nv(b.translation()), b.rotation().angle())
    }

    /// The object's outline at its current pose.
    fn object_outline(&self) -> Vec<Vec2> {
        let (t, a) = self.object_pose();
        let (s, c) = a.sin_cos();
        self.model
            .local_outline
            .iter()
            .map(|p| t + Vec2::new(c * p.x - s * p.y, s * p.x + c * p.y))
            .collect()
    }

    fn frame(&self, time: f64) -> ReplayFrame {
        ReplayFrame {
            time,
            object: self.object_outline(),
            fingers: self.fingers.iter().map(Finger::centre).collect(),
            finger_radius: self.finger_radius,
        }
    }

    fn finger_centres(&self) -> Vec<Vec2> {
        self.fingers.iter().map(Finger::centre).collect()
    }

    /// Adds to the object's velocity what the started probes give during the step at `t`: an
    /// impulse all at once on its first step, a push `dt / duration` of it per step.
    fn apply_probes(&mut self, started: &[super::Probe], t: f64, dt: f64) {
        let (mut dv, mut dw) = (Vec2::zeros(), 0.0);
        for p in started {
            if p.duration <= 0.0 {
                if t - p.time < dt - TIME_TOL {
                    dv += p.velocity;
                    dw += p.spin;
                }
            } else if t < p.time + p.duration - TIME_TOL {
                let f = (dt.min(p.time + p.duration - t)) / p.duration;
                dv += p.velocity * f;
                dw += p.spin * f;
            }
        }
        if dv != Vec2::zeros() || dw != 0.0 {
            let b = &mut self.pw.bodies[self.object];
            b.set_linvel(b.linvel() + rv(dv), true);
            b.set_angvel(b.angvel() + dw, true);
        }
    }

    /// Puts the object at the verifier's `pose` of `object` (the same shape, unscaled), at rest.
    pub(super) fn set_pose_of(&mut self, object: &TrueObject, pose: VPose) {
        let (t, a) = self.body_pose_of(object, pose);
        let b = &mut self.pw.bodies[self.object];
        b.set_position(Pose::new(rv(t), a), true);
        b.set_linvel(RVec::ZERO, true);
        b.set_angvel(0.0, true);
        self.initial_pose = (t, a);
    }

    /// The body pose (centroid position, angle) of the verifier's `pose`: the verifier turns
    /// about its reference point `c`, the body about its centroid.
    fn body_pose_of(&self, object: &TrueObject, pose: VPose) -> (Vec2, f64) {
        (object.place(pose, self.model.centroid), pose.theta)
    }

    /// The scripted push of [`super::scripted`]: fingers held still, the object driven along
    /// `path` at the contraction speed by a clamped velocity servo, judged as a replay.
    pub(super) fn run_scripted(
        &mut self,
        params: &ReplayParams,
        object: &TrueObject,
        path: &TimedPath,
        rec: &mut dyn Recorder,
    ) -> ReplayResult {
        let dt = params.dt;
        let speed = params.contraction_speed;
        let rho = path.rho();
        let limit = SERVO_SPEED_LIMIT * speed;
        let end_time = path.length() / speed + params.settle_time;
        let max_steps = (end_time / dt).ceil() as usize;
        let mut frames = Vec::new();
        let keep = |f: ReplayFrame, frames: &mut Vec<ReplayFrame>, rec: &mut dyn Recorder| {
            rec.replay_frame(&f);
            frames.push(f);
        };
        keep(self.frame(0.0), &mut frames, rec);
        let mut rotation = 0.0;
        let mut prev_angle = self.initial_pose.1;
        let mut escaped_at = None;
        let mut steps = 0;
        while steps < max_steps {
            let t = steps as f64 * dt;
            let (target, angle_target) = self.body_pose_of(object, path.at(speed * (t + dt)));
            let (pos, _) = self.object_pose();
            // The unwrapped angle: rapier's is in (−π, π], the path's is not.
            let angle = self.initial_pose.1 + rotation;
            let mut v = (target - pos) / dt;
            let mut w = (angle_target - angle) / dt;
            let measure = v.norm() + rho * w.abs();
            if measure > limit {
                v *= limit / measure;
                w *= limit / measure;
            }
            let b = &mut self.pw.bodies[self.object];
            b.set_linvel(rv(v), true);
            b.set_angvel(w, true);
            self.pw.step();
            steps += 1;
            let time = steps as f64 * dt;
            let (_, a) = self.object_pose();
            rotation += (a - prev_angle + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            prev_angle = a;
            if hulls_disjoint(&self.object_outline(), &self.finger_centres()) {
                escaped_at = Some(time);
                break;
            }
            if params.record_every > 0 && steps % params.record_every == 0 {
                keep(self.frame(time), &mut frames, rec);
            }
        }
        let still = Disturbance {
            translation: Vec2::zeros(),
            rotation: 0.0,
            scale: 0.0,
            probes: Vec::new(),
        };
        self.finish(params, &still, escaped_at, rotation, frames, steps, rec)
    }

    /// Steps 3–5: hold with probes, contract with probes, judge.
    pub(super) fn run(
        &mut self,
        params: &ReplayParams,
        d: &Disturbance,
        rec: &mut dyn Recorder,
    ) -> ReplayResult {
        let dt = params.dt;
        let max_steps = (params.max_time / dt).ceil() as usize;
        let tol = params.contact_tolerance;
        let mut frames = Vec::new();
        let keep = |f: ReplayFrame, frames: &mut Vec<ReplayFrame>, rec: &mut dyn Recorder| {
            rec.replay_frame(&f);
            frames.push(f);
        };
        keep(self.frame(0.0), &mut frames, rec);
        let (mut next_probe, mut rest, mut rotation) = (0usize, 0.0, 0.0);
        let mut prev_angle = self.initial_pose.1;
        let mut escaped_at = None;
        let mut steps = 0;
        while steps < max_steps {
            let t = steps as f64 * dt;
            while next_probe < d.probes.len() && d.probes[next_probe].time <= t + TIME_TOL {
                next_probe += 1;
            }
            self.apply_probes(&d.probes[..next_probe], t, dt);
            let contracting = t >= params.hold_time - TIME_TOL;
            let mut all_stopped = contracting;
            for k in 0..self.fingers.len() {
                let gap = self.gap(self.fingers[k].centre());
                let f = &mut self.fingers[k];
                let at_end = f.s <= -params.overtravel + TIME_TOL;
                if gap <= tol || at_end {
                    continue;
                }
                all_stopped = false;
                if contracting {
                    let ds = (params.contraction_speed * dt)
                        .min(f.s + params.overtravel)
                        .min((gap - 0.5 * tol).max(0.0));
                    f.s -= ds;
                    let c = f.centre();
                    self.pw.bodies[f.body].set_next_kinematic_translation(rv(c));
                }
            }
            self.pw.step();
            steps += 1;
            let time = steps as f64 * dt;
            let (_, angle) = self.object_pose();
            rotation += (angle - prev_angle + std::f64::consts::PI)
                .rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            prev_angle = angle;
            if hulls_disjoint(&self.object_outline(), &self.finger_centres()) {
                escaped_at = Some(time);
                break;
            }
            if params.record_every > 0 && steps % params.record_every == 0 {
                keep(self.frame(time), &mut frames, rec);
            }
            let b = &self.pw.bodies[self.object];
            let at_rest =
                b.linvel().length() <= params.rest_speed && b.angvel().abs() <= params.rest_spin;
            let pushing = d
                .probes
                .iter()
                .any(|p| p.duration > 0.0 && t < p.time + p.duration);
            if all_stopped && at_rest && next_probe == d.probes.len() && !pushing {
                rest += dt;
                if rest >= params.settle_time - TIME_TOL {
                    break;
                }
            } else {
                rest = 0.0;
            }
        }
        self.finish(params, d, escaped_at, rotation, frames, steps, rec)
    }

    /// Step 5, shared by the replay and the scripted push: the last frame, the outcome
    /// (escaped at `escaped_at`; else immobilised when at rest with every finger touching; else
    /// stalled) and the result.
    #[allow(clippy::too_many_arguments)]
    fn finish(
        &self,
        params: &ReplayParams,
        d: &Disturbance,
        escaped_at: Option<f64>,
        rotation: f64,
        mut frames: Vec<ReplayFrame>,
        steps: usize,
        rec: &mut dyn Recorder,
    ) -> ReplayResult {
        let time = steps as f64 * params.dt;
        if frames.last().is_none_or(|f| f.time != time) {
            let f = self.frame(time);
            rec.replay_frame(&f);
            frames.push(f);
        }
        let (centre, angle) = self.object_pose();
        let displacement = (centre - self.initial_pose.0).norm();
        let in_contact: Vec<bool> = self
            .fingers
            .iter()
            .map(|f| self.gap(f.centre()) <= params.contact_tolerance)
            .collect();
        let b = &self.pw.bodies[self.object];
        let at_rest =
            b.linvel().length() <= params.rest_speed && b.angvel().abs() <= params.rest_spin;
        let outcome = match escaped_at {
            Some(time) => ReplayOutcome::Escaped {
                displacement,
                rotation,
                time,
            },
            None if at_rest && in_contact.iter().all(|&c| c) => ReplayOutcome::Immobilised {
                displacement,
                rotation,
            },
            None => ReplayOutcome::Stalled {
                displacement,
                rotation,
            },
        };
        ReplayResult {
            outcome,
            frames,
            final_pose: (centre, angle),
            initial_pose: self.initial_pose,
            disturbance: d.clone(),
            fingers_start: self.fingers_start.clone(),
            fingers_final: self.finger_centres(),
            shifted_fingers: self.shifted.clone(),
            in_contact,
            margin: self.margin,
            sim_time: time,
            steps,
        }
    }
}
