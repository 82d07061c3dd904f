//! The hierarchical solve (Eqs. 9–11): levels in priority order, each a QP in the null space
//! of all higher-priority tasks, with the inequality rule documented in [`super`].

use std::time::{Duration, Instant};

use nalgebra::{DMatrix, DVector};

use super::HqpError;
use super::active_set::{ActiveSetQp, ActiveSetSettings};
use super::clarabel_qp::ClarabelQp;
use super::dense::{apply_qt, form_q, householder_qr, matmul};
use super::formulation::HqpProblem;
use super::qp::{LsQp, QpBackend, QpError, QpSolver, QpStats};

/// Numerical settings of the hierarchy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HqpSettings {
    /// Rank tolerance of the pivoted QR of `A_i Z_{i−1}`: a direction counts when its
    /// `|R_kk| > rank_tol · max(1, |R_00|)`.
    pub rank_tol: f64,
    /// Weight ε of `ε‖u_free‖²` on the directions of a level's null space that its task leaves
    /// free: makes the level's Hessian positive definite and picks the minimum-norm solution
    /// there (exactly zero when no inequality acts on them).
    pub regularization: f64,
    /// An inequality row counts as violated by the incoming solution when
    /// `C_j x − d_j > feasibility_tol`.
    pub feasibility_tol: f64,
    /// Settings of the active-set backend.
    pub active_set: ActiveSetSettings,
}

impl Default for HqpSettings {
    fn default() -> Self {
        Self {
            rank_tol: 1e-9,
            regularization: 1e-10,
            feasibility_tol: 1e-9,
            active_set: ActiveSetSettings::default(),
        }
    }
}

impl HqpSettings {
    /// Tolerances finite and ≥ 0, the regularization > 0 (the active-set backend needs the
    /// positive definite Hessian it makes), at least one active-set iteration.
    pub fn validate(&self) -> Result<(), String> {
        let tolerances = [
            ("rank_tol", self.rank_tol),
            ("regularization", self.regularization),
            ("feasibility_tol", self.feasibility_tol),
            (
                "active_set.feasibility_tol",
                self.active_set.feasibility_tol,
            ),
            ("active_set.dependency_tol", self.active_set.dependency_tol),
        ];
        for (name, value) in tolerances {
            if !(value.is_finite() && value >= 0.0) {
                return Err(format!("{name} must be finite and >= 0, got {value}"));
            }
        }
        if self.regularization == 0.0 {
            return Err("regularization must be > 0".into());
        }
        if self.active_set.max_iterations == 0 {
            return Err("active_set.max_iterations must be >= 1".into());
        }
        Ok(())
    }
}

/// What one level reports.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LevelReport {
    /// The level's priority.
    pub priority: u32,
    /// Rows of the level's enabled tasks.
    pub rows: usize,
    /// Dimension of the null space the level optimizes in (`u_{i+1}` of Eq. 10).
    pub null_dim_in: usize,
    /// Rank of `A_i Z_{i−1}`, by which the null space shrinks.
    pub rank: usize,
    /// `‖A_i x_i* − b_i‖`.
    pub residual: f64,
    /// `‖(C x_i* − d)⁺‖`, the inequality violation (slack) accepted at this level.
    pub slack_norm: f64,
    /// The level's objective `‖A_i x − b_i‖² + ‖v‖²` (Eq. 11).
    pub objective: f64,
    /// Inequality rows with a slack variable at this level.
    pub slack_rows: usize,
    /// QP rows active at the solution.
    pub active_constraints: usize,
    /// Changes to the warm-start active set.
    pub active_set_changes: usize,
    /// QP iterations.
    pub iterations: usize,
    /// `rank < rows`: the level's rows are dependent or conflict with higher levels.
    pub rank_deficient: bool,
    /// The level had no freedom left (`null_dim_in == 0`); its task was not acted on.
    pub null_space_exhausted: bool,
    /// The level's QP failed (the active set's iteration limit, or numerically): the level kept
    /// the solution of the levels above, and the levels below it still hold its rows at
    /// that solution (the null space shrinks by its rank as for a solved level).
    pub failed: Option<QpError>,
    /// Wall-clock time of the level.
    pub time: Duration,
}

/// The result of a hierarchical solve.
#[derive(Debug, Clone)]
pub struct HqpSolution {
    /// `X_n*`, the solution after the last level.
    pub x: DVector<f64>,
    /// One report per level, highest priority first.
    pub levels: Vec<LevelReport>,
}

impl HqpSolution {
    /// The levels whose QP failed, as bits (bit i: the i-th level, highest priority first;
    /// levels from the 33rd on are not counted); 0 when every level solved.
    pub fn failed_levels(&self) -> u32 {
        self.levels
            .iter()
            .take(32)
            .enumerate()
            .filter(|(_, level)| level.failed.is_some())
            .fold(0, |bits, (i, _)| bits | 1 << i)
    }
}

#[derive(Debug, Clone)]
struct Level {
    priority: u32,
    tasks: Vec<usize>,
    rows: usize,
    name: String,
}

/// Preallocated storage of one solve.
#[derive(Debug, Clone)]
struct Workspace {
    z: DMatrix<f64>,
    zq: DMatrix<f64>,
    a: DMatrix<f64>,
    am: DMatrix<f64>,
    b: DVector<f64>,
    e: DVector<f64>,
    mt: DMatrix<f64>,
    tau: DVector<f64>,
    perm: Vec<usize>,
    qm: DMatrix<f64>,
    l: DMatrix<f64>,
    tau_l: DVector<f64>,
    el: DVector<f64>,
    gq: DMatrix<f64>,
    /// Cᵀ (n × m), so that a row of C x is a contiguous dot product.
    ct: DMatrix<f64>,
    /// `C x` at the current `x` (rows with a finite `d`).
    cx: DVector<f64>,
    h: DVector<f64>,
    slack_col: Vec<usize>,
    qp_r: DMatrix<f64>,
    qp_c: DVector<f64>,
    qp_n: DMatrix<f64>,
    qp_s: DVector<f64>,
    y: DVector<f64>,
    ids: Vec<usize>,
    local_of: Vec<usize>,
    active: Vec<usize>,
}

const NONE: usize = usize::MAX;

/// The per-level solver in use (an enum rather than a trait object, so the solver is `Clone`).
#[derive(Debug, Clone)]
enum Backend {
    ActiveSet(ActiveSetQp),
    Clarabel(ClarabelQp),
}

impl Backend {
    fn solver(&mut self) -> &mut dyn QpSolver {
        match self {
            Backend::ActiveSet(s) => s,
            Backend::Clarabel(s) => s,
        }
    }
}

/// The hierarchical QP solver, built for one [`HqpProblem`]'s shape.
#[derive(Debug, Clone)]
pub struct HqpSolver {
    settings: HqpSettings,
    backend_kind: QpBackend,
    backend: Backend,
    vars: usize,
    ineqs: usize,
    task_count: usize,
    levels: Vec<Level>,
    ws: Workspace,
    warm: Vec<Vec<usize>>,
    solution: HqpSolution,
}

impl HqpSolver {
    /// A solver for `problem`'s shape (its variables, inequality rows and tasks). All memory
    /// of later solves is allocated here.
    pub fn new(problem: &HqpProblem, backend: QpBackend, settings: HqpSettings) -> Self {
        let (n, m) = (problem.vars(), problem.inequalities());
        let mut priorities: Vec<u32> = problem.tasks().iter().map(|t| t.priority()).collect();
        priorities.sort_unstable();
        priorities.dedup();
        let levels: Vec<Level> = priorities
            .iter()
            .map(|&priority| {
                let tasks: Vec<usize> = (0..problem.tasks().len())
                    .filter(|&i| problem.tasks()[i].priority() == priority)
                    .collect();
                let rows = tasks.iter().map(|&i| problem.tasks()[i].rows()).sum();
                let name = tasks
                    .iter()
                    .map(|&i| problem.tasks()[i].name())
                    .collect::<Vec<_>>()
                    .join("+");
                Level {
                    priority,
                    tasks,
                    rows,
                    name,
                }
            })
            .collect();
        let pmax = levels.iter().map(|l| l.rows).max().unwrap_or(0);
        let (nvmax, ncmax) = (n + m, 2 * m);
        let backend_box = match backend {
            QpBackend::ActiveSet => {
                Backend::ActiveSet(ActiveSetQp::new(nvmax, ncmax, settings.active_set))
            }
            QpBackend::Clarabel => Backend::Clarabel(ClarabelQp::default()),
        };
        let ws = Workspace {
            z: DMatrix::zeros(n, n),
            zq: DMatrix::zeros(n, n),
            a: DMatrix::zeros(pmax, n),
            am: DMatrix::zeros(pmax, n),
            b: DVector::zeros(pmax),
            e: DVector::zeros(pmax),
            mt: DMatrix::zeros(n, pmax.max(n)),
            tau: DVector::zeros(n.max(pmax)),
            perm: vec![0; pmax.max(n)],
            qm: DMatrix::zeros(n, n),
            l: DMatrix::zeros(pmax, n),
            tau_l: DVector::zeros(n.max(pmax)),
            el: DVector::zeros(pmax),
            gq: DMatrix::zeros(m, n),
            ct: DMatrix::zeros(n, m),
            cx: DVector::zeros(m),
            h: DVector::zeros(m),
            slack_col: vec![NONE; m],
            qp_r: DMatrix::zeros(nvmax, nvmax),
            qp_c: DVector::zeros(nvmax),
            qp_n: DMatrix::zeros(ncmax, nvmax),
            qp_s: DVector::zeros(ncmax),
            y: DVector::zeros(nvmax),
            ids: vec![0; ncmax],
            local_of: vec![NONE; ncmax],
            active: Vec::with_capacity(ncmax),
        };
        let nlev = levels.len();
        Self {
            settings,
            backend_kind: backend,
            backend: backend_box,
            vars: n,
            ineqs: m,
            task_count: problem.tasks().len(),
            warm: (0..nlev).map(|_| Vec::with_capacity(ncmax)).collect(),
            solution: HqpSolution {
                x: DVector::zeros(n),
                levels: vec![LevelReport::default(); nlev],
            },
            levels,
            ws,
        }
    }

    /// The backend in use.
    pub fn backend(&self) -> QpBackend {
        self.backend_kind
    }

    /// Number of levels (distinct priorities).
    pub fn level_count(&self) -> usize {
        self.levels.len()
    }

    /// The names of level `i`'s tasks joined by `+`.
    pub fn level_name(&self, i: usize) -> Option<&str> {
        self.levels.get(i).map(|l| l.name.as_str())
    }

    /// The last solution.
    pub fn solution(&self) -> &HqpSolution {
        &self.solution
    }

    /// Forgets the warm-start active sets.
    pub fn reset_warm_start(&mut self) {
        self.warm.iter_mut().for_each(Vec::clear);
    }

    /// Solves with level 1 a task like any other (Eq. 9): from `x = 0`, `Z = I`, the first
    /// level trades its task against the inequality slack; later levels follow the rule of
    /// [`super`].
    pub fn solve(&mut self, problem: &HqpProblem) -> Result<&HqpSolution, HqpError> {
        self.check(problem)?;
        self.solution.x.fill(0.0);
        let n = self.vars;
        self.ws.z.fill(0.0);
        for i in 0..n {
            self.ws.z[(i, i)] = 1.0;
        }
        self.run_levels(problem, n, true)?;
        Ok(&self.solution)
    }

    /// Solves with the top level given in closed form: `x1` = X_1* and the columns of `z1`
    /// span its null space (e.g. Eq. 16, `X_1* = [−D⁻¹h, 0, 0]`). `z1` need not be orthonormal:
    /// it is orthonormalized by a pivoted QR, dropping dependent columns (rank tolerance as
    /// for the levels). Every problem level is then bounded by the violation `(C X_1* − d)⁺`.
    pub fn solve_with_top(
        &mut self,
        problem: &HqpProblem,
        x1: &DVector<f64>,
        z1: &DMatrix<f64>,
    ) -> Result<&HqpSolution, HqpError> {
        self.check(problem)?;
        let n = self.vars;
        if x1.len() != n {
            return Err(HqpError::DimensionMismatch {
                what: "X_1*",
                expected: n,
                got: x1.len(),
            });
        }
        if z1.nrows() != n || z1.ncols() > n {
            return Err(HqpError::DimensionMismatch {
                what: "Z_1 (rows; at most as many columns)",
                expected: n,
                got: z1.nrows(),
            });
        }
        if x1
            .as_slice()
            .iter()
            .chain(z1.as_slice())
            .any(|v| !v.is_finite())
        {
            return Err(HqpError::NonFinite("closed-form top level"));
        }
        let r1 = z1.ncols();
        let ws = &mut self.ws;
        ws.mt.view_mut((0, 0), (n, r1)).copy_from(z1);
        householder_qr(&mut ws.mt, n, r1, &mut ws.tau, Some(&mut ws.perm));
        let rank = rank_of(&ws.mt, r1.min(n), self.settings.rank_tol);
        form_q(&ws.mt, n, r1.min(n), &ws.tau, &mut ws.z, rank);
        self.solution.x.copy_from(x1);
        self.run_levels(problem, rank, false)?;
        Ok(&self.solution)
    }

    fn check(&self, problem: &HqpProblem) -> Result<(), HqpError> {
        let mismatch = |what, expected, got| HqpError::DimensionMismatch {
            what,
            expected,
            got,
        };
        if problem.vars() != self.vars {
            return Err(mismatch("variables", self.vars, problem.vars()));
        }
        if problem.inequalities() != self.ineqs {
            return Err(mismatch(
                "inequality rows",
                self.ineqs,
                problem.inequalities(),
            ));
        }
        if problem.tasks().len() != self.task_count {
            return Err(mismatch("tasks", self.task_count, problem.tasks().len()));
        }
        for t in problem.tasks() {
            // Slices, not nalgebra's strided iterators: this runs over every entry each tick.
            if t.a()
                .as_slice()
                .iter()
                .chain(t.b().as_slice())
                .any(|v| !v.is_finite())
            {
                return Err(HqpError::NonFinite("task rows"));
            }
        }
        let (c, d) = (problem.c().as_slice(), problem.d().as_slice());
        if c.iter().any(|v| !v.is_finite()) || d.iter().any(|v| v.is_nan()) {
            return Err(HqpError::NonFinite("inequality rows"));
        }
        Ok(())
    }

    fn run_levels(
        &mut self,
        problem: &HqpProblem,
        mut r: usize,
        soft_first: bool,
    ) -> Result<(), HqpError> {
        let (n, m) = (self.vars, self.ineqs);
        let (c, d) = (problem.c(), problem.d());
        for (t, col) in c.as_slice().chunks_exact(m.max(1)).enumerate() {
            for (row, &v) in col.iter().enumerate() {
                self.ws.ct[(t, row)] = v;
            }
        }
        update_cx(&mut self.ws, d, &self.solution.x);
        for li in 0..self.levels.len() {
            let start = Instant::now();
            let soft_all = soft_first && li == 0;
            let level = &self.levels[li];
            let ws = &mut self.ws;
            let x = &mut self.solution.x;
            // Stack the level's enabled rows: A, e = b − A x.
            let mut p = 0;
            for &ti in &level.tasks {
                let t = &problem.tasks()[ti];
                if !t.enabled() {
                    continue;
                }
                for row in 0..t.rows() {
                    let mut ax = 0.0;
                    for k in 0..n {
                        ws.a[(p, k)] = t.a()[(row, k)];
                        ax += t.a()[(row, k)] * x[k];
                    }
                    ws.b[p] = t.b()[row];
                    ws.e[p] = t.b()[row] - ax;
                    p += 1;
                }
            }
            let mut report = LevelReport {
                priority: level.priority,
                rows: p,
                null_dim_in: r,
                null_space_exhausted: r == 0,
                ..LevelReport::default()
            };
            if r > 0 {
                // Mᵀ = (A Z)ᵀ, r × p; pivoted QR gives rank, null space and the LS factor.
                matmul(&mut ws.am, &ws.a, &ws.z, p, n, r);
                for i in 0..r {
                    for row in 0..p {
                        ws.mt[(i, row)] = ws.am[(row, i)];
                    }
                }
                let nref = r.min(p);
                householder_qr(&mut ws.mt, r, p, &mut ws.tau, Some(&mut ws.perm));
                let k = rank_of(&ws.mt, nref, self.settings.rank_tol);
                form_q(&ws.mt, r, nref, &ws.tau, &mut ws.qm, r);
                // L = M Q[:, :k] (p × k): L[perm[j], i] = R[i, j].
                for i in 0..k {
                    for row in 0..p {
                        ws.l[(row, i)] = 0.0;
                    }
                    for j in i..p {
                        ws.l[(ws.perm[j], i)] = ws.mt[(i, j)];
                    }
                }
                householder_qr(&mut ws.l, p, k, &mut ws.tau_l, None);
                ws.el.rows_mut(0, p).copy_from(&ws.e.rows(0, p));
                apply_qt(&ws.l, p, k, &ws.tau_l, &mut ws.el);
                // ZQ = Z Q (n × r), GQ = C ZQ, h = d − C x.
                matmul(&mut ws.zq, &ws.z, &ws.qm, n, r, r);
                matmul(&mut ws.gq, c, &ws.zq, m, n, r);
                let mut ns = 0;
                for row in 0..m {
                    ws.slack_col[row] = NONE;
                    if !d[row].is_finite() {
                        continue;
                    }
                    ws.h[row] = d[row] - ws.cx[row];
                    let gn: f64 = (0..r).map(|j| ws.gq[(row, j)].powi(2)).sum();
                    if gn.sqrt() <= f64::EPSILON {
                        ws.h[row] = f64::INFINITY; // this level cannot move the row
                        continue;
                    }
                    if soft_all || ws.h[row] < -self.settings.feasibility_tol {
                        ws.slack_col[row] = r + ns;
                        ns += 1;
                    }
                }
                let nv = r + ns;
                zero_columns(&mut ws.qp_r, nv, nv);
                let nc_max = ws.qp_n.nrows();
                zero_columns(&mut ws.qp_n, nv, nc_max);
                ws.qp_c.as_mut_slice()[..nv].fill(0.0);
                for j in 0..k {
                    for i in 0..=j {
                        ws.qp_r[(i, j)] = ws.l[(i, j)];
                    }
                    ws.qp_c[j] = ws.el[j];
                }
                let sqrt_eps = self.settings.regularization.sqrt();
                for i in k..r {
                    ws.qp_r[(i, i)] = sqrt_eps;
                }
                for i in r..nv {
                    ws.qp_r[(i, i)] = 1.0;
                }
                let mut nc = 0;
                for row in 0..m {
                    ws.local_of[row] = NONE;
                    ws.local_of[m + row] = NONE;
                    if !ws.h[row].is_finite() || !d[row].is_finite() {
                        continue;
                    }
                    for j in 0..r {
                        ws.qp_n[(nc, j)] = ws.gq[(row, j)];
                    }
                    let sc = ws.slack_col[row];
                    if sc == NONE {
                        // Hard row: its violation may not grow (here it is ≤ feasibility_tol).
                        ws.qp_s[nc] = ws.h[row].max(0.0);
                    } else {
                        ws.qp_n[(nc, sc)] = -1.0;
                        ws.qp_s[nc] = ws.h[row];
                    }
                    ws.ids[nc] = row;
                    ws.local_of[row] = nc;
                    nc += 1;
                    if sc != NONE && !soft_all {
                        // v_j ≤ (C_j x_{i−1}* − d_j)⁺: no more violation than accepted above.
                        ws.qp_n[(nc, sc)] = 1.0;
                        ws.qp_s[nc] = -ws.h[row];
                        ws.ids[nc] = m + row;
                        ws.local_of[m + row] = nc;
                        nc += 1;
                    }
                }
                ws.active.clear();
                for &id in &self.warm[li] {
                    if ws.local_of[id] != NONE {
                        ws.active.push(ws.local_of[id]);
                    }
                }
                let qp = LsQp {
                    r: ws.qp_r.view((0, 0), (nv, nv)),
                    c: ws.qp_c.rows(0, nv),
                    n: ws.qp_n.view((0, 0), (nc, nv)),
                    s: ws.qp_s.rows(0, nc),
                };
                // u = 0 (X_{i−1}*) is feasible for every level, so a backend failure — in
                // exact arithmetic impossible, in floating point seen near kinematic
                // singularities — leaves the level at X_{i−1}* and flags it, instead of
                // failing the whole tick.
                let stats =
                    match self
                        .backend
                        .solver()
                        .solve(&qp, &mut ws.active, ws.y.rows_mut(0, nv))
                    {
                        Ok(stats) => stats,
                        Err(error) => {
                            report.failed = Some(error);
                            ws.y.fill(0.0);
                            ws.active.clear();
                            QpStats::default()
                        }
                    };
                let warm = &mut self.warm[li];
                warm.clear();
                warm.extend(ws.active.iter().map(|&a| ws.ids[a]));
                // X_i* = X_{i−1}* + Z_{i−1} u (Eq. 10); Z_i = Z_{i−1} Q[:, k..r].
                x.gemv(1.0, &ws.zq.view((0, 0), (n, r)), &ws.y.rows(0, r), 1.0);
                for j in k..r {
                    for i in 0..n {
                        ws.z[(i, j - k)] = ws.zq[(i, j)];
                    }
                }
                report.rank = k;
                report.rank_deficient = k < p;
                report.slack_rows = ns;
                report.active_constraints = ws.active.len();
                report.active_set_changes = stats.active_set_changes;
                report.iterations = stats.iterations;
                r -= k;
            } else {
                report.rank_deficient = p > 0;
            }
            // Residual and slack at the level's solution.
            let mut res2 = 0.0;
            for row in 0..p {
                let ax: f64 = (0..n).map(|k| ws.a[(row, k)] * x[k]).sum();
                res2 += (ws.b[row] - ax).powi(2);
            }
            update_cx(ws, d, x);
            let mut slack2 = 0.0;
            for row in 0..m {
                if d[row].is_finite() {
                    slack2 += (ws.cx[row] - d[row]).max(0.0).powi(2);
                }
            }
            report.residual = res2.sqrt();
            report.slack_norm = slack2.sqrt();
            report.objective = res2 + slack2;
            report.time = start.elapsed();
            self.solution.levels[li] = report;
        }
        Ok(())
    }
}

/// Zeroes the leading `rows` entries of the first `cols` columns of `m`.
fn zero_columns(m: &mut DMatrix<f64>, cols: usize, rows: usize) {
    let ld = m.nrows();
    for col in m.as_mut_slice().chunks_exact_mut(ld.max(1)).take(cols) {
        col[..rows].fill(0.0);
    }
}

/// `ws.cx = C x` on the rows with a finite `d` (each a dot product in column order).
fn update_cx(ws: &mut Workspace, d: &DVector<f64>, x: &DVector<f64>) {
    let n = ws.ct.nrows();
    for (row, col) in ws.ct.as_slice().chunks_exact(n.max(1)).enumerate() {
        if d[row].is_finite() {
            ws.cx[row] = col.iter().zip(x.as_slice()).map(|(c, x)| c * x).sum();
        }
    }
}

/// Numerical rank from the diagonal of a pivoted QR: `|R_kk| > tol · max(1, |R_00|)`.
fn rank_of(r: &DMatrix<f64>, nref: usize, tol: f64) -> usize {
    if nref == 0 {
        return 0;
    }
    let thresh = tol * r[(0, 0)].abs().max(1.0);
    (0..nref).take_while(|&i| r[(i, i)].abs() > thresh).count()
}
