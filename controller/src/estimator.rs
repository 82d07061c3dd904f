//! Floating-base state from what the robot measures (DESIGN.md, paper §3.2, §4.1): body pitch
//! and pitch rate from the IMU, hip position and velocity from the stance leg's kinematics
//! fused with the accelerometer, joint rates and gyro low-passed as §4.1 suggests.
//!
//! The stance foot is taken as fixed in the world, so the hip is at `anchor − r(q)` with r the
//! foot relative to the hip, and moves at `−ṙ`. That kinematic velocity is fused with the
//! integrated accelerometer by a complementary filter of time constant
//! [`EstimatorParams::fusion_time_constant`]: the kinematics fix the low frequencies, the
//! accelerometer smooths the step changes of ṙ at touchdown (contact chatter) and the noise of
//! differentiated encoders. While the stance foot's contact switch is open in single support
//! (an unloaded foot that may slide, as on a ramp) the kinematics are not fused: the base coasts on the
//! accelerometer and the anchor moves with the foot. The accelerometer sits on the torso, `imu_position` above the hip:
//! its lever arm (ω̇ × r + ω × (ω × r)) is removed with ω̇ differenced from the gyro — a hip
//! torque of a few N·m gives the light torso hundreds of rad/s², tens of m/s² at the IMU.

use crate::io::Sensors;
use crate::model::{Foot, ModelError, ModelTerms, RobotModel, Vector7, dof};
use nalgebra::Vector2;

/// Filter settings of the estimator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorParams {
    /// Control period, s.
    pub dt: f64,
    /// Cut-off of the first-order low-pass on joint rates and the gyro, Hz.
    pub rate_cutoff_hz: f64,
    /// Time constant of the kinematics/accelerometer complementary filter, s.
    pub fusion_time_constant: f64,
}

impl Default for EstimatorParams {
    fn default() -> Self {
        Self {
            dt: 0.002,
            rate_cutoff_hz: 100000.0,
            fusion_time_constant: 0.03,
        }
    }
}

/// The estimated generalized state, in the coordinates of `models/biped.xml`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// q = [x, z, pitch, hip_r, knee_r, hip_l, knee_l]: x, z of the hip in the estimator's
    /// world frame (origin at the first stance foot).
    pub q: Vector7,
    /// q̇, same order.
    pub qd: Vector7,
}

/// The base-state estimator. Allocation-free per tick.
#[derive(Debug, Clone)]
pub struct Estimator {
    params: EstimatorParams,
    model: RobotModel,
    stance: Foot,
    /// World position of the stance foot.
    anchor: Vector2<f64>,
    velocity: Vector2<f64>,
    rates: [f64; 5],
    /// The raw gyro of the last tick, for ω̇.
    last_gyro: f64,
    /// Single support (the gait's stance foot is the anchor); false in double support.
    single_support: bool,
    started: bool,
    /// The model at the estimated state (world frame), filled by [`Estimator::update`].
    terms: ModelTerms,
    estimate: Estimate,
}

/// First-order low-pass gain for a cut-off `hz` at period `dt`.
fn low_pass_gain(dt: f64, hz: f64) -> f64 {
    let tau = 1.0 / (2.0 * std::f64::consts::PI * hz);
    dt / (dt + tau)
}

impl Estimator {
    /// An estimator for `model`, starting on `stance`.
    pub fn new(params: EstimatorParams, model: RobotModel, stance: Foot) -> Self {
        Self {
            params,
            model,
            stance,
            anchor: Vector2::zeros(),
            velocity: Vector2::zeros(),
            rates: [0.0; 5],
            last_gyro: 0.0,
            single_support: false,
            started: false,
            terms: ModelTerms::default(),
            estimate: Estimate {
                q: Vector7::zeros(),
                qd: Vector7::zeros(),
            },
        }
    }

    /// Forgets everything: the next update re-anchors on `stance` at the origin.
    pub fn reset(&mut self, stance: Foot) {
        self.stance = stance;
        self.single_support = false;
        self.started = false;
        self.velocity = Vector2::zeros();
    }

    /// The foot the estimate is anchored on.
    pub fn stance(&self) -> Foot {
        self.stance
    }

    /// The support from the next tick on: single support on `Some(foot)` re-anchors on it at
    /// its current estimated world position (support switch); `None` (double support) keeps
    /// the anchor foot.
    pub fn set_support(&mut self, single: Option<Foot>) {
        self.single_support = single.is_some();
        if let Some(foot) = single {
            if foot != self.stance && self.started {
                self.anchor = self.terms.foot(foot).position;
            }
            self.stance = foot;
        }
    }

    /// The rigid-body model at the last estimate (D, h, Jacobians, points in the world frame).
    pub fn terms(&self) -> &ModelTerms {
        &self.terms
    }

    /// One tick: filters the rates, evaluates the model once at the hip-relative state, fuses
    /// the accelerometer, and moves the model's terms to the estimated base state
    /// ([`ModelTerms::translate`]). Fails only on non-finite sensor values.
    pub fn update(&mut self, s: &Sensors) -> Result<&Estimate, ModelError> {
        let raw = [
            s.imu_pitch_rate,
            s.joint_vel[0],
            s.joint_vel[1],
            s.joint_vel[2],
            s.joint_vel[3],
        ];
        let a = low_pass_gain(self.params.dt, self.params.rate_cutoff_hz);
        for (f, r) in self.rates.iter_mut().zip(raw) {
            *f = if self.started { *f + a * (r - *f) } else { r };
        }
        let mut q = Vector7::zeros();
        let mut qd = Vector7::zeros();
        q[dof::PITCH] = s.imu_pitch;
        qd[dof::PITCH] = self.rates[0];
        for (k, j) in dof::ACTUATED.into_iter().enumerate() {
            q[j] = s.joint_pos[k];
            qd[j] = self.rates[k + 1];
        }
        // Hip at the origin and at rest: foot positions and velocities relative to the hip.
        self.model.compute(&q, &qd, &mut self.terms)?;
        let foot = self.terms.foot(self.stance);
        if !self.started {
            // Start with the hip above the world origin and the stance foot on z = 0.
            self.anchor = Vector2::new(foot.position.x, 0.0);
            self.velocity = -foot.velocity;
            self.last_gyro = s.imu_pitch_rate;
            self.started = true;
        }
        let hip = self.anchor - foot.position;
        let kinematic_velocity = -foot.velocity;
        let dt = self.params.dt;
        let (sin, cos) = s.imu_pitch.sin_cos();
        let rotate = |v: Vector2<f64>| Vector2::new(cos * v.x + sin * v.y, -sin * v.x + cos * v.y);
        let [fx, fz] = s.imu_accel;
        let imu = rotate(Vector2::new(fx, fz)) - Vector2::new(0.0, self.model.params().gravity);
        // Planar rotation about +y: ω̇ × r = ω̇ (r_z, −r_x), ω × (ω × r) = −ω² r.
        let r = rotate(self.model.params().imu_position);
        let (w, w_dot) = (s.imu_pitch_rate, (s.imu_pitch_rate - self.last_gyro) / dt);
        self.last_gyro = s.imu_pitch_rate;
        let accel = imu - w_dot * Vector2::new(r.y, -r.x) + w * w * r;
        let blend = dt / (self.params.fusion_time_constant + dt);
        self.velocity += accel * dt;
        // In single support an open stance switch means an unloaded foot that may slide: its
        // kinematics say nothing of the base then, which coasts on the accelerometer, and the
        // anchor follows the foot. (In double support the controller may unload the anchor
        // foot while the other carries the robot.)
        let hip = if self.single_support && !s.contact[self.stance.index()] {
            let last = Vector2::new(self.estimate.q[dof::X], self.estimate.q[dof::Z]);
            let hip = last + self.velocity * dt;
            self.anchor = hip + foot.position;
            hip
        } else {
            self.velocity += (kinematic_velocity - self.velocity) * blend;
            hip
        };
        q[dof::X] = hip.x;
        q[dof::Z] = hip.y;
        qd[dof::X] = self.velocity.x;
        qd[dof::Z] = self.velocity.y;
        self.terms.translate(hip, self.velocity);
        self.estimate = Estimate { q, qd };
        Ok(&self.estimate)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::RobotParams;

    /// models/biped.xml's `walk_start` keyframe at rest: hip 0.47 m above the foot centres'
    /// level (feet spheres of 1 cm on the floor).
    fn standing(time: f64) -> Sensors {
        Sensors {
            time,
            joint_pos: [-0.512045, 0.764686, -0.25264, 0.764686],
            joint_vel: [0.0; 4],
            imu_pitch: 0.0,
            imu_pitch_rate: 0.0,
            imu_accel: [0.0, 9.81],
            contact: [true, true],
        }
    }

    fn estimator() -> Estimator {
        let model = RobotModel::new(&RobotParams::table2()).unwrap();
        Estimator::new(EstimatorParams::default(), model, Foot::Right)
    }

    #[test]
    fn standing_still_is_at_rest_above_the_stance_foot() {
        let mut e = estimator();
        for k in 0..100 {
            e.update(&standing(0.002 * f64::from(k))).unwrap();
        }
        let est = e.estimate;
        assert!(
            (est.q[dof::Z] - (0.47 - 0.01)).abs() < 1e-5,
            "{}",
            est.q[dof::Z]
        );
        assert!(est.q[dof::X].abs() < 1e-12);
        assert!(est.qd.norm() < 1e-9, "{}", est.qd);
    }

    #[test]
    fn switching_the_stance_foot_keeps_the_hip_in_place() {
        let mut e = estimator();
        e.update(&standing(0.0)).unwrap();
        let before = e.estimate.q;
        e.set_support(Some(Foot::Left));
        e.update(&standing(0.002)).unwrap();
        assert!((e.estimate.q - before).norm() < 1e-12);
        assert_eq!(e.stance(), Foot::Left);
    }

    #[test]
    fn a_level_accelerometer_carries_the_velocity_between_kinematic_updates() {
        // Kinematics say "at rest"; the accelerometer says 1 m/s² forward: the complementary
        // filter settles at a·τ (1 − e^(−t/τ)) ≈ 0.029 m/s after 0.1 s, not the free 0.1 m/s.
        let mut e = estimator();
        e.update(&standing(0.0)).unwrap();
        let mut s = standing(0.0);
        s.imu_accel = [1.0, 9.81];
        for k in 1..=50 {
            s.time = 0.002 * f64::from(k);
            e.update(&s).unwrap();
        }
        let v = e.estimate.qd[dof::X];
        let tau = EstimatorParams::default().fusion_time_constant;
        let expected = tau * (1.0 - (-0.1 / tau).exp());
        assert!((v - expected).abs() < 0.003, "{v} vs {expected}");
    }

    #[test]
    fn an_unloaded_stance_foot_leaves_the_base_to_the_accelerometer() {
        // The same 1 m/s² forward in single support on the right foot, whose switch is open
        // (the left one's closing does not matter): no kinematic pull
        // toward rest, the velocity integrates freely to 0.1 m/s and the hip moves with it.
        let mut e = estimator();
        e.update(&standing(0.0)).unwrap();
        e.set_support(Some(Foot::Right));
        let x0 = e.estimate.q[dof::X];
        let mut s = standing(0.0);
        s.imu_accel = [1.0, 9.81];
        s.contact = [false, true];
        for k in 1..=50 {
            s.time = 0.002 * f64::from(k);
            e.update(&s).unwrap();
        }
        let (x, v) = (e.estimate.q[dof::X] - x0, e.estimate.qd[dof::X]);
        assert!((v - 0.1).abs() < 1e-9, "{v}");
        assert!((x - 0.5 * 0.1 * 0.1).abs() < 3e-4, "{x}");
        // Loaded again, the kinematics take over from where the foot now is: no jump.
        s.contact = [true, true];
        s.imu_accel = [0.0, 9.81];
        e.update(&s).unwrap();
        assert!((e.estimate.q[dof::X] - x0 - x).abs() < 1e-9);
    }

    #[test]
    fn non_finite_sensors_are_an_error() {
        let mut e = estimator();
        let mut s = standing(0.0);
        s.joint_pos[1] = f64::NAN;
        assert!(e.update(&s).is_err());
    }
}
