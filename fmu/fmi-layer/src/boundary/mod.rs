//! The C boundary that the FMI 2.0 ([`crate::fmi2::ffi`]) and FMI 3.0
//! ([`crate::fmi3::ffi`]) sides share: the tagged allocations behind every
//! instance and FMU-state pointer, the panic boundary of every call
//! (`tagged.rs`), and the checks that turn the importer's pointers into
//! slices and strings (`pointers.rs`). Each side keeps its own tags,
//! status values and messages; what is here knows no FMI version.

use std::any::Any;

mod pointers;
mod tagged;

pub(crate) use pointers::{input, list, lossy, output, string};
pub(crate) use tagged::{
    free_tagged, instantiate_guarded, new_tagged, slot_ok, store_tagged, tagged, with_tagged,
};

/// The message of a caught panic, for the importer's logger.
pub(crate) fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic with a non-string payload".to_string()
    }
}
