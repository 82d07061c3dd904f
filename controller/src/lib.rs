//! slipwalk: the walking controller of Shi et al., *Biped Walking Based on Stiffness
//! Optimization and Hierarchical Quadratic Programming* (Sensors 2021).
//!
//! The core is pure Rust and knows nothing of MuJoCo, FMI or CAN (see DESIGN.md):
//! - [`params`]: robot (Table 2), gains (Table 3), SLIP and gait parameters;
//! - [`slip`]: the SLIP planner (§2: Eqs. 1–7) and its per-tick CoM reference;
//! - [`model`]: the planar 7-DoF rigid-body model (§3.2, Eq. 12);
//! - [`hqp`]: the generic hierarchical QP (§3.1: Eqs. 8–11) with an allocation-free
//!   active-set solver and clarabel as the reference;
//! - [`wbc`]: the whole-body controller (§3.3–3.4, Table 1, Eqs. 13–16);
//! - [`estimator`]: the floating-base state from IMU, encoders and contacts;
//! - [`gait`]: the walking state machine (§2.2–2.4, §4.1), with [`swing_foot`]'s trajectory
//!   and [`recovery_step`]'s reach after a push, Eq. 5 reading [`placement_velocity`], the
//!   friction cones keeping to [`foothold_slopes`];
//! - [`Controller`]: `Sensors` in, `Actuation` out, once per 2 ms tick; [`packed`]: an
//!   `Actuation` as a flat array for hosts that pass numbers.

pub mod config;
pub mod controller;
pub mod estimator;
pub mod foothold_slopes;
pub mod gait;
pub mod hqp;
pub mod io;
pub mod knee_range;
pub mod model;
pub mod packed;
pub mod params;
pub mod placement_velocity;
pub mod push_episode;
pub mod recovery_step;
pub mod slip;
pub mod stop;
pub mod swing_foot;
pub mod wbc;

pub use config::{Config, ConfigError};
pub use controller::{Actuation, Controller, Diagnostics};
pub use io::{Sensors, Status};
