//! The body wave and the joint references fitted to it.
//!
//! # The wave
//!
//! The commanded lateral displacement of the tail (seed paper, eq. 14, with
//! the corrections of docs/MODEL.md) is
//!
//! ```text
//! h(xi, phi) = A (c1 xi + c2 xi^2) sin(k xi - phi)
//! ```
//!
//! with xi \[m\] measured from the tail root along the body axis toward the
//! tail, k = 2 pi / lambda the wave number and phi the wave phase (the model
//! integrates dphi/dt = 2 pi f). With xi increasing tailward, sin(k xi - phi)
//! travels toward the tail as phi grows (the paper's sin(k x + w t) travels
//! toward the head and wastes power).
//!
//! # The fitting rule (a contract relied on by the docs and the tail model)
//!
//! The tail is a chain of straight links of lengths L_0, L_1, ... joined by
//! revolute joints. Joint 0 sits at the tail root, (xi_0, h_0) = (0, 0),
//! which is on the wave for every phi since h(0, phi) = 0. Joint j+1 is the
//! point (xi_{j+1}, h(xi_{j+1}, phi)) of the wave at distance L_j from joint j,
//! with xi_{j+1} > xi_j:
//!
//! ```text
//! G_j(xi) = (xi - xi_j)^2 + (h(xi, phi) - h_j)^2 - L_j^2 = 0,   xi in (xi_j, xi_j + L_j]
//! ```
//!
//! The interval brackets a root: G_j(xi_j) = -L_j^2 < 0 and
//! G_j(xi_j + L_j) = (h - h_j)^2 >= 0 (the chord is at least the axial
//! distance). It is solved by Newton's method started at xi_j + L_j and kept
//! inside the shrinking bracket by bisection. The root is unique when the
//! chord length grows monotonically with xi, dG/dxi = 2 (dxi + dh h_xi) > 0,
//! which holds whenever the wave slope |h_xi| < 1 on the link (with dh =
//! h_xi(zeta) dxi for some zeta by the mean-value theorem,
//! dxi + dh h_xi = dxi (1 + h_xi(zeta) h_xi(xi)) > 0). The paper's wave
//! (c1 = 0.002, c2 = 0.835 1/m, lambda = 0.74 m, A = 1, 0.30 m tail) has
//! |h_xi| <= 0.82. For steeper waves a root in the bracket is still returned
//! (the one Newton reaches from the upper end, normally the one nearest to
//! it).
//!
//! The absolute link angle, counter-clockwise in the (xi, h) plane, is
//! beta_j = atan2(h_{j+1} - h_j, xi_{j+1} - xi_j), in (-pi/2, pi/2) since
//! xi_{j+1} > xi_j; beta_{-1} = 0 is the head axis. The joint reference is the
//! relative angle theta_j = beta_j - beta_{j-1}.
//!
//! # Phase derivatives (implicit differentiation)
//!
//! Write D = (dxi, dh) = (xi_{j+1} - xi_j, h_{j+1} - h_j) for the chord and a
//! prime for d/dphi. Every joint depends on phi through its own root and the
//! previous joint: xi_j' and h_j' are carried from joint to joint (zero for
//! joint 0). With h_{j+1} = h(xi_{j+1}, phi),
//!
//! ```text
//! h_{j+1}'  = h_xi xi_{j+1}' + h_phi
//! h_{j+1}'' = h_xi xi_{j+1}'' + h_xixi xi_{j+1}'^2 + 2 h_xiphi xi_{j+1}' + h_phiphi
//! ```
//!
//! Differentiating |D|^2 = L_j^2 once and twice gives D . D' = 0 and
//! D . D'' + |D'|^2 = 0, linear in xi_{j+1}' and xi_{j+1}'':
//!
//! ```text
//! xi_{j+1}'  = [dxi xi_j' + dh (h_j' - h_phi)] / (dxi + dh h_xi)
//! xi_{j+1}'' = [dxi xi_j'' - dh (h_xixi xi_{j+1}'^2 + 2 h_xiphi xi_{j+1}' + h_phiphi - h_j'')
//!               - |D'|^2] / (dxi + dh h_xi)
//! ```
//!
//! The denominator is dG_j/dxi / 2, nonzero at a simple root (see above).
//! Then, from beta = atan2(dh, dxi),
//!
//! ```text
//! beta'  = (dxi dh' - dh dxi') / |D|^2
//! beta'' = (dxi dh'' - dh dxi'') / |D|^2 - 2 (dxi dh' - dh dxi') (D . D') / |D|^4
//! ```
//!
//! (the last term vanishes on the exact root; it is kept for consistency).
//! The partial derivatives of h are, with E = A (c1 xi + c2 xi^2),
//! E' = A (c1 + 2 c2 xi), E'' = 2 A c2 and s = k xi - phi:
//! h_xi = E' sin s + k E cos s, h_phi = -E cos s,
//! h_xixi = E'' sin s + 2 k E' cos s - k^2 E sin s,
//! h_xiphi = -E' cos s + k E sin s, h_phiphi = -E sin s.
//!
//! Time derivatives follow by the chain rule: with phi' = dphi/dt = 2 pi f,
//! dtheta/dt = theta' phi' and d2theta/dt2 = theta'' phi'^2 + theta' d2phi/dt2.
//!
//! Nothing here allocates: the chain is walked joint by joint, carrying the
//! previous joint's (xi, h) and their phase derivatives.

use crate::model::numerics::real::{Real, lit};

/// The commanded body wave h(xi, t) = A (c1 xi + c2 xi^2) sin(k xi - phi),
/// with the amplitude and the wave number (from the inputs) of scalar `S`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyWave<S = f64> {
    /// Linear envelope coefficient c1 \[1\].
    pub c1: f64,
    /// Quadratic envelope coefficient c2 \[1/m\].
    pub c2: f64,
    /// Amplitude scale A \[1\].
    pub amplitude: S,
    /// Wave number k = 2 pi / wavelength \[1/m\].
    pub wavenumber: S,
}

/// h and its partial derivatives at one (xi, phi).
#[derive(Debug, Clone, Copy)]
struct Partials<S> {
    h: S,
    h_xi: S,
    h_phi: S,
    h_xixi: S,
    h_xiphi: S,
    h_phiphi: S,
}

impl<S: Real> BodyWave<S> {
    /// Envelope E(xi) = A (c1 xi + c2 xi^2) \[m\].
    pub fn envelope(&self, xi: S) -> S {
        self.amplitude * (lit::<S>(self.c1) * xi + lit::<S>(self.c2) * xi * xi)
    }

    /// E'(xi) = A (c1 + 2 c2 xi) \[1\].
    fn envelope_slope(&self, xi: S) -> S {
        self.amplitude * (lit::<S>(self.c1) + lit::<S>(2.0 * self.c2) * xi)
    }

    /// Lateral displacement h(xi, phi) = E(xi) sin(k xi - phi) \[m\] at axial
    /// position `xi` \[m\] from the tail root and phase `phi` \[rad\].
    pub fn lateral(&self, xi: S, phi: S) -> S {
        self.envelope(xi) * (self.wavenumber * xi - phi).sin()
    }

    /// Slope dh/dxi = E'(xi) sin(k xi - phi) + k E(xi) cos(k xi - phi) \[1\].
    pub fn slope(&self, xi: S, phi: S) -> S {
        let (s, c) = (self.wavenumber * xi - phi).sin_cos();
        let e = self.envelope(xi);
        let de = self.envelope_slope(xi);
        de * s + self.wavenumber * e * c
    }

    /// h and the partial derivatives listed in the module doc, at `xi` with
    /// `(s, c)` = (sin, cos)(k xi - phi).
    fn partials(&self, xi: S, (s, c): (S, S)) -> Partials<S> {
        let k = self.wavenumber;
        let two = lit::<S>(2.0);
        let e = self.envelope(xi);
        let de = self.envelope_slope(xi);
        let dde = two * self.amplitude * lit(self.c2);
        Partials {
            h: e * s,
            h_xi: de * s + k * e * c,
            h_phi: -e * c,
            h_xixi: dde * s + two * k * de * c - k * k * e * s,
            h_xiphi: -de * c + k * e * s,
            h_phiphi: -e * s,
        }
    }

    /// The root xi of G(xi) = (xi - xi0)^2 + (h(xi) - h0)^2 - len^2 in
    /// (xi0, xi0 + len]: safeguarded Newton from the upper end (module doc),
    /// with (sin, cos)(k xi - phi) at the root.
    ///
    /// Stopping rule: after an accepted Newton step delta the error of the
    /// new iterate is about C delta^2 with C = |G''| / (2 |G'|) (quadratic
    /// convergence; e.g. Dahlquist and Bjorck, *Numerical Methods*, sec.
    /// 6.3), G'' = 2 (1 + h_xi^2 + (h - h0) h_xixi); the iteration stops once
    /// that is below a quarter of an ulp of xi. It also stops on G = 0, on a
    /// Newton step or bracket below rounding (a Newton step that rounds
    /// onto the bracket's end is not a reason to bisect: G is then rounding
    /// noise), or after `MAX_ITER` iterations. The
    /// sine and cosine of the last evaluation are carried to the final
    /// iterate by their Taylor series to second order (the neglected term
    /// is (k delta)^3 / 6; the rule above stops with k delta below about
    /// 1e-8 for the paper's wave, so it is below 1e-24), saving one sin_cos
    /// per joint.
    ///
    /// With dual numbers the iteration's tests read the values, so the
    /// values are those of `f64`; the last step is a Newton step, whose
    /// derivative part is the implicit derivative -G_p / G_xi of the root
    /// (to the size of G there, rounding), and the sine and cosine at the
    /// root take their derivative from sin_cos at the root (the Taylor
    /// series' derivative is only first-order accurate in k delta) and
    /// their value from the series, as in `f64`.
    fn next_joint_xi(&self, phi: S, xi0: S, h0: S, len: f64) -> (S, (S, S)) {
        // Newton converges quadratically; bisection alone needs at most ~60
        // halvings of a double interval, so 100 iterations always suffice.
        const MAX_ITER: usize = 100;
        let k = self.wavenumber;
        let two = lit::<S>(2.0);
        let (mut lo, mut hi) = (xi0, xi0 + lit(len));
        let mut xi = hi;
        for _ in 0..MAX_ITER {
            let (s, c) = (k * xi - phi).sin_cos();
            let e = self.envelope(xi);
            let de = self.envelope_slope(xi);
            let dxi = xi - xi0;
            let dh = e * s - h0;
            let g = dxi * dxi + dh * dh - lit(len * len);
            if g.re() == 0.0 {
                return (xi, (s, c));
            }
            if g.re() < 0.0 {
                lo = xi;
            } else {
                hi = xi;
            }
            let h_xi = de * s + k * e * c;
            let dg = two * (dxi + dh * h_xi);
            let newton = xi - g / dg;
            let scale = (xi.abs() + lit(len)).re();
            // A Newton step below rounding is convergence, even where it
            // lands on the bracket's end (G is then rounding noise).
            let mut converged = (newton - xi).abs().re() <= 2.0 * f64::EPSILON * scale;
            let accepted = converged || (newton.re() > lo.re() && newton.re() < hi.re());
            // Newton left the bracket (or dg was 0 or NaN): bisect.
            let next = if accepted {
                newton
            } else {
                lit::<S>(0.5) * (lo + hi)
            };
            let step = next - xi;
            converged = converged || (hi - lo).re() <= 2.0 * f64::EPSILON * scale;
            if accepted && !converged {
                let h_xixi =
                    two * self.amplitude * lit(self.c2) * s + two * k * de * c - k * k * e * s;
                let curvature = (lit::<S>(1.0) + h_xi * h_xi + dh * h_xixi).abs() / dg.abs();
                converged = (curvature * step * step).re() <= 0.25 * f64::EPSILON * next.abs().re();
            }
            // (sin, cos)(k (xi + step) - phi) to second order in k step.
            let ks = k * step;
            let half_ks2 = lit::<S>(0.5) * ks * ks;
            xi = next;
            if converged {
                let series = (s + c * ks - s * half_ks2, c - s * ks - c * half_ks2);
                if !S::DUAL {
                    return (xi, series);
                }
                let (s_root, c_root) = (k * xi - phi).sin_cos();
                return (
                    xi,
                    (s_root.with_re(series.0.re()), c_root.with_re(series.1.re())),
                );
            }
        }
        (xi, (k * xi - phi).sin_cos())
    }

    /// Walks the chain joint by joint (see the module doc) and calls
    /// `visit(j, link)` for each link j with the fitted joint j+1 and the
    /// angles; stops early at the first non-positive or non-finite length,
    /// returning its index.
    fn walk(
        &self,
        lengths: &[f64],
        phi: S,
        mut visit: impl FnMut(usize, &Link<S>),
    ) -> Option<usize> {
        let zero = S::zero();
        let two = lit::<S>(2.0);
        // Joint j: position and its first and second phase derivatives.
        let (mut xi, mut h) = (zero, zero);
        let (mut xi_p, mut h_p, mut xi_pp, mut h_pp) = (zero, zero, zero, zero);
        // Absolute angle of the previous link (the head axis for link 0).
        let (mut beta, mut beta_p, mut beta_pp) = (zero, zero, zero);
        for (j, &len) in lengths.iter().enumerate() {
            if !(len > 0.0 && len.is_finite()) {
                return Some(j);
            }
            let (xn, sc) = self.next_joint_xi(phi, xi, h, len);
            let q = self.partials(xn, sc);
            let dxi = xn - xi;
            let dh = q.h - h;
            let den = dxi + dh * q.h_xi;
            // First derivatives (D . D' = 0).
            let xn_p = (dxi * xi_p + dh * (h_p - q.h_phi)) / den;
            let hn_p = q.h_xi * xn_p + q.h_phi;
            let (dxi_p, dh_p) = (xn_p - xi_p, hn_p - h_p);
            // Second derivatives (D . D'' + |D'|^2 = 0).
            let curv = q.h_xixi * xn_p * xn_p + two * q.h_xiphi * xn_p + q.h_phiphi;
            let xn_pp = (dxi * xi_pp - dh * (curv - h_pp) - (dxi_p * dxi_p + dh_p * dh_p)) / den;
            let hn_pp = q.h_xi * xn_pp + curv;
            let (dxi_pp, dh_pp) = (xn_pp - xi_pp, hn_pp - h_pp);
            // Link angle and its derivatives.
            let r2 = dxi * dxi + dh * dh;
            let cross = dxi * dh_p - dh * dxi_p;
            let dot = dxi * dxi_p + dh * dh_p;
            let b = dh.atan2(dxi);
            let b_p = cross / r2;
            let b_pp = (dxi * dh_pp - dh * dxi_pp) / r2 - two * cross * dot / (r2 * r2);
            visit(
                j,
                &Link {
                    end: (xn, q.h),
                    reference: JointReference {
                        angle: b - beta,
                        d_angle: b_p - beta_p,
                        dd_angle: b_pp - beta_pp,
                    },
                },
            );
            (xi, h, xi_p, h_p, xi_pp, h_pp) = (xn, q.h, xn_p, hn_p, xn_pp, hn_pp);
            (beta, beta_p, beta_pp) = (b, b_p, b_pp);
        }
        None
    }
}

/// One fitted link: its end point (joint j+1) and its joint reference.
struct Link<S> {
    end: (S, S),
    reference: JointReference<S>,
}

/// Relative joint angles (radians, counter-clockwise in the (xi, h) plane)
/// and their first and second derivatives with respect to the phase phi.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointReference<S = f64> {
    /// Relative joint angle theta_j = beta_j - beta_{j-1} \[rad\].
    pub angle: S,
    /// d theta_j / d phi \[rad/rad\].
    pub d_angle: S,
    /// d^2 theta_j / d phi^2 \[rad/rad^2\].
    pub dd_angle: S,
}

impl<S: Real> Default for JointReference<S> {
    /// Zeros.
    fn default() -> Self {
        JointReference {
            angle: S::zero(),
            d_angle: S::zero(),
            dd_angle: S::zero(),
        }
    }
}

/// A reference of NaNs (a broken chain).
fn nan_reference<S: Real>() -> JointReference<S> {
    let nan = lit::<S>(f64::NAN);
    JointReference {
        angle: nan,
        d_angle: nan,
        dd_angle: nan,
    }
}

/// Sign of the first joint's reference offset, so that a positive
/// `tail_offset` turns the fish toward positive yaw (see `steering` test):
/// the tail deflected to starboard (toward +y, a negative joint angle about
/// +z) acts like a rudder and thrust vector that yaw the nose to starboard.
pub const STEERING_SIGN: f64 = -1.0;

/// The joints' references about the head's +z axis from the fitted
/// references `fits` (relative angles in the (xi, h) plane and their
/// derivatives with respect to the phase), at the wave's angular frequency
/// `omega`, with the steering offset `tail_offset` on the first joint:
/// theta_ref_i = -angle_i (+ [`STEERING_SIGN`] tail_offset for i = 0),
/// dtheta_ref_i = -d_angle_i omega and ddtheta_ref_i = -dd_angle_i omega^2
/// (d/dt = omega d/dphi at a constant frequency). The fit works in the
/// (xi, h) plane, where xi runs tailward (-x) and h to starboard (+y):
/// counter-clockwise there is a rotation about -z, so a joint angle about
/// +z is minus the fitted angle. Writes one entry per fit into each slice.
pub fn joint_references<S: Real>(
    fits: &[JointReference<S>],
    omega: S,
    tail_offset: S,
    theta_ref: &mut [S],
    dtheta_ref: &mut [S],
    ddtheta_ref: &mut [S],
) {
    for (i, r) in fits.iter().enumerate() {
        let offset = if i == 0 {
            tail_offset * lit::<S>(STEERING_SIGN)
        } else {
            S::zero()
        };
        theta_ref[i] = -r.angle + offset;
        dtheta_ref[i] = -r.d_angle * omega;
        ddtheta_ref[i] = -r.dd_angle * omega * omega;
    }
}

/// Joint references of a chain of links of the given lengths whose joint
/// points all lie on the wave at phase phi; writes one per link into `out`.
///
/// `lengths` \[m\] are the link lengths from the tail root tailward; `out[j]`
/// is the reference of joint j (between link j-1, or the head for j = 0, and
/// link j), by the fitting rule of the module doc. Writes
/// `min(lengths.len(), out.len())` entries and leaves the rest of `out`
/// untouched. A non-positive or non-finite length breaks the chain: that
/// joint and all after it get NaN references (the model rejects non-finite
/// values). Allocates nothing; never panics.
pub fn fit_joints<S: Real>(
    wave: &BodyWave<S>,
    lengths: &[f64],
    phi: S,
    out: &mut [JointReference<S>],
) {
    let n = lengths.len().min(out.len());
    let (lengths, out) = (&lengths[..n], &mut out[..n]);
    if let Some(broken) = wave.walk(lengths, phi, |j, link| out[j] = link.reference) {
        out[broken..].fill(nan_reference());
    }
}

/// The fitted joint points (xi_{j+1}, h_{j+1}) \[m\], the far end of each link
/// (the last one is the tail tip), by the same rule as [`fit_joints`]; joint
/// 0 is the tail root (0, 0) and is not written. Writes
/// `min(lengths.len(), out.len())` entries; a non-positive or non-finite
/// length gives NaN points from there on.
pub fn fit_points<S: Real>(wave: &BodyWave<S>, lengths: &[f64], phi: S, out: &mut [(S, S)]) {
    let n = lengths.len().min(out.len());
    let (lengths, out) = (&lengths[..n], &mut out[..n]);
    if let Some(broken) = wave.walk(lengths, phi, |j, link| out[j] = link.end) {
        let nan = lit::<S>(f64::NAN);
        out[broken..].fill((nan, nan));
    }
}

/// The joint references of one wave and tail as Fourier series in the
/// phase: the fit ([`fit_joints`]) is periodic in phi with period 2 pi and
/// odd under phi -> phi + pi (the wave mirrored, h -> -h, mirrors the fitted
/// chain), so each joint's angle is a series of odd harmonics only,
///
/// ```text
/// theta_j(phi) = sum over odd k of a_jk cos(k phi) + b_jk sin(k phi),
/// ```
///
/// whose coefficients fall by about 10x from one odd harmonic to the next
/// at the defaults (0.46 rad, 1.4e-2, 1.2e-3, ... for joint 2). The series
/// is sampled from the fit at M equally spaced phases (M / 2 fits: the other
/// half by the symmetry) and kept to the harmonics below M / 2, with M
/// doubled from 64 up to 512 until the two highest kept harmonics are below
/// [`ReferenceSeries::TAIL`]; the derivatives in phi are the series'
/// own, term by term. A reformulation of the fit, not an approximation of
/// it: the sum differs from the fit at rounding level (the truncation
/// below 1e-14 rad), and costs one sine and cosine for all joints instead
/// of a Newton iteration, an atan2 and a sine and cosine per joint.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReferenceSeries {
    /// The odd harmonics sampled: 1, 3, ..., 2 `terms` - 1 (0: no series).
    terms: usize,
    /// Per joint, the odd harmonics kept: those up to the last above
    /// [`ReferenceSeries::NEGLIGIBLE`].
    kept: Vec<usize>,
    /// The number of joints.
    joints: usize,
    /// a_jk and b_jk, joint-major: joint j's harmonic 2i + 1 at j terms + i.
    a: Vec<f64>,
    b: Vec<f64>,
    /// Scratch of an evaluation: cos and sin of the odd multiples of phi
    /// (of a refit: of the sampled phases).
    cos: Vec<f64>,
    sin: Vec<f64>,
    /// Scratch of a refit: the sampled angles, those of the attempt with
    /// half as many samples, and one fit's references.
    angles: Vec<f64>,
    previous_angles: Vec<f64>,
    refs: Vec<JointReference<f64>>,
}

impl ReferenceSeries {
    /// The largest magnitude the two highest harmonics sampled may have
    /// \[rad\]: below it the sampled series is the fit to rounding.
    pub const TAIL: f64 = 1e-14;

    /// Harmonics after a joint's last one above this \[rad\] are dropped
    /// from its sum: together they are below 1e-14 rad.
    pub const NEGLIGIBLE: f64 = 1e-16;

    /// Refits the series to the references of the chain of `lengths` on
    /// `wave` and returns whether it has one: not where the fit has none (a
    /// broken chain, a value that is not finite, or harmonics that do not
    /// fall below [`ReferenceSeries::TAIL`] within 255). Its buffers keep
    /// their capacity, so a refit of the same size allocates nothing.
    pub fn refit(&mut self, wave: &BodyWave<f64>, lengths: &[f64]) -> bool {
        let n = lengths.len();
        self.joints = n;
        self.terms = 0;
        self.refs.resize(n, JointReference::default());
        self.angles.clear();
        for samples in [64usize, 128, 256, 512] {
            let half = samples / 2;
            // angles[m n + j]: joint j at phi_m = 2 pi m / samples, m < half.
            // The previous, half as many, samples are this one's even m (the
            // same phases to the bit: 2 pi m / M = 2 pi (2 m) / (2 M) in
            // floating point too), so only the odd m are fitted anew.
            std::mem::swap(&mut self.angles, &mut self.previous_angles);
            self.angles.resize(half * n, 0.0);
            for m in 0..half {
                if m % 2 == 0 && !self.previous_angles.is_empty() {
                    let from = (m / 2) * n;
                    self.angles[m * n..(m + 1) * n]
                        .copy_from_slice(&self.previous_angles[from..from + n]);
                    continue;
                }
                let phi = std::f64::consts::TAU * m as f64 / samples as f64;
                fit_joints(wave, lengths, phi, &mut self.refs);
                for (j, r) in self.refs.iter().enumerate() {
                    if !r.angle.is_finite() {
                        return false;
                    }
                    self.angles[m * n + j] = r.angle;
                }
            }
            // cos and sin of 2 pi r / samples: k phi_m is 2 pi (k m mod
            // samples) / samples, so one sine and cosine per sample serves
            // every harmonic.
            self.cos.clear();
            self.sin.clear();
            for r in 0..samples {
                let (s, c) = (std::f64::consts::TAU * r as f64 / samples as f64).sin_cos();
                self.cos.push(c);
                self.sin.push(s);
            }
            let terms = half / 2;
            self.a.resize(n * terms, 0.0);
            self.b.resize(n * terms, 0.0);
            // Odd k: the half period's sum is half of the whole one's.
            let scale = 4.0 / samples as f64;
            for j in 0..n {
                for i in 0..terms {
                    let k = 2 * i + 1;
                    let (mut a, mut b) = (0.0, 0.0);
                    for m in 0..half {
                        let r = (k * m) % samples;
                        a += self.angles[m * n + j] * self.cos[r];
                        b += self.angles[m * n + j] * self.sin[r];
                    }
                    self.a[j * terms + i] = scale * a;
                    self.b[j * terms + i] = scale * b;
                }
            }
            let magnitude = |k: usize| self.a[k].abs() + self.b[k].abs();
            let tail = (0..n)
                .flat_map(|j| j * terms + terms - 2..(j + 1) * terms)
                .map(magnitude)
                .fold(0.0, f64::max);
            if tail <= Self::TAIL {
                self.terms = terms;
                self.kept.resize(n, 0);
                for j in 0..n {
                    self.kept[j] = (0..terms)
                        .rposition(|i| magnitude(j * terms + i) > Self::NEGLIGIBLE)
                        .map_or(0, |i| i + 1);
                }
                return true;
            }
        }
        false
    }

    /// The references at phase `phi`, one per joint, into `out`, from the
    /// series of the last successful [`ReferenceSeries::refit`]: the angles,
    /// and with `rates` their first and second derivatives in phi too (else
    /// those are 0).
    pub fn at(&mut self, phi: f64, rates: bool, out: &mut [JointReference<f64>]) {
        let most = self.kept.iter().copied().max().unwrap_or(0);
        // cos and sin of the odd multiples of phi, stepped by e^{i 2 phi}.
        let (s1, c1) = phi.sin_cos();
        let (s2, c2) = (2.0 * s1 * c1, c1 * c1 - s1 * s1);
        self.cos.resize(most, 0.0);
        self.sin.resize(most, 0.0);
        let (mut s, mut c) = (s1, c1);
        for (ci, si) in self.cos.iter_mut().zip(self.sin.iter_mut()) {
            (*ci, *si) = (c, s);
            (s, c) = (s * c2 + c * s2, c * c2 - s * s2);
        }
        for (j, r) in out.iter_mut().enumerate().take(self.joints) {
            let kept = self.kept[j];
            let a = &self.a[j * self.terms..j * self.terms + kept];
            let b = &self.b[j * self.terms..j * self.terms + kept];
            let (cos, sin) = (&self.cos[..kept], &self.sin[..kept]);
            let mut angle = 0.0;
            for i in 0..kept {
                angle += a[i] * cos[i] + b[i] * sin[i];
            }
            let (mut d, mut dd) = (0.0, 0.0);
            if rates {
                for i in 0..kept {
                    let k = (2 * i + 1) as f64;
                    d += k * (b[i] * cos[i] - a[i] * sin[i]);
                    dd -= k * k * (a[i] * cos[i] + b[i] * sin[i]);
                }
            }
            *r = JointReference {
                angle,
                d_angle: d,
                dd_angle: dd,
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{PI, TAU};

    /// The paper's wave in SI (notes: c1 = 0.002, c2 = 0.835 1/m,
    /// lambda = 0.74 m), at amplitude scale `a`.
    fn paper_wave(a: f64) -> BodyWave {
        BodyWave {
            c1: 0.002,
            c2: 0.835,
            amplitude: a,
            wavenumber: TAU / 0.74,
        }
    }

    /// Two links of the 0.30 m tail (unequal on purpose), and a finer chain.
    const TWO_LINKS: [f64; 2] = [0.12, 0.18];
    const FIVE_LINKS: [f64; 5] = [0.06, 0.07, 0.05, 0.06, 0.06];

    fn phases() -> impl Iterator<Item = f64> {
        (0..24).map(|i| i as f64 * TAU / 24.0 + 0.1)
    }

    fn refs<const N: usize>(w: &BodyWave, lengths: &[f64; N], phi: f64) -> [JointReference; N] {
        let mut out = [JointReference::default(); N];
        fit_joints(w, lengths, phi, &mut out);
        out
    }

    #[test]
    fn joints_lie_on_the_wave_at_the_link_lengths() {
        for a in [0.3, 1.0, 1.2] {
            let w = paper_wave(a);
            for phi in phases() {
                let mut pts = [(0.0, 0.0); 5];
                fit_points(&w, &FIVE_LINKS, phi, &mut pts);
                let mut prev = (0.0, 0.0);
                for (p, &len) in pts.iter().zip(&FIVE_LINKS) {
                    // On the wave: h recomputed here from its formula.
                    let h = w.amplitude
                        * (w.c1 * p.0 + w.c2 * p.0 * p.0)
                        * (w.wavenumber * p.0 - phi).sin();
                    assert!((p.1 - h).abs() < 1e-12, "off the wave by {}", p.1 - h);
                    // Exact link length, tailward.
                    let d = (p.0 - prev.0).hypot(p.1 - prev.1);
                    assert!((d - len).abs() < 1e-12, "length {d} instead of {len}");
                    assert!(p.0 > prev.0);
                    prev = *p;
                }
                // The angles are those of the chords between the points.
                let r = refs(&w, &FIVE_LINKS, phi);
                let mut prev = (0.0, 0.0);
                let mut beta_prev = 0.0;
                for (p, rj) in pts.iter().zip(&r) {
                    let beta = (p.1 - prev.1).atan2(p.0 - prev.0);
                    assert!((rj.angle - (beta - beta_prev)).abs() < 1e-14);
                    (prev, beta_prev) = (*p, beta);
                }
            }
        }
    }

    #[test]
    fn zero_amplitude_gives_a_straight_tail() {
        let w = paper_wave(0.0);
        for phi in phases() {
            for r in refs(&w, &FIVE_LINKS, phi) {
                assert_eq!((r.angle, r.d_angle, r.dd_angle), (0.0, 0.0, 0.0));
            }
        }
    }

    #[test]
    fn small_amplitude_limit_is_the_chord_slope_difference() {
        // Linear theory: the joints stay at xi_j = sum of lengths, and link j
        // has slope (h(xi_{j+1}) - h(xi_j)) / L_j. The fitted angle is odd in
        // the amplitude (mirror symmetry), so it differs from the linear one
        // by O(A^3): halving A divides the difference by 8 (up to O(A^2)).
        let lengths = TWO_LINKS;
        let linear = |w: &BodyWave, phi: f64| {
            let (mut xi, mut beta_prev) = (0.0, 0.0);
            let mut out = [0.0; 2];
            for (o, len) in out.iter_mut().zip(lengths) {
                let beta = (w.lateral(xi + len, phi) - w.lateral(xi, phi)) / len;
                *o = beta - beta_prev;
                (xi, beta_prev) = (xi + len, beta);
            }
            out
        };
        for phi in phases() {
            let diff = |a: f64| {
                let w = paper_wave(a);
                let r = refs(&w, &lengths, phi);
                let lin = linear(&w, phi);
                [r[0].angle - lin[0], r[1].angle - lin[1]]
            };
            let (d1, d2) = (diff(0.02), diff(0.01));
            let w = paper_wave(0.02);
            let lin = linear(&w, phi);
            for j in 0..2 {
                // A = 0.02: slopes about 0.016, so the relative difference is
                // of the order of slope^2 ~ 3e-4; 1e-3 bounds it.
                assert!(
                    d1[j].abs() <= 1e-3 * lin[j].abs() + 1e-12,
                    "j {j}: {} vs {}",
                    d1[j],
                    lin[j]
                );
                if d1[j].abs() > 1e-9 {
                    let ratio = d1[j] / d2[j];
                    assert!((ratio - 8.0).abs() < 0.1, "phi {phi}, j {j}: ratio {ratio}");
                }
            }
        }
    }

    #[test]
    fn phase_shift_by_pi_mirrors_the_tail() {
        // sin(k xi - phi - pi) = -sin(k xi - phi): h -> -h, so every angle
        // and its phase derivatives change sign.
        let w = paper_wave(1.0);
        for phi in phases() {
            let r = refs(&w, &FIVE_LINKS, phi);
            let m = refs(&w, &FIVE_LINKS, phi + PI);
            for (a, b) in r.iter().zip(&m) {
                assert!((a.angle + b.angle).abs() < 1e-12);
                assert!((a.d_angle + b.d_angle).abs() < 1e-12);
                assert!((a.dd_angle + b.dd_angle).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn phase_derivatives_match_finite_differences() {
        // Central differences: first derivative with step d = 1e-5 has
        // truncation d^2/6 f''' ~ 2e-11 and rounding eps |f| / d ~ 1e-11;
        // the second difference of the angle with d = 1e-4 has truncation
        // d^2/12 f'''' ~ 1e-9 and rounding 4 eps |f| / d^2 ~ 4e-8. Both are
        // well inside the 1e-6 (relative to the joint's largest value) asked.
        for a in [0.5, 1.0] {
            let w = paper_wave(a);
            for lengths in [&TWO_LINKS[..], &FIVE_LINKS[..]] {
                let n = lengths.len();
                let at = |phi: f64| {
                    let mut out = [JointReference::default(); 5];
                    fit_joints(&w, lengths, phi, &mut out[..n]);
                    out
                };
                // Scale per joint: the largest |value| over a cycle.
                let mut scale = [[0.0_f64; 3]; 5];
                for phi in phases() {
                    for (s, r) in scale.iter_mut().zip(at(phi)) {
                        s[0] = s[0].max(r.angle.abs());
                        s[1] = s[1].max(r.d_angle.abs());
                        s[2] = s[2].max(r.dd_angle.abs());
                    }
                }
                for phi in phases() {
                    let r = at(phi);
                    let (d1, d2) = (1e-5, 1e-4);
                    let (p1, m1) = (at(phi + d1), at(phi - d1));
                    let (p2, m2) = (at(phi + d2), at(phi - d2));
                    for j in 0..n {
                        let fd = (p1[j].angle - m1[j].angle) / (2.0 * d1);
                        assert!(
                            (fd - r[j].d_angle).abs() <= 1e-6 * scale[j][1],
                            "a {a}, n {n}, j {j}, phi {phi}: d_angle {} vs fd {fd}",
                            r[j].d_angle
                        );
                        let fd2 = (p1[j].d_angle - m1[j].d_angle) / (2.0 * d1);
                        assert!(
                            (fd2 - r[j].dd_angle).abs() <= 1e-6 * scale[j][2],
                            "a {a}, n {n}, j {j}, phi {phi}: dd_angle {} vs fd of d_angle {fd2}",
                            r[j].dd_angle
                        );
                        let fd2 = (p2[j].angle - 2.0 * r[j].angle + m2[j].angle) / (d2 * d2);
                        assert!(
                            (fd2 - r[j].dd_angle).abs() <= 1e-6 * scale[j][2],
                            "a {a}, n {n}, j {j}, phi {phi}: dd_angle {} vs fd2 {fd2}",
                            r[j].dd_angle
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn paper_wave_is_shallow_enough_for_a_unique_fit() {
        // The uniqueness condition of the module doc, |h_xi| < 1 on the tail,
        // for the paper's wave; its maximum is about
        // sqrt(E'^2 + (k E)^2) at xi = 0.30 m = sqrt(0.503^2 + 0.643^2) = 0.817.
        let w = paper_wave(1.0);
        let mut max = 0.0_f64;
        for i in 0..=300 {
            let xi = i as f64 * 1e-3;
            for phi in phases() {
                max = max.max(w.slope(xi, phi).abs());
            }
        }
        assert!(max < 0.82 && max > 0.80, "max slope {max}");
    }

    #[test]
    fn slope_is_the_derivative_of_lateral() {
        // Central difference with step 1e-6 m: error ~ d^2 h''' ~ 1e-10.
        let w = paper_wave(1.0);
        for phi in phases() {
            for xi in [0.0, 0.1, 0.25] {
                let d = 1e-6;
                let fd = (w.lateral(xi + d, phi) - w.lateral(xi - d, phi)) / (2.0 * d);
                assert!((fd - w.slope(xi, phi)).abs() < 1e-8);
            }
        }
    }

    #[test]
    fn bad_lengths_and_short_buffers() {
        let w = paper_wave(1.0);
        // A zero length breaks the chain from that joint on.
        let mut out = [JointReference::default(); 3];
        fit_joints(&w, &[0.1, 0.0, 0.1], 0.3, &mut out);
        assert!(out[0].angle.is_finite());
        assert!(out[1].angle.is_nan() && out[2].angle.is_nan());
        // Only min(len) entries are written.
        let mut out = [JointReference {
            angle: 7.0,
            d_angle: 7.0,
            dd_angle: 7.0,
        }; 3];
        fit_joints(&w, &TWO_LINKS, 0.3, &mut out);
        assert_eq!(out[2].angle, 7.0);
        let mut short = [JointReference::default(); 1];
        fit_joints(&w, &TWO_LINKS, 0.3, &mut short);
        assert_eq!(short[0], out[0]);
        // NaN phase: NaN, no hang, no panic.
        let mut out = [JointReference::default(); 2];
        fit_joints(&w, &TWO_LINKS, f64::NAN, &mut out);
        assert!(out[1].angle.is_nan());
    }

    #[test]
    fn the_reference_series_is_the_fit_to_rounding() {
        // The series' sum against the fit at phases off its samples: the
        // angle within 1e-13 rad (its truncation is below 1e-14, the rest is
        // the rounding of the sums), the phase derivatives, whose terms grow
        // as k and k^2, within 1e-11 and 1e-9 (at 2.8 Hz, omega^2 = 310
        // 1/s^2, 3e-7 rad/s^2 of ideal-servo accelerations of about 100).
        let cases = [
            (paper_wave(1.0), vec![0.15, 0.15]),
            (paper_wave(2.5), vec![0.15, 0.15]),
            (paper_wave(1.0), vec![0.1; 3]),
            (
                BodyWave {
                    wavenumber: TAU / 0.3,
                    ..paper_wave(1.0)
                },
                vec![0.15, 0.15],
            ),
        ];
        for (wave, lengths) in cases {
            let mut series = ReferenceSeries::default();
            assert!(series.refit(&wave, &lengths), "{wave:?}");
            let n = lengths.len();
            let (mut fit, mut sum) = (
                vec![JointReference::default(); n],
                vec![JointReference::default(); n],
            );
            for m in 0..37 {
                let phi = 0.1 + m as f64 * TAU / 37.0;
                fit_joints(&wave, &lengths, phi, &mut fit);
                series.at(phi, true, &mut sum);
                for (f, s) in fit.iter().zip(&sum) {
                    assert!(
                        (f.angle - s.angle).abs() <= 1e-13,
                        "{wave:?} {phi}: {f:?} {s:?}"
                    );
                    assert!(
                        (f.d_angle - s.d_angle).abs() <= 1e-11,
                        "{wave:?} {phi}: {f:?} {s:?}"
                    );
                    assert!(
                        (f.dd_angle - s.dd_angle).abs() <= 1e-9,
                        "{wave:?} {phi}: {f:?} {s:?}"
                    );
                }
                // Without rates: the same angles, and no rates.
                let angles: Vec<f64> = sum.iter().map(|s| s.angle).collect();
                series.at(phi, false, &mut sum);
                for (s, a) in sum.iter().zip(&angles) {
                    assert_eq!((s.angle, s.d_angle, s.dd_angle), (*a, 0.0, 0.0));
                }
            }
        }
    }

    #[test]
    fn a_broken_chain_has_no_series() {
        let mut series = ReferenceSeries::default();
        assert!(!series.refit(&paper_wave(1.0), &[0.15, -0.1]));
        assert!(!series.refit(&paper_wave(f64::NAN), &[0.15, 0.15]));
    }
}
