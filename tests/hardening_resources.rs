//! Resources: 10,000 instantiate/free cycles in one
//! process leave the heap as it was (a counting allocator measures the live
//! bytes: flat memory means no byte leaked per cycle), and 1,000 instances
//! alive at once each step like one alone and give all their memory back.
//! Through the C ABI (`fish::exports`).
//!
//! One test in this binary, which runs both parts in turn: the counting
//! allocator counts every thread of the process, and the test harness
//! allocates on its own thread when another test finishes.

#![cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]

use std::alloc::{GlobalAlloc, Layout, System};
use std::ptr;
use std::sync::atomic::{AtomicIsize, Ordering};

use fish::exports as x;
use fish::slave::FishSlave;
use fmi_layer::fmi_sys::fmi2::*;
use fmi_layer::testing::importer::Inst;

/// fish.fmu through the layer's test importer.
type Fmu = Inst<FishSlave>;

const OK: fmi2Status = fmi2Status_fmi2OK;

/// The system allocator, counting the bytes allocated and not yet freed.
struct Counting;

static LIVE: AtomicIsize = AtomicIsize::new(0);

// SAFETY: every call is forwarded to the system allocator unchanged; the
// counter is only arithmetic on the sizes.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: forwarded with the caller's layout.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            LIVE.fetch_add(layout.size() as isize, Ordering::Relaxed);
        }
        p
    }

    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size() as isize, Ordering::Relaxed);
        // SAFETY: forwarded; `p` was allocated with `layout`.
        unsafe { System.dealloc(p, layout) }
    }

    unsafe fn realloc(&self, p: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: forwarded with the caller's arguments.
        let q = unsafe { System.realloc(p, layout, new_size) };
        if !q.is_null() {
            LIVE.fetch_add(
                new_size as isize - layout.size() as isize,
                Ordering::Relaxed,
            );
        }
        q
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn live() -> isize {
    LIVE.load(Ordering::Relaxed)
}

/// Resident set size of the process \[bytes\], from /proc/self/statm.
fn rss() -> usize {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: usize = statm
        .split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .expect("resident pages");
    pages * 4096
}

/// One full life of an instance: instantiate, initialize, step, save,
/// serialize and restore a state, fail a call, free.
fn one_life() {
    let f = Fmu::new("fish");
    f.init(0.0);
    assert_eq!(f.step(0.0, 0.002), OK);
    let saved = f.state();
    assert_eq!(f.restore(&saved.bytes), (OK, OK));
    assert_eq!(f.set_real(&[u32::MAX], &[1.0]), fmi2Status_fmi2Error);
    assert_eq!(f.restore(&saved.bytes), (OK, OK));
    // A state left for fmi2FreeInstance to outlive: freed by the importer
    // afterwards, as FMI 2.0 allows in any order.
    let mut s: fmi2FMUstate = ptr::null_mut();
    // SAFETY: live instance, writable slot.
    assert_eq!(unsafe { x::fmi2GetFMUstate(f.c, &mut s) }, OK);
    let g = Fmu::new("fish");
    drop(f);
    // SAFETY: a live state, freed once through another live instance.
    assert_eq!(unsafe { x::fmi2FreeFMUstate(g.c, &mut s) }, OK);
}

#[test]
fn instances_give_back_all_their_memory() {
    ten_thousand_instantiate_free_cycles_leak_nothing();
    a_thousand_instances_alive_at_once_step_like_one_alone();
}

fn ten_thousand_instantiate_free_cycles_leak_nothing() {
    // Warm up: one-time allocations of the process (thread-locals, the
    // standard library's buffers) happen here, not in the measurement.
    for _ in 0..10 {
        one_life();
    }
    // 10,000 in release (`cargo test --release`, as CI runs it); fewer in
    // debug builds, where the fish is 30 to 100 times slower.
    let cycles = if cfg!(debug_assertions) {
        1_000
    } else {
        10_000
    };
    // The samples' own memory is allocated before the baseline.
    let mut at = Vec::with_capacity(cycles / 1000);
    let rss0 = rss();
    let live0 = live();
    for k in 0..cycles {
        one_life();
        if k % 1000 == 999 {
            at.push(live() - live0);
        }
    }
    let live1 = live();
    let rss1 = rss();
    let peak = at.iter().copied().max().unwrap_or(0);
    // Flat: not one byte more live on the heap after 10,000 cycles (a leak
    // of even one byte per cycle would show as 10,000).
    assert_eq!(
        live1 - live0,
        0,
        "heap bytes after {cycles} cycles vs before"
    );
    assert_eq!(peak, 0, "heap bytes at every 1000th cycle vs before");
    // The resident set may move by what the allocator keeps cached, far
    // below what 10,000 leaked instances (several kB each) would take.
    let per_instance = instance_bytes();
    assert!(
        (rss1 as f64 - rss0 as f64) < (cycles as f64 * per_instance as f64) / 100.0,
        "RSS grew from {rss0} to {rss1} bytes"
    );
}

/// Heap bytes one initialized instance holds.
fn instance_bytes() -> isize {
    let before = live();
    let f = Fmu::new("fish");
    f.init(0.0);
    let held = live() - before;
    drop(f);
    held
}

fn a_thousand_instances_alive_at_once_step_like_one_alone() {
    let reference = {
        let f = Fmu::new("fish");
        f.init(0.0);
        assert_eq!(f.step(0.0, 0.005), OK);
        f.outputs().iter().map(|y| y.to_bits()).collect::<Vec<_>>()
    };
    let live0 = live();
    let per_instance = instance_bytes();
    let n = 1000;
    let all: Vec<Fmu> = (0..n)
        .map(|_| {
            let f = Fmu::new("fish");
            f.init(0.0);
            f
        })
        .collect();
    let held = live() - live0;
    // Each instance holds the same memory (the Vec of handles aside).
    let handles = (n * std::mem::size_of::<Fmu>()) as isize;
    assert!(
        (held - handles - n as isize * per_instance).abs() <= n as isize * 64,
        "{n} instances hold {held} bytes, one holds {per_instance}"
    );
    for f in &all {
        assert_eq!(f.step(0.0, 0.005), OK);
    }
    for (k, f) in all.iter().enumerate() {
        let bits: Vec<u64> = f.outputs().iter().map(|y| y.to_bits()).collect();
        assert_eq!(bits, reference, "instance {k} of {n}");
    }
    drop(all);
    assert_eq!(live() - live0, 0, "heap bytes after freeing {n} instances");
    println!("one instance holds {per_instance} heap bytes");
}
