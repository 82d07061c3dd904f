//! One reading of the robot's sensors before the contact threshold, and its conversion to the
//! controller's [`Sensors`]. Pure Rust (no MuJoCo): shared by the runner and, compiled into it
//! from this file, the MuJoCo plugin (`mujoco_plugin/`), so both threshold and add noise
//! ([`crate::sensor_noise`]) identically.

use slipwalk::io::Sensors;

/// Contact when a foot's touch force exceeds this fraction of the robot's weight.
pub const CONTACT_THRESHOLD_WEIGHTS: f64 = 0.05;

/// One reading of the sensors, before the contact threshold (noise is added to this).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Measurement {
    pub time: f64,
    pub joint_pos: [f64; 4],
    pub joint_vel: [f64; 4],
    pub pitch: f64,
    pub pitch_rate: f64,
    /// [x forward, z up] in the IMU (torso) frame (m/s²).
    pub accel: [f64; 2],
    /// Touch force [right, left] (N).
    pub touch: [f64; 2],
}

impl Measurement {
    /// The controller's input: contacts are `touch > threshold`.
    pub fn sensors(&self, threshold: f64) -> Sensors {
        Sensors {
            time: self.time,
            joint_pos: self.joint_pos,
            joint_vel: self.joint_vel,
            imu_pitch: self.pitch,
            imu_pitch_rate: self.pitch_rate,
            imu_accel: self.accel,
            contact: self.touch.map(|f| f > threshold),
        }
    }
}
