//! Resistive (pressure and cross-flow) drag on the head.
//!
//! Viscous resistance is not part of potential-flow added mass; it is
//! modelled, as in Fossen (*Handbook of Marine Craft Hydrodynamics and Motion
//! Control*, 2nd ed., Wiley 2021, Ch. 6, quadratic damping and cross-flow
//! drag), by
//! - a quadratic pressure drag in surge on the frontal area pi b^2;
//! - strip-theory cross-flow drag in sway, heave, pitch and yaw: each
//!   circular section of the spheroid, of diameter 2 r(x), feels the drag of
//!   a cylinder in the local normal flow;
//! - linear damping on all six DOF (low-speed skin friction, roll).
//!
//! All forces are those the water exerts on the body (opposite to the
//! motion), i.e. they belong on the right-hand side, in tau, of
//! `M nu_dot + C nu + g(eta) = tau`. Body axes are Fossen's: x forward,
//! y starboard, z down; `nu_r = [u v w p q r]` relative to the water.

use nalgebra::Vector6;

use crate::model::numerics::real::{Real, lit};

/// Parameters of the head's resistive drag.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadDrag {
    /// Water density rho [kg/m3] (fresh water: 1000).
    pub rho: f64,
    /// Surge pressure-drag coefficient Cd \[1\] on the frontal area pi b^2
    /// (seed paper, from CFD: 0.3 to 0.4).
    pub cd: f64,
    /// Cross-flow drag coefficient of the head's circular sections \[1\], on
    /// the section diameter (a circular cylinder in subcritical cross-flow:
    /// about 1.0 to 1.2, Hoerner, *Fluid-Dynamic Drag*, 1965).
    pub cd_cross: f64,
    /// Spheroid semi-axis a along the body x axis \[m\] (half the head length).
    pub a: f64,
    /// Spheroid semi-axis b across the body (y and z) \[m\] (half the head
    /// diameter).
    pub b: f64,
    /// Linear damping coefficients [X_u, Y_v, Z_w, K_p, M_q, N_r]
    /// [N s/m for the first three, N m s for the last three], each >= 0
    /// (positive = damping); the force is -linear\[i\] nu_r\[i\]. Roll has only
    /// this damping.
    pub linear: [f64; 6],
}

/// Generalized resistive force tau_D on the head [N, N m] (acting on the
/// body: opposite to the motion) for the velocity relative to the water
/// `nu_r = [u v w p q r]` [m/s, rad/s], about the spheroid's centre.
///
/// Surge (quadratic pressure drag, Fossen 2021, Ch. 6):
///
/// ```text
/// X = -(1/2) rho Cd (pi b^2) |u| u - X_u u
/// ```
///
/// Sway, heave, pitch and yaw: cross-flow drag by strip theory (Fossen 2021,
/// Ch. 6, cross-flow drag). A section at x in [-a, a] has diameter
/// `2 r(x) = 2 b sqrt(1 - x^2/a^2)`; the normal velocity of the body axis
/// there is `v + x r` (sideways) and `w - x q` (downward), from
/// `nu1 + nu2 x [x 0 0]`. Each strip feels [`cross_flow_per_length`]:
///
/// ```text
/// Y = int -(1/2) rho Cd_c 2 r(x) |v + x r| (v + x r) dx,    N = int x dY
/// Z = int -(1/2) rho Cd_c 2 r(x) |w - x q| (w - x q) dx,    M = -int x dZ
/// ```
///
/// (moments of a force at [x 0 0]: N = x F_y, M = -x F_z). Then
/// `K = -K_p p` and the linear terms `-linear[i] nu_r[i]` are added on all
/// six. Special cases: pure sway gives Y = -(1/2) rho Cd_c (pi a b) |v| v
/// (the planform area of the spheroid is pi a b); pure yaw gives Y = 0 and
/// N = -(4/15) rho Cd_c a^4 b |r| r; pitch likewise M = -(4/15) rho Cd_c a^4 b
/// |q| q. The power nu_r^T tau_D is never positive (drag is dissipative).
///
/// The integrals are evaluated exactly, not by quadrature: with x = a t,
/// the integrand is sqrt(1 - t^2) times a polynomial of degree <= 3 in t on
/// each side of the point where the normal velocity changes sign, and
/// `int t^k sqrt(1 - t^2) dt` has closed forms. (A fixed Gauss-Legendre rule
/// converges slowly here: the sqrt endpoint behaviour and the |.| kink give
/// 8 points 0.09 % error in pure sway and 0.4 % in pure yaw.) No allocation.
pub fn head_drag<S: Real>(p: &HeadDrag, nu_r: &Vector6<S>) -> Vector6<S> {
    let [u, v, w, pr, q, r] = [nu_r[0], nu_r[1], nu_r[2], nu_r[3], nu_r[4], nu_r[5]];
    let half_rho_cdc = 0.5 * p.rho * p.cd_cross;

    let surge = lit::<S>(-0.5 * p.rho * p.cd * (std::f64::consts::PI * p.b * p.b)) * u.abs() * u;

    // Sway and yaw: normal velocity v + x r = alpha + beta t, x = a t.
    let (fy, gy) = signed_square_moments(v, r * lit(p.a));
    let sway = lit::<S>(-half_rho_cdc * 2.0 * p.a * p.b) * fy;
    let yaw = lit::<S>(-half_rho_cdc * 2.0 * p.a * p.a * p.b) * gy;

    // Heave and pitch: normal velocity w - x q = alpha + beta t.
    let (fz, gz) = signed_square_moments(w, q * lit(-p.a));
    let heave = lit::<S>(-half_rho_cdc * 2.0 * p.a * p.b) * fz;
    let pitch = lit::<S>(half_rho_cdc * 2.0 * p.a * p.a * p.b) * gz;

    let quadratic = Vector6::new(surge, sway, heave, S::zero(), pitch, yaw);
    let linear = Vector6::new(
        lit::<S>(p.linear[0]) * u,
        lit::<S>(p.linear[1]) * v,
        lit::<S>(p.linear[2]) * w,
        lit::<S>(p.linear[3]) * pr,
        lit::<S>(p.linear[4]) * q,
        lit::<S>(p.linear[5]) * r,
    );
    quadratic - linear
}

/// Cross-flow drag per unit length on a strip of depth `depth` moving with
/// normal velocity w: f = -(1/2) rho Cd_c depth |w| w [N/m].
pub fn cross_flow_per_length<S: Real>(rho: f64, cd_c: f64, depth: f64, w: S) -> S {
    cross_flow(cross_flow_coefficient(rho, cd_c, depth), w)
}

/// The coefficient -(1/2) rho Cd_c depth [kg/m^2] of
/// [`cross_flow_per_length`], a constant of a strip of the tail
/// ([`DragStrip`](super::tail::DragStrip)).
pub fn cross_flow_coefficient(rho: f64, cd_c: f64, depth: f64) -> f64 {
    -0.5 * rho * cd_c * depth
}

/// [`cross_flow_per_length`] from its [`cross_flow_coefficient`]:
/// f = coefficient |w| w [N/m].
#[inline]
pub fn cross_flow<S: Real>(coefficient: f64, w: S) -> S {
    lit::<S>(coefficient) * w.abs() * w
}

/// The moments `I_k = int_{t1}^{t2} t^k sqrt(1 - t^2) dt`, k = 0..3, for
/// -1 <= t1 <= t2 <= 1, as differences of [`sqrt_weight_antiderivatives`]
/// (what [`signed_square_moments`] does inline; kept for the tests).
#[cfg(test)]
fn sqrt_weight_moments(t1: f64, t2: f64) -> [f64; 4] {
    let (f1, f2) = (
        sqrt_weight_antiderivatives(t1),
        sqrt_weight_antiderivatives(t2),
    );
    [f2[0] - f1[0], f2[1] - f1[1], f2[2] - f1[2], f2[3] - f1[3]]
}

/// Antiderivatives of t^k sqrt(1 - t^2), k = 0..3, at `t` in \[-1, 1\]
/// (s = sqrt(1 - t^2)):
///
/// ```text
/// F0 = (t s + asin t) / 2          F1 = -s^3 / 3
/// F2 = (asin t - t s (1 - 2 t^2)) / 8    F3 = -s^3 / 3 + s^5 / 5
/// ```
///
/// At t = +-1 (s = 0, asin t = +-pi/2) the closed values
/// \[+-pi/4, 0, +-pi/16, 0\] are returned without calling asin and sqrt.
fn sqrt_weight_antiderivatives<S: Real>(t: S) -> [S; 4] {
    if t.re() == 1.0 {
        return [
            lit(0.5 * std::f64::consts::FRAC_PI_2),
            S::zero(),
            lit(std::f64::consts::FRAC_PI_2 / 8.0),
            S::zero(),
        ];
    }
    if t.re() == -1.0 {
        return [
            lit(-0.5 * std::f64::consts::FRAC_PI_2),
            S::zero(),
            lit(-std::f64::consts::FRAC_PI_2 / 8.0),
            S::zero(),
        ];
    }
    let s = (lit::<S>(1.0) - t * t).max(S::zero()).sqrt();
    let s3 = s * s * s;
    let asin = t.asin();
    [
        lit::<S>(0.5) * (t * s + asin),
        -s3 / lit(3.0),
        (asin - t * s * (lit::<S>(1.0) - lit::<S>(2.0) * t * t)) / lit(8.0),
        -s3 / lit(3.0) + s3 * s * s / lit(5.0),
    ]
}

/// `(F, G)` with `F = int_{-1}^{1} sqrt(1 - t^2) |alpha + beta t| (alpha + beta t) dt`
/// and `G` the same integral weighted by t: the strip-theory integrals of
/// [`head_drag`] in the coordinate t = x / a.
///
/// The integrand changes sign at t* = -alpha / beta; on each side of t*
/// (clipped to [-1, 1]) it is `sign * (alpha^2 + 2 alpha beta t + beta^2 t^2)`
/// times the weight, integrated exactly with [`sqrt_weight_antiderivatives`].
fn signed_square_moments<S: Real>(alpha: S, beta: S) -> (S, S) {
    let (minus_one, one) = (lit::<S>(-1.0), lit::<S>(1.0));
    let split = if beta.re() != 0.0 {
        (-alpha / beta).clamp(minus_one, one)
    } else {
        minus_one
    };
    let mut f = S::zero();
    let mut g = S::zero();
    // The antiderivatives at -1, t* and 1, each evaluated once.
    let f_lo = sqrt_weight_antiderivatives(minus_one);
    let f_split = sqrt_weight_antiderivatives(split);
    let f_hi = sqrt_weight_antiderivatives(one);
    for (t1, t2, a1, a2) in [
        (minus_one, split, &f_lo, &f_split),
        (split, one, &f_split, &f_hi),
    ] {
        if t2.re() <= t1.re() {
            continue;
        }
        let sign = (alpha + beta * lit(0.5) * (t1 + t2)).signum();
        let [i0, i1, i2, i3] = [a2[0] - a1[0], a2[1] - a1[1], a2[2] - a1[2], a2[3] - a1[3]];
        let (c0, c1, c2) = (alpha * alpha, lit::<S>(2.0) * alpha * beta, beta * beta);
        f += sign * (c0 * i0 + c1 * i1 + c2 * i2);
        g += sign * (c0 * i1 + c1 * i2 + c2 * i3);
    }
    (f, g)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::test_support::Rng;
    use std::f64::consts::PI;

    /// A head of the seed robot's size, quadratic drag only.
    fn quadratic_only() -> HeadDrag {
        HeadDrag {
            rho: 1000.0,
            cd: 0.35,
            cd_cross: 1.1,
            a: 0.2,
            b: 0.06,
            linear: [0.0; 6],
        }
    }

    fn rel_close(x: f64, y: f64, tol: f64) -> bool {
        (x - y).abs() <= tol * y.abs().max(f64::MIN_POSITIVE)
    }

    #[test]
    fn cross_flow_per_length_opposes_the_flow_quadratically() {
        // f = -(1/2) rho Cd_c D |w| w: 0.5 * 1000 * 1.2 * 0.1 * 0.25 = 15 N/m.
        assert!((cross_flow_per_length(1000.0, 1.2, 0.1, 0.5) + 15.0).abs() < 1e-12);
        assert!((cross_flow_per_length(1000.0, 1.2, 0.1, -0.5) - 15.0).abs() < 1e-12);
        // Doubling the speed quadruples the force.
        let f1 = cross_flow_per_length(1000.0, 1.2, 0.1, 0.3);
        let f2 = cross_flow_per_length(1000.0, 1.2, 0.1, 0.6);
        assert!((f2 - 4.0 * f1).abs() < 1e-12);
    }

    #[test]
    fn pure_surge_is_the_closed_form() {
        // X = -(1/2) rho Cd pi b^2 |u| u - X_u u, nothing else.
        let mut p = quadratic_only();
        p.linear[0] = 0.8;
        for u in [0.173, -0.4] {
            let tau = head_drag(&p, &Vector6::new(u, 0.0, 0.0, 0.0, 0.0, 0.0));
            let x = -0.5 * 1000.0 * 0.35 * PI * 0.06 * 0.06 * u * u.abs() - 0.8 * u;
            assert!(rel_close(tau[0], x, 1e-14));
            assert_eq!(tau.fixed_rows::<5>(1), Vector6::zeros().fixed_rows::<5>(1));
        }
    }

    #[test]
    fn pure_sway_is_the_closed_form() {
        // int_{-a}^{a} 2 b sqrt(1 - x^2/a^2) dx = pi a b (planform area), so
        // Y = -(1/2) rho Cd_c pi a b |v| v and, by fore-aft symmetry, N = 0.
        let p = quadratic_only();
        for v in [0.05, -0.3] {
            let tau = head_drag(&p, &Vector6::new(0.0, v, 0.0, 0.0, 0.0, 0.0));
            let y = -0.5 * 1000.0 * 1.1 * PI * 0.2 * 0.06 * v.abs() * v;
            assert!(rel_close(tau[1], y, 1e-14));
            assert!(tau[5].abs() < 1e-15 * y.abs() * 0.2);
        }
    }

    #[test]
    fn pure_yaw_is_the_closed_form() {
        // N = -(1/2) rho Cd_c |r| r int 2 r(x) |x|^3 dx, and
        // int_{-a}^{a} 2 b sqrt(1 - x^2/a^2) |x|^3 dx = 4 b a^4 int_0^1 t^3
        // sqrt(1 - t^2) dt = 4 b a^4 (2/15) = (8/15) a^4 b (u = 1 - t^2), so
        // N = -(4/15) rho Cd_c a^4 b |r| r; Y = 0 (fore and aft cancel).
        let p = quadratic_only();
        for r in [0.7, -1.9] {
            let tau = head_drag(&p, &Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, r));
            let n = -4.0 / 15.0 * 1000.0 * 1.1 * 0.2f64.powi(4) * 0.06 * r.abs() * r;
            assert!(rel_close(tau[5], n, 1e-13));
            assert!(tau[1].abs() < 1e-14 * n.abs() / 0.2);
        }
    }

    #[test]
    fn pitch_opposes_the_pitch_rate() {
        // Nose up (q > 0) moves the nose (x > 0) upward, w - x q < 0: the water
        // pushes it down and M = -x dZ < 0 opposes q, with the same
        // magnitude as yaw: M = -(4/15) rho Cd_c a^4 b |q| q.
        let p = quadratic_only();
        let q = 0.9;
        let tau = head_drag(&p, &Vector6::new(0.0, 0.0, 0.0, 0.0, q, 0.0));
        let m = -4.0 / 15.0 * 1000.0 * 1.1 * 0.2f64.powi(4) * 0.06 * q * q;
        assert!(rel_close(tau[4], m, 1e-13));
        assert!(tau[2].abs() < 1e-14 * m.abs() / 0.2);
    }

    #[test]
    fn vertical_plane_mirrors_horizontal_plane() {
        // Axisymmetry: a quarter turn about x maps (v, r) to (w, -q) and
        // (Y, N) to (Z, -M).
        let p = quadratic_only();
        let mut rng = Rng(17);
        for _ in 0..50 {
            let (v, r) = (rng.next(), 3.0 * rng.next());
            let h = head_drag(&p, &Vector6::new(0.0, v, 0.0, 0.0, 0.0, r));
            let z = head_drag(&p, &Vector6::new(0.0, 0.0, v, 0.0, -r, 0.0));
            assert!((z[2] - h[1]).abs() < 1e-14 * h.amax());
            assert!((z[4] + h[5]).abs() < 1e-14 * h.amax());
        }
    }

    #[test]
    fn combined_motion_matches_strip_quadrature() {
        // Sum the strips of cross_flow_per_length directly. With
        // x = -a cos(phi), dx = a sin(phi) dphi and 2 r(x) = 2 b sin(phi): the
        // integrand is smooth in phi but for the kink where the normal
        // velocity changes sign. The composite midpoint rule with n cells
        // has error O((pi/n)^2) ~ 1e-7 for n = 20000; tolerance 1e-6
        // relative to the force scale.
        let p = quadratic_only();
        let n = 20_000;
        let h = PI / f64::from(n);
        let mut rng = Rng(3);
        for _ in 0..10 {
            let nu = Vector6::new(
                0.0,
                0.3 * rng.next(),
                0.3 * rng.next(),
                0.0,
                2.0 * rng.next(),
                2.0 * rng.next(),
            );
            let (mut y, mut z, mut m, mut nn) = (0.0, 0.0, 0.0, 0.0);
            for i in 0..n {
                let phi = (f64::from(i) + 0.5) * h;
                let x = -p.a * phi.cos();
                let depth = 2.0 * p.b * phi.sin();
                let dx = p.a * phi.sin() * h;
                let dy = cross_flow_per_length(p.rho, p.cd_cross, depth, nu[1] + x * nu[5]) * dx;
                let dz = cross_flow_per_length(p.rho, p.cd_cross, depth, nu[2] - x * nu[4]) * dx;
                y += dy;
                nn += x * dy;
                z += dz;
                m -= x * dz;
            }
            let tau = head_drag(&p, &nu);
            let scale_f = y.abs().max(z.abs());
            let scale_m = m.abs().max(nn.abs());
            assert!((tau[1] - y).abs() < 1e-6 * scale_f, "Y {} vs {y}", tau[1]);
            assert!((tau[2] - z).abs() < 1e-6 * scale_f, "Z {} vs {z}", tau[2]);
            assert!((tau[4] - m).abs() < 1e-6 * scale_m, "M {} vs {m}", tau[4]);
            assert!((tau[5] - nn).abs() < 1e-6 * scale_m, "N {} vs {nn}", tau[5]);
        }
    }

    #[test]
    fn drag_is_dissipative() {
        // Power nu^T tau_D = -(1/2) rho int (Cd_c 2 r |V_n|^3) dx - ... <= 0:
        // every term is minus a non-negative quantity, for any nu.
        let mut p = quadratic_only();
        p.linear = [0.5, 0.7, 0.7, 0.01, 0.02, 0.02];
        let mut rng = Rng(1234);
        for _ in 0..1000 {
            let nu = Vector6::new(
                rng.next(),
                rng.next(),
                rng.next(),
                3.0 * rng.next(),
                3.0 * rng.next(),
                3.0 * rng.next(),
            );
            let power = nu.dot(&head_drag(&p, &nu));
            assert!(power < 0.0, "nu {nu} gives power {power}");
        }
        // Zero velocity, zero drag.
        assert_eq!(head_drag(&p, &Vector6::<f64>::zeros()), Vector6::zeros());
    }

    #[test]
    fn linear_terms_on_all_six() {
        // With no quadratic drag, tau = -diag(linear) nu exactly.
        let mut p = quadratic_only();
        p.cd = 0.0;
        p.cd_cross = 0.0;
        p.linear = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let nu = Vector6::new(0.1, -0.2, 0.3, -0.4, 0.5, -0.6);
        let tau = head_drag(&p, &nu);
        for i in 0..6 {
            assert!((tau[i] + p.linear[i] * nu[i]).abs() < 1e-15);
        }
    }

    #[test]
    fn antiderivatives_at_the_ends_are_the_closed_values() {
        // At t = +-1, s = 0 and asin t = +-pi/2 exactly in floating point
        // (asin is correctly rounded there), so the shortcut must give the
        // general formula's values bit for bit.
        for t in [-1.0f64, 1.0] {
            let s = (1.0 - t * t).max(0.0).sqrt();
            let asin = t.asin();
            let general = [
                0.5 * (t * s + asin),
                -(s * s * s) / 3.0,
                (asin - t * s * (1.0 - 2.0 * t * t)) / 8.0,
                -(s * s * s) / 3.0 + s * s * s * s * s / 5.0,
            ];
            let got = sqrt_weight_antiderivatives(t);
            for (a, b) in got.iter().zip(general) {
                assert_eq!(*a, b, "t = {t}");
            }
        }
    }

    #[test]
    fn weight_moments_closed_forms() {
        // Full interval: I0 = pi/2, I1 = 0, I2 = pi/8, I3 = 0 (Beta functions);
        // half interval [0, 1]: I1 = 1/3, I3 = 2/15.
        let full = sqrt_weight_moments(-1.0, 1.0);
        let expect = [PI / 2.0, 0.0, PI / 8.0, 0.0];
        for (x, e) in full.iter().zip(expect) {
            assert!((x - e).abs() < 1e-15);
        }
        let half = sqrt_weight_moments(0.0, 1.0);
        assert!((half[1] - 1.0 / 3.0).abs() < 1e-15);
        assert!((half[3] - 2.0 / 15.0).abs() < 1e-15);
    }
}
