//! The whole-body controller (paper §3.3–3.4): Table 1's task stack on X = [q̈ (7), τ (7),
//! F (4)], task-space PD (Eqs. 13–14), torque limits and friction cones (Eq. 15), solved by the
//! hierarchical QP of [`crate::hqp`] with the dynamics level in closed form (Eq. 16).
//!
//! The closed-form top level: with τ = 0 and F = 0, D q̈ + h = 0 gives X₁* = [−D⁻¹h, 0, 0];
//! its null space is spanned by one column per actuated torque, [D⁻¹Bₖ; eₖ; 0], and one per
//! contact-force component, [D⁻¹Jᵀₖ; 0; eₖ]. The floating-base entries of τ thus stay exactly
//! 0 (B has zero rows there), so they need no inequality rows. Priorities below it, as Table 1
//! has them: contact (stance feet J q̈ = −J̇q̇; swing foot F = 0), CoM, then swing foot *and*
//! posture in one level (Table 1 gives both priority 4), and optionally torque smoothing
//! ‖τ − τ_prev‖² (§4.2). One level for the two matters: in single support the 4 torques and 2
//! contact forces leave, after contact and CoM, exactly the 2 directions the swing foot needs,
//! so a separate posture level below it would have no freedom left and the torso would be free
//! to absorb the swing leg's angular momentum. In one level the two trade off in least squares,
//! the posture row scaled by [`WbcParams::posture_weight`].

use crate::hqp::{HqpError, HqpProblem, HqpSettings, HqpSolver, LevelReport, QpBackend, TaskId};
use crate::model::{Foot, ModelTerms, NV, dof};
use crate::params::{PdGains, RobotParams, TaskGains};
use nalgebra::{DMatrix, DVector, Vector2};
use std::fmt;

/// Number of decision variables: q̈ (7), τ (7), F (2 per foot).
pub const VARS: usize = 18;
const TAU: usize = NV;
const FORCE: usize = 2 * NV;
/// Columns of the closed-form top level's null space: 4 torques and 4 force components.
const TOP_NULL: usize = 8;
/// Inequality rows: ±τ for 4 joints, and per foot F_x ≤ μF_z, −F_x ≤ μF_z, F_z ≥ 0.
const INEQUALITIES: usize = 8 + 6;

/// A point task's reference: position, velocity and feed-forward acceleration (Eq. 13).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PointReference {
    pub position: Vector2<f64>,
    pub velocity: Vector2<f64>,
    pub acceleration: Vector2<f64>,
}

/// What the controller asks of the body this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WbcCommand {
    /// Which feet are in stance (contact level); a foot not in stance carries no force.
    pub stance: [bool; 2],
    /// CoM reference (world x–z).
    pub com: PointReference,
    /// Swing foot and its reference, in single support.
    pub swing: Option<(Foot, PointReference)>,
    /// Torso pitch reference: angle, rate, acceleration.
    pub posture: [f64; 3],
}

/// The controller's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WbcParams {
    pub gains: TaskGains,
    /// |τ| limit of the 4 actuated joints, N·m (Eq. 15).
    pub torque_limit: f64,
    /// Friction coefficient μ (Eq. 15).
    pub friction: f64,
    /// Weight of the posture row against the swing-foot rows in their shared level
    /// (rad/s² against m/s²).
    pub posture_weight: f64,
    /// Adds the lowest-priority ‖τ_{k+1} − τ_k‖² level (§4.2).
    pub torque_smoothing: bool,
    pub backend: QpBackend,
}

impl WbcParams {
    /// Table 3's gains, and the robot's torque limit and friction.
    pub fn for_robot(robot: &RobotParams) -> Self {
        Self {
            gains: TaskGains::default(),
            torque_limit: robot.torque_limit,
            friction: robot.friction,
            posture_weight: 1.0,
            torque_smoothing: false,
            backend: QpBackend::default(),
        }
    }
}

/// The result of one tick.
#[derive(Debug, Clone, PartialEq)]
pub struct WbcOutput {
    /// Torques of [hip_r, knee_r, hip_l, knee_l], N·m.
    pub torque: [f64; 4],
    /// Generalized accelerations q̈ of the solution.
    pub qdd: [f64; NV],
    /// Contact forces [F_rx, F_rz, F_lx, F_lz], N.
    pub force: [f64; 4],
    /// The task accelerations P̈* asked of CoM and swing foot (after the CoM limit).
    pub com_accel: Vector2<f64>,
    pub swing_accel: Vector2<f64>,
}

/// Why a tick failed.
#[derive(Debug, Clone, PartialEq)]
pub enum WbcError {
    /// D(q) is not positive definite (a model or state fault).
    SingularInertia,
    /// The hierarchical QP failed.
    Hqp(HqpError),
}

impl fmt::Display for WbcError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WbcError::SingularInertia => write!(f, "inertia matrix D(q) is not positive definite"),
            WbcError::Hqp(e) => write!(f, "whole-body QP: {e}"),
        }
    }
}

impl std::error::Error for WbcError {}

struct Tasks {
    contact: TaskId,
    com: TaskId,
    swing: TaskId,
    posture: TaskId,
    smoothing: Option<TaskId>,
}

/// The whole-body controller; all memory is allocated in [`Wbc::new`].
pub struct Wbc {
    params: WbcParams,
    problem: HqpProblem,
    solver: HqpSolver,
    tasks: Tasks,
    x1: DVector<f64>,
    z1: DMatrix<f64>,
    output: WbcOutput,
}

/// Eq. 13: P̈* = k_p (P_d − P) + k_d (Ṗ_d − Ṗ) + P̈_d, per axis.
fn pd(
    gains: &PdGains<Vector2<f64>>,
    r: &PointReference,
    p: &Vector2<f64>,
    v: &Vector2<f64>,
) -> Vector2<f64> {
    gains.kp.component_mul(&(r.position - p))
        + gains.kd.component_mul(&(r.velocity - v))
        + r.acceleration
}

impl Wbc {
    /// A controller with `params`.
    pub fn new(params: WbcParams) -> Result<Self, WbcError> {
        let mut problem = HqpProblem::new(VARS, INEQUALITIES);
        let add = |p: &mut HqpProblem, name: &str, priority, rows| {
            p.add_task(name, priority, rows).map_err(WbcError::Hqp)
        };
        let contact = add(&mut problem, "contact", 0, 4)?;
        let com = add(&mut problem, "com", 1, 2)?;
        let swing = add(&mut problem, "swing_foot", 2, 2)?;
        let posture = add(&mut problem, "posture", 2, 1)?;
        let smoothing = if params.torque_smoothing {
            Some(add(&mut problem, "torque_smoothing", 3, 4)?)
        } else {
            None
        };
        let solver = HqpSolver::new(&problem, params.backend, HqpSettings::default());
        let mut wbc = Self {
            params,
            problem,
            solver,
            tasks: Tasks {
                contact,
                com,
                swing,
                posture,
                smoothing,
            },
            x1: DVector::zeros(VARS),
            z1: DMatrix::zeros(VARS, TOP_NULL),
            output: WbcOutput {
                torque: [0.0; 4],
                qdd: [0.0; NV],
                force: [0.0; 4],
                com_accel: Vector2::zeros(),
                swing_accel: Vector2::zeros(),
            },
        };
        wbc.write_constant_rows();
        Ok(wbc)
    }

    /// The settings.
    pub fn params(&self) -> &WbcParams {
        &self.params
    }

    /// The level reports of the last solve (residual, slack, active set, time per level).
    pub fn levels(&self) -> &[LevelReport] {
        &self.solver.solution().levels
    }

    /// Names of the levels, highest priority first.
    pub fn level_name(&self, i: usize) -> Option<&str> {
        self.solver.level_name(i)
    }

    /// Forgets the warm start and the smoothing reference.
    pub fn reset(&mut self) {
        self.solver.reset_warm_start();
        self.output.torque = [0.0; 4];
    }

    /// Rows that do not change from tick to tick: the torque limits, the friction cones and
    /// the torque-smoothing selection.
    fn write_constant_rows(&mut self) {
        let (c, d) = self.problem.inequalities_mut();
        c.fill(0.0);
        for (k, j) in dof::ACTUATED.into_iter().enumerate() {
            c[(2 * k, TAU + j)] = 1.0;
            c[(2 * k + 1, TAU + j)] = -1.0;
            d[2 * k] = self.params.torque_limit;
            d[2 * k + 1] = self.params.torque_limit;
        }
        let mu = self.params.friction;
        for foot in 0..2 {
            let (row, fx, fz) = (8 + 3 * foot, FORCE + 2 * foot, FORCE + 2 * foot + 1);
            c[(row, fx)] = 1.0;
            c[(row, fz)] = -mu;
            c[(row + 1, fx)] = -1.0;
            c[(row + 1, fz)] = -mu;
            c[(row + 2, fz)] = -1.0;
            d[row] = 0.0;
            d[row + 1] = 0.0;
            d[row + 2] = 0.0;
        }
        if let Some(id) = self.tasks.smoothing {
            let a = self.problem.task_mut(id).a_mut();
            a.fill(0.0);
            for (k, j) in dof::ACTUATED.into_iter().enumerate() {
                a[(k, TAU + j)] = 1.0;
            }
        }
    }

    /// One tick: builds the task rows from `terms` (the model at the estimated state) and
    /// `cmd`, solves the hierarchy and returns the joint torques.
    pub fn solve(&mut self, terms: &ModelTerms, cmd: &WbcCommand) -> Result<&WbcOutput, WbcError> {
        self.write_top_level(terms)?;
        self.write_contact(terms, cmd);
        self.write_com(terms, cmd);
        self.write_swing(terms, cmd);
        self.write_posture(terms, cmd);
        if let Some(id) = self.tasks.smoothing {
            let b = self.problem.task_mut(id).b_mut();
            for k in 0..4 {
                b[k] = self.output.torque[k];
            }
        }
        let x = &self
            .solver
            .solve_with_top(&self.problem, &self.x1, &self.z1)
            .map_err(WbcError::Hqp)?
            .x;
        for (k, j) in dof::ACTUATED.into_iter().enumerate() {
            self.output.torque[k] = x[TAU + j];
        }
        for i in 0..NV {
            self.output.qdd[i] = x[i];
        }
        for k in 0..4 {
            self.output.force[k] = x[FORCE + k];
        }
        Ok(&self.output)
    }

    /// Eq. 16: X₁* = [−D⁻¹h, 0, 0] and its null space Z₁ (see the module doc).
    fn write_top_level(&mut self, terms: &ModelTerms) -> Result<(), WbcError> {
        let chol = terms
            .mass_matrix
            .cholesky()
            .ok_or(WbcError::SingularInertia)?;
        let qdd0 = chol.solve(&(-terms.bias));
        self.x1.fill(0.0);
        self.x1.rows_mut(0, NV).copy_from(&qdd0);
        self.z1.fill(0.0);
        for (k, j) in dof::ACTUATED.into_iter().enumerate() {
            let mut e = crate::model::Vector7::zeros();
            e[j] = 1.0;
            self.z1.view_mut((0, k), (NV, 1)).copy_from(&chol.solve(&e));
            self.z1[(TAU + j, k)] = 1.0;
        }
        for foot in Foot::BOTH {
            let jac = &terms.foot(foot).jacobian;
            for axis in 0..2 {
                let col = 4 + 2 * foot.index() + axis;
                let jt = jac.row(axis).transpose();
                self.z1
                    .view_mut((0, col), (NV, 1))
                    .copy_from(&chol.solve(&jt));
                self.z1[(FORCE + 2 * foot.index() + axis, col)] = 1.0;
            }
        }
        Ok(())
    }

    /// Contact level: a stance foot does not accelerate (J q̈ = −J̇q̇), a swing foot carries
    /// no force (F = 0).
    fn write_contact(&mut self, terms: &ModelTerms, cmd: &WbcCommand) {
        let task = self.problem.task_mut(self.tasks.contact);
        let (a, b) = task_rows(task);
        for foot in Foot::BOTH {
            let f = terms.foot(foot);
            for axis in 0..2 {
                let row = 2 * foot.index() + axis;
                if cmd.stance[foot.index()] {
                    for i in 0..NV {
                        a[(row, i)] = f.jacobian[(axis, i)];
                    }
                    b[row] = -f.jdot_qdot[axis];
                } else {
                    a[(row, FORCE + row)] = 1.0;
                    b[row] = 0.0;
                }
            }
        }
    }

    /// CoM level (Eqs. 13–14), the task acceleration clamped to §4.1's limits.
    fn write_com(&mut self, terms: &ModelTerms, cmd: &WbcCommand) {
        let limit = self.params.gains.com_accel_limit;
        let raw = pd(
            &self.params.gains.com,
            &cmd.com,
            &terms.com.position,
            &terms.com.velocity,
        );
        let accel = Vector2::new(
            raw.x.clamp(-limit.x, limit.x),
            raw.y.clamp(-limit.y, limit.y),
        );
        self.output.com_accel = accel;
        let task = self.problem.task_mut(self.tasks.com);
        let (a, b) = task_rows(task);
        for axis in 0..2 {
            for i in 0..NV {
                a[(axis, i)] = terms.com.jacobian[(axis, i)];
            }
            b[axis] = accel[axis] - terms.com.jdot_qdot[axis];
        }
    }

    /// Swing-foot level (Eqs. 13–14); disabled in double support.
    fn write_swing(&mut self, terms: &ModelTerms, cmd: &WbcCommand) {
        let gains = self.params.gains.swing;
        let task = self.problem.task_mut(self.tasks.swing);
        let Some((foot, reference)) = cmd.swing else {
            task.set_enabled(false);
            self.output.swing_accel = Vector2::zeros();
            return;
        };
        task.set_enabled(true);
        let f = terms.foot(foot);
        let accel = pd(&gains, &reference, &f.position, &f.velocity);
        self.output.swing_accel = accel;
        let (a, b) = task_rows(task);
        for axis in 0..2 {
            for i in 0..NV {
                a[(axis, i)] = f.jacobian[(axis, i)];
            }
            b[axis] = accel[axis] - f.jdot_qdot[axis];
        }
    }

    /// Posture row: torso pitch (Eqs. 13–14), in the swing foot's level.
    fn write_posture(&mut self, terms: &ModelTerms, cmd: &WbcCommand) {
        let g = self.params.gains.posture;
        let p = &terms.posture;
        let [angle, rate, accel] = cmd.posture;
        let target = g.kp * (angle - p.angle) + g.kd * (rate - p.rate) + accel;
        let w = self.params.posture_weight;
        let task = self.problem.task_mut(self.tasks.posture);
        let (a, b) = task_rows(task);
        for i in 0..NV {
            a[(0, i)] = w * p.jacobian[(0, i)];
        }
        b[0] = w * (target - p.jdot_qdot);
    }
}

/// A task's A (zeroed) and b for rewriting in place.
fn task_rows(task: &mut crate::hqp::Task) -> (&mut DMatrix<f64>, &mut DVector<f64>) {
    let (a, b) = task.rows_mut();
    a.fill(0.0);
    (a, b)
}
