//! No heap allocation inside a step: a counting global allocator around the plant's
//! step and every controller's sample.

use crane::control::{Controller, Measurement};
use crane::plant::Plant;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use studies::paper::{Case, Method};

struct Counting;

thread_local! {
    /// Allocations made by this thread: the test harness's own threads (its output
    /// capture, the main thread) allocate when they like and do not count.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    ALLOCATIONS.with(|n| n.set(n.get() + 1));
}

// SAFETY: forwards every call unchanged to the system allocator, which upholds the
// `GlobalAlloc` contract; the counter (a const-initialised thread-local without
// destructor, so touching it never allocates) has no effect on the memory handed out.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same layout contract as our caller's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn plant_steps_and_controller_samples_do_not_allocate() {
    for method in Method::ALL {
        let mut plant = Plant::new(Case::Disturbed.plant()).unwrap();
        let mut controller = method.controller();
        let before = ALLOCATIONS.with(Cell::get);
        for k in 0..2_000 {
            let y = Measurement::from(plant.outputs());
            let out = controller.sample(k as f64 * 1e-3, &y).unwrap();
            plant.step(out.force, 1e-3).unwrap();
        }
        // Refused input takes the error path, which must not allocate either.
        assert!(plant.step(f64::NAN, 1e-3).is_err());
        assert!(controller.sample(0.0, &Measurement::default()).is_err());
        let allocations = ALLOCATIONS.with(Cell::get) - before;
        assert_eq!(allocations, 0, "{}", method.name());
    }
}
