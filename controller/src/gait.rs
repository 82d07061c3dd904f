//! The gait state machine (§2.2–2.4, §4.1): standing, the start-up push, SLIP stance and swing
//! with support switching on the swing foot's contact, the touchdown event that re-optimizes
//! the spring (Eq. 7), early and late touchdown, and fall detection.
//!
//! Each tick turns the estimated state into a [`WbcCommand`]:
//! - **Standing**: both feet in stance, the CoM held where it is.
//! - **Launch**: still in double support, the CoM accelerates forward at
//!   [`GaitParams::launch_accel`] until [`GaitParams::launch_speed`]; this is the first
//!   "touchdown": the right foot becomes the stance foot and the left leg starts its swing.
//! - **Step**: single support on the stance foot; the CoM follows the SLIP reference of the
//!   current spring `u` ([`ComReference`]); the swing foot's horizontal offset from the CoM
//!   moves (minimum-jerk over T_sw) to Eq. 5's ζ_x computed every tick from the *estimated*
//!   velocity (§4.1), and its distance to the CoM follows the sixth-order swing-leg length. The
//!   step ends when the swing foot's contact switch closes after
//!   [`GaitParams::min_swing_fraction`] of T_sw for [`GaitParams::contact_debounce`] ticks: early
//!   (stepping up) at once, late (stepping down) after the foot has kept descending at
//!   [`GaitParams::late_descent_speed`] while the CoM goes on under the current spring (§2.4).
//! - At each touchdown: `X^n = [v_x, v_y, h]` from the estimate relative to the new stance foot,
//!   `X_d^{n+1}` from the desired speed (ramped over [`GaitParams::startup_steps`] steps) and
//!   height, and Eq. 7 warm-started from the last `u`.
//! - **Fault**: pitch or CoM height out of range; the controller damps the joints.

use crate::model::{Foot, ModelTerms};
use crate::params::SlipParams;
use crate::slip::foot_placement::FootPlacement;
use crate::slip::{
    ComReference, ComSample, LegMotion, SpringParams, StanceState, StepContext, StiffnessOptimizer,
    StiffnessResult, StiffnessSettings, TouchdownState, desired_touchdown,
};
use crate::wbc::{PointReference, WbcCommand};
use nalgebra::Vector2;
use std::time::Instant;

/// Settings of the gait that the paper leaves open (our choices).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitParams {
    /// Time standing before the walk starts, s.
    pub stand_time: f64,
    /// CoM acceleration of the start-up push, m/s².
    pub launch_accel: f64,
    /// Least CoM speed at which the start-up push hands over to the first SLIP step, m/s. The
    /// push also goes on until the CoM can vault over the front (right) foot: with d the CoM's
    /// distance behind it, v² ≥ 1.5 (g/h) d², the inverted pendulum's energy condition.
    pub launch_speed: f64,
    /// Steps over which the desired speed ramps up (§4.1: "in three steps").
    pub startup_steps: u32,
    /// A swing-foot contact counts only after this fraction of T_sw.
    pub min_swing_fraction: f64,
    /// Ticks the contact switch must stay closed to count (debounce of touchdown chatter).
    pub contact_debounce: u32,
    /// Speed at which a late swing foot keeps descending after T_sw, m/s.
    pub late_descent_speed: f64,
    /// |pitch| beyond which the robot has fallen, rad.
    pub max_pitch: f64,
    /// CoM height above the stance foot, as a fraction of the desired height, below which the
    /// robot has fallen.
    pub min_height_fraction: f64,
}

impl Default for GaitParams {
    fn default() -> Self {
        Self {
            stand_time: 0.5,
            launch_accel: 1.0,
            launch_speed: 0.15,
            startup_steps: 3,
            min_swing_fraction: 0.5,
            contact_debounce: 2,
            late_descent_speed: 0.3,
            max_pitch: 0.8,
            min_height_fraction: 0.6,
        }
    }
}

/// What a touchdown did, for diagnostics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TouchdownReport {
    /// `X^n = [v_x, v_y, h]` measured at touchdown.
    pub state: [f64; 3],
    /// `X_d^{n+1}`.
    pub desired: [f64; 3],
    /// The optimizer's status ("converged", "iteration_limit", "infeasible").
    pub solve_status: &'static str,
    /// Wall time of the optimization, µs.
    pub solve_us: f64,
    pub converged: bool,
}

/// The gait's phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Phase {
    Standing,
    Launch,
    Step(Foot),
    Fault,
}

/// One SLIP step in progress.
#[derive(Debug, Clone, Copy)]
struct Step {
    stance: Foot,
    /// World position of the stance foot.
    foot: Vector2<f64>,
    reference: ComReference,
    sample: ComSample,
    law: FootPlacement,
    /// Swing foot's horizontal offset from the CoM at lift-off.
    swing_dx0: f64,
    /// Swing foot target when T_sw ran out (start of the late descent).
    late_from: Option<(f64, Vector2<f64>)>,
    contact_ticks: u32,
}

/// The gait state machine.
#[derive(Debug, Clone)]
pub struct Gait {
    params: GaitParams,
    slip: SlipParams,
    optimizer: StiffnessOptimizer,
    speed: f64,
    phase: Phase,
    since: f64,
    hold: Vector2<f64>,
    launch_velocity: f64,
    step: Option<Step>,
    steps: u32,
    u: SpringParams,
    /// Eq. 5's ∫V_x dt − ∫V_x^d dt since the walk started.
    position_error: f64,
    touchdown: Option<TouchdownReport>,
}

fn min_jerk(s: f64) -> (f64, f64) {
    let s = s.clamp(0.0, 1.0);
    (
        s * s * s * (10.0 - 15.0 * s + 6.0 * s * s),
        30.0 * s * s * (1.0 - s) * (1.0 - s),
    )
}

impl Gait {
    /// A gait walking at `speed` (m/s; 0 stands still).
    pub fn new(params: GaitParams, slip: SlipParams, speed: f64) -> Self {
        Self {
            params,
            slip,
            optimizer: StiffnessOptimizer::new(slip, StiffnessSettings::default()),
            speed,
            phase: Phase::Standing,
            since: f64::NAN,
            hold: Vector2::zeros(),
            launch_velocity: 0.0,
            step: None,
            steps: 0,
            u: slip.initial_u,
            position_error: 0.0,
            touchdown: None,
        }
    }

    /// Back to standing, with the initial spring.
    pub fn reset(&mut self) {
        *self = Self::new(self.params, self.slip, self.speed);
    }

    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// Touchdowns handled so far.
    pub fn steps(&self) -> u32 {
        self.steps
    }

    /// The current spring `u = [ks1, ks2, b1, b2]`.
    pub fn spring(&self) -> &SpringParams {
        &self.u
    }

    /// Time since the current step's touchdown, s (0 when not stepping).
    pub fn phase_time(&self) -> f64 {
        self.step.map_or(0.0, |s| s.sample.time)
    }

    /// The stance foot's world position in a step.
    pub fn stance_foot(&self) -> Option<(Foot, Vector2<f64>)> {
        self.step.map(|s| (s.stance, s.foot))
    }

    /// The report of the touchdown handled on the last tick, if one was.
    pub fn touchdown(&self) -> Option<&TouchdownReport> {
        self.touchdown.as_ref()
    }

    /// Desired speed of step `n` (0-based): ramped over the start-up steps (§4.1).
    fn desired_speed(&self, n: u32) -> f64 {
        let ramp = f64::from(n + 1) / f64::from(self.params.startup_steps.max(1));
        self.speed * ramp.min(1.0)
    }

    /// True when the state says the robot has fallen.
    fn fallen(&self, terms: &ModelTerms, ground: f64) -> bool {
        let height = terms.com.position.y - ground;
        terms.posture.angle.abs() > self.params.max_pitch
            || height < self.params.min_height_fraction * self.slip.com_height
    }

    /// One tick at `time` with the model at the estimated state and the contact switches.
    /// Returns the command for the whole-body controller, or `None` in a fault.
    pub fn update(
        &mut self,
        time: f64,
        contact: [bool; 2],
        terms: &ModelTerms,
    ) -> Option<WbcCommand> {
        self.touchdown = None;
        if self.since.is_nan() {
            self.since = time;
            self.hold = terms.com.position;
        }
        let ground = match self.step {
            Some(s) => s.foot.y,
            None => terms.feet[0].position.y.min(terms.feet[1].position.y),
        };
        if self.phase == Phase::Fault || self.fallen(terms, ground) {
            self.phase = Phase::Fault;
            return None;
        }
        let dt = self.slip.dt;
        match self.phase {
            Phase::Standing => {
                if self.speed > 0.0 && time - self.since >= self.params.stand_time {
                    self.phase = Phase::Launch;
                    self.launch_velocity = 0.0;
                }
                Some(double_support(
                    self.hold,
                    Vector2::zeros(),
                    Vector2::zeros(),
                ))
            }
            Phase::Launch => {
                self.launch_velocity += self.params.launch_accel * dt;
                self.hold.x += self.launch_velocity * dt;
                let behind = (terms.foot(Foot::Right).position.x - terms.com.position.x).max(0.0);
                let height = terms.com.position.y - terms.foot(Foot::Right).position.y;
                let v = terms.com.velocity.x;
                let vault = v * v >= 1.5 * self.slip.gravity / height * behind * behind;
                if v >= self.params.launch_speed && vault {
                    self.begin_step(Foot::Right, terms);
                    return Some(self.step_command(terms));
                }
                let v = Vector2::new(self.launch_velocity, 0.0);
                let a = Vector2::new(self.params.launch_accel, 0.0);
                Some(double_support(self.hold, v, a))
            }
            Phase::Step(_) => {
                let step = self.step.as_mut().expect("a step is in progress");
                let swing = step.stance.other();
                step.contact_ticks = if contact[swing.index()] {
                    step.contact_ticks + 1
                } else {
                    0
                };
                let ready = step.sample.time >= self.params.min_swing_fraction * self.slip.t_swing;
                if ready && step.contact_ticks >= self.params.contact_debounce {
                    self.begin_step(swing, terms);
                } else {
                    self.position_error += (terms.com.velocity.x - step.law.desired_vx) * dt;
                    match step.reference.tick() {
                        Ok(sample) => step.sample = sample,
                        Err(_) => {
                            self.phase = Phase::Fault;
                            return None;
                        }
                    }
                }
                Some(self.step_command(terms))
            }
            Phase::Fault => None,
        }
    }

    /// A touchdown on `stance` (or the end of the start-up push): measures `X^n`, runs Eq. 7
    /// and starts the step's reference.
    fn begin_step(&mut self, stance: Foot, terms: &ModelTerms) {
        let foot = terms.foot(stance).position;
        let old = terms.foot(stance.other()).position;
        let com = terms.com.position;
        let v = terms.com.velocity;
        let x = TouchdownState::new(v.x, v.y, com.y - foot.y);
        let to_old = com - old;
        let old_length = to_old.norm();
        let context = StepContext {
            x_offset: com.x - foot.x,
            swing_leg: LegMotion {
                length: old_length,
                rate: to_old.dot(&v) / old_length,
                acceleration: 0.0,
            },
            position_error: self.position_error,
        };
        let vd = self.desired_speed(self.steps + 1);
        let desired = desired_touchdown(vd, self.slip.com_height);
        let started = Instant::now();
        let result = self.optimizer.optimize(&x, &context, &desired, &self.u);
        let solve_us = started.elapsed().as_secs_f64() * 1e6;
        self.u = match &result {
            StiffnessResult::Converged(s) | StiffnessResult::IterationLimit(s) => s.u,
            StiffnessResult::Infeasible { .. } => self.u,
        };
        self.touchdown = Some(TouchdownReport {
            state: [x[0], x[1], x[2]],
            desired: [desired[0], desired[1], desired[2]],
            solve_status: result.status().as_str(),
            solve_us,
            converged: result.converged().is_some(),
        });
        let Ok(reference) = ComReference::new(&self.slip, &x, &context, &self.u, &desired) else {
            self.phase = Phase::Fault;
            return;
        };
        let law = FootPlacement {
            gains: self.slip.foot,
            desired_vx: vd,
            position_error: context.position_error,
            x_touchdown: context.x_offset,
        };
        self.steps += 1;
        self.phase = Phase::Step(stance);
        self.step = Some(Step {
            stance,
            foot,
            sample: reference.sample(),
            reference,
            law,
            swing_dx0: old.x - com.x,
            late_from: None,
            contact_ticks: 0,
        });
    }

    /// The single-support command: CoM on the SLIP reference, swing foot on its way to ζ_x.
    fn step_command(&mut self, terms: &ModelTerms) -> WbcCommand {
        let t_sw = self.slip.t_swing;
        let late_speed = self.params.late_descent_speed;
        let step = self.step.as_mut().expect("a step is in progress");
        let s = &step.sample;
        let com = PointReference {
            position: step.foot + s.position,
            velocity: s.velocity,
            acceleration: s.acceleration,
        };
        // Eq. 5 from the estimated CoM state relative to the stance foot (§4.1).
        let rel = terms.com.position - step.foot;
        let v = terms.com.velocity;
        let zeta = step
            .law
            .zeta(&StanceState::new(rel.x, rel.y, v.x, v.y), s.time);
        let (blend, blend_rate) = min_jerk(s.time / t_sw);
        let dx = step.swing_dx0 + (zeta - step.swing_dx0) * blend;
        let dx_rate = (zeta - step.swing_dx0) * blend_rate / t_sw;
        let leg = s.swing_leg;
        let depth = (leg.length * leg.length - dx * dx).max(1e-6).sqrt();
        let depth_rate = (leg.length * leg.rate - dx * dx_rate) / depth;
        let mut target = PointReference {
            position: terms.com.position + Vector2::new(dx, -depth),
            velocity: v + Vector2::new(dx_rate, -depth_rate),
            acceleration: Vector2::zeros(),
        };
        if s.time >= t_sw {
            let (t0, p0) = *step.late_from.get_or_insert((s.time, target.position));
            target.position.y = p0.y - late_speed * (s.time - t0);
            target.velocity.y = -late_speed;
        }
        WbcCommand {
            stance: stance_mask(step.stance),
            com,
            swing: Some((step.stance.other(), target)),
            posture: [0.0; 3],
        }
    }
}

fn stance_mask(foot: Foot) -> [bool; 2] {
    let mut mask = [false; 2];
    mask[foot.index()] = true;
    mask
}

fn double_support(p: Vector2<f64>, v: Vector2<f64>, a: Vector2<f64>) -> WbcCommand {
    WbcCommand {
        stance: [true, true],
        com: PointReference {
            position: p,
            velocity: v,
            acceleration: a,
        },
        swing: None,
        posture: [0.0; 3],
    }
}
