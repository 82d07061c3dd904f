//! The robot's CAN set-up (`robot.toml`, see can_runtime/robot.toml): bus timing, the four
//! drives (node ids, gearing, encoder, direction, zero offset, rated torque), the IMU and
//! foot-switch frames, and the controller preset.

use serde::Deserialize;
use std::fmt;
use std::path::Path;

/// Joint names in [`slipwalk::Sensors`] order.
pub const JOINTS: [&str; 4] = ["hip_r", "knee_r", "hip_l", "knee_l"];

/// The drives' torque mode (0x6060).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TorqueMode {
    /// Cyclic synchronous torque, 0x6060 = 10.
    Cst,
    /// Profile torque, 0x6060 = 4, for drives without CST.
    ProfileTorque,
}

impl TorqueMode {
    /// The 0x6060 value.
    pub fn code(self) -> i8 {
        match self {
            Self::Cst => crate::cia402::object::MODE_CST,
            Self::ProfileTorque => crate::cia402::object::MODE_PROFILE_TORQUE,
        }
    }
}

/// Bus and loop timing.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BusConfig {
    /// Bit rate, bit/s (for the bus-load figure).
    pub bitrate: u32,
    /// Control period = SYNC period, µs.
    pub period_us: u32,
    /// Wait after SYNC before reading the TPDOs and sensor frames, µs.
    pub read_after_sync_us: u32,
    /// A cycle that starts later than this after its deadline is a missed deadline, µs.
    pub max_late_us: u32,
    /// Expedited SDO response timeout, ms.
    pub sdo_timeout_ms: u32,
    /// Heartbeat period each drive is configured to produce (0x1017), ms.
    pub heartbeat_ms: u16,
    /// Heartbeat consumer timeout per node, ms.
    pub heartbeat_timeout_ms: u32,
    /// Time for boot-up messages and for reaching operation enabled, ms.
    pub startup_timeout_ms: u32,
    /// RPDO transmission type: 1 = applied at the next SYNC, 255 = applied on receipt.
    pub rpdo_transmission: u8,
    pub mode: TorqueMode,
}

impl Default for BusConfig {
    fn default() -> Self {
        Self {
            bitrate: 1_000_000,
            period_us: 2000,
            read_after_sync_us: 1000,
            max_late_us: 500,
            sdo_timeout_ms: 50,
            heartbeat_ms: 50,
            heartbeat_timeout_ms: 150,
            startup_timeout_ms: 500,
            rpdo_transmission: 255,
            mode: TorqueMode::Cst,
        }
    }
}

/// One joint drive.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveConfig {
    /// One of [`JOINTS`].
    pub joint: String,
    /// CANopen node id, 1–127.
    pub node: u8,
    /// Motor turns per joint turn.
    #[serde(default = "default_gear")]
    pub gear: f64,
    /// Encoder counts per motor turn (the unit of 0x6064 and, per second, of 0x606C).
    pub counts_per_rev: u32,
    /// +1 or −1: the sign from motor counts/torque to the joint's positive direction.
    #[serde(default = "default_direction")]
    pub direction: i8,
    /// Encoder counts at joint angle 0.
    #[serde(default)]
    pub zero_offset: i32,
    /// Motor rated torque (0x6076), N·m; checked against the drive's value at start-up.
    /// When absent, the drive's 0x6076 is used.
    pub rated_torque: Option<f64>,
}

fn default_gear() -> f64 {
    5.0
}

fn default_direction() -> i8 {
    1
}

/// A signed 16-bit field of a sensor frame.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Field {
    /// Byte offset of the field in the frame.
    pub offset: u8,
    /// Physical units per LSB.
    pub scale: f64,
}

/// The IMU frame: four signed 16-bit fields.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImuConfig {
    /// 11-bit CAN id.
    pub id: u16,
    #[serde(default)]
    pub big_endian: bool,
    /// Body pitch (rad).
    pub pitch: Field,
    /// Pitch rate (rad/s).
    pub pitch_rate: Field,
    /// Specific force along body x (m/s²).
    pub accel_x: Field,
    /// Specific force along body z (m/s²).
    pub accel_z: Field,
}

/// A foot switch: a bit of a byte of the switch frame.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bit {
    pub byte: u8,
    pub mask: u8,
}

/// The foot-switch frame.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SwitchConfig {
    pub id: u16,
    pub right: Bit,
    pub left: Bit,
}

/// The optional speed-command frame: the desired speed as a signed 16-bit field, sent by an
/// operator's joystick or a supervisor at any rate; each cycle takes the latest value.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedCommandConfig {
    /// 11-bit CAN id.
    pub id: u16,
    #[serde(default)]
    pub big_endian: bool,
    /// Desired speed (m/s).
    pub speed: Field,
}

/// Which controller preset and speed.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerConfig {
    /// "paper" (Table 2) or "large" (§4.1).
    pub robot: String,
    /// Desired speed, m/s.
    pub speed: f64,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        Self {
            robot: "paper".into(),
            speed: 0.3,
        }
    }
}

/// The whole `robot.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotConfig {
    #[serde(default)]
    pub bus: BusConfig,
    /// The four drives, any order (each names its joint).
    pub drive: Vec<DriveConfig>,
    pub imu: ImuConfig,
    pub switches: SwitchConfig,
    #[serde(default)]
    pub speed_command: Option<SpeedCommandConfig>,
    #[serde(default)]
    pub controller: ControllerConfig,
}

/// A configuration a user must fix.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigError(pub String);

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "robot config: {}", self.0)
    }
}

impl std::error::Error for ConfigError {}

fn check(ok: bool, message: impl FnOnce() -> String) -> Result<(), ConfigError> {
    if ok {
        Ok(())
    } else {
        Err(ConfigError(message()))
    }
}

/// `name` is the field's key, e.g. `imu.pitch`.
fn check_field(name: &str, f: &Field) -> Result<(), ConfigError> {
    check(f.offset <= 6, || format!("{name}.offset {} > 6", f.offset))?;
    check(f.scale.is_finite() && f.scale != 0.0, || {
        format!("{name}.scale must be finite and non-zero")
    })
}

impl RobotConfig {
    /// Parse and validate TOML text.
    pub fn parse(text: &str) -> Result<Self, ConfigError> {
        let config: Self = toml::from_str(text).map_err(|e| ConfigError(e.to_string()))?;
        config.validate()?;
        Ok(config)
    }

    /// Read, parse and validate a file.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ConfigError(format!("cannot read {}: {e}", path.display())))?;
        Self::parse(&text)
    }

    /// The drives in [`JOINTS`] order (validated: exactly one per joint).
    pub fn drives(&self) -> [&DriveConfig; 4] {
        JOINTS.map(|j| {
            self.drive
                .iter()
                .find(|d| d.joint == j)
                .unwrap_or(&self.drive[0])
        })
    }

    /// The controller configuration of the preset at the configured speed.
    pub fn controller(&self) -> Result<slipwalk::Config, ConfigError> {
        let mut c = match self.controller.robot.as_str() {
            "paper" => slipwalk::Config::paper(),
            "large" => slipwalk::Config::large(),
            other => {
                return Err(ConfigError(format!(
                    "controller.robot {other:?}: expected \"paper\" or \"large\""
                )));
            }
        };
        c.speed = self.controller.speed;
        Ok(c)
    }

    /// Check every value a run depends on.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let b = &self.bus;
        check(b.period_us >= 500, || "bus.period_us must be >= 500".into())?;
        check(b.read_after_sync_us < b.period_us, || {
            "bus.read_after_sync_us must be < bus.period_us".into()
        })?;
        check(b.max_late_us > 0 && b.max_late_us < b.period_us, || {
            "bus.max_late_us must be in (0, period_us)".into()
        })?;
        check((10_000..=1_000_000).contains(&b.bitrate), || {
            format!(
                "bus.bitrate {} must be a classic CAN bit rate, 10 000 to 1 000 000 bit/s",
                b.bitrate
            )
        })?;
        check(b.startup_timeout_ms > 0, || {
            "bus.startup_timeout_ms must be > 0".into()
        })?;
        check(b.sdo_timeout_ms > 0, || {
            "bus.sdo_timeout_ms must be > 0".into()
        })?;
        check(
            b.heartbeat_ms > 0 && b.heartbeat_timeout_ms > u32::from(b.heartbeat_ms),
            || "bus.heartbeat_timeout_ms must exceed bus.heartbeat_ms > 0".into(),
        )?;
        check(matches!(b.rpdo_transmission, 1..=240 | 254 | 255), || {
            format!(
                "bus.rpdo_transmission {} must be 1-240 (synchronous) or 254/255",
                b.rpdo_transmission
            )
        })?;
        check(self.drive.len() == 4, || {
            format!("expected 4 [[drive]] tables, got {}", self.drive.len())
        })?;
        for j in JOINTS {
            let n = self.drive.iter().filter(|d| d.joint == j).count();
            check(n == 1, || format!("joint {j:?} has {n} drives, expected 1"))?;
        }
        for d in &self.drive {
            let who = &d.joint;
            check(JOINTS.contains(&d.joint.as_str()), || {
                format!("drive joint {who:?} is not one of {JOINTS:?}")
            })?;
            check((1..=127).contains(&d.node), || {
                format!("drive {who}: node {} not in 1..=127", d.node)
            })?;
            check(d.gear.is_finite() && d.gear > 0.0, || {
                format!("drive {who}: gear must be > 0")
            })?;
            check(d.counts_per_rev > 0, || {
                format!("drive {who}: counts_per_rev must be > 0")
            })?;
            check(d.direction == 1 || d.direction == -1, || {
                format!("drive {who}: direction must be 1 or -1")
            })?;
            if let Some(t) = d.rated_torque {
                check(t.is_finite() && t > 0.0, || {
                    format!("drive {who}: rated_torque must be > 0")
                })?;
            }
        }
        for (i, a) in self.drive.iter().enumerate() {
            for c in &self.drive[i + 1..] {
                check(a.node != c.node, || format!("node {} used twice", a.node))?;
            }
        }
        check_field("imu.pitch", &self.imu.pitch)?;
        check_field("imu.pitch_rate", &self.imu.pitch_rate)?;
        check_field("imu.accel_x", &self.imu.accel_x)?;
        check_field("imu.accel_z", &self.imu.accel_z)?;
        if let Some(c) = &self.speed_command {
            check_field("speed_command.speed", &c.speed)?;
            let reach = f64::from(i16::MAX) * c.speed.scale.abs();
            check(reach >= slipwalk::Config::MAX_SPEED, || {
                format!(
                    "speed_command.speed.scale {}: 16 bits reach only {reach:.3} m/s, short of \
                     the controller's {} m/s",
                    c.speed.scale,
                    slipwalk::Config::MAX_SPEED
                )
            })?;
        }
        let s = &self.switches;
        check(s.right.byte < 8 && s.left.byte < 8, || {
            "switches.*.byte must be < 8".into()
        })?;
        check(s.right.mask != 0 && s.left.mask != 0, || {
            "switches.*.mask must be non-zero".into()
        })?;
        check(
            s.right.byte != s.left.byte || s.right.mask & s.left.mask == 0,
            || "switches.right and switches.left read the same bit".into(),
        )?;
        let ours: Vec<u16> = [self.imu.id, s.id]
            .into_iter()
            .chain(self.speed_command.map(|c| c.id))
            .collect();
        let mut ids = ours.clone();
        for d in &self.drive {
            for base in [
                crate::cob::EMCY,
                crate::cob::TPDO1,
                crate::cob::RPDO1,
                crate::cob::SDO_TX,
                crate::cob::SDO_RX,
                crate::cob::HEARTBEAT,
            ] {
                ids.push(base + u16::from(d.node));
            }
        }
        check(ours.iter().all(|&id| id <= 0x7FF), || {
            "imu.id, switches.id and speed_command.id must be 11-bit".into()
        })?;
        for &id in &ours {
            check(ids.iter().filter(|&&x| x == id).count() == 1, || {
                format!(
                    "CAN id 0x{id:03X} is used twice (the sensor frames, the speed command and the drives' COB-IDs)"
                )
            })?;
            check(id != crate::cob::SYNC && id != crate::cob::NMT, || {
                format!("CAN id 0x{id:03X} is reserved (NMT/SYNC)")
            })?;
        }
        self.controller()?
            .validate()
            .map_err(|e| ConfigError(format!("controller.{}: {}", e.field, e.message)))?;
        let load = crate::bus_load::cycle_load(self).fraction;
        check(load <= 1.0, || {
            format!(
                "the cyclic frames need {:.0} % of a {} µs cycle at {} bit/s: they do not fit",
                100.0 * load,
                b.period_us,
                b.bitrate
            )
        })?;
        let window = crate::bus_load::read_window_bits(self);
        let window_us = f64::from(window) * 1e6 / f64::from(b.bitrate);
        check(window_us <= f64::from(b.read_after_sync_us), || {
            format!(
                "bus.read_after_sync_us {} µs is shorter than the {window_us:.0} µs the SYNC and \
                 the frames read after it take at {} bit/s ({window} bits, worst-case \
                 stuffing): they would be read before they arrive",
                b.read_after_sync_us, b.bitrate
            )
        })?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn example() -> String {
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/robot.toml")).unwrap()
    }

    #[test]
    fn the_example_robot_toml_is_valid() {
        let c = RobotConfig::parse(&example()).unwrap();
        assert_eq!(c.drives().map(|d| d.joint.as_str()), JOINTS);
        assert_eq!(c.bus.mode, TorqueMode::Cst);
    }

    #[test]
    fn bad_values_are_reported_by_name() {
        let text = example().replacen("node = 2", "node = 1", 1);
        let e = RobotConfig::parse(&text).unwrap_err();
        assert!(e.0.contains("node 1 used twice"), "{e}");
        let text = example().replacen("direction = -1", "direction = 2", 1);
        assert!(
            RobotConfig::parse(&text)
                .unwrap_err()
                .0
                .contains("direction")
        );
        let e = RobotConfig::parse(&(example() + "\n[typo]\n")).unwrap_err();
        assert!(e.0.contains("typo"), "{e}");
    }

    #[test]
    fn a_bus_the_cycle_does_not_fit_and_shared_switch_bits_are_refused() {
        let c = RobotConfig::parse(&example()).unwrap();
        let with = |f: &dyn Fn(&mut RobotConfig)| {
            let mut c = c.clone();
            f(&mut c);
            c.validate().unwrap_err().0
        };
        assert!(with(&|c| c.bus.bitrate = 1).contains("classic CAN bit rate"));
        // 125 kbit/s holds 250 bits in 2 ms, less than the cyclic frames need.
        let e = with(&|c| c.bus.bitrate = 125_000);
        assert!(e.contains("do not fit"), "{e}");
        assert!(with(&|c| c.bus.startup_timeout_ms = 0).contains("startup_timeout_ms"));
        // SYNC, 4 TPDOs, IMU and switches: 795 bits, 795 µs at 1 Mbit/s (870 with a speed
        // command among them, below).
        let e = with(&|c| {
            c.bus.read_after_sync_us = 700;
            c.speed_command = None;
        });
        assert!(e.contains("shorter than the 795 µs"), "{e}");
        let e = with(&|c| {
            c.switches.left.byte = c.switches.right.byte;
            c.switches.left.mask = c.switches.right.mask;
        });
        assert!(e.contains("same bit"), "{e}");
        let e = with(&|c| c.controller.speed = 99.0);
        assert!(e.starts_with("controller.speed: must be in [0, 2]"), "{e}");
    }

    #[test]
    fn the_speed_command_frame_is_optional_and_checked() {
        let c = RobotConfig::parse(&example()).unwrap();
        assert_eq!(c.speed_command.map(|s| s.id), Some(0x0F2));
        let text = example();
        let (from, to) = (text.find("[speed_command]"), text.find("[controller]"));
        let without = format!("{}{}", &text[..from.unwrap()], &text[to.unwrap()..]);
        assert_eq!(RobotConfig::parse(&without).unwrap().speed_command, None);
        let with = |f: &dyn Fn(&mut SpeedCommandConfig)| {
            let mut c = c.clone();
            f(c.speed_command.as_mut().unwrap());
            c.validate().unwrap_err().0
        };
        for id in [0x0F0, 0x0F1, 0x181, 0x601] {
            let e = with(&|s| s.id = id);
            assert!(
                e.contains(&format!("CAN id 0x{id:03X} is used twice")),
                "{e}"
            );
        }
        assert!(with(&|s| s.id = 0x080).contains("reserved"));
        assert!(with(&|s| s.id = 0x800).contains("must be 11-bit"));
        let e = with(&|s| s.speed.scale = 0.0);
        assert!(e.contains("speed_command.speed.scale"), "{e}");
        let e = with(&|s| s.speed.offset = 7);
        assert!(e.contains("speed_command.speed.offset 7 > 6"), "{e}");
        let e = with(&|s| s.speed.scale = 1e-5);
        assert!(e.contains("16 bits reach only 0.328 m/s"), "{e}");
        // A speed command in the read window: 795 + 75 bits, 870 µs at 1 Mbit/s.
        let mut c = c.clone();
        c.bus.read_after_sync_us = 860;
        let e = c.validate().unwrap_err().0;
        assert!(e.contains("shorter than the 870 µs"), "{e}");
        c.speed_command = None;
        assert_eq!(c.validate(), Ok(()));
    }
}
