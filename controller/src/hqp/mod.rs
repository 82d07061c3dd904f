//! A generic hierarchical QP (paper §3.1, Eqs. 8–11), TSID-style: the formulation
//! ([`HqpProblem`] of prioritized [`Task`]s `A x = b` plus shared inequalities `C x ≤ d`),
//! the hierarchy ([`HqpSolver`]) and the per-level QP solver ([`QpSolver`]: the
//! allocation-free [`ActiveSetQp`] or the [`ClarabelQp`] reference, chosen by [`QpBackend`])
//! are separate types.
//!
//! # The hierarchy
//! Level i+1 optimizes `u` in `X_{i+1} = X_i* + Z_i u` (Eq. 10), `Z_i` an orthonormal basis of
//! the null space of all higher-priority tasks, computed by a column-pivoted (rank-revealing)
//! Householder QR of `(A_{i+1} Z_i)ᵀ` with the tolerance [`HqpSettings::rank_tol`]. A lower
//! level therefore cannot change a higher level's `A_j x`, hence its residual. The top level
//! is either a task like any other ([`HqpSolver::solve`]) or given in closed form as
//! `(X_1*, Z_1)` ([`HqpSolver::solve_with_top`], Eq. 16).
//!
//! # Inequalities and strict priority
//! Each level solves Eq. 11, `min ‖A_i x − b_i‖² + ‖v‖²  s.t.  C x − d ≤ v`, with the rule
//! (after Kanoun et al. 2011 / Escande et al. 2014) that **a level may not increase the
//! violation of any inequality row beyond what the levels above accepted**:
//! `v_j ≤ w_j = (C_j X_{i−1}* − d_j)⁺`. Rows satisfied by `X_{i−1}*` are thus hard
//! (`w_j = 0`, no slack variable), rows it violates get a slack bounded by their current
//! violation, which the level may reduce but not raise. `X_{i−1}*` (u = 0) is always feasible,
//! so every level has a solution. The only unbounded slack is at the first level of
//! [`HqpSolver::solve`] (Eq. 9: `w = ∞`); with a closed-form top level `w = (C X_1* − d)⁺`.

mod active_set;
mod clarabel_qp;
mod dense;
mod formulation;
mod qp;
mod solver;

use std::fmt;

pub use active_set::{ActiveSetQp, ActiveSetSettings};
pub use clarabel_qp::ClarabelQp;
pub use formulation::{HqpProblem, Task, TaskId};
pub use qp::{LsQp, QpBackend, QpError, QpSolver, QpStats, UnknownBackend};
pub use solver::{HqpSettings, HqpSolution, HqpSolver, LevelReport};

/// Why a hierarchical solve failed.
#[derive(Debug, Clone, PartialEq)]
pub enum HqpError {
    /// A dimension differs from the one the solver was built for.
    DimensionMismatch {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    /// A task was added with no rows.
    EmptyTask(String),
    /// NaN or infinity in the named input (`d` may be `+∞` for an unused row).
    NonFinite(&'static str),
}

impl fmt::Display for HqpError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            HqpError::DimensionMismatch {
                what,
                expected,
                got,
            } => write!(f, "HQP {what}: expected {expected}, got {got}"),
            HqpError::EmptyTask(name) => write!(f, "HQP task `{name}` has no rows"),
            HqpError::NonFinite(what) => write!(f, "HQP {what} contain NaN or infinity"),
        }
    }
}

impl std::error::Error for HqpError {}
