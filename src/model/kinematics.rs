//! Fossen's kinematics of a 6-DOF body: J1 = Rzyx, J2 = Tzyx, S(a). (STUB: being written)

use nalgebra::{Matrix3, Vector3, Vector6};

/// The skew-symmetric matrix S(a), with S(a) b = a x b (Fossen 2021, eq. 2.10).
pub fn smtrx(a: &Vector3<f64>) -> Matrix3<f64> {
    let _ = a;
    todo!()
}

/// J1(Theta) = Rz(psi) Ry(theta) Rx(phi): body-fixed linear velocity to NED.
pub fn rzyx(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
    let _ = (phi, theta, psi);
    todo!()
}

/// J2(Theta) = Tzyx: body angular rates [p q r] to Euler-angle rates; `None`
/// within `PITCH_SINGULARITY_MARGIN` of pitch = +-90 degrees.
pub fn tzyx(phi: f64, theta: f64) -> Option<Matrix3<f64>> {
    let _ = (phi, theta);
    todo!()
}

/// eta_dot = J(eta) nu; `None` at the pitch singularity.
pub fn eta_dot(eta: &Vector6<f64>, nu: &Vector6<f64>) -> Option<Vector6<f64>> {
    let _ = (eta, nu);
    todo!()
}
