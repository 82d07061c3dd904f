//! The planar biped's physical parameters: Table 2 of the paper (the default) and the large
//! robot of §4.1 (1.2 m, 65 kg). These are what `model` computes with; `models/biped.xml` and
//! `models/biped_large.xml` carry the same numbers (a test in `tests/` fails if they disagree).
//!
//! Frames: every link has a planar frame with x forward and z up when all angles are zero. The
//! torso frame sits at the hip point (the floating base, §3.2) and the torso extends `length`
//! up from it; the thigh frame sits at the hip, the shank frame at the knee, and both extend
//! `length` down (the knee is at (0, -L_1) in the thigh frame, the foot at (0, -L_2) in the
//! shank frame).

use nalgebra::Vector2;
use std::fmt;

/// One rigid link of the planar chain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkParams {
    /// Mass, kg.
    pub mass: f64,
    /// Moment of inertia about the link's CoM and the pitch axis (y), kg·m².
    pub inertia: f64,
    /// Length along the link axis from its proximal joint, m.
    pub length: f64,
    /// CoM in the link frame (x, z) relative to the proximal joint, m. The paper gives no CoM
    /// positions; the presets assume mid-length on the link axis.
    pub com: Vector2<f64>,
}

/// The robot: three links (the two legs are identical, §4), actuator and contact limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotParams {
    /// Upper body (m_b, I_b, L_b); extends up from the hip.
    pub torso: LinkParams,
    /// Thigh (m_1, I_1, L_1); extends down from the hip.
    pub thigh: LinkParams,
    /// Shank (m_2, I_2, L_2); extends down from the knee to the point foot.
    pub shank: LinkParams,
    /// Symmetric joint torque limit |τ| ≤ τ_max, N·m (Eq. 15).
    pub torque_limit: f64,
    /// Foot–ground Coulomb friction coefficient u (Eq. 15).
    pub friction: f64,
    /// Radius of the foot sphere of the simulation model, m (the controller's foot is the
    /// sphere's centre).
    pub foot_radius: f64,
    /// Magnitude of gravity along world -z, m/s².
    pub gravity: f64,
    /// IMU position in the torso frame, m (§4: "at the center of the upper body").
    pub imu_position: Vector2<f64>,
}

/// Why a parameter set was rejected.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RobotParamsError {
    /// A quantity that must be finite and > 0 is not.
    NotPositive { field: &'static str, value: f64 },
    /// A quantity that must be finite is not.
    NotFinite { field: &'static str },
}

impl fmt::Display for RobotParamsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotPositive { field, value } => {
                write!(
                    f,
                    "robot parameter {field} must be finite and > 0, got {value}"
                )
            }
            Self::NotFinite { field } => write!(f, "robot parameter {field} must be finite"),
        }
    }
}

impl std::error::Error for RobotParamsError {}

impl LinkParams {
    /// A link with its CoM at mid-length on the axis, `up` (torso) or down (legs).
    pub fn mid_length(mass: f64, inertia: f64, length: f64, up: bool) -> Self {
        let half = if up { 0.5 * length } else { -0.5 * length };
        Self {
            mass,
            inertia,
            length,
            com: Vector2::new(0.0, half),
        }
    }

    fn validate(&self, name: [&'static str; 4]) -> Result<(), RobotParamsError> {
        positive(name[0], self.mass)?;
        positive(name[1], self.inertia)?;
        positive(name[2], self.length)?;
        finite(name[3], self.com.x)?;
        finite(name[3], self.com.y)
    }
}

impl RobotParams {
    /// Table 2 (§4): 4.874 kg in all; torque limit 100 N·m and friction 0.7 (§4.1).
    pub fn table2() -> Self {
        Self {
            torso: LinkParams::mid_length(2.088, 0.0044, 0.152, true),
            thigh: LinkParams::mid_length(1.064, 0.0038, 0.25, false),
            shank: LinkParams::mid_length(0.329, 0.0028, 0.25, false),
            torque_limit: 100.0,
            friction: 0.7,
            foot_radius: 0.01,
            gravity: 9.81,
            imu_position: Vector2::new(0.0, 0.076),
        }
    }

    /// The §4.1 large robot, 1.2 m tall and 65 kg, as in `models/biped_large.xml` (whose
    /// header documents the scaling): L_b 0.26 m, L_1 = L_2 = 0.47 m; masses × 65/4.874;
    /// inertias × mass ratio × length ratio²; torque limit × mass ratio × leg-length ratio.
    pub fn large() -> Self {
        Self {
            torso: LinkParams::mid_length(27.8456, 0.1717, 0.26, true),
            thigh: LinkParams::mid_length(14.1896, 0.1791, 0.47, false),
            shank: LinkParams::mid_length(4.3876, 0.132, 0.47, false),
            torque_limit: 2500.0,
            friction: 0.7,
            foot_radius: 0.02,
            gravity: 9.81,
            imu_position: Vector2::new(0.0, 0.13),
        }
    }

    /// Total mass m_b + 2 (m_1 + m_2), kg.
    pub fn total_mass(&self) -> f64 {
        self.torso.mass + 2.0 * (self.thigh.mass + self.shank.mass)
    }

    /// Leg length L_1 + L_2 (hip to foot, straight knee), m.
    pub fn leg_length(&self) -> f64 {
        self.thigh.length + self.shank.length
    }

    /// Checks that masses, inertias, lengths, limits and gravity are finite and positive.
    pub fn validate(&self) -> Result<(), RobotParamsError> {
        self.torso
            .validate(["torso.mass", "torso.inertia", "torso.length", "torso.com"])?;
        self.thigh
            .validate(["thigh.mass", "thigh.inertia", "thigh.length", "thigh.com"])?;
        self.shank
            .validate(["shank.mass", "shank.inertia", "shank.length", "shank.com"])?;
        positive("torque_limit", self.torque_limit)?;
        positive("friction", self.friction)?;
        positive("foot_radius", self.foot_radius)?;
        positive("gravity", self.gravity)?;
        finite("imu_position", self.imu_position.x)?;
        finite("imu_position", self.imu_position.y)
    }
}

impl Default for RobotParams {
    fn default() -> Self {
        Self::table2()
    }
}

fn positive(field: &'static str, value: f64) -> Result<(), RobotParamsError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(RobotParamsError::NotPositive { field, value })
    }
}

fn finite(field: &'static str, value: f64) -> Result<(), RobotParamsError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(RobotParamsError::NotFinite { field })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table2_total_mass_is_4_87_kg() {
        let p = RobotParams::table2();
        assert!((p.total_mass() - 4.874).abs() < 1e-12);
        assert_eq!(p, RobotParams::default());
        assert!(p.validate().is_ok());
    }

    #[test]
    fn large_robot_is_1_2_m_and_65_kg() {
        let p = RobotParams::large();
        assert!((p.total_mass() - 65.0).abs() < 1e-9);
        assert!((p.torso.length + p.leg_length() - 1.2).abs() < 1e-12);
        assert!(p.validate().is_ok());
    }

    #[test]
    fn invalid_values_are_rejected_with_the_field_name() {
        let mut p = RobotParams::table2();
        p.shank.mass = -1.0;
        assert_eq!(
            p.validate(),
            Err(RobotParamsError::NotPositive {
                field: "shank.mass",
                value: -1.0
            })
        );
        let mut p = RobotParams::table2();
        p.thigh.com.y = f64::NAN;
        assert_eq!(
            p.validate(),
            Err(RobotParamsError::NotFinite { field: "thigh.com" })
        );
        let mut p = RobotParams::table2();
        p.gravity = f64::INFINITY;
        assert!(p.validate().is_err());
    }
}
