//! clarabel (interior point) behind [`QpSolver`]: the reference the active-set solver is
//! tested against. It builds sparse matrices per solve, so it allocates; it is not meant for
//! the 500 Hz path.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::DVectorViewMut;

use super::qp::{LsQp, QpError, QpSolver, QpStats};

/// The clarabel reference solver.
#[derive(Debug, Clone)]
pub struct ClarabelQp {
    settings: DefaultSettings<f64>,
    /// A row is reported active when its slack is at most this.
    active_tol: f64,
}

impl Default for ClarabelQp {
    fn default() -> Self {
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .tol_gap_abs(1e-10)
            .tol_gap_rel(1e-10)
            .tol_feas(1e-10)
            .max_iter(1000)
            .presolve_enable(false)
            .build()
            .unwrap_or_default();
        Self {
            settings,
            active_tol: 1e-7,
        }
    }
}

/// Column-major dense block to CSC, optionally only the upper triangle; exact zeros dropped.
fn to_csc(
    rows: usize,
    cols: usize,
    at: impl Fn(usize, usize) -> f64,
    upper: bool,
) -> CscMatrix<f64> {
    let mut colptr = Vec::with_capacity(cols + 1);
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    colptr.push(0);
    for j in 0..cols {
        let last = if upper { (j + 1).min(rows) } else { rows };
        for i in 0..last {
            let v = at(i, j);
            if v != 0.0 {
                rowval.push(i);
                nzval.push(v);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(rows, cols, colptr, rowval, nzval)
}

impl QpSolver for ClarabelQp {
    fn solve(
        &mut self,
        qp: &LsQp<'_>,
        active: &mut Vec<usize>,
        mut y: DVectorViewMut<'_, f64>,
    ) -> Result<QpStats, QpError> {
        let (nv, nc) = (qp.vars(), qp.rows());
        // ‖Ry − c‖² = yᵀ(RᵀR)y − 2(Rᵀc)ᵀy + const: P = 2RᵀR, q = −2Rᵀc.
        let rtr = qp.r.transpose() * qp.r;
        let p = to_csc(nv, nv, |i, j| 2.0 * rtr[(i, j)], true);
        let q: Vec<f64> = (0..nv)
            .map(|k| -2.0 * (0..nv).map(|i| qp.r[(i, k)] * qp.c[i]).sum::<f64>())
            .collect();
        let a = to_csc(nc, nv, |i, j| qp.n[(i, j)], false);
        let b: Vec<f64> = qp.s.iter().copied().collect();
        let cone = [SupportedConeT::NonnegativeConeT(nc)];
        let cones: &[SupportedConeT<f64>] = if nc > 0 { &cone } else { &[] };
        let mut solver = DefaultSolver::new(&p, &q, &a, &b, cones, self.settings.clone())
            .map_err(|_| QpError::Backend("setup rejected the problem"))?;
        solver.solve();
        match solver.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {}
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                return Err(QpError::Infeasible);
            }
            SolverStatus::MaxIterations => {
                return Err(QpError::MaxIterations(self.settings.max_iter as usize));
            }
            _ => return Err(QpError::Backend("clarabel did not solve")),
        }
        for (k, v) in solver.solution.x.iter().enumerate() {
            y[k] = *v;
        }
        active.clear();
        for (i, s) in solver.solution.s.iter().enumerate() {
            if *s <= self.active_tol && solver.solution.z[i] > self.active_tol {
                active.push(i);
            }
        }
        Ok(QpStats {
            iterations: solver.solution.iterations as usize,
            active_set_changes: 0,
        })
    }
}
