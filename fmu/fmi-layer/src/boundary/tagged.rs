//! What the FMI 2.0 and FMI 3.0 sides share about the pointers they hand
//! out: every instance and every FMU state is a tagged allocation (a `u64`
//! tag, then the value), so that a pointer of another kind is refused
//! before it is used; FMU states are stored in the importer's slot; and
//! every call on an instance runs inside one panic boundary.
//!
//! Each side keeps its own tags (`fmi2inst`, `fmi3stat`, ...), its own
//! status type and its own messages; what is here is generic over the
//! value behind the pointer.

use std::ffi::c_void;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr;

use super::panic_message;
use crate::logging::Status;

/// What an instance or an FMU-state pointer points to.
#[repr(C)]
struct Tagged<T> {
    tag: u64,
    value: T,
}

/// A new allocation of `value` behind `tag`, as the pointer the importer gets.
pub(crate) fn new_tagged<T>(tag: u64, value: T) -> *mut c_void {
    Box::into_raw(Box::new(Tagged { tag, value })).cast()
}

/// The value behind `p`, if `p` is not NULL, aligned, and carries `tag`.
///
/// # Safety
/// `p` is NULL or a pointer made by [`new_tagged`] (for a `T` if its tag is
/// `tag`) and not yet freed, with no other reference to its value alive.
pub(crate) unsafe fn tagged<'a, T>(p: *mut c_void, tag: u64) -> Option<&'a mut T> {
    let b = p.cast::<Tagged<T>>();
    if b.is_null() || !b.is_aligned() {
        return None;
    }
    // SAFETY: per the contract `p` points to a tagged allocation; the tag is
    // read first so that a pointer to another kind of object is refused
    // before a reference to the whole allocation is made.
    let found = unsafe { ptr::read(b.cast::<u64>()) };
    if found != tag {
        return None;
    }
    // SAFETY: as above; the importer makes no other call on this instance
    // while this one runs (FMI 2.0 section 2.1.5, FMI 3.0 alike), so the
    // reference is unique.
    Some(unsafe { &mut (*b).value })
}

/// Frees the allocation behind `p`; its tag is cleared first, so that a
/// second free of a not-yet-reused block is more likely refused.
///
/// # Safety
/// `p` was made by [`new_tagged`] for a `T`, its tag has been checked, and
/// it is not used again.
pub(crate) unsafe fn free_tagged<T>(p: *mut c_void) {
    // SAFETY: per the contract, made by Box::into_raw in `new_tagged` and
    // freed once, here.
    let mut b = unsafe { Box::from_raw(p.cast::<Tagged<T>>()) };
    b.tag = 0;
    drop(b);
}

/// Whether an FMU-state slot can be read and written.
pub(crate) fn slot_ok<T>(slot: *mut *mut T) -> bool {
    !slot.is_null() && slot.is_aligned()
}

/// Stores `value` in `*slot`: a new allocation behind `tag` when `*slot`
/// is NULL, else in place of the value `*slot` points to (FMI 2.0 section
/// 2.1.8, FMI 3.0 alike), and [`Status::Ok`]; when `*slot` is neither NULL
/// nor a `T` with `tag`, nothing is stored and the status is `foreign()`'s.
///
/// # Safety
/// `slot` is valid for reads and writes; `*slot` as `p` for [`tagged`].
pub(crate) unsafe fn store_tagged<T>(
    slot: *mut *mut c_void,
    tag: u64,
    value: T,
    foreign: impl FnOnce() -> Status,
) -> Status {
    // SAFETY: per this function's contract.
    let existing = unsafe { *slot };
    if existing.is_null() {
        // SAFETY: per this function's contract.
        unsafe { *slot = new_tagged(tag, value) };
        return Status::Ok;
    }
    // SAFETY: per this function's contract.
    match unsafe { tagged::<T>(existing, tag) } {
        Some(old) => {
            *old = value;
            Status::Ok
        }
        None => foreign(),
    }
}

/// The panic boundary and instance lookup shared by every call that takes
/// an instance (a `T` behind `tag`): runs `f` on it and returns its status;
/// a NULL or foreign instance is [`Status::Error`] (there is no logger to
/// tell), a panic [`Status::Fatal`], after `fatal` has been given the
/// instance and the message (to enter the Fatal state and log it).
///
/// # Safety
/// `c` as `p` for [`tagged`]; `f` upholds the contracts of the pointers it
/// uses.
pub(crate) unsafe fn with_tagged<T>(
    c: *mut c_void,
    tag: u64,
    f: impl FnOnce(&mut T) -> Status,
    fatal: impl FnOnce(&mut T, &str),
) -> Status {
    // SAFETY: per this function's contract.
    let result = catch_unwind(AssertUnwindSafe(|| unsafe { tagged::<T>(c, tag) }.map(f)));
    match result {
        Ok(Some(status)) => status,
        Ok(None) => Status::Error,
        Err(payload) => {
            let message = format!(
                "panic: {}; the instance is unusable now (state Fatal) and can only be freed",
                panic_message(payload.as_ref())
            );
            let _ = catch_unwind(AssertUnwindSafe(|| {
                // SAFETY: the same pointer, checked before the panic; the
                // reference made inside the boundary is gone.
                if let Some(i) = unsafe { tagged::<T>(c, tag) } {
                    fatal(i, &message);
                }
            }));
            Status::Fatal
        }
    }
}

/// The panic boundary of an instantiate function: the pointer `make`
/// returns (NULL when it refuses), or NULL after a panic, whose message
/// `report` is given (to log it, inside a boundary of its own).
pub(crate) fn instantiate_guarded(
    make: impl FnOnce() -> Option<*mut c_void>,
    report: impl FnOnce(&str),
) -> *mut c_void {
    match catch_unwind(AssertUnwindSafe(make)) {
        Ok(Some(c)) => c,
        Ok(None) => ptr::null_mut(),
        Err(payload) => {
            let message = panic_message(payload.as_ref());
            let _ = catch_unwind(AssertUnwindSafe(|| report(&message)));
            ptr::null_mut()
        }
    }
}
