//! Stance dynamics of the SLIP, Eqs. 1–3, with the midstance switch of the spring parameters.
//!
//! The world frame is fixed to the stance foot (§2.1). The stance state is
//! `s = [x, y, v_x, v_y]`: the CoM position relative to the stance foot and its velocity.
//! `u = [ks1, ks2, b1, b2]`: `(ks1, b1)` act before midstance, `(ks2, b2)` from midstance on
//! (midstance: half the estimated support time, see `return_map::begin_step`). The slack length
//! is constant, so `l̇_slack = 0` in Eq. 2.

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

/// Stance leg length `l_st`, Eq. 1 (`√(x² + y²)`; `hypot`'s overflow guard is not needed at
/// leg scale and costs several times a square root in the 500 Hz loop).
pub fn leg_length(s: &StanceState) -> f64 {
    (s[0] * s[0] + s[1] * s[1]).sqrt()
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

/// The leg at `s` under spring `(k, b)`: `l`, `1/l`, `l̇` and the spring force of Eq. 2.
#[derive(Debug, Clone, Copy)]
struct Leg {
    length: f64,
    inv_length: f64,
    rate: f64,
    force: f64,
}

impl Leg {
    #[inline(always)]
    fn at(params: &SlipParams, s: &StanceState, k: f64, b: f64) -> Self {
        let sq = s[0] * s[0] + s[1] * s[1];
        let length = sq.sqrt();
        let inv_sq = 1.0 / sq;
        let inv_length = length * inv_sq;
        let rate = (s[0] * s[2] + s[1] * s[3]) * inv_length;
        Self {
            length,
            inv_length,
            rate,
            force: k * (params.l_slack - length) - b * rate,
        }
    }
}

/// CoM acceleration, Eqs. 2–3, for spring stiffness `k` and damping `b`:
/// `a = p·f − g·e_y` with `f = (k (l_slack − l) − b l̇) / (m l)
/// = (k l_slack/m)/l − (k/m + (b/m)(p·v)/l²)`. Written so, the square root and the division
/// `1/l²` run side by side and only two operations follow them: this is the latency-bound
/// inner loop of the return map.
#[inline]
pub fn acceleration(params: &SlipParams, s: &StanceState, k: f64, b: f64) -> Vector2<f64> {
    let sq = s[0] * s[0] + s[1] * s[1];
    let inv_sq = 1.0 / sq;
    let inv_length = sq.sqrt() * inv_sq;
    let inv_m = 1.0 / params.mass;
    let (stiff, damp) = (k * inv_m, b * inv_m);
    let rest = stiff + damp * (s[0] * s[2] + s[1] * s[3]) * inv_sq;
    let f = (stiff * params.l_slack) * inv_length - rest;
    Vector2::new(s[0] * f, s[1] * f - params.gravity)
}

/// `ṡ = [v, a]`.
#[inline]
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

/// Linearize Eqs. 1–3 at `s` for spring `(k, b)`; `derivative` equals [`derivative`] bit for
/// bit.
#[inline]
pub fn linearize(params: &SlipParams, s: &StanceState, k: f64, b: f64) -> Linearization {
    let leg = Leg::at(params, s, k, b);
    let a = acceleration(params, s, k, b);
    let inv_m = 1.0 / params.mass;
    let (il, rate, force) = (leg.inv_length, leg.rate, leg.force);
    let (nx, ny) = (s[0] * il, s[1] * il);
    let (vx, vy) = (s[2], s[3]);
    // ∂l̇/∂p = (v − l̇ n) / l, ∂force/∂p = −k n − b ∂l̇/∂p, ∂n/∂p = (I − n nᵀ) / l.
    let fx = -k * nx - b * (vx - rate * nx) * il;
    let fy = -k * ny - b * (vy - rate * ny) * il;
    let fl = force * il;
    let (nxx, nxy, nyy) = (nx * nx, nx * ny, ny * ny);
    let da_dp = Matrix2::new(
        (nx * fx + (1.0 - nxx) * fl) * inv_m,
        (nx * fy - nxy * fl) * inv_m,
        (ny * fx - nxy * fl) * inv_m,
        (ny * fy + (1.0 - nyy) * fl) * inv_m,
    );
    let bm = -b * inv_m;
    let da_dv = Matrix2::new(nxx * bm, nxy * bm, nxy * bm, nyy * bm);
    let dk = (params.l_slack - leg.length) * inv_m;
    let db = -rate * inv_m;
    Linearization {
        derivative: Vector4::new(vx, vy, a[0], a[1]),
        da_dp,
        da_dv,
        da_dk: Vector2::new(nx * dk, ny * dk),
        da_db: Vector2::new(nx * db, ny * db),
    }
}
