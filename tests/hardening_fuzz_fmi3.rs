//! The FMI 3.0 fuzz target's logic in the normal test suite: the driver of
//! `tests/fuzz/fuzz_targets/fmi3_calls.rs` (random sequences of FMI 3.0
//! calls on fish_fmi3's C side, with the state checks around every call,
//! see `tests/fuzz/driver_fmi3.rs`) replayed over its hand-written seeds,
//! their seeded mutations and seeded pseudo-random inputs. The libFuzzer
//! run itself is `.ci/fuzz fmi3_calls` (docs/HARDENING.md).

#![cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]

#[path = "fuzz/driver_fmi3.rs"]
mod driver_fmi3;

/// Pseudo-random inputs and mutations replayed (fewer in debug builds,
/// where the fish is 30 to 100 times slower).
const RANDOM_INPUTS: u64 = if cfg!(debug_assertions) { 40 } else { 5_000 };

#[test]
fn the_hand_written_seeds_replay_clean_and_reach_every_outcome() {
    let mut total = driver_fmi3::Stats::default();
    for s in driver_fmi3::seeds() {
        total.add(&driver_fmi3::run(&s));
    }
    eprintln!("{total:?}");
    // The seeds reach every kind of outcome the checks are about (seeds
    // that stopped doing so would make this test vacuous).
    assert!(total.steps_ok >= 5, "{total:?}");
    assert!(total.me_evaluations >= 1, "{total:?}");
    assert!(total.errors >= 10, "{total:?}");
    assert!(total.deserialized >= 1, "{total:?}");
    assert!(total.deserialize_refused >= 1, "{total:?}");
    assert!(total.state_checks >= 30, "{total:?}");
}

#[test]
fn mutations_and_random_inputs_replay_clean() {
    let seeds = driver_fmi3::seeds();
    let mut total = driver_fmi3::Stats::default();
    for k in 0..RANDOM_INPUTS {
        let r = driver_fmi3::random_input(k, 4);
        let s = driver_fmi3::input::mutate(&seeds[k as usize % seeds.len()], &r);
        total.add(&driver_fmi3::run(&s));
        total.add(&driver_fmi3::run(&driver_fmi3::random_input(k, 64)));
    }
    eprintln!("{total:?}");
    assert!(total.steps_ok > 0 && total.errors > 0, "{total:?}");
    assert!(total.state_checks > 1000, "{total:?}");
}
