//! The dynamic model of the robotic fish (seed paper, corrected per docs/MODEL.md).
//!
//! Pure, safe Rust: no FMI types, no `unsafe`. Modules are named after the physics.

pub mod adaptive;
pub mod drag;
pub mod fish;
pub mod head;
pub mod hydrostatics;
pub mod integrator;
pub mod kinematics;
pub mod lighthill;
pub mod params;
pub mod servo;
pub mod tail;
#[cfg(test)]
pub(crate) mod test_support;
pub mod wave;
pub use fish::{Fish, Inputs, JointOutput, ModelError, Outputs};
pub use params::Params;
