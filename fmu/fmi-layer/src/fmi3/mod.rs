//! FMI 3.0, Co-Simulation and Model Exchange, for the same models and the
//! same variable tables as FMI 2.0: a model exports itself with
//! [`export_fmi3!`](crate::export_fmi3) instead of
//! [`export_fmi2!`](crate::export_fmi2), in a library of its own, and its
//! FMI 3.0 modelDescription.xml is derived from the same table
//! ([`model_description::model_description_fmi3_xml_of`]).
//!
//! The work is the FMI 2.0 side's ([`crate::fmi2`]): an FMI 3.0 instance
//! ([`instance::Instance3`]) is an FMI 2.0
//! [`Instance`](crate::fmi2::instance::Instance) of the same model behind
//! the FMI 3.0 state machine ([`machine`]) and names, so the values, the
//! steps, the Model Exchange evaluations and the FMU states are the FMI
//! 2.0 archive's, bit for bit. What neither version owns (the table, the
//! model's side, the GUID, logging, the C boundary) is the crate's core.
//!
//! Files: `machine.rs` the FMI 3.0 call table, `instance.rs` the safe
//! instance, `ffi.rs` the C side (every raw pointer), `exports.rs` the
//! `export_fmi3!` macro and the list of its functions, `model_description.rs`
//! the XML.

use crate::variables::ValueReference;

pub mod exports;
pub mod ffi;
pub mod instance;
pub mod machine;
pub mod model_description;

pub use exports::FMI3_FUNCTIONS;

/// The FMI 3.0 value reference of the table's first variable: every
/// variable's value reference is its one-based position in
/// `ModelVariables`, whose last element is the independent variable `time`
/// ([`instance::time_vr`]). FMI 3.0 allows any value references; these are
/// also read right by importers that take the ModelStructure's
/// `dependencies` (value references in FMI 3.0) for FMI 2.0's one-based
/// indices, as OMSimulator 3.0 does. In FMI 2.0 the value references are
/// the table's own, from 0, so the FMI 3.0 archive's are the FMI 2.0
/// archive's plus one ([`fmi3_vr`]).
pub const VR_BASE: ValueReference = 1;

/// The FMI 3.0 value reference of the table's variable `vr` (its FMI 2.0
/// value reference, the index in the table).
pub const fn fmi3_vr(vr: ValueReference) -> ValueReference {
    vr + VR_BASE
}
