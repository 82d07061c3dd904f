//! The HQP formulation: prioritized equality tasks `A x = b` and the inequalities `C x ≤ d`
//! shared by all levels (Eq. 8). Storage is allocated when a task is added; a controller
//! rewrites the rows in place every tick.

use nalgebra::{DMatrix, DVector};

use super::HqpError;

/// A prioritized equality task `A x = b` (one block `A_eq^i`, `b_eq^i` of Eq. 8).
/// Priority 0 is the highest; tasks of equal priority are stacked into one level.
#[derive(Debug, Clone)]
pub struct Task {
    name: String,
    priority: u32,
    enabled: bool,
    a: DMatrix<f64>,
    b: DVector<f64>,
}

impl Task {
    /// The task's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The task's priority (0 = highest).
    pub fn priority(&self) -> u32 {
        self.priority
    }
    /// Whether the task takes part in the solve (e.g. a swing-foot task in double support).
    pub fn enabled(&self) -> bool {
        self.enabled
    }
    /// Includes or excludes the task without reallocating.
    pub fn set_enabled(&mut self, enabled: bool) {
        self.enabled = enabled;
    }
    /// `A` (rows × variables).
    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }
    /// `b` (rows).
    pub fn b(&self) -> &DVector<f64> {
        &self.b
    }
    /// `A` for in-place update.
    pub fn a_mut(&mut self) -> &mut DMatrix<f64> {
        &mut self.a
    }
    /// `b` for in-place update.
    pub fn b_mut(&mut self) -> &mut DVector<f64> {
        &mut self.b
    }
    /// `A` and `b` together for in-place update.
    pub fn rows_mut(&mut self) -> (&mut DMatrix<f64>, &mut DVector<f64>) {
        (&mut self.a, &mut self.b)
    }
    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.b.len()
    }
}

/// Handle of a task in an [`HqpProblem`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TaskId(usize);

/// The whole problem: `n` variables, the tasks, and the `m` shared inequality rows `C x ≤ d`
/// (Eq. 8). A row with `d_j = +∞` is unused.
#[derive(Debug, Clone)]
pub struct HqpProblem {
    vars: usize,
    tasks: Vec<Task>,
    c: DMatrix<f64>,
    d: DVector<f64>,
}

impl HqpProblem {
    /// A problem of `vars` variables and `inequalities` rows (all unused, `d = +∞`).
    pub fn new(vars: usize, inequalities: usize) -> Self {
        Self {
            vars,
            tasks: Vec::new(),
            c: DMatrix::zeros(inequalities, vars),
            d: DVector::from_element(inequalities, f64::INFINITY),
        }
    }

    /// Adds a task of `rows` rows (zero-initialized) at `priority` (0 = highest).
    pub fn add_task(
        &mut self,
        name: impl Into<String>,
        priority: u32,
        rows: usize,
    ) -> Result<TaskId, HqpError> {
        if rows == 0 {
            return Err(HqpError::EmptyTask(name.into()));
        }
        self.tasks.push(Task {
            name: name.into(),
            priority,
            enabled: true,
            a: DMatrix::zeros(rows, self.vars),
            b: DVector::zeros(rows),
        });
        Ok(TaskId(self.tasks.len() - 1))
    }

    /// Number of variables.
    pub fn vars(&self) -> usize {
        self.vars
    }
    /// Number of inequality rows.
    pub fn inequalities(&self) -> usize {
        self.d.len()
    }
    /// All tasks in insertion order.
    pub fn tasks(&self) -> &[Task] {
        &self.tasks
    }
    /// All tasks for in-place update.
    pub fn tasks_mut(&mut self) -> &mut [Task] {
        &mut self.tasks
    }
    /// One task. Panics if `id` comes from another problem.
    pub fn task(&self, id: TaskId) -> &Task {
        &self.tasks[id.0]
    }
    /// One task for in-place update. Panics if `id` comes from another problem.
    pub fn task_mut(&mut self, id: TaskId) -> &mut Task {
        &mut self.tasks[id.0]
    }
    /// `C` (inequalities × variables).
    pub fn c(&self) -> &DMatrix<f64> {
        &self.c
    }
    /// `d` (inequalities).
    pub fn d(&self) -> &DVector<f64> {
        &self.d
    }
    /// `C` and `d` for in-place update.
    pub fn inequalities_mut(&mut self) -> (&mut DMatrix<f64>, &mut DVector<f64>) {
        (&mut self.c, &mut self.d)
    }

    /// Largest violation `max_j (C_j x − d_j)⁺` of the inequalities at `x`.
    pub fn max_violation(&self, x: &DVector<f64>) -> f64 {
        (0..self.d.len())
            .filter(|&j| self.d[j].is_finite())
            .map(|j| {
                let cx: f64 = (0..self.vars).map(|k| self.c[(j, k)] * x[k]).sum();
                (cx - self.d[j]).max(0.0)
            })
            .fold(0.0, f64::max)
    }
}
