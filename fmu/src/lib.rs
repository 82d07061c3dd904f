//! The FMI 2.0 Co-Simulation FMU around the `slipwalk` controller (issue 7).
//!
//! Not written yet: this crate will export the 34 `fmi2*` common and co-simulation
//! functions over `slipwalk::Controller`, following the Reference FMUs' state machine,
//! and `cargo xtask fmu` will package it as `target/fmu/SlipwalkController.fmu`.
