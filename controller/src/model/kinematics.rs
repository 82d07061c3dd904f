//! Forward kinematics of the planar tree: per-node pose, motion subspace, twist and
//! velocity-product acceleration for a state (q, q̇) (Pinocchio's `forwardKinematics` with
//! q̈ = 0).

use super::spatial::{cross_motion, point_velocity};
use super::tree::{Joint, PlanarTree};
use super::{NV, Vector7};
use nalgebra::{Vector2, Vector3};

/// Rotates a planar vector (x, z) of a frame at world angle θ (about +y) into the world.
#[inline]
pub(crate) fn rotate(cos: f64, sin: f64, v: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(cos * v.x + sin * v.y, -sin * v.x + cos * v.y)
}

/// Kinematic state of every node, in world coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Kinematics {
    /// World angle θ of the node frame (sum of the hinge angles from the root).
    pub angle: [f64; NV],
    pub cos: [f64; NV],
    pub sin: [f64; NV],
    /// World position of the node frame's origin (the joint anchor for hinges).
    pub origin: [Vector2<f64>; NV],
    /// Motion subspace s_i of the node's joint (world motion vector).
    pub subspace: [Vector3<f64>; NV],
    /// Twist v_i = v_parent + s_i q̇_i.
    pub twist: [Vector3<f64>; NV],
    /// Velocity-product spatial acceleration a_i = a_parent + (v_i ×m s_i) q̇_i (q̈ = 0,
    /// no gravity).
    pub bias_accel: [Vector3<f64>; NV],
    /// World CoM of the node's body (the node origin for massless nodes).
    pub com: [Vector2<f64>; NV],
}

impl Kinematics {
    /// Runs the forward pass over the tree for (q, q̇).
    pub fn compute(tree: &PlanarTree, q: &Vector7, qd: &Vector7) -> Self {
        let zero2 = Vector2::zeros();
        let zero3 = Vector3::zeros();
        let mut k = Self {
            angle: [0.0; NV],
            cos: [1.0; NV],
            sin: [0.0; NV],
            origin: [zero2; NV],
            subspace: [zero3; NV],
            twist: [zero3; NV],
            bias_accel: [zero3; NV],
            com: [zero2; NV],
        };
        for (i, node) in tree.nodes.iter().enumerate() {
            let (angle, cos, sin, origin, twist, accel) = match node.parent {
                Some(p) => (
                    k.angle[p],
                    k.cos[p],
                    k.sin[p],
                    k.origin[p],
                    k.twist[p],
                    k.bias_accel[p],
                ),
                None => (0.0, 1.0, 0.0, zero2, zero3, zero3),
            };
            let anchor = origin + rotate(cos, sin, &node.offset);
            let (angle, origin, s) = match node.joint {
                Joint::Slide(axis) => {
                    let u = rotate(cos, sin, &axis);
                    (angle, anchor + u * q[i], Vector3::new(0.0, u.x, u.y))
                }
                Joint::Hinge => (angle + q[i], anchor, Vector3::new(1.0, -anchor.y, anchor.x)),
            };
            let (sin, cos) = angle.sin_cos();
            let v = twist + s * qd[i];
            k.angle[i] = angle;
            k.cos[i] = cos;
            k.sin[i] = sin;
            k.origin[i] = origin;
            k.subspace[i] = s;
            k.twist[i] = v;
            k.bias_accel[i] = accel + cross_motion(&v, &s) * qd[i];
            k.com[i] = match &node.body {
                Some(b) => origin + rotate(cos, sin, &b.com),
                None => origin,
            };
        }
        k
    }

    /// World position of the point `local` of node `i`'s frame.
    #[inline]
    pub fn point(&self, i: usize, local: &Vector2<f64>) -> Vector2<f64> {
        self.origin[i] + rotate(self.cos[i], self.sin[i], local)
    }

    /// Velocity of the world point `p` fixed to node `i`.
    #[inline]
    pub fn point_velocity(&self, i: usize, p: &Vector2<f64>) -> Vector2<f64> {
        point_velocity(&self.twist[i], p)
    }
}
