//! Linearly implicit integration with error control: the Rosenbrock-W
//! method ROS34PW2 with an approximate Jacobian that holds only the stiff
//! part of the system.
//!
//! # The method
//!
//! A Rosenbrock-W method (Steihaug and Wolfbrandt 1979; Hairer and Wanner,
//! *Solving Ordinary Differential Equations II*, 2nd ed., sec. IV.7, eq.
//! (7.4) with the Jacobian replaced by an arbitrary matrix A) takes a step
//! h from (t_n, y_n) in s stages,
//!
//! ```text
//! W k_i   = h f(t_n + alpha_i h, y_n + sum_{j<i} alpha_ij k_j) + h A sum_{j<i} gamma_ij k_j,
//! W       = I - h gamma A,                   alpha_i = sum_{j<i} alpha_ij
//! y_{n+1} = y_n + sum_i b_i k_i              (order 3)
//! err     = sum_i (b_i - bhat_i) k_i         (bhat: the embedded order-2 solution)
//! ```
//!
//! Its order conditions hold for *any* A (that is what makes it a
//! W-method), so A need not be the Jacobian: the order is that of the
//! tableau, and A only decides the stability. With A the Jacobian's stiff
//! part, the stiff modes are damped as by an L-stable implicit method and
//! the rest is integrated as by an explicit one. A time-dependent f is
//! treated as autonomous with t a state whose column of A is zero, so no
//! df/dt term appears (again allowed by the W conditions).
//!
//! The coefficients are those of ROS34PW2 of Rang and Angermann, "New
//! Rosenbrock W-methods of order 3 for partial differential algebraic
//! equations of index 1", *BIT Numerical Mathematics* 45 (2005) 761-787,
//! Table 2 (s = 4 stages, W-order 3, embedded order 2, gamma =
//! 0.435866521508459, L-stable, stiffly accurate: b_i = alpha_4i +
//! gamma_4i). Each attempted step costs 4 evaluations of f (the first at
//! y_n, shared by the retries of a rejected step) and one factorization of
//! W; the unit tests check the order conditions on the tableau.
//!
//! # Column-sparse A
//!
//! The approximate Jacobian is given by its few non-zero columns
//! ([`ColumnJacobian`]): the indices C and the columns A\[:, C\]. Then
//! W x = r needs only an m x m solve (m = |C|): from x = r + h gamma A x,
//!
//! ```text
//! (I - h gamma A_CC) x_C = r_C,     x = r + h gamma A[:, C] x_C,
//! ```
//!
//! (A_CC: the rows C of those columns), by LU with partial pivoting, and
//! A v = A\[:, C\] v_C. For the fish C is the joints' rates (m = n), and
//! A holds the friction torque's slope mapped through M^-1 (see
//! `implicit.rs`).
//!
//! # Step control and communication points
//!
//! As [`Dopri5`](super::adaptive::Dopri5): the scaled RMS norm of err with
//! sc_i = atol + rtol max(|y_n,i|, |y_n+1,i|), a step accepted when it is
//! at most 1, the next step h (0.9 / ||err||)^(1/3) (1/3: err is O(h^3),
//! the local error of the order-2 solution), limited to factors 0.2 to 5
//! (not above 1 right after a rejection), the last step landing exactly on
//! t + h ([`LANDING_SNAP`](super::step_control::LANDING_SNAP)).
//! [`AdaptiveIntegrator::advance`](super::step_control::AdaptiveIntegrator::advance)
//! starts each call afresh at the largest step;
//! [`AdaptiveIntegrator::advance_from`](super::step_control::AdaptiveIntegrator::advance_from)
//! starts from the caller's
//! [`StepProposal`](super::step_control::StepProposal), the step the
//! controller proposed at the end of the previous call, and writes back
//! the next one (module [`step_control`](super::step_control)). The
//! integrator has no memory between calls: with the proposal saved by the
//! caller along with the state and the time, an FMU state continues bit for
//! bit.

use super::integrator::OdeSystem;
use super::step_control::{AdaptiveError, EmbeddedMethod, StepCounts, Tolerances};
use crate::model::numerics::linalg::{lu_in_place, lu_solve_in_place};

/// A system that provides an approximation A of its Jacobian df/dy whose
/// non-zero entries lie in a few columns.
pub trait ColumnJacobian: OdeSystem {
    /// The number m of columns of A (fixed for the system).
    fn jacobian_columns(&self) -> usize;

    /// Writes A at (t, y): the state index of column c into `cols[c]` and
    /// its entries (one per state) into `a[c N..(c + 1) N]` (N = `y.len()`).
    /// `f` holds f(t, y) on entry (the system may evaluate it again into
    /// `f`, with the same result).
    fn approximate_jacobian(
        &mut self,
        t: f64,
        y: &[f64],
        f: &mut [f64],
        cols: &mut [usize],
        a: &mut [f64],
    ) -> Result<(), Self::Error>;
}

/// The tableau of ROS34PW2 (Rang and Angermann 2005, Table 2), in the
/// notation of the module doc, with the digits as published (more than an
/// f64 holds; the literal rounds to the nearest f64).
#[allow(clippy::excessive_precision)]
mod tableau {
    pub const GAMMA: f64 = 4.358_665_215_084_590_0e-1;
    /// alpha_ij, row i, j < i.
    pub const ALPHA: [[f64; 3]; 4] = [
        [0.0, 0.0, 0.0],
        [8.717_330_430_169_180_1e-1, 0.0, 0.0],
        [8.445_706_001_536_942_3e-1, -1.129_906_423_648_418_5e-1, 0.0],
        [0.0, 0.0, 1.0],
    ];
    /// gamma_ij, row i, j < i (the diagonal is GAMMA).
    pub const GAMMA_IJ: [[f64; 3]; 4] = [
        [0.0, 0.0, 0.0],
        [-8.717_330_430_169_180_1e-1, 0.0, 0.0],
        [-9.033_805_701_304_408_2e-1, 5.418_067_238_809_532_6e-2, 0.0],
        [
            2.421_238_070_609_534_6e-1,
            -1.223_250_583_904_514_7,
            5.452_602_553_351_021_4e-1,
        ],
    ];
    /// The order-3 weights b_i.
    pub const B: [f64; 4] = [
        2.421_238_070_609_534_6e-1,
        -1.223_250_583_904_514_7,
        1.545_260_255_335_102_0,
        4.358_665_215_084_590_0e-1,
    ];
    /// The embedded order-2 weights bhat_i.
    pub const B_HAT: [f64; 4] = [
        3.781_090_314_581_936_9e-1,
        -9.604_229_221_242_317_8e-2,
        5.0e-1,
        2.179_332_607_542_295_0e-1,
    ];
    /// alpha_i = sum_j alpha_ij (the stage times; alpha_4 = 1 exactly).
    pub fn alpha(i: usize) -> f64 {
        ALPHA[i].iter().sum()
    }
}

/// ROS34PW2 with its scratch allocated once (no allocation per step as
/// long as the state length and the number of Jacobian columns stay).
#[derive(Debug, Clone)]
pub struct RosenbrockW {
    k: [Vec<f64>; 4],
    /// f(t_n, y_n), shared by the attempts of one step.
    f0: Vec<f64>,
    /// Stage states, then the new state.
    tmp: Vec<f64>,
    /// Stage derivatives.
    fi: Vec<f64>,
    /// The state indices of A's columns and the columns (N each).
    cols: Vec<usize>,
    a: Vec<f64>,
    /// LU factors of I - h gamma A_CC (m x m, row-major) and the pivots.
    lu: Vec<f64>,
    piv: Vec<usize>,
    /// The C part of a solve.
    xc: Vec<f64>,
    /// The state at the start of a call, restored on error.
    start: Vec<f64>,
    /// f(t_n, y_n) and A are due at the start of the next attempt (after
    /// an accepted step, or at the start of a call).
    fresh: bool,
    counts: StepCounts,
}

impl RosenbrockW {
    /// An integrator for states of length `n` and `m` Jacobian columns.
    pub fn new(n: usize, m: usize) -> Self {
        Self {
            k: std::array::from_fn(|_| vec![0.0; n]),
            f0: vec![0.0; n],
            tmp: vec![0.0; n],
            fi: vec![0.0; n],
            cols: vec![0; m],
            a: vec![0.0; n * m],
            lu: vec![0.0; m * m],
            piv: vec![0; m],
            xc: vec![0.0; m],
            start: vec![0.0; n],
            fresh: true,
            counts: StepCounts::default(),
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
}

/// ROS34PW2 under the shared step control: f(t_n, y_n) and A once per
/// step, shared by its attempts.
impl<S: ColumnJacobian> EmbeddedMethod<S> for RosenbrockW {
    /// The error estimate is O(h^3).
    const EXPONENT: f64 = -1.0 / 3.0;

    fn begin(&mut self, _sys: &mut S, _t: f64, _y: &[f64]) -> Result<(), AdaptiveError<S::Error>> {
        self.fresh = true;
        Ok(())
    }

    /// One attempted step from (t, y) to `t_next` = t + h (f(t, y) into
    /// `f0` and A into `cols`/`a` first, when they are due): the order-3 result in `tmp`; returns the
    /// scaled error norm (infinite if a stage is not finite or W singular).
    fn attempt(
        &mut self,
        sys: &mut S,
        tol: &Tolerances,
        t: f64,
        t_next: f64,
        y: &[f64],
        h: f64,
    ) -> Result<f64, AdaptiveError<S::Error>> {
        if self.fresh {
            sys.derivative(t, y, &mut self.f0)
                .map_err(AdaptiveError::System)?;
            sys.approximate_jacobian(t, y, &mut self.f0, &mut self.cols, &mut self.a)
                .map_err(AdaptiveError::System)?;
            self.fresh = false;
        }
        use tableau::*;
        let n = y.len();
        let m = self.cols.len();
        let hg = h * GAMMA;
        // I - h gamma A_CC, row r = state cols[r], column c.
        for r in 0..m {
            for c in 0..m {
                let identity = if r == c { 1.0 } else { 0.0 };
                self.lu[r * m + c] = identity - hg * self.a[c * n + self.cols[r]];
            }
        }
        if !lu_in_place(&mut self.lu, &mut self.piv, m) {
            return Ok(f64::INFINITY);
        }
        for i in 0..4 {
            let (done, rest) = self.k.split_at_mut(i);
            let ki = &mut rest[0];
            // The stage derivative f(t + alpha_i h, Y_i).
            let fi: &[f64] = if i == 0 {
                &self.f0
            } else {
                for (s, (out, &yi)) in self.tmp.iter_mut().zip(y).enumerate() {
                    let mut acc = yi;
                    for (j, kj) in done.iter().enumerate() {
                        acc += ALPHA[i][j] * kj[s];
                    }
                    *out = acc;
                }
                if self.tmp.iter().any(|v| !v.is_finite()) {
                    return Ok(f64::INFINITY);
                }
                let a_i = alpha(i);
                let t_stage = if a_i == 1.0 { t_next } else { t + a_i * h };
                sys.derivative(t_stage, &self.tmp, &mut self.fi)
                    .map_err(AdaptiveError::System)?;
                &self.fi
            };
            // r = h f_i + h A sum_{j<i} gamma_ij k_j (only the C entries of
            // the sum meet A's columns).
            for (out, &f) in ki.iter_mut().zip(fi) {
                *out = h * f;
            }
            for c in 0..m {
                let idx = self.cols[c];
                let mut v = 0.0;
                for (j, kj) in done.iter().enumerate() {
                    v += GAMMA_IJ[i][j] * kj[idx];
                }
                if v != 0.0 {
                    let col = &self.a[c * n..(c + 1) * n];
                    for (out, &a) in ki.iter_mut().zip(col) {
                        *out += h * a * v;
                    }
                }
            }
            // k_i = W^-1 r: x_C from the m x m solve, x = r + h gamma A x_C.
            for c in 0..m {
                self.xc[c] = ki[self.cols[c]];
            }
            lu_solve_in_place(&self.lu, &self.piv, m, &mut self.xc);
            for c in 0..m {
                let x = self.xc[c];
                if x != 0.0 {
                    let col = &self.a[c * n..(c + 1) * n];
                    for (out, &a) in ki.iter_mut().zip(col) {
                        *out += hg * a * x;
                    }
                }
            }
        }
        let mut sum = 0.0;
        for (s, (out, &yi)) in self.tmp.iter_mut().zip(y).enumerate() {
            let mut acc = yi;
            let mut e = 0.0;
            for (i, ki) in self.k.iter().enumerate() {
                acc += B[i] * ki[s];
                e += (B[i] - B_HAT[i]) * ki[s];
            }
            *out = acc;
            let sc = tol.atol + tol.rtol * yi.abs().max(acc.abs());
            let r = e / sc;
            sum += r * r;
        }
        if self.tmp.iter().any(|v| !v.is_finite()) {
            return Ok(f64::INFINITY);
        }
        let norm = (sum / n.max(1) as f64).sqrt();
        Ok(norm)
    }

    /// y <- the order-3 result; f and A are due at the new state.
    fn accept(&mut self, y: &mut [f64]) {
        y.copy_from_slice(&self.tmp);
        self.fresh = true;
    }

    fn counts_mut(&mut self) -> &mut StepCounts {
        &mut self.counts
    }

    fn start_mut(&mut self) -> &mut Vec<f64> {
        &mut self.start
    }

    /// Keeps the step counts when the scratch is resized.
    fn size_for(&mut self, sys: &S, n: usize) {
        let m = sys.jacobian_columns();
        if self.dim() != n || self.cols.len() != m {
            let counts = self.counts;
            *self = Self::new(n, m);
            self.counts = counts;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::integration::step_control::AdaptiveIntegrator;
    use crate::model::test_support::Failing;

    /// y' = f(t, y) with a fixed column-sparse A (any A: the method's order
    /// does not depend on it); counts its evaluations.
    struct Sys<F> {
        f: F,
        cols: Vec<usize>,
        a: Vec<f64>,
        evals: u64,
    }

    impl<F: FnMut(f64, &[f64], &mut [f64])> OdeSystem for Sys<F> {
        type Error = std::convert::Infallible;
        fn derivative(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Self::Error> {
            self.evals += 1;
            (self.f)(t, y, dy);
            Ok(())
        }
    }

    impl<F: FnMut(f64, &[f64], &mut [f64])> ColumnJacobian for Sys<F> {
        fn jacobian_columns(&self) -> usize {
            self.cols.len()
        }
        fn approximate_jacobian(
            &mut self,
            _: f64,
            _: &[f64],
            _: &mut [f64],
            cols: &mut [usize],
            a: &mut [f64],
        ) -> Result<(), Self::Error> {
            cols.copy_from_slice(&self.cols);
            a.copy_from_slice(&self.a);
            Ok(())
        }
    }

    impl ColumnJacobian for Failing {
        fn jacobian_columns(&self) -> usize {
            1
        }
        fn approximate_jacobian(
            &mut self,
            _: f64,
            _: &[f64],
            _: &mut [f64],
            cols: &mut [usize],
            a: &mut [f64],
        ) -> Result<(), Self::Error> {
            cols[0] = 0;
            a.fill(-1.0);
            Ok(())
        }
    }

    /// The oscillator y0' = y1, y1' = -w^2 y0 + sin(t) (a forcing, so the
    /// stage times matter) with `a` as the approximation of the column of
    /// y1 (the exact one is [1, 0]).
    fn forced_oscillator(w: f64, a: [f64; 2]) -> Sys<impl FnMut(f64, &[f64], &mut [f64])> {
        Sys {
            f: move |t: f64, y: &[f64], dy: &mut [f64]| {
                dy[0] = y[1];
                dy[1] = -w * w * y[0] + t.sin();
            },
            cols: vec![1],
            a: a.to_vec(),
            evals: 0,
        }
    }

    /// Its exact solution from y(0) = (1, 0): y0 = A cos(w t) + B sin(w t)
    /// + sin(t) / (w^2 - 1), with A = 1 and B = -1 / (w (w^2 - 1)).
    fn forced_exact(w: f64, t: f64) -> f64 {
        let d = w * w - 1.0;
        (w * t).cos() - (w * t).sin() / (w * d) + t.sin() / d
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
        // With beta_ij = alpha_ij + gamma_ij, beta_i = sum_j beta_ij: the
        // conditions of a W-method of order 3 (HNW II, sec. IV.7; each must
        // hold for every A, so the explicit ones in alpha alone and the
        // Rosenbrock ones in beta hold separately):
        //   sum b_i = 1, sum b_i alpha_i = 1/2, sum b_i beta_i = 1/2 - gamma,
        //   sum b_i alpha_i^2 = 1/3, sum b_i alpha_ij alpha_j = 1/6,
        //   sum b_i alpha_ij beta_j = sum b_i beta_ij alpha_j = 1/6 - gamma/2,
        //   sum b_i beta_ij beta_j = 1/6 - gamma + gamma^2;
        // the embedded bhat those to order 2 only; stiffly accurate.
        let g = GAMMA;
        let al: Vec<f64> = (0..4).map(alpha).collect();
        let beta = |i: usize, j: usize| {
            ALPHA[i].get(j).copied().unwrap_or(0.0) + GAMMA_IJ[i].get(j).copied().unwrap_or(0.0)
        };
        let be: Vec<f64> = (0..4).map(|i| (0..i).map(|j| beta(i, j)).sum()).collect();
        let sum = |w: &[f64; 4], term: &dyn Fn(usize) -> f64| -> f64 {
            (0..4).map(|i| w[i] * term(i)).sum()
        };
        let inner = |m: &dyn Fn(usize, usize) -> f64, v: &[f64], i: usize| -> f64 {
            (0..i).map(|j| m(i, j) * v[j]).sum()
        };
        let alpha_ij = |i: usize, j: usize| ALPHA[i][j];
        let conditions = |w: &[f64; 4]| -> [f64; 8] {
            [
                sum(w, &|_| 1.0) - 1.0,
                sum(w, &|i| al[i]) - 0.5,
                sum(w, &|i| be[i]) - (0.5 - g),
                sum(w, &|i| al[i] * al[i]) - 1.0 / 3.0,
                sum(w, &|i| inner(&alpha_ij, &al, i)) - 1.0 / 6.0,
                sum(w, &|i| inner(&alpha_ij, &be, i)) - (1.0 / 6.0 - g / 2.0),
                sum(w, &|i| inner(&beta, &al, i)) - (1.0 / 6.0 - g / 2.0),
                sum(w, &|i| inner(&beta, &be, i)) - (1.0 / 6.0 - g + g * g),
            ]
        };
        for (k, c) in conditions(&B).iter().enumerate() {
            assert!(c.abs() < 1e-14, "b, condition {k}: {c}");
        }
        let hat = conditions(&B_HAT);
        for (k, c) in hat[..3].iter().enumerate() {
            assert!(c.abs() < 1e-14, "bhat, condition {k}: {c}");
        }
        assert!(hat[3].abs() > 1e-3, "bhat is of order 2 only: {hat:?}");
        // Stiffly accurate: b_j = beta_4j (j < 4) and b_4 = gamma.
        for (j, b) in B.iter().enumerate() {
            let diagonal = if j == 3 { g } else { 0.0 };
            assert!((b - beta(3, j) - diagonal).abs() < 1e-15, "b_{j}");
        }
        assert_eq!(alpha(3), 1.0);
    }

    /// The global error at t = 2 of the forced oscillator in steps of `h`
    /// (a loose tolerance accepts every step at h_max = h).
    fn global_error(a: [f64; 2], h: f64) -> f64 {
        let w = 3.0;
        let mut sys = forced_oscillator(w, a);
        let mut rw = RosenbrockW::new(2, 1);
        let mut y = [1.0, 0.0];
        rw.advance(&mut sys, &tol(1.0, h), 0.0, &mut y, 2.0)
            .unwrap();
        let steps = (2.0 / h).round() as u64;
        assert_eq!(rw.counts(), (steps, 0), "h = {h}");
        (y[0] - forced_exact(w, 2.0)).abs()
    }

    #[test]
    fn third_order_with_any_approximate_jacobian() {
        // A W-method has its order for any A: the exact column [1, 0], none
        // (the method is then an explicit Runge-Kutta method) and a wrong
        // one. The global error is C h^3 + O(h^4): halving h divides it by
        // 8, an observed order of 3 (+-0.25 allowed for the O(h^4) term at
        // these steps, w h <= 0.15).
        for a in [[1.0, 0.0], [0.0, 0.0], [-2.0, -7.0]] {
            let hs = [0.05, 0.025, 0.0125];
            let e: Vec<f64> = hs.iter().map(|&h| global_error(a, h)).collect();
            for k in 0..2 {
                let p = (e[k] / e[k + 1]).log2();
                assert!(
                    (p - 3.0).abs() < 0.25,
                    "A {a:?}, h {}: order {p} ({e:?})",
                    hs[k]
                );
            }
        }
    }

    #[test]
    fn stiff_decay_is_not_bound_by_a_stability_limit() {
        // y' = lambda y with lambda = -1e4 and A = lambda (lambda h_max =
        // -1000 at h_max = 0.1): the method is L-stable, so its steps are
        // set by accuracy alone. While y is far above atol the embedded
        // solution (not L-stable: err -> -Rhat(-inf) y_n) keeps them short;
        // measured: 121 accepted and 7 rejected steps over 1 s, a mean step
        // of 8 ms, against DOPRI5's stability-bound 3.3e-4 s (`adaptive`
        // tests). Asserted: a mean step above 10x that bound, and the decay
        // (the exact value is 1e-4343).
        let mut sys = Sys {
            f: |_: f64, y: &[f64], dy: &mut [f64]| dy[0] = -1e4 * y[0],
            cols: vec![0],
            a: vec![-1e4],
            evals: 0,
        };
        let mut rw = RosenbrockW::new(1, 1);
        let mut y = [1.0];
        rw.advance(&mut sys, &tol(1e-6, 0.1), 0.0, &mut y, 1.0)
            .unwrap();
        let (accepted, rejected) = rw.counts();
        assert!(1.0 / accepted as f64 > 10.0 * 3.3e-4, "{accepted} steps");
        assert!(
            rejected < accepted / 4,
            "{accepted} accepted, {rejected} rejected"
        );
        assert!(y[0].abs() < 1e-12, "{}", y[0]);
        // 4 evaluations per accepted step, 3 per rejected one (the first
        // stage, at the step's start, is shared).
        assert_eq!(sys.evals, 4 * accepted + 3 * rejected);
    }

    #[test]
    fn errors_leave_the_state_untouched() {
        for fail_at in [1, 2, 5, 20] {
            let mut rw = RosenbrockW::new(2, 1);
            let mut y = [1.0, 0.5];
            // The step proposal too is as it was.
            let mut proposal = Some(0.0123);
            let r = rw.advance_from(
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
    fn a_singular_w_is_a_rejected_step() {
        // y' = y with A = 1 / (h_max gamma): W = I - h gamma A is singular
        // at the first attempt, which is rejected (the step shrinks to
        // 0.2 h_max, where W is regular); the result is then accurate.
        let h_max = 0.1;
        let mut sys = Sys {
            f: |_: f64, y: &[f64], dy: &mut [f64]| dy[0] = y[0],
            cols: vec![0],
            a: vec![1.0 / (h_max * tableau::GAMMA)],
            evals: 0,
        };
        let mut rw = RosenbrockW::new(1, 1);
        let mut y = [1.0];
        rw.advance(&mut sys, &tol(1e-8, h_max), 0.0, &mut y, 0.5)
            .unwrap();
        assert!(rw.counts().1 >= 1, "{:?}", rw.counts());
        assert!((y[0] - 0.5_f64.exp()).abs() < 1e-6, "{}", y[0]);
    }

    #[test]
    fn degenerate_arguments_do_not_hang() {
        let mut sys = forced_oscillator(1.5, [1.0, 0.0]);
        let mut rw = RosenbrockW::new(2, 1);
        let mut y = [1.0, 0.0];
        for h in [0.0, -1.0, f64::NAN] {
            assert_eq!(
                rw.advance(&mut sys, &tol(1e-6, 0.1), 2.0, &mut y, h),
                Ok(2.0)
            );
        }
        assert_eq!(sys.evals, 0);
        for (t, h) in [(f64::NAN, 1.0), (f64::INFINITY, 1.0), (0.0, f64::INFINITY)] {
            let r = rw.advance(&mut sys, &tol(1e-6, 0.1), t, &mut y, h);
            assert!(
                matches!(r, Err(AdaptiveError::StepSizeTooSmall { .. })),
                "{r:?}"
            );
        }
        assert_eq!(sys.evals, 0);
        assert_eq!(y, [1.0, 0.0]);
        // A budget of 3 attempts cannot cover 1 s at h_max = 0.1.
        let tight = Tolerances {
            max_steps: 3,
            ..tol(1e-6, 0.1)
        };
        let r = rw.advance(&mut sys, &tight, 0.0, &mut y, 1.0);
        assert!(
            matches!(r, Err(AdaptiveError::TooManySteps { attempts: 3, .. })),
            "{r:?}"
        );
        assert_eq!(y, [1.0, 0.0]);
    }
}
