//! The Model Exchange functions (FMI 2.0.4, section 3.2.1): the mode
//! changes, the time, the continuous states, their derivatives and
//! nominals, the event indicators and the event iteration.

use fmi_sys::fmi2::fmi2EventInfo;

use super::*;

no_argument_call!(
    /// fmi2EnterEventMode.
    enter_event_mode, EnterEventMode, enter_event_mode
);
no_argument_call!(
    /// fmi2EnterContinuousTimeMode.
    enter_continuous_time_mode, EnterContinuousTimeMode, enter_continuous_time_mode
);

/// fmi2NewDiscreteStates: fills `*event_info` when the call succeeds.
///
/// # Safety
/// `c` as for [`free_instance`]; `event_info` is NULL or writable.
pub unsafe fn new_discrete_states<S: Slave>(
    c: fmi2Component,
    event_info: *mut fmi2EventInfo,
) -> fmi2Status {
    const CALL: Call = Call::NewDiscreteStates;
    let body = |i: &mut Instance<S>| {
        i.trace(|| format!("fmi2NewDiscreteStates(fmi2eventInfo={event_info:?})"));
        // SAFETY: per this function's contract.
        let Some(out) = (unsafe { output(event_info, 1) }) else {
            return i.argument_error(CALL, "fmi2eventInfo is NULL");
        };
        match i.new_discrete_states() {
            Ok(u) => {
                out[0] = fmi2EventInfo {
                    newDiscreteStatesNeeded: to_fmi2_boolean(u.new_discrete_states_needed),
                    terminateSimulation: to_fmi2_boolean(u.terminate_simulation),
                    nominalsOfContinuousStatesChanged: to_fmi2_boolean(
                        u.nominals_of_continuous_states_changed,
                    ),
                    valuesOfContinuousStatesChanged: to_fmi2_boolean(
                        u.values_of_continuous_states_changed,
                    ),
                    nextEventTimeDefined: to_fmi2_boolean(u.next_event_time.is_some()),
                    nextEventTime: u.next_event_time.unwrap_or(0.0),
                };
                Status::Ok
            }
            Err(status) => status,
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// fmi2CompletedIntegratorStep: writes both flags when the call succeeds.
///
/// # Safety
/// `c` as for [`free_instance`]; `enter_event_mode` and
/// `terminate_simulation` are NULL or writable.
pub unsafe fn completed_integrator_step<S: Slave>(
    c: fmi2Component,
    no_set_fmu_state_prior_to_current_point: fmi2Boolean,
    enter_event_mode: *mut fmi2Boolean,
    terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
    const CALL: Call = Call::CompletedIntegratorStep;
    let body = |i: &mut Instance<S>| {
        i.trace(|| {
            format!(
                "fmi2CompletedIntegratorStep(noSetFMUStatePriorToCurrentPoint=\
                 {no_set_fmu_state_prior_to_current_point})"
            )
        });
        // SAFETY: per this function's contract.
        let (event, terminate) =
            unsafe { (output(enter_event_mode, 1), output(terminate_simulation, 1)) };
        match (event, terminate) {
            (Some(event), Some(terminate)) => {
                match i.completed_integrator_step(flag(no_set_fmu_state_prior_to_current_point)) {
                    Ok(step) => {
                        event[0] = to_fmi2_boolean(step.enter_event_mode);
                        terminate[0] = to_fmi2_boolean(step.terminate_simulation);
                        Status::Ok
                    }
                    Err(status) => status,
                }
            }
            (None, _) => i.argument_error(CALL, "enterEventMode is NULL"),
            (_, None) => i.argument_error(CALL, "terminateSimulation is NULL"),
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// fmi2SetTime.
///
/// # Safety
/// `c` as for [`free_instance`].
pub unsafe fn set_time<S: Slave>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    let body = |i: &mut Instance<S>| {
        i.trace(|| format!("fmi2SetTime(time={time:?})"));
        i.set_time(time)
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, Call::SetTime, body) }
}

/// fmi2SetContinuousStates.
///
/// # Safety
/// `c` as for [`free_instance`]; `x` is NULL or holds `nx` elements.
pub unsafe fn set_continuous_states<S: Slave>(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    const CALL: Call = Call::SetContinuousStates;
    let body = |i: &mut Instance<S>| {
        // SAFETY: per this function's contract.
        let states = unsafe { input(x, nx) };
        i.trace(|| format!("fmi2SetContinuousStates(x={}, nx={nx})", list(states)));
        match states {
            Some(states) => i.set_continuous_states(states),
            None => i.argument_error(CALL, "x[] is NULL"),
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// A vector getter: `$arg` as a writable slice of `$n` elements, the call
/// traced, a NULL array refused, then the instance's `$method`.
macro_rules! vector_call {
    ($(#[$doc:meta])* $name:ident, $call:ident, $method:ident, $arg:literal, $n:literal) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` as for [`free_instance`]; the array is NULL or holds `n`
        /// writable elements.
        pub unsafe fn $name<S: Slave>(c: fmi2Component, array: *mut fmi2Real, n: usize) -> fmi2Status {
            const CALL: Call = Call::$call;
            let body = |i: &mut Instance<S>| {
                i.trace(|| format!("{}({}={array:?}, {}={n})", CALL.name(), $arg, $n));
                // SAFETY: per this function's contract.
                match unsafe { output(array, n) } {
                    Some(out) => i.$method(out),
                    None => i.argument_error(CALL, concat!($arg, "[] is NULL")),
                }
            };
            // SAFETY: per this function's contract.
            unsafe { with_instance::<S>(c, CALL, body) }
        }
    };
}

vector_call!(
    /// fmi2GetDerivatives.
    get_derivatives, GetDerivatives, get_derivatives, "derivatives", "nx"
);
vector_call!(
    /// fmi2GetEventIndicators.
    get_event_indicators, GetEventIndicators, get_event_indicators, "eventIndicators", "ni"
);
vector_call!(
    /// fmi2GetContinuousStates.
    get_continuous_states, GetContinuousStates, get_continuous_states, "x", "nx"
);
vector_call!(
    /// fmi2GetNominalsOfContinuousStates.
    get_nominals_of_continuous_states, GetNominalsOfContinuousStates,
    get_nominals_of_continuous_states, "x_nominal", "nx"
);
