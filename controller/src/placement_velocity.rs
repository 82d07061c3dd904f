//! The CoM velocity `V_x` that Eq. 5 places the swing foot for, read in every control period.
//!
//! §4.1 reads the estimated CoM velocity ([`PlacementVelocity::Measured`]). On the robot it
//! swings within a step even when the gait is steady (0.22–0.40 m/s in a 0.3 m/s step): the
//! swing leg and the torso trade angular momentum with the CoM. Eq. 5's target moves with it
//! and the swing foot, chasing the target, lands 1.8 cm short of it on average (s.d. 1.5 cm).
//!
//! [`PlacementVelocity::Predicted`] reads instead the velocity at the step's landing time,
//! predicted by the linear inverted pendulum over the stance foot (ẍ = ω² x, ω² = g / h) from
//! `v_x + L_c / (m h)`, where `L_c` is the angular momentum about the CoM. With a point foot
//! the angular momentum about the contact, `m (h v_x − x v_z) + L_c`, changes only by
//! gravity's moment `m g x`, whatever the legs and torso do (Gong and Grizzle's ALIP), so this
//! velocity follows the pendulum where `v_x` does not. At the landing time the prediction's
//! horizon is 0 and Eq. 5 reads `v_x + L_c / (m h)`.

use crate::model::ModelTerms;
use nalgebra::Vector2;
use std::fmt;
use std::str::FromStr;

/// Which velocity Eq. 5 reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PlacementVelocity {
    /// The estimated CoM velocity now (§4.1).
    #[default]
    Measured,
    /// The pendulum's velocity at the landing time (see the module doc).
    Predicted,
}

impl PlacementVelocity {
    /// `V_x` for the model at the estimated state `terms`, the stance foot at `stance_foot`
    /// (world) and `time_to_landing` s left of the swing (≤ 0: landing now or late).
    pub fn velocity(
        self,
        terms: &ModelTerms,
        stance_foot: Vector2<f64>,
        time_to_landing: f64,
        gravity: f64,
    ) -> f64 {
        let v = terms.com.velocity.x;
        let rel = terms.com.position - stance_foot;
        if self == Self::Measured || rel.y <= 0.0 {
            return v;
        }
        let omega = (gravity / rel.y).sqrt();
        let pendulum = v + terms.centroidal_angular_momentum() / (terms.mass() * rel.y);
        let phase = omega * time_to_landing.max(0.0);
        pendulum * phase.cosh() + rel.x * omega * phase.sinh()
    }

    pub fn as_str(self) -> &'static str {
        match self {
            Self::Measured => "measured",
            Self::Predicted => "predicted",
        }
    }
}

impl fmt::Display for PlacementVelocity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for PlacementVelocity {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "measured" => Ok(Self::Measured),
            "predicted" => Ok(Self::Predicted),
            other => Err(format!(
                "unknown placement velocity {other:?} (measured | predicted)"
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::RobotModel;
    use crate::model::Vector7;
    use crate::params::RobotParams;

    /// The robot mid-step: stance (right) foot below and behind the CoM, joints moving.
    fn terms(qd: Vector7) -> ModelTerms {
        let model = RobotModel::new(&RobotParams::table2()).unwrap();
        let q = Vector7::from([0.0, 0.46, 0.05, -0.3, 0.5, 0.2, 0.9]);
        model.terms(&q, &qd).unwrap()
    }

    #[test]
    fn measured_is_the_com_velocity() {
        let t = terms(Vector7::from([0.3, 0.0, 0.5, 1.5, -2.0, 0.7, 3.0]));
        let foot = t.feet[0].position;
        let v = PlacementVelocity::Measured.velocity(&t, foot, 0.2, 9.81);
        assert_eq!(v, t.com.velocity.x);
    }

    #[test]
    fn predicted_follows_the_pendulum_to_the_landing_time() {
        // A rigid robot translating at 0.3 m/s: no angular momentum about the CoM, so at
        // landing time 0 the prediction is v_x; with time left, the closed-form pendulum.
        let t = terms(Vector7::from([0.3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]));
        assert!(t.centroidal_angular_momentum().abs() < 1e-12);
        let foot = t.feet[0].position;
        let now = PlacementVelocity::Predicted.velocity(&t, foot, 0.0, 9.81);
        assert!((now - 0.3).abs() < 1e-12, "{now}");
        let rel = t.com.position - foot;
        let w = (9.81 / rel.y).sqrt();
        let later = PlacementVelocity::Predicted.velocity(&t, foot, 0.1, 9.81);
        let expected = 0.3 * (0.1 * w).cosh() + rel.x * w * (0.1 * w).sinh();
        assert!((later - expected).abs() < 1e-12, "{later} vs {expected}");
        // A late swing (negative time left) reads the velocity now.
        let late = PlacementVelocity::Predicted.velocity(&t, foot, -0.05, 9.81);
        assert!((late - now).abs() < 1e-12);
    }

    #[test]
    fn predicted_adds_the_angular_momentum_about_the_com() {
        // Legs swinging: L_c / (m h) is added to v_x at the landing time.
        let t = terms(Vector7::from([0.0, 0.0, 0.0, 3.0, 0.0, -3.0, 0.0]));
        let foot = t.feet[0].position;
        let h = t.com.position.y - foot.y;
        let expected = t.com.velocity.x + t.centroidal_angular_momentum() / (t.mass() * h);
        let v = PlacementVelocity::Predicted.velocity(&t, foot, 0.0, 9.81);
        assert!((v - expected).abs() < 1e-12);
        assert!(
            (v - t.com.velocity.x).abs() > 1e-3,
            "the legs' momentum is not negligible"
        );
    }

    #[test]
    fn names_round_trip() {
        for p in [PlacementVelocity::Measured, PlacementVelocity::Predicted] {
            assert_eq!(p.to_string().parse::<PlacementVelocity>(), Ok(p));
        }
        assert!("capture".parse::<PlacementVelocity>().is_err());
    }
}
