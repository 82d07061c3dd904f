//! One touchdown optimization (Eq. 7), warm and cold (criterion), plus the median and p99 of
//! warm solves over many touchdown states, for two presets:
//! - `fig4`: perturbed states of a steady 0.3 m/s walk of the §2.4 SLIP (10 kg);
//! - `robot`: the 4.87 kg walking robot of §4.1 ([`SlipParams::walking_robot`]) at
//!   `X = [v_x, v_y, h]`, `v_x` 0.15–0.35 m/s, `v_y` −0.1–0.05 m/s, `h` 0.39–0.41 m, warm-started
//!   from the static-equilibrium stiffness `m g/(l_slack − h_d)` ≈ 956 N/m. The context is
//!   that of six walked steps at `v_x` (`x_offset` = −ζ_x of Eq. 5 ≈ −K_vx·v_x; a context
//!   without the position lag Eq. 5 builds up makes most of these targets unreachable).
//!
//! The loops print wall-clock percentiles over all solves and over the best of the repeats of
//! each state (the latter filters out preemption by other processes on a shared machine).

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use slipwalk::params::SlipParams;
use slipwalk::slip::{
    SolveStatus, SpringParams, StepContext, StiffnessOptimizer, StiffnessSettings, TouchdownState,
    desired_touchdown, predict,
};

/// One solve: touchdown state, its context, target and warm start.
type Case = (TouchdownState, StepContext, TouchdownState, SpringParams);

/// Touchdown state, context and `u` after walking `steps` optimized steps toward `target`
/// from `u`.
fn walk(
    opt: &StiffnessOptimizer,
    target: &TouchdownState,
    mut u: SpringParams,
    steps: usize,
) -> (TouchdownState, StepContext, SpringParams) {
    let p = &opt.params;
    let mut x = *target;
    let mut ctx = StepContext::start(p, &x);
    for _ in 0..steps {
        u = opt.optimize(&x, &ctx, target, &u).u_or(&u);
        let step = predict(p, &x, &ctx, &u, target).expect("walk");
        (x, ctx) = (step.touchdown, step.next_context);
    }
    (x, ctx, u)
}

fn fig4_cases(opt: &StiffnessOptimizer) -> Vec<Case> {
    let target = desired_touchdown(0.3, 0.41);
    let (x, ctx, warm) = walk(opt, &target, opt.params.initial_u, 12);
    // ±1 cm/s in v_x, ±5 cm/s in v_y, ±1 mm in h.
    let d = |n: i32, s: f64| f64::from(n - 2) * 0.5 * s;
    let mut cases = Vec::new();
    for i in 0..5 {
        for j in 0..5 {
            for k in 0..5 {
                let dx = TouchdownState::new(d(i, 0.01), d(j, 0.05), d(k, 0.001));
                cases.push((x + dx, ctx, target, warm));
            }
        }
    }
    cases
}

fn robot_static_u(p: &SlipParams) -> SpringParams {
    let k = p.mass * p.gravity / (p.l_slack - p.com_height);
    SpringParams::new(k, k, 10.0, 10.0)
}

fn robot_cases(opt: &StiffnessOptimizer) -> Vec<Case> {
    let p = &opt.params;
    let warm = robot_static_u(p);
    let mut cases = Vec::new();
    for i in 0..5 {
        let v = 0.15 + 0.05 * f64::from(i);
        let target = desired_touchdown(v, p.com_height);
        let (_, ctx, _) = walk(opt, &target, warm, 6);
        for j in 0..4 {
            for k in 0..3 {
                let x =
                    TouchdownState::new(v, -0.1 + 0.05 * f64::from(j), 0.39 + 0.01 * f64::from(k));
                cases.push((x, ctx, target, warm));
            }
        }
    }
    cases
}

fn percentiles(name: &str, opt: &StiffnessOptimizer, cases: &[Case], repeats: usize) {
    let mut all = Vec::new();
    let mut best = vec![f64::INFINITY; cases.len()];
    let mut evaluations = Vec::new();
    let mut converged = 0;
    for _ in 0..repeats {
        for (i, (x, ctx, target, warm)) in cases.iter().enumerate() {
            let t = Instant::now();
            let r = opt.optimize(black_box(x), ctx, target, black_box(warm));
            let us = t.elapsed().as_secs_f64() * 1e6;
            all.push(us);
            best[i] = best[i].min(us);
            evaluations.push(r.best().map_or(0, |s| s.evaluations));
            converged += usize::from(r.status() == SolveStatus::Converged);
        }
    }
    let at = |v: &mut Vec<f64>, q: f64| {
        v.sort_by(f64::total_cmp);
        v[((v.len() - 1) as f64 * q).round() as usize]
    };
    evaluations.sort_unstable();
    println!(
        "{name} over {} states x {repeats}: median {:.1} us, p99 {:.1} us, max {:.1} us; \
         best of {repeats} per state: median {:.1} us, p99 {:.1} us; return-map evaluations \
         median {}, p99 {}, max {}; converged {}/{}",
        cases.len(),
        at(&mut all, 0.5),
        at(&mut all, 0.99),
        at(&mut all, 1.0),
        at(&mut best, 0.5),
        at(&mut best, 0.99),
        evaluations[evaluations.len() / 2],
        evaluations[(evaluations.len() - 1) * 99 / 100],
        evaluations[evaluations.len() - 1],
        converged / repeats,
        cases.len(),
    );
}

fn bench(c: &mut Criterion) {
    let fig4 = StiffnessOptimizer::new(SlipParams::fig4(), StiffnessSettings::default());
    let target = desired_touchdown(0.3, 0.41);
    let (x, ctx, warm) = walk(&fig4, &target, fig4.params.initial_u, 12);
    let perturbed = x + TouchdownState::new(0.005, 0.01, 0.0005);
    c.bench_function("stiffness_warm", |b| {
        b.iter(|| fig4.optimize(black_box(&perturbed), &ctx, &target, black_box(&warm)))
    });
    let cold = SpringParams::new(2000.0, 2000.0, 50.0, 50.0);
    c.bench_function("stiffness_cold", |b| {
        b.iter(|| fig4.optimize(black_box(&perturbed), &ctx, &target, black_box(&cold)))
    });
    let robot = StiffnessOptimizer::new(SlipParams::walking_robot(), StiffnessSettings::default());
    let robot_target = desired_touchdown(0.25, robot.params.com_height);
    let robot_warm = robot_static_u(&robot.params);
    let (_, robot_ctx, _) = walk(&robot, &robot_target, robot_warm, 6);
    let robot_x = TouchdownState::new(0.25, -0.05, 0.40);
    c.bench_function("stiffness_robot_warm", |b| {
        b.iter(|| {
            robot.optimize(
                black_box(&robot_x),
                &robot_ctx,
                &robot_target,
                black_box(&robot_warm),
            )
        })
    });
    percentiles("stiffness_warm (fig4)", &fig4, &fig4_cases(&fig4), 5);
    percentiles("stiffness_robot_warm", &robot, &robot_cases(&robot), 10);
}

criterion_group!(benches, bench);
criterion_main!(benches);
