//! The CiA 402 drive state machine (CiA 402 §6.2): the state a statusword (0x6041) reports
//! and the controlword (0x6040) that moves a drive one transition toward operation enabled.

/// Controlword and statusword objects and the operating modes used.
pub mod object {
    pub const CONTROLWORD: u16 = 0x6040;
    pub const STATUSWORD: u16 = 0x6041;
    pub const MODES_OF_OPERATION: u16 = 0x6060;
    pub const MODES_DISPLAY: u16 = 0x6061;
    pub const POSITION_ACTUAL: u16 = 0x6064;
    pub const VELOCITY_ACTUAL: u16 = 0x606C;
    pub const TARGET_TORQUE: u16 = 0x6071;
    pub const RATED_TORQUE: u16 = 0x6076;
    /// Cyclic synchronous torque mode.
    pub const MODE_CST: i8 = 10;
    /// Profile torque mode.
    pub const MODE_PROFILE_TORQUE: i8 = 4;
}

/// Controlwords of the device control commands (CiA 402 Table 31).
pub mod controlword {
    pub const SHUTDOWN: u16 = 0x0006;
    pub const SWITCH_ON: u16 = 0x0007;
    pub const ENABLE_OPERATION: u16 = 0x000F;
    pub const DISABLE_VOLTAGE: u16 = 0x0000;
    pub const QUICK_STOP: u16 = 0x0002;
    pub const FAULT_RESET: u16 = 0x0080;
}

/// A drive's state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DriveState {
    NotReadyToSwitchOn,
    SwitchOnDisabled,
    ReadyToSwitchOn,
    SwitchedOn,
    OperationEnabled,
    QuickStopActive,
    FaultReactionActive,
    Fault,
}

impl DriveState {
    /// Decode a statusword (bits 0–3, 5, 6).
    pub fn from_statusword(sw: u16) -> Self {
        match (sw & 0x4F, sw & 0x6F) {
            (0x00, _) => Self::NotReadyToSwitchOn,
            (0x40, _) => Self::SwitchOnDisabled,
            (_, 0x21) => Self::ReadyToSwitchOn,
            (_, 0x23) => Self::SwitchedOn,
            (_, 0x27) => Self::OperationEnabled,
            (_, 0x07) => Self::QuickStopActive,
            (0x0F, _) => Self::FaultReactionActive,
            (0x08, _) => Self::Fault,
            _ => Self::NotReadyToSwitchOn,
        }
    }

    /// The statusword of this state (voltage enabled, quick stop bit as the state implies).
    pub fn statusword(self) -> u16 {
        match self {
            Self::NotReadyToSwitchOn => 0x0000,
            Self::SwitchOnDisabled => 0x0040,
            Self::ReadyToSwitchOn => 0x0031,
            Self::SwitchedOn => 0x0033,
            Self::OperationEnabled => 0x0037,
            Self::QuickStopActive => 0x0017,
            Self::FaultReactionActive => 0x001F,
            Self::Fault => 0x0018,
        }
    }

    /// The controlword that takes the drive one step toward operation enabled; `None` when it
    /// is there or must wait (not ready, fault reaction under way).
    pub fn toward_enabled(self) -> Option<u16> {
        match self {
            Self::Fault => Some(controlword::FAULT_RESET),
            Self::SwitchOnDisabled | Self::QuickStopActive => Some(controlword::SHUTDOWN),
            Self::ReadyToSwitchOn => Some(controlword::SWITCH_ON),
            Self::SwitchedOn => Some(controlword::ENABLE_OPERATION),
            Self::OperationEnabled | Self::NotReadyToSwitchOn | Self::FaultReactionActive => None,
        }
    }

    /// Whether the drive can produce torque in this state.
    pub fn produces_torque(self) -> bool {
        matches!(self, Self::OperationEnabled | Self::QuickStopActive)
    }
}

/// A drive's response to a controlword in `state` (CiA 402 Fig. 14), as the emulator models
/// it; a fault reset needs the rising edge of bit 7, which `previous` carries.
pub fn transition(state: DriveState, cw: u16, previous: u16) -> DriveState {
    use DriveState::*;
    let fault_reset = cw & 0x80 != 0 && previous & 0x80 == 0;
    match state {
        Fault if fault_reset => SwitchOnDisabled,
        Fault | FaultReactionActive | NotReadyToSwitchOn => state,
        _ if cw & 0x02 == 0 => SwitchOnDisabled,
        OperationEnabled if cw & 0x04 == 0 => QuickStopActive,
        QuickStopActive => QuickStopActive,
        _ if cw & 0x04 == 0 => SwitchOnDisabled,
        _ => match (cw & 0x0F, state) {
            (0x06, _) => ReadyToSwitchOn,
            (0x07, ReadyToSwitchOn | OperationEnabled) => SwitchedOn,
            (0x0F, SwitchedOn | OperationEnabled) => OperationEnabled,
            (0x0F, ReadyToSwitchOn) => SwitchedOn,
            _ => state,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statuswords_decode_to_their_states() {
        use DriveState::*;
        for s in [
            NotReadyToSwitchOn,
            SwitchOnDisabled,
            ReadyToSwitchOn,
            SwitchedOn,
            OperationEnabled,
            QuickStopActive,
            FaultReactionActive,
            Fault,
        ] {
            assert_eq!(DriveState::from_statusword(s.statusword()), s, "{s:?}");
            // Manufacturer and other bits do not change the state.
            assert_eq!(DriveState::from_statusword(s.statusword() | 0xFF00), s);
        }
    }

    #[test]
    fn the_enable_sequence_reaches_operation_enabled_from_fault() {
        let mut state = DriveState::Fault;
        let mut previous = 0;
        for _ in 0..6 {
            let Some(cw) = state.toward_enabled() else {
                break;
            };
            state = transition(state, cw, previous);
            previous = cw;
        }
        assert_eq!(state, DriveState::OperationEnabled);
        let stopped = transition(state, controlword::QUICK_STOP, previous);
        assert_eq!(stopped, DriveState::QuickStopActive);
        assert_eq!(
            transition(
                stopped,
                controlword::DISABLE_VOLTAGE,
                controlword::QUICK_STOP
            ),
            DriveState::SwitchOnDisabled
        );
    }
}
