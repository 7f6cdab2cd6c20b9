//! Step sizes: every communication step from 1e-9 s to 10 s works; with
//! RK4 (the reference setting) a long step is subdivided on the internal
//! grid, so it equals the same interval in short steps (bitwise when the
//! short steps end on grid points, within the integrator's own
//! discretization error otherwise); with the default adaptive integrator a
//! split moves the result well within the accuracy budget; a step too long
//! to compute is discarded at once instead of hanging the importer. Through the layer's C functions, the ones fish.so's
//! exports call (the test importer `fmi_layer::testing::importer`).

#![cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]

use fish::model::fish::step_policy::MAX_INTERNAL_STEPS;
use fish::slave::FishSlave;
use fish::table::Var;
use fmi_layer::fmi_sys::fmi2::*;
use fmi_layer::testing::importer::{Inst, output_vrs};
use fmi_layer::testing::state_check::{Kind, check_call};

/// fish.fmu through the layer's test importer.
type Fmu = Inst<FishSlave>;

const OK: fmi2Status = fmi2Status_fmi2OK;
const DISCARD: fmi2Status = fmi2Status_fmi2Discard;

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn every_step_size_from_a_nanosecond_to_ten_seconds_works() {
    let sizes = [1e-9, 1e-7, 1e-5, 1e-3, 0.0123, 0.1, 1.0, 10.0];
    for h in sizes {
        let f = Fmu::new("fish");
        f.init(0.0);
        assert_eq!(f.step(0.0, h), OK, "h = {h}: {:?}", f.messages());
        assert_eq!(f.time(), h, "the instance's time is t + h");
        assert!(f.outputs().iter().all(|y| y.is_finite()), "h = {h}");
    }
    // All of them in turn on one instance, each from where the last ended.
    let f = Fmu::new("fish");
    f.init(0.0);
    let mut t = 0.0;
    for h in sizes.iter().chain(sizes.iter().rev()) {
        assert_eq!(f.step(t, *h), OK, "h = {h} at t = {t}: {:?}", f.messages());
        t += h;
        assert!(f.outputs().iter().all(|y| y.is_finite()));
    }
    assert_eq!(f.time(), t);
}

/// The fish after swimming 10 s in communication steps `h` (the master
/// computes t = k h, or sums t += h when `accumulate`), and its outputs:
/// with RK4 on the grid of `internal_step` (the reference setting,
/// `tolerance` 0, 1 ms unless given), or with `None` the FMU's default
/// integrator.
fn swim_10s(h: f64, accumulate: bool, internal_step: Option<Option<f64>>) -> Vec<f64> {
    let f = Fmu::new("fish");
    if let Some(dt) = internal_step {
        assert_eq!(f.set_real(&[Var::Tolerance.vr()], &[0.0]), OK);
        if let Some(dt) = dt {
            assert_eq!(f.set_real(&[Var::InternalStep.vr()], &[dt]), OK);
        }
    }
    f.init(0.0);
    let n = (10.0 / h).round() as usize;
    let mut t = 0.0;
    for k in 0..n {
        let t_k = if accumulate { t } else { k as f64 * h };
        let len = if k + 1 == n { 10.0 - t_k } else { h };
        assert_eq!(f.step(t_k, len), OK, "{:?}", f.messages());
        t = t_k + len;
    }
    f.outputs()
}

#[test]
fn a_ten_second_step_equals_the_same_interval_in_short_steps() {
    let rk4 = Some(None);
    let long = swim_10s(10.0, false, rk4);
    // The fish moves: the comparison is not between two resting fish.
    let at = |v: Var| {
        output_vrs::<FishSlave>()
            .iter()
            .position(|&vr| vr == v.vr())
            .expect("an output")
    };
    let speed = long[at(Var::Speed)];
    assert!(speed > 0.01, "swimming at {speed} m/s after 10 s");
    // Short steps ending on the 1 ms grid (10 ms, 1 ms), whether the
    // master computes k h or accumulates t += h: the integrator takes the
    // same internal steps (it snaps times within 1e-9 dt of a grid point to
    // it), so the result is bitwise the same (src/model/integration/integrator.rs,
    // "Grid alignment").
    for (h, acc) in [(0.01, false), (0.01, true), (0.001, true), (0.25, true)] {
        assert_eq!(
            bits(&swim_10s(h, acc, rk4)),
            bits(&long),
            "10 s in steps of {h} (accumulated: {acc})"
        );
    }
    // Steps off the grid (0.0123 s: 813 of them end between grid points)
    // each add one partial internal step; the difference to the unsplit
    // run is of the order of RK4's local error at those splits, far below
    // the global discretization error of the run itself. That error is
    // estimated by Richardson extrapolation from a run at half the
    // internal step: e ~ |y(dt) - y(dt/2)| 16/15 (RK4 is 4th order).
    let split = swim_10s(0.0123, true, rk4);
    let half = swim_10s(10.0, false, Some(Some(0.0005)));
    for (k, vr) in output_vrs::<FishSlave>().into_iter().enumerate() {
        let name = fish::table::MODEL_INFO.variables[vr as usize].name;
        let e = (long[k] - half[k]).abs() * 16.0 / 15.0;
        let d = (split[k] - long[k]).abs();
        // A floor of a few ulps for outputs that the discretization leaves
        // (nearly) untouched.
        let floor = 64.0 * f64::EPSILON * long[k].abs().max(1e-300);
        assert!(
            d <= e + floor,
            "{name}: split differs by {d:e}, discretization error {e:e}"
        );
    }
}

#[test]
fn with_the_default_integrator_a_split_moves_the_result_well_within_the_budget() {
    // DOPRI5 lands each communication step exactly and carries its step
    // across them, so how a master splits its time moves its steps and
    // the result, by the integrator's local errors (a fraction of its
    // tolerance 5e-5, relative), not bitwise as RK4 on its grid. Measured
    // here: 10 s as one step, as 1 000 steps of 10 ms, 10 000 of 1 ms and
    // 813 of 12.3 ms differ in the head's position by at most 8.6e-6 m and
    // in any angle by 1.1e-6 rad, about 1 % and 0.1 % of the accuracy
    // budget's 1 mm and 1 mrad (tests/common/budget.rs); asserted: a tenth
    // of the budget.
    let at = |v: Var| {
        output_vrs::<FishSlave>()
            .iter()
            .position(|&vr| vr == v.vr())
            .expect("an output")
    };
    let runs: Vec<Vec<f64>> = [(10.0, false), (0.01, false), (0.001, true), (0.0123, true)]
        .into_iter()
        .map(|(h, acc)| swim_10s(h, acc, None))
        .collect();
    let position = [Var::X, Var::Y, Var::Z];
    let angles = [Var::Roll, Var::Pitch, Var::Yaw, Var::Theta1, Var::Theta2];
    let (mut dp, mut da): (f64, f64) = (0.0, 0.0);
    for run in &runs[1..] {
        let d: f64 = position
            .iter()
            .map(|&v| (run[at(v)] - runs[0][at(v)]).powi(2))
            .sum::<f64>()
            .sqrt();
        dp = dp.max(d);
        for &v in &angles {
            da = da.max((run[at(v)] - runs[0][at(v)]).abs());
        }
    }
    eprintln!("splits move the position by {dp:.1e} m and the angles by {da:.1e} rad");
    assert!(dp < 1e-4, "{dp} m");
    assert!(da < 1e-4, "{da} rad");
}

#[test]
fn with_the_default_integrator_how_a_master_rounds_its_time_changes_nothing() {
    // fmpy steps by h = 10 ms from the points k h; a master that sums its
    // time, t_{k+1} = t_k + h, and passes the step that reaches it,
    // t_{k+1} - t_k (as OMSimulator does: its sixth point is
    // 0.060000000000000005), ends its steps an ulp or so away from k h.
    // Where both ends of an advance lie on the internal step grid, the
    // adaptive integrator takes the span as whole internal steps
    // (`integration::integrator::span_on_grid`), so both masters get the
    // same result to the bit, as with RK4 on its grid.
    let (h, n) = (0.01, 1000);
    let run = |summed: bool| {
        let f = Fmu::new("fish");
        f.init(0.0);
        let (mut t, mut off) = (0.0, 0);
        for k in 0..n {
            let (t_k, next) = if summed {
                (t, t + h)
            } else {
                (k as f64 * h, (k + 1) as f64 * h)
            };
            let step = if summed { next - t_k } else { h };
            off += usize::from(next != (k + 1) as f64 * h);
            assert_eq!(f.step(t_k, step), OK, "{:?}", f.messages());
            t = next;
        }
        (f.outputs(), off)
    };
    let ((summed, off), (fmpy_like, _)) = (run(true), run(false));
    assert!(
        off > n / 4,
        "only {off} of the summed points differ from k h"
    );
    assert_eq!(bits(&summed), bits(&fmpy_like));
}

/// A step of `h` from t = 0.01 s is a discard within a second, logs
/// "split it" and changes nothing; the state saved before it brings the
/// instance back (a discarded step leaves StepFailed).
fn assert_discarded_at_once(f: &Fmu, h: f64) {
    let before = f.state();
    let start = std::time::Instant::now();
    let st = f.step(0.01, h);
    let after = f.state();
    assert_eq!(st, DISCARD, "h = {h:e}");
    assert!(
        start.elapsed().as_secs_f64() < 1.0,
        "h = {h:e} took {:?}",
        start.elapsed()
    );
    assert!(f.logged("split it"), "{:?}", f.messages());
    check_call("fmi2DoStep", Kind::Step, st, &before, &after);
    assert_eq!(f.restore(&before.bytes), (OK, OK));
}

#[test]
fn a_step_too_long_to_compute_is_discarded_at_once_and_changes_nothing() {
    // Before this limit, such a step ran 1e15 internal steps and more: the
    // importer hung. Now it is refused before any work. (RK4's limit: 10^7
    // steps of internal_step.)
    let f = Fmu::new("fish");
    assert_eq!(f.set_real(&[Var::Tolerance.vr()], &[0.0]), OK);
    f.init(0.0);
    assert_eq!(f.step(0.0, 0.01), OK);
    let dt = f.real(Var::InternalStep.vr());
    // Just over the limit, absurdly long, and the largest finite step.
    for h in [
        (MAX_INTERNAL_STEPS as f64 * dt) * (1.0 + 1e-9),
        1e12,
        1e300,
        f64::MAX,
    ] {
        assert_discarded_at_once(&f, h);
    }
    assert_eq!(f.step(0.01, 0.01), OK, "the instance goes on");
}

#[test]
fn an_adaptive_step_too_long_for_its_budget_is_discarded_at_once_and_changes_nothing() {
    // With the adaptive integrator the limit is 9 999 spans of
    // min(max_step, 15 ms), 100 s at the defaults (max_step 10 ms;
    // fish::model::fish::step_policy::adaptive_step_limit): beyond it fmi2DoStep
    // is a discard before any work, naming the remedy. Before the limit, a
    // 1e5 s step ran 134 s
    // (docs/HARDENING.md, bug 4). A step within it goes on.
    let f = Fmu::new("fish");
    f.init(0.0);
    assert_eq!(f.step(0.0, 0.01), OK);
    for h in [101.0, 1e5, 1e300] {
        assert_discarded_at_once(&f, h);
    }
    assert_eq!(f.step(0.01, 1.0), OK, "{:?}", f.messages());
}

#[test]
fn far_start_times_step_without_hanging() {
    // At t = 1e15 s the ulp of t is 0.125 s, coarser than the 1 ms grid;
    // at 1e300 s, t + h == t for any short step. Both must return.
    for start in [1e15, -1e15, 1e300] {
        let f = Fmu::new("fish");
        f.init(start);
        assert_eq!(
            f.step(start, 1.0),
            OK,
            "start {start:e}: {:?}",
            f.messages()
        );
        assert!(f.outputs().iter().all(|y| y.is_finite()));
    }
}
