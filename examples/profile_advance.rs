//! The workload of the profile in BENCHMARKS.md: the paper's fish at the
//! default inputs and parameters swims `SETTLE` seconds to its periodic
//! steady state, then `MEASURED` seconds more in 10 ms advances (the FMU's
//! default communication step), and prints how many derivative evaluations
//! the measured part computed. `-- SETTLE MEASURED` (seconds) change the
//! two spans: the evaluations per advance after a long swim show whether
//! the summed time stays on the internal step's grid. `-- SETTLE MEASURED
//! rk4` profiles the reference setting, RK4 at 1 ms (`tolerance` 0),
//! instead of the defaults.
//!
//! Run under callgrind, counting only the measured advances:
//!
//! ```sh
//! cargo build --release --example profile_advance
//! valgrind --tool=callgrind --collect-atstart=no \
//!     --toggle-collect='profile_advance::measured' \
//!     target/release/examples/profile_advance
//! callgrind_annotate --inclusive=yes callgrind.out.<pid>
//! ```

use std::hint::black_box;

use fish::model::{Fish, Inputs, Params};

/// Simulated time swum before the measured part \[s\] (default): two tail
/// beats.
const SETTLE: f64 = 2.0;
/// Simulated time measured \[s\], in 10 ms advances (default).
const MEASURED: f64 = 2.0;
/// The communication step \[s\].
const STEP: f64 = 0.01;

/// The measured advances (a function of its own, so that a profiler can
/// count it alone).
#[inline(never)]
fn measured(fish: &mut Fish, steps: usize) {
    for _ in 0..steps {
        fish.advance(black_box(&Inputs::DEFAULT), black_box(STEP))
            .expect("the default fish swims");
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seconds = |k: usize, default: f64| {
        args.get(k)
            .map_or(default, |a| a.parse::<f64>().expect("seconds"))
    };
    let settle = seconds(0, SETTLE);
    let span = seconds(1, MEASURED);
    let params = match args.get(2).map(String::as_str) {
        None => Params::DEFAULT,
        Some("rk4") => Params::RK4_REFERENCE,
        Some(other) => panic!("the third argument is `rk4` or nothing, not {other}"),
    };
    let mut fish = Fish::new(params).expect("the default fish builds");
    // Settled as an importer steps it, in 10 ms advances (outside
    // `measured`, so that the profile counts only what follows).
    for _ in 0..(settle / STEP).round() as usize {
        fish.advance(&Inputs::DEFAULT, STEP)
            .expect("the default fish swims");
    }
    let settled = fish.evaluations();
    let steps = (span / STEP).round() as usize;
    measured(&mut fish, steps);
    let evaluations = fish.evaluations() - settled;
    println!(
        "{steps} advances of {} ms: {evaluations} evaluations computed, {:.2} per advance",
        STEP * 1e3,
        evaluations as f64 / steps as f64
    );
}
