//! `slipwalk-can`: run the controller on the robot over CAN, replay a log, print the bus load.

use clap::{Parser, Subcommand};
use slipwalk_can::bus::SocketBus;
use slipwalk_can::candump::CandumpLog;
use slipwalk_can::clock::{self, MonotonicClock};
use slipwalk_can::cycle_log::CycleLog;
use slipwalk_can::{Master, RobotConfig, Runtime, bus_load, replay, timing};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

#[derive(Parser)]
#[command(
    name = "slipwalk-can",
    about = "slipwalk on the planar robot over CANopen"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Start the drives and walk until SIGINT, a fault or --duration.
    Run {
        #[arg(long, default_value = "can0")]
        iface: String,
        #[arg(long)]
        config: PathBuf,
        /// candump-format log of every frame.
        #[arg(long)]
        log: Option<PathBuf>,
        /// Per-cycle CSV.
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Seconds to run (default: until SIGINT).
        #[arg(long, allow_negative_numbers = true)]
        duration: Option<f64>,
        /// SCHED_FIFO priority.
        #[arg(long, default_value_t = 80)]
        priority: i32,
    },
    /// Re-run the controller over a candump log and compare its torques with the log's.
    Replay {
        file: PathBuf,
        #[arg(long)]
        config: PathBuf,
    },
    /// The loop's schedule alone (no bus): wake-up lateness of absolute-deadline sleeps on
    /// the monotonic clock, with SCHED_FIFO and mlockall where permitted.
    Jitter {
        #[arg(long, default_value_t = 5000)]
        cycles: u64,
        #[arg(long, default_value_t = 2000)]
        period_us: u64,
        #[arg(long, default_value_t = 80)]
        priority: i32,
    },
    /// Bits per cycle of the configured mapping with worst-case stuffing.
    BusLoad {
        #[arg(long)]
        config: PathBuf,
    },
}

static STOP: AtomicBool = AtomicBool::new(false);

/// `jitter --period-us` range: 100 µs to 1 s.
const MIN_PERIOD_US: u64 = 100;
const MAX_PERIOD_US: u64 = 1_000_000;
/// The bus load the PDO mapping should stay under (DESIGN.md).
const BUS_BUDGET: f64 = 0.6;

extern "C" fn on_sigint(_: libc::c_int) {
    STOP.store(true, Ordering::Relaxed);
}

/// SCHED_FIFO and mlockall, with a warning for what was refused.
fn warn_realtime(priority: i32) -> clock::RealtimeStatus {
    let rt = clock::realtime(priority);
    if let Err(e) = &rt.fifo {
        eprintln!("slipwalk-can: WARNING: no SCHED_FIFO ({e}); deadlines may be missed");
    }
    if let Err(e) = &rt.mlock {
        eprintln!("slipwalk-can: WARNING: mlockall failed ({e}); page faults may stall the loop");
    }
    rt
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Run {
            iface,
            config,
            log,
            csv,
            duration,
            priority,
        } => {
            if let Some(d) = duration.filter(|d| !(*d > 0.0 && d.is_finite())) {
                return Err(format!("--duration must be > 0, got {d}"));
            }
            let config = RobotConfig::load(&config).map_err(|e| e.to_string())?;
            let controller =
                slipwalk::Controller::new(config.controller().map_err(|e| e.to_string())?)
                    .map_err(|e| e.to_string())?;
            let bus = SocketBus::open(&iface).map_err(|e| format!("{iface}: {e}"))?;
            let log = log
                .map(|p| {
                    CandumpLog::create(&p, &iface).map_err(|e| format!("{}: {e}", p.display()))
                })
                .transpose()?;
            let csv = csv
                .map(|p| CycleLog::create(&p).map_err(|e| format!("{}: {e}", p.display())))
                .transpose()?;
            // SAFETY: installs an async-signal-safe handler (one atomic store).
            unsafe { libc::signal(libc::SIGINT, on_sigint as *const () as libc::sighandler_t) };
            warn_realtime(priority);
            let period = f64::from(config.bus.period_us) * 1e-6;
            let cycles = duration.map_or(u64::MAX, |d| (d / period).round() as u64);
            let mut master = Master::new(config, bus, MonotonicClock, log);
            master
                .start_up()
                .map_err(|e| format!("start-up failed (drives disabled): {e}"))?;
            let mut runtime = Runtime::new(master, controller, csv);
            let report = runtime.run(cycles, &STOP);
            eprintln!(
                "slipwalk-can: {} after {} cycles; lateness {:?}; work {:?}",
                report.reason, report.cycles, report.stats.lateness, report.stats.work
            );
            if report.hqp_failed_cycles > 0 {
                eprintln!(
                    "slipwalk-can: a level of the whole-body QP failed on {} cycles (CSV column \
                     hqp_failed_levels)",
                    report.hqp_failed_cycles
                );
            }
            if report.refused_speed_commands > 0 {
                eprintln!(
                    "slipwalk-can: {} speed commands were refused (outside [0, {}] m/s) and \
                     ignored",
                    report.refused_speed_commands,
                    slipwalk::Config::MAX_SPEED
                );
            }
            if report.reason.is_fault() && report.reason != slipwalk_can::StopReason::Interrupted {
                return Err(report.reason.to_string());
            }
            Ok(())
        }
        Command::Replay { file, config } => {
            let config = RobotConfig::load(&config).map_err(|e| e.to_string())?;
            let r = replay::replay(&config, &file)?;
            if r.cycles == 0 {
                return Err(format!(
                    "{}: no cycle to replay (none between two SYNCs holds all of this config's \
                     drive, IMU and switch frames and enabled targets: is it a candump log of \
                     this robot's bus?)",
                    file.display()
                ));
            }
            println!(
                "replayed {} cycles: {} differ, max |Δ| = {} ‰ of rated torque",
                r.cycles, r.differing, r.max_permille_diff
            );
            Ok(())
        }
        Command::Jitter {
            cycles,
            period_us,
            priority,
        } => {
            if !(MIN_PERIOD_US..=MAX_PERIOD_US).contains(&period_us) {
                return Err(format!(
                    "--period-us must be in [{MIN_PERIOD_US}, {MAX_PERIOD_US}], got {period_us}"
                ));
            }
            if cycles == 0 {
                return Err("--cycles must be at least 1".into());
            }
            let realtime = warn_realtime(priority);
            let h = timing::measure_jitter(&mut MonotonicClock, period_us * 1000, cycles);
            println!(
                "{cycles} cycles of {period_us} µs (SCHED_FIFO {}, mlockall {}): lateness \
                 mean {:.1} µs, p50 {} µs, p99 {} µs, max {:.1} µs",
                if realtime.fifo.is_ok() { "on" } else { "off" },
                if realtime.mlock.is_ok() { "on" } else { "off" },
                h.mean_us(),
                h.percentile_us(0.5),
                h.percentile_us(0.99),
                h.max_us()
            );
            Ok(())
        }
        Command::BusLoad { config } => {
            let config = RobotConfig::load(&config).map_err(|e| e.to_string())?;
            let l = bus_load::cycle_load(&config);
            println!(
                "{} frames, {} bits per cycle (worst-case stuffing) + heartbeats: {:.1} % of {} bit/s",
                l.frames,
                l.bits,
                100.0 * l.fraction,
                config.bus.bitrate
            );
            if l.fraction > BUS_BUDGET {
                eprintln!(
                    "slipwalk-can: WARNING: above the {:.0} % bus-load budget: SDO traffic and \
                     retransmissions may delay the cycle's frames",
                    100.0 * BUS_BUDGET
                );
            }
            Ok(())
        }
    }
}

fn main() -> ExitCode {
    // Die quietly on a closed pipe, as Unix tools do, instead of panicking in println!.
    // SAFETY: resets one signal's disposition before any thread is started.
    unsafe { libc::signal(libc::SIGPIPE, libc::SIG_DFL) };
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("slipwalk-can: {e}");
            ExitCode::FAILURE
        }
    }
}
