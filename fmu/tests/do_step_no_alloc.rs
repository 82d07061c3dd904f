//! A 2 ms fmi2DoStep through the C ABI allocates nothing when the experiment declares its
//! stopTime (the input log of the serialized FMUstate is reserved at initialization), and
//! only the log's doubling growth without one. Allocations are counted on the test's own
//! thread, only inside fmi2DoStep.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use common::*;
use slipwalk_fmu::export::*;
use slipwalk_fmu::ffi_types::*;

struct Counting;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    if COUNTING.with(Cell::get) {
        ALLOCATIONS.with(|a| a.set(a.get() + 1));
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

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
    ALLOCATIONS.with(|a| a.set(0));
    for k in 0..steps {
        set_inputs(
            c,
            &standing_inputs(0.01 * (k as f64 * 0.02).sin()),
            [true, true],
        );
        COUNTING.with(|f| f.set(true));
        let status = fmi2DoStep(c, k as f64 * 0.002, 0.002, 1);
        COUNTING.with(|f| f.set(false));
        assert_eq!(status, Fmi2Status::Ok);
    }
    let n = ALLOCATIONS.with(Cell::get);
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
