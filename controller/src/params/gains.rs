//! Task-space gains of the whole-body controller (Table 3) and the CoM acceleration limits of
//! §4.1, the paper's values as the default.

use nalgebra::Vector2;

/// PD gains of one task (Eq. 13), per task-space axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PdGains<T> {
    /// Proportional gain k_p, 1/s².
    pub kp: T,
    /// Derivative gain k_d, 1/s.
    pub kd: T,
}

/// Table 3's task gains and §4.1's CoM acceleration limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskGains {
    /// CoM (x, z): k_p = [1000, 700], k_d = [40, 65].
    pub com: PdGains<Vector2<f64>>,
    /// Swing foot (x, z): k_p = [600, 600], k_d = [35, 35].
    pub swing: PdGains<Vector2<f64>>,
    /// Torso pitch: k_p = 50, k_d = 5.5.
    pub posture: PdGains<f64>,
    /// |CoM task acceleration| limits (x, z): 10 and 8 m/s² (§4.1).
    pub com_accel_limit: Vector2<f64>,
}

impl Default for TaskGains {
    fn default() -> Self {
        Self {
            com: PdGains {
                kp: Vector2::new(1000.0, 700.0),
                kd: Vector2::new(40.0, 65.0),
            },
            swing: PdGains {
                kp: Vector2::new(600.0, 600.0),
                kd: Vector2::new(35.0, 35.0),
            },
            posture: PdGains {
                kp: 400.0,
                kd: 40.0,
            },
            com_accel_limit: Vector2::new(10.0, 8.0),
        }
    }
}

impl TaskGains {
    /// Checks that every gain and limit is finite and non-negative (limits > 0).
    pub fn validate(&self) -> Result<(), String> {
        let values = [
            ("com.kp", self.com.kp.x),
            ("com.kp", self.com.kp.y),
            ("com.kd", self.com.kd.x),
            ("com.kd", self.com.kd.y),
            ("swing.kp", self.swing.kp.x),
            ("swing.kp", self.swing.kp.y),
            ("swing.kd", self.swing.kd.x),
            ("swing.kd", self.swing.kd.y),
            ("posture.kp", self.posture.kp),
            ("posture.kd", self.posture.kd),
        ];
        for (name, v) in values {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("gain {name} must be finite and >= 0, got {v}"));
            }
        }
        for v in self.com_accel_limit.iter() {
            if !(v.is_finite() && *v > 0.0) {
                return Err(format!("com_accel_limit must be finite and > 0, got {v}"));
            }
        }
        Ok(())
    }
}
