//! The MuJoCo side of `slipwalk walk`: scene resolution, the sensor mapping against MuJoCo's
//! true state, the control loop's timing, pushes, noise and the output files. The walkers
//! here are test fixtures (zero torque, or joint PD holding the stand keyframe), not walking.

use std::path::PathBuf;

use slipwalk::placement_velocity::PlacementVelocity;
use slipwalk::{Actuation, Sensors};
use slipwalk_sim::push::Push;
use slipwalk_sim::scene::{self, Scene};
use slipwalk_sim::sensor_map::{self, JOINTS, SensorMap};
use slipwalk_sim::walk::{self, Driver, WalkError, WalkOptions, WalkRun};
use slipwalk_sim::walk_report;
use slipwalk_sim::walker::Walker;
use slipwalk_tests::Rng;

fn models() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models")
}

/// A fresh directory under the system temp dir.
fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("slipwalk-walk-io-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A scene file `scene.xml` in a temp dir: `body` inside `<mujoco>` (absolute includes).
fn temp_scene(name: &str, body: &str) -> Scene {
    let path = temp_dir(name).join("scene.xml");
    std::fs::write(&path, format!("<mujoco model=\"{name}\">{body}</mujoco>")).unwrap();
    scene::resolve(path.to_str().unwrap()).unwrap()
}

fn robot_include() -> String {
    format!(
        "<include file=\"{}\"/>",
        models().join("biped.xml").display()
    )
}

/// Zero torque.
#[derive(Default)]
struct Limp;

impl Walker for Limp {
    fn step(&mut self, _: &Sensors) -> Actuation {
        Actuation::default()
    }
}

/// Joint-space PD to the stand keyframe (a fixture for I/O tests; it does not balance).
struct HoldStand;

impl Walker for HoldStand {
    fn step(&mut self, s: &Sensors) -> Actuation {
        slipwalk_tests::hold_stand(s)
    }
}

/// A run of [`Limp`] and the sensors it was given (the tick records hold them).
fn run_limp(options: &WalkOptions) -> (Result<WalkRun, WalkError>, Vec<Sensors>) {
    let run = walk::run_with(options, |_| Ok(Limp));
    let seen = run
        .as_ref()
        .map(|r| r.ticks.iter().map(|t| t.sensors).collect())
        .unwrap_or_default();
    (run, seen)
}

#[test]
fn scenes_by_name_and_path() {
    let flat = scene::resolve("flat").unwrap();
    assert_eq!(flat.name, "flat");
    assert!(
        flat.path.ends_with("models/scenes/flat.xml"),
        "{:?}",
        flat.path
    );
    let large = scene::resolve("large/course").unwrap();
    assert!(large.path.ends_with("scenes/large/course.xml"));
    let path = models().join("scenes/push.xml");
    let by_path = scene::resolve(path.to_str().unwrap()).unwrap();
    assert_eq!((by_path.name.as_str(), by_path.path), ("push", path));
    let err = scene::resolve("moon").unwrap_err();
    for name in ["flat", "course", "push", "large/course", "large/flat"] {
        assert!(
            err.available.iter().any(|a| a == name),
            "{name} in {:?}",
            err.available
        );
    }
    let message = err.to_string();
    assert!(
        message.contains("moon") && message.contains("large/course"),
        "{message}"
    );
    assert!(scene::resolve("../biped").is_err());
}

#[test]
fn sensors_match_mujoco_state() {
    for file in ["scenes/flat.xml", "scenes/large/flat.xml"] {
        let model = walk::load_model(&models().join(file), walk::Driver::InProcess).unwrap();
        let map = SensorMap::new(&model).unwrap();
        let mut data = model.make_data();
        let mut rng = Rng(11);
        for k in 0..25 {
            data.reset_keyframe(0).unwrap();
            if k > 0 {
                // Lifted clear of the floor: no contacts.
                data.qpos_mut()[1] += 1.0;
                for i in 2..7 {
                    data.qpos_mut()[i] = rng.uniform(-3.0, 3.0);
                }
                for i in 0..7 {
                    data.qvel_mut()[i] = rng.uniform(-3.0, 3.0);
                }
            }
            data.forward();
            let m = map.read(&data);
            let (qpos, qvel) = (data.qpos().to_vec(), data.qvel().to_vec());
            for i in 0..4 {
                assert_eq!(m.joint_pos[i], qpos[3 + i], "{file} {k} {}", JOINTS[i]);
                assert_eq!(m.joint_vel[i], qvel[3 + i], "{file} {k} {}", JOINTS[i]);
            }
            assert!(
                (m.pitch - qpos[2]).abs() < 1e-9,
                "{file} {k}: {} vs {}",
                m.pitch,
                qpos[2]
            );
            assert!((m.pitch_rate - qvel[2]).abs() < 1e-9, "{file} {k}");
            assert_eq!(m.time, data.time());
            if k > 0 {
                assert_eq!(m.touch, [0.0, 0.0], "{file} {k}: lifted, no touch");
            }
        }
    }
}

/// Held still in the air against gravity (qfrc_applied = qfrc_bias, q̇ = 0), the accelerometer
/// reads the specific force −g in the torso frame: [−g sin θ, g cos θ] at pitch θ.
#[test]
fn accelerometer_reads_gravity_when_static() {
    let model =
        walk::load_model(&models().join("scenes/flat.xml"), walk::Driver::InProcess).unwrap();
    let map = SensorMap::new(&model).unwrap();
    let mut data = model.make_data();
    let mut rng = Rng(5);
    for _ in 0..10 {
        data.reset_keyframe(0).unwrap();
        data.qpos_mut()[1] += 1.0;
        for i in 2..7 {
            // The knees (4 and 6) within their stops (models/biped.xml), whose limit forces
            // would act otherwise.
            let low = if i == 4 || i == 6 { 0.1 } else { -1.5 };
            data.qpos_mut()[i] = rng.uniform(low, 1.5);
        }
        data.forward();
        let bias = data.qfrc_bias().to_vec();
        data.qfrc_applied_mut().copy_from_slice(&bias);
        data.forward();
        assert!(
            data.qacc().iter().all(|a| a.abs() < 1e-9),
            "{:?}",
            data.qacc()
        );
        let m = map.read(&data);
        let theta = data.qpos()[2];
        assert!((m.accel[0] + 9.81 * theta.sin()).abs() < 1e-9, "{m:?}");
        assert!((m.accel[1] - 9.81 * theta.cos()).abs() < 1e-9, "{m:?}");
    }
}

#[test]
fn loop_ticks_at_500_hz_and_contacts_switch() {
    let mut options = WalkOptions::new(scene::resolve("flat").unwrap());
    options.duration = 0.4;
    // The controller stands still for its first 0.5 s (GaitParams::stand_time).
    let run = walk::run(&options).unwrap();
    assert_eq!(run.ticks.len(), 200);
    for (k, t) in run.ticks.iter().enumerate() {
        assert!((t.sensors.time - 0.002 * k as f64).abs() < 1e-9, "tick {k}");
    }
    assert_eq!(run.summary.physics_steps_per_tick, 4);
    assert!(!run.summary.fell, "{:?}", run.summary.fall_reason);
    // Standing on the floor: both feet in contact after the first ticks.
    assert!(
        run.ticks[10..]
            .iter()
            .all(|t| t.sensors.contact == [true, true])
    );
    // In the air: none.
    let air = temp_scene("air", &robot_include());
    let (run, seen) = run_limp(&WalkOptions {
        duration: 0.1,
        ..WalkOptions::new(air)
    });
    run.unwrap();
    assert!(seen.iter().all(|s| s.contact == [false, false]));
}

/// The force written to `xfrc_applied` integrates to the impulse over exactly the window, on
/// a push that starts and ends between physics steps. In the air, where nothing else pushes
/// horizontally, MuJoCo's CoM x momentum follows it: within 1e-3 of the impulse (the limp
/// legs swing under the push and Euler steps with a changing mass matrix conserve momentum
/// only to O(dt²) per step, 1e-4 of the impulse here; a window off by one 0.5 ms physics step
/// would be off by 1 %).
#[test]
fn push_applies_its_impulse_in_its_window() {
    let air = temp_scene("push", &robot_include());
    let push: Push = "0.10025,-1.5,0.05".parse().unwrap();
    let options = WalkOptions {
        duration: 0.3,
        pushes: vec![push],
        ..WalkOptions::new(air)
    };
    let run = walk::run_with(&options, |_| Ok(Limp)).unwrap();
    let impulse: f64 = run
        .ticks
        .iter()
        .map(|t| t.push_force * walk::CONTROL_PERIOD)
        .sum();
    assert!((impulse - push.impulse).abs() < 1e-12, "{impulse}");
    for t in &run.ticks {
        let inside =
            t.time + walk::CONTROL_PERIOD > push.time && t.time < push.time + push.duration;
        assert_eq!(t.push_force != 0.0, inside, "t {}", t.time);
    }
    let model = walk::load_model(&options.scene.path, walk::Driver::InProcess).unwrap();
    let mass = sensor_map::robot_mass(&model);
    for t in &run.ticks {
        let expected = push.impulse * ((t.time - push.time) / push.duration).clamp(0.0, 1.0);
        let momentum = mass * t.truth.com_vel[0];
        if t.time <= push.time {
            assert!(momentum.abs() < 1e-15, "t {}: {momentum}", t.time);
        }
        let tolerance = 1e-3 * push.impulse.abs();
        assert!(
            (momentum - expected).abs() < tolerance,
            "t {}: {momentum} vs {expected}",
            t.time
        );
    }
}

#[test]
fn noise_is_deterministic_per_seed() {
    let scaled = |seed, noise_scale| {
        let options = WalkOptions {
            duration: 0.2,
            noise: seed,
            noise_scale,
            ..WalkOptions::new(scene::resolve("flat").unwrap())
        };
        run_limp(&options).1
    };
    let noisy = |seed| scaled(seed, 1.0);
    let (a, b, c, exact) = (noisy(Some(3)), noisy(Some(3)), noisy(Some(4)), noisy(None));
    assert_eq!(a, b);
    assert_ne!(a, c);
    assert_ne!(a, exact);
    // Joint angles are exact; velocities are not.
    assert!(
        a.iter()
            .zip(&exact)
            .all(|(n, e)| n.joint_pos == e.joint_pos)
    );
    assert!(
        a.iter()
            .zip(&exact)
            .any(|(n, e)| n.joint_vel != e.joint_vel)
    );
    // --noise-scale scales every deviation from the exact sensors (the limp robot moves the
    // same whatever it reads).
    let half = scaled(Some(3), 0.5);
    for ((h, n), e) in half.iter().zip(&a).zip(&exact) {
        let pairs = (0..4)
            .map(|j| {
                (
                    h.joint_vel[j] - e.joint_vel[j],
                    n.joint_vel[j] - e.joint_vel[j],
                )
            })
            .chain([
                (h.imu_pitch - e.imu_pitch, n.imu_pitch - e.imu_pitch),
                (
                    h.imu_accel[1] - e.imu_accel[1],
                    n.imu_accel[1] - e.imu_accel[1],
                ),
            ]);
        for (got, full) in pairs {
            assert!((got - 0.5 * full).abs() < 1e-9, "{got} vs {full}");
        }
    }
}

#[test]
fn start_shift_moves_the_robot_not_what_it_senses() {
    let run = |start_shift| {
        let options = WalkOptions {
            duration: 0.2,
            start_shift,
            ..WalkOptions::new(scene::resolve("flat").unwrap())
        };
        let (run, seen) = run_limp(&options);
        (run.unwrap(), seen)
    };
    let ((home, home_seen), (shifted, shifted_seen)) = (run(0.0), run(0.05));
    // On flat ground the shifted robot starts to fall the same way, 5 cm further on (until
    // the rounding of the positions tells the contacts' chatter apart).
    let start = home.ticks.iter().zip(&shifted.ticks).take(10);
    for (k, ((a, b), (s, t))) in start.zip(home_seen.iter().zip(&shifted_seen)).enumerate() {
        assert!(
            (b.truth.com[0] - a.truth.com[0] - 0.05).abs() < 1e-9,
            "tick {k}"
        );
        assert!(
            (b.truth.feet[0][0] - a.truth.feet[0][0] - 0.05).abs() < 1e-9,
            "tick {k}"
        );
        assert!((a.truth.com[1] - b.truth.com[1]).abs() < 1e-9, "tick {k}");
        let same = (0..4).all(|j| (s.joint_vel[j] - t.joint_vel[j]).abs() < 1e-6);
        assert!(same && s.contact == t.contact, "tick {k}: {s:?} vs {t:?}");
    }
    let bad = WalkOptions {
        start_shift: f64::NAN,
        ..WalkOptions::new(scene::resolve("flat").unwrap())
    };
    let message = run_limp(&bad).0.unwrap_err().to_string();
    assert!(message.contains("--start-shift"), "{message}");
}

#[test]
fn noise_scale_and_placement_are_checked() {
    let course = scene::resolve("course").unwrap();
    let negative = WalkOptions {
        noise: Some(1),
        noise_scale: -1.0,
        duration: 0.1,
        ..WalkOptions::new(course.clone())
    };
    let (run, _) = run_limp(&negative);
    let message = run.unwrap_err().to_string();
    assert!(message.contains("--noise-scale"), "{message}");
    // The plugin draws its own noise with the table's σ's.
    let plugin = WalkOptions {
        driver: Driver::Plugin,
        noise_scale: 0.5,
        duration: 0.1,
        ..WalkOptions::new(course)
    };
    let message = walk::run(&plugin).unwrap_err().to_string();
    assert!(message.contains("--noise-scale 0.5"), "{message}");
    // Nor a placement its <config> does not set.
    let predicted = WalkOptions {
        noise_scale: 1.0,
        placement: PlacementVelocity::Predicted,
        ..plugin
    };
    let message = walk::run(&predicted).unwrap_err().to_string();
    assert!(
        message.contains("--placement predicted but the plugin's placement is unset"),
        "{message}"
    );
}

/// A negative number on the command line reaches the range checks instead of reading as an
/// unknown option.
#[test]
fn negative_options_reach_the_range_checks() {
    for (args, expected) in [
        (
            &["walk", "--scene", "flat", "--inprocess", "--speed", "-1"][..],
            "must be in [0, 2] m/s, got -1",
        ),
        (
            &["walk", "--scene", "flat", "--inprocess", "--duration", "-1"],
            "--duration must be finite, at least one control period (0.002 s)",
        ),
        (
            &["falls", "--seeds", "1", "--noise-scale", "-1"],
            "--noise-scale must be finite and >= 0",
        ),
    ] {
        let output = std::process::Command::new(env!("CARGO_BIN_EXE_slipwalk"))
            .args(args)
            .args(["--out", temp_dir("negative").to_str().unwrap()])
            .output()
            .expect("run slipwalk");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(!output.status.success(), "{args:?} succeeded");
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
    }
}

#[test]
fn bad_scenes_are_errors() {
    let fast = temp_scene(
        "timestep",
        &format!("{}<option timestep=\"0.0003\"/>", robot_include()),
    );
    let (run, _) = run_limp(&WalkOptions::new(fast));
    assert!(matches!(run, Err(WalkError::Timestep(_))), "{run:?}");

    let robot = std::fs::read_to_string(models().join("biped.xml")).unwrap();
    let stripped = robot.replace("<touch name=\"foot_l_touch\" site=\"foot_l\"/>", "");
    assert_ne!(robot, stripped);
    let dir = temp_dir("missing");
    std::fs::write(dir.join("robot.xml"), stripped).unwrap();
    let path = dir.join("scene.xml");
    std::fs::write(&path, "<mujoco><include file=\"robot.xml\"/></mujoco>").unwrap();
    let (run, _) = run_limp(&WalkOptions::new(
        scene::resolve(path.to_str().unwrap()).unwrap(),
    ));
    let message = run.unwrap_err().to_string();
    assert!(message.contains("foot_l_touch"), "{message}");

    let (run, _) = run_limp(&WalkOptions {
        duration: -1.0,
        ..WalkOptions::new(scene::resolve("flat").unwrap())
    });
    assert!(matches!(run, Err(WalkError::Options(_))));

    // A scene without the robot says so first, whichever driver.
    let empty = temp_scene(
        "no-robot",
        "<worldbody><geom type=\"plane\" size=\"1 1 1\"/></worldbody>",
    );
    for driver in [Driver::Plugin, Driver::InProcess] {
        let message = walk::run(&WalkOptions {
            driver,
            ..WalkOptions::new(empty.clone())
        })
        .unwrap_err()
        .to_string();
        assert!(
            message.contains("has no robot (no body named \"torso\")"),
            "{message}"
        );
    }
}

/// The plugin's own error reaches the user whole: mujoco-rs keeps 99 characters of MuJoCo's
/// message, which ended before the key.
#[test]
fn a_bad_plugin_config_is_reported_in_full() {
    let walker = std::fs::read_to_string(models().join("walker.xml"))
        .unwrap()
        .replace("value=\"0.3\"", "value=\"fast\"");
    let dir = temp_dir("bad-config");
    std::fs::write(dir.join("walker.xml"), walker).unwrap();
    let path = dir.join("scene.xml");
    std::fs::write(
        &path,
        format!(
            "<mujoco>{}<include file=\"walker.xml\"/></mujoco>",
            robot_include()
        ),
    )
    .unwrap();
    for driver in [Driver::Plugin, Driver::InProcess] {
        let message = walk::run(&WalkOptions {
            driver,
            ..WalkOptions::new(scene::resolve(path.to_str().unwrap()).unwrap())
        })
        .unwrap_err()
        .to_string();
        let line = "config key 'speed' = 'fast': not a number";
        assert_eq!(message.matches(line).count(), 1, "{message}");
    }
}

/// The error of a run that must be refused.
fn limp_error(options: &WalkOptions) -> String {
    run_limp(options).0.unwrap_err().to_string()
}

/// Durations the log cannot hold or that make no tick, and pushes after the end, are refused
/// before the scene is loaded.
#[test]
fn durations_and_pushes_outside_the_run_are_refused() {
    let flat = scene::resolve("flat").unwrap();
    for duration in [0.0001, f64::INFINITY, 1e9, walk::MAX_DURATION + 1.0] {
        let message = limp_error(&WalkOptions {
            duration,
            ..WalkOptions::new(flat.clone())
        });
        assert!(
            message.contains("--duration must be finite"),
            "{duration}: {message}"
        );
    }
    let message = limp_error(&WalkOptions {
        duration: 1.0,
        pushes: vec!["1.5,2".parse().unwrap()],
        ..WalkOptions::new(flat)
    });
    assert!(
        message.contains("--push at 1.5 s starts after the run's end (1 s)"),
        "{message}"
    );
}

/// The plugin picks its robot from the model's mass unless its <config> names one: a --robot
/// that differs is an error, not ignored.
#[test]
fn a_robot_the_plugin_does_not_run_is_refused() {
    let flat = scene::resolve("flat").unwrap();
    let large = WalkOptions {
        driver: Driver::Plugin,
        robot: Some(slipwalk_sim::robot_preset::Robot::Large),
        duration: 0.1,
        ..WalkOptions::new(flat.clone())
    };
    let message = walk::run(&large).unwrap_err().to_string();
    assert!(
        message.contains("--robot large but the plugin's robot is auto, here paper"),
        "{message}"
    );
    let paper = WalkOptions {
        robot: Some(slipwalk_sim::robot_preset::Robot::Paper),
        ..large
    };
    assert!(walk::run(&paper).is_ok());
    // A 2 kg crate in the scene is not the robot's: the plugin and the runner both weigh the
    // torso's subtree, and agree on `paper` with or without --robot.
    let crate_scene = temp_scene(
        "crate",
        &format!(
            "{}<include file=\"{}\"/><worldbody><geom type=\"plane\" size=\"0 0 0.05\"/>\
             <body pos=\"2 0 0.1\"><freejoint/><inertial pos=\"0 0 0\" mass=\"2\" \
             diaginertia=\"0.01 0.01 0.01\"/><geom type=\"box\" size=\"0.1 0.1 0.1\"/>\
             </body></worldbody>",
            robot_include(),
            models().join("walker.xml").display()
        ),
    );
    for robot in [None, Some(slipwalk_sim::robot_preset::Robot::Paper)] {
        let run = walk::run(&WalkOptions {
            robot,
            scene: crate_scene.clone(),
            ..paper.clone()
        });
        let robot_run = run.map(|r| r.summary.robot);
        assert_eq!(
            robot_run,
            Ok(slipwalk_sim::robot_preset::Robot::Paper),
            "{robot:?}"
        );
    }
}

#[test]
fn outputs_of_a_short_run() {
    let options = WalkOptions {
        duration: 0.3,
        noise: Some(1),
        pushes: vec!["0.1,0.5".parse().unwrap()],
        ..WalkOptions::new(scene::resolve("flat").unwrap())
    };
    let run = walk::run_with(&options, |_| Ok(HoldStand)).unwrap();
    let dir = temp_dir("outputs");
    walk_report::write_outputs(&dir, &run, true).unwrap();
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    for key in [
        "scene",
        "fell",
        "distance_m",
        "duration_s",
        "steps",
        "desired_speed_mps",
        "mean_speed_mps",
        "max_speed_error_mps",
        "max_spring_length_m",
        "knee_range_rad",
        "ks_mean_npm",
        "b_mean_nspm",
        "tick_us",
        "hqp_us",
        "stiffness_us",
        "hqp_failed_ticks",
        "realtime_factor",
        "speed_changes",
    ] {
        assert!(summary.get(key).is_some(), "summary.json lacks {key}");
    }
    assert_eq!(summary["scene"], "flat");
    assert_eq!(summary["robot"], "paper");
    assert_eq!(summary["steps"], 0);
    assert!((summary["duration_s"].as_f64().unwrap() - 0.3).abs() < 1e-9);
    assert!(summary["tick_us"]["p99"].as_f64().unwrap() > 0.0);
    assert!(summary["realtime_factor"].as_f64().unwrap() > 0.0);
    assert_eq!(summary["noise"]["seed"], 1);
    let log = std::fs::read_to_string(dir.join("log.csv")).unwrap();
    assert_eq!(log.lines().count(), 1 + run.ticks.len());
    assert!(log.lines().next().unwrap().contains("true_com_x"));
    let steps = std::fs::read_to_string(dir.join("steps.csv")).unwrap();
    assert_eq!(steps.lines().count(), 1);
    for png in ["fig7.png", "fig8.png", "fig9.png", "contact.png"] {
        assert!(
            std::fs::metadata(dir.join(png)).unwrap().len() > 1000,
            "{png}"
        );
    }
}
