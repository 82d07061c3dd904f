//! Stance dynamics of the SLIP, Eqs. 1–3, with the midstance switch of the spring parameters.
//!
//! The world frame is fixed to the stance foot (§2.1). The stance state is
//! `s = [x, y, v_x, v_y]`: the CoM position relative to the stance foot and its velocity.
//! `u = [ks1, ks2, b1, b2]`: `(ks1, b1)` act before midstance, `(ks2, b2)` from midstance on
//! ([`SlipParams::midstance`]). The slack length is constant, so `l̇_slack = 0` in Eq. 2.

use nalgebra::{Matrix2, Vector2, Vector4};

use crate::params::SlipParams;

/// Stance state `[x, y, v_x, v_y]` (m, m/s) relative to the stance foot.
pub type StanceState = Vector4<f64>;
/// Spring parameters `u = [ks1, ks2, b1, b2]` (N/m, N/m, N·s/m, N·s/m), Eq. 4.
pub type SpringParams = Vector4<f64>;

/// Which half of the stance a spring parameter acts in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StanceHalf {
    /// Touchdown to midstance: `(ks1, b1)`.
    First,
    /// Midstance to the next touchdown: `(ks2, b2)`.
    Second,
}

impl StanceHalf {
    /// Indices of `(k, b)` in `u`.
    pub fn indices(self) -> (usize, usize) {
        match self {
            Self::First => (0, 2),
            Self::Second => (1, 3),
        }
    }

    /// `(k, b)` of this half.
    pub fn spring(self, u: &SpringParams) -> (f64, f64) {
        let (ik, ib) = self.indices();
        (u[ik], u[ib])
    }
}

/// Stance leg length `l_st`, Eq. 1.
pub fn leg_length(s: &StanceState) -> f64 {
    s[0].hypot(s[1])
}

/// Stance leg length rate `l̇_st`.
pub fn leg_rate(s: &StanceState) -> f64 {
    (s[0] * s[2] + s[1] * s[3]) / leg_length(s)
}

/// Stance leg length acceleration `l̈_st = (|v|² + p·a − l̇²) / l`.
pub fn leg_acceleration(s: &StanceState, acceleration: &Vector2<f64>) -> f64 {
    let l = leg_length(s);
    let rate = leg_rate(s);
    (s[2] * s[2] + s[3] * s[3] + s[0] * acceleration[0] + s[1] * acceleration[1] - rate * rate) / l
}

/// CoM acceleration, Eqs. 2–3, for spring stiffness `k` and damping `b`.
pub fn acceleration(params: &SlipParams, s: &StanceState, k: f64, b: f64) -> Vector2<f64> {
    let l = leg_length(s);
    let force = k * (params.l_slack - l) - b * leg_rate(s);
    Vector2::new(s[0], s[1]) * (force / (params.mass * l)) - Vector2::new(0.0, params.gravity)
}

/// `ṡ = [v, a]`.
pub fn derivative(params: &SlipParams, s: &StanceState, k: f64, b: f64) -> StanceState {
    let a = acceleration(params, s, k, b);
    Vector4::new(s[2], s[3], a[0], a[1])
}

/// `ṡ` and its derivatives: `∂a/∂p`, `∂a/∂v`, `∂a/∂k`, `∂a/∂b` (`ṗ = v` needs none).
#[derive(Debug, Clone, Copy)]
pub struct Linearization {
    pub derivative: StanceState,
    pub da_dp: Matrix2<f64>,
    pub da_dv: Matrix2<f64>,
    pub da_dk: Vector2<f64>,
    pub da_db: Vector2<f64>,
}

/// Linearize Eqs. 1–3 at `s` for spring `(k, b)`.
pub fn linearize(params: &SlipParams, s: &StanceState, k: f64, b: f64) -> Linearization {
    let p = Vector2::new(s[0], s[1]);
    let v = Vector2::new(s[2], s[3]);
    let l = p.norm();
    let n = p / l;
    let rate = n.dot(&v);
    let force = k * (params.l_slack - l) - b * rate;
    let inv_m = 1.0 / params.mass;
    // ∂l̇/∂p = (v − l̇ n) / l, ∂force/∂p = −k n − b ∂l̇/∂p, ∂n/∂p = (I − n nᵀ) / l.
    let dforce_dp = -k * n - b * (v - rate * n) / l;
    let nnt = n * n.transpose();
    let da_dp = (n * dforce_dp.transpose() + (Matrix2::identity() - nnt) * (force / l)) * inv_m;
    let da_dv = nnt * (-b * inv_m);
    let a = n * (force * inv_m) - Vector2::new(0.0, params.gravity);
    Linearization {
        derivative: Vector4::new(v[0], v[1], a[0], a[1]),
        da_dp,
        da_dv,
        da_dk: n * ((params.l_slack - l) * inv_m),
        da_db: n * (-rate * inv_m),
    }
}
