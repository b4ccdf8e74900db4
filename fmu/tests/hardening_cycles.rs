//! 1000 instantiate / initialise / step / save-serialise-restore-free state / terminate / free
//! cycles through the C API (the three models in turn) leak nothing: the bytes held on the heap (counted by this test
//! binary's own global allocator, which wraps the system allocator) are the same after the
//! cycles as before them, within less than what one leaked instance would hold, and the
//! resident set size (`/proc/self/statm`) grows by less than a tenth of what a leak of one
//! instance per cycle would add.
//!
//! Bounds: a leak of even one instance per cycle would add `1000 S` bytes (S: the heap bytes
//! one live instance holds, measured below); the heap bound is `S` over all 1000 cycles, i.e.
//! less than S/1000 per cycle, smaller than any of the instance's allocations. RSS also counts
//! allocator caches and page granularity, so its bound is the looser `1000 S / 10`.
//!
//! One test in this binary, so that no other test allocates while it counts.
#![cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]

mod hardening_common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicIsize, Ordering};

use std::ffi::CString;

use fmi2_export::description::ModelDescription;
use hardening_common::{Fmu, MODELS, OK};

/// The system allocator, counting the bytes currently allocated.
struct Counting;

static LIVE: AtomicIsize = AtomicIsize::new(0);

// SAFETY: forwards to `System`, only counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: forwarded contract.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            LIVE.fetch_add(layout.size() as isize, Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded contract.
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size() as isize, Ordering::Relaxed);
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: forwarded contract.
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            LIVE.fetch_add(
                new_size as isize - layout.size() as isize,
                Ordering::Relaxed,
            );
        }
        p
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

const CYCLES: usize = 1000;

fn live() -> isize {
    LIVE.load(Ordering::Relaxed)
}

/// Resident set size, bytes (second field of `/proc/self/statm`, in pages of 4096 bytes).
fn rss() -> isize {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap();
    let pages: isize = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * 4096
}

/// One full life of an instance of the model described by `desc`.
fn cycle((desc, guid): &(ModelDescription, CString)) {
    let f = Fmu::with_description(desc.clone(), guid);
    f.init(Some(1.0));
    f.drive_step(0);
    let blob = f.serialize();
    assert_eq!(f.restore(&blob), OK);
    f.messages();
    // SAFETY: live instance.
    assert_eq!(unsafe { fmu::ffi::fmi2Terminate(f.c) }, OK);
}

#[test]
fn a_thousand_instantiate_free_cycles_leak_nothing() {
    let models: Vec<(ModelDescription, CString)> = MODELS
        .iter()
        .map(|m| {
            let desc = (fmu::model(m).unwrap().info)().description.clone();
            let guid = CString::new(desc.guid()).unwrap();
            (desc, guid)
        })
        .collect();
    // Warm-up: lazily initialised runtime state (stdout, thread-locals) is made here.
    for m in &models {
        cycle(m);
    }
    // The heap bytes one live, initialised, stepped instance holds (the largest model's).
    let before = live();
    let one = models
        .iter()
        .map(|m| {
            let f = Fmu::with_description(m.0.clone(), &m.1);
            f.init(None);
            f.drive_step(0);
            live() - before
        })
        .max()
        .unwrap();
    assert!(one > 0, "an instance holds heap memory");
    let (heap0, rss0) = (live(), rss());
    for k in 0..CYCLES {
        cycle(&models[k % models.len()]);
    }
    let (heap_growth, rss_growth) = (live() - heap0, rss() - rss0);
    println!(
        "one instance holds up to {one} bytes; after {CYCLES} cycles the heap grew by \
         {heap_growth} bytes, the RSS by {rss_growth} bytes"
    );
    assert!(
        heap_growth < one,
        "the heap grew by {heap_growth} bytes over {CYCLES} cycles"
    );
    let rss_bound = one * CYCLES as isize / 10;
    assert!(
        rss_growth < rss_bound,
        "RSS grew by {rss_growth} bytes (bound {rss_bound})"
    );
}
