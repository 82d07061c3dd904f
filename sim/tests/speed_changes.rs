//! `--speed-change T,V` (`WalkOptions::speed_changes`): the runner hands each change to the
//! walker on the first tick at or after its time, records the desired speed in force, judges
//! touchdowns against it, and the controller follows it in MuJoCo (through the plugin as well:
//! plugin_vs_inprocess.rs); at 0 it stops, and a standing robot steps when pushed.

use slipwalk::{Actuation, Sensors};
use slipwalk_sim::push::Push;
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

/// The ticks of `run` within `from..to` s.
fn ticks(run: &WalkRun, from: f64, to: f64) -> impl Iterator<Item = &walk::TickRecord> {
    run.ticks
        .iter()
        .filter(move |t| (from..to).contains(&t.time))
}

/// Asserts that over `from..to` s the robot stands at rest, its CoM at least 2 cm inside the
/// feet and both feet loaded (more than 5 N each).
fn assert_standing_at_rest(run: &WalkRun, from: f64, to: f64) {
    for t in ticks(run, from, to) {
        let at = t.time;
        assert_eq!(t.status, slipwalk::Status::Standing, "{at} s");
        assert!(
            t.truth.com_vel[0].abs() < 0.005,
            "{at} s: {:?}",
            t.truth.com_vel
        );
        let [r, l] = t.truth.feet.map(|f| f[0]);
        let x = t.truth.com[0];
        assert!(
            x > r.min(l) + 0.02 && x < r.max(l) - 0.02,
            "{at} s: {x} in {r}, {l}"
        );
        assert!(t.touch.iter().all(|&f| f > 5.0), "{at} s: {:?} N", t.touch);
    }
}

/// Set to 0 while walking at 0.3 m/s, the robot stops in one step ([`slipwalk::stop`]) and
/// stands; set to 0.3 again, it walks off at 0.3 m/s.
#[test]
fn a_speed_of_zero_stops_the_robot_and_a_new_speed_starts_it_again() {
    let options = WalkOptions {
        driver: Driver::InProcess,
        ..flat(vec![change(4.0, 0.0), change(7.0, 0.3)], 12.0)
    };
    let run = walk::run(&options).unwrap();
    assert!(!run.summary.fell, "{:?}", run.summary.fall_reason);
    // The first touchdown after the change begins the last step: no other until the restart.
    let stopping = touchdown_speeds(&run, 4.0, 7.0);
    assert_eq!(stopping.len(), 1, "{stopping:?}");
    assert!(ticks(&run, 4.5, 7.0).all(|t| t.status == slipwalk::Status::Standing));
    assert_standing_at_rest(&run, 5.5, 7.0);
    // summary.json's stop: from the last touchdown to the new start's first step.
    let [[from, to]] = run.summary.stood_s[..] else {
        panic!("{:?}", run.summary.stood_s)
    };
    assert!(
        (4.1..4.6).contains(&from) && (7.0..7.5).contains(&to),
        "{from}–{to} s"
    );
    let v = touchdown_speeds(&run, 9.0, 12.0);
    assert!(v.len() >= 12, "{v:?}");
    assert!(v.iter().all(|v| (v - 0.3).abs() <= 0.05), "{v:?}");
    assert_eq!(run.ticks.last().unwrap().status, slipwalk::Status::Walking);
}

/// The course's 21° ramps: the robot stops on the ramp up and at the foot of the ramp down,
/// and walks on. On the ramp down no stand holds: stopped at 10.9, 11.1, …, 12.7 s the robot
/// steps out of each stand it makes on the ramp within 0.1 s, and stands at its foot, the back
/// foot 0.3–10 cm past the ramp's end (the version before the push episodes on the predicted
/// placement: 2 cm before it to 14 cm past it). The stop at 12.7 s stands from 13.0 s, its
/// back foot 3 mm past the ramp's end. (The stop came at 12.6 s until
/// the knee range and at 11.7 s until those push episodes: the walk reaches the ramp at
/// another time with each.)
#[test]
fn the_robot_stops_and_starts_again_on_the_ramps() {
    let changes = vec![
        change(6.0, 0.0),
        change(8.5, 0.3),
        change(12.7, 0.0),
        change(15.0, 0.3),
    ];
    let options = WalkOptions {
        driver: Driver::InProcess,
        duration: 20.0,
        speed_changes: changes,
        ..WalkOptions::new(scene::resolve("course").unwrap())
    };
    let run = walk::run(&options).unwrap();
    assert!(!run.summary.fell, "{:?}", run.summary.fall_reason);
    // A foot on the ramp up (x 1.17–1.67 m; the other on the plateau above), then at the foot
    // of the ramp down (2.31–2.81 m, and 1 cm of the flat beyond it).
    for (from, to, ground) in [(7.5, 8.5, 1.17..1.67), (14.5, 15.0, 2.31..2.82)] {
        assert_standing_at_rest(&run, from, to);
        let feet = run
            .ticks
            .iter()
            .find(|t| t.time >= from)
            .unwrap()
            .truth
            .feet;
        assert!(feet.iter().any(|f| ground.contains(&f[0])), "{feet:?}");
    }
    assert!(run.summary.distance_m > 3.0, "{}", run.summary.distance_m);
}

/// `duration` s on `flat` in process at `speed`, pushed by `impulse` N·s over 0.1 s from `time`.
fn pushed_on_flat(speed: f64, time: f64, impulse: f64, duration: f64) -> WalkRun {
    let options = WalkOptions {
        driver: Driver::InProcess,
        speed,
        pushes: vec![Push {
            time,
            impulse,
            duration: 0.1,
        }],
        ..flat(Vec::new(), duration)
    };
    walk::run(&options).unwrap()
}

/// A robot standing at the speed 0 that is pushed ±3 N·s steps (the capture point reached a
/// foot) and stands again at rest. Before, any push of 1 N·s or more toppled it.
#[test]
fn a_pushed_standing_robot_steps_and_stands_again() {
    for impulse in [3.0, -3.0] {
        let run = pushed_on_flat(0.0, 2.0, impulse, 7.0);
        assert!(
            !run.summary.fell,
            "{impulse}: {:?}",
            run.summary.fall_reason
        );
        assert!(!run.steps.is_empty(), "{impulse}: no step");
        assert_standing_at_rest(&run, 6.0, 7.0);
    }
}

/// A push back during the start-up push (0.5–0.7 s at 0.3 m/s): at −2 N·s the robot stands
/// again and starts over, at −4 N·s its back foot steps; either way it walks on at the
/// desired speed. Before, both fell within 0.5 s (the start-up push's reference pulled the
/// CoM forward while the front foot unloaded).
#[test]
fn a_push_back_during_the_start_up_push_stands_or_steps_back_and_the_walk_goes_on() {
    for impulse in [-2.0, -4.0] {
        let run = pushed_on_flat(0.3, 0.6, impulse, 6.0);
        let s = &run.summary;
        assert!(!s.fell, "{impulse}: {:?}", s.fall_reason);
        let late = touchdown_speeds(&run, 4.0, 6.0);
        assert!(late.len() >= 6, "{impulse}: {late:?}");
        assert!(
            late.iter().all(|v| (v - 0.3).abs() < 0.05),
            "{impulse}: {late:?}"
        );
    }
}
