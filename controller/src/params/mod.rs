//! Parameters of the controller; the paper's values are the defaults (DESIGN.md).

pub mod robot;

pub use robot::{LinkParams, RobotParams, RobotParamsError};
