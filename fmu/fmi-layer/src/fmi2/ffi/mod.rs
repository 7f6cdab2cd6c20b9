//! The C side of FMI 2.0: every raw pointer of the FMI 2.0 API is handled
//! here (and in the C boundary the layer's core shares with FMI 3.0, its
//! `boundary` module), and nowhere else.
//!
//! Each function has the shape of the one it serves (`fmi2DoStep` is served
//! by [`do_step`]) and the same body: a panic boundary
//! ([`std::panic::catch_unwind`]), the instance pointer checked, the
//! argument pointers turned into slices and strings (NULL with a count of 0
//! is an empty slice), one call of the safe [`Instance`] method (which checks
//! the call sequence and the values and logs), and its status returned.
//!
//! A model exports itself by calling these from 34 `#[unsafe(no_mangle)]`
//! functions with its [`Slave`] type, 44 with Model Exchange (see
//! [`export_fmi2!`](crate::export_fmi2), which does it for a model).
//!
//! # Panics
//! A panic inside any call is caught at the boundary: the call returns
//! fmi2Fatal (fmi2Instantiate returns NULL), the instance enters the Fatal
//! state and the panic message goes to the importer's logger. The panic hook
//! of the process is left alone (changing it would change a process
//! setting), so the standard hook may also print the panic to stderr; a
//! panic is a bug of this crate in any case.
//!
//! # What is checked about pointers
//! NULL pointers, misaligned pointers and counts too large for memory are
//! reported as fmi2Error. An instance or FMU-state pointer carries a tag
//! that is checked, so a pointer of another kind (a state passed as an
//! instance, an instance of another FMU built with this layer) is refused.
//! A dangling pointer, or an array shorter than its count, cannot be
//! detected by any C API and is the importer's responsibility.
//!
//! # Files
//! The functions are split by interface: `common.rs`, `get_set.rs`,
//! `fmu_states.rs`, `co_simulation.rs` and `model_exchange.rs`, all
//! re-exported here; this file holds what they share (the FMI 2.0 tags,
//! the importer's logger, the instance lookup). The tagged allocations,
//! the panic boundary and the pointer checks are the ones the FMI 3.0 side
//! uses too (the core's `boundary` module).

use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr;

use fmi_sys::fmi2::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2CallbackLogger, fmi2Component,
    fmi2ComponentEnvironment, fmi2FMUstate, fmi2False, fmi2Integer, fmi2Real, fmi2Status,
    fmi2Status_fmi2Discard, fmi2Status_fmi2Error, fmi2Status_fmi2Fatal, fmi2Status_fmi2OK,
    fmi2Status_fmi2Warning, fmi2StatusKind, fmi2String, fmi2True, fmi2Type, fmi2TypesPlatform,
    fmi2ValueReference, fmi2Version,
};

use super::instance::{Instance, InstantiateArgs};
use super::machine::Call;
use super::snapshot::Snapshot;
use crate::boundary::{
    free_tagged, input, instantiate_guarded, list, lossy, new_tagged, output, slot_ok,
    store_tagged, string, tagged, with_tagged,
};
use crate::logging::{LogSink, Logger, Status};
use crate::slave::Slave;

/// The tag at the start of every instance allocation.
const INSTANCE_TAG: u64 = u64::from_le_bytes(*b"fmi2inst");
/// The tag at the start of every FMU-state allocation.
const STATE_TAG: u64 = u64::from_le_bytes(*b"fmi2stat");

/// The FMI 2.0 value of a status.
pub const fn to_fmi2(s: Status) -> fmi2Status {
    match s {
        Status::Ok => fmi2Status_fmi2OK,
        Status::Warning => fmi2Status_fmi2Warning,
        Status::Discard => fmi2Status_fmi2Discard,
        Status::Error => fmi2Status_fmi2Error,
        Status::Fatal => fmi2Status_fmi2Fatal,
    }
}

/// The importer's logger and its componentEnvironment.
#[derive(Clone, Copy)]
struct CLogger {
    logger: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
}

// SAFETY: FMI 2.0 allows an importer to call an instance from any thread, one
// call at a time; the logger and its environment are the importer's and it
// guarantees they can be used from whichever thread calls the instance.
unsafe impl Send for CLogger {}

impl LogSink for CLogger {
    fn log(&self, instance_name: &CStr, status: Status, category: &CStr, message: &CStr) {
        if let Some(logger) = self.logger {
            // SAFETY: `logger` is the importer's callback; every string is a
            // valid NUL-terminated C string that outlives the call; the
            // format "%s" consumes exactly the one `char *` that follows, so
            // a '%' in the message is never interpreted.
            unsafe {
                logger(
                    self.environment,
                    instance_name.as_ptr(),
                    to_fmi2(status),
                    category.as_ptr(),
                    c"%s".as_ptr(),
                    message.as_ptr(),
                )
            }
        }
    }
}

/// The instance behind `c`, if `c` is a live instance of model `S`.
///
/// # Safety
/// `c` is NULL or a pointer returned by [`instantiate::<S>`] and not yet
/// given to [`free_instance::<S>`], with no other reference to it alive.
unsafe fn instance<'a, S: Slave>(c: fmi2Component) -> Option<&'a mut Instance<S>> {
    // SAFETY: per this function's contract.
    unsafe { tagged(c, INSTANCE_TAG) }
}

/// The FMU state behind `s`, if it carries the FMU-state tag.
///
/// # Safety
/// `s` is NULL or a pointer made by this module for model `S` and not yet
/// freed, with no other reference to it alive.
unsafe fn fmu_state<'a, S: Slave>(s: fmi2FMUstate) -> Option<&'a mut Snapshot<S>> {
    // SAFETY: per this function's contract.
    unsafe { tagged(s, STATE_TAG) }
}

/// The panic boundary and instance lookup shared by every call that takes
/// an instance ([`with_tagged`]): a NULL or foreign instance is fmi2Error,
/// a panic fmi2Fatal.
///
/// # Safety
/// `c` as for [`instance`]; `f` upholds the contracts of the pointers it uses.
unsafe fn with_instance<S: Slave>(
    c: fmi2Component,
    call: Call,
    f: impl FnOnce(&mut Instance<S>) -> Status,
) -> fmi2Status {
    let fatal = |i: &mut Instance<S>, message: &str| i.fatal(call, message);
    // SAFETY: per this function's contract.
    let status = unsafe { with_tagged(c, INSTANCE_TAG, f, fatal) };
    to_fmi2(status)
}

fn flag(b: fmi2Boolean) -> bool {
    b != fmi2False as fmi2Boolean
}

fn to_fmi2_boolean(b: bool) -> fmi2Boolean {
    if b {
        fmi2True as fmi2Boolean
    } else {
        fmi2False as fmi2Boolean
    }
}

/// An FMI function that takes only the instance: the trace line, then the
/// instance's method of the same job (the submodules' mode changes).
macro_rules! no_argument_call {
    ($(#[$doc:meta])* $name:ident, $call:ident, $method:ident) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` as for [`free_instance`].
        pub unsafe fn $name<S: Slave>(c: fmi2Component) -> fmi2Status {
            let body = |i: &mut Instance<S>| {
                i.trace(|| format!("{}()", Call::$call.name()));
                i.$method()
            };
            // SAFETY: per this function's contract.
            unsafe { with_instance::<S>(c, Call::$call, body) }
        }
    };
}

mod co_simulation;
mod common;
mod fmu_states;
mod get_set;
mod model_exchange;

pub use co_simulation::*;
pub use common::*;
pub use fmu_states::*;
pub use get_set::*;
pub use model_exchange::*;
