//! The joint references at a phase: the tail's links fitted to the body
//! wave ([`fit_joints`]), turned into references about the head's z axis
//! ([`wave::joint_references`]). Where the wave holds still over an
//! advance (`Workspace::wave_holds`) the fit is read from its Fourier
//! series in the phase ([`wave::ReferenceSeries`], refitted when the wave
//! changes); else (and in dual numbers, whose derivatives the series does
//! not carry) it is fitted at each evaluation, and cached for the next one
//! at the same phase and wave.

use super::body::Body;
use super::workspace::Workspace;
use crate::model::io::inputs::Inputs;
use crate::model::numerics::real::{Real, lit};
use crate::model::physics::wave::{self, BodyWave, JointReference, fit_joints};

/// Joint references at `phase`, written to `ws.theta_ref`, and with
/// `rates` their rates and accelerations, written to `ws.dtheta` and
/// `ws.ddtheta_ref` (else those may be 0: the servos' joints read only the
/// angles).
pub(in crate::model) fn joint_references<S: Real>(
    body: &Body,
    inputs: &Inputs<S>,
    phase: S,
    rates: bool,
    ws: &mut Workspace<S>,
) {
    let p = &body.params;
    let wave = BodyWave {
        c1: p.c1,
        c2: p.c2,
        amplitude: inputs.amplitude_scale,
        wavenumber: inputs.wavenumber(),
    };
    // RK4's second and third stages share the phase: compute once (in
    // f64; dual numbers are never cached, their key is None). The key holds
    // the way they are computed too, so that a cached fit never answers for
    // the series or the other way round, nor angles alone for rates.
    let series = !S::DUAL && ws.wave_holds;
    let key = (|| {
        Some([
            phase.bits()?,
            wave.c1.to_bits(),
            wave.c2.to_bits(),
            wave.amplitude.bits()?,
            wave.wavenumber.bits()?,
            u64::from(series) | (u64::from(rates) << 1),
        ])
    })();
    if key.is_none() || ws.wave_key != key {
        if !(series && series_references(body, &wave, phase.re(), rates, ws)) {
            fit_joints(&wave, &body.lengths, phase, &mut ws.wave_refs);
        }
        ws.wave_key = key;
    }
    convert(inputs, ws);
}

/// The references at `phase` from the series of `wave` (refitted when the
/// wave is not the series' own) into `ws.wave_refs`, with `rates` their
/// phase derivatives too; false where the wave has no series (then nothing
/// is written).
fn series_references<S: Real>(
    body: &Body,
    wave: &BodyWave<S>,
    phase: f64,
    rates: bool,
    ws: &mut Workspace<S>,
) -> bool {
    let key = [
        wave.c1.to_bits(),
        wave.c2.to_bits(),
        wave.amplitude.re().to_bits(),
        wave.wavenumber.re().to_bits(),
    ];
    if ws.series_key != Some(key) {
        let wave = BodyWave {
            c1: wave.c1,
            c2: wave.c2,
            amplitude: wave.amplitude.re(),
            wavenumber: wave.wavenumber.re(),
        };
        ws.series_valid = ws.series.refit(&wave, &body.lengths);
        ws.series_key = Some(key);
    }
    if !ws.series_valid {
        return false;
    }
    ws.series.at(phase, rates, &mut ws.series_refs);
    for (r, s) in ws.wave_refs.iter_mut().zip(&ws.series_refs) {
        *r = JointReference {
            angle: lit(s.angle),
            d_angle: lit(s.d_angle),
            dd_angle: lit(s.dd_angle),
        };
    }
    true
}

/// The fitted references in the workspace as joint references
/// ([`wave::joint_references`]).
fn convert<S: Real>(inputs: &Inputs<S>, ws: &mut Workspace<S>) {
    wave::joint_references(
        &ws.wave_refs,
        inputs.omega(),
        inputs.tail_offset,
        &mut ws.theta_ref,
        &mut ws.dtheta,
        &mut ws.ddtheta_ref,
    );
}
