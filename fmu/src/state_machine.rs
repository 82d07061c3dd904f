//! The FMI 2.0 co-simulation state machine (FMI 2.0.4 §4.2.4, as the Reference FMUs check
//! it): which function may be called in which state. A call outside its states is refused
//! with `fmi2Error` and a logged message; the state does not change.

/// The states of a co-simulation slave.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

impl State {
    const fn bit(self) -> u8 {
        1 << self as u8
    }

    /// For a serialized FMUstate.
    pub fn from_code(code: u8) -> Option<Self> {
        use State::*;
        [
            Instantiated,
            InitializationMode,
            StepComplete,
            StepFailed,
            Terminated,
            Error,
        ]
        .get(code as usize)
        .copied()
    }
}

/// An fmi2 function that needs an instance (the table of §4.2.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    FreeInstance,
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    Get,
    Set,
    FmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
}

const fn mask(states: &[State]) -> u8 {
    let mut m = 0;
    let mut i = 0;
    while i < states.len() {
        m |= states[i].bit();
        i += 1;
    }
    m
}

use State::*;

const ANY: u8 = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
]);
const AFTER_INIT: u8 = mask(&[StepComplete, StepFailed, Terminated, Error]);

impl Call {
    fn allowed_mask(self) -> u8 {
        match self {
            Call::FreeInstance | Call::SetDebugLogging | Call::Reset | Call::FmuState => ANY,
            Call::SetupExperiment | Call::EnterInitializationMode => mask(&[Instantiated]),
            Call::ExitInitializationMode => mask(&[InitializationMode]),
            Call::Terminate => mask(&[StepComplete, StepFailed]),
            Call::Get | Call::GetDirectionalDerivative => AFTER_INIT | mask(&[InitializationMode]),
            Call::Set => mask(&[Instantiated, InitializationMode, StepComplete]),
            Call::SetRealInputDerivatives => {
                mask(&[Instantiated, InitializationMode, StepComplete])
            }
            Call::GetRealOutputDerivatives => mask(&[StepComplete, StepFailed, Terminated, Error]),
            Call::DoStep => mask(&[StepComplete]),
            // Never pending: doStep is synchronous.
            Call::CancelStep => 0,
            Call::GetStatus => mask(&[StepComplete, StepFailed, Terminated]),
        }
    }

    /// Whether this call is legal in `state`.
    pub fn allowed_in(self, state: State) -> bool {
        self.allowed_mask() & state.bit() != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip() {
        for s in [
            Instantiated,
            InitializationMode,
            StepComplete,
            StepFailed,
            Terminated,
            Error,
        ] {
            assert_eq!(State::from_code(s as u8), Some(s));
        }
        assert_eq!(State::from_code(6), None);
    }

    #[test]
    fn the_run_sequence_is_legal_and_its_reorderings_are_not() {
        assert!(Call::SetupExperiment.allowed_in(Instantiated));
        assert!(Call::DoStep.allowed_in(StepComplete));
        assert!(!Call::DoStep.allowed_in(Instantiated));
        assert!(!Call::DoStep.allowed_in(InitializationMode));
        assert!(!Call::DoStep.allowed_in(Terminated));
        assert!(!Call::ExitInitializationMode.allowed_in(Instantiated));
        assert!(!Call::Get.allowed_in(Instantiated));
        assert!(!Call::Set.allowed_in(Terminated));
        assert!(Call::Reset.allowed_in(Terminated));
    }
}
