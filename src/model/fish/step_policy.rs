//! How far one advance may go, and how tightly the adaptive integrator
//! works: its tolerances and its step budget. One call, [`plan`], decides
//! before any work whether an advance is taken and with which integrator;
//! every integrator goes through it, and the FMU maps its refusal to
//! fmi2Discard.

use crate::model::integration::adaptive::Tolerances;
use crate::model::physics::params::Params;

/// The adaptive integrator's absolute tolerance is the relative one times
/// this scale (a choice, not from a source) \[state units: m, rad, m/s, rad/s\]: errors below a
/// micrometre or microradian per unit of rtol / 1e-3 count as noise on states
/// that pass through zero (sway, roll, joint rates).
pub const ABSOLUTE_TOLERANCE_SCALE: f64 = 1e-3;

/// The smallest relative tolerance of the adaptive integrator: 1e-12 is
/// about 4 500 ulps, below which its error estimate is rounding.
pub const MIN_TOLERANCE: f64 = 1e-12;

/// The largest relative tolerance of the adaptive integrator (1 %).
pub const MAX_TOLERANCE: f64 = 1e-2;

/// The most internal steps one advance may take, however long: fixed RK4
/// steps of `internal_step` (10^4 s at the default 1 ms, minutes of
/// computing), or attempted adaptive steps. A longer advance is refused
/// before any work instead of running for hours or, for steps like 1e300 s,
/// forever; the caller may retry with a shorter step.
pub const MAX_INTERNAL_STEPS: u64 = 10_000_000;

/// The unit of the adaptive integrator's step budget \[s\]: 15 ms (the
/// default `max_step` before the data-sheet servo), or `max_step` itself
/// where it is smaller (as the default 10 ms is).
pub const BUDGET_SPAN: f64 = 0.015;

/// Attempted steps one advance may take per [`BUDGET_SPAN`] of its length.
/// Measured over 2 s from rest at max_step 15 ms: 2.8 per span at the
/// defaults and rtol 1e-6, 32 at the smallest tolerance 1e-12, 64 with
/// roll_damping at its largest, 100 N m s/rad (stiff): 1 000 leaves a
/// margin of 15x over the stiffest of them.
pub const ADAPTIVE_STEPS_PER_SPAN: u64 = 1000;

/// The most spans one advance may cover with the adaptive integrator: as
/// many as keep its budget within [`MAX_INTERNAL_STEPS`] (9 999).
pub const MAX_ADAPTIVE_SPANS: u64 = (MAX_INTERNAL_STEPS - 1000) / ADAPTIVE_STEPS_PER_SPAN;

/// The longest advance \[s\] the adaptive integrator takes in one call:
/// [`MAX_ADAPTIVE_SPANS`] spans of `min(max_step, BUDGET_SPAN)` (100 s at
/// the default max_step of 10 ms; 150 s at max_step 15 ms or more).
pub fn adaptive_step_limit(max_step: f64) -> f64 {
    MAX_ADAPTIVE_SPANS as f64 * max_step.min(BUDGET_SPAN)
}

/// The attempted steps one advance of `h` may take with the adaptive
/// integrator: 1 000 plus [`ADAPTIVE_STEPS_PER_SPAN`] per span of
/// `min(max_step, BUDGET_SPAN)` in `h`; `None` for a call longer than
/// [`MAX_ADAPTIVE_SPANS`] spans ([`adaptive_step_limit`]), which is refused
/// before any work: split it. The work of a call stays in proportion to its
/// length, so a step size that collapses (a stiff or singular
/// configuration) ends a 10 ms call within about 25 ms, and no call runs to
/// the cap unless it asked for that much.
pub fn adaptive_step_budget(h: f64, max_step: f64) -> Option<u64> {
    let spans = (h / max_step.min(BUDGET_SPAN)).ceil();
    // NaN (from a NaN ratio) fails the comparison: refused.
    (spans <= MAX_ADAPTIVE_SPANS as f64)
        .then(|| 1000 + ADAPTIVE_STEPS_PER_SPAN * spans.max(0.0) as u64)
}

/// How one advance is integrated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Plan {
    /// Fixed-step RK4 on the `internal_step` grid (`tolerance` = 0).
    FixedStep {
        /// The internal step \[s\].
        dt: f64,
    },
    /// The adaptive Dormand-Prince 5(4) integrator with these tolerances
    /// and this budget of attempted steps.
    Adaptive(Tolerances),
    /// The adaptive linearly implicit Rosenbrock-W integrator
    /// (`implicit_servos`) with these tolerances and this budget.
    LinearlyImplicit(Tolerances),
    /// The adaptive Dormand-Prince 8(5,3) integrator (`high_order`) with
    /// these tolerances and this budget.
    HighOrder(Tolerances),
}

/// An advance too long for one call; the longest one allowed \[s\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TooLong {
    /// The longest advance one call may take with these parameters \[s\].
    pub limit: f64,
}

/// The plan for one advance of `h` seconds with `params`, or its refusal:
/// with RK4, more than [`MAX_INTERNAL_STEPS`] steps of `internal_step`;
/// with the adaptive integrator, longer than its budget allows
/// ([`adaptive_step_budget`]). A NaN `h` is refused.
pub fn plan(params: &Params, h: f64) -> Result<Plan, TooLong> {
    let rtol = params.tolerance;
    if rtol > 0.0 {
        let max_step = params.max_step;
        let Some(max_steps) = adaptive_step_budget(h, max_step) else {
            return Err(TooLong {
                limit: adaptive_step_limit(max_step),
            });
        };
        let tol = Tolerances {
            rtol,
            atol: rtol * ABSOLUTE_TOLERANCE_SCALE,
            h_max: max_step,
            max_steps,
        };
        Ok(if params.implicit_servos {
            Plan::LinearlyImplicit(tol)
        } else if params.high_order {
            Plan::HighOrder(tol)
        } else {
            Plan::Adaptive(tol)
        })
    } else {
        let dt = params.internal_step;
        let steps = h / dt;
        // NaN (from a NaN h) counts as too many.
        if steps.is_nan() || steps > MAX_INTERNAL_STEPS as f64 {
            return Err(TooLong {
                limit: MAX_INTERNAL_STEPS as f64 * dt,
            });
        }
        Ok(Plan::FixedStep { dt })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fixed_step_advance_may_take_ten_million_internal_steps() {
        let p = Params::RK4_REFERENCE;
        assert_eq!(plan(&p, 1e4), Ok(Plan::FixedStep { dt: 1e-3 }));
        let refused = plan(&p, 1e4 * (1.0 + 1e-9)).unwrap_err();
        assert!((refused.limit - 1e4).abs() < 1e-9, "{refused:?}");
        assert!(plan(&p, f64::NAN).is_err());
        assert!(plan(&p, f64::INFINITY).is_err());
    }

    #[test]
    fn an_adaptive_advance_gets_its_budget_or_is_refused() {
        let p = Params {
            tolerance: 1e-6,
            max_step: 0.003,
            ..Params::DEFAULT
        };
        match plan(&p, 0.01) {
            Ok(Plan::Adaptive(tol)) => {
                // 1 000 plus 1 000 per span begun: 0.01 s is 3 1/3 spans
                // of a max_step of 3 ms, so 4 spans.
                assert_eq!(tol.max_steps, 5000);
                assert_eq!(tol.rtol, 1e-6);
                assert_eq!(tol.atol, 1e-6 * ABSOLUTE_TOLERANCE_SCALE);
                assert_eq!(tol.h_max, p.max_step);
            }
            other => panic!("{other:?}"),
        }
        let refused = plan(&p, 151.0).unwrap_err();
        assert_eq!(refused.limit, adaptive_step_limit(p.max_step));
    }
}
