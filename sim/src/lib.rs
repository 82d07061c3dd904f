//! Scenarios, metrics and plots of the `slipwalk` binary.

pub mod csv;
pub mod plot;
pub mod slip_experiment;
pub mod stats;
