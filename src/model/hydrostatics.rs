//! Restoring forces g(eta) of weight and buoyancy (Fossen). (STUB: being written)

use nalgebra::{Vector3, Vector6};

/// Fossen's g(eta) for weight w, buoyancy b, CG r_g, CB r_b (body frame);
/// appears on the left of M nu_dot + C nu + D nu + g(eta) = tau.
pub fn gvect(
    w: f64,
    b: f64,
    theta: f64,
    phi: f64,
    r_g: &Vector3<f64>,
    r_b: &Vector3<f64>,
) -> Vector6<f64> {
    let _ = (w, b, theta, phi, r_g, r_b);
    todo!()
}
