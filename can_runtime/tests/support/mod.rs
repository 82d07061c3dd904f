//! Test support: the emulated robot and the runtime wired to it over a `UnixDatagram` pair.

pub mod emulator;

use emulator::{Emulator, EmulatorClock, Faults};
use slipwalk_can::bus::SocketBus;
use slipwalk_can::candump::CandumpLog;
use slipwalk_can::clock::Clock;
use slipwalk_can::{Master, RobotConfig};
use std::os::fd::OwnedFd;
use std::os::unix::net::UnixDatagram;

/// The example robot.toml.
pub fn config() -> RobotConfig {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/robot.toml"));
    RobotConfig::parse(&text.unwrap()).unwrap()
}

/// A master whose socket is `CanSocket::from(OwnedFd)` of one end of a datagram pair, the
/// emulator (with `faults`) on the other end, driven by the master's simulated clock.
pub fn master(faults: Faults, log: Option<CandumpLog>) -> Master<SocketBus, EmulatorClock> {
    master_with(faults, log, |clock| clock)
}

/// [`master`] with its clock wrapped by `wrap`.
pub fn master_with<C: Clock>(
    faults: Faults,
    log: Option<CandumpLog>,
    wrap: impl FnOnce(EmulatorClock) -> C,
) -> Master<SocketBus, C> {
    let config = config();
    let (a, b) = UnixDatagram::pair().unwrap();
    let bus = SocketBus::from_fd(OwnedFd::from(a)).unwrap();
    let mut emulator = Emulator::new(&config, SocketBus::from_fd(OwnedFd::from(b)).unwrap());
    emulator.faults = faults;
    let clock = EmulatorClock {
        t: 0,
        emulator,
        late: None,
    };
    Master::new(config, bus, wrap(clock), log)
}
