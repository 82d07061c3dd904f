//! `slipwalk-can replay FILE`: re-run the controller over a candump log of a run. Between two
//! SYNCs the log holds the TPDOs, IMU and switch frames the drives sent on the first SYNC and
//! the RPDOs the master answered with; each complete cycle is fed to a fresh controller with
//! the recorded drives' scaling, and its target torques are compared with the recorded ones.
//! A speed command logged in a cycle (the master logs frames as it drains them, so one is
//! logged in the cycle that took it) is handed to the controller before that cycle's step.

use crate::cia402::controlword;
use crate::cob;
use crate::config::RobotConfig;
use crate::pdo::{Command, Feedback};
use crate::scaling::JointScaling;
use slipwalk::{Controller, Sensors};
use socketcan::dump::Reader;
use socketcan::{CanAnyFrame, EmbeddedFrame, Id};
use std::path::Path;

/// The comparison of a replay.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReplayReport {
    /// Cycles with complete inputs and recorded ENABLE OPERATION targets.
    pub cycles: u64,
    /// Largest |replayed − recorded| target torque, ‰ of rated torque.
    pub max_permille_diff: i32,
    /// Cycles where the two differ.
    pub differing: u64,
}

#[derive(Default)]
struct Cycle {
    index: u64,
    feedback: [Option<Feedback>; 4],
    imu: Option<[u8; 8]>,
    switches: Option<[u8; 8]>,
    speed: Option<f64>,
    recorded: [Option<Command>; 4],
}

fn copy(data: &[u8]) -> [u8; 8] {
    let mut d = [0; 8];
    d[..data.len()].copy_from_slice(data);
    d
}

/// Replay `log` with `config`, whose rated torques must be given (robot.toml `rated_torque`).
pub fn replay(config: &RobotConfig, log: &Path) -> Result<ReplayReport, String> {
    let drives = config.drives();
    let mut scaling = [JointScaling::new(drives[0], 1.0); 4];
    for (s, d) in scaling.iter_mut().zip(drives) {
        let rated = d
            .rated_torque
            .ok_or_else(|| format!("drive {}: replay needs rated_torque in robot.toml", d.joint))?;
        *s = JointScaling::new(d, rated);
    }
    let nodes = drives.map(|d| d.node);
    let period = f64::from(config.bus.period_us) * 1e-6;
    let mut controller = Controller::new(config.controller().map_err(|e| e.to_string())?)
        .map_err(|e| e.to_string())?;
    let mut reader = Reader::from_file(log).map_err(|e| format!("{}: {e}", log.display()))?;
    let mut report = ReplayReport::default();
    let mut cycle: Option<Cycle> = None;
    let mut syncs = 0;
    let mut finish = |c: &Cycle, report: &mut ReplayReport| {
        let (Some(imu), Some(sw)) = (c.imu, c.switches) else {
            return;
        };
        if c.feedback.iter().any(Option::is_none)
            || c.recorded
                .iter()
                .any(|r| r.is_none_or(|r| r.controlword != controlword::ENABLE_OPERATION))
        {
            return;
        }
        let (Some(r), Some(contact)) = (config.imu.decode(&imu), config.switches.decode(&sw))
        else {
            return;
        };
        let mut s = Sensors {
            time: c.index as f64 * period,
            imu_pitch: r.pitch,
            imu_pitch_rate: r.pitch_rate,
            imu_accel: r.accel,
            contact,
            ..Sensors::default()
        };
        for (i, (sc, f)) in scaling.iter().zip(&c.feedback).enumerate() {
            let f = f.unwrap_or_default();
            s.joint_pos[i] = sc.angle(f.position);
            s.joint_vel[i] = sc.rate(f.velocity);
        }
        if let Some(speed) = c.speed {
            // A refused speed changes nothing, in the run and here.
            let _ = controller.set_speed(speed);
        }
        let out = controller.step(&s);
        report.cycles += 1;
        let mut differs = false;
        for ((sc, rec), t) in scaling.iter().zip(&c.recorded).zip(out.torque) {
            let recorded = rec.map_or(0, |r| r.torque_permille);
            let d = (i32::from(sc.permille(t)) - i32::from(recorded)).abs();
            report.max_permille_diff = report.max_permille_diff.max(d);
            differs |= d != 0;
        }
        report.differing += u64::from(differs);
    };
    while let Some(rec) = reader
        .next_record()
        .map_err(|e| format!("{}: {e}", log.display()))?
    {
        let CanAnyFrame::Normal(f) = rec.frame else {
            continue;
        };
        let Id::Standard(id) = f.id() else {
            continue;
        };
        let id = id.as_raw();
        let data = f.data();
        if id == cob::SYNC {
            if let Some(c) = cycle.take() {
                finish(&c, &mut report);
            }
            cycle = Some(Cycle {
                index: syncs,
                ..Cycle::default()
            });
            syncs += 1;
            continue;
        }
        let Some(c) = cycle.as_mut() else {
            continue;
        };
        if id == config.imu.id {
            c.imu = Some(copy(data));
        } else if id == config.switches.id {
            c.switches = Some(copy(data));
        } else if let Some(command) = config.speed_command.filter(|s| s.id == id) {
            c.speed = command.decode(data).or(c.speed);
        } else {
            let (function, node) = cob::split(id);
            if let Some(i) = nodes.iter().position(|&n| n == node) {
                match function {
                    cob::TPDO1 => c.feedback[i] = Feedback::decode(data),
                    // The cycle's first RPDO; a safe-state command may follow it.
                    cob::RPDO1 if c.recorded[i].is_none() => c.recorded[i] = Command::decode(data),
                    _ => {}
                }
            }
        }
    }
    if let Some(c) = cycle.take() {
        finish(&c, &mut report);
    }
    Ok(report)
}
