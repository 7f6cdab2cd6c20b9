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
//! # Switches
//!
//! Where the system's right-hand side has a kink (the servos' voltage
//! saturation), a step across it loses the method's order: its local error
//! is O(h^2) times the jump in f's slope, whatever the method, and the
//! embedded estimate does not see all of it. A system may name its kinks by
//! switching functions ([`OdeSystem::switching`]), and a method whose
//! attempt ends with an evaluation at (t_next, y_next) (DOPRI5, first same
//! as last) reads them at both ends of each step it would accept. When one
//! changed sign, the step is taken again, from the same start, to end at
//! the instant theta h that linear interpolation between the two values
//! puts the switch at (unless theta is within [`SWITCH_SNAP`] of either
//! end), and the next step starts there, on the kink's other side, with the
//! size of the step across it, or more if the controller asks for more.
//! One extra attempt per switch buys the order back: the kink then lies
//! within the interpolation's error of a step boundary instead of inside a
//! step.
//!
//! # Stiffness
//!
//! An explicit method damps a decaying mode exp(lambda t) only while
//! h |lambda| stays well inside its stability region; beyond it the
//! embedded error estimate holds the step near the boundary, where the
//! mode is neither damped nor accurate. A system that knows a bound of its
//! stiff modes' |lambda| at the step's start ([`OdeSystem::stiffness`]: the
//! fish's servo friction in its band) gets every step capped at
//! the method's `EmbeddedMethod::STABLE_STEP` / |lambda| (DOPRI5: 2, where its
//! stability function is 0.17); where the bound is 0 nothing is capped.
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
    /// Accepted steps that crossed a switch of the system and were taken
    /// again to end on it (module documentation, "Switches").
    pub switches: u64,
}

/// A switch whose estimated instant lies within this fraction of the step
/// from either end is stepped across: the step already ends (nearly) on
/// it, and a sliver step would cost more than it saves.
pub const SWITCH_SNAP: f64 = 0.01;

/// The system's switching functions at the start and the end of a step,
/// for a method whose attempt ends with an evaluation at its end (module
/// documentation, "Switches").
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Switching {
    start: Vec<f64>,
    end: Vec<f64>,
}

impl Switching {
    /// Reads the system's switching functions at its last evaluation into
    /// `start` (`at_end` false) or `end`.
    fn read<S: OdeSystem>(&mut self, sys: &S, at_end: bool) {
        let v = if at_end {
            &mut self.end
        } else {
            &mut self.start
        };
        v.resize(sys.switching_count(), 0.0);
        sys.switching(v);
    }

    /// The fraction theta of the step at which the first switching
    /// function changes sign, by linear interpolation between its values
    /// at the start and the end (`g0 / (g0 - g1)`), if any does.
    fn first_crossing(&self) -> Option<f64> {
        self.start
            .iter()
            .zip(&self.end)
            .filter(|&(&g0, &g1)| (g0 > 0.0) != (g1 > 0.0) && g0 != g1)
            .map(|(&g0, &g1)| g0 / (g0 - g1))
            .filter(|theta| theta.is_finite())
            .reduce(f64::min)
    }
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

    /// The h |lambda| on the negative real axis up to which the method's
    /// steps damp a decaying mode (its stability function |R(-x)| well
    /// below 1): the step control keeps h |lambda| at most this for the
    /// system's [`OdeSystem::stiffness`] (module documentation,
    /// "Stiffness"). Infinite, the default, for a method stable there at
    /// any step.
    const STABLE_STEP: f64 = f64::INFINITY;

    /// The switching functions' scratch, for a method whose attempt ends
    /// with an evaluation at its end, (t_next, y_next); `None` (the default)
    /// for the others, which step across switches.
    fn switching_mut(&mut self) -> Option<&mut Switching> {
        None
    }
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

/// The largest step at (t, y) that keeps `M`'s steps within their damping
/// range for the system's stiffness (infinite when either is unbounded).
fn stable_step<S: OdeSystem, M: EmbeddedMethod<S>>(
    sys: &mut S,
    t: f64,
    y: &[f64],
) -> Result<f64, AdaptiveError<S::Error>> {
    if M::STABLE_STEP.is_infinite() {
        return Ok(f64::INFINITY);
    }
    let stiffness = sys.stiffness(t, y).map_err(AdaptiveError::System)?;
    Ok(if stiffness > 0.0 {
        M::STABLE_STEP / stiffness
    } else {
        f64::INFINITY
    })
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
    let switches = sys.switching_count() > 0;
    if switches && let Some(sw) = method.switching_mut() {
        sw.read(sys, false);
    }
    let mut h_stable = stable_step::<S, M>(sys, t_cur, y)?;
    let mut just_rejected = false;
    // The step across a switch, while the step that ends on it is attempted.
    let mut across: Option<f64> = None;
    for _ in 0..tol.max_steps {
        let remaining = t_end - t_cur;
        h = h.min(h_stable);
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
            if switches
                && across.is_none()
                && let Some(sw) = method.switching_mut()
            {
                sw.read(sys, true);
                if let Some(theta) = sw.first_crossing()
                    && theta > SWITCH_SNAP
                    && theta < 1.0 - SWITCH_SNAP
                {
                    // Take the step again to end on the switch.
                    method.counts_mut().switches += 1;
                    across = Some(h_try);
                    h = h_try * theta;
                    continue;
                }
            }
            method.counts_mut().accepted += 1;
            method.accept(y);
            t_cur = t_next;
            if switches && let Some(sw) = method.switching_mut() {
                // The end of this step is the start of the next.
                if across.is_some() {
                    sw.read(sys, true);
                }
                std::mem::swap(&mut sw.start, &mut sw.end);
            }
            h_stable = stable_step::<S, M>(sys, t_cur, y)?;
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
            // After the step that ended on a switch, the step across it,
            // which was accurate enough, if the controller asks for less.
            h = match across.take() {
                Some(h_across) => next.max(h_across).min(h_max),
                None => next,
            };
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::integration::adaptive::Dopri5;
    use std::convert::Infallible;

    /// y' = max(0, t - T): a kink in f at T. Exact: y(t) = max(0, t - T)^2 / 2.
    /// With `switching`, it names the kink by g = t - T.
    struct Kink {
        at: f64,
        switching: bool,
        last_t: f64,
    }

    impl OdeSystem for Kink {
        type Error = Infallible;
        fn derivative(&mut self, t: f64, _y: &[f64], dy: &mut [f64]) -> Result<(), Infallible> {
            self.last_t = t;
            dy[0] = (t - self.at).max(0.0);
            Ok(())
        }
        fn switching_count(&self) -> usize {
            usize::from(self.switching)
        }
        fn switching(&self, out: &mut [f64]) {
            out[0] = self.last_t - self.at;
        }
    }

    /// y' = -k (y - cos t): its decaying mode is -k, which it reports.
    struct Stiff {
        k: f64,
        report: bool,
    }

    impl OdeSystem for Stiff {
        type Error = Infallible;
        fn derivative(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Infallible> {
            dy[0] = -self.k * (y[0] - t.cos());
            Ok(())
        }
        fn stiffness(&mut self, _t: f64, _y: &[f64]) -> Result<f64, Infallible> {
            Ok(if self.report { self.k } else { 0.0 })
        }
    }

    fn tol(rtol: f64, h_max: f64) -> Tolerances {
        Tolerances {
            rtol,
            atol: rtol,
            h_max,
            max_steps: 100_000,
        }
    }

    #[test]
    fn a_step_across_a_named_kink_is_taken_again_to_end_on_it() {
        // The kink at 0.3337 lies inside the 0.1 steps a loose tolerance
        // takes. Across it DOPRI5's local error is O(h^2) times the jump in
        // f's slope (1): with the kink named, the step ends on it (the
        // linear interpolation of g = t - T is exact here) and every
        // later step integrates a polynomial of degree 1, which DOPRI5 does
        // exactly, so the result is exact to rounding.
        let exact = |t: f64, at: f64| 0.5 * (t - at).max(0.0).powi(2);
        let at = 0.3337;
        let run = |switching| {
            let mut sys = Kink {
                at,
                switching,
                last_t: 0.0,
            };
            let mut dp = Dopri5::new(1);
            let mut y = [0.0];
            dp.advance(&mut sys, &tol(1e-3, 0.1), 0.0, &mut y, 1.0)
                .unwrap();
            (y[0], dp.switches())
        };
        let (crossed, none) = run(false);
        let (landed, switches) = run(true);
        assert_eq!(none, 0);
        assert_eq!(switches, 1, "one kink, one step taken again");
        let e = exact(1.0, at);
        assert!((landed - e).abs() <= 1e-15, "{landed} vs {e}");
        assert!(
            (crossed - e).abs() > 1e3 * (landed - e).abs(),
            "{crossed} vs {e}"
        );
    }

    #[test]
    fn a_reported_stiffness_caps_the_step_at_the_methods_damping_range() {
        // k = 1000: DOPRI5's steps are capped at STABLE_STEP / k = 2 ms, so
        // 0.2 s takes at least 100 steps, none rejected for instability;
        // unreported, the loose tolerance lets the controller probe the
        // stability limit (3.3 ms), where steps are rejected.
        let run = |report| {
            let mut sys = Stiff { k: 1000.0, report };
            let mut dp = Dopri5::new(1);
            let mut y = [1.0];
            dp.advance(&mut sys, &tol(1e-2, 0.05), 0.0, &mut y, 0.2)
                .unwrap();
            dp.counts()
        };
        let (accepted, rejected) = run(true);
        assert!(accepted >= 100, "{accepted}");
        assert_eq!(rejected, 0);
        let (_, rejected_unreported) = run(false);
        assert!(rejected_unreported > 0, "{rejected_unreported}");
    }
}
