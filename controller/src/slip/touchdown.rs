//! The virtual foot placement and touchdown event, Eq. 6.
//!
//! The swing foot is placed `ζ_x` (Eq. 5) ahead of the CoM with the swing-leg length
//! `l_sw(t)`, so its height above the stance foot is `y − √(l_sw² − ζ_x²)`. The virtual foot
//! placement assumes the next foot lands at the stance foot's height: the step ends when that
//! height reaches zero (`y_sw = y_st`). The event is looked for from midstance on (before it
//! the swing leg is still lifting; a crossing before midstance is ignored); between two ticks the crossing is located on the cubic
//! Hermite interpolant of the state (values and derivatives at both ticks), which is C¹ across
//! ticks, so the touchdown state is differentiable in `u`.

use nalgebra::Vector4;

use super::foot_placement::FootPlacement;
use super::stance::{self, StanceState};
use super::swing_leg::{LegMotion, SwingLegProfile};
use crate::params::SlipParams;

/// Smallest value of `l_sw² − ζ_x²` (m²) used under the square root.
const MIN_REACH_SQ: f64 = 1e-12;

/// State and derivative at one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    pub t: f64,
    pub s: StanceState,
    pub ds: StanceState,
}

/// Cubic Hermite basis on `[0, 1]` and its `θ` derivative: `(h00, h10, h01, h11)`.
pub fn hermite(theta: f64) -> ([f64; 4], [f64; 4]) {
    let (t2, t3) = (theta * theta, theta * theta * theta);
    (
        [
            2.0 * t3 - 3.0 * t2 + 1.0,
            t3 - 2.0 * t2 + theta,
            -2.0 * t3 + 3.0 * t2,
            t3 - t2,
        ],
        [
            6.0 * t2 - 6.0 * theta,
            3.0 * t2 - 4.0 * theta + 1.0,
            -6.0 * t2 + 6.0 * theta,
            3.0 * t2 - 2.0 * theta,
        ],
    )
}

/// The touchdown crossing inside one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// Fraction of the tick, `0 < θ ≤ 1`.
    pub theta: f64,
    pub t: f64,
    /// Interpolated state at the crossing.
    pub s: StanceState,
    /// `ds/dθ` of the interpolant.
    pub ds_dtheta: StanceState,
}

/// The swing-foot height function of one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TouchdownEvent {
    pub swing: SwingLegProfile,
    pub foot: FootPlacement,
    /// Midstance of this step (s after touchdown), see [`super::return_map::begin_step`].
    pub midstance: f64,
}

impl TouchdownEvent {
    /// Swing foot height above the virtual foot placement (m); touchdown at zero.
    pub fn height(&self, s: &StanceState, t: f64) -> f64 {
        let l = self.swing.length(t);
        let z = self.foot.zeta(s, t);
        s[1] - (l * l - z * z).max(MIN_REACH_SQ).sqrt()
    }

    /// `∂height/∂s` and `∂height/∂t` (at fixed `s`).
    pub fn gradient(&self, s: &StanceState, t: f64) -> (Vector4<f64>, f64) {
        let leg = self.swing.at(t);
        let z = self.foot.zeta(s, t);
        let q = (leg.length * leg.length - z * z).max(MIN_REACH_SQ).sqrt();
        let (dz_ds, dz_dt) = self.foot.zeta_gradient();
        let mut g = dz_ds * (z / q);
        g[1] += 1.0;
        (g, -(leg.length * leg.rate - z * dz_dt) / q)
    }

    /// Whether touchdown lies in the tick `(t_a, t_b]` whose ends have swing-foot heights
    /// `e_a`, `e_b`: armed from midstance, foot above and then at or below the virtual ground.
    pub fn crosses(&self, t_a: f64, e_a: f64, e_b: f64) -> bool {
        self.armed(t_a) && e_a > 0.0 && e_b <= 0.0
    }

    /// Whether a crossing in a tick starting at `t` counts: from midstance on.
    pub fn armed(&self, t: f64) -> bool {
        t + 1e-9 >= self.midstance
    }

    /// Locate the crossing between `a` and `b` (requires [`Self::crosses`]) on the Hermite
    /// interpolant: safeguarded Newton iteration on `θ`.
    pub fn locate(&self, a: &Node, b: &Node) -> Crossing {
        let h = b.t - a.t;
        let eval = |theta: f64| {
            let (w, dw) = hermite(theta);
            let s = a.s * w[0] + a.ds * (w[1] * h) + b.s * w[2] + b.ds * (w[3] * h);
            let ds = a.s * dw[0] + a.ds * (dw[1] * h) + b.s * dw[2] + b.ds * (dw[3] * h);
            let t = a.t + theta * h;
            let (g, gt) = self.gradient(&s, t);
            (self.height(&s, t), g.dot(&ds) + gt * h, s, ds)
        };
        let (e0, e1) = (self.height(&a.s, a.t), self.height(&b.s, b.t));
        let (mut lo, mut hi) = (0.0, 1.0);
        let mut theta = (e0 / (e0 - e1)).clamp(0.0, 1.0);
        for _ in 0..50 {
            let (e, de, _, _) = eval(theta);
            if e > 0.0 {
                lo = theta;
            } else {
                hi = theta;
            }
            let newton = theta - e / de;
            let next = if de < 0.0 && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            let done = (next - theta).abs() < 1e-14;
            theta = next;
            if done {
                break;
            }
        }
        let (_, _, s, ds_dtheta) = eval(theta);
        Crossing {
            theta,
            t: a.t + theta * h,
            s,
            ds_dtheta,
        }
    }
}

/// Length, rate and acceleration of the stance leg at `s` under spring `(k, b)`: the next
/// step's swing leg starts from it.
pub fn stance_leg_motion(params: &SlipParams, s: &StanceState, k: f64, b: f64) -> LegMotion {
    let a = stance::acceleration(params, s, k, b);
    LegMotion {
        length: stance::leg_length(s),
        rate: stance::leg_rate(s),
        acceleration: stance::leg_acceleration(s, &a),
    }
}
