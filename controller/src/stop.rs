//! Coming to a stop (our addition: the paper's robot never stops). Once the desired speed is
//! 0, the robot walks at [`StopParams::approach_speed`], and the first touchdown with a CoM
//! speed in [`StopParams::speeds`] and the capture point ξ = x + v_x/ω ([`capture_point`])
//! at least [`StopParams::capture_ahead`] ahead of the new stance foot begins the last step:
//! the CoM will pass over that foot. Its swing foot lands [`StopParams::margin`] beyond the
//! capture point: with both feet down the CoM comes to rest at ξ, the zero-moment point held
//! there, x(t) = ξ − (v₀/ω) e^{−ωt} ([`Settle`]). A point-footed robot can move its
//! CoM in double support only by letting it fall toward the zero-moment point, so a stop that
//! asked the CoM back to the feet's midpoint from above one of them could only rock it from
//! foot to foot, and it needs some speed for ξ to lie inside the feet. When the touchdown
//! finds ξ within [`StopParams::edge`] of either foot, the robot walks on and tries again.

use crate::wbc::PointReference;
use nalgebra::Vector2;

/// The linear inverted pendulum's capture point ξ = x + v_x/ω of a CoM at `x` moving at `vx`,
/// with ω = √(g/h): where a zero-moment point held there brings the CoM to rest.
pub fn capture_point(x: f64, vx: f64, omega: f64) -> f64 {
    x + vx / omega
}

/// The stop's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StopParams {
    /// The CoM speeds v_x at a touchdown, from and below, with which the desired speed 0 makes
    /// the step the last, m/s.
    pub speeds: [f64; 2],
    /// Least distance of the capture point ahead of the stance foot at the touchdown that
    /// begins the last step, m (a CoM short of it stalls above that foot).
    pub capture_ahead: f64,
    /// The speed the gait ramps to (by `GaitParams::speed_ramp` per step) while stopping, m/s.
    pub approach_speed: f64,
    /// How far beyond the capture point the last foot lands, m.
    pub margin: f64,
    /// Least distance of the capture point from either foot at the last touchdown, m.
    pub edge: f64,
    /// Time the CoM is given to come to rest before a new walk may start (then after
    /// `GaitParams::stand_time`), s.
    pub rest_time: f64,
}

impl Default for StopParams {
    fn default() -> Self {
        Self {
            speeds: [0.1, 0.4],
            capture_ahead: 0.01,
            approach_speed: 0.2,
            margin: 0.05,
            edge: 0.02,
            rest_time: 0.5,
        }
    }
}

impl StopParams {
    /// The settings for a robot `length` times as tall (dynamic similarity: distances scale
    /// with the length, speeds and times with its square root).
    pub fn scaled(&self, length: f64) -> Self {
        let time = length.sqrt();
        Self {
            speeds: self.speeds.map(|v| v * time),
            capture_ahead: self.capture_ahead * length,
            approach_speed: self.approach_speed * time,
            margin: self.margin * length,
            edge: self.edge * length,
            rest_time: self.rest_time * time,
        }
    }

    /// Checks that every value is finite and non-negative, the speeds in order and around the
    /// approach speed, the margin above the edge.
    pub fn validate(&self) -> Result<(), String> {
        let [low, high] = self.speeds;
        let values = [
            low,
            high,
            self.capture_ahead,
            self.margin,
            self.edge,
            self.rest_time,
        ];
        if values.iter().all(|v| v.is_finite() && *v >= 0.0)
            && (low..high).contains(&self.approach_speed)
            && self.margin > self.edge
        {
            Ok(())
        } else {
            Err(format!(
                "needs finite values >= 0, speeds[0] <= approach_speed < speeds[1] and \
                 margin > edge, got {self:?}"
            ))
        }
    }

    /// Whether a touchdown at CoM speed `vx`, its capture point `capture` (m) ahead of the new
    /// stance foot, begins the last step.
    pub fn begins_last_step(&self, vx: f64, capture: f64) -> bool {
        (self.speeds[0]..self.speeds[1]).contains(&vx) && capture >= self.capture_ahead
    }

    /// Where the last foot lands for a CoM at `x` moving at `vx`, with `omega` = √(g/h).
    pub fn last_foothold(&self, x: f64, vx: f64, omega: f64) -> f64 {
        capture_point(x, vx, omega) + self.margin
    }

    /// The rest at the last touchdown, if the capture point lies between the feet at `feet`
    /// (x, m) at least [`StopParams::edge`] from each.
    pub fn settle(
        &self,
        time: f64,
        com: Vector2<f64>,
        vx: f64,
        omega: f64,
        feet: [f64; 2],
    ) -> Option<Settle> {
        let settle = Settle {
            start_time: time,
            from: com,
            vx,
            omega,
        };
        let xi = settle.rest_x();
        let (back, front) = (feet[0].min(feet[1]), feet[0].max(feet[1]));
        (back + self.edge <= xi && xi <= front - self.edge).then_some(settle)
    }
}

/// The CoM coming to rest at the capture point with the zero-moment point held there:
/// x(t) = ξ − (v₀/ω) e^{−ω(t − t₀)}, the height held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settle {
    start_time: f64,
    from: Vector2<f64>,
    vx: f64,
    omega: f64,
}

impl Settle {
    /// Where the CoM comes to rest, x (m).
    pub fn rest_x(&self) -> f64 {
        capture_point(self.from.x, self.vx, self.omega)
    }

    /// The CoM reference at `time`.
    pub fn at(&self, time: f64) -> PointReference {
        let decay = (-self.omega * (time - self.start_time).max(0.0)).exp();
        let v = self.vx * decay;
        PointReference {
            position: Vector2::new(self.rest_x() - v / self.omega, self.from.y),
            velocity: Vector2::new(v, 0.0),
            acceleration: Vector2::new(-self.omega * v, 0.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_last_foot_lands_beyond_the_capture_point() {
        let p = StopParams::default();
        assert!(p.begins_last_step(0.3, 0.03) && p.begins_last_step(0.1, 0.01));
        for v in [0.4, 0.05, -0.2, f64::NAN] {
            assert!(!p.begins_last_step(v, 0.03), "{v}");
        }
        assert!(!p.begins_last_step(0.3, 0.005) && !p.begins_last_step(0.3, f64::NAN));
        assert!((p.last_foothold(1.0, 0.25, 5.0) - 1.1).abs() < 1e-15);
        assert!(p.validate().is_ok());
        for bad in [
            StopParams {
                speeds: [0.1, -0.1],
                ..p
            },
            StopParams {
                approach_speed: 0.4,
                ..p
            },
            StopParams { margin: 0.01, ..p },
            StopParams {
                rest_time: f64::NAN,
                ..p
            },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
    }

    #[test]
    fn the_com_comes_to_rest_at_the_capture_point_if_it_lies_between_the_feet() {
        let p = StopParams::default();
        let com = Vector2::new(1.0, 0.4);
        // ξ = 1.05: between feet at 0.96 and 1.10, 0.05 from the front one.
        let settle = p.settle(2.0, com, 0.25, 5.0, [1.1, 0.96]).unwrap();
        assert_eq!(settle.at(2.0).position, com);
        assert_eq!(settle.at(2.0).velocity.x, 0.25);
        let late = settle.at(5.0);
        assert!((late.position.x - 1.05).abs() < 1e-5 && late.velocity.x.abs() < 1e-5);
        assert_eq!(late.position.y, 0.4);
        // The pendulum's: a = ω² (x − ξ), and the velocity is the position's rate.
        let h = 1e-6;
        for t in [2.05, 2.3] {
            let r = settle.at(t);
            assert!((r.acceleration.x - 25.0 * (r.position.x - 1.05)).abs() < 1e-12);
            let rate = (settle.at(t + h).position.x - settle.at(t - h).position.x) / (2.0 * h);
            assert!((rate - r.velocity.x).abs() < 1e-8, "{t}");
        }
        // ξ too near a foot or beyond it: no stop.
        assert!(p.settle(2.0, com, 0.25, 5.0, [1.06, 0.96]).is_none());
        assert!(p.settle(2.0, com, 0.1, 5.0, [1.1, 1.01]).is_none());
        assert!(p.settle(2.0, com, f64::NAN, 5.0, [1.1, 0.96]).is_none());
    }
}
