//! Fall detection from the true state: the torso touches the terrain, pitches beyond
//! [`MAX_PITCH`], or the hip sinks to less than [`MIN_CLEARANCE_RATIO`] of its standing height
//! above the lower foot.

use crate::ground_truth::TrueState;

/// |pitch| beyond this is a fall (rad, ≈ 57°).
pub const MAX_PITCH: f64 = 1.0;
/// Hip height above the lower foot below this fraction of the standing value is a fall.
pub const MIN_CLEARANCE_RATIO: f64 = 0.5;

/// Why the run counts as a fall.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FallReason {
    TorsoContact,
    Pitch,
    Height,
    /// The controller reported a fault.
    ControllerFault,
}

impl std::fmt::Display for FallReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::TorsoContact => "the torso touched the ground",
            Self::Pitch => "the torso pitched beyond 57°",
            Self::Height => "the hip sank below half its standing height",
            Self::ControllerFault => "the controller reported a fault",
        })
    }
}

/// Hip height above the lower foot (m).
pub fn clearance(s: &TrueState) -> f64 {
    s.hip[1] - s.feet[0][1].min(s.feet[1][1])
}

/// The fall test, calibrated on the standing state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FallDetector {
    standing_clearance: f64,
}

impl FallDetector {
    pub fn new(standing: &TrueState) -> Self {
        Self {
            standing_clearance: clearance(standing),
        }
    }

    pub fn check(&self, s: &TrueState) -> Option<FallReason> {
        if s.torso_contact {
            Some(FallReason::TorsoContact)
        } else if s.pitch.abs() > MAX_PITCH {
            Some(FallReason::Pitch)
        } else if clearance(s) < MIN_CLEARANCE_RATIO * self.standing_clearance {
            Some(FallReason::Height)
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_reason() {
        let stand = TrueState {
            hip: [0.0, 0.5],
            feet: [[0.0, 0.01], [0.0, 0.01]],
            ..TrueState::default()
        };
        let d = FallDetector::new(&stand);
        assert_eq!(d.check(&stand), None);
        let tilted = TrueState {
            pitch: -1.2,
            ..stand
        };
        assert_eq!(d.check(&tilted), Some(FallReason::Pitch));
        let low = TrueState {
            hip: [0.0, 0.2],
            ..stand
        };
        assert_eq!(d.check(&low), Some(FallReason::Height));
        let lying = TrueState {
            torso_contact: true,
            ..stand
        };
        assert_eq!(d.check(&lying), Some(FallReason::TorsoContact));
    }
}
