//! The SLIP numerical experiment of §2.4 / Fig. 4: 20 steps of the point-mass SLIP
//! (`m = 10 kg`, `l_slack = 0.5 m`, 2 ms period), the stiffness re-optimized at every
//! touchdown toward the next desired touchdown state.
//!
//! Desired touchdown state `X_d^n = [v_d(n), 0, h_d(n)]` ([`desired_touchdown`]; `v_y` is
//! weighted 15 times less than `v_x`, see `ResidualScales`):
//! - velocity profile (Fig. 4b: slow start, acceleration, steady walk; then a short
//!   deceleration to show §2.4's stiffness claim both ways): 0.2 m/s at touchdown 1, +0.01 m/s
//!   per step to 0.3 m/s (touchdown 11), held, then −0.01 m/s per step from touchdown 17 on,
//!   back to 0.2 m/s (touchdown 26) and held for longer runs.
//!   Steeper ramps (0.015 m/s per step down, 0.04–0.08 up) were tried and are out of one
//!   step's reach: the foot placement (Eq. 5) is fixed at the previous touchdown and the
//!   stiffness alone moves `v_x` by only about 0.01 m/s per step;
//! - height: 0.41 m for touchdowns 1–10, 0.40 m for 11–20.
//!
//! Before touchdown 1 the SLIP walks `lead_in_steps` unrecorded steps at `X_d^1`, so the walk
//! starts from the (nearly) periodic gait at 0.2 m/s: Eq. 5's integral term needs a few steps
//! to build the position lag that makes a step at constant speed reachable
//! ([`StepContext::start`] has none, and its first steps are infeasible).
//!
//! The plant is the SLIP itself: each stance is [`ComReference`] ticked at the control period
//! under the `u` in force, ending at its virtual touchdown (Eq. 6); the next step starts from
//! that touchdown state and context. A step whose optimization does not converge keeps the
//! previous `u`.

use std::time::Instant;

use slipwalk::params::SlipParams;
use slipwalk::slip::{
    ComReference, MapError, SolveStatus, SpringParams, StepContext, StiffnessOptimizer,
    StiffnessSettings, TouchdownState, desired_touchdown,
};

/// The experiment's set-up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlipExperiment {
    pub params: SlipParams,
    pub steps: usize,
    /// Velocity at touchdown 1 (m/s).
    pub start_velocity: f64,
    /// Steady walking velocity (m/s).
    pub walk_velocity: f64,
    /// Desired velocity change per step while accelerating and decelerating (m/s).
    pub acceleration_per_step: f64,
    /// First touchdown of the final deceleration (`steps + 1` or more: none).
    pub deceleration_step: usize,
    /// Desired heights (m) before and from touchdown `height_switch_step` on.
    pub heights: (f64, f64),
    pub height_switch_step: usize,
    /// Steps walked at `X_d^1` before touchdown 1 and not recorded (see the module doc).
    pub lead_in_steps: usize,
}

impl Default for SlipExperiment {
    fn default() -> Self {
        Self {
            params: SlipParams::fig4(),
            steps: 20,
            start_velocity: 0.2,
            walk_velocity: 0.3,
            acceleration_per_step: 0.01,
            deceleration_step: 17,
            heights: (0.41, 0.40),
            height_switch_step: 11,
            lead_in_steps: 10,
        }
    }
}

impl SlipExperiment {
    /// `X_d^n` for touchdown `n ≥ 1`: the deceleration ends at the start velocity.
    pub fn desired(&self, n: usize) -> TouchdownState {
        let a = self.acceleration_per_step;
        let up = (self.start_velocity + a * (n as f64 - 1.0)).min(self.walk_velocity);
        let down = self.walk_velocity - a * (n as f64 + 1.0 - self.deceleration_step as f64);
        let v = up.min(down.max(self.start_velocity));
        let height = if n < self.height_switch_step {
            self.heights.0
        } else {
            self.heights.1
        };
        desired_touchdown(v, height)
    }
}

/// One touchdown and the optimization made at it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRecord {
    /// Touchdown number, from 1.
    pub n: usize,
    /// Time of the touchdown (s).
    pub t: f64,
    /// `X^n` reached.
    pub achieved: TouchdownState,
    /// `X_d^n` (for `n = 1`, the start state).
    pub desired: TouchdownState,
    /// `u` for the stance that starts here.
    pub u: SpringParams,
    pub solve_us: f64,
    pub status: SolveStatus,
    /// Scaled residual norm of the optimization.
    pub residual: f64,
    /// Longest stance leg in the stance that ends at this touchdown (m); `n = 1`: at touchdown.
    pub max_leg_length: f64,
}

/// One control tick of the CoM reference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TickRecord {
    pub t: f64,
    /// Stance (= touchdown number it started at).
    pub step: usize,
    /// CoM in the world, x from the first stance foot (m).
    pub x: f64,
    pub y: f64,
    pub vx: f64,
    pub vy: f64,
    pub ax: f64,
    pub ay: f64,
    pub leg_length: f64,
    pub foot_placement: f64,
    pub swing_leg_length: f64,
    pub ks: f64,
    pub b: f64,
}

/// Result of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct SlipRun {
    pub steps: Vec<StepRecord>,
    pub ticks: Vec<TickRecord>,
}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RunError {
    /// The plant could not complete stance `step`.
    Stance { step: usize, error: MapError },
    /// Stance `step` ticked past the longest step without a virtual touchdown.
    NoTouchdown { step: usize },
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Stance { step, error } => write!(f, "stance {step}: {error}"),
            Self::NoTouchdown { step } => write!(f, "stance {step}: no virtual touchdown"),
        }
    }
}

impl std::error::Error for RunError {}

/// Run the experiment. `solve_us` are wall-clock times; everything else is deterministic.
pub fn run(experiment: &SlipExperiment) -> Result<SlipRun, RunError> {
    let params = experiment.params;
    let optimizer = StiffnessOptimizer::new(params, StiffnessSettings::default());
    let mut x = experiment.desired(1);
    x[0] = experiment.start_velocity;
    let mut context = StepContext::start(&params, &x);
    let mut u = params.initial_u;
    let (mut t0, mut foot_x) = (0.0, 0.0);
    let mut max_leg = context.x_offset.hypot(x[2]);
    let mut steps = Vec::with_capacity(experiment.steps);
    let mut ticks = Vec::new();
    for k in 0..experiment.lead_in_steps + experiment.steps {
        let recorded = k >= experiment.lead_in_steps;
        let n = (k + 1).saturating_sub(experiment.lead_in_steps);
        let desired_now = if n <= 1 {
            experiment.desired(1)
        } else {
            experiment.desired(n)
        };
        let target = experiment.desired(n + 1);
        if k == experiment.lead_in_steps {
            (t0, foot_x) = (0.0, 0.0);
        }
        let start = Instant::now();
        let result = optimizer.optimize(&x, &context, &target, &u);
        let solve_us = start.elapsed().as_secs_f64() * 1e6;
        u = result.u_or(&u);
        if recorded {
            steps.push(StepRecord {
                n,
                t: t0,
                achieved: x,
                desired: desired_now,
                u,
                solve_us,
                status: result.status(),
                residual: result.residual_norm().unwrap_or(f64::NAN),
                max_leg_length: max_leg,
            });
        }
        let mut reference = ComReference::new(&params, &x, &context, &u, &target)
            .map_err(|error| RunError::Stance { step: n, error })?;
        let record = |s: &slipwalk::slip::ComSample, foot_x: f64| {
            let (ks, b) = s.half.spring(&u);
            TickRecord {
                t: t0 + s.time,
                step: n,
                x: foot_x + s.position[0],
                y: s.position[1],
                vx: s.velocity[0],
                vy: s.velocity[1],
                ax: s.acceleration[0],
                ay: s.acceleration[1],
                leg_length: s.leg_length,
                foot_placement: s.foot_placement,
                swing_leg_length: s.swing_leg.length,
                ks,
                b,
            }
        };
        if recorded {
            ticks.push(record(&reference.sample(), foot_x));
        }
        let max_ticks = (params.max_step_duration / params.dt).ceil() as usize;
        let mut touchdown = None;
        for _ in 0..max_ticks {
            let sample = reference
                .tick()
                .map_err(|error| RunError::Stance { step: n, error })?;
            if let Some(td) = reference.virtual_touchdown() {
                touchdown = Some(*td);
                break;
            }
            if recorded {
                ticks.push(record(&sample, foot_x));
            }
        }
        let td = touchdown.ok_or(RunError::NoTouchdown { step: n })?;
        // The new stance foot is ζ_x ahead of the CoM at touchdown.
        foot_x += td.com_x + td.foot_placement;
        x = td.touchdown;
        context = td.next_context;
        t0 += td.duration;
        max_leg = td.max_leg_length;
    }
    Ok(SlipRun { steps, ticks })
}

/// Tracking figures of a run; errors at touchdowns 2.. against their desired state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    pub converged_steps: usize,
    pub max_velocity_error: f64,
    pub max_vy_error: f64,
    pub max_height_error: f64,
    pub max_leg_length: f64,
    pub mean_u: SpringParams,
}

pub fn metrics(run: &SlipRun) -> Metrics {
    let later = || run.steps.iter().skip(1);
    let max = |f: &dyn Fn(&StepRecord) -> f64| later().map(f).fold(0.0, f64::max);
    let n = run.steps.len().max(1) as f64;
    Metrics {
        converged_steps: run
            .steps
            .iter()
            .filter(|s| s.status == SolveStatus::Converged)
            .count(),
        max_velocity_error: max(&|s| (s.achieved[0] - s.desired[0]).abs()),
        max_vy_error: max(&|s| (s.achieved[1] - s.desired[1]).abs()),
        max_height_error: max(&|s| (s.achieved[2] - s.desired[2]).abs()),
        max_leg_length: run
            .ticks
            .iter()
            .map(|t| t.leg_length)
            .chain(run.steps.iter().map(|s| s.max_leg_length))
            .fold(0.0, f64::max),
        mean_u: run.steps.iter().map(|s| s.u).sum::<SpringParams>() / n,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_profile_ramps_up_holds_and_comes_back_to_the_start_velocity() {
        let e = SlipExperiment::default();
        let v = |n| e.desired(n)[0];
        assert!((v(1) - 0.2).abs() < 1e-12 && (v(11) - 0.3).abs() < 1e-12);
        assert!((v(16) - 0.3).abs() < 1e-12 && (v(17) - 0.29).abs() < 1e-12);
        assert!((v(20) - 0.26).abs() < 1e-12);
        // Longer runs: down to 0.2 m/s at touchdown 26, then held.
        assert!((v(26) - 0.2).abs() < 1e-12 && (v(200) - 0.2).abs() < 1e-12);
    }
}
