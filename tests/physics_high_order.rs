//! The order-8 integrator (Dormand-Prince 8(5,3), `Params::high_order`
//! with `tolerance` > 0) on the whole fish: its accuracy and cost at the
//! defaults against RK4 at the default 1 ms step, and what limits it with
//! ideal servos, where the right-hand side's only non-smooth terms are the
//! quadratic cross-flow drag's sign changes.
//!
//! The integrator alone (order conditions, eighth order on an oscillator,
//! its evaluations per step, stiff decay) is tested in `model::dop853`.
//! The figures quoted come from these tests' own runs (printed with
//! `--nocapture`) and from `cargo run --release --example step_study DP8`
//! (BENCHMARKS.md, "Higher order: DOP853 and the cross-flow drag"). Debug builds ignore them (each needs a
//! reference run of 40 000 steps).
//!
//! `cargo test --release --test physics_high_order -- --nocapture`

mod common;

use common::{fish, sample, step_study_errors as errors};
use fish::model::{Inputs, Outputs, Params};

/// Communication step and run length (those of the step study).
const COMM: f64 = 0.01;
const RUN: f64 = 4.0;

/// The fish from rest with its tail on the reference, `RUN` seconds in
/// 10 ms steps: the outputs after each step, the evaluations computed and
/// the adaptive steps (accepted, rejected).
fn run(params: Params, inputs: &Inputs) -> (Vec<Outputs>, u64, (u64, u64)) {
    let mut f = fish(params);
    f.place_tail_on_reference(inputs).expect("valid");
    let before = f.evaluations();
    let out = sample(&mut f, inputs, RUN, COMM);
    (out, f.evaluations() - before, f.adaptive_steps())
}

/// Fixed-step RK4 at 0.1 ms on `base`, the reference of the step study.
fn reference(base: Params, inputs: &Inputs) -> Vec<Outputs> {
    run(
        Params {
            internal_step: 1e-4,
            ..base
        },
        inputs,
    )
    .0
}

/// DOP853 at `tolerance` and `max_step` 10 ms (a whole communication
/// step) on `base`.
fn high_order(base: Params, tolerance: f64) -> Params {
    Params {
        tolerance,
        max_step: 0.01,
        high_order: true,
        ..base
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: a reference run of 40 000 steps"
)]
fn at_the_defaults_within_rk4_at_one_millisecond_for_about_half_its_evaluations() {
    // The step study's errors at the defaults (servo, 1 Hz, 6 V). RK4 at
    // 1 ms (4 000 evaluations per simulated second): 5.1e-9 m, 2.1e-7 rad,
    // 8.2e-5 of the rms thrust, 3.9e-8 (mean speed), 5.3e-8 (mean power).
    // DOP853 at rtol 1e-6: 3.3e-9 m, 1.4e-9 rad, 1.0e-6, 2.2e-8, 4.4e-10,
    // with 2 150 evaluations per second (159 accepted and 22 rejected
    // steps per second).
    // Asserted: every error at most RK4's (computed here from the test's
    // own RK4 run), and at most 0.6 of its evaluations.
    let inputs = Inputs::DEFAULT;
    let reference = reference(Params::RK4_REFERENCE, &inputs);
    let (rk4, rk4_evaluations, _) = run(Params::RK4_REFERENCE, &inputs);
    let (dp8, dp8_evaluations, steps) = run(high_order(Params::RK4_REFERENCE, 1e-6), &inputs);
    let e_rk4 = errors(&rk4, &reference);
    let e_dp8 = errors(&dp8, &reference);
    eprintln!(
        "RK4 1 ms: {e_rk4:?}, {rk4_evaluations} evaluations; DOP853 1e-6: {e_dp8:?}, \
         {dp8_evaluations} evaluations, steps {steps:?}"
    );
    let names = [
        "position",
        "joint angle",
        "thrust",
        "mean speed",
        "mean power",
    ];
    for (k, name) in names.iter().enumerate() {
        assert!(
            e_dp8[k] <= e_rk4[k],
            "{name}: {:.3e} against RK4's {:.3e}",
            e_dp8[k],
            e_rk4[k]
        );
    }
    assert!(
        (dp8_evaluations as f64) < 0.6 * rk4_evaluations as f64,
        "{dp8_evaluations} against {rk4_evaluations}"
    );
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: reference runs of 40 000 steps"
)]
fn with_ideal_servos_the_cross_flow_drag_kinks_set_its_error() {
    // Ideal servos at 1 Hz: no friction band and no saturation, so the
    // right-hand side is smooth except where the cross-flow velocity w at
    // one of the links' drag quadrature points changes sign (twice per
    // beat at each of 12 points): the drag -1/2 rho C_D d |w| w has a jump in its
    // second derivative there, so the state has one in its third, and
    // across such an instant the local error of any Runge-Kutta step is
    // O(h^3), whatever the method's order. Measured (4 s, 10 ms
    // communication steps, DOP853 at rtol 1e-6 taking one 10 ms step per
    // communication step: 1 200 evaluations per simulated second, none
    // rejected):
    // - with the drag: position error 5.4e-10 m against RK4-at-1-ms's
    //   3.9e-12 m (140x larger; rtol 1e-10 still gives 1.2e-10 m);
    // - with the head's cross-flow and the tail's drag coefficients at
    //   zero (no sign changes left): 1.2e-14 m against RK4's 2.4e-13 m
    //   (20x smaller), the eighth order at work.
    // Asserted: 100 steps per second, none rejected, and the position
    // error at least 10x above RK4's with the drag and at least 10x below
    // it without.
    let inputs = Inputs::DEFAULT;
    let ideal = Params {
        ideal_servo: true,
        ..Params::RK4_REFERENCE
    };
    let no_cross_flow = Params {
        head_cross_flow_coefficient: 0.0,
        tail_drag_coefficient: 0.0,
        ..ideal
    };
    let mut ratios = Vec::new();
    for base in [ideal, no_cross_flow] {
        let reference = reference(base, &inputs);
        let (rk4, _, _) = run(base, &inputs);
        let (dp8, evaluations, steps) = run(high_order(base, 1e-6), &inputs);
        let (e_rk4, e_dp8) = (errors(&rk4, &reference)[0], errors(&dp8, &reference)[0]);
        eprintln!(
            "cross-flow {}: position error RK4 1 ms {e_rk4:.3e} m, DOP853 {e_dp8:.3e} m, \
             {evaluations} evaluations, steps {steps:?}",
            base.tail_drag_coefficient
        );
        assert_eq!(steps, (400, 0), "one step per communication step");
        assert_eq!(evaluations, 12 * 400, "12 evaluations per step");
        ratios.push(e_dp8 / e_rk4);
    }
    assert!(ratios[0] > 10.0, "with the drag: {ratios:?}");
    assert!(ratios[1] < 0.1, "without it: {ratios:?}");
}
