//! Point and angular Jacobians J(q) and the velocity-product terms J̇(q, q̇) q̇ (Eq. 14) of
//! body-fixed points, from a [`Kinematics`] pass.

use super::kinematics::Kinematics;
use super::spatial::{point_acceleration, point_velocity};
use super::tree::PlanarTree;
use super::{Jacobian2, RowVector7};
use nalgebra::Vector2;

/// Jacobian of the world point `p` fixed to `node`: column k is the velocity of p for a unit
/// rate of DoF k (zero for DoFs that do not move the node).
pub(crate) fn point_jacobian(
    tree: &PlanarTree,
    kin: &Kinematics,
    node: usize,
    p: &Vector2<f64>,
) -> Jacobian2 {
    let mut jac = Jacobian2::zeros();
    tree.for_each_support(node, |k| {
        jac.set_column(k, &point_velocity(&kin.subspace[k], p));
    });
    jac
}

/// J̇ q̇ of the world point `p` fixed to `node`: its acceleration when q̈ = 0.
pub(crate) fn point_jdot_qdot(kin: &Kinematics, node: usize, p: &Vector2<f64>) -> Vector2<f64> {
    point_acceleration(&kin.bias_accel[node], &kin.twist[node], p)
}

/// Jacobian of the world angle of `node` (1 for each hinge that rotates it). Its J̇ q̇ is 0:
/// planar angles add.
pub(crate) fn angular_jacobian(tree: &PlanarTree, kin: &Kinematics, node: usize) -> RowVector7 {
    let mut jac = RowVector7::zeros();
    tree.for_each_support(node, |k| jac[k] = kin.subspace[k][0]);
    jac
}

#[cfg(test)]
mod tests {
    use crate::model::test_states::{States, models};
    use crate::model::{Foot, ModelTerms, RobotModel, Vector7};
    use nalgebra::{DMatrix, DVector};

    /// Every tracked quantity as one vector: feet (4), CoM (2), posture (1).
    fn positions(m: &RobotModel, q: &Vector7) -> DVector<f64> {
        let t = m.terms(q, &Vector7::zeros()).unwrap();
        let (r, l) = (t.foot(Foot::Right).position, t.foot(Foot::Left).position);
        DVector::from_vec(vec![
            r.x,
            r.y,
            l.x,
            l.y,
            t.com.position.x,
            t.com.position.y,
            t.posture.angle,
        ])
    }

    fn jacobian(t: &ModelTerms) -> DMatrix<f64> {
        let mut j = DMatrix::zeros(7, 7);
        j.view_mut((0, 0), (2, 7)).copy_from(&t.feet[0].jacobian);
        j.view_mut((2, 0), (2, 7)).copy_from(&t.feet[1].jacobian);
        j.view_mut((4, 0), (2, 7)).copy_from(&t.com.jacobian);
        j.view_mut((6, 0), (1, 7)).copy_from(&t.posture.jacobian);
        j
    }

    fn jdot_qdot(t: &ModelTerms) -> DVector<f64> {
        let (r, l, c) = (t.feet[0].jdot_qdot, t.feet[1].jdot_qdot, t.com.jdot_qdot);
        DVector::from_vec(vec![r.x, r.y, l.x, l.y, c.x, c.y, t.posture.jdot_qdot])
    }

    /// Fourth-order central difference of f along direction d at step h.
    fn derivative(f: impl Fn(f64) -> DVector<f64>, h: f64) -> DVector<f64> {
        (f(-2.0 * h) - f(2.0 * h) + (f(h) - f(-h)) * 8.0) / (12.0 * h)
    }

    #[test]
    fn jacobians_match_finite_differences_of_the_kinematics() {
        let mut states = States::new(1);
        for m in models() {
            for _ in 0..100 {
                let (q, qd) = states.next_state();
                let t = m.terms(&q, &qd).unwrap();
                let jac = jacobian(&t);
                for k in 0..7 {
                    let e = Vector7::from_fn(|i, _| if i == k { 1.0 } else { 0.0 });
                    let fd = derivative(|s| positions(&m, &(q + e * s)), 1e-3);
                    let err = (&fd - jac.column(k)).amax();
                    assert!(err < 1e-9, "column {k}: |FD - J| = {err:e}");
                }
            }
        }
    }

    #[test]
    fn velocities_are_jacobian_times_qdot() {
        let mut states = States::new(2);
        for m in models() {
            for _ in 0..50 {
                let (q, qd) = states.next_state();
                let t = m.terms(&q, &qd).unwrap();
                for p in [&t.feet[0], &t.feet[1], &t.com] {
                    assert!((p.velocity - p.jacobian * qd).amax() < 1e-12);
                }
                assert!((t.posture.rate - (t.posture.jacobian * qd)[0]).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn jdot_qdot_matches_finite_difference_of_jacobian_times_qdot() {
        let mut states = States::new(3);
        for m in models() {
            for _ in 0..100 {
                let (q, qd) = states.next_state();
                let t = m.terms(&q, &qd).unwrap();
                let qd_dyn = DVector::from_column_slice(qd.as_slice());
                let fd = derivative(
                    |s| jacobian(&m.terms(&(q + qd * s), &qd).unwrap()) * &qd_dyn,
                    1e-3,
                );
                let err = (&fd - jdot_qdot(&t)).amax();
                assert!(err < 1e-8 * (1.0 + fd.amax()), "|FD - J̇q̇| = {err:e}");
            }
        }
    }
}
