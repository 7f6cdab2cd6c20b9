//! The default integrator (`Params::DEFAULT`: DOPRI5 at relative tolerance
//! 5e-5, max_step 10 ms) meets the accuracy budget (tests/common/budget.rs:
//! 10 s from rest in 10 ms communication steps against RK4 at 0.1 ms;
//! 1 mm, 1 mrad, 1e-3 of each tail-beat cycle's mean speed, thrust and
//! power, 5 % of the rms thrust and side force) at the step study's five
//! operating points and at random points a user may pick. The full study,
//! with timings and every row: `cargo run --release --example step_study`
//! (docs/model/integrators.md says why the budget is what it is).

#[path = "common/budget.rs"]
mod budget;

use budget::{BUDGET, errors, operating_points, random_point, reference, swim};
use fish::model::{Inputs, Params};

/// Asserts the default's run at (ideal, inputs) within the budget.
fn assert_within_budget(label: &str, ideal: bool, inputs: &Inputs) {
    let params = Params {
        ideal_servo: ideal,
        ..Params::DEFAULT
    };
    let run = swim(params, inputs, 1);
    let e = errors(&run, &reference(params, inputs), inputs.tbf);
    eprintln!(
        "{label}: {:.2} of the budget ({} evaluations; {e:?})",
        e.worst(),
        run.evaluations
    );
    assert!(
        e.within_budget(),
        "{label}: {e:?} is outside the budget {BUDGET:?}"
    );
}

#[test]
fn the_default_meets_the_budget_at_the_five_operating_points() {
    // Measured: at most 0.64 of the budget (servo 2.8 Hz, 6 V, the cycle
    // mean thrust); the assertion is the budget itself.
    for (label, ideal, inputs) in operating_points() {
        assert_within_budget(label, ideal, &inputs);
    }
}

#[test]
fn the_default_meets_the_budget_at_random_operating_points() {
    // The study's first three random points (STEP_STUDY_POINTS in
    // examples/step_study.rs draws them from seeds 1, 2, 3, ...).
    for seed in 1..=3 {
        let (ideal, inputs) = random_point(seed);
        assert_within_budget(&format!("random point {seed} {inputs:?}"), ideal, &inputs);
    }
}
