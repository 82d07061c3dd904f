//! The process data of one drive and its configuration by SDO (CiA 301 §7.5.2.35–38).
//!
//! - RPDO1 (0x200 + node, 4 bytes): controlword 0x6040 (u16), target torque 0x6071 (i16).
//! - TPDO1 (0x180 + node, 8 bytes, sent on every SYNC): position actual 0x6064 (i32),
//!   velocity actual 0x606C (i32).
//!
//! The statusword is not cyclic (it would cost another frame per drive, see
//! [`crate::bus_load`]): it is read by SDO during enable, and a drive that leaves operation
//! enabled by itself reports it by EMCY.

use crate::cia402::object;
use crate::cob;
use crate::sdo::{Address, Request};

/// Target of RPDO1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Command {
    pub controlword: u16,
    pub torque_permille: i16,
}

impl Command {
    pub fn encode(&self) -> [u8; 4] {
        let c = self.controlword.to_le_bytes();
        let t = self.torque_permille.to_le_bytes();
        [c[0], c[1], t[0], t[1]]
    }

    pub fn decode(data: &[u8]) -> Option<Self> {
        (data.len() == 4).then(|| Self {
            controlword: u16::from_le_bytes([data[0], data[1]]),
            torque_permille: i16::from_le_bytes([data[2], data[3]]),
        })
    }
}

/// Content of TPDO1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Feedback {
    pub position: i32,
    pub velocity: i32,
}

impl Feedback {
    pub fn encode(&self) -> [u8; 8] {
        let p = self.position.to_le_bytes();
        let v = self.velocity.to_le_bytes();
        [p[0], p[1], p[2], p[3], v[0], v[1], v[2], v[3]]
    }

    pub fn decode(data: &[u8]) -> Option<Self> {
        (data.len() == 8).then(|| Self {
            position: i32::from_le_bytes([data[0], data[1], data[2], data[3]]),
            velocity: i32::from_le_bytes([data[4], data[5], data[6], data[7]]),
        })
    }
}

/// A mapping entry: index << 16 | sub << 8 | bit length.
const fn entry(index: u16, bits: u8) -> u32 {
    (index as u32) << 16 | bits as u32
}

/// RPDO1's mapping entries.
pub const RPDO1_MAP: [u32; 2] = [
    entry(object::CONTROLWORD, 16),
    entry(object::TARGET_TORQUE, 16),
];
/// TPDO1's mapping entries.
pub const TPDO1_MAP: [u32; 2] = [
    entry(object::POSITION_ACTUAL, 32),
    entry(object::VELOCITY_ACTUAL, 32),
];

const fn at(index: u16, sub: u8) -> Address {
    Address { index, sub }
}

fn write(index: u16, sub: u8, value: u32, len: u8) -> Request {
    Request::Write {
        at: at(index, sub),
        value,
        len,
    }
}

/// The writes that configure a drive (in pre-operational), in order: PDO off, mapping,
/// transmission type, PDO on, heartbeat producer, mode of operation, zero target torque.
pub fn setup(node: u8, rpdo_transmission: u8, heartbeat_ms: u16) -> [Request; 15] {
    let n = u32::from(node);
    let rpdo = u32::from(cob::RPDO1) + n;
    let tpdo = u32::from(cob::TPDO1) + n;
    const OFF: u32 = 0x8000_0000;
    [
        write(0x1400, 1, OFF | rpdo, 4),
        write(0x1600, 0, 0, 1),
        write(0x1600, 1, RPDO1_MAP[0], 4),
        write(0x1600, 2, RPDO1_MAP[1], 4),
        write(0x1600, 0, 2, 1),
        write(0x1400, 2, u32::from(rpdo_transmission), 1),
        write(0x1400, 1, rpdo, 4),
        write(0x1800, 1, OFF | tpdo, 4),
        write(0x1A00, 0, 0, 1),
        write(0x1A00, 1, TPDO1_MAP[0], 4),
        write(0x1A00, 2, TPDO1_MAP[1], 4),
        write(0x1A00, 0, 2, 1),
        // Transmission type 1: on every SYNC.
        write(0x1800, 2, 1, 1),
        write(0x1800, 1, tpdo, 4),
        write(0x1017, 0, u32::from(heartbeat_ms), 2),
    ]
}

/// Mode of operation and a zero target torque, written after the PDO set-up.
pub fn mode_setup(mode: i8) -> [Request; 2] {
    [
        write(object::MODES_OF_OPERATION, 0, u32::from(mode as u8), 1),
        write(object::TARGET_TORQUE, 0, 0, 2),
    ]
}

/// What reading back must give: (address, value) of every written PDO parameter and the
/// mode of operation.
pub fn expected_readback(node: u8, rpdo_transmission: u8, mode: i8) -> [(Address, u32); 11] {
    let n = u32::from(node);
    [
        (at(0x1400, 1), u32::from(cob::RPDO1) + n),
        (at(0x1400, 2), u32::from(rpdo_transmission)),
        (at(0x1600, 0), 2),
        (at(0x1600, 1), RPDO1_MAP[0]),
        (at(0x1600, 2), RPDO1_MAP[1]),
        (at(0x1800, 1), u32::from(cob::TPDO1) + n),
        (at(0x1800, 2), 1),
        (at(0x1A00, 0), 2),
        (at(0x1A00, 1), TPDO1_MAP[0]),
        (at(0x1A00, 2), TPDO1_MAP[1]),
        (at(object::MODES_OF_OPERATION, 0), u32::from(mode as u8)),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn process_data_round_trips() {
        let c = Command {
            controlword: 0x000F,
            torque_permille: -1234,
        };
        assert_eq!(Command::decode(&c.encode()), Some(c));
        let f = Feedback {
            position: -5_000_000,
            velocity: 123_456,
        };
        assert_eq!(Feedback::decode(&f.encode()), Some(f));
        assert!(Feedback::decode(&[0; 6]).is_none());
        assert_eq!(RPDO1_MAP[1], 0x6071_0010);
        assert_eq!(TPDO1_MAP[0], 0x6064_0020);
    }

    #[test]
    fn setup_writes_what_readback_expects() {
        let writes: Vec<Request> = setup(3, 255, 20)
            .into_iter()
            .chain(mode_setup(10))
            .collect();
        for (addr, value) in expected_readback(3, 255, 10) {
            let last = writes
                .iter()
                .rev()
                .find_map(|w| match *w {
                    Request::Write { at, value, .. } if at == addr => Some(value),
                    _ => None,
                })
                .unwrap();
            assert_eq!(last, value, "{addr}");
        }
    }
}
