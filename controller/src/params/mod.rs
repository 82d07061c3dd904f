//! Parameters with the paper's values as defaults (see each file).

pub mod slip;

pub use slip::{FootPlacementGains, SlipParams, SpringBounds};
