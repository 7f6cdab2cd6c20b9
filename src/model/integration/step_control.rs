//! The step-size control the adaptive integrators share: Dormand-Prince
//! 5(4) ([`Dopri5`](super::adaptive::Dopri5)), the linearly implicit
//! ROS34PW2 ([`RosenbrockW`](super::rosenbrock::RosenbrockW)) and
//! Dormand-Prince 8(5,3) ([`Dop853`](super::dop853::Dop853)).
//!
//! A step of size h from t is attempted by the method, which returns the
//! scaled norm ||err|| of its embedded error estimate (HNW eq. II.4.11). It
//! is accepted when ||err|| <= 1, and the next step is
//!
//! ```text
//! h_new = h min(fac_max, max(fac_min, 0.9 ||err||^(-1/(q+1))))
//! ```
//!
//! with q + 1 the order of the error estimate's leading term (5 for
//! DOPRI5, 3 for ROS34PW2, 8 for DOP853's combined norm), fac_min = 0.2,
//! fac_max = 5 (HNW's DOP853 code uses 1/3 and 6), no growth right
//! after a rejection, and h never above `h_max` (Hairer, Norsett and
//! Wanner, *Solving Ordinary Differential Equations I*, 2nd ed., eq.
//! II.4.13). A rejected step shrinks by the same factor, capped at 1 (by
//! fac_min when the norm is not finite). The last step lands exactly on
//! the call's end; one that would end within
//! [`LANDING_SNAP`] of it is stretched onto
//! it. At most `max_steps` steps are attempted.
//!
//! # The step carried between calls
//!
//! The first step of a call is the caller's [`StepProposal`], the step the
//! controller proposed at the end of the previous call, or `h_max` when
//! there is none (a fresh start, or a proposal that is not finite or not
//! positive); never more than `h_max`. A call that succeeds writes back
//! the proposal for the next: if its landing step was shortened to land
//! (shorter than the standing proposal h), h itself, which the landing
//! says nothing against; otherwise (the landing step was h, or stretched
//! onto the end) the landing step times the factor of its error, as after
//! any accepted step (no growth if it followed a rejection), at most
//! `h_max`. A call that fails leaves the proposal as it was. The proposal
//! is the caller's state, not the integrator's: the integrators keep no
//! memory between calls, so a caller that saves the proposal with its
//! state (the fish does, with the FMU state) continues bit for bit, and a
//! caller that passes `None` every time gets the calls' old behaviour of
//! starting afresh at `h_max`.

use super::integrator::{OdeSystem, advance_atomically};

/// A step that would end within this fraction of itself before the end is
/// stretched onto the end, so no sliver step follows (Hairer's DOPRI5 code
/// takes the last step when x + 1.01 h passes the end: the same rule).
pub const LANDING_SNAP: f64 = 0.01;

/// Why an adaptive integrator's advance gave up.
#[derive(Debug, Clone, PartialEq)]
pub enum AdaptiveError<E> {
    /// The system's derivative failed.
    System(E),
    /// The step size fell below what the time's precision can resolve at
    /// time `t` with step `h` (or a time was not finite).
    StepSizeTooSmall {
        /// Time of the failed step \[s\].
        t: f64,
        /// The step size reached \[s\].
        h: f64,
    },
    /// The call's budget of attempted steps ran out at time `t`: the
    /// problem needs far smaller steps than `h_max` at this tolerance.
    TooManySteps {
        /// Time reached \[s\].
        t: f64,
        /// Steps attempted.
        attempts: u64,
    },
}

/// The tolerances and limits of one advance of an adaptive integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance rtol.
    pub rtol: f64,
    /// Absolute tolerance atol (in the state's own units).
    pub atol: f64,
    /// The largest step taken \[s\].
    pub h_max: f64,
    /// The most attempted steps one call may take.
    pub max_steps: u64,
}

/// Controller constants (HNW eq. II.4.13).
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 5.0;

/// The step size \[s\] the controller proposes for the first step of the
/// next call (module documentation), `None` for none (start at `h_max`).
/// Owned by the caller, which passes it to every call of an advance.
pub type StepProposal = Option<f64>;

/// The first step of a call from `proposal`: `h_max` if there is none or
/// it is not finite or not positive, else the proposal, at most `h_max`.
fn first_step(proposal: StepProposal, h_max: f64) -> f64 {
    match proposal {
        Some(h) if h.is_finite() && h > 0.0 => h.min(h_max),
        _ => h_max,
    }
}

/// Accepted and rejected steps of an adaptive integrator.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StepCounts {
    /// Steps accepted.
    pub accepted: u64,
    /// Steps rejected.
    pub rejected: u64,
}

/// What a method with an embedded error estimate gives [`drive`].
pub(in crate::model) trait EmbeddedMethod<S: OdeSystem> {
    /// The exponent -1/(q+1) of the error norm in the step factor.
    const EXPONENT: f64;

    /// Prepares the first step from (`t`, `y`).
    fn begin(&mut self, sys: &mut S, t: f64, y: &[f64]) -> Result<(), AdaptiveError<S::Error>>;

    /// Attempts the step from (`t`, `y`) to `t_next` = `t` + `h` and
    /// returns the scaled error norm (infinite when a stage or the result
    /// is not finite; [`drive`] takes a NaN norm as infinite).
    fn attempt(
        &mut self,
        sys: &mut S,
        tol: &Tolerances,
        t: f64,
        t_next: f64,
        y: &[f64],
        h: f64,
    ) -> Result<f64, AdaptiveError<S::Error>>;

    /// Takes the step last attempted: `y` becomes its result.
    fn accept(&mut self, y: &mut [f64]);

    /// The method's step counts.
    fn counts_mut(&mut self) -> &mut StepCounts;

    /// The method's scratch copy of the state at the start of a call, to
    /// undo a failed one ([`AdaptiveIntegrator::advance_from`]).
    fn start_mut(&mut self) -> &mut Vec<f64>;

    /// Sizes the method's scratch for states of length `n` of `sys` (a
    /// no-op when it already is).
    fn size_for(&mut self, sys: &S, n: usize);
}

/// The calls of an adaptive integrator, the same for every method under
/// this module's control ([`Dopri5`](super::adaptive::Dopri5),
/// [`RosenbrockW`](super::rosenbrock::RosenbrockW),
/// [`Dop853`](super::dop853::Dop853)).
pub trait AdaptiveIntegrator<S: OdeSystem> {
    /// Integrates from `t` to exactly `t + h` with error control, and
    /// returns `t + h`; starts afresh at `tol.h_max` (no step carried in or
    /// out: [`AdaptiveIntegrator::advance_from`] with a fresh `None`).
    ///
    /// Atomic: on `Err`, `y` is as it was at the call. A stage or result
    /// state that is not finite counts as a rejected step (the step
    /// shrinks), as does a singular W in ROS34PW2; an error from the
    /// system's derivative ends the call (the fish's non-finite,
    /// pitch-singularity and singular-mass-matrix errors do, as with RK4);
    /// `h <= 0` or NaN leaves everything unchanged; a non-finite `t` or
    /// `t + h` is [`AdaptiveError::StepSizeTooSmall`] without an evaluation.
    fn advance(
        &mut self,
        sys: &mut S,
        tol: &Tolerances,
        t: f64,
        y: &mut [f64],
        h: f64,
    ) -> Result<f64, AdaptiveError<S::Error>> {
        self.advance_from(sys, tol, t, y, h, &mut None)
    }

    /// [`AdaptiveIntegrator::advance`] starting from the step `proposal`
    /// (at most `tol.h_max`; `h_max` if it is `None`, not finite or not
    /// positive), which on success becomes the controller's proposal for
    /// the next call (module documentation). On `Err`, and when `h <= 0` or
    /// NaN, `proposal` is left as it was, as `y` is.
    fn advance_from(
        &mut self,
        sys: &mut S,
        tol: &Tolerances,
        t: f64,
        y: &mut [f64],
        h: f64,
        proposal: &mut StepProposal,
    ) -> Result<f64, AdaptiveError<S::Error>>;
}

/// One call: the step loop (`drive`) from `t` to exactly `t + h` from
/// `proposal`, with the method's scratch sized for `y` and the state
/// restored on `Err`.
impl<S: OdeSystem, M: EmbeddedMethod<S>> AdaptiveIntegrator<S> for M {
    fn advance_from(
        &mut self,
        sys: &mut S,
        tol: &Tolerances,
        t: f64,
        y: &mut [f64],
        h: f64,
        proposal: &mut StepProposal,
    ) -> Result<f64, AdaptiveError<S::Error>> {
        self.size_for(sys, y.len());
        let mut start = std::mem::take(self.start_mut());
        let result = advance_atomically(&mut start, t, y, h, |t_end, y| {
            drive(self, sys, tol, t, t_end, y, proposal)
        });
        *self.start_mut() = start;
        result
    }
}

/// Integrates from `t` to exactly `t_end` with `method`'s steps under the
/// control of the module documentation, updating `y`; starts from
/// `proposal` and, on success only, writes the proposal for the next call
/// into it.
fn drive<S: OdeSystem, M: EmbeddedMethod<S>>(
    method: &mut M,
    sys: &mut S,
    tol: &Tolerances,
    t: f64,
    t_end: f64,
    y: &mut [f64],
    proposal: &mut StepProposal,
) -> Result<(), AdaptiveError<S::Error>> {
    if !(t.is_finite() && t_end.is_finite()) {
        return Err(AdaptiveError::StepSizeTooSmall { t, h: t_end - t });
    }
    let h_max = if tol.h_max.is_finite() && tol.h_max > 0.0 {
        tol.h_max
    } else {
        t_end - t
    };
    let mut h = first_step(*proposal, h_max);
    let mut t_cur = t;
    method.begin(sys, t_cur, y)?;
    let mut just_rejected = false;
    for _ in 0..tol.max_steps {
        let remaining = t_end - t_cur;
        // The last step lands on t_end exactly; one that would stop just
        // short of it is stretched onto it.
        let last = h * (1.0 + LANDING_SNAP) >= remaining;
        let h_try = if last { remaining } else { h };
        let t_next = if last { t_end } else { t_cur + h_try };
        // (NaN counts as too small: only a positive h moves time.)
        if h_try.is_nan() || h_try <= 0.0 || t_next == t_cur {
            return Err(AdaptiveError::StepSizeTooSmall { t: t_cur, h: h_try });
        }
        let err = method.attempt(sys, tol, t_cur, t_next, y, h_try)?;
        // A NaN norm (a NaN stage that the method's own check missed, or
        // inf / inf) is a failed step like an infinite one.
        let err = if err.is_nan() { f64::INFINITY } else { err };
        if err <= 1.0 {
            method.counts_mut().accepted += 1;
            method.accept(y);
            t_cur = t_next;
            let fac = if err == 0.0 {
                FAC_MAX
            } else {
                (SAFETY * err.powf(M::EXPONENT)).clamp(FAC_MIN, FAC_MAX)
            };
            let fac = if just_rejected { fac.min(1.0) } else { fac };
            just_rejected = false;
            let next = (h_try * fac).min(h_max);
            if last {
                // A landing step shortened to land says nothing against the
                // standing proposal h; one of h or stretched is judged as
                // any accepted step.
                *proposal = Some(if h_try < h { h } else { next });
                return Ok(());
            }
            h = next;
        } else {
            method.counts_mut().rejected += 1;
            just_rejected = true;
            let fac = if err.is_finite() {
                (SAFETY * err.powf(M::EXPONENT)).clamp(FAC_MIN, 1.0)
            } else {
                FAC_MIN
            };
            h = h_try * fac;
        }
    }
    Err(AdaptiveError::TooManySteps {
        t: t_cur,
        attempts: tol.max_steps,
    })
}
