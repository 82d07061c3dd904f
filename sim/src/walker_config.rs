//! The `<config key=.. value=..>` of a `slipwalk.walker` instance: every key, its default and
//! its validation. Values arrive as strings (MuJoCo's `mj_getPluginConfig`); an empty or absent
//! value takes the default. Errors name the key and the value. One source for the plugin, which
//! runs by it (`mujoco_plugin` includes this file), and for `slipwalk walk`, which checks its
//! options against what the scene's plugin runs.

use std::ffi::{CStr, CString, c_int};
use std::fmt;

use mujoco_rs::mujoco_c::{mj_getPluginConfig, mjModel};

use slipwalk::Config;
use slipwalk::hqp::QpBackend;
use slipwalk::placement_velocity::PlacementVelocity;

use crate::robot_preset::Robot;

/// The plugin's name in MJCF (`<plugin plugin="slipwalk.walker">`).
pub const PLUGIN_NAME: &CStr = c"slipwalk.walker";

/// The value of `key` in the `<config>` of plugin instance `instance` ("" if unset): what
/// [`WalkerConfig::parse`] reads.
///
/// # Safety
/// `m` is a compiled model with that plugin instance.
pub unsafe fn config_value(m: *const mjModel, instance: c_int, key: &str) -> String {
    let Ok(k) = CString::new(key) else {
        return String::new();
    };
    // SAFETY: per the contract; the result is NULL or a NUL-terminated string.
    let v = unsafe { mj_getPluginConfig(m, instance, k.as_ptr()) };
    if v.is_null() {
        String::new()
    } else {
        // SAFETY: as above.
        unsafe { CStr::from_ptr(v) }.to_string_lossy().into_owned()
    }
}

/// Every config key, in the order MuJoCo is told about them.
pub const KEYS: [&str; 23] = [
    "robot",
    "speed",
    "height",
    "torque_limit",
    "noise",
    "qp",
    "com_kp_x",
    "com_kp_z",
    "com_kd_x",
    "com_kd_z",
    "swing_kp_x",
    "swing_kp_z",
    "swing_kd_x",
    "swing_kd_z",
    "posture_kp",
    "posture_kd",
    "joints",
    "imu_quat",
    "imu_gyro",
    "imu_acc",
    "touch_r",
    "touch_l",
    "placement",
];

/// Sensor and joint names the instance reads (models/README.md's names by default).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Names {
    /// [hip_r, knee_r, hip_l, knee_l]; their jointpos/jointvel sensors are found by joint.
    pub joints: [String; 4],
    pub imu_quat: String,
    pub imu_gyro: String,
    pub imu_acc: String,
    /// Touch sensors [right, left].
    pub touch: [String; 2],
}

/// A parsed, range-checked configuration (before the model is consulted).
#[derive(Debug, Clone, PartialEq)]
pub struct WalkerConfig {
    /// `None`: the preset whose mass matches the robot's ([`Robot::from_mass`]).
    pub robot: Option<Robot>,
    pub speed: Option<f64>,
    pub height: Option<f64>,
    pub torque_limit: Option<f64>,
    /// Seed of the sensor noise (`crate::sensor_noise`); `None`: exact sensors.
    pub noise: Option<u64>,
    pub qp: QpBackend,
    /// The velocity Eq. 5 reads ([`Config::with_predicted_placement`] for `Predicted`).
    pub placement: PlacementVelocity,
    /// Table 3 gains, `None` = the preset's; order of `KEYS[6..16]`.
    pub gains: [Option<f64>; 10],
    pub names: Names,
}

/// A config value that cannot work.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigValueError {
    pub key: &'static str,
    pub value: String,
    pub reason: String,
}

impl fmt::Display for ConfigValueError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "config key '{}' = '{}': {}",
            self.key, self.value, self.reason
        )
    }
}

impl std::error::Error for ConfigValueError {}

fn error(key: &'static str, value: &str, reason: impl Into<String>) -> ConfigValueError {
    ConfigValueError {
        key,
        value: value.to_owned(),
        reason: reason.into(),
    }
}

fn number(
    key: &'static str,
    value: &str,
    ok: fn(f64) -> bool,
    range: &str,
) -> Result<f64, ConfigValueError> {
    let v: f64 = value
        .trim()
        .parse()
        .map_err(|_| error(key, value, "not a number"))?;
    if v.is_finite() && ok(v) {
        Ok(v)
    } else {
        Err(error(key, value, format!("must be {range}")))
    }
}

fn name(key: &'static str, value: &str, default: &str) -> Result<String, ConfigValueError> {
    match value.trim() {
        "" => Ok(default.to_owned()),
        v if v.split_whitespace().count() == 1 => Ok(v.to_owned()),
        _ => Err(error(key, value, "must be one name")),
    }
}

impl WalkerConfig {
    /// Parse the values `get(key)` returns ("" when unset).
    pub fn parse(get: impl Fn(&'static str) -> String) -> Result<Self, ConfigValueError> {
        let opt = |key: &'static str, ok: fn(f64) -> bool, range: &str| {
            let v = get(key);
            if v.trim().is_empty() {
                Ok(None)
            } else {
                number(key, &v, ok, range).map(Some)
            }
        };
        let robot = match get("robot").trim() {
            "" | "auto" => None,
            v => Some(
                v.parse::<Robot>()
                    .map_err(|_| error("robot", v, "must be auto, paper or large"))?,
            ),
        };
        let noise = match get("noise").trim() {
            "" | "off" => None,
            v => Some(
                v.parse::<u64>()
                    .map_err(|_| error("noise", v, "must be off or a seed (an integer >= 0)"))?,
            ),
        };
        let qp = match get("qp").trim() {
            "" => QpBackend::default(),
            v => v
                .parse()
                .map_err(|_| error("qp", v, "must be active-set or clarabel"))?,
        };
        let placement = match get("placement").trim() {
            "" => PlacementVelocity::default(),
            v => v
                .parse()
                .map_err(|_| error("placement", v, "must be measured or predicted"))?,
        };
        let mut gains = [None; 10];
        for (g, key) in gains.iter_mut().zip(&KEYS[6..16]) {
            *g = opt(key, |v| v >= 0.0, ">= 0")?;
        }
        let joints_value = get("joints");
        let joints: Vec<&str> = joints_value.split_whitespace().collect();
        let joints = match joints.as_slice() {
            [] => ["hip_r", "knee_r", "hip_l", "knee_l"].map(str::to_owned),
            [a, b, c, d] => [a, b, c, d].map(|s| (*s).to_owned()),
            _ => {
                return Err(error(
                    "joints",
                    &joints_value,
                    "must be 4 joint names: hip_r knee_r hip_l knee_l",
                ));
            }
        };
        Ok(Self {
            robot,
            speed: opt("speed", slipwalk::Config::is_valid_speed, "in [0, 2] m/s")?,
            height: opt("height", |v| v > 0.0, "> 0 m")?,
            torque_limit: opt("torque_limit", |v| v > 0.0, "> 0 N·m")?,
            noise,
            qp,
            placement,
            gains,
            names: Names {
                joints,
                imu_quat: name("imu_quat", &get("imu_quat"), "imu_quat")?,
                imu_gyro: name("imu_gyro", &get("imu_gyro"), "imu_gyro")?,
                imu_acc: name("imu_acc", &get("imu_acc"), "imu_acc")?,
                touch: [
                    name("touch_r", &get("touch_r"), "foot_r_touch")?,
                    name("touch_l", &get("touch_l"), "foot_l_touch")?,
                ],
            },
        })
    }

    /// The controller's configuration for a robot of `mass` kg: the preset, then every set key.
    pub fn controller_config(&self, mass: f64) -> Result<Config, ConfigValueError> {
        let robot = match self.robot {
            Some(r) => r,
            None => Robot::from_mass(mass).ok_or_else(|| {
                error(
                    "robot",
                    "auto",
                    format!(
                        "the robot's mass {mass:.3} kg matches no preset (paper {} kg, large {} kg)",
                        Robot::Paper.mass(),
                        Robot::Large.mass()
                    ),
                )
            })?,
        };
        let mut c = match robot {
            Robot::Paper => Config::paper(),
            Robot::Large => Config::large(),
        };
        if self.placement == PlacementVelocity::Predicted {
            c = c.with_predicted_placement();
        }
        c.backend = self.qp;
        if let Some(v) = self.speed {
            c.speed = v;
        }
        if let Some(v) = self.height {
            c.slip.com_height = v;
        }
        if let Some(v) = self.torque_limit {
            c.robot.torque_limit = v;
        }
        let g = &mut c.gains;
        let set = |slot: &mut f64, v: Option<f64>| {
            if let Some(v) = v {
                *slot = v;
            }
        };
        let v = self.gains;
        set(&mut g.com.kp[0], v[0]);
        set(&mut g.com.kp[1], v[1]);
        set(&mut g.com.kd[0], v[2]);
        set(&mut g.com.kd[1], v[3]);
        set(&mut g.swing.kp[0], v[4]);
        set(&mut g.swing.kp[1], v[5]);
        set(&mut g.swing.kd[0], v[6]);
        set(&mut g.swing.kd[1], v[7]);
        set(&mut g.posture.kp, v[8]);
        set(&mut g.posture.kd, v[9]);
        c.validate().map_err(|e| {
            let key = match e.field {
                "slip.com_height" => "height",
                "speed" => "speed",
                "robot" => "torque_limit",
                _ => "robot",
            };
            let value = match key {
                "height" => c.slip.com_height.to_string(),
                "speed" => c.speed.to_string(),
                "torque_limit" => c.robot.torque_limit.to_string(),
                _ => robot.to_string(),
            };
            error(key, &value, e.to_string())
        })?;
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn parse(pairs: &[(&str, &str)]) -> Result<WalkerConfig, ConfigValueError> {
        let map: HashMap<&str, &str> = pairs.iter().copied().collect();
        WalkerConfig::parse(|k| map.get(k).copied().unwrap_or("").to_owned())
    }

    #[test]
    fn defaults_are_the_presets() {
        let c = parse(&[]).unwrap();
        assert_eq!(c.controller_config(4.874).unwrap(), {
            let mut p = Config::paper();
            p.backend = QpBackend::default();
            p
        });
        assert_eq!(
            c.controller_config(65.0).unwrap().robot,
            Config::large().robot
        );
        assert_eq!(
            c.names.touch,
            ["foot_r_touch".to_owned(), "foot_l_touch".to_owned()]
        );
        assert_eq!(c.controller_config(20.0).unwrap_err().key, "robot");
    }

    #[test]
    fn keys_override_the_preset() {
        let c = parse(&[
            ("speed", "0.5"),
            ("height", "0.41"),
            ("posture_kd", "7"),
            ("torque_limit", "50"),
            ("joints", "a b c d"),
        ])
        .unwrap()
        .controller_config(4.874)
        .unwrap();
        assert_eq!(c.speed, 0.5);
        assert_eq!(c.slip.com_height, 0.41);
        assert_eq!(c.gains.posture.kd, 7.0);
        assert_eq!(c.robot.torque_limit, 50.0);
        // The predicted placement's preset, then a set swing gain over it.
        let c = parse(&[("placement", "predicted"), ("swing_kp_z", "900")])
            .unwrap()
            .controller_config(4.874)
            .unwrap();
        let predicted = Config::paper().with_predicted_placement();
        assert_eq!(c.gait, predicted.gait);
        assert_eq!(c.gains.swing.kp[0], predicted.gains.swing.kp[0]);
        assert_eq!(c.gains.swing.kp[1], 900.0);
    }

    #[test]
    fn bad_values_name_key_and_value() {
        let cases = [
            ("speed", "fast"),
            ("speed", "3"),
            ("height", "-1"),
            ("com_kp_x", "nan"),
            ("noise", "-2"),
            ("robot", "huge"),
            ("qp", "osqp"),
            ("placement", "capture"),
            ("joints", "a b"),
            ("imu_acc", "two names"),
            ("torque_limit", "0"),
        ];
        for (key, value) in cases {
            let e = parse(&[(key, value)]).unwrap_err();
            assert_eq!((e.key, e.value.as_str()), (key, value));
            let text = e.to_string();
            assert!(text.contains(key) && text.contains(value), "{text}");
        }
        let e = parse(&[("height", "0.9")])
            .unwrap()
            .controller_config(4.874)
            .unwrap_err();
        assert_eq!((e.key, e.value.as_str()), ("height", "0.9"));
    }
}
