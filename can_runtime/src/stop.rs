//! Why the loop stopped or start-up failed: each reason ends in the safe state (README,
//! "Safe state"), and its text is what the runtime logs.

use crate::cia402::DriveState;
use crate::emcy::Emergency;
use crate::nmt::NodeState;
use crate::sdo::{Address, abort_message};
use slipwalk::Status;
use std::fmt;

/// A reason to stop the cyclic loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StopReason {
    /// The requested number of cycles ran.
    Finished,
    /// SIGINT (or the caller's stop flag).
    Interrupted,
    /// A cycle started more than `max_late_us` after its deadline, or its work overran it.
    MissedDeadline { cycle: u64, late_us: f64 },
    /// A drive's TPDO did not arrive after the SYNC.
    StalePdo { cycle: u64, node: u8 },
    /// The IMU frame did not arrive after the SYNC.
    StaleImu { cycle: u64 },
    /// The foot-switch frame did not arrive after the SYNC.
    StaleSwitches { cycle: u64 },
    /// No heartbeat from a node within the consumer timeout.
    HeartbeatTimeout { node: u8, silent_ms: f64 },
    /// A node's heartbeat reports it left operational.
    NodeState { node: u8, state: NodeState },
    /// An emergency message.
    Emergency(Emergency),
    /// The controller reported bus-off (CAN error frame).
    BusOff,
    /// The controller's status is `Fault` (fall detected, bad input).
    ControllerFault { time: f64, status: Status },
    /// Sending or receiving failed.
    Bus(std::io::ErrorKind),
}

impl StopReason {
    /// Whether this stop is a fault (everything except a finished run).
    pub fn is_fault(&self) -> bool {
        !matches!(self, Self::Finished)
    }
}

impl fmt::Display for StopReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Finished => write!(f, "finished"),
            Self::Interrupted => write!(f, "interrupted (SIGINT)"),
            Self::MissedDeadline { cycle, late_us } => {
                write!(f, "missed deadline: cycle {cycle} {late_us:.0} µs late")
            }
            Self::StalePdo { cycle, node } => {
                write!(f, "stale PDO: no TPDO1 from node {node} in cycle {cycle}")
            }
            Self::StaleImu { cycle } => write!(f, "stale IMU frame in cycle {cycle}"),
            Self::StaleSwitches { cycle } => write!(f, "stale foot-switch frame in cycle {cycle}"),
            Self::HeartbeatTimeout { node, silent_ms } => {
                write!(
                    f,
                    "heartbeat timeout: node {node} silent for {silent_ms:.1} ms"
                )
            }
            Self::NodeState { node, state } => write!(f, "node {node} reports NMT {state:?}"),
            Self::Emergency(e) => write!(
                f,
                "EMCY from node {}: code 0x{:04X} ({}), register 0x{:02X}, data {:02X?}",
                e.node,
                e.code,
                e.describe(),
                e.register,
                e.vendor
            ),
            Self::BusOff => write!(f, "CAN controller bus-off"),
            Self::ControllerFault { time, status } => {
                write!(f, "controller status {status:?} at t = {time:.3} s")
            }
            Self::Bus(kind) => write!(f, "CAN I/O error: {kind}"),
        }
    }
}

/// Why start-up failed.
#[derive(Debug, Clone, PartialEq)]
pub enum StartupError {
    SdoTimeout {
        node: u8,
        at: Address,
    },
    SdoAbort {
        node: u8,
        at: Address,
        code: u32,
    },
    /// A value read back differs from the one written.
    Verify {
        node: u8,
        at: Address,
        expected: u32,
        got: u32,
    },
    RatedTorque {
        node: u8,
        drive_nm: f64,
        config_nm: f64,
    },
    NoBootUp {
        node: u8,
    },
    /// The drive did not reach operation enabled.
    Enable {
        node: u8,
        state: DriveState,
        statusword: u16,
    },
    /// A fault during start-up (EMCY, bus-off, I/O).
    Stopped(StopReason),
}

impl fmt::Display for StartupError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::SdoTimeout { node, at } => write!(f, "SDO to node {node} {at}: timed out"),
            Self::SdoAbort { node, at, code } => write!(
                f,
                "SDO to node {node} {at}: abort 0x{code:08X} ({})",
                abort_message(*code)
            ),
            Self::Verify {
                node,
                at,
                expected,
                got,
            } => write!(
                f,
                "node {node} {at} reads back 0x{got:X}, expected 0x{expected:X}"
            ),
            Self::RatedTorque {
                node,
                drive_nm,
                config_nm,
            } => write!(
                f,
                "node {node}: rated torque 0x6076 is {drive_nm} N·m, robot.toml says {config_nm}"
            ),
            Self::NoBootUp { node } => write!(f, "no boot-up message from node {node}"),
            Self::Enable {
                node,
                state,
                statusword,
            } => write!(
                f,
                "node {node} did not reach operation enabled: {state:?} (statusword 0x{statusword:04X})"
            ),
            Self::Stopped(r) => write!(f, "{r}"),
        }
    }
}

impl std::error::Error for StartupError {}
