//! libFuzzer target: random sequences of FMI 3.0 calls with random
//! arguments on fish_fmi3.fmu's C side (the driver and the properties it
//! checks are in `tests/fuzz/driver_fmi3.rs`). Run with
//! `cargo fuzz run --fuzz-dir tests/fuzz fmi3_calls` (see docs/HARDENING.md).

#![no_main]

#[path = "../driver_fmi3.rs"]
mod driver_fmi3;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    driver_fmi3::run(data);
});
