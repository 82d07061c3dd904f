//! The planar 7-DoF rigid-body model of the biped (§3.2, Eq. 12): kinematics, centre of mass,
//! Jacobians and J̇ q̇ of feet, CoM and posture, the inertia matrix D(q) (composite rigid body)
//! and the bias h(q, q̇) (recursive Newton–Euler). Checked against MuJoCo to 1e-9
//! (`tests/tests/model_vs_mujoco.rs`).
//!
//! Coordinates follow `models/biped.xml`: q = [x, z, pitch, hip_r, knee_r, hip_l, knee_l]
//! ([`dof`]); x and z are the world position of the hip point (the floating base), angles are
//! rotations about +y (pitch > 0 leans forward, hip > 0 swings the thigh back, knee > 0 flexes
//! the knee human-like). Planar vectors are world (x, z); in nalgebra's `Vector2` the second
//! component (`.y`) is z.
//!
//! One algorithm per file, as in Pinocchio: `spatial` (planar spatial algebra), `tree` (the
//! kinematic tree from [`RobotParams`](crate::params::RobotParams)), `kinematics`,
//! `jacobians`, `com`, `mass_matrix`, `bias`, and `terms` ([`RobotModel::compute`] fills
//! [`ModelTerms`] in one call, without allocating).

mod bias;
mod com;
mod jacobians;
mod kinematics;
mod mass_matrix;
mod spatial;
mod terms;
mod tree;

#[cfg(test)]
mod test_states;

pub use terms::{ModelError, ModelTerms, PointTerms, PostureTerms, RobotModel};
pub use tree::{Foot, dof};

use nalgebra::{SMatrix, SVector};

/// Number of generalized coordinates and velocities (nq = nv = 7).
pub const NV: usize = 7;
/// A vector in generalized coordinates (q, q̇, q̈, h, τ).
pub type Vector7 = SVector<f64, NV>;
/// A 7×7 joint-space matrix (D, B).
pub type Matrix7 = SMatrix<f64, NV, NV>;
/// A 2×7 point Jacobian (x, z rows).
pub type Jacobian2 = SMatrix<f64, 2, NV>;
/// A 1×7 Jacobian row.
pub type RowVector7 = SMatrix<f64, 1, NV>;
