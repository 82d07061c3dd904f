//! `slipwalk`: scenario runner and report maker.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use plotters::style::RGBColor;
use slipwalk::hqp::QpBackend;
use slipwalk::placement_velocity::PlacementVelocity;
use slipwalk_sim::fall_cause::Runs;
use slipwalk_sim::plot::{Panel, Series, Style, panels_png};
use slipwalk_sim::push::Push;
use slipwalk_sim::robot_preset::Robot;
use slipwalk_sim::slip_experiment::{self, SlipExperiment, SlipRun};
use slipwalk_sim::speed_change::SpeedChange;
use slipwalk_sim::walk::{self, Driver, WalkOptions};
use slipwalk_sim::walk_video::VideoSettings;
use slipwalk_sim::{csv, fall_cause, falls_figure, margins, scene, stats, walk_report};

#[derive(Parser)]
#[command(
    name = "slipwalk",
    about = "slipwalk scenarios (Shi et al., Sensors 2021)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The SLIP numerical experiment of §2.4 / Fig. 4.
    Slip {
        /// Number of steps (touchdowns).
        #[arg(long, default_value_t = 20)]
        steps: usize,
        /// Output directory.
        #[arg(long, default_value = "out/slip")]
        out: PathBuf,
    },
    /// Walk a MuJoCo scene with the controller at 500 Hz (§4.1; Figs. 7–9).
    ///
    /// Writes DIR/summary.json, log.csv (per tick), steps.csv (per touchdown), fig7.png
    /// (stiffness, damping, spring length, CoM velocity), fig8.png (step period), fig9.png
    /// (step length), contact.png (the stance foot's contact force, the WBC's against MuJoCo's
    /// and against ±μ), report.html (all of it on one self-contained page) and, with --video,
    /// walk.gif. The controller reads only the scene's sensors; metrics use MuJoCo's true
    /// state.
    Walk {
        /// A scene name in models/scenes (flat, course, push, large/course, ...) or a path
        /// to an MJCF file that includes the robot and adds terrain.
        #[arg(long)]
        scene: String,
        /// Controller preset; default: detected from the model's total mass (4.874 kg →
        /// paper, 65 kg → large, each ±25 %).
        #[arg(long)]
        robot: Option<Robot>,
        /// Desired walking speed (m/s).
        #[arg(long, default_value_t = 0.3, allow_negative_numbers = true)]
        speed: f64,
        /// Simulated time (s).
        #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
        duration: f64,
        /// A horizontal push on the torso: start time (s), impulse (N·s, sign = direction,
        /// + forward) and duration (s, default 0.1). Repeatable.
        #[arg(
            long,
            value_name = "T,IMPULSE_NS[,DURATION_S]",
            allow_hyphen_values = true
        )]
        push: Vec<Push>,
        /// The desired speed becomes SPEED_MPS at T s (the controller's set_speed; the gait
        /// ramps to it by 0.1 m/s per step). Repeatable, in order of time; needs --inprocess.
        #[arg(long, value_name = "T,SPEED_MPS", allow_hyphen_values = true)]
        speed_change: Vec<SpeedChange>,
        /// Gaussian sensor noise with this seed (§4.1). σ: joint velocity 0.05 rad/s, IMU
        /// pitch 0.005 rad, pitch rate 0.02 rad/s, acceleration 0.1 m/s², foot touch force
        /// 1 % of the robot's weight (before the 5 %-of-weight contact threshold).
        #[arg(long, value_name = "SEED")]
        noise: Option<u64>,
        /// Factor on every σ of --noise (in process only): 0.01 perturbs the run without
        /// being noise to speak of.
        #[arg(
            long,
            default_value_t = 1.0,
            value_name = "K",
            allow_negative_numbers = true
        )]
        noise_scale: f64,
        /// Start the robot this far (m) along x from the scene's walk_start pose, the terrain
        /// where it is (as `falls --shifts`).
        #[arg(
            long,
            default_value_t = 0.0,
            value_name = "M",
            allow_hyphen_values = true
        )]
        start_shift: f64,
        /// Whole-body QP backend: active-set | clarabel.
        #[arg(long, default_value = "active-set")]
        qp: QpBackend,
        #[command(flatten)]
        placement: PlacementArg,
        /// Diagnostics: also log MuJoCo's true state (CoM, pitch, hip, feet) in log.csv.
        #[arg(long)]
        ground_truth: bool,
        /// Output directory (default out/<scene name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Run the controller in this process on the robot's motors instead of the scene's
        /// slipwalk.walker MuJoCo plugin (the default; libslipwalk_mujoco.so next to this
        /// binary or $SLIPWALK_MUJOCO_PLUGIN). Needed for --speed/--noise/--qp/--placement that
        /// differ from the plugin's <config>.
        #[arg(long)]
        inprocess: bool,
        /// Render the run offscreen (EGL; Mesa's llvmpipe works without a GPU) to DIR/walk.gif
        /// through the robot's `side` camera, with speed, phase and ks overlaid; embedded in
        /// report.html. Without it no GL context is made.
        #[arg(long)]
        video: bool,
        /// The video's size and frame rate, WIDTHxHEIGHT[@FPS] (FPS divides 100).
        #[arg(long, value_name = "WxH[@FPS]", default_value = "480x270@25")]
        video_size: VideoSettings,
    },
    /// Where and how the walk falls with sensor noise: walks the scene with noise seeds
    /// FIRST..FIRST+SEEDS-1 (or, with --shifts, from shifted starts with exact sensors; in
    /// process) and classifies each fall from MuJoCo's true state (the terrain under the CoM; a
    /// foot landing on a box corner, a sliding stance foot, or other). Writes DIR/falls.md and
    /// DIR/falls.png (where each run ended; the falls per 10 cm of the course).
    Falls {
        /// A scene name in models/scenes or a path to an MJCF file.
        #[arg(long, default_value = "course")]
        scene: String,
        /// Number of noise seeds.
        #[arg(long, default_value_t = 128)]
        seeds: u64,
        /// The first noise seed.
        #[arg(long, default_value_t = 1)]
        first: u64,
        /// Desired walking speed (m/s).
        #[arg(long, default_value_t = 0.3, allow_negative_numbers = true)]
        speed: f64,
        /// Simulated time per run (s).
        #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
        duration: f64,
        /// Factor on every σ of the noise (the table of `walk --noise`).
        #[arg(
            long,
            default_value_t = 1.0,
            value_name = "K",
            allow_negative_numbers = true
        )]
        noise_scale: f64,
        /// Instead of noise seeds: N runs with exact sensors, the robot's start shifted along
        /// x by 0, STEP, …, (N − 1)·STEP (`--shift-step`).
        #[arg(long, value_name = "N", conflicts_with_all = ["seeds", "first", "noise_scale"])]
        shifts: Option<u64>,
        /// Step of `--shifts`, m.
        #[arg(
            long,
            default_value_t = 0.002,
            value_name = "STEP",
            requires = "shifts",
            allow_negative_numbers = true
        )]
        shift_step: f64,
        #[command(flatten)]
        placement: PlacementArg,
        /// Output directory.
        #[arg(long, default_value = "out/falls")]
        out: PathBuf,
    },
    /// Robustness margins (issue 5): ±1…10 N·s pushes in early, mid and late single support
    /// at 0.1 and 0.3 m/s, and single steps of 1…10 cm up and down with exact sensors and
    /// noise seeds. Writes DIR/margins.md (and the step scenes).
    Margins {
        /// Noise seeds per step height and direction.
        #[arg(long, default_value_t = 8)]
        seeds: u64,
        /// Push times as fractions of the stance, comma-separated, each in [0, 1) [default:
        /// 0.1,0.4,0.7, `MarginPlan::default`].
        #[arg(long, value_delimiter = ',')]
        fractions: Option<Vec<f64>>,
        /// Push magnitudes (N·s, each tried forward and backward), comma-separated, each > 0
        /// [default: 1,2,3,4,5,7.5,10, `MarginPlan::default`].
        #[arg(long, value_delimiter = ',')]
        impulses: Option<Vec<f64>>,
        #[command(flatten)]
        placement: PlacementArg,
        /// Output directory.
        #[arg(long, default_value = "out/margins")]
        out: PathBuf,
    },
}

/// `--placement`, shared by `walk`, `falls` and `margins`.
#[derive(Debug, clap::Args)]
struct PlacementArg {
    /// The CoM velocity Eq. 5 places the foot for: measured (§4.1) | predicted
    /// (Config::with_predicted_placement: the pendulum's velocity at the landing time, its own
    /// gains and a stiffer swing foot; without --inprocess, `walk` needs the plugin's
    /// `placement` config to agree).
    #[arg(long, default_value = "measured")]
    placement: PlacementVelocity,
}

fn main() -> ExitCode {
    // Die quietly on a closed pipe (`slipwalk walk … | head`), as Unix tools do, instead of
    // panicking in println!.
    // SAFETY: resets one signal's disposition before any thread is started.
    unsafe { libc::signal(libc::SIGPIPE, libc::SIG_DFL) };
    let result = match Cli::parse().command {
        Command::Slip { steps, out } => slip(steps, &out),
        Command::Margins {
            seeds,
            fractions,
            impulses,
            placement,
            out,
        } => {
            let default = margins::MarginPlan::default();
            margins(
                margins::MarginPlan {
                    seeds,
                    fractions: fractions.unwrap_or(default.fractions),
                    impulses: impulses.unwrap_or(default.impulses),
                    placement: placement.placement,
                    ..default
                },
                &out,
            )
        }
        Command::Falls {
            scene,
            seeds,
            first,
            speed,
            duration,
            noise_scale,
            shifts,
            shift_step,
            placement,
            out,
        } => falls_runs(shifts, shift_step, first, seeds, noise_scale)
            .and_then(|runs| falls(&scene, runs, speed, duration, placement.placement, &out)),
        Command::Walk {
            scene,
            robot,
            speed,
            duration,
            push,
            speed_change,
            noise,
            noise_scale,
            start_shift,
            qp,
            placement,
            ground_truth,
            out,
            inprocess,
            video,
            video_size,
        } => scene::resolve(&scene)
            .map_err(|e| e.to_string())
            .and_then(|scene| {
                let out = out.unwrap_or_else(|| Path::new("out").join(&scene.name));
                let options = WalkOptions {
                    driver: if inprocess {
                        Driver::InProcess
                    } else {
                        Driver::Plugin
                    },
                    robot,
                    speed,
                    duration,
                    pushes: push,
                    speed_changes: speed_change,
                    noise,
                    noise_scale,
                    start_shift,
                    qp,
                    placement: placement.placement,
                    progress: true,
                    video: video.then_some(video_size),
                    ..WalkOptions::new(scene)
                };
                walk_cli(&options, ground_truth, &out)
            }),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("slipwalk: {e}");
            ExitCode::FAILURE
        }
    }
}

fn write(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn walk_cli(options: &WalkOptions, ground_truth: bool, out: &Path) -> Result<(), String> {
    let run = walk::run(options).map_err(|e| e.to_string())?;
    let files = walk_report::write_outputs(out, &run, ground_truth)?;
    println!("{}", run.summary.table());
    if let Some(v) = &run.summary.video {
        println!(
            "video: {} frames of {}x{} at {} fps, rendered at {:.1} frames/s \
             (render {:.1} s, overlay + encode {:.1} s), {:.2} MB",
            v.frames,
            v.width,
            v.height,
            v.fps,
            v.render_fps,
            v.render_s,
            v.encode_s,
            v.bytes as f64 / 1e6
        );
    }
    println!("wrote {}/{{{}}}", out.display(), files.join(", "));
    Ok(())
}

fn margins(plan: margins::MarginPlan, out: &Path) -> Result<(), String> {
    plan.validate()?;
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let report = margins::run_margins(&plan, out, |done, total| {
        eprint!("\rslipwalk margins: {done}/{total} runs");
    })
    .map_err(|e| e.to_string())?;
    eprintln!();
    write(&out.join("margins.md"), &report)?;
    println!("{report}");
    println!("wrote {}/margins.md", out.display());
    Ok(())
}

/// The runs of `slipwalk falls`: `--shifts` if given, else the noise seeds.
fn falls_runs(
    shifts: Option<u64>,
    step: f64,
    first: u64,
    seeds: u64,
    scale: f64,
) -> Result<Runs, String> {
    match shifts {
        Some(0) => Err("--shifts must be at least 1".into()),
        Some(_) if !step.is_finite() => Err("--shift-step must be finite".into()),
        Some(count) => Ok(Runs::Shifts { count, step }),
        None if seeds == 0 => Err("--seeds must be at least 1".into()),
        None => match first.checked_add(seeds - 1) {
            Some(last) => Ok(Runs::Noise {
                seeds: first..=last,
                scale,
            }),
            None => Err(format!(
                "--first {first} with --seeds {seeds} runs past the largest seed, {}",
                u64::MAX
            )),
        },
    }
}

fn falls(
    scene: &str,
    runs: Runs,
    speed: f64,
    duration: f64,
    placement: PlacementVelocity,
    out: &Path,
) -> Result<(), String> {
    let plan = fall_cause::FallsPlan {
        scene: scene::resolve(scene).map_err(|e| e.to_string())?,
        runs,
        speed,
        duration,
        placement,
    };
    // Before the runs, which take minutes: a bad --out fails at once.
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let report = fall_cause::run_falls(&plan, |done, total| {
        eprint!("\rslipwalk falls: {done}/{total} runs");
    });
    // Ends the progress line, also before an error.
    eprintln!();
    let report = report.map_err(|e| e.to_string())?;
    let text = report.markdown();
    write(&out.join("falls.md"), &text)?;
    falls_figure::write(&report, &out.join("falls.png"))?;
    println!("{text}");
    println!("wrote {}/{{falls.md, falls.png}}", out.display());
    Ok(())
}

/// The most steps `slip` takes (its 2 ms trajectory is kept in memory).
const MAX_SLIP_STEPS: usize = 10_000;

fn slip(steps: usize, out: &Path) -> Result<(), String> {
    if !(1..=MAX_SLIP_STEPS).contains(&steps) {
        return Err(format!(
            "--steps must be in [1, {MAX_SLIP_STEPS}], got {steps}"
        ));
    }
    let experiment = SlipExperiment {
        steps,
        ..SlipExperiment::default()
    };
    let run = slip_experiment::run(&experiment).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    write(&out.join("steps.csv"), &csv::steps_table(&run.steps))?;
    write(
        &out.join("trajectory.csv"),
        &csv::trajectory_table(&run.ticks),
    )?;
    fig4(&out.join("fig4.png"), &run)?;
    let summary = summary(&experiment, &run);
    let text = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())?;
    write(&out.join("summary.json"), &text)?;
    println!("{text}");
    println!(
        "wrote {}/{{steps.csv, trajectory.csv, fig4.png, summary.json}}",
        out.display()
    );
    Ok(())
}

fn summary(experiment: &SlipExperiment, run: &SlipRun) -> serde_json::Value {
    let m = slip_experiment::metrics(run);
    let solve: Vec<f64> = run.steps.iter().map(|s| s.solve_us).collect();
    let spread = stats::spread(&solve);
    // The errors are from touchdown 2 on: null for a one-step run.
    let measured = |v: f64| (run.steps.len() >= 2).then_some(v);
    serde_json::json!({
        "steps": run.steps.len(),
        "converged_steps": m.converged_steps,
        "max_velocity_error_mps": measured(m.max_velocity_error),
        "max_vy_error_mps": measured(m.max_vy_error),
        "max_height_error_m": measured(m.max_height_error),
        "max_leg_length_m": m.max_leg_length,
        "l_slack_m": experiment.params.l_slack,
        "mean_ks1": m.mean_u[0], "mean_ks2": m.mean_u[1], "mean_b1": m.mean_u[2], "mean_b2": m.mean_u[3],
        "solve_us": spread,
    })
}

fn fig4(path: &Path, run: &SlipRun) -> Result<(), String> {
    let blue = RGBColor(31, 119, 180);
    let red = RGBColor(214, 39, 40);
    let per_step = |f: &dyn Fn(&slip_experiment::StepRecord) -> f64| -> Vec<(f64, f64)> {
        run.steps.iter().map(|s| (s.n as f64, f(s))).collect()
    };
    let series = |name, points, color| Series {
        name,
        points,
        color,
        style: Style::LineAndMarkers,
    };
    let panels = [
        Panel {
            title: "(a) touchdown CoM height",
            x_label: "step",
            y_label: "h (m)",
            series: vec![
                series("desired", per_step(&|s| s.desired[2]), red),
                series("achieved", per_step(&|s| s.achieved[2]), blue),
            ],
        },
        Panel {
            title: "(b) touchdown velocity",
            x_label: "step",
            y_label: "v_x (m/s)",
            series: vec![
                series("desired", per_step(&|s| s.desired[0]), red),
                series("achieved", per_step(&|s| s.achieved[0]), blue),
            ],
        },
        Panel {
            title: "(c) spring stiffness",
            x_label: "step",
            y_label: "N/m",
            series: vec![
                series("ks1", per_step(&|s| s.u[0]), blue),
                series("ks2", per_step(&|s| s.u[1]), red),
            ],
        },
        Panel {
            title: "(d) damping",
            x_label: "step",
            y_label: "N s/m",
            series: vec![
                series("b1", per_step(&|s| s.u[2]), blue),
                series("b2", per_step(&|s| s.u[3]), red),
            ],
        },
    ];
    panels_png(path, (1400, 1000), 2, &panels)
}
