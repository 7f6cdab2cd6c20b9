//! The numerics under the model: the scalar its evaluation runs on
//! ([`real`]: `f64`, or dual numbers for exact first derivatives) and the
//! small dense linear algebra of the solve (`linalg.rs`).

pub(in crate::model) mod linalg;
pub mod real;
