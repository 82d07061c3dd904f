//! The FMI 2.0 Co-Simulation FMU around the `slipwalk` controller (issue 7; DESIGN.md "FMU").
//!
//! - [`export`]: the 34 `fmi2*` common and co-simulation functions (C ABI), the state checks
//!   and logging, no panic across the ABI;
//! - [`slave`]: one instance in safe Rust — variables, transitions, 2 ms ticks in a
//!   communication step of any length, FMUstate (a controller clone) and restore;
//! - [`variables`]: the interface table everything else is generated from;
//! - [`model_description`]: modelDescription.xml, the interface-derived GUID, index.html;
//! - [`snapshot`]: the serialized FMUstate;
//! - [`package`]: `SlipwalkController.fmu` (`cargo xtask fmu`).

pub mod export;
pub mod ffi_types;
pub mod instance;
#[path = "../../sim/src/markup_escape.rs"]
mod markup_escape;
pub mod model_description;
pub mod package;
pub mod slave;
pub mod snapshot;
pub mod state_machine;
pub mod variables;

pub use instance::{live_instances, live_states};
pub use model_description::{MODEL_IDENTIFIER, guid, model_description};
pub use slave::{CONTROL_PERIOD, FmuError, SavedState, Slave};
