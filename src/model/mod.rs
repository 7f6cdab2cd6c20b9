//! The dynamic model of the robotic fish (seed paper, corrected per docs/MODEL.md).
//!
//! Pure, safe Rust: no FMI types, no `unsafe`. Modules are named after the physics.

pub mod adaptive;
mod assembly;
mod body;
pub mod clock;
pub mod command;
pub mod dop853;
pub mod drag;
mod dynamics;
pub mod error;
pub mod fish;
pub mod head;
pub mod hydrostatics;
mod implicit;
pub mod inputs;
pub mod integrator;
pub mod jacobian;
pub mod kinematics;
mod layout;
pub mod lighthill;
mod linalg;
mod memo;
pub mod outputs;
pub mod params;
pub mod real;
mod record;
pub mod rosenbrock;
pub mod servo;
pub mod step_control;
pub mod step_policy;
pub mod tail;
#[cfg(test)]
pub(crate) mod test_support;
mod validation;
pub mod wave;
mod workspace;
pub use error::ModelError;
pub use fish::Fish;
pub use inputs::Inputs;
pub use jacobian::Tangent;
pub use outputs::{JointOutput, Outputs};
pub use params::Params;
pub use real::Real;
