//! `slipwalk walk`: a 500 Hz walker in a MuJoCo scene (§4.1). Each control tick: `mj_forward`,
//! read the scene's sensors by name ([`SensorMap`]), add `--noise`, threshold the contacts,
//! call the walker, write its torques to the actuators by name ([`ActuatorMap`]) and hold them
//! for the `round(0.002 / timestep)` physics steps of the tick, pushes applied per step. The
//! true state ([`GroundTruth`]) is read for metrics and fall detection only.
//!
//! [`Driver::Plugin`] (the CLI's default): the scene's `slipwalk.walker` plugin instance
//! (models/walker.xml, `libslipwalk_mujoco.so`) computes the torques inside that `mj_forward`
//! from the same sensors, and the runner only reads them back; [`Driver::InProcess`] disables the
//! plugin's actuator group and drives the robot's motors with an in-process [`Controller`].

use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use mujoco_rs::prelude::*;
use slipwalk::gait::TouchdownReport;
use slipwalk::hqp::QpBackend;
use slipwalk::model::Foot;
use slipwalk::placement_velocity::PlacementVelocity;
use slipwalk::{Actuation, Config, Controller, Diagnostics, Sensors, Status};

use crate::actuator_map::ActuatorMap;
use crate::fall::{FallDetector, FallReason};
use crate::ground_truth::{GroundTruth, TrueState};
use crate::model_load;
use crate::name_binding::{self, BindError};
use crate::physics_step::PhysicsStep;
use crate::plugin_actuators::{self, PluginActuators};
use crate::plugin_library;
use crate::push::{self, Push};
use crate::robot_preset::Robot;
use crate::scene::Scene;
use crate::sensor_map::{self, SensorMap};
use crate::sensor_noise::{NoiseSigmas, SensorNoise};
use crate::speed_change::{self, SpeedChange};
use crate::walk_summary::{self, Summary};
use crate::walk_video::{Video, VideoRecorder, VideoSettings};
use crate::walker::Walker;
use crate::walker_config::{self, WalkerConfig};

pub use slipwalk::io::CONTROL_PERIOD;
/// The longest run (simulated s): its per-tick log, about 0.55 kB a tick, is kept in memory
/// (1 GB for an hour).
pub const MAX_DURATION: f64 = 3600.0;
/// Runs longer than this (simulated s) show a progress bar when asked for.
const PROGRESS_MIN_DURATION: f64 = 3.0;

/// Who computes the torques.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Driver {
    /// The scene's `slipwalk.walker` plugin instance.
    Plugin,
    /// An in-process [`Controller`] writing the motors' `ctrl` (plugin actuators disabled).
    #[default]
    InProcess,
}

/// A run's set-up.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkOptions {
    pub scene: Scene,
    pub driver: Driver,
    /// The controller preset; `None`: from the model's mass ([`Robot::from_mass`]).
    pub robot: Option<Robot>,
    /// Desired speed (m/s).
    pub speed: f64,
    /// Changes of the desired speed during the run, in order of time.
    pub speed_changes: Vec<SpeedChange>,
    /// Simulated time (s).
    pub duration: f64,
    pub pushes: Vec<Push>,
    /// Seed of the sensor noise; `None`: exact sensors.
    pub noise: Option<u64>,
    /// Factor on every σ of [`NoiseSigmas::for_weight`] (1: the table's), in process only.
    pub noise_scale: f64,
    /// The robot starts this far (m) along x from the scene's `walk_start` keyframe; the
    /// terrain stays where it is.
    pub start_shift: f64,
    pub qp: QpBackend,
    /// The CoM velocity Eq. 5 reads ([`Config::with_predicted_placement`] for `Predicted`).
    pub placement: PlacementVelocity,
    /// Show a progress bar on stderr for runs longer than a few seconds.
    pub progress: bool,
    /// Render the run offscreen ([`crate::walk_video`]); `None`: no GL context at all.
    pub video: Option<VideoSettings>,
}

impl WalkOptions {
    /// The defaults of the CLI (0.3 m/s, 20 s, no pushes, no noise) on `scene`.
    pub fn new(scene: Scene) -> Self {
        Self {
            scene,
            driver: Driver::default(),
            robot: None,
            speed: 0.3,
            speed_changes: Vec::new(),
            duration: 20.0,
            pushes: Vec::new(),
            noise: None,
            noise_scale: 1.0,
            start_shift: 0.0,
            qp: QpBackend::default(),
            placement: PlacementVelocity::default(),
            progress: false,
            video: None,
        }
    }
}

/// What a walker factory knows about the scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkSetup {
    pub robot: Robot,
    /// Total mass of the compiled model (kg).
    pub mass: f64,
    pub timestep: f64,
    pub speed: f64,
    pub qp: QpBackend,
    pub placement: PlacementVelocity,
}

/// Why a run could not be made.
#[derive(Debug, Clone, PartialEq)]
pub enum WalkError {
    Options(String),
    Load {
        path: String,
        message: String,
    },
    Bind(BindError),
    /// The physics timestep does not divide the control period.
    Timestep(f64),
    /// The model's mass matches no preset.
    Robot(f64),
    /// The walker could not be made (e.g. an invalid controller configuration).
    Walker(String),
    /// `--video` could not render or encode.
    Video(String),
}

impl std::fmt::Display for WalkError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Options(m) => f.write_str(m),
            Self::Load { path, message } => write!(f, "cannot load {path}: {message}"),
            Self::Bind(e) => e.fmt(f),
            Self::Timestep(dt) => write!(
                f,
                "the scene's timestep {dt} s does not divide the 2 ms control period"
            ),
            Self::Robot(m) => write!(
                f,
                "the model's mass {m:.3} kg matches no robot preset (paper {} kg, large {} kg): \
                 pass --robot paper|large",
                Robot::Paper.mass(),
                Robot::Large.mass()
            ),
            Self::Walker(m) => write!(f, "controller: {m}"),
            Self::Video(m) => write!(f, "--video: {m}"),
        }
    }
}

impl std::error::Error for WalkError {}

impl From<BindError> for WalkError {
    fn from(e: BindError) -> Self {
        Self::Bind(e)
    }
}

/// One control tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TickRecord {
    pub time: f64,
    /// What the walker was given.
    pub sensors: Sensors,
    pub torque: [f64; 4],
    pub status: Status,
    pub diagnostics: Diagnostics,
    pub truth: TrueState,
    /// Wall time of the walker's step as the runner measures it (µs).
    pub tick_us: f64,
    /// Push force on the torso (world x, N), read back from `xfrc_applied` and averaged over
    /// the tick's physics steps.
    pub push_force: f64,
    /// The feet's touch sensors [right, left] before `--noise` (N): MuJoCo's normal contact
    /// force under the torques of the tick before.
    pub touch: [f64; 2],
    /// The desired speed in force (m/s): `--speed`, or the last `--speed-change`.
    pub desired_speed: f64,
}

/// Consecutive ticks of one single-support stance (the same touchdown count) with its foot:
/// the pairs a one-tick difference or delay needs.
pub fn stance_pairs(
    ticks: &[TickRecord],
) -> impl Iterator<Item = (&TickRecord, &TickRecord, Foot)> {
    ticks.windows(2).filter_map(|w| {
        let foot = w[0].diagnostics.stance?;
        (w[1].diagnostics.step == w[0].diagnostics.step).then_some((&w[0], &w[1], foot))
    })
}

/// One touchdown handled by the walker.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRecord {
    /// Touchdown number, from 1.
    pub n: usize,
    pub time: f64,
    /// The new stance foot.
    pub stance: Option<Foot>,
    /// Time since the previous touchdown (s); NaN for the first.
    pub period: f64,
    /// True x of the new stance foot minus that of the other foot (m).
    pub length: f64,
    /// [ks1, ks2, b1, b2] chosen at this touchdown.
    pub spring: [f64; 4],
    pub touchdown: TouchdownReport,
    /// True CoM at the touchdown tick.
    pub com: [f64; 2],
    pub com_vel: [f64; 2],
    /// The desired speed in force (m/s).
    pub desired_speed: f64,
}

/// A finished run.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkRun {
    pub summary: Summary,
    pub ticks: Vec<TickRecord>,
    pub steps: Vec<StepRecord>,
    /// With [`WalkOptions::video`].
    pub video: Option<Video>,
}

/// Physics steps per control tick: `round(0.002 / dt)`, which must be exact.
pub fn steps_per_tick(dt: f64) -> Result<usize, WalkError> {
    slipwalk::io::steps_per_period(dt).ok_or(WalkError::Timestep(dt))
}

fn validate(options: &WalkOptions) -> Result<(), WalkError> {
    let d = options.duration;
    if !(d.is_finite() && (CONTROL_PERIOD..=MAX_DURATION).contains(&d)) {
        return Err(WalkError::Options(format!(
            "--duration must be finite, at least one control period ({CONTROL_PERIOD} s) and at \
             most {MAX_DURATION} s (the per-tick log is kept in memory), got {d}"
        )));
    }
    let speed = options.speed;
    if !Config::is_valid_speed(speed) {
        return Err(WalkError::Options(format!(
            "--speed must be in [0, {}] m/s, got {speed}",
            Config::MAX_SPEED
        )));
    }
    let mut previous = f64::NEG_INFINITY;
    for c in &options.speed_changes {
        if !(c.time.is_finite() && c.time >= 0.0) {
            return Err(WalkError::Options(format!(
                "--speed-change at {} s: the time must be finite and ≥ 0",
                c.time
            )));
        }
        if !Config::is_valid_speed(c.speed) {
            return Err(WalkError::Options(format!(
                "--speed-change at {} s: the speed must be in [0, {}] m/s, got {}",
                c.time,
                Config::MAX_SPEED,
                c.speed
            )));
        }
        if c.time >= d || c.time <= previous {
            return Err(WalkError::Options(format!(
                "--speed-change at {} s: the changes' times must increase and lie before the \
                 run's end ({d} s)",
                c.time
            )));
        }
        previous = c.time;
    }
    if let Some(late) = options.pushes.iter().find(|p| p.time >= d) {
        return Err(WalkError::Options(format!(
            "--push at {} s starts after the run's end ({d} s)",
            late.time
        )));
    }
    if !(options.noise_scale.is_finite() && options.noise_scale >= 0.0) {
        return Err(WalkError::Options(
            "--noise-scale must be finite and >= 0".into(),
        ));
    }
    if !options.start_shift.is_finite() {
        return Err(WalkError::Options("--start-shift must be finite".into()));
    }
    Ok(())
}

/// The controller for a scene: the preset of its robot at the desired speed, QP backend and
/// placement velocity.
pub fn controller_config(setup: &WalkSetup) -> Config {
    let mut config = setup.robot.config();
    if setup.placement == PlacementVelocity::Predicted {
        config = config.with_predicted_placement();
    }
    config.speed = setup.speed;
    config.backend = setup.qp;
    config
}

/// Compile a scene for `driver`: the plugin library is loaded first if it can be found (a
/// scene that attaches the plugin needs it); for [`Driver::InProcess`] the plugin actuators'
/// groups are disabled (the instance then neither steps nor writes).
pub fn load_model(path: &std::path::Path, driver: Driver) -> Result<MjModel, WalkError> {
    let library = plugin_library::load();
    let mut model = model_load::from_xml(path).map_err(|e| WalkError::Load {
        path: path.display().to_string(),
        message: match &library {
            Err(why) => format!("{e} ({why})"),
            Ok(()) => e.to_string(),
        },
    })?;
    if name_binding::id(&model, MjtObjBase::mjOBJ_BODY, "torso").is_err() {
        return Err(WalkError::Options(format!(
            "{} has no robot (no body named \"torso\"): include models/biped.xml or \
             biped_large.xml as models/README.md shows",
            path.display()
        )));
    }
    let groups = plugin_actuators::plugin_groups(&model);
    match driver {
        Driver::InProcess => model.opt_mut().disableactuator |= groups,
        Driver::Plugin if groups == 0 => {
            return Err(WalkError::Options(format!(
                "{} attaches no slipwalk.walker plugin (models/walker.xml): pass --inprocess",
                path.display()
            )));
        }
        Driver::Plugin => {}
    }
    Ok(model)
}

/// The value of `key` in the config of the model's first plugin instance ("" if unset).
fn plugin_config(model: &MjModel, key: &str) -> String {
    // SAFETY: a compiled model with instance 0 (`load_model` refuses a plugin run without one).
    unsafe { walker_config::config_value(model.ffi(), 0, key) }
        .trim()
        .to_owned()
}

/// A plugin config value as the user wrote it, or "unset".
fn shown(value: &str) -> String {
    if value.is_empty() {
        "unset".into()
    } else {
        format!("{value:?}")
    }
}

/// The plugin runs with the scene's `<config>`, read as the plugin reads it
/// ([`WalkerConfig`]): options it would have to know must agree.
fn check_plugin_options(model: &MjModel, options: &WalkOptions) -> Result<(), WalkError> {
    let invalid = |e: walker_config::ConfigValueError| WalkError::Options(e.to_string());
    let config = WalkerConfig::parse(|key| plugin_config(model, key)).map_err(invalid)?;
    let mass = sensor_map::robot_mass(model);
    let plugin = config.controller_config(mass).map_err(invalid)?;
    let noise = plugin_config(model, "noise");
    let qp = plugin_config(model, "qp");
    let placement = plugin_config(model, "placement");
    let robot = plugin_config(model, "robot");
    let mismatch = if plugin.speed != options.speed {
        Some(format!(
            "--speed {} but the plugin's speed is {}",
            options.speed, plugin.speed
        ))
    } else if config.noise != options.noise {
        let seed = options.noise.map_or("off".into(), |s| s.to_string());
        Some(format!(
            "--noise {seed} but the plugin's noise is {}",
            shown(&noise)
        ))
    } else if options.noise_scale != 1.0 {
        Some(format!(
            "--noise-scale {} but the plugin's noise has the σ's of the table",
            options.noise_scale
        ))
    } else if plugin.backend != options.qp {
        Some(format!(
            "--qp {} but the plugin's qp is {}",
            options.qp,
            shown(&qp)
        ))
    } else if config.placement != options.placement {
        Some(format!(
            "--placement {} but the plugin's placement is {}",
            options.placement,
            shown(&placement)
        ))
    } else {
        // The plugin's "auto" (or unset) robot is the preset of the robot's mass.
        let auto = config.robot.is_none();
        let plugin_robot = config.robot.or_else(|| Robot::from_mass(mass));
        options
            .robot
            .filter(|r| plugin_robot != Some(*r))
            .map(|r| match plugin_robot {
                Some(p) if auto => format!("--robot {r} but the plugin's robot is auto, here {p}"),
                _ => format!("--robot {r} but the plugin's robot is {}", shown(&robot)),
            })
    };
    match mismatch {
        Some(m) => Err(WalkError::Options(format!(
            "{m}: set the <config> of the scene's slipwalk.walker instance, or pass --inprocess"
        ))),
        None => Ok(()),
    }
}

const NO_SPEED_INPUT: &str = "--speed-change: this slipwalk.walker library takes no speed \
     command (an older build): rebuild it (cargo build --release -p slipwalk-mujoco) or pass \
     --inprocess";

/// Run the walking controller in the scene, by plugin or in process (`options.driver`).
pub fn run(options: &WalkOptions) -> Result<WalkRun, WalkError> {
    match options.driver {
        Driver::InProcess => run_with(options, |setup| {
            Controller::new(controller_config(setup)).map_err(|e| WalkError::Walker(e.to_string()))
        }),
        Driver::Plugin => run_drive::<Controller, _>(options, |_, model| {
            let plugin = PluginActuators::new(model)?;
            if !options.speed_changes.is_empty() && !plugin.takes_speed() {
                return Err(WalkError::Options(NO_SPEED_INPUT.into()));
            }
            Ok(Drive::Plugin(plugin))
        }),
    }
}

/// Load the scene and run the walker `make` builds for it (in process).
pub fn run_with<W, F>(options: &WalkOptions, make: F) -> Result<WalkRun, WalkError>
where
    W: Walker,
    F: FnOnce(&WalkSetup) -> Result<W, WalkError>,
{
    let options = WalkOptions {
        driver: Driver::InProcess,
        ..options.clone()
    };
    run_drive(&options, |setup, model| {
        Ok(Drive::InProcess {
            walker: make(setup)?,
            actuators: ActuatorMap::new(model)?,
        })
    })
}

/// What produces a tick's torques.
enum Drive<W> {
    InProcess {
        walker: W,
        actuators: ActuatorMap,
    },
    /// The plugin stepped in the tick's `mj_forward`; its torques are read back.
    Plugin(PluginActuators),
}

impl<W: Walker> Drive<W> {
    /// A new desired speed, for the walker's next tick.
    fn set_speed(&mut self, data: &mut MjData<&MjModel>, speed: f64) -> Result<(), WalkError> {
        match self {
            Self::InProcess { walker, .. } => walker.set_speed(speed).map_err(WalkError::Walker),
            Self::Plugin(plugin) if plugin.set_speed(data, speed) => Ok(()),
            Self::Plugin(_) => Err(WalkError::Options(NO_SPEED_INPUT.into())),
        }
    }

    fn tick(&mut self, data: &mut MjData<&MjModel>, input: &Sensors) -> Actuation {
        match self {
            Self::InProcess { walker, actuators } => {
                let out = walker.step(input);
                actuators.write(data, &out.torque);
                out
            }
            Self::Plugin(plugin) => {
                // The tick's mj_forward applied the previous torques before the plugin stepped;
                // recompute the actuation stage to read the new ones (mj_step recomputes it).
                data.fwd_actuation();
                let torque = plugin.read(data);
                let mut out = plugin.actuation(data).unwrap_or(Actuation {
                    status: Status::Walking,
                    ..Actuation::default()
                });
                out.torque = torque;
                out
            }
        }
    }
}

fn run_drive<W, F>(options: &WalkOptions, make: F) -> Result<WalkRun, WalkError>
where
    W: Walker,
    F: FnOnce(&WalkSetup, &MjModel) -> Result<Drive<W>, WalkError>,
{
    validate(options)?;
    let model = load_model(&options.scene.path, options.driver)?;
    if options.driver == Driver::Plugin {
        check_plugin_options(&model, options)?;
    }
    let mass = sensor_map::robot_mass(&model);
    let robot = match options.robot {
        Some(r) => r,
        None => Robot::from_mass(mass).ok_or(WalkError::Robot(mass))?,
    };
    let timestep = model.opt().timestep;
    let substeps = steps_per_tick(timestep)?;
    let physics = PhysicsStep::new(&model);
    let sensors = SensorMap::new(&model)?;
    let truth = GroundTruth::new(&model)?;
    let start_pose = name_binding::id(&model, MjtObjBase::mjOBJ_KEY, "walk_start")?;
    let threshold = sensor_map::contact_threshold(&model);
    let weight = threshold / sensor_map::CONTACT_THRESHOLD_WEIGHTS;
    let setup = WalkSetup {
        robot,
        mass,
        timestep,
        speed: options.speed,
        qp: options.qp,
        placement: options.placement,
    };
    let mut drive = make(&setup, &model)?;
    let sigmas = NoiseSigmas::for_weight(weight, options.noise_scale);
    let mut noise = options.noise.map(|seed| SensorNoise::new(seed, sigmas));

    let mut data = model.make_data();
    data.reset_keyframe(start_pose)
        .map_err(|e| WalkError::Options(e.to_string()))?;
    truth.shift_x(&mut data, options.start_shift);
    data.forward();
    let start = truth.read(&mut data);
    let falls = FallDetector::new(&start);
    let torso = truth.torso_body();
    let mut recorder = options
        .video
        .map(|v| {
            let fastest = options.speed_changes.iter().map(|c| c.speed);
            let distance = fastest.fold(options.speed, f64::max) * options.duration;
            VideoRecorder::new(&model, v, torso, start.com[1], distance)
        })
        .transpose()
        .map_err(WalkError::Video)?;

    let n_ticks = (options.duration / CONTROL_PERIOD).round() as usize;
    let bar = progress_bar(options, n_ticks);
    let mut ticks = Vec::with_capacity(n_ticks);
    let mut steps: Vec<StepRecord> = Vec::new();
    let mut fall: Option<(FallReason, f64)> = None;
    let mut desired_speed = options.speed;
    let wall = Instant::now();
    for k in 0..n_ticks {
        let desired = speed_change::desired_at(options.speed, &options.speed_changes, data.time());
        if desired != desired_speed {
            drive.set_speed(&mut data, desired)?;
            desired_speed = desired;
        }
        data.forward();
        let mut m = sensors.read(&data);
        let touch = m.touch;
        if let Some(noise) = noise.as_mut() {
            noise.apply(&mut m);
        }
        let input = m.sensors(threshold);
        let state = truth.read(&mut data);
        let t0 = Instant::now();
        let out = drive.tick(&mut data, &input);
        // The plugin stepped inside this tick's mj_forward and timed itself.
        let tick_us = match drive {
            Drive::Plugin(_) => out.diagnostics.tick_us,
            Drive::InProcess { .. } => t0.elapsed().as_secs_f64() * 1e6,
        };
        let time = data.time();
        if let Some(td) = out.diagnostics.touchdown {
            let step = step_record(&steps, time, &out.diagnostics, td, &state, desired_speed);
            steps.push(step);
        }
        let reason = falls
            .check(&state)
            .or_else(|| (out.status == Status::Fault).then_some(FallReason::ControllerFault));
        let mut record = TickRecord {
            time,
            sensors: input,
            torque: out.torque,
            status: out.status,
            diagnostics: out.diagnostics,
            truth: state,
            tick_us,
            push_force: 0.0,
            touch,
            desired_speed,
        };
        if let Some(recorder) = recorder.as_mut() {
            recorder
                .capture(&mut data, &record, reason)
                .map_err(WalkError::Video)?;
        }
        if reason.is_none() {
            for i in 0..substeps {
                data.xfrc_applied_mut()[torso][0] =
                    push::force(&options.pushes, data.time(), timestep);
                record.push_force += data.xfrc_applied()[torso][0] / substeps as f64;
                physics.step(&mut data, i == 0);
            }
        }
        ticks.push(record);
        if let Some(reason) = reason {
            fall = Some((reason, time));
            break;
        }
        if k % 50 == 0 {
            bar.set_position(k as u64);
        }
    }
    let video = recorder
        .map(VideoRecorder::finish)
        .transpose()
        .map_err(WalkError::Video)?;
    let video_s = video
        .as_ref()
        .map_or(0.0, |v| v.stats.render_s + v.stats.encode_s);
    let wall_s = wall.elapsed().as_secs_f64() - video_s;
    bar.finish_and_clear();
    data.forward();
    let end = truth.read(&mut data);
    let mut summary = walk_summary::summarize(&walk_summary::RunFacts {
        options,
        robot,
        timestep,
        substeps,
        threshold,
        sigmas: options.noise.map(|seed| (seed, sigmas)),
        start: &start,
        end: &end,
        end_time: data.time(),
        fall,
        ticks: &ticks,
        steps: &steps,
        wall_s,
    });
    summary.video = video.as_ref().map(|v| v.stats.clone());
    Ok(WalkRun {
        summary,
        ticks,
        steps,
        video,
    })
}

fn step_record(
    previous: &[StepRecord],
    time: f64,
    d: &Diagnostics,
    touchdown: TouchdownReport,
    state: &TrueState,
    desired_speed: f64,
) -> StepRecord {
    let length = d.stance.map_or(f64::NAN, |foot| {
        let i = foot as usize;
        state.feet[i][0] - state.feet[1 - i][0]
    });
    StepRecord {
        n: previous.len() + 1,
        time,
        stance: d.stance,
        period: previous.last().map_or(f64::NAN, |p| time - p.time),
        length,
        spring: d.spring,
        touchdown,
        com: state.com,
        com_vel: state.com_vel,
        desired_speed,
    }
}

fn progress_bar(options: &WalkOptions, n_ticks: usize) -> ProgressBar {
    if !options.progress || options.duration <= PROGRESS_MIN_DURATION {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(n_ticks as u64), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{msg} [{bar:40}] {percent}% {elapsed_precise} eta {eta}")
    {
        bar.set_style(style);
    }
    bar.set_message(options.scene.name.clone());
    bar
}
