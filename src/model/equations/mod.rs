//! The fish's equations of motion: the parts that do not change during a
//! run (`body.rs`); the joint references at a phase, the body wave's fit
//! cached (`references.rs`); Kane's assembly of M(theta) u_dot = rhs from
//! the physics (`assembly.rs`), with the applied forces it sums listed in
//! `forces.rs`, the place a new force joins; the prescribed coordinates
//! eliminated and the system solved as the right-hand side dy/dt the
//! integrators call (`dynamics.rs`); the outputs recorded from the solution
//! (`record.rs`); the exact directional derivatives of all of it
//! ([`jacobian`]) and the stiff part of its Jacobian for the linearly
//! implicit integrator (`implicit.rs`). The scratch space of one evaluation
//! and its memo are `workspace.rs` and `memo.rs`; where each coordinate
//! lives in the state vector, `layout.rs`.

pub(in crate::model) mod assembly;
pub(in crate::model) mod body;
pub(in crate::model) mod dynamics;
pub(in crate::model) mod forces;
pub(in crate::model) mod implicit;
pub mod jacobian;
pub(in crate::model) mod layout;
pub(in crate::model) mod memo;
pub(in crate::model) mod record;
pub(in crate::model) mod references;
pub(in crate::model) mod workspace;
