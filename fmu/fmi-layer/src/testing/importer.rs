//! An FMI 2.0 importer for tests: a thin, safe wrapper over the layer's
//! generic C functions ([`ffi`]`::*::<S>`, the same functions every
//! model's `fmi2*` exports call), with a logger that records what it
//! receives. The layer's own tests, the fish's and the controller's use it.
//!
//! The importer's logger is variadic in C (`fmi2CallbackLogger`), and Rust
//! cannot define a variadic function. [`logger`](fn@logger) is a 6-argument C
//! function (the 5 fixed arguments and the one `char *` that the layer's
//! "%s" format consumes), cast to the variadic type: on the x86-64 System V
//! and AArch64 Linux calling conventions a variadic call with these
//! arguments passes them exactly where a non-variadic callee reads them
//! (that is why the module is limited to those targets). The logger checks
//! that the format is exactly "%s".

use std::ffi::{CStr, CString, c_char, c_void};
use std::ptr;
use std::sync::{Mutex, PoisonError};

use fmi_sys::fmi2::*;

use super::state_check::Serialized;
use crate::fmi2::ffi;
use crate::guid::guid_of;
use crate::slave::Slave;
use crate::variables::{Causality, VarType};

const OK: fmi2Status = fmi2Status_fmi2OK;
const CS: fmi2Type = fmi2Type_fmi2CoSimulation;
const ME: fmi2Type = fmi2Type_fmi2ModelExchange;

/// One message as the importer's logger received it.
#[derive(Debug, Clone)]
pub struct Msg {
    pub env: usize,
    pub instance: String,
    pub status: fmi2Status,
    pub category: Option<String>,
    pub format_ok: bool,
    pub text: String,
}

/// What componentEnvironment points to.
#[derive(Default)]
pub struct Env {
    /// Every message received, in order.
    pub messages: Mutex<Vec<Msg>>,
}

/// The C string at `p` as an owned `String` (lossy UTF-8), `None` for NULL.
///
/// # Safety
/// `p` is NULL or a NUL-terminated string valid for the call.
pub unsafe fn lossy(p: *const c_char) -> Option<String> {
    // SAFETY: per this function's contract.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

/// The logger (see the module doc for why it has 6 fixed arguments).
///
/// # Safety
/// Called by the layer as an `fmi2CallbackLogger` with the format "%s":
/// `env` is NULL or points to a live [`Env`], every string is NULL or
/// NUL-terminated and valid for the call.
pub unsafe extern "C" fn logger(
    env: fmi2ComponentEnvironment,
    instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    arg: *const c_char,
) {
    // SAFETY: the layer passes NULL or NUL-terminated strings valid for the
    // call as the instance name, category and format.
    let [instance_name, category, format] =
        [instance_name, category, format].map(|p| unsafe { lossy(p) });
    let format_ok = format.as_deref() == Some("%s");
    let text = if format_ok {
        // SAFETY: with the format "%s", `arg` is the string it consumes.
        unsafe { lossy(arg) }.unwrap_or_default()
    } else {
        format.unwrap_or_default()
    };
    let msg = Msg {
        env: env as usize,
        instance: instance_name.unwrap_or_else(|| "<NULL>".into()),
        status,
        category,
        format_ok,
        text,
    };
    if env.is_null() {
        return;
    }
    // SAFETY: every test passes a pointer to a live Env as componentEnvironment.
    let env = unsafe { &*(env as *const Env) };
    env.messages
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
        .push(msg);
}

pub fn callbacks(env: *const Env) -> fmi2CallbackFunctions {
    super::callbacks(logger, env as *mut c_void)
}

/// An instance of model `S` created through `ffi::instantiate::<S>`.
pub struct Inst<S: Slave> {
    /// The instance.
    pub c: fmi2Component,
    /// Where its logger writes.
    pub env: Box<Env>,
    _model: std::marker::PhantomData<S>,
}

impl<S: Slave> Inst<S> {
    pub fn try_new(name: &str, logging_on: bool) -> Result<Self, (Box<Env>, Vec<Msg>)> {
        Self::try_new_as(name, CS, logging_on)
    }

    /// fmi2Instantiate with `fmu_type` (fmi2CoSimulation or fmi2ModelExchange).
    pub fn try_new_as(
        name: &str,
        fmu_type: fmi2Type,
        logging_on: bool,
    ) -> Result<Self, (Box<Env>, Vec<Msg>)> {
        let env = Box::<Env>::default();
        let cb = callbacks(&*env);
        let name = CString::new(name).unwrap();
        let g = CString::new(guid_of::<S>()).unwrap();
        // SAFETY: valid strings and callbacks for the call.
        let c = unsafe {
            ffi::instantiate::<S>(
                name.as_ptr(),
                fmu_type,
                g.as_ptr(),
                c"file:///nonexistent/resources".as_ptr(),
                &cb,
                fmi2False as i32,
                i32::from(logging_on),
            )
        };
        if c.is_null() {
            let m = env.messages.lock().unwrap().clone();
            return Err((env, m));
        }
        Ok(Inst {
            c,
            env,
            _model: std::marker::PhantomData,
        })
    }

    pub fn new(name: &str) -> Self {
        Self::try_new(name, false).unwrap_or_else(|(_, m)| panic!("instantiate failed: {m:?}"))
    }

    /// A Model Exchange instance.
    pub fn new_me(name: &str) -> Self {
        Self::try_new_as(name, ME, false)
            .unwrap_or_else(|(_, m)| panic!("instantiate (fmi2ModelExchange) failed: {m:?}"))
    }

    pub fn messages(&self) -> Vec<Msg> {
        self.env.messages.lock().unwrap().clone()
    }

    pub fn clear(&self) {
        self.env.messages.lock().unwrap().clear();
    }

    pub fn logged(&self, text: &str) -> bool {
        self.messages().iter().any(|m| m.text.contains(text))
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        // SAFETY: live instance.
        unsafe {
            ffi::setup_experiment::<S>(
                self.c,
                fmi2False as i32,
                0.0,
                start,
                i32::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn enter(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { ffi::enter_initialization_mode::<S>(self.c) }
    }
    pub fn exit(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { ffi::exit_initialization_mode::<S>(self.c) }
    }
    pub fn init(&self, start: f64) {
        assert_eq!(self.setup(start, None), OK);
        assert_eq!(self.enter(), OK);
        assert_eq!(self.exit(), OK, "{:?}", self.messages());
    }
    pub fn terminate(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { ffi::terminate::<S>(self.c) }
    }
    pub fn reset(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { ffi::reset::<S>(self.c) }
    }
    pub fn cancel(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { ffi::cancel_step::<S>(self.c) }
    }
    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { ffi::do_step::<S>(self.c, t, h, fmi2False as i32) }
    }
    pub fn set_real(&self, vr: &[u32], v: &[f64]) -> fmi2Status {
        assert_eq!(vr.len(), v.len());
        // SAFETY: arrays of vr.len() elements.
        unsafe { ffi::set_real::<S>(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }
    pub fn get_real(&self, vr: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut v = vec![f64::NAN; vr.len()];
        // SAFETY: arrays of vr.len() elements.
        let s = unsafe { ffi::get_real::<S>(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
        (s, v)
    }
    pub fn real(&self, vr: u32) -> f64 {
        let (s, v) = self.get_real(&[vr]);
        assert_eq!(s, OK, "{:?}", self.messages());
        v[0]
    }
    pub fn set_integer(&self, vr: &[u32], v: &[i32]) -> fmi2Status {
        // SAFETY: arrays of vr.len() elements.
        unsafe { ffi::set_integer::<S>(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }
    pub fn get_integer(&self, vr: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut v = vec![-7; vr.len()];
        // SAFETY: arrays of vr.len() elements.
        let s = unsafe { ffi::get_integer::<S>(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
        (s, v)
    }
    pub fn set_boolean(&self, vr: &[u32], v: &[i32]) -> fmi2Status {
        // SAFETY: arrays of vr.len() elements.
        unsafe { ffi::set_boolean::<S>(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }
    pub fn get_boolean(&self, vr: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut v = vec![-7; vr.len()];
        // SAFETY: arrays of vr.len() elements.
        let s = unsafe { ffi::get_boolean::<S>(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
        (s, v)
    }
    pub fn set_string(&self, vr: &[u32], v: &[&CStr]) -> fmi2Status {
        let p: Vec<fmi2String> = v.iter().map(|s| s.as_ptr()).collect();
        // SAFETY: arrays of vr.len() elements.
        unsafe { ffi::set_string::<S>(self.c, vr.as_ptr(), vr.len(), p.as_ptr()) }
    }
    pub fn get_string_ptrs(&self, vr: &[u32]) -> (fmi2Status, Vec<fmi2String>) {
        let mut v = vec![ptr::null(); vr.len()];
        // SAFETY: arrays of vr.len() elements.
        let s = unsafe { ffi::get_string::<S>(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
        (s, v)
    }
    pub fn set_debug_logging(&self, on: bool, cats: &[&CStr]) -> fmi2Status {
        let p: Vec<fmi2String> = cats.iter().map(|s| s.as_ptr()).collect();
        // SAFETY: an array of cats.len() strings.
        unsafe { ffi::set_debug_logging::<S>(self.c, i32::from(on), p.len(), p.as_ptr()) }
    }
    pub fn get_state(&self, slot: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: a valid slot.
        unsafe { ffi::get_fmu_state::<S>(self.c, slot) }
    }
    // A test helper, safe for the tests' convenience: `s` must be NULL or
    // an FMU state made for this model and not yet freed. The layer refuses
    // NULL and pointers without its FMU-state tag; a dangling pointer is
    // undefined behaviour, as for any importer.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        // SAFETY: a state from this model or NULL.
        unsafe { ffi::set_fmu_state::<S>(self.c, s) }
    }
    pub fn free_state(&self, slot: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: a valid slot.
        unsafe { ffi::free_fmu_state::<S>(self.c, slot) }
    }
    // A test helper, safe for the tests' convenience: `s` must be NULL or
    // an FMU state made for this model and not yet freed. The layer refuses
    // NULL and pointers without its FMU-state tag; a dangling pointer is
    // undefined behaviour, as for any importer.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        // SAFETY: a live state and a valid size pointer.
        assert_eq!(
            unsafe { ffi::serialized_fmu_state_size::<S>(self.c, s, &mut n) },
            OK
        );
        let mut buf = vec![0u8; n];
        // SAFETY: a buffer of n bytes.
        let st = unsafe { ffi::serialize_fmu_state::<S>(self.c, s, buf.as_mut_ptr().cast(), n) };
        assert_eq!(st, OK, "{:?}", self.messages());
        buf
    }
    pub fn deserialize(&self, bytes: &[u8], slot: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: a buffer of bytes.len() bytes and a valid slot.
        unsafe { ffi::deserialize_fmu_state::<S>(self.c, bytes.as_ptr().cast(), bytes.len(), slot) }
    }
    pub fn real_status(&self, kind: fmi2StatusKind) -> (fmi2Status, f64) {
        let mut x = f64::NAN;
        // SAFETY: valid out pointer.
        let s = unsafe { ffi::get_real_status::<S>(self.c, kind, &mut x) };
        (s, x)
    }
    pub fn boolean_status(&self, kind: fmi2StatusKind) -> (fmi2Status, i32) {
        let mut x = -7;
        // SAFETY: valid out pointer.
        let s = unsafe { ffi::get_boolean_status::<S>(self.c, kind, &mut x) };
        (s, x)
    }
    pub fn status(&self, kind: fmi2StatusKind) -> (fmi2Status, fmi2Status) {
        let mut x = 77;
        // SAFETY: valid out pointer.
        let s = unsafe { ffi::get_status::<S>(self.c, kind, &mut x) };
        (s, x)
    }
    pub fn integer_status(&self, kind: fmi2StatusKind) -> (fmi2Status, i32) {
        let mut x = -7;
        // SAFETY: valid out pointer.
        let s = unsafe { ffi::get_integer_status::<S>(self.c, kind, &mut x) };
        (s, x)
    }
    pub fn string_status(&self, kind: fmi2StatusKind) -> (fmi2Status, Option<String>) {
        let mut x: fmi2String = ptr::null();
        // SAFETY: valid out pointer.
        let s = unsafe { ffi::get_string_status::<S>(self.c, kind, &mut x) };
        // SAFETY: the layer returns a static NUL-terminated string or NULL.
        (s, unsafe { lossy(x) })
    }
    /// fmi2GetDirectionalDerivative of `unknown` against `known` with seeds
    /// `seed`, into a fresh array (filled with NaN first, so that an
    /// unwritten element shows).
    pub fn directional_derivative(
        &self,
        unknown: &[u32],
        known: &[u32],
        seed: &[f64],
    ) -> (fmi2Status, Vec<f64>) {
        assert_eq!(known.len(), seed.len(), "one seed per known");
        let mut v = vec![f64::NAN; unknown.len()];
        // SAFETY: arrays of the lengths passed.
        let s = unsafe {
            ffi::get_directional_derivative::<S>(
                self.c,
                unknown.as_ptr(),
                unknown.len(),
                known.as_ptr(),
                known.len(),
                seed.as_ptr(),
                v.as_mut_ptr(),
            )
        };
        (s, v)
    }
    pub fn input_derivatives(&self, vr: &[u32], order: &[i32], v: &[f64]) -> fmi2Status {
        // SAFETY: arrays of vr.len() elements.
        unsafe {
            ffi::set_real_input_derivatives::<S>(
                self.c,
                vr.as_ptr(),
                vr.len(),
                order.as_ptr(),
                v.as_ptr(),
            )
        }
    }
}

/// The Model Exchange functions.
impl<S: Slave> Inst<S> {
    pub fn enter_event_mode(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { ffi::enter_event_mode::<S>(self.c) }
    }
    pub fn enter_continuous_time_mode(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { ffi::enter_continuous_time_mode::<S>(self.c) }
    }
    /// fmi2NewDiscreteStates into a fresh fmi2EventInfo (filled with 7s
    /// first, so that an unwritten field shows).
    pub fn new_discrete_states(&self) -> (fmi2Status, fmi2EventInfo) {
        let mut info = fmi2EventInfo {
            newDiscreteStatesNeeded: 7,
            terminateSimulation: 7,
            nominalsOfContinuousStatesChanged: 7,
            valuesOfContinuousStatesChanged: 7,
            nextEventTimeDefined: 7,
            nextEventTime: 7.0,
        };
        // SAFETY: live instance, valid out pointer.
        let s = unsafe { ffi::new_discrete_states::<S>(self.c, &mut info) };
        (s, info)
    }
    /// fmi2CompletedIntegratorStep: (status, enterEventMode, terminateSimulation).
    pub fn completed_integrator_step(&self) -> (fmi2Status, i32, i32) {
        let (mut event, mut terminate) = (7, 7);
        // SAFETY: live instance, valid out pointers.
        let s = unsafe {
            ffi::completed_integrator_step::<S>(self.c, fmi2True as i32, &mut event, &mut terminate)
        };
        (s, event, terminate)
    }
    pub fn set_time(&self, t: f64) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { ffi::set_time::<S>(self.c, t) }
    }
    pub fn set_continuous_states(&self, x: &[f64]) -> fmi2Status {
        // SAFETY: an array of x.len() elements.
        unsafe { ffi::set_continuous_states::<S>(self.c, x.as_ptr(), x.len()) }
    }
    /// fmi2GetDerivatives into `n` elements (filled with NaN first).
    pub fn derivatives(&self, n: usize) -> (fmi2Status, Vec<f64>) {
        let mut v = vec![f64::NAN; n];
        // SAFETY: an array of n elements.
        let s = unsafe { ffi::get_derivatives::<S>(self.c, v.as_mut_ptr(), n) };
        (s, v)
    }
    pub fn event_indicators(&self, n: usize) -> (fmi2Status, Vec<f64>) {
        let mut v = vec![f64::NAN; n];
        // SAFETY: an array of n elements.
        let s = unsafe { ffi::get_event_indicators::<S>(self.c, v.as_mut_ptr(), n) };
        (s, v)
    }
    pub fn continuous_states(&self, n: usize) -> (fmi2Status, Vec<f64>) {
        let mut v = vec![f64::NAN; n];
        // SAFETY: an array of n elements.
        let s = unsafe { ffi::get_continuous_states::<S>(self.c, v.as_mut_ptr(), n) };
        (s, v)
    }
    pub fn nominals(&self, n: usize) -> (fmi2Status, Vec<f64>) {
        let mut v = vec![f64::NAN; n];
        // SAFETY: an array of n elements.
        let s = unsafe { ffi::get_nominals_of_continuous_states::<S>(self.c, v.as_mut_ptr(), n) };
        (s, v)
    }

    /// The event iteration of an importer: fmi2NewDiscreteStates until no
    /// new discrete states are needed (at most 100 times); returns the last
    /// fmi2EventInfo.
    pub fn event_iteration(&self) -> fmi2EventInfo {
        for _ in 0..100 {
            let (s, info) = self.new_discrete_states();
            assert_eq!(s, OK, "fmi2NewDiscreteStates: {:?}", self.messages());
            if info.newDiscreteStatesNeeded == fmi2False as i32 {
                return info;
            }
        }
        panic!("the event iteration does not converge");
    }

    /// A Model Exchange start as fmpy makes it: setup at `start`,
    /// initialization mode, exit (Event mode), the event iteration, then
    /// Continuous-time mode.
    pub fn init_me(&self, start: f64) {
        self.init(start);
        self.event_iteration();
        assert_eq!(
            self.enter_continuous_time_mode(),
            OK,
            "{:?}",
            self.messages()
        );
    }
}

impl<S: Slave> Inst<S> {
    /// The first derivative `v` of Real input `vr` (fmi2SetRealInputDerivatives).
    pub fn derivative(&self, vr: u32, v: f64) -> fmi2Status {
        self.input_derivatives(&[vr], &[1], &[v])
    }

    /// Every Real output, in value-reference order.
    pub fn outputs(&self) -> Vec<f64> {
        let (st, v) = self.get_real(&output_vrs::<S>());
        assert_eq!(st, OK, "fmi2GetReal(outputs): {:?}", self.messages());
        v
    }

    /// fmi2LastSuccessfulTime.
    pub fn time(&self) -> f64 {
        let (st, t) = self.real_status(fmi2StatusKind_fmi2LastSuccessfulTime);
        assert_eq!(st, OK);
        t
    }

    /// The serialized FMU state now: fmi2GetFMUstate, serialized, freed
    /// (legal in every state but Fatal).
    pub fn state(&self) -> Serialized {
        let mut s: fmi2FMUstate = ptr::null_mut();
        assert_eq!(
            self.get_state(&mut s),
            OK,
            "fmi2GetFMUstate is legal in every state but Fatal"
        );
        let bytes = self.serialize(s);
        assert_eq!(self.free_state(&mut s), OK);
        assert!(s.is_null(), "fmi2FreeFMUstate clears the slot");
        Serialized { bytes }
    }

    /// Deserializes `bytes` and sets the state, returning both statuses
    /// (fmi2Error for the set when the deserialization failed).
    pub fn restore(&self, bytes: &[u8]) -> (fmi2Status, fmi2Status) {
        let mut s: fmi2FMUstate = ptr::null_mut();
        let d = self.deserialize(bytes, &mut s);
        if d != OK {
            return (d, fmi2Status_fmi2Error);
        }
        let set = self.set_state(s);
        assert_eq!(self.free_state(&mut s), OK);
        (d, set)
    }
}

/// The value references of every Real output of `S`, in order.
pub fn output_vrs<S: Slave>() -> Vec<u32> {
    (0u32..)
        .zip(S::info().variables)
        .filter(|(_, v)| v.causality == Causality::Output && v.var_type == VarType::Real)
        .map(|(vr, _)| vr)
        .collect()
}

impl<S: Slave> Drop for Inst<S> {
    /// Frees the instance, and checks that every message it logged came
    /// with the format "%s" (unless the test is already failing).
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let bad: Vec<Msg> = self
                .messages()
                .into_iter()
                .filter(|m| !m.format_ok)
                .collect();
            assert!(
                bad.is_empty(),
                "messages without the format \"%s\": {bad:?}"
            );
        }
        // SAFETY: the instance is live and freed once.
        unsafe { ffi::free_instance::<S>(self.c) };
    }
}

/// Runs `n` steps of `h` from the instance's current time `t0` and returns
/// the bits of (y, dy, ky) after each.
pub fn run_bits<S: Slave>(i: &Inst<S>, vrs: &[u32], t0: f64, h: f64, n: usize) -> Vec<u64> {
    let mut out = Vec::new();
    let mut t = t0;
    for _ in 0..n {
        assert_eq!(i.step(t, h), OK, "{:?}", i.messages());
        t += h;
        let (s, v) = i.get_real(vrs);
        assert_eq!(s, OK);
        out.extend(v.iter().map(|x| x.to_bits()));
    }
    out
}

/// The FMU-state round trip every model's C-ABI tests check, bit for bit:
/// `{name}-a` initialized at 0 runs `n` steps (`run(i, t0, n)` returns the
/// bits of its outputs after each), gets and serializes its state, runs `n`
/// steps more from `t_n`; the same `n` steps again after fmi2SetFMUstate, in
/// a second instance `{name}-b` from the deserialized bytes, and the first
/// `n` after fmi2Reset. Returns the first and the second run's bits.
pub fn assert_state_round_trip<S: Slave>(
    name: &str,
    t_n: f64,
    n: usize,
    run: impl Fn(&Inst<S>, f64, usize) -> Vec<u64>,
) -> (Vec<u64>, Vec<u64>) {
    let a = Inst::<S>::new(&format!("{name}-a"));
    a.init(0.0);
    let first = run(&a, 0.0, n);
    let mut s = ptr::null_mut();
    assert_eq!(a.get_state(&mut s), OK);
    let bytes = a.serialize(s);
    let tail = run(&a, t_n, n);
    assert_eq!(a.set_state(s), OK);
    assert_eq!(run(&a, t_n, n), tail, "set state");
    let b = Inst::<S>::new(&format!("{name}-b"));
    let mut t = ptr::null_mut();
    assert_eq!(b.deserialize(&bytes, &mut t), OK, "{:?}", b.messages());
    assert_eq!(b.set_state(t), OK);
    assert_eq!(run(&b, t_n, n), tail, "deserialized state");
    assert_eq!(a.reset(), OK);
    a.init(0.0);
    assert_eq!(run(&a, 0.0, n), first, "reset");
    assert_eq!(a.free_state(&mut s), OK);
    assert_eq!(b.free_state(&mut t), OK);
    (first, tail)
}

/// The panic boundary, through the test-only debug-logging category
/// "panicProbe" (feature `panic-probe`), which panics inside
/// fmi2SetDebugLogging: the call returns fmi2Fatal and logs the panic under
/// logStatusFatal; then only freeing works (a step of `h`, a get of `vr`
/// and a reset are errors), and another instance of `S` runs on.
#[cfg(feature = "panic-probe")]
pub fn assert_a_panic_is_fatal<S: Slave>(vr: u32, h: f64) {
    const FATAL: fmi2Status = fmi2Status_fmi2Fatal;
    const ERROR: fmi2Status = fmi2Status_fmi2Error;
    let i = Inst::<S>::new("panic");
    i.init(0.0);
    assert_eq!(i.set_debug_logging(true, &[c"panicProbe"]), FATAL);
    let m = i.messages();
    let last = m.last().unwrap();
    assert_eq!(last.status, FATAL);
    assert_eq!(last.category.as_deref(), Some("logStatusFatal"));
    assert!(
        last.text
            .contains("fmi2SetDebugLogging: panic: panic probe"),
        "{m:?}"
    );
    // Fatal: nothing but freeing.
    assert_eq!(i.step(0.0, h), ERROR);
    assert_eq!(i.get_real(&[vr]).0, ERROR);
    assert_eq!(i.reset(), ERROR);
    let mut s = ptr::null_mut();
    assert_eq!(i.free_state(&mut s), OK);
    // Other instances are unaffected.
    let j = Inst::<S>::new("other");
    j.init(0.0);
    assert_eq!(j.step(0.0, h), OK);
}
