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
//!
//! Three more rules keep such a step within the stance leg's means:
//! - **Timing** ([`RecoveryParams::landing_time`]): the swing lands
//!   [`RecoveryParams::landing_margin`] before the hip, at its present speed, passes the
//!   stance foot's reach. A pushed CoM crosses the stance foot at up to 1.7 m/s, and a swing
//!   timed for the unpushed step (0.22 s) landed after the stance leg had run out of length.
//! - **Lowering delay** ([`RecoveryParams::lowering_delay`]): the CoM reference comes down only
//!   that long after the touchdown. Lowering at once asks the whole-body controller for §4.1's
//!   −8 m/s² limit of CoM acceleration, which leaves 9 N on the new stance foot: the old one,
//!   still under load, never lifts off, or the torso pitches over.
//! - **Late** (the landing time passes without contact): the step goes on as a late touchdown
//!   (`crate::gait`: the foot straight down where Eq. 5's target stands then, the CoM
//!   coming down), but that target stays within the leg's reach behind the hip. The landing,
//!   moved earlier by the timing rule, can come while the swing foot is still 6 cm above the
//!   floor; after a backward push Eq. 5's target then lay 18 cm behind the last reachable one,
//!   the foot was dragged back without touching and the robot fell. Ahead of the hip the
//!   target is left as it is: clamping it there too made 11 of the 12 ±5 N·s cases of
//!   `margins` fall (against 5). Over 192 pushes (±3…±5 N·s at 16 phases, 0.1 and 0.3 m/s)
//!   the rule halves the falls: 57 → 33, with the predicted placement 20 → 10.
//!
//! A recovery step also leaves Eq. 5's position integral `∫V_x dt − ∫V_x^d dt` as it was: the
//! walk re-anchors its schedule where the push has put it. With the push's displacement
//! integrated, the K_Ix term walked it off at the wrong speed: after +5 N·s at 0.3 m/s (the
//! predicted placement) the touchdowns ran at 0.14–0.27 m/s for 6 s once the steps had
//! recovered, and from 2 s after the 12 ±3 N·s pushes they were up to 0.097 m/s off (now
//! ≤ 0.020).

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
    /// Time after the touchdown before the CoM reference comes down, s.
    pub lowering_delay: f64,
    /// How long before the hip passes the stance foot's reach the swing lands, s.
    pub landing_margin: f64,
    /// Shortest time from now to a moved landing, s.
    pub min_time_to_landing: f64,
}

impl Default for RecoveryParams {
    fn default() -> Self {
        Self {
            speed_error: 0.35,
            leg_fraction: 0.95,
            min_hip_height: 0.88,
            lowering_rate: 1.0,
            lowering_delay: 0.1,
            landing_margin: 0.03,
            min_time_to_landing: 0.06,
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
            && self.leg_fraction <= 1.0
            && (0.0..f64::INFINITY).contains(&self.lowering_delay)
            && (0.0..f64::INFINITY).contains(&self.landing_margin)
            && self.min_time_to_landing > 0.0
            && self.min_time_to_landing.is_finite();
        if ok {
            Ok(())
        } else {
            Err(format!(
                "needs speed_error > 0, lowering_rate > 0, 0 < min_hip_height < \
                 leg_fraction <= 1, finite lowering_delay and landing_margin >= 0 and a finite \
                 min_time_to_landing > 0, got {self:?}"
            ))
        }
    }

    /// A recovery step's landing time, s after lift-off: `planned`, or
    /// [`RecoveryParams::landing_margin`] before the hip leaves the stance leg's reach,
    /// `leave` s from `now`, if that comes sooner; but no sooner than `earliest` after
    /// lift-off nor [`RecoveryParams::min_time_to_landing`] from now.
    pub fn landing_time(&self, now: f64, planned: f64, earliest: f64, leave: f64) -> f64 {
        let quick = (now + leave - self.landing_margin)
            .max(earliest)
            .max(now + self.min_time_to_landing);
        planned.min(quick)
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

    /// Time until the hip at `hip_x` (m), moving at `vx` (m/s), is [`Reach::max_offset`] past
    /// the stance foot at `foot_x`, ahead of it moving forward and behind it moving back, s:
    /// negative once past, infinite at rest.
    pub fn time_to_leave(&self, hip_x: f64, foot_x: f64, vx: f64) -> f64 {
        if vx == 0.0 {
            return f64::INFINITY;
        }
        (foot_x + self.max_offset().copysign(vx) - hip_x) / vx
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

    #[test]
    fn the_hip_leaves_the_reach_ahead_or_behind_the_stance_foot() {
        let reach = Reach::new(&RecoveryParams::default(), 0.5);
        let r = reach.max_offset();
        assert!((reach.time_to_leave(0.1, 0.0, 1.0) - (r - 0.1)).abs() < 1e-12);
        assert!((reach.time_to_leave(-0.1, 0.0, -0.5) - (r - 0.1) / 0.5).abs() < 1e-12);
        assert!(reach.time_to_leave(r + 0.01, 0.0, 1.0) < 0.0);
        assert_eq!(reach.time_to_leave(0.1, 0.0, 0.0), f64::INFINITY);
    }

    #[test]
    fn a_recovery_step_lands_before_the_hip_leaves_the_reach_within_its_bounds() {
        let p = RecoveryParams::default();
        // Leaving late: the planned landing stands.
        assert_eq!(p.landing_time(0.1, 0.22, 0.15, 0.5), 0.22);
        // Leaving in 0.12 s: landing 0.03 s before, at 0.19 s.
        assert!((p.landing_time(0.1, 0.22, 0.15, 0.12) - 0.19).abs() < 1e-12);
        // Past the reach: no sooner than 0.06 s from now, nor than the earliest contact.
        assert!((p.landing_time(0.1, 0.22, 0.15, -0.1) - 0.16).abs() < 1e-12);
        assert!((p.landing_time(0.02, 0.22, 0.15, -0.1) - 0.15).abs() < 1e-12);
        for bad in [
            RecoveryParams {
                min_time_to_landing: 0.0,
                ..p
            },
            RecoveryParams {
                landing_margin: f64::NAN,
                ..p
            },
            RecoveryParams {
                lowering_delay: -0.1,
                ..p
            },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
    }
}
