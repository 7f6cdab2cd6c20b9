//! The accuracy budget an integrator setting must meet (BENCHMARKS.md,
//! "The accuracy budget"; why these numbers: docs/model/integrators.md):
//! the fish swims `DURATION` from rest with its tail on the reference, in
//! `COMM` communication steps, and is compared, at every communication
//! point, with the same run integrated by RK4 at 0.1 ms (whose own errors
//! are at least 10x below the budget everywhere: the step study's RK4 rows
//! and tests/physics_adaptive.rs).
//!
//! Shared by the step study (`examples/step_study.rs`, included with
//! `#[path]`) and the tests that hold the default to the budget.
#![allow(dead_code)]

use fish::model::physics::tail::Link;
use fish::model::{Fish, Inputs, Params};
use std::time::Instant;

/// The length of a budget run from rest \[s\].
pub const DURATION: f64 = 10.0;
/// The communication step \[s\].
pub const COMM: f64 = 0.01;
/// The reference's RK4 step \[s\].
pub const REFERENCE_STEP: f64 = 1e-4;

/// What one run records at the start and at each communication point.
#[derive(Debug, Clone, Default)]
pub struct Trace {
    /// Head position x, y, z \[m\].
    pub position: Vec<[f64; 3]>,
    /// Every angle: roll, pitch, yaw, then each joint \[rad\].
    pub angles: Vec<Vec<f64>>,
    /// Thrust and side force \[N\].
    pub thrust: Vec<f64>,
    pub side_force: Vec<f64>,
    /// Horizontal speed \[m/s\].
    pub speed: Vec<f64>,
    /// Electrical power of the servos, or with ideal servos (which draw
    /// none) their shaft power \[W\].
    pub power: Vec<f64>,
    /// The least wall time of the timed runs \[s\].
    pub seconds: f64,
    /// Derivative evaluations and the adaptive integrators' accepted and
    /// rejected steps over the run.
    pub evaluations: u64,
    pub steps: (u64, u64),
}

/// The run of `params` and `inputs` over [`DURATION`], timed `runs` times
/// (the least wall time kept; the trace is deterministic).
pub fn swim(params: Params, inputs: &Inputs, runs: usize) -> Trace {
    swim_tail(params, None, inputs, runs)
}

/// [`swim`] with a tail of `links` equal links (`Link::uniform_tail`, as
/// the n-link archives have) instead of the paper's two.
pub fn swim_tail(params: Params, links: Option<usize>, inputs: &Inputs, runs: usize) -> Trace {
    let steps = (DURATION / COMM).round() as usize;
    let mut best = Trace {
        seconds: f64::INFINITY,
        ..Trace::default()
    };
    for _ in 0..runs.max(1) {
        let mut fish = match links {
            None => Fish::new(params),
            Some(n) => Fish::with_links(params, &Link::uniform_tail(&params, n)),
        }
        .expect("valid parameters");
        fish.place_tail_on_reference(inputs).expect("the reference");
        let mut t = Trace::default();
        let before = fish.evaluations();
        let start = Instant::now();
        for k in 0..=steps {
            if k > 0 {
                fish.advance(inputs, COMM).expect("the fish swims");
            }
            let o = fish.outputs();
            t.position.push([o.eta[0], o.eta[1], o.eta[2]]);
            let mut angles = vec![o.eta[3], o.eta[4], o.eta[5]];
            angles.extend(o.joints.iter().map(|j| j.theta));
            t.angles.push(angles);
            t.thrust.push(o.thrust());
            t.side_force.push(o.side_force());
            t.speed.push(o.speed);
            t.power.push(if params.ideal_servo {
                o.shaft_power
            } else {
                o.electrical_power
            });
        }
        t.seconds = start.elapsed().as_secs_f64();
        t.evaluations = fish.evaluations() - before;
        t.steps = fish.adaptive_steps();
        if t.seconds < best.seconds {
            best = t;
        }
    }
    best
}

/// The reference run: `params` with RK4 at [`REFERENCE_STEP`].
pub fn reference(params: Params, inputs: &Inputs) -> Trace {
    reference_tail(params, None, inputs)
}

/// [`reference`] with the tail of [`swim_tail`].
pub fn reference_tail(params: Params, links: Option<usize>, inputs: &Inputs) -> Trace {
    let p = Params {
        internal_step: REFERENCE_STEP,
        tolerance: 0.0,
        implicit_servos: false,
        high_order: false,
        ..params
    };
    swim_tail(p, links, inputs, 1)
}

/// The errors the budget bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Errors {
    /// Largest distance of the head's position from the reference's \[m\].
    pub position: f64,
    /// Largest error of any angle (roll, pitch, yaw, each joint) \[rad\].
    pub angle: f64,
    /// Largest relative error of a tail-beat cycle's mean speed, thrust
    /// and power (over each whole cycle of the run).
    pub mean_speed: f64,
    pub mean_thrust: f64,
    pub mean_power: f64,
    /// Largest error of the instantaneous thrust and side force, relative
    /// to the reference's rms thrust and rms side force.
    pub thrust: f64,
    pub side_force: f64,
}

/// The budget: 1 mm and 1 mrad, 1e-3 of every cycle mean, 5 % of the rms
/// of the instantaneous forces.
pub const BUDGET: Errors = Errors {
    position: 1e-3,
    angle: 1e-3,
    mean_speed: 1e-3,
    mean_thrust: 1e-3,
    mean_power: 1e-3,
    thrust: 0.05,
    side_force: 0.05,
};

impl Errors {
    /// Each error as a fraction of its budget, in the order of the fields.
    pub fn fractions(&self) -> [f64; 7] {
        let (e, b) = (self.as_array(), BUDGET.as_array());
        std::array::from_fn(|i| e[i] / b[i])
    }

    /// The largest fraction of its budget any error takes (<= 1: within it).
    pub fn worst(&self) -> f64 {
        self.fractions().into_iter().fold(0.0, f64::max)
    }

    /// Whether every error is within its budget.
    pub fn within_budget(&self) -> bool {
        self.fractions().iter().all(|&f| f <= 1.0)
    }

    fn as_array(&self) -> [f64; 7] {
        [
            self.position,
            self.angle,
            self.mean_speed,
            self.mean_thrust,
            self.mean_power,
            self.thrust,
            self.side_force,
        ]
    }
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The mean of the samples `v` (at t = k COMM, k = 0..) over [a, b]: the
/// trapezoidal integral of their piecewise-linear interpolant, divided by
/// b - a (as `fishtools.analysis.time_mean` takes the cycle means of a
/// result).
fn time_mean(v: &[f64], a: f64, b: f64) -> f64 {
    let at = |t: f64| {
        let k = ((t / COMM).floor() as usize).min(v.len() - 2);
        let f = t / COMM - k as f64;
        v[k] + (v[k + 1] - v[k]) * f
    };
    let (ka, kb) = ((a / COMM).floor() as usize + 1, (b / COMM).ceil() as usize);
    let mut points = vec![(a, at(a))];
    points.extend((ka..kb).map(|k| (k as f64 * COMM, v[k])));
    points.push((b, at(b)));
    let integral: f64 = points
        .windows(2)
        .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
        .sum();
    integral / (b - a)
}

/// The means of `v` (sampled at t = k COMM from 0) over each whole
/// tail-beat cycle [j period, (j + 1) period] of the run.
fn cycle_means(v: &[f64], period: f64) -> Vec<f64> {
    let end = (v.len() - 1) as f64 * COMM;
    let cycles = (end / period + 1e-9).floor() as usize;
    (0..cycles)
        .map(|j| time_mean(v, j as f64 * period, ((j + 1) as f64 * period).min(end)))
        .collect()
}

/// The largest relative error of the cycle means of `run` against those
/// of `reference`.
fn cycle_mean_error(run: &[f64], reference: &[f64], period: f64) -> f64 {
    cycle_means(run, period)
        .iter()
        .zip(cycle_means(reference, period))
        .map(|(a, b)| ((a - b) / b).abs())
        .fold(0.0, f64::max)
}

/// The errors of `run` against `reference`, for a wave of frequency `tbf`.
pub fn errors(run: &Trace, reference: &Trace, tbf: f64) -> Errors {
    let period = 1.0 / tbf;
    let position = run
        .position
        .iter()
        .zip(&reference.position)
        .map(|(a, b)| {
            ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
        })
        .fold(0.0, f64::max);
    let angle = run
        .angles
        .iter()
        .zip(&reference.angles)
        .map(|(a, b)| max_abs_diff(a, b))
        .fold(0.0, f64::max);
    Errors {
        position,
        angle,
        mean_speed: cycle_mean_error(&run.speed, &reference.speed, period),
        mean_thrust: cycle_mean_error(&run.thrust, &reference.thrust, period),
        mean_power: cycle_mean_error(&run.power, &reference.power, period),
        thrust: max_abs_diff(&run.thrust, &reference.thrust) / rms(&reference.thrust),
        side_force: max_abs_diff(&run.side_force, &reference.side_force)
            / rms(&reference.side_force),
    }
}

/// The step study's five operating points: (label, ideal servos, inputs).
pub fn operating_points() -> [(&'static str, bool, Inputs); 5] {
    let fast = Inputs {
        tbf: 2.8,
        ..Inputs::DEFAULT
    };
    [
        ("servo 1 Hz, 6 V", false, Inputs::DEFAULT),
        ("servo 2.8 Hz, 6 V", false, fast),
        (
            "servo 2.8 Hz, 7.4 V",
            false,
            Inputs {
                servo_voltage: 7.4,
                ..fast
            },
        ),
        ("ideal 1 Hz", true, Inputs::DEFAULT),
        ("ideal 2.8 Hz", true, fast),
    ]
}

/// A random operating point a user may pick, from `seed` (SplitMix64,
/// Steele, Lea and Flood 2014, so that the points are the same on every
/// machine and consecutive seeds are not correlated): TBF 0.1 to 2.8 Hz,
/// 5 to 7.4 V, wavelength 0.5 to 1.1 m (the sweep's range), steering offset
/// -0.5 to 0.5 rad, servos real (3 in 4) or ideal.
pub fn random_point(seed: u64) -> (bool, Inputs) {
    let mut s = seed;
    let mut next = || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    };
    let tbf = 0.1 + 2.7 * next();
    let servo_voltage = 5.0 + 2.4 * next();
    let wavelength = 0.5 + 0.6 * next();
    let tail_offset = -0.5 + next();
    let ideal = next() < 0.25;
    (
        ideal,
        Inputs {
            tbf,
            servo_voltage,
            wavelength,
            tail_offset,
            ..Inputs::DEFAULT
        },
    )
}
