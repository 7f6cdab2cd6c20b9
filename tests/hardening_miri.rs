//! The fuzz driver under Miri: a few call sequences on
//! fish.fmu's C ABI, interpreted by Miri, which checks every unsafe
//! operation of the layer (pointer casts, tags, slices from raw parts, Box
//! round trips of instances and FMU states) for undefined behaviour and the
//! heap for leaks. Only built under Miri (nightly; the logger is then the
//! C-variadic function FMI declares, which stable Rust cannot define):
//!
//! `cargo +nightly miri test --test hardening_miri`
//!
//! The sequences use a 10 ms internal step and short steps, because Miri
//! is thousands of times slower than native code.

#![cfg(miri)]
#![feature(c_variadic)]

#[path = "fuzz/driver.rs"]
mod driver;

use driver::enc::*;
use fish::table::Var;

fn program(body: Vec<u8>) -> Vec<u8> {
    [
        set_real(Var::InternalStep.vr(), real(0.01)),
        vec![STARTUP],
        body,
    ]
    .concat()
}

#[test]
fn call_sequences_under_miri() {
    let one = step(real(0.01));
    let programs = vec![
        // Steps, FMU states set, serialized and deserialized whole,
        // truncated, bit-flipped and rewritten with a valid checksum.
        program(
            [
                one.clone(),
                get_state(0),
                one.clone(),
                set_state(0),
                serialize(0),
                deserialize(0, 1, 0),
                set_state(1),
                deserialize(1, 2, 40),
                deserialize(2, 2, 100),
                deserialize(3, 2, 60),
                vec![20, 1], // fmi2Reset
            ]
            .concat(),
        ),
        // A discarded step (1e12 s), and the state restored.
        program([get_state(0), step(special(13)), set_state(0), one.clone()].concat()),
        // Two instances sharing a state; a freed and remade instance.
        program(
            [
                on_second(vec![STARTUP]),
                get_state(0),
                on_second(set_state(0)),
                on_second(one.clone()),
                vec![25, 1, 1],
            ]
            .concat(),
        ),
    ];
    let mut bad_pointers = Vec::new();
    for which in 0..8u8 {
        bad_pointers.extend([get_state(0), vec![24, 3, which], set_state(0)].concat());
    }
    let mut all = programs;
    all.push(program(bad_pointers));
    let mut total = driver::Stats::default();
    for p in &all {
        total.add(&driver::run(p));
    }
    assert!(
        total.steps_ok >= 4 && total.steps_discarded >= 1,
        "{total:?}"
    );
    assert!(
        total.deserialized >= 1 && total.deserialize_refused >= 2,
        "{total:?}"
    );
}
