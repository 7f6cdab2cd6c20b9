//! The FMU-state functions: get, set, free, serialize and deserialize.

use super::*;

/// What storing an FMU state in a slot that holds something else logs.
const FOREIGN_SLOT: &str = "*FMUstate is neither NULL nor an FMU state of this FMU";

/// fmi2GetFMUstate.
///
/// # Safety
/// `c` as for [`free_instance`]; `state` is NULL or points to an
/// `fmi2FMUstate` that is NULL or a state returned earlier for this model.
pub unsafe fn get_fmu_state<S: Slave>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    const CALL: Call = Call::GetFMUstate;
    let body = |i: &mut Instance<S>| {
        i.trace(|| format!("fmi2GetFMUstate(FMUstate={state:?})"));
        if !slot_ok(state) {
            return i.argument_error(CALL, "FMUstate is NULL");
        }
        match i.get_fmu_state() {
            // SAFETY: `state` checked above; its target per the contract.
            Ok(snapshot) => unsafe {
                store_tagged(state, STATE_TAG, snapshot, || {
                    i.argument_error(CALL, FOREIGN_SLOT)
                })
            },
            Err(status) => status,
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// fmi2SetFMUstate.
///
/// # Safety
/// `c` as for [`free_instance`]; `state` is NULL or a state returned for this
/// model and not yet freed.
pub unsafe fn set_fmu_state<S: Slave>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    const CALL: Call = Call::SetFMUstate;
    let body = |i: &mut Instance<S>| {
        i.trace(|| format!("fmi2SetFMUstate(FMUstate={state:?})"));
        // SAFETY: per this function's contract.
        match unsafe { fmu_state::<S>(state) } {
            Some(b) => i.set_fmu_state(b),
            None => i.argument_error(CALL, "FMUstate is NULL or not an FMU state of this FMU"),
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// fmi2FreeFMUstate: frees `*state` and sets it to NULL (NULL is a no-op).
///
/// # Safety
/// `c` as for [`free_instance`]; `state` as for [`get_fmu_state`].
pub unsafe fn free_fmu_state<S: Slave>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    const CALL: Call = Call::FreeFMUstate;
    let body = |i: &mut Instance<S>| {
        i.trace(|| format!("fmi2FreeFMUstate(FMUstate={state:?})"));
        if !slot_ok(state) {
            return i.argument_error(CALL, "FMUstate is NULL");
        }
        // SAFETY: `state` checked above.
        let existing = unsafe { *state };
        if existing.is_null() {
            return i.free_fmu_state();
        }
        // SAFETY: per this function's contract.
        if unsafe { fmu_state::<S>(existing) }.is_none() {
            return i.argument_error(CALL, "*FMUstate is not an FMU state of this FMU");
        }
        let status = i.free_fmu_state();
        if status == Status::Ok {
            // SAFETY: made by `store`, tag checked, freed once: the slot is
            // cleared.
            unsafe { free_tagged::<Snapshot<S>>(existing) };
            // SAFETY: `state` checked above.
            unsafe { *state = ptr::null_mut() };
        }
        status
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// fmi2SerializedFMUstateSize.
///
/// # Safety
/// `c` as for [`free_instance`]; `state` as for [`set_fmu_state`]; `size` is
/// NULL or writable.
pub unsafe fn serialized_fmu_state_size<S: Slave>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    const CALL: Call = Call::SerializedFMUstateSize;
    let body = |i: &mut Instance<S>| {
        i.trace(|| format!("fmi2SerializedFMUstateSize(FMUstate={state:?})"));
        // SAFETY: per this function's contract.
        let (b, out) = unsafe { (fmu_state::<S>(state), output(size, 1)) };
        match (b, out) {
            (Some(b), Some(out)) => match i.serialized_fmu_state_size(b) {
                Ok(n) => {
                    out[0] = n;
                    Status::Ok
                }
                Err(status) => status,
            },
            (None, _) => i.argument_error(CALL, "FMUstate is NULL or not an FMU state of this FMU"),
            (_, None) => i.argument_error(CALL, "size is NULL"),
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// fmi2SerializeFMUstate.
///
/// # Safety
/// `c` as for [`free_instance`]; `state` as for [`set_fmu_state`];
/// `serialized` is NULL or holds `size` writable bytes.
pub unsafe fn serialize_fmu_state<S: Slave>(
    c: fmi2Component,
    state: fmi2FMUstate,
    serialized: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const CALL: Call = Call::SerializeFMUstate;
    let body = |i: &mut Instance<S>| {
        i.trace(|| format!("fmi2SerializeFMUstate(FMUstate={state:?}, size={size})"));
        // SAFETY: per this function's contract; fmi2Byte is a C char, u8-sized.
        let (b, out) = unsafe { (fmu_state::<S>(state), output(serialized.cast::<u8>(), size)) };
        match (b, out) {
            (Some(b), Some(out)) => i.serialize_fmu_state(b, out),
            (None, _) => i.argument_error(CALL, "FMUstate is NULL or not an FMU state of this FMU"),
            (_, None) => i.argument_error(CALL, "serializedState is NULL"),
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}

/// fmi2DeSerializeFMUstate.
///
/// # Safety
/// `c` as for [`free_instance`]; `serialized` is NULL or holds `size`
/// readable bytes; `state` as for [`get_fmu_state`].
pub unsafe fn deserialize_fmu_state<S: Slave>(
    c: fmi2Component,
    serialized: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    const CALL: Call = Call::DeSerializeFMUstate;
    let body = |i: &mut Instance<S>| {
        i.trace(|| format!("fmi2DeSerializeFMUstate(size={size}, FMUstate={state:?})"));
        // SAFETY: per this function's contract; fmi2Byte is u8-sized.
        let Some(bytes) = (unsafe { input(serialized.cast::<u8>(), size) }) else {
            return i.argument_error(CALL, "serializedState is NULL");
        };
        if !slot_ok(state) {
            return i.argument_error(CALL, "FMUstate is NULL");
        }
        match i.deserialize_fmu_state(bytes) {
            // SAFETY: `state` checked above; its target per the contract.
            Ok(snapshot) => unsafe {
                store_tagged(state, STATE_TAG, snapshot, || {
                    i.argument_error(CALL, FOREIGN_SLOT)
                })
            },
            Err(status) => status,
        }
    };
    // SAFETY: per this function's contract.
    unsafe { with_instance::<S>(c, CALL, body) }
}
