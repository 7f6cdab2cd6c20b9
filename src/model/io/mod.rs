//! What goes in and out of the model: the control [`inputs`], the
//! [`outputs`] at an instant (what the FMU's output variables are computed
//! from), and the [`error`] that says why a fish could not be built or
//! advanced. Every layer above the physics reads or writes them.

pub mod error;
pub mod inputs;
pub mod outputs;
