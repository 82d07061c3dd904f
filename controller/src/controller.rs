//! [`Controller`]: what the robot measures in, four joint torques out, once per 2 ms tick
//! (DESIGN.md). A tick estimates the base state (with one rigid-body model evaluation), lets the
//! gait turn it into task references and solves the whole-body QP. It does not allocate.

use crate::config::{Config, ConfigError};
use crate::estimator::Estimator;
use crate::gait::{Gait, TouchdownReport};
use crate::io::{Sensors, Status};
use crate::model::{Foot, RobotModel, dof};
use crate::wbc::{Wbc, WbcCommand, WbcParams};
use std::time::Instant;

/// What a user wants to plot besides the torques.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Diagnostics {
    /// Touchdowns handled so far.
    pub step: u32,
    /// The stance foot in single support.
    pub stance: Option<Foot>,
    /// Time since the last touchdown, s.
    pub phase: f64,
    /// The current spring `[ks1, ks2, b1, b2]` (N/m, N/m, N·s/m, N·s/m).
    pub spring: [f64; 4],
    /// Estimated CoM `[x, z, v_x, v_z]` (estimator frame: origin at the first stance foot).
    pub com_estimate: [f64; 4],
    /// CoM reference `[x, z, v_x, v_z]`, same frame.
    pub com_reference: [f64; 4],
    /// Swing-foot target `[x, z]`, same frame.
    pub foot_target: [f64; 2],
    /// Virtual spring length |CoM − stance foot|, m.
    pub spring_length: f64,
    /// The whole-body controller's contact forces on the robot `[F_rx, F_rz, F_lx, F_lz]`
    /// (N, world x–z; 0 for a swing foot and when no solve ran): what the WBC asked of the
    /// ground within its friction cones (Eq. 15).
    pub contact_force: [f64; 4],
    /// Set on the tick a touchdown was handled.
    pub touchdown: Option<TouchdownReport>,
    /// Wall time of the whole tick, µs.
    pub tick_us: f64,
    /// Wall time of the whole-body QP, µs.
    pub hqp_us: f64,
    /// The whole-body QP's levels that failed this tick, as bits (bit i: the i-th of contact,
    /// CoM height, posture, swing foot, CoM x, and with [`Config::torque_smoothing`] torque
    /// smoothing); 0 normally, and 0 when no solve ran (a fault). A failed level keeps the
    /// solution of the levels above it and the levels below hold its task there, so it goes
    /// untracked for the tick; the status stays as it was.
    pub hqp_failed_levels: u32,
}

/// The controller's output of one tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Actuation {
    /// Torques of [hip_r, knee_r, hip_l, knee_l], N·m, within the torque limit.
    pub torque: [f64; 4],
    pub status: Status,
    pub diagnostics: Diagnostics,
}

/// The walking controller of the paper. `Clone` copies its whole state (for a host's
/// step-back or state copy: FMI's FMUstate, MuJoCo's mj_copyData).
#[derive(Debug, Clone)]
pub struct Controller {
    config: Config,
    estimator: Estimator,
    gait: Gait,
    wbc: Wbc,
}

/// The largest joint angle a reading may show, rad: the planar biped's hips and knees never
/// turn a full turn from the zero pose, so a reading beyond it is an encoder's fault.
const MAX_JOINT_ANGLE: f64 = std::f64::consts::TAU;

/// The largest joint rate a reading may show, rad/s (10 000 rpm, far beyond the motors).
const MAX_JOINT_RATE: f64 = 1000.0;

/// Whether the readings can be the robot's: all finite, the joint angles within a turn and
/// the rates within [`MAX_JOINT_RATE`].
fn plausible(s: &Sensors) -> bool {
    let finite = s
        .joint_pos
        .iter()
        .chain(&s.joint_vel)
        .chain(&s.imu_accel)
        .chain([&s.time, &s.imu_pitch, &s.imu_pitch_rate])
        .all(|v| v.is_finite());
    finite
        && s.joint_pos.iter().all(|q| q.abs() <= MAX_JOINT_ANGLE)
        && s.joint_vel.iter().all(|v| v.abs() <= MAX_JOINT_RATE)
}

impl Controller {
    /// A controller for `config`, which is validated first.
    pub fn new(config: Config) -> Result<Self, ConfigError> {
        config.validate()?;
        let model = RobotModel::new(&config.robot).map_err(|e| ConfigError {
            field: "robot",
            message: e.to_string(),
        })?;
        let mut wbc_params = WbcParams::for_robot(&config.robot);
        wbc_params.gains = config.gains;
        wbc_params.backend = config.backend;
        wbc_params.torque_smoothing = config.torque_smoothing;
        wbc_params.knee_range = config.knee_range;
        wbc_params.hqp = config.hqp;
        let wbc = Wbc::new(wbc_params).map_err(|e| ConfigError {
            field: "gains",
            message: e.to_string(),
        })?;
        Ok(Self {
            estimator: Estimator::new(config.estimator, model, Foot::Right),
            gait: Gait::new(
                config.gait,
                config.slip,
                config.robot.leg_length(),
                config.speed,
            ),
            wbc,
            config,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// Changes the desired walking speed while running (a host's tunable parameter): validated
    /// as [`Config::speed`]; the gait ramps to it step by step. On error nothing changes.
    pub fn set_speed(&mut self, speed: f64) -> Result<(), ConfigError> {
        let mut config = self.config;
        config.speed = speed;
        config.validate()?;
        self.config = config;
        self.gait.set_speed(speed);
        Ok(())
    }

    /// The whole-body controller, for its level reports.
    pub fn wbc(&self) -> &Wbc {
        &self.wbc
    }

    /// Back to the state after [`Controller::new`]: standing, initial spring, no estimate.
    pub fn reset(&mut self) {
        self.estimator.reset(Foot::Right);
        self.gait.reset();
        self.wbc.reset();
    }

    /// One control tick. A tick whose readings cannot be the robot's (a non-finite value, a
    /// joint angle beyond a turn or a rate beyond 1000 rad/s) is a fault with zero
    /// torque; the next plausible one goes on.
    pub fn step(&mut self, sensors: &Sensors) -> Actuation {
        let started = Instant::now();
        let mut out = Actuation::default();
        if !plausible(sensors) {
            out.status = Status::Fault;
            return out;
        }
        let Ok(estimate) = self.estimator.update(sensors) else {
            out.status = Status::Fault;
            return out;
        };
        let qd = estimate.qd;
        let command = self
            .gait
            .update(sensors.time, sensors.contact, self.estimator.terms());
        self.estimator
            .set_support(self.gait.stance_foot().map(|(foot, _)| foot));
        let limit = self.config.robot.torque_limit;
        let mut hqp_us = 0.0;
        out.status = match command {
            Some(cmd) => {
                let scale = self.torque_scale(&cmd, sensors.contact);
                let solve_start = Instant::now();
                let solved = self.wbc.solve(self.estimator.terms(), &cmd);
                hqp_us = solve_start.elapsed().as_secs_f64() * 1e6;
                match solved {
                    // Inputs finite but far out of range can still overflow the model to
                    // NaN: never send those torques; the estimate is lost, so the fault holds
                    // (as a fall's) until `reset`.
                    Ok(result) if !result.torque.iter().all(|t| t.is_finite()) => {
                        self.gait.fault();
                        let status = self.damp(&qd, &mut out.torque);
                        if !out.torque.iter().all(|t| t.is_finite()) {
                            out.torque = [0.0; 4];
                        }
                        status
                    }
                    Ok(result) => {
                        for (t, r) in out.torque.iter_mut().zip(result.torque) {
                            *t = r.clamp(-limit, limit) * scale;
                        }
                        let d = &mut out.diagnostics;
                        d.com_reference = [
                            cmd.com.position.x,
                            cmd.com.position.y,
                            cmd.com.velocity.x,
                            cmd.com.velocity.y,
                        ];
                        d.contact_force = result.force;
                        d.hqp_failed_levels = result.failed_levels;
                        if let Some((_, target)) = cmd.swing {
                            d.foot_target = [target.position.x, target.position.y];
                        }
                        if self.gait.stance_foot().is_some() {
                            Status::Walking
                        } else {
                            Status::Standing
                        }
                    }
                    Err(_) => self.damp(&qd, &mut out.torque),
                }
            }
            None => self.damp(&qd, &mut out.torque),
        };
        let d = &mut out.diagnostics;
        let com = &self.estimator.terms().com;
        d.step = self.gait.steps();
        d.phase = self.gait.phase_time();
        d.spring = (*self.gait.spring()).into();
        d.com_estimate = [
            com.position.x,
            com.position.y,
            com.velocity.x,
            com.velocity.y,
        ];
        if let Some((foot, p)) = self.gait.stance_foot() {
            d.stance = Some(foot);
            d.spring_length = (com.position - p).norm();
        }
        d.touchdown = self.gait.touchdown().copied();
        d.hqp_us = hqp_us;
        d.tick_us = started.elapsed().as_secs_f64() * 1e6;
        out
    }

    /// The factor on the whole-body controller's torques: [`Config::unloaded_stance_torque_scale`]
    /// while `cmd` is single support on a foot whose contact switch is open before the step's
    /// landing time ([`Gait::late`]), else 1.
    fn torque_scale(&self, cmd: &WbcCommand, contact: [bool; 2]) -> f64 {
        let single = cmd.stance[0] != cmd.stance[1];
        let unloaded = (0..2).any(|k| cmd.stance[k] && !contact[k]);
        if single && unloaded && !self.gait.late() {
            self.config.unloaded_stance_torque_scale
        } else {
            1.0
        }
    }

    /// The safe mode: joint damping only, within the torque limit.
    fn damp(&self, qd: &crate::model::Vector7, torque: &mut [f64; 4]) -> Status {
        let limit = self.config.robot.torque_limit;
        for (t, j) in torque.iter_mut().zip(dof::ACTUATED) {
            *t = (-self.config.fault_damping * qd[j]).clamp(-limit, limit);
        }
        Status::Fault
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_speed_validates_and_keeps_the_old_speed_on_error() {
        let mut c = Controller::new(Config::paper()).unwrap();
        assert!(c.set_speed(5.0).is_err());
        assert!(c.set_speed(f64::NAN).is_err());
        assert_eq!(c.config().speed, 0.3);
        c.set_speed(0.1).unwrap();
        assert_eq!(c.config().speed, 0.1);
    }

    #[test]
    fn absurd_finite_inputs_fault_with_finite_torques_and_no_panic() {
        // Standing (models/biped.xml's pose), 0.6 s in: the start-up push has begun.
        let standing = || {
            let mut c = Controller::new(Config::paper()).unwrap();
            let mut s = Sensors {
                joint_pos: [-0.5, 0.76, -0.25, 0.76],
                imu_pitch: 0.01,
                imu_accel: [0.0, 9.81],
                contact: [true, true],
                ..Sensors::default()
            };
            for k in 0..300 {
                s.time = 0.002 * f64::from(k);
                c.step(&s);
            }
            (c, s)
        };
        // An angle of 1e308 panicked in the gait (the handover's SLIP reference failed and left
        // no step), and is now refused as a reading beyond a turn; a rate of 1e154 overflowed
        // the dynamics to NaN torques, and is now refused as beyond `MAX_JOINT_RATE`.
        for (joint, angle, rate) in [(0, 1e308, 0.0), (1, 1e308, 0.0), (0, 0.0, 1e154)] {
            let (mut c, mut s) = standing();
            s.joint_pos[joint] += angle;
            s.joint_vel[joint] = rate;
            let mut faulted = false;
            for k in 0..20 {
                s.time += 0.002;
                let out = c.step(&s);
                assert!(
                    out.torque.iter().all(|t| t.is_finite()),
                    "tick {k}: {out:?}"
                );
                if faulted {
                    // A fault holds until reset.
                    assert_eq!(out.status, Status::Fault, "tick {k}");
                }
                faulted |= out.status == Status::Fault;
            }
            assert!(faulted, "joint {joint}: angle {angle}, rate {rate}");
        }
    }

    #[test]
    fn a_joint_reading_beyond_a_turn_is_a_fault_for_its_tick() {
        let mut c = Controller::new(Config::paper()).unwrap();
        let mut s = Sensors {
            joint_pos: [-0.5, 0.76, -0.25, 0.76],
            imu_accel: [0.0, 9.81],
            contact: [true, true],
            ..Sensors::default()
        };
        assert_eq!(c.step(&s).status, Status::Standing);
        s.time = 0.002;
        s.joint_pos[2] = -0.25 - MAX_JOINT_ANGLE;
        let out = c.step(&s);
        assert_eq!((out.status, out.torque), (Status::Fault, [0.0; 4]));
        s.time = 0.004;
        s.joint_pos[2] = -0.25;
        assert_eq!(c.step(&s).status, Status::Standing);
    }

    #[test]
    fn torques_are_scaled_only_on_an_unloaded_stance_foot_in_single_support() {
        let c = Controller::new(Config::paper()).unwrap();
        let command = |stance| WbcCommand {
            stance,
            com: Default::default(),
            swing: None,
            posture: [0.0; 3],
            slopes: [0.0; 2],
            quick_knees: false,
        };
        let scale = c.config().unloaded_stance_torque_scale;
        assert!(scale < 1.0);
        let single_right = command([true, false]);
        assert_eq!(c.torque_scale(&single_right, [true, false]), 1.0);
        assert_eq!(c.torque_scale(&single_right, [true, true]), 1.0);
        assert_eq!(c.torque_scale(&single_right, [false, true]), scale);
        assert_eq!(c.torque_scale(&single_right, [false, false]), scale);
        // Double support: the other foot carries the robot while one is unloaded.
        assert_eq!(c.torque_scale(&command([true, true]), [false, true]), 1.0);
    }
}
