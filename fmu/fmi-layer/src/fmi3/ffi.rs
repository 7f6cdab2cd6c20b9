//! The C side of FMI 3.0: every raw pointer of the FMI 3.0 API is handled
//! here, and nowhere else.
//!
//! Each function has the shape of the one it serves (`fmi3DoStep` is served
//! by [`do_step`]) and the body of the FMI 2.0 side ([`crate::fmi2::ffi`]),
//! with the C boundary both share (the core's `boundary` module): the
//! panic boundary, the instance pointer checked (its tag differs from the
//! FMI 2.0 one, so an FMI 2.0 instance is refused), the argument pointers
//! turned into slices and strings (NULL with a count of 0 is an empty
//! slice), one call of the safe [`Instance3`] method, its status returned.
//! A panic is caught: the call returns fmi3Fatal (an instantiate function
//! NULL), the instance enters the Fatal state and the message goes to the
//! importer's logger.

use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr;

use fmi_sys::fmi3::{
    fmi3Binary, fmi3Boolean, fmi3Byte, fmi3Clock, fmi3FMUState, fmi3Float32, fmi3Float64,
    fmi3Instance, fmi3InstanceEnvironment, fmi3Int8, fmi3Int16, fmi3Int32, fmi3Int64,
    fmi3IntervalQualifier, fmi3LogMessageCallback, fmi3Status, fmi3Status_fmi3Discard,
    fmi3Status_fmi3Error, fmi3Status_fmi3Fatal, fmi3Status_fmi3OK, fmi3Status_fmi3Warning,
    fmi3String, fmi3UInt8, fmi3UInt16, fmi3UInt32, fmi3UInt64, fmi3ValueReference,
};

use super::instance::{Instance3, Instantiate3Args};
use super::machine::Call3;
use crate::boundary::{
    free_tagged, input, instantiate_guarded, list, lossy, new_tagged, output, slot_ok,
    store_tagged, string, tagged, with_tagged,
};
use crate::fmi2::snapshot::Snapshot;
use crate::interface::Interface;
use crate::logging::{LogSink, Status};
use crate::slave::Slave;

/// The tag at the start of every FMI 3.0 instance allocation.
const INSTANCE_TAG: u64 = u64::from_le_bytes(*b"fmi3inst");
/// The tag at the start of every FMI 3.0 FMU-state allocation.
const STATE_TAG: u64 = u64::from_le_bytes(*b"fmi3stat");

/// The FMI 3.0 value of a status.
pub const fn to_fmi3(s: Status) -> fmi3Status {
    match s {
        Status::Ok => fmi3Status_fmi3OK,
        Status::Warning => fmi3Status_fmi3Warning,
        Status::Discard => fmi3Status_fmi3Discard,
        Status::Error => fmi3Status_fmi3Error,
        Status::Fatal => fmi3Status_fmi3Fatal,
    }
}

/// The importer's logMessage callback and its instanceEnvironment.
#[derive(Clone, Copy)]
struct CLogger {
    log_message: fmi3LogMessageCallback,
    environment: fmi3InstanceEnvironment,
}

// SAFETY: FMI 3.0 lets an importer call an instance from any thread, one
// call at a time; the callback and its environment are the importer's, and
// it guarantees they can be used from whichever thread calls the instance.
unsafe impl Send for CLogger {}

impl LogSink for CLogger {
    fn log(&self, _instance_name: &CStr, status: Status, category: &CStr, message: &CStr) {
        if let Some(log_message) = self.log_message {
            // SAFETY: the importer's callback; both strings are valid
            // NUL-terminated C strings that outlive the call (FMI 3.0's
            // logMessage takes the message as it is, not as a format).
            unsafe {
                log_message(
                    self.environment,
                    to_fmi3(status),
                    category.as_ptr(),
                    message.as_ptr(),
                )
            }
        }
    }
}

/// The FMU state behind `s`, if it carries the FMI 3.0 FMU-state tag.
///
/// # Safety
/// `s` is NULL or a pointer made by this module for `S` and not yet freed,
/// with no other reference to it alive.
unsafe fn fmu_state<'a, S: Slave>(s: fmi3FMUState) -> Option<&'a mut Snapshot<S>> {
    // SAFETY: per this function's contract.
    unsafe { tagged(s, STATE_TAG) }
}

/// The panic boundary and instance lookup of every call that takes an
/// instance ([`with_tagged`]): a NULL or foreign instance is fmi3Error
/// (there is no logger to tell), a panic fmi3Fatal.
///
/// # Safety
/// `c` is NULL or a pointer returned by an instantiate function of this
/// module for `S`, not yet freed, with no other reference to it alive; `f`
/// upholds the contracts of the pointers it uses.
unsafe fn with_instance<S: Slave>(
    c: fmi3Instance,
    call: Call3,
    f: impl FnOnce(&mut Instance3<S>) -> Status,
) -> fmi3Status {
    let fatal = |i: &mut Instance3<S>, message: &str| i.fatal(call, message);
    // SAFETY: per this function's contract.
    to_fmi3(unsafe { with_tagged(c, INSTANCE_TAG, f, fatal) })
}

/// Writes `value` to `p` if `p` is not NULL and aligned; whether it did.
///
/// # Safety
/// `p` is NULL or valid for a write of one `T`.
unsafe fn put<T>(p: *mut T, value: T) -> bool {
    if p.is_null() || !p.is_aligned() {
        return false;
    }
    // SAFETY: per the contract, non-NULL and aligned.
    unsafe { p.write(value) };
    true
}

/// fmi3GetVersion: "3.0".
pub fn get_version() -> *const c_char {
    c"3.0".as_ptr()
}

/// The common part of the two instantiate functions.
///
/// # Safety
/// The strings are NULL or valid during the call; `log_message`, if not
/// NULL, can be called with `environment` for the instance's lifetime.
#[allow(clippy::too_many_arguments)]
unsafe fn instantiate<S: Slave>(
    interface: Interface,
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    early_return_allowed: fmi3Boolean,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let sink = log_message.map(|_| CLogger {
        log_message,
        environment,
    });
    let make = || {
        // SAFETY: the strings are NULL or valid during the call (contract).
        let (name, token, resources) = unsafe {
            (
                lossy(instance_name),
                lossy(instantiation_token),
                lossy(resource_path),
            )
        };
        let args = Instantiate3Args {
            interface,
            instance_name: name.as_deref(),
            instantiation_token: token.as_deref(),
            resource_path: resources.as_deref(),
            visible,
            logging_on,
            event_mode_used,
            early_return_allowed,
        };
        let sink = sink.map(|s| Box::new(s) as Box<dyn LogSink>);
        Instance3::<S>::instantiate(args, sink).map(|instance| new_tagged(INSTANCE_TAG, instance))
    };
    let report = |panic: &str| {
        if let Some(sink) = sink {
            let text = crate::logging::c_string(&format!("instantiation: panic: {panic}"));
            sink.log(c"", Status::Fatal, c"logStatusFatal", &text);
        }
    };
    instantiate_guarded(make, report)
}

/// fmi3InstantiateCoSimulation for model `S`. The intermediate-update
/// callback and the required intermediate variables are not used: the
/// FMU never calls back during a step.
///
/// # Safety
/// The FMI 3.0 contract of fmi3InstantiateCoSimulation.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<S: Slave>(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    early_return_allowed: fmi3Boolean,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    // SAFETY: per this function's contract.
    unsafe {
        instantiate::<S>(
            Interface::CoSimulation,
            instance_name,
            instantiation_token,
            resource_path,
            visible,
            logging_on,
            event_mode_used,
            early_return_allowed,
            environment,
            log_message,
        )
    }
}

/// fmi3InstantiateModelExchange for model `S`.
///
/// # Safety
/// The FMI 3.0 contract of fmi3InstantiateModelExchange.
pub unsafe fn instantiate_model_exchange<S: Slave>(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    // SAFETY: per this function's contract.
    unsafe {
        instantiate::<S>(
            Interface::ModelExchange,
            instance_name,
            instantiation_token,
            resource_path,
            visible,
            logging_on,
            false,
            false,
            environment,
            log_message,
        )
    }
}

/// fmi3InstantiateScheduledExecution: not offered; logs why (when a logger
/// is given) and returns NULL.
///
/// # Safety
/// As for [`instantiate_model_exchange`].
pub unsafe fn instantiate_scheduled_execution<S: Slave>(
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let sink = CLogger {
        log_message,
        environment,
    };
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let text = crate::logging::c_string(&format!(
            "fmi3InstantiateScheduledExecution: {} offers Co-Simulation and Model Exchange, \
             not Scheduled Execution",
            S::info().model_identifier
        ));
        sink.log(c"", Status::Error, c"logStatusError", &text);
    }));
    ptr::null_mut()
}

/// fmi3FreeInstance: frees the instance unless the call is illegal (then
/// it stays for the importer to free later; never in this layer's table).
///
/// # Safety
/// `c` is NULL or an instance made by this module for `S`, not yet
/// freed, with no other reference to it alive; not used again after a
/// successful call.
pub unsafe fn free_instance<S: Slave>(c: fmi3Instance) {
    // SAFETY: per this function's contract.
    let status = unsafe {
        with_instance::<S>(c, Call3::FreeInstance, |i| {
            i.trace(|| "fmi3FreeInstance()".to_owned());
            i.free_instance()
        })
    };
    if status == fmi3Status_fmi3OK {
        let _ = catch_unwind(AssertUnwindSafe(|| {
            // SAFETY: `c` is a live instance (checked by with_instance) made
            // by `instantiate`; it is freed once, here.
            unsafe { free_tagged::<Instance3<S>>(c) };
        }));
    }
}

/// fmi3SetDebugLogging.
///
/// # Safety
/// `c` as for [`free_instance`]; `categories` is NULL or holds `n` strings.
pub unsafe fn set_debug_logging<S: Slave>(
    c: fmi3Instance,
    logging_on: fmi3Boolean,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    const CALL: Call3 = Call3::SetDebugLogging;
    let body = |i: &mut Instance3<S>| {
        // SAFETY: per this function's contract.
        let Some(ptrs) = (unsafe { input(categories, n) }) else {
            return i.argument_error(CALL, "categories[] is NULL");
        };
        let mut names = Vec::with_capacity(ptrs.len());
        for &p in ptrs {
            // SAFETY: each string is NULL or valid (contract).
            match unsafe { string(p) }.map(CStr::to_str) {
                Some(Ok(s)) => names.push(s),
                Some(Err(_)) => return i.argument_error(CALL, "a category is not UTF-8"),
                None => return i.argument_error(CALL, "a category is NULL"),
            }
        }
        i.trace(|| format!("fmi3SetDebugLogging(loggingOn={logging_on}, categories={names:?})"));
        i.set_debug_logging(logging_on, &names)
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// A call that takes only the instance: the trace, then the method.
macro_rules! no_argument_call {
    ($(#[$doc:meta])* $name:ident, $call:ident, $method:ident) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` as for [`free_instance`].
        pub unsafe fn $name<S: Slave>(c: fmi3Instance) -> fmi3Status {
            let body = |i: &mut Instance3<S>| {
                i.trace(|| format!("{}()", Call3::$call.name()));
                i.$method()
            };
            // SAFETY: per this function's contract.
            unsafe { with_instance::<S>(c, Call3::$call, body) }
        }
    };
}

no_argument_call!(
    /// fmi3ExitInitializationMode.
    exit_initialization_mode, ExitInitializationMode, exit_initialization_mode
);
no_argument_call!(
    /// fmi3EnterEventMode.
    enter_event_mode, EnterEventMode, enter_event_mode
);
no_argument_call!(
    /// fmi3Terminate.
    terminate, Terminate, terminate
);
no_argument_call!(
    /// fmi3Reset.
    reset, Reset, reset
);
no_argument_call!(
    /// fmi3EnterConfigurationMode: refused (no structural parameters).
    enter_configuration_mode, EnterConfigurationMode, enter_configuration_mode
);
no_argument_call!(
    /// fmi3ExitConfigurationMode: never legal.
    exit_configuration_mode, ExitConfigurationMode, exit_configuration_mode
);
no_argument_call!(
    /// fmi3EvaluateDiscreteStates: refused (no clocks).
    evaluate_discrete_states, EvaluateDiscreteStates, evaluate_discrete_states
);
no_argument_call!(
    /// fmi3EnterContinuousTimeMode.
    enter_continuous_time_mode, EnterContinuousTimeMode, enter_continuous_time_mode
);
no_argument_call!(
    /// fmi3EnterStepMode: never legal.
    enter_step_mode, EnterStepMode, enter_step_mode
);

/// fmi3EnterInitializationMode.
///
/// # Safety
/// `c` as for [`free_instance`].
pub unsafe fn enter_initialization_mode<S: Slave>(
    c: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    let body = |i: &mut Instance3<S>| {
        i.trace(|| {
            format!(
                "fmi3EnterInitializationMode(toleranceDefined={tolerance_defined}, \
                 tolerance={tolerance:?}, startTime={start_time:?}, \
                 stopTimeDefined={stop_time_defined}, stopTime={stop_time:?})"
            )
        });
        i.enter_initialization_mode(
            tolerance_defined.then_some(tolerance),
            start_time,
            stop_time_defined.then_some(stop_time),
        )
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, Call3::EnterInitializationMode, body) }
}

/// A get or set of a type with variables: the value references as a
/// slice and the values as `values()` makes them, the trace `trace` writes
/// from both, a NULL array refused, then `method`.
///
/// # Safety
/// `c` as for [`free_instance`]; `vr` is NULL or holds `nvr` elements;
/// `values` upholds the contract of the pointer it reads.
unsafe fn value_call<S: Slave, V>(
    c: fmi3Instance,
    call: Call3,
    (vr, nvr): (*const fmi3ValueReference, usize),
    values: impl FnOnce() -> Option<V>,
    trace: impl FnOnce(Option<&[fmi3ValueReference]>, Option<&V>) -> String,
    method: impl FnOnce(&mut Instance3<S>, &[fmi3ValueReference], V) -> Status,
) -> fmi3Status {
    let body = |i: &mut Instance3<S>| {
        // SAFETY: per this function's contract.
        let vrs = unsafe { input(vr, nvr) };
        let values = values();
        i.trace(|| trace(vrs, values.as_ref()));
        match (vrs, values) {
            (Some(vrs), Some(values)) => method(i, vrs, values),
            (None, _) => i.argument_error(call, "valueReferences[] is NULL"),
            (_, None) => i.argument_error(call, "values[] is NULL"),
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, call, body) }
}

/// The trace of a get: the function, the value references and the counts.
fn get_trace(call: Call3, vrs: Option<&[fmi3ValueReference]>, nvr: usize, n: usize) -> String {
    format!("{}(vr={}, nvr={nvr}, nValues={n})", call.name(), list(vrs))
}

/// A getter of a type with variables ([`value_call`]).
macro_rules! get_call {
    ($(#[$doc:meta])* $name:ident, $call:ident, $t:ty, $method:ident) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` as for [`free_instance`]; `vr` is NULL or holds `nvr`
        /// elements, `value` NULL or `n_values`.
        pub unsafe fn $name<S: Slave>(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            nvr: usize,
            value: *mut $t,
            n_values: usize,
        ) -> fmi3Status {
            // SAFETY: per this function's contract.
            let values = || unsafe { output(value, n_values) };
            let trace = |vrs: Option<&[fmi3ValueReference]>, _: Option<&_>| get_trace(Call3::$call, vrs, nvr, n_values);
            let method = |i: &mut Instance3<S>, vrs: &[fmi3ValueReference], out| i.$method(vrs, out);
            // SAFETY: per this function's contract.
            unsafe { value_call(c, Call3::$call, (vr, nvr), values, trace, method) }
        }
    };
}

/// A setter of a type with variables ([`value_call`]).
macro_rules! set_call {
    ($(#[$doc:meta])* $name:ident, $call:ident, $t:ty, $method:ident) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` as for [`free_instance`]; `vr` is NULL or holds `nvr`
        /// elements, `value` NULL or `n_values`.
        pub unsafe fn $name<S: Slave>(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            nvr: usize,
            value: *const $t,
            n_values: usize,
        ) -> fmi3Status {
            // SAFETY: per this function's contract.
            let values = || unsafe { input(value, n_values) };
            let trace = |vrs: Option<&[fmi3ValueReference]>, values: Option<&&[$t]>| {
                format!(
                    "{}(vr={}, nvr={nvr}, values={}, nValues={n_values})",
                    Call3::$call.name(),
                    list(vrs),
                    list(values.copied())
                )
            };
            let method = |i: &mut Instance3<S>, vrs: &[fmi3ValueReference], values| i.$method(vrs, values);
            // SAFETY: per this function's contract.
            unsafe { value_call(c, Call3::$call, (vr, nvr), values, trace, method) }
        }
    };
}

get_call!(
    /// fmi3GetFloat64.
    get_float64, GetFloat64, fmi3Float64, get_float64
);
get_call!(
    /// fmi3GetInt32.
    get_int32, GetInt32, fmi3Int32, get_int32
);
get_call!(
    /// fmi3GetBoolean.
    get_boolean, GetBoolean, fmi3Boolean, get_boolean
);
set_call!(
    /// fmi3SetFloat64.
    set_float64, SetFloat64, fmi3Float64, set_float64
);
set_call!(
    /// fmi3SetInt32.
    set_int32, SetInt32, fmi3Int32, set_int32
);
set_call!(
    /// fmi3SetBoolean.
    set_boolean, SetBoolean, fmi3Boolean, set_boolean
);

/// fmi3GetString: the strings stay valid until the next call on the instance.
///
/// # Safety
/// As for [`get_float64`].
pub unsafe fn get_string<S: Slave>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *mut fmi3String,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: per this function's contract.
    let values = || unsafe { output(value, n_values) };
    let trace = |vrs: Option<&[fmi3ValueReference]>, _: Option<&_>| {
        get_trace(Call3::GetString, vrs, nvr, n_values)
    };
    let method = |i: &mut Instance3<S>, vrs: &[fmi3ValueReference], out: &mut [fmi3String]| match i
        .get_string(vrs, out.len())
    {
        Ok(strings) => {
            for (o, s) in out.iter_mut().zip(strings) {
                *o = s.as_ptr();
            }
            Status::Ok
        }
        Err(s) => s,
    };
    // SAFETY: per this function's contract.
    unsafe { value_call(c, Call3::GetString, (vr, nvr), values, trace, method) }
}

/// fmi3SetString.
///
/// # Safety
/// As for [`set_float64`]; every string is NULL or valid during the call.
pub unsafe fn set_string<S: Slave>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *const fmi3String,
    n_values: usize,
) -> fmi3Status {
    const CALL: Call3 = Call3::SetString;
    let body = |i: &mut Instance3<S>| {
        // SAFETY: per this function's contract.
        let (vrs, ptrs) = unsafe { (input(vr, nvr), input(value, n_values)) };
        i.trace(|| {
            format!(
                "fmi3SetString(vr={}, nvr={nvr}, nValues={n_values})",
                list(vrs)
            )
        });
        let (Some(vrs), Some(ptrs)) = (vrs, ptrs) else {
            return i.argument_error(CALL, "valueReferences[] or values[] is NULL");
        };
        let mut values = Vec::with_capacity(ptrs.len());
        for &p in ptrs {
            // SAFETY: each string is NULL or valid (contract).
            match unsafe { string(p) }.map(CStr::to_str) {
                Some(Ok(s)) => values.push(s),
                Some(Err(_)) => return i.argument_error(CALL, "a value is not UTF-8"),
                None => return i.argument_error(CALL, "a value is NULL"),
            }
        }
        i.set_string(vrs, &values)
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// A get or set of a type without variables: only the value references
/// are read (they decide the answer, [`Instance3::absent_type`]); the
/// values are never touched.
macro_rules! absent_call {
    ($(#[$doc:meta])* $name:ident, $call:ident, $ptr:ty, $type_name:literal) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` as for [`free_instance`]; `vr` is NULL or holds `nvr` elements.
        pub unsafe fn $name<S: Slave>(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            nvr: usize,
            _values: $ptr,
            n_values: usize,
        ) -> fmi3Status {
            const CALL: Call3 = Call3::$call;
            let body = |i: &mut Instance3<S>| {
                // SAFETY: per this function's contract.
                let vrs = unsafe { input(vr, nvr) };
                i.trace(|| format!("{}(vr={}, nvr={nvr}, nValues={n_values})", CALL.name(), list(vrs)));
                match vrs {
                    Some(vrs) => i.absent_type(CALL, $type_name, vrs, n_values),
                    None => i.argument_error(CALL, "valueReferences[] is NULL"),
                }
            };
            // SAFETY: per this function's contract.
            unsafe { with_instance::<S>(c, CALL, body) }
        }
    };
}

absent_call!(
    /// fmi3GetFloat32: no Float32 variables.
    get_float32, GetFloat32, *mut fmi3Float32, "Float32"
);
absent_call!(
    /// fmi3GetInt8: no Int8 variables.
    get_int8, GetInt8, *mut fmi3Int8, "Int8"
);
absent_call!(
    /// fmi3GetUInt8: no UInt8 variables.
    get_uint8, GetUInt8, *mut fmi3UInt8, "UInt8"
);
absent_call!(
    /// fmi3GetInt16: no Int16 variables.
    get_int16, GetInt16, *mut fmi3Int16, "Int16"
);
absent_call!(
    /// fmi3GetUInt16: no UInt16 variables.
    get_uint16, GetUInt16, *mut fmi3UInt16, "UInt16"
);
absent_call!(
    /// fmi3GetUInt32: no UInt32 variables.
    get_uint32, GetUInt32, *mut fmi3UInt32, "UInt32"
);
absent_call!(
    /// fmi3GetInt64: no Int64 variables.
    get_int64, GetInt64, *mut fmi3Int64, "Int64"
);
absent_call!(
    /// fmi3GetUInt64: no UInt64 variables.
    get_uint64, GetUInt64, *mut fmi3UInt64, "UInt64"
);
absent_call!(
    /// fmi3SetFloat32: no Float32 variables.
    set_float32, SetFloat32, *const fmi3Float32, "Float32"
);
absent_call!(
    /// fmi3SetInt8: no Int8 variables.
    set_int8, SetInt8, *const fmi3Int8, "Int8"
);
absent_call!(
    /// fmi3SetUInt8: no UInt8 variables.
    set_uint8, SetUInt8, *const fmi3UInt8, "UInt8"
);
absent_call!(
    /// fmi3SetInt16: no Int16 variables.
    set_int16, SetInt16, *const fmi3Int16, "Int16"
);
absent_call!(
    /// fmi3SetUInt16: no UInt16 variables.
    set_uint16, SetUInt16, *const fmi3UInt16, "UInt16"
);
absent_call!(
    /// fmi3SetUInt32: no UInt32 variables.
    set_uint32, SetUInt32, *const fmi3UInt32, "UInt32"
);
absent_call!(
    /// fmi3SetInt64: no Int64 variables.
    set_int64, SetInt64, *const fmi3Int64, "Int64"
);
absent_call!(
    /// fmi3SetUInt64: no UInt64 variables.
    set_uint64, SetUInt64, *const fmi3UInt64, "UInt64"
);
absent_call!(
    /// fmi3GetBinary (without its valueSizes, which are never written): no
    /// Binary variables.
    get_binary, GetBinary, *mut fmi3Binary, "Binary"
);
absent_call!(
    /// fmi3SetBinary (without its valueSizes, which are never read): no
    /// Binary variables.
    set_binary, SetBinary, *const fmi3Binary, "Binary"
);

/// The clock functions: only the value references are read; this FMU has
/// no clocks ([`Instance3::clock_call`]).
///
/// # Safety
/// `c` as for [`free_instance`]; `vr` is NULL or holds `nvr` elements.
pub unsafe fn clock_call<S: Slave>(
    c: fmi3Instance,
    call: Call3,
    vr: *const fmi3ValueReference,
    nvr: usize,
) -> fmi3Status {
    let body = |i: &mut Instance3<S>| {
        // SAFETY: per this function's contract.
        let vrs = unsafe { input(vr, nvr) };
        i.trace(|| format!("{}(vr={}, nvr={nvr})", call.name(), list(vrs)));
        match vrs {
            Some(vrs) => i.clock_call(call, vrs),
            None => i.argument_error(call, "valueReferences[] is NULL"),
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, call, body) }
}

/// The clock functions' extra array types, for the export macro.
pub type ClockValue = fmi3Clock;
/// The interval qualifier, for the export macro.
pub type Qualifier = fmi3IntervalQualifier;

/// fmi3GetNumberOfVariableDependencies and fmi3GetVariableDependencies:
/// refused ([`Instance3::variable_dependencies`]).
///
/// # Safety
/// `c` as for [`free_instance`].
pub unsafe fn variable_dependencies<S: Slave>(
    c: fmi3Instance,
    call: Call3,
    dependent: fmi3ValueReference,
) -> fmi3Status {
    let body = |i: &mut Instance3<S>| {
        i.trace(|| format!("{}(valueReference={dependent})", call.name()));
        i.variable_dependencies(call)
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, call, body) }
}

/// fmi3GetDirectionalDerivative: the slices, the trace, NULL arrays
/// refused, then [`Instance3::get_directional_derivative`].
///
/// # Safety
/// `c` as for [`free_instance`]; each array is NULL or holds its count of
/// elements.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_directional_derivative<S: Slave>(
    c: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const fmi3ValueReference,
    n_knowns: usize,
    seed: *const fmi3Float64,
    n_seed: usize,
    sensitivity: *mut fmi3Float64,
    n_sensitivity: usize,
) -> fmi3Status {
    const CALL: Call3 = Call3::GetDirectionalDerivative;
    let body = |i: &mut Instance3<S>| {
        // SAFETY: per this function's contract.
        let (unknowns, knowns, seed, sensitivity) = unsafe {
            (
                input(unknowns, n_unknowns),
                input(knowns, n_knowns),
                input(seed, n_seed),
                output(sensitivity, n_sensitivity),
            )
        };
        i.trace(|| {
            format!(
                "{}(unknowns={}, knowns={}, seed={})",
                CALL.name(),
                list(unknowns),
                list(knowns),
                list(seed)
            )
        });
        match (unknowns, knowns, seed, sensitivity) {
            (Some(u), Some(k), Some(s), Some(out)) => i.get_directional_derivative(u, k, s, out),
            (None, ..) => i.argument_error(CALL, "unknowns[] is NULL"),
            (_, None, ..) => i.argument_error(CALL, "knowns[] is NULL"),
            (_, _, None, _) => i.argument_error(CALL, "seed[] is NULL"),
            (.., None) => i.argument_error(CALL, "sensitivity[] is NULL"),
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// fmi3GetAdjointDerivative: refused.
///
/// # Safety
/// `c` as for [`free_instance`].
pub unsafe fn derivative_call<S: Slave>(c: fmi3Instance, call: Call3) -> fmi3Status {
    let body = |i: &mut Instance3<S>| {
        i.trace(|| format!("{}(...)", call.name()));
        i.get_adjoint_derivative()
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, call, body) }
}

/// fmi3GetOutputDerivatives: refused (maxOutputDerivativeOrder 0).
///
/// # Safety
/// `c` as for [`free_instance`].
pub unsafe fn get_output_derivatives<S: Slave>(c: fmi3Instance) -> fmi3Status {
    let body = |i: &mut Instance3<S>| {
        i.trace(|| "fmi3GetOutputDerivatives(...)".to_owned());
        i.get_output_derivatives()
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, Call3::GetOutputDerivatives, body) }
}

/// fmi3ActivateModelPartition: never legal (no Scheduled Execution).
///
/// # Safety
/// `c` as for [`free_instance`].
pub unsafe fn activate_model_partition<S: Slave>(c: fmi3Instance) -> fmi3Status {
    let body = |i: &mut Instance3<S>| {
        i.trace(|| "fmi3ActivateModelPartition(...)".to_owned());
        i.activate_model_partition()
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, Call3::ActivateModelPartition, body) }
}

// ---- FMU states -----------------------------------------------------------

/// What storing an FMU state in a slot that holds something else logs.
const FOREIGN_SLOT: &str = "*FMUState is neither NULL nor an FMU state of this FMU";

/// fmi3GetFMUState.
///
/// # Safety
/// `c` as for [`free_instance`]; `state` is NULL or valid for reads and
/// writes, `*state` NULL or an FMU state of this FMU.
pub unsafe fn get_fmu_state<S: Slave>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    const CALL: Call3 = Call3::GetFMUState;
    let body = |i: &mut Instance3<S>| {
        i.trace(|| "fmi3GetFMUState()".to_owned());
        if !slot_ok(state) {
            return i.argument_error(CALL, "FMUState is NULL");
        }
        match i.get_fmu_state() {
            // SAFETY: `state` checked above; per this function's contract.
            Ok(snapshot) => unsafe {
                store_tagged(state, STATE_TAG, snapshot, || {
                    i.argument_error(CALL, FOREIGN_SLOT)
                })
            },
            Err(s) => s,
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// fmi3SetFMUState.
///
/// # Safety
/// `c` as for [`free_instance`]; `state` NULL or an FMU state of this FMU.
pub unsafe fn set_fmu_state<S: Slave>(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    const CALL: Call3 = Call3::SetFMUState;
    let body = |i: &mut Instance3<S>| {
        i.trace(|| "fmi3SetFMUState()".to_owned());
        // SAFETY: per this function's contract.
        match unsafe { fmu_state::<S>(state) } {
            Some(b) => i.set_fmu_state(b),
            None => i.argument_error(CALL, "FMUState is not an FMU state of this FMU"),
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// fmi3FreeFMUState: frees `*state` and sets it to NULL (NULL `*state`
/// is fmi3OK: nothing to free).
///
/// # Safety
/// `c` as for [`free_instance`]; `state` as for [`get_fmu_state`].
pub unsafe fn free_fmu_state<S: Slave>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    const CALL: Call3 = Call3::FreeFMUState;
    let body = |i: &mut Instance3<S>| {
        i.trace(|| "fmi3FreeFMUState()".to_owned());
        if !slot_ok(state) {
            return i.argument_error(CALL, "FMUState is NULL");
        }
        let s = i.free_fmu_state();
        if s != Status::Ok {
            return s;
        }
        // SAFETY: `state` checked above (contract).
        let existing = unsafe { *state };
        if existing.is_null() {
            return Status::Ok;
        }
        // SAFETY: per this function's contract.
        if unsafe { fmu_state::<S>(existing) }.is_none() {
            return i.argument_error(CALL, "*FMUState is not an FMU state of this FMU");
        }
        // SAFETY: a live FMU state (tag checked) made by `store`; freed
        // once, and the importer's pointer set to NULL.
        unsafe {
            free_tagged::<Snapshot<S>>(existing);
            *state = ptr::null_mut();
        }
        Status::Ok
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// fmi3SerializedFMUStateSize.
///
/// # Safety
/// `c` as for [`free_instance`]; `state` as for [`set_fmu_state`]; `size`
/// NULL or valid for a write.
pub unsafe fn serialized_fmu_state_size<S: Slave>(
    c: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    const CALL: Call3 = Call3::SerializedFMUStateSize;
    let body = |i: &mut Instance3<S>| {
        i.trace(|| "fmi3SerializedFMUStateSize()".to_owned());
        // SAFETY: per this function's contract.
        let Some(b) = (unsafe { fmu_state::<S>(state) }) else {
            return i.argument_error(CALL, "FMUState is not an FMU state of this FMU");
        };
        if size.is_null() || !size.is_aligned() {
            return i.argument_error(CALL, "size is NULL");
        }
        match i.serialized_fmu_state_size(b) {
            Ok(n) => {
                // SAFETY: checked above (contract).
                unsafe { put(size, n) };
                Status::Ok
            }
            Err(s) => s,
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// fmi3SerializeFMUState.
///
/// # Safety
/// `c` as for [`free_instance`]; `state` as for [`set_fmu_state`];
/// `bytes` NULL or `size` writable bytes.
pub unsafe fn serialize_fmu_state<S: Slave>(
    c: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    const CALL: Call3 = Call3::SerializeFMUState;
    let body = |i: &mut Instance3<S>| {
        i.trace(|| format!("fmi3SerializeFMUState(size={size})"));
        // SAFETY: per this function's contract.
        let Some(b) = (unsafe { fmu_state::<S>(state) }) else {
            return i.argument_error(CALL, "FMUState is not an FMU state of this FMU");
        };
        // SAFETY: per this function's contract.
        match unsafe { output(bytes, size) } {
            Some(out) => i.serialize_fmu_state(b, out),
            None => i.argument_error(CALL, "serializedState is NULL"),
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// fmi3DeserializeFMUState: a new FMU state in `*state`, or the one
/// `*state` points to overwritten.
///
/// # Safety
/// `c` as for [`free_instance`]; `bytes` NULL or `size` readable bytes;
/// `state` as for [`get_fmu_state`].
pub unsafe fn deserialize_fmu_state<S: Slave>(
    c: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    const CALL: Call3 = Call3::DeserializeFMUState;
    let body = |i: &mut Instance3<S>| {
        i.trace(|| format!("fmi3DeserializeFMUState(size={size})"));
        if !slot_ok(state) {
            return i.argument_error(CALL, "FMUState is NULL");
        }
        // SAFETY: per this function's contract.
        let Some(data) = (unsafe { input(bytes, size) }) else {
            return i.argument_error(CALL, "serializedState is NULL");
        };
        match i.deserialize_fmu_state(data) {
            // SAFETY: `state` checked above; per this function's contract.
            Ok(snapshot) => unsafe {
                store_tagged(state, STATE_TAG, snapshot, || {
                    i.argument_error(CALL, FOREIGN_SLOT)
                })
            },
            Err(s) => s,
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

// ---- Co-Simulation ----------------------------------------------------------

/// fmi3DoStep: the four outputs are written for fmi3OK and fmi3Discard.
///
/// # Safety
/// `c` as for [`free_instance`]; each output pointer valid for a write.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<S: Slave>(
    c: fmi3Instance,
    t: fmi3Float64,
    h: fmi3Float64,
    no_set_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    const CALL: Call3 = Call3::DoStep;
    let body = |i: &mut Instance3<S>| {
        i.trace(|| {
            format!(
                "fmi3DoStep(currentCommunicationPoint={t:?}, communicationStepSize={h:?}, \
                 noSetFMUStatePriorToCurrentPoint={no_set_prior})"
            )
        });
        let outputs_ok = [
            event_handling_needed.is_null() || !event_handling_needed.is_aligned(),
            terminate_simulation.is_null() || !terminate_simulation.is_aligned(),
            early_return.is_null() || !early_return.is_aligned(),
            last_successful_time.is_null() || !last_successful_time.is_aligned(),
        ];
        if outputs_ok.iter().any(|bad| *bad) {
            return i.argument_error(
                CALL,
                "eventHandlingNeeded, terminateSimulation, earlyReturn or lastSuccessfulTime is NULL",
            );
        }
        let (status, report) = i.do_step(t, h, no_set_prior);
        if let Some(r) = report {
            // SAFETY: each pointer checked above (contract).
            unsafe {
                put(event_handling_needed, r.event_handling_needed);
                put(terminate_simulation, r.terminate_simulation);
                put(early_return, r.early_return);
                put(last_successful_time, r.last_successful_time);
            }
        }
        status
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

// ---- Model Exchange ---------------------------------------------------------

/// fmi3UpdateDiscreteStates: the six outputs are written on success.
///
/// # Safety
/// `c` as for [`free_instance`]; each output pointer valid for a write.
#[allow(clippy::too_many_arguments)]
pub unsafe fn update_discrete_states<S: Slave>(
    c: fmi3Instance,
    discrete_states_need_update: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    nominals_changed: *mut fmi3Boolean,
    values_changed: *mut fmi3Boolean,
    next_event_time_defined: *mut fmi3Boolean,
    next_event_time: *mut fmi3Float64,
) -> fmi3Status {
    const CALL: Call3 = Call3::UpdateDiscreteStates;
    let body = |i: &mut Instance3<S>| {
        i.trace(|| "fmi3UpdateDiscreteStates()".to_owned());
        let flags = [
            discrete_states_need_update,
            terminate_simulation,
            nominals_changed,
            values_changed,
            next_event_time_defined,
        ];
        if flags.iter().any(|p| p.is_null() || !p.is_aligned())
            || next_event_time.is_null()
            || !next_event_time.is_aligned()
        {
            return i.argument_error(CALL, "an output argument is NULL");
        }
        match i.update_discrete_states() {
            Ok(u) => {
                // SAFETY: each pointer checked above (contract).
                unsafe {
                    put(discrete_states_need_update, u.new_discrete_states_needed);
                    put(terminate_simulation, u.terminate_simulation);
                    put(nominals_changed, u.nominals_of_continuous_states_changed);
                    put(values_changed, u.values_of_continuous_states_changed);
                    put(next_event_time_defined, u.next_event_time.is_some());
                    put(next_event_time, u.next_event_time.unwrap_or(0.0));
                }
                Status::Ok
            }
            Err(s) => s,
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// fmi3CompletedIntegratorStep.
///
/// # Safety
/// `c` as for [`free_instance`]; each output pointer valid for a write.
pub unsafe fn completed_integrator_step<S: Slave>(
    c: fmi3Instance,
    no_set_prior: fmi3Boolean,
    enter_event_mode: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
) -> fmi3Status {
    const CALL: Call3 = Call3::CompletedIntegratorStep;
    let body = |i: &mut Instance3<S>| {
        i.trace(|| {
            format!("fmi3CompletedIntegratorStep(noSetFMUStatePriorToCurrentPoint={no_set_prior})")
        });
        if [enter_event_mode, terminate_simulation]
            .iter()
            .any(|p| p.is_null() || !p.is_aligned())
        {
            return i.argument_error(CALL, "enterEventMode or terminateSimulation is NULL");
        }
        match i.completed_integrator_step(no_set_prior) {
            Ok(step) => {
                // SAFETY: each pointer checked above (contract).
                unsafe {
                    put(enter_event_mode, step.enter_event_mode);
                    put(terminate_simulation, step.terminate_simulation);
                }
                Status::Ok
            }
            Err(s) => s,
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// fmi3SetTime.
///
/// # Safety
/// `c` as for [`free_instance`].
pub unsafe fn set_time<S: Slave>(c: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    let body = |i: &mut Instance3<S>| {
        i.trace(|| format!("fmi3SetTime(time={time:?})"));
        i.set_time(time)
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, Call3::SetTime, body) }
}

/// fmi3SetContinuousStates.
///
/// # Safety
/// `c` as for [`free_instance`]; `x` NULL or `nx` elements.
pub unsafe fn set_continuous_states<S: Slave>(
    c: fmi3Instance,
    x: *const fmi3Float64,
    nx: usize,
) -> fmi3Status {
    const CALL: Call3 = Call3::SetContinuousStates;
    let body = |i: &mut Instance3<S>| {
        // SAFETY: per this function's contract.
        let xs = unsafe { input(x, nx) };
        i.trace(|| format!("fmi3SetContinuousStates(x={}, nx={nx})", list(xs)));
        match xs {
            Some(xs) => i.set_continuous_states(xs),
            None => i.argument_error(CALL, "continuousStates[] is NULL"),
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// A Model Exchange call that fills a vector of `n` values.
macro_rules! vector_call {
    ($(#[$doc:meta])* $name:ident, $call:ident, $method:ident, $what:literal) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` as for [`free_instance`]; `out` NULL or `n` writable elements.
        pub unsafe fn $name<S: Slave>(c: fmi3Instance, out: *mut fmi3Float64, n: usize) -> fmi3Status {
            const CALL: Call3 = Call3::$call;
            let body = |i: &mut Instance3<S>| {
                i.trace(|| format!("{}(n={n})", CALL.name()));
                // SAFETY: per this function's contract.
                match unsafe { output(out, n) } {
                    Some(out) => i.$method(out),
                    None => i.argument_error(CALL, concat!($what, "[] is NULL")),
                }
            };
            // SAFETY: per this function's contract.
            unsafe { with_instance::<S>(c, CALL, body) }
        }
    };
}

vector_call!(
    /// fmi3GetContinuousStateDerivatives.
    get_continuous_state_derivatives, GetContinuousStateDerivatives,
    get_continuous_state_derivatives, "derivatives"
);
vector_call!(
    /// fmi3GetEventIndicators.
    get_event_indicators, GetEventIndicators, get_event_indicators, "eventIndicators"
);
vector_call!(
    /// fmi3GetContinuousStates.
    get_continuous_states, GetContinuousStates, get_continuous_states, "continuousStates"
);
vector_call!(
    /// fmi3GetNominalsOfContinuousStates.
    get_nominals_of_continuous_states, GetNominalsOfContinuousStates,
    get_nominals_of_continuous_states, "nominals"
);

/// fmi3GetNumberOfEventIndicators and fmi3GetNumberOfContinuousStates.
///
/// # Safety
/// `c` as for [`free_instance`]; `n` NULL or valid for a write.
pub unsafe fn get_number_of<S: Slave>(c: fmi3Instance, call: Call3, n: *mut usize) -> fmi3Status {
    let body = |i: &mut Instance3<S>| {
        i.trace(|| format!("{}()", call.name()));
        if n.is_null() || !n.is_aligned() {
            return i.argument_error(call, "the output argument is NULL");
        }
        let count = if call == Call3::GetNumberOfEventIndicators {
            i.number_of_event_indicators()
        } else {
            i.number_of_continuous_states()
        };
        match count {
            Ok(count) => {
                // SAFETY: checked above (contract).
                unsafe { put(n, count) };
                Status::Ok
            }
            Err(s) => s,
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, call, body) }
}
