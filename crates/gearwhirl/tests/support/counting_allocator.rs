//! A counting global allocator for the allocation tests, shared by `tests/allocation.rs`,
//! `tests/allocation_lyapunov.rs` and `tests/newmark_alloc.rs` (each includes it with
//! `#[path = "support/counting_allocator.rs"] mod counting_allocator;`, which installs it as
//! that test binary's global allocator).
//!
//! The counter is per thread: the test harness (output capture, the main thread, other tests)
//! allocates concurrently on other threads; a process-wide counter saw those and failed under
//! load (7 times in 30 for `allocation.rs`; 23 against 19 allocations for
//! `allocation_lyapunov.rs`). `const` initialisation and a `Cell<usize>` (no destructor) mean
//! the thread-local itself never allocates, so it is safe to touch from inside the allocator.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static THREAD_ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count_one() {
    // `try_with` fails only while the thread is being torn down; those calls are not ours.
    let _ = THREAD_ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

/// Allocations (and reallocations) made so far by the calling thread.
pub fn thread_allocations() -> usize {
    THREAD_ALLOCATIONS.with(|c| c.get())
}

// SAFETY: forwards to the system allocator, only counting calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_one();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;
