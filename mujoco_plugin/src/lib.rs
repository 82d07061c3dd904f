//! The MuJoCo actuator plugin `slipwalk.walker` (issue 6): `libslipwalk_mujoco.so` registers
//! it when loaded (an `.init_array` constructor; `mujoco.mj_loadPluginLibrary(path)` in Python,
//! `mujoco_rs::prelude::load_plugin_library` in Rust, `simulate`'s plugin directory) and each
//! instance drives the 4 joint actuators that reference it with a [`slipwalk::Controller`].
//!
//! - Capabilities: actuator (writes `actuator_force` of its actuators in `mj_fwdActuation`)
//!   and sensor with `needstage = mjSTAGE_ACC`, used only as the hook that runs after all
//!   sensors, where the controller reads the current touch and accelerometer values. It has
//!   no sensor outputs (a `<sensor><plugin>` on it is a compile error).
//! - Config keys: [`walker_config::KEYS`]; defaults are the preset of the robot's mass.
//! - `init` parses and binds; an error goes to `mju_warning` naming the key and the value, and
//!   `init` returns −1 (the host's compile fails: Python `ValueError`, mujoco-rs `Err`).
//!   Every callback runs inside `catch_unwind`; nothing calls `mju_error`.
//! - State per instance in `d->plugin_data`; no global mutable state. Each instance also
//!   publishes its last controller tick in `d->plugin_state` (from
//!   `m->plugin_stateadr[instance]`, [`slipwalk::packed::PACKED_LEN`] values: status, torques,
//!   touchdowns, phase, spring, CoM estimate and reference, foot target, timings, the last
//!   touchdown's state and solve), laid out as [`slipwalk::packed`] says; `slipwalk walk` reads
//!   its diagnostics from there. `reset` writes the standing state there.
//! - One more `plugin_state` value, [`SPEED_SLOT`], is the desired speed, an input: `reset`
//!   writes the configured one; a host writes another to change it while the robot walks, and
//!   each `mj_forward` hands it to the controller and writes back the speed in force (a
//!   refused value, out of [0, 2] m/s or NaN, is replaced by it, with a warning; a host that
//!   writes the same refused value again, as on every step, is warned once until a speed is
//!   taken). A controller
//!   that starts over (the clock set back, the timestep restored) keeps the speed in force.
//! - `mj_copyData`: the destination keeps its own instance (MuJoCo keeps `dest->plugin_data`;
//!   its `init` made it) and `copy` overwrites it with a clone of the source's: controller
//!   (estimator, gait phase, spring, QP state), schedule, held torque and noise generator. The
//!   copy then continues exactly as the source would, and independently of it.
//! - `opt.timestep` must divide the 2 ms control period: `init` refuses one that does not; one
//!   set later (a viewer's physics panel) stops the instance with a warning (zero torque,
//!   status stopped) until it divides the period again, when the controller starts over.
//! - `opt.disableactuator`: if the group of one of its actuators is disabled the instance
//!   neither steps nor writes (so a scene with the plugin also runs the in-process path).

mod binding;
mod instance;
#[path = "../../sim/src/measurement.rs"]
mod measurement;
#[path = "../../sim/src/robot_preset.rs"]
mod robot_preset;
#[path = "../../sim/src/sensor_noise.rs"]
mod sensor_noise;
#[path = "../../sim/src/walker_config.rs"]
pub mod walker_config;

use std::ffi::{CString, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use mujoco_rs::mujoco_c::{
    mjData, mjModel, mjp_defaultPlugin, mjp_registerPlugin, mjpPlugin, mjtNum,
    mjtPluginCapabilityBit, mjtStage, mju_warning,
};
use slipwalk::Controller;
use slipwalk::packed::PACKED_LEN;

use binding::Binding;
use instance::{Instance, Notice, Refusal};
pub use walker_config::PLUGIN_NAME;
use walker_config::{ConfigValueError, KEYS, WalkerConfig, config_value};

fn warn(message: &str) {
    let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
    // SAFETY: a "%s" format with one NUL-terminated string argument.
    unsafe { mju_warning(c"%s".as_ptr(), text.as_ptr()) };
}

/// Run a callback body; a panic becomes a warning and `fallback`.
fn guarded<T>(what: &str, fallback: T, body: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or_else(|_| {
        warn(&format!("slipwalk.walker: internal error in {what}"));
        fallback
    })
}

/// The instance behind `d->plugin_data[instance]`, if any.
///
/// # Safety
/// `d` is valid and `instance` one of its plugin instances.
unsafe fn instance_mut<'a>(d: *mut mjData, instance: c_int) -> Option<&'a mut Instance> {
    // SAFETY: plugin_data holds 0 or a pointer made by `init` from a Box<Instance>.
    unsafe {
        let p = *(*d).plugin_data.add(instance as usize) as *mut Instance;
        p.as_mut()
    }
}

/// Build the instance: config, binding, controller.
///
/// # Safety
/// `m` is a compiled model with plugin instance `instance`.
unsafe fn make_instance(m: *const mjModel, instance: c_int) -> Result<Instance, String> {
    let text = |e: ConfigValueError| e.to_string();
    // SAFETY: per the contract.
    let config =
        WalkerConfig::parse(|key| unsafe { config_value(m, instance, key) }).map_err(text)?;
    // SAFETY: per the contract.
    let timestep = unsafe { (*m).opt.timestep };
    if slipwalk::io::steps_per_period(timestep).is_none() {
        return Err(format!(
            "the model's <option timestep=\"{timestep}\"> must divide the 2 ms control period"
        ));
    }
    // SAFETY: per the contract.
    let binding = unsafe { Binding::new(&*m, instance, &config.names) }.map_err(text)?;
    let controller_config = config.controller_config(binding.mass).map_err(text)?;
    let controller = Controller::new(controller_config).map_err(|e| {
        text(ConfigValueError {
            key: "robot",
            value: String::new(),
            reason: e.to_string(),
        })
    })?;
    Ok(Instance::new(controller, binding, config.noise))
}

/// The `plugin_state` index (from the instance's address) of the desired speed, after the
/// published tick.
pub const SPEED_SLOT: usize = PACKED_LEN;
/// `plugin_state` values per instance: the published tick ([`slipwalk::packed`]) and the
/// desired speed.
const NSTATE: usize = PACKED_LEN + 1;

/// Each instance publishes its last tick and its desired speed in `plugin_state`.
unsafe extern "C" fn nstate(_m: *const mjModel, _instance: c_int) -> c_int {
    NSTATE as c_int
}

/// The instance's `plugin_state` after a tick (or a reset): the tick, the speed in force.
fn publish(i: &Instance, state: &mut [mjtNum]) {
    state[..PACKED_LEN].copy_from_slice(&i.last().pack());
    state[SPEED_SLOT] = i.speed();
}

unsafe extern "C" fn init(m: *const mjModel, d: *mut mjData, instance: c_int) -> c_int {
    guarded("init", -1, || {
        // SAFETY: MuJoCo passes a compiled model and its new data.
        match unsafe { make_instance(m, instance) } {
            Ok(made) => {
                // SAFETY: d has nplugin entries in plugin_data.
                unsafe {
                    *(*d).plugin_data.add(instance as usize) =
                        Box::into_raw(Box::new(made)) as usize
                };
                0
            }
            Err(e) => {
                // SAFETY: m has this instance.
                let name = unsafe { binding::instance_name(&*m, instance) };
                let name = if name.is_empty() {
                    format!("#{instance}")
                } else {
                    format!("'{name}'")
                };
                warn(&format!("slipwalk.walker instance {name}: {e}"));
                -1
            }
        }
    })
}

unsafe extern "C" fn destroy(d: *mut mjData, instance: c_int) {
    guarded("destroy", (), || {
        // SAFETY: plugin_data holds 0 or our Box pointer; cleared after the drop.
        unsafe {
            let slot = (*d).plugin_data.add(instance as usize);
            let p = *slot as *mut Instance;
            if !p.is_null() {
                drop(Box::from_raw(p));
            }
            *slot = 0;
        }
    })
}

unsafe extern "C" fn copy(
    dest: *mut mjData,
    _m: *const mjModel,
    src: *const mjData,
    instance: c_int,
) {
    guarded("copy", (), || {
        // SAFETY: both are data of the model; src's instance is only read, dest's slot holds 0
        // or dest's own Box<Instance> (never src's: MuJoCo keeps dest's plugin_data).
        unsafe {
            let Some(from) = instance_mut(src as *mut mjData, instance).map(|i| &*i) else {
                return;
            };
            let slot = (*dest).plugin_data.add(instance as usize);
            match (*slot as *mut Instance).as_mut() {
                Some(to) if std::ptr::eq(to, from) => {}
                Some(to) => to.clone_from(from),
                None => *slot = Box::into_raw(Box::new(from.clone())) as usize,
            }
        }
    })
}

unsafe extern "C" fn reset(
    _m: *const mjModel,
    state: *mut mjtNum,
    plugin_data: *mut c_void,
    _instance: c_int,
) {
    guarded("reset", (), || {
        // SAFETY: plugin_data is the pointer `init` stored (or null).
        if let Some(i) = unsafe { (plugin_data as *mut Instance).as_mut() } {
            i.reset_to_configured();
            if !state.is_null() {
                // SAFETY: MuJoCo passes this instance's NSTATE state values.
                publish(i, unsafe { std::slice::from_raw_parts_mut(state, NSTATE) });
            }
        }
    })
}

unsafe extern "C" fn compute(
    m: *const mjModel,
    d: *mut mjData,
    instance: c_int,
    capability: c_int,
) {
    guarded("compute", (), || {
        // SAFETY: MuJoCo passes the model and data of this instance.
        unsafe {
            let Some(i) = instance_mut(d, instance) else {
                return;
            };
            if capability == mjtPluginCapabilityBit::mjPLUGIN_SENSOR as c_int {
                let adr = *(*m).plugin_stateadr.add(instance as usize) as usize;
                let wanted = *(*d).plugin_state.add(adr + SPEED_SLOT);
                if let Err(Refusal {
                    error,
                    repeated: false,
                }) = i.command_speed(wanted)
                {
                    warn(&format!(
                        "slipwalk.walker: plugin_state speed {wanted} refused ({error}): the \
                         speed stays {} (warned once while it is written again)",
                        i.speed()
                    ));
                }
                match i.sense(&*m, &*d) {
                    Some(Notice::Rewound(from)) => warn(&format!(
                        "slipwalk.walker: the time went back from {from} s to {} s: the \
                         controller starts over (mj_setState does not restore it, mj_copyData \
                         does)",
                        (*d).time
                    )),
                    Some(Notice::TimestepRefused(timestep)) => warn(&format!(
                        "slipwalk.walker: the timestep {timestep} s does not divide the 2 ms \
                         control period: the walker stops (zero torque) until it does"
                    )),
                    Some(Notice::TimestepRestored(timestep)) => warn(&format!(
                        "slipwalk.walker: the timestep {timestep} s divides the 2 ms control \
                         period again: the controller starts over"
                    )),
                    None => {}
                }
                // SAFETY: the instance owns NSTATE values from its state address.
                publish(
                    i,
                    std::slice::from_raw_parts_mut((*d).plugin_state.add(adr), NSTATE),
                );
            } else if capability == mjtPluginCapabilityBit::mjPLUGIN_ACTUATOR as c_int {
                i.actuate(&*m, &mut *d);
            }
        }
    })
}

extern "C" fn register() {
    guarded("registration", (), || {
        let keys: Vec<CString> = KEYS.iter().filter_map(|k| CString::new(*k).ok()).collect();
        let attributes: Vec<*const c_char> = keys.iter().map(|k| k.as_ptr()).collect();
        // SAFETY: mjpPlugin is plain data; mjp_defaultPlugin fills it; MuJoCo copies the name
        // and attributes in mjp_registerPlugin.
        unsafe {
            let mut p: mjpPlugin = std::mem::zeroed();
            mjp_defaultPlugin(&mut p);
            p.name = PLUGIN_NAME.as_ptr();
            p.nattribute = attributes.len() as c_int;
            p.attributes = attributes.as_ptr();
            p.capabilityflags = mjtPluginCapabilityBit::mjPLUGIN_ACTUATOR as c_int
                | mjtPluginCapabilityBit::mjPLUGIN_SENSOR as c_int;
            p.needstage = mjtStage::mjSTAGE_ACC as c_int;
            p.nstate = Some(nstate);
            p.init = Some(init);
            p.destroy = Some(destroy);
            p.copy = Some(copy);
            p.reset = Some(reset);
            p.compute = Some(compute);
            mjp_registerPlugin(&p);
        }
    })
}

/// Registers the plugin when the library is loaded.
#[used]
#[unsafe(link_section = ".init_array")]
static REGISTER: extern "C" fn() = register;
