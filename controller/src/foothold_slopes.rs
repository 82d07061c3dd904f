//! The ground slopes under the stance foot, estimated from the footholds (our addition for
//! §4.1's unknown terrain): the friction cones of the whole-body controller (Eq. 15) keep to
//! them. The terrain is unknown; the footholds are what the robot has felt of it.

use nalgebra::Vector2;

/// Slope estimates from the last three footholds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootholdSlopes {
    /// Largest slope the estimates take, rad ([`crate::gait::GaitParams::max_slope`]).
    max_slope: f64,
    /// A foothold more than this below the last one (m) stands on the steepest down-slope
    /// ([`crate::gait::GaitParams::drop_for_max_slope`]).
    drop_for_max_slope: f64,
    /// The stance foot before the last one (world), for the terrain's curvature.
    older: Option<Vector2<f64>>,
}

impl FootholdSlopes {
    /// Estimates clamped to ±`max_slope` (rad), a drop of more than `drop_for_max_slope` (m)
    /// counting as the steepest down-slope; no foothold felt yet.
    pub fn new(max_slope: f64, drop_for_max_slope: f64) -> Self {
        Self {
            max_slope,
            drop_for_max_slope,
            older: None,
        }
    }

    /// The ground slope under a step from `old` to `foot` (world positions), clamped to the
    /// maximum, and that maximum down-slope after a drop. The slope is along +x whichever way
    /// the step went (a step back onto lower ground rises ahead).
    pub fn line(&self, foot: Vector2<f64>, old: Vector2<f64>) -> f64 {
        let max = self.max_slope;
        let (dx, dy) = (foot.x - old.x, foot.y - old.y);
        if dy < -self.drop_for_max_slope {
            return -max * dx.signum();
        }
        (dy * dx.signum()).atan2(dx.abs()).clamp(-max, max)
    }

    /// The ground slopes under a step from `old` to `foot`: [`FootholdSlopes::line`], and the
    /// slope at `foot` of the parabola through the stance foot before `old`, `old` and `foot`
    /// (clamped alike), lowest first. On curved ground (the course's undulations rise and fall
    /// 24° within 0.43 m, six steps) the line's slope lags the one under the new foot by half
    /// a step; the friction cones keep to both. After a drop, without a third foothold, or
    /// unless both steps went the same way by more than 1 cm in x, both are the line's (a
    /// parabola through a step back amplifies the mm the foothold heights are off by). `old`
    /// becomes the third foothold of the next step's estimate.
    pub fn step(&mut self, foot: Vector2<f64>, old: Vector2<f64>) -> [f64; 2] {
        let line = self.line(foot, old);
        // The two steps go the same way, each more than 1 cm.
        let spaced = |p: &Vector2<f64>| {
            let (behind, ahead) = (old.x - p.x, foot.x - old.x);
            behind * ahead > 0.0 && behind.abs() > 0.01 && ahead.abs() > 0.01
        };
        let drop = foot.y - old.y < -self.drop_for_max_slope;
        let Some(p) = self.older.replace(old).filter(|p| spaced(p) && !drop) else {
            return [line; 2];
        };
        let ahead = (foot.y - old.y) / (foot.x - old.x);
        let behind = (old.y - p.y) / (old.x - p.x);
        let curvature = (ahead - behind) / (foot.x - p.x);
        let max = self.max_slope;
        let curved = (ahead + curvature * (foot.x - old.x))
            .atan()
            .clamp(-max, max);
        [line.min(curved), line.max(curved)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn slopes() -> FootholdSlopes {
        FootholdSlopes::new(21f64.to_radians(), 0.01)
    }

    #[test]
    fn the_slope_is_the_foothold_line_clamped_to_max_slope() {
        let s = slopes();
        let p = |x: f64, z: f64| Vector2::new(x, z);
        assert_eq!(s.line(p(0.1, 0.0), p(0.0, 0.0)), 0.0);
        // Up a 4° ramp; a 5 cm stair over a 7 cm step (35°) reads as the 21° maximum.
        let ramp = s.line(p(0.1, 0.1 * 4f64.to_radians().tan()), p(0.0, 0.0));
        assert!((ramp - 4f64.to_radians()).abs() < 1e-12);
        assert_eq!(s.line(p(0.07, 0.05), p(0.0, 0.0)), 21f64.to_radians());
        // Down: 5 mm lower is its own slope, more than 1 cm lower the steepest.
        let gentle = s.line(p(0.1, -0.005), p(0.0, 0.0));
        assert!((gentle + 0.05f64.atan()).abs() < 1e-12);
        assert_eq!(s.line(p(0.1, -0.011), p(0.0, 0.0)), -21f64.to_radians());
        // A step back: 5 mm higher behind is ground falling ahead; a drop behind rises ahead.
        let back = s.line(p(-0.1, 0.005), p(0.0, 0.0));
        assert!((back + 0.05f64.atan()).abs() < 1e-12, "{back}");
        assert_eq!(s.line(p(-0.1, -0.011), p(0.0, 0.0)), 21f64.to_radians());
    }

    #[test]
    fn the_slopes_add_the_parabola_through_the_last_three_footholds() {
        let mut s = slopes();
        // On z = x²/2 the slope at x is x.
        let p = |x: f64| Vector2::new(x, 0.5 * x * x);
        let first = s.step(p(0.07), p(0.0));
        assert_eq!(first, [s.line(p(0.07), p(0.0)); 2]);
        // The line from 0.07 to 0.14 rises 0.105, the parabola at 0.14 rises 0.14.
        let [low, high] = s.step(p(0.14), p(0.07));
        assert!((low - 0.105f64.atan()).abs() < 1e-12, "{low}");
        assert!((high - 0.14f64.atan()).abs() < 1e-12, "{high}");
        // Over a crest the parabola falls faster than the line; lowest first.
        let q = |x: f64| Vector2::new(x, -0.5 * x * x);
        let mut down = slopes();
        down.step(q(0.07), q(0.0));
        let [low, high] = down.step(q(0.14), q(0.07));
        assert!((low + 0.14f64.atan()).abs() < 1e-12 && (high + 0.105f64.atan()).abs() < 1e-12);
        // A step in place, a step back and a drop leave the line's.
        assert_eq!(s.step(p(0.145), p(0.14)), [s.line(p(0.145), p(0.14)); 2]);
        s.step(p(0.2), p(0.145));
        assert_eq!(s.step(p(0.1), p(0.2)), [s.line(p(0.1), p(0.2)); 2]);
        s.step(p(0.2), p(0.1));
        let drop = Vector2::new(0.3, p(0.2).y - 0.02);
        assert_eq!(s.step(drop, p(0.2)), [-21f64.to_radians(); 2]);
    }
}
