//! Lighthill's small-amplitude thrust, checked on the clamped fish.
//!
//! In a flow tank (head clamped, uniform flow U from ahead) with ideal servos
//! and a small amplitude, the mean reactive thrust over whole cycles must
//! equal Lighthill's (1960, 1970) small-amplitude formula applied to the
//! tail's actual trailing-edge motion:
//!
//! T = (m/2) mean[(dh/dt)^2 - U^2 (dh/dx)^2]_TE,  m = (pi/4) rho s^2 beta,
//!
//! where h is the TE's lateral displacement and dh/dx the slope of the last
//! link (a rigid-link tail is piecewise straight: notes, Lighthill section).

use fish::model::{Fish, Inputs, Outputs, Params};

/// Samples of one clamped run over `cycles` whole cycles after one settling
/// cycle, every `dt` seconds (dt divides the period).
fn clamped_run(
    tbf: f64,
    wavelength: f64,
    flow: f64,
    amplitude: f64,
    cycles: usize,
) -> (Params, Vec<Outputs>) {
    let params = Params {
        clamped: true,
        ideal_servo: true,
        flow_speed: flow,
        ..Params::DEFAULT
    };
    let inputs = Inputs {
        tbf,
        wavelength,
        amplitude_scale: amplitude,
        ..Inputs::DEFAULT
    };
    let mut fish = Fish::new(params).expect("default parameters are valid");
    let period = 1.0 / tbf;
    let per_cycle = 400;
    let dt = period / per_cycle as f64;
    fish.advance(&inputs, period).expect("settling cycle");
    let mut samples = Vec::with_capacity(cycles * per_cycle);
    for _ in 0..cycles * per_cycle {
        fish.advance(&inputs, dt).expect("step");
        samples.push(fish.outputs().clone());
    }
    (params, samples)
}

fn mean(xs: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = xs.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    sum / n as f64
}

/// Lighthill's small-amplitude mean thrust from the TE's sampled motion.
fn lighthill_small_amplitude(params: &Params, samples: &[Outputs]) -> f64 {
    let m = std::f64::consts::FRAC_PI_4
        * params.water_density
        * params.fin_span.powi(2)
        * params.added_mass_coefficient;
    let u = params.flow_speed;
    m / 2.0
        * mean(samples.iter().map(|o| {
            let h_t = o.tail_tip_velocity.y;
            // Last link direction e = (-cos beta, -sin beta): slope of h = y
            // against the tailward body coordinate x_wave = -x.
            let e = o.last_link_direction;
            let h_x = e.y / e.x;
            h_t * h_t - u * u * h_x * h_x
        }))
}

#[test]
fn mean_thrust_matches_small_amplitude_lighthill_within_2_percent() {
    // Three operating points of the tank (tbf [Hz], wavelength [m], flow [m/s]).
    for (tbf, wavelength, flow) in [(1.1, 0.74, 0.173), (2.0, 0.6, 0.3), (0.7, 1.0, 0.1)] {
        let (params, samples) = clamped_run(tbf, wavelength, flow, 0.1, 4);
        let thrust = mean(samples.iter().map(|o| o.thrust()));
        let expected = lighthill_small_amplitude(&params, &samples);
        let rel = (thrust - expected).abs() / expected.abs();
        eprintln!(
            "tbf {tbf} lambda {wavelength} U {flow}: thrust {thrust:.6e} N, Lighthill {expected:.6e} N, rel {rel:.2e}"
        );
        assert!(
            rel < 0.02,
            "tbf {tbf} Hz, lambda {wavelength} m, U {flow} m/s: mean thrust {thrust} N, \
             Lighthill {expected} N, relative difference {rel}"
        );
    }
}

#[test]
fn thrust_scales_with_amplitude_squared_in_the_small_amplitude_limit() {
    // T is quadratic in h (Lighthill 1960): halving the amplitude quarters it.
    let (_, full) = clamped_run(1.1, 0.74, 0.173, 0.1, 2);
    let (_, half) = clamped_run(1.1, 0.74, 0.173, 0.05, 2);
    let t_full = mean(full.iter().map(|o| o.thrust()));
    let t_half = mean(half.iter().map(|o| o.thrust()));
    let ratio = t_half / t_full;
    assert!(
        (ratio - 0.25).abs() < 0.25 * 0.01,
        "T(A/2)/T(A) = {ratio}, expected 0.25 within 1%"
    );
}

#[test]
fn mean_side_force_is_below_one_percent_of_its_amplitude() {
    // Symmetric swimming: Q oscillates at f with zero mean (Lighthill 1971).
    let (_, samples) = clamped_run(1.1, 0.74, 0.173, 0.1, 4);
    let side = mean(samples.iter().map(|o| o.side_force()));
    let amplitude = samples
        .iter()
        .map(|o| o.side_force().abs())
        .fold(0.0, f64::max);
    assert!(amplitude > 0.0);
    assert!(
        side.abs() < 0.01 * amplitude,
        "mean side force {side} N, amplitude {amplitude} N"
    );
}
