//! The fuzz driver of fish.fmu's C ABI, shared by the libFuzzer target
//! (`tests/fuzz/fuzz_targets/fmi2_calls.rs`) and the replay test that runs in
//! the normal test suite (`tests/hardening_fuzz.rs`).
//!
//! [`run`] reads an input as a little program: each step takes an opcode
//! byte and the bytes of its arguments, and makes one or more `fmi2*` calls
//! on the fish's exports (`fish::exports`) with them: value references in
//! and out of range, NaN, infinities, huge, negative and subnormal numbers,
//! zero, negative, huge and tiny step sizes, communication points off the
//! instance's time, any call in any state, FMU states got, set, freed,
//! serialized, and deserialized from truncated, bit-flipped, rewritten (with
//! a valid checksum) or random buffers, NULL arrays with non-zero counts,
//! two instances sharing states, instantiation with wrong arguments.
//!
//! Around every call it checks the hardening properties (docs/HARDENING.md) and
//! panics (a crash for libFuzzer) if one fails:
//! - no call returns fmi2Fatal (a caught panic) or a status outside
//!   fmi2OK..fmi2Error;
//! - **state never half-updated**: after a call that returns fmi2Error or
//!   fmi2Discard the instance's simulation state (fmi2GetFMUstate, then
//!   fmi2SerializeFMUstate) is byte-identical to the one before the call,
//!   except for the state-machine state (Error after fmi2Error, StepFailed
//!   after a discarded fmi2DoStep) and the last-step status;
//! - queries (gets, status queries, fmi2GetFMUstate, serialization) change
//!   nothing at all;
//! - fmi2SetFMUstate restores exactly the saved bytes, and a deserialized
//!   state serializes back to the bytes it was read from;
//! - after a successful fmi2DoStep every Real output is finite.
//!
//! What the driver does not do, because no C API can detect it and the
//! standard makes it the importer's fault: pass dangling pointers, arrays
//! shorter than their count, or pointers to memory that is not an instance
//! or FMU state of this FMU but starts with the right tag.
//!
//! Work per input is bounded so that one input runs in milliseconds: each
//! accepted step size is capped at [`STEP_BUDGET`] internal steps and an
//! input gets [`INPUT_BUDGET`] internal steps in all; huge step sizes are
//! only passed when the FMU must refuse them (beyond
//! [`fish::model::fish::step_policy::MAX_INTERNAL_STEPS`] internal steps). With the adaptive
//! integrator the unit is `max_step`, which it takes a few attempts to
//! cover at most tolerances (the FMU bounds the attempts per call, see
//! `fish::model::fish::step_policy::adaptive_step_budget`).

#![allow(dead_code)]

#[path = "input.rs"]
pub mod input;

use std::ffi::{CStr, CString, c_char};
use std::ptr;

use fish::exports as x;
use fish::slave::FishSlave;
use fish::table::{MODEL_INFO, Var};
use fmi_layer::fmi_sys::fmi2::*;
use fmi_layer::fmi2::machine::State;
use fmi_layer::fmi2::snapshot::HEADER_LEN;
use fmi_layer::guid::guid_of;
use fmi_layer::testing;
use fmi_layer::testing::floats::{next_down, next_up};
use fmi_layer::testing::state_check::{Kind, Serialized, check_call};
use fmi_layer::variables::{Causality, VarType, Variable};
use input::Input;

/// Internal steps one fmi2DoStep of the driver may take at most.
pub const STEP_BUDGET: f64 = 64.0;
/// Internal steps one input may take in all.
pub const INPUT_BUDGET: f64 = 512.0;
/// Calls one input may make at most (inputs are also bounded by their length).
pub const MAX_OPS: usize = 400;

const OK: fmi2Status = fmi2Status_fmi2OK;
const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
const ERROR: fmi2Status = fmi2Status_fmi2Error;

/// What a run did (for the replay test's coverage checks and statistics).
#[derive(Debug, Default, Clone, Copy)]
pub struct Stats {
    /// fmi2 calls made.
    pub calls: u64,
    /// Calls that returned fmi2Error.
    pub errors: u64,
    /// Calls that returned fmi2Discard.
    pub discards: u64,
    /// fmi2DoStep calls that returned fmi2OK.
    pub steps_ok: u64,
    /// fmi2DoStep calls that returned fmi2Discard.
    pub steps_discarded: u64,
    /// fmi2DeSerializeFMUstate calls that returned fmi2OK / fmi2Error.
    pub deserialized: u64,
    pub deserialize_refused: u64,
    /// Failed calls whose before/after states were compared.
    pub state_checks: u64,
    /// fmi2GetDerivatives calls (Model Exchange) that returned fmi2OK.
    pub derivatives_ok: u64,
    /// fmi2GetDirectionalDerivative calls that returned fmi2OK.
    pub directional_ok: u64,
}

impl Stats {
    pub fn add(&mut self, o: &Stats) {
        self.calls += o.calls;
        self.errors += o.errors;
        self.discards += o.discards;
        self.steps_ok += o.steps_ok;
        self.steps_discarded += o.steps_discarded;
        self.deserialized += o.deserialized;
        self.deserialize_refused += o.deserialize_refused;
        self.state_checks += o.state_checks;
        self.derivatives_ok += o.derivatives_ok;
        self.directional_ok += o.directional_ok;
    }
}

// ---- the importer's logger -------------------------------------------------

/// A six-argument logger, called through the variadic `fmi2CallbackLogger`
/// type (see `callbacks`). It reads every string it gets, so that a string
/// that is not valid for the call shows up under AddressSanitizer, and
/// drops it (the hardening tests that read messages use the layer's test
/// importer, `fmi_layer::testing::importer`).
unsafe extern "C" fn logger(
    _env: fmi2ComponentEnvironment,
    instance_name: fmi2String,
    _status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    arg: *const c_char,
) {
    for p in [instance_name, category, format, arg] {
        if !p.is_null() {
            // SAFETY: the layer passes NUL-terminated strings valid for the call.
            let s = unsafe { CStr::from_ptr(p) };
            std::hint::black_box(s.to_bytes().len());
        }
    }
    // SAFETY: as above.
    let format_ok = !format.is_null() && unsafe { CStr::from_ptr(format) } == c"%s";
    assert!(format_ok, "the layer always logs with the format \"%s\"");
}

/// The logger as the C-variadic function it is declared as, for Miri,
/// which checks that a function is called with the ABI it was defined with
/// (tests/hardening_miri.rs enables the nightly `c_variadic` feature).
#[cfg(miri)]
unsafe extern "C" fn variadic_logger(
    env: fmi2ComponentEnvironment,
    instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    mut args: ...
) {
    // SAFETY: the layer passes exactly one `char *` after the format "%s".
    unsafe {
        let arg = args.next_arg::<*const c_char>();
        logger(env, instance_name, status, category, format, arg)
    }
}

/// The callbacks of every instance the driver makes: the messages are
/// checked and dropped.
pub fn callbacks() -> fmi2CallbackFunctions {
    let env = ptr::null_mut();
    #[cfg(miri)]
    let callbacks = testing::callbacks_variadic(variadic_logger, env);
    #[cfg(not(miri))]
    let callbacks = testing::callbacks(logger, env);
    callbacks
}

// ---- reading the input -------------------------------------------------------

/// This driver's readers of the input ([`input::Input`] has the bytes).
impl Input<'_> {
    fn f64_bits(&mut self) -> Option<f64> {
        Some(f64::from_le_bytes(self.bytes(8)?.try_into().ok()?))
    }

    /// Any Real: a special value, raw bits, or a number of any magnitude.
    fn real(&mut self) -> Option<f64> {
        const SPECIAL: [f64; 14] = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.0,
            -0.0,
            1e300,
            -1e300,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            -1.0,
            1.0,
            1e-9,
            1e12,
        ];
        let sel = self.u8()?;
        Some(match sel % 4 {
            0 => SPECIAL[usize::from(sel / 4) % SPECIAL.len()],
            1 => self.f64_bits()?,
            // Sign, mantissa and a decimal exponent in [-20, 20].
            _ => {
                let m = f64::from(self.u16()?) / 6553.5 - 5.0;
                let e = i32::from(self.u8()? % 41) - 20;
                m * 10f64.powi(e)
            }
        })
    }

    /// A value for the Real variable `v`: mostly in or at the edge of its
    /// range, else anything.
    fn real_for(&mut self, v: Option<&Variable>) -> Option<f64> {
        let Some((min, max)) = v.and_then(|v| v.min.zip(v.max)) else {
            return self.real();
        };
        let sel = self.u8()?;
        Some(match sel % 8 {
            0 => min,
            1 => max,
            2 => next_down(min),
            3 => next_up(max),
            4 | 5 => min + (max - min) * f64::from(self.u8()?) / 255.0,
            _ => self.real()?,
        })
    }

    /// A value reference: mostly a variable of the fish, sometimes none.
    fn vr(&mut self) -> Option<u32> {
        let n = MODEL_INFO.variables.len() as u32;
        let b = self.u8()?;
        Some(match b {
            0..=239 => u32::from(b) % n,
            240 => n,
            241 => n + 1,
            242 => u32::MAX,
            243 => u32::MAX - 1,
            244 => 1 << 31,
            _ => self.u32()?,
        })
    }

    /// A value reference of a variable of type `t`, mostly.
    fn vr_of(&mut self, t: VarType) -> Option<u32> {
        let b = self.u8()?;
        if b < 200 {
            let of_type: Vec<u32> = (0u32..)
                .zip(MODEL_INFO.variables)
                .filter(|(_, v)| v.var_type == t)
                .map(|(vr, _)| vr)
                .collect();
            if !of_type.is_empty() {
                return Some(of_type[usize::from(b) % of_type.len()]);
            }
        }
        self.vr()
    }
}

fn variable(vr: u32) -> Option<&'static Variable> {
    MODEL_INFO.variables.get(vr as usize)
}

// ---- state comparison ----------------------------------------------------------

/// Serializes the FMU state `s` through instance `c`.
///
/// # Safety
/// `c` is a live instance of the fish, `s` a live FMU state.
pub unsafe fn serialize(c: fmi2Component, s: fmi2FMUstate) -> Serialized {
    let mut size = 0usize;
    // SAFETY: per this function's contract; `size` is writable.
    let st = unsafe { x::fmi2SerializedFMUstateSize(c, s, &mut size) };
    assert_eq!(st, OK, "fmi2SerializedFMUstateSize of a live state");
    let mut bytes = vec![0u8; size];
    // SAFETY: a buffer of `size` bytes.
    let st = unsafe { x::fmi2SerializeFMUstate(c, s, bytes.as_mut_ptr().cast(), size) };
    assert_eq!(
        st, OK,
        "fmi2SerializeFMUstate into a buffer of the asked size"
    );
    Serialized { bytes }
}

/// The serialized state of instance `c` now (the driver never lets an
/// instance reach Fatal, where fmi2GetFMUstate is illegal).
///
/// # Safety
/// `c` is a live instance of the fish.
pub unsafe fn capture(c: fmi2Component) -> Serialized {
    let mut s: fmi2FMUstate = ptr::null_mut();
    // SAFETY: per this function's contract; `s` is a writable slot.
    let st = unsafe { x::fmi2GetFMUstate(c, &mut s) };
    assert_eq!(st, OK, "fmi2GetFMUstate is legal in every state but Fatal");
    // SAFETY: `s` was just made.
    let bytes = unsafe { serialize(c, s) };
    // SAFETY: `s` is live and freed once.
    let st = unsafe { x::fmi2FreeFMUstate(c, &mut s) };
    assert_eq!(st, OK);
    assert!(s.is_null(), "fmi2FreeFMUstate clears the slot");
    bytes
}

// ---- the driver ------------------------------------------------------------------

const SLOTS: usize = 4;
const POOL: usize = 4;

struct Driver {
    instances: [fmi2Component; 2],
    /// Whether instance k was made for Model Exchange.
    model_exchange: [bool; 2],
    states: [fmi2FMUstate; SLOTS],
    pool: Vec<Vec<u8>>,
    cb: Box<fmi2CallbackFunctions>,
    guid: CString,
    budget: f64,
    stats: Stats,
}

fn status_ok(name: &str, st: fmi2Status) -> fmi2Status {
    assert!(
        (OK..=ERROR).contains(&st),
        "{name} returned status {st} (fmi2Fatal is a caught panic)"
    );
    st
}

impl Driver {
    fn new() -> Self {
        Driver {
            instances: [ptr::null_mut(); 2],
            model_exchange: [false; 2],
            states: [ptr::null_mut(); SLOTS],
            pool: Vec::new(),
            cb: Box::new(callbacks()),
            guid: CString::new(guid_of::<FishSlave>()).expect("a GUID has no NUL"),
            budget: INPUT_BUDGET,
            stats: Stats::default(),
        }
    }

    fn instantiate(&mut self, k: usize, logging_on: bool, model_exchange: bool) {
        if !self.instances[k].is_null() {
            return;
        }
        let kind = if model_exchange {
            fmi2Type_fmi2ModelExchange
        } else {
            fmi2Type_fmi2CoSimulation
        };
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c = unsafe {
            x::fmi2Instantiate(
                c"fuzz".as_ptr(),
                kind,
                self.guid.as_ptr(),
                c"file:///nonexistent".as_ptr(),
                &*self.cb,
                fmi2False as i32,
                i32::from(logging_on),
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate with valid arguments");
        self.stats.calls += 1;
        self.instances[k] = c;
        self.model_exchange[k] = model_exchange;
    }

    /// Instance `k`, made if needed (for Co-Simulation).
    fn inst(&mut self, k: usize) -> fmi2Component {
        self.instantiate(k, false, false);
        self.instances[k]
    }

    /// Makes one call on instance `c` with the checks of [`check_call`].
    fn call(
        &mut self,
        c: fmi2Component,
        name: &str,
        kind: Kind,
        f: impl FnOnce() -> fmi2Status,
    ) -> fmi2Status {
        // SAFETY: `c` is a live instance (made by `inst`).
        let before = unsafe { capture(c) };
        let st = status_ok(name, f());
        self.stats.calls += 1;
        match st {
            ERROR => self.stats.errors += 1,
            DISCARD => self.stats.discards += 1,
            _ => {}
        }
        if st != OK || kind == Kind::Query {
            // SAFETY: as above.
            let after = unsafe { capture(c) };
            if check_call(name, kind, st, &before, &after) {
                self.stats.state_checks += 1;
            }
        }
        st
    }

    /// The instance's step unit [s] (`internal_step` with RK4, `max_step`
    /// with the adaptive integrator, the step the FMU counts its work in)
    /// and time [s], if it is stepping (asked only in StepComplete, so that
    /// asking changes nothing).
    fn clock(&mut self, c: fmi2Component) -> Option<(f64, f64)> {
        // SAFETY: live instance.
        let now = unsafe { capture(c) };
        if now.machine() != State::StepComplete.index() as u8 {
            return None;
        }
        let vrs = [
            Var::InternalStep.vr(),
            Var::Tolerance.vr(),
            Var::MaxStep.vr(),
        ];
        let mut v = [0.0; 3];
        let mut t = 0.0;
        // SAFETY: live instance, arrays of matching lengths. Both calls are
        // legal in StepComplete, the only state where a step can succeed.
        let ok = unsafe {
            x::fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t) == OK
                && x::fmi2GetReal(c, vrs.as_ptr(), 3, v.as_mut_ptr()) == OK
        };
        let dt = if v[1] > 0.0 { v[2] } else { v[0] };
        ok.then_some((dt, t))
    }

    /// The step size for fmi2DoStep from the input, within the budgets.
    fn step_size(&mut self, inp: &mut Input<'_>, dt: f64) -> Option<f64> {
        let h = inp.real()?;
        let steps = h / dt;
        if !(h.is_finite() && h > 0.0)
            || steps > 2.0 * fish::model::fish::step_policy::MAX_INTERNAL_STEPS as f64
        {
            // Refused by the layer or by the fish without any work.
            return Some(h);
        }
        let cap = STEP_BUDGET.min(self.budget).max(0.0);
        let h = if steps > cap {
            // Fold into (0, cap] internal steps, keeping the fraction's bits.
            dt * cap * (steps.fract().max(1e-3))
        } else {
            h
        };
        self.budget -= (h / dt).ceil() + 1.0;
        Some(h)
    }

    fn step(&mut self, inp: &mut Input<'_>, c: fmi2Component) -> Option<()> {
        let sel = inp.u8()?;
        let (dt, now) = self.clock(c).unwrap_or((1e-3, 0.0));
        let t = match sel % 8 {
            0 => inp.real()?,
            1 => now + inp.real()? * 1e-15,
            _ => now,
        };
        if self.budget <= 0.0 {
            return Some(());
        }
        let h = self.step_size(inp, dt)?;
        let no_prior = i32::from(sel & 0x80 != 0);
        // SAFETY: live instance.
        let st = self.call(c, "fmi2DoStep", Kind::Step, || unsafe {
            x::fmi2DoStep(c, t, h, no_prior)
        });
        match st {
            OK => {
                self.stats.steps_ok += 1;
                self.outputs_finite(c);
            }
            DISCARD => self.stats.steps_discarded += 1,
            _ => {}
        }
        Some(())
    }

    /// One call of Model Exchange's own functions on the ME instance `c`
    /// (the integrator's side of the interface), its arguments from the
    /// input: times, states (the instance's own, one of them replaced by an
    /// input Real, or NaN), vector lengths right or wrong, any call in any
    /// state. The same checks as every call; derivatives and event
    /// indicators answered with fmi2OK must be finite.
    fn model_exchange_call(&mut self, inp: &mut Input<'_>, c: fmi2Component) -> Option<()> {
        let sel = inp.u8()?;
        let nx = fmi_layer::model_exchange::states(&MODEL_INFO).count();
        // A wrong length from the high bits: one short, one long, zero.
        let n = match sel >> 6 {
            0 | 1 => nx,
            2 => nx - 1,
            _ => [0, nx + 1][usize::from(sel & 8 != 0)],
        };
        match sel % 8 {
            0 => {
                let t = inp.real()?;
                // SAFETY: live instance.
                self.call(c, "fmi2SetTime", Kind::Mutation, || unsafe {
                    x::fmi2SetTime(c, t)
                });
            }
            1 => {
                let mut states = vec![0.0; nx + 1];
                // SAFETY: an array of nx elements; a query.
                let got = unsafe { x::fmi2GetContinuousStates(c, states.as_mut_ptr(), nx) };
                self.stats.calls += 1;
                if got != OK {
                    states.fill(0.0);
                }
                let k = usize::from(inp.u8()?) % nx;
                states[k] = inp.real()?;
                // SAFETY: an array of at least n elements (n <= nx + 1).
                self.call(c, "fmi2SetContinuousStates", Kind::Mutation, || unsafe {
                    x::fmi2SetContinuousStates(c, states.as_ptr(), n)
                });
            }
            2 => {
                let mut dx = vec![0.0; nx + 1];
                // SAFETY: an array of at least n elements.
                let st = self.call(c, "fmi2GetDerivatives", Kind::Query, || unsafe {
                    x::fmi2GetDerivatives(c, dx.as_mut_ptr(), n)
                });
                if st == OK {
                    self.stats.derivatives_ok += 1;
                    assert!(
                        dx[..n].iter().all(|v| v.is_finite()),
                        "fmi2GetDerivatives answered fmi2OK with {dx:?}"
                    );
                }
            }
            3 => {
                let (mut enter, mut terminate) = (fmi2False as i32, fmi2False as i32);
                let no_prior = i32::from(sel & 0x10 != 0);
                // SAFETY: writable flags.
                self.call(
                    c,
                    "fmi2CompletedIntegratorStep",
                    Kind::Mutation,
                    || unsafe {
                        x::fmi2CompletedIntegratorStep(c, no_prior, &mut enter, &mut terminate)
                    },
                );
            }
            4 => {
                // SAFETY: live instance.
                self.call(c, "fmi2EnterEventMode", Kind::Mutation, || unsafe {
                    x::fmi2EnterEventMode(c)
                });
            }
            5 => {
                let mut info = fmi2EventInfo {
                    newDiscreteStatesNeeded: 0,
                    terminateSimulation: 0,
                    nominalsOfContinuousStatesChanged: 0,
                    valuesOfContinuousStatesChanged: 0,
                    nextEventTimeDefined: 0,
                    nextEventTime: 0.0,
                };
                // SAFETY: a writable event info.
                self.call(c, "fmi2NewDiscreteStates", Kind::Mutation, || unsafe {
                    x::fmi2NewDiscreteStates(c, &mut info)
                });
            }
            6 => {
                // SAFETY: live instance.
                self.call(
                    c,
                    "fmi2EnterContinuousTimeMode",
                    Kind::Mutation,
                    || unsafe { x::fmi2EnterContinuousTimeMode(c) },
                );
            }
            _ => {
                // fish.fmu has no event indicators: 0 is the right length.
                let mut z = [0.0; 2];
                let nz = usize::from(sel & 0x10 != 0);
                // SAFETY: an array of at least nz elements.
                self.call(c, "fmi2GetEventIndicators", Kind::Query, || unsafe {
                    x::fmi2GetEventIndicators(c, z.as_mut_ptr(), nz)
                });
                let mut nominal = vec![0.0; nx + 1];
                // SAFETY: an array of at least n elements.
                let st = self.call(
                    c,
                    "fmi2GetNominalsOfContinuousStates",
                    Kind::Query,
                    || unsafe { x::fmi2GetNominalsOfContinuousStates(c, nominal.as_mut_ptr(), n) },
                );
                if st == OK {
                    assert!(nominal[..n].iter().all(|v| v.is_finite() && *v > 0.0));
                }
                // fmi2GetDirectionalDerivative (a query): up to 3 unknowns
                // and 3 knowns of any value reference, any seeds.
                let nu = usize::from(inp.u8()? % 4);
                let unknowns: Vec<u32> = (0..nu).map(|_| inp.vr()).collect::<Option<_>>()?;
                let nk = usize::from(inp.u8()? % 4);
                let knowns: Vec<u32> = (0..nk).map(|_| inp.vr()).collect::<Option<_>>()?;
                let seeds: Vec<f64> = (0..nk).map(|_| inp.real()).collect::<Option<_>>()?;
                let mut dv = vec![0.0; nu];
                // SAFETY: arrays of nu, nk and nk elements.
                let st = self.call(c, "fmi2GetDirectionalDerivative", Kind::Query, || unsafe {
                    x::fmi2GetDirectionalDerivative(
                        c,
                        unknowns.as_ptr(),
                        nu,
                        knowns.as_ptr(),
                        nk,
                        seeds.as_ptr(),
                        dv.as_mut_ptr(),
                    )
                });
                if st == OK {
                    self.stats.directional_ok += 1;
                    assert!(
                        dv.iter().all(|v| v.is_finite()),
                        "fmi2GetDirectionalDerivative answered fmi2OK with {dv:?}"
                    );
                }
            }
        }
        Some(())
    }

    fn outputs_finite(&mut self, c: fmi2Component) {
        let outs: Vec<u32> = (0u32..)
            .zip(MODEL_INFO.variables)
            .filter(|(_, v)| v.causality == Causality::Output)
            .map(|(vr, _)| vr)
            .collect();
        let mut y = vec![0.0; outs.len()];
        // SAFETY: arrays of outs.len() elements.
        let st = unsafe { x::fmi2GetReal(c, outs.as_ptr(), outs.len(), y.as_mut_ptr()) };
        assert_eq!(st, OK, "outputs after a successful step");
        for (vr, v) in outs.iter().zip(&y) {
            assert!(v.is_finite(), "output {vr} = {v} after a successful step");
        }
    }

    /// A serialized state to deserialize: from the pool (whole, truncated,
    /// bit-flipped or rewritten with a valid checksum) or the input's bytes.
    fn buffer(&mut self, inp: &mut Input<'_>) -> Option<Vec<u8>> {
        let sel = inp.u8()?;
        if self.pool.is_empty() || sel % 5 == 4 {
            let n = usize::from(inp.u8()?);
            return Some(inp.bytes(n.min(inp.data.len()))?.to_vec());
        }
        let mut b = self.pool[usize::from(sel / 5) % self.pool.len()].clone();
        match sel % 5 {
            0 => {}
            1 => {
                let n = usize::from(inp.u16()?) % (b.len() + 1);
                b.truncate(n);
            }
            2 => {
                let k = usize::from(inp.u16()?) % b.len();
                b[k] ^= 1 << (inp.u8()? % 8);
            }
            _ => {
                // Rewrite up to 4 places of the payload, then fix the checksum
                // so that the reader's deeper checks are reached.
                for _ in 0..=(inp.u8()? % 4) {
                    let len = b.len();
                    let at = HEADER_LEN + usize::from(inp.u16()?) % (len - HEADER_LEN - 4);
                    match inp.u8()? % 3 {
                        0 => b[at] = inp.u8()?,
                        1 => {
                            let v = inp.real()?.to_le_bytes();
                            let end = (at + 8).min(len - 4);
                            b[at..end].copy_from_slice(&v[..end - at]);
                        }
                        _ => {
                            let n = usize::from(inp.u8()? % 16);
                            let extra = inp.bytes(n)?;
                            b.splice(at..at, extra.iter().copied());
                            let n = (b.len() - HEADER_LEN - 4) as u64;
                            b[16..24].copy_from_slice(&n.to_le_bytes());
                        }
                    }
                }
                let n = b.len() - 4;
                let crc = crc32fast::hash(&b[..n]);
                b[n..].copy_from_slice(&crc.to_le_bytes());
            }
        }
        if inp.u8()? % 4 == 0 {
            // Trailing bytes are allowed (a buffer larger than asked).
            let n = usize::from(inp.u8()? % 8);
            b.extend_from_slice(inp.bytes(n)?);
        }
        Some(b)
    }

    fn op(&mut self, inp: &mut Input<'_>) -> Option<()> {
        let op = inp.u8()?;
        let k = usize::from(op >> 7);
        let c = self.inst(k);
        match op % 32 {
            0 => {
                let flags = inp.u8()?;
                let tol = inp.real()?;
                let start = if flags & 4 != 0 { inp.real()? } else { 0.0 };
                let stop = inp.real()?;
                // SAFETY: live instance.
                self.call(c, "fmi2SetupExperiment", Kind::Mutation, || unsafe {
                    x::fmi2SetupExperiment(
                        c,
                        i32::from(flags & 1),
                        tol,
                        start,
                        i32::from(flags & 2 != 0),
                        stop,
                    )
                });
            }
            1 => {
                // SAFETY: live instance.
                self.call(
                    c,
                    "fmi2EnterInitializationMode",
                    Kind::Mutation,
                    || unsafe { x::fmi2EnterInitializationMode(c) },
                );
            }
            2 => {
                // SAFETY: live instance.
                self.call(c, "fmi2ExitInitializationMode", Kind::Mutation, || unsafe {
                    x::fmi2ExitInitializationMode(c)
                });
            }
            3..=7 if self.model_exchange[k] => self.model_exchange_call(inp, c)?,
            3..=7 => self.step(inp, c)?,
            8 | 9 => {
                let n = usize::from(inp.u8()? % 5);
                let mut vrs = Vec::with_capacity(n);
                let mut vals = Vec::with_capacity(n);
                for _ in 0..n {
                    let vr = inp.vr_of(VarType::Real)?;
                    vrs.push(vr);
                    vals.push(inp.real_for(variable(vr))?);
                }
                // SAFETY: arrays of n elements.
                self.call(c, "fmi2SetReal", Kind::Mutation, || unsafe {
                    x::fmi2SetReal(c, vrs.as_ptr(), n, vals.as_ptr())
                });
            }
            10 => {
                let n = usize::from(inp.u8()? % 8);
                let vrs: Vec<u32> = (0..n).map(|_| inp.vr()).collect::<Option<_>>()?;
                let mut out = vec![0.0; n];
                // SAFETY: arrays of n elements.
                self.call(c, "fmi2GetReal", Kind::Query, || unsafe {
                    x::fmi2GetReal(c, vrs.as_ptr(), n, out.as_mut_ptr())
                });
            }
            11 => {
                let vr = inp.vr_of(VarType::Boolean)?;
                let v = i32::from(inp.u8()?) - 1;
                // SAFETY: arrays of one element.
                self.call(c, "fmi2SetBoolean", Kind::Mutation, || unsafe {
                    x::fmi2SetBoolean(c, &vr, 1, &v)
                });
            }
            12 => {
                let vr = inp.vr()?;
                let mut b = 0;
                let mut i = 0;
                let mut s: fmi2String = ptr::null();
                let which = inp.u8()? % 3;
                // SAFETY: arrays of one element.
                self.call(
                    c,
                    "fmi2Get{Boolean,Integer,String}",
                    Kind::Query,
                    || unsafe {
                        match which {
                            0 => x::fmi2GetBoolean(c, &vr, 1, &mut b),
                            1 => x::fmi2GetInteger(c, &vr, 1, &mut i),
                            _ => x::fmi2GetString(c, &vr, 1, &mut s),
                        }
                    },
                );
            }
            13 => {
                let vr = inp.vr()?;
                let v = inp.u32()? as i32;
                let which = inp.u8()? % 2;
                // SAFETY: arrays of one element; the string is NUL-terminated.
                self.call(c, "fmi2Set{Integer,String}", Kind::Mutation, || unsafe {
                    if which == 0 {
                        x::fmi2SetInteger(c, &vr, 1, &v)
                    } else {
                        let s = c"text".as_ptr();
                        x::fmi2SetString(c, &vr, 1, &s)
                    }
                });
            }
            14 => {
                let vr = inp.vr_of(VarType::Real)?;
                let order = i32::from(inp.u8()? % 4) - 1;
                let v = inp.real()?;
                // SAFETY: arrays of one element.
                self.call(
                    c,
                    "fmi2SetRealInputDerivatives",
                    Kind::Mutation,
                    || unsafe { x::fmi2SetRealInputDerivatives(c, &vr, 1, &order, &v) },
                );
            }
            15 => {
                let slot = usize::from(inp.u8()?) % SLOTS;
                let mut s = self.states[slot];
                // SAFETY: `s` is NULL or a live state (reused in place).
                let st = self.call(c, "fmi2GetFMUstate", Kind::Query, || unsafe {
                    x::fmi2GetFMUstate(c, &mut s)
                });
                if st == OK {
                    assert!(!s.is_null());
                    self.states[slot] = s;
                }
            }
            16 => {
                let slot = usize::from(inp.u8()?) % SLOTS;
                let s = self.states[slot];
                // SAFETY: NULL or a live state.
                let st = self.call(c, "fmi2SetFMUstate", Kind::Mutation, || unsafe {
                    x::fmi2SetFMUstate(c, s)
                });
                if st == OK {
                    // SAFETY: live instance and state.
                    let (now, saved) = unsafe { (capture(c), serialize(c, s)) };
                    assert_eq!(
                        now, saved,
                        "fmi2SetFMUstate restores exactly the saved state"
                    );
                }
            }
            17 => {
                let slot = usize::from(inp.u8()?) % SLOTS;
                let mut s = self.states[slot];
                // SAFETY: NULL or a live state, freed at most once.
                let st = self.call(c, "fmi2FreeFMUstate", Kind::Query, || unsafe {
                    x::fmi2FreeFMUstate(c, &mut s)
                });
                if st == OK {
                    assert!(s.is_null());
                    self.states[slot] = ptr::null_mut();
                }
            }
            18 => {
                let slot = usize::from(inp.u8()?) % SLOTS;
                let s = self.states[slot];
                if !s.is_null() {
                    // SAFETY: live instance and state.
                    let b = unsafe { serialize(c, s) };
                    self.stats.calls += 2;
                    if self.pool.len() < POOL {
                        self.pool.push(b.bytes);
                    } else {
                        let at = usize::from(inp.u8()?) % POOL;
                        self.pool[at] = b.bytes;
                    }
                }
                // A buffer too small is refused.
                let mut small = [0u8; 16];
                if !s.is_null() {
                    // SAFETY: a buffer of 16 bytes.
                    self.call(c, "fmi2SerializeFMUstate (small)", Kind::Query, || unsafe {
                        x::fmi2SerializeFMUstate(c, s, small.as_mut_ptr().cast(), small.len())
                    });
                }
            }
            19 => {
                let b = self.buffer(inp)?;
                let slot = usize::from(inp.u8()?) % SLOTS;
                let mut s: fmi2FMUstate = ptr::null_mut();
                // SAFETY: a buffer of b.len() bytes; a fresh slot.
                let st = self.call(c, "fmi2DeSerializeFMUstate", Kind::Query, || unsafe {
                    x::fmi2DeSerializeFMUstate(c, b.as_ptr().cast(), b.len(), &mut s)
                });
                if st == OK {
                    self.stats.deserialized += 1;
                    assert!(!s.is_null());
                    // SAFETY: a live state.
                    let back = unsafe { serialize(c, s) };
                    let n = back.bytes.len().min(b.len());
                    let first = (0..n).find(|&i| back.bytes[i] != b[i]);
                    assert!(
                        first.is_none() && b.len() >= back.bytes.len(),
                        "a deserialized state serializes back to its bytes: first \
                         difference at byte {first:?} of {} ({} read)",
                        back.bytes.len(),
                        b.len()
                    );
                    let mut old = self.states[slot];
                    // SAFETY: NULL or a live state.
                    assert_eq!(unsafe { x::fmi2FreeFMUstate(c, &mut old) }, OK);
                    self.states[slot] = s;
                } else {
                    self.stats.deserialize_refused += 1;
                    assert!(s.is_null(), "a refused deserialization makes no state");
                }
            }
            20 => {
                let which = inp.u8()? % 3;
                // SAFETY: live instance.
                self.call(
                    c,
                    "fmi2Terminate/Reset/CancelStep",
                    Kind::Mutation,
                    || unsafe {
                        match which {
                            0 => x::fmi2Terminate(c),
                            1 => x::fmi2Reset(c),
                            _ => x::fmi2CancelStep(c),
                        }
                    },
                );
            }
            21 => {
                let kind = fmi2StatusKind::from(inp.u8()?.wrapping_sub(1));
                let which = inp.u8()? % 5;
                let (mut s, mut r, mut i, mut b, mut str) = (0, 0.0, 0, 0, ptr::null());
                // SAFETY: live instance, writable outputs.
                self.call(c, "fmi2Get*Status", Kind::Query, || unsafe {
                    match which {
                        0 => x::fmi2GetStatus(c, kind, &mut s),
                        1 => x::fmi2GetRealStatus(c, kind, &mut r),
                        2 => x::fmi2GetIntegerStatus(c, kind, &mut i),
                        3 => x::fmi2GetBooleanStatus(c, kind, &mut b),
                        _ => x::fmi2GetStringStatus(c, kind, &mut str),
                    }
                });
                if which == 4 && !str.is_null() {
                    // SAFETY: the layer returns a NUL-terminated string.
                    std::hint::black_box(unsafe { CStr::from_ptr(str) });
                }
            }
            22 => {
                let on = i32::from(inp.u8()? % 3) - 1;
                let n = usize::from(inp.u8()? % 3);
                let cats: [*const c_char; 2] = [c"logCalls".as_ptr(), c"noSuchCategory".as_ptr()];
                let cats = &cats[..n.min(2)];
                // SAFETY: n strings.
                self.call(c, "fmi2SetDebugLogging", Kind::Query, || unsafe {
                    x::fmi2SetDebugLogging(c, on, cats.len(), cats.as_ptr())
                });
            }
            23 => {
                let mut dv = [0.0];
                let vr = inp.vr()?;
                let order = 1;
                let output = inp.u8()? % 2 == 0;
                // SAFETY: arrays of one element.
                self.call(c, "fmi2Get*Derivative(s)", Kind::Query, || unsafe {
                    if output {
                        x::fmi2GetRealOutputDerivatives(c, &vr, 1, &order, dv.as_mut_ptr())
                    } else {
                        x::fmi2GetDirectionalDerivative(c, &vr, 1, &vr, 1, &1.0, dv.as_mut_ptr())
                    }
                });
            }
            24 => {
                // NULL arrays with a non-zero count, NULL output slots, and
                // pointers of the wrong kind: refused, never dereferenced.
                let n = usize::from(inp.u8()?) + 1;
                let which = inp.u8()? % 8;
                let mut wrong = [0u64; 4];
                let state_as_instance = self.states.iter().copied().find(|s| !s.is_null());
                if which < 6 {
                    // SAFETY: NULL, or tagged memory of the right size (an
                    // instance is not an FMU state; a zeroed buffer carries
                    // no tag).
                    let st = self.call(c, "a NULL or foreign pointer", Kind::Mutation, || unsafe {
                        match which {
                            0 => x::fmi2SetReal(c, ptr::null(), n, ptr::null()),
                            1 => x::fmi2GetReal(c, ptr::null(), n, ptr::null_mut()),
                            2 => x::fmi2GetFMUstate(c, ptr::null_mut()),
                            3 => x::fmi2SetFMUstate(c, c.cast()),
                            4 => x::fmi2SetFMUstate(c, wrong.as_mut_ptr().cast()),
                            _ => {
                                x::fmi2DeSerializeFMUstate(c, ptr::null(), n, &mut ptr::null_mut())
                            }
                        }
                    });
                    assert_eq!(st, ERROR, "bad pointer case {which}");
                } else {
                    // SAFETY: as above: not instances, refused by their tag.
                    let st = unsafe {
                        match state_as_instance {
                            Some(s) if which == 7 => x::fmi2Reset(s.cast()),
                            _ => x::fmi2DoStep(wrong.as_mut_ptr().cast(), 0.0, 0.01, 0),
                        }
                    };
                    assert_eq!(
                        status_ok("a foreign instance", st),
                        ERROR,
                        "bad instance case {which}"
                    );
                    self.stats.calls += 1;
                    self.stats.errors += 1;
                }
            }
            25 => {
                // Instantiation with wrong arguments makes nothing; freeing
                // and remaking an instance frees everything it had.
                let which = inp.u8()? % 4;
                // SAFETY: valid or NULL strings and callbacks.
                let bad = unsafe {
                    match which {
                        // An fmuType that is neither interface (fish.so
                        // offers both).
                        0 => x::fmi2Instantiate(
                            c"f".as_ptr(),
                            42 as fmi2Type,
                            self.guid.as_ptr(),
                            ptr::null(),
                            &*self.cb,
                            0,
                            0,
                        ),
                        1 => x::fmi2Instantiate(
                            c"f".as_ptr(),
                            fmi2Type_fmi2CoSimulation,
                            c"{0}".as_ptr(),
                            ptr::null(),
                            &*self.cb,
                            0,
                            0,
                        ),
                        2 => x::fmi2Instantiate(
                            ptr::null(),
                            fmi2Type_fmi2CoSimulation,
                            self.guid.as_ptr(),
                            ptr::null(),
                            &*self.cb,
                            0,
                            0,
                        ),
                        _ => x::fmi2Instantiate(
                            c"f".as_ptr(),
                            fmi2Type_fmi2CoSimulation,
                            self.guid.as_ptr(),
                            ptr::null(),
                            ptr::null(),
                            0,
                            0,
                        ),
                    }
                };
                assert!(
                    bad.is_null(),
                    "fmi2Instantiate with a wrong argument ({which})"
                );
                self.stats.calls += 1;
                // SAFETY: a live instance, freed once.
                unsafe { x::fmi2FreeInstance(c) };
                self.instances[k] = ptr::null_mut();
                // Bit 0: logging on; bit 1: a Model Exchange instance.
                let flags = inp.u8()?;
                self.instantiate(k, flags & 1 == 1, flags & 2 == 2);
            }
            _ => {
                // Straight to stepping: the usual start-up sequence (6 of
                // 32 opcodes, so that random inputs reach the stepping code).
                // SAFETY: live instance.
                self.call(c, "fmi2SetupExperiment", Kind::Mutation, || unsafe {
                    x::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)
                });
                // SAFETY: live instance.
                self.call(
                    c,
                    "fmi2EnterInitializationMode",
                    Kind::Mutation,
                    || unsafe { x::fmi2EnterInitializationMode(c) },
                );
                // SAFETY: live instance.
                self.call(c, "fmi2ExitInitializationMode", Kind::Mutation, || unsafe {
                    x::fmi2ExitInitializationMode(c)
                });
            }
        }
        Some(())
    }

    fn finish(mut self) -> Stats {
        let c = self.inst(0);
        for s in &mut self.states {
            // SAFETY: NULL or a live state, freed once (FreeFMUstate is
            // legal in every state, Fatal included).
            let st = unsafe { x::fmi2FreeFMUstate(c, s) };
            assert_eq!(st, OK, "freeing a state");
            assert!(s.is_null());
        }
        for c in &mut self.instances {
            if !c.is_null() {
                // SAFETY: a live instance, freed once.
                unsafe { x::fmi2FreeInstance(*c) };
                *c = ptr::null_mut();
            }
        }
        self.stats
    }
}

/// Runs one fuzz input (see the module documentation); panics if a
/// hardening property fails. Frees everything it made.
pub fn run(data: &[u8]) -> Stats {
    let mut d = Driver::new();
    let mut inp = Input { data };
    for _ in 0..MAX_OPS {
        if d.op(&mut inp).is_none() {
            break;
        }
    }
    d.finish()
}

/// A deterministic pseudo-random input of `len` bytes (xorshift64*, Vigna
/// 2016), for the replay test's seeded inputs.
pub fn random_input(seed: u64, len: usize) -> Vec<u8> {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    (0..len)
        .map(|_| {
            s ^= s >> 12;
            s ^= s << 25;
            s ^= s >> 27;
            (s.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 56) as u8
        })
        .collect()
}

// ---- hand-written seed inputs ------------------------------------------------------

/// Encoders of the driver's opcodes, for hand-written seed inputs.
pub mod enc {
    use super::*;

    pub const STARTUP: u8 = 26;

    /// A Real in the driver's decimal form (m 10^e, about 4 digits).
    pub fn real(x: f64) -> Vec<u8> {
        if x == 0.0 {
            return vec![3 * 4];
        }
        let e = x.abs().log10().floor() as i32 + 1;
        let m = x / 10f64.powi(e);
        let u = ((m + 5.0) * 6553.5).round() as u16;
        let mut v = vec![2];
        v.extend_from_slice(&u.to_le_bytes());
        v.push((e + 20) as u8);
        v
    }

    /// A special Real (index into the driver's table: 0 NaN, 1 inf, ...).
    pub fn special(i: u8) -> Vec<u8> {
        vec![4 * i]
    }

    fn index_of(vr: u32, t: VarType) -> u8 {
        (0u32..)
            .zip(MODEL_INFO.variables)
            .filter(|(_, v)| v.var_type == t)
            .position(|(r, _)| r == vr)
            .expect("a variable of that type") as u8
    }

    /// fmi2DoStep at the instance's time with step `h` (a `real` encoding).
    pub fn step(h: Vec<u8>) -> Vec<u8> {
        let mut v = vec![3, 2];
        v.extend(h);
        v
    }

    pub fn set_real(vr: u32, x: Vec<u8>) -> Vec<u8> {
        let mut v = vec![8, 1, index_of(vr, VarType::Real), 6];
        v.extend(x);
        v
    }

    pub fn derivative(vr: u32, x: Vec<u8>) -> Vec<u8> {
        let mut v = vec![14, index_of(vr, VarType::Real), 2];
        v.extend(x);
        v
    }

    pub fn get_state(slot: u8) -> Vec<u8> {
        vec![15, slot]
    }

    pub fn set_state(slot: u8) -> Vec<u8> {
        vec![16, slot]
    }

    pub fn free_state(slot: u8) -> Vec<u8> {
        vec![17, slot]
    }

    /// Serializes a slot into the pool.
    pub fn serialize(slot: u8) -> Vec<u8> {
        vec![18, slot]
    }

    /// Deserializes pool entry 0: whole (0), truncated (1), bit-flipped (2),
    /// rewritten with a valid checksum (3), into `slot`.
    pub fn deserialize(mode: u8, slot: u8, arg: u16) -> Vec<u8> {
        let mut v = vec![19, mode];
        match mode {
            1 => v.extend_from_slice(&arg.to_le_bytes()),
            2 => {
                v.extend_from_slice(&arg.to_le_bytes());
                v.push(3);
            }
            3 => {
                v.push(0);
                v.extend_from_slice(&arg.to_le_bytes());
                v.push(1);
                v.extend(special(0));
            }
            _ => {}
        }
        v.push(1);
        v.push(slot);
        v
    }

    /// The same call on the second instance.
    pub fn on_second(mut v: Vec<u8>) -> Vec<u8> {
        v[0] |= 0x80;
        v
    }
}

/// Hand-written inputs that reach every part of the driver: stepping at
/// several inputs, FMU states through every path, discarded and failed
/// steps, bad pointers, status queries, logging. They seed the fuzzer
/// (tests/fuzz/corpus) and the replay test.
pub fn seeds() -> Vec<Vec<u8>> {
    use enc::*;
    let steps = |n: usize, h: f64| -> Vec<u8> { (0..n).flat_map(|_| step(real(h))).collect() };
    let mut out = vec![
        [vec![STARTUP], steps(30, 0.01)].concat(),
        [
            vec![STARTUP],
            set_real(Var::Tbf.vr(), real(2.8)),
            steps(20, 0.02),
        ]
        .concat(),
        [
            set_real(Var::InternalStep.vr(), real(0.01)),
            vec![11, 1, 2], // ideal_servo (the second Boolean) = true
            vec![STARTUP],
            set_real(Var::TailOffset.vr(), real(0.5)),
            steps(10, 0.1),
        ]
        .concat(),
        // The adaptive integrator: at a working tolerance with a state saved
        // and restored between steps, at the smallest tolerance with the
        // largest max_step, and at a tolerance within the variable's range
        // that initialization refuses (below 1e-12).
        [
            set_real(Var::Tolerance.vr(), real(1e-6)),
            vec![STARTUP],
            steps(10, 0.01),
            get_state(0),
            steps(10, 0.01),
            set_state(0),
            steps(10, 0.01),
        ]
        .concat(),
        [
            set_real(Var::Tolerance.vr(), real(1e-12)),
            set_real(Var::MaxStep.vr(), real(1.0)),
            vec![STARTUP],
            steps(4, 0.05),
        ]
        .concat(),
        [
            set_real(Var::Tolerance.vr(), real(1e-13)),
            vec![STARTUP],
            steps(2, 0.01),
        ]
        .concat(),
    ];
    for mode in 0..4u8 {
        for arg in [7u16, 40, 300, 900] {
            out.push(
                [
                    vec![STARTUP],
                    steps(3, 0.01),
                    get_state(0),
                    steps(3, 0.01),
                    set_state(0),
                    serialize(0),
                    deserialize(mode, 1, arg),
                    set_state(1),
                    steps(3, 0.01),
                    free_state(1),
                ]
                .concat(),
            );
        }
    }
    out.push(
        [
            vec![STARTUP],
            derivative(Var::Wavelength.vr(), real(-100.0)),
            steps(2, 0.01),
            vec![20, 1], // fmi2Reset
            vec![STARTUP],
            step(special(13)), // 1e12 s: discarded
            get_state(2),
            vec![20, 0], // fmi2Terminate in StepFailed
            set_state(2),
            vec![20, 1],
            vec![STARTUP],
            derivative(Var::Tbf.vr(), real(0.5)),
            steps(4, 0.01),
        ]
        .concat(),
    );
    out.push(
        [
            vec![STARTUP],
            on_second(vec![STARTUP]),
            steps(3, 0.01),
            get_state(0),
            on_second(set_state(0)),
            on_second(step(real(0.01))),
            on_second(serialize(0)),
            deserialize(0, 3, 0),
        ]
        .concat(),
    );
    for which in 0..8u8 {
        out.push(
            [
                vec![STARTUP],
                get_state(0),
                vec![24, 3, which],
                set_state(0),
                steps(1, 0.01),
            ]
            .concat(),
        );
    }
    for which in 0..5u8 {
        for kind in 0..6u8 {
            out.push([vec![STARTUP], steps(1, 0.01), vec![21, kind, which]].concat());
        }
    }
    for which in 0..4u8 {
        out.push(
            [
                vec![25, which, 1],
                vec![22, 2, 1],
                vec![STARTUP],
                steps(2, 0.01),
                vec![10, 3, 0, 5, 250],
            ]
            .concat(),
        );
    }
    out.push(
        [
            vec![1, 10, 3, 6, 7, 9, 12, 0, 0, 0, 0, 0],
            vec![2],
            steps(2, 0.01),
        ]
        .concat(),
    );
    // Model Exchange: an instance made for ME, through event mode into
    // continuous time, the integrator's loop (time, states, derivatives,
    // completed step), FMU states, and reset.
    let me = |sel: u8, args: Vec<u8>| [vec![3, sel], args].concat();
    let state = |k: u8, x: Vec<u8>| [vec![k], x].concat();
    let for_me = vec![25, 0, 2];
    let into_continuous_time = [vec![STARTUP], me(5, vec![]), me(6, vec![])].concat();
    out.push(
        [
            for_me.clone(),
            into_continuous_time.clone(),
            me(0, real(0.01)),
            me(2, vec![]),
            me(3, vec![]),
            me(1, state(16, real(0.5))), // the wave phase
            me(2, vec![]),
            me(3, vec![]),
            get_state(0),
            me(0, real(0.02)),
            me(2, vec![]),
            set_state(0),
            me(2, vec![]),
            // No event indicators; the nominals; the directional
            // derivative of der(u) and the thrust against tail_offset and
            // the wave phase (a state).
            me(
                7,
                [
                    vec![2, Var::DerU.vr() as u8, Var::Thrust.vr() as u8, 2],
                    vec![Var::TailOffset.vr() as u8, Var::Phase.vr() as u8],
                    real(1.0),
                    real(0.5),
                ]
                .concat(),
            ),
            me(4, vec![]),
            me(5, vec![]),
            me(6, vec![]),
            me(2, vec![]),
            serialize(0),
            deserialize(0, 1, 0),
            set_state(1),
            me(2, vec![]),
            vec![20, 1], // fmi2Reset
            into_continuous_time.clone(),
            me(2, vec![]),
        ]
        .concat(),
    );
    // Each refusal (an error ends the instance's run, so one per input),
    // then reset and derivatives again: derivatives before
    // initialization, one event indicator, nx - 1, no and nx + 1
    // derivatives, no states, a NaN roll.
    let refusals = [
        me(2, vec![]),
        [into_continuous_time.clone(), me(0x17, vec![])].concat(),
        [into_continuous_time.clone(), me(0x82, vec![])].concat(),
        [into_continuous_time.clone(), me(0xC2, vec![])].concat(),
        [into_continuous_time.clone(), me(0xCA, vec![])].concat(),
        [into_continuous_time.clone(), me(0xC1, state(0, real(0.0)))].concat(),
        [
            into_continuous_time.clone(),
            me(1, state(3, special(0))),
            me(2, vec![]),
        ]
        .concat(),
    ];
    for refusal in refusals {
        out.push(
            [
                for_me.clone(),
                refusal,
                vec![20, 1],
                into_continuous_time.clone(),
                me(2, vec![]),
            ]
            .concat(),
        );
    }
    // A Co-Simulation and a Model Exchange instance sharing FMU states.
    out.push(
        [
            vec![STARTUP],
            steps(3, 0.01),
            get_state(0),
            on_second(vec![25, 0, 2]),
            on_second(vec![STARTUP]),
            on_second(set_state(0)),
            on_second(me(6, vec![])),
            on_second(me(2, vec![])),
            on_second(get_state(1)),
            set_state(1),
            steps(1, 0.01),
        ]
        .concat(),
    );
    out
}
