//! fish.fmu through its C ABI, called as an importer calls it (figures in
//! BENCHMARKS.md, "Through the C ABI"): `fmi2Instantiate` with a logger,
//! `fmi2SetupExperiment`, `fmi2EnterInitializationMode`,
//! `fmi2ExitInitializationMode`, then a loop of `fmi2DoStep` at the default
//! inputs and parameters.
//!
//! The exports are called in-process (`fish::exports::fmi2*`, the very
//! functions libfish.so exports), so the figures exclude the dynamic
//! loader's one-time cost but include every per-call cost of the ABI.
//!
//! Reports, as medians over repetitions:
//! - the real-time factor (simulated time / wall time) with 1 ms and 10 ms
//!   communication steps, for 1, 10 and 1000 instances stepped in turn;
//! - the same per CPU second of the measuring thread (from
//!   /proc/thread-self/schedstat), which a shared, loaded machine disturbs
//!   less than wall time;
//! - the same for one instance with the reference setting, RK4
//!   (`tolerance` 0), at `internal_step` 2, 5 and 10 ms (10 ms communication
//!   steps), for the step-size trade-off;
//! - the default (DOPRI5 at `tolerance` 5e-5) against RK4 at 1 ms and
//!   DOPRI5 at 1e-6, timed in turn in the same rounds, at 10 ms and 1 ms
//!   communication steps;
//! - the speed-up of 2 threads (one instance each, no shared state) against
//!   1 thread doing the same work, and the threads' CPU time per wall time
//!   of the 2-thread run (near 2 only if the machine gave both a core).
//!
//! Run: `cargo bench --bench ffi`.

#![cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]

use std::ffi::CString;
use std::ptr;
use std::time::{Duration, Instant};

use fish::exports::*;
use fish::slave::FishSlave;
use fmi_layer::guid::guid_of;
use fmi_layer::testing;
use fmi_sys::fmi2::*;

const OK: fmi2Status = fmi2Status_fmi2OK;

/// The importer's callbacks: logging is off, so the logger ignores every
/// message.
fn callbacks() -> fmi2CallbackFunctions {
    testing::callbacks(testing::quiet_logger, ptr::null_mut())
}

/// One initialized fish instance at time 0.
struct Fmu {
    c: fmi2Component,
    t: f64,
}

impl Fmu {
    fn new(name: &str) -> Fmu {
        Fmu::with_parameters(name, &[])
    }

    /// An instance with these parameters set in initialization mode (the
    /// others at their defaults).
    fn with_parameters(name: &str, parameters: &[(fish::table::Var, f64)]) -> Fmu {
        let cb = callbacks();
        let name = CString::new(name).expect("no NUL in the name");
        let g = CString::new(guid_of::<FishSlave>()).expect("no NUL in the GUID");
        // SAFETY: valid NUL-terminated strings and callbacks; the layer copies
        // what it keeps.
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                g.as_ptr(),
                ptr::null(),
                &cb,
                fmi2False as fmi2Boolean,
                fmi2False as fmi2Boolean,
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate failed");
        // SAFETY: a live instance, in the call sequence of the standard.
        unsafe {
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(c), OK);
            for (var, value) in parameters {
                assert_eq!(fmi2SetReal(c, &var.vr(), 1, value), OK);
            }
            assert_eq!(fmi2ExitInitializationMode(c), OK);
        }
        Fmu { c, t: 0.0 }
    }

    fn step(&mut self, h: f64) {
        // SAFETY: a live, initialized instance.
        let s = unsafe { fmi2DoStep(self.c, self.t, h, fmi2True as fmi2Boolean) };
        assert_eq!(s, OK, "fmi2DoStep at t = {}", self.t);
        self.t += h;
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: a live instance, freed once.
        unsafe { fmi2FreeInstance(self.c) }
    }
}

/// CPU time of the calling thread so far, from the first field of
/// /proc/thread-self/schedstat (nanoseconds on a CPU); None where absent.
fn thread_cpu() -> Option<Duration> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: u64 = s.split_whitespace().next()?.parse().ok()?;
    Some(Duration::from_nanos(ns))
}

/// Wall and thread-CPU time of `steps` rounds of one `fmi2DoStep` of `h` on
/// every instance.
fn run(fmus: &mut [Fmu], h: f64, steps: usize) -> (Duration, Option<Duration>) {
    let cpu0 = thread_cpu();
    let t0 = Instant::now();
    for _ in 0..steps {
        for f in fmus.iter_mut() {
            f.step(h);
        }
    }
    let wall = t0.elapsed();
    let cpu = cpu0.and_then(|c0| thread_cpu().map(|c1| c1.saturating_sub(c0)));
    (wall, cpu)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

/// Real-time factors (wall, CPU) of `instances` instances stepped in turn,
/// medians over `reps` runs of `steps` steps of `h` each (after one warm-up
/// run of the same length on the same instances), with `parameters` set.
fn real_time_factor(
    instances: usize,
    h: f64,
    steps: usize,
    reps: usize,
    parameters: &[(fish::table::Var, f64)],
) -> (f64, f64) {
    let mut fmus: Vec<Fmu> = (0..instances)
        .map(|k| Fmu::with_parameters(&format!("fish{k}"), parameters))
        .collect();
    run(&mut fmus, h, steps);
    let simulated = instances as f64 * steps as f64 * h;
    let mut wall = Vec::new();
    let mut cpu = Vec::new();
    for _ in 0..reps {
        let (w, c) = run(&mut fmus, h, steps);
        wall.push(simulated / w.as_secs_f64());
        cpu.push(c.map_or(f64::NAN, |c| simulated / c.as_secs_f64()));
    }
    (median(wall), median(cpu))
}

/// Wall time of `threads` threads each stepping its own instance `steps`
/// times by `h` (instances created and warmed up on their thread, timed
/// from a common start), and the sum of the threads' CPU times over the
/// timed part (None where /proc/thread-self/schedstat is absent). CPU sum /
/// wall is the parallelism the scheduler actually gave: near 2 with two
/// free cores, near 1 when another process holds one core.
fn threaded(threads: usize, h: f64, steps: usize) -> (Duration, Option<Duration>) {
    let barrier = std::sync::Barrier::new(threads + 1);
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|k| {
                let barrier = &barrier;
                s.spawn(move || {
                    let mut f = [Fmu::new(&format!("thread{k}"))];
                    run(&mut f, h, steps / 10);
                    barrier.wait();
                    run(&mut f, h, steps).1
                })
            })
            .collect();
        barrier.wait();
        let t0 = Instant::now();
        let mut cpu = Some(Duration::ZERO);
        for handle in handles {
            let c = handle.join().expect("a bench thread");
            cpu = cpu.and_then(|a| c.map(|c| a + c));
        }
        (t0.elapsed(), cpu)
    })
}

fn main() {
    // `cargo bench` passes "--bench"; `cargo test --benches` does not: then
    // run a short smoke pass so that tests stay fast.
    let full = std::env::args().any(|a| a == "--bench");
    let scale = if full { 1 } else { 20 };
    println!("fish.fmu through the C ABI, default inputs and parameters");
    println!("instances  step   steps/inst  RTF(wall)  RTF(thread CPU)  [medians]");
    // 30 s simulated per instance and run in the 1 and 10 instance cases
    // (about 0.2 s at RTF 150): long against the 4 ms granularity of the
    // thread CPU clock on this machine and against scheduler noise.
    let cases: [(usize, f64, usize, usize); 6] = [
        (1, 0.001, 30_000, 7),
        (1, 0.01, 3000, 7),
        (10, 0.001, 3000, 5),
        (10, 0.01, 300, 5),
        (1000, 0.001, 30, 3),
        (1000, 0.01, 3, 3),
    ];
    for (instances, h, steps, reps) in cases {
        let steps = (steps / scale).max(1);
        let (wall, cpu) = real_time_factor(instances, h, steps, reps, &[]);
        println!(
            "{instances:>9}  {:>3} ms  {steps:>10}  {wall:>9.1}  {cpu:>15.1}",
            h * 1e3
        );
    }
    // One instance of the reference setting, RK4, with a larger internal
    // step (the parameter), for the step-size trade-off.
    println!("internal_step  step   steps  RTF(wall)  RTF(thread CPU)  [1 instance, medians]");
    // 10 ms communication steps, 100 s simulated per run.
    let h = 0.01;
    let steps = (10_000 / scale).max(1);
    for dt in [0.002, 0.005, 0.01] {
        let (wall, cpu) = real_time_factor(
            1,
            h,
            steps,
            7,
            &[
                (fish::table::Var::Tolerance, 0.0),
                (fish::table::Var::InternalStep, dt),
            ],
        );
        println!(
            "{:>10} ms  {:>3} ms  {steps:>6}  {wall:>9.1}  {cpu:>15.1}",
            dt * 1e3,
            h * 1e3
        );
    }
    // The default (Dormand-Prince 5(4) at its tolerance and max_step)
    // against RK4 at 1 ms and DOPRI5 at 1e-6, the three settings timed in
    // turn in each of 7 rounds (so that all see the same load): 30 s
    // simulated per run at 10 ms steps, 10 s at 1 ms. Medians of the RTFs,
    // the median of the per-round ratios to the default and the ratio of
    // the medians (they differ when the load changes between rounds).
    println!(
        "integrator           step  RTF(wall)  median of ratios  ratio of medians  \
         [1 instance, 7 rounds]"
    );
    let settings: [(&str, &[(fish::table::Var, f64)]); 3] = [
        ("default (DOPRI5 5e-5)", &[]),
        ("RK4 1 ms", &[(fish::table::Var::Tolerance, 0.0)]),
        ("DOPRI5 tol 1e-6", &[(fish::table::Var::Tolerance, 1e-6)]),
    ];
    for (h, steps) in [(0.01, 3000), (0.001, 10_000)] {
        let steps = (steps / scale).max(1);
        let mut fmus: Vec<Fmu> = settings
            .iter()
            .map(|(name, parameters)| Fmu::with_parameters(name, parameters))
            .collect();
        let mut rtf = vec![Vec::new(); settings.len()];
        for f in fmus.iter_mut() {
            run(std::slice::from_mut(f), h, steps / 10);
        }
        for _ in 0..7 {
            for (k, f) in fmus.iter_mut().enumerate() {
                let (wall, _) = run(std::slice::from_mut(f), h, steps);
                rtf[k].push(steps as f64 * h / wall.as_secs_f64());
            }
        }
        let first = median(rtf[0].clone());
        for (k, (name, _)) in settings.iter().enumerate() {
            let ratios: Vec<f64> = rtf[k].iter().zip(&rtf[0]).map(|(a, b)| a / b).collect();
            let this = median(rtf[k].clone());
            println!(
                "{name:<21}  {:>3} ms  {this:>9.1}  {:>16.2}  {:>16.2}",
                h * 1e3,
                median(ratios),
                this / first
            );
        }
    }
    // 3000 steps of 10 ms: about 0.2 s per run on an idle core, long
    // against scheduler and thread start-up jitter (300 steps, 65 ms before
    // the model was made faster, was too short to be meaningful).
    let steps = 3000 / scale;
    let reps = 7;
    let mut speedups = Vec::new();
    let mut one = Vec::new();
    let mut two = Vec::new();
    let mut parallelism = Vec::new();
    for _ in 0..reps {
        let (t1, _) = threaded(1, 0.01, steps);
        let (t2, c2) = threaded(2, 0.01, steps);
        let (t1, t2) = (t1.as_secs_f64(), t2.as_secs_f64());
        one.push(t1);
        two.push(t2);
        // Two threads do twice the work of one.
        speedups.push(2.0 * t1 / t2);
        parallelism.push(c2.map_or(f64::NAN, |c| c.as_secs_f64() / t2));
    }
    println!(
        "threads: 1 x {steps} steps of 10 ms in {:.3} s, 2 x {steps} in {:.3} s; \
         speed-up {:.2}; CPU/wall of the 2-thread run {:.2} (medians of {reps})",
        median(one),
        median(two),
        median(speedups),
        median(parallelism)
    );
}
