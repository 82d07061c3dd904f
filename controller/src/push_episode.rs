//! Push episodes: after a push, a few steps placed by the predicted velocity with a swing
//! foot that gets there (our addition; the paper gives none).
//!
//! With the whole-body controller's swing gains (Table 3's k_p = 600, k_d = 35) the foot lands
//! short of Eq. 5's ζ_x: it follows the target, which swings with the CoM velocity within the
//! step, about 40 ms behind, and the velocity rises at the end of the stance while the foot
//! comes down. On flat ground at 0.3 m/s it lands 3.4 cm ahead of the CoM where ζ_x asks for
//! 5.2. The walk's gains [0.18, 0.095, 0.04] are tuned to that foot. After a push the lag
//! overshoots: the velocity falls through the stance, the foot lands where an earlier, faster
//! velocity asked, and the touchdown speeds ring (after +1 N·s at 0.3 m/s: 0.53, 0.19, 0.03,
//! 0.17, 0.37, 0.42 m/s). In an episode Eq. 5 reads [`PlacementVelocity::Predicted`] (the
//! pendulum's velocity at the landing time) with
//! [`GaitParams::predicted_placement_gains`], near the pendulum's one-step deadbeat gains,
//! and the swing foot a stiffer PD that follows its target: what
//! `Config::with_predicted_placement` does for the whole walk. That option alone recovers
//! pushes better but walks the course less often (its stiff foot catches stair corners), so
//! an episode holds only from the tick the pendulum's velocity v_x + L_c/(m h) lies more than
//! [`PushEpisodeParams::speed_error`] off V_x^{n+1} to the end of the
//! [`PushEpisodeParams::steps`] steps after it. (That velocity leaves out the angular
//! momentum the legs and torso trade within each step, which swings the measured one over
//! 0.22–0.40 m/s in a steady 0.3 m/s step.) The course's terrain errors get episodes too.
//! - **Speed changes** start none: not while the commanded speed ramps (the CoM lags it by
//!   more), nor for [`PushEpisodeParams::settle_steps`] touchdowns after.
//! - **Stops:** a stop ends an episode begun walking. In a stop only a hard push
//!   ([`PushEpisodeParams::stop_speed_error`]) starts one, on the measured velocity with
//!   [`PushEpisodeParams::stop_gains`], as all episodes did before.
//!
//! Measured against those earlier episodes (docs/controller.md, "Push episodes on the
//! predicted placement"): `falls` over noise seeds 1–1024 walks 978 (960), `margins`'
//! ±5 N·s falls 1 of 12 (4), and ±1 N·s at 0.3 m/s leaves 0.03–0.06 m/s from the 3rd
//! touchdown (0.12–0.27 m/s).
//!
//! [`PlacementVelocity::Predicted`]: crate::placement_velocity::PlacementVelocity::Predicted
//! [`GaitParams::predicted_placement_gains`]: crate::gait::GaitParams::predicted_placement_gains

use nalgebra::Vector2;

use crate::params::FootPlacementGains;
use crate::swing_foot::Waypoint;

/// The push episode's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushEpisodeParams {
    /// |v_x + L_c/(m h) − V_x^{n+1}| in a step beyond which an episode starts, m/s (the large
    /// robot's is scaled with √length, as its gains).
    pub speed_error: f64,
    /// The same in a stop ([`crate::stop`]), where only a recovery step starts an episode,
    /// m/s (scaled as `speed_error`). A stop ends an episode begun walking.
    pub stop_speed_error: f64,
    /// Eq. 5's gains in an episode begun in a stop, on the measured velocity.
    pub stop_gains: FootPlacementGains,
    /// Steps after the one that started the episode that it lasts.
    pub steps: u32,
    /// Touchdowns after a change of the commanded speed before an episode may start: the CoM
    /// follows the command within about three steps (§4.1).
    pub settle_steps: u32,
    /// Factors on the swing foot's k_p and k_d in the episode.
    pub swing_stiffness: [f64; 2],
}

impl Default for PushEpisodeParams {
    fn default() -> Self {
        Self {
            speed_error: 0.15,
            stop_speed_error: 0.8,
            stop_gains: FootPlacementGains {
                k_v: 0.15,
                k_p: 0.03,
                k_i: 0.04,
            },
            steps: 4,
            settle_steps: 3,
            swing_stiffness: [4.0, 2.0],
        }
    }
}

impl PushEpisodeParams {
    /// Checks that the speed error is finite and non-negative, the stiffness factors positive.
    pub fn validate(&self) -> Result<(), String> {
        let [kp, kd] = self.swing_stiffness;
        let g = &self.stop_gains;
        if [self.speed_error, self.stop_speed_error, g.k_v, g.k_p, g.k_i]
            .iter()
            .all(|v| v.is_finite() && *v >= 0.0)
            && [kp, kd].iter().all(|v| v.is_finite() && *v > 0.0)
        {
            Ok(())
        } else {
            Err(format!(
                "needs finite speed errors and gains >= 0 and swing_stiffness > 0, got {self:?}"
            ))
        }
    }

    /// The swing reference `w` for a foot at `position`, moving at `velocity`, that makes the
    /// whole-body controller's swing PD (Eq. 13) act with its k_p and k_d times
    /// [`PushEpisodeParams::swing_stiffness`]: k_p (p* − p) becomes k_p (p' − p) with
    /// p' = p + s_p (p* − p), the same for the velocity with s_d.
    pub fn stiffen(&self, w: Waypoint, position: Vector2<f64>, velocity: Vector2<f64>) -> Waypoint {
        let [sp, sd] = self.swing_stiffness;
        Waypoint {
            position: position + (w.position - position) * sp,
            velocity: velocity + (w.velocity - velocity) * sd,
            acceleration: w.acceleration,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stiffened_reference_scales_the_pd_terms() {
        let params = PushEpisodeParams::default();
        let (p, v) = (Vector2::new(0.1, 0.02), Vector2::new(0.5, -0.1));
        let w = Waypoint {
            position: Vector2::new(0.15, 0.0),
            velocity: Vector2::new(0.3, -0.2),
            acceleration: Vector2::new(1.0, 2.0),
        };
        let s = params.stiffen(w, p, v);
        assert!((s.position - p - (w.position - p) * 4.0).norm() < 1e-15);
        assert!((s.velocity - v - (w.velocity - v) * 2.0).norm() < 1e-15);
        assert_eq!(s.acceleration, w.acceleration);
    }

    #[test]
    fn settings_are_checked() {
        assert!(PushEpisodeParams::default().validate().is_ok());
        for bad in [
            PushEpisodeParams {
                speed_error: f64::NAN,
                ..Default::default()
            },
            PushEpisodeParams {
                stop_speed_error: -0.1,
                ..Default::default()
            },
            PushEpisodeParams {
                swing_stiffness: [0.0, 2.0],
                ..Default::default()
            },
        ] {
            assert!(bad.validate().is_err());
        }
    }
}
