//! `slipwalk`: scenario runner and report maker.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use plotters::style::RGBColor;
use slipwalk_sim::plot::{Panel, Series, panels_png};
use slipwalk_sim::slip_experiment::{self, SlipExperiment, SlipRun};
use slipwalk_sim::{csv, stats};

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
}

fn main() -> ExitCode {
    let result = match Cli::parse().command {
        Command::Slip { steps, out } => slip(steps, &out),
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

fn slip(steps: usize, out: &Path) -> Result<(), String> {
    if steps == 0 {
        return Err("--steps must be at least 1".into());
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
    serde_json::json!({
        "steps": run.steps.len(),
        "converged_steps": m.converged_steps,
        "max_velocity_error_mps": m.max_velocity_error,
        "max_vy_error_mps": m.max_vy_error,
        "max_height_error_m": m.max_height_error,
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
        markers: true,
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
