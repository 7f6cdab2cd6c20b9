//! fish-fmu: a carangiform robotic fish as an FMU of FMI 2.0 (fish.fmu) and
//! FMI 3.0 (fish_fmi3.fmu), Co-Simulation and Model Exchange.
//!
//! Three layers, each knowing nothing of the one above it:
//! - [`model`]: the physics, pure safe Rust (no FMI types, no `unsafe`).
//! - [`fmi_layer`]: the generic FMI layer, FMI 2.0 and FMI 3.0 over a
//!   shared core, a crate of its own (`fmu/fmi-layer`, which knows nothing
//!   of fish, shared with controller.fmu).
//! - [`table`]: the fish's variable table, each variable bound to the
//!   model's field; [`slave`]: the adapter between the model and the layer.
//!
//! The C ABI itself (the `fmi2*` symbols, or `fmi3*` when built with
//! `FISH_FMI=3`) lives in `exports`, behind the default feature
//! `fmi-exports`.

pub mod model;
pub mod slave;
pub mod table;

#[cfg(feature = "fmi-exports")]
pub mod exports;
