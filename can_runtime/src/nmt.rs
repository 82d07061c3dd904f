//! NMT (CiA 301 §7.2.8.3.1): the master's state commands, and the node states a heartbeat
//! or boot-up message (0x700 + node, one byte) reports.

/// NMT command specifiers (byte 0 of a 0x000 frame; byte 1 is the node, 0 = all).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum NmtCommand {
    Start = 0x01,
    PreOperational = 0x80,
    ResetCommunication = 0x82,
}

impl NmtCommand {
    /// The two data bytes of the NMT frame for `node` (0 = all nodes).
    pub fn payload(self, node: u8) -> [u8; 2] {
        [self as u8, node]
    }
}

/// A node's NMT state as its heartbeat reports it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NodeState {
    BootUp,
    Stopped,
    Operational,
    PreOperational,
    /// A value CiA 301 does not define.
    Unknown(u8),
}

impl NodeState {
    /// Decode a heartbeat byte (the toggle bit 7 is ignored).
    pub fn from_heartbeat(byte: u8) -> Self {
        match byte & 0x7F {
            0x00 => Self::BootUp,
            0x04 => Self::Stopped,
            0x05 => Self::Operational,
            0x7F => Self::PreOperational,
            other => Self::Unknown(other),
        }
    }

    /// The heartbeat byte of this state.
    pub fn heartbeat_byte(self) -> u8 {
        match self {
            Self::BootUp => 0x00,
            Self::Stopped => 0x04,
            Self::Operational => 0x05,
            Self::PreOperational => 0x7F,
            Self::Unknown(b) => b,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heartbeat_states_round_trip() {
        for s in [
            NodeState::BootUp,
            NodeState::Stopped,
            NodeState::Operational,
            NodeState::PreOperational,
        ] {
            assert_eq!(NodeState::from_heartbeat(s.heartbeat_byte()), s);
        }
        assert_eq!(NodeState::from_heartbeat(0x85), NodeState::Operational);
        assert_eq!(NmtCommand::Start.payload(3), [1, 3]);
    }
}
