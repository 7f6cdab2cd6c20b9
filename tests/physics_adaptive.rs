//! The adaptive integrator (Dormand-Prince 5(4), `Params::tolerance` > 0)
//! on the whole fish: its accuracy against a fine RK4 reference, how the
//! error follows the tolerance, and what it costs in derivative evaluations
//! against RK4 at the default 1 ms step.
//!
//! The integrator alone (order conditions, tolerance proportionality on
//! problems with known solutions, stiff decay, failure modes) is tested in
//! `model::adaptive`. The bounds here come from `cargo run --release
//! --example step_study` (BENCHMARKS.md, "Integrators against the budget"), which prints the same
//! errors for more settings; each bound is 3x the figure measured there.
//! Debug builds ignore these (each needs a reference run of 40 000 steps).
//!
//! `cargo test --release --test physics_adaptive -- --nocapture`

mod common;

use common::{cost_per_second, fish, sample, step_study_errors};
use fish::model::{Inputs, Outputs, Params};

/// Communication step and run length of the study.
const COMM: f64 = 0.01;
const RUN: f64 = 4.0;

/// What a run reports: the outputs after each step, the adaptive
/// integrator's accepted and rejected steps, and the derivative
/// evaluations computed during the steps.
struct Run {
    out: Vec<Outputs>,
    steps: (u64, u64),
    /// Steps taken again to end on a servo switch (DOPRI5).
    switches: u64,
    evaluations: u64,
}

/// The fish from rest with its tail on the reference, 4 s in 10 ms steps.
fn run(params: Params, inputs: &Inputs) -> Run {
    let mut f = fish(params);
    f.place_tail_on_reference(inputs).expect("valid");
    let before = f.evaluations();
    let out = sample(&mut f, inputs, RUN, COMM);
    Run {
        out,
        steps: f.adaptive_steps(),
        switches: f.switch_steps(),
        evaluations: f.evaluations() - before,
    }
}

/// Fixed-step RK4 at 0.1 ms. Its own error: with the data-sheet servo
/// RK4 at 1 ms is not yet asymptotic where a joint rate crosses the
/// friction band (eigenvalue -1070 1/s, lambda h = -1.07; thrust error
/// 8.2e-5 of the rms at the defaults), at 0.1 ms it is (lambda h = -0.11),
/// so the reference's error is of the order of 1e-4 of RK4's at 1 ms
/// (1e-8); where the servos saturate (2.8 Hz) the observed order is 1 to 3
/// (BENCHMARKS.md, "Integrators against the budget"), so it is at most 0.1 of RK4's at 1 ms there
/// (thrust 1.3e-4), 1.3e-5: 4 % of the adaptive integrator's error
/// measured at that point, and inside the margin of every bound.
fn reference(inputs: &Inputs) -> Vec<Outputs> {
    run(
        Params {
            internal_step: 1e-4,
            ..Params::RK4_REFERENCE
        },
        inputs,
    )
    .out
}

/// DOPRI5 at `tolerance` with the 3 ms step cap these tests were written
/// for (the FMU's default caps at 10 ms, BENCHMARKS.md).
fn adaptive(tolerance: f64) -> Params {
    Params {
        tolerance,
        max_step: 0.003,
        ..Params::RK4_REFERENCE
    }
}

/// Largest position error [m], largest joint-angle error [rad], and the
/// largest thrust error relative to the reference's rms thrust (the first
/// three of the step study's errors).
fn errors(run: &[Outputs], reference: &[Outputs]) -> (f64, f64, f64) {
    let [pos, joint, thrust, ..] = step_study_errors(run, reference);
    (pos, joint, thrust)
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: a reference run of 40 000 steps"
)]
fn adaptive_matches_the_fine_reference_at_cruise_and_at_the_servo_limit() {
    // (inputs, bounds on position, joint angle, thrust / rms) = 3x the
    // figures measured at rtol 1e-6 and max_step 3 ms, each
    // advance starting afresh at max_step: 1.6e-9 m, 6.2e-9 rad, 1.05e-6
    // at the defaults; 5.5e-7 m, 7.9e-6 rad, 3.3e-4 at 2.8 Hz and 7.4 V,
    // where the servo voltage saturates every half beat (a kink in the
    // right-hand side that the step control must find). With the step
    // carried between advances: 1.5e-9 m, 6.6e-9 rad, 8.4e-7 and 3.8e-7 m,
    // 8.2e-6 rad, 3.6e-4 (within 1.1x of those; the bounds are kept).
    let saturated = Inputs {
        tbf: 2.8,
        servo_voltage: 7.4,
        ..Inputs::DEFAULT
    };
    for (name, inputs, bounds) in [
        ("defaults", Inputs::DEFAULT, (4.8e-9, 1.9e-8, 3.2e-6)),
        ("2.8 Hz, 7.4 V", saturated, (1.7e-6, 2.4e-5, 1.0e-3)),
    ] {
        let adaptive_run = run(adaptive(1e-6), &inputs);
        let (pos, joint, thrust) = errors(&adaptive_run.out, &reference(&inputs));
        eprintln!("{name}: position {pos:.2e} m, joint {joint:.2e} rad, thrust {thrust:.2e}");
        assert!(pos < bounds.0, "{name}: position error {pos}");
        assert!(joint < bounds.1, "{name}: joint error {joint}");
        assert!(thrust < bounds.2, "{name}: thrust error {thrust}");
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: a reference run of 40 000 steps"
)]
fn the_error_follows_the_tolerance() {
    // Tolerance proportionality (HNW sec. II.4): 100x tighter gives up to
    // 100x smaller errors in the joint angles and the thrust (measured from
    // 1e-5 to 1e-7 at max_step 3 ms with the step carried between
    // advances: 2.6e-8 -> 1.7e-9 rad and 9.0e-6 -> 2.8e-7 of the rms
    // thrust, 16x and 32x; the joint error at 1e-7 is near the
    // reference's own, and the carry made 1e-5 more accurate (4.7e-8 rad
    // and 1.6e-5 afresh, 26x and 53x then)); asserted: more than 10x for
    // the joints, 20x for the thrust.
    let reference = reference(&Inputs::DEFAULT);
    let (_, joint_loose, thrust_loose) =
        errors(&run(adaptive(1e-5), &Inputs::DEFAULT).out, &reference);
    let (_, joint_tight, thrust_tight) =
        errors(&run(adaptive(1e-7), &Inputs::DEFAULT).out, &reference);
    eprintln!(
        "joint {joint_loose:.2e} -> {joint_tight:.2e} rad, thrust {thrust_loose:.2e} -> {thrust_tight:.2e}"
    );
    assert!(
        joint_loose / joint_tight > 10.0,
        "{joint_loose} {joint_tight}"
    );
    assert!(
        thrust_loose / thrust_tight > 20.0,
        "{thrust_loose} {thrust_tight}"
    );
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: a reference run of 40 000 steps"
)]
fn adaptive_needs_fewer_evaluations_than_rk4_at_rk4s_thrust_error() {
    // Evaluations computed during the 400 doSteps of 10 ms, counted by the
    // model. RK4 at 1 ms: 40 per doStep (the first stage of a doStep is the
    // refresh that ended the previous one, from the memo; 39 more stages
    // and the refresh at the end), 4 000 per second. DOPRI5: exactly 6 per
    // attempted step (the first stage from the memo of the previous
    // refresh, and the refresh from the memo of the last stage, which is
    // at the end state), steps taken again to end on a switch included.
    //
    // With the data-sheet servo RK4 at 1 ms has a thrust error of 8.2e-5 of
    // the rms (1.3e-6 with the Kp 40 V/rad servo), and DOPRI5 matches it at
    // rtol 1e-4 (1.0e-4), not 1e-6 as before. Its step is capped by
    // max_step = 3 ms, the stability limit of the friction band's
    // eigenvalue (-1070 1/s; src/model/physics/params.rs), so it needs at least
    // 6 / 3 ms = 2 000 evaluations per second, 0.5 of RK4's: the third of
    // RK4's that the Kp 40 V/rad servo allowed (max_step 15 ms) is out of
    // reach. Measured at rtol 1e-4 with the step carried between advances
    // and ended on the servos' switches: 1 642 accepted and 18 rejected
    // steps in the 4 s run, 2 517 evaluations per second, 0.63 of RK4's,
    // at 1.21x RK4's thrust error. Asserted: the counts as
    // described, under 0.7 of the evaluations, within 2x of the thrust
    // error.
    let reference = reference(&Inputs::DEFAULT);
    let rk4 = run(Params::RK4_REFERENCE, &Inputs::DEFAULT);
    let dp = run(adaptive(1e-4), &Inputs::DEFAULT);
    let steps = (RUN / COMM).round() as u64;
    assert_eq!(rk4.evaluations, 40 * steps);
    let (accepted, rejected) = dp.steps;
    assert_eq!(dp.evaluations, 6 * (accepted + rejected + dp.switches));
    let (rk4_evals, dp_evals) = (rk4.evaluations as f64 / RUN, dp.evaluations as f64 / RUN);
    let (_, _, rk4_err) = errors(&rk4.out, &reference);
    let (_, _, dp_err) = errors(&dp.out, &reference);
    eprintln!(
        "evaluations per s: RK4 {rk4_evals:.0}, DOPRI5 {dp_evals:.0} ({accepted} accepted, \
         {rejected} rejected); thrust error RK4 {rk4_err:.2e}, DOPRI5 {dp_err:.2e}"
    );
    assert!(dp_evals < 0.7 * rk4_evals, "{dp_evals} vs {rk4_evals}");
    assert!(dp_err < 2.0 * rk4_err, "{dp_err} vs {rk4_err}");
}

#[test]
fn carrying_the_step_cuts_rejections_at_10_ms_communication_steps() {
    // DOPRI5 at max_step 10 ms and rtol 1e-5 at the defaults (a row of the
    // step study): afresh every advance starts at 10 ms, longer than the
    // error allows after the steps of the previous one, and is rejected.
    // Carried, the first step is the one the controller proposed at the
    // end of the last advance. Measured by this test (per simulated
    // second, with the steps ended on the servos' switches): afresh 255
    // accepted, 102 rejected, 2 166 evaluations; carried 263, 27 and 1 766.
    // The bounds: rejections below 0.35 of afresh (0.27 measured),
    // evaluations below 0.85 (0.82), accepted steps within 10 % (+3 %).
    let params = Params {
        max_step: 0.01,
        ..adaptive(1e-5)
    };
    let [acc_afresh, rej_afresh, ev_afresh] =
        cost_per_second(params, &Inputs::DEFAULT, RUN, COMM, false);
    let [acc, rej, ev] = cost_per_second(params, &Inputs::DEFAULT, RUN, COMM, true);
    println!(
        "DOPRI5 10 ms, rtol 1e-5, per simulated s: afresh {acc_afresh} ({rej_afresh} rejected), \
         {ev_afresh} evaluations; carried {acc} ({rej}), {ev}"
    );
    assert!(rej < 0.35 * rej_afresh, "{rej} vs {rej_afresh}");
    assert!(ev < 0.85 * ev_afresh, "{ev} vs {ev_afresh}");
    assert!(
        (acc / acc_afresh - 1.0).abs() < 0.1,
        "{acc} vs {acc_afresh}"
    );
}
