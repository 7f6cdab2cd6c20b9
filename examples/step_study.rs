//! Accuracy and cost of the integrators (BENCHMARKS.md, section 5).
//!
//! The fish starts from rest with its tail on the reference and swims 4 s in
//! 10 ms communication steps at five operating points. Each integrator
//! setting is compared with fixed-step RK4 at 0.1 ms (whose own error is
//! 1e-4 of RK4's at 1 ms where the right-hand side is smooth, at 1 Hz, as
//! dt^4, and at most 0.1 of it where the servos saturate, at 2.8 Hz, where
//! the observed order is 1 to 3: tests/physics_adaptive.rs) at
//! the 400 communication points: the largest position error, joint-angle
//! error and thrust error (relative to the reference's rms thrust), and the
//! relative errors of the mean speed and mean power over the run. The cost
//! is the least wall time of three runs per simulated second, and, for the
//! adaptive integrator, the accepted and rejected steps per simulated
//! second.
//!
//! `cargo run --release --example step_study` prints a Markdown table.

use fish::model::{Fish, Inputs, Params};
use std::time::Instant;

const COMM: f64 = 0.01;
const STEPS: usize = 400;

struct Trace {
    pos: Vec<[f64; 3]>,
    joints: Vec<Vec<f64>>,
    thrust: Vec<f64>,
    speed: Vec<f64>,
    power: Vec<f64>,
    seconds: f64,
    steps: (u64, u64),
}

fn run(params: Params, inputs: Inputs) -> Trace {
    let mut best = f64::INFINITY;
    let mut trace = None;
    for _ in 0..3 {
        let mut fish = Fish::new(params).expect("valid parameters");
        fish.place_tail_on_reference(&inputs).expect("reference");
        let mut t = Trace {
            pos: Vec::with_capacity(STEPS),
            joints: Vec::with_capacity(STEPS),
            thrust: Vec::with_capacity(STEPS),
            speed: Vec::with_capacity(STEPS),
            power: Vec::with_capacity(STEPS),
            seconds: 0.0,
            steps: (0, 0),
        };
        let start = Instant::now();
        for _ in 0..STEPS {
            fish.advance(&inputs, COMM).expect("step");
            let o = fish.outputs();
            t.pos.push([o.eta[0], o.eta[1], o.eta[2]]);
            t.joints.push(o.joints.iter().map(|j| j.theta).collect());
            t.thrust.push(o.thrust());
            t.speed.push(o.speed);
            t.power.push(if params.ideal_servo {
                o.shaft_power
            } else {
                o.electrical_power
            });
        }
        let elapsed = start.elapsed().as_secs_f64();
        t.steps = fish.adaptive_steps();
        if elapsed < best {
            best = elapsed;
            t.seconds = elapsed;
            trace = Some(t);
        }
    }
    trace.expect("three runs")
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

fn max_diff<T>(a: &[T], b: &[T], d: impl Fn(&T, &T) -> f64) -> f64 {
    a.iter().zip(b).map(|(x, y)| d(x, y)).fold(0.0, f64::max)
}

fn main() {
    let points: [(&str, bool, Inputs); 5] = [
        ("servo 1 Hz, 6 V", false, Inputs::DEFAULT),
        (
            "servo 2.8 Hz, 6 V",
            false,
            Inputs {
                tbf: 2.8,
                ..Inputs::DEFAULT
            },
        ),
        (
            "servo 2.8 Hz, 7.4 V",
            false,
            Inputs {
                tbf: 2.8,
                servo_voltage: 7.4,
                ..Inputs::DEFAULT
            },
        ),
        ("ideal 1 Hz", true, Inputs::DEFAULT),
        (
            "ideal 2.8 Hz",
            true,
            Inputs {
                tbf: 2.8,
                ..Inputs::DEFAULT
            },
        ),
    ];
    let cases: Vec<(String, f64, f64)> = [1e-3, 2e-3, 5e-3, 1e-2]
        .iter()
        .map(|&dt| (format!("RK4 {} ms", dt * 1e3), dt, 0.0))
        .chain(
            [1e-3, 1e-4, 1e-5, 1e-6, 1e-7]
                .iter()
                .map(|&tol| (format!("DP5 tol {tol:e}"), 0.01, tol)),
        )
        .collect();
    println!(
        "| operating point | integrator | max pos. error | max joint angle error | max thrust error / rms | \
         mean speed rel. error | mean power rel. error | us per simulated s | steps/s (rejected) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for (name, ideal, inputs) in points {
        let base = Params {
            ideal_servo: ideal,
            ..Params::DEFAULT
        };
        let reference = run(
            Params {
                internal_step: 1e-4,
                ..base
            },
            inputs,
        );
        let thrust_rms = rms(&reference.thrust);
        for (label, dt, tol) in &cases {
            let t = run(
                Params {
                    internal_step: *dt,
                    tolerance: *tol,
                    ..base
                },
                inputs,
            );
            let pos = max_diff(&t.pos, &reference.pos, |a, b| {
                ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
            });
            let joint = max_diff(&t.joints, &reference.joints, |a, b| {
                a.iter()
                    .zip(b)
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max)
            });
            let thrust = max_diff(&t.thrust, &reference.thrust, |a, b| (a - b).abs()) / thrust_rms;
            let speed = (mean(&t.speed) / mean(&reference.speed) - 1.0).abs();
            let power = (mean(&t.power) / mean(&reference.power) - 1.0).abs();
            let per_s = t.seconds / (STEPS as f64 * COMM) * 1e6;
            let steps = if *tol > 0.0 {
                let sim = STEPS as f64 * COMM;
                format!(
                    "{:.0} ({:.0})",
                    t.steps.0 as f64 / sim,
                    t.steps.1 as f64 / sim
                )
            } else {
                format!("{:.0}", 1.0 / dt)
            };
            println!(
                "| {name} | {label} | {pos:.1e} m | {joint:.1e} rad | {thrust:.1e} | {speed:.1e} | {power:.1e} | {per_s:.0} | {steps} |"
            );
        }
    }
}
