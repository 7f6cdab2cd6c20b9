//! fmi2Get* and fmi2Set* for the four types.

use super::*;

/// A getter of one type: `vr` and `value` as slices of `nvr` elements, the
/// call traced, NULL arrays refused, then `$body` with the instance and the
/// two slices.
macro_rules! get_call {
    ($(#[$doc:meta])* $name:ident, $call:ident, $t:ty,
     |$i:ident, $vrs:ident, $out:ident| $body:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` as for [`free_instance`]; `vr` and `value` are NULL or hold
        /// `nvr` elements.
        pub unsafe fn $name<S: Slave>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut $t,
        ) -> fmi2Status {
            const CALL: Call = Call::$call;
            let body = |$i: &mut Instance<S>| {
                // SAFETY: per this function's contract.
                let (vrs, out) = unsafe { (input(vr, nvr), output(value, nvr)) };
                $i.trace(|| format!("{}(vr={}, nvr={nvr})", CALL.name(), list(vrs)));
                match (vrs, out) {
                    (Some($vrs), Some($out)) => $body,
                    (None, _) => $i.argument_error(CALL, "vr[] is NULL"),
                    (_, None) => $i.argument_error(CALL, "value[] is NULL"),
                }
            };
            // SAFETY: per this function's contract.
            unsafe { with_instance::<S>(c, CALL, body) }
        }
    };
}

/// A setter of one type, like [`get_call!`]: the values are traced too.
macro_rules! set_call {
    ($(#[$doc:meta])* $name:ident, $call:ident, $t:ty,
     |$i:ident, $vrs:ident, $values:ident| $body:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` as for [`free_instance`]; `vr` and `value` are NULL or hold
        /// `nvr` elements.
        pub unsafe fn $name<S: Slave>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const $t,
        ) -> fmi2Status {
            const CALL: Call = Call::$call;
            let body = |$i: &mut Instance<S>| {
                // SAFETY: per this function's contract.
                let (vrs, values) = unsafe { (input(vr, nvr), input(value, nvr)) };
                $i.trace(|| {
                    format!(
                        "{}(vr={}, nvr={nvr}, value={})",
                        CALL.name(),
                        list(vrs),
                        list(values)
                    )
                });
                match (vrs, values) {
                    (Some($vrs), Some($values)) => $body,
                    (None, _) => $i.argument_error(CALL, "vr[] is NULL"),
                    (_, None) => $i.argument_error(CALL, "value[] is NULL"),
                }
            };
            // SAFETY: per this function's contract.
            unsafe { with_instance::<S>(c, CALL, body) }
        }
    };
}

get_call!(
    /// fmi2GetReal.
    get_real, GetReal, fmi2Real, |i, vrs, out| i.get_real(vrs, out)
);
get_call!(
    /// fmi2GetInteger.
    get_integer, GetInteger, fmi2Integer, |i, vrs, out| i.get_integer(vrs, out)
);
get_call!(
    /// fmi2GetBoolean (written as fmi2True or fmi2False, without allocating).
    get_boolean, GetBoolean, fmi2Boolean,
    |i, vrs, out| i.get_boolean_as(vrs, out, to_fmi2_boolean)
);
get_call!(
    /// fmi2GetString: the strings stay valid until the next fmi2GetString,
    /// fmi2Reset or fmi2FreeInstance on the instance.
    get_string, GetString, fmi2String,
    |i, vrs, out| match i.get_string(vrs) {
        Ok(strings) => {
            for (o, s) in out.iter_mut().zip(strings) {
                *o = s.as_ptr();
            }
            Status::Ok
        }
        Err(status) => status,
    }
);
set_call!(
    /// fmi2SetReal.
    set_real, SetReal, fmi2Real, |i, vrs, values| i.set_real(vrs, values)
);
set_call!(
    /// fmi2SetInteger.
    set_integer, SetInteger, fmi2Integer, |i, vrs, values| i.set_integer(vrs, values)
);
set_call!(
    /// fmi2SetBoolean (any non-zero value is true).
    set_boolean, SetBoolean, fmi2Boolean, |i, vrs, values| i.set_boolean_as(vrs, values, flag)
);

/// fmi2SetString (the strings are copied; each must be UTF-8).
///
/// # Safety
/// As for [`set_real`]; each string is NULL or NUL-terminated.
pub unsafe fn set_string<S: Slave>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    const CALL: Call = Call::SetString;
    let body = |i: &mut Instance<S>| {
        // SAFETY: per this function's contract.
        let (vrs, pointers) = unsafe { (input(vr, nvr), input(value, nvr)) };
        let mut strings = Vec::with_capacity(nvr);
        for (k, &p) in pointers.unwrap_or(&[]).iter().enumerate() {
            // SAFETY: per this function's contract.
            match unsafe { string(p) }.map(CStr::to_str) {
                Some(Ok(s)) => strings.push(s),
                Some(Err(_)) => {
                    return i.argument_error(CALL, &format!("value[{k}] is not UTF-8"));
                }
                None => return i.argument_error(CALL, &format!("value[{k}] is NULL")),
            }
        }
        i.trace(|| {
            format!(
                "fmi2SetString(vr={}, nvr={nvr}, value={strings:?})",
                list(vrs)
            )
        });
        match (vrs, pointers) {
            (Some(vrs), Some(_)) => i.set_string(vrs, &strings),
            (None, _) => i.argument_error(CALL, "vr[] is NULL"),
            (_, None) => i.argument_error(CALL, "value[] is NULL"),
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}
