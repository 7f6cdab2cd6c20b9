//! The Co-Simulation functions: the derivatives, fmi2DoStep and the status
//! queries.

use super::*;

/// fmi2GetDirectionalDerivative, see
/// [`Instance::get_directional_derivative`].
///
/// # Safety
/// `c` as for [`free_instance`]; `unknown` and `dv_unknown` are NULL or hold
/// `n_unknown` elements (`dv_unknown` writable), `known` and `dv_known` are
/// NULL or hold `n_known` elements.
pub unsafe fn get_directional_derivative<S: Slave>(
    c: fmi2Component,
    unknown: *const fmi2ValueReference,
    n_unknown: usize,
    known: *const fmi2ValueReference,
    n_known: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    const CALL: Call = Call::GetDirectionalDerivative;
    let body = |i: &mut Instance<S>| {
        // SAFETY: per this function's contract.
        let (unknowns, knowns, seeds, out) = unsafe {
            (
                input(unknown, n_unknown),
                input(known, n_known),
                input(dv_known, n_known),
                output(dv_unknown, n_unknown),
            )
        };
        i.trace(|| {
            format!(
                "fmi2GetDirectionalDerivative(vUnknown_ref={}, nUnknown={n_unknown}, \
                 vKnown_ref={}, nKnown={n_known}, dvKnown={})",
                list(unknowns),
                list(knowns),
                list(seeds)
            )
        });
        match (unknowns, knowns, seeds, out) {
            (Some(unknowns), Some(knowns), Some(seeds), Some(out)) => {
                i.get_directional_derivative(unknowns, knowns, seeds, out)
            }
            (None, ..) => i.argument_error(CALL, "vUnknown_ref is NULL or misaligned"),
            (_, None, ..) => i.argument_error(CALL, "vKnown_ref is NULL or misaligned"),
            (_, _, None, _) => i.argument_error(CALL, "dvKnown is NULL or misaligned"),
            (.., None) => i.argument_error(CALL, "dvUnknown is NULL or misaligned"),
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// fmi2SetRealInputDerivatives.
///
/// # Safety
/// `c` as for [`free_instance`]; `vr`, `order` and `value` are NULL or hold
/// `nvr` elements.
pub unsafe fn set_real_input_derivatives<S: Slave>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    const CALL: Call = Call::SetRealInputDerivatives;
    let body = |i: &mut Instance<S>| {
        // SAFETY: per this function's contract.
        let (vrs, orders, values) =
            unsafe { (input(vr, nvr), input(order, nvr), input(value, nvr)) };
        i.trace(|| {
            format!(
                "fmi2SetRealInputDerivatives(vr={}, nvr={nvr}, order={}, value={})",
                list(vrs),
                list(orders),
                list(values)
            )
        });
        match (vrs, orders, values) {
            (Some(vrs), Some(orders), Some(values)) => {
                i.set_real_input_derivatives(vrs, orders, values)
            }
            (None, _, _) => i.argument_error(CALL, "vr[] is NULL"),
            (_, None, _) => i.argument_error(CALL, "order[] is NULL"),
            (_, _, None) => i.argument_error(CALL, "value[] is NULL"),
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// fmi2GetRealOutputDerivatives: not provided, see
/// [`Instance::get_real_output_derivatives`].
///
/// # Safety
/// `c` as for [`free_instance`]; the arrays are not read or written.
pub unsafe fn get_real_output_derivatives<S: Slave>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    let body = |i: &mut Instance<S>| {
        i.trace(|| format!("fmi2GetRealOutputDerivatives(nvr={nvr})"));
        i.get_real_output_derivatives()
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, Call::GetRealOutputDerivatives, body) }
}

/// fmi2DoStep.
///
/// # Safety
/// `c` as for [`free_instance`].
pub unsafe fn do_step<S: Slave>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    let body = |i: &mut Instance<S>| {
        i.trace(|| {
            format!(
                "fmi2DoStep(currentCommunicationPoint={current_communication_point:?}, \
                 communicationStepSize={communication_step_size:?}, \
                 noSetFMUStatePriorToCurrentPoint={no_set_fmu_state_prior_to_current_point})"
            )
        });
        i.do_step(
            current_communication_point,
            communication_step_size,
            flag(no_set_fmu_state_prior_to_current_point),
        )
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, Call::DoStep, body) }
}

macro_rules! status_call {
    ($(#[$doc:meta])* $name:ident, $call:ident, $method:ident, $t:ty, $convert:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` as for [`free_instance`]; `value` is NULL or writable.
        pub unsafe fn $name<S: Slave>(
            c: fmi2Component,
            kind: fmi2StatusKind,
            value: *mut $t,
        ) -> fmi2Status {
            let body = |i: &mut Instance<S>| {
                i.trace(|| format!("{}(s={kind})", Call::$call.name()));
                // SAFETY: per this function's contract.
                let Some(out) = (unsafe { output(value, 1) }) else {
                    return i.argument_error(Call::$call, "value is NULL");
                };
                match i.$method(kind) {
                    Ok(x) => {
                        out[0] = $convert(x);
                        Status::Ok
                    }
                    Err(status) => status,
                }
            };
            // SAFETY: per this function's contract.
            unsafe { with_instance::<S>(c, Call::$call, body) }
        }
    };
}

status_call!(
    /// fmi2GetStatus.
    get_status, GetStatus, get_status, fmi2Status, to_fmi2
);
status_call!(
    /// fmi2GetRealStatus.
    get_real_status, GetRealStatus, get_real_status, fmi2Real, |x| x
);
status_call!(
    /// fmi2GetIntegerStatus.
    get_integer_status, GetIntegerStatus, get_integer_status, fmi2Integer, |x| x
);
status_call!(
    /// fmi2GetBooleanStatus.
    get_boolean_status, GetBooleanStatus, get_boolean_status, fmi2Boolean, to_fmi2_boolean
);
status_call!(
    /// fmi2GetStringStatus (a static string).
    get_string_status, GetStringStatus, get_string_status, fmi2String, |s: &'static CStr| s.as_ptr()
);
