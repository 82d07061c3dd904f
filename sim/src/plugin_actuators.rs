//! The scene's `slipwalk.walker` plugin actuators (models/walker.xml): which actuator drives
//! which joint, to read back the torques the plugin applies and the diagnostics its instance
//! publishes in `plugin_state` ([`slipwalk::packed`]), and their groups, to disable them for
//! the in-process path.

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_model::traits::ModelType;

use slipwalk::Actuation;
use slipwalk::packed::PACKED_LEN;

use crate::name_binding::{self, BindError};
use crate::sensor_map::JOINTS;

/// The plugin actuators on [`JOINTS`], in that order.
#[derive(Debug, Clone, PartialEq)]
pub struct PluginActuators {
    force: [usize; 4],
    gear: [f64; 4],
    /// Address of the driving instance's `plugin_state`.
    state: usize,
    /// Address of its desired speed, after the published tick; `None` from a plugin library
    /// that publishes no more than the tick (an older build).
    speed: Option<usize>,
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
        let mut instance = 0;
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
            instance = model.actuator_plugin()[a] as usize;
        }
        let state = model.plugin_stateadr()[instance] as usize;
        let takes_speed = model.plugin_statenum()[instance] as usize > PACKED_LEN;
        Ok(Self {
            force,
            gear,
            state,
            speed: takes_speed.then_some(state + PACKED_LEN),
        })
    }

    /// The instance's last controller tick as it published it (`None` if the state does not
    /// hold one: a plugin library of another layout).
    pub fn actuation<M: ModelType>(&self, data: &MjData<M>) -> Option<Actuation> {
        let state = data
            .plugin_state()
            .get(self.state..self.state + PACKED_LEN)?;
        Actuation::unpack(state)
    }

    /// Whether the instance takes a desired speed from `plugin_state`.
    pub fn takes_speed(&self) -> bool {
        self.speed.is_some()
    }

    /// Set the instance's desired speed (m/s): its `plugin_state` value after the published
    /// tick, which the next `mj_forward` hands to the controller. False if it takes none.
    pub fn set_speed<M: ModelType>(&self, data: &mut MjData<M>, speed: f64) -> bool {
        match self.speed.and_then(|i| data.plugin_state_mut().get_mut(i)) {
            Some(slot) => {
                *slot = speed;
                true
            }
            None => false,
        }
    }

    /// The joint torques the plugin writes (after `mj_fwdActuation`).
    pub fn read<M: ModelType>(&self, data: &MjData<M>) -> [f64; 4] {
        let f = data.actuator_force();
        [0, 1, 2, 3].map(|i| f[self.force[i]] * self.gear[i])
    }
}
