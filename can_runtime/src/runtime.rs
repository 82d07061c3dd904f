//! The 500 Hz loop. Each cycle k with deadline d_k = t_0 + k·T:
//! sleep to d_k (absolute) → SYNC → sleep to d_k + `read_after_sync_us` → read the TPDOs,
//! IMU and switch frames → checks (deadline, freshness, heartbeats, EMCY, bus-off, stop
//! flag) → `Controller::step` → RPDOs (controlword 0x000F, target torque) → CSV row.
//!
//! Safe state (README "Safe state"): on any fault in cycle k, that cycle sends zero torque
//! with controlword QUICK STOP (0x0002) and a SYNC, cycle k+1 sends DISABLE VOLTAGE (0x0000)
//! and a SYNC, then NMT pre-operational; the reason is logged. No allocation in the cycle.

use crate::bus::Bus;
use crate::cia402::controlword;
use crate::clock::Clock;
use crate::cycle_log::CycleLog;
use crate::master::Master;
use crate::stop::StopReason;
use crate::timing::{CycleStats, Schedule};
use slipwalk::{Controller, Sensors, Status};
use std::sync::atomic::{AtomicBool, Ordering};

/// One cycle's data, for the CSV and for tests.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CycleRecord {
    pub cycle: u64,
    pub late_ns: u64,
    pub work_ns: u64,
    pub sensors: Sensors,
    pub torque: [f64; 4],
    pub permille: [i16; 4],
    pub status: Status,
    /// The whole-body QP's levels that failed this cycle, as bits (`Diagnostics`); 0 normally.
    pub hqp_failed_levels: u32,
    /// The desired speed in force (m/s): `controller.speed`, or the last speed command taken.
    pub speed: f64,
}

/// How a run ended.
#[derive(Debug, Clone)]
pub struct RunReport {
    pub reason: StopReason,
    pub cycles: u64,
    pub stats: CycleStats,
    /// Cycles on which a level of the whole-body QP failed (its task went untracked).
    pub hqp_failed_cycles: u64,
    /// Speed commands the controller refused (outside its range), each ignored.
    pub refused_speed_commands: u64,
}

/// The loop around a controller.
pub struct Runtime<B: Bus, C: Clock> {
    pub master: Master<B, C>,
    controller: Controller,
    csv: Option<CycleLog>,
    pub last: CycleRecord,
    schedule: Schedule,
    /// Cycles completed since [`Runtime::start_cycles`].
    cycle: u64,
    stats: CycleStats,
    hqp_failed_cycles: u64,
    refused_speed_commands: u64,
}

impl<B: Bus, C: Clock> Runtime<B, C> {
    pub fn new(master: Master<B, C>, controller: Controller, csv: Option<CycleLog>) -> Self {
        Self {
            master,
            controller,
            csv,
            last: CycleRecord::default(),
            schedule: Schedule { t0: 0, period: 0 },
            cycle: 0,
            stats: CycleStats::default(),
            hqp_failed_cycles: 0,
            refused_speed_commands: 0,
        }
    }

    fn sensors(&self, time: f64) -> Sensors {
        let m = &self.master;
        let mut s = Sensors {
            time,
            imu_pitch: m.imu.pitch,
            imu_pitch_rate: m.imu.pitch_rate,
            imu_accel: m.imu.accel,
            contact: m.contact,
            ..Sensors::default()
        };
        for (i, d) in m.drives.iter().enumerate() {
            s.joint_pos[i] = d.scaling.angle(d.feedback.position);
            s.joint_vel[i] = d.scaling.rate(d.feedback.velocity);
        }
        s
    }

    fn freshness(&self, cycle: u64) -> Option<StopReason> {
        let m = &self.master;
        if let Some(d) = m.drives.iter().find(|d| !d.fresh) {
            return Some(StopReason::StalePdo {
                cycle,
                node: d.node,
            });
        }
        if !m.imu_fresh {
            return Some(StopReason::StaleImu { cycle });
        }
        (!m.switches_fresh).then_some(StopReason::StaleSwitches { cycle })
    }

    /// Speed commands refused since [`Runtime::start_cycles`].
    pub fn refused_speed_commands(&self) -> u64 {
        self.refused_speed_commands
    }

    /// The first deadline one period from now; statistics cleared.
    pub fn start_cycles(&mut self) {
        let period = u64::from(self.master.config.bus.period_us) * 1000;
        self.schedule = Schedule::start(&mut self.master.clock, period);
        self.cycle = 0;
        self.stats = CycleStats::default();
        self.hqp_failed_cycles = 0;
        self.refused_speed_commands = 0;
        // Only commands received once the loop runs count (replay sees no earlier cycle).
        self.master.speed_command = None;
    }

    /// One cycle (module docs); `Err` is why the loop must enter the safe state. Allocates
    /// nothing.
    pub fn cycle(&mut self, stop: &AtomicBool) -> Result<(), StopReason> {
        let b = &self.master.config.bus;
        let read_after = u64::from(b.read_after_sync_us) * 1000;
        let max_late = u64::from(b.max_late_us) * 1000;
        let (cycle, period) = (self.cycle, self.schedule.period);
        let deadline = self.schedule.deadline(cycle);
        let (woke, late) = self.schedule.wait(&mut self.master.clock, cycle);
        self.stats.lateness.record(late);
        if late > max_late {
            return Err(StopReason::MissedDeadline {
                cycle,
                late_us: late as f64 / 1000.0,
            });
        }
        self.master.sync();
        self.master.clock.sleep_until(woke + read_after);
        self.master.drain();
        let now = self.master.clock.now_ns();
        self.master.check_heartbeats(now);
        if let Some(r) = self.master.fault.or_else(|| self.freshness(cycle)) {
            return Err(r);
        }
        if stop.load(Ordering::Relaxed) {
            return Err(StopReason::Interrupted);
        }
        if let Some(speed) = self.master.speed_command.take() {
            // The range first: a refusal's error message would allocate.
            let valid = slipwalk::Config::is_valid_speed(speed);
            let refused = !valid || self.controller.set_speed(speed).is_err();
            self.refused_speed_commands += u64::from(refused);
        }
        let time = (deadline - self.schedule.t0) as f64 * 1e-9;
        let sensors = self.sensors(time);
        let out = self.controller.step(&sensors);
        if out.status == Status::Fault {
            return Err(StopReason::ControllerFault {
                time,
                status: out.status,
            });
        }
        let drives = &self.master.drives;
        let permille: [i16; 4] = std::array::from_fn(|i| drives[i].scaling.permille(out.torque[i]));
        self.master
            .send_commands(controlword::ENABLE_OPERATION, &permille);
        let done = self.master.clock.now_ns();
        let work = done.saturating_sub(woke);
        self.stats.work.record(work);
        self.last = CycleRecord {
            cycle,
            late_ns: late,
            work_ns: work,
            sensors,
            torque: out.torque,
            permille,
            status: out.status,
            hqp_failed_levels: out.diagnostics.hqp_failed_levels,
            speed: self.controller.config().speed,
        };
        self.hqp_failed_cycles += u64::from(out.diagnostics.hqp_failed_levels != 0);
        if let Some(csv) = self.csv.as_mut() {
            let _ = csv.row(&self.last);
        }
        self.cycle += 1;
        if done > deadline + period {
            return Err(StopReason::MissedDeadline {
                cycle,
                late_us: (done - deadline - period) as f64 / 1000.0,
            });
        }
        Ok(())
    }

    /// Run up to `max_cycles` cycles (or until `stop` is set or a fault), then the safe state.
    pub fn run(&mut self, max_cycles: u64, stop: &AtomicBool) -> RunReport {
        self.start_cycles();
        let mut reason = StopReason::Finished;
        while self.cycle < max_cycles {
            if let Err(r) = self.cycle(stop) {
                reason = r;
                break;
            }
        }
        let cycles = self.cycle;
        let (deadline, period) = (self.schedule.deadline(cycles), self.schedule.period);
        self.master.enter_safe_state(Some(deadline + period));
        if reason.is_fault() {
            eprintln!("slipwalk-can: safe state: {reason}");
        }
        if let Some(csv) = self.csv.as_mut() {
            let _ = csv.flush();
        }
        RunReport {
            reason,
            cycles,
            stats: self.stats.clone(),
            hqp_failed_cycles: self.hqp_failed_cycles,
            refused_speed_commands: self.refused_speed_commands,
        }
    }
}
