//! Heap use of fish.fmu through its C ABI (BENCHMARKS.md, "Memory"): a counting
//! global allocator (this test binary only) wraps the system allocator and
//! counts, per thread, the allocations and bytes of the calls under test.
//!
//! - `fmi2DoStep` after warm-up must allocate nothing;
//! - what `fmi2Instantiate` + setup + initialization allocate is the memory
//!   of one instance, and `fmi2FreeInstance` must give all of it back;
//! - the serialized FMU state holds at least the fish's state vector.
//!
//! The counters are thread-local, so tests running in parallel on other
//! threads do not disturb each other. Figures are printed (run with
//! `--nocapture`) and recorded in BENCHMARKS.md.

#![cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::CString;
use std::ptr;

use fish::exports::*;
use fish::slave::FishSlave;
use fmi_layer::guid::guid_of;
use fmi_layer::testing;
use fmi_sys::fmi2::*;

const OK: fmi2Status = fmi2Status_fmi2OK;

/// Sizes of the first allocations seen while counting, to tell where they
/// come from.
const SAMPLES: usize = 8;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
    static ALLOCATED: Cell<usize> = const { Cell::new(0) };
    static FREED: Cell<usize> = const { Cell::new(0) };
    static SIZES: Cell<[usize; SAMPLES]> = const { Cell::new([0; SAMPLES]) };
}

/// The system allocator, counting on threads that asked for it.
struct Counting;

impl Counting {
    fn on_alloc(size: usize) {
        // `try_with`: the thread-locals may be gone while a thread exits.
        let _ = COUNTING.try_with(|on| {
            if on.get() {
                let k = ALLOCS.get();
                if k < SAMPLES {
                    let mut s = SIZES.get();
                    s[k] = size;
                    SIZES.set(s);
                }
                ALLOCS.set(k + 1);
                ALLOCATED.set(ALLOCATED.get() + size);
            }
        });
    }
    fn on_free(size: usize) {
        let _ = COUNTING.try_with(|on| {
            if on.get() {
                FREED.set(FREED.get() + size);
            }
        });
    }
}

// SAFETY: every call is forwarded unchanged to `System`, which upholds the
// GlobalAlloc contract; the bookkeeping touches only const-initialized
// thread-locals (no allocation, no destructor).
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        Self::on_alloc(layout.size());
        // SAFETY: forwarded with the caller's layout.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        Self::on_alloc(layout.size());
        // SAFETY: forwarded with the caller's layout.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        Self::on_free(layout.size());
        // SAFETY: `p` was allocated by `System` with `layout`.
        unsafe { System.dealloc(p, layout) }
    }
    unsafe fn realloc(&self, p: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        Self::on_free(layout.size());
        Self::on_alloc(new_size);
        // SAFETY: `p` was allocated by `System` with `layout`.
        unsafe { System.realloc(p, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// What the allocator saw on this thread during `f`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Heap {
    allocs: usize,
    allocated: usize,
    freed: usize,
    sizes: [usize; SAMPLES],
}

fn counting<R>(f: impl FnOnce() -> R) -> (R, Heap) {
    ALLOCS.set(0);
    ALLOCATED.set(0);
    FREED.set(0);
    SIZES.set([0; SAMPLES]);
    COUNTING.set(true);
    let r = f();
    COUNTING.set(false);
    let heap = Heap {
        allocs: ALLOCS.get(),
        allocated: ALLOCATED.get(),
        freed: FREED.get(),
        sizes: SIZES.get(),
    };
    (r, heap)
}

// ---- the importer side (as in tests/ffi.rs) --------------------------------

/// The importer's callbacks, with a logger that ignores messages.
fn callbacks() -> fmi2CallbackFunctions {
    testing::callbacks(testing::quiet_logger, ptr::null_mut())
}

/// Instantiates, sets up and initializes a fish at t = 0 (the strings are
/// made before, so that only the FMU's own allocations are in `f`).
fn instantiate_and_init(name: &CString, g: &CString, cb: &fmi2CallbackFunctions) -> fmi2Component {
    instantiate_with_tolerance(name, g, cb, 0.0, None)
}

/// As [`instantiate_and_init`], with the parameter `tolerance` set (0: the
/// default fixed-step RK4; > 0: the adaptive integrator DOPRI5, or the one
/// the boolean parameter `select` names: ROS34PW2 with `implicit_servos`,
/// DOP853 with `high_order`).
fn instantiate_with_tolerance(
    name: &CString,
    g: &CString,
    cb: &fmi2CallbackFunctions,
    tolerance: f64,
    select: Option<fish::table::Var>,
) -> fmi2Component {
    // SAFETY: valid strings and callbacks; then a live instance in the
    // standard's call sequence.
    unsafe {
        let c = fmi2Instantiate(
            name.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            g.as_ptr(),
            ptr::null(),
            cb,
            fmi2False as fmi2Boolean,
            fmi2False as fmi2Boolean,
        );
        assert!(!c.is_null());
        let vr = fish::table::Var::Tolerance.vr();
        assert_eq!(fmi2SetReal(c, &vr, 1, &tolerance), OK);
        if let Some(var) = select {
            let (vr, on) = (var.vr(), fmi2True as fmi2Boolean);
            assert_eq!(fmi2SetBoolean(c, &vr, 1, &on), OK);
        }
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        c
    }
}

fn strings() -> (CString, CString) {
    (
        CString::new("fish").unwrap(),
        CString::new(guid_of::<FishSlave>()).unwrap(),
    )
}

/// Length of the fish's state vector y = [eta(6), nu(6), theta(n),
/// dtheta(n), phase] for the paper's n = 2 links (src/model/fish/mod.rs).
const STATE_LEN: usize = 12 + 2 * 2 + 1;

/// `fmi2DoStep` of `h` seconds after 10 warm-up steps, 100 steps counted.
fn do_step_heap(h: f64, tolerance: f64, select: Option<fish::table::Var>) -> Heap {
    do_step_heap_with(h, tolerance, select, |_, _| {})
}

/// As [`do_step_heap`], with `before(c, k)` called before the k-th doStep
/// (counted too).
fn do_step_heap_with(
    h: f64,
    tolerance: f64,
    select: Option<fish::table::Var>,
    before: impl Fn(fmi2Component, usize),
) -> Heap {
    let (name, g) = strings();
    let cb = callbacks();
    let c = instantiate_with_tolerance(&name, &g, &cb, tolerance, select);
    let mut t = 0.0;
    let step = |t: &mut f64, k: usize| {
        before(c, k);
        // SAFETY: a live, initialized instance.
        let s = unsafe { fmi2DoStep(c, *t, h, fmi2True as fmi2Boolean) };
        assert_eq!(s, OK);
        *t += h;
    };
    for k in 0..10 {
        step(&mut t, k);
    }
    let ((), heap) = counting(|| {
        for k in 0..STEPS {
            step(&mut t, k);
        }
    });
    // SAFETY: a live instance, freed once.
    unsafe { fmi2FreeInstance(c) };
    heap
}

/// Steps counted by [`do_step_heap`].
const STEPS: usize = 100;

#[test]
fn do_step_allocates_nothing_after_warm_up() {
    // 10 ms (10 internal steps) and 1 ms (one internal step) communication
    // steps, with RK4 and with the adaptive integrators (Dormand-Prince
    // 5(4), the linearly implicit one and Dormand-Prince 8(5,3)): the
    // model's scratch, the integrators' stages and the layer's buffers are
    // all allocated at instantiation.
    use fish::table::Var::{HighOrder, ImplicitServos};
    for (h, tolerance, select) in [
        (0.01, 0.0, None),
        (0.001, 0.0, None),
        (0.01, 1e-6, None),
        (0.001, 1e-6, None),
        (0.01, 1e-6, Some(ImplicitServos)),
        (0.001, 1e-6, Some(ImplicitServos)),
        (0.01, 1e-6, Some(HighOrder)),
        (0.001, 1e-6, Some(HighOrder)),
    ] {
        let heap = do_step_heap(h, tolerance, select);
        println!(
            "fmi2DoStep of {h} s, tolerance {tolerance}, integrator {select:?}: {} allocations, \
             {} bytes over {STEPS} steps (first sizes {:?})",
            heap.allocs, heap.allocated, heap.sizes
        );
        assert_eq!(
            heap.allocs,
            0,
            "fmi2DoStep of {h} s allocated {} times in {STEPS} steps ({:.2} per step; sizes {:?})",
            heap.allocs,
            heap.allocs as f64 / STEPS as f64,
            heap.sizes
        );
    }
}

/// A master that changes the body wave at every step (here `wavelength`,
/// alternately 0.74 and 0.75 m, with the default integrator) makes the
/// fish refit its joint references' Fourier series at every doStep: the
/// refit reuses its buffers, so this allocates nothing either once both
/// waves have been seen.
#[test]
fn a_new_wave_at_every_step_allocates_nothing() {
    let vr = fish::table::Var::Wavelength.vr();
    let default_tolerance = fish::model::Params::DEFAULT.tolerance;
    let heap = do_step_heap_with(0.01, default_tolerance, None, |c, k| {
        let wavelength = if k % 2 == 0 { 0.74 } else { 0.75 };
        // SAFETY: a live, initialized instance; one value for one reference.
        assert_eq!(unsafe { fmi2SetReal(c, &vr, 1, &wavelength) }, OK);
    });
    println!("fmi2DoStep with a new wavelength at every step: {heap:?}");
    assert_eq!(heap.allocs, 0, "{heap:?}");
}

/// Without the zero assertion: the allocations per step must not grow with
/// the number of steps (no leak, no growing buffer); kept so that a
/// regression of the zero test above still says whether it leaks.
#[test]
fn do_step_allocations_do_not_grow() {
    let (name, g) = strings();
    let cb = callbacks();
    let c = instantiate_and_init(&name, &g, &cb);
    let h = 0.01;
    let mut t = 0.0;
    let step = |t: &mut f64| {
        // SAFETY: a live, initialized instance.
        let s = unsafe { fmi2DoStep(c, *t, h, fmi2True as fmi2Boolean) };
        assert_eq!(s, OK);
        *t += h;
    };
    for _ in 0..10 {
        step(&mut t);
    }
    let ((), first) = counting(|| (0..20).for_each(|_| step(&mut t)));
    let ((), second) = counting(|| (0..20).for_each(|_| step(&mut t)));
    println!("fmi2DoStep, 20 steps: {first:?}; next 20: {second:?}");
    // SAFETY: a live instance, freed once.
    unsafe { fmi2FreeInstance(c) };
    assert_eq!(first.allocs, second.allocs);
    // Whatever a step allocates, it frees within the step.
    assert_eq!(first.allocated, first.freed);
    assert_eq!(second.allocated, second.freed);
}

#[test]
fn an_instance_frees_all_it_allocates() {
    let (name, g) = strings();
    let cb = callbacks();
    // One instance first, so that one-time process set-up (the panic hook
    // the layer installs once) is not counted as the instance's.
    let first = instantiate_and_init(&name, &g, &cb);
    // SAFETY: a live instance, freed once.
    unsafe { fmi2FreeInstance(first) };
    let (c, made) = counting(|| instantiate_and_init(&name, &g, &cb));
    let live = made.allocated - made.freed;
    println!(
        "fmi2Instantiate + setup + initialization: {} allocations, {} bytes allocated, \
         {live} bytes live per instance",
        made.allocs, made.allocated
    );
    // The instance holds at least the state vector and the RK4's six copies
    // of it (src/model/integration/integrator.rs), 7 x 17 doubles.
    assert!(live >= 7 * STATE_LEN * 8, "{live} bytes");
    // SAFETY: a live instance, freed once.
    let ((), freed) = counting(|| unsafe { fmi2FreeInstance(c) });
    assert_eq!(freed.freed, live, "fmi2FreeInstance frees what was live");
}

#[test]
fn the_serialized_state_holds_the_fish_state() {
    let (name, g) = strings();
    let cb = callbacks();
    let c = instantiate_and_init(&name, &g, &cb);
    let mut s: fmi2FMUstate = ptr::null_mut();
    let mut size = 0usize;
    // SAFETY: a live instance and valid out-pointers.
    unsafe {
        assert_eq!(fmi2DoStep(c, 0.0, 0.01, fmi2True as fmi2Boolean), OK);
        assert_eq!(fmi2GetFMUstate(c, &mut s), OK);
        assert_eq!(fmi2SerializedFMUstateSize(c, s, &mut size), OK);
    }
    let mut buf = vec![0u8; size];
    // SAFETY: a buffer of `size` bytes.
    let st = unsafe { fmi2SerializeFMUstate(c, s, buf.as_mut_ptr().cast(), size) };
    println!("fmi2SerializedFMUstateSize: {size} bytes");
    // SAFETY: the state and instance are live; each is freed once.
    unsafe {
        assert_eq!(fmi2FreeFMUstate(c, &mut s), OK);
        fmi2FreeInstance(c);
    }
    assert_eq!(st, OK);
    // fmu/fmi-layer/src/snapshot.rs: 24 header bytes and a 4-byte CRC around the
    // payload; the fish's part of the payload is a u32 version, the time,
    // its carry and the grid origin, a u64 length, the state vector, and a
    // flag byte each for the held command and the step proposal (none
    // here: RK4 without a command period; src/slave.rs, serialize).
    let fish_part = 4 + 3 * 8 + 8 + 8 * STATE_LEN + 2;
    assert!(size >= 24 + fish_part + 4, "{size} bytes");
    assert_eq!(&buf[..8], b"FMI2SNAP");
}
