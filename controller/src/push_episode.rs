//! Push episodes: after a hard push, a few steps with the swing foot held to Eq. 5's target
//! and gains made for a foot that gets there (our addition; the paper gives none).
//!
//! With the whole-body controller's swing gains (Table 3's k_p = 600, k_d = 35) the foot lands
//! short of Eq. 5's ζ_x: it follows the target, which swings with the CoM velocity within the
//! step, about 40 ms behind, and the velocity rises at the end of the stance while the foot
//! comes down. On flat ground at 0.3 m/s it lands 3.4 cm ahead of the CoM where ζ_x asks for
//! 5.2; in the first step after a +1 N·s push 6.6 cm where ζ_x asks for 12.4, so a push is
//! corrected with about half the gain Eq. 5 has. The walk's gains [0.18, 0.095, 0.04] are
//! tuned to that foot. A swing foot 4× stiffer in k_p and 2× in k_d lands nearer ζ_x, and with
//! K_vx, K_px = 0.15, 0.03 it recovers most pushes of ±3…±5 N·s, yet on the course it
//! catches stair corners (81 of seeds 1–256 walk with the stiffer foot alone, 196 with the
//! gains too, against 239). So the stiff foot and its gains hold only while a push lasts:
//! from the tick a recovery step's speed error passes [`PushEpisodeParams::speed_error`] (a
//! ±5 N·s push leaves 1.0–1.5 m/s, the course's touchdowns of seeds 1–20 stay below it) to
//! the end of the [`PushEpisodeParams::steps`] steps after it.

use nalgebra::Vector2;

use crate::params::FootPlacementGains;
use crate::swing_foot::Waypoint;

/// The push episode's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushEpisodeParams {
    /// |V_x − V_x^{n+1}| in a recovery step beyond which an episode starts, m/s (the large
    /// robot's is scaled with √length, as its gains; `large/course` with noise seeds 1–128
    /// walks 116 with the scaled one, 114 without, 117 without episodes).
    pub speed_error: f64,
    /// Steps after the one that started the episode that it lasts.
    pub steps: u32,
    /// Eq. 5's gains in the episode.
    pub gains: FootPlacementGains,
    /// Factors on the swing foot's k_p and k_d in the episode.
    pub swing_stiffness: [f64; 2],
}

impl Default for PushEpisodeParams {
    fn default() -> Self {
        Self {
            speed_error: 0.8,
            steps: 4,
            gains: FootPlacementGains {
                k_v: 0.15,
                k_p: 0.03,
                k_i: 0.04,
            },
            swing_stiffness: [4.0, 2.0],
        }
    }
}

impl PushEpisodeParams {
    /// Checks that every value is finite and non-negative, the stiffness factors positive.
    pub fn validate(&self) -> Result<(), String> {
        let g = &self.gains;
        let values = [self.speed_error, g.k_v, g.k_p, g.k_i];
        let [kp, kd] = self.swing_stiffness;
        if values.iter().all(|v| v.is_finite() && *v >= 0.0)
            && [kp, kd].iter().all(|v| v.is_finite() && *v > 0.0)
        {
            Ok(())
        } else {
            Err(format!(
                "needs finite speed_error and gains >= 0 and swing_stiffness > 0, got {self:?}"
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
                swing_stiffness: [0.0, 2.0],
                ..Default::default()
            },
        ] {
            assert!(bad.validate().is_err());
        }
    }
}
