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
//! The settings: RK4 at 1 to 10 ms; DOPRI5 (`tolerance`) at its default
//! `max_step` of 3 ms and at 10 ms; the linearly implicit Rosenbrock-W
//! method (`implicit_servos`) and the order-8 Dormand-Prince 8(5,3)
//! (`high_order`) at `max_step` 10 ms. Besides the errors, each
//! row gives the derivative evaluations per simulated second (the
//! deterministic cost, output refreshes included).
//!
//! `cargo run --release --example step_study [SUBSTRING]` prints a
//! Markdown table: every setting, or only those whose label contains
//! SUBSTRING (e.g. `ROW`; RK4 at 1 ms is always printed, for comparison).
//! `STEP_STUDY_RUNS=1` times one run per setting instead of three.
//! `STEP_STUDY_NO_CROSS_FLOW=1` sets the head's cross-flow and the tail's
//! drag coefficients to zero at every point, reference included: the
//! quadratic drag's sign changes are then gone from the right-hand side,
//! which shows what they cost the high-order integrators (BENCHMARKS.md,
//! section 5, "The order-8 integrator").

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
    evaluations: u64,
}

fn run(params: Params, inputs: Inputs, runs: usize) -> Trace {
    let mut best = f64::INFINITY;
    let mut trace = None;
    for _ in 0..runs.max(1) {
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
            evaluations: 0,
        };
        let evaluations = fish.evaluations();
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
        t.evaluations = fish.evaluations() - evaluations;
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
    // Each case: its label and the parameters it changes from the base.
    type Case = (String, Box<dyn Fn(Params) -> Params>);
    let mut cases: Vec<Case> = Vec::new();
    for dt in [1e-3, 2e-3, 5e-3, 1e-2] {
        cases.push((
            format!("RK4 {} ms", dt * 1e3),
            Box::new(move |p| Params {
                internal_step: dt,
                ..p
            }),
        ));
    }
    for tol in [1e-3, 1e-4, 1e-5, 1e-6, 1e-7] {
        cases.push((
            format!("DP5 tol {tol:e}"),
            Box::new(move |p| Params {
                internal_step: 0.01,
                tolerance: tol,
                ..p
            }),
        ));
    }
    // DOPRI5 without the 3 ms cap (max_step 10 ms): stability in the
    // friction band is left to its step control.
    for tol in [1e-5, 1e-6, 1e-7] {
        cases.push((
            format!("DP5 10 ms tol {tol:e}"),
            Box::new(move |p| Params {
                internal_step: 0.01,
                tolerance: tol,
                max_step: 0.01,
                ..p
            }),
        ));
    }
    // The linearly implicit Rosenbrock-W method (`implicit_servos`) at
    // max_step 10 ms, a whole communication step.
    for tol in [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8] {
        cases.push((
            format!("ROW tol {tol:e}"),
            Box::new(move |p| Params {
                internal_step: 0.01,
                tolerance: tol,
                max_step: 0.01,
                implicit_servos: true,
                ..p
            }),
        ));
    }
    // The order-8 Dormand-Prince 8(5,3) (`high_order`) at max_step 10 ms.
    for tol in [1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10] {
        cases.push((
            format!("DP8 tol {tol:e}"),
            Box::new(move |p| Params {
                internal_step: 0.01,
                tolerance: tol,
                max_step: 0.01,
                high_order: true,
                ..p
            }),
        ));
    }
    // DOP853 with shorter steps (the drag's sign changes, BENCHMARKS.md).
    for max_step in [5e-3, 2e-3, 1e-3] {
        cases.push((
            format!("DP8 {} ms tol 1e-10", max_step * 1e3),
            Box::new(move |p| Params {
                internal_step: 0.01,
                tolerance: 1e-10,
                max_step,
                high_order: true,
                ..p
            }),
        ));
    }
    // `step_study [substring]`: only the cases whose label contains it
    // (RK4 1 ms is always run, for comparison); STEP_STUDY_RUNS timing runs
    // per case (3 unless set).
    let filter = std::env::args().nth(1).unwrap_or_default();
    cases.retain(|(label, _)| label.contains(&filter) || label == "RK4 1 ms");
    let runs: usize = std::env::var("STEP_STUDY_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3);
    println!(
        "| operating point | integrator | max pos. error | max joint angle error | max thrust error / rms | \
         mean speed rel. error | mean power rel. error | us per simulated s | steps/s (rejected) | \
         evaluations/s |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (name, ideal, inputs) in points {
        let base = Params {
            ideal_servo: ideal,
            ..Params::DEFAULT
        };
        let base = if std::env::var_os("STEP_STUDY_NO_CROSS_FLOW").is_some() {
            Params {
                head_cross_flow_coefficient: 0.0,
                tail_drag_coefficient: 0.0,
                ..base
            }
        } else {
            base
        };
        let reference = run(
            Params {
                internal_step: 1e-4,
                ..base
            },
            inputs,
            1,
        );
        let thrust_rms = rms(&reference.thrust);
        for (label, make) in &cases {
            let params = make(base);
            let t = run(params, inputs, runs);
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
            let sim = STEPS as f64 * COMM;
            let evals = t.evaluations as f64 / sim;
            let steps = if params.tolerance > 0.0 {
                format!(
                    "{:.0} ({:.0})",
                    t.steps.0 as f64 / sim,
                    t.steps.1 as f64 / sim
                )
            } else {
                format!("{:.0}", 1.0 / params.internal_step)
            };
            println!(
                "| {name} | {label} | {pos:.1e} m | {joint:.1e} rad | {thrust:.1e} | {speed:.1e} | {power:.1e} | {per_s:.0} | {steps} | {evals:.0} |"
            );
        }
    }
}
