//! One whole-body-controller tick (task rows built and the HQP solved, §3.4) on a double- and a
//! single-support state of the walking robot, with both QP backends:
//! `cargo bench -p slipwalk --bench wbc`. Besides criterion's estimate it prints the median and
//! p99 of 20 000 (clarabel: 1 000) single timed ticks.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector2;
use slipwalk::hqp::QpBackend;
use slipwalk::model::{Foot, ModelTerms, RobotModel, Vector7};
use slipwalk::params::RobotParams;
use slipwalk::wbc::{PointReference, Wbc, WbcCommand, WbcParams};
use std::hint::black_box;
use std::time::Instant;

/// The `walk_start` keyframe of models/biped.xml (feet 12 cm apart), and a mid-swing state
/// of a 0.3 m/s walk on the right foot.
fn states(model: &RobotModel) -> [(&'static str, ModelTerms, WbcCommand); 2] {
    let q = Vector7::from([-0.0264, 0.47, 0.0, -0.512, 0.765, -0.253, 0.765]);
    let double = model.terms(&q, &Vector7::zeros()).unwrap();
    let stand = WbcCommand {
        stance: [true, true],
        com: PointReference {
            position: double.com.position + Vector2::new(0.002, -0.001),
            ..Default::default()
        },
        swing: None,
        posture: [0.0; 3],
        slopes: [0.0; 2],
        quick_knees: false,
    };
    let q = Vector7::from([0.1, 0.47, 0.02, -0.3, 0.6, -0.9, 1.2]);
    let qd = Vector7::from([0.3, 0.02, 0.1, -1.5, 0.5, 3.0, -2.0]);
    let single = model.terms(&q, &qd).unwrap();
    let foot = single.foot(Foot::Left);
    let walk = WbcCommand {
        stance: [true, false],
        com: PointReference {
            position: single.com.position + Vector2::new(0.003, 0.002),
            velocity: Vector2::new(0.28, -0.02),
            acceleration: Vector2::new(0.5, -1.0),
        },
        swing: Some((
            Foot::Left,
            PointReference {
                position: foot.position + Vector2::new(0.01, 0.005),
                velocity: Vector2::new(0.8, 0.1),
                acceleration: Vector2::new(-3.0, -5.0),
            },
        )),
        posture: [0.0; 3],
        slopes: [0.0; 2],
        quick_knees: false,
    };
    [
        ("double_support", double, stand),
        ("single_support", single, walk),
    ]
}

fn percentiles(mut samples: Vec<f64>) -> (f64, f64) {
    samples.sort_by(f64::total_cmp);
    let at = |p: f64| samples[((samples.len() - 1) as f64 * p).round() as usize];
    (at(0.5), at(0.99))
}

fn bench(c: &mut Criterion) {
    let robot = RobotParams::table2();
    let model = RobotModel::new(&robot).unwrap();
    for backend in [QpBackend::ActiveSet, QpBackend::Clarabel] {
        for (name, terms, command) in states(&model) {
            let mut params = WbcParams::for_robot(&robot);
            params.backend = backend;
            let mut wbc = Wbc::new(params).unwrap();
            wbc.solve(&terms, &command).unwrap();
            let id = format!("wbc_tick/{}/{name}", backend.name());
            c.bench_function(&id, |b| {
                b.iter(|| black_box(wbc.solve(black_box(&terms), black_box(&command)).is_ok()))
            });
            let n = if backend == QpBackend::Clarabel {
                1_000
            } else {
                20_000
            };
            let samples = (0..n)
                .map(|_| {
                    let t = Instant::now();
                    black_box(wbc.solve(&terms, &command).is_ok());
                    t.elapsed().as_secs_f64() * 1e6
                })
                .collect();
            let (median, p99) = percentiles(samples);
            println!("{id}: median {median:.1} µs, p99 {p99:.1} µs over {n} ticks");
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
