//! Centre of mass of the whole robot: position, velocity, Jacobian J_com (2×7) and
//! J̇_com q̇ (Table 1, priority 3), the mass-weighted sums over the bodies.

use super::jacobians::point_jdot_qdot;
use super::kinematics::Kinematics;
use super::spatial::point_velocity;
use super::terms::PointTerms;
use super::tree::PlanarTree;

/// Fills `out` with the CoM terms.
pub(crate) fn center_of_mass(tree: &PlanarTree, kin: &Kinematics, out: &mut PointTerms) {
    out.position.fill(0.0);
    out.velocity.fill(0.0);
    out.jacobian.fill(0.0);
    out.jdot_qdot.fill(0.0);
    for (i, node) in tree.nodes.iter().enumerate() {
        let Some(body) = &node.body else { continue };
        let c = kin.com[i];
        out.position += body.mass * c;
        out.velocity += body.mass * kin.point_velocity(i, &c);
        out.jdot_qdot += body.mass * point_jdot_qdot(kin, i, &c);
        tree.for_each_support(i, |k| {
            let col = point_velocity(&kin.subspace[k], &c) * body.mass;
            let mut dst = out.jacobian.column_mut(k);
            dst += col;
        });
    }
    let inv = 1.0 / tree.total_mass;
    out.position *= inv;
    out.velocity *= inv;
    out.jacobian *= inv;
    out.jdot_qdot *= inv;
}
