//! Bias force h(q, q̇) of Eq. 12 (Coriolis, centrifugal and gravity) by the recursive
//! Newton–Euler algorithm with q̈ = 0 (Featherstone, RBDA §5.3; Pinocchio's `rnea`), in the
//! world-frame planar form. Gravity enters as an upward acceleration of the base.

use super::kinematics::Kinematics;
use super::spatial::{cross_force, inertia};
use super::tree::PlanarTree;
use super::{NV, Vector7};
use nalgebra::Vector3;

/// Writes h(q, q̇) into `out`, for gravity of magnitude `gravity` along world -z.
pub(crate) fn bias_force(tree: &PlanarTree, kin: &Kinematics, gravity: f64, out: &mut Vector7) {
    let a_gravity = Vector3::new(0.0, 0.0, gravity);
    let mut force = [Vector3::zeros(); NV];
    for (i, node) in tree.nodes.iter().enumerate() {
        if let Some(b) = &node.body {
            let m = inertia(b.mass, &kin.com[i], b.inertia);
            let v = kin.twist[i];
            force[i] = m * (kin.bias_accel[i] + a_gravity) + cross_force(&v, &(m * v));
        }
    }
    for i in (0..NV).rev() {
        out[i] = kin.subspace[i].dot(&force[i]);
        if let Some(p) = tree.nodes[i].parent {
            let fi = force[i];
            force[p] += fi;
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::model::test_states::{States, models};
    use crate::model::{RobotModel, Vector7};

    fn unit(k: usize) -> Vector7 {
        Vector7::from_fn(|i, _| if i == k { 1.0 } else { 0.0 })
    }

    /// Fourth-order central difference of f at 0 with step h.
    fn derivative<T>(f: impl Fn(f64) -> T, h: f64) -> T
    where
        T: std::ops::Sub<Output = T> + std::ops::Add<Output = T> + std::ops::Mul<f64, Output = T>,
    {
        (f(-2.0 * h) - f(2.0 * h) + (f(h) - f(-h)) * 8.0) * (1.0 / (12.0 * h))
    }

    fn potential(m: &RobotModel, q: &Vector7) -> f64 {
        let t = m.terms(q, &Vector7::zeros()).unwrap();
        m.params().total_mass() * m.params().gravity * t.com.position.y
    }

    #[test]
    fn bias_at_rest_is_the_gradient_of_the_potential_energy() {
        let mut states = States::new(20);
        for m in models() {
            for _ in 0..100 {
                let (q, _) = states.next_state();
                let g = m.terms(&q, &Vector7::zeros()).unwrap().bias;
                for k in 0..7 {
                    let fd = derivative(|s| potential(&m, &(q + unit(k) * s)), 1e-3);
                    assert!(
                        (fd - g[k]).abs() < 1e-8 * (1.0 + g.amax()),
                        "dof {k}: {fd} vs {}",
                        g[k]
                    );
                }
            }
        }
    }

    #[test]
    fn velocity_part_of_bias_satisfies_lagranges_equations() {
        // h(q, q̇) - h(q, 0) = C(q, q̇) q̇ = Ḋ q̇ - ½ ∂(q̇ᵀ D q̇)/∂q.
        let mut states = States::new(21);
        for m in models() {
            for _ in 0..100 {
                let (q, qd) = states.next_state();
                let h = m.terms(&q, &qd).unwrap().bias;
                let g = m.terms(&q, &Vector7::zeros()).unwrap().bias;
                let d_at = |s: f64| m.terms(&(q + qd * s), &qd).unwrap().mass_matrix;
                let d_dot_qd = derivative(d_at, 1e-3) * qd;
                let grad = Vector7::from_fn(|k, _| {
                    derivative(
                        |s| {
                            let d = m.terms(&(q + unit(k) * s), &qd).unwrap().mass_matrix;
                            0.5 * qd.dot(&(d * qd))
                        },
                        1e-3,
                    )
                });
                let expected = d_dot_qd - grad;
                let err = (h - g - expected).amax();
                assert!(
                    err < 1e-8 * (1.0 + expected.amax()),
                    "|C q̇ - Lagrange| = {err:e}"
                );
            }
        }
    }
}
