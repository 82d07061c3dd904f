//! Classical fourth-order Runge–Kutta integration of the stance dynamics (Eqs. 1–3) at the
//! control period, with the forward sensitivity `S = ∂s/∂u` propagated through the same RK4
//! stages (the exact derivative of the discrete map, used for the Jacobian of Eq. 7).
//!
//! Steps are given as `(t, h, tm)`: start time since touchdown, length, midstance time. A step
//! that straddles midstance is split there, so RK4 never integrates across the jump of
//! `(k, b)`.

use nalgebra::{Matrix4, Matrix4x2, SMatrix};

use super::stance::{self, SpringParams, StanceHalf, StanceState};
use crate::params::SlipParams;

/// Sensitivity of the stance state to `u`: rows `[x, y, v_x, v_y]`, columns `u`.
pub type Sensitivity = Matrix4<f64>;

/// Time tolerance (s) for deciding on which side of midstance a step lies.
const TIME_EPS: f64 = 1e-9;

/// Which half of the stance the interval `[t, t + h)` lies in, or `None` if it straddles
/// midstance `tm`.
pub fn half_of_interval(tm: f64, t: f64, h: f64) -> Option<StanceHalf> {
    if t + TIME_EPS >= tm {
        Some(StanceHalf::Second)
    } else if t + h <= tm + TIME_EPS {
        Some(StanceHalf::First)
    } else {
        None
    }
}

/// Apply `sub(state, half, h)` over `[t, t + h]`, split at midstance if needed.
fn split_at_midstance<T>(
    tm: f64,
    t: f64,
    h: f64,
    state: T,
    mut sub: impl FnMut(T, StanceHalf, f64) -> T,
) -> T {
    match half_of_interval(tm, t, h) {
        Some(half) => sub(state, half, h),
        None => {
            let h1 = tm - t;
            let mid = sub(state, StanceHalf::First, h1);
            sub(mid, StanceHalf::Second, h - h1)
        }
    }
}

/// One RK4 step of length `h` from time `t` (since touchdown), midstance at `tm`.
pub fn step(
    params: &SlipParams,
    s: &StanceState,
    u: &SpringParams,
    (t, h, tm): (f64, f64, f64),
) -> StanceState {
    split_at_midstance(tm, t, h, *s, |s, half, h| {
        let (k, b) = half.spring(u);
        let f = |s: &StanceState| stance::derivative(params, s, k, b);
        let k1 = f(&s);
        let k2 = f(&(s + k1 * (0.5 * h)));
        let k3 = f(&(s + k2 * (0.5 * h)));
        let k4 = f(&(s + k3 * h));
        s + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0)
    })
}

/// `(ṡ, Ṡ)` for a sensitivity to `C` parameters, `Ṡ = ∂f/∂s · S + ∂f/∂(k, b)` with
/// `(k, b)` the parameters in columns `(ik, ib)` of `S`.
#[inline(always)]
fn tangent_columns<const C: usize>(
    params: &SlipParams,
    s: &StanceState,
    sens: &SMatrix<f64, 4, C>,
    (k, b): (f64, f64),
    (ik, ib): (usize, usize),
) -> (StanceState, SMatrix<f64, 4, C>) {
    let lin = stance::linearize(params, s, k, b);
    let top = sens.fixed_rows::<2>(0);
    let bottom = sens.fixed_rows::<2>(2);
    let mut accel: SMatrix<f64, 2, C> = lin.da_dp * top + lin.da_dv * bottom;
    for r in 0..2 {
        accel[(r, ik)] += lin.da_dk[r];
        accel[(r, ib)] += lin.da_db[r];
    }
    let mut d = SMatrix::<f64, 4, C>::zeros();
    d.fixed_rows_mut::<2>(0).copy_from(&bottom);
    d.fixed_rows_mut::<2>(2).copy_from(&accel);
    (lin.derivative, d)
}

/// One RK4 step of `(s, S)` for `C` parameters.
#[inline(always)]
fn rk4_columns<const C: usize>(
    params: &SlipParams,
    s: &StanceState,
    m: &SMatrix<f64, 4, C>,
    spring: (f64, f64),
    columns: (usize, usize),
    h: f64,
) -> (StanceState, SMatrix<f64, 4, C>) {
    let f =
        |s: &StanceState, m: &SMatrix<f64, 4, C>| tangent_columns(params, s, m, spring, columns);
    let (k1, m1) = f(s, m);
    let (k2, m2) = f(&(s + k1 * (0.5 * h)), &(m + m1 * (0.5 * h)));
    let (k3, m3) = f(&(s + k2 * (0.5 * h)), &(m + m2 * (0.5 * h)));
    let (k4, m4) = f(&(s + k3 * h), &(m + m3 * h));
    (
        s + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0),
        m + (m1 + (m2 + m3) * 2.0 + m4) * (h / 6.0),
    )
}

/// `(ṡ, Ṡ)` at `(s, S)` for the spring of `half`: `Ṡ = ∂f/∂s · S + ∂f/∂u`.
pub fn tangent(
    params: &SlipParams,
    s: &StanceState,
    sens: &Sensitivity,
    u: &SpringParams,
    half: StanceHalf,
) -> (StanceState, Sensitivity) {
    tangent_columns(params, s, sens, half.spring(u), half.indices())
}

/// One RK4 step of `(s, S)`; its nominal part equals [`step`] bit for bit. Before midstance
/// the `(ks2, b2)` columns of `S` are still zero (nothing has acted through them since
/// touchdown) and stay so: only the `(ks1, b1)` columns are propagated then (all four if those
/// columns are not zero).
pub fn step_with_sensitivity(
    params: &SlipParams,
    s: &StanceState,
    sens: &Sensitivity,
    u: &SpringParams,
    (t, h, tm): (f64, f64, f64),
) -> (StanceState, Sensitivity) {
    split_at_midstance(tm, t, h, (*s, *sens), |(s, m), half, h| {
        let spring = half.spring(u);
        let second_zero = m
            .column(1)
            .iter()
            .chain(m.column(3).iter())
            .all(|&v| v == 0.0);
        if half == StanceHalf::First && second_zero {
            let first = Matrix4x2::from_columns(&[m.column(0), m.column(2)]);
            let (s1, first1) = rk4_columns(params, &s, &first, spring, (0, 1), h);
            let mut m1 = Sensitivity::zeros();
            m1.set_column(0, &first1.column(0));
            m1.set_column(2, &first1.column(1));
            (s1, m1)
        } else {
            rk4_columns(params, &s, &m, spring, half.indices(), h)
        }
    })
}
