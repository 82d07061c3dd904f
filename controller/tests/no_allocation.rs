//! The pieces of the 500 Hz path allocate nothing: the rigid-body model, an HQP solve after
//! construction, a stiffness optimization with a reference tick (whole controller ticks while
//! walking in MuJoCo: sim/tests/controller_no_alloc.rs). Allocations are counted by a global
//! allocator wrapper on the test's own thread (libtest's threads may allocate meanwhile).

mod common;

use common::{Rng, random_stack, wbc_like};
use slipwalk::hqp::{HqpSettings, HqpSolver, QpBackend};
use slipwalk::model::{ModelTerms, RobotModel, Vector7};
use slipwalk::params::{RobotParams, SlipParams};
use slipwalk::slip::{
    ComReference, StepContext, StiffnessOptimizer, StiffnessSettings, TouchdownState,
    desired_touchdown,
};

#[path = "support/counting_alloc.rs"]
mod counting_alloc;

use counting_alloc::allocations;

#[global_allocator]
static GLOBAL: counting_alloc::Counting = counting_alloc::Counting;

#[test]
fn compute_does_not_allocate() {
    let model = RobotModel::new(&RobotParams::table2()).unwrap();
    let mut out = ModelTerms::default();
    let mut q = Vector7::from([0.1, 0.45, 0.05, -0.3, 0.6, 0.2, 0.4]);
    let qd = Vector7::from([0.3, -0.1, 0.2, 1.0, -2.0, 0.5, 1.5]);

    // The counter sees allocations (so a zero below means something).
    let before = allocations();
    let v: Vec<u8> = Vec::with_capacity(16);
    drop(std::hint::black_box(v));
    assert!(allocations() > before);

    let before = allocations();
    for i in 0..1000 {
        q[3] += 1e-3 * i as f64;
        model.compute(&q, &qd, &mut out).unwrap();
        std::hint::black_box(&out);
    }
    assert_eq!(allocations(), before);
}

#[test]
fn solves_do_not_allocate_after_construction() {
    let mut rng = Rng::new(3);
    let (mut p, x1, z1) = wbc_like(&mut rng);
    let (q, _) = random_stack(&mut rng, 9, &[3, 2, 3], 10);
    let mut wbc = HqpSolver::new(&p, QpBackend::ActiveSet, HqpSettings::default());
    let mut plain = HqpSolver::new(&q, QpBackend::ActiveSet, HqpSettings::default());
    let before = allocations();
    let mut active = 0;
    for tick in 0..200 {
        // Rewrite the tasks in place, as a controller does every tick.
        let shift = 1e-3 * (tick as f64).sin();
        for t in 0..4 {
            let task = &mut p.tasks_mut()[t];
            task.b_mut()[0] += shift;
        }
        let sol = wbc.solve_with_top(&p, &x1, &z1).unwrap();
        active += sol
            .levels
            .iter()
            .map(|l| l.active_constraints)
            .sum::<usize>();
        plain.solve(&q).unwrap();
    }
    let after = allocations();
    assert_eq!(after - before, 0, "allocations during 200 solves");
    assert!(active > 0, "the inequality path was exercised");
    let probe = std::hint::black_box(vec![1u8; 8]);
    assert!(
        allocations() > after && probe.len() == 8,
        "the counter counts"
    );
}

#[test]
fn optimization_and_reference_tick_do_not_allocate() {
    let p = SlipParams::fig4();
    let x = TouchdownState::new(0.3, 0.0, 0.40);
    let ctx = StepContext::start(&p, &x);
    let target = desired_touchdown(0.26, 0.40);
    let opt = StiffnessOptimizer::new(p, StiffnessSettings::default());
    let before = allocations();
    let result = opt.optimize(&x, &ctx, &target, &p.initial_u);
    let u = result.u_or(&p.initial_u);
    let mut reference = ComReference::new(&p, &x, &ctx, &u, &target).unwrap();
    let sample = reference.tick().unwrap();
    let after = allocations();
    assert!(result.best().is_some() && sample.time > 0.0);
    assert_eq!(after - before, 0, "allocations in optimize + tick");
}
