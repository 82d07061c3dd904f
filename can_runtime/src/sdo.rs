//! Expedited SDO (CiA 301 §7.2.4.3): requests of up to 4 bytes, their responses and the
//! abort codes. The client that waits for responses is [`crate::master::Master::sdo_read`].

use std::fmt;

/// An object dictionary address.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Address {
    pub index: u16,
    pub sub: u8,
}

impl fmt::Display for Address {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "0x{:04X}:{:02X}", self.index, self.sub)
    }
}

/// A request to a server.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Request {
    /// Initiate upload (read).
    Read(Address),
    /// Expedited download (write) of `len` (1–4) little-endian bytes of `value`.
    Write { at: Address, value: u32, len: u8 },
}

/// A server's answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Response {
    /// Expedited upload: the value and its size in bytes (4 when the server does not say).
    Read { at: Address, value: u32, len: u8 },
    /// Download confirmed.
    Written(Address),
    /// The transfer was aborted with a CiA 301 abort code.
    Abort { at: Address, code: u32 },
}

fn address(data: &[u8]) -> Address {
    Address {
        index: u16::from_le_bytes([data[1], data[2]]),
        sub: data[3],
    }
}

fn with_address(cmd: u8, at: Address, value: u32) -> [u8; 8] {
    let i = at.index.to_le_bytes();
    let v = value.to_le_bytes();
    [cmd, i[0], i[1], at.sub, v[0], v[1], v[2], v[3]]
}

impl Request {
    /// The 8 data bytes of the client → server frame; `None` for a write of 0 or > 4 bytes.
    pub fn encode(&self) -> Option<[u8; 8]> {
        match *self {
            Self::Read(at) => Some(with_address(0x40, at, 0)),
            Self::Write { at, value, len } => {
                if !(1..=4).contains(&len) {
                    return None;
                }
                // ccs = 1, n = 4 - len, e = 1, s = 1.
                Some(with_address(0x23 | ((4 - len) << 2), at, value))
            }
        }
    }

    /// Decode a client → server frame (the emulator's side).
    pub fn decode(data: &[u8]) -> Option<Self> {
        if data.len() != 8 {
            return None;
        }
        let at = address(data);
        let value = u32::from_le_bytes([data[4], data[5], data[6], data[7]]);
        match data[0] {
            0x40 => Some(Self::Read(at)),
            c if c & 0xE3 == 0x23 => Some(Self::Write {
                at,
                value,
                len: 4 - ((c >> 2) & 3),
            }),
            _ => None,
        }
    }

    /// The address the request is about.
    pub fn address(&self) -> Address {
        match *self {
            Self::Read(at) | Self::Write { at, .. } => at,
        }
    }
}

impl Response {
    /// Decode a server → client frame; `None` if it is not an expedited response.
    pub fn decode(data: &[u8]) -> Option<Self> {
        if data.len() != 8 {
            return None;
        }
        let at = address(data);
        let value = u32::from_le_bytes([data[4], data[5], data[6], data[7]]);
        match data[0] {
            0x60 => Some(Self::Written(at)),
            0x80 => Some(Self::Abort { at, code: value }),
            0x42 => Some(Self::Read { at, value, len: 4 }),
            c if c & 0xF3 == 0x43 => {
                let len = 4 - ((c >> 2) & 3);
                let mask = if len == 4 {
                    u32::MAX
                } else {
                    (1 << (8 * len)) - 1
                };
                Some(Self::Read {
                    at,
                    value: value & mask,
                    len,
                })
            }
            _ => None,
        }
    }

    /// The 8 data bytes (the emulator's side).
    pub fn encode(&self) -> [u8; 8] {
        match *self {
            Self::Read { at, value, len } => {
                with_address(0x43 | ((4 - len.clamp(1, 4)) << 2), at, value)
            }
            Self::Written(at) => with_address(0x60, at, 0),
            Self::Abort { at, code } => with_address(0x80, at, code),
        }
    }

    /// The address the response is about.
    pub fn address(&self) -> Address {
        match *self {
            Self::Read { at, .. } | Self::Written(at) | Self::Abort { at, .. } => at,
        }
    }
}

/// Abort codes used here (CiA 301 Table 22).
pub mod abort {
    pub const TIMEOUT: u32 = 0x0504_0000;
    pub const UNSUPPORTED_ACCESS: u32 = 0x0601_0000;
    pub const READ_ONLY: u32 = 0x0601_0002;
    pub const NO_OBJECT: u32 = 0x0602_0000;
    pub const CANNOT_MAP: u32 = 0x0604_0041;
    pub const LENGTH_MISMATCH: u32 = 0x0607_0010;
    pub const NO_SUBINDEX: u32 = 0x0609_0011;
    pub const INVALID_VALUE: u32 = 0x0609_0030;
    pub const DEVICE_STATE: u32 = 0x0800_0022;
}

/// What a CiA 301 abort code means.
pub fn abort_message(code: u32) -> &'static str {
    match code {
        0x0503_0000 => "toggle bit not alternated",
        abort::TIMEOUT => "SDO protocol timed out",
        0x0504_0001 => "command specifier not valid or unknown",
        0x0504_0005 => "out of memory",
        abort::UNSUPPORTED_ACCESS => "unsupported access to an object",
        0x0601_0001 => "attempt to read a write-only object",
        abort::READ_ONLY => "attempt to write a read-only object",
        abort::NO_OBJECT => "object does not exist in the object dictionary",
        abort::CANNOT_MAP => "object cannot be mapped to the PDO",
        0x0604_0042 => "number and length of mapped objects would exceed the PDO length",
        0x0604_0043 => "general parameter incompatibility",
        0x0604_0047 => "general internal incompatibility in the device",
        0x0606_0000 => "access failed due to a hardware error",
        abort::LENGTH_MISMATCH => {
            "data type does not match, length of service parameter does not match"
        }
        0x0607_0012 => "data type does not match, length too high",
        0x0607_0013 => "data type does not match, length too low",
        abort::NO_SUBINDEX => "sub-index does not exist",
        abort::INVALID_VALUE => "invalid value for parameter",
        0x0609_0031 => "value of parameter written too high",
        0x0609_0032 => "value of parameter written too low",
        0x0800_0000 => "general error",
        0x0800_0020 => "data cannot be transferred or stored to the application",
        0x0800_0021 => "data cannot be transferred because of local control",
        abort::DEVICE_STATE => "data cannot be transferred because of the present device state",
        _ => "unknown abort code",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const AT: Address = Address {
        index: 0x6060,
        sub: 0,
    };

    #[test]
    fn writes_encode_size_and_round_trip() {
        let w = Request::Write {
            at: AT,
            value: 10,
            len: 1,
        };
        let bytes = w.encode().unwrap();
        assert_eq!(bytes, [0x2F, 0x60, 0x60, 0, 10, 0, 0, 0]);
        assert_eq!(Request::decode(&bytes), Some(w));
        let r = Request::Read(AT).encode().unwrap();
        assert_eq!(r[0], 0x40);
        assert!(
            Request::Write {
                at: AT,
                value: 0,
                len: 5
            }
            .encode()
            .is_none()
        );
    }

    #[test]
    fn responses_decode_reads_writes_and_aborts() {
        let read = Response::Read {
            at: AT,
            value: 0xBEEF,
            len: 2,
        };
        assert_eq!(read.encode()[0], 0x4B);
        assert_eq!(Response::decode(&read.encode()), Some(read));
        let abort = Response::Abort {
            at: AT,
            code: abort::NO_OBJECT,
        };
        assert_eq!(Response::decode(&abort.encode()), Some(abort));
        assert_eq!(
            abort_message(abort::NO_OBJECT),
            "object does not exist in the object dictionary"
        );
        assert_eq!(
            Response::decode(&Response::Written(AT).encode()),
            Some(Response::Written(AT))
        );
        assert!(Response::decode(&[0x20, 0, 0, 0, 0, 0, 0, 0]).is_none());
    }
}
