//! The controller's four torques → the scene's actuators, by name (`hip_r`, `knee_r`, `hip_l`,
//! `knee_l`: torque motors on the joints of the same names).

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_model::traits::ModelType;

use crate::name_binding::{self, BindError};
use crate::sensor_map::JOINTS;

/// Indices in `ctrl` of the actuators, in the joint order of [`JOINTS`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ActuatorMap {
    ctrl: [usize; 4],
}

impl ActuatorMap {
    /// Bind each actuator by name and check that it drives the joint of the same name.
    pub fn new(model: &MjModel) -> Result<Self, BindError> {
        let mut ctrl = [0; 4];
        for (i, name) in JOINTS.iter().enumerate() {
            let id = name_binding::id(model, MjtObjBase::mjOBJ_ACTUATOR, name)?;
            let joint = name_binding::id(model, MjtObjBase::mjOBJ_JOINT, name)?;
            if model.actuator_trnid()[id][0] as usize != joint {
                return Err(BindError::Wrong {
                    kind: "actuator",
                    name: (*name).to_owned(),
                    expected: format!("on joint {name:?}"),
                });
            }
            ctrl[i] = id;
        }
        Ok(Self { ctrl })
    }

    /// Write `torque` (N·m, joint order) to the actuators' controls.
    pub fn write<M: ModelType>(&self, data: &mut MjData<M>, torque: &[f64; 4]) {
        let ctrl = data.ctrl_mut();
        for (&i, &t) in self.ctrl.iter().zip(torque) {
            ctrl[i] = t;
        }
    }
}
