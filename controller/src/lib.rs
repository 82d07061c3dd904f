//! slipwalk: the walking controller of Shi et al., *Biped Walking Based on Stiffness
//! Optimization and Hierarchical Quadratic Programming* (Sensors 2021).
//!
//! The core is pure Rust and knows nothing of MuJoCo, FMI or CAN (see DESIGN.md):
//! - [`params`]: robot (Table 2), gains (Table 3), SLIP and gait parameters;
//! - [`slip`]: the SLIP planner (§2: Eqs. 1–7) and its per-tick CoM reference;
//! - [`model`]: the planar 7-DoF rigid-body model (§3.2, Eq. 12).

pub mod model;
pub mod params;
pub mod slip;
