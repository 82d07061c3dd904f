//! One full evaluation of the rigid-body model per control tick: D, h, B, foot / CoM / posture
//! positions, Jacobians and J̇ q̇ (`RobotModel::compute`). Target ≤ 3 µs median.

use criterion::{Criterion, criterion_group, criterion_main};
use slipwalk::model::{ModelTerms, RobotModel, Vector7};
use slipwalk::params::RobotParams;
use std::hint::black_box;

fn model_terms(c: &mut Criterion) {
    let model = RobotModel::new(&RobotParams::table2()).expect("valid preset");
    let q = Vector7::from([0.1, 0.45, 0.05, -0.3, 0.6, 0.2, 0.4]);
    let qd = Vector7::from([0.3, -0.1, 0.2, 1.0, -2.0, 0.5, 1.5]);
    let mut out = ModelTerms::default();
    c.bench_function("model/compute", |b| {
        b.iter(|| {
            model
                .compute(black_box(&q), black_box(&qd), &mut out)
                .expect("finite state");
            black_box(&out);
        })
    });
}

criterion_group!(benches, model_terms);
criterion_main!(benches);
