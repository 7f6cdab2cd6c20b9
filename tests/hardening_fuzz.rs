//! The fuzz target's logic in the normal test suite: the driver of
//! `tests/fuzz/fuzz_targets/fmi2_calls.rs` (random sequences of fmi2 calls
//! on fish.fmu's C ABI, with the hardening checks of docs/HARDENING.md
//! around every call, see `tests/fuzz/driver.rs`) replayed over the
//! committed seed corpus and over seeded pseudo-random inputs. The
//! libFuzzer run itself is `.ci/fuzz` (docs/HARDENING.md).

#![cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]

#[path = "fuzz/driver.rs"]
mod driver;

use std::path::Path;

/// Pseudo-random inputs replayed besides the corpus: in release builds
/// about a minute of fuzzing on this machine (a short run; 30,000
/// inputs took 50 to 60 s), fewer in debug builds, where the fish is 30 to
/// 100 times slower.
const RANDOM_INPUTS: u64 = if cfg!(debug_assertions) { 40 } else { 30_000 };

#[test]
fn the_seed_corpus_replays_clean() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz/corpus/fmi2_calls");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("the committed seed corpus")
        .map(|e| e.expect("a corpus entry").path())
        .collect();
    files.sort();
    assert!(
        files.len() >= 10,
        "the seed corpus has {} inputs",
        files.len()
    );
    let mut total = driver::Stats::default();
    for f in &files {
        let data = std::fs::read(f).expect("a corpus file");
        total.add(&driver::run(&data));
    }
    // The corpus reaches every kind of outcome the checks are about (a
    // corpus that stopped doing so would make this test vacuous).
    assert!(total.steps_ok > 0, "{total:?}");
    assert!(total.steps_discarded > 0, "{total:?}");
    assert!(total.deserialized > 0, "{total:?}");
    assert!(total.deserialize_refused > 0, "{total:?}");
    assert!(total.state_checks > 100, "{total:?}");
}

#[test]
fn the_hand_written_seeds_and_their_mutations_replay_clean() {
    let seeds = driver::seeds();
    let mut total = driver::Stats::default();
    for s in &seeds {
        total.add(&driver::run(s));
    }
    // The seeds reach every outcome they were written for.
    assert!(total.steps_ok >= 100, "{total:?}");
    assert!(total.steps_discarded >= 1, "{total:?}");
    assert!(total.deserialized >= 4, "{total:?}");
    assert!(total.deserialize_refused >= 8, "{total:?}");
    // Model Exchange: the integrator's loop gets derivatives.
    assert!(total.derivatives_ok >= 5, "{total:?}");
    assert!(total.directional_ok >= 1, "{total:?}");
    // Seeded mutations of the seeds (a byte changed, inserted or removed
    // at a pseudo-random place), as libFuzzer's first mutations would be.
    let mut more = driver::Stats::default();
    for k in 0..RANDOM_INPUTS {
        let r = driver::random_input(k, 4);
        let s = driver::input::mutate(&seeds[k as usize % seeds.len()], &r);
        more.add(&driver::run(&s));
    }
    assert!(more.steps_ok > 0 && more.errors > 0, "{more:?}");
    assert!(more.derivatives_ok > 0, "{more:?}");
}

#[test]
fn seeded_random_call_sequences_replay_clean() {
    let mut total = driver::Stats::default();
    for seed in 0..RANDOM_INPUTS {
        let len = 16 + (seed as usize * 37) % 1500;
        total.add(&driver::run(&driver::random_input(seed, len)));
    }
    assert!(total.calls > 1000 * RANDOM_INPUTS / 100, "{total:?}");
    assert!(total.errors > 0 && total.state_checks > 0, "{total:?}");
}

#[test]
#[ignore = "prints the driver's statistics: cargo test --release --test hardening_fuzz stats -- --ignored --nocapture"]
fn stats() {
    let mut total = driver::Stats::default();
    for seed in 0..RANDOM_INPUTS {
        let len = 16 + (seed as usize * 37) % 1500;
        total.add(&driver::run(&driver::random_input(seed, len)));
    }
    println!("random: {total:?}");
    let mut seeds = driver::Stats::default();
    for s in driver::seeds() {
        seeds.add(&driver::run(&s));
    }
    println!("seeds: {seeds:?}");
    // Writes the hand-written seeds into the corpus directory when asked.
    if let Ok(dir) = std::env::var("WRITE_SEEDS") {
        for (k, s) in driver::seeds().iter().enumerate() {
            std::fs::write(Path::new(&dir).join(format!("seed-{k:03}")), s).expect("write a seed");
        }
    }
}
