//! Where in a compiled `mjModel` an instance reads and writes: its sensors (by the configured
//! names; the joint sensors found by joint), the 4 actuators that reference the instance, and
//! the mass of the robot they belong to. Errors name the config key and value.

use std::ffi::{CStr, CString};

use mujoco_rs::mujoco_c::{mj_name2id, mjData, mjModel, mjtObj, mjtSensor, mjtTrn};
use slipwalk::io::pitch_from_quat;

use crate::measurement::Measurement;
use crate::walker_config::{ConfigValueError, Names};

/// `n` elements of a model array.
///
/// # Safety
/// `p` points to at least `n` valid elements (a field of a compiled model).
unsafe fn array<'a, T>(p: *const T, n: usize) -> &'a [T] {
    if n == 0 || p.is_null() {
        &[]
    } else {
        // SAFETY: per the function's contract.
        unsafe { std::slice::from_raw_parts(p, n) }
    }
}

/// An instance's addresses in `sensordata` and `actuator_force`.
#[derive(Debug, Clone, PartialEq)]
pub struct Binding {
    joint_pos: [usize; 4],
    joint_vel: [usize; 4],
    quat: usize,
    gyro: usize,
    acc: usize,
    touch: [usize; 2],
    /// Actuator ids driving [hip_r, knee_r, hip_l, knee_l].
    actuators: [usize; 4],
    /// Their `actuator_force` addresses and gears.
    force: [usize; 4],
    gear: [f64; 4],
    /// Mass of the robot (the subtree of the IMU's root body), kg.
    pub mass: f64,
    /// |gravity| × mass, N.
    pub weight: f64,
}

fn err(key: &'static str, value: &str, reason: impl Into<String>) -> ConfigValueError {
    ConfigValueError {
        key,
        value: value.to_owned(),
        reason: reason.into(),
    }
}

/// The id of the object `name` of `kind`, if any.
fn id(m: &mjModel, kind: mjtObj, name: &str) -> Option<usize> {
    let c = CString::new(name).ok()?;
    // SAFETY: m is a compiled model, c a NUL-terminated string.
    let i = unsafe { mj_name2id(m, kind as i32, c.as_ptr()) };
    usize::try_from(i).ok()
}

impl Binding {
    /// Bind `names` and the actuators of plugin `instance` in `m`.
    ///
    /// # Safety
    /// `m` is a compiled model.
    pub unsafe fn new(m: &mjModel, instance: i32, names: &Names) -> Result<Self, ConfigValueError> {
        let nsensor = m.nsensor as usize;
        let nu = m.nu as usize;
        // SAFETY: the arrays of a compiled model have these lengths.
        let (stype, sobjtype, sobjid, sadr, sdim) = unsafe {
            (
                array(m.sensor_type, nsensor),
                array(m.sensor_objtype, nsensor),
                array(m.sensor_objid, nsensor),
                array(m.sensor_adr, nsensor),
                array(m.sensor_dim, nsensor),
            )
        };
        let named = |key: &'static str, name: &str, kind: mjtSensor, dim: i32, what: &str| {
            let s = id(m, mjtObj::mjOBJ_SENSOR, name)
                .ok_or_else(|| err(key, name, "the model has no sensor of that name"))?;
            if stype[s] != kind as i32 || sdim[s] != dim {
                return Err(err(key, name, format!("must be {what}")));
            }
            Ok((s, sadr[s] as usize))
        };
        let joints_value = names.joints.join(" ");
        let mut joint_ids = [0; 4];
        let mut joint_pos = [0; 4];
        let mut joint_vel = [0; 4];
        for (i, joint) in names.joints.iter().enumerate() {
            let j = id(m, mjtObj::mjOBJ_JOINT, joint).ok_or_else(|| {
                err(
                    "joints",
                    &joints_value,
                    format!("the model has no joint '{joint}'"),
                )
            })?;
            joint_ids[i] = j;
            let find = |kind: mjtSensor, what: &str| {
                (0..nsensor)
                    .find(|&s| {
                        stype[s] == kind as i32
                            && sobjtype[s] == mjtObj::mjOBJ_JOINT as i32
                            && sobjid[s] as usize == j
                    })
                    .map(|s| sadr[s] as usize)
                    .ok_or_else(|| {
                        err(
                            "joints",
                            &joints_value,
                            format!("joint '{joint}' has no {what} sensor"),
                        )
                    })
            };
            joint_pos[i] = find(mjtSensor::mjSENS_JOINTPOS, "jointpos")?;
            joint_vel[i] = find(mjtSensor::mjSENS_JOINTVEL, "jointvel")?;
        }
        let (_, quat) = named(
            "imu_quat",
            &names.imu_quat,
            mjtSensor::mjSENS_FRAMEQUAT,
            4,
            "a framequat sensor",
        )?;
        let (gyro_id, gyro) = named(
            "imu_gyro",
            &names.imu_gyro,
            mjtSensor::mjSENS_GYRO,
            3,
            "a gyro",
        )?;
        let (_, acc) = named(
            "imu_acc",
            &names.imu_acc,
            mjtSensor::mjSENS_ACCELEROMETER,
            3,
            "an accelerometer",
        )?;
        let (_, touch_r) = named(
            "touch_r",
            &names.touch[0],
            mjtSensor::mjSENS_TOUCH,
            1,
            "a touch sensor",
        )?;
        let (_, touch_l) = named(
            "touch_l",
            &names.touch[1],
            mjtSensor::mjSENS_TOUCH,
            1,
            "a touch sensor",
        )?;

        // SAFETY: as above.
        let (aplugin, atrntype, atrnid, aoutadr, agear) = unsafe {
            (
                array(m.actuator_plugin, nu),
                array(m.actuator_trntype, nu),
                array(m.actuator_trnid, 2 * nu),
                array(m.actuator_outadr, nu),
                array(m.actuator_gear, 6 * m.nout as usize),
            )
        };
        let mut actuators = [usize::MAX; 4];
        let mine: Vec<usize> = (0..nu).filter(|&a| aplugin[a] == instance).collect();
        for &a in &mine {
            let joint = atrnid[2 * a] as usize;
            let slot = (atrntype[a] == mjtTrn::mjTRN_JOINT as i32)
                .then(|| joint_ids.iter().position(|&j| j == joint))
                .flatten()
                .ok_or_else(|| {
                    err(
                        "joints",
                        &joints_value,
                        format!("actuator {a} of this instance drives none of these joints"),
                    )
                })?;
            if actuators[slot] != usize::MAX {
                return Err(err(
                    "joints",
                    &joints_value,
                    format!(
                        "two actuators of this instance drive joint '{}'",
                        names.joints[slot]
                    ),
                ));
            }
            if agear[6 * aoutadr[a] as usize] == 0.0 {
                return Err(err(
                    "joints",
                    &joints_value,
                    format!("actuator {a} has gear 0"),
                ));
            }
            actuators[slot] = a;
        }
        if let Some(slot) = actuators.iter().position(|&a| a == usize::MAX) {
            return Err(err(
                "joints",
                &joints_value,
                format!(
                    "no <actuator><plugin joint='{}' instance=..> references this instance",
                    names.joints[slot]
                ),
            ));
        }
        // Another walker on these joints in the same actuator group would add its torques to
        // ours (in another group, disabling one group leaves one walker).
        // SAFETY: as above; `plugin` has one entry per instance.
        let (walkers, groups) = unsafe {
            (
                array(m.plugin, m.nplugin as usize),
                array(m.actuator_group, nu),
            )
        };
        let ours = walkers[instance as usize];
        let rival = (0..nu).find(|&a| {
            let other = aplugin[a];
            let joint = atrnid[2 * a] as usize;
            other >= 0
                && other != instance
                && walkers[other as usize] == ours
                && atrntype[a] == mjtTrn::mjTRN_JOINT as i32
                && joint_ids
                    .iter()
                    .position(|&j| j == joint)
                    .is_some_and(|k| groups[actuators[k]] == groups[a])
        });
        if let Some(a) = rival {
            let joint = joint_ids
                .iter()
                .position(|&j| j == atrnid[2 * a] as usize)
                .map_or("", |k| names.joints[k].as_str());
            return Err(err(
                "joints",
                &joints_value,
                format!(
                    "joint '{joint}' is also driven by actuator {a} of slipwalk.walker instance \
                     #{}: one walker per robot",
                    aplugin[a]
                ),
            ));
        }
        // SAFETY: as above; the gyro's object is a site.
        let mass = unsafe {
            let site = sobjid[gyro_id] as usize;
            let body = *m.site_bodyid.add(site) as usize;
            let root = *m.body_rootid.add(body) as usize;
            *m.body_subtreemass.add(root)
        };
        let g = m.opt.gravity;
        Ok(Self {
            joint_pos,
            joint_vel,
            quat,
            gyro,
            acc,
            touch: [touch_r, touch_l],
            actuators,
            force: actuators.map(|a| aoutadr[a] as usize),
            gear: actuators.map(|a| agear[6 * aoutadr[a] as usize]),
            mass,
            weight: mass * (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt(),
        })
    }

    /// Whether `m.opt.disableactuator` disables the group of any of the instance's actuators
    /// (then the instance neither steps nor writes: `slipwalk walk --inprocess` uses this).
    ///
    /// # Safety
    /// `m` is the model this binding was made for.
    pub unsafe fn disabled(&self, m: &mjModel) -> bool {
        self.actuators.iter().any(|&a| {
            // SAFETY: a < nu.
            let group = unsafe { *m.actuator_group.add(a) };
            (0..31).contains(&group) && m.opt.disableactuator & (1 << group) != 0
        })
    }

    /// The sensors of `d` (valid after `mj_forward`'s sensor stage).
    ///
    /// # Safety
    /// `d` is data of the model this binding was made for.
    pub unsafe fn read(&self, d: &mjData) -> Measurement {
        // SAFETY: every address was checked against the model's sensors.
        let s = |i: usize| unsafe { *d.sensordata.add(i) };
        Measurement {
            time: d.time,
            joint_pos: self.joint_pos.map(s),
            joint_vel: self.joint_vel.map(s),
            pitch: pitch_from_quat([
                s(self.quat),
                s(self.quat + 1),
                s(self.quat + 2),
                s(self.quat + 3),
            ]),
            pitch_rate: s(self.gyro + 1),
            accel: [s(self.acc), s(self.acc + 2)],
            touch: self.touch.map(s),
        }
    }

    /// Write joint torques (N·m, [hip_r, knee_r, hip_l, knee_l]) to the actuators' forces.
    ///
    /// # Safety
    /// `d` is data of the model this binding was made for.
    pub unsafe fn write(&self, d: &mut mjData, torque: &[f64; 4]) {
        for ((&adr, &gear), &t) in self.force.iter().zip(&self.gear).zip(torque) {
            // SAFETY: adr is an actuator_force address of the model.
            unsafe { *d.actuator_force.add(adr) = t / gear };
        }
    }
}

/// The name of plugin instance `instance`.
///
/// # Safety
/// `m` is a compiled model with at least `instance + 1` plugin instances.
pub unsafe fn instance_name(m: &mjModel, instance: i32) -> String {
    // SAFETY: per the contract; names are NUL-terminated.
    unsafe {
        let adr = *m.name_pluginadr.add(instance as usize) as usize;
        CStr::from_ptr(m.names.add(adr))
            .to_string_lossy()
            .into_owned()
    }
}
