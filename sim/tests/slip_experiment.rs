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

/// Issue 2's expected outcome: every step converges, from touchdown 2 on `v_x` within
/// 0.01 m/s and `h` within 2 mm of the desired touchdown state, the leg shorter than `l_slack`;
/// `ks1 < ks2` on average while accelerating and the reverse while decelerating (§2.4).
#[test]
fn expected_outcome() {
    let r = run(&SlipExperiment::default()).unwrap();
    let m = metrics(&r);
    assert!(r.steps.iter().all(|s| s.status == SolveStatus::Converged));
    assert!(m.max_velocity_error <= 0.01, "{}", m.max_velocity_error);
    assert!(m.max_height_error <= 0.002, "{}", m.max_height_error);
    assert!(m.max_leg_length < 0.5);
    let mean_dk = |range: std::ops::Range<usize>| {
        let n = range.len() as f64;
        range
            .map(|i| r.steps[i].u[1] - r.steps[i].u[0])
            .sum::<f64>()
            / n
    };
    // Steps 1–9 optimize toward a faster touchdown, steps 17–20 toward a slower one.
    assert!(
        mean_dk(0..9) > 0.0,
        "accelerating: ks2 - ks1 = {}",
        mean_dk(0..9)
    );
    assert!(
        mean_dk(16..20) < 0.0,
        "decelerating: ks2 - ks1 = {}",
        mean_dk(16..20)
    );
}
