//! Goldfarb–Idnani dual active-set solver for [`LsQp`] on a workspace preallocated at
//! construction: a solve performs no allocation.
//!
//! With `H = RᵀR` the method keeps `J = R⁻¹ Q` and the triangular `U` with `Jᵀ N_A = [U; 0]`
//! for the active normals `N_A` (Goldfarb & Idnani 1983). It starts from the unconstrained
//! minimum `y = R⁻¹c` — so a level with no violated inequality is exactly a least-squares
//! solve — and adds the most violated row until none is violated, dropping rows whose
//! multiplier would turn negative. A warm start forces the previous active set in, drops rows
//! with negative multipliers one at a time, and continues from that dual-feasible point, so a
//! steady sequence of problems needs no or few active-set changes.

use nalgebra::{DMatrix, DVector, DVectorViewMut};

use super::dense::{givens, rotate_columns, solve_upper, solve_upper_transposed, upper_inverse};
use super::qp::{LsQp, QpError, QpSolver, QpStats};

/// Settings of the active-set solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActiveSetSettings {
    /// A row counts as violated when `n_j·y − s_j > feasibility_tol`.
    pub feasibility_tol: f64,
    /// A row is linearly dependent on the active set when the norm of its component outside
    /// it, `‖J₂ᵀ n_j‖`, is at most `dependency_tol · (1 + ‖Jᵀ n_j‖)`.
    pub dependency_tol: f64,
    /// Limit on add/drop steps per solve.
    pub max_iterations: usize,
}

impl Default for ActiveSetSettings {
    fn default() -> Self {
        Self {
            feasibility_tol: 1e-10,
            dependency_tol: 1e-12,
            max_iterations: 500,
        }
    }
}

/// The dense Goldfarb–Idnani solver with its workspace (capacity `max_vars × max_rows`).
#[derive(Debug, Clone)]
pub struct ActiveSetQp {
    settings: ActiveSetSettings,
    max_vars: usize,
    max_rows: usize,
    j: DMatrix<f64>,
    /// `Nᵀ`: row j's normal as contiguous column j.
    nt: DMatrix<f64>,
    u: DMatrix<f64>,
    g: DVector<f64>,
    d: DVector<f64>,
    r: DVector<f64>,
    w: DVector<f64>,
    mult: DVector<f64>,
    y: DVector<f64>,
    active: Vec<usize>,
    is_active: Vec<bool>,
}

impl ActiveSetQp {
    /// A solver for QPs of up to `max_vars` variables and `max_rows` inequality rows.
    pub fn new(max_vars: usize, max_rows: usize, settings: ActiveSetSettings) -> Self {
        Self {
            settings,
            max_vars,
            max_rows,
            j: DMatrix::zeros(max_vars, max_vars),
            nt: DMatrix::zeros(max_vars, max_rows),
            u: DMatrix::zeros(max_vars, max_vars),
            g: DVector::zeros(max_vars),
            d: DVector::zeros(max_vars),
            r: DVector::zeros(max_vars),
            w: DVector::zeros(max_vars),
            mult: DVector::zeros(max_vars),
            y: DVector::zeros(max_vars),
            active: Vec::with_capacity(max_vars),
            is_active: vec![false; max_rows],
        }
    }

    /// `d ← Jᵀ a_p` with the G–I normal `a_p = −n_p` (rows read as `a_pᵀ y ≥ −s_p`).
    fn project_normal(&mut self, p: usize, nv: usize) {
        let np = column(&self.nt, p, nv);
        for i in 0..nv {
            self.d[i] = -dot(column(&self.j, i, nv), np);
        }
    }

    /// `s_p − n_p·y`.
    fn slack(&self, qp: &LsQp<'_>, p: usize, nv: usize) -> f64 {
        qp.s[p] - dot(column(&self.nt, p, nv), &self.y.as_slice()[..nv])
    }

    /// Norm of `d[q..nv]`, the part of the projected normal outside the active set.
    fn outside_norm(&self, q: usize, nv: usize) -> f64 {
        (q..nv).map(|i| self.d[i] * self.d[i]).sum::<f64>().sqrt()
    }

    fn is_dependent(&self, q: usize, nv: usize) -> bool {
        let full = (0..nv).map(|i| self.d[i] * self.d[i]).sum::<f64>().sqrt();
        self.outside_norm(q, nv) <= self.settings.dependency_tol * (1.0 + full)
    }

    /// Appends row `p` (with `d = Jᵀ a_p` already computed) to the active set.
    fn add(&mut self, p: usize, lambda: f64, nv: usize) {
        let q = self.active.len();
        for i in (q + 1..nv).rev() {
            let (c, s, rho) = givens(self.d[i - 1], self.d[i]);
            self.d[i - 1] = rho;
            self.d[i] = 0.0;
            rotate_columns(&mut self.j, nv, i - 1, i, c, s);
        }
        for i in 0..=q {
            self.u[(i, q)] = self.d[i];
        }
        self.mult[q] = lambda;
        self.active.push(p);
        self.is_active[p] = true;
    }

    /// Removes the active row at position `k`, restoring `U` to triangular form.
    fn drop_at(&mut self, k: usize, nv: usize) {
        let q = self.active.len();
        for col in k..q - 1 {
            for i in 0..q {
                self.u[(i, col)] = self.u[(i, col + 1)];
            }
            self.mult[col] = self.mult[col + 1];
        }
        for i in k..q - 1 {
            let (c, s, rho) = givens(self.u[(i, i)], self.u[(i + 1, i)]);
            self.u[(i, i)] = rho;
            self.u[(i + 1, i)] = 0.0;
            for col in i + 1..q - 1 {
                let (a, b) = (self.u[(i, col)], self.u[(i + 1, col)]);
                self.u[(i, col)] = c * a + s * b;
                self.u[(i + 1, col)] = -s * a + c * b;
            }
            rotate_columns(&mut self.j, nv, i, i + 1, c, s);
        }
        let p = self.active.remove(k);
        self.is_active[p] = false;
    }

    /// The minimizer on the active rows taken as equalities and its multipliers:
    /// `y = J₁U⁻ᵀ(−s_A) − J₂J₂ᵀg`, `λ = U⁻¹(w₁ + J₁ᵀg)`.
    fn recompute_point(&mut self, qp: &LsQp<'_>, nv: usize) {
        let q = self.active.len();
        for (i, &p) in self.active.iter().enumerate() {
            self.w[i] = -qp.s[p];
        }
        solve_upper_transposed(&self.u, q, &mut self.w);
        for i in q..nv {
            let mut s = 0.0;
            for k in 0..nv {
                s += self.j[(k, i)] * self.g[k];
            }
            self.w[i] = -s;
        }
        for k in 0..nv {
            self.y[k] = (0..nv).map(|i| self.j[(k, i)] * self.w[i]).sum();
        }
        for i in 0..q {
            let jg: f64 = (0..nv).map(|k| self.j[(k, i)] * self.g[k]).sum();
            self.mult[i] = self.w[i] + jg;
        }
        solve_upper(&self.u, q, &mut self.mult);
    }
}

impl QpSolver for ActiveSetQp {
    fn solve(
        &mut self,
        qp: &LsQp<'_>,
        active: &mut Vec<usize>,
        mut y_out: DVectorViewMut<'_, f64>,
    ) -> Result<QpStats, QpError> {
        let (nv, nc) = (qp.vars(), qp.rows());
        if nv > self.max_vars || nc > self.max_rows {
            return Err(QpError::Capacity { vars: nv, rows: nc });
        }
        let mut stats = QpStats::default();
        // J = R⁻¹, g = −Rᵀc, unconstrained minimum y = R⁻¹c.
        upper_inverse(&qp.r, nv, &mut self.j);
        for row in 0..nc {
            for k in 0..nv {
                self.nt[(k, row)] = qp.n[(row, k)];
            }
        }
        for k in 0..nv {
            self.g[k] = -(0..=k).map(|i| qp.r[(i, k)] * qp.c[i]).sum::<f64>();
            self.y[k] = (k..nv).map(|i| self.j[(k, i)] * qp.c[i]).sum();
        }
        self.active.clear();
        self.is_active[..nc].fill(false);

        // Warm start: force the previous active rows in, then restore dual feasibility.
        for &p in active.iter() {
            if p >= nc || self.is_active[p] || self.active.len() >= nv {
                continue;
            }
            self.project_normal(p, nv);
            if !self.is_dependent(self.active.len(), nv) {
                self.add(p, 0.0, nv);
            }
        }
        if !self.active.is_empty() {
            self.recompute_point(qp, nv);
            loop {
                let worst = (0..self.active.len())
                    .filter(|&i| self.mult[i] < 0.0)
                    .min_by(|&a, &b| self.mult[a].total_cmp(&self.mult[b]));
                match worst {
                    Some(k) => {
                        self.drop_at(k, nv);
                        stats.active_set_changes += 1;
                        self.recompute_point(qp, nv);
                    }
                    None => break,
                }
            }
        }

        loop {
            // Most violated inactive row.
            let mut p = usize::MAX;
            let mut worst = -self.settings.feasibility_tol;
            for row in 0..nc {
                if self.is_active[row] {
                    continue;
                }
                let slack = self.slack(qp, row, nv);
                if slack < worst {
                    worst = slack;
                    p = row;
                }
            }
            if p == usize::MAX {
                break;
            }
            let mut lambda_p = 0.0;
            loop {
                stats.iterations += 1;
                if stats.iterations > self.settings.max_iterations {
                    return Err(QpError::MaxIterations(self.settings.max_iterations));
                }
                let q = self.active.len();
                self.project_normal(p, nv);
                for i in 0..q {
                    self.r[i] = self.d[i];
                }
                solve_upper(&self.u, q, &mut self.r);
                // Partial (dual) step limit.
                let mut t1 = f64::INFINITY;
                let mut l = usize::MAX;
                for i in 0..q {
                    if self.r[i] > 0.0 {
                        let t = self.mult[i] / self.r[i];
                        if t < t1 {
                            t1 = t;
                            l = i;
                        }
                    }
                }
                // Full (primal) step.
                let zz = {
                    let o = self.outside_norm(q, nv);
                    o * o
                };
                let slack_p = self.slack(qp, p, nv);
                let t2 = if self.is_dependent(q, nv) {
                    f64::INFINITY
                } else {
                    (-slack_p / zz).max(0.0)
                };
                let t = t1.min(t2);
                if !t.is_finite() {
                    return Err(QpError::Infeasible);
                }
                for i in 0..q {
                    self.mult[i] -= t * self.r[i];
                }
                lambda_p += t;
                if t2.is_finite() {
                    // z = J₂ d₂
                    let y = &mut self.y.as_mut_slice()[..nv];
                    for i in q..nv {
                        let f = t * self.d[i];
                        for (yk, jk) in y.iter_mut().zip(column(&self.j, i, nv)) {
                            *yk += f * jk;
                        }
                    }
                }
                if t2 <= t1 {
                    self.add(p, lambda_p, nv);
                    stats.active_set_changes += 1;
                    break;
                }
                self.drop_at(l, nv);
                stats.active_set_changes += 1;
            }
        }
        y_out.copy_from(&self.y.rows(0, nv));
        active.clear();
        active.extend_from_slice(&self.active);
        Ok(stats)
    }
}

/// The first `len` entries of column `j` of a column-major matrix.
fn column(m: &DMatrix<f64>, j: usize, len: usize) -> &[f64] {
    let ld = m.nrows();
    &m.as_slice()[j * ld..j * ld + len]
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
