//! What the controller reads and writes each 2 ms tick (DESIGN.md: "Sensors are what the
//! hardware has"): the robot's measurements in, four joint torques and diagnostics out.

/// The measurements of one control tick (paper §3.2, §4.2).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sensors {
    /// Time of the measurement (s).
    pub time: f64,
    /// Joint angles [hip_r, knee_r, hip_l, knee_l] (rad).
    pub joint_pos: [f64; 4],
    /// Joint rates, same order (rad/s).
    pub joint_vel: [f64; 4],
    /// Body pitch from the IMU's orientation, about the world y axis (rad).
    pub imu_pitch: f64,
    /// Body pitch rate from the gyro (rad/s).
    pub imu_pitch_rate: f64,
    /// Accelerometer (specific force) in the body frame, [x forward, z up] (m/s²).
    pub imu_accel: [f64; 2],
    /// Foot contact switches [right, left].
    pub contact: [bool; 2],
}

/// What the controller is doing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Status {
    /// Double support, holding the CoM over the feet.
    #[default]
    Standing,
    /// Walking: SLIP stance and swing.
    Walking,
    /// A fall was detected; the controller damps the joints.
    Fault,
    /// Zero torque: set by a host that cannot run the controller (the MuJoCo plugin while the
    /// model's timestep does not divide the control period).
    Stopped,
}

/// The pitch (rotation about the world y axis) of a unit quaternion `[w, x, y, z]` of a body
/// that only rotates about y (MuJoCo's `framequat` order).
pub fn pitch_from_quat(q: [f64; 4]) -> f64 {
    let [w, x, y, z] = q;
    // R[0][2] = 2(xz + wy), R[2][2] = 1 - 2(x² + y²): pitch = atan2(R02, R22).
    (2.0 * (x * z + w * y)).atan2(1.0 - 2.0 * (x * x + y * y))
}

/// The controller's period, s (paper §1: 500 Hz over CANopen).
pub const CONTROL_PERIOD: f64 = 0.002;

/// The physics steps of `timestep` s in one [`CONTROL_PERIOD`], if a whole number of them fills
/// it (to 1 ns): a host steps the controller every that many.
pub fn steps_per_period(timestep: f64) -> Option<usize> {
    let n = (CONTROL_PERIOD / timestep).round();
    (timestep.is_finite()
        && timestep > 0.0
        && n >= 1.0
        && (n * timestep - CONTROL_PERIOD).abs() <= 1e-9)
        .then_some(n as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pitch_of_a_rotation_about_y() {
        for angle in [-2.5_f64, -0.7, 0.0, 0.3, 1.2, 3.0] {
            let q = [(angle / 2.0).cos(), 0.0, (angle / 2.0).sin(), 0.0];
            assert!((pitch_from_quat(q) - angle).abs() < 1e-12, "{angle}");
        }
    }

    #[test]
    fn timesteps_that_divide_the_period_give_their_step_count() {
        assert_eq!(steps_per_period(0.002), Some(1));
        assert_eq!(steps_per_period(0.0005), Some(4));
        assert_eq!(steps_per_period(0.002 / 3.0), Some(3));
        for bad in [0.0007, 0.0003, 0.00125, 0.003, 0.004, 0.0, -0.001, f64::NAN] {
            assert_eq!(steps_per_period(bad), None, "{bad}");
        }
    }
}
