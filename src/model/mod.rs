//! The dynamic model of the robotic fish (the seed paper, corrected per
//! docs/MODEL.md).
//!
//! Pure, safe Rust: no FMI types, no `unsafe`. The folders are the model's
//! jobs, and each uses only what lies below it in this list:
//!
//! - [`fish`]: the [`Fish`] as its users drive it (the FMU's adapter,
//!   the tests, the tools): its state and clock, the advance in time with
//!   the integrator its parameters choose (how far one advance may go: its
//!   step policy), the servos' held command, the parameters' validation.
//! - [`equations`]: the equations of motion M(theta) u_dot = rhs, assembled
//!   by Kane's method from the physics, solved, and handed to the
//!   integrators as the right-hand side dy/dt; their exact directional
//!   derivatives.
//! - [`io`]: what goes in and out of the model: [`Inputs`], [`Outputs`]
//!   and [`ModelError`], read and written by the layers above.
//! - [`integration`]: the ODE solvers (RK4, DOPRI5, ROS34PW2, DOP853 and
//!   the step control the adaptive ones share); they see a right-hand side
//!   through [`integration::integrator::OdeSystem`] and know nothing of fish.
//! - [`physics`]: one file per body or force, in the textbook's symbols,
//!   with the formula and its source in the doc comment (Fossen's head and
//!   kinematics, the tail's links, Lighthill's reactive force, drag,
//!   hydrostatics, the servos, the body wave), and the fish's physical
//!   parameters ([`Params`]).
//! - [`numerics`]: the scalar the evaluation runs on ([`Real`]: `f64`, or
//!   dual numbers for exact derivatives) and the small dense linear algebra.
//!
//! Why these folders: a reader who wants a force or a body opens
//! `physics/` and reads formulas with no bookkeeping; one who wants to know
//! how the forces become accelerations opens `equations/`; one who wants
//! another integrator opens `integration/`, whose solvers can be tested on
//! any ODE; `io/` holds the types the others pass between them; and
//! `fish/` is the one place that ties them together in time.

pub mod equations;
pub mod fish;
pub mod integration;
pub mod io;
pub mod numerics;
pub mod physics;
#[cfg(test)]
pub(crate) mod test_support;

pub use equations::jacobian::Tangent;
pub use fish::Fish;
pub use io::error::ModelError;
pub use io::inputs::Inputs;
pub use io::outputs::{JointOutput, Outputs};
pub use numerics::real::Real;
pub use physics::params::Params;
