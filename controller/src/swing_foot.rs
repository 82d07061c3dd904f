//! The robot's swing-foot trajectory (§2.2, §2.4) in the world frame.
//!
//! Horizontally the foot moves from where it lifted off to Eq. 5's placement ζ_x ahead of the
//! CoM, re-evaluated every tick from the estimated velocity (§4.1), with a minimum-jerk blend
//! over the predicted step duration T. Vertically it rises by `clearance` above the higher of
//! its start and the stance foot at mid-swing (the swing leg's maximum contraction l_ret below
//! the CoM height) and comes down to the virtual foot placement — the stance foot's height,
//! Eq. 6 — at T with zero velocity, so a foot that lands on time does not strike the ground.
//! Stepping up, it meets the ground early; stepping down, it keeps descending at
//! `late_speed` after T until the contact switch closes (§2.4).

use nalgebra::Vector2;

/// A reference point with velocity and acceleration (world x–z).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Waypoint {
    pub position: Vector2<f64>,
    pub velocity: Vector2<f64>,
    pub acceleration: Vector2<f64>,
}

/// One swing from lift-off to the landing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwingFoot {
    /// Foot position at lift-off.
    start: Vector2<f64>,
    /// Height of the virtual foot placement (the stance foot's, Eq. 6).
    ground: f64,
    clearance: f64,
    duration: f64,
    late_speed: f64,
    /// The time and the blend's phase at the last [`SwingFoot::retime`] (0, 0 until one).
    retimed: (f64, f64),
}

/// Minimum-jerk blend s ↦ 10s³ − 15s⁴ + 6s⁵ and its first two derivatives in s.
fn blend(s: f64) -> [f64; 3] {
    [
        s * s * s * (10.0 + s * (-15.0 + 6.0 * s)),
        30.0 * s * s * (1.0 - s) * (1.0 - s),
        60.0 * s * (1.0 - s) * (1.0 - 2.0 * s),
    ]
}

/// Bump s ↦ 64 s³(1 − s)³: 1 at s = ½, 0 with zero slope and curvature at 0 and 1.
fn bump(s: f64) -> [f64; 3] {
    let (a, b) = (s * (1.0 - s), 1.0 - 2.0 * s);
    [
        64.0 * a * a * a,
        192.0 * a * a * b,
        192.0 * a * (2.0 * b * b - 2.0 * a),
    ]
}

impl SwingFoot {
    /// A swing from `start` landing at the height `ground` after `duration` s.
    pub fn new(
        start: Vector2<f64>,
        ground: f64,
        clearance: f64,
        duration: f64,
        late_speed: f64,
    ) -> Self {
        Self {
            start,
            ground,
            clearance,
            duration: duration.max(1e-3),
            late_speed,
            retimed: (0.0, 0.0),
        }
    }

    /// The landing time T after lift-off, s.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Moves the landing time to `duration` s after lift-off, from `t` on (a recovery step's
    /// timing, [`crate::recovery_step::RecoveryParams::landing_time`]): the blend's phase goes
    /// on from where it is at `t` and reaches 1 at the new landing time, so the target stays
    /// continuous. `duration` must lie after `t`.
    pub fn retime(&mut self, t: f64, duration: f64) {
        debug_assert!(duration > t, "{duration} after {t}");
        self.retimed = (t, self.phase(t)[0].clamp(0.0, 1.0));
        self.duration = duration;
    }

    /// The blend's phase at `t` and its first two rates, 1/s and 1/s²: `t/T`, `1/T` and
    /// `1/T²` until a retime.
    fn phase(&self, t: f64) -> [f64; 3] {
        let (t0, s0) = self.retimed;
        let (left, remaining) = (1.0 - s0, self.duration - t0);
        [
            s0 + left * (t - t0) / remaining,
            left / remaining,
            left * left / (remaining * remaining),
        ]
    }

    /// The target at `t` s after lift-off, landing `target_x` (world x, moving with the CoM at
    /// `target_vx`). The velocity carries the target's motion (`target_vx`·b); the
    /// acceleration leaves out its derivative 2·`target_vx`·ḃ on purpose: with it the foot
    /// lands nearer ζ_x and the course falls more often (204 of noise seeds 1–256 walk,
    /// against 240; docs/walking.md, "Where the course's touchdown errors come from").
    pub fn at(&self, t: f64, target_x: f64, target_vx: f64) -> Waypoint {
        let [s, inv, inv2] = self.phase(t);
        let s = s.clamp(0.0, 1.0);
        let [b, db, ddb] = blend(s);
        let [h, dh, ddh] = bump(s);
        let dx = target_x - self.start.x;
        let dz = self.ground - self.start.y;
        let apex = self.clearance + (self.start.y.max(self.ground) - self.start.y) - 0.5 * dz;
        let mut w = Waypoint {
            position: Vector2::new(self.start.x + dx * b, self.start.y + dz * b + apex * h),
            velocity: Vector2::new(dx * db * inv + target_vx * b, (dz * db + apex * dh) * inv),
            acceleration: Vector2::new(dx * ddb * inv2, (dz * ddb + apex * ddh) * inv2),
        };
        if t > self.duration {
            w.position.y = self.ground - self.late_speed * (t - self.duration);
            w.velocity.y = -self.late_speed;
            w.acceleration.y = 0.0;
        }
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lands_at_the_target_with_zero_vertical_velocity() {
        let swing = SwingFoot::new(Vector2::new(-0.1, 0.0), 0.0, 0.06, 0.25, 0.3);
        let w = swing.at(0.25, 0.05, 0.0);
        assert!((w.position - Vector2::new(0.05, 0.0)).norm() < 1e-12);
        assert!(w.velocity.norm() < 1e-12);
        let apex = swing.at(0.125, 0.05, 0.0);
        assert!((apex.position.y - 0.06).abs() < 1e-12);
    }

    #[test]
    fn clears_a_step_up_and_descends_when_late() {
        // Lift-off at 0, the stance foot (and the virtual placement) 5 cm higher.
        let swing = SwingFoot::new(Vector2::new(0.0, 0.0), 0.05, 0.06, 0.2, 0.3);
        let mid = swing.at(0.1, 0.1, 0.0);
        assert!(mid.position.y > 0.05 + 0.06 - 1e-9, "{}", mid.position.y);
        let late = swing.at(0.3, 0.1, 0.0);
        assert!((late.position.y - (0.05 - 0.03)).abs() < 1e-12);
        assert_eq!(late.velocity.y, -0.3);
    }

    #[test]
    fn a_retimed_swing_goes_on_from_where_it_is_and_lands_at_the_new_time() {
        let planned = SwingFoot::new(Vector2::new(-0.1, 0.0), 0.0, 0.06, 0.25, 0.3);
        let mut quick = planned;
        quick.retime(0.08, 0.18);
        assert_eq!(quick.duration(), 0.18);
        let (before, after) = (planned.at(0.08, 0.1, 0.0), quick.at(0.08, 0.1, 0.0));
        assert!((before.position - after.position).norm() < 1e-12);
        // The rest of the blend runs in 0.10 s instead of 0.17 s.
        let ratio = 0.17 / 0.10;
        assert!((after.velocity.x - ratio * before.velocity.x).abs() < 1e-12);
        let w = quick.at(0.18, 0.1, 0.0);
        assert!((w.position - Vector2::new(0.1, 0.0)).norm() < 1e-12);
        assert!(w.velocity.norm() < 1e-12);
        assert_eq!(quick.at(0.2, 0.1, 0.0).velocity.y, -0.3);
        // A swing never retimed is the plain blend over its duration.
        let mut same = planned;
        same.retime(0.0, 0.25);
        assert_eq!(same.at(0.1, 0.1, 0.0), planned.at(0.1, 0.1, 0.0));
    }

    #[test]
    fn velocity_and_acceleration_are_the_derivatives() {
        let mut swing = SwingFoot::new(Vector2::new(-0.08, 0.02), 0.0, 0.05, 0.3, 0.3);
        swing.retime(0.05, 0.24);
        let h = 1e-6;
        for k in 6..24 {
            let t = 0.01 * f64::from(k);
            let (a, b) = (swing.at(t - h, 0.04, 0.0), swing.at(t + h, 0.04, 0.0));
            let w = swing.at(t, 0.04, 0.0);
            let v = (b.position - a.position) / (2.0 * h);
            let acc = (b.velocity - a.velocity) / (2.0 * h);
            assert!((v - w.velocity).norm() < 1e-6, "v at {t}");
            assert!((acc - w.acceleration).norm() < 1e-4, "a at {t}");
        }
    }
}
