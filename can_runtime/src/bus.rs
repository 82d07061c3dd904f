//! The CAN link: a [`Bus`] sends and polls frames without blocking. [`SocketBus`] is a
//! `socketcan::CanSocket` — opened on an interface, or made from any datagram socket fd
//! (`CanSocket::from(OwnedFd)`, how the tests run without kernel CAN).

use socketcan::{CanFrame, CanSocket, ShouldRetry, Socket};
use std::fmt;
use std::os::fd::OwnedFd;

/// A link failure.
#[derive(Debug)]
pub struct BusError(pub std::io::Error);

impl fmt::Display for BusError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "CAN I/O: {}", self.0)
    }
}

impl std::error::Error for BusError {}

/// Frames in and out, never blocking.
pub trait Bus {
    /// Queue a frame for transmission.
    fn send(&mut self, frame: &CanFrame) -> Result<(), BusError>;
    /// The next received frame, or `None` when none is waiting.
    fn poll(&mut self) -> Result<Option<CanFrame>, BusError>;
}

/// A non-blocking `CanSocket`.
#[derive(Debug)]
pub struct SocketBus(CanSocket);

impl SocketBus {
    /// Open a CAN interface (`can0`, `vcan0`).
    pub fn open(iface: &str) -> Result<Self, BusError> {
        Self::new(CanSocket::open(iface).map_err(BusError)?)
    }

    /// Over a socket made from `fd` (e.g. one end of a `UnixDatagram::pair()`).
    pub fn from_fd(fd: OwnedFd) -> Result<Self, BusError> {
        Self::new(CanSocket::from(fd))
    }

    fn new(socket: CanSocket) -> Result<Self, BusError> {
        socket.set_nonblocking(true).map_err(BusError)?;
        Ok(Self(socket))
    }
}

impl Bus for SocketBus {
    fn send(&mut self, frame: &CanFrame) -> Result<(), BusError> {
        self.0.write_frame(frame).map_err(BusError)
    }

    fn poll(&mut self) -> Result<Option<CanFrame>, BusError> {
        match self.0.read_frame() {
            Ok(f) => Ok(Some(f)),
            Err(e) if e.should_retry() => Ok(None),
            Err(e) => Err(BusError(e)),
        }
    }
}
