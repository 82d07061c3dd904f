//! No allocation per HQP solve after construction (active-set backend), counted by a global
//! allocator wrapper on the test's own thread (libtest's threads may allocate meanwhile).

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use common::{Rng, random_stack, wbc_like};
use slipwalk::hqp::{HqpSettings, HqpSolver, QpBackend};

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    ALLOCATIONS.with(|a| a.set(a.get() + 1));
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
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

#[test]
fn solves_do_not_allocate_after_construction() {
    let mut rng = Rng::new(3);
    let (mut p, x1, z1) = wbc_like(&mut rng);
    let (q, _) = random_stack(&mut rng, 9, &[3, 2, 3], 10);
    let mut wbc = HqpSolver::new(&p, QpBackend::ActiveSet, HqpSettings::default());
    let mut plain = HqpSolver::new(&q, QpBackend::ActiveSet, HqpSettings::default());
    let before = allocations();
    let mut active = 0;
    for tick in 0..200 {
        // Rewrite the tasks in place, as a controller does every tick.
        let shift = 1e-3 * (tick as f64).sin();
        for t in 0..4 {
            let task = &mut p.tasks_mut()[t];
            task.b_mut()[0] += shift;
        }
        let sol = wbc.solve_with_top(&p, &x1, &z1).unwrap();
        active += sol
            .levels
            .iter()
            .map(|l| l.active_constraints)
            .sum::<usize>();
        plain.solve(&q).unwrap();
    }
    let after = allocations();
    assert_eq!(after - before, 0, "allocations during 200 solves");
    assert!(active > 0, "the inequality path was exercised");
    let probe = std::hint::black_box(vec![1u8; 8]);
    assert!(
        allocations() > after && probe.len() == 8,
        "the counter counts"
    );
}
