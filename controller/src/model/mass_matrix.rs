//! Joint-space inertia matrix D(q) of Eq. 12 by the composite-rigid-body algorithm
//! (Featherstone, RBDA §6.2; Pinocchio's `crba`), in the world-frame planar form.

use super::kinematics::Kinematics;
use super::spatial::inertia;
use super::tree::PlanarTree;
use super::{Matrix7, NV};
use nalgebra::Matrix3;

/// Writes D(q) into `out`.
pub(crate) fn mass_matrix(tree: &PlanarTree, kin: &Kinematics, out: &mut Matrix7) {
    // Composite inertia of each node's subtree (parents have smaller indices).
    let mut composite = [Matrix3::zeros(); NV];
    for (i, node) in tree.nodes.iter().enumerate() {
        if let Some(b) = &node.body {
            composite[i] = inertia(b.mass, &kin.com[i], b.inertia);
        }
    }
    for i in (0..NV).rev() {
        if let Some(p) = tree.nodes[i].parent {
            let ci = composite[i];
            composite[p] += ci;
        }
    }
    out.fill(0.0);
    for i in 0..NV {
        let f = composite[i] * kin.subspace[i];
        tree.for_each_support(i, |j| {
            let dij = kin.subspace[j].dot(&f);
            out[(i, j)] = dij;
            out[(j, i)] = dij;
        });
    }
}

#[cfg(test)]
mod tests {
    use crate::model::Matrix7;
    use crate::model::test_states::{States, models};

    #[test]
    fn mass_matrix_is_symmetric_positive_definite_and_independent_of_x_and_z() {
        let mut states = States::new(10);
        for m in models() {
            for _ in 0..100 {
                let (q, qd) = states.next_state();
                let d = m.terms(&q, &qd).unwrap().mass_matrix;
                assert_eq!(d, d.transpose());
                assert!(d.cholesky().is_some());
                let mut shifted = q;
                shifted[0] += 0.7;
                shifted[1] -= 0.3;
                let d2 = m.terms(&shifted, &qd).unwrap().mass_matrix;
                assert!((d - d2).amax() < 1e-12 * d.amax());
                // The base block holds the total mass on the translational diagonal.
                let mass = m.params().total_mass();
                assert!((d[(0, 0)] - mass).abs() < 1e-12 && (d[(1, 1)] - mass).abs() < 1e-12);
                assert_eq!(d[(0, 1)], 0.0);
            }
        }
    }

    #[test]
    fn kinetic_energy_from_mass_matrix_equals_sum_over_bodies() {
        // ½ q̇ᵀ D q̇ = Σ_b ½ m_b |v_cb|² + ½ I_b ω_b², with the body velocities taken from the
        // (independently checked) CoM point velocities and angle rates of the forward pass.
        use crate::model::kinematics::Kinematics;
        use crate::model::tree::PlanarTree;
        let mut states = States::new(11);
        for m in models() {
            let tree = PlanarTree::new(m.params());
            for _ in 0..100 {
                let (q, qd) = states.next_state();
                let kin = Kinematics::compute(&tree, &q, &qd);
                let mut expected = 0.0;
                for (i, node) in tree.nodes.iter().enumerate() {
                    if let Some(b) = &node.body {
                        let v = kin.point_velocity(i, &kin.com[i]);
                        let w = kin.twist[i][0];
                        expected += 0.5 * (b.mass * v.norm_squared() + b.inertia * w * w);
                    }
                }
                let mut d = Matrix7::zeros();
                super::mass_matrix(&tree, &kin, &mut d);
                let got = 0.5 * qd.dot(&(d * qd));
                assert!(
                    (got - expected).abs() < 1e-12 * expected.max(1.0),
                    "{got} vs {expected}"
                );
            }
        }
    }
}
