//! The CANopen runtime that drives the real planar robot at 500 Hz (issue 8).
//!
//! Not written yet: this crate will hold a small CANopen master (NMT, SYNC, PDO, SDO,
//! heartbeat, EMCY, CiA 402) and the real-time loop around `slipwalk::Controller`.
