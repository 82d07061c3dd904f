//! Bounded nonlinear least squares: projected Levenberg–Marquardt on fixed-size types.
//!
//! Minimizes `½‖r(x)‖²` subject to `lower ≤ x ≤ upper`. Each iteration freezes the variables
//! at a bound whose gradient points outward (the active set), solves the Marquardt-scaled
//! normal equations `(JᵀJ + λ·diag(JᵀJ)) δ = −Jᵀr` for the free ones by Cholesky, projects
//! `x + δ` onto the box and accepts it when the cost decreases (gain ratio against the linear
//! model's prediction for the projected step drives Nielsen's λ update), so the accepted point
//! is always the best one evaluated. A trial
//! point where the residual cannot be evaluated is treated as a failed step. No allocation.

use nalgebra::{Cholesky, SMatrix, SVector};

/// A residual with its Jacobian.
pub trait LeastSquaresProblem<const N: usize, const M: usize> {
    type Error;
    /// `r(x)` and `∂r/∂x`.
    fn evaluate(
        &mut self,
        x: &SVector<f64, N>,
    ) -> Result<(SVector<f64, M>, SMatrix<f64, M, N>), Self::Error>;
}

/// Stopping rules.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmSettings {
    pub max_iterations: usize,
    /// Stop when `‖r‖ ≤ residual_tolerance`.
    pub residual_tolerance: f64,
    /// Stop when every `|Δx_i| ≤ step_tolerance · (|x_i| + 1)`.
    pub step_tolerance: f64,
    /// Stop when the projected gradient's largest entry is below this.
    pub gradient_tolerance: f64,
    /// Initial λ relative to the largest diagonal entry of `JᵀJ`.
    pub initial_lambda: f64,
}

impl Default for LmSettings {
    fn default() -> Self {
        Self {
            max_iterations: 30,
            residual_tolerance: 1e-6,
            step_tolerance: 1e-10,
            gradient_tolerance: 1e-12,
            initial_lambda: 1e-3,
        }
    }
}

/// Why the iteration stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Termination {
    ResidualSmall,
    StepSmall,
    GradientSmall,
    /// λ grew without finding a decrease: a local minimum (or a wall of failed evaluations).
    NoProgress,
    IterationLimit,
}

/// The last accepted point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmOutcome<const N: usize, const M: usize> {
    pub x: SVector<f64, N>,
    pub residual: SVector<f64, M>,
    pub jacobian: SMatrix<f64, M, N>,
    pub iterations: usize,
    pub evaluations: usize,
    pub termination: Termination,
}

const LAMBDA_MAX: f64 = 1e16;

/// Minimize `½‖r(x)‖²` on the box from `x0` (projected onto it first). Fails only if `r`
/// cannot be evaluated at the projected `x0`.
pub fn minimize<const N: usize, const M: usize, P: LeastSquaresProblem<N, M>>(
    problem: &mut P,
    x0: &SVector<f64, N>,
    lower: &SVector<f64, N>,
    upper: &SVector<f64, N>,
    settings: &LmSettings,
) -> Result<LmOutcome<N, M>, P::Error> {
    let project = |x: &SVector<f64, N>| x.zip_zip_map(lower, upper, |v, lo, hi| v.max(lo).min(hi));
    let mut x = project(x0);
    let (mut r, mut j) = problem.evaluate(&x)?;
    let mut evaluations = 1;
    let mut lambda = -1.0;
    let mut nu = 2.0;
    let done = |x, r, j, iterations, evaluations, termination| LmOutcome {
        x,
        residual: r,
        jacobian: j,
        iterations,
        evaluations,
        termination,
    };
    for iteration in 0..settings.max_iterations {
        if r.norm() <= settings.residual_tolerance {
            return Ok(done(
                x,
                r,
                j,
                iteration,
                evaluations,
                Termination::ResidualSmall,
            ));
        }
        let mut g = j.transpose() * r;
        let mut h = j.transpose() * j;
        let mut free = [true; N];
        for i in 0..N {
            let at_lower = x[i] <= lower[i] && g[i] > 0.0;
            let at_upper = x[i] >= upper[i] && g[i] < 0.0;
            free[i] = !(at_lower || at_upper);
        }
        for i in 0..N {
            if !free[i] {
                g[i] = 0.0;
                for k in 0..N {
                    h[(i, k)] = 0.0;
                    h[(k, i)] = 0.0;
                }
                h[(i, i)] = 1.0;
            }
        }
        if g.amax() <= settings.gradient_tolerance {
            return Ok(done(
                x,
                r,
                j,
                iteration,
                evaluations,
                Termination::GradientSmall,
            ));
        }
        let diag = h.diagonal().map(|d| d.max(1e-12));
        if lambda < 0.0 {
            lambda = settings.initial_lambda * diag.max();
        }
        let cost = 0.5 * r.norm_squared();
        loop {
            let mut a = h;
            for i in 0..N {
                if free[i] {
                    a[(i, i)] += lambda * diag[i];
                }
            }
            let Some(chol) = Cholesky::new(a) else {
                lambda *= nu;
                nu *= 2.0;
                if lambda > LAMBDA_MAX {
                    return Ok(done(
                        x,
                        r,
                        j,
                        iteration,
                        evaluations,
                        Termination::NoProgress,
                    ));
                }
                continue;
            };
            let trial = project(&(x - chol.solve(&g)));
            let step = trial - x;
            let small = step
                .iter()
                .zip(x.iter())
                .all(|(d, v)| d.abs() <= settings.step_tolerance * (v.abs() + 1.0));
            if small {
                return Ok(done(
                    x,
                    r,
                    j,
                    iteration,
                    evaluations,
                    Termination::StepSmall,
                ));
            }
            let jd = j * step;
            let predicted = -(g.dot(&step) + 0.5 * jd.norm_squared());
            evaluations += 1;
            let rho = match problem.evaluate(&trial) {
                Ok((rt, jt)) => {
                    let actual = cost - 0.5 * rt.norm_squared();
                    let rho = if predicted > 0.0 {
                        actual / predicted
                    } else {
                        -1.0
                    };
                    if rho > 0.0 {
                        (x, r, j) = (trial, rt, jt);
                    }
                    rho
                }
                Err(_) => -1.0,
            };
            if rho > 0.0 {
                lambda *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
                nu = 2.0;
                break;
            }
            lambda *= nu;
            nu *= 2.0;
            if lambda > LAMBDA_MAX {
                return Ok(done(
                    x,
                    r,
                    j,
                    iteration,
                    evaluations,
                    Termination::NoProgress,
                ));
            }
        }
    }
    let termination = if r.norm() <= settings.residual_tolerance {
        Termination::ResidualSmall
    } else {
        Termination::IterationLimit
    };
    Ok(done(
        x,
        r,
        j,
        settings.max_iterations,
        evaluations,
        termination,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    /// Rosenbrock as least squares: r = [10 (y − x²), 1 − x].
    struct Rosenbrock;

    impl LeastSquaresProblem<2, 2> for Rosenbrock {
        type Error = ();
        fn evaluate(&mut self, v: &Vector2<f64>) -> Result<(Vector2<f64>, Matrix2<f64>), ()> {
            let (x, y) = (v[0], v[1]);
            Ok((
                Vector2::new(10.0 * (y - x * x), 1.0 - x),
                Matrix2::new(-20.0 * x, 10.0, -1.0, 0.0),
            ))
        }
    }

    #[test]
    fn finds_the_unconstrained_optimum() {
        let lo = Vector2::new(-5.0, -5.0);
        let hi = Vector2::new(5.0, 5.0);
        let out = minimize(
            &mut Rosenbrock,
            &Vector2::new(-1.2, 1.0),
            &lo,
            &hi,
            &LmSettings::default(),
        )
        .unwrap();
        assert_eq!(out.termination, Termination::ResidualSmall);
        assert!(
            (out.x - Vector2::new(1.0, 1.0)).norm() < 1e-6,
            "{:?}",
            out.x
        );
    }

    #[test]
    fn finds_the_optimum_on_a_bound() {
        // With x ≤ 0.5 the optimum is (0.5, 0.25): r = [0, 0.5].
        let lo = Vector2::new(-5.0, -5.0);
        let hi = Vector2::new(0.5, 5.0);
        let out = minimize(
            &mut Rosenbrock,
            &Vector2::new(-1.2, 1.0),
            &lo,
            &hi,
            &LmSettings::default(),
        )
        .unwrap();
        assert!(matches!(
            out.termination,
            Termination::GradientSmall | Termination::StepSmall
        ));
        assert!(
            (out.x - Vector2::new(0.5, 0.25)).norm() < 1e-8,
            "{:?}",
            out.x
        );
        assert!(out.x[0] <= 0.5);
    }
}
