//! The joint references at a phase: the tail's links fitted to the body
//! wave ([`fit_joints`]), turned into references about the head's z axis
//! ([`wave::joint_references`]), with the fit cached in the workspace for
//! the next evaluation at the same phase and wave.

use super::body::Body;
use super::workspace::Workspace;
use crate::model::io::inputs::Inputs;
use crate::model::numerics::real::Real;
use crate::model::physics::wave::{self, BodyWave, fit_joints};

/// Joint references, their rates and accelerations at `phase`, written to
/// `ws.theta_ref`, `ws.dtheta` (reference rates) and `ws.ddtheta_ref`.
pub(in crate::model) fn joint_references<S: Real>(
    body: &Body,
    inputs: &Inputs<S>,
    phase: S,
    ws: &mut Workspace<S>,
) {
    let p = &body.params;
    let wave = BodyWave {
        c1: p.c1,
        c2: p.c2,
        amplitude: inputs.amplitude_scale,
        wavenumber: inputs.wavenumber(),
    };
    // RK4's second and third stages share the phase: fit once (in f64;
    // dual numbers are never cached, their key is None).
    let key = (|| {
        Some([
            phase.bits()?,
            wave.c1.to_bits(),
            wave.c2.to_bits(),
            wave.amplitude.bits()?,
            wave.wavenumber.bits()?,
        ])
    })();
    if key.is_none() || ws.wave_key != key {
        fit_joints(&wave, &body.lengths, phase, &mut ws.wave_refs);
        ws.wave_key = key;
    }
    wave::joint_references(
        &ws.wave_refs,
        inputs.omega(),
        inputs.tail_offset,
        &mut ws.theta_ref,
        &mut ws.dtheta,
        &mut ws.ddtheta_ref,
    );
}
