//! Stiffness optimization, Eq. 7: `min_u ‖X_d^{n+1} − f(X^n, u)‖²` s.t. `l < l_slack` over
//! the step and `lower ≤ u ≤ upper`.
//!
//! Residual (dimensionless, [`ResidualScales`]):
//! `r = [Δv_x/σ_v, Δv_y/σ_vy, Δh/σ_h, max(0, l_max − (l_slack − margin))/σ_l]`, with the
//! default `σ_v = 0.01 m/s`, `σ_h = 2 mm` (the tracking tolerances of the §2.4 experiment, so
//! `|r_i| = 1` is "at tolerance" in both units), `σ_vy = 0.15 m/s` and `σ_l = 0.1 mm`.
//! `v_y` is weighted 15 times less than `v_x`: a ~0.2 s stance that had to start and end at
//! `h_d` with `v_y = 0` would pin the vertical motion to the spring's equilibrium (a vertical
//! period at `k ≈ m g/(l_slack − h)` is ≈ 0.6 s) and leave `u` no freedom to change `v_x`; in
//! SLIP walking the CoM descends at touchdown. The 20-step run's `v_y` error is reported. The leg-length constraint
//! is the fourth residual: an exterior penalty on the longest stance leg over the step's
//! ticks, zero while the leg stays `margin` (1 mm) short of `l_slack`. Its weight makes a
//! 0.1 mm excursion into the margin cost as much as the whole velocity tolerance, so the
//! solution keeps `l < l_slack`. Solved by [`least_squares::minimize`] with the Jacobian from
//! forward sensitivities ([`super::return_map::return_map`]).

use nalgebra::{Matrix4, Vector4};

use super::least_squares::{self, LeastSquaresProblem, LmSettings, Termination};
use super::return_map::{
    MapError, StepContext, StepPrediction, TouchdownState, begin_step, return_map_from,
};
use super::stance::{SpringParams, StanceState};
use super::touchdown::TouchdownEvent;
use crate::params::SlipParams;

/// Desired touchdown state `X_d = [v_x, 0, h]`. We ask for `v_y = 0` at touchdown: the
/// support switch then happens at a vertical turning point of the CoM, no vertical momentum is
/// carried into the next stance, and holding `(v_x, h)` makes the step periodic.
pub fn desired_touchdown(vx: f64, height: f64) -> TouchdownState {
    TouchdownState::new(vx, 0.0, height)
}

/// Units of one residual (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResidualScales {
    /// `σ_v` (m/s) for `v_x`.
    pub velocity: f64,
    /// `σ_vy` (m/s) for `v_y`.
    pub vertical_velocity: f64,
    /// `σ_h` (m).
    pub height: f64,
    /// `σ_l` (m) for the leg-length penalty.
    pub leg_length: f64,
}

impl Default for ResidualScales {
    fn default() -> Self {
        Self {
            velocity: 0.01,
            vertical_velocity: 0.15,
            height: 0.002,
            leg_length: 1e-4,
        }
    }
}

/// Settings of the Eq. 7 solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessSettings {
    pub scales: ResidualScales,
    /// The penalty starts at `l_slack − leg_margin` (m).
    pub leg_margin: f64,
    /// A solution is accepted when every target residual is within this many scale units
    /// (1 = within 0.01 m/s and 2 mm) and `l_max < l_slack`.
    pub acceptance: f64,
    /// The solver stops at `‖r‖ ≤ 0.1` (1 mm/s, 0.2 mm), well inside the acceptance; where the
    /// target is out of reach, at the minimum on the bounds once a full step gains < 0.1 % of
    /// the cost, or, once the point is accepted (and clear of the leg margin), once a step
    /// gains < 3 %: polishing an accepted point further moves the touchdown by a fraction of
    /// the tolerance and costs most of the evaluations. At most 8 iterations (a bounded solve
    /// for the 500 Hz loop: the touchdown tick of the course run stays under 300 µs, 12
    /// iterations took it to 330–450 µs); the slip experiment's 20 steps all converge within
    /// them; longer solves crawl toward the boundary minimum of an out-of-reach target
    /// (`IterationLimit`, the caller keeps its `u`).
    pub solver: LmSettings,
}

impl Default for StiffnessSettings {
    fn default() -> Self {
        Self {
            scales: ResidualScales::default(),
            leg_margin: 1e-3,
            acceptance: 1.0,
            solver: LmSettings {
                max_iterations: 8,
                residual_tolerance: 0.1,
                cost_tolerance: 1e-3,
                acceptable_cost_tolerance: 0.03,
                ..LmSettings::default()
            },
        }
    }
}

/// An optimized `u` with what it achieves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessSolution {
    pub u: SpringParams,
    /// Scaled residual `r` (see the module doc).
    pub residual: Vector4<f64>,
    pub iterations: usize,
    /// Return-map evaluations (each with sensitivities).
    pub evaluations: usize,
    /// The step `u` produces.
    pub prediction: StepPrediction,
}

impl StiffnessSolution {
    pub fn residual_norm(&self) -> f64 {
        self.residual.norm()
    }
}

/// Why Eq. 7 has no acceptable solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Infeasibility {
    /// The best `u` misses the target by more than the acceptance.
    TargetUnreachable,
    /// The best `u` lets the leg reach `l_slack` (a flight phase).
    LegTooLong,
    /// No step from the warm start: the return map failed there.
    NoStep(MapError),
}

/// Outcome of [`StiffnessOptimizer::optimize`]. Only `Converged` should replace `u`; the caller
/// keeps its previous `u` otherwise ([`Self::u_or`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StiffnessResult {
    Converged(StiffnessSolution),
    /// Iterations ran out before the target was reached; the best point so far.
    IterationLimit(StiffnessSolution),
    Infeasible {
        reason: Infeasibility,
        best: Option<StiffnessSolution>,
    },
}

/// A `Copy` tag of [`StiffnessResult`] for logs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolveStatus {
    Converged,
    IterationLimit,
    Infeasible,
}

impl SolveStatus {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Converged => "converged",
            Self::IterationLimit => "iteration_limit",
            Self::Infeasible => "infeasible",
        }
    }
}

impl StiffnessResult {
    pub fn status(&self) -> SolveStatus {
        match self {
            Self::Converged(_) => SolveStatus::Converged,
            Self::IterationLimit(_) => SolveStatus::IterationLimit,
            Self::Infeasible { .. } => SolveStatus::Infeasible,
        }
    }

    /// The best point evaluated, whatever the status.
    pub fn best(&self) -> Option<&StiffnessSolution> {
        match self {
            Self::Converged(s) | Self::IterationLimit(s) => Some(s),
            Self::Infeasible { best, .. } => best.as_ref(),
        }
    }

    /// The converged solution, if any.
    pub fn converged(&self) -> Option<&StiffnessSolution> {
        match self {
            Self::Converged(s) => Some(s),
            _ => None,
        }
    }

    /// The new `u` if converged, else `previous`.
    pub fn u_or(&self, previous: &SpringParams) -> SpringParams {
        self.converged().map_or(*previous, |s| s.u)
    }

    /// Norm of the scaled residual of the best point.
    pub fn residual_norm(&self) -> Option<f64> {
        self.best().map(StiffnessSolution::residual_norm)
    }
}

/// Eq. 7 for one touchdown; remembers the best evaluated step.
struct Problem<'a> {
    params: &'a SlipParams,
    settings: &'a StiffnessSettings,
    /// [`begin_step`] of this touchdown (independent of `u`).
    start: Result<(StanceState, TouchdownEvent), MapError>,
    desired: &'a TouchdownState,
    best: Option<(f64, SpringParams, StepPrediction)>,
}

impl LeastSquaresProblem<4, 4> for Problem<'_> {
    type Error = MapError;

    fn evaluate(&mut self, u: &SpringParams) -> Result<(Vector4<f64>, Matrix4<f64>), MapError> {
        let start = self.start.as_ref().map_err(|e| *e)?;
        let (prediction, jacobian) = return_map_from(self.params, start, u)?;
        let sc = &self.settings.scales;
        let weights = [sc.velocity, sc.vertical_velocity, sc.height].map(f64::recip);
        let mut r = Vector4::zeros();
        let mut j = Matrix4::zeros();
        for i in 0..3 {
            r[i] = (prediction.touchdown[i] - self.desired[i]) * weights[i];
            j.set_row(i, &(jacobian.touchdown.row(i) * weights[i]));
        }
        let excess = prediction.max_leg_length - (self.params.l_slack - self.settings.leg_margin);
        if excess > 0.0 {
            r[3] = excess / sc.leg_length;
            j.set_row(3, &(jacobian.max_leg_length / sc.leg_length));
        }
        let cost = r.norm_squared();
        if self.best.is_none_or(|(c, _, _)| cost < c) {
            self.best = Some((cost, *u, prediction));
        }
        Ok((r, j))
    }

    /// On target within the acceptance with the leg out of the penalty margin.
    fn acceptable(&self, r: &Vector4<f64>) -> bool {
        r.fixed_rows::<3>(0).amax() <= self.settings.acceptance && r[3] == 0.0
    }
}

/// Eq. 7 solver for one parameter set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessOptimizer {
    pub params: SlipParams,
    pub settings: StiffnessSettings,
}

impl StiffnessOptimizer {
    pub fn new(params: SlipParams, settings: StiffnessSettings) -> Self {
        Self { params, settings }
    }

    /// Optimize `u` at a touchdown: `touchdown` = `X^n` with `context`, `desired` = `X_d^{n+1}`
    /// (its `v_x` is also `V_x^{n+1}` of Eq. 5), warm-started from `warm` (the last `u`).
    /// Allocation-free.
    pub fn optimize(
        &self,
        touchdown: &TouchdownState,
        context: &StepContext,
        desired: &TouchdownState,
        warm: &SpringParams,
    ) -> StiffnessResult {
        let mut problem = Problem {
            params: &self.params,
            settings: &self.settings,
            start: begin_step(&self.params, touchdown, context, desired),
            desired,
            best: None,
        };
        let bounds = &self.params.bounds;
        let outcome = match least_squares::minimize(
            &mut problem,
            warm,
            &bounds.lower,
            &bounds.upper,
            &self.settings.solver,
        ) {
            Ok(outcome) => outcome,
            Err(e) => {
                return StiffnessResult::Infeasible {
                    reason: Infeasibility::NoStep(e),
                    best: None,
                };
            }
        };
        let Some((_, u, prediction)) = problem.best else {
            return StiffnessResult::Infeasible {
                reason: Infeasibility::TargetUnreachable,
                best: None,
            };
        };
        let solution = StiffnessSolution {
            u,
            residual: outcome.residual,
            iterations: outcome.iterations,
            evaluations: outcome.evaluations,
            prediction,
        };
        let on_target = outcome.residual.fixed_rows::<3>(0).amax() <= self.settings.acceptance;
        let leg_ok = prediction.max_leg_length < self.params.l_slack;
        match (on_target && leg_ok, outcome.termination) {
            (true, _) => StiffnessResult::Converged(solution),
            (false, Termination::IterationLimit) => StiffnessResult::IterationLimit(solution),
            (false, _) => StiffnessResult::Infeasible {
                reason: if leg_ok {
                    Infeasibility::TargetUnreachable
                } else {
                    Infeasibility::LegTooLong
                },
                best: Some(solution),
            },
        }
    }
}
