//! [`RobotModel`] and the [`ModelTerms`] one call fills: everything Eq. 12 and Table 1 need for
//! one control tick.

use super::bias::bias_force;
use super::com::center_of_mass;
use super::jacobians::{angular_jacobian, point_jacobian, point_jdot_qdot};
use super::kinematics::Kinematics;
use super::mass_matrix::mass_matrix;
use super::tree::{Foot, PlanarTree, dof};
use super::{Jacobian2, Matrix7, RowVector7, Vector7};
use crate::params::{RobotParams, RobotParamsError};
use nalgebra::Vector2;
use std::fmt;

/// Position, velocity, Jacobian and J̇ q̇ of a tracked point (a foot or the CoM), world x–z.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointTerms {
    /// Position (x, z), m.
    pub position: Vector2<f64>,
    /// Velocity J q̇, m/s.
    pub velocity: Vector2<f64>,
    /// Jacobian J(q), 2×7.
    pub jacobian: Jacobian2,
    /// J̇(q, q̇) q̇, m/s² (the point's acceleration when q̈ = 0).
    pub jdot_qdot: Vector2<f64>,
}

/// The upper-body posture task (Table 1, priority 4): the torso's world pitch angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PostureTerms {
    /// Torso pitch, rad.
    pub angle: f64,
    /// Torso pitch rate, rad/s.
    pub rate: f64,
    /// Jacobian J_posture, 1×7.
    pub jacobian: RowVector7,
    /// J̇_posture q̇ (always 0: the pitch is a generalized coordinate).
    pub jdot_qdot: f64,
}

/// Dynamics and task terms of the biped at one state (Eq. 12, Table 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelTerms {
    /// Joint-space inertia D(q), 7×7, symmetric positive definite.
    pub mass_matrix: Matrix7,
    /// Bias h(q, q̇): Coriolis, centrifugal and gravity forces, 7.
    pub bias: Vector7,
    /// Selection B, 7×7: identity on the actuated joints, zero on the floating base.
    pub selection: Matrix7,
    /// Feet, indexed by [`Foot::index`].
    pub feet: [PointTerms; 2],
    /// Whole-body centre of mass.
    pub com: PointTerms,
    /// The hip (the floating base's origin, where both thighs hang), world x–z.
    pub hip: Vector2<f64>,
    /// Torso posture.
    pub posture: PostureTerms,
    /// Total angular momentum about the hip (about +y), kg·m²/s: the generalized momentum
    /// (D q̇) of the base pitch, which turns the whole robot rigidly about the hip.
    pub hip_angular_momentum: f64,
    /// Knee angle and rate of each leg (rad, rad/s; > 0 flexed), indexed by [`Foot::index`].
    pub knees: [(f64, f64); 2],
}

impl PointTerms {
    fn zeros() -> Self {
        Self {
            position: Vector2::zeros(),
            velocity: Vector2::zeros(),
            jacobian: Jacobian2::zeros(),
            jdot_qdot: Vector2::zeros(),
        }
    }
}

impl Default for ModelTerms {
    fn default() -> Self {
        let mut selection = Matrix7::zeros();
        for j in dof::ACTUATED {
            selection[(j, j)] = 1.0;
        }
        Self {
            mass_matrix: Matrix7::zeros(),
            bias: Vector7::zeros(),
            selection,
            feet: [PointTerms::zeros(); 2],
            com: PointTerms::zeros(),
            hip: Vector2::zeros(),
            posture: PostureTerms {
                angle: 0.0,
                rate: 0.0,
                jacobian: RowVector7::zeros(),
                jdot_qdot: 0.0,
            },
            hip_angular_momentum: 0.0,
            knees: [(0.0, 0.0); 2],
        }
    }
}

impl ModelTerms {
    /// The terms of one foot.
    pub fn foot(&self, foot: Foot) -> &PointTerms {
        &self.feet[foot.index()]
    }

    /// The terms after moving the floating base by `offset` (x, z) and adding `velocity` to its
    /// (ẋ, ż): D, h, B, the Jacobians and J̇q̇ do not depend on the base's position or linear
    /// velocity (translation and Galilean invariance), so only the points' positions and
    /// velocities change. One model evaluation at the hip-relative state thus serves both the
    /// estimator and the whole-body controller.
    pub fn translate(&mut self, offset: Vector2<f64>, velocity: Vector2<f64>) {
        self.hip_angular_momentum += self.mass() * cross(self.com.position - self.hip, velocity);
        for point in self.feet.iter_mut().chain(std::iter::once(&mut self.com)) {
            point.position += offset;
            point.velocity += velocity;
        }
        self.hip += offset;
    }

    /// Total mass, kg (D's translational diagonal).
    pub fn mass(&self) -> f64 {
        self.mass_matrix[(dof::X, dof::X)]
    }

    /// Angular momentum about the CoM (about +y), kg·m²/s: what the torso's and the legs'
    /// motion relative to the CoM carry.
    pub fn centroidal_angular_momentum(&self) -> f64 {
        let momentum = self.mass() * self.com.velocity;
        self.hip_angular_momentum + cross(self.hip - self.com.position, momentum)
    }
}

/// The y component of the planar cross product r × v (r, v in world x–z): r_z v_x − r_x v_z.
fn cross(r: Vector2<f64>, v: Vector2<f64>) -> f64 {
    r.y * v.x - r.x * v.y
}

/// Why a model could not be built or evaluated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ModelError {
    /// The robot parameters are invalid.
    InvalidParams(RobotParamsError),
    /// q or q̇ holds a NaN or infinity (`velocity` tells which vector, `index` which entry).
    NonFiniteState { velocity: bool, index: usize },
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidParams(e) => write!(f, "invalid robot model: {e}"),
            Self::NonFiniteState { velocity, index } => {
                let v = if *velocity { "q̇" } else { "q" };
                write!(f, "state {v}[{index}] is not finite")
            }
        }
    }
}

impl std::error::Error for ModelError {}

impl From<RobotParamsError> for ModelError {
    fn from(e: RobotParamsError) -> Self {
        Self::InvalidParams(e)
    }
}

/// The planar 7-DoF rigid-body model of the biped, built from [`RobotParams`] (no MJCF).
#[derive(Debug, Clone, PartialEq)]
pub struct RobotModel {
    params: RobotParams,
    tree: PlanarTree,
}

impl RobotModel {
    /// Builds the model; fails if the parameters are invalid.
    pub fn new(params: &RobotParams) -> Result<Self, ModelError> {
        params.validate()?;
        Ok(Self {
            params: *params,
            tree: PlanarTree::new(params),
        })
    }

    /// The parameters the model was built from.
    pub fn params(&self) -> &RobotParams {
        &self.params
    }

    /// Fills `out` with D, h, B and the foot, CoM and posture terms at (q, q̇). Does not
    /// allocate. On error `out` is left unchanged.
    pub fn compute(
        &self,
        q: &Vector7,
        qd: &Vector7,
        out: &mut ModelTerms,
    ) -> Result<(), ModelError> {
        check_finite(q, false)?;
        check_finite(qd, true)?;
        let kin = Kinematics::compute(&self.tree, q, qd);
        mass_matrix(&self.tree, &kin, &mut out.mass_matrix);
        bias_force(&self.tree, &kin, self.params.gravity, &mut out.bias);
        for (terms, (node, local)) in out.feet.iter_mut().zip(&self.tree.feet) {
            let p = kin.point(*node, local);
            terms.position = p;
            terms.velocity = kin.point_velocity(*node, &p);
            terms.jacobian = point_jacobian(&self.tree, &kin, *node, &p);
            terms.jdot_qdot = point_jdot_qdot(&kin, *node, &p);
        }
        center_of_mass(&self.tree, &kin, &mut out.com);
        out.hip = Vector2::new(q[dof::X], q[dof::Z]);
        let torso = dof::PITCH;
        out.posture.angle = kin.angle[torso];
        out.posture.rate = kin.twist[torso][0];
        out.posture.jacobian = angular_jacobian(&self.tree, &kin, torso);
        out.posture.jdot_qdot = kin.bias_accel[torso][0];
        out.hip_angular_momentum = out.mass_matrix.row(torso).dot(&qd.transpose());
        out.knees = [dof::KNEE_R, dof::KNEE_L].map(|j| (q[j], qd[j]));
        out.selection.fill(0.0);
        for j in dof::ACTUATED {
            out.selection[(j, j)] = 1.0;
        }
        Ok(())
    }

    /// [`compute`](Self::compute) into a fresh [`ModelTerms`].
    pub fn terms(&self, q: &Vector7, qd: &Vector7) -> Result<ModelTerms, ModelError> {
        let mut out = ModelTerms::default();
        self.compute(q, qd, &mut out)?;
        Ok(out)
    }
}

fn check_finite(v: &Vector7, velocity: bool) -> Result<(), ModelError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(ModelError::NonFiniteState { velocity, index }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn selection_is_identity_on_the_actuated_joints_only() {
        let m = RobotModel::new(&RobotParams::table2()).unwrap();
        let t = m.terms(&Vector7::zeros(), &Vector7::zeros()).unwrap();
        let b = Vector7::from([0., 0., 0., 1., 1., 1., 1.]);
        assert_eq!(t.selection, Matrix7::from_diagonal(&b));
        assert_eq!(
            t.posture.jacobian,
            RowVector7::from_row_slice(&[0., 0., 1., 0., 0., 0., 0.])
        );
    }

    #[test]
    fn straight_standing_pose_puts_the_feet_one_leg_length_below_the_hip() {
        let p = RobotParams::table2();
        let m = RobotModel::new(&p).unwrap();
        let q = Vector7::from([0.3, 0.6, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let t = m.terms(&q, &Vector7::zeros()).unwrap();
        for foot in Foot::BOTH {
            let f = t.foot(foot).position;
            assert!((f - Vector2::new(0.3, 0.6 - p.leg_length())).norm() < 1e-15);
        }
        // Bent knee (hip -θ, knee 2θ): the foot is straight under the hip, knee forward.
        let th: f64 = 0.3;
        let q = Vector7::from([0.0, 0.6, 0.0, -th, 2.0 * th, -th, 2.0 * th]);
        let t = m.terms(&q, &Vector7::zeros()).unwrap();
        let f = t.foot(Foot::Right).position;
        assert!(f.x.abs() < 1e-15 && (f.y - (0.6 - p.leg_length() * th.cos())).abs() < 1e-15);
    }

    #[test]
    fn translating_the_base_equals_evaluating_there() {
        let m = RobotModel::new(&RobotParams::table2()).unwrap();
        let q = Vector7::from([0.0, 0.0, 0.1, -0.4, 0.7, -0.2, 0.9]);
        let qd = Vector7::from([0.0, 0.0, 0.5, 1.5, -2.0, 0.7, 3.0]);
        let (offset, velocity) = (Vector2::new(1.3, 0.46), Vector2::new(0.3, -0.1));
        let mut moved = m.terms(&q, &qd).unwrap();
        moved.translate(offset, velocity);
        let mut q2 = q;
        let mut qd2 = qd;
        (q2[0], q2[1], qd2[0], qd2[1]) = (offset.x, offset.y, velocity.x, velocity.y);
        let there = m.terms(&q2, &qd2).unwrap();
        assert!((moved.mass_matrix - there.mass_matrix).amax() < 1e-12);
        assert!((moved.bias - there.bias).amax() < 1e-12);
        for (a, b) in moved
            .feet
            .iter()
            .chain([&moved.com])
            .zip(there.feet.iter().chain([&there.com]))
        {
            assert!((a.position - b.position).amax() < 1e-12);
            assert!((a.velocity - b.velocity).amax() < 1e-12);
            assert!((a.jacobian - b.jacobian).amax() < 1e-12);
            assert!((a.jdot_qdot - b.jdot_qdot).amax() < 1e-12);
        }
        assert_eq!(moved.posture, there.posture);
        let (a, b) = (moved.hip_angular_momentum, there.hip_angular_momentum);
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }

    #[test]
    fn non_finite_states_and_bad_params_are_errors() {
        let m = RobotModel::new(&RobotParams::table2()).unwrap();
        let mut out = ModelTerms::default();
        let mut q = Vector7::zeros();
        q[4] = f64::NAN;
        assert_eq!(
            m.compute(&q, &Vector7::zeros(), &mut out),
            Err(ModelError::NonFiniteState {
                velocity: false,
                index: 4
            })
        );
        let mut qd = Vector7::zeros();
        qd[0] = f64::INFINITY;
        assert_eq!(
            m.compute(&Vector7::zeros(), &qd, &mut out),
            Err(ModelError::NonFiniteState {
                velocity: true,
                index: 0
            })
        );
        assert_eq!(out, ModelTerms::default());
        let mut p = RobotParams::table2();
        p.torso.inertia = 0.0;
        assert!(matches!(
            RobotModel::new(&p),
            Err(ModelError::InvalidParams(_))
        ));
    }
}
