//! Accuracy and cost of the integrators against the accuracy budget
//! (BENCHMARKS.md, "Integrators against the budget").
//!
//! At each of five operating points the fish swims 10 s from rest with its
//! tail on the reference, in 10 ms communication steps, with each
//! integrator setting, and is compared with the same run by RK4 at 0.1 ms
//! at every communication point (`tests/common/budget.rs`: the errors, the
//! budget and why the reference is good enough). Each row gives the
//! errors, the largest fraction of its budget any of them takes and the
//! verdict (pass: every error within its budget), the least wall time of
//! `STEP_STUDY_RUNS` runs (3 unless set) per simulated second, the adaptive
//! integrators' accepted and rejected steps per simulated second, and the
//! derivative evaluations per simulated second (the deterministic cost,
//! output refreshes included).
//!
//! `cargo run --release --example step_study [SUBSTRING]` prints a
//! Markdown table of every setting, or only of those whose label contains
//! SUBSTRING (the FMU's default is always printed, for comparison).
//! `STEP_STUDY_POINTS=N` adds N random operating points a user may pick
//! (`budget::random_point`, seeds 1..=N) after the five;
//! `STEP_STUDY_LINKS=n` swims a tail of n equal links (as the n-link
//! archives have) instead of the paper's two.

#[path = "../tests/common/budget.rs"]
mod budget;

use budget::{Errors, errors, operating_points, random_point, reference_tail, swim_tail};
use fish::model::{Inputs, Params};

type Case = (String, Box<dyn Fn(Params) -> Params>);

fn cases() -> Vec<Case> {
    let mut cases: Vec<Case> = vec![("default".into(), Box::new(|p| p))];
    for dt in [1e-3, 2e-3, 2.5e-3, 1.0 / 300.0, 5e-3] {
        cases.push((
            format!("RK4 {:.3} ms", dt * 1e3),
            Box::new(move |p| Params {
                internal_step: dt,
                tolerance: 0.0,
                ..p
            }),
        ));
    }
    for tol in [1e-3, 3e-4, 1e-4, 5e-5, 3e-5, 1e-5] {
        cases.push((
            format!("DP5 10 ms tol {tol:e}"),
            Box::new(move |p| Params {
                tolerance: tol,
                max_step: 0.01,
                implicit_servos: false,
                high_order: false,
                ..p
            }),
        ));
    }
    for tol in [1e-2, 3e-3, 1e-3, 3e-4] {
        cases.push((
            format!("ROW 10 ms tol {tol:e}"),
            Box::new(move |p| Params {
                tolerance: tol,
                max_step: 0.01,
                implicit_servos: true,
                high_order: false,
                ..p
            }),
        ));
    }
    for tol in [1e-4, 1e-5, 1e-6] {
        cases.push((
            format!("DP8 10 ms tol {tol:e}"),
            Box::new(move |p| Params {
                tolerance: tol,
                max_step: 0.01,
                implicit_servos: false,
                high_order: true,
                ..p
            }),
        ));
    }
    cases
}

fn row(point: &str, label: &str, e: &Errors, t: &budget::Trace, adaptive: bool) -> String {
    let sim = budget::DURATION;
    let steps = if adaptive {
        format!(
            "{:.0} ({:.0})",
            t.steps.0 as f64 / sim,
            t.steps.1 as f64 / sim
        )
    } else {
        "-".into()
    };
    format!(
        "| {point} | {label} | {:.1e} m | {:.1e} rad | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {:.2} | {} | {:.0} | {steps} | {:.0} |",
        e.position,
        e.angle,
        e.mean_speed,
        e.mean_thrust,
        e.mean_power,
        e.thrust,
        e.side_force,
        e.worst(),
        if e.within_budget() {
            "pass"
        } else {
            "**fail**"
        },
        t.seconds / sim * 1e6,
        t.evaluations as f64 / sim,
    )
}

fn main() {
    let filter = std::env::args().nth(1).unwrap_or_default();
    let mut cases = cases();
    cases.retain(|(label, _)| label.contains(&filter) || label == "default");
    let runs: usize = std::env::var("STEP_STUDY_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3);
    let extra: u64 = std::env::var("STEP_STUDY_POINTS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0);
    let links: Option<usize> = std::env::var("STEP_STUDY_LINKS")
        .ok()
        .and_then(|v| v.parse().ok());
    let mut points: Vec<(String, bool, Inputs)> = operating_points()
        .into_iter()
        .map(|(l, i, u)| (l.to_string(), i, u))
        .collect();
    for seed in 1..=extra {
        let (ideal, u) = random_point(seed);
        points.push((
            format!(
                "{} {:.2} Hz, {:.2} V, {:.2} m, {:+.2} rad",
                if ideal { "ideal" } else { "servo" },
                u.tbf,
                u.servo_voltage,
                u.wavelength,
                u.tail_offset
            ),
            ideal,
            u,
        ));
    }
    println!(
        "| operating point | integrator | position | angle | cycle-mean speed | cycle-mean thrust | \
         cycle-mean power | thrust / rms | side force / rms | worst / budget | verdict | \
         us per simulated s | steps/s (rejected) | evaluations/s |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (name, ideal, inputs) in &points {
        let base = Params {
            ideal_servo: *ideal,
            ..Params::DEFAULT
        };
        let reference = reference_tail(base, links, inputs);
        for (label, make) in &cases {
            let params = make(base);
            let t = swim_tail(params, links, inputs, runs);
            let e = errors(&t, &reference, inputs.tbf);
            println!("{}", row(name, label, &e, &t, params.tolerance > 0.0));
        }
    }
}
