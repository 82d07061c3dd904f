//! One touchdown optimization (Eq. 7) from a perturbed state of a steady 0.3 m/s walk, warm
//! and cold (criterion), plus the median and p99 of warm solves over many perturbed states.

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use slipwalk::params::SlipParams;
use slipwalk::slip::{
    SpringParams, StepContext, StiffnessOptimizer, StiffnessSettings, TouchdownState,
    desired_touchdown, return_map,
};

/// Touchdown state, context and `u` after walking `steps` optimized steps toward `target`.
fn steady_walk(
    opt: &StiffnessOptimizer,
    target: &TouchdownState,
    steps: usize,
) -> (TouchdownState, StepContext, SpringParams) {
    let p = &opt.params;
    let (mut x, mut u) = (*target, p.initial_u);
    let mut ctx = StepContext::start(p, &x);
    for _ in 0..steps {
        u = opt.optimize(&x, &ctx, target, &u).u_or(&u);
        let (step, _) = return_map(p, &x, &ctx, &u, target).expect("steady walk");
        (x, ctx) = (step.touchdown, step.next_context);
    }
    (x, ctx, u)
}

fn bench(c: &mut Criterion) {
    let p = SlipParams::fig4();
    let opt = StiffnessOptimizer::new(p, StiffnessSettings::default());
    let target = desired_touchdown(0.3, 0.41);
    let (x, ctx, warm) = steady_walk(&opt, &target, 12);
    let perturbed = x + TouchdownState::new(0.005, 0.01, 0.0005);
    c.bench_function("stiffness_warm", |b| {
        b.iter(|| opt.optimize(black_box(&perturbed), &ctx, &target, black_box(&warm)))
    });
    let cold = SpringParams::new(2000.0, 2000.0, 50.0, 50.0);
    c.bench_function("stiffness_cold", |b| {
        b.iter(|| opt.optimize(black_box(&perturbed), &ctx, &target, black_box(&cold)))
    });
    // Warm solves over a grid of perturbations: ±1 cm/s in v_x, ±5 cm/s in v_y, ±1 mm in h.
    let mut times = Vec::new();
    let mut evaluations = Vec::new();
    for _ in 0..5 {
        for i in 0..5 {
            for j in 0..5 {
                for k in 0..5 {
                    let d = |n: i32, s: f64| f64::from(n - 2) * 0.5 * s;
                    let xp = x + TouchdownState::new(d(i, 0.01), d(j, 0.05), d(k, 0.001));
                    let t = Instant::now();
                    let r = opt.optimize(black_box(&xp), &ctx, &target, black_box(&warm));
                    times.push(t.elapsed().as_secs_f64() * 1e6);
                    evaluations.push(r.best().map_or(0, |s| s.evaluations));
                }
            }
        }
    }
    times.sort_by(f64::total_cmp);
    evaluations.sort_unstable();
    let at = |q: f64| times[((times.len() - 1) as f64 * q).round() as usize];
    println!(
        "stiffness_warm over {} perturbed states: median {:.1} us, p99 {:.1} us, max {:.1} us; \
         return-map evaluations median {}, max {}",
        times.len(),
        at(0.5),
        at(0.99),
        times[times.len() - 1],
        evaluations[evaluations.len() / 2],
        evaluations[evaluations.len() - 1]
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
