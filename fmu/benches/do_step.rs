//! A 2 ms fmi2DoStep through the C ABI (set the 14 inputs, doStep, get the 17 Real outputs)
//! against the core's tick alone on the same inputs: the difference is the FMU's overhead.

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::{Duration, Instant};

use common::*;
use criterion::{Criterion, criterion_group, criterion_main};
use slipwalk::{Config, Controller, Sensors};
use slipwalk_fmu::export::*;
use slipwalk_fmu::ffi_types::Fmi2Status;

fn pose(k: u64) -> [f64; 12] {
    standing_inputs(0.01 * (k as f64 * 0.014).sin())
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("fmu");
    g.bench_function("core_tick", |b| {
        b.iter_custom(|iters| {
            let mut ctl = Controller::new(Config::paper()).unwrap();
            let start = Instant::now();
            for k in 0..iters {
                let r = pose(k);
                let s = Sensors {
                    time: k as f64 * 0.002,
                    joint_pos: [r[0], r[1], r[2], r[3]],
                    joint_vel: [r[4], r[5], r[6], r[7]],
                    imu_pitch: r[8],
                    imu_pitch_rate: r[9],
                    imu_accel: [r[10], r[11]],
                    contact: [true, true],
                };
                std::hint::black_box(ctl.step(&s));
            }
            start.elapsed()
        })
    });
    let log = LogCount(Default::default());
    let cb = callbacks(&log);
    g.bench_function("fmi2DoStep_2ms", |b| {
        b.iter_custom(|iters| {
            let fmu = instantiate(&cb, c"bench");
            let stop = iters as f64 * 0.002;
            assert_eq!(
                fmi2SetupExperiment(fmu, 0, 0.0, 0.0, 1, stop),
                Fmi2Status::Ok
            );
            assert_eq!(fmi2EnterInitializationMode(fmu), Fmi2Status::Ok);
            assert_eq!(fmi2ExitInitializationMode(fmu), Fmi2Status::Ok);
            let start = Instant::now();
            for k in 0..iters {
                set_inputs(fmu, &pose(k), [true, true]);
                assert_eq!(fmi2DoStep(fmu, k as f64 * 0.002, 0.002, 1), Fmi2Status::Ok);
                std::hint::black_box(outputs(fmu));
            }
            let elapsed = start.elapsed();
            unsafe { fmi2FreeInstance(fmu) };
            elapsed
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(Duration::from_secs(8)).sample_size(50);
    targets = bench
}
criterion_main!(benches);
