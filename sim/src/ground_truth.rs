//! The simulator's true state of the robot: for metrics, fall detection and (with
//! `--ground-truth`) the logs; never the controller's input.

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_model::traits::ModelType;

use crate::name_binding::{self, BindError};

/// The true state at one instant (world frame, x forward, z up).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct TrueState {
    /// Whole-body CoM [x, z] (m).
    pub com: [f64; 2],
    /// Whole-body CoM velocity [x, z] (m/s).
    pub com_vel: [f64; 2],
    /// Torso pitch (rad), qpos of joint `pitch`.
    pub pitch: f64,
    /// Hip point [x, z] (m), qpos of joints `x`, `z`.
    pub hip: [f64; 2],
    /// Foot centres (sites `foot_r`, `foot_l`) [[x, z]; 2] (m).
    pub feet: [[f64; 2]; 2],
    /// The torso geom touches something.
    pub torso_contact: bool,
}

/// Where the true state lives in a model.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GroundTruth {
    torso_body: usize,
    torso_geom: i32,
    feet: [usize; 2],
    /// qpos addresses of joints x, z, pitch.
    base: [usize; 3],
}

impl GroundTruth {
    pub fn new(model: &MjModel) -> Result<Self, BindError> {
        let site = |n| name_binding::id(model, MjtObjBase::mjOBJ_SITE, n);
        let joint = |n| {
            name_binding::id(model, MjtObjBase::mjOBJ_JOINT, n)
                .map(|j| model.jnt_qposadr()[j] as usize)
        };
        Ok(Self {
            torso_body: name_binding::id(model, MjtObjBase::mjOBJ_BODY, "torso")?,
            torso_geom: name_binding::id(model, MjtObjBase::mjOBJ_GEOM, "torso")? as i32,
            feet: [site("foot_r")?, site("foot_l")?],
            base: [joint("x")?, joint("z")?, joint("pitch")?],
        })
    }

    /// Moves the whole robot by `dx` m along x (its floating base's `x` joint); call
    /// `mj_forward` after.
    pub fn shift_x<M: ModelType>(&self, data: &mut MjData<M>, dx: f64) {
        data.qpos_mut()[self.base[0]] += dx;
    }

    /// The body pushes act on (`torso`).
    pub fn torso_body(&self) -> usize {
        self.torso_body
    }

    /// Read the true state (after `mj_forward`); computes the subtree velocities.
    pub fn read<M: ModelType>(&self, data: &mut MjData<M>) -> TrueState {
        data.subtree_vel();
        let com = data.subtree_com()[self.torso_body];
        let vel = data.subtree_linvel()[self.torso_body];
        let qpos = data.qpos();
        let sites = data.site_xpos();
        let torso = self.torso_geom;
        TrueState {
            com: [com[0], com[2]],
            com_vel: [vel[0], vel[2]],
            pitch: qpos[self.base[2]],
            hip: [qpos[self.base[0]], qpos[self.base[1]]],
            feet: self.feet.map(|s| [sites[s][0], sites[s][2]]),
            torso_contact: data.contact().iter().any(|c| c.geom.contains(&torso)),
        }
    }
}
