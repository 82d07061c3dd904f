//! Foot placement by CoM velocity feedback, Eq. 5, evaluated every control period.
//!
//! `ζ_x = K_vx·V_x + K_px·(V_x − V_x^{n+1}) + K_Ix·(∫V_x dt − ∫V_x^{n+1} dt)`: the horizontal
//! distance from the CoM forward to the swing foot at touchdown. The integral term is the CoM
//! position error against the desired position, accumulated since the start of the walk; within
//! a step it is `I(t) = I₀ + (x(t) − x(0)) − V_x^{n+1}·t` with `I₀` its value at touchdown, so
//! it needs no extra state.

use nalgebra::Vector4;

use super::stance::StanceState;
use crate::params::FootPlacementGains;

/// Eq. 5 during one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootPlacement {
    pub gains: FootPlacementGains,
    /// Desired velocity `V_x^{n+1}` (the next touchdown's, m/s).
    pub desired_vx: f64,
    /// Position error `I₀ = ∫V_x dt − ∫V_x^d dt` at this step's touchdown (m).
    pub position_error: f64,
    /// CoM `x` relative to the stance foot at touchdown (m).
    pub x_touchdown: f64,
}

impl FootPlacement {
    /// Position error `I(t)` at time `t` after touchdown.
    pub fn position_error(&self, s: &StanceState, t: f64) -> f64 {
        self.position_error + (s[0] - self.x_touchdown) - self.desired_vx * t
    }

    /// `ζ_x` (m), Eq. 5.
    pub fn zeta(&self, s: &StanceState, t: f64) -> f64 {
        let g = &self.gains;
        g.k_v * s[2] + g.k_p * (s[2] - self.desired_vx) + g.k_i * self.position_error(s, t)
    }

    /// `∂ζ_x/∂s` and `∂ζ_x/∂t` (at fixed `s`).
    pub fn zeta_gradient(&self) -> (Vector4<f64>, f64) {
        let g = &self.gains;
        (
            Vector4::new(g.k_i, 0.0, g.k_v + g.k_p, 0.0),
            -g.k_i * self.desired_vx,
        )
    }
}
