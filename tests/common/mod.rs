//! Helpers shared by the physics test files (`tests/physics_*.rs`): running
//! the fish, sampling its outputs, cycle means and a plain DFT.
//!
//! Each test binary uses only some of them.
#![allow(dead_code)]

use fish::model::{Fish, Inputs, Outputs, Params};
use nalgebra::DVector;

/// State layout of the default two-link fish:
/// y = [eta(6), nu(6), theta(n), dtheta(n), phase].
pub const X: usize = 0;
pub const Y: usize = 1;
pub const Z: usize = 2;
pub const ROLL: usize = 3;
pub const PITCH: usize = 4;
pub const YAW: usize = 5;

/// Index of the wave phase phi in the state of a fish with `n` links.
pub fn phase_index(n: usize) -> usize {
    12 + 2 * n
}

/// A fish at rest at the origin with these parameters.
pub fn fish(params: Params) -> Fish {
    Fish::new(params).expect("the test's parameters are valid")
}

/// Steps accepted and rejected and evaluations per simulated second of an
/// adaptive integrator over `run` seconds of `comm`-second advances from
/// rest with the tail on the reference (the step study's run), carrying
/// the step proposal from one advance to the next (`carry`, what the fish
/// does) or clearing it before each advance (each starts afresh at
/// `max_step`, as before the carry).
pub fn cost_per_second(
    params: Params,
    inputs: &Inputs,
    run: f64,
    comm: f64,
    carry: bool,
) -> [f64; 3] {
    let mut f = fish(params);
    f.place_tail_on_reference(inputs).expect("valid");
    let before = f.evaluations();
    for _ in 0..(run / comm).round() as usize {
        if !carry {
            f.restore_step_proposal(None).expect("none is valid");
        }
        f.advance(inputs, comm).expect("swims");
    }
    let (accepted, rejected) = f.adaptive_steps();
    let evaluations = f.evaluations() - before;
    [accepted, rejected, evaluations].map(|v| v as f64 / run)
}

/// The step study's errors of `run` against `reference` (BENCHMARKS.md,
/// section 5), sampled at the same instants: largest position error
/// [m], largest joint-angle error [rad], largest thrust error relative to
/// the reference's rms thrust, and the relative errors of the mean speed
/// and of the mean electrical power over the run.
pub fn step_study_errors(run: &[Outputs], reference: &[Outputs]) -> [f64; 5] {
    let pos = max_abs(
        run.iter()
            .zip(reference)
            .map(|(a, b)| (a.eta.fixed_rows::<3>(0) - b.eta.fixed_rows::<3>(0)).norm()),
    );
    let joint = max_abs(run.iter().zip(reference).flat_map(|(a, b)| {
        a.joints
            .iter()
            .zip(&b.joints)
            .map(|(x, y)| x.theta - y.theta)
            .collect::<Vec<_>>()
    }));
    let rms =
        (reference.iter().map(|o| o.thrust().powi(2)).sum::<f64>() / reference.len() as f64).sqrt();
    let thrust = max_abs(
        run.iter()
            .zip(reference)
            .map(|(a, b)| a.thrust() - b.thrust()),
    ) / rms;
    let rel = |f: fn(&Outputs) -> f64| {
        (mean(run.iter().map(f)) / mean(reference.iter().map(f)) - 1.0).abs()
    };
    [
        pos,
        joint,
        thrust,
        rel(|o| o.speed),
        rel(|o| o.electrical_power),
    ]
}

/// Advances `fish` by `duration` with constant `inputs` in steps of `dt`
/// (`dt` should divide `duration`), returning the outputs after each step.
pub fn sample(fish: &mut Fish, inputs: &Inputs, duration: f64, dt: f64) -> Vec<Outputs> {
    let steps = (duration / dt).round() as usize;
    let mut out = Vec::with_capacity(steps);
    for _ in 0..steps {
        fish.advance(inputs, dt).expect("the run stays finite");
        out.push(fish.outputs().clone());
    }
    out
}

/// Arithmetic mean.
pub fn mean(xs: impl IntoIterator<Item = f64>) -> f64 {
    let (sum, n) = xs
        .into_iter()
        .fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    sum / n as f64
}

/// Largest absolute value.
pub fn max_abs(xs: impl IntoIterator<Item = f64>) -> f64 {
    xs.into_iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// Samples per tail-beat cycle used by the cycle averages.
pub const PER_CYCLE: usize = 200;

/// Mean speed over ground of a fish swimming with `inputs` (and `params`),
/// averaged over whole cycles: `settle` seconds from rest, then at least
/// `average` seconds rounded up to whole cycles, sampled `PER_CYCLE` times
/// per cycle (the rectangle rule on whole periods of a periodic signal is
/// spectrally accurate).
pub fn steady_speed(params: Params, inputs: &Inputs, settle: f64, average: f64) -> f64 {
    let mut f = fish(params);
    f.advance(inputs, settle)
        .expect("settling run stays finite");
    let cycles = (average * inputs.tbf).ceil().max(1.0);
    let steps = PER_CYCLE * cycles as usize;
    let dt = cycles / inputs.tbf / steps as f64;
    let mut sum = 0.0;
    for _ in 0..steps {
        f.advance(inputs, dt).expect("the run stays finite");
        sum += f.outputs().speed;
    }
    sum / steps as f64
}

/// Magnitude of the discrete Fourier transform of `x` (sampled every `dt`)
/// at frequency `freq` [Hz], with the mean removed:
/// |sum_k (x_k - mean) exp(-2 pi i freq k dt)| / N.
pub fn dft_magnitude(x: &[f64], dt: f64, freq: f64) -> f64 {
    let m = mean(x.iter().copied());
    let (mut re, mut im) = (0.0, 0.0);
    for (k, &v) in x.iter().enumerate() {
        let arg = -2.0 * std::f64::consts::PI * freq * k as f64 * dt;
        re += (v - m) * arg.cos();
        im += (v - m) * arg.sin();
    }
    re.hypot(im) / x.len() as f64
}

/// Removes the least-squares straight line from `x` (a slow drift of yaw
/// while the fish turns would otherwise leak into every DFT bin).
pub fn detrend(x: &[f64]) -> Vec<f64> {
    let n = x.len() as f64;
    let tm = (n - 1.0) / 2.0;
    let xm = mean(x.iter().copied());
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (k, &v) in x.iter().enumerate() {
        let t = k as f64 - tm;
        sxy += t * (v - xm);
        sxx += t * t;
    }
    let slope = sxy / sxx;
    x.iter()
        .enumerate()
        .map(|(k, &v)| v - xm - slope * (k as f64 - tm))
        .collect()
}

/// max_i |a_i - b_i| over the first `len` components.
pub fn max_diff(a: &[f64], b: &[f64], len: usize) -> f64 {
    a[..len]
        .iter()
        .zip(&b[..len])
        .fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

/// Whether the tests run in a debug build, where the model is 30 to 100
/// times slower than in release.
pub const DEBUG: bool = cfg!(debug_assertions);

/// `release` seconds of model time in release builds, `debug` in debug
/// builds: the tests that use it hold for any duration, and the shorter
/// debug runs keep `cargo test` fast (`cargo test --release` runs them in
/// full).
pub fn model_time(release: f64, debug: f64) -> f64 {
    if DEBUG { debug } else { release }
}

/// E = (1/2) u^T M u + W BG (1 - cos phi cos theta) at the fish's state.
pub fn mechanical_energy(f: &mut Fish, inputs: &Inputs) -> f64 {
    let m = f.mass_matrix(inputs).expect("assembles");
    let n = f.links();
    let o = f.outputs();
    let mut u = DVector::zeros(6 + n);
    for i in 0..6 {
        u[i] = o.nu[i];
    }
    // With ideal servos the joint rates are the references' (the outputs
    // report the rates the dynamics used).
    for i in 0..n {
        u[6 + i] = o.joints[i].dtheta;
    }
    let kinetic = 0.5 * u.dot(&(&m * &u));
    let p = f.params();
    let w = (p.body_mass - p.link1_mass - p.link2_mass) * p.gravity;
    let potential = w * p.cg_depth * (1.0 - o.eta[3].cos() * o.eta[4].cos());
    kinetic + potential
}

/// The composite Simpson weight of sample `k` of `steps` (an even number):
/// 1 at both ends, 4 at odd and 2 at even interior samples (times dt / 3).
pub fn simpson_weight(k: usize, steps: usize) -> f64 {
    if k == 0 || k == steps {
        1.0
    } else if k % 2 == 1 {
        4.0
    } else {
        2.0
    }
}
