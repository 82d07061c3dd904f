//! First closed loop of the whole-body controller (issue 4): models/scenes/flat.xml in MuJoCo,
//! the robot on both feet from the `walk_start` keyframe (feet 12 cm apart), the controller at 500 Hz on the
//! ground-truth state (qpos, qvel) — no estimator, no gait.

use mujoco_rs::prelude::*;
use nalgebra::Vector2;
use slipwalk::model::{ModelTerms, RobotModel, Vector7};
use slipwalk::params::RobotParams;
use slipwalk::wbc::{PointReference, Wbc, WbcCommand, WbcParams};
use slipwalk_tests::models_dir;

const CONTROL_PERIOD: f64 = 0.002;

struct Plant {
    model: MjModel,
}

impl Plant {
    fn flat() -> Self {
        let path = models_dir().join("scenes/flat.xml");
        Self {
            model: slipwalk_tests::load_scene_for_motors(&path),
        }
    }
}

/// Runs `seconds` of closed loop with `reference(t)` as the CoM task; returns the samples of
/// (time, CoM reference, MuJoCo's CoM) per control tick.
fn run(
    plant: &Plant,
    params: WbcParams,
    seconds: f64,
    reference: impl Fn(f64, Vector2<f64>) -> PointReference,
) -> Vec<(f64, Vector2<f64>, Vector2<f64>)> {
    let model = &plant.model;
    let mut data = model.make_data();
    let key = model
        .name_to_id(MjtObjBase::mjOBJ_KEY, "walk_start")
        .expect("walk_start keyframe");
    data.reset_keyframe(key).unwrap();
    data.forward();
    let torso = model.name_to_id(MjtObjBase::mjOBJ_BODY, "torso").unwrap();
    let actuators = ["hip_r", "knee_r", "hip_l", "knee_l"]
        .map(|n| model.name_to_id(MjtObjBase::mjOBJ_ACTUATOR, n).unwrap());
    let robot = RobotModel::new(&RobotParams::table2()).unwrap();
    let mut wbc = Wbc::new(params).unwrap();
    let mut terms = ModelTerms::default();
    let substeps = (CONTROL_PERIOD / model.opt().timestep).round() as usize;
    let com_of = |data: &MjData<&MjModel>| {
        let c = data.subtree_com()[torso];
        Vector2::new(c[0], c[2])
    };
    let com0 = com_of(&data);
    let mut samples = Vec::new();
    let ticks = (seconds / CONTROL_PERIOD).round() as usize;
    for tick in 0..ticks {
        let t = tick as f64 * CONTROL_PERIOD;
        let q = Vector7::from_column_slice(data.qpos());
        let qd = Vector7::from_column_slice(data.qvel());
        robot.compute(&q, &qd, &mut terms).unwrap();
        let r = reference(t, com0);
        let command = WbcCommand {
            stance: [true, true],
            com: r,
            swing: None,
            posture: [0.0; 3],
            slopes: [0.0; 2],
            quick_knees: false,
        };
        let out = wbc
            .solve(&terms, &command)
            .unwrap_or_else(|e| panic!("tick {tick}: {e}"));
        for (a, tau) in actuators.iter().zip(out.torque) {
            data.ctrl_mut()[*a] = tau;
        }
        for _ in 0..substeps {
            data.step();
        }
        samples.push((t + CONTROL_PERIOD, r.position, com_of(&data)));
    }
    samples
}

fn at_rest(_: f64, com0: Vector2<f64>) -> PointReference {
    PointReference {
        position: com0,
        ..Default::default()
    }
}

#[test]
fn stands_for_five_seconds_with_little_com_drift() {
    let plant = Plant::flat();
    let samples = run(
        &plant,
        WbcParams::for_robot(&RobotParams::table2()),
        5.0,
        at_rest,
    );
    let com0 = samples[0].1;
    let drift = samples
        .iter()
        .map(|(_, _, com)| (com - com0).norm())
        .fold(0.0, f64::max);
    println!("max CoM drift over 5 s: {:.3} mm", drift * 1e3);
    assert!(drift < 0.005, "CoM drifted {drift} m");
}

/// The sway is vertical (a squat, ±3 cm about 3 cm below the start, which is near the legs'
/// reach): a ±3 cm fore-aft sway at 1 Hz would put the ZMP of a point-footed robot at
/// ±3 cm · (1 + z ω²/g) ≈ ±7.8 cm, beyond the 12 cm-wide support.
#[test]
fn tracks_a_com_sway_of_3_cm_at_1_hz() {
    let plant = Plant::flat();
    let w = 2.0 * std::f64::consts::PI;
    let sway = move |t: f64, com0: Vector2<f64>| PointReference {
        position: com0 + Vector2::new(0.0, 0.03 * ((w * t).cos() - 1.0)),
        velocity: Vector2::new(0.0, -0.03 * w * (w * t).sin()),
        acceleration: Vector2::new(0.0, -0.03 * w * w * (w * t).cos()),
    };
    let samples = run(
        &plant,
        WbcParams::for_robot(&RobotParams::table2()),
        4.0,
        sway,
    );
    let error = samples
        .iter()
        .filter(|(t, _, _)| *t > 0.5)
        .map(|(_, r, com)| (com - r).norm())
        .fold(0.0, f64::max);
    let amplitude = samples
        .iter()
        .map(|(_, _, com)| (com.y - samples[0].1.y).abs() / 2.0)
        .fold(0.0, f64::max);
    println!(
        "sway: max tracking error {:.3} mm, amplitude {:.1} mm",
        error * 1e3,
        amplitude * 1e3
    );
    assert!(error < 0.005, "tracking error {error} m");
    assert!(amplitude > 0.025, "the CoM did not sway ({amplitude} m)");
}

/// The model terms at keyframe `walk_start` of the flat scene (at rest on both feet).
fn walk_start_terms() -> ModelTerms {
    let plant = Plant::flat();
    let model = &plant.model;
    let mut data = model.make_data();
    let key = model
        .name_to_id(MjtObjBase::mjOBJ_KEY, "walk_start")
        .unwrap();
    data.reset_keyframe(key).unwrap();
    data.forward();
    let robot = RobotModel::new(&RobotParams::table2()).unwrap();
    let q = Vector7::from_column_slice(data.qpos());
    let qd = Vector7::from_column_slice(data.qvel());
    robot.terms(&q, &qd).unwrap()
}

/// A CoM acceleration that needs more torque than a 1.5 N·m limit: the torques sit exactly at
/// the limit and the CoM accelerates toward the request as far as they allow.
#[test]
fn torque_limit_is_exact_when_the_request_exceeds_it() {
    let terms = walk_start_terms();
    let limit = 1.5;
    let mut params = WbcParams::for_robot(&RobotParams::table2());
    params.torque_limit = limit;
    let mut wbc = Wbc::new(params).unwrap();
    // Upward CoM acceleration of 8 m/s² (the §4.1 limit): standing alone needs more than 1.5 N·m
    // at the knees once the push is added.
    let command = WbcCommand {
        stance: [true, true],
        com: PointReference {
            position: terms.com.position,
            velocity: Vector2::zeros(),
            acceleration: Vector2::new(0.0, 8.0),
        },
        swing: None,
        posture: [0.0; 3],
        slopes: [0.0; 2],
        quick_knees: false,
    };
    let out = wbc.solve(&terms, &command).unwrap().clone();
    let max = out.torque.iter().map(|t| t.abs()).fold(0.0, f64::max);
    println!("torques {:?}", out.torque);
    assert!(
        max <= limit + 1e-9,
        "torque {max} exceeds the limit {limit}"
    );
    assert!(max >= limit - 1e-6, "no joint at the limit (max {max})");
    let qdd = Vector7::from_column_slice(&out.qdd);
    let achieved = terms.com.jacobian * qdd + terms.com.jdot_qdot;
    println!("requested CoM acceleration 8 m/s² up, achieved {achieved:?}");
    assert!(
        achieved.y > 0.0 && achieved.y < 8.0,
        "achieved {achieved:?}"
    );
    // Unlimited, the same request is met exactly.
    let mut wbc = Wbc::new(WbcParams::for_robot(&RobotParams::table2())).unwrap();
    let free = wbc.solve(&terms, &command).unwrap().clone();
    let qdd = Vector7::from_column_slice(&free.qdd);
    let met = terms.com.jacobian * qdd + terms.com.jdot_qdot;
    assert!((met - Vector2::new(0.0, 8.0)).norm() < 1e-6, "met {met:?}");
    assert!(free.torque.iter().any(|t| t.abs() > limit));
}

/// On a slope the friction cones tilt (Eq. 15 about the ground normal). With μ = 0.2 a forward
/// CoM acceleration of 1.5 m/s² (F_x ≈ 0.15 F_z, within the support's ZMP limit) is met on level
/// ground and down an 8° slope, whose forward cone is unchanged; when either of the two slope
/// estimates rises 8° ahead the forward limit is tan(atan 0.2 − 8°) = 0.058 and the forces stay
/// within it.
#[test]
fn friction_cones_tilt_with_the_slope() {
    let terms = walk_start_terms();
    let mut params = WbcParams::for_robot(&RobotParams::table2());
    params.friction = 0.2;
    let mut wbc = Wbc::new(params).unwrap();
    let mut command = WbcCommand {
        stance: [true, true],
        com: PointReference {
            position: terms.com.position,
            velocity: Vector2::zeros(),
            acceleration: Vector2::new(1.5, 0.0),
        },
        swing: None,
        posture: [0.0; 3],
        slopes: [0.0; 2],
        quick_knees: false,
    };
    let mut solve = |slopes: [f64; 2]| {
        command.slopes = slopes;
        let out = wbc.solve(&terms, &command).unwrap();
        let qdd = Vector7::from_column_slice(&out.qdd);
        let accel = (terms.com.jacobian * qdd + terms.com.jdot_qdot).x;
        (accel, out.force)
    };
    let slope = 8f64.to_radians();
    let limit = (0.2f64.atan() - slope).tan();
    for s in [[0.0; 2], [-slope; 2], [-slope, 0.0]] {
        let (accel, _) = solve(s);
        assert!(
            (accel - 1.5).abs() < 1e-6,
            "slopes {s:?}: CoM x acceleration {accel}"
        );
    }
    // Either estimate rising ahead limits the forward force.
    let mut accel = f64::NEG_INFINITY;
    for s in [[slope; 2], [-slope, slope]] {
        let (a, f) = solve(s);
        for foot in 0..2 {
            let (fx, fz) = (f[2 * foot], f[2 * foot + 1]);
            assert!(
                fx <= limit * fz + 1e-9,
                "slopes {s:?}, foot {foot}: F_x {fx} > {limit} F_z ({fz})"
            );
        }
        accel = accel.max(a);
    }
    assert!(accel < 1.0, "up-slope: CoM x acceleration {accel} m/s²");
}
