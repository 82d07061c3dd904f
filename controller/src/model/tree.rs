//! The biped as a planar kinematic tree built from [`RobotParams`] (§3.2, Fig. 5).
//!
//! One node per degree of freedom, in the generalized-coordinate order of `models/biped.xml`:
//! x (slide), z (slide), pitch (hinge; carries the torso), hip_r, knee_r, hip_l, knee_l
//! (hinges; carry thigh, shank, thigh, shank). Each node's parent has a smaller index.

use super::NV;
use crate::params::{LinkParams, RobotParams};
use nalgebra::Vector2;

/// Indices of the generalized coordinates q (= node indices of the tree).
pub mod dof {
    /// Hip x, world, forward (slide).
    pub const X: usize = 0;
    /// Hip z, world, up (slide).
    pub const Z: usize = 1;
    /// Torso pitch about +y (hinge); > 0 leans forward.
    pub const PITCH: usize = 2;
    /// Right hip (hinge); > 0 swings the thigh backward.
    pub const HIP_R: usize = 3;
    /// Right knee (hinge); > 0 swings the shank backward (human-like flexion).
    pub const KNEE_R: usize = 4;
    /// Left hip.
    pub const HIP_L: usize = 5;
    /// Left knee.
    pub const KNEE_L: usize = 6;
    /// The four actuated joints q_j (§3.2).
    pub const ACTUATED: [usize; 4] = [HIP_R, KNEE_R, HIP_L, KNEE_L];
}

/// Which foot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Foot {
    /// Right foot (joints hip_r, knee_r).
    Right = 0,
    /// Left foot (joints hip_l, knee_l).
    Left = 1,
}

impl Foot {
    /// Both feet, in index order.
    pub const BOTH: [Foot; 2] = [Foot::Right, Foot::Left];

    /// 0 for the right foot, 1 for the left.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The other foot.
    pub fn other(self) -> Foot {
        match self {
            Foot::Right => Foot::Left,
            Foot::Left => Foot::Right,
        }
    }
}

/// A joint: a slide along an axis of the parent frame, or a hinge about +y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Joint {
    Slide(Vector2<f64>),
    Hinge,
}

/// Mass properties of the rigid body a node carries (in the node's frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Body {
    pub mass: f64,
    pub com: Vector2<f64>,
    pub inertia: f64,
}

impl From<&LinkParams> for Body {
    fn from(link: &LinkParams) -> Self {
        Self {
            mass: link.mass,
            com: link.com,
            inertia: link.inertia,
        }
    }
}

/// One node: its parent, its joint, where the joint sits in the parent frame, and its body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Node {
    pub parent: Option<usize>,
    pub joint: Joint,
    pub offset: Vector2<f64>,
    pub body: Option<Body>,
}

/// The planar tree and the body-fixed points the controller tracks.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PlanarTree {
    pub nodes: [Node; NV],
    /// Foot points: (node, position in that node's frame), right then left.
    pub feet: [(usize, Vector2<f64>); 2],
    pub total_mass: f64,
}

impl PlanarTree {
    pub fn new(p: &RobotParams) -> Self {
        let knee = Vector2::new(0.0, -p.thigh.length);
        let foot = Vector2::new(0.0, -p.shank.length);
        let node = |parent, joint, offset, body: Option<&LinkParams>| Node {
            parent,
            joint,
            offset,
            body: body.map(Body::from),
        };
        let zero = Vector2::zeros();
        Self {
            nodes: [
                node(None, Joint::Slide(Vector2::x()), zero, None),
                node(Some(dof::X), Joint::Slide(Vector2::y()), zero, None),
                node(Some(dof::Z), Joint::Hinge, zero, Some(&p.torso)),
                node(Some(dof::PITCH), Joint::Hinge, zero, Some(&p.thigh)),
                node(Some(dof::HIP_R), Joint::Hinge, knee, Some(&p.shank)),
                node(Some(dof::PITCH), Joint::Hinge, zero, Some(&p.thigh)),
                node(Some(dof::HIP_L), Joint::Hinge, knee, Some(&p.shank)),
            ],
            feet: [(dof::KNEE_R, foot), (dof::KNEE_L, foot)],
            total_mass: p.total_mass(),
        }
    }

    /// Calls `f(k)` for `node` and each of its ancestors (the DoFs that move it).
    #[inline]
    pub fn for_each_support(&self, node: usize, mut f: impl FnMut(usize)) {
        let mut k = Some(node);
        while let Some(i) = k {
            f(i);
            k = self.nodes[i].parent;
        }
    }
}
