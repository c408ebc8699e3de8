//! Physics replay (issue 5): ω = 0 immobilises every Table 2 target; seeds give bit-identical
//! replays; bad configurations escape; loose cages (large ω) escape under probes while tight
//! ones hold; the recorder sees every frame; the experiments' bookkeeping is consistent.

use caging_planner::input::{builtin, Shape};
use caging_planner::plan::{plan, PlanParams, PlanReport};
use caging_planner::recorder::{Recorder, ReplayFrame};
use caging_planner::replay::experiment::{resolution, table2_on, ResolutionParams, Table2Params};
use caging_planner::replay::{
    replay, replay_setup, replay_trials, replay_with_disturbance, Disturbance, FingerTarget,
    PerceptionError, Probe, ProbeParams, ReplayError, ReplayOutcome, ReplayParams, ReplaySetup,
};
use caging_planner::Vec2;

fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

fn planned(shape: &Shape, r: f64) -> PlanReport {
    plan(
        shape,
        &PlanParams {
            finger_radius: r,
            ..PlanParams::default()
        },
    )
    .unwrap()
}

fn quiet(omega: f64) -> ReplayParams {
    ReplayParams {
        omega,
        probes: ProbeParams::none(),
        error: PerceptionError::none(),
        ..ReplayParams::default()
    }
}

fn targets() -> Vec<Shape> {
    vec![
        builtin::rectangle(),
        builtin::cylinder(),
        builtin::polygon(),
    ]
}

#[test]
fn omega_zero_without_error_immobilises_every_table2_target() {
    for shape in targets() {
        let report = planned(&shape, 0.01);
        let r = replay(&report, &quiet(0.0), &mut ()).unwrap();
        assert!(
            matches!(r.outcome, ReplayOutcome::Immobilised { .. }),
            "{}: {}",
            shape.name(),
            r.outcome
        );
        assert!(
            r.outcome.displacement() < 1e-3,
            "{}: {}",
            shape.name(),
            r.outcome
        );
        assert!(r.in_contact.iter().all(|&c| c));
        assert!(
            r.shifted_fingers.is_empty(),
            "{}: fingers start at contact, not inside",
            shape.name()
        );
    }
}

#[test]
fn small_omega_contracts_onto_the_object_and_immobilises_it() {
    for shape in targets() {
        let report = planned(&shape, 0.01);
        let r = replay(&report, &quiet(0.125), &mut ()).unwrap();
        assert!(
            matches!(r.outcome, ReplayOutcome::Immobilised { .. }),
            "{}: {}",
            shape.name(),
            r.outcome
        );
        let b = report.plan().unwrap().margin;
        // Every finger started ω·b outside its contact position and closed onto it.
        for (k, f) in report.plan().unwrap().fingers.iter().enumerate() {
            let start = f.contact + f.normal * (0.01 + 0.125 * b);
            assert!((r.fingers_start[k] - start).norm() < 1e-12);
            assert!(
                (r.fingers_final[k] - (f.contact + f.normal * 0.01)).norm() < 2e-3,
                "{}: finger {k}",
                shape.name()
            );
        }
    }
}

#[test]
fn same_seed_gives_bit_identical_final_poses_and_different_seeds_differ() {
    let report = planned(&builtin::polygon(), 0.01);
    let params = ReplayParams {
        omega: 0.25,
        error: PerceptionError::table2(),
        seed: 42,
        ..ReplayParams::default()
    };
    let a = replay(&report, &params, &mut ()).unwrap();
    let b = replay(&report, &params, &mut ()).unwrap();
    assert_eq!(a.final_pose.0.x.to_bits(), b.final_pose.0.x.to_bits());
    assert_eq!(a.final_pose.0.y.to_bits(), b.final_pose.0.y.to_bits());
    assert_eq!(a.final_pose.1.to_bits(), b.final_pose.1.to_bits());
    assert_eq!(a.steps, b.steps);
    assert_eq!(a.frames, b.frames);
    let c = replay(&report, &ReplayParams { seed: 43, ..params }, &mut ()).unwrap();
    assert_ne!(a.final_pose.0.x.to_bits(), c.final_pose.0.x.to_bits());
}

#[test]
fn parallel_trials_do_not_depend_on_the_thread_count() {
    let setup = ReplaySetup::from_report(&planned(&builtin::rectangle(), 0.01)).unwrap();
    let params = ReplayParams {
        omega: 0.5,
        error: PerceptionError::table2(),
        seed: 7,
        ..ReplayParams::default()
    };
    let one = replay_trials(&setup, &params, 6, 1).unwrap();
    let two = replay_trials(&setup, &params, 6, 2).unwrap();
    for (a, b) in one.iter().zip(&two) {
        assert_eq!(a.final_pose.0.x.to_bits(), b.final_pose.0.x.to_bits());
        assert_eq!(a.final_pose.1.to_bits(), b.final_pose.1.to_bits());
        assert_eq!(a.outcome, b.outcome);
    }
}

#[test]
fn all_fingers_on_one_side_escape() {
    // Three fingers on the bottom side of the square: no closure, nothing stops an upward push.
    let shape = builtin::rectangle();
    let fingers = [-0.03, 0.0, 0.03]
        .map(|x| FingerTarget {
            contact: v(x, -0.05),
            normal: v(0.0, -1.0),
        })
        .to_vec();
    let setup = ReplaySetup {
        shape,
        fingers,
        margin: 0.02,
    };
    let r = replay_setup(
        &setup,
        &ReplayParams {
            omega: 0.0,
            ..ReplayParams::default()
        },
        &mut (),
    )
    .unwrap();
    assert!(r.outcome.escaped(), "{}", r.outcome);
}

#[test]
fn three_fingers_around_one_corner_let_the_square_go() {
    // Two fingers on the right side, one on the top: the square slides out to the lower left.
    let shape = builtin::rectangle();
    let fingers = vec![
        FingerTarget {
            contact: v(0.05, 0.0),
            normal: v(1.0, 0.0),
        },
        FingerTarget {
            contact: v(0.05, 0.04),
            normal: v(1.0, 0.0),
        },
        FingerTarget {
            contact: v(0.0, 0.05),
            normal: v(0.0, 1.0),
        },
    ];
    let setup = ReplaySetup {
        shape,
        fingers,
        margin: 0.02,
    };
    let escaped = replay_trials(
        &setup,
        &ReplayParams {
            omega: 0.0,
            ..ReplayParams::default()
        },
        8,
        2,
    )
    .unwrap()
    .iter()
    .filter(|r| r.outcome.escaped())
    .count();
    assert!(escaped >= 1, "probes in many directions find the open side");
}

#[test]
fn a_loose_cage_escapes_and_a_tight_one_holds_under_the_same_probes() {
    // Four fingers at the square's side midpoints. Far out (0.059 m beyond contact) the gap
    // between neighbours is wider than the square's diagonal; at ω·b = 1/10 of b it is not.
    let shape = builtin::rectangle();
    let fingers = [v(1.0, 0.0), v(0.0, 1.0), v(-1.0, 0.0), v(0.0, -1.0)]
        .map(|n| FingerTarget {
            contact: n * 0.05,
            normal: n,
        })
        .to_vec();
    let loose = ReplaySetup {
        shape: shape.clone(),
        fingers: fingers.clone(),
        margin: 0.06,
    };
    let params = ReplayParams {
        omega: 0.99,
        ..ReplayParams::default()
    };
    let out = replay_trials(&loose, &params, 10, 2).unwrap();
    assert!(
        out.iter().any(|r| r.outcome.escaped()),
        "a gap wider than the square's side lets it out"
    );
    let tight = ReplaySetup {
        shape,
        fingers,
        margin: 0.06,
    };
    let out = replay_trials(
        &tight,
        &ReplayParams {
            omega: 0.1,
            ..params
        },
        10,
        2,
    )
    .unwrap();
    assert!(out.iter().all(|r| !r.outcome.escaped()));
}

#[derive(Default)]
struct Collect {
    frames: Vec<ReplayFrame>,
    verdicts: Vec<String>,
}

impl caging_planner::search::SearchObserver for Collect {}
impl caging_planner::etplanning::AttemptObserver for Collect {}
impl Recorder for Collect {
    fn replay_frame(&mut self, f: &ReplayFrame) {
        self.frames.push(f.clone());
    }
    fn replay_verdict(&mut self, v: &str) {
        self.verdicts.push(v.to_string());
    }
}

#[test]
fn the_recorder_gets_every_kept_frame_and_the_verdict() {
    let report = planned(&builtin::cylinder(), 0.01);
    let mut rec = Collect::default();
    let r = replay(&report, &ReplayParams::default(), &mut rec).unwrap();
    assert_eq!(rec.frames, r.frames);
    assert!(r.frames.len() > 10);
    assert!(r.frames.windows(2).all(|w| w[0].time < w[1].time));
    assert_eq!(r.frames.last().unwrap().time, r.sim_time);
    assert_eq!(rec.verdicts.len(), 1);
    assert!(
        rec.verdicts[0].starts_with(r.outcome.name()),
        "{}",
        rec.verdicts[0]
    );
    // The object outline of the first frame is the cylinder at its true pose.
    for p in &r.frames[0].object {
        assert!((p.norm() - 0.05).abs() < 1e-12);
    }
}

#[test]
fn perception_error_moves_the_true_object_within_its_bounds() {
    let report = planned(&builtin::rectangle(), 0.01);
    let error = PerceptionError {
        max_translation: 0.004,
        max_rotation: 0.05,
        max_scale: 0.02,
    };
    for seed in 0..10 {
        let r = replay(
            &report,
            &ReplayParams {
                error: error.clone(),
                seed,
                ..quiet(0.25)
            },
            &mut (),
        )
        .unwrap();
        let d = &r.disturbance;
        assert!(d.translation.norm() <= 0.004 && d.rotation.abs() <= 0.05 && d.scale.abs() <= 0.02);
        assert!(
            (r.initial_pose.0 - d.translation).norm() < 1e-15,
            "the square's centroid is the origin"
        );
        assert!(!r.outcome.escaped(), "seed {seed}: {}", r.outcome);
    }
}

#[test]
fn a_finger_whose_start_is_inside_the_true_object_starts_at_first_contact() {
    let shape = builtin::rectangle();
    let fingers = [v(1.0, 0.0), v(0.0, 1.0), v(-1.0, 0.0), v(0.0, -1.0)]
        .map(|n| FingerTarget {
            contact: n * 0.05,
            normal: n,
        })
        .to_vec();
    let setup = ReplaySetup {
        shape,
        fingers,
        margin: 0.06,
    };
    // The true square is 10 % larger: every finger's planned start (0.6 mm out) is inside it.
    let params = ReplayParams {
        omega: 0.01,
        error: PerceptionError {
            max_scale: 0.1,
            ..PerceptionError::none()
        },
        ..quiet(0.01)
    };
    let r = (0..20)
        .map(|seed| {
            replay_setup(
                &setup,
                &ReplayParams {
                    seed,
                    ..params.clone()
                },
                &mut (),
            )
            .unwrap()
        })
        .find(|r| r.disturbance.scale > 0.05)
        .expect("a seed with a larger object");
    assert_eq!(r.shifted_fingers, vec![0, 1, 2, 3]);
    let half = 0.05 * (1.0 + r.disturbance.scale);
    for p in &r.fingers_start {
        let gap = p.x.abs().max(p.y.abs()) - half - 0.01;
        assert!(
            (0.0..6e-4).contains(&gap),
            "placed at first contact: gap {gap}"
        );
    }
    assert!(!r.outcome.escaped());
}

#[test]
fn concave_objects_get_a_compound_body_that_cages_like_the_outline() {
    // An L shape: its pocket must not be filled in (a finger in the pocket touches the inner corner).
    let l = Shape::polygon(
        "L",
        "m",
        vec![
            v(0., 0.),
            v(0.1, 0.),
            v(0.1, 0.04),
            v(0.04, 0.04),
            v(0.04, 0.1),
            v(0., 0.1),
        ],
    )
    .unwrap();
    let fingers = vec![
        FingerTarget {
            contact: v(0.05, 0.0),
            normal: v(0.0, -1.0),
        },
        FingerTarget {
            contact: v(0.07, 0.04),
            normal: v(0.0, 1.0),
        },
        FingerTarget {
            contact: v(0.04, 0.07),
            normal: v(1.0, 0.0),
        },
        FingerTarget {
            contact: v(0.0, 0.05),
            normal: v(-1.0, 0.0),
        },
    ];
    let setup = ReplaySetup {
        shape: l,
        fingers,
        margin: 0.02,
    };
    let r = replay_setup(&setup, &quiet(0.5), &mut ()).unwrap();
    assert!(
        matches!(r.outcome, ReplayOutcome::Immobilised { .. }),
        "{}",
        r.outcome
    );
    // The pocket fingers reached their contacts: the body is not the convex hull.
    assert!(
        (r.fingers_final[1] - v(0.07, 0.05)).norm() < 1e-3,
        "{:?}",
        r.fingers_final[1]
    );
    assert!(
        (r.fingers_final[2] - v(0.05, 0.07)).norm() < 1e-3,
        "{:?}",
        r.fingers_final[2]
    );
}

#[test]
fn bad_parameters_and_missing_plans_are_typed_errors() {
    let report = planned(&builtin::rectangle(), 0.01);
    for bad in [
        ReplayParams {
            finger_radius: 0.0,
            ..ReplayParams::default()
        },
        ReplayParams {
            omega: 1.0,
            ..ReplayParams::default()
        },
        ReplayParams {
            dt: f64::NAN,
            ..ReplayParams::default()
        },
        ReplayParams {
            error: PerceptionError {
                max_translation: -1.0,
                ..PerceptionError::none()
            },
            ..ReplayParams::default()
        },
    ] {
        assert!(matches!(
            replay(&report, &bad, &mut ()),
            Err(ReplayError::Params(_))
        ));
    }
    // A plan with only 3 fingers required and no 4-finger fallback on a square: no cage.
    let none = plan(
        &builtin::rectangle(),
        &PlanParams {
            max_fingers: 3,
            ..PlanParams::default()
        },
    )
    .unwrap();
    if none.plan().is_none() {
        assert_eq!(
            replay(&none, &ReplayParams::default(), &mut ()).unwrap_err(),
            ReplayError::NoPlan
        );
    }
}

#[test]
fn table2_success_never_falls_as_omega_shrinks() {
    let params = Table2Params {
        trials: 6,
        threads: 2,
        ..Table2Params::default()
    };
    let rows = table2_on(&targets(), &params).unwrap();
    assert_eq!(rows.len(), 3);
    for row in &rows {
        assert_eq!(row.cells.len(), 5);
        for w in row.cells.windows(2) {
            assert!(
                w[1].tally.success_rate() >= w[0].tally.success_rate(),
                "{}: {:?}",
                row.target,
                row.cells
            );
        }
        let last = &row.cells[4].tally;
        assert!(last.pass(), "{} at ω = 1/10: {:?}", row.target, last);
        assert_eq!(last.trials, 6);
        assert_eq!(last.escaped + last.immobilised + last.stalled, 6);
    }
}

#[test]
fn resolution_rows_count_their_trials_and_fine_resolutions_succeed() {
    let params = ResolutionParams {
        px_per_cm: vec![1.0, 10.0],
        trials: 4,
        threads: 2,
        ..ResolutionParams::default()
    };
    let rows = resolution(&builtin::polygon(), &params).unwrap();
    assert_eq!(rows.len(), 2);
    assert!(rows[1].boundary_points > 5.0 * rows[0].boundary_points);
    for r in &rows {
        let t = &r.tally;
        assert_eq!(t.trials, 4);
        assert_eq!(t.escaped + t.immobilised + t.stalled + t.unplanned, 4);
    }
    assert!(rows[1].tally.pass(), "{:?}", rows[1]);
    let px = Shape::polygon("p", "px", builtin::polygon().outer_polygon(0)).unwrap();
    assert!(matches!(
        resolution(&px, &params),
        Err(ReplayError::Params(_))
    ));
}

#[test]
fn the_square_at_omega_one_half_is_caged_in_translation_but_not_in_rotation() {
    // Table 2's rectangle with its planned 4 fingers at ω = 1/2: the fingers start 0.03 m out,
    // the pair slacks stay positive (a translational cage), yet the square turned by 45° slides
    // out diagonally between two fingers (gap 0.107 m > side 0.1 m). The same push without the
    // turn is stopped. Random probes rarely find this ±4° path; this scripted one does.
    let report = planned(&builtin::rectangle(), 0.01);
    let setup = ReplaySetup::from_report(&report).unwrap();
    assert_eq!(setup.fingers.len(), 4);
    let fingers = &report.plan().unwrap().fingers;
    let diagonal = (fingers[0].normal + fingers[1].normal).normalize();
    let push = |rotation: f64| Disturbance {
        translation: Vec2::zeros(),
        rotation,
        scale: 0.0,
        probes: vec![Probe {
            time: 0.0,
            duration: 0.0,
            velocity: diagonal * 0.3,
            spin: 0.0,
        }],
    };
    let params = ReplayParams {
        omega: 0.5,
        ..ReplayParams::default()
    };
    let turned =
        replay_with_disturbance(&setup, &params, &push(std::f64::consts::FRAC_PI_4), &mut ())
            .unwrap();
    assert!(turned.outcome.escaped(), "{}", turned.outcome);
    assert!(turned.shifted_fingers.is_empty());
    let straight = replay_with_disturbance(&setup, &params, &push(0.0), &mut ()).unwrap();
    assert!(!straight.outcome.escaped(), "{}", straight.outcome);
    // At ω = 1/4 the turned square does not even fit between the fingers' start positions: the
    // same turned push that escapes at ω = 1/2 is held.
    let tight = replay_with_disturbance(
        &setup,
        &ReplayParams {
            omega: 0.25,
            ..params
        },
        &push(std::f64::consts::FRAC_PI_4),
        &mut (),
    )
    .unwrap();
    assert!(!tight.outcome.escaped(), "{}", tight.outcome);
}

/// Replay parameters are checked all at once, each problem typed and named by its field (never
/// by a command-line flag).
#[test]
fn replay_validation_reports_every_problem_at_once() {
    use caging_planner::replay::ReplayProblem;
    let bad = ReplayParams {
        omega: 1.5,
        dt: -1.0,
        probes: ProbeParams {
            max_speed: f64::NAN,
            ..ProbeParams::default()
        },
        error: PerceptionError {
            max_scale: 0.7,
            ..PerceptionError::none()
        },
        ..ReplayParams::default()
    };
    let Err(ReplayError::Params(problems)) = bad.validate() else {
        panic!("invalid parameters accepted");
    };
    assert_eq!(problems.len(), 4, "{problems:?}");
    assert_eq!(
        problems[0],
        ReplayProblem::NotPositive {
            name: "dt",
            value: -1.0
        }
    );
    assert_eq!(
        problems[1],
        ReplayProblem::NotBelow {
            name: "omega",
            value: 1.5,
            limit: 1.0
        }
    );
    assert_eq!(
        problems[2],
        ReplayProblem::NotBelow {
            name: "error.max_scale",
            value: 0.7,
            limit: 0.5
        }
    );
    assert!(
        matches!(problems[3], ReplayProblem::Negative { name: "probes.max_speed", value } if value.is_nan()),
        "{:?}",
        problems[3]
    );
    let text = ReplayError::Params(problems).to_string();
    assert!(!text.contains("--"), "no flag names: {text}");
    for name in ["dt", "omega", "error.max_scale", "probes.max_speed"] {
        assert!(text.contains(name), "{name} in {text}");
    }
    assert!(ReplayParams::default().validate().is_ok());
}

/// The rectangle of Table 2 at ω = 1/2: above its `ω* ≈ 0.41` the verifier certifies an
/// escape (turn, then slide); the scripted push along that path, with the fingers held at the
/// replay's start, takes the object out in rapier too. The same push along a path that slides
/// straight through a finger (not free) is blocked: the servo does not tunnel, so the check
/// can fail.
#[test]
fn a_certified_escape_path_pushes_the_object_out_and_a_blocked_path_does_not() {
    use caging_planner::replay::push_along_path;
    use caging_planner::verify::{verify, Pose, TrueObject, Verdict, VerifyParams};
    let shape = builtin::rectangle();
    let r = 0.01;
    let report = planned(&shape, r);
    let plan = report.plan().unwrap();
    let omega = 0.5;
    let fingers: Vec<Vec2> = plan
        .fingers
        .iter()
        .map(|f| f.position + f.normal * (omega * plan.margin))
        .collect();
    let object = TrueObject::new(&shape);
    let v = verify(
        &object,
        &fingers,
        r,
        Pose::default(),
        &VerifyParams::default(),
    )
    .unwrap();
    let Verdict::Escapes { path } = &v.verdict else {
        panic!(
            "ω = 1/2 must be a certified escape, got {}",
            v.verdict.name()
        );
    };
    assert!(
        path.iter().any(|p| p.theta.abs() > 0.05),
        "the rectangle's escape turns: {path:?}"
    );
    let setup = ReplaySetup::from_report(&report).unwrap();
    let params = ReplayParams {
        finger_radius: r,
        ..quiet(omega)
    };
    let out = push_along_path(&setup, &params, &object, path, &mut ()).unwrap();
    assert!(out.outcome.escaped(), "{}", out.outcome);
    // Deterministic: the same push twice is bit-identical.
    let again = push_along_path(&setup, &params, &object, path, &mut ()).unwrap();
    assert_eq!(out.outcome, again.outcome);
    assert_eq!(out.final_pose, again.final_pose);

    // Not free: straight towards the finger with the largest x, without turning.
    let k = (0..fingers.len())
        .max_by(|&a, &b| fingers[a].x.total_cmp(&fingers[b].x))
        .unwrap();
    let through = [Pose::default(), Pose::new(4.0 * fingers[k].x, 0.0, 0.0)];
    let blocked = push_along_path(&setup, &params, &object, &through, &mut ()).unwrap();
    assert!(!blocked.outcome.escaped(), "{}", blocked.outcome);
    assert!(
        blocked.final_pose.0.x < fingers[k].x,
        "the object stays on the near side of the finger: {:?}",
        blocked.final_pose
    );
    // A bad path is a typed error.
    assert!(matches!(
        push_along_path(&setup, &params, &object, &[], &mut ()),
        Err(ReplayError::Params(_))
    ));
}
