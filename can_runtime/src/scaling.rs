//! Drive units ↔ joint units for one drive: encoder counts and counts/s → rad and rad/s
//! through the gear and direction, joint N·m → 0x6071 (‰ of the motor's rated torque).

use crate::config::DriveConfig;
use std::f64::consts::TAU;

/// The conversions of one drive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointScaling {
    /// rad of joint per encoder count (signed by the direction).
    rad_per_count: f64,
    zero_offset: i32,
    /// Joint N·m per ‰ of rated torque (signed by the direction).
    nm_per_permille: f64,
}

impl JointScaling {
    /// For `drive` whose motor has `rated_torque` N·m.
    pub fn new(drive: &DriveConfig, rated_torque: f64) -> Self {
        let dir = f64::from(drive.direction);
        Self {
            rad_per_count: dir * TAU / (f64::from(drive.counts_per_rev) * drive.gear),
            zero_offset: drive.zero_offset,
            nm_per_permille: dir * drive.gear * rated_torque / 1000.0,
        }
    }

    /// Joint angle (rad) of a position actual value.
    pub fn angle(&self, counts: i32) -> f64 {
        (i64::from(counts) - i64::from(self.zero_offset)) as f64 * self.rad_per_count
    }

    /// Joint rate (rad/s) of a velocity actual value.
    pub fn rate(&self, counts_per_s: i32) -> f64 {
        f64::from(counts_per_s) * self.rad_per_count
    }

    /// Position actual value of a joint angle (the emulator's side).
    pub fn counts(&self, angle: f64) -> i32 {
        ((angle / self.rad_per_count).round() as i64 + i64::from(self.zero_offset)) as i32
    }

    /// Velocity actual value of a joint rate (the emulator's side).
    pub fn counts_per_s(&self, rate: f64) -> i32 {
        (rate / self.rad_per_count).round() as i32
    }

    /// Target torque (‰ of rated) of a joint torque, rounded and saturated to i16.
    pub fn permille(&self, torque: f64) -> i16 {
        let v = (torque / self.nm_per_permille).round();
        if v.is_nan() {
            0
        } else {
            v.clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i16
        }
    }

    /// Joint torque (N·m) of a target torque.
    pub fn torque(&self, permille: i16) -> f64 {
        f64::from(permille) * self.nm_per_permille
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drive(direction: i8) -> DriveConfig {
        DriveConfig {
            joint: "knee_r".into(),
            node: 2,
            gear: 5.0,
            counts_per_rev: 4096,
            direction,
            zero_offset: 100,
            rated_torque: Some(2.0),
        }
    }

    #[test]
    fn counts_and_permille_follow_gear_direction_and_offset() {
        let s = JointScaling::new(&drive(-1), 2.0);
        // One joint turn = 5 motor turns = 20480 counts, negative direction.
        assert!((s.angle(100 - 20480) - TAU).abs() < 1e-12);
        assert_eq!(s.counts(TAU), 100 - 20480);
        assert!((s.rate(-20480) - TAU).abs() < 1e-12);
        // 10 N·m at the joint = 2 N·m at the motor = 1000 ‰, negative direction.
        assert_eq!(s.permille(10.0), -1000);
        assert!((s.torque(-1000) - 10.0).abs() < 1e-12);
        assert_eq!(s.permille(1e9), i16::MIN);
        assert_eq!(s.permille(f64::NAN), 0);
    }
}
