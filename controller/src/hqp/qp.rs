//! The single-level QP every HQP level reduces to, and the solver trait behind which the
//! active-set solver and the clarabel reference sit.

use std::fmt;
use std::str::FromStr;

use nalgebra::{DMatrixView, DVectorView, DVectorViewMut};

/// One level's QP in least-squares form: `min ‖R y − c‖²  s.t.  N y ≤ s`, with `R` square,
/// upper triangular and nonsingular (so the Hessian `RᵀR` is positive definite).
#[derive(Debug, Clone, Copy)]
pub struct LsQp<'a> {
    /// `nv × nv` upper-triangular factor of the Hessian.
    pub r: DMatrixView<'a, f64>,
    /// Right-hand side of the least-squares objective (`nv`).
    pub c: DVectorView<'a, f64>,
    /// Inequality normals, `nc × nv`.
    pub n: DMatrixView<'a, f64>,
    /// Inequality bounds (`nc`).
    pub s: DVectorView<'a, f64>,
}

impl LsQp<'_> {
    /// Number of variables.
    pub fn vars(&self) -> usize {
        self.r.ncols()
    }
    /// Number of inequality rows.
    pub fn rows(&self) -> usize {
        self.n.nrows()
    }
}

/// What a QP solve reports besides the solution.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct QpStats {
    /// Iterations (active-set steps, or interior-point iterations for clarabel).
    pub iterations: usize,
    /// Constraints added to or removed from the warm-start active set.
    pub active_set_changes: usize,
}

/// Why a QP solve failed.
#[derive(Debug, Clone, PartialEq)]
pub enum QpError {
    /// The constraints admit no point (cannot happen for HQP levels in exact arithmetic,
    /// since the previous level's solution is always feasible).
    Infeasible,
    /// The iteration limit was reached.
    MaxIterations(usize),
    /// The problem does not fit the workspace the solver was built for.
    Capacity { vars: usize, rows: usize },
    /// The reference backend reported a status other than solved.
    Backend(&'static str),
}

impl fmt::Display for QpError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            QpError::Infeasible => write!(f, "QP constraints are infeasible"),
            QpError::MaxIterations(n) => write!(f, "QP did not converge in {n} iterations"),
            QpError::Capacity { vars, rows } => write!(
                f,
                "QP with {vars} variables and {rows} rows exceeds the solver's workspace"
            ),
            QpError::Backend(status) => write!(f, "QP backend failed: {status}"),
        }
    }
}

impl std::error::Error for QpError {}

/// A dense QP solver for [`LsQp`].
pub trait QpSolver: Send {
    /// Solves `qp` into `y` (length `qp.vars()`). `active` holds on entry the warm-start
    /// active set (row indices of `qp.n`; out-of-range or dependent rows are ignored) and on
    /// exit the rows active at the solution.
    fn solve(
        &mut self,
        qp: &LsQp<'_>,
        active: &mut Vec<usize>,
        y: DVectorViewMut<'_, f64>,
    ) -> Result<QpStats, QpError>;
}

/// Run-time choice of the QP backend (`--qp active-set | clarabel`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub enum QpBackend {
    /// The allocation-free Goldfarb–Idnani dual active-set solver ([`super::ActiveSetQp`]).
    #[default]
    ActiveSet,
    /// The clarabel interior-point solver, kept as the reference ([`super::ClarabelQp`]).
    Clarabel,
}

impl QpBackend {
    /// The name accepted by [`FromStr`].
    pub fn name(self) -> &'static str {
        match self {
            QpBackend::ActiveSet => "active-set",
            QpBackend::Clarabel => "clarabel",
        }
    }
}

impl fmt::Display for QpBackend {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An unknown backend name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownBackend(pub String);

impl fmt::Display for UnknownBackend {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown QP backend `{}` (expected `active-set` or `clarabel`)",
            self.0
        )
    }
}

impl std::error::Error for UnknownBackend {}

impl FromStr for QpBackend {
    type Err = UnknownBackend;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "active-set" => Ok(QpBackend::ActiveSet),
            "clarabel" => Ok(QpBackend::Clarabel),
            other => Err(UnknownBackend(other.to_owned())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn backend_names_round_trip() {
        for b in [QpBackend::ActiveSet, QpBackend::Clarabel] {
            assert_eq!(b.to_string().parse::<QpBackend>(), Ok(b));
        }
        assert!("quadprog".parse::<QpBackend>().is_err());
    }
}
