//! Parameters of the controller; the paper's values are the defaults (see each file).

pub mod gains;
pub mod robot;
pub mod slip;

pub use gains::{PdGains, TaskGains};
pub use robot::{LinkParams, RobotParams, RobotParamsError};
pub use slip::{FootPlacementGains, SlipParams, SpringBounds};
