//! CANopen COB-IDs of the predefined connection set (CiA 301 §7.3.5) and frame helpers.

use socketcan::{CanFrame, EmbeddedFrame, Id, StandardId};

/// NMT command (master → all).
pub const NMT: u16 = 0x000;
/// SYNC (master → all, no data).
pub const SYNC: u16 = 0x080;
/// EMCY base: 0x80 + node.
pub const EMCY: u16 = 0x080;
/// TPDO1 base (drive → master): 0x180 + node.
pub const TPDO1: u16 = 0x180;
/// RPDO1 base (master → drive): 0x200 + node.
pub const RPDO1: u16 = 0x200;
/// SDO server → client: 0x580 + node.
pub const SDO_TX: u16 = 0x580;
/// SDO client → server: 0x600 + node.
pub const SDO_RX: u16 = 0x600;
/// Heartbeat / boot-up: 0x700 + node.
pub const HEARTBEAT: u16 = 0x700;

/// A data frame with an 11-bit id; `None` if the id or the length is out of range.
pub fn frame(id: u16, data: &[u8]) -> Option<CanFrame> {
    CanFrame::new(StandardId::new(id)?, data)
}

/// The 11-bit id of a standard data frame; `None` for extended, remote or error frames.
pub fn standard_id(frame: &CanFrame) -> Option<u16> {
    match frame {
        CanFrame::Data(f) => match f.id() {
            Id::Standard(id) => Some(id.as_raw()),
            Id::Extended(_) => None,
        },
        _ => None,
    }
}

/// Split an id of the predefined set into (function base, node); node 0 for NMT and SYNC.
pub fn split(id: u16) -> (u16, u8) {
    if id == NMT || id == SYNC {
        (id, 0)
    } else {
        (id & 0x780, (id & 0x7F) as u8)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_split_into_function_and_node() {
        assert_eq!(split(0x181), (TPDO1, 1));
        assert_eq!(split(0x605), (SDO_RX, 5));
        assert_eq!(split(0x080), (SYNC, 0));
        assert_eq!(split(0x083), (EMCY, 3));
        let f = frame(0x201, &[1, 2]).unwrap();
        assert_eq!(standard_id(&f), Some(0x201));
        assert!(frame(0x800, &[]).is_none());
        assert!(frame(0x100, &[0; 9]).is_none());
    }
}
