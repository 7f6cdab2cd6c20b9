//! Free swimming at the defaults: steady state, stride length, speed limits,
//! yaw oscillation, steering, and the seed paper's bell-shaped speed curve.
//!
//! Long runs (tens of seconds of model time each; the speed sweeps are 40
//! runs of about 30 s): every test here is skipped in debug builds. Run
//!
//! ```sh
//! cargo test --release --test physics_swimming -- --nocapture
//! ```
//!
//! (the model runs about 30 to 40 times faster than real time per core in
//! release).

mod common;

use common::{PER_CYCLE, YAW, detrend, dft_magnitude, fish, mean, sample, steady_speed};
use fish::model::{Inputs, Params};

/// Body length of the default fish [m] (paper: 74 cm; head 0.44 m + tail 0.30 m).
const BODY_LENGTH: f64 = 0.74;

/// Settling time from rest [s] and averaging window [s] of a steady speed.
/// Under a constant thrust against the head's quadratic drag k u^2
/// (k = rho Cd pi b^2 / 2 = 2.5 kg/m) the speed grows as
/// U tanh(t / tau), tau = m' / (k U) = 9.5 s at U = 0.2 m/s with
/// m' = 4.8 kg (mass and added mass): after 25 s, tanh(2.6) = 0.99, so the
/// speed is within about 1% of steady (the curve's calibration settings).
/// Slow points (TBF below about 0.7 Hz, U < 0.1 m/s) are still
/// accelerating at 25 s (tau grows as 1/U); that cannot move the peak of the
/// curve, since their steady speed is at most the ideal-servo stride
/// (0.14 m, see the ideal-servo test) times f, below 0.1 m/s.
const SETTLE: f64 = 25.0;
const AVERAGE: f64 = 4.0;

fn speed_at(tbf: f64, voltage: f64, ideal_servo: bool) -> f64 {
    let params = Params {
        ideal_servo,
        ..Params::DEFAULT
    };
    let inputs = Inputs {
        tbf,
        servo_voltage: voltage,
        ..Inputs::DEFAULT
    };
    steady_speed(params, &inputs, SETTLE, AVERAGE)
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long run: use cargo test --release")]
fn free_swimming_reaches_a_periodic_steady_state() {
    // Cycle-mean speed over two late windows of whole cycles (40-45 s and
    // 45-50 s) equal within 1%.
    let params = Params::DEFAULT;
    let inputs = Inputs::DEFAULT;
    let mut f = fish(params);
    f.advance(&inputs, 40.0).expect("finite");
    let dt = 1.0 / inputs.tbf / PER_CYCLE as f64;
    let w1 = sample(&mut f, &inputs, 5.0, dt);
    let w2 = sample(&mut f, &inputs, 5.0, dt);
    let u1 = mean(w1.iter().map(|o| o.speed));
    let u2 = mean(w2.iter().map(|o| o.speed));
    let rel = (u2 - u1).abs() / u2;
    eprintln!(
        "steady state, 1 Hz: mean speed 40-45 s {u1:.6} m/s, 45-50 s {u2:.6} m/s, rel {rel:.2e}"
    );
    assert!(u1 > 0.05, "the fish should swim");
    assert!(rel < 0.01, "mean speeds {u1} and {u2} m/s");
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long run: use cargo test --release")]
fn stride_length_stays_below_0_8_body_lengths() {
    // Fish reach U/f of 0.6 to 0.8 L (Videler and Wardle 1991); a
    // servo-driven robot stays below (notes).
    for tbf in [1.0, 2.0, 2.8] {
        let u = speed_at(tbf, 6.0, false);
        let stride = u / tbf / BODY_LENGTH;
        eprintln!("tbf {tbf} Hz: speed {u:.4} m/s, stride {stride:.4} L");
        assert!(u > 0.0);
        assert!(stride < 0.8, "tbf {tbf}: stride {stride} L");
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long run: use cargo test --release")]
fn yaw_oscillates_at_the_tail_beat_frequency() {
    // The side force Q oscillates at f (Lighthill 1971), so does the head's
    // yaw recoil. Over a steady 10 s window the DFT bins are 0.1 Hz apart;
    // the largest bin of the detrended yaw between 0.1 and 5 Hz must be the
    // one at tbf (within one bin).
    for tbf in [1.0, 1.7] {
        let params = Params::DEFAULT;
        let inputs = Inputs {
            tbf,
            ..Inputs::DEFAULT
        };
        let mut f = fish(params);
        f.advance(&inputs, 20.0).expect("finite");
        let dt = 0.01;
        let window = 10.0;
        let yaw: Vec<f64> = sample(&mut f, &inputs, window, dt)
            .iter()
            .map(|o| o.eta[YAW])
            .collect();
        let yaw = detrend(&yaw);
        let bin = 1.0 / window;
        let (mut best_f, mut best_a, mut at_tbf) = (0.0, 0.0, 0.0);
        for k in 1..=50 {
            let freq = k as f64 * bin;
            let a = dft_magnitude(&yaw, dt, freq);
            if (freq - tbf).abs() < 1e-9 {
                at_tbf = a;
            }
            if a > best_a {
                best_a = a;
                best_f = freq;
            }
        }
        let second = dft_magnitude(&yaw, dt, 2.0 * tbf);
        eprintln!(
            "tbf {tbf} Hz: dominant yaw frequency {best_f:.2} Hz, amplitude {:.4e} rad \
             (at tbf {:.4e}, at 2 tbf {:.4e})",
            2.0 * best_a,
            2.0 * at_tbf,
            2.0 * second
        );
        assert!(
            (best_f - tbf).abs() <= bin + 1e-9,
            "tbf {tbf}: dominant yaw frequency {best_f} Hz"
        );
        assert!(best_a > 1e-4, "yaw amplitude {best_a}");
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long run: use cargo test --release")]
fn ideal_servo_stride_is_constant_from_1_to_2_8_hz() {
    // Lighthill theory with prescribed kinematics and quadratic drag: speed
    // is exactly proportional to f (constant Strouhal number), so U/f is
    // constant; within 5%. The head's roll and pitch damping are
    // linear but act on small angles. Settling scales with 1/f (time
    // constant ~ 1/U), so every point gets 25 s at least.
    let mut strides = Vec::new();
    for tbf in [1.0, 1.45, 1.9, 2.35, 2.8] {
        let u = speed_at(tbf, 6.0, true);
        let stride = u / tbf;
        eprintln!(
            "ideal servo, tbf {tbf} Hz: speed {u:.5} m/s, stride {stride:.5} m = {:.4} L",
            stride / BODY_LENGTH
        );
        strides.push(stride);
    }
    let lo = strides.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = strides.iter().copied().fold(0.0, f64::max);
    let spread = (hi - lo) / mean(strides.iter().copied());
    eprintln!("stride spread (max - min) / mean = {spread:.4}");
    assert!(spread < 0.05, "strides {strides:?}");
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long run: use cargo test --release")]
fn positive_tail_offset_turns_toward_positive_yaw() {
    // The interface's contract (docs/model/frames.md): a positive
    // tail_offset turns the fish toward positive yaw. Mean yaw rate over
    // 10-15 s (after 10 s settling); the opposite offset turns the other way.
    let mut rates = Vec::new();
    for offset in [0.2, -0.2] {
        let inputs = Inputs {
            tail_offset: offset,
            ..Inputs::DEFAULT
        };
        let mut f = fish(Params::DEFAULT);
        f.advance(&inputs, 10.0).expect("finite");
        let yaw0 = f.outputs().eta[YAW];
        f.advance(&inputs, 5.0).expect("finite");
        let yaw1 = f.outputs().eta[YAW];
        let rate = (yaw1 - yaw0) / 5.0;
        eprintln!("tail_offset {offset} rad: mean yaw rate 10-15 s {rate:.5} rad/s");
        rates.push(rate);
    }
    assert!(rates[0] > 0.0, "yaw rate {} rad/s", rates[0]);
    assert!(rates[1] < 0.0, "yaw rate {} rad/s", rates[1]);
}

/// Steady speeds with the servo model at `voltage` for every TBF of
/// `grid`, on two threads (independent runs; the order is kept).
fn sweep(grid: &[f64], voltage: f64) -> Vec<f64> {
    let (even, odd): (Vec<_>, Vec<_>) = grid
        .iter()
        .copied()
        .enumerate()
        .partition(|(k, _)| k % 2 == 0);
    let run = |part: Vec<(usize, f64)>| -> Vec<(usize, f64)> {
        part.into_iter()
            .map(|(k, f)| (k, speed_at(f, voltage, false)))
            .collect()
    };
    let mut all = std::thread::scope(|s| {
        let other = s.spawn(|| run(odd));
        let mut mine = run(even);
        mine.extend(other.join().expect("sweep thread"));
        mine
    });
    all.sort_by_key(|&(k, _)| k);
    all.into_iter().map(|(_, u)| u).collect()
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long run: use cargo test --release")]
fn speed_curve_is_a_bell_with_the_data_sheet_servo() {
    // The seed paper: with the servos at 6 V the steady speed against TBF
    // (0 to 2.8 Hz) is bell-shaped, peak about 17.3 cm/s near 1.1 Hz. The
    // calibration window, a peak between 0.7 and 1.5 Hz within 30 % of
    // 17.3 cm/s, was met only with a rotor inertia (0.02 kg m2) and loop gain
    // (40 V/rad) that make a no-load 60 deg move take 0.3 to 0.5 s against
    // the data sheet's 0.20 s. The defaults are data-sheet-consistent
    // values (servo.rs, no_load_transit_matches_the_data_sheet), with which
    // the peak moves to 2.3 Hz, as estimated before they were changed (near
    // 2.25 Hz): the figures asserted here are the ones measured by
    // `python -m fishtools.sweep` at the defaults (docs/MODEL.md, section
    // 13), 30.3 cm/s at 2.3 Hz at 0.74 m; no supported mechanism found
    // brings the peak back to the paper's (docs/MODEL.md, section 13).
    // Still: an interior maximum, a fall above it, and at 7.4 V a peak not
    // lower than at 6 V.
    let grid: Vec<f64> = (1..=28).map(|k| 0.1 * k as f64).collect();
    let v6 = sweep(&grid, 6.0);
    eprintln!("tbf [Hz], speed at 6 V [m/s]");
    for (f, u) in grid.iter().zip(&v6) {
        eprintln!("{f:.1}, {u:.5}");
    }
    let (k6, peak6) = v6
        .iter()
        .copied()
        .enumerate()
        .fold((0, 0.0), |b, (k, u)| if u > b.1 { (k, u) } else { b });
    let f6 = grid[k6];
    eprintln!("6 V peak {peak6:.5} m/s at {f6:.1} Hz");
    // No point is faster than 2 body lengths per second.
    // Nor is any stride above 0.8 L.
    assert!(peak6 < 2.0 * BODY_LENGTH);
    for (f, u) in grid.iter().zip(&v6) {
        assert!(u / f < 0.8 * BODY_LENGTH, "tbf {f}: stride {} m", u / f);
    }
    // Interior maximum, and a bell: the ends are well below the peak (the
    // speed at 2.8 Hz falls by more than 10%, as the servos lose the wave).
    assert!(k6 > 0 && k6 + 1 < grid.len(), "peak at an end: {f6} Hz");
    assert!(v6[0] < 0.5 * peak6 && v6[grid.len() - 1] < 0.9 * peak6);
    // The sweep's peak, 2.3 Hz on a 0.1 Hz grid: within one grid step.
    assert!((2.2..=2.4).contains(&f6), "6 V peak at {f6} Hz");
    // The sweep's 30.3 cm/s (settled to 0.2 %); this test's 25 s settle
    // leaves 1 - tanh(25 / 6.3 s) < 0.1 % at 0.3 m/s: within 3 %.
    assert!(
        (peak6 - 0.303).abs() <= 0.03 * 0.303,
        "6 V peak {peak6} m/s vs the sweep's 0.303 m/s"
    );

    // 7.4 V: the servos are faster and stronger. Sampled at 0.2 Hz steps
    // and at the 6 V peak's frequency: the largest sample is a lower bound
    // of the 7.4 V peak, which is then not lower than the 6 V peak.
    let mut grid74: Vec<f64> = (1..=14).map(|k| 0.2 * k as f64).collect();
    grid74.push(f6);
    let v74: Vec<(f64, f64)> = grid74.iter().copied().zip(sweep(&grid74, 7.4)).collect();
    eprintln!("tbf [Hz], speed at 7.4 V [m/s]");
    for (f, u) in &v74 {
        eprintln!("{f:.1}, {u:.5}");
    }
    let (f74, peak74) = v74
        .iter()
        .copied()
        .fold((0.0, 0.0), |b, (f, u)| if u > b.1 { (f, u) } else { b });
    eprintln!("7.4 V peak (sampled) {peak74:.5} m/s at {f74:.1} Hz");
    assert!(
        peak74 >= peak6,
        "7.4 V peak {peak74} below 6 V peak {peak6}"
    );
}
