//! The importer's pointers as Rust slices and strings: NULL with a count
//! of 0 is an empty slice; NULL otherwise, a misaligned pointer or a count
//! too large for memory is `None`, which each side reports as an error.

use std::ffi::{CStr, c_char};
use std::fmt::Debug;

/// Whether `n` elements of `T` can be addressed.
fn fits<T>(n: usize) -> bool {
    n.checked_mul(size_of::<T>())
        .is_some_and(|bytes| bytes <= isize::MAX as usize)
}

/// `n` elements at `p` as a slice: empty when `n` is 0 (whatever `p`),
/// `None` when `p` is NULL or misaligned.
///
/// # Safety
/// If `p` is not NULL it points to `n` initialised elements that stay valid
/// and unmodified during the call.
pub(crate) unsafe fn input<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        return Some(&[]);
    }
    if p.is_null() || !p.is_aligned() || !fits::<T>(n) {
        return None;
    }
    // SAFETY: per the contract, non-NULL, aligned and in bounds.
    Some(unsafe { std::slice::from_raw_parts(p, n) })
}

/// `n` writable elements at `p`, like [`input`].
///
/// # Safety
/// If `p` is not NULL it points to `n` elements, writable during the call and
/// not otherwise referenced.
pub(crate) unsafe fn output<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        return Some(&mut []);
    }
    if p.is_null() || !p.is_aligned() || !fits::<T>(n) {
        return None;
    }
    // SAFETY: per the contract, non-NULL, aligned, in bounds and unaliased.
    Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A C string, `None` when NULL.
///
/// # Safety
/// If `p` is not NULL it points to a NUL-terminated string valid during the call.
pub(crate) unsafe fn string<'a>(p: *const c_char) -> Option<&'a CStr> {
    if p.is_null() {
        None
    } else {
        // SAFETY: per the contract.
        Some(unsafe { CStr::from_ptr(p) })
    }
}

/// A C string as text (invalid UTF-8 replaced), `None` when NULL.
///
/// # Safety
/// As for [`string`].
pub(crate) unsafe fn lossy<'a>(p: *const c_char) -> Option<std::borrow::Cow<'a, str>> {
    // SAFETY: per this function's contract.
    unsafe { string(p) }.map(CStr::to_string_lossy)
}

/// Formats a slice for a call trace (NULL when absent).
pub(crate) fn list<T: Debug>(xs: Option<&[T]>) -> String {
    xs.map_or("NULL".to_string(), |xs| format!("{xs:?}"))
}
