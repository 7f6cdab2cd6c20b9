//! The linearly implicit integrator (Rosenbrock-W ROS34PW2,
//! `Params::implicit_servos` with `tolerance` > 0) on the whole fish: its
//! order of convergence against a fine RK4 reference, its accuracy at the
//! defaults against RK4 at the default 1 ms step, and its stability in the
//! servos' friction band at steps where RK4 is unstable.
//!
//! The integrator alone (order conditions, third order with any
//! approximate Jacobian on a problem with a known solution, stiff decay,
//! failure modes) is tested in `model::rosenbrock`. The figures quoted come
//! from these tests' own runs (printed with `--nocapture`) and from `cargo
//! run --release --example step_study ROW` (BENCHMARKS.md, "Integrators against the budget").
//! Debug builds ignore them (each needs a reference run of 40 000 steps).
//!
//! `cargo test --release --test physics_rosenbrock -- --nocapture`

mod common;

use common::{cost_per_second, fish, sample, step_study_errors as errors};
use fish::model::{Inputs, Outputs, Params};

/// Communication step and run length (those of the step study).
const COMM: f64 = 0.01;
const RUN: f64 = 4.0;

/// The fish from rest with its tail on the reference, `RUN` seconds in
/// 10 ms steps: the outputs after each step and the evaluations computed.
fn run(params: Params, inputs: &Inputs) -> (Vec<Outputs>, u64) {
    let mut f = fish(params);
    f.place_tail_on_reference(inputs).expect("valid");
    let before = f.evaluations();
    let out = sample(&mut f, inputs, RUN, COMM);
    (out, f.evaluations() - before)
}

/// Fixed-step RK4 at 0.1 ms, the reference of the step study (its own
/// error at the defaults is about 1e-4 of RK4's at 1 ms: `physics_adaptive`).
fn reference(inputs: &Inputs) -> Vec<Outputs> {
    run(
        Params {
            internal_step: 1e-4,
            ..Params::RK4_REFERENCE
        },
        inputs,
    )
    .0
}

/// The linearly implicit integrator at `tolerance` and `max_step`.
fn implicit(tolerance: f64, max_step: f64) -> Params {
    Params {
        tolerance,
        max_step,
        implicit_servos: true,
        ..Params::RK4_REFERENCE
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: a reference run of 40 000 steps"
)]
fn third_order_on_the_fish() {
    // With max_step h <= 1 ms and the loosest tolerance (1e-2) the step
    // control accepts every step at h, so the run is the method at a fixed
    // step. Its global error is C h^3 + O(h^4) (W-order 3 with any
    // approximate Jacobian, Rang and Angermann 2005): halving h divides it
    // by 8. Measured on the position x and the surge speed u after 4 s at
    // the defaults: 2.99e-7, 3.40e-8, 3.83e-9 m, ratios 8.8 and 8.9 (an
    // observed order of 3.14 and 3.15, the O(h^4) term); asserted: 3 +-
    // 0.4. The reference's own error (RK4 at 0.1 ms: about 2e-13 m at
    // 0.25 ms, as h^4) is far below the smallest of them.
    let reference = reference(&Inputs::DEFAULT);
    let last = |out: &[Outputs]| {
        let o = out.last().expect("a run");
        (o.eta[0], o.nu[0])
    };
    let (x_ref, u_ref) = last(&reference);
    let err: Vec<(f64, f64)> = [1e-3, 5e-4, 2.5e-4]
        .iter()
        .map(|&h| {
            let (out, _) = run(implicit(1e-2, h), &Inputs::DEFAULT);
            let (x, u) = last(&out);
            ((x - x_ref).abs(), (u - u_ref).abs())
        })
        .collect();
    eprintln!("errors in x [m] and u [m/s] at 1, 0.5, 0.25 ms: {err:?}");
    for w in err.windows(2) {
        for (coarse, fine, what) in [(w[0].0, w[1].0, "x"), (w[0].1, w[1].1, "u")] {
            let p = (coarse / fine).log2();
            assert!(
                (p - 3.0).abs() < 0.4,
                "{what}: observed order {p} ({err:?})"
            );
        }
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: a reference run of 40 000 steps"
)]
fn at_the_defaults_within_rk4_at_one_millisecond_at_tolerance_1e_7() {
    // The step study's errors at the defaults (servo, 1 Hz, 6 V; max_step
    // 10 ms, a whole communication step). RK4 at 1 ms (4 000 evaluations
    // per simulated second): 5.1e-9 m, 2.1e-7 rad, 8.2e-5 of the rms
    // thrust, 3.9e-8 (mean speed), 5.3e-8 (mean power). The implicit
    // integrator at rtol 1e-7: 7.4e-10 m, 1.8e-8 rad, 3.7e-6, 1.5e-8,
    // 1.9e-7, at 16 800 evaluations per second. So it meets RK4's figures
    // in position, joint angle, thrust and mean speed (computed here from
    // the test's own RK4 run), but not in mean power, which is asserted
    // within 3x its measured figure; its cost is 4.2x RK4's (asserted
    // above 3x, so that a change that makes it cheap shows up here and in
    // BENCHMARKS.md). Order 3 with an order-2 error estimate is too low an
    // order for errors this small: the study's table shows the same at
    // every tolerance.
    let inputs = Inputs::DEFAULT;
    let reference = reference(&inputs);
    let (rk4, rk4_evaluations) = run(Params::RK4_REFERENCE, &inputs);
    let (row, row_evaluations) = run(implicit(1e-7, 0.01), &inputs);
    let e_rk4 = errors(&rk4, &reference);
    let e_row = errors(&row, &reference);
    eprintln!(
        "RK4 1 ms: {e_rk4:?}, {rk4_evaluations} evaluations; implicit 1e-7: {e_row:?}, \
         {row_evaluations} evaluations"
    );
    let names = ["position", "joint angle", "thrust", "mean speed"];
    for (k, name) in names.iter().enumerate() {
        assert!(
            e_row[k] <= e_rk4[k],
            "{name}: {:.3e} against RK4's {:.3e}",
            e_row[k],
            e_rk4[k]
        );
    }
    assert!(e_row[4] < 3.0 * 1.9e-7, "mean power: {:.3e}", e_row[4]);
    assert!(
        row_evaluations > 3 * rk4_evaluations,
        "{row_evaluations} against {rk4_evaluations}"
    );
}

#[test]
fn stable_in_the_friction_band_where_rk4_is_not() {
    // tail_offset 0.1 rad at tbf 0: the servos settle on their references
    // and then sit inside the friction band (|dtheta| < omega_s =
    // 0.05 rad/s), where the friction's slope gives an eigenvalue of about
    // -1070 1/s (BENCHMARKS.md, "What limits the step"). RK4 is stable there only for
    // h < 2.785 / 1070 = 2.6 ms: at 5 ms (lambda h = -5.4, |R| = 27) it
    // chatters across the band (largest |dtheta| over t = 2 to 3 s:
    // 5.1e-2 rad/s measured, the band's width), while at 1 ms it shows the
    // true slow creep (4.1e-6 rad/s). The implicit integrator, whose
    // approximate Jacobian holds that slope, takes every step at its
    // max_step of 10 ms (100 steps in that second, 400 evaluations, none
    // rejected: measured) with the creep of RK4 at 1 ms to 0.1 % (4.095e-6
    // against 4.099e-6 rad/s). Asserted: the chatter above 100x the creep,
    // the implicit creep within 5 % of RK4 at 1 ms, 100 steps, 0 rejected.
    let inputs = Inputs {
        tbf: 0.0,
        tail_offset: 0.1,
        ..Inputs::DEFAULT
    };
    let largest_rate = |params: Params| {
        let mut f = fish(params);
        f.advance(&inputs, 2.0).expect("settles");
        let steps = f.adaptive_steps();
        let mut m: f64 = 0.0;
        for _ in 0..100 {
            f.advance(&inputs, 0.01).expect("stays finite");
            let y = f.state();
            m = m.max(y[14].abs()).max(y[15].abs());
        }
        let after = f.adaptive_steps();
        (m, (after.0 - steps.0, after.1 - steps.1))
    };
    let (creep, _) = largest_rate(Params::RK4_REFERENCE);
    let (chatter, _) = largest_rate(Params {
        internal_step: 0.005,
        ..Params::RK4_REFERENCE
    });
    let (implicit_creep, steps) = largest_rate(implicit(1e-3, 0.01));
    eprintln!(
        "largest |dtheta| over 2 to 3 s: RK4 1 ms {creep:.3e}, RK4 5 ms {chatter:.3e}, \
         implicit 10 ms {implicit_creep:.3e} rad/s in {steps:?} steps"
    );
    assert!(chatter > 100.0 * creep, "{chatter} against {creep}");
    assert!(
        (implicit_creep - creep).abs() < 0.05 * creep,
        "{implicit_creep} against {creep}"
    );
    assert_eq!(steps, (100, 0));
}

#[test]
fn carrying_the_step_cuts_rejections_at_10_ms_communication_steps() {
    // At rtol 1e-4, max_step 10 ms and the defaults (1 Hz; a row of the
    // step study), afresh each advance starts at 10 ms and is rejected.
    // Carried, the first step is the one the controller proposed at the
    // end of the last advance. Measured by this test (per simulated
    // second): afresh 420 accepted, 155 rejected, 2 143 evaluations (the
    // study's figures before the carry); carried 419, 63 and 1 864. The
    // bounds: rejections below 0.5 of afresh (0.41 measured), evaluations
    // below 0.92 (0.87), accepted steps within 10 % (-0.2 %).
    let params = implicit(1e-4, 0.01);
    let [acc_afresh, rej_afresh, ev_afresh] =
        cost_per_second(params, &Inputs::DEFAULT, RUN, COMM, false);
    let [acc, rej, ev] = cost_per_second(params, &Inputs::DEFAULT, RUN, COMM, true);
    println!(
        "ROS34PW2 10 ms, rtol 1e-4, per simulated s: afresh {acc_afresh} ({rej_afresh} rejected), \
         {ev_afresh} evaluations; carried {acc} ({rej}), {ev}"
    );
    assert!(rej < 0.5 * rej_afresh, "{rej} vs {rej_afresh}");
    assert!(ev < 0.92 * ev_afresh, "{ev} vs {ev_afresh}");
    assert!(
        (acc / acc_afresh - 1.0).abs() < 0.1,
        "{acc} vs {acc_afresh}"
    );
}
