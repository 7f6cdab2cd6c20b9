//! Time integration of the whole fish: splitting an advance, and the
//! convergence of the fish's own state with the internal step.
//!
//! The integrator alone (RK4 on problems with known solutions) is tested in
//! `model::integrator` and docs/convergence.md; here the system is the fish.
//!
//! `cargo test --release --test physics_integration -- --nocapture` prints
//! the convergence tables. Debug builds skip the convergence studies (each
//! needs a reference run of 10 000 steps of 0.1 ms) and check the splits
//! with the servo model only.

mod common;

use common::{DEBUG, fish, phase_index};
use fish::model::{Fish, Inputs, Params};

/// Advances a fresh fish by the pieces of `splits` (seconds) from t = 0 and
/// returns its final state.
fn split_run(params: Params, inputs: &Inputs, splits: &[f64]) -> (Vec<f64>, f64) {
    let mut f = fish(params);
    f.place_tail_on_reference(inputs).expect("valid");
    for &h in splits {
        f.advance(inputs, h).expect("finite");
    }
    (f.state().to_vec(), f.time())
}

/// Infinity norm of the state without the phase (which grows as 2 pi f t
/// and would dominate any scale).
fn scale(y: &[f64], n: usize) -> f64 {
    y[..phase_index(n)].iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// The grid times k dt of the default internal step (1 ms), as f64.
fn grid(k: usize) -> f64 {
    k as f64 * Params::RK4_REFERENCE.internal_step
}

/// Splits of [0, 1 s] into `pieces` equal parts whose ends are the grid
/// times themselves: h_c = grid(k_{c+1}) - grid(k_c), so that t + h lands
/// exactly on grid(k_{c+1}) (Sterbenz: the difference is exact).
fn grid_splits(pieces: usize) -> Vec<f64> {
    let per = 1000 / pieces;
    (0..pieces)
        .map(|c| grid(per * (c + 1)) - grid(per * c))
        .collect()
}

#[test]
fn splits_on_the_grid_give_bitwise_the_same_state() {
    // Whole internal steps (1 ms) in every piece: the same sequence of RK4
    // steps, hence bitwise the same state (integrator contract).
    let modes: &[bool] = if DEBUG { &[false] } else { &[false, true] };
    for &ideal_servo in modes {
        let params = Params {
            ideal_servo,
            ..Params::RK4_REFERENCE
        };
        let inputs = Inputs::DEFAULT;
        let (one, t1) = split_run(params, &inputs, &[1.0]);
        assert_eq!(t1, 1.0);
        for splits in [
            grid_splits(10),
            grid_splits(1000),
            vec![0.5, 0.5],
            vec![0.25, 0.5, 0.125, 0.125],
        ] {
            let (y, t) = split_run(params, &inputs, &splits);
            assert_eq!(t, 1.0, "{} pieces", splits.len());
            assert_eq!(
                one,
                y,
                "ideal_servo {ideal_servo}: 1 x 1 s vs {} pieces",
                splits.len()
            );
        }
        eprintln!(
            "ideal_servo {ideal_servo}: grid-time splits bitwise equal; |y| scale {:.3}",
            scale(&one, 2)
        );
    }
}

#[test]
fn accumulated_master_steps_give_bitwise_the_same_state() {
    // Brief: 1 x 1 s, 10 x 0.1 s and 1000 x 1 ms give bitwise the same
    // state at a 1 ms grid. A master that accumulates t += 0.1 reaches
    // 0.30000000000000004, 0.7999999999999999, ...: within rounding of the
    // grid, but the integrator then takes steps of length t_end - t_last
    // and grid(k) - t, which differ from dt by an ulp, and the state
    // differs by rounding.
    let params = Params::RK4_REFERENCE;
    let inputs = Inputs::DEFAULT;
    let (one, _) = split_run(params, &inputs, &[1.0]);
    let (ten, _) = split_run(params, &inputs, &[0.1; 10]);
    let (thousand, _) = split_run(params, &inputs, &[0.001; 1000]);
    assert_eq!(one, ten, "1 x 1 s vs 10 x 0.1 s");
    assert_eq!(one, thousand, "1 x 1 s vs 1000 x 1 ms");
}

#[test]
fn splits_off_the_grid_agree_within_1e_9() {
    // A partial step replaces part of one RK4 step by two shorter ones: a
    // local error of order C dt^5 per split (dt = 1 ms: ~1e-15 times the
    // state's fifth derivative), far below 1e-9 of the state's scale.
    // Master-accumulated times (10 x 0.1 s, 1000 x 1 ms) fall within
    // rounding of the grid: their steps differ from dt by ulps, so they
    // agree to rounding accumulated over 1000 steps (1e-12 relative).
    let modes: &[bool] = if DEBUG { &[false] } else { &[false, true] };
    for &ideal_servo in modes {
        let params = Params {
            ideal_servo,
            ..Params::RK4_REFERENCE
        };
        let inputs = Inputs::DEFAULT;
        let (one, _) = split_run(params, &inputs, &[1.0]);
        let s = scale(&one, 2);
        for (splits, tol) in [
            (vec![0.1; 10], 1e-12),
            (vec![0.001; 1000], 1e-12),
            (vec![0.3337, 0.1234, 0.2222, 0.3207], 1e-9),
            (vec![0.0005, 0.4995, 0.5], 1e-9),
            (vec![1.0 / 3.0; 3], 1e-9),
            (
                vec![0.1234; 8]
                    .into_iter()
                    .chain([1.0 - 8.0 * 0.1234])
                    .collect(),
                1e-9,
            ),
        ] {
            let (y, t) = split_run(params, &inputs, &splits);
            assert!((t - 1.0).abs() < 1e-12, "t = {t}");
            let err = common::max_diff(&one, &y, y.len()) / s;
            let shown: Vec<f64> = splits.iter().copied().take(4).collect();
            eprintln!(
                "ideal_servo {ideal_servo}, {} splits {shown:?}...: max |dy| / |y| = {err:.2e}",
                splits.len()
            );
            assert!(
                err < tol,
                "{} splits: relative difference {err:e}",
                splits.len()
            );
        }
    }
}

/// State after 1 s from the tail on its reference with this internal step.
fn state_after_one_second(params: Params, inputs: &Inputs, step: f64) -> Vec<f64> {
    let params = Params {
        internal_step: step,
        ..params
    };
    split_run(params, inputs, &[1.0]).0
}

/// The convergence table: (step, relative error vs the 1e-4 s reference,
/// observed order vs the previous row).
fn convergence_table(params: Params, inputs: &Inputs, steps: &[f64]) -> Vec<(f64, f64, f64)> {
    let reference = state_after_one_second(params, inputs, 1e-4);
    let n = 2;
    let s = scale(&reference, n);
    let mut rows: Vec<(f64, f64, f64)> = Vec::new();
    for &dt in steps {
        let y = state_after_one_second(params, inputs, dt);
        let err = common::max_diff(&reference, &y, phase_index(n)) / s;
        let order = rows
            .last()
            .map_or(f64::NAN, |&(dt0, e0, _)| (e0 / err).ln() / (dt0 / dt).ln());
        rows.push((dt, err, order));
    }
    rows
}

fn print_table(title: &str, rows: &[(f64, f64, f64)]) {
    eprintln!("\n{title}\n| internal_step [s] | relative error of y(1 s) | observed order |");
    eprintln!("| ---: | ---: | ---: |");
    for (dt, err, order) in rows {
        let o = if order.is_nan() {
            String::new()
        } else {
            format!("{order:.2}")
        };
        eprintln!("| {dt:e} | {err:.3e} | {o} |");
    }
}

/// Average observed order over the whole table, log(e_first / e_last) /
/// log(dt_first / dt_last).
fn mean_order(rows: &[(f64, f64, f64)]) -> f64 {
    let (first, last) = (rows[0], rows[rows.len() - 1]);
    (first.1 / last.1).ln() / (first.0 / last.0).ln()
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "reference run of 10 000 steps: use --release"
)]
fn ideal_servo_fish_converges_at_fourth_order_with_a_smooth_right_hand_side() {
    // Prescribed kinematics without the cross-flow drag, whose |w| w is the
    // only non-smooth term left: the right-hand side is smooth and RK4 must
    // show its order 4 (within 0.5).
    let params = Params {
        ideal_servo: true,
        tail_drag_coefficient: 0.0,
        head_cross_flow_coefficient: 0.0,
        ..Params::RK4_REFERENCE
    };
    let inputs = Inputs::DEFAULT;
    let rows = convergence_table(params, &inputs, &[8e-3, 4e-3, 2e-3, 1e-3]);
    print_table("ideal_servo, cross-flow drag off (smooth), 1 Hz", &rows);
    for &(dt, err, order) in &rows[1..] {
        assert!(
            (order - 4.0).abs() < 0.5,
            "internal_step {dt}: error {err:e}, observed order {order}"
        );
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "reference run of 10 000 steps: use --release"
)]
fn ideal_servo_fish_with_drag_converges_at_third_to_fourth_order() {
    // With the defaults the cross-flow drag |w| w of the head and the tail
    // strips is only C1: its second derivative jumps where a section's
    // normal velocity changes sign (a few dozen times per second). The steps
    // containing a jump make local errors O(dt^3) instead of O(dt^5), so the
    // global error tends to O(dt^3): an average order between 2.5 and 4.5
    // over the table, and tiny errors at the default 1 ms step (1e-9).
    let params = Params {
        ideal_servo: true,
        ..Params::RK4_REFERENCE
    };
    let inputs = Inputs::DEFAULT;
    let rows = convergence_table(params, &inputs, &[8e-3, 4e-3, 2e-3, 1e-3]);
    print_table("ideal_servo, defaults, 1 Hz", &rows);
    let order = mean_order(&rows);
    eprintln!("average order 8 ms -> 1 ms: {order:.2}");
    assert!((2.5..4.5).contains(&order), "average order {order}");
    for w in rows.windows(2) {
        assert!(w[1].1 < w[0].1, "error does not fall: {rows:?}");
    }
    let (_, err_1ms, _) = rows[rows.len() - 1];
    assert!(err_1ms < 1e-9, "1 ms relative error {err_1ms:e}");
}

/// Fraction of the joints' samples (every 10 ms over 1 s) whose servo loop
/// is saturated, |V_a| = V_supply.
fn saturated_fraction(params: Params, inputs: &Inputs) -> f64 {
    let mut f = fish(params);
    f.place_tail_on_reference(inputs).expect("valid");
    let out = common::sample(&mut f, inputs, 1.0, 0.01);
    let sat = out
        .iter()
        .flat_map(|o| o.joints.iter())
        .filter(|j| j.servo.voltage.abs() >= inputs.servo_voltage)
        .count();
    sat as f64 / (out.len() * f.links()) as f64
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "reference run of 10 000 steps: use --release"
)]
fn servo_fish_at_1_hz_converges_at_fourth_order() {
    // At the default 1 Hz the servo loop stays linear over the first second
    // (checked), and the smoothed friction tanh(dtheta / omega_s) is
    // smooth: the right-hand side is smooth apart from the drag's |w| w.
    // The table starts at 2 ms, inside RK4's stability interval: where a
    // joint rate crosses zero the friction slope tau_c / omega_s = 3.5 N m s
    // gives the joint dynamics a real eigenvalue of -1070 1/s with the
    // data-sheet servo (J_r 0.003 kg m2; -185 1/s with 0.02), so RK4 is stable
    // for h < 2.785 / 1070 = 2.6 ms (BENCHMARKS.md, "What limits the step"). At 4 ms
    // (lambda h = -4.3, |R| = 6.8) the error is the bounded chatter of that
    // mode (9.6e-6 against 3.3e-7 at 2 ms; "order" 4.84), not RK4's
    // truncation. Measured: 3.3e-7, 1.8e-8, 1.0e-9 at 2, 1, 0.5 ms, orders
    // 4.21 and 4.11; asserted 4 within 0.5.
    let params = Params::RK4_REFERENCE;
    let inputs = Inputs::DEFAULT;
    let sat = saturated_fraction(params, &inputs);
    eprintln!("1 Hz: saturated fraction {sat}");
    assert_eq!(sat, 0.0);
    let rows = convergence_table(params, &inputs, &[2e-3, 1e-3, 5e-4]);
    print_table("servo model (6 V), defaults, 1 Hz", &rows);
    for &(dt, err, order) in &rows[1..] {
        assert!(
            (order - 4.0).abs() < 0.5,
            "internal_step {dt}: error {err:e}, observed order {order}"
        );
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "reference run of 10 000 steps: use --release"
)]
fn saturated_servo_fish_at_the_default_step_is_accurate_to_1e_4() {
    // At 2.8 Hz the loop saturates much of the time (39% of the first
    // second's samples, 83% in the steady state): V_a = sat(...) is only
    // continuous, the stiff loop switches in and out of saturation several
    // times per cycle, and no clean order can be expected (measured: errors
    // 4.8e-5, 4.8e-5, 4.8e-6, 1.3e-6 at 4, 2, 1, 0.5 ms). Asserted: the
    // accuracy the notes claim for the default 1 ms step (about 1e-4
    // relative), and that 1 ms is more accurate than 4 ms.
    let params = Params::RK4_REFERENCE;
    let inputs = Inputs {
        tbf: 2.8,
        ..Inputs::DEFAULT
    };
    let sat = saturated_fraction(params, &inputs);
    eprintln!("2.8 Hz: saturated fraction {sat:.3}");
    assert!(sat > 0.25);
    let rows = convergence_table(params, &inputs, &[4e-3, 2e-3, 1e-3, 5e-4]);
    print_table("servo model (6 V), 2.8 Hz (saturating)", &rows);
    let (_, err_4ms, _) = rows[0];
    let (_, err_1ms, _) = rows[2];
    assert!(err_1ms < err_4ms, "{rows:?}");
    assert!(err_1ms < 1e-4, "1 ms relative error {err_1ms:e}");
}

#[test]
fn a_fish_split_at_master_times_matches_one_call_through_a_snapshot() {
    // Restoring a saved state (as an FMU state does) and continuing gives
    // bitwise the run that was never interrupted.
    let params = Params::RK4_REFERENCE;
    let inputs = Inputs::DEFAULT;
    let mut a = fish(params);
    a.advance(&inputs, 0.5).expect("finite");
    let saved = a.state().to_vec();
    let clock = a.clock();
    a.advance(&inputs, 0.5).expect("finite");
    let mut b: Fish = fish(params);
    b.set_state(&saved, &inputs).expect("valid");
    b.restore_clock(clock);
    b.advance(&inputs, 0.5).expect("finite");
    assert_eq!(a.state(), b.state());
}

#[test]
fn a_long_swim_in_master_steps_stays_on_the_grid() {
    // A master that advances by 10 ms again and again: every advance is
    // 10 whole RK4 steps of 1 ms, 4 evaluations each (plus the output
    // refresh, which the memo answers from the last stage), so exactly 40
    // evaluations per advance, also after 100 s. A time summed naively
    // drifts off the grid by more than the snap tolerance and ends the
    // advances in sliver steps: 42.00 per advance at 100 s, 42.87 at
    // 1,000 s before the clock's compensated sum (BENCHMARKS.md, "Determinism and time splits",
    // `examples/profile_advance`). Debug builds swim 10 s only.
    let settle = if DEBUG { 1_000 } else { 10_000 };
    let inputs = Inputs::DEFAULT;
    let mut f = fish(Params::RK4_REFERENCE);
    for _ in 0..settle {
        f.advance(&inputs, 0.01).expect("finite");
    }
    let before = f.evaluations();
    for _ in 0..100 {
        f.advance(&inputs, 0.01).expect("finite");
    }
    assert_eq!(f.evaluations() - before, 100 * 40);
    // The time is the correctly rounded sum of the steps (which is the
    // product here, within half an ulp).
    let exact = (settle + 100) as f64 * 0.01;
    assert!(
        (f.time() - exact).abs() <= f64::EPSILON * exact,
        "t = {}",
        f.time()
    );
}
