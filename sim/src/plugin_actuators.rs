//! The scene's `slipwalk.walker` plugin actuators (models/walker.xml): which actuator drives
//! which joint, to read back the torques the plugin applies, and their groups, to disable them
//! for the in-process path.

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_model::traits::ModelType;

use crate::name_binding::{self, BindError};
use crate::sensor_map::JOINTS;

/// The plugin actuators on [`JOINTS`], in that order.
#[derive(Debug, Clone, PartialEq)]
pub struct PluginActuators {
    force: [usize; 4],
    gear: [f64; 4],
}

/// `mjOPTION.disableactuator` bits of the groups of every plugin actuator in `model`.
pub fn plugin_groups(model: &MjModel) -> i32 {
    model
        .actuator_plugin()
        .iter()
        .zip(model.actuator_group())
        .filter(|&(&p, &g)| p >= 0 && (0..31).contains(&g))
        .fold(0, |bits, (_, &g)| bits | (1 << g))
}

impl PluginActuators {
    /// The plugin actuator on each joint of [`JOINTS`]; an error if one has none.
    pub fn new(model: &MjModel) -> Result<Self, BindError> {
        let mut force = [0; 4];
        let mut gear = [0.0; 4];
        for (i, joint) in JOINTS.iter().enumerate() {
            let j = name_binding::id(model, MjtObjBase::mjOBJ_JOINT, joint)?;
            let a = (0..model.actuator_plugin().len())
                .find(|&a| {
                    model.actuator_plugin()[a] >= 0 && model.actuator_trnid()[a][0] as usize == j
                })
                .ok_or_else(|| BindError::Missing {
                    kind: "slipwalk.walker actuator on joint",
                    name: (*joint).to_owned(),
                })?;
            let out = model.actuator_outadr()[a] as usize;
            force[i] = out;
            gear[i] = model.actuator_gear()[out][0];
        }
        Ok(Self { force, gear })
    }

    /// The joint torques the plugin writes (after `mj_fwdActuation`).
    pub fn read<M: ModelType>(&self, data: &MjData<M>) -> [f64; 4] {
        let f = data.actuator_force();
        [0, 1, 2, 3].map(|i| f[self.force[i]] * self.gear[i])
    }
}
