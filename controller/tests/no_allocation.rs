//! One stiffness optimization and one reference tick allocate nothing.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use slipwalk::params::SlipParams;
use slipwalk::slip::{
    ComReference, StepContext, StiffnessOptimizer, StiffnessSettings, TouchdownState,
    desired_touchdown,
};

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
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn optimization_and_reference_tick_do_not_allocate() {
    let p = SlipParams::fig4();
    let x = TouchdownState::new(0.3, 0.0, 0.40);
    let ctx = StepContext::start(&p, &x);
    let target = desired_touchdown(0.26, 0.40);
    let opt = StiffnessOptimizer::new(p, StiffnessSettings::default());
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let result = opt.optimize(&x, &ctx, &target, &p.initial_u);
    let u = result.u_or(&p.initial_u);
    let mut reference = ComReference::new(&p, &x, &ctx, &u, &target).unwrap();
    let sample = reference.tick().unwrap();
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert!(result.best().is_some() && sample.time > 0.0);
    assert_eq!(after - before, 0, "allocations in optimize + tick");
}
