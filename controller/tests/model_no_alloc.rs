//! RobotModel::compute must not allocate (it runs every 2 ms tick): counted with a global
//! allocator that tallies every allocation of this test binary.

use slipwalk::model::{ModelTerms, RobotModel, Vector7};
use slipwalk::params::RobotParams;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn compute_does_not_allocate() {
    let model = RobotModel::new(&RobotParams::table2()).unwrap();
    let mut out = ModelTerms::default();
    let mut q = Vector7::from([0.1, 0.45, 0.05, -0.3, 0.6, 0.2, 0.4]);
    let qd = Vector7::from([0.3, -0.1, 0.2, 1.0, -2.0, 0.5, 1.5]);

    // The counter sees allocations (so a zero below means something).
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let v: Vec<u8> = Vec::with_capacity(16);
    drop(std::hint::black_box(v));
    assert!(ALLOCATIONS.load(Ordering::SeqCst) > before);

    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for i in 0..1000 {
        q[3] += 1e-3 * i as f64;
        model.compute(&q, &qd, &mut out).unwrap();
        std::hint::black_box(&out);
    }
    assert_eq!(ALLOCATIONS.load(Ordering::SeqCst), before);
}
