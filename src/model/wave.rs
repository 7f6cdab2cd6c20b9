//! The body wave and the joint references fitted to it. (STUB: being written)

/// The commanded body wave h(xi, t) = A (c1 xi + c2 xi^2) sin(k xi - phi).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyWave {
    /// Linear envelope coefficient c1 [1].
    pub c1: f64,
    /// Quadratic envelope coefficient c2 [1/m].
    pub c2: f64,
    /// Amplitude scale A [1].
    pub amplitude: f64,
    /// Wave number k = 2 pi / wavelength [1/m].
    pub wavenumber: f64,
}

/// Relative joint angles (radians, counter-clockwise in the (xi, h) plane)
/// and their first and second derivatives with respect to the phase phi.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointReference {
    pub angle: f64,
    pub d_angle: f64,
    pub dd_angle: f64,
}

/// Joint references of a chain of links of the given lengths whose joint
/// points all lie on the wave at phase phi; writes one per link into `out`.
pub fn fit_joints(wave: &BodyWave, lengths: &[f64], phi: f64, out: &mut [JointReference]) {
    let _ = (wave, lengths, phi, out);
    todo!()
}
