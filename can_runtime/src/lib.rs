//! slipwalk on the planar robot over CANopen (issue 8): a small CANopen master (NMT, SYNC,
//! PDO mapping by SDO with read-back, expedited SDO, heartbeat consumer, EMCY, CiA 402) and
//! the 500 Hz loop around [`slipwalk::Controller`] with its safe state.
//!
//! - [`config`]: `robot.toml`; [`scaling`]: drive units ↔ joint units;
//! - protocol: [`cob`], [`nmt`], [`sdo`], [`emcy`], [`cia402`], [`pdo`], [`sensor_frames`];
//! - link and time: [`bus`], [`clock`], [`candump`], [`timing`];
//! - [`master`]: dispatch, SDO client, start-up; [`runtime`]: the loop; [`stop`]: reasons;
//! - [`cycle_log`]: per-cycle CSV; [`replay`]: re-run the controller over a candump log;
//! - [`bus_load`]: bits per cycle with worst-case stuffing.

pub mod bus;
pub mod bus_load;
pub mod candump;
pub mod cia402;
pub mod clock;
pub mod cob;
pub mod config;
pub mod cycle_log;
pub mod emcy;
pub mod master;
pub mod nmt;
pub mod pdo;
pub mod replay;
pub mod runtime;
pub mod scaling;
pub mod sdo;
pub mod sensor_frames;
pub mod stop;
pub mod timing;

pub use config::RobotConfig;
pub use master::Master;
pub use runtime::{RunReport, Runtime};
pub use stop::{StartupError, StopReason};
