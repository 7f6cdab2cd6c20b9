//! Stepping: a run against the closed form of the lag, fmi2DoStep's checks,
//! discarded steps, status queries, input and output derivatives.

#![cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]

mod common;

use common::*;

// ---- a whole run against the closed form ------------------------------------

#[test]
fn a_run_follows_the_closed_form_of_the_lag() {
    let i = L::new("run");
    let (u, t, y0) = (2.0, 0.25, -0.5);
    assert_eq!(i.set_real(&[TC, Y0], &[t, y0]), OK);
    assert_eq!(i.setup(0.0, Some(1.0)), OK);
    assert_eq!(i.enter(), OK);
    assert_eq!(i.set_real(&[U], &[u]), OK);
    assert_eq!(i.exit(), OK);
    assert_eq!(i.real(Y), y0);
    let h = 0.1;
    let mut time = 0.0;
    for k in 1..=10 {
        assert_eq!(i.step(time, h), OK, "{:?}", i.messages());
        time += h;
        // y(t) = u + (y0 - u) exp(-t/T); composing exact steps costs a few
        // ulps per step, so 1e-14 relative to |u - y0| = 2.5 is ample.
        let exact = u + (y0 - u) * (-(k as f64) * h / t).exp();
        assert!((i.real(Y) - exact).abs() < 1e-14 * 2.5, "step {k}");
        assert!((i.real(DY) - (u - i.real(Y)) / t).abs() < 1e-12);
        assert_eq!(i.get_integer(&[STEPS]).1, [k]);
    }
    assert_eq!(i.terminate(), OK);
    // Gets remain legal after fmi2Terminate.
    assert!(i.real(Y).is_finite());
}

// ---- stepping --------------------------------------------------------------------

#[test]
fn do_step_checks_the_communication_point_step_size_and_stop_time() {
    let i = L::new("checks");
    assert_eq!(i.setup(1.0, Some(1.3)), OK);
    assert_eq!(i.enter(), OK);
    assert_eq!(i.exit(), OK);
    let fresh = |i: &L| {
        assert_eq!(i.reset(), OK);
        assert_eq!(i.setup(1.0, Some(1.3)), OK);
        assert_eq!(i.enter(), OK);
        assert_eq!(i.exit(), OK);
    };
    for h in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        assert_eq!(i.step(1.0, h), ERROR, "h = {h}");
        assert!(i.logged("communicationStepSize must be finite and > 0"));
        fresh(&i);
    }
    assert_eq!(i.step(1.5, 0.1), ERROR);
    assert!(
        i.logged("currentCommunicationPoint 1.5 is not the instance's time 1.0"),
        "{:?}",
        i.messages()
    );
    fresh(&i);
    // One ulp off is accepted (importers that compute t0 + n h), 1e-9 is not.
    assert_eq!(i.step(f64::from_bits(1.0f64.to_bits() + 1), 0.1), OK);
    fresh(&i);
    assert_eq!(i.step(1.0 + 1e-9, 0.1), ERROR);
    fresh(&i);
    assert_eq!(i.step(1.0, 0.2), OK);
    assert_eq!(i.step(1.2, 0.2), ERROR, "past the stop time 1.3");
    assert!(i.logged("after the stop time 1.3"));
    fresh(&i);
    assert_eq!(
        i.step(1.0, 0.3),
        OK,
        "ending exactly at the stop time is fine"
    );
    // Without stopTimeDefined there is no limit.
    assert_eq!(i.reset(), OK);
    assert_eq!(i.setup(1.0, None), OK);
    assert_eq!(i.enter(), OK);
    assert_eq!(i.exit(), OK);
    assert_eq!(i.step(1.0, 100.0), OK);
}

#[test]
fn setup_experiment_validates_its_arguments() {
    let i = L::new("setup");
    // SAFETY: live instance.
    let setup = |tol_def, tol, start, stop_def, stop| unsafe {
        ffi::setup_experiment::<Lag>(i.c, tol_def, tol, start, stop_def, stop)
    };
    for (args, msg) in [
        ((1, -1.0, 0.0, 0, 0.0), "tolerance must be finite and > 0"),
        ((0, 0.0, f64::NAN, 0, 0.0), "startTime must be finite"),
        (
            (0, 0.0, 1.0, 1, 0.5),
            "stopTime must be finite and >= startTime",
        ),
    ] {
        assert_eq!(setup(args.0, args.1, args.2, args.3, args.4), ERROR);
        assert!(i.logged(msg), "{msg}");
        assert_eq!(i.reset(), OK);
    }
    assert_eq!(setup(1, 1e-6, 2.0, 1, 3.0), OK);
}

#[test]
fn a_discarded_step_keeps_the_last_good_state_and_reports_it() {
    let i = L::new("discard");
    assert_eq!(i.set_real(&[YMAX, U], &[1.0, 10.0]), OK);
    i.init(0.0);
    assert_eq!(i.step(0.0, 0.01), OK);
    let before = i.get_real(&[Y, DY, KY]).1;
    // y would approach u = 10 > y_max = 1 within a second.
    assert_eq!(i.step(0.01, 1.0), DISCARD);
    assert!(
        i.logged("discarded, the last good state at 0.01 is kept: |y| would reach"),
        "{:?}",
        i.messages()
    );
    let d = i.messages().last().cloned().unwrap();
    assert_eq!(d.status, DISCARD);
    assert_eq!(d.category.as_deref(), Some("logStatusDiscard"));
    assert_eq!(i.get_real(&[Y, DY, KY]).1, before, "outputs unchanged");
    assert_eq!(
        i.real_status(fmi2StatusKind_fmi2LastSuccessfulTime),
        (OK, 0.01)
    );
    assert_eq!(
        i.boolean_status(fmi2StatusKind_fmi2Terminated),
        (OK, fmi2False as i32)
    );
    assert_eq!(i.status(fmi2StatusKind_fmi2DoStepStatus), (OK, DISCARD));
    assert_eq!(i.step(0.01, 0.001), ERROR, "no step from StepFailed");
    assert_eq!(i.reset(), OK);
    // strict: the same step is an error.
    assert_eq!(i.set_real(&[YMAX, U], &[1.0, 10.0]), OK);
    assert_eq!(i.set_boolean(&[STRICT], &[1]), OK);
    i.init(0.0);
    assert_eq!(i.step(0.0, 1.0), ERROR);
    assert!(i.logged("step from 0.0 by 1.0 failed: |y| would reach"));
}

#[test]
fn status_queries() {
    let i = L::new("status");
    i.init(2.0);
    assert_eq!(i.step(2.0, 0.5), OK);
    assert_eq!(
        i.real_status(fmi2StatusKind_fmi2LastSuccessfulTime),
        (OK, 2.5)
    );
    assert_eq!(i.status(fmi2StatusKind_fmi2DoStepStatus), (OK, OK));
    assert_eq!(i.boolean_status(fmi2StatusKind_fmi2Terminated), (OK, 0));
    let (s, text) = i.string_status(fmi2StatusKind_fmi2PendingStatus);
    assert_eq!(s, OK);
    assert!(text.unwrap().contains("no asynchronous step is pending"));
    // Kinds not defined for a type: fmi2Discard (FMI 2.0 section 4.2.3), the
    // state stays StepComplete.
    assert_eq!(i.integer_status(fmi2StatusKind_fmi2DoStepStatus).0, DISCARD);
    assert_eq!(i.real_status(fmi2StatusKind_fmi2Terminated).0, DISCARD);
    assert_eq!(i.boolean_status(fmi2StatusKind_fmi2DoStepStatus).0, DISCARD);
    assert_eq!(i.status(fmi2StatusKind_fmi2Terminated).0, DISCARD);
    assert_eq!(i.string_status(fmi2StatusKind_fmi2DoStepStatus).0, DISCARD);
    assert_eq!(i.step(2.5, 0.5), OK, "still StepComplete");
    // SAFETY: a NULL out pointer must be refused.
    assert_eq!(
        unsafe {
            ffi::get_real_status::<Lag>(i.c, fmi2StatusKind_fmi2LastSuccessfulTime, ptr::null_mut())
        },
        ERROR
    );
}

#[test]
fn input_derivatives_extrapolate_for_one_step() {
    let (t, u0, a, h) = (0.5, 1.0, 2.0, 0.2);
    let i = L::new("ramp");
    assert_eq!(i.set_real(&[TC, U], &[t, u0]), OK);
    i.init(0.0);
    assert_eq!(i.input_derivatives(&[U], &[1], &[a]), OK);
    assert_eq!(i.step(0.0, h), OK);
    let y1 = lag_exact(0.0, u0, a, t, h);
    // Same formula, same operations: equal to rounding (1e-15).
    assert!((i.real(Y) - y1).abs() < 1e-15, "{} vs {y1}", i.real(Y));
    // The derivative is spent: the next step holds u constant.
    assert_eq!(i.step(h, h), OK);
    let y2 = lag_exact(y1, u0, 0.0, t, h);
    assert!((i.real(Y) - y2).abs() < 1e-15);
    // Order 2, a non-input, a non-finite slope: errors with a reason.
    assert_eq!(i.input_derivatives(&[U], &[2], &[1.0]), ERROR);
    assert!(i.logged("derivative of order 2 given for \"u\": only order 1 is supported"));
    assert_eq!(i.reset(), OK);
    assert_eq!(i.input_derivatives(&[TC], &[1], &[1.0]), ERROR);
    assert!(i.logged("\"time_constant\" (value reference 1) is not an input"));
    assert_eq!(i.reset(), OK);
    assert_eq!(i.input_derivatives(&[U], &[1], &[f64::NAN]), ERROR);
}

#[test]
fn output_derivatives_are_not_provided_and_say_why() {
    let i = L::new("derivs");
    i.init(0.0);
    let mut v = [0.0];
    // SAFETY: valid arrays of one element.
    let s = unsafe {
        ffi::get_real_output_derivatives::<Lag>(i.c, [Y].as_ptr(), 1, [1].as_ptr(), v.as_mut_ptr())
    };
    assert_eq!(s, ERROR);
    assert!(i.logged("maxOutputDerivativeOrder is 0"));
}

#[test]
fn a_model_without_directional_derivatives_says_so() {
    let i = Inst::<CsOnlyLag>::new("no-dd");
    i.init(0.0);
    let (s, v) = i.directional_derivative(&[DY], &[U], &[1.0]);
    assert_eq!(s, ERROR);
    assert!(v[0].is_nan(), "nothing written");
    assert!(i.logged("providesDirectionalDerivative is false"));
}

#[test]
fn co_simulation_directional_derivatives_are_the_lags_feedthrough() {
    // The lag's analytic partials (testing::lag): d(dy)/du = 1/T, and y
    // and ky do not depend on u (exact: they are what the model computes,
    // 1/T rounded once).
    let i = L::new("dd-cs");
    assert_eq!(i.set_real(&[TC], &[0.25]), OK);
    assert_eq!(i.set_real(&[GAIN], &[3.0]), OK);
    i.init(0.0);
    assert_eq!(i.step(0.0, 0.1), OK);
    let (s, v) = i.directional_derivative(&[Y, DY, KY], &[U], &[2.0]);
    assert_eq!(s, OK);
    assert_eq!(v, [0.0, 2.0 / 0.25, 0.0]);
    // A known listed twice contributes both seeds.
    let (s, v) = i.directional_derivative(&[DY], &[U, U], &[1.0, 0.5]);
    assert_eq!((s, v), (OK, vec![1.5 / 0.25]));
    // No unknowns, no knowns: fmi2OK and nothing to do.
    assert_eq!(i.directional_derivative(&[], &[], &[]).0, OK);
    // After fmi2Terminate still (the table allows it).
    assert_eq!(i.terminate(), OK);
    assert_eq!(i.directional_derivative(&[DY], &[U], &[1.0]).0, OK);
}

#[test]
fn co_simulation_directional_derivatives_refuse_what_the_standard_does_not_allow() {
    let i = L::new("dd-cs-refuse");
    i.init(0.0);
    // The state y is no known in Co-Simulation.
    let (s, v) = i.directional_derivative(&[DY], &[Y], &[1.0]);
    assert_eq!(s, ERROR);
    assert!(v[0].is_nan());
    assert!(i.logged("cannot be a known: only Real inputs"));
    assert_eq!(i.reset(), OK);
    i.init(0.0);
    // A parameter is neither a known nor an unknown here.
    assert_eq!(i.directional_derivative(&[DY], &[TC], &[1.0]).0, ERROR);
    assert!(i.logged("\"time_constant\" (value reference 1) cannot be a known"));
    assert_eq!(i.reset(), OK);
    i.init(0.0);
    assert_eq!(i.directional_derivative(&[TC], &[U], &[1.0]).0, ERROR);
    assert!(i.logged("cannot be an unknown"));
    assert_eq!(i.reset(), OK);
    i.init(0.0);
    // An Integer output is no Real unknown; an unknown value reference.
    assert_eq!(i.directional_derivative(&[STEPS], &[U], &[1.0]).0, ERROR);
    assert!(i.logged("not Real"));
    assert_eq!(i.reset(), OK);
    i.init(0.0);
    assert_eq!(i.directional_derivative(&[9999], &[U], &[1.0]).0, ERROR);
    assert!(i.logged("unknown value reference 9999"));
    assert_eq!(i.reset(), OK);
    i.init(0.0);
    // A seed that is not finite.
    assert_eq!(i.directional_derivative(&[DY], &[U], &[f64::NAN]).0, ERROR);
    assert!(i.logged("dvKnown[0] = NaN rejected"));
    assert_eq!(i.reset(), OK);
    // Not in Initialization mode, with a reason.
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter(), OK);
    assert_eq!(i.directional_derivative(&[DY], &[U], &[1.0]).0, ERROR);
    assert!(i.logged("not provided in Initialization mode"));
    assert_eq!(i.reset(), OK);
    i.init(0.0);
    // NULL arrays with non-zero counts.
    let mut out = [0.0];
    // SAFETY: the one non-NULL array has the one element passed.
    let s = unsafe {
        ffi::get_directional_derivative::<Lag>(
            i.c,
            [DY].as_ptr(),
            1,
            ptr::null(),
            1,
            [1.0].as_ptr(),
            out.as_mut_ptr(),
        )
    };
    assert_eq!(s, ERROR);
    assert!(i.logged("vKnown_ref is NULL"));
}
