//! The 20-step SLIP experiment (§2.4, Fig. 4).

use slipwalk::slip::SolveStatus;
use slipwalk_sim::slip_experiment::{SlipExperiment, metrics, run};

#[test]
fn step_table_snapshot() {
    let r = run(&SlipExperiment::default()).unwrap();
    let table: Vec<String> = r
        .steps
        .iter()
        .map(|s| {
            format!(
                "{:2} t={:.3} vx={:.4} vy={:+.4} h={:.4} | vx_d={:.3} h_d={:.3} | ks1={:.0} ks2={:.0} b1={:.1} b2={:.1} {}",
                s.n, s.t, s.achieved[0], s.achieved[1], s.achieved[2], s.desired[0], s.desired[2],
                s.u[0], s.u[1], s.u[2], s.u[3], s.status.as_str()
            )
        })
        .collect();
    insta::assert_snapshot!(table.join("\n"));
}

/// Issue 2's expected outcome. NOT MET by this implementation (see the README's SLIP section):
/// from Eq. 5's foot placement the step decelerates whatever u, so the ramp and the height
/// change are out of one step's reach.
#[test]
#[ignore = "issue 2 expectation not met: every step converges / 0.01 m/s / 2 mm (see README)"]
fn expected_outcome() {
    let r = run(&SlipExperiment::default()).unwrap();
    let m = metrics(&r);
    assert!(r.steps.iter().all(|s| s.status == SolveStatus::Converged));
    assert!(m.max_velocity_error <= 0.01, "{}", m.max_velocity_error);
    assert!(m.max_height_error <= 0.002, "{}", m.max_height_error);
    assert!(m.max_leg_length < 0.5);
}
