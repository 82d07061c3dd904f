//! Bounded nonlinear least squares: projected Levenberg–Marquardt on fixed-size types.
//!
//! Minimizes `½‖r(x)‖²` subject to `lower ≤ x ≤ upper`. Each iteration freezes the variables
//! at a bound whose gradient points outward (the active set) and solves the Marquardt-scaled
//! normal equations `(JᵀJ + λ·diag(JᵀJ)) δ = −Jᵀr` for the free ones by Cholesky, again on
//! the face of the box the step reaches (`damped_step`), so the step stays in the box and is
//! optimal for the damped model there. A trial is accepted when the cost decreases, so the
//! accepted point is always the best one evaluated; a trial point where the residual cannot be
//! evaluated is a failed step. λ (dimensionless) drops 5× after a good first try and, after a
//! rejection, rises until the step is as short as the minimizer of the cost interpolated along
//! the rejected step (a trust-region-like shrink that costs no evaluation). No allocation.

use nalgebra::{Cholesky, SMatrix, SVector};

/// A residual with its Jacobian.
pub trait LeastSquaresProblem<const N: usize, const M: usize> {
    type Error;
    /// `r(x)` and `∂r/∂x`.
    fn evaluate(
        &mut self,
        x: &SVector<f64, N>,
    ) -> Result<(SVector<f64, M>, SMatrix<f64, M, N>), Self::Error>;

    /// Whether a point with residual `r` already meets the caller's needs: there the
    /// iteration stops at [`LmSettings::acceptable_cost_tolerance`].
    fn acceptable(&self, _r: &SVector<f64, M>) -> bool {
        false
    }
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
    /// Stop when a step accepted at the iteration's first λ (the model was trusted, not
    /// shrunk by rejections) lowered the cost by less than this fraction of it: the minimum
    /// (on a bound or with a non-zero residual) is reached to about that precision. 0: off.
    pub cost_tolerance: f64,
    /// At points the problem calls [`LeastSquaresProblem::acceptable`]: stop when any accepted
    /// step lowered the cost by less than this fraction of it. 0: off.
    pub acceptable_cost_tolerance: f64,
    /// Initial λ (dimensionless: it multiplies `diag(JᵀJ)`).
    pub initial_lambda: f64,
}

impl Default for LmSettings {
    fn default() -> Self {
        Self {
            max_iterations: 30,
            residual_tolerance: 1e-6,
            step_tolerance: 1e-10,
            gradient_tolerance: 1e-12,
            cost_tolerance: 0.0,
            acceptable_cost_tolerance: 0.0,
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
    /// An accepted step gained less than `cost_tolerance` (first-λ steps) or, at an acceptable
    /// point, `acceptable_cost_tolerance` of the cost.
    CostStalled,
    /// λ grew without finding a decrease: a local minimum (or a wall of failed evaluations).
    NoProgress,
    IterationLimit,
}

/// The last accepted point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmOutcome<const N: usize, const M: usize> {
    pub x: SVector<f64, N>,
    pub residual: SVector<f64, M>,
    pub iterations: usize,
    pub evaluations: usize,
    pub termination: Termination,
}

const LAMBDA_MAX: f64 = 1e16;

/// The Marquardt step: the minimizer of the damped model `gᵀδ + ½δᵀ(H + λ·diag)δ` over the
/// `free` variables (`H`, `g` already zero for the others), kept inside the box. A free
/// variable at a bound that `δ` pushes outward is frozen; one that `δ` carries across a bound
/// is fixed at that bound; the model is then minimized again over the rest (at most `N`
/// times). So every component is optimal for the step that is actually taken, instead of a
/// projection cutting a component the others were computed to rely on. `None` if the damped
/// system is not positive definite.
fn damped_step<const N: usize>(
    h: &SMatrix<f64, N, N>,
    g: &SVector<f64, N>,
    diag: &SVector<f64, N>,
    lambda: f64,
    mut free: [bool; N],
    (x, lower, upper): (&SVector<f64, N>, &SVector<f64, N>, &SVector<f64, N>),
) -> Option<SVector<f64, N>> {
    let mut damped = *h;
    for i in 0..N {
        damped[(i, i)] += lambda * diag[i];
    }
    // Displacement of the variables that are not free (0: frozen where they are).
    let mut fixed = SVector::<f64, N>::zeros();
    loop {
        let mut a = damped;
        let mut rhs = g + damped * fixed;
        for i in 0..N {
            if !free[i] {
                rhs[i] = 0.0;
                for k in 0..N {
                    a[(i, k)] = 0.0;
                    a[(k, i)] = 0.0;
                }
                a[(i, i)] = 1.0;
            }
        }
        let delta = -Cholesky::new(a)?.solve(&rhs) + fixed;
        let mut changed = false;
        for i in 0..N {
            if !free[i] {
                continue;
            }
            let outward =
                (x[i] <= lower[i] && delta[i] < 0.0) || (x[i] >= upper[i] && delta[i] > 0.0);
            let moved = x[i] + delta[i];
            if outward {
                free[i] = false;
                changed = true;
            } else if moved < lower[i] || moved > upper[i] {
                free[i] = false;
                fixed[i] = moved.clamp(lower[i], upper[i]) - x[i];
                changed = true;
            }
        }
        if !changed {
            return Some(delta);
        }
    }
}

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
    let done = |x, r, iterations, evaluations, termination| LmOutcome {
        x,
        residual: r,
        iterations,
        evaluations,
        termination,
    };
    for iteration in 0..settings.max_iterations {
        if r.norm() <= settings.residual_tolerance {
            return Ok(done(
                x,
                r,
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
                iteration,
                evaluations,
                Termination::GradientSmall,
            ));
        }
        let cost = 0.5 * r.norm_squared();
        let diag = h.diagonal().map(|d| d.max(1e-12));
        if lambda < 0.0 {
            lambda = settings.initial_lambda;
        }
        let mut first_try = true;
        let mut stalled = false;
        loop {
            let Some(delta) = damped_step(&h, &g, &diag, lambda, free, (&x, lower, upper)) else {
                lambda *= 2.0;
                if lambda > LAMBDA_MAX {
                    return Ok(done(x, r, iteration, evaluations, Termination::NoProgress));
                }
                continue;
            };
            let trial = project(&(x + delta));
            let step = trial - x;
            let small = step
                .iter()
                .zip(x.iter())
                .all(|(d, v)| d.abs() <= settings.step_tolerance * (v.abs() + 1.0));
            if small {
                return Ok(done(x, r, iteration, evaluations, Termination::StepSmall));
            }
            let jd = j * step;
            let predicted = -(g.dot(&step) + 0.5 * jd.norm_squared());
            evaluations += 1;
            let mut trial_cost = None;
            let rho = match problem.evaluate(&trial) {
                Ok((rt, jt)) => {
                    let new_cost = 0.5 * rt.norm_squared();
                    trial_cost = Some(new_cost);
                    let actual = cost - new_cost;
                    let rho = if predicted > 0.0 {
                        actual / predicted
                    } else {
                        -1.0
                    };
                    if rho > 0.0 {
                        stalled = if problem.acceptable(&rt) {
                            actual < settings.acceptable_cost_tolerance * cost
                        } else {
                            first_try && actual < settings.cost_tolerance * cost
                        };
                        (x, r, j) = (trial, rt, jt);
                    }
                    rho
                }
                Err(_) => -1.0,
            };
            if stalled {
                return Ok(done(
                    x,
                    r,
                    iteration + 1,
                    evaluations,
                    Termination::CostStalled,
                ));
            }
            if rho > 0.0 {
                lambda *= if rho > 0.75 && first_try {
                    0.2
                } else if rho < 0.25 {
                    2.0
                } else {
                    1.0
                };
                break;
            }
            first_try = false;
            // Rejected: shrink the step to the minimizer of the cost's quadratic interpolant
            // along it (a quarter of it if the residual failed), 0.1–0.5 of its scaled length,
            // by raising λ until the damped step is that short (no evaluations needed).
            let slope = g.dot(&step);
            let fraction = trial_cost.map_or(0.25, |c| {
                let curvature = c - cost - slope;
                if curvature > 0.0 {
                    (-slope / (2.0 * curvature)).clamp(0.1, 0.5)
                } else {
                    0.5
                }
            });
            let scaled = |d: &SVector<f64, N>| d.component_mul(&diag.map(f64::sqrt)).norm();
            let radius = fraction * scaled(&step);
            loop {
                lambda *= 2.0;
                if lambda > LAMBDA_MAX {
                    return Ok(done(x, r, iteration, evaluations, Termination::NoProgress));
                }
                let shorter = damped_step(&h, &g, &diag, lambda, free, (&x, lower, upper));
                if shorter.is_some_and(|d| scaled(&(project(&(x + d)) - x)) <= radius) {
                    break;
                }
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
        // ‖r‖ ≤ 1e-6 allows |y − 1| ≈ 2|x − 1| ≈ 2e-6: ask for a residual that implies the
        // 1e-6 distance asserted below.
        let settings = LmSettings {
            residual_tolerance: 1e-9,
            ..LmSettings::default()
        };
        let out = minimize(
            &mut Rosenbrock,
            &Vector2::new(-1.2, 1.0),
            &lo,
            &hi,
            &settings,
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
