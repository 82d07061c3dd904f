//! slipwalk: the walking controller of Shi et al., *Biped Walking Based on Stiffness
//! Optimization and Hierarchical Quadratic Programming* (Sensors 2021).
//!
//! The core is pure Rust and knows nothing of MuJoCo, FMI or CAN (see DESIGN.md):
//! - [`params`]: robot (Table 2), gains (Table 3), SLIP and gait parameters;
//! - [`slip`]: the SLIP planner (§2: Eqs. 1–7) and its per-tick CoM reference.
//! - [`hqp`]: the generic hierarchical QP (§3.1: Eqs. 8–11) with an allocation-free
//!   active-set solver and clarabel as the reference.

pub mod hqp;
