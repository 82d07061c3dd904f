//! Swing-leg length profile (§2.2): a sixth-order polynomial in time over `T_sw`.
//!
//! Seven coefficients, seven conditions (τ = t / T_sw):
//! - τ = 0: length, rate and acceleration equal those of the previous stance leg at the
//!   touchdown that made it the swing leg, so the leg length is C² across the support switch;
//! - τ = ½: length `l_ret`, the maximum contraction, at mid-swing (= midstance);
//! - τ = 1: length `l_slack` with zero rate and acceleration, so holding `l_slack` after
//!   `T_sw` (a late touchdown, §2.4) is C² too.
//!
//! With these conditions `l_ret` is the value at mid-swing; the true minimum lies within a few
//! per cent of `T_sw` of it.

use nalgebra::{Matrix4, SVector, Vector4};

/// Resolution (s) of [`SwingLegProfile::time_to_reach`].
const TIME_RESOLUTION: f64 = 1e-12;

/// Length, rate and acceleration of a leg (m, m/s, m/s²).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LegMotion {
    pub length: f64,
    pub rate: f64,
    pub acceleration: f64,
}

/// The sixth-order swing-leg length `l_sw(t)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwingLegProfile {
    /// Coefficients of `τ⁰ … τ⁶`.
    coefficients: SVector<f64, 7>,
    duration: f64,
    l_slack: f64,
}

/// Error building a [`SwingLegProfile`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SwingLegError {
    /// `T_sw` must be positive and finite.
    BadDuration(f64),
}

impl std::fmt::Display for SwingLegError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::BadDuration(t) => write!(f, "swing duration T_sw = {t} s must be positive"),
        }
    }
}

impl std::error::Error for SwingLegError {}

impl SwingLegProfile {
    /// The profile from `start` (the previous stance leg) through `l_ret` at `T_sw / 2` to
    /// `l_slack` at `T_sw`.
    pub fn new(
        start: LegMotion,
        l_ret: f64,
        l_slack: f64,
        duration: f64,
    ) -> Result<Self, SwingLegError> {
        if !(duration > 0.0 && duration.is_finite()) {
            return Err(SwingLegError::BadDuration(duration));
        }
        let c0 = start.length;
        let c1 = start.rate * duration;
        let c2 = 0.5 * start.acceleration * duration * duration;
        // c3..c6 from l(1) = l_slack, l'(1) = 0, l''(1) = 0, l(½) = l_ret: the inverse of the
        // constant matrix [[1,1,1,1],[3,4,5,6],[6,12,20,30],[1/8,1/16,1/32,1/64]].
        let inverse = Matrix4::new(
            -22.0, 6.0, -0.5, 64.0, //
            81.0, -23.0, 2.0, -192.0, //
            -90.0, 27.0, -2.5, 192.0, //
            32.0, -10.0, 1.0, -64.0,
        );
        let rhs = Vector4::new(
            l_slack - c0 - c1 - c2,
            -c1 - 2.0 * c2,
            -2.0 * c2,
            l_ret - c0 - 0.5 * c1 - 0.25 * c2,
        );
        let high = inverse * rhs;
        Ok(Self {
            coefficients: SVector::from([c0, c1, c2, high[0], high[1], high[2], high[3]]),
            duration,
            l_slack,
        })
    }

    /// `l_sw` at time `t` after touchdown ([`Self::at`]'s length, without the derivatives).
    #[inline]
    pub fn length(&self, t: f64) -> f64 {
        if t >= self.duration {
            return self.l_slack;
        }
        let tau = t.max(0.0) / self.duration;
        self.coefficients
            .iter()
            .rev()
            .fold(0.0, |p, &c| p * tau + c)
    }

    /// `l_sw`, `l̇_sw`, `l̈_sw` at time `t` after touchdown; `l_slack` at rest after `T_sw`.
    #[inline]
    pub fn at(&self, t: f64) -> LegMotion {
        if t >= self.duration {
            return LegMotion {
                length: self.l_slack,
                rate: 0.0,
                acceleration: 0.0,
            };
        }
        let tau = t.max(0.0) / self.duration;
        let c = &self.coefficients;
        let (mut p, mut dp, mut ddp) = (0.0, 0.0, 0.0);
        for i in (0..7).rev() {
            ddp = ddp * tau + dp * 2.0;
            dp = dp * tau + p;
            p = p * tau + c[i];
        }
        LegMotion {
            length: p,
            rate: dp / self.duration,
            acceleration: ddp / (self.duration * self.duration),
        }
    }
}

impl SwingLegProfile {
    /// First time in `[T_sw/2, T_sw]` at which the leg is `length` long (bisection: the
    /// profile rises there); `T_sw` if it stays shorter. This is the step duration when the
    /// swing foot lands at a leg length of `length`.
    pub fn time_to_reach(&self, length: f64) -> f64 {
        let (mut lo, mut hi) = (0.5 * self.duration, self.duration);
        if self.length(lo) >= length {
            return lo;
        }
        while hi - lo > TIME_RESOLUTION {
            let mid = 0.5 * (lo + hi);
            if self.length(mid) >= length {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boundary_conditions_hold() {
        let start = LegMotion {
            length: 0.41,
            rate: 0.3,
            acceleration: -2.0,
        };
        let p = SwingLegProfile::new(start, 0.36, 0.5, 0.3).unwrap();
        let s = p.at(0.0);
        assert!((s.length - 0.41).abs() < 1e-12);
        assert!((s.rate - 0.3).abs() < 1e-10);
        assert!((s.acceleration + 2.0).abs() < 1e-8);
        assert!((p.at(0.15).length - 0.36).abs() < 1e-12);
        let e = p.at(0.3 - 1e-12);
        assert!((e.length - 0.5).abs() < 1e-9);
        assert!(e.rate.abs() < 1e-7 && e.acceleration.abs() < 1e-4);
        // Derivatives are consistent with finite differences.
        let (t, d) = (0.1, 1e-6);
        let fd = (p.at(t + d).length - p.at(t - d).length) / (2.0 * d);
        assert!((fd - p.at(t).rate).abs() < 1e-6);
        let fd2 = (p.at(t + d).rate - p.at(t - d).rate) / (2.0 * d);
        assert!((fd2 - p.at(t).acceleration).abs() < 1e-4);
    }

    #[test]
    fn rejects_bad_duration() {
        assert!(SwingLegProfile::new(LegMotion::default(), 0.3, 0.5, 0.0).is_err());
    }
}
