//! A generic FMI 2.0 layer, Co-Simulation and (for a model that opts in)
//! Model Exchange: it knows nothing about fish.
//!
//! A model implements [`slave::Slave`] and declares its variables with
//! [`define_variables!`](crate::define_variables); this layer does the rest:
//! the call-sequence state machine, the checks of every argument, logging,
//! the panic boundary, FMU states and their serialization, and the XML.
//! A model that also implements [`model_exchange::ModelExchange`] (its
//! continuous states, their derivatives, its outputs at any time and state)
//! is exported with Model Exchange as well, from the same table.

mod define;
pub mod ffi;
pub mod fmi3;
pub mod guid;
mod hooks;
pub mod instance;
pub mod logging;
pub mod machine;
pub mod model_description;
pub mod model_exchange;
pub mod rules;
pub mod slave;
pub mod snapshot;
#[cfg(test)]
mod test_tables;
#[cfg(any(test, feature = "testing"))]
pub mod testing;
mod values;
pub mod variables;
pub mod xml;

pub mod exports;
mod functions;

pub use functions::{FMI2_FUNCTIONS, FMI2_ME_FUNCTIONS, fmi2_functions};

/// The standard's types and typedefs (the FMI 2.0 headers through bindgen),
/// re-exported for [`export_fmi2!`] and for the model crates' tests.
pub use fmi_sys;
