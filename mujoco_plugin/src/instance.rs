//! One `slipwalk.walker` instance: its controller, binding and the 500 Hz schedule.
//!
//! MuJoCo calls [`Instance::sense`] at the end of every `mj_forward` (all sensors, including
//! the acceleration-stage touch and accelerometer, are then current) and [`Instance::actuate`]
//! in `mj_fwdActuation`. `sense` steps the controller once per 2 ms control period (guarded
//! by `d->time`, so repeated `mj_forward` calls are idempotent); `actuate` writes the torques
//! of the last step and holds them between ticks. So the torque computed from the state at
//! time t drives the physics from the next `mj_fwdActuation` on: at once when the host calls
//! `mj_forward` before `mj_step` (as `slipwalk walk` does), one physics step later in a plain
//! `mj_step` loop (a 0.5 ms actuation latency).

use slipwalk::{Actuation, ConfigError, Controller, Status};

use crate::binding::Binding;
use crate::measurement::CONTACT_THRESHOLD_WEIGHTS;
use crate::sensor_noise::{NoiseSigmas, SensorNoise};

/// The controller period (paper §1).
pub use slipwalk::io::CONTROL_PERIOD;

/// An instance's state (lives in `d->plugin_data[instance]`). `Clone` copies all of it —
/// the controller's estimator, gait and QP state, the schedule, the held torque and the noise
/// generator — so a clone continues exactly as the original would (`mj_copyData`).
#[derive(Clone)]
pub struct Instance {
    controller: Controller,
    /// The configured desired speed (m/s), restored by [`Instance::reset_to_configured`].
    initial_speed: f64,
    binding: Binding,
    /// Contact when touch > this (N).
    threshold: f64,
    noise_seed: Option<u64>,
    noise: Option<SensorNoise>,
    /// The controller steps at the first `sense` with `time >= next_tick − timestep / 2`.
    next_tick: f64,
    last: Actuation,
    /// Stopped because `opt.timestep` no longer divides the control period.
    halted: bool,
    /// The bits of the last speed a host wrote and the controller refused, until one is taken:
    /// a host that writes it on every step is warned once.
    refused: Option<u64>,
}

/// A host's speed the controller refused ([`Instance::command_speed`]).
#[derive(Debug)]
pub struct Refusal {
    pub error: ConfigError,
    /// The same value was refused last: its warning has been given.
    pub repeated: bool,
}

/// What a [`Instance::sense`] did that the host should hear of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Notice {
    /// The clock went back from this tick's time (s); the controller started over.
    Rewound(f64),
    /// `opt.timestep` (s) was changed to one that does not divide the control period: the
    /// instance stops (zero torque, status stopped).
    TimestepRefused(f64),
    /// `opt.timestep` (s) divides the control period again: the controller starts over.
    TimestepRestored(f64),
}

impl Instance {
    pub fn new(controller: Controller, binding: Binding, noise_seed: Option<u64>) -> Self {
        let threshold = CONTACT_THRESHOLD_WEIGHTS * binding.weight;
        let mut instance = Self {
            initial_speed: controller.config().speed,
            controller,
            threshold,
            noise_seed,
            noise: None,
            next_tick: f64::NEG_INFINITY,
            last: Actuation::default(),
            halted: false,
            refused: None,
            binding,
        };
        instance.reset();
        instance
    }

    /// `mj_resetData`: back to the state after [`Instance::new`], the configured speed
    /// included.
    pub fn reset_to_configured(&mut self) {
        // Valid: `Controller::new` took it.
        let _ = self.controller.set_speed(self.initial_speed);
        self.refused = None;
        self.reset();
    }

    /// The controller starts over (a clock set back, a timestep restored): standing, zero
    /// torque, the noise re-seeded, the next `sense` steps; the speed in force (a host's
    /// command) is kept.
    pub fn reset(&mut self) {
        self.controller.reset();
        self.next_tick = f64::NEG_INFINITY;
        self.last = Actuation::default();
        self.noise = self
            .noise_seed
            .map(|seed| SensorNoise::new(seed, NoiseSigmas::for_weight(self.binding.weight, 1.0)));
    }

    /// The desired speed in force (m/s).
    pub fn speed(&self) -> f64 {
        self.controller.config().speed
    }

    /// A host's desired speed (m/s): taken if it differs from the one in force and the
    /// controller accepts it (the gait ramps to it step by step); else nothing changes.
    pub fn command_speed(&mut self, speed: f64) -> Result<(), Refusal> {
        if speed == self.speed() {
            return Ok(());
        }
        match self.controller.set_speed(speed) {
            Ok(()) => {
                self.refused = None;
                Ok(())
            }
            Err(error) => {
                let bits = speed.to_bits();
                let repeated = self.refused.replace(bits) == Some(bits);
                Err(Refusal { error, repeated })
            }
        }
    }

    /// The controller's output of its last tick (zero torque, standing, before the first).
    pub fn last(&self) -> &Actuation {
        &self.last
    }

    /// After the sensors: step the controller if a control period has begun. A clock moved
    /// back before the last tick (`mj_setState`, a hand-made episode reset) resets the
    /// controller first, as `mj_resetData` does, and returns the last tick's time: its state
    /// is from a future the data no longer has, and holding its torque froze the robot.
    /// `init` refuses a timestep that does not divide the control period; one set later (a
    /// viewer's physics panel) stops the instance until the timestep divides it again, and
    /// then the controller starts over (a controller ticking every 3 or 4 ms on its 2 ms
    /// estimator falls).
    ///
    /// # Safety
    /// `m`, `d` are the model and data this instance was made for.
    pub unsafe fn sense(
        &mut self,
        m: &mujoco_rs::mujoco_c::mjModel,
        d: &mujoco_rs::mujoco_c::mjData,
    ) -> Option<Notice> {
        let timestep = m.opt.timestep;
        let divides = slipwalk::io::steps_per_period(timestep).is_some();
        if !divides {
            let first = !self.halted;
            self.halted = true;
            self.last = Actuation {
                status: Status::Stopped,
                ..Actuation::default()
            };
            return first.then_some(Notice::TimestepRefused(timestep));
        }
        let mut notice = None;
        if self.halted {
            self.halted = false;
            self.reset();
            notice = Some(Notice::TimestepRestored(timestep));
        }
        let half_step = 0.5 * timestep;
        let last_tick = self.next_tick - CONTROL_PERIOD;
        if d.time + half_step < last_tick {
            self.reset();
            notice = Some(Notice::Rewound(last_tick));
        }
        // SAFETY: per the contract.
        if unsafe { self.binding.disabled(m) } || d.time + half_step < self.next_tick {
            return notice;
        }
        // SAFETY: per the contract.
        let mut reading = unsafe { self.binding.read(d) };
        if let Some(noise) = self.noise.as_mut() {
            noise.apply(&mut reading);
        }
        self.last = self.controller.step(&reading.sensors(self.threshold));
        self.next_tick = d.time + CONTROL_PERIOD;
        notice
    }

    /// In `mj_fwdActuation`: write the held torques (zero while disabled or stopped).
    ///
    /// # Safety
    /// `m`, `d` are the model and data this instance was made for.
    pub unsafe fn actuate(
        &self,
        m: &mujoco_rs::mujoco_c::mjModel,
        d: &mut mujoco_rs::mujoco_c::mjData,
    ) {
        // SAFETY: per the contract.
        unsafe {
            let torque = if self.halted || self.binding.disabled(m) {
                [0.0; 4]
            } else {
                self.last.torque
            };
            self.binding.write(d, &torque);
        }
    }
}
