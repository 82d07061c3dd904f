//! Issue 6: `slipwalk walk` through the `slipwalk.walker` MuJoCo plugin (libslipwalk_mujoco.so,
//! built by `cargo build --release -p slipwalk-mujoco`; `cargo xtask test` does it first) and
//! through the in-process controller give the same trajectory on flat ground, and the plugin
//! hands the runner the same diagnostics (published in `plugin_state`), with speed changes and
//! a stop too (the plugin takes them in its `plugin_state` speed value).

use slipwalk::placement_velocity::PlacementVelocity;
use slipwalk_sim::scene::{self, Scene};
use slipwalk_sim::speed_change::SpeedChange;
use slipwalk_sim::walk::{self, Driver, WalkOptions, WalkRun};
use slipwalk_tests::models_dir;

#[test]
fn plugin_and_inprocess_trajectories_agree_on_flat_for_5_s() {
    let flat = scene::resolve("flat").unwrap();
    assert_plugin_matches_inprocess(flat, PlacementVelocity::Measured, 5.0, &[]);
}

/// A speed change reaches the plugin's controller on the tick it reaches the in-process one.
#[test]
fn plugin_and_inprocess_agree_through_speed_changes() {
    let flat = scene::resolve("flat").unwrap();
    let changes = [
        SpeedChange {
            time: 1.5,
            speed: 0.1,
        },
        SpeedChange {
            time: 3.0,
            speed: 0.4,
        },
    ];
    let run = assert_plugin_matches_inprocess(flat, PlacementVelocity::Measured, 4.5, &changes);
    let speeds: Vec<f64> = run.steps.iter().map(|s| s.desired_speed).collect();
    assert!(
        speeds.contains(&0.1) && speeds.last() == Some(&0.4),
        "{speeds:?}"
    );
    // The gait ramped its commanded speed down and up again: the touchdowns show it.
    let slowest = run.steps.iter().map(|s| s.com_vel[0]).fold(1.0, f64::min);
    assert!(slowest < 0.2, "{slowest}");
}

/// A stop (speed 0) and a new start run in the plugin's controller as in the in-process one.
#[test]
fn plugin_and_inprocess_agree_through_a_stop_and_a_new_start() {
    let flat = scene::resolve("flat").unwrap();
    let changes = [
        SpeedChange {
            time: 1.5,
            speed: 0.0,
        },
        SpeedChange {
            time: 3.5,
            speed: 0.3,
        },
    ];
    let run = assert_plugin_matches_inprocess(flat, PlacementVelocity::Measured, 5.5, &changes);
    let status = |t: f64| run.ticks.iter().find(|k| k.time >= t).unwrap().status;
    assert_eq!(status(3.0), slipwalk::Status::Standing);
    assert_eq!(status(5.4), slipwalk::Status::Walking);
}

/// The plugin's `<config key="placement" value="predicted"/>` is the in-process
/// `--placement predicted`.
#[test]
fn plugin_and_inprocess_agree_with_the_predicted_placement() {
    let models = models_dir();
    let walker = std::fs::read_to_string(models.join("walker.xml")).unwrap();
    let speed = r#"<config key="speed" value="0.3"/>"#;
    assert!(walker.contains(speed));
    let walker = walker.replace(speed, r#"<config key="placement" value="predicted"/>"#);
    let dir = std::env::temp_dir().join(format!("slipwalk-predicted-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("walker.xml"), walker).unwrap();
    let scene = format!(
        "<mujoco model=\"flat_predicted\"><include file=\"{}\"/><include file=\"walker.xml\"/>\
         <worldbody><geom type=\"plane\" size=\"0 0 0.05\"/></worldbody></mujoco>",
        models.join("biped.xml").display()
    );
    let path = dir.join("scene.xml");
    std::fs::write(&path, scene).unwrap();
    let scene = scene::resolve(path.to_str().unwrap()).unwrap();
    assert_plugin_matches_inprocess(scene, PlacementVelocity::Predicted, 3.0, &[]);
}

/// Both drivers walk `scene` for `duration` s: the same true state and torques to 1e-9, and the
/// same diagnostics. Returns the plugin's run.
fn assert_plugin_matches_inprocess(
    scene: Scene,
    placement: PlacementVelocity,
    duration: f64,
    changes: &[SpeedChange],
) -> WalkRun {
    let options = |driver| WalkOptions {
        driver,
        duration,
        placement,
        speed_changes: changes.to_vec(),
        ..WalkOptions::new(scene.clone())
    };
    let plugin = walk::run(&options(Driver::Plugin)).unwrap();
    let inprocess = walk::run(&options(Driver::InProcess)).unwrap();
    let ticks = (duration / 0.002).round() as usize;
    assert_eq!(plugin.ticks.len(), ticks, "the plugin run ended early");
    assert_eq!(plugin.ticks.len(), inprocess.ticks.len());
    let mut worst = 0.0_f64;
    for (p, i) in plugin.ticks.iter().zip(&inprocess.ticks) {
        assert_eq!(p.time, i.time);
        let (a, b) = (&p.truth, &i.truth);
        let values = |t: &slipwalk_sim::ground_truth::TrueState| {
            [
                t.com[0],
                t.com[1],
                t.com_vel[0],
                t.com_vel[1],
                t.pitch,
                t.hip[0],
                t.hip[1],
                t.feet[0][0],
                t.feet[0][1],
                t.feet[1][0],
                t.feet[1][1],
            ]
        };
        for (x, y) in values(a).iter().zip(values(b)) {
            worst = worst.max((x - y).abs());
        }
        for (x, y) in p.torque.iter().zip(i.torque) {
            worst = worst.max((x - y).abs());
        }
    }
    assert!(worst <= 1e-9, "largest difference {worst:e}");
    // The diagnostics the plugin published: the same touchdowns, spring and status per tick,
    // the same CoM reference and contact forces.
    assert!(plugin.steps.len() > 10, "{} touchdowns", plugin.steps.len());
    assert_eq!(plugin.steps.len(), inprocess.steps.len());
    for (p, i) in plugin.steps.iter().zip(&inprocess.steps) {
        assert_eq!((p.n, p.time, p.stance), (i.n, i.time, i.stance));
        assert_eq!(p.spring, i.spring);
        assert_eq!(p.touchdown.solve_status, i.touchdown.solve_status);
        for (x, y) in p.touchdown.state.iter().zip(i.touchdown.state) {
            assert!((x - y).abs() <= 1e-9);
        }
    }
    for (p, i) in plugin.ticks.iter().zip(&inprocess.ticks) {
        assert_eq!(p.status, i.status);
        assert_eq!(p.diagnostics.step, i.diagnostics.step);
        let (a, b) = (&p.diagnostics, &i.diagnostics);
        let published = a.com_reference.iter().chain(&a.contact_force);
        for (x, y) in published.zip(b.com_reference.iter().chain(&b.contact_force)) {
            assert!((x - y).abs() <= 1e-9);
        }
    }
    // The runs walked (not stood still): the hip moved forward.
    let end = &plugin.ticks.last().unwrap().truth;
    assert!(
        end.hip[0] > plugin.ticks[0].truth.hip[0] + 0.2,
        "{:?}",
        end.hip
    );
    plugin
}

#[test]
fn plugin_mode_rejects_options_the_scene_config_does_not_have() {
    let options = WalkOptions {
        driver: Driver::Plugin,
        speed: 0.5,
        duration: 0.1,
        ..WalkOptions::new(scene::resolve("flat").unwrap())
    };
    let e = walk::run(&options).unwrap_err().to_string();
    assert!(
        e.contains("--speed 0.5") && e.contains("--inprocess"),
        "{e}"
    );
}
