//! The controller's configuration: every parameter set with the paper's values as defaults,
//! a preset per robot, and validation with messages a user can act on.

use crate::estimator::EstimatorParams;
use crate::gait::GaitParams;
use crate::hqp::{HqpSettings, QpBackend};
use crate::knee_range::KneeRange;
use crate::params::{FootPlacementGains, RobotParams, SlipParams, TaskGains};
use crate::placement_velocity::PlacementVelocity;
use std::fmt;

/// Everything [`crate::Controller::new`] needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Config {
    /// The rigid-body robot (Table 2).
    pub robot: RobotParams,
    /// SLIP and foot placement (§2, Table 3); `slip.com_height` is the desired CoM height at
    /// support switch (§4.1: 0.40 m).
    pub slip: SlipParams,
    /// Task gains (Table 3) and CoM acceleration limits (§4.1).
    pub gains: TaskGains,
    pub estimator: EstimatorParams,
    pub gait: GaitParams,
    /// Desired walking speed, m/s (0: keep standing).
    pub speed: f64,
    /// QP backend of the whole-body controller.
    pub backend: QpBackend,
    /// Tolerances and the active-set iteration limit of the whole-body controller's QPs.
    pub hqp: HqpSettings,
    /// Lowest-priority torque smoothing ‖τ_{k+1} − τ_k‖² (§4.2, for the real robot).
    pub torque_smoothing: bool,
    /// Joint damping of the safe mode after a fall, N·m·s/rad.
    pub fault_damping: f64,
    /// Factor on the joint torques while the stance foot's contact switch is open in single
    /// support before the step's landing time. The whole-body controller's model holds that
    /// foot fixed on the ground; when it has rolled off a stair's edge or slides unloaded, the
    /// torques meant to push on the ground whip the light legs instead (a foot off an edge:
    /// ±100 N·m within 3 ticks, then a fall). After the landing time the gait unloads the
    /// stance foot on purpose (late touchdown, §2.4) and the torques are left whole.
    pub unloaded_stance_torque_scale: f64,
    /// The range the whole-body controller keeps each knee within ([`KneeRange`]).
    pub knee_range: KneeRange,
}

/// A configuration value that cannot work, with the field's name.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigError {
    pub field: &'static str,
    pub message: String,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "invalid config `{}`: {}", self.field, self.message)
    }
}

impl std::error::Error for ConfigError {}

fn check(
    field: &'static str,
    ok: bool,
    message: impl FnOnce() -> String,
) -> Result<(), ConfigError> {
    if ok {
        Ok(())
    } else {
        Err(ConfigError {
            field,
            message: message(),
        })
    }
}

impl Config {
    /// The highest desired speed a configuration takes, m/s.
    pub const MAX_SPEED: f64 = 2.0;

    /// Whether `speed` (m/s) is a desired speed a configuration takes: in [0, MAX_SPEED]. The
    /// check without an error value, for hosts that must not allocate (a CAN cycle).
    pub fn is_valid_speed(speed: f64) -> bool {
        (0.0..=Self::MAX_SPEED).contains(&speed)
    }

    /// The paper's 4.87 kg robot walking at 0.3 m/s (§4.1).
    pub fn paper() -> Self {
        let robot = RobotParams::table2();
        let mut slip = SlipParams::walking_robot();
        slip.mass = robot.total_mass();
        // §4.1 starts the optimization from 20 000 N/m and 100 N·s/m; with a constant slack
        // length that spring throws the 4.87 kg mass into flight (static compression 2.4 mm,
        // but l_slack − h = 5 cm), so the first return map has no touchdown and Eq. 7 cannot
        // start. We start from the static equilibrium k = m g / (l_slack − h) instead.
        let k = slip.mass * slip.gravity / (slip.l_slack - slip.com_height);
        slip.initial_u = nalgebra::Vector4::new(k, k, 60.0, 60.0);
        // The whole body tracks the SLIP's CoM height, so springs far from that equilibrium
        // (Eq. 7 otherwise reaches for 100 and 2 500 N/m in one step) bounce the robot: we
        // bound ks to [k/2, 2k]. b is bounded to [50, 200] N·s/m (damping ratio 0.37–1.5; the
        // paper's means are 130 and 178): with b down to 0, an early or late touchdown leaves
        // the reference bouncing at 2 Hz and the stairs of the course throw the robot (course
        // runs with 8 noise seeds: with b ∈ [0, 100] all fall on the stairs).
        slip.bounds.lower = nalgebra::Vector4::new(0.5 * k, 0.5 * k, 50.0, 50.0);
        slip.bounds.upper = nalgebra::Vector4::new(2.0 * k, 2.0 * k, 200.0, 200.0);
        // Eq. 5 on the whole robot. Table 3's [0.12, 0.2, 0.1] (kept for the SLIP experiment)
        // walks flat ground in MuJoCo but rings: touchdown speeds 0.17…0.60 m/s for 25 steps
        // before settling (max error 0.30 m/s after the start-up steps). The CoM's horizontal
        // motion is left to the pendulum in single support (see `wbc`), whose neutral foot
        // placement lies near K_vx = 0.18 s·v (the robot's mean speed equals the desired one
        // with the position error near 0). [0.18, 0.095, 0.04] with the start-up of
        // `GaitParams::launch_handover` gives max error 0.016 m/s on flat ground (with noise
        // seeds 1–4 ≤ 0.029; with the late foot at 1.0 m/s K_px 0.09–0.1 all stayed ≤ 0.03);
        // [0.2, 0.05, 0.04], with the position error carrying a −0.7 m offset, settled 4×
        // slower (0.078 m/s).
        slip.foot = FootPlacementGains {
            k_v: 0.18,
            k_p: 0.095,
            k_i: 0.04,
        };
        Self {
            robot,
            slip,
            gains: TaskGains::default(),
            estimator: EstimatorParams::default(),
            gait: GaitParams::default(),
            speed: 0.3,
            backend: QpBackend::default(),
            hqp: HqpSettings::default(),
            torque_smoothing: false,
            fault_damping: 1.0,
            unloaded_stance_torque_scale: 0.5,
            knee_range: KneeRange::default(),
        }
    }

    /// The robot's Eq. 5 on the [`PlacementVelocity::Predicted`] velocity, with
    /// [`GaitParams::predicted_placement_gains`](crate::gait::GaitParams), and a swing foot 4×
    /// as stiff (k_p × 4, k_d × 2: the same damping ratio) that follows its target when a push
    /// moves it (docs/walking.md: "Predicted foot placement"). The measured velocity's gains count on
    /// the foot lagging its swinging target; with that lag gone the course falls.
    pub fn with_predicted_placement(mut self) -> Self {
        self.gait.placement_velocity = PlacementVelocity::Predicted;
        self.gains.swing.kp *= 4.0;
        self.gains.swing.kd *= 2.0;
        self
    }

    /// The §4.1 large robot (1.2 m, 65 kg, `models/biped_large.xml`): the SLIP lengths scale
    /// with the leg length, times with its square root, stiffness with mass / length and
    /// damping with mass / √length (dynamic similarity).
    pub fn large() -> Self {
        let small = Self::paper();
        let robot = RobotParams::large();
        let length = robot.leg_length() / small.robot.leg_length();
        let mass = robot.total_mass() / small.robot.total_mass();
        let time = length.sqrt();
        let mut slip = small.slip;
        slip.mass = robot.total_mass();
        slip.l_slack *= length;
        slip.com_height *= length;
        slip.l_ret *= length;
        slip.t_swing *= time;
        slip.max_step_duration *= time;
        let scale = nalgebra::Vector4::new(mass / length, mass / length, mass / time, mass / time);
        slip.initial_u = slip.initial_u.component_mul(&scale);
        slip.bounds.lower = slip.bounds.lower.component_mul(&scale);
        slip.bounds.upper = slip.bounds.upper.component_mul(&scale);
        slip.foot.k_v *= time;
        slip.foot.k_p *= time;
        let mut gait = small.gait;
        gait.predicted_placement_gains.k_v *= time;
        gait.predicted_placement_gains.k_p *= time;
        gait.push_episode.speed_error *= time;
        gait.push_episode.stop_speed_error *= time;
        gait.push_episode.stop_gains.k_v *= time;
        gait.push_episode.stop_gains.k_p *= time;
        gait.launch_pushed_back *= time;
        gait.stop = gait.stop.scaled(length);
        Self {
            robot,
            slip,
            gait,
            fault_damping: small.fault_damping * mass * time,
            ..small
        }
    }

    /// Checks every value a user can set.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.robot.validate().map_err(|e| ConfigError {
            field: "robot",
            message: e.to_string(),
        })?;
        self.gains.validate().map_err(|message| ConfigError {
            field: "gains",
            message,
        })?;
        let s = &self.slip;
        check("speed", Self::is_valid_speed(self.speed), || {
            format!(
                "must be in [0, {}] m/s, got {}",
                Self::MAX_SPEED,
                self.speed
            )
        })?;
        check(
            "slip.com_height",
            s.com_height.is_finite() && s.com_height > 0.0 && s.com_height < s.l_slack,
            || {
                format!(
                    "must be in (0, l_slack = {}) m, got {}",
                    s.l_slack, s.com_height
                )
            },
        )?;
        check(
            "slip.com_height",
            s.com_height < self.robot.leg_length() + self.robot.torso.length,
            || format!("{} m is taller than the robot", s.com_height),
        )?;
        check(
            "slip.t_swing",
            s.t_swing.is_finite() && s.t_swing > 4.0 * s.dt,
            || format!("must exceed 4 control periods, got {} s", s.t_swing),
        )?;
        check("slip.mass", s.mass.is_finite() && s.mass > 0.0, || {
            format!("must be > 0, got {}", s.mass)
        })?;
        check(
            "estimator.dt",
            (self.estimator.dt - s.dt).abs() < 1e-12,
            || {
                format!(
                    "{} s differs from the SLIP period {} s",
                    self.estimator.dt, s.dt
                )
            },
        )?;
        self.gait.validate().map_err(|message| ConfigError {
            field: "gait",
            message,
        })?;
        self.gait
            .recovery
            .validate()
            .map_err(|message| ConfigError {
                field: "gait.recovery",
                message,
            })?;
        self.hqp.validate().map_err(|message| ConfigError {
            field: "hqp",
            message,
        })?;
        self.knee_range.validate().map_err(|message| ConfigError {
            field: "knee_range",
            message,
        })?;
        check(
            "fault_damping",
            self.fault_damping.is_finite() && self.fault_damping >= 0.0,
            || format!("must be >= 0, got {}", self.fault_damping),
        )?;
        let scale = self.unloaded_stance_torque_scale;
        check(
            "unloaded_stance_torque_scale",
            (0.0..=1.0).contains(&scale),
            || format!("must be in [0, 1], got {scale}"),
        )
    }
}

impl Default for Config {
    fn default() -> Self {
        Self::paper()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_presets_are_valid() {
        Config::paper().validate().unwrap();
        Config::large().validate().unwrap();
        let large = Config::large();
        assert!((large.slip.mass - 65.0).abs() < 0.01);
        assert!(large.slip.com_height < large.slip.l_slack);
    }

    #[test]
    fn predicted_placement_scales_its_gains_with_the_robot() {
        let small = Config::paper().with_predicted_placement();
        let large = Config::large().with_predicted_placement();
        for c in [small, large] {
            c.validate().unwrap();
            assert_eq!(c.gait.placement_velocity, PlacementVelocity::Predicted);
        }
        // The SLIP planner's Eq. 5 keeps its gains.
        assert_eq!(small.slip, Config::paper().slip);
        // Time scales with √length, as for the planner's gains.
        let (s, l) = (
            small.gait.predicted_placement_gains,
            large.gait.predicted_placement_gains,
        );
        let expected = large.slip.foot.k_v / small.slip.foot.k_v;
        assert!((l.k_v / s.k_v - expected).abs() < 1e-12);
        assert!((l.k_p / s.k_p - expected).abs() < 1e-12);
        assert_eq!(l.k_i, s.k_i);
        let (s, l) = (small.gait.push_episode, large.gait.push_episode);
        assert!((l.speed_error / s.speed_error - expected).abs() < 1e-12);
        assert!((l.stop_speed_error / s.stop_speed_error - expected).abs() < 1e-12);
        assert!((l.stop_gains.k_v / s.stop_gains.k_v - expected).abs() < 1e-12);
        assert!((l.stop_gains.k_p / s.stop_gains.k_p - expected).abs() < 1e-12);
        let swing = small.gains.swing;
        assert_eq!(swing.kp, Config::paper().gains.swing.kp * 4.0);
        assert_eq!(swing.kd, Config::paper().gains.swing.kd * 2.0);
    }

    #[test]
    fn bad_values_name_their_field() {
        type Spoil = fn(&mut Config);
        let cases: [(Spoil, &str); 14] = [
            (|c| c.speed = f64::NAN, "speed"),
            (|c| c.gait.contact_debounce = 0, "gait"),
            (|c| c.gait.min_swing_fraction = f64::NAN, "gait"),
            (|c| c.gait.max_slope = 2.0, "gait"),
            (|c| c.gait.recovery.min_hip_height = 0.96, "gait.recovery"),
            (|c| c.gait.recovery.speed_error = f64::NAN, "gait.recovery"),
            (|c| c.speed = 5.0, "speed"),
            (|c| c.slip.com_height = 0.6, "slip.com_height"),
            (|c| c.fault_damping = -1.0, "fault_damping"),
            (|c| c.hqp.rank_tol = f64::NAN, "hqp"),
            (|c| c.hqp.regularization = 0.0, "hqp"),
            (|c| c.hqp.active_set.max_iterations = 0, "hqp"),
            (
                |c| c.unloaded_stance_torque_scale = 1.5,
                "unloaded_stance_torque_scale",
            ),
            (
                |c| c.unloaded_stance_torque_scale = f64::NAN,
                "unloaded_stance_torque_scale",
            ),
        ];
        for (spoil, field) in cases {
            let mut c = Config::paper();
            spoil(&mut c);
            let e = c.validate().unwrap_err();
            assert_eq!(e.field, field);
            assert!(e.to_string().contains(field), "{e}");
        }
    }
}
