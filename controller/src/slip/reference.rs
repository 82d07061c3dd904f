//! Per-tick CoM reference of the stance phase (§2.4) under the current spring parameters.
//!
//! Started at a touchdown, [`ComReference::tick`] advances one RK4 step of the control period
//! (Eqs. 1–3) and returns the CoM position, velocity and acceleration relative to the stance
//! foot, with Eq. 5's foot placement and the swing-leg length for that tick. It records the
//! virtual touchdown (Eq. 6) when the swing foot crosses the virtual foot placement, located
//! between ticks as in the return map, but keeps integrating past it with the current spring
//! (a late touchdown, §2.4); the gait decides when the real step ends and starts a new
//! reference. Constant cost per tick, no allocation.

use nalgebra::Vector2;

use super::return_map::{
    MapError, StepContext, StepPrediction, TouchdownState, begin_step, finish_step,
};
use super::rk4;
use super::stance::{self, SpringParams, StanceHalf, StanceState};
use super::swing_leg::LegMotion;
use super::touchdown::{Node, TouchdownEvent};
use crate::params::SlipParams;

/// The reference at one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComSample {
    /// Time since touchdown (s).
    pub time: f64,
    /// CoM relative to the stance foot (m).
    pub position: Vector2<f64>,
    pub velocity: Vector2<f64>,
    pub acceleration: Vector2<f64>,
    pub leg_length: f64,
    /// Foot placement `ζ_x` (Eq. 5): swing-foot target ahead of the CoM (m).
    pub foot_placement: f64,
    pub swing_leg: LegMotion,
    /// Which spring acts in the tick that starts here.
    pub half: StanceHalf,
}

/// The stance-phase reference of one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComReference {
    params: SlipParams,
    u: SpringParams,
    event: TouchdownEvent,
    s: StanceState,
    tick: u32,
    virtual_touchdown: Option<StepPrediction>,
    max_leg_length: f64,
}

impl ComReference {
    /// Start at touchdown `x` with `context`, spring `u`, target `desired` (`X_d^{n+1}`).
    pub fn new(
        params: &SlipParams,
        x: &TouchdownState,
        context: &StepContext,
        u: &SpringParams,
        desired: &TouchdownState,
    ) -> Result<Self, MapError> {
        let (s, event) = begin_step(params, x, context, desired)?;
        Ok(Self {
            params: *params,
            u: *u,
            event,
            s,
            tick: 0,
            virtual_touchdown: None,
            max_leg_length: stance::leg_length(&s),
        })
    }

    pub fn time(&self) -> f64 {
        f64::from(self.tick) * self.params.dt
    }

    /// The virtual touchdown, once crossed: the predicted `X^{n+1}` and next context.
    pub fn virtual_touchdown(&self) -> Option<&StepPrediction> {
        self.virtual_touchdown.as_ref()
    }

    /// The reference at the current tick.
    pub fn sample(&self) -> ComSample {
        let t = self.time();
        let half = rk4::half_of_interval(self.event.midstance, t, self.params.dt)
            .unwrap_or(StanceHalf::First);
        let (k, b) = half.spring(&self.u);
        let s = &self.s;
        ComSample {
            time: t,
            position: Vector2::new(s[0], s[1]),
            velocity: Vector2::new(s[2], s[3]),
            acceleration: stance::acceleration(&self.params, s, k, b),
            leg_length: stance::leg_length(s),
            foot_placement: self.event.foot.zeta(s, t),
            swing_leg: self.event.swing.at(t),
            half,
        }
    }

    /// Advance one control period and return the new sample. A diverged state is an error and
    /// leaves the reference where it was.
    pub fn tick(&mut self) -> Result<ComSample, MapError> {
        let (p, dt) = (&self.params, self.params.dt);
        let t = self.time();
        let t1 = f64::from(self.tick + 1) * dt;
        let s1 = rk4::step(p, &self.s, &self.u, (t, dt, self.event.midstance));
        if !s1.iter().all(|v| v.is_finite()) {
            return Err(MapError::Diverged { time: t1 });
        }
        self.max_leg_length = self.max_leg_length.max(stance::leg_length(&s1));
        if self.virtual_touchdown.is_none() {
            let (e0, e1) = (self.event.height(&self.s, t), self.event.height(&s1, t1));
            if self.event.crosses(t, e0, e1) {
                let (k, b) = StanceHalf::Second.spring(&self.u);
                let node = |t, s: StanceState| Node {
                    t,
                    s,
                    ds: stance::derivative(p, &s, k, b),
                };
                let crossing = self.event.locate(&node(t, self.s), &node(t1, s1));
                self.virtual_touchdown = Some(finish_step(
                    p,
                    &self.event,
                    &crossing,
                    &self.u,
                    self.max_leg_length,
                ));
            }
        }
        self.s = s1;
        self.tick += 1;
        Ok(self.sample())
    }
}
