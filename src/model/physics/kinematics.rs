//! Fossen's kinematics of a 6-DOF body: J1 = Rzyx, J2 = Tzyx, S(a).
//!
//! Notation (Fossen, *Handbook of Marine Craft Hydrodynamics and Motion
//! Control*, 2nd ed., Wiley 2021, Ch. 2):
//! - `eta = [x, y, z, phi, theta, psi]`: position of the body origin CO in the
//!   earth-fixed North-East-Down frame \[m\] and the zyx Euler angles roll,
//!   pitch, yaw \[rad\];
//! - `nu = [u, v, w, p, q, r]`: body-fixed linear velocity [m/s] and angular
//!   velocity [rad/s] (x forward, y starboard, z down);
//! - `eta_dot = J(eta) nu`, with `J = diag(J1(Theta), J2(Theta))`.
//!
//! The seed paper's J1 has typos; the rows used here are those of the
//! product Rz(psi) Ry(theta) Rx(phi), checked by the tests below.
//!
//! # Pitch singularity
//! J2 contains `1 / cos(theta)` and does not exist at `theta = +-90 deg`
//! (gimbal lock of the zyx Euler angles). [`tzyx`] and [`eta_dot`] return
//! `None` when `|cos theta| < PITCH_SINGULARITY_MARGIN`; the model reports
//! this as an error to its caller instead of producing infinite rates. A
//! swimming fish never pitches that far, so the model keeps Euler angles
//! rather than switching to quaternions.

use nalgebra::{Matrix3, Vector3, Vector6};

use crate::model::numerics::real::{Real, lit};

/// Smallest `|cos theta|` for which J2 is evaluated \[1\].
///
/// Since `cos(90 deg - d) = sin d ~ d`, this is a margin of about 1e-6 rad
/// (6e-5 deg) either side of pitch = +-90 deg. Inside it the entries of J2
/// exceed 1e6 and the Euler-angle rates are meaningless.
pub const PITCH_SINGULARITY_MARGIN: f64 = 1e-6;

/// The skew-symmetric matrix S(a) = -S(a)^T, with S(a) b = a x b
/// (Fossen 2021, eq. 2.10):
///
/// ```text
/// S(a) = [  0   -a3   a2 ]
///        [  a3   0   -a1 ]
///        [ -a2   a1   0  ]
/// ```
pub fn smtrx<S: Real>(a: &Vector3<S>) -> Matrix3<S> {
    let zero = S::zero();
    Matrix3::new(
        zero, -a[2], a[1], //
        a[2], zero, -a[0], //
        -a[1], a[0], zero,
    )
}

/// J1(Theta) = R_zyx = Rz(psi) Ry(theta) Rx(phi): the rotation from the body
/// frame to NED, so that the NED velocity is `p_dot = J1 [u v w]`
/// (Fossen 2021, Sec. 2.2.1). With `c = cos`, `s = sin`:
///
/// ```text
/// [ c psi c th   -s psi c phi + c psi s th s phi    s psi s phi + c psi c phi s th ]
/// [ s psi c th    c psi c phi + s phi s th s psi   -c psi s phi + s th s psi c phi ]
/// [ -s th         c th s phi                        c th c phi                     ]
/// ```
///
/// `phi`, `theta`, `psi`: roll, pitch, yaw \[rad\]. J1 is orthonormal with
/// determinant +1 for all angles (J1^-1 = J1^T).
pub fn rzyx<S: Real>(phi: S, theta: S, psi: S) -> Matrix3<S> {
    rzyx_of(&EulerTrig::new(phi, theta, psi))
}

/// Sines and cosines of the Euler angles (phi, theta, psi), computed once
/// and shared by [`rzyx_of`], [`tzyx_of`], [`eta_dot_of`] and the restoring
/// forces ([`gvect_of`](super::hydrostatics::gvect_of)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerTrig<S = f64> {
    /// sin and cos of roll phi \[1\].
    pub sphi: S,
    pub cphi: S,
    /// sin and cos of pitch theta \[1\].
    pub sth: S,
    pub cth: S,
    /// sin and cos of yaw psi \[1\].
    pub spsi: S,
    pub cpsi: S,
}

impl<S: Real> Default for EulerTrig<S> {
    /// Zeros (not the trigonometry of any angle: a placeholder).
    fn default() -> Self {
        let zero = S::zero();
        EulerTrig {
            sphi: zero,
            cphi: zero,
            sth: zero,
            cth: zero,
            spsi: zero,
            cpsi: zero,
        }
    }
}

impl<S: Real> EulerTrig<S> {
    /// The sines and cosines of roll `phi`, pitch `theta` and yaw `psi` \[rad\].
    pub fn new(phi: S, theta: S, psi: S) -> Self {
        let (sphi, cphi) = phi.sin_cos();
        let (sth, cth) = theta.sin_cos();
        let (spsi, cpsi) = psi.sin_cos();
        EulerTrig {
            sphi,
            cphi,
            sth,
            cth,
            spsi,
            cpsi,
        }
    }
}

/// [`rzyx`] from precomputed sines and cosines.
pub fn rzyx_of<S: Real>(t: &EulerTrig<S>) -> Matrix3<S> {
    let (sphi, cphi, sth, cth, spsi, cpsi) = (t.sphi, t.cphi, t.sth, t.cth, t.spsi, t.cpsi);
    Matrix3::new(
        cpsi * cth,
        -spsi * cphi + cpsi * sth * sphi,
        spsi * sphi + cpsi * cphi * sth,
        spsi * cth,
        cpsi * cphi + sphi * sth * spsi,
        -cpsi * sphi + sth * spsi * cphi,
        -sth,
        cth * sphi,
        cth * cphi,
    )
}

/// J2(Theta) = T_zyx: body angular rates `[p q r]` [rad/s] to Euler-angle
/// rates `[phi_dot theta_dot psi_dot]` [rad/s] (Fossen 2021, Sec. 2.2.1):
///
/// ```text
/// [ 1   s phi t th     c phi t th   ]
/// [ 0   c phi         -s phi        ]
/// [ 0   s phi / c th   c phi / c th ]
/// ```
///
/// `phi`, `theta`: roll and pitch \[rad\] (J2 does not depend on yaw).
/// Returns `None` when `|cos theta| < PITCH_SINGULARITY_MARGIN` (pitch within
/// about 1e-6 rad of +-90 deg, where J2 does not exist) or when `theta` is not
/// finite; the model turns this into an error.
pub fn tzyx<S: Real>(phi: S, theta: S) -> Option<Matrix3<S>> {
    tzyx_of(&EulerTrig::new(phi, theta, S::zero()))
}

/// [`tzyx`] from precomputed sines and cosines (the yaw terms are unused).
pub fn tzyx_of<S: Real>(t: &EulerTrig<S>) -> Option<Matrix3<S>> {
    let (sth, cth) = (t.sth, t.cth);
    if cth.re().is_nan() || cth.re().abs() < PITCH_SINGULARITY_MARGIN {
        return None;
    }
    let (sphi, cphi) = (t.sphi, t.cphi);
    let tth = sth / cth;
    Some(Matrix3::new(
        lit(1.0),
        sphi * tth,
        cphi * tth,
        S::zero(),
        cphi,
        -sphi,
        S::zero(),
        sphi / cth,
        cphi / cth,
    ))
}

/// The kinematic equation eta_dot = J(eta) nu = [J1(Theta) nu1; J2(Theta) nu2]
/// (Fossen 2021, Sec. 2.2.1), with `nu1 = [u v w]` [m/s] and
/// `nu2 = [p q r]` [rad/s]; `eta = [x y z phi theta psi]` [m, rad].
///
/// Returns `None` at the pitch singularity (see [`tzyx`]).
pub fn eta_dot<S: Real>(eta: &Vector6<S>, nu: &Vector6<S>) -> Option<Vector6<S>> {
    eta_dot_of(&EulerTrig::new(eta[3], eta[4], eta[5]), nu)
}

/// [`eta_dot`] from the precomputed sines and cosines of eta's Euler angles.
pub fn eta_dot_of<S: Real>(t: &EulerTrig<S>, nu: &Vector6<S>) -> Option<Vector6<S>> {
    let j2 = tzyx_of(t)?;
    let p_dot = rzyx_of(t) * nu.fixed_rows::<3>(0);
    let theta_dot = j2 * nu.fixed_rows::<3>(3);
    let mut out = Vector6::zeros();
    out.fixed_rows_mut::<3>(0).copy_from(&p_dot);
    out.fixed_rows_mut::<3>(3).copy_from(&theta_dot);
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::test_support::Rng;
    use nalgebra::Rotation3;
    use std::f64::consts::{FRAC_PI_2, PI};

    fn rx(phi: f64) -> Matrix3<f64> {
        let (s, c) = phi.sin_cos();
        Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
    }
    fn ry(theta: f64) -> Matrix3<f64> {
        let (s, c) = theta.sin_cos();
        Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
    }
    fn rz(psi: f64) -> Matrix3<f64> {
        let (s, c) = psi.sin_cos();
        Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
    }

    /// Euler angles (phi, theta, psi) of a rotation matrix R = Rzyx, by
    /// inverting the third row and first column of J1 (valid for
    /// |theta| < 90 deg).
    fn euler_of(r: &Matrix3<f64>) -> Vector3<f64> {
        Vector3::new(
            r[(2, 1)].atan2(r[(2, 2)]),
            -r[(2, 0)].asin(),
            r[(1, 0)].atan2(r[(0, 0)]),
        )
    }

    #[test]
    fn smtrx_is_the_cross_product() {
        // Identity S(a) b = a x b; entries O(1), so round-off is a few ulp.
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        for _ in 0..100 {
            let a = Vector3::new(rng.next(), rng.next(), rng.next()) * 3.0;
            let b = Vector3::new(rng.next(), rng.next(), rng.next()) * 3.0;
            assert!((smtrx(&a) * b - a.cross(&b)).norm() < 1e-14);
            // Skew symmetry S^T = -S holds exactly.
            assert_eq!(smtrx(&a).transpose(), -smtrx(&a));
        }
    }

    /// 200 random Euler angles, each in (-pi, pi), from `seed`.
    fn random_angles(seed: u64) -> impl Iterator<Item = (f64, f64, f64)> {
        let mut rng = Rng(seed);
        std::iter::repeat_with(move || (PI * rng.next(), PI * rng.next(), PI * rng.next()))
            .take(200)
    }

    #[test]
    fn j1_is_a_proper_rotation() {
        // SO(3): J1^T J1 = I and det J1 = +1 (Fossen 2021, Sec. 2.2.1), to
        // round-off of O(1) sums (1e-12 leaves ample margin over ~1e-15).
        for (phi, theta, psi) in random_angles(12345) {
            let r = rzyx(phi, theta, psi);
            assert!((r.transpose() * r - Matrix3::identity()).amax() < 1e-12);
            assert!((r.determinant() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn j1_is_rz_ry_rx() {
        // J1 must equal the product of the elementary rotations (this is
        // the check on the seed paper's typo-ridden J1), and agree with
        // nalgebra's independent roll-pitch-yaw construction.
        for (phi, theta, psi) in random_angles(777) {
            let r = rzyx(phi, theta, psi);
            assert!((r - rz(psi) * ry(theta) * rx(phi)).amax() < 1e-14);
            let na = Rotation3::from_euler_angles(phi, theta, psi);
            assert!((r - na.matrix()).amax() < 1e-14);
        }
    }

    #[test]
    fn j2_matches_finite_difference_of_euler_angles() {
        // Rotate the body at constant body rate w for +-dt:
        // R(+-dt) = R0 exp(+-S(w) dt). The Euler angles of R(t) satisfy
        // Theta_dot = J2 w; a central difference has truncation error
        // O(dt^2 |w|^3) ~ 1e-10 and round-off O(1e-16 / dt) ~ 1e-11, so
        // 1e-8 is a safe bound.
        let dt = 1e-5;
        let mut rng = Rng(4242);
        for _ in 0..100 {
            let phi = PI * rng.next();
            let theta = 1.3 * rng.next(); // stay away from +-90 deg
            let psi = 3.0 * rng.next(); // keep psi +- dt inside (-pi, pi)
            let w = Vector3::new(rng.next(), rng.next(), rng.next());
            let r0 = rzyx(phi, theta, psi);
            let step = |h: f64| r0 * Rotation3::from_scaled_axis(w * h).matrix();
            let fd = (euler_of(&step(dt)) - euler_of(&step(-dt))) / (2.0 * dt);
            let j2 = tzyx(phi, theta).expect("theta is far from the singularity");
            assert!((fd - j2 * w).amax() < 1e-8, "fd {fd} vs J2 w {}", j2 * w);
        }
    }

    #[test]
    fn j2_inverts_the_euler_rate_relation() {
        // Inverse relation (Fossen 2021, Sec. 2.2.1):
        // [p q r] = T^-1 Theta_dot, T^-1 = [[1, 0, -s th],
        // [0, c phi, c th s phi], [0, -s phi, c th c phi]]. Entries of J2 are
        // at most 1/|c th| ~ 4 for |theta| < 1.3, so 1e-12 is round-off.
        let mut rng = Rng(99);
        for _ in 0..100 {
            let (phi, theta) = (PI * rng.next(), 1.3 * rng.next());
            let (sphi, cphi) = phi.sin_cos();
            let (sth, cth) = theta.sin_cos();
            let t_inv = Matrix3::new(
                1.0,
                0.0,
                -sth, //
                0.0,
                cphi,
                cth * sphi, //
                0.0,
                -sphi,
                cth * cphi,
            );
            let j2 = tzyx(phi, theta).expect("theta is far from the singularity");
            assert!((j2 * t_inv - Matrix3::identity()).amax() < 1e-12);
        }
    }

    #[test]
    fn j2_is_none_at_the_pitch_singularity() {
        assert!(tzyx(0.3, FRAC_PI_2).is_none());
        assert!(tzyx(0.3, -FRAC_PI_2).is_none());
        // |cos(90 deg - 1e-7)| ~ 1e-7 < margin: still refused.
        assert!(tzyx(0.3, FRAC_PI_2 - 1e-7).is_none());
        // |cos(90 deg - 1e-5)| ~ 1e-5 > margin: evaluated.
        assert!(tzyx(0.3, FRAC_PI_2 - 1e-5).is_some());
        assert!(tzyx(0.3, f64::NAN).is_none());
        let eta = Vector6::new(1.0, 2.0, 3.0, 0.1, FRAC_PI_2, 0.2);
        assert!(eta_dot(&eta, &Vector6::repeat(1.0)).is_none());
    }

    #[test]
    fn eta_dot_stacks_j1_and_j2() {
        let eta = Vector6::new(5.0, -1.0, 2.0, 0.3, -0.4, 2.5);
        let nu = Vector6::new(0.2, -0.1, 0.05, 0.4, -0.3, 0.7);
        let d = eta_dot(&eta, &nu).expect("regular attitude");
        let v = rzyx(0.3, -0.4, 2.5) * Vector3::new(0.2, -0.1, 0.05);
        let w = tzyx(0.3, -0.4).expect("regular attitude") * Vector3::new(0.4, -0.3, 0.7);
        assert_eq!(d.fixed_rows::<3>(0), v);
        assert_eq!(d.fixed_rows::<3>(3), w);
        // The position of the body origin does not enter J(eta).
        let moved = Vector6::new(-7.0, 3.0, 0.0, 0.3, -0.4, 2.5);
        assert_eq!(eta_dot(&moved, &nu), Some(d));
        // Pure surge at zero attitude moves the body north at speed u.
        let d0 = eta_dot(
            &Vector6::zeros(),
            &Vector6::new(1.5, 0.0, 0.0, 0.0, 0.0, 0.0),
        );
        assert_eq!(d0, Some(Vector6::new(1.5, 0.0, 0.0, 0.0, 0.0, 0.0)));
    }
}
