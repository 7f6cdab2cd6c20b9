//! FMI 2.0, Co-Simulation and Model Exchange: a model exports itself with
//! [`export_fmi2!`](crate::export_fmi2) (the functions [`FMI2_FUNCTIONS`],
//! and [`FMI2_ME_FUNCTIONS`] with Model Exchange) and its
//! modelDescription.xml is derived from its table
//! ([`model_description::model_description_xml_of`]).
//!
//! Files: `machine.rs` the FMI 2.0 call table, `instance/` the safe
//! instance (every public method one FMI 2.0 function), `snapshot.rs` its
//! FMU states and their serialized form, `ffi/` the C side (every raw
//! pointer of the FMI 2.0 API), `exports.rs` the `export_fmi2!` macro,
//! `functions.rs` the names of the functions it defines,
//! `model_description.rs` the XML. The FMI 3.0 side
//! ([`crate::fmi3`]) does its work through this instance.

pub mod exports;
pub mod ffi;
mod functions;
pub mod instance;
pub mod machine;
pub mod model_description;
pub mod snapshot;

pub use functions::{FMI2_FUNCTIONS, FMI2_ME_FUNCTIONS, fmi2_functions};
