//! Adaptive integration with error control: Dormand-Prince 5(4).
//!
//! The explicit Runge-Kutta pair of Dormand and Prince (1980), as tabulated
//! in Hairer, Norsett and Wanner, *Solving Ordinary Differential Equations
//! I*, 2nd ed., sec. II.5, Table 5.2: seven stages k_1 .. k_7 with
//!
//! ```text
//! k_i     = f(t + c_i h, y + h sum_{j<i} a_ij k_j)
//! y_{n+1} = y_n + h sum_i b_i k_i          (order 5; b = a_7j, so k_7 = f(t+h, y_{n+1}))
//! err     = h sum_i (b_i - b*_i) k_i       (b*: the embedded order-4 solution)
//! ```
//!
//! The last stage is the first of the next step ("first same as last"), so an
//! accepted step costs six evaluations. A step is accepted when the scaled
//! error norm (HNW eq. II.4.11)
//!
//! ```text
//! ||err|| = sqrt( 1/N sum_i (err_i / sc_i)^2 ),   sc_i = atol + rtol max(|y_n,i|, |y_n+1,i|)
//! ```
//!
//! is at most 1, and the next step is h (0.9 / ||err||)^(1/5), limited to a
//! factor between 0.2 and 5 (not above 1 right after a rejection), HNW
//! eq. II.4.13.
//!
//! # Communication points
//!
//! [`AdaptiveIntegrator::advance`] integrates over one communication step
//! \[t, t + h\] and lands exactly on t + h (the last step is shortened to
//! reach it; a last step that would fall within [`LANDING_SNAP`] of it is
//! stretched onto it instead of leaving a sliver), starting afresh with the
//! largest step `h_max` (or the call's length, if shorter).
//! [`AdaptiveIntegrator::advance_from`] starts instead from the step the
//! controller proposed at the end of the previous call, and writes back the
//! proposal for the next ([`StepProposal`]; the rule is in
//! [`step_control`](super::step_control)'s module doc): the step carried
//! over, as integrators for a single long run do. The proposal is the
//! caller's state, passed in and out; the integrator itself has no memory
//! between calls, so an FMU state that holds the time, y and the proposal
//! continues bit for bit, and the same communication points
//! from the same proposal give the same result.
//!
//! Starting every call afresh at `h_max` costs rejections at 10 ms
//! communication steps: the first step of each call is too long for the
//! error the previous call's steps had found. Carrying the proposal over
//! (the fish does, `Fish`'s advance) roughly halved the rejected steps and
//! cut the evaluations per simulated second by 5 to 22 % at the step
//! study's settings with comparable errors (examples/step_study.rs: DOPRI5
//! at `max_step` 10 ms and rtol 1e-5, 254 steps per second of which 111
//! rejected and 2 193 evaluations afresh, 262 (26 rejected) and 1 731
//! carried; ROS34PW2 at rtol 1e-4 and 1 Hz, 420 (155) and 2 143 afresh,
//! 418 (62) and 1 862 carried). (An earlier measurement, at rtol 1e-6 and
//! the old 15 ms `max_step`, had found 8 % fewer attempted steps, then
//! judged not worth a second thing to save with the state.)

use super::integrator::OdeSystem;
pub use super::step_control::{
    AdaptiveError, AdaptiveIntegrator, LANDING_SNAP, StepProposal, Tolerances,
};
use super::step_control::{EmbeddedMethod, StepCounts, Switching};

/// Butcher tableau of DOPRI5 (HNW Table II.5.2).
mod tableau {
    pub const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
    pub const A2: [f64; 1] = [1.0 / 5.0];
    pub const A3: [f64; 2] = [3.0 / 40.0, 9.0 / 40.0];
    pub const A4: [f64; 3] = [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0];
    pub const A5: [f64; 4] = [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
    ];
    pub const A6: [f64; 5] = [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
    ];
    /// The fifth-order weights b_i (= a_7i; b_2 = b_7 = 0).
    pub const B: [f64; 6] = [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ];
    /// b_i - b*_i, the error weights (HNW Table 5.2, last line).
    pub const E: [f64; 7] = [
        71.0 / 57600.0,
        0.0,
        -71.0 / 16695.0,
        71.0 / 1920.0,
        -17253.0 / 339200.0,
        22.0 / 525.0,
        -1.0 / 40.0,
    ];
}

/// `out = sum_j w_j k_j` over the weights `w` and the first `w.len()`
/// stages `k`, accumulated in the order of j for every element.
fn weighted_sum(out: &mut [f64], w: &[f64], k: &[Vec<f64>]) {
    for (o, &k0) in out.iter_mut().zip(&k[0]) {
        *o = w[0] * k0;
    }
    for (wj, kj) in w.iter().zip(k).skip(1) {
        for (o, &x) in out.iter_mut().zip(kj) {
            *o += wj * x;
        }
    }
}

/// Dormand-Prince 5(4) with its scratch allocated once (no allocation per
/// step as long as the state length stays [`Dopri5::dim`]).
#[derive(Debug, Clone)]
pub struct Dopri5 {
    k: [Vec<f64>; 7],
    /// Stage states, then the new state.
    tmp: Vec<f64>,
    /// The error estimate h^-1 (y5 - y4) of an attempt.
    err: Vec<f64>,
    /// The state at the start of a call, restored on error.
    start: Vec<f64>,
    /// Accepted and rejected steps since creation (for studies and tests).
    counts: StepCounts,
    /// The system's switching functions at the ends of a step.
    switching: Switching,
}

impl Dopri5 {
    /// An integrator for states of length `n`.
    pub fn new(n: usize) -> Self {
        Self {
            k: std::array::from_fn(|_| vec![0.0; n]),
            tmp: vec![0.0; n],
            err: vec![0.0; n],
            start: vec![0.0; n],
            counts: StepCounts::default(),
            switching: Switching::default(),
        }
    }

    /// The state length the scratch is sized for.
    pub fn dim(&self) -> usize {
        self.tmp.len()
    }

    /// Accepted and rejected steps so far.
    pub fn counts(&self) -> (u64, u64) {
        (self.counts.accepted, self.counts.rejected)
    }

    /// Steps taken again to end on a switch of the system so far
    /// ([`StepCounts::switches`]).
    pub fn switches(&self) -> u64 {
        self.counts.switches
    }
}

/// DOPRI5 under the shared step control: k_1 = f(t, y) once per call, then
/// first same as last.
impl<S: OdeSystem> EmbeddedMethod<S> for Dopri5 {
    /// The error estimate is O(h^5).
    const EXPONENT: f64 = -0.2;

    /// R(-2) = 1 - 2 + 2 - 4/3 + 2/3 - 4/15 + 8/75 = 0.17 (R(z) = sum_k
    /// z^k / k! to k = 5, plus z^6 / 600: HNW sec. IV.2); the real
    /// stability interval ends at about -3.3.
    const STABLE_STEP: f64 = 2.0;

    fn begin(&mut self, sys: &mut S, t: f64, y: &[f64]) -> Result<(), AdaptiveError<S::Error>> {
        sys.derivative(t, y, &mut self.k[0])
            .map_err(AdaptiveError::System)
    }

    /// One attempted step from (t, y) to `t_next` = t + h with k_1 = f(t, y)
    /// in `k[0]`: the fifth-order result in `tmp`, k_7 in `k[6]`; returns the
    /// scaled error norm (infinite if a stage or the result is not finite).
    /// The stages with c = 1 are evaluated at `t_next` itself, so the last
    /// stage of a call is at exactly the call's end time.
    fn attempt(
        &mut self,
        sys: &mut S,
        tol: &Tolerances,
        t: f64,
        t_next: f64,
        y: &[f64],
        h: f64,
    ) -> Result<f64, AdaptiveError<S::Error>> {
        use tableau::*;
        let rows: [&[f64]; 6] = [&A2, &A3, &A4, &A5, &A6, &B];
        for (s, row) in rows.iter().enumerate() {
            let stage = s + 1;
            // tmp = y + h sum_j a_j k_j, the sum taken over j for the whole
            // vector at once (the same operations in the same order as
            // element by element, without an index per element and stage).
            let (ks, _) = self.k.split_at(stage);
            weighted_sum(&mut self.tmp, row, ks);
            for (t, &yi) in self.tmp.iter_mut().zip(y) {
                *t = yi + h * *t;
            }
            if self.tmp.iter().any(|v| !v.is_finite()) {
                return Ok(f64::INFINITY);
            }
            let t_stage = if C[stage] == 1.0 {
                t_next
            } else {
                t + C[stage] * h
            };
            sys.derivative(t_stage, &self.tmp, &mut self.k[stage])
                .map_err(AdaptiveError::System)?;
        }
        // tmp now holds y_{n+1} (the B row) and k[6] = f(t + h, y_{n+1}).
        weighted_sum(&mut self.err, &E, &self.k);
        let mut sum = 0.0;
        for ((&e, &yi), &yn) in self.err.iter().zip(y).zip(&self.tmp) {
            let sc = tol.atol + tol.rtol * yi.abs().max(yn.abs());
            let r = h * e / sc;
            sum += r * r;
        }
        let norm = (sum / y.len().max(1) as f64).sqrt();
        Ok(norm)
    }

    /// y <- the fifth-order result; k_7 = f(t_next, y_new) is the next k_1.
    fn accept(&mut self, y: &mut [f64]) {
        y.copy_from_slice(&self.tmp);
        self.k.swap(0, 6);
    }

    fn counts_mut(&mut self) -> &mut StepCounts {
        &mut self.counts
    }

    fn start_mut(&mut self) -> &mut Vec<f64> {
        &mut self.start
    }

    fn size_for(&mut self, _sys: &S, n: usize) {
        if self.dim() != n {
            *self = Self::new(n);
        }
    }

    /// The last stage of an attempt is f(t_next, y_next): the step control
    /// reads the switching functions there.
    fn switching_mut(&mut self) -> Option<&mut Switching> {
        Some(&mut self.switching)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::test_support::{Decay, Failing, Oscillator, ode};
    use std::cell::Cell;

    /// y' = p(t), a polynomial of degree `deg` with unit coefficients.
    fn quadrature(deg: i32) -> impl OdeSystem<Error = std::convert::Infallible> {
        ode(move |t, _, dy| dy[0] = (0..=deg).map(|k| t.powi(k)).sum())
    }

    fn tol(rtol: f64, h_max: f64) -> Tolerances {
        Tolerances {
            rtol,
            atol: rtol,
            h_max,
            max_steps: 1_000_000,
        }
    }

    #[test]
    fn tableau_satisfies_the_order_conditions() {
        use tableau::*;
        // Row sums equal the nodes (sum_j a_ij = c_i), the quadrature
        // conditions sum b_i c_i^(k-1) = 1/k hold for k = 1..5 (order 5;
        // HNW Table II.2.2), the error weights sum to 0 (b* is also
        // consistent), and b* = b - e is exact to k = 4 only.
        let rows: [&[f64]; 6] = [&A2, &A3, &A4, &A5, &A6, &B];
        for (i, row) in rows.iter().enumerate() {
            let sum: f64 = row.iter().sum();
            assert!((sum - C[i + 1]).abs() < 1e-14, "row {}: {sum}", i + 2);
        }
        let b: Vec<f64> = B.iter().copied().chain([0.0]).collect();
        let b_star: Vec<f64> = b.iter().zip(&E).map(|(b, e)| b - e).collect();
        let moment =
            |w: &[f64], k: i32| -> f64 { w.iter().zip(&C).map(|(w, c)| w * c.powi(k - 1)).sum() };
        for k in 1..=5 {
            assert!((moment(&b, k) - 1.0 / k as f64).abs() < 1e-14, "b, k = {k}");
        }
        for k in 1..=4 {
            assert!(
                (moment(&b_star, k) - 1.0 / k as f64).abs() < 1e-14,
                "b*, k = {k}"
            );
        }
        assert!((moment(&b_star, 5) - 0.2).abs() > 1e-4);
        // The condition sum b_i a_ij c_j = 1/6 (order 3, the first that
        // involves A): a check on the tableau's entries themselves.
        let a: [&[f64]; 7] = [&[], &A2, &A3, &A4, &A5, &A6, &B];
        let bac: f64 = (0..7)
            .map(|i| b[i] * a[i].iter().zip(&C).map(|(aij, cj)| aij * cj).sum::<f64>())
            .sum();
        assert!((bac - 1.0 / 6.0).abs() < 1e-14, "{bac}");
    }

    #[test]
    fn polynomial_integrands_are_exact_in_one_step() {
        // For y' = p(t) a Runge-Kutta step is the quadrature rule (b, c),
        // exact for degree <= 4 (the conditions above, k <= 5); b* is exact
        // for degree <= 3. So at degree 3 the error estimate is rounding and
        // one step covers [0, 1]; at degree 4 the estimate is not zero (a
        // loose tolerance accepts it) but the result is still exact.
        let exact = |deg: i32| (0..=deg).map(|k| 1.0 / (k + 1) as f64).sum::<f64>();
        for (deg, rtol) in [(3, 1e-10), (4, 1.0)] {
            let mut dp = Dopri5::new(1);
            let mut y = [0.0];
            let t = dp
                .advance(&mut quadrature(deg), &tol(rtol, 1.0), 0.0, &mut y, 1.0)
                .unwrap();
            assert_eq!(t, 1.0);
            assert!(
                (y[0] - exact(deg)).abs() < 8.0 * f64::EPSILON,
                "degree {deg}: {}",
                y[0]
            );
            assert_eq!(dp.counts(), (1, 0), "degree {deg}");
        }
    }

    #[test]
    fn global_error_follows_the_tolerance() {
        // For an order-5 pair controlled on the order-4 estimate the global
        // error scales about as tol (HNW sec. II.4, "tolerance
        // proportionality"): over 10 periods of the oscillator it is about
        // 2 to 3 tol per period (measured 29, 23 and 21 tol), so it stays
        // below 50 tol and falls at least 50x per 100x of tolerance.
        let w = 2.0;
        let err = |rtol: f64| {
            let mut dp = Dopri5::new(2);
            let mut y = [1.0, 0.0];
            let t_end = 10.0 * std::f64::consts::PI;
            dp.advance(&mut Oscillator { w }, &tol(rtol, 1.0), 0.0, &mut y, t_end)
                .unwrap();
            let exact = [(w * t_end).cos(), -w * (w * t_end).sin()];
            (y[0] - exact[0]).hypot((y[1] - exact[1]) / w)
        };
        let errs: Vec<f64> = [1e-4, 1e-6, 1e-8].iter().map(|&r| err(r)).collect();
        for (e, r) in errs.iter().zip([1e-4, 1e-6, 1e-8]) {
            assert!(*e < 50.0 * r, "rtol {r}: error {e}");
        }
        assert!(
            errs[0] / errs[1] > 50.0 && errs[1] / errs[2] > 50.0,
            "{errs:?}"
        );
    }

    #[test]
    fn an_accepted_step_costs_six_evaluations() {
        // First same as last: 7 stages, the 7th is the next step's 1st; one
        // evaluation starts each call. Decay with a loose tolerance and
        // h_max = 0.1 accepts every step: 10 steps over 1 s.
        let mut sys = Decay {
            lambda: -1.0,
            evals: 0,
        };
        let mut dp = Dopri5::new(1);
        let mut y = [1.0];
        dp.advance(&mut sys, &tol(1e-3, 0.1), 0.0, &mut y, 1.0)
            .unwrap();
        assert_eq!(dp.counts(), (10, 0));
        assert_eq!(sys.evals, 1 + 6 * 10);
        assert!((y[0] - (-1.0_f64).exp()).abs() < 1e-6);
    }

    #[test]
    fn stiff_decay_is_kept_stable_by_the_step_control() {
        // lambda = -1e4: DOPRI5's real stability limit is about 3.3 / 1e4,
        // so steps near h_max = 0.1 would explode; the control keeps them
        // near the limit (the mean step ends between 0.5 and 1.2 times
        // 3.3e-4) and the
        // solution decays (exact value 0 to 1e-4000).
        let mut sys = Decay {
            lambda: -1.0e4,
            evals: 0,
        };
        let mut dp = Dopri5::new(1);
        let mut y = [1.0];
        dp.advance(&mut sys, &tol(1e-6, 0.1), 0.0, &mut y, 1.0)
            .unwrap();
        let (acc, rej) = dp.counts();
        let mean_step = 1.0 / acc as f64;
        assert!(y[0].abs() < 1e-6, "{}", y[0]);
        assert!(
            mean_step > 3.3e-4 / 2.0 && mean_step < 3.3e-4 * 1.2,
            "{mean_step}"
        );
        assert!(rej < acc, "{acc} accepted, {rej} rejected");
    }

    #[test]
    fn lands_exactly_and_splits_agree_to_the_tolerance() {
        // Each call's last stage is evaluated at exactly its end time, the
        // state the output refresh then sees; splits change the result only
        // at the level of the tolerance (rtol 1e-8 over 2 s: within 1e-7).
        let run = |dp: &mut Dopri5, splits: &[f64]| {
            let mut y = [1.0, 0.0];
            // The oscillator y'' = -9 y, recording the time of its last
            // evaluation.
            let last = Cell::new(0.0);
            let mut sys = ode(|t, y, dy| {
                last.set(t);
                dy[0] = y[1];
                dy[1] = -9.0 * y[0];
            });
            for w in splits.windows(2) {
                let end = w[0] + (w[1] - w[0]);
                dp.advance(&mut sys, &tol(1e-8, 0.05), w[0], &mut y, w[1] - w[0])
                    .unwrap();
                assert_eq!(last.get().to_bits(), end.to_bits(), "call ending at {end}");
            }
            y
        };
        let one = run(&mut Dopri5::new(2), &[0.0, 2.0]);
        let many = run(&mut Dopri5::new(2), &[0.0, 0.001, 0.3337, 0.5, 1.999, 2.0]);
        for i in 0..2 {
            assert!((one[i] - many[i]).abs() < 1e-7, "{one:?} vs {many:?}");
        }
        // No memory between calls: an integrator that has just integrated
        // something else gives the bits of a fresh one.
        let fresh = run(&mut Dopri5::new(2), &[0.0, 0.7, 2.0]);
        let mut used = Dopri5::new(2);
        let mut other = [0.3, -2.0];
        used.advance(
            &mut Oscillator { w: 7.0 },
            &tol(1e-4, 0.5),
            5.0,
            &mut other,
            1.3,
        )
        .unwrap();
        assert_eq!(
            run(&mut used, &[0.0, 0.7, 2.0]).map(f64::to_bits),
            fresh.map(f64::to_bits)
        );
    }

    #[test]
    fn a_carried_proposal_saves_rejections_and_is_all_there_is_to_save() {
        // The oscillator y'' = -2500 y (period 0.126 s) at rtol 1e-6 takes
        // steps of about 5 ms; h_max = 0.05 and 20 calls of 0.1 s. Afresh,
        // every call starts at h_max, ten times too long, and is rejected
        // at least once on the way down (a rejection shrinks the step by
        // 5x at most); carried, only the first call is. Measured: 434
        // accepted (104 rejected) afresh, 435 (69) carried.
        let sys = || Oscillator { w: 50.0 };
        let t = tol(1e-6, 0.05);
        let run = |carry: bool| {
            let mut dp = Dopri5::new(2);
            let mut y = [1.0, 0.0];
            let mut proposal = None;
            for k in 0..20 {
                if !carry {
                    proposal = None;
                }
                dp.advance_from(&mut sys(), &t, k as f64 * 0.1, &mut y, 0.1, &mut proposal)
                    .unwrap();
            }
            (dp.counts(), y, proposal)
        };
        let ((acc_fresh, rej_fresh), y_fresh, _) = run(false);
        let ((acc, rej), y, proposal) = run(true);
        eprintln!("afresh {acc_fresh} ({rej_fresh}), carried {acc} ({rej}), {proposal:?}");
        assert!(rej + 19 <= rej_fresh, "{rej} vs {rej_fresh}");
        assert!(
            acc.abs_diff(acc_fresh) <= acc_fresh / 20,
            "{acc} vs {acc_fresh}"
        );
        // Both are accurate to the tolerance (the exact solution is
        // cos(50 t); the global error over 2 s, 16 periods, is tens of
        // rtol as in global_error_follows_the_tolerance).
        let exact = (50.0_f64 * 2.0).cos();
        assert!((y[0] - exact).abs() < 1e-4 && (y_fresh[0] - exact).abs() < 1e-4);
        // The proposal is a step the controller can take, below h_max.
        let p = proposal.expect("written back");
        assert!(p > 0.0 && p < 0.05, "{p}");
        // A fresh integrator given the state and the proposal continues
        // bit for bit as the one that made them.
        let mut a = Dopri5::new(2);
        let mut ya = [1.0, 0.0];
        let mut pa = None;
        a.advance_from(&mut sys(), &t, 0.0, &mut ya, 0.1, &mut pa)
            .unwrap();
        let (mut yb, mut pb) = (ya, pa);
        a.advance_from(&mut sys(), &t, 0.1, &mut ya, 0.1, &mut pa)
            .unwrap();
        Dopri5::new(2)
            .advance_from(&mut sys(), &t, 0.1, &mut yb, 0.1, &mut pb)
            .unwrap();
        assert_eq!(ya.map(f64::to_bits), yb.map(f64::to_bits));
        assert_eq!(pa.map(f64::to_bits), pb.map(f64::to_bits));
        // A proposal that is not finite or not positive, or above h_max,
        // starts at h_max: as None.
        for bad in [f64::NAN, f64::INFINITY, -1.0, 0.0, 1.0] {
            let mut yc = [1.0, 0.0];
            let mut pc = Some(bad);
            Dopri5::new(2)
                .advance_from(&mut sys(), &t, 0.0, &mut yc, 0.1, &mut pc)
                .unwrap();
            let mut yd = [1.0, 0.0];
            let mut pd = None;
            Dopri5::new(2)
                .advance_from(&mut sys(), &t, 0.0, &mut yd, 0.1, &mut pd)
                .unwrap();
            assert_eq!(yc.map(f64::to_bits), yd.map(f64::to_bits), "{bad}");
            assert_eq!(pc.map(f64::to_bits), pd.map(f64::to_bits), "{bad}");
        }
    }

    #[test]
    fn errors_leave_the_state_untouched() {
        for fail_at in [1, 2, 9, 20] {
            let mut dp = Dopri5::new(2);
            let mut y = [1.0, 0.5];
            // The step proposal too is as it was.
            let mut proposal = Some(0.0123);
            let r = dp.advance_from(
                &mut Failing { evals: 0, fail_at },
                &tol(1e-6, 0.1),
                0.0,
                &mut y,
                1.0,
                &mut proposal,
            );
            assert_eq!(r, Err(AdaptiveError::System("flagged")));
            assert_eq!(y, [1.0, 0.5]);
            assert_eq!(proposal, Some(0.0123));
        }
    }

    #[test]
    fn blow_up_and_a_spent_budget_fail_cleanly() {
        // y' = y^2, y(0) = 1: y = 1/(1 - t) is infinite at t = 1. The steps
        // shrink toward t = 1 until the step underflows: an error, with y
        // as it was.
        let mut dp = Dopri5::new(1);
        let mut y = [1.0];
        // y' = y^2: from y(0) = 1, y = 1/(1 - t) blows up at t = 1.
        let mut blow_up = ode(|_, y, dy| dy[0] = y[0] * y[0]);
        let r = dp.advance(&mut blow_up, &tol(1e-6, 0.1), 0.0, &mut y, 2.0);
        match r {
            Err(AdaptiveError::StepSizeTooSmall { t, h }) => {
                assert!((t - 1.0).abs() < 1e-3, "t = {t}");
                assert!(h < 1e-3, "h = {h}");
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(y, [1.0]);
        // A budget of 3 attempts cannot cover 1 s at h_max = 0.1.
        let mut sys = Decay {
            lambda: -1.0,
            evals: 0,
        };
        let tight = Tolerances {
            max_steps: 3,
            ..tol(1e-6, 0.1)
        };
        let r = dp.advance(&mut sys, &tight, 0.0, &mut y, 1.0);
        match r {
            Err(AdaptiveError::TooManySteps { t, attempts }) => {
                assert_eq!(attempts, 3);
                assert!((t - 0.3).abs() < 1e-12, "t = {t}");
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(y, [1.0]);
    }

    #[test]
    fn degenerate_arguments_do_not_hang() {
        let mut dp = Dopri5::new(1);
        let mut sys = Decay {
            lambda: -1.0,
            evals: 0,
        };
        let mut y = [1.0];
        for h in [0.0, -1.0, f64::NAN] {
            assert_eq!(
                dp.advance(&mut sys, &tol(1e-6, 0.1), 2.0, &mut y, h),
                Ok(2.0)
            );
        }
        assert_eq!(sys.evals, 0);
        // A non-positive h_max means no limit; a longer state resizes.
        let mut y2 = [1.0, 0.0];
        dp.advance(
            &mut Oscillator { w: 1.0 },
            &tol(1e-6, 0.0),
            0.0,
            &mut y2,
            1.0,
        )
        .unwrap();
        assert_eq!(dp.dim(), 2);
        assert!((y2[0] - 1.0_f64.cos()).abs() < 1e-5);
        // A NaN or infinite start or end time: an error at once, never a
        // hang, and no evaluation.
        let before = sys.evals;
        for (t, h) in [(f64::NAN, 1.0), (f64::INFINITY, 1.0), (0.0, f64::INFINITY)] {
            let r = dp.advance(&mut sys, &tol(1e-6, 0.1), t, &mut y, h);
            assert!(
                matches!(r, Err(AdaptiveError::StepSizeTooSmall { .. })),
                "{r:?}"
            );
        }
        assert_eq!(sys.evals, before);
        assert_eq!(y, [1.0]);
    }
}
