//! The whole-body controller's contact forces (log.csv `force_*`) against MuJoCo's: what the
//! WBC asks of the stance foot is what MuJoCo's touch sensor measures under those torques on
//! the next tick. This checks the chain the WBC's force rests on at once: the rigid-body model
//! against MuJoCo's, the estimated state, the contact point on the foot sphere and the torques
//! through the plugin.

use slipwalk::Config;
use slipwalk_sim::scene;
use slipwalk_sim::walk::{self, WalkOptions};

#[test]
fn the_stance_force_is_the_one_mujoco_measures() {
    let mut options = WalkOptions::new(scene::resolve("flat").unwrap());
    options.duration = 6.0;
    let run = walk::run(&options).unwrap();
    assert!(!run.summary.fell, "fell after {} steps", run.summary.steps);
    let mu = Config::paper().robot.friction;
    let mut errors = Vec::new();
    for (now, next, stance) in walk::stance_pairs(&run.ticks) {
        let f = &now.diagnostics.contact_force;
        let (s, w) = (2 * stance.index(), 2 * stance.other().index());
        assert!(
            f[w].abs() < 1e-9 && f[w + 1].abs() < 1e-9,
            "swing foot force {f:?}"
        );
        let (fx, fz) = (f[s], f[s + 1]);
        assert!(
            fz > 0.0 && fx.abs() <= mu * fz + 1e-9,
            "outside the cone: {f:?}"
        );
        errors.push(((next.touch[stance.index()] - fz) / fz).abs());
    }
    assert!(errors.len() > 1000, "{} single-support ticks", errors.len());
    errors.sort_by(f64::total_cmp);
    let (median, p90) = (errors[errors.len() / 2], errors[errors.len() * 9 / 10]);
    // Measured: median 0.4 %, 90th percentile 0.6 %.
    assert!(
        median < 0.02 && p90 < 0.05,
        "|touch − F_z| / F_z: median {median}, p90 {p90}"
    );
}
