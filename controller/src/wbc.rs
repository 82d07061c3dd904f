//! The whole-body controller (paper §3.3–3.4): Table 1's task stack on X = [q̈ (7), τ (7),
//! F (4)], task-space PD (Eqs. 13–14), torque limits and friction cones (Eq. 15), solved by the
//! hierarchical QP of [`crate::hqp`] with the dynamics level in closed form (Eq. 16).
//!
//! The closed-form top level: with τ = 0 and F = 0, D q̈ + h = 0 gives X₁* = [−D⁻¹h, 0, 0];
//! its null space is spanned by one column per actuated torque, [D⁻¹Bₖ; eₖ; 0], and one per
//! contact-force component, [D⁻¹Jᵀₖ; 0; eₖ]. The floating-base entries of τ thus stay exactly
//! 0 (B has zero rows there), so they need no inequality rows.
//!
//! The levels below it: contact (stance feet J q̈ = −J̇q̇; a swing foot carries F = 0), CoM
//! height, torso posture, swing foot, CoM x, and optionally torque smoothing ‖τ − τ_prev‖²
//! (§4.2). The friction cones (Eq. 15) are those of level ground intersected with those of
//! ground tilted by each of the gait's two slope estimates, so a foot on a 21° ramp does not
//! slide (μ = 0.7 holds only tan(35° − 21°) = 0.25 of F_z forward there). Two more inequality
//! rows per knee keep it within its range ([`KneeRange`], not in the paper).
//!
//! The task order departs from Table 1 (contact, CoM, swing foot / posture), which a point-footed
//! robot cannot follow in single support: with no ankle torque the CoM's horizontal
//! acceleration is fixed by gravity's moment about the stance foot up to the rate of
//! centroidal angular momentum, which only the light torso (0.0165 kg·m² about the hip) and
//! the swing leg can supply. With the CoM x task above the posture, the WBC spins the torso to
//! hold it (measured in MuJoCo: 0.8 rad of pitch within 0.15 s of the first step) and the robot
//! falls. Below the swing foot, CoM x is exact in double support (two contacts leave the
//! freedom) and follows the SLIP's own pendulum dynamics in single support; the stance's CoM
//! velocity error is what the touchdown re-optimization and Eq. 5 correct (§2.4).

use crate::hqp::{HqpError, HqpProblem, HqpSettings, HqpSolver, LevelReport, QpBackend, TaskId};
use crate::knee_range::KneeRange;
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
/// Inequality rows: ±τ for 4 joints, per foot F_x ≤ μF_z, −F_x ≤ μF_z, F_z ≥ 0, and per knee
/// its acceleration's two bounds ([`KneeRange`]).
const INEQUALITIES: usize = 8 + 6 + 4;
/// First of the knee-range rows.
const KNEE_ROWS: usize = 8 + 6;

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
    /// Estimated ground slopes along x under the stance feet, rad (positive rising ahead): the
    /// friction cones hold on ground tilted by either (and on level ground).
    pub slopes: [f64; 2],
    /// A recovery step: the knees keep to their range with the quick horizon
    /// ([`KneeRange::quick_horizon`]).
    pub quick_knees: bool,
}

/// The controller's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WbcParams {
    pub gains: TaskGains,
    /// |τ| limit of the 4 actuated joints, N·m (Eq. 15).
    pub torque_limit: f64,
    /// Friction coefficient μ (Eq. 15).
    pub friction: f64,
    /// Radius of the foot sphere, m: the contact constraint and the contact force act at the
    /// sphere's lowest point, which rolls, not at the model's foot point (its centre).
    pub foot_radius: f64,
    /// The range each knee is kept within.
    pub knee_range: KneeRange,
    /// Adds the lowest-priority ‖τ_{k+1} − τ_k‖² level (§4.2).
    pub torque_smoothing: bool,
    pub backend: QpBackend,
    pub hqp: HqpSettings,
}

impl WbcParams {
    /// Table 3's gains, and the robot's torque limit and friction.
    pub fn for_robot(robot: &RobotParams) -> Self {
        Self {
            gains: TaskGains::default(),
            torque_limit: robot.torque_limit,
            friction: robot.friction,
            foot_radius: robot.foot_radius,
            knee_range: KneeRange::default(),
            torque_smoothing: false,
            backend: QpBackend::default(),
            hqp: HqpSettings::default(),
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
    /// The levels whose QP failed this tick ([`crate::hqp::HqpSolution::failed_levels`]; bit 0
    /// is the contact level, the one below the closed-form dynamics): each kept the solution
    /// of the levels above it, so its task went untracked for the tick.
    pub failed_levels: u32,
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

#[derive(Debug, Clone)]
struct Tasks {
    contact: TaskId,
    com_z: TaskId,
    posture: TaskId,
    swing: TaskId,
    com_x: TaskId,
    smoothing: Option<TaskId>,
}

/// The whole-body controller; all memory is allocated in [`Wbc::new`].
#[derive(Debug, Clone)]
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
        let com_z = add(&mut problem, "com_z", 1, 1)?;
        let posture = add(&mut problem, "posture", 2, 1)?;
        let swing = add(&mut problem, "swing_foot", 3, 2)?;
        let com_x = add(&mut problem, "com_x", 4, 1)?;
        let smoothing = if params.torque_smoothing {
            Some(add(&mut problem, "torque_smoothing", 5, 4)?)
        } else {
            None
        };
        let solver = HqpSolver::new(&problem, params.backend, params.hqp);
        let mut wbc = Self {
            params,
            problem,
            solver,
            tasks: Tasks {
                contact,
                com_z,
                posture,
                swing,
                com_x,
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
                failed_levels: 0,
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

    /// Rows that do not change from tick to tick: the torque limits, the friction cones' F_x
    /// and F_z ≥ 0 entries (their μ is the slope's, [`Wbc::write_friction`]), the knee-range
    /// rows' q̈ entries (their bounds: [`Wbc::write_knee_range`]) and the torque-smoothing
    /// selection.
    fn write_constant_rows(&mut self) {
        let (c, d) = self.problem.inequalities_mut();
        c.fill(0.0);
        for (k, j) in dof::ACTUATED.into_iter().enumerate() {
            c[(2 * k, TAU + j)] = 1.0;
            c[(2 * k + 1, TAU + j)] = -1.0;
            d[2 * k] = self.params.torque_limit;
            d[2 * k + 1] = self.params.torque_limit;
        }
        for foot in 0..2 {
            let (row, fx, fz) = (8 + 3 * foot, FORCE + 2 * foot, FORCE + 2 * foot + 1);
            c[(row, fx)] = 1.0;
            c[(row + 1, fx)] = -1.0;
            c[(row + 2, fz)] = -1.0;
            d[row] = 0.0;
            d[row + 1] = 0.0;
            d[row + 2] = 0.0;
        }
        for (k, j) in [dof::KNEE_R, dof::KNEE_L].into_iter().enumerate() {
            c[(KNEE_ROWS + 2 * k, j)] = 1.0;
            c[(KNEE_ROWS + 2 * k + 1, j)] = -1.0;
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
        self.write_friction(cmd.slopes);
        self.write_knee_range(terms, cmd);
        if let Some(id) = self.tasks.smoothing {
            let b = self.problem.task_mut(id).b_mut();
            for k in 0..4 {
                b[k] = self.output.torque[k];
            }
        }
        let solution = self
            .solver
            .solve_with_top(&self.problem, &self.x1, &self.z1)
            .map_err(WbcError::Hqp)?;
        self.output.failed_levels = solution.failed_levels();
        let x = &solution.x;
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
        // Slice fills: nalgebra's `fill` walks a strided iterator, element by element.
        self.x1.as_mut_slice().fill(0.0);
        self.x1.rows_mut(0, NV).copy_from(&qdd0);
        self.z1.as_mut_slice().fill(0.0);
        for (k, j) in dof::ACTUATED.into_iter().enumerate() {
            let mut e = crate::model::Vector7::zeros();
            e[j] = 1.0;
            self.z1.view_mut((0, k), (NV, 1)).copy_from(&chol.solve(&e));
            self.z1[(TAU + j, k)] = 1.0;
        }
        let r = self.params.foot_radius;
        for foot in Foot::BOTH {
            for axis in 0..2 {
                let col = 4 + 2 * foot.index() + axis;
                let jt = crate::model::Vector7::from_fn(|i, _| {
                    contact_jacobian(terms, foot, r, axis, i)
                });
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
        let r = self.params.foot_radius;
        let task = self.problem.task_mut(self.tasks.contact);
        let (a, b) = task_rows(task);
        for foot in Foot::BOTH {
            let f = terms.foot(foot);
            for axis in 0..2 {
                let row = 2 * foot.index() + axis;
                if cmd.stance[foot.index()] {
                    for i in 0..NV {
                        a[(row, i)] = contact_jacobian(terms, foot, r, axis, i);
                    }
                    b[row] = -f.jdot_qdot[axis];
                } else {
                    a[(row, FORCE + row)] = 1.0;
                    b[row] = 0.0;
                }
            }
        }
    }

    /// CoM x and z levels (Eqs. 13–14), the task acceleration clamped to §4.1's limits.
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
        for (axis, id) in [self.tasks.com_x, self.tasks.com_z].into_iter().enumerate() {
            let (a, b) = task_rows(self.problem.task_mut(id));
            for i in 0..NV {
                a[(0, i)] = terms.com.jacobian[(axis, i)];
            }
            b[0] = accel[axis] - terms.com.jdot_qdot[axis];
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

    /// Friction cones (Eq. 15) for ground tilted by each of `slopes`, intersected with the
    /// level ground's: the forward limit is tan(atan μ − max(slopes, 0)), the backward one
    /// tan(atan μ − max(−slopes, 0)).
    fn write_friction(&mut self, slopes: [f64; 2]) {
        let cone = self.params.friction.atan();
        let up = slopes[0].max(slopes[1]).max(0.0);
        let down = (-slopes[0].min(slopes[1])).max(0.0);
        let forward = (cone - up).max(0.0).tan();
        let backward = (cone - down).max(0.0).tan();
        let (c, _) = self.problem.inequalities_mut();
        for foot in 0..2 {
            let (row, fz) = (8 + 3 * foot, FORCE + 2 * foot + 1);
            c[(row, fz)] = -forward;
            c[(row + 1, fz)] = -backward;
        }
    }

    /// Knee range ([`KneeRange::accel_bounds`]): `q̈ ≤ upper` and `−q̈ ≤ −lower` per knee.
    fn write_knee_range(&mut self, terms: &ModelTerms, cmd: &WbcCommand) {
        let range = self.params.knee_range;
        let (_, d) = self.problem.inequalities_mut();
        for (k, (q, qd)) in terms.knees.into_iter().enumerate() {
            let [lower, upper] = range.accel_bounds(q, qd, cmd.quick_knees);
            d[KNEE_ROWS + 2 * k] = upper;
            d[KNEE_ROWS + 2 * k + 1] = -lower;
        }
    }

    /// Posture level: torso pitch (Eqs. 13–14).
    fn write_posture(&mut self, terms: &ModelTerms, cmd: &WbcCommand) {
        let g = self.params.gains.posture;
        let p = &terms.posture;
        let [angle, rate, accel] = cmd.posture;
        let target = g.kp * (angle - p.angle) + g.kd * (rate - p.rate) + accel;
        let task = self.problem.task_mut(self.tasks.posture);
        let (a, b) = task_rows(task);
        for i in 0..NV {
            a[(0, i)] = p.jacobian[(0, i)];
        }
        b[0] = target - p.jdot_qdot;
    }
}

/// Row `axis` of the Jacobian of the material point at the bottom of `foot`'s sphere of radius
/// `r`: the centre's, plus ω_shank × (0, −r), i.e. −r ω_shank on x (ω_shank = pitch + hip +
/// knee rates of that leg). Its J̇q̇ differs from the centre's by ω² r on z, which is below
/// 0.1 m/s² at walking rates and neglected.
fn contact_jacobian(terms: &ModelTerms, foot: Foot, r: f64, axis: usize, i: usize) -> f64 {
    let centre = terms.foot(foot).jacobian[(axis, i)];
    let (hip, knee) = match foot {
        Foot::Right => (dof::HIP_R, dof::KNEE_R),
        Foot::Left => (dof::HIP_L, dof::KNEE_L),
    };
    if axis == 0 && (i == dof::PITCH || i == hip || i == knee) {
        centre - r
    } else {
        centre
    }
}

/// A task's A (zeroed) and b for rewriting in place.
fn task_rows(task: &mut crate::hqp::Task) -> (&mut DMatrix<f64>, &mut DVector<f64>) {
    let (a, b) = task.rows_mut();
    a.as_mut_slice().fill(0.0);
    (a, b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{RobotModel, Vector7};

    /// On both feet with a 0.5 N·m torque limit, far below what standing needs, the levels
    /// must clamp several torques at once; one active-set iteration cannot, and the output's
    /// bits are exactly the level reports' failures, in level order.
    #[test]
    fn failed_levels_are_the_level_reports_failures() {
        let robot = RobotParams::table2();
        let q = Vector7::from([-0.0264, 0.47, 0.0, -0.512, 0.765, -0.253, 0.765]);
        let terms = RobotModel::new(&robot)
            .unwrap()
            .terms(&q, &Vector7::zeros())
            .unwrap();
        let cmd = WbcCommand {
            stance: [true, true],
            com: PointReference {
                position: terms.com.position,
                ..Default::default()
            },
            swing: None,
            posture: [0.0; 3],
            slopes: [0.0; 2],
            quick_knees: false,
        };
        let mut params = WbcParams::for_robot(&robot);
        let mut wbc = Wbc::new(params).unwrap();
        assert_eq!(wbc.solve(&terms, &cmd).unwrap().failed_levels, 0);
        params.torque_limit = 0.5;
        params.hqp.active_set.max_iterations = 1;
        let mut wbc = Wbc::new(params).unwrap();
        let bits = wbc.solve(&terms, &cmd).unwrap().failed_levels;
        assert_eq!(wbc.level_name(0), Some("contact"));
        assert_ne!(bits & 1, 0, "the contact level: {bits:#b}");
        for (i, level) in wbc.levels().iter().enumerate() {
            assert_eq!(bits >> i & 1 == 1, level.failed.is_some(), "level {i}");
        }
        assert!(wbc.output.torque.iter().all(|t| t.is_finite()));
    }

    /// A swing knee straightening at 10 rad/s, 0.1 rad short of the range's end, toward a foot
    /// target out of reach below: the knee brakes at the range's bound, which a wide range
    /// leaves free.
    #[test]
    fn a_straightening_knee_brakes_at_its_range() {
        let robot = RobotParams::table2();
        let q = Vector7::from([0.0, 0.46, 0.0, -0.3, 0.6, -0.4, 0.2]);
        let qd = Vector7::from([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -10.0]);
        let terms = RobotModel::new(&robot).unwrap().terms(&q, &qd).unwrap();
        let foot = terms.foot(Foot::Left);
        let cmd = WbcCommand {
            stance: [true, false],
            com: PointReference {
                position: terms.com.position,
                velocity: terms.com.velocity,
                ..Default::default()
            },
            swing: Some((
                Foot::Left,
                PointReference {
                    position: foot.position - Vector2::new(0.0, 0.2),
                    velocity: foot.velocity,
                    acceleration: Vector2::new(0.0, -50.0),
                },
            )),
            posture: [0.0; 3],
            slopes: [0.0; 2],
            quick_knees: false,
        };
        let knee_accel = |range: KneeRange| {
            let mut params = WbcParams::for_robot(&robot);
            params.knee_range = range;
            let mut wbc = Wbc::new(params).unwrap();
            wbc.solve(&terms, &cmd).unwrap().qdd[dof::KNEE_L]
        };
        let range = KneeRange::default();
        let [lower, _] = range.accel_bounds(0.2, -10.0, false);
        let held = knee_accel(range);
        assert!(held >= lower - 1e-6, "{held} < {lower}");
        let wide = KneeRange {
            min: -3.0,
            max: 6.0,
            ..range
        };
        let free = knee_accel(wide);
        assert!(free < lower - 1.0, "{free} vs {lower}");
    }
}
