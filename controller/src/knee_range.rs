//! The knees' range (not in the paper). Where a point foot is tells a flexed knee from a
//! hyperextended one only by the knee's angle, and the whole-body controller's tasks are in
//! Cartesian space: a leg reaching for lower ground straightens, and with nothing to stop it
//! the knee goes on through straight and bends backward. On the course in MuJoCo (whose
//! `models/biped.xml` had no joint stops then) that happened in 254 of the 256 noise seeds'
//! runs, at the stairs down (median 3.3 s), and the robot walked the rest of the course on a
//! knee bent 40–90° backward, which the robot's knee cannot do (the models now stop the knees
//! at 0 and 2.8 rad, outside this range). The whole-body controller keeps
//! each knee within [`KneeRange::min`, `KneeRange::max`] with one inequality per side on its
//! acceleration: `q + q̇ T + ½ q̈ T² ≤ max` and `≥ min` over the horizon T.

/// The knee range the whole-body controller keeps to (our choice; the paper gives none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KneeRange {
    /// Least knee flexion, rad: a little short of straight, where the knee would flip.
    pub min: f64,
    /// Most knee flexion, rad (the shank about 30° short of the thigh).
    pub max: f64,
    /// Horizon T of the bound, s.
    pub horizon: f64,
    /// The horizon in a recovery step (`crate::recovery_step`), s: a pushed robot's swing
    /// leg must stretch fast, and braking its knee from 0.05 s out made pushes fall (of the
    /// 12 cases of `margins` at ±3 / ±4 N·s, 1 / 4 fell, against none).
    pub quick_horizon: f64,
}

impl Default for KneeRange {
    fn default() -> Self {
        Self {
            min: 0.1,
            max: 2.6,
            horizon: 0.05,
            quick_horizon: 0.02,
        }
    }
}

impl KneeRange {
    /// The knee acceleration's bounds `[lower, upper]`, rad/s², at angle `q` and rate `qd`:
    /// the accelerations under which the knee stays within the range over the horizon (the
    /// quick one with `quick`).
    pub fn accel_bounds(&self, q: f64, qd: f64, quick: bool) -> [f64; 2] {
        let t = if quick {
            self.quick_horizon
        } else {
            self.horizon
        };
        let coast = q + qd * t;
        let k = 2.0 / (t * t);
        [k * (self.min - coast), k * (self.max - coast)]
    }

    /// Checks that the range is finite and not empty and the horizon positive.
    pub fn validate(&self) -> Result<(), String> {
        let positive = |t: f64| t > 0.0 && t.is_finite();
        let ok = self.min.is_finite()
            && self.max.is_finite()
            && self.min < self.max
            && positive(self.horizon)
            && positive(self.quick_horizon);
        if ok {
            Ok(())
        } else {
            Err(format!(
                "needs finite min < max and finite horizons > 0, got {self:?}"
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_knee_at_the_bound_of_its_acceleration_reaches_the_range_at_the_horizon() {
        let r = KneeRange::default();
        let (q, qd) = (0.3, -6.0);
        for (quick, t) in [(false, r.horizon), (true, r.quick_horizon)] {
            let [lower, upper] = r.accel_bounds(q, qd, quick);
            let at = |a: f64| q + qd * t + 0.5 * a * t * t;
            assert!((at(lower) - r.min).abs() < 1e-12);
            assert!((at(upper) - r.max).abs() < 1e-12);
        }
        // Straightening at 6 rad/s 0.2 rad from the bound: braking from 0.05 s out, not yet
        // from 0.02 s.
        assert!(r.accel_bounds(q, qd, false)[0] > 0.0);
        assert!(r.accel_bounds(q, qd, true)[0] < 0.0);
        // Far inside the range and at rest, both bounds leave any walking acceleration.
        let [lower, upper] = r.accel_bounds(0.8, 0.0, false);
        assert!(lower < -500.0 && upper > 1000.0);
    }

    #[test]
    fn an_empty_range_or_a_bad_horizon_is_refused() {
        let r = KneeRange::default();
        for bad in [
            KneeRange {
                min: 1.0,
                max: 0.5,
                ..r
            },
            KneeRange { horizon: 0.0, ..r },
            KneeRange {
                quick_horizon: f64::INFINITY,
                ..r
            },
            KneeRange { max: f64::NAN, ..r },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
        assert!(r.validate().is_ok());
    }
}
