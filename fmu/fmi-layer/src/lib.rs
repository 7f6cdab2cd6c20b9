//! A generic FMI layer that knows nothing about fish: FMI 2.0 ([`fmi2`])
//! and FMI 3.0 ([`fmi3`]), Co-Simulation and (for a model that opts in)
//! Model Exchange, over one core that both versions share.
//!
//! A model implements [`slave::Slave`] and declares its variables with
//! [`define_variables!`](crate::define_variables); this layer does the rest:
//! the call-sequence state machine, the checks of every argument, logging,
//! the panic boundary, FMU states and their serialization, and the XML.
//! A model that also implements [`model_exchange::ModelExchange`] (its
//! continuous states, their derivatives, its outputs at any time and state)
//! is exported with Model Exchange as well, from the same table. A model's
//! library exports one version: [`export_fmi2!`] or [`export_fmi3!`].
//!
//! The core, the modules at this level, is what does not depend on the
//! version: the variable table ([`variables`], [`define_variables!`], its
//! rules in [`rules`]), the model's side ([`slave`], [`model_exchange`]),
//! the GUID ([`guid`]), statuses and logging ([`logging`]), the interfaces
//! ([`interface`]) and what the call tables are made of ([`call_table`]),
//! the XML both descriptions share ([`xml`], [`description`]), the C
//! boundary both sides use (tagged pointers, the panic boundary, pointer
//! checks) and the test support (`testing`, with the `testing` feature).
//!
//! [`fmi2`] is the FMI 2.0 standard: its state table, the instance (every
//! method one FMI 2.0 function), FMU states, the C side, `export_fmi2!`
//! and the XML. [`fmi3`] is FMI 3.0: its state table, its C side,
//! `export_fmi3!` and its XML, and an instance that does its work through
//! the FMI 2.0 instance of the same model, so that both archives compute
//! the same values bit for bit.

mod boundary;
pub mod call_table;
mod define;
pub mod description;
pub mod guid;
mod hooks;
pub mod interface;
pub mod logging;
pub mod model_exchange;
pub mod rules;
pub mod slave;
#[cfg(test)]
mod test_tables;
#[cfg(any(test, feature = "testing"))]
pub mod testing;
mod values;
pub mod variables;
pub mod xml;

pub mod fmi2;
pub mod fmi3;

/// The standard's types and typedefs (the FMI 2.0 and FMI 3.0 headers
/// through bindgen), re-exported for [`export_fmi2!`] and [`export_fmi3!`]
/// and for the model crates' tests.
pub use fmi_sys;
