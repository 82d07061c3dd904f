//! The FMU's interface: every variable with its value reference (its index in [`VARIABLES`]),
//! type, causality, unit and the slot of the instance that holds it. modelDescription.xml,
//! documentation/index.html and `fmi2Get*`/`fmi2Set*` are all read from this one table.

use slipwalk::Config;

/// Where a variable's value lives in an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slot {
    /// A Real parameter: index into [`Parameters::values`].
    Parameter(usize),
    /// A Real input: index into [`Inputs::real`].
    RealInput(usize),
    /// A Boolean input: index into [`Inputs::contact`].
    BooleanInput(usize),
    /// A Real output: index into [`Outputs::real`].
    RealOutput(usize),
    /// An Integer output: index into [`Outputs::integer`].
    IntegerOutput(usize),
}

/// The FMI base type of a slot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
}

impl Slot {
    pub fn kind(self) -> Kind {
        match self {
            Slot::Parameter(_) | Slot::RealInput(_) | Slot::RealOutput(_) => Kind::Real,
            Slot::BooleanInput(_) => Kind::Boolean,
            Slot::IntegerOutput(_) => Kind::Integer,
        }
    }

    /// `causality` in modelDescription.xml.
    pub fn causality(self) -> &'static str {
        match self {
            Slot::Parameter(_) => "parameter",
            Slot::RealInput(_) | Slot::BooleanInput(_) => "input",
            Slot::RealOutput(_) | Slot::IntegerOutput(_) => "output",
        }
    }

    /// `variability`: the desired speed is tunable (set between steps, the gait ramps to it),
    /// the other parameters fixed (the core builds its controller from them at
    /// `fmi2ExitInitializationMode`); inputs continuous, outputs change at the 2 ms ticks.
    pub fn variability(self) -> &'static str {
        match self {
            Slot::Parameter(SPEED) => "tunable",
            Slot::Parameter(_) => "fixed",
            Slot::RealInput(_) => "continuous",
            Slot::BooleanInput(_) | Slot::RealOutput(_) | Slot::IntegerOutput(_) => "discrete",
        }
    }
}

/// One scalar variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Variable {
    pub name: &'static str,
    pub slot: Slot,
    /// A unit of [`UNITS`], or none for Integer and Boolean variables.
    pub unit: Option<&'static str>,
    pub description: &'static str,
}

const fn var(
    name: &'static str,
    slot: Slot,
    unit: Option<&'static str>,
    description: &'static str,
) -> Variable {
    Variable {
        name,
        slot,
        unit,
        description,
    }
}

/// Number of Real parameters.
pub const N_PARAMETERS: usize = 15;
/// Number of Real inputs.
pub const N_REAL_INPUTS: usize = 12;
/// The parameter index of the desired speed, the one tunable parameter.
pub const SPEED: usize = 0;
/// Number of Real outputs.
pub const N_REAL_OUTPUTS: usize = 17;
/// Number of Integer outputs.
pub const N_INTEGER_OUTPUTS: usize = 2;

use Slot::*;

/// The interface; a variable's value reference is its index here.
pub const VARIABLES: [Variable;
    N_PARAMETERS + N_REAL_INPUTS + 2 + N_REAL_OUTPUTS + N_INTEGER_OUTPUTS] = [
    var(
        "speed",
        Parameter(SPEED),
        Some("m/s"),
        "Desired walking speed (0: stand; set to 0 while walking, the robot stops and stands); tunable between steps",
    ),
    var(
        "com_height",
        Parameter(1),
        Some("m"),
        "Desired CoM height at support switch (4.1)",
    ),
    var(
        "com_kp_x",
        Parameter(2),
        Some("1/s2"),
        "CoM task stiffness, x (Table 3)",
    ),
    var(
        "com_kp_z",
        Parameter(3),
        Some("1/s2"),
        "CoM task stiffness, z (Table 3)",
    ),
    var(
        "com_kd_x",
        Parameter(4),
        Some("1/s"),
        "CoM task damping, x (Table 3)",
    ),
    var(
        "com_kd_z",
        Parameter(5),
        Some("1/s"),
        "CoM task damping, z (Table 3)",
    ),
    var(
        "swing_kp_x",
        Parameter(6),
        Some("1/s2"),
        "Swing-foot task stiffness, x (Table 3)",
    ),
    var(
        "swing_kp_z",
        Parameter(7),
        Some("1/s2"),
        "Swing-foot task stiffness, z (Table 3)",
    ),
    var(
        "swing_kd_x",
        Parameter(8),
        Some("1/s"),
        "Swing-foot task damping, x (Table 3)",
    ),
    var(
        "swing_kd_z",
        Parameter(9),
        Some("1/s"),
        "Swing-foot task damping, z (Table 3)",
    ),
    var(
        "posture_kp",
        Parameter(10),
        Some("1/s2"),
        "Torso pitch task stiffness (Table 3)",
    ),
    var(
        "posture_kd",
        Parameter(11),
        Some("1/s"),
        "Torso pitch task damping (Table 3)",
    ),
    var(
        "com_accel_limit_x",
        Parameter(12),
        Some("m/s2"),
        "CoM task acceleration limit, x (4.1)",
    ),
    var(
        "com_accel_limit_z",
        Parameter(13),
        Some("m/s2"),
        "CoM task acceleration limit, z (4.1)",
    ),
    var(
        "torque_limit",
        Parameter(14),
        Some("N.m"),
        "Joint torque limit (Table 2)",
    ),
    var("hip_r_angle", RealInput(0), Some("rad"), "Right hip angle"),
    var(
        "knee_r_angle",
        RealInput(1),
        Some("rad"),
        "Right knee angle",
    ),
    var("hip_l_angle", RealInput(2), Some("rad"), "Left hip angle"),
    var("knee_l_angle", RealInput(3), Some("rad"), "Left knee angle"),
    var("hip_r_rate", RealInput(4), Some("rad/s"), "Right hip rate"),
    var(
        "knee_r_rate",
        RealInput(5),
        Some("rad/s"),
        "Right knee rate",
    ),
    var("hip_l_rate", RealInput(6), Some("rad/s"), "Left hip rate"),
    var("knee_l_rate", RealInput(7), Some("rad/s"), "Left knee rate"),
    var(
        "imu_pitch",
        RealInput(8),
        Some("rad"),
        "Body pitch about the world y axis (IMU)",
    ),
    var(
        "imu_pitch_rate",
        RealInput(9),
        Some("rad/s"),
        "Body pitch rate (gyro y)",
    ),
    var(
        "imu_accel_x",
        RealInput(10),
        Some("m/s2"),
        "Specific force, body x (forward)",
    ),
    var(
        "imu_accel_z",
        RealInput(11),
        Some("m/s2"),
        "Specific force, body z (up)",
    ),
    var(
        "contact_r",
        BooleanInput(0),
        None,
        "Right foot contact switch",
    ),
    var(
        "contact_l",
        BooleanInput(1),
        None,
        "Left foot contact switch",
    ),
    var(
        "hip_r_torque",
        RealOutput(0),
        Some("N.m"),
        "Right hip torque",
    ),
    var(
        "knee_r_torque",
        RealOutput(1),
        Some("N.m"),
        "Right knee torque",
    ),
    var(
        "hip_l_torque",
        RealOutput(2),
        Some("N.m"),
        "Left hip torque",
    ),
    var(
        "knee_l_torque",
        RealOutput(3),
        Some("N.m"),
        "Left knee torque",
    ),
    var(
        "phase",
        RealOutput(4),
        Some("s"),
        "Time since the last touchdown",
    ),
    var(
        "ks1",
        RealOutput(5),
        Some("N/m"),
        "SLIP spring stiffness, first half of stance (Eq. 7)",
    ),
    var(
        "ks2",
        RealOutput(6),
        Some("N/m"),
        "SLIP spring stiffness, second half of stance (Eq. 7)",
    ),
    var(
        "b1",
        RealOutput(7),
        Some("N.s/m"),
        "SLIP damping, first half of stance (Eq. 7)",
    ),
    var(
        "b2",
        RealOutput(8),
        Some("N.s/m"),
        "SLIP damping, second half of stance (Eq. 7)",
    ),
    var(
        "com_x",
        RealOutput(9),
        Some("m"),
        "Estimated CoM x (origin: first stance foot)",
    ),
    var("com_z", RealOutput(10), Some("m"), "Estimated CoM z"),
    var(
        "com_vx",
        RealOutput(11),
        Some("m/s"),
        "Estimated CoM velocity x",
    ),
    var(
        "com_vz",
        RealOutput(12),
        Some("m/s"),
        "Estimated CoM velocity z",
    ),
    var(
        "status",
        IntegerOutput(0),
        None,
        "0 standing, 1 walking, 2 fault, 3 stopped",
    ),
    // After `status`, so the value references above stay those of earlier versions.
    var(
        "force_r_x",
        RealOutput(13),
        Some("N"),
        "Contact force on the robot the WBC asks of the right foot, x (0 in swing; Eq. 15)",
    ),
    var(
        "force_r_z",
        RealOutput(14),
        Some("N"),
        "Contact force on the robot the WBC asks of the right foot, z (0 in swing)",
    ),
    var(
        "force_l_x",
        RealOutput(15),
        Some("N"),
        "Contact force on the robot the WBC asks of the left foot, x (0 in swing; Eq. 15)",
    ),
    var(
        "force_l_z",
        RealOutput(16),
        Some("N"),
        "Contact force on the robot the WBC asks of the left foot, z (0 in swing)",
    ),
    var(
        "hqp_failed_levels",
        IntegerOutput(1),
        None,
        "WBC QP levels that failed on the last tick and kept the solution of the levels above, \
         as bits (1 contact, 2 CoM height, 4 posture, 8 swing foot, 16 CoM x); 0 normally",
    ),
];

/// Units: name and SI base-unit exponents (kg, m, s, rad).
pub const UNITS: [(&str, [i32; 4]); 12] = [
    ("m", [0, 1, 0, 0]),
    ("m/s", [0, 1, -1, 0]),
    ("m/s2", [0, 1, -2, 0]),
    ("rad", [0, 0, 0, 1]),
    ("rad/s", [0, 0, -1, 1]),
    ("s", [0, 0, 1, 0]),
    ("1/s", [0, 0, -1, 0]),
    ("1/s2", [0, 0, -2, 0]),
    ("N", [1, 1, -2, 0]),
    ("N.m", [1, 2, -2, 0]),
    ("N/m", [1, 0, -2, 0]),
    ("N.s/m", [1, 0, -1, 0]),
];

/// The Real parameters, in the order of their [`Slot::Parameter`] indices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parameters {
    pub values: [f64; N_PARAMETERS],
}

impl Parameters {
    /// The values of `config`.
    pub fn from_config(c: &Config) -> Self {
        let g = &c.gains;
        Self {
            values: [
                c.speed,
                c.slip.com_height,
                g.com.kp.x,
                g.com.kp.y,
                g.com.kd.x,
                g.com.kd.y,
                g.swing.kp.x,
                g.swing.kp.y,
                g.swing.kd.x,
                g.swing.kd.y,
                g.posture.kp,
                g.posture.kd,
                g.com_accel_limit.x,
                g.com_accel_limit.y,
                c.robot.torque_limit,
            ],
        }
    }

    /// `base` with these values (the paper's robot, [`Config::paper`], for the FMU).
    pub fn apply(&self, base: Config) -> Config {
        let v = &self.values;
        let mut c = base;
        c.speed = v[0];
        c.slip.com_height = v[1];
        let g = &mut c.gains;
        (g.com.kp.x, g.com.kp.y, g.com.kd.x, g.com.kd.y) = (v[2], v[3], v[4], v[5]);
        (g.swing.kp.x, g.swing.kp.y, g.swing.kd.x, g.swing.kd.y) = (v[6], v[7], v[8], v[9]);
        (g.posture.kp, g.posture.kd) = (v[10], v[11]);
        (g.com_accel_limit.x, g.com_accel_limit.y) = (v[12], v[13]);
        c.robot.torque_limit = v[14];
        c
    }
}

impl Default for Parameters {
    fn default() -> Self {
        Self::from_config(&Config::paper())
    }
}

/// The inputs (the core's [`slipwalk::Sensors`] without time).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Inputs {
    /// 4 joint angles, 4 rates, pitch, pitch rate, accel x, accel z.
    pub real: [f64; N_REAL_INPUTS],
    /// [right, left].
    pub contact: [bool; 2],
}

impl Inputs {
    /// The controller's input at `time`.
    pub fn sensors(&self, time: f64) -> slipwalk::Sensors {
        let r = &self.real;
        slipwalk::Sensors {
            time,
            joint_pos: [r[0], r[1], r[2], r[3]],
            joint_vel: [r[4], r[5], r[6], r[7]],
            imu_pitch: r[8],
            imu_pitch_rate: r[9],
            imu_accel: [r[10], r[11]],
            contact: self.contact,
        }
    }
}

/// The outputs of the last tick.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Outputs {
    /// 4 torques, phase, ks1, ks2, b1, b2, CoM x, z, vx, vz, contact forces r x, z, l x, z.
    pub real: [f64; N_REAL_OUTPUTS],
    /// [`status_code`] of the core's status, and the WBC's failed levels.
    pub integer: [i32; N_INTEGER_OUTPUTS],
}

/// The Integer value of a status (the `status` variable's description).
pub fn status_code(s: slipwalk::Status) -> i32 {
    match s {
        slipwalk::Status::Standing => 0,
        slipwalk::Status::Walking => 1,
        slipwalk::Status::Fault => 2,
        slipwalk::Status::Stopped => 3,
    }
}

impl Outputs {
    /// The outputs of one tick's actuation.
    pub fn from_actuation(a: &slipwalk::Actuation) -> Self {
        let d = &a.diagnostics;
        let [t0, t1, t2, t3] = a.torque;
        let [k1, k2, b1, b2] = d.spring;
        let [x, z, vx, vz] = d.com_estimate;
        let [frx, frz, flx, flz] = d.contact_force;
        Self {
            real: [
                t0, t1, t2, t3, d.phase, k1, k2, b1, b2, x, z, vx, vz, frx, frz, flx, flz,
            ],
            integer: [status_code(a.status), d.hqp_failed_levels as i32],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slots_are_each_used_once_and_cover_their_arrays() {
        let count = |f: fn(Slot) -> Option<usize>, n: usize| {
            let mut seen = vec![0; n];
            for v in VARIABLES {
                if let Some(i) = f(v.slot) {
                    seen[i] += 1;
                }
            }
            assert!(seen.iter().all(|&c| c == 1), "{seen:?}");
        };
        count(
            |s| if let Parameter(i) = s { Some(i) } else { None },
            N_PARAMETERS,
        );
        count(
            |s| if let RealInput(i) = s { Some(i) } else { None },
            N_REAL_INPUTS,
        );
        count(
            |s| {
                if let BooleanInput(i) = s {
                    Some(i)
                } else {
                    None
                }
            },
            2,
        );
        count(
            |s| if let RealOutput(i) = s { Some(i) } else { None },
            N_REAL_OUTPUTS,
        );
        count(
            |s| {
                if let IntegerOutput(i) = s {
                    Some(i)
                } else {
                    None
                }
            },
            N_INTEGER_OUTPUTS,
        );
    }

    #[test]
    fn the_integer_outputs_are_the_status_and_the_failed_qp_levels() {
        let mut a = slipwalk::Actuation {
            status: slipwalk::Status::Walking,
            ..Default::default()
        };
        a.diagnostics.hqp_failed_levels = 0b10011;
        assert_eq!(Outputs::from_actuation(&a).integer, [1, 0b10011]);
        let slot = |name: &str| VARIABLES.iter().find(|v| v.name == name).unwrap().slot;
        assert_eq!(slot("status"), IntegerOutput(0));
        assert_eq!(slot("hqp_failed_levels"), IntegerOutput(1));
    }

    #[test]
    fn every_real_has_a_declared_unit_and_names_are_unique() {
        for v in VARIABLES {
            assert_eq!(v.unit.is_some(), v.slot.kind() == Kind::Real, "{}", v.name);
            if let Some(u) = v.unit {
                assert!(UNITS.iter().any(|(n, _)| *n == u), "{u}");
            }
            assert_eq!(VARIABLES.iter().filter(|w| w.name == v.name).count(), 1);
        }
    }

    #[test]
    fn parameters_round_trip_through_the_config() {
        let mut p = Parameters::default();
        for (i, v) in p.values.iter_mut().enumerate() {
            *v += 0.01 * (i + 1) as f64;
        }
        let c = p.apply(Config::paper());
        assert_eq!(Parameters::from_config(&c), p);
    }
}
