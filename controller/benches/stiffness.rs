//! One touchdown optimization (Eq. 7) from a perturbed state, warm and cold.

use criterion::{Criterion, criterion_group, criterion_main};
use slipwalk::params::SlipParams;
use slipwalk::slip::{
    SpringParams, StepContext, StiffnessOptimizer, StiffnessSettings, TouchdownState,
    desired_touchdown,
};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let p = SlipParams::fig4();
    let opt = StiffnessOptimizer::new(p, StiffnessSettings::default());
    let nominal = TouchdownState::new(0.3, 0.0, 0.40);
    let ctx = StepContext::start(&p, &nominal);
    let target = desired_touchdown(0.26, 0.40);
    // The warm start: the solution from the unperturbed state.
    let warm = opt
        .optimize(&nominal, &ctx, &target, &p.initial_u)
        .u_or(&p.initial_u);
    let perturbed = TouchdownState::new(0.31, 0.005, 0.401);
    c.bench_function("stiffness_warm", |b| {
        b.iter(|| opt.optimize(black_box(&perturbed), &ctx, &target, black_box(&warm)))
    });
    let cold = SpringParams::new(2000.0, 2000.0, 50.0, 50.0);
    c.bench_function("stiffness_cold", |b| {
        b.iter(|| opt.optimize(black_box(&perturbed), &ctx, &target, black_box(&cold)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
