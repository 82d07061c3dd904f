//! `--push T,IMPULSE_NS[,DURATION_S]`: a horizontal force `IMPULSE / DURATION` on the torso
//! (MuJoCo `xfrc_applied`, world x, at the body's CoM) from `T` for `DURATION` (default 0.1 s,
//! the paper's push of §4.1); the impulse's sign is the direction (+ forward).

use std::fmt;
use std::str::FromStr;

/// Default push duration (s), §4.1.
pub const DEFAULT_DURATION: f64 = 0.1;

/// One push.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Push {
    /// Start time (s).
    pub time: f64,
    /// Impulse (N·s), signed.
    pub impulse: f64,
    /// Duration (s), > 0.
    pub duration: f64,
}

/// A malformed `--push` argument.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PushParseError(pub String);

impl fmt::Display for PushParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "bad push {:?}: expected T,IMPULSE_NS[,DURATION_S] with T ≥ 0 and DURATION_S > 0",
            self.0
        )
    }
}

impl std::error::Error for PushParseError {}

impl FromStr for Push {
    type Err = PushParseError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let err = || PushParseError(s.to_owned());
        let values: Vec<f64> = s
            .split(',')
            .map(|v| v.trim().parse::<f64>().map_err(|_| err()))
            .collect::<Result<_, _>>()?;
        let (time, impulse, duration) = match values[..] {
            [t, i] => (t, i, DEFAULT_DURATION),
            [t, i, d] => (t, i, d),
            _ => return Err(err()),
        };
        let finite = time.is_finite() && impulse.is_finite() && duration.is_finite();
        if !finite || time < 0.0 || duration <= 0.0 {
            return Err(err());
        }
        Ok(Push {
            time,
            impulse,
            duration,
        })
    }
}

impl Push {
    /// The push's force (N).
    pub fn force(&self) -> f64 {
        self.impulse / self.duration
    }

    /// Mean force over the physics step `[t, t + dt)`: the force times the fraction of the
    /// step inside the push window, so that the impulse is exact for any timestep.
    pub fn mean_force(&self, t: f64, dt: f64) -> f64 {
        let overlap = (t + dt).min(self.time + self.duration) - t.max(self.time);
        self.force() * overlap.max(0.0) / dt
    }
}

/// The total horizontal force of `pushes` over the step `[t, t + dt)`.
pub fn force(pushes: &[Push], t: f64, dt: f64) -> f64 {
    pushes.iter().map(|p| p.mean_force(t, dt)).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_with_default_duration() {
        let p: Push = "2.5,-5".parse().unwrap();
        assert_eq!((p.time, p.impulse, p.duration), (2.5, -5.0, 0.1));
        let p: Push = "1, 10, 0.2".parse().unwrap();
        assert_eq!(p.force(), 50.0);
        for bad in [
            "", "1", "1,2,3,4", "x,1", "1,2,0", "-1,2", "1,2,-0.1", "1,nan",
        ] {
            assert!(bad.parse::<Push>().is_err(), "{bad}");
        }
    }

    #[test]
    fn window_and_impulse_on_any_grid() {
        let p = Push {
            time: 1.0003,
            impulse: 5.0,
            duration: 0.1,
        };
        for dt in [0.0005, 0.0007, 0.002] {
            let steps = (2.0 / dt) as usize;
            let impulse: f64 = (0..steps)
                .map(|k| force(&[p], k as f64 * dt, dt) * dt)
                .sum();
            assert!((impulse - 5.0).abs() < 1e-9, "dt {dt}: {impulse}");
            assert_eq!(force(&[p], 0.9, dt), 0.0);
            assert_eq!(force(&[p], 1.2, dt), 0.0);
            assert!((force(&[p], 1.05, dt) - 50.0).abs() < 1e-9);
        }
    }
}
