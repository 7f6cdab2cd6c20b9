//! Restoring forces g(eta) of weight and buoyancy (Fossen).
//!
//! A fully submerged body: the weight W = m g acts at the centre of gravity
//! CG, the buoyancy B = rho g V at the centre of buoyancy CB, both vertical in
//! NED (z down). In body axes they are `f_g = J1^T [0 0 W]` and
//! `f_b = -J1^T [0 0 B]`, and the restoring vector on the left-hand side of
//! `M nu_dot + C nu + D nu + g(eta) = tau` is
//! `g(eta) = -[f_g + f_b; r_g x f_g + r_b x f_b]`
//! (Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*,
//! 2nd ed., Wiley 2021, Ch. 4).

use nalgebra::{Vector3, Vector6};

use super::kinematics::EulerTrig;
use crate::model::numerics::real::{Real, lit};

/// Fossen's restoring vector g(eta) of a submerged body about the body
/// origin CO (Fossen 2021, eq. 4.6), to be placed on the left of
/// `M nu_dot + C nu + D nu + g(eta) = tau`. With `c = cos`, `s = sin`:
///
/// ```text
/// g = [  (W - B) s th,
///       -(W - B) c th s phi,
///       -(W - B) c th c phi,
///       -(y_g W - y_b B) c th c phi + (z_g W - z_b B) c th s phi,
///        (z_g W - z_b B) s th       + (x_g W - x_b B) c th c phi,
///       -(x_g W - x_b B) c th s phi - (y_g W - y_b B) s th ]
/// ```
///
/// `w`: weight W = m g \[N\]; `b`: buoyancy B = rho g V \[N\]; `theta`, `phi`:
/// pitch and roll \[rad\] (g does not depend on yaw or position);
/// `r_g = [x_g y_g z_g]`, `r_b = [x_b y_b z_b]`: CG and CB in body axes
/// relative to CO \[m\] (z down). With W = B and the CG a distance BG below
/// the CB (z_g - z_b = BG > 0), g\[3\] = W BG c th s phi and
/// g\[4\] = W BG s th: restoring moments, since they sit on the left-hand side.
pub fn gvect(
    w: f64,
    b: f64,
    theta: f64,
    phi: f64,
    r_g: &Vector3<f64>,
    r_b: &Vector3<f64>,
) -> Vector6<f64> {
    gvect_of(w, b, &EulerTrig::new(phi, theta, 0.0), r_g, r_b)
}

/// [`gvect`] from the precomputed sines and cosines of the Euler angles
/// (yaw unused).
pub fn gvect_of<S: Real>(
    w: S,
    b: S,
    t: &EulerTrig<S>,
    r_g: &Vector3<f64>,
    r_b: &Vector3<f64>,
) -> Vector6<S> {
    let (sth, cth, sphi, cphi) = (t.sth, t.cth, t.sphi, t.cphi);
    let net = w - b;
    // First moments of weight and buoyancy about CO [N m].
    let xm = lit::<S>(r_g[0]) * w - lit::<S>(r_b[0]) * b;
    let ym = lit::<S>(r_g[1]) * w - lit::<S>(r_b[1]) * b;
    let zm = lit::<S>(r_g[2]) * w - lit::<S>(r_b[2]) * b;
    Vector6::new(
        net * sth,
        -net * cth * sphi,
        -net * cth * cphi,
        -ym * cth * cphi + zm * cth * sphi,
        zm * sth + xm * cth * cphi,
        -xm * cth * sphi - ym * sth,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::physics::kinematics::rzyx;
    use crate::model::test_support::Rng;
    use std::f64::consts::PI;

    /// Weight of the seed robot, 4.5 kg [N].
    const W: f64 = 4.5 * 9.81;

    #[test]
    fn zero_at_rest_when_neutral_and_cg_on_cb() {
        // W = B and r_g = r_b: no net force and no moment at any attitude.
        let r = Vector3::new(0.01, -0.02, 0.005);
        for (theta, phi) in [(0.0, 0.0), (0.3, -0.7), (-1.2, 2.5)] {
            let g = gvect(W, W, theta, phi, &r, &r);
            assert!(g.amax() < 1e-15 * W, "g = {g}");
        }
    }

    #[test]
    fn restoring_moments_of_a_bottom_heavy_body() {
        // W = B, CG a distance BG below the CB (z down): Fossen 2021, Ch. 4,
        // the roll and pitch restoring moments are W BG s phi c th and
        // W BG s th, positive on the left-hand side (they oppose phi, theta).
        let bg = 0.01;
        let r_b = Vector3::new(0.0, 0.0, -0.003);
        let r_g = r_b + Vector3::new(0.0, 0.0, bg);
        for (theta, phi) in [(0.1, 0.2), (-0.4, 0.9), (0.7, -1.1)] {
            let g = gvect(W, W, theta, phi, &r_g, &r_b);
            let roll = W * bg * phi.sin() * theta.cos();
            let pitch = W * bg * theta.sin();
            assert!((g[3] - roll).abs() < 1e-15 * W);
            assert!((g[4] - pitch).abs() < 1e-15 * W);
            assert!(g[5].abs() < 1e-15 * W);
            assert!(g.fixed_rows::<3>(0).amax() < 1e-15 * W);
            // Restoring: the moment has the sign of the angle.
            assert_eq!(g[3].signum(), phi.signum());
            assert_eq!(g[4].signum(), theta.signum());
        }
    }

    #[test]
    fn net_heave_force_of_a_heavy_body() {
        // W > B at attitude (phi, theta): the net vertical force W - B seen in
        // body axes. The force on the body, -g[0..3], is
        // (W - B) [-s th, c th s phi, c th c phi]; heave (W-B) c th c phi.
        let b = 0.9 * W;
        let zero = Vector3::zeros();
        let (theta, phi) = (0.25, -0.4);
        let g = gvect(W, b, theta, phi, &zero, &zero);
        assert!((-g[2] - (W - b) * theta.cos() * phi.cos()).abs() < 1e-14);
        // The force is the full W - B, whatever the attitude.
        assert!((g.fixed_rows::<3>(0).norm() - (W - b)).abs() < 1e-14);
    }

    #[test]
    fn matches_the_vector_derivation() {
        // Independent derivation (Fossen 2021, Ch. 4): weight and buoyancy
        // are NED-vertical, f_g = J1^T [0 0 W], f_b = -J1^T [0 0 B], applied
        // at r_g and r_b; g = -[f_g + f_b; r_g x f_g + r_b x f_b]. J1 from
        // kinematics::rzyx (any yaw: g must not depend on it). Round-off of
        // O(W |r|) products.
        let mut rng = Rng(8);
        for _ in 0..200 {
            let (phi, theta, psi) = (PI * rng.next(), 1.5 * rng.next(), PI * rng.next());
            let w = W * (1.0 + 0.2 * rng.next());
            let b = W * (1.0 + 0.2 * rng.next());
            let r_g = Vector3::new(rng.next(), rng.next(), rng.next()) * 0.1;
            let r_b = Vector3::new(rng.next(), rng.next(), rng.next()) * 0.1;
            let rt = rzyx(phi, theta, psi).transpose();
            let f_g = rt * Vector3::new(0.0, 0.0, w);
            let f_b = -(rt * Vector3::new(0.0, 0.0, b));
            let force = -(f_g + f_b);
            let moment = -(r_g.cross(&f_g) + r_b.cross(&f_b));
            let g = gvect(w, b, theta, phi, &r_g, &r_b);
            assert!((g.fixed_rows::<3>(0) - force).amax() < 1e-13);
            assert!((g.fixed_rows::<3>(3) - moment).amax() < 1e-13);
        }
    }
}
