//! The 500 Hz cycle allocates nothing (issue 8): 1000 cycles of `Runtime::cycle` over the
//! socket against the emulated robot — SYNC, TPDO/IMU/switch reads, checks, speed commands (one
//! taken, one refused), the controller's tick, RPDOs — with allocations counted on the test's own thread, only inside `cycle` and
//! not while the emulator (MuJoCo, run inside the clock's sleeps) advances.

#[allow(dead_code)] // this test uses only part of the shared support
mod support;

use std::sync::atomic::AtomicBool;

use slipwalk::Controller;
use slipwalk_can::Runtime;
use slipwalk_can::clock::Clock;
use support::emulator::{EmulatorClock, Faults};

#[path = "../../controller/tests/support/counting_alloc.rs"]
mod counting_alloc;

use counting_alloc::allocations;

#[global_allocator]
static GLOBAL: counting_alloc::Counting = counting_alloc::Counting;

/// The emulator's clock with counting paused while the emulated robot runs.
struct Uncounted(EmulatorClock);

impl Clock for Uncounted {
    fn now_ns(&mut self) -> u64 {
        self.0.now_ns()
    }
    fn sleep_until(&mut self, t_ns: u64) {
        let was = counting_alloc::pause(true);
        self.0.sleep_until(t_ns);
        counting_alloc::pause(was);
    }
}

#[test]
fn a_cycle_allocates_nothing() {
    let mut master = support::master_with(Faults::default(), None, Uncounted);
    master.start_up().expect("start-up");
    let controller = Controller::new(master.config().controller().unwrap()).unwrap();
    let mut rt = Runtime::new(master, controller, None);
    rt.master.clock_mut().0.emulator.operator = vec![(300, 0.2), (600, 5.0)];
    let stop = AtomicBool::new(false);
    rt.start_cycles();
    let mut inside = 0;
    for _ in 0..1000 {
        let before = allocations();
        let result = rt.cycle(&stop);
        inside += allocations() - before;
        assert_eq!(result, Ok(()));
    }
    assert_eq!(inside, 0, "allocations in 1000 cycles");
    assert_eq!((rt.last.speed, rt.refused_speed_commands()), (0.2, 1));
    assert!(
        rt.last.torque.iter().any(|t| *t != 0.0),
        "the controller ran"
    );
}
