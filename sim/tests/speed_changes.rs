//! `--speed-change T,V` (`WalkOptions::speed_changes`): the runner hands each change to the
//! walker on the first tick at or after its time, records the desired speed in force, judges
//! touchdowns against it, and the controller follows it in MuJoCo (through the plugin as well:
//! plugin_vs_inprocess.rs).

use slipwalk::{Actuation, Sensors};
use slipwalk_sim::scene;
use slipwalk_sim::speed_change::SpeedChange;
use slipwalk_sim::walk::{self, Driver, WalkOptions, WalkRun};
use slipwalk_sim::walk_log;
use slipwalk_sim::walker::Walker;

fn change(time: f64, speed: f64) -> SpeedChange {
    SpeedChange { time, speed }
}

fn flat(changes: Vec<SpeedChange>, duration: f64) -> WalkOptions {
    WalkOptions {
        duration,
        speed_changes: changes,
        ..WalkOptions::new(scene::resolve("flat").unwrap())
    }
}

/// Joint PD to the start pose (it stands for the second the test needs); remembers when it
/// was told which speed.
struct Recorder<'a> {
    time: f64,
    told: &'a mut Vec<(f64, f64)>,
}

impl Walker for Recorder<'_> {
    fn step(&mut self, s: &Sensors) -> Actuation {
        self.time = s.time;
        slipwalk_tests::hold_stand(s)
    }

    fn set_speed(&mut self, speed: f64) -> Result<(), String> {
        // Called before the tick's step: the time is the tick before's.
        self.told.push((self.time, speed));
        Ok(())
    }
}

/// A walker that takes no speed changes.
struct Fixed;

impl Walker for Fixed {
    fn step(&mut self, _: &Sensors) -> Actuation {
        Actuation::default()
    }
}

#[test]
fn each_change_reaches_the_walker_on_its_tick_and_is_recorded() {
    // MuJoCo's time is a running sum of timesteps: the tick at 1 s reads a hair less.
    let changes = vec![change(0.01, 0.2), change(0.0301, 0.0), change(1.0, 0.5)];
    let options = flat(changes, 1.1);
    let mut told = Vec::new();
    let run = walk::run_with(&options, |_| {
        Ok(Recorder {
            time: f64::NAN,
            told: &mut told,
        })
    })
    .unwrap();
    assert!(!run.summary.fell, "{:?}", run.summary.fall_reason);
    // Told before the ticks at 0.010, 0.032 and 1.000 s, the first at or after each change.
    let when: Vec<(f64, f64)> = told.iter().map(|&(t, v)| ((t * 1e3).round(), v)).collect();
    assert_eq!(when, [(8.0, 0.2), (30.0, 0.0), (998.0, 0.5)]);
    let desired_at = |t: f64| {
        run.ticks
            .iter()
            .find(|k| (k.time - t).abs() < 1e-9)
            .unwrap()
            .desired_speed
    };
    let at = [0.008, 0.010, 0.030, 0.032, 0.998, 1.0].map(desired_at);
    assert_eq!(at, [0.3, 0.2, 0.2, 0.0, 0.0, 0.5]);
    let log = walk_log::ticks_table(&run.ticks, false);
    let header: Vec<&str> = log.lines().next().unwrap().split(',').collect();
    let column = header.iter().position(|c| *c == "speed_desired").unwrap();
    let row_at_1_s = log.lines().find(|l| l.starts_with("1.0000,")).unwrap();
    assert_eq!(row_at_1_s.split(',').nth(column), Some("0.500000"));
    assert_eq!(run.summary.speed_changes, options.speed_changes);
    assert_eq!(run.summary.desired_speed_mps, 0.3);
}

#[test]
fn bad_changes_are_refused() {
    let message = |options: &WalkOptions| {
        walk::run_with(options, |_| Ok(Fixed))
            .unwrap_err()
            .to_string()
    };
    let out_of_order = message(&flat(vec![change(2.0, 0.1), change(1.0, 0.2)], 4.0));
    assert!(
        out_of_order.contains("at 1 s: the changes' times must increase"),
        "{out_of_order}"
    );
    let late = message(&flat(vec![change(4.0, 0.1)], 4.0));
    assert!(late.contains("before the run's end (4 s)"), "{late}");
    for time in [f64::NAN, -1.0, f64::INFINITY] {
        let m = message(&flat(vec![change(time, 0.1), change(2.0, 0.2)], 4.0));
        assert!(m.contains("the time must be finite and ≥ 0"), "{time}: {m}");
    }
    for speed in [-0.1, 2.5, f64::NAN] {
        let m = message(&flat(vec![change(1.0, speed)], 4.0));
        assert!(
            m.contains("the speed must be in [0, 2] m/s"),
            "{speed}: {m}"
        );
    }
    let refused = message(&flat(vec![change(0.01, 0.2)], 0.1));
    assert!(refused.contains("takes no speed change"), "{refused}");
}

/// Touchdowns of `run` from `from` s to `to` s: their true CoM v_x.
fn touchdown_speeds(run: &WalkRun, from: f64, to: f64) -> Vec<f64> {
    run.steps
        .iter()
        .filter(|s| (from..to).contains(&s.time))
        .map(|s| s.com_vel[0])
        .collect()
}

/// 0.3 m/s, 0.1 from 6 s, 0.3 again from 12 s: the controller settles at each speed.
#[test]
fn the_controller_follows_speed_changes_on_flat_ground() {
    let options = WalkOptions {
        driver: Driver::InProcess,
        ..flat(vec![change(6.0, 0.1), change(12.0, 0.3)], 18.0)
    };
    let run = walk::run(&options).unwrap();
    assert!(!run.summary.fell, "{:?}", run.summary.fall_reason);
    for (from, to, desired) in [(4.0, 6.0, 0.3), (10.0, 12.0, 0.1), (16.0, 18.0, 0.3)] {
        let v = touchdown_speeds(&run, from, to);
        assert!(v.len() >= 7, "{from}–{to} s: {v:?}");
        assert!(
            v.iter().all(|v| (v - desired).abs() <= 0.05),
            "{from}–{to} s, desired {desired}: {v:?}"
        );
        assert!(
            run.steps
                .iter()
                .filter(|s| (from..to).contains(&s.time))
                .all(|s| s.desired_speed == desired)
        );
    }
    // The summary judges each touchdown against the speed then in force, skipping the 3
    // touchdowns of the start-up and of each change's ramp.
    let skip = |i: usize, t: f64| {
        let after = |c: f64| run.steps[..i].iter().filter(|p| p.time >= c).count();
        i < 3 || (6.0..12.0).contains(&t) && after(6.0) < 3 || t >= 12.0 && after(12.0) < 3
    };
    let expected = run
        .steps
        .iter()
        .enumerate()
        .filter(|&(i, s)| !skip(i, s.time))
        .map(|(_, s)| (s.com_vel[0] - s.desired_speed).abs())
        .fold(0.0, f64::max);
    assert_eq!(run.summary.max_speed_error_mps, Some(expected));
    assert!(expected < 0.1, "{expected}");
}

/// Set to 0 while walking, the robot steps in place: it goes on walking, without drifting
/// (it moves less than 0.15 m over the last 4 s).
#[test]
fn a_speed_of_zero_while_walking_steps_in_place() {
    let options = WalkOptions {
        driver: Driver::InProcess,
        ..flat(vec![change(4.0, 0.0)], 12.0)
    };
    let run = walk::run(&options).unwrap();
    assert!(!run.summary.fell, "{:?}", run.summary.fall_reason);
    let v = touchdown_speeds(&run, 8.0, 12.0);
    assert!(v.len() >= 14, "{v:?}");
    assert!(v.iter().all(|v| v.abs() <= 0.05), "{v:?}");
    let last = run.ticks.last().unwrap();
    let at_8_s = run.ticks.iter().find(|t| t.time >= 8.0).unwrap();
    let drift = last.truth.com[0] - at_8_s.truth.com[0];
    assert!(drift.abs() < 0.15, "{drift} m");
    assert_eq!(last.status, slipwalk::Status::Walking);
    assert_eq!(last.desired_speed, 0.0);
}
