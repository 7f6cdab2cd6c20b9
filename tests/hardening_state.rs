//! State is never half-updated: after any failed call on
//! fish.fmu (a bad set, a failed or discarded fmi2DoStep, a bad
//! deserialization, a call in the wrong state, a bad pointer...) the
//! instance's state, read with fmi2GetFMUstate and fmi2SerializeFMUstate,
//! is byte-identical to the state before the call, except for the
//! state-machine state (Error, or StepFailed after a discarded step) and
//! the last step status. Also: a saved state brings the instance back from
//! Error and the run goes on bitwise as if nothing had failed; serialized
//! states that are well-formed but carry values the FMU would never accept
//! are refused.

#![cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]

use std::ptr;

use fish::exports as x;
use fish::slave::FishSlave;
use fish::table::Var;
use fmi_layer::fmi_sys::fmi2::*;
use fmi_layer::testing::importer::Inst;
use fmi_layer::testing::state_check::{Kind, Serialized, check_call, fix_crc, real_offset};

/// fish.fmu through the layer's test importer.
type Fmu = Inst<FishSlave>;

const OK: fmi2Status = fmi2Status_fmi2OK;
const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
const ERROR: fmi2Status = fmi2Status_fmi2Error;

/// Where the failing call is made.
#[derive(Debug, Clone, Copy, PartialEq)]
enum At {
    Instantiated,
    Initialization,
    /// After 0.5 s of swimming with a non-zero input derivative pending.
    Stepping,
    /// Initialization mode with a head too short to hold the fish's volume.
    BadHead,
    /// Stepping, with the wavelength falling at 1 m/s.
    FallingWavelength,
}

fn fish_at(at: At) -> Fmu {
    let f = Fmu::new("fish");
    assert_eq!(
        f.set_real(&[Var::Tbf.vr(), Var::TailOffset.vr()], &[1.5, 0.1]),
        OK
    );
    match at {
        At::Instantiated => {}
        At::Initialization | At::BadHead => {
            assert_eq!(f.setup(0.0, Some(100.0)), OK);
            assert_eq!(f.enter(), OK);
            if at == At::BadHead {
                // In range for the table, but the head cannot hold the
                // fish's volume as a prolate spheroid of this length.
                assert_eq!(f.set_real(&[Var::HeadLength.vr()], &[0.05]), OK);
            }
        }
        At::Stepping | At::FallingWavelength => {
            assert_eq!(f.setup(0.0, Some(1e15)), OK);
            assert_eq!(f.enter(), OK);
            assert_eq!(f.exit(), OK);
            for k in 0..50 {
                assert_eq!(f.step(k as f64 * 0.01, 0.01), OK);
            }
            assert_eq!(f.derivative(Var::Tbf.vr(), 0.1), OK);
            if at == At::FallingWavelength {
                assert_eq!(f.derivative(Var::Wavelength.vr(), -1.0), OK);
            }
        }
    }
    f
}

type Failing = (&'static str, At, fmi2Status, Kind, fn(&Fmu) -> fmi2Status);

/// Every kind of failed call, with the state it is made in and the status
/// it must return.
fn failing_calls() -> Vec<Failing> {
    use At::*;
    vec![
        ("set NaN input", Stepping, ERROR, Kind::Mutation, |f| {
            f.set_real(&[Var::Tbf.vr()], &[f64::NAN])
        }),
        (
            "set inf input",
            Initialization,
            ERROR,
            Kind::Mutation,
            |f| f.set_real(&[Var::Ballast.vr()], &[f64::INFINITY]),
        ),
        (
            "set out-of-range parameter",
            Instantiated,
            ERROR,
            Kind::Mutation,
            |f| f.set_real(&[Var::InternalStep.vr()], &[1e-9]),
        ),
        (
            "set a batch with a bad last value",
            Stepping,
            ERROR,
            Kind::Mutation,
            |f| {
                f.set_real(
                    &[Var::Tbf.vr(), Var::Wavelength.vr(), Var::Ballast.vr()],
                    &[2.0, 0.5, 9.0],
                )
            },
        ),
        ("set an output", Stepping, ERROR, Kind::Mutation, |f| {
            f.set_real(&[Var::X.vr()], &[1.0])
        }),
        (
            "set a fixed parameter while stepping",
            Stepping,
            ERROR,
            Kind::Mutation,
            |f| f.set_real(&[Var::BodyMass.vr()], &[2.0]),
        ),
        (
            "set an unknown value reference",
            Stepping,
            ERROR,
            Kind::Mutation,
            |f| f.set_real(&[u32::MAX], &[1.0]),
        ),
        (
            "set a Real as a Boolean",
            Initialization,
            ERROR,
            Kind::Mutation,
            |f| f.set_boolean(&[Var::Tbf.vr()], &[1]),
        ),
        (
            "get an unknown value reference",
            Stepping,
            ERROR,
            Kind::Query,
            |f| f.get_real(&[9999]).0,
        ),
        (
            "NaN input derivative",
            Stepping,
            ERROR,
            Kind::Mutation,
            |f| f.derivative(Var::Tbf.vr(), f64::NAN),
        ),
        (
            "derivative of a parameter",
            Stepping,
            ERROR,
            Kind::Mutation,
            |f| f.derivative(Var::BodyMass.vr(), 1.0),
        ),
        (
            "step off the communication point",
            Stepping,
            ERROR,
            Kind::Step,
            |f| f.step(0.3, 0.01),
        ),
        ("step of zero", Stepping, ERROR, Kind::Step, |f| {
            f.step(0.5, 0.0)
        }),
        ("negative step", Stepping, ERROR, Kind::Step, |f| {
            f.step(0.5, -0.01)
        }),
        ("NaN step", Stepping, ERROR, Kind::Step, |f| {
            f.step(0.5, f64::NAN)
        }),
        (
            "step past the stop time",
            Stepping,
            ERROR,
            Kind::Step,
            |f| f.step(0.5, 2e15),
        ),
        (
            "step too long to compute",
            Stepping,
            DISCARD,
            Kind::Step,
            |f| f.step(0.5, 1e12),
        ),
        // wavelength 0.74 m falling at 1 m/s: <= 0 before the step ends,
        // which the model refuses before it integrates.
        (
            "step whose extrapolated input leaves its range",
            FallingWavelength,
            ERROR,
            Kind::Step,
            |f| f.step(0.5, 1.0),
        ),
        (
            "step before initialization",
            Instantiated,
            ERROR,
            Kind::Step,
            |f| f.step(0.0, 0.01),
        ),
        (
            "exit initialization with an impossible head",
            BadHead,
            ERROR,
            Kind::Mutation,
            |f| f.exit(),
        ),
        (
            "enter initialization twice",
            Initialization,
            ERROR,
            Kind::Mutation,
            |f| f.enter(),
        ),
        (
            "setup after initialization",
            Stepping,
            ERROR,
            Kind::Mutation,
            |f| f.setup(0.0, None),
        ),
        (
            "setup with stop before start",
            Instantiated,
            ERROR,
            Kind::Mutation,
            |f| f.setup(5.0, Some(1.0)),
        ),
        (
            "exit before enter",
            Instantiated,
            ERROR,
            Kind::Mutation,
            |f| f.exit(),
        ),
        (
            "terminate before initialization",
            Instantiated,
            ERROR,
            Kind::Mutation,
            |f| {
                // SAFETY: live instance.
                unsafe { x::fmi2Terminate(f.c) }
            },
        ),
        ("cancel step", Stepping, ERROR, Kind::Mutation, |f| {
            // SAFETY: live instance.
            unsafe { x::fmi2CancelStep(f.c) }
        }),
        ("unknown status kind", Stepping, DISCARD, Kind::Query, |f| {
            let mut s = OK;
            // SAFETY: live instance, writable output.
            unsafe { x::fmi2GetStatus(f.c, 77, &mut s) }
        }),
        ("unknown log category", Stepping, ERROR, Kind::Query, |f| {
            // SAFETY: one valid string.
            unsafe { x::fmi2SetDebugLogging(f.c, 1, 1, &c"noSuchCategory".as_ptr()) }
        }),
        ("deserialize garbage", Stepping, ERROR, Kind::Query, |f| {
            f.restore(&[0x5a; 300]).0
        }),
        (
            "deserialize a truncated state",
            Stepping,
            ERROR,
            Kind::Query,
            |f| {
                let b = f.state().bytes;
                f.restore(&b[..b.len() - 1]).0
            },
        ),
        (
            "deserialize a bit-flipped state",
            Initialization,
            ERROR,
            Kind::Query,
            |f| {
                let mut b = f.state().bytes;
                b[40] ^= 4;
                f.restore(&b).0
            },
        ),
        (
            "set a NULL FMU state",
            Stepping,
            ERROR,
            Kind::Mutation,
            |f| {
                // SAFETY: NULL is refused.
                unsafe { x::fmi2SetFMUstate(f.c, ptr::null_mut()) }
            },
        ),
        (
            "set an instance as an FMU state",
            Stepping,
            ERROR,
            Kind::Mutation,
            |f| {
                // SAFETY: an instance pointer carries the instance tag, not the
                // state tag, and is refused.
                unsafe { x::fmi2SetFMUstate(f.c, f.c.cast()) }
            },
        ),
        (
            "NULL arrays with a count",
            Stepping,
            ERROR,
            Kind::Mutation,
            |f| {
                // SAFETY: NULL arrays are refused, not read.
                unsafe { x::fmi2SetReal(f.c, ptr::null(), 3, ptr::null()) }
            },
        ),
    ]
}

#[test]
fn after_any_failed_call_the_state_is_byte_identical_to_before() {
    let calls = failing_calls();
    for (name, at, expected, kind, call) in &calls {
        let f = fish_at(*at);
        let before = f.state();
        let st = call(&f);
        let after = f.state();
        assert_eq!(st, *expected, "{name}: {:?}", f.messages());
        assert!(
            check_call(name, *kind, st, &before, &after),
            "{name}: compared"
        );
        // The importer gets a reason for every failure.
        assert!(!f.messages().is_empty(), "{name}: logged");
    }
    // Every kind of failure docs/HARDENING.md (section 4) names is in the list.
    assert!(calls.len() >= 30);
}

/// After a failure, the state saved before it brings the instance back,
/// and the run continues bitwise as if the failure had not happened.
#[test]
fn a_saved_state_undoes_any_failure_bitwise() {
    let reference = fish_at(At::Stepping);
    let mut expected = Vec::new();
    for k in 0..20 {
        assert_eq!(reference.step(0.5 + k as f64 * 0.01, 0.01), OK);
        expected.push(Serialized {
            bytes: reference
                .outputs()
                .iter()
                .flat_map(|y| y.to_le_bytes())
                .collect(),
        });
    }
    for (name, at, _, _, call) in failing_calls().iter().filter(|c| c.1 == At::Stepping) {
        let f = fish_at(*at);
        let saved = f.state();
        let _ = call(&f);
        assert_eq!(f.restore(&saved.bytes), (OK, OK), "{name}");
        // The input derivative set before the failure is part of the state.
        let got: Vec<Serialized> = (0..20)
            .map(|k| {
                assert_eq!(f.step(0.5 + k as f64 * 0.01, 0.01), OK, "{name}");
                Serialized {
                    bytes: f.outputs().iter().flat_map(|y| y.to_le_bytes()).collect(),
                }
            })
            .collect();
        assert_eq!(got, expected, "{name}: the run after restoring");
    }
}

/// A well-formed serialized state (valid checksum) whose values the FMU
/// would refuse through fmi2SetReal is refused by fmi2DeSerializeFMUstate
/// too: otherwise a forged or damaged state could smuggle in, say, an
/// internal step of 1e-300 s (a step that never ends) or a NaN input.
#[test]
fn serialized_states_with_values_the_fmu_refuses_are_refused() {
    let f = fish_at(At::Stepping);
    let good = f.state().bytes;
    assert_eq!(f.restore(&good), (OK, OK), "the unmodified state");
    let forge = |vr: u32, v: f64| {
        let mut b = good.clone();
        let at = real_offset::<FishSlave>(vr);
        b[at..at + 8].copy_from_slice(&v.to_le_bytes());
        fix_crc(&mut b);
        b
    };
    // The offset is right: an in-range value is accepted and read back.
    let g = Fmu::new("fish");
    assert_eq!(g.restore(&forge(Var::Tbf.vr(), 2.5)), (OK, OK));
    assert_eq!(g.real(Var::Tbf.vr()), 2.5);
    for (vr, v) in [
        (Var::InternalStep.vr(), 1e-300),
        (Var::InternalStep.vr(), f64::NAN),
        (Var::Tbf.vr(), f64::NAN),
        (Var::Tbf.vr(), -1.0),
        (Var::Wavelength.vr(), 0.0),
        (Var::Ballast.vr(), f64::INFINITY),
        (Var::BodyMass.vr(), 1e6),
    ] {
        let name = fish::table::MODEL_INFO.variables[vr as usize].name;
        let g = Fmu::new("fish");
        let (d, _) = g.restore(&forge(vr, v));
        assert_eq!(d, ERROR, "{name} = {v:e} in a serialized state");
        assert!(g.logged(name), "{name}: {:?}", g.messages());
    }
}

/// The optional times of a serialized state (tolerance, stop time) have one
/// encoding each: "absent" with non-zero bits is refused, so that every
/// accepted state serializes back to the bytes it was read from.
#[test]
fn absent_optional_times_with_stray_bits_are_refused() {
    let f = Fmu::new("fish");
    assert_eq!(f.setup(0.0, None), OK);
    let good = f.state().bytes;
    // Tolerance: flag at payload offset 2 + 3 * 8, its f64 after it.
    let flag = real_offset::<FishSlave>(0) - 4 - 2 * 9;
    assert_eq!(good[flag], 0, "no tolerance was given");
    let mut b = good.clone();
    b[flag + 3] = 0x40;
    fix_crc(&mut b);
    assert_eq!(f.restore(&b).0, ERROR);
    assert_eq!(f.restore(&good), (OK, OK));
}

/// An instance stepping 10 ms at a time with an adaptive integrator
/// (rtol 1e-5, `max_step` 10 ms: a setting of examples/step_study.rs),
/// DOPRI5, or the one the boolean parameter `select` names (ROS34PW2 with
/// `implicit_servos`, DOP853 with `high_order`), after 0.3 s.
fn adaptive_fish(select: Option<Var>) -> Fmu {
    let f = Fmu::new("fish");
    assert_eq!(
        f.set_real(&[Var::Tolerance.vr(), Var::MaxStep.vr()], &[1e-5, 0.01]),
        OK
    );
    if let Some(var) = select {
        assert_eq!(f.set_boolean(&[var.vr()], &[1]), OK);
    }
    f.init(0.0);
    for k in 0..30 {
        assert_eq!(f.step(k as f64 * 0.01, 0.01), OK);
    }
    f
}

/// The outputs' bits after each of 20 more steps of 10 ms from 0.3 s.
fn continue_bits(f: &Fmu) -> Vec<u64> {
    (0..20)
        .flat_map(|k| {
            assert_eq!(
                f.step(0.3 + k as f64 * 0.01, 0.01),
                OK,
                "{:?}",
                f.messages()
            );
            f.outputs().into_iter().map(f64::to_bits)
        })
        .collect()
}

/// The step an adaptive integrator carries from one fmi2DoStep to the next
/// is part of the FMU state (src/slave.rs, version 4: the last 9 bytes of
/// the payload, a flag and the step): a state saved and restored in another
/// instance continues bit for bit, with DOPRI5, ROS34PW2 and DOP853, and the
/// proposal in it matters (another valid proposal continues differently).
/// A proposal that is not finite or negative, or a bad flag, is refused.
#[test]
fn an_adaptive_integrators_state_continues_bit_for_bit() {
    for select in [None, Some(Var::ImplicitServos), Some(Var::HighOrder)] {
        let implicit = format!("{select:?}");
        let a = adaptive_fish(select);
        let saved = a.state().bytes;
        let expected = continue_bits(&a);
        let b = Fmu::new("fish");
        assert_eq!(b.restore(&saved), (OK, OK), "implicit {implicit}");
        assert_eq!(continue_bits(&b), expected, "implicit {implicit}");
        // The proposal: flag 1, then a step within max_step.
        let at = saved.len() - 4 - 9;
        assert_eq!(saved[at], 1, "a proposal is saved");
        let h = f64::from_le_bytes(saved[at + 1..at + 9].try_into().unwrap());
        assert!(h > 0.0 && h <= 0.01, "{h}");
        let forge = |flag: u8, v: f64| {
            let mut bytes = saved.clone();
            bytes[at] = flag;
            bytes[at + 1..at + 9].copy_from_slice(&v.to_le_bytes());
            fix_crc(&mut bytes);
            bytes
        };
        let other = Fmu::new("fish");
        assert_eq!(other.restore(&forge(1, 0.5 * h)), (OK, OK));
        assert_ne!(continue_bits(&other), expected, "implicit {implicit}");
        for (flag, v) in [(1, f64::NAN), (1, f64::INFINITY), (1, -1e-3), (2, h)] {
            let g = Fmu::new("fish");
            let (d, _) = g.restore(&forge(flag, v));
            assert_eq!(d, ERROR, "flag {flag}, proposal {v:e}");
            assert!(
                g.logged("step proposal") || g.logged("step-proposal flag"),
                "{:?}",
                g.messages()
            );
        }
    }
}
