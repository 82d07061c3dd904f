//! `--speed-change T,V`: the desired speed set to `V` m/s at `T` s of a walk, as a host tunes
//! `Controller::set_speed` (the gait ramps its commanded speed to it by 0.1 m/s per step).
//! A run's changes come in order of time; the desired speed in force at a tick is the last
//! change at or before it, else `--speed`.

use std::fmt;
use std::str::FromStr;

/// How far (s) a tick's time may fall short of a change's and still be at it: MuJoCo's time
/// is a running sum of timesteps (tick 3000 of a 0.5 ms scene is at 5.999999999999394 s).
pub const TIME_TOLERANCE: f64 = 1e-6;

/// One change of the desired speed.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SpeedChange {
    /// When (s).
    pub time: f64,
    /// The new desired speed (m/s).
    pub speed: f64,
}

/// A malformed `--speed-change` argument.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SpeedChangeParseError(pub String);

impl fmt::Display for SpeedChangeParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "bad speed change {:?}: expected T,SPEED_MPS, two finite numbers with T ≥ 0",
            self.0
        )
    }
}

impl std::error::Error for SpeedChangeParseError {}

impl FromStr for SpeedChange {
    type Err = SpeedChangeParseError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let err = || SpeedChangeParseError(s.to_owned());
        let (time, speed) = s.split_once(',').ok_or_else(err)?;
        let number = |v: &str| v.trim().parse::<f64>().ok().filter(|v| v.is_finite());
        match (number(time), number(speed)) {
            (Some(time), Some(speed)) if time >= 0.0 => Ok(Self { time, speed }),
            _ => Err(err()),
        }
    }
}

/// The desired speed in force at `t`: the last of `changes` (in order of time) at or before
/// `t` (within [`TIME_TOLERANCE`]), else `initial`.
pub fn desired_at(initial: f64, changes: &[SpeedChange], t: f64) -> f64 {
    changes
        .iter()
        .take_while(|c| c.time <= t + TIME_TOLERANCE)
        .last()
        .map_or(initial, |c| c.speed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_time_and_speed() {
        let c: SpeedChange = "6, 0.1".parse().unwrap();
        assert_eq!((c.time, c.speed), (6.0, 0.1));
        for bad in ["", "6", "6,0.1,2", "x,0.1", "-1,0.1", "1,nan", "inf,0.2"] {
            assert!(bad.parse::<SpeedChange>().is_err(), "{bad}");
        }
    }

    #[test]
    fn the_last_change_at_or_before_holds() {
        let changes = [
            SpeedChange {
                time: 6.0,
                speed: 0.1,
            },
            SpeedChange {
                time: 12.0,
                speed: 0.5,
            },
        ];
        assert_eq!(desired_at(0.3, &changes, 5.998), 0.3);
        assert_eq!(desired_at(0.3, &changes, 6.0), 0.1);
        assert_eq!(desired_at(0.3, &changes, 5.999999999999394), 0.1);
        assert_eq!(desired_at(0.3, &changes, 11.9), 0.1);
        assert_eq!(desired_at(0.3, &changes, 20.0), 0.5);
        assert_eq!(desired_at(0.3, &[], 20.0), 0.3);
    }
}
