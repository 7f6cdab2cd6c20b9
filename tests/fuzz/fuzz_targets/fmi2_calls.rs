//! libFuzzer target: random sequences of fmi2 calls with random arguments
//! on fish.fmu's C ABI (the driver and the properties it checks are in
//! `tests/fuzz/driver.rs`). Run with
//! `cargo fuzz run --fuzz-dir tests/fuzz fmi2_calls` (see docs/HARDENING.md).

#![no_main]

#[path = "../driver.rs"]
mod driver;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    driver::run(data);
});
