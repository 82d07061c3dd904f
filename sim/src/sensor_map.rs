//! The scene's MuJoCo sensors → [`Sensors`], by name (models/README.md): `hip_r_pos` …
//! (jointpos), `hip_r_vel` … (jointvel), `imu_quat` (framequat → pitch by
//! [`pitch_from_quat`]), `imu_gyro` (y = pitch rate), `imu_acc` (x, z = body-frame specific
//! force), `foot_r_touch`, `foot_l_touch` (touch force; contact when above the threshold).

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_model::traits::ModelType;
use slipwalk::io::pitch_from_quat;

pub use crate::measurement::{CONTACT_THRESHOLD_WEIGHTS, Measurement};
use crate::name_binding::{self, BindError};

/// Joint order of [`Sensors`]: [hip_r, knee_r, hip_l, knee_l].
pub const JOINTS: [&str; 4] = ["hip_r", "knee_r", "hip_l", "knee_l"];

/// Addresses in `sensordata` of every value the controller reads.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SensorMap {
    joint_pos: [usize; 4],
    joint_vel: [usize; 4],
    quat: usize,
    gyro: usize,
    acc: usize,
    touch: [usize; 2],
}

fn sensor(
    model: &MjModel,
    name: &str,
    kind: MjtSensor,
    dim: usize,
    expected: &str,
) -> Result<usize, BindError> {
    let id = name_binding::id(model, MjtObjBase::mjOBJ_SENSOR, name)?;
    if model.sensor_type()[id] != kind || model.sensor_dim()[id] as usize != dim {
        return Err(BindError::Wrong {
            kind: "sensor",
            name: name.to_owned(),
            expected: expected.to_owned(),
        });
    }
    Ok(model.sensor_adr()[id] as usize)
}

fn joint_sensor(
    model: &MjModel,
    joint: &str,
    suffix: &str,
    kind: MjtSensor,
) -> Result<usize, BindError> {
    let name = format!("{joint}_{suffix}");
    let adr = sensor(
        model,
        &name,
        kind,
        1,
        &format!("a joint{suffix} sensor of joint {joint:?}"),
    )?;
    let joint_id = name_binding::id(model, MjtObjBase::mjOBJ_JOINT, joint)?;
    let id = name_binding::id(model, MjtObjBase::mjOBJ_SENSOR, &name)?;
    if model.sensor_objid()[id] as usize != joint_id {
        return Err(BindError::Wrong {
            kind: "sensor",
            name,
            expected: format!("on joint {joint:?}"),
        });
    }
    Ok(adr)
}

impl SensorMap {
    /// Bind every sensor by name; a missing or mistyped one is an error.
    pub fn new(model: &MjModel) -> Result<Self, BindError> {
        let mut joint_pos = [0; 4];
        let mut joint_vel = [0; 4];
        for (i, joint) in JOINTS.iter().enumerate() {
            joint_pos[i] = joint_sensor(model, joint, "pos", MjtSensor::mjSENS_JOINTPOS)?;
            joint_vel[i] = joint_sensor(model, joint, "vel", MjtSensor::mjSENS_JOINTVEL)?;
        }
        let touch = |name| sensor(model, name, MjtSensor::mjSENS_TOUCH, 1, "a touch sensor");
        Ok(Self {
            joint_pos,
            joint_vel,
            quat: sensor(
                model,
                "imu_quat",
                MjtSensor::mjSENS_FRAMEQUAT,
                4,
                "a framequat sensor",
            )?,
            gyro: sensor(model, "imu_gyro", MjtSensor::mjSENS_GYRO, 3, "a gyro")?,
            acc: sensor(
                model,
                "imu_acc",
                MjtSensor::mjSENS_ACCELEROMETER,
                3,
                "an accelerometer",
            )?,
            touch: [touch("foot_r_touch")?, touch("foot_l_touch")?],
        })
    }

    /// Read the sensors of `data` (after `mj_forward`, so they match its state).
    pub fn read<M: ModelType>(&self, data: &MjData<M>) -> Measurement {
        let s = data.sensordata();
        let q = &s[self.quat..self.quat + 4];
        Measurement {
            time: data.time(),
            joint_pos: self.joint_pos.map(|a| s[a]),
            joint_vel: self.joint_vel.map(|a| s[a]),
            pitch: pitch_from_quat([q[0], q[1], q[2], q[3]]),
            pitch_rate: s[self.gyro + 1],
            accel: [s[self.acc], s[self.acc + 2]],
            touch: self.touch.map(|a| s[a]),
        }
    }
}

/// [`CONTACT_THRESHOLD_WEIGHTS`] × the robot's weight (N).
pub fn contact_threshold(model: &MjModel) -> f64 {
    let gravity = model.opt().gravity;
    let g = (gravity[0].powi(2) + gravity[1].powi(2) + gravity[2].powi(2)).sqrt();
    CONTACT_THRESHOLD_WEIGHTS * robot_mass(model) * g
}

/// The robot's mass (kg): the subtree of the `torso`'s root body, as the plugin weighs it
/// (other moving bodies of the scene do not count); the whole model's without a torso.
pub fn robot_mass(model: &MjModel) -> f64 {
    let subtree = model.body_subtreemass();
    match crate::name_binding::id(model, MjtObjBase::mjOBJ_BODY, "torso") {
        Ok(torso) => subtree[model.body_rootid()[torso] as usize],
        Err(_) => subtree[0],
    }
}
