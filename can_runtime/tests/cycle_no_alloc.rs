//! The 500 Hz cycle allocates nothing (issue 8): 1000 cycles of `Runtime::cycle` over the
//! socket against the emulated robot — SYNC, TPDO/IMU/switch reads, checks, the controller's
//! tick, RPDOs — with allocations counted on the test's own thread, only inside `cycle` and
//! not while the emulator (MuJoCo, run inside the clock's sleeps) advances.

#[allow(dead_code)] // this test uses only part of the shared support
mod support;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::AtomicBool;

use slipwalk::Controller;
use slipwalk_can::Runtime;
use slipwalk_can::clock::Clock;
use support::emulator::{EmulatorClock, Faults};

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

/// The emulator's clock with counting paused while the emulated robot runs.
struct Uncounted(EmulatorClock);

impl Clock for Uncounted {
    fn now_ns(&mut self) -> u64 {
        self.0.now_ns()
    }
    fn sleep_until(&mut self, t_ns: u64) {
        let was = COUNTING.with(|c| c.replace(false));
        self.0.sleep_until(t_ns);
        COUNTING.with(|c| c.set(was));
    }
}

#[test]
fn a_cycle_allocates_nothing() {
    let mut master = support::master_with(Faults::default(), None, Uncounted);
    master.start_up().expect("start-up");
    let controller = Controller::new(master.config().controller().unwrap()).unwrap();
    let mut rt = Runtime::new(master, controller, None);
    let stop = AtomicBool::new(false);
    rt.start_cycles();
    for _ in 0..1000 {
        COUNTING.with(|c| c.set(true));
        let result = rt.cycle(&stop);
        COUNTING.with(|c| c.set(false));
        assert_eq!(result, Ok(()));
    }
    assert_eq!(ALLOCATIONS.with(Cell::get), 0, "allocations in 1000 cycles");
    assert!(
        rt.last.torque.iter().any(|t| *t != 0.0),
        "the controller ran"
    );
}
