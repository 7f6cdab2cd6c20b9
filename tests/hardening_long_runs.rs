//! Long runs, short version: the code of
//! `examples/long_runs.rs` (an hour per operating point, results in
//! docs/HARDENING.md) for 60 s of simulated time per point.
//!
//! In 60 s the fish does not reach its periodic steady state at every
//! point (the slow fish needs minutes), so what is checked is that it
//! approaches one: every state finite, and the window-to-window change of
//! the cycle-averaged speed and of the windows' largest kinetic energy
//! shrinking (an orbit converging to a stable limit cycle contracts;
//! growth, or a change that stays as large as at the start, is an
//! instability). The hour-long runs check stationarity itself.

#[path = "../examples/long_runs.rs"]
#[allow(dead_code)]
mod long_runs;

/// Simulated seconds per point (shorter in debug builds, where the model
/// is 30 to 100 times slower; `cargo test --release` runs the full minute).
const DURATION: f64 = if cfg!(debug_assertions) { 6.0 } else { 60.0 };
const WINDOW: f64 = DURATION / 6.0;

#[test]
fn every_operating_point_stays_finite_and_converges() {
    for p in long_runs::points() {
        let r = long_runs::run(p, DURATION, WINDOW).expect("the run stays finite");
        assert!(r.finite, "{}: a non-finite state", p.name);
        let w = &r.windows;
        assert!(w.len() >= 5, "{}: {} windows", p.name, w.len());
        let speed: Vec<f64> = w.iter().map(|w| w.speed).collect();
        let energy: Vec<f64> = w.iter().map(|w| w.max_energy).collect();
        let change = |x: &[f64], k: usize| (x[k + 1] - x[k]).abs();
        let last = w.len() - 2;
        // Skip the first window (the start from rest) and compare the
        // change from window 1 to 2 with the last change.
        assert!(
            change(&speed, last) <= 0.5 * change(&speed, 1) + 1e-4 * speed[last],
            "{}: speed change {:.3e} m/s at the end, {:.3e} m/s at the start: {speed:?}",
            p.name,
            change(&speed, last),
            change(&speed, 1)
        );
        assert!(
            change(&energy, last) <= 0.5 * change(&energy, 1) + 1e-3 * energy[last],
            "{}: energy change {:.3e} J at the end, {:.3e} J at the start: {energy:?}",
            p.name,
            change(&energy, last),
            change(&energy, 1)
        );
        assert!(
            speed.iter().all(|s| *s > 0.0),
            "{}: the fish swims forward",
            p.name
        );
    }
}
