//! The head: a prolate spheroid, Fossen rigid body with Lamb's added mass. (STUB: being written)

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// Lamb's k-factors of a prolate spheroid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LambFactors {
    pub alpha0: f64,
    pub beta0: f64,
    pub k1: f64,
    pub k2: f64,
    pub k_prime: f64,
}

/// Lamb's factors for semi-axes a > b.
pub fn lamb_factors(a: f64, b: f64) -> LambFactors {
    let _ = (a, b);
    todo!()
}

/// Inertia tensor of a solid ellipsoid of mass m, semi-axes (a, b, b), about its centre.
pub fn ellipsoid_inertia(m: f64, a: f64, b: f64) -> Matrix3<f64> {
    let _ = (m, a, b);
    todo!()
}

/// Fossen's rigid-body mass matrix M_RB about the body origin CO, for mass m,
/// CG at r_g and inertia I_g about the CG.
pub fn rigid_body_mass(m: f64, r_g: &Vector3<f64>, inertia_cg: &Matrix3<f64>) -> Matrix6<f64> {
    let _ = (m, r_g, inertia_cg);
    todo!()
}

/// Added mass M_A = diag(k1 m, k2 m, k2 m, 0, k' I_y, k' I_y) of the spheroid
/// (m, I_y of the displaced fluid, rho the water density).
pub fn spheroid_added_mass(rho: f64, a: f64, b: f64) -> Matrix6<f64> {
    let _ = (rho, a, b);
    todo!()
}

/// Fossen's m2c: Coriolis-centripetal matrix C(nu) of a 6x6 mass matrix.
pub fn m2c(mass: &Matrix6<f64>, nu: &Vector6<f64>) -> Matrix6<f64> {
    let _ = (mass, nu);
    todo!()
}
