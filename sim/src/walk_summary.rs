//! `summary.json` of a walk: the figures of §4.1 (Figs. 7–9) from the run's records.
//!
//! - `distance_m`: true CoM x at the end minus at the start.
//! - `mean_speed_mps`: true CoM x travel per time from touchdown [`STARTUP_STEPS`] (the start-up
//!   of §4.1: "accelerated to 0.3 m/s in three steps") to the end; before it, the whole run.
//! - `max_speed_error_mps`: max |true CoM v_x at a touchdown − desired| over the touchdowns
//!   after the first [`STARTUP_STEPS`] (MuJoCo's true velocity, not the controller's estimate;
//!   `null` without such touchdowns). The desired speed is the one in force at the touchdown
//!   (`--speed`, or the last `--speed-change`); the first [`STARTUP_STEPS`] touchdowns from the
//!   tick the speed in force changed are its ramp and do not count either.
//! - `desired_speed_mps`: `--speed`, the desired speed until the first of `speed_changes`.
//! - `stood_s`: the stops, [from, to] s: each time the robot stood after walking (a speed of 0,
//!   `slipwalk::stop`), from that tick to the next step or the end.
//! - `max_spring_length_m`: max true |CoM − stance foot centre| while a stance foot is set;
//!   `max_spring_length_estimate_m` the same from the controller's diagnostics.
//! - `knee_range_rad`: [least, most] knee angle the encoders read over the run (> 0 flexed;
//!   `slipwalk::knee_range`).
//! - `ks_mean_npm`, `b_mean_nspm`: means over touchdowns of the parameters chosen there.
//! - `tick_us`: the walker's step as timed by the runner; `hqp_us`: the walker's own QP time
//!   (ticks that report one);
//!   `stiffness_us`: the touchdown optimizations' solve time; each {median, p99, max}.
//! - `hqp_failed_ticks`: ticks on which a level of the walker's QP failed and kept the solution
//!   of the levels above (log.csv's `hqp_failed_levels` says which); 0 normally.
//! - `realtime_factor`: simulated time / wall time of the loop, less the video's rendering.
//! - `video`: with `--video`, the video's frames, size and rendering rate
//!   ([`crate::walk_video::VideoStats`]).

use crate::fall::FallReason;
use crate::ground_truth::TrueState;
use crate::push::Push;
use crate::robot_preset::Robot;
use crate::sensor_noise::NoiseSigmas;
use crate::speed_change::SpeedChange;
use crate::stats::{self, Spread};
use crate::walk::{StepRecord, TickRecord, WalkOptions};
use crate::walk_video::VideoStats;
use slipwalk::Status;

/// Touchdowns of the start-up (§4.1).
pub const STARTUP_STEPS: usize = 3;

/// The sensor noise of a run.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct NoiseSummary {
    pub seed: u64,
    pub sigmas: NoiseSigmas,
}

/// `summary.json`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    pub scene: String,
    pub scene_path: String,
    pub robot: Robot,
    pub fell: bool,
    pub fall_reason: Option<FallReason>,
    pub fall_time_s: Option<f64>,
    pub distance_m: f64,
    pub duration_s: f64,
    pub steps: usize,
    pub desired_speed_mps: f64,
    pub mean_speed_mps: f64,
    pub max_speed_error_mps: Option<f64>,
    pub max_spring_length_m: Option<f64>,
    pub max_spring_length_estimate_m: Option<f64>,
    pub knee_range_rad: Option<[f64; 2]>,
    pub ks_mean_npm: Option<[f64; 2]>,
    pub b_mean_nspm: Option<[f64; 2]>,
    pub tick_us: Option<Spread>,
    pub hqp_us: Option<Spread>,
    pub stiffness_us: Option<Spread>,
    pub hqp_failed_ticks: usize,
    pub realtime_factor: f64,
    pub timestep_s: f64,
    pub physics_steps_per_tick: usize,
    pub contact_threshold_n: f64,
    pub noise: Option<NoiseSummary>,
    pub pushes: Vec<Push>,
    pub speed_changes: Vec<SpeedChange>,
    pub stood_s: Vec<[f64; 2]>,
    pub qp: &'static str,
    /// The CoM velocity Eq. 5 read: "measured" (§4.1) or "predicted".
    pub placement: &'static str,
    pub video: Option<VideoStats>,
}

/// Everything [`summarize`] reads.
pub struct RunFacts<'a> {
    pub options: &'a WalkOptions,
    pub robot: Robot,
    pub timestep: f64,
    pub substeps: usize,
    pub threshold: f64,
    pub sigmas: Option<(u64, NoiseSigmas)>,
    pub start: &'a TrueState,
    pub end: &'a TrueState,
    pub end_time: f64,
    pub fall: Option<(FallReason, f64)>,
    pub ticks: &'a [TickRecord],
    pub steps: &'a [StepRecord],
    pub wall_s: f64,
}

fn max_of(values: impl Iterator<Item = f64>) -> Option<f64> {
    values.fold(None, |m, v| Some(m.map_or(v, |m: f64| m.max(v))))
}

/// [least, most] of the knee encoders' readings (joints 1 and 3) over `ticks`.
fn knee_range(ticks: &[TickRecord]) -> Option<[f64; 2]> {
    ticks
        .iter()
        .flat_map(|t| [t.sensors.joint_pos[1], t.sensors.joint_pos[3]])
        .fold(None, |range, q| {
            Some(range.map_or([q, q], |[least, most]: [f64; 2]| {
                [least.min(q), most.max(q)]
            }))
        })
}

fn spring_length(t: &TickRecord) -> Option<f64> {
    let foot = t.truth.feet[t.diagnostics.stance? as usize];
    Some((t.truth.com[0] - foot[0]).hypot(t.truth.com[1] - foot[1]))
}

/// The intervals, [from, to] s, in which the robot stood after walking.
fn stops(ticks: &[TickRecord]) -> Vec<[f64; 2]> {
    let end = ticks.last().map_or(0.0, |t| t.time);
    let mut stops: Vec<[f64; 2]> = Vec::new();
    for pair in ticks.windows(2) {
        match (pair[0].status, pair[1].status) {
            (Status::Walking, Status::Standing) => stops.push([pair[1].time, end]),
            (Status::Standing, Status::Walking) => {
                if let Some(stop) = stops.last_mut() {
                    stop[1] = pair[1].time;
                }
            }
            _ => {}
        }
    }
    stops
}

pub fn summarize(f: &RunFacts) -> Summary {
    let desired = f.options.speed;
    let distance = f.end.com[0] - f.start.com[0];
    let mean_speed = match f.steps.get(STARTUP_STEPS - 1) {
        Some(s) if f.end_time > s.time => (f.end.com[0] - s.com[0]) / (f.end_time - s.time),
        _ => distance / f.end_time.max(f64::MIN_POSITIVE),
    };
    // The ticks on which the speed in force changed; a touchdown counts once STARTUP_STEPS
    // touchdowns have come since the start and since the latest of them.
    let changed: Vec<f64> = f
        .ticks
        .windows(2)
        .filter(|w| w[1].desired_speed != w[0].desired_speed)
        .map(|w| w[1].time)
        .collect();
    let counted = f.steps.iter().enumerate().filter(|&(i, s)| {
        let since_change = changed
            .iter()
            .rev()
            .find(|&&c| c <= s.time)
            .map_or(i, |&c| f.steps[..i].iter().filter(|p| p.time >= c).count());
        i >= STARTUP_STEPS && since_change >= STARTUP_STEPS
    });
    let n = f.steps.len() as f64;
    let mean = |i: usize| f.steps.iter().map(|s| s.spring[i]).sum::<f64>() / n;
    let any_steps = !f.steps.is_empty();
    let tick_us: Vec<f64> = f.ticks.iter().map(|t| t.tick_us).collect();
    let hqp_us: Vec<f64> = f
        .ticks
        .iter()
        .map(|t| t.diagnostics.hqp_us)
        .filter(|&us| us > 0.0)
        .collect();
    let solve_us: Vec<f64> = f.steps.iter().map(|s| s.touchdown.solve_us).collect();
    Summary {
        scene: f.options.scene.name.clone(),
        scene_path: f.options.scene.path.display().to_string(),
        robot: f.robot,
        fell: f.fall.is_some(),
        fall_reason: f.fall.map(|(r, _)| r),
        fall_time_s: f.fall.map(|(_, t)| t),
        distance_m: distance,
        duration_s: f.end_time,
        steps: f.steps.len(),
        desired_speed_mps: desired,
        mean_speed_mps: mean_speed,
        max_speed_error_mps: max_of(counted.map(|(_, s)| (s.com_vel[0] - s.desired_speed).abs())),
        max_spring_length_m: max_of(f.ticks.iter().filter_map(spring_length)),
        max_spring_length_estimate_m: max_of(
            f.ticks
                .iter()
                .filter(|t| t.diagnostics.stance.is_some())
                .map(|t| t.diagnostics.spring_length),
        ),
        knee_range_rad: knee_range(f.ticks),
        ks_mean_npm: any_steps.then(|| [mean(0), mean(1)]),
        b_mean_nspm: any_steps.then(|| [mean(2), mean(3)]),
        tick_us: stats::spread(&tick_us),
        hqp_us: stats::spread(&hqp_us),
        stiffness_us: stats::spread(&solve_us),
        hqp_failed_ticks: f
            .ticks
            .iter()
            .filter(|t| t.diagnostics.hqp_failed_levels != 0)
            .count(),
        realtime_factor: f.end_time / f.wall_s.max(f64::MIN_POSITIVE),
        timestep_s: f.timestep,
        physics_steps_per_tick: f.substeps,
        contact_threshold_n: f.threshold,
        noise: f.sigmas.map(|(seed, sigmas)| NoiseSummary { seed, sigmas }),
        pushes: f.options.pushes.clone(),
        speed_changes: f.options.speed_changes.clone(),
        stood_s: stops(f.ticks),
        qp: f.options.qp.name(),
        placement: f.options.placement.as_str(),
        video: None,
    }
}

impl Summary {
    /// "0.30 m/s", or with speed changes "0.30 m/s (0.10 from 6 s, 0.30 from 12 s)".
    pub fn desired_speeds(&self) -> String {
        let each: Vec<String> = self
            .speed_changes
            .iter()
            .map(|c| format!("{:.2} from {} s", c.speed, c.time))
            .collect();
        if each.is_empty() {
            format!("{:.2} m/s", self.desired_speed_mps)
        } else {
            format!("{:.2} m/s ({})", self.desired_speed_mps, each.join(", "))
        }
    }

    /// Each stop as "stood 4.37–7.16 s".
    fn stops(&self) -> String {
        let each: Vec<String> = self
            .stood_s
            .iter()
            .map(|[a, b]| format!("stood {a:.2}–{b:.2} s"))
            .collect();
        each.join(", ")
    }

    /// The summary as a short table for a terminal (`slipwalk walk`, `cargo xtask demo`).
    pub fn table(&self) -> String {
        let opt = |v: Option<f64>, unit: &str| v.map_or("—".into(), |v| format!("{v:.3} {unit}"));
        let pair =
            |v: Option<[f64; 2]>| v.map_or("—".into(), |[a, b]| format!("{a:.0} / {b:.0}"));
        let range =
            |v: Option<[f64; 2]>| v.map_or("—".into(), |[a, b]| format!("{a:.2} to {b:.2}"));
        let us = |s: &Option<Spread>| {
            s.as_ref().map_or("—".into(), |s| {
                format!(
                    "median {:.1}, p99 {:.1}, max {:.1} µs",
                    s.median, s.p99, s.max
                )
            })
        };
        let failures = match self.hqp_failed_ticks {
            0 => String::new(),
            n => format!("; a level failed on {n} ticks (log.csv hqp_failed_levels)"),
        };
        let result = match (self.fall_reason, self.fall_time_s) {
            (Some(reason), Some(t)) => format!("FELL at {t:.2} s ({reason:?})"),
            _ => format!("walked {:.1} s without falling", self.duration_s),
        };
        let mut lines = vec![
            format!(
                "slipwalk walk: {} ({} robot, qp {}, {} placement)",
                self.scene, self.robot, self.qp, self.placement
            ),
            format!("  result             {result}"),
            format!(
                "  distance, steps    {:.2} m, {}",
                self.distance_m, self.steps
            ),
            format!(
                "  speed              desired {}, mean {:.3} m/s, max touchdown error {}",
                self.desired_speeds(),
                self.mean_speed_mps,
                opt(self.max_speed_error_mps, "m/s")
            ),
            format!(
                "  max spring length  {}",
                opt(self.max_spring_length_m, "m")
            ),
            format!("  knee range         {} rad", range(self.knee_range_rad)),
            format!("  ks1 / ks2 mean     {} N/m", pair(self.ks_mean_npm)),
            format!("  b1 / b2 mean       {} N·s/m", pair(self.b_mean_nspm)),
            format!("  tick               {}", us(&self.tick_us)),
            format!("  HQP                {}{failures}", us(&self.hqp_us)),
            format!("  Eq. 7 optimization {}", us(&self.stiffness_us)),
            format!("  realtime factor    {:.1}", self.realtime_factor),
        ];
        if !self.stood_s.is_empty() {
            lines.insert(5, format!("  stops              {}", self.stops()));
        }
        lines.join("\n")
    }
}
