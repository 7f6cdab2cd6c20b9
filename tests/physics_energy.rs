//! Energy balance of the free-swimming fish.
//!
//! The model's mechanical energy is E = (1/2) u^T M(theta) u + PE, with
//! u = [nu; dtheta], M the full mass matrix (rigid bodies, added mass of head
//! and links, reflected rotor inertia) and PE = W BG (1 - cos phi cos theta)
//! the head's restoring potential (W = B, CG a distance BG below the CB; the
//! links are neutrally buoyant about their own centres). Kirchhoff's added
//! mass and the skew-symmetric C(nu) do no work, so
//!
//! dE/dt = P_shaft - P_drag - P_shed
//!
//! exactly (the model's energy consistency), and over whole cycles of the
//! periodic steady state, where E is periodic,
//! mean P_shaft = mean P_drag + mean P_shed.
//!
//! The servo's own balance: electrical = copper + gear + friction + shaft.
//!
//! The steady-state tests swim 30 to 40 s first, and the saturating-servo
//! identity takes 140 000 steps of 0.05 ms; they are skipped in debug builds,
//! where the other tests run shortened windows:
//! `cargo test --release --test physics_energy` runs everything.

mod common;

use common::{DEBUG, PER_CYCLE, fish};
use fish::model::{Fish, Inputs, Params};
use fish::table::Setup;

/// Integrates P_shaft - P_drag - P_shed over `duration` by the composite
/// Simpson rule on steps of `dt` (an even number of them) and compares it
/// with the change of E. Returns (dE, work, |P_shaft| integral).
fn energy_change_and_work(
    f: &mut Fish,
    inputs: &Inputs,
    duration: f64,
    dt: f64,
) -> (f64, f64, f64) {
    let steps = (duration / dt).round() as usize;
    assert!(steps % 2 == 0);
    let net = |f: &Fish| {
        let o = f.outputs();
        o.shaft_power - o.drag_power - o.shed_power
    };
    let e0 = common::mechanical_energy(f, inputs);
    let mut work = net(f);
    let mut shaft_abs = f.outputs().shaft_power.abs();
    for k in 1..=steps {
        f.advance(inputs, dt).expect("finite");
        let weight = common::simpson_weight(k, steps);
        work += weight * net(f);
        shaft_abs += weight * f.outputs().shaft_power.abs();
    }
    work *= dt / 3.0;
    shaft_abs *= dt / 3.0;
    let e1 = common::mechanical_energy(f, inputs);
    (e1 - e0, work, shaft_abs)
}

/// Checks dE = work over 2 s windows from rest and after 3 s of swimming.
/// With `on_reference` the fish starts at rest with its tail on the
/// reference (`Fish::place_tail_on_reference`), otherwise with the joints
/// at zero.
fn check_energy_rate(mut f: Fish, tbf: f64, sample_dt: f64, tol: f64, on_reference: bool) {
    let inputs = Inputs {
        tbf,
        ..Inputs::DEFAULT
    };
    let params = *f.params();
    if on_reference {
        f.place_tail_on_reference(&inputs).expect("valid");
    }
    // Debug builds check the first window only.
    let starts: &[f64] = if DEBUG { &[0.0] } else { &[0.0, 3.0] };
    for &start in starts {
        if start > f.time() {
            f.advance(&inputs, start - f.time()).expect("finite");
        }
        let (de, work, shaft_abs) = energy_change_and_work(&mut f, &inputs, 2.0, sample_dt);
        let rel = (de - work).abs() / shaft_abs;
        eprintln!(
            "ideal_servo {}, tbf {tbf} Hz, step {:e} s, t = {start}..{} s: dE {de:.9e} J, \
             work {work:.9e} J, int |P_shaft| {shaft_abs:.6e} J, residual/int|P_shaft| {rel:.2e}, \
             residual/|dE| {:.2e}",
            params.ideal_servo,
            params.internal_step,
            start + 2.0,
            (de - work).abs() / de.abs()
        );
        assert!(de.abs() > 1e-4, "the window should change the energy");
        assert!(rel < tol, "dE {de} J vs work {work} J: {rel:e}");
    }
}

#[test]
fn energy_rate_equals_shaft_minus_drag_minus_shed_power() {
    // 2 s windows: from rest (E grows from 0) and after 3 s of swimming, for
    // the servo model and for ideal servos at 1 Hz. The residual is the
    // integrator's and the quadrature's error (RK4, Simpson on the same
    // samples: both O(dt^4) on a smooth run), so 1e-6 of the shaft work
    // integral |P_shaft| dt is a bound with margin.
    //
    // The servo model starts with its tail on the reference: from joints at
    // zero the Kp = 200 V/rad loop saturates (error above V / Kp = 0.03 rad)
    // for the first 0.115 s, and V_a = sat(...) is only continuous (the
    // saturating case is the next test). Even on the reference the start is
    // a fast transient: the loop's eigenvalues are -51 +- 88i 1/s and the
    // friction band's -1070 1/s (BENCHMARKS.md, "What limits the step"), so Simpson on
    // 1 ms samples is not in its asymptotic range there (lambda dt = 1.07):
    // residuals 7.1e-6 at 1 ms steps and samples, 6.7e-6 at 0.5 ms steps
    // with 1 ms samples (the quadrature, not the integrator), 1.8e-7 at
    // 0.5 ms and 2.2e-9 at 0.25 ms (3 to 5 s: 1.5e-7, 8.6e-9, 5.2e-10, as
    // dt^4). The servo model is therefore checked at 0.25 ms steps and
    // samples; ideal servos keep 1 ms.
    for (ideal_servo, dt) in [(false, 2.5e-4), (true, 1e-3)] {
        let params = Params {
            ideal_servo,
            internal_step: dt,
            ..Params::DEFAULT
        };
        check_energy_rate(fish(params), 1.0, dt, 1e-6, !ideal_servo);
    }
}

#[test]
fn energy_rate_identity_holds_for_tails_of_one_three_and_four_links() {
    // The same identity and bound as for two links, for the tails of the
    // archives fish1links, fish3links and fish4links (their default links,
    // `Setup::DEFAULT`, as the FMU builds them): Kane's equations and the
    // powers are written for any n, so the balance must close alike. The
    // servo model at 0.25 ms steps and samples on the reference, ideal
    // servos at 1 ms (see the two-link test for why).
    fn check<const N: usize>() {
        let links = Setup::<N>::DEFAULT.links();
        for (ideal_servo, dt) in [(false, 2.5e-4), (true, 1e-3)] {
            let params = Params {
                ideal_servo,
                internal_step: dt,
                ..Params::DEFAULT
            };
            let f = Fish::with_links(params, &links).expect("valid tail");
            assert_eq!(f.links(), N);
            check_energy_rate(f, 1.0, dt, 1e-6, !ideal_servo);
        }
    }
    check::<1>();
    check::<3>();
    check::<4>();
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "140 000 steps of 0.05 ms: run with --release"
)]
fn energy_rate_identity_holds_with_a_saturating_servo() {
    // At 2 Hz the servo loop saturates most of the time and V_a = sat(...)
    // is only continuous: each switch in and out of saturation costs RK4 and
    // Simpson their order. With Kp = 40 V/rad (the former default) a 0.1 ms step
    // and 0.1 ms samples closed the identity to 1e-6 (3.4e-7 and 6.3e-8);
    // with Kp = 10 V/rad (no saturation) it was 3.6e-8 at 1 ms: numerical,
    // not a missing power. With Kp = 200 V/rad the linear band |e| < V / Kp
    // is 0.03 rad, 5x narrower than at 40 V/rad, so each switch is crossed
    // 5x faster and needs a finer step: measured 1.04e-6 (from rest) and
    // 2.2e-7 (3-5 s) at 0.1 ms, 2.3e-7 and 1.35e-7 at 0.05 ms. Resolving the
    // switches with a 0.05 ms step and samples closes it to 1e-6.
    let params = Params {
        internal_step: 5e-5,
        ..Params::DEFAULT
    };
    check_energy_rate(fish(params), 2.0, 5e-5, 1e-6, false);
}

/// Mean powers over `cycles` whole cycles after `settle` seconds:
/// (shaft, drag, shed, electrical), sampled `per_cycle` times per cycle.
fn steady_powers(
    params: Params,
    inputs: &Inputs,
    settle: f64,
    cycles: usize,
    per_cycle: usize,
) -> [f64; 4] {
    let mut f = fish(params);
    f.advance(inputs, settle).expect("finite");
    let dt = 1.0 / inputs.tbf / per_cycle as f64;
    let mut acc = [0.0; 4];
    let steps = cycles * per_cycle;
    for _ in 0..steps {
        f.advance(inputs, dt).expect("finite");
        let o = f.outputs();
        acc[0] += o.shaft_power;
        acc[1] += o.drag_power;
        acc[2] += o.shed_power;
        acc[3] += o.electrical_power;
    }
    acc.map(|a| a / steps as f64)
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "40 s of swimming per case: run with --release"
)]
fn steady_cycle_shaft_power_equals_drag_plus_shed_power() {
    // Within 2% over steady cycles. E is periodic there, so the
    // means balance up to the residual transient of E over the window.
    //
    // The mean shaft power is a small residue of a large oscillation: the
    // servos pump energy into and out of the tail and the rotor inertia
    // every half cycle (|P_shaft| up to 4.3 W at 2 Hz against a mean of
    // 0.021 W), and the saturating servo makes P_shaft only continuous, so
    // the rectangle rule on whole cycles converges as 1/N^2 only. Measured
    // at 2 Hz: 200 samples per cycle leave a 1.1% quadrature error, 2000
    // leave 2e-4. Hence 2000 samples per cycle.
    let mut failures = Vec::new();
    for (ideal_servo, tbf) in [(false, 1.0), (false, 2.0), (true, 1.0), (true, 2.0)] {
        let params = Params {
            ideal_servo,
            ..Params::DEFAULT
        };
        let inputs = Inputs {
            tbf,
            ..Inputs::DEFAULT
        };
        let [shaft, drag, shed, electrical] = steady_powers(params, &inputs, 40.0, 5, 2000);
        let rel = (shaft - drag - shed).abs() / shaft;
        eprintln!(
            "ideal_servo {ideal_servo}, tbf {tbf} Hz: shaft {shaft:.6e} W, drag {drag:.6e} W, \
             shed {shed:.6e} W, electrical {electrical:.6e} W, |shaft - drag - shed|/shaft {rel:.2e}"
        );
        assert!(shaft > 0.0 && drag > 0.0 && shed > 0.0);
        if !ideal_servo {
            // The servo converts electrical power into shaft power with
            // losses: electrical > shaft.
            assert!(electrical > shaft);
        }
        if rel >= 0.02 {
            failures.push((ideal_servo, tbf, rel));
        }
    }
    assert!(
        failures.is_empty(),
        "balance off by more than 2%: {failures:?}"
    );
}

#[test]
fn servo_power_balance_closes_at_every_joint() {
    // electrical = copper + gear + friction + shaft is an identity of the
    // servo model (model::servo doc), so it closes to rounding: 1e-9 of the
    // largest term. The operating point is also recomputed here from the
    // joint's state (V_a = sat(Kp e - Kd dtheta, +-V), i = (V_a - K_e
    // dtheta)/R, tau = K_t i - tau_c tanh(dtheta/omega_s)), which checks
    // that the fish drives its servos with the state it integrates.
    let params = Params::DEFAULT;
    let inputs = Inputs {
        tbf: 1.5,
        ..Inputs::DEFAULT
    };
    let s = params.servo;
    let mut f = fish(params);
    let mut worst_balance: f64 = 0.0;
    let mut worst_model: f64 = 0.0;
    let mut saturated = 0usize;
    let mut samples = 0usize;
    let mut total_electrical = 0.0;
    // 4 s (1 s in debug).
    let samples_n = if DEBUG { 100 } else { 400 };
    for _ in 0..samples_n {
        f.advance(&inputs, 0.01).expect("finite");
        let o = f.outputs();
        let mut sum_electrical = 0.0;
        let mut sum_shaft = 0.0;
        for j in &o.joints {
            let st = j.servo;
            let terms = [
                st.electrical_power,
                st.copper_loss,
                st.gear_loss,
                st.friction_loss,
                st.shaft_power,
            ];
            let scale = terms.iter().fold(1e-300_f64, |m, t| m.max(t.abs()));
            let residual = st.electrical_power
                - st.copper_loss
                - st.gear_loss
                - st.friction_loss
                - st.shaft_power;
            worst_balance = worst_balance.max(residual.abs() / scale);

            let va = (s.kp * (j.theta_ref - j.theta) - s.kd * j.dtheta)
                .clamp(-inputs.servo_voltage, inputs.servo_voltage);
            let i = (va - s.back_emf_constant * j.dtheta) / s.resistance;
            let tau = s.torque_constant * i
                - s.friction_torque * (j.dtheta / s.friction_smoothing_rate).tanh();
            worst_model = worst_model
                .max((st.voltage - va).abs() / inputs.servo_voltage)
                .max((st.current - i).abs() / 2.1)
                .max((st.torque - tau).abs() / 1.108)
                .max((st.electrical_power - va * i).abs() / 12.6);
            if st.voltage.abs() >= inputs.servo_voltage {
                saturated += 1;
            }
            samples += 1;
            sum_electrical += st.electrical_power;
            sum_shaft += st.shaft_power;
        }
        assert!(
            (o.electrical_power - sum_electrical).abs() <= 1e-12 * (1.0 + sum_electrical.abs())
        );
        assert!((o.shaft_power - sum_shaft).abs() <= 1e-12 * (1.0 + sum_shaft.abs()));
        total_electrical += o.electrical_power;
    }
    eprintln!(
        "servo balance: worst residual/largest term {worst_balance:.2e}; worst deviation from \
         the recomputed operating point {worst_model:.2e} (of stall values); saturated \
         {saturated}/{samples} samples; mean electrical power {:.4} W",
        total_electrical / samples_n as f64
    );
    // The run must exercise both the linear and the saturated loop.
    assert!(saturated > 0 && saturated < samples);
    assert!(worst_balance < 1e-9, "balance residual {worst_balance:e}");
    // Recomputed from the same formulas: rounding only (stall values of the
    // data sheet as scales: 6 V, 2.1 A, 1.108 N m, 12.6 W).
    assert!(
        worst_model < 1e-12,
        "operating point off by {worst_model:e}"
    );
}

#[test]
#[cfg_attr(debug_assertions, ignore = "30 s of swimming: run with --release")]
fn steady_electrical_power_covers_the_servo_losses_and_shaft_power() {
    // Cycle means of the servo terms at the default operating point: the
    // balance holds for the means too, and every loss is non-negative
    // (copper i^2 R >= 0; friction tanh(x) x >= 0; gear (K_e - K_t) i dtheta
    // may be negative when the shaft drives the motor, but not on average).
    let params = Params::DEFAULT;
    let inputs = Inputs::DEFAULT;
    let mut f = fish(params);
    f.advance(&inputs, 30.0).expect("finite");
    let dt = 1.0 / inputs.tbf / PER_CYCLE as f64;
    let mut terms = vec![[0.0; 5]; f.links()];
    let steps = 5 * PER_CYCLE;
    for _ in 0..steps {
        f.advance(&inputs, dt).expect("finite");
        for (acc, j) in terms.iter_mut().zip(&f.outputs().joints) {
            let s = j.servo;
            for (a, v) in acc.iter_mut().zip([
                s.electrical_power,
                s.copper_loss,
                s.gear_loss,
                s.friction_loss,
                s.shaft_power,
            ]) {
                *a += v / steps as f64;
            }
        }
    }
    for (i, [el, cu, gear, fr, shaft]) in terms.iter().copied().enumerate() {
        eprintln!(
            "joint {}: electrical {el:.5} W = copper {cu:.5} + gear {gear:.5} + friction {fr:.5} + shaft {shaft:.5}",
            i + 1
        );
        assert!(cu > 0.0 && fr > 0.0 && gear > 0.0);
        assert!((el - cu - gear - fr - shaft).abs() <= 1e-9 * el.abs());
    }
}
