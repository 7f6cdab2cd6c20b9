//! The fuzz driver of fish.fmu's FMI 3.0 C ABI (fish_fmi3.fmu), shared by
//! the libFuzzer target (`tests/fuzz/fuzz_targets/fmi3_calls.rs`) and the
//! replay test in the normal test suite (`tests/hardening_fuzz_fmi3.rs`).
//!
//! The fish's cdylib exports FMI 2.0 or FMI 3.0 (`FISH_FMI=3`), so this
//! driver calls the functions the `fmi3*` exports are one-line calls of:
//! `fmi_layer::fmi3::ffi::<function>::<FishSlave>`, with the same raw
//! pointers. [`run`] reads an input as a little program: each step takes an
//! opcode byte and the bytes of its arguments, and makes one or more FMI
//! 3.0 calls with them on a Co-Simulation or a Model Exchange instance:
//! value references in and out of range (the independent variable `time`
//! one past the table included), nValues unequal to nValueReferences, NaN,
//! infinities and values just outside [min, max], the types without
//! variables, any call in any state, step sizes zero, negative, tiny and
//! huge, communication points off the instance's time, Model Exchange
//! times and states anywhere, FMU states got, set (also into the other
//! instance), freed, serialized and deserialized from truncated or
//! bit-flipped buffers, NULL arrays with non-zero counts, NULL output
//! pointers, the functions the FMU does not provide, instantiation with a
//! wrong token, with event mode, without a logger.
//!
//! Around every call it checks, and panics (a crash for libFuzzer)
//! otherwise: no call returns fmi3Fatal (a caught panic) or a status above
//! fmi3Error; after fmi3Error or fmi3Discard the serialized FMU state is
//! byte-identical to the one before except for the state-machine state and
//! the last step status (`fmi_layer::testing::state_check`, as for FMI
//! 2.0); queries that succeed change nothing; a deserialized state
//! serializes back to its bytes; after a successful fmi3DoStep every
//! Float64 output is finite and lastSuccessfulTime is the end of the step;
//! every message reaches the logger as two valid strings and names FMI 3.0
//! functions only (no "fmi2").

#![allow(dead_code)]

#[path = "input.rs"]
pub mod input;

use std::ffi::{CStr, c_void};
use std::ptr;

use fish::slave::FishSlave;
use fish::table::MODEL_INFO;
use fmi_layer::fmi_sys::fmi2::fmi2Status;
use fmi_layer::fmi_sys::fmi3::*;
use fmi_layer::fmi3::ffi as f;
use fmi_layer::fmi3::fmi3_vr;
use fmi_layer::fmi3::instance::time_vr;
use fmi_layer::guid::guid_of;
use fmi_layer::testing::floats::{next_down, next_up};
use fmi_layer::testing::state_check::{Kind, Serialized, check_call};
use fmi_layer::variables::{Causality, VarType};
use input::Input;

type S = FishSlave;

const OK: fmi3Status = fmi3Status_fmi3OK;
const DISCARD: fmi3Status = fmi3Status_fmi3Discard;
const ERROR: fmi3Status = fmi3Status_fmi3Error;

/// Simulated seconds of fmi3DoStep an input may spend in all.
const TIME_BUDGET: f64 = 0.5;

/// What a run did, for the replay test's checks that the inputs reach the
/// outcomes the properties are about.
#[derive(Debug, Default, Clone, Copy)]
pub struct Stats {
    pub calls: u64,
    pub errors: u64,
    pub discards: u64,
    pub steps_ok: u64,
    pub me_evaluations: u64,
    pub deserialized: u64,
    pub deserialize_refused: u64,
    pub state_checks: u64,
}

impl Stats {
    pub fn add(&mut self, o: &Stats) {
        self.calls += o.calls;
        self.errors += o.errors;
        self.discards += o.discards;
        self.steps_ok += o.steps_ok;
        self.me_evaluations += o.me_evaluations;
        self.deserialized += o.deserialized;
        self.deserialize_refused += o.deserialize_refused;
        self.state_checks += o.state_checks;
    }
}

/// The importer's logMessage: reads both strings (AddressSanitizer sees a
/// bad one) and checks that the message names FMI 3.0 functions only.
unsafe extern "C" fn log_message(
    _env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    assert!(status <= fmi3Status_fmi3Fatal, "status {status}");
    assert!(!category.is_null() && !message.is_null(), "NULL string");
    // SAFETY: the layer passes NUL-terminated strings valid for the call.
    let (c, m) = unsafe { (CStr::from_ptr(category), CStr::from_ptr(message)) };
    std::hint::black_box(c.to_bytes().len());
    let m = m.to_string_lossy();
    assert!(!m.contains("fmi2"), "an FMI 3.0 message names FMI 2.0: {m}");
}

/// This driver's readers of the input ([`input::Input`] has the bytes).
impl Input<'_> {
    /// Any number: a special value, raw bits, or any magnitude.
    fn real(&mut self) -> Option<f64> {
        const SPECIAL: [f64; 12] = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.0,
            -0.0,
            1e300,
            -1.0,
            1.0,
            1e-9,
            1e12,
            f64::MIN_POSITIVE,
            5e-324,
        ];
        let sel = self.u8()?;
        Some(match sel % 4 {
            0 => SPECIAL[usize::from(sel / 4) % SPECIAL.len()],
            1 => f64::from_le_bytes(self.bytes(8)?.try_into().ok()?),
            _ => {
                let m = f64::from(self.u16()?) / 6553.5 - 5.0;
                let e = i32::from(self.u8()? % 21) - 10;
                m * 10f64.powi(e)
            }
        })
    }

    /// A value for variable `vr` (FMI 3.0 value reference): mostly in or
    /// at the edge of its range.
    fn real_for(&mut self, vr: u32) -> Option<f64> {
        let range = vr
            .checked_sub(fmi3_vr(0))
            .and_then(|k| MODEL_INFO.variables.get(k as usize))
            .and_then(|v| v.min.zip(v.max));
        let Some((min, max)) = range else {
            return self.real();
        };
        let sel = self.u8()?;
        Some(match sel % 8 {
            0 => min,
            1 => max,
            2 => next_down(min),
            3 => next_up(max),
            4..=6 => min + (max - min) * f64::from(self.u8()?) / 255.0,
            _ => self.real()?,
        })
    }

    /// A value reference (FMI 3.0's: the table's plus one): mostly a
    /// variable of the fish or `time`.
    fn vr(&mut self) -> Option<u32> {
        let n = MODEL_INFO.variables.len() as u32;
        let b = self.u8()?;
        Some(match b {
            0..=229 => fmi3_vr(u32::from(b) % n),
            230..=239 => time_vr::<S>(),
            240 => time_vr::<S>() + 1,
            241 => u32::MAX,
            // Below the table: FMI 3.0's value references start at 1.
            242 => 0,
            _ => self.u32()?,
        })
    }

    /// An input or tunable parameter of type `t`, mostly (what a set in
    /// Step or Event Mode may change).
    fn settable(&mut self, t: VarType) -> Option<u32> {
        let b = self.u8()?;
        let of: Vec<u32> = (0u32..)
            .zip(MODEL_INFO.variables)
            .filter(|(_, v)| v.var_type == t)
            .filter(|(_, v)| matches!(v.causality, Causality::Input | Causality::Parameter))
            .map(|(vr, _)| fmi3_vr(vr))
            .collect();
        if b < 200 && !of.is_empty() {
            return Some(of[usize::from(b) % of.len()]);
        }
        self.vr()
    }
}

/// One instance and what the driver knows of it.
struct Slot {
    c: fmi3Instance,
    me: bool,
    /// The time of the last successful step (Co-Simulation).
    t: f64,
}

struct Driver {
    slots: [Option<Slot>; 2],
    states: [fmi3FMUState; 3],
    spent: f64,
    stats: Stats,
    nx: usize,
}

fn token() -> std::ffi::CString {
    std::ffi::CString::new(guid_of::<S>()).expect("a GUID has no NUL")
}

/// Checks a status: never Fatal, never beyond Error.
fn status_ok(name: &str, st: fmi3Status) -> fmi3Status {
    assert!(
        st <= ERROR,
        "{name} returned {st} (fmi3Fatal is a caught panic)"
    );
    st
}

impl Driver {
    fn new() -> Self {
        Driver {
            slots: [None, None],
            states: [ptr::null_mut(); 3],
            spent: 0.0,
            stats: Stats::default(),
            nx: fmi_layer::model_exchange::number_of_states(&MODEL_INFO),
        }
    }

    fn instantiate(&mut self, k: usize, me: bool, how: u8) {
        self.free(k);
        let tok = token();
        let wrong = c"{00000000-0000-0000-0000-000000000000}";
        let (t, event, logger) = match how % 6 {
            0 => (wrong.as_ptr(), false, true),
            1 => (tok.as_ptr(), true, true),
            2 => (tok.as_ptr(), false, false),
            _ => (tok.as_ptr(), false, true),
        };
        let log: fmi3LogMessageCallback = if logger { Some(log_message) } else { None };
        // SAFETY: valid strings for the call; the callback lives forever.
        let c = unsafe {
            if me {
                f::instantiate_model_exchange::<S>(
                    c"fuzz".as_ptr(),
                    t,
                    ptr::null(),
                    false,
                    how & 0x40 != 0,
                    ptr::null_mut::<c_void>(),
                    log,
                )
            } else {
                f::instantiate_co_simulation::<S>(
                    c"fuzz".as_ptr(),
                    t,
                    ptr::null(),
                    false,
                    how & 0x40 != 0,
                    event,
                    how & 0x80 != 0,
                    ptr::null_mut::<c_void>(),
                    log,
                )
            }
        };
        let refused = how % 6 == 0 || (how % 6 == 1 && !me);
        assert_eq!(c.is_null(), refused, "instantiate (how {how}, me {me})");
        if !c.is_null() {
            self.slots[k] = Some(Slot { c, me, t: 0.0 });
        }
    }

    fn free(&mut self, k: usize) {
        if let Some(s) = self.slots[k].take() {
            for st in &mut self.states {
                if !st.is_null() {
                    // SAFETY: a live instance and one of its states.
                    let r = unsafe { f::free_fmu_state::<S>(s.c, st) };
                    assert_eq!(r, OK, "fmi3FreeFMUState");
                }
            }
            // SAFETY: a live instance, freed once.
            unsafe { f::free_instance::<S>(s.c) };
        }
    }

    /// The instance's serialized state (fmi3GetFMUState, then serialize).
    fn snapshot(&self, c: fmi3Instance) -> Serialized {
        let mut s: fmi3FMUState = ptr::null_mut();
        // SAFETY: a live instance; a NULL slot for a new state.
        let st = unsafe { f::get_fmu_state::<S>(c, &mut s) };
        assert_eq!(st, OK, "fmi3GetFMUState is legal in every live state");
        let bytes = serialize(c, s);
        // SAFETY: the state just made.
        let st = unsafe { f::free_fmu_state::<S>(c, &mut s) };
        assert_eq!(st, OK);
        bytes
    }

    /// Runs `call` on instance `k` between two snapshots and checks them.
    fn checked(
        &mut self,
        k: usize,
        name: &str,
        kind: Kind,
        call: impl FnOnce(fmi3Instance) -> fmi3Status,
    ) -> Option<fmi3Status> {
        let c = self.slots[k].as_ref()?.c;
        let before = self.snapshot(c);
        let st = status_ok(name, call(c));
        let after = self.snapshot(c);
        // The FMI 3.0 statuses are FMI 2.0's, fmi3OK to fmi3Error.
        if check_call(name, kind, st as fmi2Status, &before, &after) {
            self.stats.state_checks += 1;
        }
        self.stats.calls += 1;
        match st {
            ERROR => self.stats.errors += 1,
            DISCARD => self.stats.discards += 1,
            _ => {}
        }
        Some(st)
    }

    fn step(&mut self, k: usize, input: &mut Input) -> Option<()> {
        let sel = input.u8()?;
        let t0 = self.slots[k].as_ref()?.t;
        let h = match sel % 8 {
            0 => 0.0,
            1 => -0.01,
            2 => f64::NAN,
            3 => 1e12,
            4 => 1e-9,
            _ => [0.001, 0.01, 0.02][usize::from(sel / 8) % 3],
        };
        let t = if sel & 0x80 != 0 { t0 + 0.5 } else { t0 };
        if h > 0.0 && h < 1.0 && self.spent + h > TIME_BUDGET {
            return None;
        }
        let null_outputs = sel & 0x40 != 0 && sel % 8 == 7;
        let (mut e, mut term, mut early, mut last) = (true, true, true, f64::NAN);
        let st = self.checked(k, "fmi3DoStep", Kind::Step, |c| {
            // SAFETY: a live instance; the outputs valid or NULL.
            unsafe {
                if null_outputs {
                    f::do_step::<S>(
                        c,
                        t,
                        h,
                        false,
                        ptr::null_mut(),
                        &mut term,
                        &mut early,
                        &mut last,
                    )
                } else {
                    f::do_step::<S>(c, t, h, false, &mut e, &mut term, &mut early, &mut last)
                }
            }
        })?;
        if st == OK {
            self.spent += h;
            self.stats.steps_ok += 1;
            assert!(!e && !term && !early, "fmi3DoStep flags");
            assert_eq!(last, t + h, "lastSuccessfulTime");
            if let Some(s) = self.slots[k].as_mut() {
                s.t = t + h;
            }
            let outputs: Vec<u32> = (0u32..)
                .zip(MODEL_INFO.variables)
                .filter(|(_, v)| v.causality == Causality::Output && v.var_type == VarType::Real)
                .map(|(vr, _)| fmi3_vr(vr))
                .collect();
            let mut y = vec![f64::NAN; outputs.len()];
            let c = self.slots[k].as_ref()?.c;
            // SAFETY: a live instance and arrays of the given lengths.
            let g = unsafe {
                f::get_float64::<S>(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr(), y.len())
            };
            assert_eq!(g, OK, "get the outputs after a step");
            assert!(
                y.iter().all(|v| v.is_finite()),
                "finite outputs after a step"
            );
        }
        Some(())
    }

    fn op(&mut self, input: &mut Input) -> Option<()> {
        let code = input.u8()?;
        let k = usize::from(code >> 7);
        match code & 0x7f {
            0..=3 => {
                let how = input.u8()?;
                self.instantiate(k, code & 1 == 1, how);
            }
            4 => self.free(k),
            5 | 6 => {
                let tol = if input.u8()? & 1 == 1 {
                    Some(input.real()?)
                } else {
                    None
                };
                let start = if input.u8()? < 200 {
                    0.0
                } else {
                    input.real()?
                };
                let stop = if input.u8()? & 1 == 1 {
                    Some(input.real()?)
                } else {
                    None
                };
                let st = self.checked(k, "fmi3EnterInitializationMode", Kind::Mutation, |c| {
                    // SAFETY: a live instance.
                    unsafe {
                        f::enter_initialization_mode::<S>(
                            c,
                            tol.is_some(),
                            tol.unwrap_or(0.0),
                            start,
                            stop.is_some(),
                            stop.unwrap_or(0.0),
                        )
                    }
                });
                if st == Some(OK)
                    && let Some(s) = self.slots[k].as_mut()
                {
                    s.t = start;
                }
            }
            7 | 8 => {
                // SAFETY: a live instance (in the closure).
                self.checked(
                    k,
                    "fmi3ExitInitializationMode",
                    Kind::Mutation,
                    |c| unsafe { f::exit_initialization_mode::<S>(c) },
                );
            }
            9 => {
                // SAFETY: a live instance.
                self.checked(k, "fmi3Terminate", Kind::Mutation, |c| unsafe {
                    f::terminate::<S>(c)
                });
            }
            10 => {
                // SAFETY: a live instance.
                self.checked(k, "fmi3Reset", Kind::Mutation, |c| unsafe {
                    f::reset::<S>(c)
                });
                if let Some(s) = self.slots[k].as_mut() {
                    s.t = 0.0;
                }
            }
            11..=20 => self.step(k, input)?,
            21..=24 => {
                let n = usize::from(input.u8()? % 4);
                let mut vrs = Vec::with_capacity(n);
                for _ in 0..n {
                    vrs.push(input.vr()?);
                }
                let n_values = if input.u8()? < 230 { n } else { n + 1 };
                let mut out = vec![0.0; n_values];
                let null = input.u8()? == 255;
                self.checked(k, "fmi3GetFloat64", Kind::Query, |c| {
                    let p = if null {
                        ptr::null_mut()
                    } else {
                        out.as_mut_ptr()
                    };
                    // SAFETY: a live instance; arrays of the given lengths or NULL.
                    unsafe { f::get_float64::<S>(c, vrs.as_ptr(), vrs.len(), p, n_values) }
                });
            }
            25..=32 => {
                let n = usize::from(input.u8()? % 3) + 1;
                let mut vrs = Vec::with_capacity(n);
                let mut vals = Vec::with_capacity(n);
                for _ in 0..n {
                    let vr = input.settable(VarType::Real)?;
                    vrs.push(vr);
                    vals.push(input.real_for(vr)?);
                }
                let n_values = if input.u8()? < 240 { n } else { n - 1 };
                self.checked(k, "fmi3SetFloat64", Kind::Mutation, |c| {
                    // SAFETY: a live instance; arrays of at least the given lengths.
                    unsafe {
                        f::set_float64::<S>(c, vrs.as_ptr(), vrs.len(), vals.as_ptr(), n_values)
                    }
                });
            }
            33 | 34 => {
                let vr = input.vr()?;
                let v = input.u8()? & 1 == 1;
                if code & 1 == 1 {
                    // SAFETY: a live instance; one element each.
                    self.checked(k, "fmi3SetBoolean", Kind::Mutation, |c| unsafe {
                        f::set_boolean::<S>(c, &vr, 1, &v, 1)
                    });
                } else {
                    let mut out = false;
                    // SAFETY: as above.
                    self.checked(k, "fmi3GetBoolean", Kind::Query, |c| unsafe {
                        f::get_boolean::<S>(c, &vr, 1, &mut out, 1)
                    });
                }
            }
            35 => {
                let vr = input.vr()?;
                let mut out = 0i32;
                // SAFETY: a live instance; one element each.
                self.checked(k, "fmi3GetInt32", Kind::Query, |c| unsafe {
                    f::get_int32::<S>(c, &vr, 1, &mut out, 1)
                });
            }
            36 => {
                let vr = input.vr()?;
                let mut out: fmi3String = ptr::null();
                // SAFETY: a live instance; one element each.
                self.checked(k, "fmi3GetString", Kind::Query, |c| unsafe {
                    f::get_string::<S>(c, &vr, 1, &mut out, 1)
                });
            }
            37 | 38 => {
                let nvr = usize::from(input.u8()? % 2);
                let vr = input.vr()?;
                let mut out = [0i8; 2];
                let name = if code & 1 == 1 {
                    "fmi3GetInt8"
                } else {
                    "fmi3SetInt8"
                };
                let kind = if code & 1 == 1 {
                    Kind::Query
                } else {
                    Kind::Mutation
                };
                self.checked(k, name, kind, |c| {
                    // SAFETY: a live instance; arrays of at least nvr elements.
                    unsafe {
                        if code & 1 == 1 {
                            f::get_int8::<S>(c, &vr, nvr, out.as_mut_ptr(), nvr)
                        } else {
                            f::set_int8::<S>(c, &vr, nvr, out.as_ptr(), nvr)
                        }
                    }
                });
            }
            // NULL arrays with non-zero counts.
            39 => {
                // SAFETY: a live instance; NULL arrays are checked by the layer.
                self.checked(k, "fmi3GetFloat64", Kind::Query, |c| unsafe {
                    f::get_float64::<S>(c, ptr::null(), 2, ptr::null_mut(), 2)
                });
            }
            // Model Exchange.
            40 => {
                let (mut a, mut b, mut d, mut e, mut g, mut t) =
                    (false, false, false, false, false, 0.0);
                // SAFETY: a live instance; valid outputs.
                self.checked(k, "fmi3UpdateDiscreteStates", Kind::Mutation, |c| unsafe {
                    f::update_discrete_states::<S>(
                        c, &mut a, &mut b, &mut d, &mut e, &mut g, &mut t,
                    )
                });
            }
            41 => {
                // SAFETY: a live instance.
                self.checked(
                    k,
                    "fmi3EnterContinuousTimeMode",
                    Kind::Mutation,
                    |c| unsafe { f::enter_continuous_time_mode::<S>(c) },
                );
            }
            42 => {
                // SAFETY: a live instance.
                self.checked(k, "fmi3EnterEventMode", Kind::Mutation, |c| unsafe {
                    f::enter_event_mode::<S>(c)
                });
            }
            43 | 44 => {
                let t = if input.u8()? < 200 {
                    f64::from(input.u8()?) / 100.0
                } else {
                    input.real()?
                };
                // SAFETY: a live instance.
                self.checked(k, "fmi3SetTime", Kind::Mutation, |c| unsafe {
                    f::set_time::<S>(c, t)
                });
            }
            45 | 46 => {
                let n = if input.u8()? < 240 {
                    self.nx
                } else {
                    self.nx + 1
                };
                let mut x = vec![0.0; n];
                let mut out = vec![0.0; n];
                let c = self.slots[k].as_ref()?.c;
                // SAFETY: a live instance; `out` has n elements.
                let got = unsafe { f::get_continuous_states::<S>(c, out.as_mut_ptr(), n) };
                if got == OK {
                    x.copy_from_slice(&out);
                }
                let i = usize::from(input.u8()?) % n;
                x[i] += input.real()? * 1e-3;
                // SAFETY: a live instance; `x` has n elements.
                self.checked(k, "fmi3SetContinuousStates", Kind::Mutation, |c| unsafe {
                    f::set_continuous_states::<S>(c, x.as_ptr(), n)
                });
            }
            47..=50 => {
                let n = if input.u8()? < 240 {
                    self.nx
                } else {
                    self.nx - 1
                };
                let mut out = vec![0.0; n];
                let which = code % 4;
                let name = [
                    "fmi3GetContinuousStateDerivatives",
                    "fmi3GetContinuousStates",
                    "fmi3GetNominalsOfContinuousStates",
                    "fmi3GetEventIndicators",
                ][usize::from(which)];
                // Every one of these is a query: it changes no byte of
                // the serialized state (the fish's derivatives at the time
                // of fmi3SetTime used to leave the model's clock there;
                // fixed, docs/HARDENING.md, bug 5).
                let kind = Kind::Query;
                let st = self.checked(k, name, kind, |c| {
                    // SAFETY: a live instance; `out` has n elements.
                    unsafe {
                        match which {
                            0 => f::get_continuous_state_derivatives::<S>(c, out.as_mut_ptr(), n),
                            1 => f::get_continuous_states::<S>(c, out.as_mut_ptr(), n),
                            2 => f::get_nominals_of_continuous_states::<S>(c, out.as_mut_ptr(), n),
                            _ => f::get_event_indicators::<S>(c, out.as_mut_ptr(), 0),
                        }
                    }
                })?;
                if st == OK && which == 0 {
                    self.stats.me_evaluations += 1;
                    assert!(out.iter().all(|v| v.is_finite()), "finite derivatives");
                }
            }
            51 => {
                let (mut enter, mut term) = (false, false);
                // SAFETY: a live instance; valid outputs.
                self.checked(
                    k,
                    "fmi3CompletedIntegratorStep",
                    Kind::Mutation,
                    |c| unsafe {
                        f::completed_integrator_step::<S>(c, true, &mut enter, &mut term)
                    },
                );
            }
            // FMU states.
            52 | 53 => {
                let j = usize::from(input.u8()? % 3);
                let c = self.slots[k].as_ref()?.c;
                let mut st = self.states[j];
                // SAFETY: a live instance; the slot NULL or a state of this FMU.
                let r = status_ok("fmi3GetFMUState", unsafe {
                    f::get_fmu_state::<S>(c, &mut st)
                });
                assert_eq!(r, OK, "fmi3GetFMUState");
                self.states[j] = st;
            }
            54 | 55 => {
                let j = usize::from(input.u8()? % 3);
                let s = self.states[j];
                if s.is_null() {
                    return Some(());
                }
                // SAFETY: a live instance and a live state.
                let st = self.checked(k, "fmi3SetFMUState", Kind::Mutation, |c| unsafe {
                    f::set_fmu_state::<S>(c, s)
                })?;
                if st == OK {
                    let c = self.slots[k].as_ref()?.c;
                    assert_eq!(
                        self.snapshot(c),
                        serialize(c, s),
                        "fmi3SetFMUState restores the state"
                    );
                }
            }
            56 => {
                let j = usize::from(input.u8()? % 3);
                let c = self.slots[k].as_ref()?.c;
                let mut s = self.states[j];
                // SAFETY: a live instance; the slot NULL or a state of this FMU.
                let r = unsafe { f::free_fmu_state::<S>(c, &mut s) };
                assert_eq!(r, OK, "fmi3FreeFMUState");
                assert!(s.is_null());
                self.states[j] = s;
            }
            57 | 58 => {
                let j = usize::from(input.u8()? % 3);
                let s = self.states[j];
                let c = self.slots[k].as_ref()?.c;
                if s.is_null() {
                    return Some(());
                }
                let mut bytes = serialize(c, s).bytes;
                let original = bytes.clone();
                let how = input.u8()?;
                let len = bytes.len();
                match how % 4 {
                    0 => {}
                    1 => bytes.truncate(usize::from(how) % len),
                    2 => {
                        let at = usize::from(input.u16()?) % len;
                        bytes[at] ^= 1 << (how % 8);
                    }
                    _ => bytes.push(how),
                }
                let mut back: fmi3FMUState = ptr::null_mut();
                // SAFETY: a live instance; a buffer of its length; a NULL slot.
                let r = status_ok("fmi3DeserializeFMUState", unsafe {
                    f::deserialize_fmu_state::<S>(c, bytes.as_ptr(), bytes.len(), &mut back)
                });
                if r == OK {
                    self.stats.deserialized += 1;
                    // Bytes after the checksum are ignored (a padded buffer
                    // reads as the state it holds).
                    let expected = if how % 4 == 3 { &original } else { &bytes };
                    assert_eq!(
                        &serialize(c, back).bytes,
                        expected,
                        "a deserialized state serializes back"
                    );
                    // SAFETY: the state just made.
                    let fr = unsafe { f::free_fmu_state::<S>(c, &mut back) };
                    assert_eq!(fr, OK);
                } else {
                    self.stats.deserialize_refused += 1;
                    assert!(back.is_null(), "a refused buffer makes no state");
                    // The refusal moved the instance to Error; reset it.
                    // SAFETY: a live instance.
                    let rr = unsafe { f::reset::<S>(c) };
                    assert_eq!(rr, OK);
                    if let Some(s) = self.slots[k].as_mut() {
                        s.t = 0.0;
                    }
                }
            }
            // What the FMU does not provide, and calls never legal here.
            59 => {
                let which = input.u8()? % 5;
                let name = [
                    "fmi3EnterConfigurationMode",
                    "fmi3ExitConfigurationMode",
                    "fmi3EvaluateDiscreteStates",
                    "fmi3EnterStepMode",
                    "fmi3GetOutputDerivatives",
                ][usize::from(which)];
                self.checked(k, name, Kind::Query, |c| {
                    // SAFETY: a live instance.
                    unsafe {
                        match which {
                            0 => f::enter_configuration_mode::<S>(c),
                            1 => f::exit_configuration_mode::<S>(c),
                            2 => f::evaluate_discrete_states::<S>(c),
                            3 => f::enter_step_mode::<S>(c),
                            _ => f::get_output_derivatives::<S>(c),
                        }
                    }
                });
            }
            60 => {
                let cats = [
                    c"logAll".as_ptr(),
                    c"logCalls".as_ptr(),
                    c"noSuchCategory".as_ptr(),
                ];
                let n = usize::from(input.u8()? % 4);
                // SAFETY: a live instance; `cats` has at least n strings.
                self.checked(k, "fmi3SetDebugLogging", Kind::Query, |c| unsafe {
                    f::set_debug_logging::<S>(c, true, n.min(3), cats.as_ptr())
                });
            }
            61 => {
                let mut n = 0usize;
                let which = input.u8()? & 1;
                // SAFETY: a live instance; `n` writable.
                self.checked(k, "fmi3GetNumberOf...", Kind::Query, |c| unsafe {
                    let call = if which == 0 {
                        fmi_layer::fmi3::machine::Call3::GetNumberOfContinuousStates
                    } else {
                        fmi_layer::fmi3::machine::Call3::GetNumberOfEventIndicators
                    };
                    f::get_number_of::<S>(c, call, &mut n)
                });
            }
            _ => {}
        }
        Some(())
    }
}

/// Serializes the FMU state `s` through instance `c`.
fn serialize(c: fmi3Instance, s: fmi3FMUState) -> Serialized {
    let mut size = 0usize;
    // SAFETY: a live instance and state; `size` writable.
    let st = unsafe { f::serialized_fmu_state_size::<S>(c, s, &mut size) };
    assert_eq!(st, OK, "fmi3SerializedFMUStateSize of a live state");
    let mut bytes = vec![0u8; size];
    // SAFETY: a buffer of `size` bytes.
    let st = unsafe { f::serialize_fmu_state::<S>(c, s, bytes.as_mut_ptr(), size) };
    assert_eq!(
        st, OK,
        "fmi3SerializeFMUState into a buffer of the asked size"
    );
    Serialized { bytes }
}

impl Drop for Driver {
    fn drop(&mut self) {
        self.free(0);
        self.free(1);
    }
}

/// Runs one input; panics if a property fails.
pub fn run(data: &[u8]) -> Stats {
    let mut d = Driver::new();
    // Start with a Co-Simulation and a Model Exchange instance.
    d.instantiate(0, false, 3);
    d.instantiate(1, true, 3);
    let mut input = Input { data };
    while d.op(&mut input).is_some() {}
    d.stats
}

/// A pseudo-random input of `len` bytes from `seed` (SplitMix64).
pub fn random_input(seed: u64, len: usize) -> Vec<u8> {
    let mut x = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ 0x5bd1_e995;
    (0..len)
        .map(|_| {
            x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = x;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            (z ^ (z >> 31)) as u8
        })
        .collect()
}

/// Hand-written seeds: the normal sequences of both interfaces, with the
/// state calls and refusals among them.
pub fn seeds() -> Vec<Vec<u8>> {
    let me = 0x80u8;
    vec![
        // CS: initialize, steps of 10 ms, a state saved and restored,
        // serialized whole, truncated and bit-flipped, gets.
        vec![
            5, 0, 0, 0, 7, 12, 13, 12, 13, 12, 13, 12, 13, 52, 0, 12, 13, 54, 0, 12, 13, 57, 0, 0,
            57, 0, 1, 57, 0, 3, 57, 0, 2, 0, 0, 12, 13, 21, 3, 1, 2, 3, 0, 0, 21, 1, 230, 0, 0,
        ],
        // CS: sets of inputs in range, NaN, nValues wrong, time refused.
        vec![
            5, 0, 0, 0, 25, 0, 0, 4, 0, 0, 25, 0, 0, 0, 0, 250, 10, 25, 0, 230, 0, 0, 7, 12, 13,
            21, 2, 230, 0, 0, 0,
        ],
        // CS: steps refused (zero, negative, NaN, huge, off the time),
        // the absent types, what is not provided, logging, NULL arrays.
        vec![
            5, 0, 0, 0, 7, 11, 0, 10, 5, 0, 0, 0, 7, 11, 1, 10, 5, 0, 0, 0, 7, 11, 2, 10, 5, 0, 0,
            0, 7, 11, 3, 10, 5, 0, 0, 0, 7, 11, 0x85, 10, 5, 0, 0, 0, 7, 37, 1, 0, 38, 0, 5, 59, 0,
            10, 59, 1, 10, 59, 2, 10, 59, 3, 10, 59, 4, 60, 2, 60, 3, 39,
        ],
        // ME: initialize, event iteration, continuous time, time set,
        // derivatives, states perturbed, a completed step, event mode.
        vec![
            me | 5,
            0,
            0,
            0,
            me | 7,
            me | 40,
            me | 41,
            me | 43,
            0,
            10,
            me | 48,
            0,
            me | 45,
            0,
            0,
            28,
            me | 48,
            0,
            me | 51,
            me | 42,
            me | 40,
            me | 41,
            me | 49,
            0,
            me | 50,
            0,
            me | 47,
            0,
            me | 61,
            0,
            me | 61,
            1,
            me | 9,
        ],
        // ME: wrong modes, a wrong nx, a state into the other interface.
        vec![
            me | 45,
            0,
            0,
            28,
            me | 48,
            250,
            me | 10,
            me | 5,
            0,
            0,
            0,
            me | 7,
            me | 52,
            1,
            me | 41,
            me | 48,
            250,
            me | 10,
            me | 5,
            0,
            0,
            0,
            me | 7,
            me | 54,
            1,
            54,
            1,
            me | 57,
            1,
            1,
        ],
        // Instantiation: wrong token, event mode, no logger; remade.
        vec![
            0, 0, 0, 1, 0, 2, 1, 0, 1, 1, 1, 2, 5, 0, 0, 0, 7, 12, 13, 4, 0, 3,
        ],
    ]
}
