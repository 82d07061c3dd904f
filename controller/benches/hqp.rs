//! HQP solve of a WBC-sized stack (§3.4): 18 variables, closed-form top level (Eq. 16) with
//! an 18×11 Z_1, 4 levels of 11/7/4/2 unknowns, 20 inequality rows, both backends.
//! `cargo bench -p slipwalk --bench hqp`

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::time::Instant;

use common::{Rng, wbc_like};
use criterion::{Criterion, criterion_group, criterion_main};
use slipwalk::hqp::{HqpSettings, HqpSolver, QpBackend};

fn hqp(c: &mut Criterion) {
    // A seed whose stack has active inequalities at several levels.
    let (p, x1, z1) = wbc_like(&mut Rng::new(5));
    for backend in [QpBackend::ActiveSet, QpBackend::Clarabel] {
        let mut s = HqpSolver::new(&p, backend, HqpSettings::default());
        let sol = s.solve_with_top(&p, &x1, &z1).unwrap();
        let active: Vec<usize> = sol.levels.iter().map(|l| l.active_constraints).collect();
        eprintln!("{backend}: active constraints per level {active:?}");
        // Alternate two nearby X_1* as consecutive ticks do.
        let mut x1b = x1.clone();
        x1b[0] += 1e-3;
        let mut flip = false;
        c.bench_function(&format!("hqp_wbc_18x20_{backend}"), |b| {
            b.iter(|| {
                flip = !flip;
                let x = if flip { &x1 } else { &x1b };
                black_box(s.solve_with_top(&p, x, &z1).unwrap().x[0])
            })
        });
        // Criterion reports sample means; the tick budget needs the tail of single solves.
        let runs = if backend == QpBackend::ActiveSet {
            20_000
        } else {
            2_000
        };
        let mut times: Vec<f64> = (0..runs)
            .map(|i| {
                let x = if i % 2 == 0 { &x1 } else { &x1b };
                let t = Instant::now();
                black_box(s.solve_with_top(&p, x, &z1).unwrap().x[0]);
                t.elapsed().as_secs_f64() * 1e6
            })
            .collect();
        times.sort_by(f64::total_cmp);
        let at = |q: f64| times[((times.len() - 1) as f64 * q) as usize];
        eprintln!(
            "{backend}: single solves over {runs}: median {:.2} µs, p99 {:.2} µs",
            at(0.5),
            at(0.99)
        );
    }
}

criterion_group!(benches, hqp);
criterion_main!(benches);
