//! A level of the whole-body QP that fails is reported (`Diagnostics::hqp_failed_levels`,
//! summary.json's `hqp_failed_ticks`, log.csv's `hqp_failed_levels`), not passed over. No
//! level has failed in a walk with the default settings; here a torque limit of 0.5 N·m, far
//! below what standing needs, with an active-set limit of one iteration makes every level
//! that must clamp several torques at once fail.

use slipwalk::Controller;
use slipwalk_sim::scene;
use slipwalk_sim::walk::{self, WalkOptions, controller_config};
use slipwalk_sim::walk_log::ticks_table;

fn flat(seconds: f64) -> WalkOptions {
    let mut options = WalkOptions::new(scene::resolve("flat").unwrap());
    options.duration = seconds;
    options
}

#[test]
fn failed_levels_reach_the_diagnostics_summary_and_log() {
    let run = walk::run_with(&flat(3.0), |setup| {
        let mut config = controller_config(setup);
        config.hqp.active_set.max_iterations = 1;
        config.robot.torque_limit = 0.5;
        Ok(Controller::new(config).unwrap())
    })
    .unwrap();
    let failed: Vec<u32> = run
        .ticks
        .iter()
        .map(|t| t.diagnostics.hqp_failed_levels)
        .filter(|&bits| bits != 0)
        .collect();
    // Measured: 101 of the 102 ticks before the collapse is detected.
    assert!(
        failed.len() * 2 > run.ticks.len(),
        "{} of {} ticks",
        failed.len(),
        run.ticks.len()
    );
    assert_eq!(run.summary.hqp_failed_ticks, failed.len());
    let table = run.summary.table();
    assert!(
        table.contains(&format!("a level failed on {} ticks", failed.len())),
        "{table}"
    );
    // Five levels below the closed-form dynamics: contact … CoM x; the contact level, the
    // first to clamp the torques, fails on each (measured: 0b10111 and 0b10011).
    assert!(
        failed.iter().all(|&bits| bits < 1 << 5 && bits & 1 == 1),
        "{failed:?}"
    );
    let log = ticks_table(&run.ticks, false);
    let mut lines = log.lines();
    let column = lines
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == "hqp_failed_levels")
        .expect("log.csv column");
    let logged = lines
        .filter(|l| l.split(',').nth(column) != Some("0"))
        .count();
    assert_eq!(logged, failed.len());
}

#[test]
fn the_default_settings_fail_no_level_on_flat_ground() {
    let run = walk::run(&flat(6.0)).unwrap();
    assert!(!run.summary.fell);
    assert!(run.summary.steps > 10, "{} steps", run.summary.steps);
    assert_eq!(run.summary.hqp_failed_ticks, 0);
    assert!(!run.summary.table().contains("level failed"));
}
