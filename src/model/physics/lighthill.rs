//! Lighthill's elongated-body theory: the reactive forces of the tail.
//!
//! Large-amplitude theory (Lighthill 1971, "Large-amplitude elongated-body
//! theory of fish locomotion", Proc. R. Soc. B 179): with the Lagrangian
//! coordinate a running from the trailing edge (TE) toward the head, unit
//! tangent tau = (x_a, z_a) pointing toward the head and unit normal n, the
//! water's reactive force on the fish is
//!
//! ```text
//! F = [ m w (z_t, -x_t) - (1/2) m w^2 tau ]_TE  -  d/dt ∫ m w n da
//!   = [ -m u w n + (1/2) m w^2 tau ]_TE          -  d/dt ∫ m w n da
//! ```
//!
//! where u = v.tau and w = v.n are the tangential and normal velocities of
//! the section relative to the water and m = (pi/4) rho s^2 beta is the
//! virtual mass per unit length of a section of depth s (Lighthill 1970,
//! J. Fluid Mech. 44). The second form follows from (z_t, -x_t) = w tau - u n.
//!
//! The integral term is the rate of change of the momentum m w n carried by
//! the sections: it enters the multibody mass matrix as distributed added
//! mass (see [`LinkAddedMass`]), which is how Boyer, Porez and Khalil (IEEE
//! T-RO 2006) and Porez, Boyer and Ijspeert (IJRR 2014) treat it, and which
//! avoids the added-mass instability of feeding it back explicitly. The TE
//! term is the momentum shed into the wake, [`trailing_edge_force`].

use nalgebra::Vector3;

use crate::model::numerics::real::{Real, lit};

/// Virtual mass per unit length of a section of depth `s` \[kg/m\]:
/// m = (pi/4) rho s^2 beta (Lighthill 1970; beta = 1 for a thin plate).
pub fn virtual_mass_per_length(rho: f64, beta: f64, s: f64) -> f64 {
    std::f64::consts::FRAC_PI_4 * rho * s * s * beta
}

/// The trailing-edge term of Lighthill's (1971) reactive force \[N\]:
/// F_TE = -m u w n + (1/2) m w^2 tau, with u = v.tau, w = v.n, where `v` is
/// the TE's velocity relative to the water, `tau` the unit tangent pointing
/// from the TE toward the head, `n` a unit normal in the plane of motion and
/// `m` the virtual mass per unit length at the TE.
///
/// The result does not depend on the sign chosen for `n`.
pub fn trailing_edge_force<S: Real>(
    m: f64,
    v: &Vector3<S>,
    tau: &Vector3<S>,
    n: &Vector3<S>,
) -> Vector3<S> {
    let u = v.dot(tau);
    let w = v.dot(n);
    n * (lit::<S>(-m) * u * w) + tau * (lit::<S>(0.5 * m) * w * w)
}

/// Moments mu_k = ∫_0^L m(s) s^k ds (k = 0, 1, 2) of the virtual mass along
/// one straight link, s measured from the link's proximal joint \[kg m^k\].
///
/// For a link whose sections all have the normal n, the momentum of the
/// water it carries is P = n (mu0 w0 + mu1 Omega) and its moment about the
/// joint H = z (mu1 w0 + mu2 Omega), where w0 is the normal velocity of the
/// joint and Omega the link's yaw rate: the link's added mass is the 6x6
/// spatial inertia [\[mu0 n n^T, mu1 n z^T\], \[mu1 z n^T, mu2 z z^T\]].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LinkAddedMass {
    pub mu0: f64,
    pub mu1: f64,
    pub mu2: f64,
}

impl LinkAddedMass {
    /// Integrates m(s) = (pi/4) rho beta depth(s)^2 over \[0, length\] with
    /// 3-point Gauss-Legendre quadrature: exact when the depth is linear
    /// along the link (integrand of degree <= 4), as it is in this model.
    pub fn of_link(rho: f64, beta: f64, length: f64, depth: impl Fn(f64) -> f64) -> Self {
        let mut out = LinkAddedMass::default();
        for (node, weight) in GAUSS3 {
            let s = 0.5 * length * (1.0 + node);
            let ds = 0.5 * length * weight;
            let m = virtual_mass_per_length(rho, beta, depth(s)) * ds;
            out.mu0 += m;
            out.mu1 += m * s;
            out.mu2 += m * s * s;
        }
        out
    }
}

impl LinkAddedMass {
    /// Rate of change of the water's momentum P = n (mu0 w0 + mu1 Omega) and
    /// of its moment H = z (mu1 w0 + mu2 Omega) about the link's joint
    /// (Kirchhoff's equations per link, inertial derivatives, head-frame
    /// components). `n` is the link's normal, `omega` its angular velocity,
    /// `omega_head` the head's, `v_rel` the joint's velocity relative to the
    /// water and `a`, `alpha` the joint's acceleration and the link's angular
    /// acceleration (the bias parts alone give the velocity-product terms).
    /// Returns (dP/dt, dH/dt + v_rel x P); the water's reaction is minus both.
    #[allow(clippy::too_many_arguments)]
    pub fn momentum_rate<S: Real>(
        &self,
        n: &Vector3<S>,
        omega: &Vector3<S>,
        omega_head: &Vector3<S>,
        v_rel: &Vector3<S>,
        a: &Vector3<S>,
        alpha: &Vector3<S>,
    ) -> (Vector3<S>, Vector3<S>) {
        let z = Vector3::z();
        let (mu0, mu1, mu2) = (lit::<S>(self.mu0), lit::<S>(self.mu1), lit::<S>(self.mu2));
        let w_n = n.dot(v_rel);
        let omega_z = omega.z;
        let momentum = n * (mu0 * w_n + mu1 * omega_z);
        let n_dot = omega.cross(n);
        let dw = n.dot(a) + n_dot.dot(v_rel);
        let domega = z.dot(alpha);
        let dp = n * (mu0 * dw + mu1 * domega) + n_dot * (mu0 * w_n + mu1 * omega_z);
        let dh = z * (mu1 * dw + mu2 * domega)
            + omega_head.cross(&z) * (mu1 * w_n + mu2 * omega_z)
            + v_rel.cross(&momentum);
        (dp, dh)
    }
}

/// Gauss-Legendre nodes and weights on \[-1, 1\], 3 points (exact to degree 5).
const GAUSS3: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn virtual_mass_of_the_notes_example() {
        // Notes' worked example: rho = 1000, s = 0.10, beta = 1 -> m = 7.854 kg/m.
        assert_relative_eq!(
            virtual_mass_per_length(1000.0, 1.0, 0.10),
            7.853_981_6,
            max_relative = 1e-7
        );
    }

    #[test]
    fn te_force_matches_lighthill_first_form() {
        // F = m w (z_t, -x_t) - (1/2) m w^2 (x_a, z_a) in Lighthill's 2-D notation,
        // with n = (-z_a, x_a): compare the two forms on an arbitrary state.
        let (xa, za) = (0.8_f64, 0.6_f64);
        let (xt, zt) = (0.3_f64, -1.7_f64);
        let m = 2.5;
        let tau = Vector3::new(xa, za, 0.0);
        let n = Vector3::new(-za, xa, 0.0);
        let v = Vector3::new(xt, zt, 0.0);
        let w = zt * xa - xt * za;
        let expected = Vector3::new(
            m * w * zt - 0.5 * m * w * w * xa,
            -m * w * xt - 0.5 * m * w * w * za,
            0.0,
        );
        let f = trailing_edge_force(m, &v, &tau, &n);
        assert_relative_eq!(f, expected, epsilon = 1e-12);
        // Independent of the sign of n.
        assert_relative_eq!(
            trailing_edge_force(m, &v, &tau, &(-n)),
            expected,
            epsilon = 1e-12
        );
    }

    #[test]
    fn added_mass_moments_exact_for_linear_depth() {
        // depth(s) = d0 + g s: m(s) = c (d0 + g s)^2 with c = pi/4 rho beta;
        // closed forms of the three moments over [0, L].
        let (rho, beta, l, d0, g) = (1000.0, 1.0, 0.15, 0.05, 0.3333);
        let c = std::f64::consts::FRAC_PI_4 * rho * beta;
        let mu = LinkAddedMass::of_link(rho, beta, l, |s| d0 + g * s);
        let int = |k: i32| -> f64 {
            // ∫ (d0^2 + 2 d0 g s + g^2 s^2) s^k ds
            let k = k as f64;
            c * (d0 * d0 * l.powf(k + 1.0) / (k + 1.0)
                + 2.0 * d0 * g * l.powf(k + 2.0) / (k + 2.0)
                + g * g * l.powf(k + 3.0) / (k + 3.0))
        };
        assert_relative_eq!(mu.mu0, int(0), max_relative = 1e-13);
        assert_relative_eq!(mu.mu1, int(1), max_relative = 1e-13);
        assert_relative_eq!(mu.mu2, int(2), max_relative = 1e-13);
    }
}
