//! Resistive (pressure and cross-flow) drag. (STUB: being written)

use nalgebra::Vector6;

/// Parameters of the head's resistive drag.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadDrag {
    /// Water density rho [kg/m3].
    pub rho: f64,
    /// Surge pressure-drag coefficient Cd [1] on the frontal area pi b^2.
    pub cd: f64,
    /// Cross-flow drag coefficient of the head's circular sections [1].
    pub cd_cross: f64,
    /// Spheroid semi-axes a (along x) and b [m].
    pub a: f64,
    pub b: f64,
    /// Linear damping coefficients [X_u, Y_v, Z_w, K_p, M_q, N_r] (SI, positive = damping).
    pub linear: [f64; 6],
}

/// Generalized resistive force tau_D on the head (acting on the body: opposite
/// to the motion) for the velocity relative to the water nu_r.
pub fn head_drag(p: &HeadDrag, nu_r: &Vector6<f64>) -> Vector6<f64> {
    let _ = (p, nu_r);
    todo!()
}

/// Cross-flow drag per unit length on a strip of depth `depth` moving with
/// normal velocity w: f = -(1/2) rho Cd_c depth |w| w [N/m].
pub fn cross_flow_per_length(rho: f64, cd_c: f64, depth: f64, w: f64) -> f64 {
    -0.5 * rho * cd_c * depth * w.abs() * w
}
