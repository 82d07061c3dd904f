//! A 2 ms fmi2DoStep through the C ABI allocates nothing when the experiment declares its
//! stopTime (the input log of the serialized FMUstate is reserved at initialization), and
//! only the log's doubling growth without one. Allocations are counted on the test's own
//! thread, only inside fmi2DoStep.

mod common;

use common::*;
use slipwalk_fmu::export::*;
use slipwalk_fmu::ffi_types::*;

#[path = "../../controller/tests/support/counting_alloc.rs"]
mod counting_alloc;

use counting_alloc::allocations;

#[global_allocator]
static GLOBAL: counting_alloc::Counting = counting_alloc::Counting;

/// Allocations inside `steps` doSteps of 2 ms (inputs swaying) of an instance whose
/// experiment has `stop` (or none).
fn do_step_allocations(stop: Option<f64>, steps: usize) -> usize {
    let log = LogCount(Default::default());
    let cb = callbacks(&log);
    let c = instantiate(&cb, c"alloc");
    let (defined, stop_time) = stop.map_or((0, 0.0), |s| (1, s));
    assert_eq!(
        fmi2SetupExperiment(c, 0, 0.0, 0.0, defined, stop_time),
        Fmi2Status::Ok
    );
    assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
    assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::Ok);
    let mut n = 0;
    for k in 0..steps {
        set_inputs(
            c,
            &standing_inputs(0.01 * (k as f64 * 0.02).sin()),
            [true, true],
        );
        let before = allocations();
        let status = fmi2DoStep(c, k as f64 * 0.002, 0.002, 1);
        n += allocations() - before;
        assert_eq!(status, Fmi2Status::Ok);
    }
    unsafe { fmi2FreeInstance(c) };
    n
}

#[test]
fn do_step_with_a_stop_time_allocates_nothing() {
    assert_eq!(do_step_allocations(Some(4.0), 2000), 0);
}

#[test]
fn do_step_without_a_stop_time_allocates_only_the_log_growth() {
    // 2000 ticks: the log's capacity doubles from 4 to 2048, 10 (re)allocations.
    let n = do_step_allocations(None, 2000);
    assert!((1..=12).contains(&n), "{n} allocations in 2000 doSteps");
}
