//! Long runs: the fish swims for an hour of simulated
//! time at five operating points (slow, cruise, the servo limit at 2.8 Hz,
//! turning, diving) and each run is checked for what must hold however long
//! it lasts: every state finite, the kinetic energy bounded (no growth from
//! window to window) and the cycle-averaged speed stationary.
//!
//! `cargo run --release --example long_runs -- [seconds] [window]`
//! (defaults 3600 s and 60 s); prints a Markdown table (docs/HARDENING.md).
//! tests/hardening_long_runs.rs runs the same code for 60 s per point.
//!
//! Kinetic energy: T = 1/2 qdot^T M(theta) qdot with qdot = [nu, dtheta]
//! and M the mass matrix of the head and tail with the added mass of the
//! water (Fossen 2011, eq. 6.2 extended to the tail's joints), from
//! `Fish::mass_matrix`. Cycle averages: each window is a whole number of
//! tail-beat periods sampled evenly (the rectangle rule on whole periods of
//! a periodic signal is exact up to its aliased harmonics).

use fish::model::{Fish, Inputs, ModelError, Params};

/// Samples per tail-beat period.
pub const PER_CYCLE: usize = 20;

/// An operating point: a name and constant inputs.
#[derive(Debug, Clone, Copy)]
pub struct Point {
    pub name: &'static str,
    pub inputs: Inputs,
}

/// The five operating points of docs/HARDENING.md, section 5.
pub fn points() -> [Point; 5] {
    let i = Inputs::DEFAULT;
    [
        Point {
            name: "slow (0.5 Hz)",
            inputs: Inputs { tbf: 0.5, ..i },
        },
        Point {
            name: "cruise (1.5 Hz)",
            inputs: Inputs { tbf: 1.5, ..i },
        },
        Point {
            name: "servo limit (2.8 Hz)",
            inputs: Inputs { tbf: 2.8, ..i },
        },
        Point {
            name: "turning (1.5 Hz, tail_offset 0.3 rad)",
            inputs: Inputs {
                tbf: 1.5,
                tail_offset: 0.3,
                ..i
            },
        },
        Point {
            name: "diving (1.5 Hz, ballast 20 g)",
            inputs: Inputs {
                tbf: 1.5,
                ballast: 0.02,
                ..i
            },
        },
    ]
}

/// One window of a run.
#[derive(Debug, Clone, Copy)]
pub struct Window {
    /// End time of the window \[s\].
    pub end: f64,
    /// Cycle-averaged horizontal speed over ground \[m/s\].
    pub speed: f64,
    /// Cycle-averaged depth rate \[m/s\] (positive down).
    pub sink_rate: f64,
    /// Largest kinetic energy sampled in the window \[J\].
    pub max_energy: f64,
}

/// A run at one operating point.
#[derive(Debug, Clone)]
pub struct Run {
    pub point: Point,
    pub windows: Vec<Window>,
    /// Whether every sampled state and output was finite.
    pub finite: bool,
    /// Wall-clock time of the run \[s\].
    pub wall: f64,
}

/// Kinetic energy 1/2 qdot^T M qdot of the fish now.
pub fn kinetic_energy(fish: &mut Fish, inputs: &Inputs) -> Result<f64, ModelError> {
    let m = fish.mass_matrix(inputs)?;
    let n = fish.links();
    let y = fish.state();
    // y = [eta(6), nu(6), theta(n), dtheta(n), phase]
    let qdot: Vec<f64> = y[6..12]
        .iter()
        .chain(&y[12 + n..12 + 2 * n])
        .copied()
        .collect();
    let dof = m.nrows().min(qdot.len());
    let mut t = 0.0;
    for i in 0..dof {
        for j in 0..dof {
            t += qdot[i] * m[(i, j)] * qdot[j];
        }
    }
    Ok(0.5 * t)
}

/// Swims `duration` seconds at `point`, in windows of about `window`
/// seconds (rounded to whole tail-beat periods).
pub fn run(point: Point, duration: f64, window: f64) -> Result<Run, ModelError> {
    let start = std::time::Instant::now();
    let inputs = point.inputs;
    let mut fish = Fish::new(Params::DEFAULT)?;
    let period = 1.0 / inputs.tbf;
    let cycles = (window / period).round().max(1.0) as usize;
    let h = period / PER_CYCLE as f64;
    let samples = cycles * PER_CYCLE;
    let n_windows = (duration / (cycles as f64 * period)).round().max(1.0) as usize;
    let mut windows = Vec::with_capacity(n_windows);
    let mut finite = true;
    for w in 0..n_windows {
        let z0 = fish.outputs().eta[2];
        let (mut speed, mut max_energy) = (0.0, 0.0f64);
        for k in 0..samples {
            // t = t0 + k h, as a master would compute it.
            let t_next = ((w * samples + k + 1) as f64) * h;
            fish.advance(&inputs, t_next - fish.time())?;
            let o = fish.outputs();
            finite &= fish.state().iter().all(|v| v.is_finite())
                && o.speed.is_finite()
                && o.electrical_power.is_finite();
            speed += o.speed;
            max_energy = max_energy.max(kinetic_energy(&mut fish, &inputs)?);
        }
        let span = samples as f64 * h;
        windows.push(Window {
            end: fish.time(),
            speed: speed / samples as f64,
            sink_rate: (fish.outputs().eta[2] - z0) / span,
            max_energy,
        });
    }
    Ok(Run {
        point,
        windows,
        finite,
        wall: start.elapsed().as_secs_f64(),
    })
}

/// What is checked of a run, after the first `settle` seconds.
#[derive(Debug, Clone, Copy)]
pub struct Summary {
    /// Mean cycle-averaged speed after settling \[m/s\].
    pub mean_speed: f64,
    /// Largest |window speed - mean| / mean after settling.
    pub speed_spread: f64,
    /// (mean speed of the second half - first half) / mean, after settling.
    pub speed_drift: f64,
    /// Largest kinetic energy after settling / largest in the first settled window.
    pub energy_growth: f64,
    /// Largest kinetic energy of the whole run \[J\].
    pub max_energy: f64,
    /// Mean sink rate after settling \[m/s\].
    pub sink_rate: f64,
}

pub fn summary(run: &Run, settle: f64) -> Summary {
    let w: Vec<&Window> = run.windows.iter().filter(|w| w.end > settle).collect();
    let mean = |ws: &[&Window]| ws.iter().map(|w| w.speed).sum::<f64>() / ws.len() as f64;
    let m = mean(&w);
    let half = w.len() / 2;
    let first_energy = w.first().map_or(f64::NAN, |w| w.max_energy);
    Summary {
        mean_speed: m,
        speed_spread: w
            .iter()
            .map(|x| (x.speed - m).abs() / m)
            .fold(0.0, f64::max),
        speed_drift: (mean(&w[half..]) - mean(&w[..half])) / m,
        energy_growth: w.iter().map(|x| x.max_energy).fold(0.0, f64::max) / first_energy,
        max_energy: run.windows.iter().map(|x| x.max_energy).fold(0.0, f64::max),
        sink_rate: w.iter().map(|x| x.sink_rate).sum::<f64>() / w.len() as f64,
    }
}

#[allow(dead_code)]
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let duration: f64 = args.get(1).map_or(Ok(3600.0), |s| s.parse())?;
    let window: f64 = args.get(2).map_or(Ok(60.0), |s| s.parse())?;
    let settle = (duration / 10.0).min(300.0);
    println!("{duration} s per point, windows of {window} s, statistics after {settle} s\n");
    println!(
        "| operating point | finite | mean speed | max spread | drift (2nd - 1st half) | energy growth | max T | sink rate | wall |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for p in points() {
        let r = run(p, duration, window)?;
        let s = summary(&r, settle);
        println!(
            "| {} | {} | {:.2} cm/s | {:.2e} | {:+.2e} | {:.4} | {:.3e} J | {:+.3} mm/s | {:.0} s |",
            p.name,
            if r.finite { "yes" } else { "NO" },
            s.mean_speed * 100.0,
            s.speed_spread,
            s.speed_drift,
            s.energy_growth,
            s.max_energy,
            s.sink_rate * 1000.0,
            r.wall
        );
    }
    Ok(())
}
