//! FMI 3.0, Co-Simulation and Model Exchange, for the same models and the
//! same variable tables as FMI 2.0: a model exports itself with
//! [`export_fmi3!`](crate::export_fmi3) instead of
//! [`export_fmi2!`](crate::export_fmi2), in a library of its own, and its
//! FMI 3.0 modelDescription.xml is derived from the same table
//! ([`model_description::model_description_fmi3_xml_of`]).
//!
//! The work is the FMI 2.0 layer's: an FMI 3.0 instance
//! ([`instance::Instance3`]) is an FMI 2.0 [`Instance`](crate::instance::Instance)
//! of the same model behind the FMI 3.0 state machine ([`machine`]) and
//! names, so the values, the steps, the Model Exchange evaluations and the
//! FMU states are the FMI 2.0 archive's, bit for bit.
//!
//! Files: `machine.rs` the FMI 3.0 call table, `instance.rs` the safe
//! instance, `ffi.rs` the C side (every raw pointer), `exports.rs` the
//! `export_fmi3!` macro and the list of its functions, `model_description.rs`
//! the XML.

pub mod exports;
pub mod ffi;
pub mod instance;
pub mod machine;
pub mod model_description;

pub use exports::FMI3_FUNCTIONS;
