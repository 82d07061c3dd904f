//! Hardware-in-the-loop without kernel CAN: the real runtime over `CanSocket::from(OwnedFd)`
//! on a `UnixDatagram` pair against the emulated robot (support/emulator.rs, MuJoCo physics).

mod support;

use slipwalk::{Controller, Status};
use slipwalk_can::candump::CandumpLog;
use slipwalk_can::cia402::DriveState;
use slipwalk_can::stop::{StartupError, StopReason};
use slipwalk_can::{Runtime, replay};
use std::sync::atomic::AtomicBool;
use support::emulator::{EmulatorClock, Faults};

type Rt = Runtime<slipwalk_can::bus::SocketBus, EmulatorClock>;

fn runtime(faults: Faults, log: Option<CandumpLog>) -> Rt {
    let mut master = support::master(faults, log);
    master.start_up().expect("start-up");
    let controller = Controller::new(master.config().controller().unwrap()).unwrap();
    Runtime::new(master, controller, None)
}

/// Every drive produces no torque and is out of operation enabled; with `strict`, each went
/// through quick stop to switch on disabled and the emulator saw at most 2 SYNCs from the
/// first disabled drive on.
fn assert_safe(rt: &mut Rt, strict: bool) {
    let emu = &rt.master.clock_mut().emulator;
    for d in &emu.drives {
        assert_eq!(d.torque(), 0.0, "node {}", d.node);
        assert_ne!(d.state, DriveState::OperationEnabled, "node {}", d.node);
        if strict {
            assert_eq!(d.state, DriveState::SwitchOnDisabled, "node {}", d.node);
        }
    }
    if strict {
        assert!(emu.drives.iter().all(|d| d.saw_quick_stop));
        let n = emu.syncs_after_disable.expect("a drive was disabled");
        assert!(n <= 2, "{n} SYNCs after the safe state began");
    }
}

#[test]
fn a_dropped_frame_in_50_ends_in_the_safe_state_as_a_stale_frame() {
    let mut rt = runtime(
        Faults {
            drop_every: Some(50),
            ..Faults::default()
        },
        None,
    );
    let report = rt.run(5000, &AtomicBool::new(false));
    assert!(
        matches!(
            report.reason,
            StopReason::StalePdo { .. }
                | StopReason::StaleImu { .. }
                | StopReason::StaleSwitches { .. }
        ),
        "{}",
        report.reason
    );
    assert!(report.cycles < 10, "{} cycles", report.cycles);
    assert!(rt.master.clock_mut().emulator.dropped >= 1);
    assert_safe(&mut rt, false);
}

#[test]
fn a_heartbeat_that_stops_ends_in_the_safe_state() {
    let mut rt = runtime(
        Faults {
            heartbeat_stops: Some((10, 2)),
            ..Faults::default()
        },
        None,
    );
    let report = rt.run(5000, &AtomicBool::new(false));
    let StopReason::HeartbeatTimeout { node, silent_ms } = report.reason else {
        panic!("{}", report.reason);
    };
    assert_eq!(node, 2);
    assert!(silent_ms > 150.0 && silent_ms < 210.0, "{silent_ms}");
    assert_safe(&mut rt, true);
}

#[test]
fn an_emcy_ends_in_the_safe_state_with_its_code() {
    let mut rt = runtime(
        Faults {
            emcy: Some((20, 3)),
            ..Faults::default()
        },
        None,
    );
    let report = rt.run(5000, &AtomicBool::new(false));
    let StopReason::Emergency(e) = report.reason else {
        panic!("{}", report.reason);
    };
    assert_eq!((e.node, e.code, e.register), (3, 0x2310, 0x03));
    assert_eq!(report.cycles, 19);
    assert!(report.reason.to_string().contains("over-current"));
    // Node 3 is in fault (no torque); the others went through quick stop to disabled.
    let emu = &rt.master.clock_mut().emulator;
    assert_eq!(emu.drives[2].state, DriveState::Fault);
    for d in [0, 1, 3] {
        assert_eq!(emu.drives[d].state, DriveState::SwitchOnDisabled);
        assert!(emu.drives[d].saw_quick_stop);
    }
    assert_safe(&mut rt, false);
}

#[test]
fn a_drive_refusing_enable_fails_start_up_and_disables_all() {
    let mut master = support::master(
        Faults {
            refuse_enable: Some(4),
            ..Faults::default()
        },
        None,
    );
    let e = master.start_up().unwrap_err();
    let StartupError::Enable { node, state, .. } = e else {
        panic!("{e}");
    };
    assert_eq!((node, state), (4, DriveState::SwitchedOn));
    let emu = &master.clock_mut().emulator;
    for d in &emu.drives {
        assert_eq!(d.torque(), 0.0);
        assert_eq!(d.state, DriveState::SwitchOnDisabled, "node {}", d.node);
    }
}

#[test]
fn a_late_sync_is_a_missed_deadline_and_ends_in_the_safe_state() {
    let mut rt = runtime(Faults::default(), None);
    let start = rt.master.clock_mut().t;
    rt.master.clock_mut().late = Some((start + 60_000_000, 700_000));
    let report = rt.run(5000, &AtomicBool::new(false));
    let StopReason::MissedDeadline { cycle, late_us } = report.reason else {
        panic!("{}", report.reason);
    };
    assert!((28..=30).contains(&cycle), "{cycle}");
    assert!(late_us >= 500.0, "{late_us}");
    assert_safe(&mut rt, true);
}

#[test]
fn bus_off_ends_in_the_safe_state() {
    let mut rt = runtime(
        Faults {
            bus_off: Some(15),
            ..Faults::default()
        },
        None,
    );
    let report = rt.run(5000, &AtomicBool::new(false));
    assert_eq!(report.reason, StopReason::BusOff, "{}", report.reason);
    assert_eq!(report.cycles, 14, "the cycle of the 15th SYNC stops");
    assert!(report.reason.to_string().contains("bus-off"));
    assert_safe(&mut rt, true);
}

#[test]
fn the_stop_flag_stops_into_the_safe_state() {
    let mut rt = runtime(Faults::default(), None);
    let report = rt.run(5000, &AtomicBool::new(true));
    assert_eq!(report.reason, StopReason::Interrupted);
    assert_safe(&mut rt, true);
}

#[test]
fn a_replay_of_a_candump_log_reproduces_the_recorded_torques() {
    let dir = std::env::temp_dir().join(format!("slipwalk-can-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.log");
    let log = CandumpLog::create(&path, "emu0").unwrap();
    let mut rt = runtime(Faults::default(), Some(log));
    // Speed commands mid-walk, and one the controller refuses: the replay takes them too.
    rt.master.clock_mut().emulator.operator = vec![(600, 0.1), (900, 9.0), (1000, 0.5)];
    let report = rt.run(1500, &AtomicBool::new(false));
    assert_eq!(report.reason, StopReason::Finished, "{}", report.reason);
    assert_eq!((rt.last.speed, report.refused_speed_commands), (0.5, 1));
    drop(rt);
    let r = replay::replay(&support::config(), &path).unwrap();
    assert_eq!(r.cycles, 1500);
    assert_eq!(r.max_permille_diff, 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Issue 8 acceptance: the robot walks 10 s at 0.3 m/s over the CAN runtime.
#[test]
fn the_robot_walks_10_s_at_0_3_m_s_over_can() {
    let mut rt = runtime(Faults::default(), None);
    let report = rt.run(5000, &AtomicBool::new(false));
    let (height, walked) = rt.master.clock_mut().emulator.pose();
    eprintln!(
        "walk over CAN: {} after {} cycles, torso height {height:.3} m, walked {walked:.3} m",
        report.reason, report.cycles
    );
    assert_eq!(report.reason, StopReason::Finished, "{}", report.reason);
    assert_eq!(report.hqp_failed_cycles, 0);
    assert!(height > 0.35, "{height}");
    assert!(walked > 0.3 * 10.0 * 0.7, "{walked}");
}

/// An operator's speed commands over CAN: 0.1 m/s after 3 s, then a refused 5 m/s. The robot
/// slows to 0.1 m/s and keeps it; the refused command is counted and changes nothing.
#[test]
fn speed_commands_over_can_change_the_walking_speed() {
    let mut rt = runtime(Faults::default(), None);
    rt.master.clock_mut().emulator.operator = vec![(1500, 0.1), (2600, 5.0)];
    let stop = AtomicBool::new(false);
    rt.start_cycles();
    // (cycle, speed in force) before and after each command, and the distance walked.
    let (mut speeds, mut walked) = (Vec::new(), Vec::new());
    for k in 0..4500 {
        rt.cycle(&stop).expect("a cycle");
        if [1400, 1600, 2700].contains(&k) {
            speeds.push(rt.last.speed);
        }
        if k == 2499 || k == 4499 {
            walked.push(rt.master.clock_mut().emulator.pose().1);
        }
    }
    assert_eq!(speeds, [0.3, 0.1, 0.1]);
    let speed = (walked[1] - walked[0]) / 4.0;
    eprintln!("speed command over CAN: {speed:.3} m/s over the last 4 s");
    assert!((speed - 0.1).abs() < 0.05, "{speed} m/s over the last 4 s");
    assert!(rt.master.clock_mut().emulator.operator.is_empty());
    assert_eq!(rt.refused_speed_commands(), 1);
}

/// An operator's 0 over CAN stops the robot, which stands still, and 0.3 walks it off again.
#[test]
fn a_speed_command_of_zero_over_can_stops_the_robot_until_the_next_one() {
    let mut rt = runtime(Faults::default(), None);
    rt.master.clock_mut().emulator.operator = vec![(1500, 0.0), (3500, 0.3)];
    let stop = AtomicBool::new(false);
    rt.start_cycles();
    // (cycle, status, hip x) at 5, 6.5 and 10 s.
    let mut seen = Vec::new();
    for k in 0..5000 {
        rt.cycle(&stop).expect("a cycle");
        if [2500, 3250, 4999].contains(&k) {
            let x = rt.master.clock_mut().emulator.pose().1;
            seen.push((k, rt.last.status, x));
        }
    }
    let [(_, at_5, x_5), (_, at_6_5, x_6_5), (_, at_10, x_10)] = seen[..] else {
        panic!("{seen:?}")
    };
    assert_eq!(
        [at_5, at_6_5, at_10],
        [Status::Standing, Status::Standing, Status::Walking]
    );
    assert!((x_6_5 - x_5).abs() < 0.005, "{seen:?}");
    assert!(x_10 - x_6_5 > 0.5, "{seen:?}");
}

/// With `--features vcan`: the same start-up and 1 s of cycles over the kernel's vcan0, the
/// emulator on a second socket; skipped with a message where AF_CAN or vcan0 is missing.
#[cfg(feature = "vcan")]
#[test]
fn the_runtime_runs_over_vcan0() {
    use slipwalk_can::bus::SocketBus;
    let (Ok(ours), Ok(theirs)) = (SocketBus::open("vcan0"), SocketBus::open("vcan0")) else {
        eprintln!("SKIPPED: vcan0 cannot be opened (no AF_CAN on this kernel or no vcan0)");
        return;
    };
    let config = support::config();
    let emulator = support::emulator::Emulator::new(&config, theirs);
    let clock = EmulatorClock {
        t: 0,
        emulator,
        late: None,
    };
    let mut master = slipwalk_can::Master::new(config, ours, clock, None);
    master.start_up().expect("start-up over vcan0");
    let controller = Controller::new(master.config().controller().unwrap()).unwrap();
    let mut rt = Runtime::new(master, controller, None);
    let report = rt.run(500, &AtomicBool::new(false));
    assert_eq!(report.reason, StopReason::Finished, "{}", report.reason);
}
