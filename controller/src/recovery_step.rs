//! Recovery steps after a push (§4.1's disturbance): the reach of a point-footed leg and the
//! CoM lowering a long step needs.
//!
//! At walking height the hip stands about 0.91 of the leg length above the ground (CoM 0.40 m,
//! hip 0.46 m, leg 0.5 m), so a leg reaches only ~0.18 m ahead of the hip. A push that leaves
//! the CoM 0.4 m/s or more off the desired speed makes Eq. 5 ask for more (`K_vx·V_x` alone is
//! 0.25 m at 1.4 m/s): the swing foot then hovers short of the ground at full stretch, the
//! step never ends and the robot falls over it. A recovery step instead lands within the
//! reach of a leg whose hip has come down to [`RecoveryParams::min_hip_height`] and brings
//! the CoM reference down as far as the chosen foothold needs (rate-limited), so the foot
//! reaches the ground on time.

/// When and how far a swing becomes a recovery step (our choices; the paper gives none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecoveryParams {
    /// |V_x − V_x^{n+1}| beyond which a swing is a recovery step, m/s. Above the touchdown
    /// errors of the course (≤ 0.15 m/s noise-free), below a 2 N·s push's (0.4 m/s).
    pub speed_error: f64,
    /// Part of the leg length (hip to foot centre, straight) a recovery step may use.
    pub leg_fraction: f64,
    /// Lowest hip height above the landing, as a fraction of the leg length.
    pub min_hip_height: f64,
    /// Rate at which the CoM reference comes down (and back), m/s.
    pub lowering_rate: f64,
}

impl Default for RecoveryParams {
    fn default() -> Self {
        Self {
            speed_error: 0.35,
            leg_fraction: 0.95,
            min_hip_height: 0.88,
            lowering_rate: 1.0,
        }
    }
}

impl RecoveryParams {
    /// Checks the settings: a NaN or a hip above the usable leg would reach the tick's clamp.
    pub fn validate(&self) -> Result<(), String> {
        let ok = self.speed_error > 0.0
            && self.lowering_rate > 0.0
            && self.lowering_rate.is_finite()
            && self.min_hip_height > 0.0
            && self.min_hip_height < self.leg_fraction
            && self.leg_fraction <= 1.0;
        if ok {
            Ok(())
        } else {
            Err(format!(
                "needs speed_error > 0, lowering_rate > 0 and 0 < min_hip_height < \
                 leg_fraction <= 1, got {self:?}"
            ))
        }
    }
}

/// The reach of a leg of `leg_length` under [`RecoveryParams`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reach {
    /// Usable leg length, m.
    leg: f64,
    /// Lowest hip height above the landing, m.
    min_hip: f64,
}

impl Reach {
    pub fn new(params: &RecoveryParams, leg_length: f64) -> Self {
        Self {
            leg: params.leg_fraction * leg_length,
            min_hip: params.min_hip_height * leg_length,
        }
    }

    /// Largest horizontal distance from the hip to a foothold, m (at the lowest hip).
    pub fn max_offset(&self) -> f64 {
        (self.leg * self.leg - self.min_hip * self.min_hip)
            .max(0.0)
            .sqrt()
    }

    /// The highest hip height above the landing (m) from which a foothold `offset` m ahead
    /// of (or behind) the hip is within reach.
    pub fn hip_height(&self, offset: f64) -> f64 {
        (self.leg * self.leg - offset * offset)
            .max(0.0)
            .sqrt()
            .max(self.min_hip)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reach_is_the_leg_triangle() {
        let reach = Reach::new(&RecoveryParams::default(), 0.5);
        // 0.475 m of leg with the hip 0.44 m up reaches 0.179 m.
        assert!((reach.max_offset() - (0.475f64.powi(2) - 0.44f64.powi(2)).sqrt()).abs() < 1e-12);
        assert!((reach.hip_height(0.0) - 0.475).abs() < 1e-12);
        let d = 0.1;
        assert!((reach.hip_height(-d) - (0.475f64.powi(2) - d * d).sqrt()).abs() < 1e-12);
        // Beyond the reach the hip cannot come lower than its minimum.
        assert_eq!(reach.hip_height(0.3), 0.44);
    }
}
