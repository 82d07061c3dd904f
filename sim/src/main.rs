fn main() {
    let run = slipwalk_sim::slip_experiment::run(&Default::default()).unwrap();
    for s in &run.steps {
        println!(
            "{:2} t={:.3} vx={:.4}/{:.4} vy={:+.4} h={:.4}/{:.4} u=[{:.0} {:.0} {:.1} {:.1}] {:?} r={:.2e} lmax={:.4} {:.0}us",
            s.n,
            s.t,
            s.achieved[0],
            s.desired[0],
            s.achieved[1],
            s.achieved[2],
            s.desired[2],
            s.u[0],
            s.u[1],
            s.u[2],
            s.u[3],
            s.status,
            s.residual,
            s.max_leg_length,
            s.solve_us
        );
    }
}
