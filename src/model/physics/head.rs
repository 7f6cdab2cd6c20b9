//! The head: a prolate spheroid, Fossen rigid body with Lamb's added mass.
//!
//! The head is a prolate spheroid of semi-axes `a` (along the body x axis)
//! and `b = c` (y and z), moving in 6 DOF. Its equations of motion are
//! Fossen's (*Handbook of Marine Craft Hydrodynamics and Motion Control*,
//! 2nd ed., Wiley 2021, Ch. 3 and 6):
//!
//! ```text
//! (M_RB + M_A) nu_dot + (C_RB(nu) + C_A(nu_r)) nu + D(nu_r) nu_r + g(eta) = tau
//! ```
//!
//! This module gives M_RB ([`rigid_body_mass`]), M_A ([`spheroid_added_mass`],
//! from Lamb's k-factors [`lamb_factors`]) and C(nu) of any mass matrix
//! ([`m2c`]). All quantities are about the body origin CO, in SI units.

use super::kinematics::smtrx;
use crate::model::numerics::real::Real;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use std::f64::consts::PI;

/// Lamb's k-factors of a prolate spheroid (Lamb, *Hydrodynamics*, 6th ed.
/// 1932, §373; Fossen 2021, Sec. 8.4.2), all dimensionless.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LambFactors {
    /// alpha0 \[1\]: Lamb's integral for motion along the axis of symmetry.
    pub alpha0: f64,
    /// beta0 \[1\]: Lamb's integral for motion across the axis
    /// (alpha0 + 2 beta0 = 2).
    pub beta0: f64,
    /// k1 = alpha0 / (2 - alpha0) \[1\]: added mass in surge / displaced mass.
    pub k1: f64,
    /// k2 = beta0 / (2 - beta0) \[1\]: added mass in sway and heave / displaced mass.
    pub k2: f64,
    /// k' \[1\]: added inertia in pitch and yaw / displaced fluid's inertia.
    pub k_prime: f64,
}

/// Below this eccentricity [`lamb_factors`] uses Maclaurin series in e^2
/// instead of the closed forms, which lose about `log10(3 / e^2)` digits to
/// cancellation (7 digits at e = 1e-3, 2.5 at e = 0.1).
const SERIES_ECCENTRICITY: f64 = 0.1;

/// Number of terms of the series; the first neglected term is
/// O(e^(2 N)) < 1e-20 for e < 0.1.
const SERIES_TERMS: i32 = 10;

/// Lamb's k-factors for a prolate spheroid of semi-axes `a` >= `b` > 0 \[m\]
/// (Lamb 1932, §373; Fossen 2021, Sec. 8.4.2). With the eccentricity
/// `e = sqrt(1 - b^2/a^2)`:
///
/// ```text
/// alpha0 = 2 (1 - e^2) / e^3 * ( (1/2) ln((1 + e)/(1 - e)) - e )
/// beta0  = 1 / e^2 - (1 - e^2) / (2 e^3) * ln((1 + e)/(1 - e))
/// k1 = alpha0 / (2 - alpha0),   k2 = beta0 / (2 - beta0)
/// k' = e^4 (beta0 - alpha0) / ( (2 - e^2) [ 2 e^2 - (2 - e^2)(beta0 - alpha0) ] )
/// ```
///
/// (In beta0 the logarithm multiplies `(1 - e^2) / (2 e^3)`; the misreading
/// `1/e^2 - (1 - e^2)/2 e^3 ln(...)` gives k2 > 1.) Values: a/b = 5 gives
/// k1 = 0.0591, k2 = 0.8943, k' = 0.6999.
///
/// Limits: the sphere (a = b, e = 0) has alpha0 = beta0 = 2/3,
/// k1 = k2 = 1/2, k' = 0 (a sphere's rotation displaces no fluid), and these
/// values are returned for a == b (no NaN). For e < 0.1 the factors come from
/// the Maclaurin series of the same expressions:
/// `alpha0 = 2/3 - sum_{n>=1} 4 e^(2n) / ((2n+1)(2n+3))`,
/// `beta0 = 2/3 + sum_{n>=1} 2 e^(2n) / ((2n+1)(2n+3))`.
/// The slender limit (b/a -> 0) is k1 -> 0, k2 -> 1, k' -> 1.
///
/// The formulas are those of a *prolate* spheroid and hold for `a >= b` only.
/// Callers must validate their parameters: this function `debug_assert!`s
/// `0 < b <= a` (finite), and in release builds returns NaN factors for
/// `a < b`.
pub fn lamb_factors(a: f64, b: f64) -> LambFactors {
    debug_assert!(
        a.is_finite() && b.is_finite() && b > 0.0 && a >= b,
        "lamb_factors needs a prolate spheroid, 0 < b <= a (got a = {a}, b = {b})"
    );
    let ratio = b / a;
    // 1 - e^2 = (b/a)^2, computed directly to keep its accuracy when e -> 1.
    let one_minus_e2 = ratio * ratio;
    let e2 = 1.0 - one_minus_e2;
    let e = e2.sqrt();

    // d = (beta0 - alpha0) / e^2, kept separately so k' has no 0/0 at e = 0.
    let (alpha0, beta0, d) = if e < SERIES_ECCENTRICITY {
        let mut alpha0 = 2.0 / 3.0;
        let mut beta0 = 2.0 / 3.0;
        let mut d = 0.0;
        let mut e2n_minus_2 = 1.0; // e^(2n - 2)
        for n in 1..=SERIES_TERMS {
            let nf = f64::from(n);
            let denom = (2.0 * nf + 1.0) * (2.0 * nf + 3.0);
            let e2n = e2n_minus_2 * e2;
            alpha0 -= 4.0 * e2n / denom;
            beta0 += 2.0 * e2n / denom;
            d += 6.0 * e2n_minus_2 / denom;
            e2n_minus_2 = e2n;
        }
        (alpha0, beta0, d)
    } else {
        // ln((1 + e)/(1 - e)) = 2 ln((1 + e)/(b/a)), since
        // (1 + e)(1 - e) = (b/a)^2; this form stays accurate as e -> 1.
        let log_term = 2.0 * ((1.0 + e) / ratio).ln();
        let e3 = e2 * e;
        let alpha0 = 2.0 * one_minus_e2 / e3 * (0.5 * log_term - e);
        let beta0 = 1.0 / e2 - one_minus_e2 / (2.0 * e3) * log_term;
        (alpha0, beta0, (beta0 - alpha0) / e2)
    };

    let k1 = alpha0 / (2.0 - alpha0);
    let k2 = beta0 / (2.0 - beta0);
    // k' with (beta0 - alpha0) = e^2 d and one factor e^2 cancelled:
    // k' = e^4 d / ((2 - e^2)(2 - (2 - e^2) d)).
    let k_prime = e2 * e2 * d / ((2.0 - e2) * (2.0 - (2.0 - e2) * d));
    LambFactors {
        alpha0,
        beta0,
        k1,
        k2,
        k_prime,
    }
}

/// Inertia tensor of a solid homogeneous ellipsoid of mass `m` \[kg\] and
/// semi-axes (`a`, `b`, `b`) \[m\] about its centre, in its principal axes
/// [kg m^2]:
///
/// ```text
/// I = (m / 5) diag(2 b^2, a^2 + b^2, a^2 + b^2)
/// ```
///
/// (the standard result `I_xx = m (b^2 + c^2) / 5` with c = b).
pub fn ellipsoid_inertia(m: f64, a: f64, b: f64) -> Matrix3<f64> {
    let transverse = m * (a * a + b * b) / 5.0;
    Matrix3::from_diagonal(&Vector3::new(2.0 * m * b * b / 5.0, transverse, transverse))
}

/// Fossen's rigid-body mass matrix M_RB about the body origin CO
/// (Fossen 2021, eq. 3.44):
///
/// ```text
/// M_RB = [ m I3        -m S(r_g)              ]
///        [ m S(r_g)     I_g - m S(r_g)^2      ]
/// ```
///
/// `m`: mass \[kg\]; `r_g`: CG in body axes relative to CO \[m\]; `inertia_cg`:
/// inertia tensor I_g about the CG [kg m^2]. The lower-right block is the
/// inertia about CO, I_o = I_g - m S(r_g)^2 = I_g + m (|r_g|^2 I3 - r_g r_g^T)
/// (parallel-axis theorem). M_RB is symmetric, and positive definite when
/// m > 0 and I_g is.
pub fn rigid_body_mass<S: Real>(m: S, r_g: &Vector3<S>, inertia_cg: &Matrix3<S>) -> Matrix6<S> {
    let s = smtrx(r_g);
    let mut mrb = Matrix6::zeros();
    mrb.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * m));
    mrb.fixed_view_mut::<3, 3>(0, 3).copy_from(&(s * -m));
    mrb.fixed_view_mut::<3, 3>(3, 0).copy_from(&(s * m));
    mrb.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(inertia_cg - s * m * s));
    mrb
}

/// Added mass of the prolate spheroid about its centre (Lamb 1932, §373;
/// Fossen 2021, Sec. 8.4.2), in Fossen's sign convention (M_A positive,
/// on the left-hand side):
///
/// ```text
/// M_A = diag(k1 m_f, k2 m_f, k2 m_f, 0, k' I_yf, k' I_yf)
/// m_f = rho (4/3) pi a b^2,    I_yf = m_f (a^2 + b^2) / 5
/// ```
///
/// `rho`: water density [kg/m^3] (default 1000); `a` >= `b` > 0: semi-axes
/// \[m\]. m_f and I_yf are the mass \[kg\] and pitch/yaw inertia [kg m^2] of the
/// displaced fluid; k1, k2, k' from [`lamb_factors`] (whose `a >= b`
/// precondition applies). Roll of a body of revolution displaces no fluid
/// in an ideal fluid, hence the zero. The spheroid's centre must be the
/// body origin; shift with a parallel-axis transform otherwise.
pub fn spheroid_added_mass(rho: f64, a: f64, b: f64) -> Matrix6<f64> {
    let f = lamb_factors(a, b);
    let m_f = rho * 4.0 / 3.0 * PI * a * b * b;
    let i_yf = m_f * (a * a + b * b) / 5.0;
    Matrix6::from_diagonal(&Vector6::new(
        f.k1 * m_f,
        f.k2 * m_f,
        f.k2 * m_f,
        0.0,
        f.k_prime * i_yf,
        f.k_prime * i_yf,
    ))
}

/// Fossen's m2c: the Coriolis-centripetal matrix C(nu) of a 6x6 mass matrix
/// `mass` in its skew-symmetric form (Fossen 2021, Ch. 3, Theorem 3.2, and
/// Ch. 6 for added mass). With M first symmetrised, M <- (M + M^T)/2, and
/// partitioned into 3x3 blocks M11, M12, M21 = M12^T, M22:
///
/// ```text
/// C(nu) = [  0                        -S(M11 nu1 + M12 nu2) ]
///         [ -S(M11 nu1 + M12 nu2)     -S(M21 nu1 + M22 nu2) ]
/// ```
///
/// `nu = [u v w p q r]` [m/s, rad/s]; nu1 and nu2 its linear and angular
/// parts. C(nu) = -C(nu)^T, so the power nu^T C(nu) nu is zero. For M_RB
/// this gives the Newton-Euler terms `m (w x v + w x (w x r_g))` and
/// `w x (I_o w) + m r_g x (w x v)`; for M_A it gives, among others, the
/// Munk moment (k2 - k1) m_f u v in yaw.
pub fn m2c<S: Real>(mass: &Matrix6<S>, nu: &Vector6<S>) -> Matrix6<S> {
    let m = (mass + mass.transpose()) * S::from(0.5);
    let nu1 = nu.fixed_rows::<3>(0);
    let nu2 = nu.fixed_rows::<3>(3);
    let m11 = m.fixed_view::<3, 3>(0, 0);
    let m12 = m.fixed_view::<3, 3>(0, 3);
    let m21 = m.fixed_view::<3, 3>(3, 0);
    let m22 = m.fixed_view::<3, 3>(3, 3);
    let dt_dnu1: Vector3<S> = m11 * nu1 + m12 * nu2;
    let dt_dnu2: Vector3<S> = m21 * nu1 + m22 * nu2;
    let s1 = -smtrx(&dt_dnu1);
    let s2 = -smtrx(&dt_dnu2);
    let mut c = Matrix6::zeros();
    c.fixed_view_mut::<3, 3>(0, 3).copy_from(&s1);
    c.fixed_view_mut::<3, 3>(3, 0).copy_from(&s1);
    c.fixed_view_mut::<3, 3>(3, 3).copy_from(&s2);
    c
}

/// The Coriolis-centripetal force C(nu) nu of [`m2c`], computed without
/// forming C (Fossen 2021, Theorem 3.2): with M symmetrised and
/// p1 = M11 nu1 + M12 nu2, p2 = M21 nu1 + M22 nu2 (the momenta dT/dnu1,
/// dT/dnu2),
///
/// ```text
/// C(nu) nu = [ -S(p1) nu2 ; -S(p1) nu1 - S(p2) nu2 ] = [ nu2 x p1 ; nu1 x p1 + nu2 x p2 ]
/// ```
///
/// `mass`: a 6x6 mass matrix [kg, kg m, kg m^2]; `nu = [u v w p q r]`
/// [m/s, rad/s]. Returns [N, N m]; equal to `m2c(mass, nu) * nu` up to
/// rounding, at a fraction of the cost (no 6x6 product).
pub fn coriolis_force<S: Real>(mass: &Matrix6<S>, nu: &Vector6<S>) -> Vector6<S> {
    let mut p1 = Vector3::zeros();
    let mut p2 = Vector3::zeros();
    for r in 0..3 {
        for c in 0..6 {
            let v = nu[c];
            p1[r] += S::from(0.5) * (mass[(r, c)] + mass[(c, r)]) * v;
            p2[r] += S::from(0.5) * (mass[(3 + r, c)] + mass[(c, 3 + r)]) * v;
        }
    }
    force_of_momenta(nu, &p1, &p2)
}

/// C(nu) nu from the momenta p1, p2 (see [`coriolis_force`]):
/// `[nu2 x p1 ; nu1 x p1 + nu2 x p2]`.
fn force_of_momenta<S: Real>(nu: &Vector6<S>, p1: &Vector3<S>, p2: &Vector3<S>) -> Vector6<S> {
    let nu1 = Vector3::new(nu[0], nu[1], nu[2]);
    let nu2 = Vector3::new(nu[3], nu[4], nu[5]);
    let f = nu2.cross(p1);
    let m = nu1.cross(p1) + nu2.cross(p2);
    Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
}

/// The symmetrised mass matrix (M + M^T) / 2 that [`coriolis_force`] takes
/// the momenta with, entry by entry `0.5 (m_rc + m_cr)`.
pub fn symmetrised(mass: &Matrix6<f64>) -> Matrix6<f64> {
    Matrix6::from_fn(|r, c| 0.5 * (mass[(r, c)] + mass[(c, r)]))
}

/// [`coriolis_force`] of a constant mass matrix (the added mass) given by
/// its [`symmetrised`] form `sym`, computed once instead of at every call:
/// the same operations on the same values (a dual number's derivative
/// part of each entry is zero either way).
pub fn coriolis_force_symmetrised<S: Real>(sym: &Matrix6<f64>, nu: &Vector6<S>) -> Vector6<S> {
    let mut p1 = Vector3::zeros();
    let mut p2 = Vector3::zeros();
    for r in 0..3 {
        for c in 0..6 {
            let v = nu[c];
            p1[r] += S::from(sym[(r, c)]) * v;
            p2[r] += S::from(sym[(3 + r, c)]) * v;
        }
    }
    force_of_momenta(nu, &p1, &p2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::test_support::Rng;

    /// A head like the seed robot's: 4.5 kg class spheroid, CG 1 cm below
    /// and 2 mm behind the centre.
    fn test_head() -> (f64, Vector3<f64>, Matrix3<f64>) {
        let (a, b) = (0.2, 0.06);
        let m = 1000.0 * 4.0 / 3.0 * PI * a * b * b;
        let r_g = Vector3::new(-0.002, 0.0, 0.01);
        (m, r_g, ellipsoid_inertia(m, a, b))
    }

    #[test]
    fn lamb_factors_a_over_b_5_match_the_table() {
        // Reference values (physics notes, after Lamb 1932 / Fossen 2021):
        // a/b = 5: k1 = 0.0591, k2 = 0.8943, k' = 0.6999, to 4 decimals, so
        // the tolerance is half a unit of the last digit.
        let f = lamb_factors(0.5, 0.1);
        assert!((f.k1 - 0.0591).abs() < 0.5e-4, "k1 = {}", f.k1);
        assert!((f.k2 - 0.8943).abs() < 0.5e-4, "k2 = {}", f.k2);
        assert!((f.k_prime - 0.6999).abs() < 0.5e-4, "k' = {}", f.k_prime);
        // Scale invariance: only a/b matters.
        let g = lamb_factors(5.0, 1.0);
        assert!((f.k2 - g.k2).abs() < 1e-14 && (f.k_prime - g.k_prime).abs() < 1e-14);
    }

    #[test]
    fn lamb_identity_alpha0_plus_two_beta0() {
        // Lamb 1932, §373: alpha0 + 2 beta0 = 2 for every spheroid. alpha0
        // and beta0 are computed by separate formulas (closed forms above
        // e = 0.1, separate series below), so this checks both branches.
        // Round-off of the closed forms is below 1e-13 here.
        for ratio in [
            1.0, 1.000_001, 1.001, 1.004, 1.006, 1.05, 1.5, 2.0, 5.0, 10.0, 100.0, 1e4,
        ] {
            let f = lamb_factors(ratio, 1.0);
            assert!(
                (f.alpha0 + 2.0 * f.beta0 - 2.0).abs() < 1e-12,
                "a/b = {ratio}: alpha0 + 2 beta0 = {}",
                f.alpha0 + 2.0 * f.beta0
            );
            assert!(f.k2 < 1.0 && f.k1 > 0.0 && f.k_prime >= 0.0 && f.k_prime < 1.0);
        }
    }

    #[test]
    fn lamb_series_and_closed_form_agree_at_the_switch() {
        // Just above and below e = 0.1 the two branches must agree: the
        // series is truncated at O(e^20) and the closed form loses about
        // 2.5 digits there, so 1e-12 is well above both errors.
        let ratio_at = |e: f64| 1.0 / (1.0 - e * e).sqrt();
        let lo = lamb_factors(ratio_at(0.1 - 1e-12), 1.0);
        let hi = lamb_factors(ratio_at(0.1 + 1e-12), 1.0);
        assert!((lo.alpha0 - hi.alpha0).abs() < 1e-12);
        assert!((lo.beta0 - hi.beta0).abs() < 1e-12);
        assert!((lo.k_prime - hi.k_prime).abs() < 1e-12);
    }

    #[test]
    fn lamb_sphere_limit() {
        // Sphere: alpha0 = beta0 = 2/3, k1 = k2 = 1/2 (added mass of a
        // sphere is half the displaced mass), k' = 0, exactly at a = b.
        let f = lamb_factors(0.1, 0.1);
        assert!((f.alpha0 - 2.0 / 3.0).abs() < 1e-15);
        assert!((f.beta0 - 2.0 / 3.0).abs() < 1e-15);
        assert!((f.k1 - 0.5).abs() < 1e-15 && (f.k2 - 0.5).abs() < 1e-15);
        assert_eq!(f.k_prime, 0.0);
        // Near the sphere, series: alpha0 = 2/3 - (4/15) e^2 + O(e^4) and
        // k' = e^4 / 6 + O(e^6) (from the expansion of the formula, with
        // beta0 - alpha0 = (2/5) e^2 + O(e^4)).
        let e: f64 = 1e-3;
        let f = lamb_factors(1.0 / (1.0 - e * e).sqrt(), 1.0);
        assert!((f.alpha0 - (2.0 / 3.0 - 4.0 / 15.0 * e * e)).abs() < e.powi(4));
        assert!((f.k_prime / (e.powi(4) / 6.0) - 1.0).abs() < 10.0 * e * e);
    }

    #[test]
    fn lamb_slender_limit() {
        // Slender spheroid, eps = b/a -> 0: with delta = eps^2 (ln(2/eps) - 1)
        // the expansion of the closed forms gives alpha0 = 2 delta,
        // beta0 = 1 - delta, so k1 ~ delta, 1 - k2 ~ 2 delta, 1 - k' ~ 6 delta,
        // each with a relative correction O(delta) (about 2.5 delta for k').
        for eps in [1e-3_f64, 1e-4] {
            let delta = eps * eps * ((2.0 / eps).ln() - 1.0);
            let f = lamb_factors(1.0, eps);
            assert!((f.alpha0 / (2.0 * delta) - 1.0).abs() < 4.0 * delta);
            assert!((f.k1 / delta - 1.0).abs() < 4.0 * delta);
            assert!(((1.0 - f.k2) / (2.0 * delta) - 1.0).abs() < 4.0 * delta);
            assert!(((1.0 - f.k_prime) / (6.0 * delta) - 1.0).abs() < 4.0 * delta);
        }
    }

    #[test]
    fn ellipsoid_inertia_of_a_sphere() {
        // Solid sphere: I = (2/5) m r^2 about every axis.
        let i = ellipsoid_inertia(3.0, 0.1, 0.1);
        assert!((i - Matrix3::identity() * (0.4 * 3.0 * 0.01)).amax() < 1e-16);
        // Spheroid: I_yy - I_xx = m (a^2 - b^2) / 5.
        let i = ellipsoid_inertia(2.0, 0.3, 0.1);
        assert!((i[(1, 1)] - i[(0, 0)] - 2.0 * (0.09 - 0.01) / 5.0).abs() < 1e-15);
        assert_eq!(i[(1, 1)], i[(2, 2)]);
        assert_eq!(i[(0, 1)], 0.0);
    }

    #[test]
    fn rigid_body_mass_is_symmetric_positive_definite() {
        let (m, r_g, i_g) = test_head();
        let mrb = rigid_body_mass(m, &r_g, &i_g);
        assert!((mrb - mrb.transpose()).amax() < 1e-15);
        // Positive definite: the Cholesky factorisation exists, and the
        // kinetic energy (1/2) nu^T M nu is positive for random nu.
        assert!(mrb.cholesky().is_some());
        let mut rng = Rng(31);
        for _ in 0..100 {
            let nu = rng.vec6();
            assert!(nu.dot(&(mrb * nu)) > 0.0);
        }
    }

    #[test]
    fn rigid_body_mass_parallel_axis() {
        // Lower-right block = I_g + m (|r_g|^2 I - r_g r_g^T) (parallel-axis
        // theorem, written independently of S(r_g)); upper-left = m I.
        let (m, r_g, i_g) = test_head();
        let mrb = rigid_body_mass(m, &r_g, &i_g);
        let i_o = i_g + m * (Matrix3::identity() * r_g.norm_squared() - r_g * r_g.transpose());
        assert!((mrb.fixed_view::<3, 3>(3, 3) - i_o).amax() < 1e-15);
        assert!((mrb.fixed_view::<3, 3>(0, 0) - Matrix3::identity() * m).amax() < 1e-15);
        // Momentum of a pure rotation about CO: m (w x r_g) = -m S(r_g) w.
        let w = Vector3::new(0.3, -0.2, 0.5);
        let nu = Vector6::new(0.0, 0.0, 0.0, w[0], w[1], w[2]);
        let lin = (mrb * nu).fixed_rows::<3>(0).into_owned();
        assert!((lin - m * w.cross(&r_g)).norm() < 1e-15);
    }

    #[test]
    fn spheroid_added_mass_values() {
        // a/b = 5, rho = 1000: the diagonal over the displaced mass
        // m_f = rho 4/3 pi a b^2 (surge, sway, heave) and over its inertia
        // about a transverse axis, m_f (a^2 + b^2) / 5 (pitch, yaw), is
        // Lamb's k1, k2, k2, k', k' at a/b = 5 (the table of
        // lamb_factors_a_over_b_5_match_the_table, to 4 decimals: half a
        // unit of the last digit); roll has none.
        let (a, b) = (0.5, 0.1);
        let ma = spheroid_added_mass(1000.0, a, b);
        let m_f = 1000.0 * 4.0 / 3.0 * PI * a * b * b;
        let i_yf = m_f * (a * a + b * b) / 5.0;
        let ratios = [
            ma[(0, 0)] / m_f,
            ma[(1, 1)] / m_f,
            ma[(2, 2)] / m_f,
            ma[(4, 4)] / i_yf,
            ma[(5, 5)] / i_yf,
        ];
        for (got, table) in ratios
            .into_iter()
            .zip([0.0591, 0.8943, 0.8943, 0.6999, 0.6999])
        {
            assert!((got - table).abs() <= 5e-5, "{got} against {table}");
        }
        assert_eq!(ma[(3, 3)], 0.0);
        assert_eq!(
            ma - Matrix6::from_diagonal(&ma.diagonal()),
            Matrix6::zeros()
        );
        // Sphere of radius R: the added mass is half the displaced mass,
        // (2/3) pi rho R^3 (Lamb 1932, §92).
        let ms = spheroid_added_mass(1000.0, 0.1, 0.1);
        assert!((ms[(0, 0)] - 2.0 / 3.0 * PI * 1000.0 * 1e-3).abs() < 1e-12);
        assert_eq!(ms[(5, 5)], 0.0);
    }

    #[test]
    fn m2c_power_is_zero_and_c_is_skew() {
        // nu^T C(nu) nu = 0 and C = -C^T (Fossen 2021, Ch. 3, Property of
        // the skew-symmetric C). Relative tolerance 1e-12 of |nu|^2 |M|.
        let (m, r_g, i_g) = test_head();
        let mrb = rigid_body_mass(m, &r_g, &i_g);
        let ma = spheroid_added_mass(1000.0, 0.2, 0.06);
        let mut rng = Rng(2024);
        for mass in [mrb, ma, mrb + ma] {
            let scale = mass.amax();
            for _ in 0..100 {
                let nu = rng.vec6() * 2.0;
                let c = m2c(&mass, &nu);
                let power = nu.dot(&(c * nu));
                assert!(power.abs() < 1e-12 * scale * nu.norm_squared());
                assert!((c + c.transpose()).amax() < 1e-15 * scale);
            }
        }
    }

    #[test]
    fn m2c_of_m_rb_is_newton_euler() {
        // Rigid body about CO (Fossen 2021, Ch. 3): C_RB(nu) nu =
        // [ m (w x v + w x (w x r_g)) ; w x (I_o w) + m r_g x (w x v) ],
        // written here with cross products only.
        let (m, r_g, i_g) = test_head();
        let mrb = rigid_body_mass(m, &r_g, &i_g);
        let i_o = mrb.fixed_view::<3, 3>(3, 3).into_owned();
        let mut rng = Rng(5);
        for _ in 0..50 {
            let nu = rng.vec6();
            let v = nu.fixed_rows::<3>(0).into_owned();
            let w = nu.fixed_rows::<3>(3).into_owned();
            let f = m * (w.cross(&v) + w.cross(&w.cross(&r_g)));
            let t = w.cross(&(i_o * w)) + m * r_g.cross(&w.cross(&v));
            let cn = m2c(&mrb, &nu) * nu;
            assert!((cn.fixed_rows::<3>(0) - f).norm() < 1e-14);
            assert!((cn.fixed_rows::<3>(3) - t).norm() < 1e-14);
        }
    }

    #[test]
    fn m2c_of_m_a_gives_the_munk_moment() {
        // A spheroid at drift angle in the xy plane, nu = [u v 0 0 0 0]: the
        // added-mass term on the left-hand side has yaw component
        // (A22 - A11) u v, the Munk moment (Newman, Marine Hydrodynamics
        // 1977, §4.13), and no force.
        let ma = spheroid_added_mass(1000.0, 0.2, 0.06);
        let (u, v) = (0.3, -0.05);
        let cn = m2c(&ma, &Vector6::new(u, v, 0.0, 0.0, 0.0, 0.0))
            * Vector6::new(u, v, 0.0, 0.0, 0.0, 0.0);
        let munk = (ma[(1, 1)] - ma[(0, 0)]) * u * v;
        assert!((cn[5] - munk).abs() < 1e-14 * ma.amax());
        for i in 0..5 {
            assert!(cn[i].abs() < 1e-15 * ma.amax());
        }
    }

    #[test]
    fn coriolis_force_is_m2c_times_nu() {
        // Same formula, two evaluation orders: equal to rounding (a few ulps
        // of |M| |nu|^2; 1e-12 relative leaves a margin of about 1e3).
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        for _ in 0..20 {
            let mut m = Matrix6::zeros();
            for r in 0..6 {
                for c in 0..6 {
                    m[(r, c)] = rng.next();
                }
            }
            let nu = rng.vec6();
            let expect = m2c(&m, &nu) * nu;
            let got = coriolis_force(&m, &nu);
            let scale = m.norm() * nu.norm_squared();
            assert!((got - expect).norm() <= 1e-12 * scale, "{got} vs {expect}");
            // Symmetrised once beforehand: the same operations, bit for bit,
            // in f64 and in dual numbers (value and derivative parts).
            assert_eq!(
                coriolis_force_symmetrised(&symmetrised(&m), &nu).map(f64::to_bits),
                got.map(f64::to_bits)
            );
            let dual_nu = nu.map(|v| num_dual::Dual64::new(v, 0.5 - v));
            let by_dual = coriolis_force(&m.map(num_dual::Dual64::from), &dual_nu);
            let by_sym = coriolis_force_symmetrised(&symmetrised(&m), &dual_nu);
            for (a, b) in by_dual.iter().zip(by_sym.iter()) {
                assert_eq!(
                    (a.re.to_bits(), a.eps.to_bits()),
                    (b.re.to_bits(), b.eps.to_bits())
                );
            }
        }
    }

    #[test]
    fn m2c_symmetrises_its_input() {
        // C depends on the symmetric part only: adding an antisymmetric
        // matrix to M must not change C.
        let (m, r_g, i_g) = test_head();
        let mrb = rigid_body_mass(m, &r_g, &i_g);
        let mut skew = Matrix6::zeros();
        skew[(0, 4)] = 0.7;
        skew[(4, 0)] = -0.7;
        skew[(2, 3)] = -0.2;
        skew[(3, 2)] = 0.2;
        let nu = Vector6::new(0.3, 0.1, -0.2, 0.5, 0.4, -0.6);
        assert!((m2c(&(mrb + skew), &nu) - m2c(&mrb, &nu)).amax() < 1e-15);
    }
}
