//! The common functions: those without an instance, instantiation and
//! freeing, debug logging, setup, initialization, terminate and reset.

use super::*;

/// fmi2GetTypesPlatform: "default".
pub fn get_types_platform() -> *const c_char {
    fmi2TypesPlatform.as_ptr().cast()
}

/// fmi2GetVersion: "2.0".
pub fn get_version() -> *const c_char {
    fmi2Version.as_ptr().cast()
}

/// fmi2Instantiate for model `S`.
///
/// # Safety
/// The FMI 2.0 contract of fmi2Instantiate: every pointer is NULL or valid
/// for the call (the strings are copied); `functions` points to a struct
/// whose logger, if not NULL, can be called with its componentEnvironment
/// for the lifetime of the instance.
pub unsafe fn instantiate<S: Slave>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let callbacks = if functions.is_aligned() {
        // SAFETY: `functions` is NULL or valid for the call (contract); it
        // is only read, and copied.
        unsafe { functions.as_ref() }.copied()
    } else {
        None
    };
    let sink = callbacks.and_then(|f| {
        f.logger.map(|_| CLogger {
            logger: f.logger,
            environment: f.componentEnvironment,
        })
    });
    let make = || {
        // SAFETY: the strings are NULL or valid during the call (contract).
        let (name, guid, resources) = unsafe {
            (
                lossy(instance_name),
                lossy(fmu_guid),
                lossy(fmu_resource_location),
            )
        };
        let args = InstantiateArgs {
            instance_name: name.as_deref(),
            fmu_type,
            guid: guid.as_deref(),
            resource_location: resources.as_deref(),
            visible: flag(visible),
            logging_on: flag(logging_on),
        };
        let sink = sink.map(|s| Box::new(s) as Box<dyn LogSink>);
        Instance::<S>::instantiate(args, sink).map(|instance| new_tagged(INSTANCE_TAG, instance))
    };
    let report = |panic: &str| {
        if let Some(sink) = sink {
            let message = format!("fmi2Instantiate: panic: {panic}");
            let logger = Logger::new("", S::info().log_categories, Some(Box::new(sink)), true);
            logger.log(Status::Fatal, Status::Fatal.category(), &message);
        }
    };
    instantiate_guarded(make, report)
}

/// fmi2FreeInstance: releases the instance (a NULL or foreign pointer is
/// ignored).
///
/// # Safety
/// `c` is NULL or a live instance of `S`; it must not be used afterwards.
pub unsafe fn free_instance<S: Slave>(c: fmi2Component) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: per this function's contract.
        let Some(i) = (unsafe { instance::<S>(c) }) else {
            return;
        };
        i.trace(|| "fmi2FreeInstance()".to_string());
        if i.free_instance() == Status::Ok {
            // SAFETY: `c` was made by `instantiate` (its tag checked above)
            // and the importer frees it once.
            unsafe { free_tagged::<Instance<S>>(c) };
        }
    }));
}

/// fmi2SetDebugLogging.
///
/// # Safety
/// `c` as for [`free_instance`]; `categories` is NULL or holds `n` strings,
/// each NULL or NUL-terminated.
pub unsafe fn set_debug_logging<S: Slave>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    const CALL: Call = Call::SetDebugLogging;
    let body = |i: &mut Instance<S>| {
        // SAFETY: per this function's contract.
        let Some(pointers) = (unsafe { input(categories, n) }) else {
            i.trace(|| {
                format!(
                    "fmi2SetDebugLogging(loggingOn={logging_on}, nCategories={n}, categories=NULL)"
                )
            });
            return i.argument_error(CALL, "categories[] is NULL");
        };
        let mut names = Vec::with_capacity(n);
        for (k, &p) in pointers.iter().enumerate() {
            // SAFETY: per this function's contract.
            match unsafe { string(p) } {
                Some(s) => names.push(s.to_string_lossy()),
                None => return i.argument_error(CALL, &format!("categories[{k}] is NULL")),
            }
        }
        let names: Vec<&str> = names.iter().map(|s| s.as_ref()).collect();
        i.trace(|| {
            format!(
                "fmi2SetDebugLogging(loggingOn={logging_on}, nCategories={n}, categories={names:?})"
            )
        });
        i.set_debug_logging(flag(logging_on), &names)
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// fmi2SetupExperiment.
///
/// # Safety
/// `c` as for [`free_instance`].
pub unsafe fn setup_experiment<S: Slave>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    let body = |i: &mut Instance<S>| {
        i.trace(|| {
            format!(
                "fmi2SetupExperiment(toleranceDefined={tolerance_defined}, tolerance={tolerance:?}, \
                 startTime={start_time:?}, stopTimeDefined={stop_time_defined}, stopTime={stop_time:?})"
            )
        });
        i.setup_experiment(
            flag(tolerance_defined).then_some(tolerance),
            start_time,
            flag(stop_time_defined).then_some(stop_time),
        )
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, Call::SetupExperiment, body) }
}

no_argument_call!(
    /// fmi2EnterInitializationMode.
    enter_initialization_mode, EnterInitializationMode, enter_initialization_mode
);
no_argument_call!(
    /// fmi2ExitInitializationMode.
    exit_initialization_mode, ExitInitializationMode, exit_initialization_mode
);
no_argument_call!(
    /// fmi2Terminate.
    terminate, Terminate, terminate
);
no_argument_call!(
    /// fmi2Reset.
    reset, Reset, reset
);
no_argument_call!(
    /// fmi2CancelStep: always an illegal call, see [`Instance::cancel_step`].
    cancel_step, CancelStep, cancel_step
);
