//! The gait state machine (§2.2–2.4, §4.1): standing, the start-up push, SLIP stance and swing
//! with support switching on the swing foot's contact, the touchdown event that re-optimizes
//! the spring (Eq. 7), early and late touchdown, and fall detection.
//!
//! Each tick turns the estimated state into a [`WbcCommand`]:
//! - **Standing**: both feet in stance, the CoM held where it is (after a stop: coming to rest).
//!   A push that takes the capture point to a foot or beyond makes that foot the stance foot of
//!   a step, as a touchdown would; with the desired speed 0 the robot then stops again.
//! - **Launch**: still in double support, the CoM accelerates forward at
//!   [`GaitParams::launch_accel`] to [`GaitParams::launch_speed`]; when the front foot
//!   is [`GaitParams::launch_handover`]·K_vx·v ahead of the CoM, that is the first
//!   "touchdown": the front foot (the right one in the standing pose) becomes the stance foot
//!   and the other leg starts its swing. A push back during it stands the robot again
//!   ([`GaitParams::launch_pushed_back`]), or, with the capture point at the back foot, makes
//!   that foot the stance foot of a step.
//! - **Step**: single support on the stance foot; the CoM follows the SLIP reference of the
//!   current spring `u` ([`ComReference`]); the swing foot follows [`SwingFoot`] to Eq. 5's
//!   ζ_x, computed every tick from the *estimated* velocity (§4.1; or the one predicted for
//!   the landing time, [`GaitParams::placement_velocity`]), landing at the step
//!   duration the return map predicts for `u`. The step ends when the swing foot's contact
//!   switch closes after [`GaitParams::min_swing_fraction`] of T_sw for
//!   [`GaitParams::contact_debounce`] ticks: early (stepping up) at once, late (stepping down)
//!   after the foot has kept descending at [`GaitParams::late_foot_speed`]; meanwhile the
//!   CoM height comes down at [`GaitParams::late_com_speed`] (§2.4's "current spring" would
//!   fade toward l_slack and unload the stance foot).
//! - At each touchdown: `X^n = [v_x, v_y, h]` from the estimate relative to the new stance foot;
//!   the commanded speed ramps by [`GaitParams::speed_ramp`] per step and places the foot
//!   (Eq. 5); Eq. 7 aims at `X_d^{n+1}` with a speed at most [`GaitParams::max_speed_change`]
//!   from the measured one and the desired height, warm-started from the last `u`; the line
//!   through the old and the new foothold, and the parabola through the last three footholds
//!   at the new one, give the two ground slopes whose friction cones the whole-body controller
//!   keeps to ([`crate::foothold_slopes`]; clamped to [`GaitParams::max_slope`]; a drop of
//!   more than [`GaitParams::drop_for_max_slope`] counts as the steepest down-slope); for the first
//!   [`GaitParams::settle_time`] of a stance the cones are narrowed by
//!   [`GaitParams::settle_margin`] on both sides.
//! - **Recovery step**: a swing whose CoM velocity is more than
//!   [`RecoveryParams::speed_error`] off the desired one (a push) lands within the leg's
//!   reach of where the hip will be at the landing time, the CoM reference coming down as far
//!   as that foothold needs after [`RecoveryParams::lowering_delay`]; the landing comes sooner
//!   when the hip would otherwise leave the stance leg's reach first, its ticks do not add
//!   to Eq. 5's position integral, and if it runs late its foot goes down no farther behind
//!   the hip than the leg reaches ([`crate::recovery_step`]).
//! - **Push episode** (measured placement): from the tick the pendulum's velocity lies
//!   [`PushEpisodeParams::speed_error`] off the desired one (not while the commanded speed
//!   ramps, nor [`PushEpisodeParams::settle_steps`] touchdowns after) to the end of the
//!   [`PushEpisodeParams::steps`] steps after it, Eq. 5 reads the predicted velocity with its
//!   gains and the swing foot a stiffer PD ([`crate::push_episode`]).
//! - **Stop** ([`crate::stop`]): with the desired speed 0 the commanded one ramps to
//!   [`StopParams::approach_speed`], and a touchdown at [`StopParams::speeds`] whose capture
//!   point lies [`StopParams::capture_ahead`] ahead of the stance foot makes its step the last;
//!   its foot lands beyond the capture point, and on its contact the robot stands, the CoM
//!   coming to rest at the capture point. A later speed > 0 starts the walk again from the
//!   front foot; a speed > 0 again before the last touchdown makes it a normal step. A speed
//!   of 0 during the start-up push stands the robot again.
//! - **Fault**: pitch or CoM height out of range, or a state the controller cannot use
//!   ([`Gait::fault`]); the controller damps the joints until a reset.

use crate::foothold_slopes::FootholdSlopes;
use crate::model::{Foot, ModelTerms};
use crate::params::{FootPlacementGains, SlipParams};
use crate::placement_velocity::PlacementVelocity;
use crate::push_episode::PushEpisodeParams;
use crate::recovery_step::{Reach, RecoveryParams};
use crate::slip::foot_placement::FootPlacement;
use crate::slip::return_map;
use crate::slip::{
    ComReference, ComSample, LegMotion, SpringParams, StanceState, StepContext, StiffnessOptimizer,
    StiffnessSettings, TouchdownState, desired_touchdown,
};
use crate::stop::{Settle, StopParams, capture_point};
use crate::swing_foot::SwingFoot;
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
    /// CoM speed of the start-up push, m/s (the desired speed if that is lower): the push
    /// accelerates toward it until the handover.
    pub launch_speed: f64,
    /// The push hands over to the first SLIP step when the front (right) foot is this fraction
    /// of K_vx·v ahead of the CoM. K_vx·v ≈ v/ω is the capture point (ω = √(g/h) ≈ 5/s): a
    /// CoM handed over there stops above the foot; at 0.45 of it the first step goes on at
    /// 0.19 m/s instead of slowing to 0.10 (flat, 0.3 m/s: the 4th touchdown at 0.28 m/s, was
    /// 0.22).
    pub launch_handover: f64,
    /// A CoM this much slower than the start-up push's reference has been pushed back, m/s:
    /// the robot stands again and starts over. (The reference would go on pulling the CoM
    /// forward while the push unloads the front foot, which then slides.) Backward pushes of
    /// 1–5 N·s during the start-up push on `flat`: 79 of 90 runs walk on, against 28 without
    /// it and the back foot's step.
    pub launch_pushed_back: f64,
    /// Change of the commanded speed per step, m/s: from the start-up push's speed to the
    /// desired one (§4.1: "accelerated to 0.3 m/s in three steps").
    pub speed_ramp: f64,
    /// Largest change of the desired touchdown speed from the measured one in one step, m/s:
    /// the spring alone moves v_x by ~1 cm/s per step (see the `slip` experiment), Eq. 5's
    /// foot placement does the rest, so a target beyond this is unreachable for Eq. 7.
    pub max_speed_change: f64,
    /// A swing-foot contact counts only after this fraction of T_sw.
    pub min_swing_fraction: f64,
    /// Ticks the contact switch must stay closed to count (debounce of touchdown chatter).
    pub contact_debounce: u32,
    /// Speed at which a late swing foot keeps descending after its landing time, m/s.
    pub late_foot_speed: f64,
    /// Speed at which the CoM height reference descends meanwhile, m/s: slower than the foot,
    /// so the swing leg extends toward the lower ground while the body comes down.
    pub late_com_speed: f64,
    /// Height of the swing foot's apex above the higher of its start and the stance foot, m:
    /// the clearance the swing leg's maximum contraction l_ret leaves below the CoM.
    pub swing_clearance: f64,
    /// Largest ground slope the friction cones are tilted for, rad (§4.1's ramps: 21°). The
    /// slope is estimated from the line through the last two footholds, so a stair (5 cm over
    /// a 7 cm step) reads as steeper than it is.
    pub max_slope: f64,
    /// A foothold more than this below the last one (m) is taken to stand on the steepest
    /// down-slope, [`GaitParams::max_slope`]: the first foot on a ramp down lies only a few mm
    /// lower, yet it is where a braking foot slides.
    pub drop_for_max_slope: f64,
    /// Time after a touchdown during which the friction cones are narrowed, s: a new contact
    /// may sit on a stair's edge or a curve whose normal the footholds do not show (the foot
    /// sphere on an edge tilts it by asin(d/r)), so the new stance foot is asked for less
    /// tangential force until it has settled.
    pub settle_time: f64,
    /// How far the cones are narrowed meanwhile, rad, on both sides (as if the ground could be
    /// that much steeper either way than the slope estimates).
    pub settle_margin: f64,
    /// Fraction of Eq. 7's correction `u* − u` applied at a touchdown (1 applies `u*`): the
    /// return map leaves out the swing leg's reaction and the pendulum the WBC lets the CoM
    /// follow, so the full correction overshoots and one converged solve can jolt a steady gait
    /// (flat ground: touchdown speeds 0.30 → 0.37 m/s after one).
    pub spring_relaxation: f64,
    /// The CoM velocity the robot's Eq. 5 reads in every control period.
    pub placement_velocity: PlacementVelocity,
    /// The robot's Eq. 5 gains with [`PlacementVelocity::Predicted`] (the SLIP planner's
    /// return map keeps `SlipParams::foot`): [0.11, 0.15, 0.04], near the pendulum's one-step
    /// deadbeat gains for the 0.23 s steps the robot walks, K_vx + K_px = coth(ωT)/ω = 0.248 s
    /// and K_px = 1/(ω sinh ωT) = 0.144 s.
    pub predicted_placement_gains: FootPlacementGains,
    /// Recovery steps after a push.
    pub recovery: RecoveryParams,
    /// The steps after a push, with the measured placement ([`crate::push_episode`]).
    pub push_episode: PushEpisodeParams,
    /// Coming to a stop when the desired speed is 0 ([`crate::stop`]).
    pub stop: StopParams,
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
            launch_speed: 0.2,
            launch_handover: 0.45,
            launch_pushed_back: 0.25,
            speed_ramp: 0.1,
            max_speed_change: 0.05,
            min_swing_fraction: 0.5,
            contact_debounce: 2,
            late_foot_speed: 1.3,
            late_com_speed: 0.7,
            swing_clearance: 0.07,
            max_slope: 21f64.to_radians(),
            drop_for_max_slope: 0.01,
            settle_time: 0.04,
            settle_margin: 5f64.to_radians(),
            spring_relaxation: 0.2,
            placement_velocity: PlacementVelocity::Measured,
            predicted_placement_gains: FootPlacementGains {
                k_v: 0.11,
                k_p: 0.15,
                k_i: 0.04,
            },
            recovery: RecoveryParams::default(),
            push_episode: PushEpisodeParams::default(),
            stop: StopParams::default(),
            max_pitch: 0.8,
            min_height_fraction: 0.6,
        }
    }
}

impl GaitParams {
    /// Checks every field but `recovery` ([`RecoveryParams::validate`]): a NaN or
    /// an out-of-range value would otherwise reach the tick, e.g. a `contact_debounce` of 0
    /// ends every swing without contact, a NaN `min_swing_fraction` never ends one.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("launch_accel", self.launch_accel),
            ("launch_speed", self.launch_speed),
            ("speed_ramp", self.speed_ramp),
            ("late_foot_speed", self.late_foot_speed),
            ("max_pitch", self.max_pitch),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} must be finite and > 0, got {v}"));
            }
        }
        let unbounded = f64::INFINITY;
        let ranges = [
            ("stand_time", self.stand_time, unbounded),
            ("launch_handover", self.launch_handover, unbounded),
            ("launch_pushed_back", self.launch_pushed_back, unbounded),
            ("max_speed_change", self.max_speed_change, unbounded),
            ("min_swing_fraction", self.min_swing_fraction, 1.0),
            ("late_com_speed", self.late_com_speed, unbounded),
            ("swing_clearance", self.swing_clearance, unbounded),
            ("max_slope", self.max_slope, std::f64::consts::FRAC_PI_2),
            ("drop_for_max_slope", self.drop_for_max_slope, unbounded),
            ("settle_time", self.settle_time, unbounded),
            (
                "settle_margin",
                self.settle_margin,
                std::f64::consts::FRAC_PI_2,
            ),
            ("spring_relaxation", self.spring_relaxation, 1.0),
            (
                "predicted_placement_gains.k_v",
                self.predicted_placement_gains.k_v,
                unbounded,
            ),
            (
                "predicted_placement_gains.k_p",
                self.predicted_placement_gains.k_p,
                unbounded,
            ),
            (
                "predicted_placement_gains.k_i",
                self.predicted_placement_gains.k_i,
                unbounded,
            ),
            ("min_height_fraction", self.min_height_fraction, 1.0),
        ];
        for (name, v, hi) in ranges {
            if !(v.is_finite() && (0.0..=hi).contains(&v)) {
                return Err(format!("{name} must be finite and in [0, {hi}], got {v}"));
            }
        }
        if self.contact_debounce == 0 {
            return Err("contact_debounce must be at least 1 tick".into());
        }
        self.push_episode
            .validate()
            .map_err(|e| format!("push_episode: {e}"))?;
        self.stop.validate().map_err(|e| format!("stop: {e}"))
    }

    /// The slopes the friction cones keep to at `time` s after the touchdown: the estimates,
    /// widened by [`GaitParams::settle_margin`] for the first [`GaitParams::settle_time`].
    fn cone_slopes(&self, [low, high]: [f64; 2], time: f64) -> [f64; 2] {
        if time < self.settle_time {
            [low - self.settle_margin, high + self.settle_margin]
        } else {
            [low, high]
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
    swing: SwingFoot,
    /// Where the swing foot's target stood when its landing time ran out: a late foot goes
    /// straight down from there instead of chasing the CoM.
    landing_x: Option<f64>,
    /// Where the CoM height reference of a late touchdown starts its descent (time, height).
    late_height: Option<(f64, f64)>,
    contact_ticks: u32,
    /// The swing became a recovery step (it stays one until its touchdown).
    recovering: bool,
    /// How far a recovery step has brought the CoM reference down, m.
    lowering: f64,
    /// The step's speed error passed the push episode's threshold: the episode starts here.
    pushed: bool,
    /// The step is the last before a stop ([`crate::stop`]).
    last: bool,
    /// Ground slopes under the stance foot estimated from the last footholds, rad.
    slopes: [f64; 2],
}

/// The gait state machine.
#[derive(Debug, Clone)]
pub struct Gait {
    params: GaitParams,
    slip: SlipParams,
    /// Hip to foot centre with the leg straight, m.
    leg_length: f64,
    optimizer: StiffnessOptimizer,
    speed: f64,
    phase: Phase,
    since: f64,
    hold: Vector2<f64>,
    /// The CoM coming to rest after a stop.
    settle: Option<Settle>,
    /// Ground slopes under the feet when standing, rad: level at the start, the footholds'
    /// after a stop.
    stand_slopes: [f64; 2],
    launch_velocity: f64,
    /// The foot the start-up push hands over to, the front one.
    front: Foot,
    step: Option<Step>,
    steps: u32,
    u: SpringParams,
    /// The commanded speed of the next touchdown, m/s: set by the start-up push, then ramped
    /// toward `speed` (toward the stop's approach speed while `speed` is 0).
    commanded: f64,
    /// Touchdowns since the commanded speed last changed.
    steady_steps: u32,
    /// Steps of a push episode still to come, this one's included once it has begun.
    episode_left: u32,
    /// The episode began in a stop: Eq. 5 reads the measured velocity with
    /// [`PushEpisodeParams::stop_gains`].
    stop_episode: bool,
    /// Eq. 5's ∫V_x dt − ∫V_x^d dt since the walk started.
    position_error: f64,
    /// The last predicted step duration, s (the swing's landing time when Eq. 7 fails).
    duration: f64,
    touchdown: Option<TouchdownReport>,
    /// The ground slopes the footholds show.
    terrain: FootholdSlopes,
}

impl Gait {
    /// A gait walking at `speed` (m/s; 0 stands still) on legs of `leg_length` (m, hip to
    /// foot centre when straight).
    pub fn new(params: GaitParams, slip: SlipParams, leg_length: f64, speed: f64) -> Self {
        Self {
            params,
            slip,
            leg_length,
            optimizer: StiffnessOptimizer::new(slip, StiffnessSettings::default()),
            speed,
            phase: Phase::Standing,
            since: f64::NAN,
            hold: Vector2::zeros(),
            settle: None,
            stand_slopes: [0.0; 2],
            launch_velocity: 0.0,
            front: Foot::Right,
            step: None,
            steps: 0,
            u: slip.initial_u,
            commanded: 0.0,
            steady_steps: 0,
            episode_left: 0,
            stop_episode: false,
            position_error: 0.0,
            duration: first_duration(&slip),
            touchdown: None,
            terrain: FootholdSlopes::new(params.max_slope, params.drop_for_max_slope),
        }
    }

    /// A new desired speed (m/s): the commanded one ramps toward it by
    /// [`GaitParams::speed_ramp`] per step; from standing, `speed > 0` starts the walk, and 0
    /// while walking ends it in a stop ([`crate::stop`]).
    pub fn set_speed(&mut self, speed: f64) {
        self.speed = speed;
    }

    /// Back to standing, with the initial spring.
    pub fn reset(&mut self) {
        *self = Self::new(self.params, self.slip, self.leg_length, self.speed);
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

    /// Gives up: the fault of a fall, until [`Gait::reset`] (the controller's, for a state
    /// it cannot use).
    pub fn fault(&mut self) {
        self.phase = Phase::Fault;
    }

    /// Whether the step's landing time has passed without a touchdown (§2.4's late
    /// touchdown): the CoM then comes down and unloads the stance foot on purpose.
    pub fn late(&self) -> bool {
        self.step
            .is_some_and(|s| s.sample.time >= s.swing.duration())
    }

    /// The stance foot's world position in a step.
    pub fn stance_foot(&self) -> Option<(Foot, Vector2<f64>)> {
        self.step.map(|s| (s.stance, s.foot))
    }

    /// The report of the touchdown handled on the last tick, if one was.
    pub fn touchdown(&self) -> Option<&TouchdownReport> {
        self.touchdown.as_ref()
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
                if let Some(stance) = self.pushed_off(terms, ground) {
                    self.start_walk(terms);
                    return self
                        .begin_step(stance, terms)
                        .then(|| self.step_command(terms));
                }
                if self.speed > 0.0 && time - self.since >= self.params.stand_time {
                    self.start_walk(terms);
                }
                let com = match self.settle {
                    Some(settle) => settle.at(time),
                    None => PointReference {
                        position: self.hold,
                        velocity: Vector2::zeros(),
                        acceleration: Vector2::zeros(),
                    },
                };
                Some(double_support(com, self.stand_slopes))
            }
            Phase::Launch => {
                // A speed of 0, or a push back, during the start-up push: it stands again
                // where the CoM comes to rest, if that is between the feet (else the push
                // hands over and the stop's last step follows, or the back foot steps).
                let pushed_back =
                    terms.com.velocity.x < self.launch_velocity - self.params.launch_pushed_back;
                if self.speed == 0.0 || pushed_back {
                    let gravity = self.slip.gravity;
                    if let Some(settle) = rest(&self.params.stop, gravity, time, terms, ground) {
                        return Some(self.stand(time, settle));
                    }
                }
                // A push back during it: the back foot's step, as from standing. The front
                // foot's is the handover below (the capture point reaches that foot before
                // the handover point, so `pushed_off`'s front case would change every start).
                if let Some(back) = self.pushed_off(terms, ground).filter(|&f| f != self.front) {
                    return self
                        .begin_step(back, terms)
                        .then(|| self.step_command(terms));
                }
                let accel = if self.launch_velocity < self.params.launch_speed.min(self.speed) {
                    self.params.launch_accel
                } else {
                    0.0
                };
                self.launch_velocity += accel * dt;
                self.hold.x += self.launch_velocity * dt;
                let behind = terms.foot(self.front).position.x - terms.com.position.x;
                let handover = self.params.launch_handover * self.slip.foot.k_v;
                if behind <= handover * terms.com.velocity.x {
                    return self
                        .begin_step(self.front, terms)
                        .then(|| self.step_command(terms));
                }
                let com = PointReference {
                    position: self.hold,
                    velocity: Vector2::new(self.launch_velocity, 0.0),
                    acceleration: Vector2::new(accel, 0.0),
                };
                Some(double_support(com, self.stand_slopes))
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
                    if step.last && !step.recovering && self.speed == 0.0 {
                        let (stop, gravity, old) = (self.params.stop, self.slip.gravity, step.foot);
                        if let Some(settle) = rest(&stop, gravity, time, terms, old.y) {
                            self.stand_slopes = self.terrain.step(terms.foot(swing).position, old);
                            return Some(self.stand(time, settle));
                        }
                    }
                    if !self.begin_step(swing, terms) {
                        return None;
                    }
                } else {
                    // A push is not a lag behind the schedule: a recovery step leaves Eq. 5's
                    // position integral as it was (see `crate::recovery_step`).
                    if !step.recovering {
                        self.position_error += (terms.com.velocity.x - step.law.desired_vx) * dt;
                    }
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

    /// While standing, the foot to step off from after a push: the front one once the capture
    /// point reaches it, the back one likewise. Double support holds a point-footed robot's CoM
    /// only while the capture point lies between the feet.
    fn pushed_off(&self, terms: &ModelTerms, ground: f64) -> Option<Foot> {
        let omega = pendulum_omega(self.slip.gravity, terms, ground);
        let xi = capture_point(terms.com.position.x, terms.com.velocity.x, omega);
        let [right, left] = Foot::BOTH.map(|f| terms.foot(f).position.x);
        let (back, front) = if right >= left {
            (Foot::Left, Foot::Right)
        } else {
            (Foot::Right, Foot::Left)
        };
        if xi >= terms.foot(front).position.x {
            Some(front)
        } else if xi <= terms.foot(back).position.x {
            Some(back)
        } else {
            None
        }
    }

    /// From standing into the start-up push toward the front foot, the walk's state as at the
    /// first start.
    fn start_walk(&mut self, terms: &ModelTerms) {
        let [right, left] = [Foot::Right, Foot::Left].map(|f| terms.foot(f).position.x);
        self.front = if right >= left {
            Foot::Right
        } else {
            Foot::Left
        };
        self.phase = Phase::Launch;
        self.launch_velocity = 0.0;
        self.settle = None;
        self.commanded = self.params.launch_speed.min(self.speed);
        self.steady_steps = 0;
        self.episode_left = 0;
        self.position_error = 0.0;
        self.u = self.slip.initial_u;
        self.duration = first_duration(&self.slip);
    }

    /// Both feet in stance after a stop ([`crate::stop`]), the CoM coming to rest; the walk may
    /// start again after [`StopParams::rest_time`] and [`GaitParams::stand_time`].
    fn stand(&mut self, time: f64, settle: Settle) -> WbcCommand {
        self.hold = settle.at(f64::INFINITY).position;
        self.since = time + self.params.stop.rest_time;
        self.settle = Some(settle);
        self.step = None;
        self.phase = Phase::Standing;
        double_support(settle.at(time), self.stand_slopes)
    }

    /// A touchdown on `stance` (or the end of the start-up push): measures `X^n`, runs Eq. 7
    /// and starts the step's reference. False, and a fault, when the state admits no SLIP
    /// reference.
    fn begin_step(&mut self, stance: Foot, terms: &ModelTerms) -> bool {
        let pushed = self.step.as_ref().is_some_and(|s| s.pushed);
        let stopping = self.speed == 0.0;
        self.episode_left = if pushed {
            self.stop_episode = stopping;
            self.params.push_episode.steps
        } else if stopping && !self.stop_episode {
            // A stop ends an episode begun walking: its steps are the stop's.
            0
        } else {
            self.episode_left.saturating_sub(1)
        };
        let episode = self.in_episode();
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
        // Eq. 5 places the foot for the commanded speed; Eq. 7 aims at what one step can reach.
        // Stopping, the robot walks at the stop's approach speed until a touchdown begins the
        // last step.
        let ramp = self.params.speed_ramp;
        let before = self.commanded;
        self.commanded += (self.goal() - self.commanded).clamp(-ramp, ramp);
        self.steady_steps = if self.commanded == before {
            self.steady_steps.saturating_add(1)
        } else {
            0
        };
        let target = self.commanded;
        let omega = pendulum_omega(self.slip.gravity, terms, foot.y);
        let capture = capture_point(com.x, v.x, omega) - foot.x;
        let last = stopping && !episode && self.params.stop.begins_last_step(v.x, capture);
        let change = self.params.max_speed_change;
        let reachable = v.x + (target - v.x).clamp(-change, change);
        let desired = desired_touchdown(reachable, self.slip.com_height);
        let started = Instant::now();
        let result = self.optimizer.optimize(&x, &context, &desired, &self.u);
        let solve_us = started.elapsed().as_secs_f64() * 1e6;
        let relax = self.params.spring_relaxation;
        self.u += (result.u_or(&self.u) - self.u) * relax;
        // The swing lands when the return map says the step under the applied `u` ends, so the
        // robot's step and the map's agree (Eq. 6's virtual touchdown).
        let predicted = return_map(&self.slip, &x, &context, &self.u, &desired).map(|(p, _)| p);
        if let Ok(prediction) = predicted {
            self.duration = prediction.duration;
        }
        self.touchdown = Some(TouchdownReport {
            state: [x[0], x[1], x[2]],
            desired: [desired[0], desired[1], desired[2]],
            solve_status: result.status().as_str(),
            solve_us,
            converged: result.converged().is_some(),
        });
        let Ok(reference) = ComReference::new(&self.slip, &x, &context, &self.u, &desired) else {
            self.phase = Phase::Fault;
            return false;
        };
        let law = FootPlacement {
            gains: match self.params.placement_velocity {
                PlacementVelocity::Measured if !episode => self.slip.foot,
                PlacementVelocity::Measured if self.stop_episode => {
                    self.params.push_episode.stop_gains
                }
                _ => self.params.predicted_placement_gains,
            },
            desired_vx: target,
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
            swing: SwingFoot::new(
                old,
                foot.y,
                self.params.swing_clearance,
                self.duration,
                self.params.late_foot_speed,
            ),
            landing_x: None,
            late_height: None,
            contact_ticks: 0,
            recovering: false,
            lowering: 0.0,
            pushed: false,
            last,
            slopes: self.terrain.step(foot, old),
        });
        true
    }

    /// The speed the commanded one ramps to: the desired one, or the stop's approach speed
    /// while it is 0.
    fn goal(&self) -> f64 {
        if self.speed == 0.0 {
            self.params.stop.approach_speed
        } else {
            self.speed
        }
    }

    /// Whether push episodes apply: with the measured placement (the predicted one has its own
    /// gains and a stiffer swing foot throughout).
    fn episodes(&self) -> bool {
        self.params.placement_velocity == PlacementVelocity::Measured
    }

    /// Whether the step in progress is one of a push episode's ([`crate::push_episode`]).
    fn in_episode(&self) -> bool {
        self.episodes() && self.episode_left > 0
    }

    /// The single-support command: CoM on the SLIP reference, swing foot on its way to ζ_x.
    fn step_command(&mut self, terms: &ModelTerms) -> WbcCommand {
        let (episodes, in_episode) = (self.episodes(), self.in_episode());
        // A speed change is no push: the CoM lags a ramping command, and follows it within
        // [`PushEpisodeParams::settle_steps`]. In a stop only a hard push is, and its episode
        // reads the measured velocity.
        let stopping = self.speed == 0.0;
        let steady = self.commanded == self.goal()
            && self.steady_steps >= self.params.push_episode.settle_steps;
        let measured_episode = if in_episode {
            self.stop_episode
        } else {
            stopping
        };
        let step = self.step.as_mut().expect("a step is in progress");
        let s = &step.sample;
        let mut com = PointReference {
            position: step.foot + s.position,
            velocity: s.velocity,
            acceleration: s.acceleration,
        };
        // Eq. 5 from the estimated CoM state relative to the stance foot (§4.1).
        let rel = terms.com.position - step.foot;
        let v = terms.com.velocity;
        let recovery = &self.params.recovery;
        let leg = Reach::new(recovery, self.leg_length);
        let speed_error = (v.x - step.law.desired_vx).abs();
        step.recovering |= speed_error > recovery.speed_error;
        let episode = &self.params.push_episode;
        // The pendulum's velocity now (v_x + L_c/(m h)): the CoM velocity without the swing of
        // the angular momentum the legs and torso trade within every step.
        let pendulum =
            PlacementVelocity::Predicted.velocity(terms, step.foot, 0.0, self.slip.gravity);
        let off = (pendulum - step.law.desired_vx).abs();
        let push = if stopping {
            step.recovering && off > episode.stop_speed_error
        } else {
            steady && off > episode.speed_error
        };
        if episodes && push && !step.pushed {
            step.pushed = true;
            step.law.gains = if measured_episode {
                episode.stop_gains
            } else {
                self.params.predicted_placement_gains
            };
        }
        // A recovery step lands before the hip leaves the stance leg's reach
        // ([`RecoveryParams::landing_time`]); its landing only ever moves earlier.
        if step.recovering && s.time < step.swing.duration() {
            let leave = leg.time_to_leave(terms.hip.x, step.foot.x, v.x);
            let earliest = self.params.min_swing_fraction * self.slip.t_swing;
            let planned = step.swing.duration();
            let landing = recovery.landing_time(s.time, planned, earliest, leave);
            if landing < planned {
                step.swing.retime(s.time, landing);
            }
        }
        let time_to_landing = step.swing.duration() - s.time;
        let placement = if (step.pushed || in_episode) && !measured_episode {
            PlacementVelocity::Predicted
        } else {
            self.params.placement_velocity
        };
        let vx = placement.velocity(terms, step.foot, time_to_landing, self.slip.gravity);
        let zeta = step
            .law
            .zeta(&StanceState::new(rel.x, rel.y, vx, v.y), s.time);
        let mut landing = (terms.com.position.x + zeta, v.x);
        if step.last && !step.recovering && self.speed == 0.0 {
            let omega = pendulum_omega(self.slip.gravity, terms, step.foot.y);
            let x = self
                .params
                .stop
                .last_foothold(terms.com.position.x, v.x, omega);
            landing = (x, 0.0);
        }
        let late = time_to_landing <= 0.0;
        // A recovery step ([`crate::recovery_step`]): a foothold within the reach of the hip
        // where it will be at the landing time, the CoM reference lowered as far as it needs
        // once the old stance foot has had time to lift off.
        let reach = leg.max_offset();
        let mut lowering = 0.0;
        if step.recovering && !late {
            let hip = terms.hip.x + v.x * time_to_landing;
            landing.0 = landing.0.max(hip - reach).min(hip + reach);
            if s.time >= recovery.lowering_delay {
                let hip_above_com = terms.hip.y - terms.com.position.y;
                let hip_height = com.position.y + hip_above_com - step.foot.y;
                lowering = (hip_height - leg.hip_height(landing.0 - hip)).max(0.0);
            }
        }
        let rate = recovery.lowering_rate * self.slip.dt;
        let change = (lowering - step.lowering).clamp(-rate, rate);
        step.lowering += change;
        com.position.y -= step.lowering;
        com.velocity.y -= change / self.slip.dt;
        // A late touchdown (§2.4): the SLIP goes on with the current spring, but its CoM runs
        // ahead of the robot's (whose CoM x is not tracked in single support, see `wbc`), its
        // leg lengthens toward l_slack and its vertical force fades, which would unload the
        // stance foot. From the landing time on, the CoM instead comes down behind the swing
        // foot (at the late CoM speed), so the stance leg stays loaded and the swing leg can
        // reach the lower ground; the swing foot goes straight down where its target stood,
        // a recovery step's no farther behind the hip than the leg reaches.
        if late {
            let (t0, height) = *step.late_height.get_or_insert((s.time, com.position.y));
            let speed = self.params.late_com_speed;
            com.position.y = height - speed * (s.time - t0);
            com.velocity.y = -speed;
            com.acceleration.y = 0.0;
            let target = if step.recovering {
                landing.0.max(terms.hip.x - reach)
            } else {
                landing.0
            };
            landing = (*step.landing_x.get_or_insert(target), 0.0);
        }
        let mut w = step.swing.at(s.time, landing.0, landing.1);
        if step.pushed || in_episode {
            let foot = terms.foot(step.stance.other());
            w = episode.stiffen(w, foot.position, foot.velocity);
        }
        WbcCommand {
            stance: stance_mask(step.stance),
            com,
            swing: Some((
                step.stance.other(),
                PointReference {
                    position: w.position,
                    velocity: w.velocity,
                    acceleration: w.acceleration,
                },
            )),
            posture: [0.0; 3],
            slopes: self.params.cone_slopes(step.slopes, s.time),
            quick_knees: step.recovering,
        }
    }
}

fn stance_mask(foot: Foot) -> [bool; 2] {
    let mut mask = [false; 2];
    mask[foot.index()] = true;
    mask
}

/// The linear inverted pendulum's ω = √(g/h) for the CoM above the ground at `ground`, 1/s.
fn pendulum_omega(gravity: f64, terms: &ModelTerms, ground: f64) -> f64 {
    (gravity / (terms.com.position.y - ground)).sqrt()
}

/// The stop's rest ([`StopParams::settle`]) from the estimated CoM above `ground`, if its
/// capture point lies between the feet.
fn rest(
    stop: &StopParams,
    gravity: f64,
    time: f64,
    terms: &ModelTerms,
    ground: f64,
) -> Option<Settle> {
    let omega = pendulum_omega(gravity, terms, ground);
    let feet = terms.feet.map(|f| f.position.x);
    let (com, vx) = (terms.com.position, terms.com.velocity.x);
    stop.settle(time, com, vx, omega, feet)
}

/// The predicted duration of a walk's first step, before a return map has run, s.
fn first_duration(slip: &SlipParams) -> f64 {
    0.8 * slip.t_swing
}

fn double_support(com: PointReference, slopes: [f64; 2]) -> WbcCommand {
    WbcCommand {
        stance: [true, true],
        com,
        swing: None,
        posture: [0.0; 3],
        slopes,
        quick_knees: false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{RobotModel, Vector7};
    use crate::params::RobotParams;

    /// The model at models/biped.xml's `walk_start` pose, pitched by `pitch`, the body
    /// translating forward at `vx`.
    fn moving(pitch: f64, vx: f64) -> ModelTerms {
        posed([-0.512, -0.253], pitch, vx)
    }

    /// [`moving`] with the hips at `hips` [right, left] (`walk_start`'s swapped puts the left
    /// foot ahead).
    fn posed(hips: [f64; 2], pitch: f64, vx: f64) -> ModelTerms {
        let model = RobotModel::new(&RobotParams::table2()).unwrap();
        let q = Vector7::from([0.0, 0.46, pitch, hips[0], 0.765, hips[1], 0.765]);
        let mut qd = Vector7::zeros();
        qd[crate::model::dof::X] = vx;
        model.terms(&q, &qd).unwrap()
    }

    fn terms(pitch: f64) -> ModelTerms {
        moving(pitch, 0.0)
    }

    fn gait_with(params: GaitParams, speed: f64) -> Gait {
        let mut slip = SlipParams::walking_robot();
        slip.mass = RobotParams::table2().total_mass();
        Gait::new(params, slip, RobotParams::table2().leg_length(), speed)
    }

    fn gait(speed: f64) -> Gait {
        gait_with(GaitParams::default(), speed)
    }

    #[test]
    fn at_zero_speed_it_stands_on_both_feet_holding_the_com() {
        let mut g = gait(0.0);
        let t = terms(0.0);
        for k in 0..1000 {
            let cmd = g.update(0.002 * f64::from(k), [true, true], &t).unwrap();
            assert_eq!(cmd.stance, [true, true]);
            assert!(cmd.swing.is_none());
            assert!((cmd.com.position - t.com.position).norm() < 1e-12);
        }
        assert_eq!(g.phase(), Phase::Standing);
    }

    #[test]
    fn after_standing_the_push_accelerates_the_com_reference() {
        let mut g = gait(0.3);
        let t = terms(0.0);
        let stand = GaitParams::default().stand_time;
        let mut last = None;
        for k in 0..=((stand + 0.05) / 0.002) as u32 {
            last = g.update(0.002 * f64::from(k), [true, true], &t);
        }
        assert_eq!(g.phase(), Phase::Launch);
        let cmd = last.unwrap();
        assert!(cmd.com.velocity.x > 0.0 && cmd.com.position.x > t.com.position.x);
    }

    #[test]
    fn the_launch_hands_over_at_its_fraction_of_the_capture_distance() {
        let stand = GaitParams::default().stand_time;
        // A CoM speed at which the front foot is 0.7·K_vx·v ahead: past the handover at
        // K_vx·v, short of the one at 0.45·K_vx·v.
        let still = terms(0.0);
        let ahead = still.foot(Foot::Right).position.x - still.com.position.x;
        let k_v = SlipParams::walking_robot().foot.k_v;
        let v = ahead / (0.7 * k_v);
        for (handover, steps) in [(1.0, true), (0.45, false)] {
            let params = GaitParams {
                launch_handover: handover,
                ..GaitParams::default()
            };
            let mut g = gait_with(params, 0.3);
            for k in 0..=((stand + 0.01) / 0.002) as u32 {
                g.update(0.002 * f64::from(k), [true, true], &still);
            }
            assert_eq!(g.phase(), Phase::Launch);
            g.update(stand + 0.02, [true, true], &moving(0.0, v));
            assert_eq!(g.phase() == Phase::Step(Foot::Right), steps, "{handover}");
        }
    }

    /// A gait at 0.3 m/s that stood, launched and began its first step (on the right foot) at
    /// the returned time, not late before it.
    fn first_step() -> (Gait, f64) {
        first_step_with(GaitParams::default())
    }

    /// [`first_step`] with `params`.
    fn first_step_with(params: GaitParams) -> (Gait, f64) {
        let stand = GaitParams::default().stand_time;
        let still = terms(0.0);
        let ahead = still.foot(Foot::Right).position.x - still.com.position.x;
        let v = ahead / (0.3 * SlipParams::walking_robot().foot.k_v);
        let mut g = gait_with(params, 0.3);
        for k in 0..=((stand + 0.01) / 0.002) as u32 {
            g.update(0.002 * f64::from(k), [true, true], &still);
            assert!(!g.late());
        }
        let start = stand + 0.02;
        g.update(start, [true, true], &moving(0.0, v));
        assert_eq!(g.phase(), Phase::Step(Foot::Right));
        (g, start)
    }

    #[test]
    fn a_speed_of_0_makes_a_step_the_last_whose_touchdown_stands_the_robot() {
        let (mut g, start) = first_step();
        // `first_step` hands over far above the desired speed: start from a calm step.
        let step = g.step.as_mut().unwrap();
        (step.recovering, step.pushed) = (false, false);
        g.set_speed(0.0);
        let t = |k: u32| start + 0.002 * f64::from(k);
        // The first step's swing (left) lands at 0.15 m/s: the step on the left foot is the
        // last. It goes on at 0.05 m/s, the capture point 2.3 cm short of the right foot.
        let mut k = 1;
        while g.phase() == Phase::Step(Foot::Right) {
            g.update(t(k), [true, true], &moving(0.0, 0.15)).unwrap();
            k += 1;
        }
        let v = 0.05;
        let calm = moving(0.0, v);
        assert_eq!(g.phase(), Phase::Step(Foot::Left));
        assert!(g.step.unwrap().last);
        // Its foot aims 5 cm beyond the capture point: held there once the landing time passes.
        let left = calm.foot(Foot::Left).position;
        let omega = (9.81 / (calm.com.position.y - left.y)).sqrt();
        let aim = calm.com.position.x + v / omega + 0.05;
        while !g.late() {
            g.update(t(k), [false, true], &calm).unwrap();
            k += 1;
        }
        g.update(t(k), [false, true], &calm).unwrap();
        let landing = g.step.unwrap().landing_x.unwrap();
        assert!((landing - aim).abs() < 1e-12, "{landing} vs {aim}");
        // The right foot's contact: the robot stands, the CoM coming to rest at ξ.
        for _ in 0..2 {
            k += 1;
            g.update(t(k), [true, true], &calm).unwrap();
        }
        assert_eq!(g.phase(), Phase::Standing);
        let stood = t(k);
        let cmd = g.update(t(k + 1), [true, true], &calm).unwrap();
        assert_eq!((cmd.stance, cmd.swing), ([true, true], None));
        assert!((cmd.com.velocity.x - v * (-omega * 0.002).exp()).abs() < 1e-12);
        let rest = g.update(stood + 5.0, [true, true], &calm).unwrap().com;
        assert!((rest.position.x - (calm.com.position.x + v / omega)).abs() < 1e-6);
        assert!(rest.velocity.x.abs() < 1e-9);
        // A new speed walks it off from the front foot, here the left, after the rest and
        // the stand time; the next step is no last one.
        g.set_speed(0.3);
        let ahead = posed([-0.253, -0.512], 0.0, 0.0);
        let params = GaitParams::default();
        let relaunch = stood + params.stop.rest_time + params.stand_time;
        g.update(relaunch - 0.002, [true, true], &ahead).unwrap();
        assert_eq!(g.phase(), Phase::Standing);
        g.update(relaunch + 0.002, [true, true], &ahead).unwrap();
        assert_eq!(g.phase(), Phase::Launch);
        let to_front = ahead.foot(Foot::Left).position.x - ahead.com.position.x;
        let fast = posed(
            [-0.253, -0.512],
            0.0,
            to_front / (0.3 * SlipParams::walking_robot().foot.k_v),
        );
        g.update(relaunch + 0.004, [true, true], &fast).unwrap();
        assert_eq!(g.phase(), Phase::Step(Foot::Left));
        assert!(!g.step.unwrap().last);
        // Reset forgets the stop.
        g.reset();
        assert!(g.settle.is_none() && g.stand_slopes == [0.0; 2]);
    }

    #[test]
    fn a_push_that_takes_the_capture_point_to_a_foot_steps_off_it() {
        // At rest the CoM stands 3.4 cm behind the right (front) foot and 8.6 cm ahead of the
        // left: ξ = x + v/ω reaches the right foot at 0.17 m/s, the left at −0.43 m/s.
        for (v, phase) in [
            (0.1, Phase::Standing),
            (-0.4, Phase::Standing),
            (0.2, Phase::Step(Foot::Right)),
            (-0.5, Phase::Step(Foot::Left)),
        ] {
            let mut g = gait(0.0);
            g.update(0.0, [true, true], &terms(0.0)).unwrap();
            g.update(0.002, [true, true], &moving(0.0, v)).unwrap();
            assert_eq!(g.phase(), phase, "{v} m/s");
        }
    }

    /// A gait at 0.3 m/s standing still until its start-up push began; the next tick's time.
    fn launched() -> (Gait, f64) {
        let mut g = gait(0.3);
        let still = terms(0.0);
        let mut k = 0;
        while g.phase() != Phase::Launch {
            g.update(0.002 * f64::from(k), [true, true], &still)
                .unwrap();
            k += 1;
        }
        (g, 0.002 * f64::from(k))
    }

    #[test]
    fn a_speed_of_0_during_the_start_up_push_stands_the_robot_again() {
        let (mut g, t) = launched();
        g.set_speed(0.0);
        let cmd = g.update(t, [true, true], &moving(0.0, 0.05));
        assert_eq!(g.phase(), Phase::Standing);
        assert!((cmd.unwrap().com.velocity.x - 0.05).abs() < 1e-12);
    }

    #[test]
    fn a_push_back_during_the_start_up_push_stands_the_robot_or_steps_back() {
        // ξ reaches the left (back) foot at −0.43 m/s (above); the start-up push's reference
        // is still slow here (under 0.05 m/s).
        for (v, phase) in [
            (-0.1, Phase::Launch),
            (-0.3, Phase::Standing),
            (-0.5, Phase::Step(Foot::Left)),
        ] {
            let (mut g, t) = launched();
            g.update(t, [true, true], &moving(0.0, v)).unwrap();
            assert_eq!(g.phase(), phase, "{v} m/s");
        }
    }

    #[test]
    fn a_pushed_swing_brings_the_com_down_toward_its_reach_after_the_delay() {
        let mut params = GaitParams::default();
        params.recovery.lowering_delay = 0.006;
        let (g, start) = first_step_with(params);
        let (mut calm, mut pushed) = (g.clone(), g);
        let rate = params.recovery.lowering_rate * 0.002;
        let mut lowering_ticks = 0;
        // The hip of `moving` stands 8 mm above the lowest one: four ticks of lowering.
        for k in 1..=6 {
            let t = start + 0.002 * f64::from(k);
            let slow = calm.update(t, [true, false], &moving(0.0, 0.3)).unwrap();
            // 3 m/s: Eq. 5's foothold lies far beyond the 0.18 m the leg reaches with the hip
            // down at 0.44 m, so after the delay the CoM reference comes down at the rate.
            let fast = pushed.update(t, [true, false], &moving(0.0, 3.0)).unwrap();
            let lowered = slow.com.position.y - fast.com.position.y;
            let sink = slow.com.velocity.y - fast.com.velocity.y;
            if pushed.phase_time() < params.recovery.lowering_delay {
                assert!(lowered.abs() < 1e-12 && sink.abs() < 1e-9, "{k}: {lowered}");
                continue;
            }
            lowering_ticks += 1;
            let expected = rate * f64::from(lowering_ticks);
            assert!((lowered - expected).abs() < 1e-12, "{k}: {lowered}");
            assert!((sink - rate / 0.002).abs() < 1e-9, "{k}: {sink}");
        }
        assert_eq!(lowering_ticks, 4);
    }

    #[test]
    fn a_pushed_swing_lands_before_the_hip_leaves_the_stance_legs_reach() {
        let (g, start) = first_step();
        let (mut calm, mut pushed) = (g.clone(), g);
        let planned = calm.step.unwrap().swing.duration();
        let t = start + 0.002;
        calm.update(t, [true, false], &moving(0.0, 0.3));
        pushed.update(t, [true, false], &moving(0.0, 3.0));
        assert_eq!(calm.step.unwrap().swing.duration(), planned);
        // At 3 m/s the hip leaves the reach at once: the landing moves to the earliest contact.
        let params = GaitParams::default();
        let earliest = params.min_swing_fraction * SlipParams::walking_robot().t_swing;
        let landing = pushed.step.unwrap().swing.duration();
        assert!(landing < planned, "{landing} of {planned}");
        assert!((landing - earliest).abs() < 1e-12, "{landing}");
    }

    #[test]
    fn a_pushed_swing_leaves_the_position_integral_as_it_was() {
        let (mut g, start) = first_step();
        // `first_step` hands over at a speed far above the desired one: start from a calm step.
        let step = g.step.as_mut().unwrap();
        step.recovering = false;
        let desired = step.law.desired_vx;
        let (mut calm, mut pushed) = (g.clone(), g);
        let before = calm.position_error;
        let mut flagged = None;
        for k in 1..=20 {
            let t = start + 0.002 * f64::from(k);
            calm.update(t, [true, false], &moving(0.0, desired + 0.2));
            pushed.update(t, [true, false], &moving(0.0, desired + 1.2));
            // The tick that finds the push still integrates it; the ones after do not.
            flagged.get_or_insert(pushed.position_error);
        }
        // 0.2 m/s ahead is within the recovery gate: it integrates.
        assert!(!calm.step.unwrap().recovering);
        let ahead = calm.position_error - before;
        assert!(
            (ahead - 20.0 * 0.002 * 0.2).abs() < 0.002 * 0.2 + 1e-12,
            "{ahead}"
        );
        assert!(pushed.step.unwrap().recovering);
        let flagged = flagged.unwrap();
        assert!((flagged - before - 0.002 * 1.2).abs() < 1e-12, "{flagged}");
        assert_eq!(pushed.position_error, flagged);
    }

    #[test]
    fn a_push_holds_the_predicted_placement_for_its_episode() {
        let (mut g, start) = first_step();
        let params = GaitParams::default();
        let (episode, predicted) = (params.push_episode, params.predicted_placement_gains);
        // `first_step` hands over far above the desired speed: start from a calm step of a
        // walk whose command has settled.
        let step = g.step.as_mut().unwrap();
        (step.recovering, step.pushed) = (false, false);
        step.law.gains = g.slip.foot;
        let (walk_gains, desired) = (step.law.gains, step.law.desired_vx);
        g.steady_steps = episode.settle_steps;
        // A speed error below the episode's keeps the walk's gains.
        let mut t = start + 0.002;
        g.update(
            t,
            [true, false],
            &moving(0.0, desired + 0.9 * episode.speed_error),
        );
        let step = g.step.unwrap();
        assert!(!step.pushed);
        assert_eq!(step.law.gains, walk_gains);
        // Beyond it, short of a recovery step's, the episode begins in this step.
        t += 0.002;
        g.update(
            t,
            [true, false],
            &moving(0.0, desired + 1.1 * episode.speed_error),
        );
        let step = g.step.unwrap();
        assert!(step.pushed && !step.recovering && !g.in_episode());
        assert_eq!(step.law.gains, predicted);
        // The episode's steps (both switches closed: each swing ends once it may), then the
        // walk's gains again.
        let mut steps = Vec::new();
        for _ in 0..episode.steps + 2 {
            let n = g.steps();
            for _ in 0..500 {
                t += 0.002;
                g.update(t, [true, true], &moving(0.0, desired));
                if g.steps() > n {
                    break;
                }
            }
            assert_eq!(g.steps(), n + 1, "no touchdown by {t} s");
            let gains = g.step.unwrap().law.gains;
            steps.push((g.in_episode(), gains == predicted));
        }
        let n = episode.steps as usize;
        assert_eq!(steps[..n], vec![(true, true); n][..]);
        assert_eq!(steps[n..], [(false, false); 2]);
    }

    #[test]
    fn a_speed_change_starts_no_episode_until_the_com_has_followed_it() {
        let (mut g, start) = first_step();
        let step = g.step.as_mut().unwrap();
        (step.recovering, step.pushed) = (false, false);
        let desired = step.law.desired_vx;
        let episode = GaitParams::default().push_episode;
        let fast = moving(0.0, desired + 1.1 * episode.speed_error);
        // The first step's command has just changed (from the start-up push's speed): the CoM
        // is still following it.
        let mut fresh = g.clone();
        fresh.update(start + 0.002, [true, false], &fast);
        assert!(!fresh.step.unwrap().pushed);
        g.steady_steps = episode.settle_steps;
        // The commanded speed ramps to the new one from the next touchdown on: the CoM lagging
        // it is no push.
        let mut changed = g.clone();
        changed.set_speed(desired + 0.5);
        changed.update(start + 0.002, [true, false], &fast);
        assert!(!changed.step.unwrap().pushed);
        g.update(start + 0.002, [true, false], &fast);
        assert!(g.step.unwrap().pushed);
    }

    #[test]
    fn a_late_recovery_foot_goes_down_no_farther_behind_the_hip_than_the_leg_reaches() {
        let (g, start) = first_step();
        let reach = Reach::new(&GaitParams::default().recovery, g.leg_length).max_offset();
        // ±3 m/s: Eq. 5's foothold lies far beyond the reach on either side of the hip.
        for vx in [-3.0, 3.0] {
            let mut g = g.clone();
            let state = moving(0.0, vx);
            let mut k = 1;
            while !g.late() {
                g.update(start + 0.002 * f64::from(k), [true, false], &state);
                k += 1;
            }
            let step = g.step.unwrap();
            assert!(step.recovering);
            let x = step.landing_x.unwrap();
            let hip = state.hip.x;
            if vx < 0.0 {
                assert!(
                    (x - (hip - reach)).abs() < 1e-12,
                    "{x} for the hip at {hip}"
                );
            } else {
                assert!(x > hip + reach, "{x} for the hip at {hip}");
            }
        }
    }

    #[test]
    fn a_step_is_late_from_its_landing_time_on() {
        let (mut g, start) = first_step();
        let landing = g.step.unwrap().swing.duration();
        let mut k = 1;
        while !g.late() {
            assert!(g.phase_time() < landing, "{} of {landing}", g.phase_time());
            g.update(
                start + 0.002 * f64::from(k),
                [true, false],
                &moving(0.0, 0.3),
            );
            k += 1;
        }
        assert_eq!(g.phase(), Phase::Step(Foot::Right));
        assert!(g.phase_time() >= landing && g.phase_time() < landing + 0.002 + 1e-9);
    }

    #[test]
    fn a_new_stance_gets_narrower_cones_until_it_settles() {
        let params = GaitParams::default();
        let (m, slopes) = (params.settle_margin, [-0.1, 0.2]);
        assert_eq!(params.cone_slopes(slopes, 0.0), [-0.1 - m, 0.2 + m]);
        let late = params.settle_time - 0.002;
        assert_eq!(params.cone_slopes(slopes, late), [-0.1 - m, 0.2 + m]);
        assert_eq!(params.cone_slopes(slopes, params.settle_time), slopes);
        let bad = GaitParams {
            settle_margin: f64::NAN,
            ..params
        };
        assert!(bad.validate().unwrap_err().contains("settle_margin"));
    }

    #[test]
    fn a_fall_is_a_fault_and_stays_one() {
        let mut g = gait(0.3);
        assert!(g.update(0.0, [true, true], &terms(0.0)).is_some());
        assert!(g.update(0.002, [true, true], &terms(1.0)).is_none());
        assert_eq!(g.phase(), Phase::Fault);
        assert!(g.update(0.004, [true, true], &terms(0.0)).is_none());
        g.reset();
        assert_eq!(g.phase(), Phase::Standing);
    }
}
