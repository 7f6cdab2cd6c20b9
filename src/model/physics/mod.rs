//! The physics of the fish, one file per body or force, in the textbook's
//! symbols (Fossen for the head and the kinematics, Kane's links for the
//! tail, Lighthill for the reactive force), each formula with its source in
//! the doc comment; and the fish's physical parameters. Free functions of
//! the state and the parameters: no bookkeeping, no time stepping.

pub mod drag;
pub mod head;
pub mod hydrostatics;
pub mod kinematics;
pub mod lighthill;
pub mod params;
pub mod servo;
pub mod tail;
pub mod wave;
