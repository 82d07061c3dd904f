//! The touchdown return map `X^{n+1} = f(X^n, u)`, Eq. 4, with its Jacobian.
//!
//! `X = [v_x, v_y, h]`: CoM velocity and height above the stance foot at touchdown. `X` alone
//! does not fix the step; [`StepContext`] carries the rest: where the CoM is horizontally
//! relative to the new foot, the new swing leg's (previous stance leg's) motion, and Eq. 5's
//! integral term. One step: stance dynamics (Eqs. 1–3, RK4 at the control period), the swing
//! leg (sixth-order profile), foot placement every tick (Eq. 5), touchdown at the virtual foot
//! placement (Eq. 6). The map also returns the next step's context and the longest stance leg
//! (the constraint of Eq. 7).

use nalgebra::{Matrix3x4, RowVector4, Vector3, Vector4};

use super::foot_placement::FootPlacement;
use super::rk4::{self, Sensitivity};
use super::stance::{self, SpringParams, StanceHalf, StanceState};
use super::swing_leg::{LegMotion, SwingLegError, SwingLegProfile};
use super::touchdown::{Crossing, Node, TouchdownEvent, hermite, stance_leg_motion};
use crate::params::SlipParams;

/// Touchdown state `X = [v_x, v_y, h]` (m/s, m/s, m).
pub type TouchdownState = Vector3<f64>;

/// What the return map needs besides `X^n` and `u`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepContext {
    /// CoM `x` relative to the new stance foot at touchdown (m): `−ζ_x` of the foot placement.
    pub x_offset: f64,
    /// The new swing leg (the previous stance leg) at touchdown: start of its length profile.
    pub swing_leg: LegMotion,
    /// Eq. 5's integral term `∫V_x dt − ∫V_x^d dt` at touchdown (m).
    pub position_error: f64,
}

impl StepContext {
    /// Context of a walk that starts at touchdown with `X`: foot placed by Eq. 5 with zero
    /// errors (`ζ_x = K_vx·v_x`), previous leg symmetric to the new one and at rest.
    pub fn start(params: &SlipParams, x: &TouchdownState) -> Self {
        let zeta = params.foot.k_v * x[0];
        Self {
            x_offset: -zeta,
            swing_leg: LegMotion {
                length: zeta.hypot(x[2]),
                rate: 0.0,
                acceleration: 0.0,
            },
            position_error: 0.0,
        }
    }
}

/// One predicted step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepPrediction {
    /// `X^{n+1}`.
    pub touchdown: TouchdownState,
    /// Touchdown time after this step's touchdown (s).
    pub duration: f64,
    /// CoM `x` relative to the stance foot at touchdown (m).
    pub com_x: f64,
    /// Longest stance leg over the step's ticks (m).
    pub max_leg_length: f64,
    /// Foot placement `ζ_x` at touchdown (m).
    pub foot_placement: f64,
    /// Context of the next step.
    pub next_context: StepContext,
}

/// Derivatives of [`StepPrediction`] with respect to `u`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapJacobian {
    pub touchdown: Matrix3x4<f64>,
    pub max_leg_length: RowVector4<f64>,
}

/// Why the map has no value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MapError {
    /// A non-finite input, a non-positive height or a zero-length leg.
    BadState,
    /// The state diverged (non-finite) during the stance.
    Diverged {
        time: f64,
    },
    /// The swing foot did not reach the virtual foot placement within the longest step.
    NoTouchdown {
        duration: f64,
    },
    Swing(SwingLegError),
}

impl std::fmt::Display for MapError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::BadState => write!(f, "touchdown state or context is not finite or has h <= 0"),
            Self::Diverged { time } => write!(f, "stance diverged at t = {time:.3} s"),
            Self::NoTouchdown { duration } => {
                write!(
                    f,
                    "no touchdown within {duration:.3} s (CoM too low or too slow)"
                )
            }
            Self::Swing(e) => write!(f, "swing leg: {e}"),
        }
    }
}

impl std::error::Error for MapError {}

/// The first stance state and the touchdown event of a step starting at `x` with `ctx`
/// toward `desired` (`X_d^{n+1}`; its `v_x` is `V_x^{n+1}` of Eq. 5).
///
/// Midstance, where `(ks1, b1)` switch to `(ks2, b2)`, is half the estimated support duration
/// (§2.2). The estimate: the time the swing leg needs to reach the length at which it lands on
/// the desired touchdown, `√(h_d² + (K_vx·v_d)²)` (Eq. 5 with zero errors). It depends on the
/// context and the target only, not on `u`, so the map stays smooth in `u`.
pub fn begin_step(
    params: &SlipParams,
    x: &TouchdownState,
    ctx: &StepContext,
    desired: &TouchdownState,
) -> Result<(StanceState, TouchdownEvent), MapError> {
    let desired_vx = desired[0];
    let finite = x.iter().chain(desired.iter()).all(|v| v.is_finite())
        && ctx.x_offset.is_finite()
        && ctx.position_error.is_finite()
        && ctx.swing_leg.length.is_finite()
        && ctx.swing_leg.rate.is_finite()
        && ctx.swing_leg.acceleration.is_finite();
    if !finite || x[2] <= 0.0 || desired[2] <= 0.0 {
        return Err(MapError::BadState);
    }
    let s = Vector4::new(ctx.x_offset, x[2], x[0], x[1]);
    let swing = SwingLegProfile::new(ctx.swing_leg, params.l_ret, params.l_slack, params.t_swing)
        .map_err(MapError::Swing)?;
    let foot = FootPlacement {
        gains: params.foot,
        desired_vx,
        position_error: ctx.position_error,
        x_touchdown: ctx.x_offset,
    };
    let landing_length = desired[2].hypot(params.foot.k_v * desired_vx);
    let midstance = 0.5 * swing.time_to_reach(landing_length);
    Ok((
        s,
        TouchdownEvent {
            swing,
            foot,
            midstance,
        },
    ))
}

/// The step's outcome at a located crossing.
pub fn finish_step(
    params: &SlipParams,
    event: &TouchdownEvent,
    crossing: &Crossing,
    u: &SpringParams,
    max_leg_length: f64,
) -> StepPrediction {
    let s = &crossing.s;
    let (k, b) = StanceHalf::Second.spring(u);
    let zeta = event.foot.zeta(s, crossing.t);
    StepPrediction {
        touchdown: Vector3::new(s[2], s[3], s[1]),
        duration: crossing.t,
        com_x: s[0],
        max_leg_length,
        foot_placement: zeta,
        next_context: StepContext {
            x_offset: -zeta,
            swing_leg: stance_leg_motion(params, s, k, b),
            position_error: event.foot.position_error(s, crossing.t),
        },
    }
}

/// A tick with its sensitivity.
struct TangentNode {
    node: Node,
    sens: Sensitivity,
    dsens: Sensitivity,
}

fn tangent_node(
    params: &SlipParams,
    t: f64,
    s: StanceState,
    sens: Sensitivity,
    u: &SpringParams,
) -> TangentNode {
    let (ds, dsens) = rk4::tangent(params, &s, &sens, u, StanceHalf::Second);
    TangentNode {
        node: Node { t, s, ds },
        sens,
        dsens,
    }
}

/// `∂X/∂u` at the crossing, the touchdown time moving with `u` (implicit function theorem on
/// the event height of the interpolant).
fn crossing_jacobian(
    event: &TouchdownEvent,
    a: &TangentNode,
    b: &TangentNode,
    crossing: &Crossing,
) -> Matrix3x4<f64> {
    let h = b.node.t - a.node.t;
    let (w, _) = hermite(crossing.theta);
    let ds_du = a.sens * w[0] + a.dsens * (w[1] * h) + b.sens * w[2] + b.dsens * (w[3] * h);
    let (g, gt) = event.gradient(&crossing.s, crossing.t);
    let de_dtheta = g.dot(&crossing.ds_dtheta) + gt * h;
    let dtheta_du = (g.transpose() * ds_du) / -de_dtheta;
    let total = ds_du + crossing.ds_dtheta * dtheta_du;
    let mut j = Matrix3x4::zeros();
    j.set_row(0, &total.row(2));
    j.set_row(1, &total.row(3));
    j.set_row(2, &total.row(1));
    j
}

/// The stance integrated tick by tick until the virtual touchdown: `advance` steps the state
/// and its companion `C` (the sensitivity, or nothing), `finite` tests a tick for divergence
/// (by the sum of its entries: a NaN or an infinity makes it non-finite, and stance values are
/// far from overflowing it; cheaper than testing each entry), `leg_gradient` gives the companion
/// of the leg length `l` at a new longest leg, `finish` gets the touchdown event, the two
/// ticks around the crossing and the longest leg with its companion.
#[inline(always)]
fn integrate<C: Copy, L: Copy, R>(
    params: &SlipParams,
    (s0, event): &(StanceState, TouchdownEvent),
    (companion, leg_companion): (C, L),
    advance: impl Fn(&StanceState, &C, (f64, f64, f64)) -> (StanceState, C),
    finite: impl Fn(&StanceState, &C) -> bool,
    leg_gradient: impl Fn(&StanceState, &C, f64) -> L,
    finish: impl FnOnce(&TouchdownEvent, [(f64, StanceState, C); 2], (f64, L)) -> R,
) -> Result<R, MapError> {
    let (s0, event) = (*s0, *event);
    let mut longest = (stance::leg_length(&s0), leg_companion);
    if longest.0 <= 0.0 {
        return Err(MapError::BadState);
    }
    let dt = params.dt;
    let ticks = (params.max_step_duration / dt).ceil() as usize;
    let (mut s, mut c, mut t) = (s0, companion, 0.0);
    let mut e = event.height(&s0, 0.0);
    for i in 0..ticks {
        let (s1, c1) = advance(&s, &c, (t, dt, event.midstance));
        let t1 = (i + 1) as f64 * dt;
        if !finite(&s1, &c1) {
            return Err(MapError::Diverged { time: t1 });
        }
        let l1 = stance::leg_length(&s1);
        if l1 > longest.0 {
            longest = (l1, leg_gradient(&s1, &c1, l1));
        }
        // The event is armed from midstance on: its height is needed only from there.
        if event.armed(t1) {
            let e1 = event.height(&s1, t1);
            if event.crosses(t, e, e1) {
                return Ok(finish(&event, [(t, s, c), (t1, s1, c1)], longest));
            }
            e = e1;
        }
        (s, c, t) = (s1, c1, t1);
    }
    Err(MapError::NoTouchdown {
        duration: params.max_step_duration,
    })
}

/// `f(X^n, u)` alone: [`return_map`]'s prediction bit for bit, at about half the cost.
pub fn predict(
    params: &SlipParams,
    x: &TouchdownState,
    ctx: &StepContext,
    u: &SpringParams,
    desired: &TouchdownState,
) -> Result<StepPrediction, MapError> {
    let (k, b) = StanceHalf::Second.spring(u);
    integrate(
        params,
        &begin_step(params, x, ctx, desired)?,
        ((), ()),
        |s, (), step| (rk4::step(params, s, u, step), ()),
        |s, ()| s.sum().is_finite(),
        |_, (), _| (),
        |event, [(t, s, ()), (t1, s1, ())], (l_max, ())| {
            let node = |t, s: StanceState| Node {
                t,
                s,
                ds: stance::derivative(params, &s, k, b),
            };
            let crossing = event.locate(&node(t, s), &node(t1, s1));
            finish_step(params, event, &crossing, u, l_max)
        },
    )
}

/// `f(X^n, u)` and its Jacobian in `u` (forward sensitivities through RK4). `desired` is
/// `X_d^{n+1}` (see [`begin_step`]).
pub fn return_map(
    params: &SlipParams,
    x: &TouchdownState,
    ctx: &StepContext,
    u: &SpringParams,
    desired: &TouchdownState,
) -> Result<(StepPrediction, MapJacobian), MapError> {
    return_map_from(params, &begin_step(params, x, ctx, desired)?, u)
}

/// [`return_map`] from a [`begin_step`] result (it does not depend on `u`).
pub(crate) fn return_map_from(
    params: &SlipParams,
    start: &(StanceState, TouchdownEvent),
    u: &SpringParams,
) -> Result<(StepPrediction, MapJacobian), MapError> {
    integrate(
        params,
        start,
        (Sensitivity::zeros(), RowVector4::zeros()),
        |s, sens, step| rk4::step_with_sensitivity(params, s, sens, u, step),
        |s, sens| (s.sum() + sens.sum()).is_finite(),
        |s, sens, l| (sens.row(0) * s[0] + sens.row(1) * s[1]) / l,
        |event, [(t, s, sens), (t1, s1, sens1)], (l_max, dl_max)| {
            let a = tangent_node(params, t, s, sens, u);
            let b = tangent_node(params, t1, s1, sens1, u);
            let crossing = event.locate(&a.node, &b.node);
            let jacobian = MapJacobian {
                touchdown: crossing_jacobian(event, &a, &b, &crossing),
                max_leg_length: dl_max,
            };
            (finish_step(params, event, &crossing, u, l_max), jacobian)
        },
    )
}
