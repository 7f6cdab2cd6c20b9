//! Fixed-step integration on a time grid.
//!
//! The classical fourth-order Runge-Kutta method (Kutta 1901; e.g. Hairer,
//! Norsett and Wanner, *Solving Ordinary Differential Equations I*, sec. II.1,
//! Table 1.2): for dy/dt = f(t, y) and a step h from (t_n, y_n),
//!
//! ```text
//! k1 = f(t_n,         y_n)
//! k2 = f(t_n + h/2,   y_n + h/2 k1)
//! k3 = f(t_n + h/2,   y_n + h/2 k2)
//! k4 = f(t_n + h,     y_n + h k3)
//! y_{n+1} = y_n + h/6 (k1 + 2 k2 + 2 k3 + k4)
//! ```
//!
//! with a local error O(h^5) and a global error O(h^4) for smooth f (the
//! study is in docs/convergence.md).
//!
//! # Grid alignment
//!
//! [`Rk4::advance`] integrates over a communication step \[t, t + h\] with its
//! internal steps on the global grid t_k = t0_grid + k dt (k an integer;
//! every grid time is computed as `t0_grid + k as f64 * dt`, never by
//! accumulation). The result therefore does not depend on how a master
//! splits the simulation into communication steps, as long as the splits
//! fall on grid points; splits off the grid only add one partial step each,
//! whose difference from the unsplit run is of the order of the local error.

/// A first-order ODE system dy/dt = f(t, y).
pub trait OdeSystem {
    /// The error a derivative evaluation may return.
    type Error;
    /// Writes f(t, y) into `dy` (same length as `y`).
    fn derivative(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Self::Error>;

    /// How many switching functions [`OdeSystem::switching`] writes (none
    /// by default).
    fn switching_count(&self) -> usize {
        0
    }

    /// Writes the switching functions at the (t, y) of the last call of
    /// [`OdeSystem::derivative`] into `out` (of [`OdeSystem::switching_count`]
    /// values): functions continuous in t along a solution whose sign changes
    /// mark where f has a kink (a saturation, a dead zone's edge), so that an
    /// integrator may end a step there instead of stepping across it.
    fn switching(&self, _out: &mut [f64]) {}

    /// An upper bound of |lambda| of the system's fastest decaying mode at
    /// (t, y) \[1/s\] (0, the default: none known), by which an explicit
    /// integrator keeps its steps within its stability region. Errors as
    /// for [`OdeSystem::derivative`] at (t, y).
    fn stiffness(&mut self, _t: f64, _y: &[f64]) -> Result<f64, Self::Error> {
        Ok(0.0)
    }
}

/// Relative tolerance (in units of the grid spacing dt) within which a time
/// counts as lying on a grid point: a time within `GRID_SNAP * dt` of t_k is
/// treated as t_k, so rounding in a master's time bookkeeping (e.g.
/// 0.1 + 0.2 = 0.30000000000000004) never causes a sliver step of 1e-17 s.
/// A few ulps of the time itself are added to this tolerance, for long runs
/// where the ulp of t exceeds 1e-9 dt.
pub const GRID_SNAP: f64 = 1e-9;

/// The length of a span from `t0` to `t1` \[s\] as an integrator that
/// does not step on the grid t_k = `origin` + k `dt` should take it: where
/// both ends lie on the grid (within [`GRID_SNAP`] `* dt` plus a few ulps,
/// as [`Rk4::advance`] counts them), the whole number of grid steps between
/// them times `dt`; else `t1 - t0`. Two masters whose time bookkeeping
/// differs by rounding (t + h summed, against k h) then hand an adaptive
/// integrator the same span to the bit, as RK4's grid steps are.
pub fn span_on_grid(origin: f64, dt: f64, t0: f64, t1: f64) -> f64 {
    let span = t1 - t0;
    if !(dt > 0.0 && dt.is_finite() && origin.is_finite() && t0.is_finite() && t1.is_finite()) {
        return span;
    }
    let tol = GRID_SNAP * dt + 4.0 * f64::EPSILON * t0.abs().max(t1.abs());
    let index = |t: f64| {
        let k = ((t - origin) / dt).round();
        ((t - (origin + k * dt)).abs() <= tol).then_some(k)
    };
    match (index(t0), index(t1)) {
        (Some(k0), Some(k1)) if k1 > k0 => (k1 - k0) * dt,
        _ => span,
    }
}

/// The atomic advance both integrators offer: `h <= 0` or NaN leaves `y`
/// and the time as they are; otherwise `steps(t + h, y)` runs on `y`,
/// which is restored from `start` (a copy taken first, of `y`'s length) if
/// they fail. Returns the time reached, `t + h`.
pub(in crate::model) fn advance_atomically<E>(
    start: &mut [f64],
    t: f64,
    y: &mut [f64],
    h: f64,
    steps: impl FnOnce(f64, &mut [f64]) -> Result<(), E>,
) -> Result<f64, E> {
    if h.is_nan() || h <= 0.0 {
        return Ok(t);
    }
    let t_end = t + h;
    start.copy_from_slice(y);
    match steps(t_end, y) {
        Ok(()) => Ok(t_end),
        Err(e) => {
            y.copy_from_slice(start);
            Err(e)
        }
    }
}

/// Classical RK4 with its scratch allocated once.
///
/// [`Rk4::step`] and [`Rk4::advance`] allocate nothing as long as the state
/// length equals [`Rk4::dim`]; a state of another length resizes the scratch
/// once (so a mismatch can never index out of bounds).
#[derive(Debug, Clone)]
pub struct Rk4 {
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    /// Stage states, then the new state before it is committed to `y`.
    tmp: Vec<f64>,
    /// The state at the start of [`Rk4::advance`], restored on error.
    start: Vec<f64>,
}

impl Rk4 {
    /// An integrator for states of length `n`.
    pub fn new(n: usize) -> Self {
        Self {
            k1: vec![0.0; n],
            k2: vec![0.0; n],
            k3: vec![0.0; n],
            k4: vec![0.0; n],
            tmp: vec![0.0; n],
            start: vec![0.0; n],
        }
    }

    /// The state length the scratch is sized for.
    pub fn dim(&self) -> usize {
        self.k1.len()
    }

    /// Resizes the scratch to `n` (allocates only if `n` differs).
    fn ensure_dim(&mut self, n: usize) {
        if self.dim() != n {
            *self = Self::new(n);
        }
    }

    /// One classical RK4 step of length `h` from (`t`, `y`).
    ///
    /// `y` is updated only on success: the new state is computed in scratch
    /// and copied into `y` at the end, so on `Err` `y` is unchanged. The
    /// result is not checked for finiteness (the caller does that).
    pub fn step<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &mut [f64],
        h: f64,
    ) -> Result<(), S::Error> {
        self.ensure_dim(y.len());
        let half = 0.5 * h;
        sys.derivative(t, y, &mut self.k1)?;
        for ((s, &yi), &k) in self.tmp.iter_mut().zip(y.iter()).zip(&self.k1) {
            *s = yi + half * k;
        }
        sys.derivative(t + half, &self.tmp, &mut self.k2)?;
        for ((s, &yi), &k) in self.tmp.iter_mut().zip(y.iter()).zip(&self.k2) {
            *s = yi + half * k;
        }
        sys.derivative(t + half, &self.tmp, &mut self.k3)?;
        for ((s, &yi), &k) in self.tmp.iter_mut().zip(y.iter()).zip(&self.k3) {
            *s = yi + h * k;
        }
        sys.derivative(t + h, &self.tmp, &mut self.k4)?;
        let sixth = h / 6.0;
        for (i, s) in self.tmp.iter_mut().enumerate() {
            *s = y[i] + sixth * (self.k1[i] + 2.0 * self.k2[i] + 2.0 * self.k3[i] + self.k4[i]);
        }
        y.copy_from_slice(&self.tmp);
        Ok(())
    }

    /// Integrates from `t` to `t + h` with internal steps on the grid
    /// t_k = `t0_grid` + k `dt`, and returns the new time, exactly `t + h`.
    ///
    /// The steps are: a partial step from `t` to the next grid point if `t`
    /// is off the grid, whole steps between grid points, and a last step of
    /// length `(t + h) - t_last` from the last grid point t_last before
    /// `t + h` (a whole step when `t + h` is on the grid). A time within
    /// [`GRID_SNAP`] `* dt` (plus a few ulps of t) of a grid point counts as
    /// on it, so no sliver step is ever taken. Each step is [`Rk4::step`],
    /// whose stage times are the step's own start time plus h/2 and h.
    ///
    /// Atomic: on `Err` from the system, `y` is restored to its value at the
    /// start of the call (the system's own internal state, if any, is its
    /// business). Non-finite states are not detected here: the caller checks
    /// the result.
    ///
    /// Degenerate arguments never panic or hang: `h <= 0` or NaN leaves `y`
    /// unchanged and returns `t`; a non-positive or non-finite `dt` takes a
    /// single step of length `h` (so does a non-finite `t0_grid` or `t`).
    pub fn advance<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t0_grid: f64,
        dt: f64,
        t: f64,
        y: &mut [f64],
        h: f64,
    ) -> Result<f64, S::Error> {
        self.ensure_dim(y.len());
        let mut start = std::mem::take(&mut self.start);
        let result = advance_atomically(&mut start, t, y, h, |t_end, y| {
            self.advance_steps(sys, t0_grid, dt, t, t_end, y)
        });
        self.start = start;
        result
    }

    /// The steps of [`Rk4::advance`] from `t` to `t_end`, updating `y`.
    fn advance_steps<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t0_grid: f64,
        dt: f64,
        t: f64,
        t_end: f64,
        y: &mut [f64],
    ) -> Result<(), S::Error> {
        if !(dt > 0.0
            && dt.is_finite()
            && t0_grid.is_finite()
            && t.is_finite()
            && t_end.is_finite())
        {
            return self.step(sys, t, y, t_end - t);
        }
        let grid = |k: i64| t0_grid + k as f64 * dt;
        let tol = GRID_SNAP * dt + 4.0 * f64::EPSILON * t.abs().max(t_end.abs());
        // The first grid index strictly after t (t within tol of t_k counts
        // as t_k). The float estimate is off by at most one either way; the
        // correction loops are bounded so huge or odd inputs cannot hang.
        // `as i64` saturates (and maps NaN to 0), so it cannot panic.
        let mut k = ((t - t0_grid) / dt).floor() as i64;
        for _ in 0..4 {
            if grid(k) <= t + tol {
                k = k.saturating_add(1);
            } else {
                break;
            }
        }
        for _ in 0..4 {
            if k > i64::MIN && grid(k - 1) > t + tol {
                k -= 1;
            } else {
                break;
            }
        }
        // At most ceil(h / dt) + 1 grid points lie in (t, t_end); the cap
        // only guards against grids too fine to be resolved in f64.
        let max_steps = ((t_end - t) / dt).ceil() as u64 + 2;
        // A call that starts or ends within tol of a grid point steps from
        // or to the grid point itself, so that a master's accumulated times
        // (0.1 + 0.2 = 0.30000000000000004) take bitwise the same steps as
        // one long call; the returned time is still exactly t + h.
        let mut t_cur = if k > i64::MIN && (grid(k - 1) - t).abs() <= tol {
            grid(k - 1)
        } else {
            t
        };
        let mut landing = t_end;
        for _ in 0..max_steps {
            let g = grid(k);
            if g.is_nan() || g >= t_end - tol {
                if (g - t_end).abs() <= tol {
                    landing = g;
                }
                break;
            }
            if g > t_cur {
                self.step(sys, t_cur, y, g - t_cur)?;
                t_cur = g;
            }
            k = k.saturating_add(1);
        }
        if landing > t_cur {
            self.step(sys, t_cur, y, landing - t_cur)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::test_support::{Decay, Failing, Oscillator, ode};

    /// Van der Pol, x'' - mu (1 - x^2) x' + x = 0: smooth and nonlinear.
    fn van_der_pol(mu: f64) -> impl OdeSystem<Error = std::convert::Infallible> {
        ode(move |_, y, dy| {
            dy[0] = y[1];
            dy[1] = mu * (1.0 - y[0] * y[0]) * y[1] - y[0];
        })
    }

    /// y' = 4 t^3: RK4 reduces to Simpson's rule, exact for cubics, so
    /// y(t) = t^4 to rounding for any step sizes, partial steps included,
    /// provided the stage times are right.
    fn quartic() -> impl OdeSystem<Error = std::convert::Infallible> {
        ode(|t, _, dy| dy[0] = 4.0 * t * t * t)
    }

    fn bits(y: &[f64]) -> Vec<u64> {
        y.iter().map(|v| v.to_bits()).collect()
    }

    /// Observed order log2(e(dt) / e(dt/2)).
    fn order(e_coarse: f64, e_fine: f64) -> f64 {
        (e_coarse / e_fine).log2()
    }

    #[test]
    fn fourth_order_on_exponential_decay() {
        // Global error of RK4 is C dt^4 + O(dt^5): halving dt divides it by
        // 16, i.e. an observed order of 4 (+-0.2 allowed for the O(dt^5)).
        let err = |dt: f64| {
            let mut sys = Decay {
                lambda: -1.0,
                evals: 0,
            };
            let mut y = [1.0];
            let t = Rk4::new(1)
                .advance(&mut sys, 0.0, dt, 0.0, &mut y, 10.0)
                .unwrap();
            assert_eq!(t, 10.0);
            (y[0] - (-10.0_f64).exp()).abs()
        };
        let dts = [0.2, 0.1, 0.05, 0.025];
        for w in dts.windows(2) {
            let p = order(err(w[0]), err(w[1]));
            assert!((p - 4.0).abs() < 0.2, "dt {} -> {}: order {p}", w[0], w[1]);
        }
    }

    #[test]
    fn fourth_order_on_harmonic_oscillator() {
        let w = 2.0;
        let err = |dt: f64| {
            let mut sys = Oscillator { w };
            let mut y = [1.0, 0.0];
            let t = Rk4::new(2)
                .advance(&mut sys, 0.0, dt, 0.0, &mut y, 10.0)
                .unwrap();
            assert_eq!(t, 10.0);
            let exact = [(w * t).cos(), -w * (w * t).sin()];
            (y[0] - exact[0]).hypot((y[1] - exact[1]) / w)
        };
        let dts = [0.05, 0.025, 0.0125, 0.00625];
        for d in dts.windows(2) {
            let p = order(err(d[0]), err(d[1]));
            assert!((p - 4.0).abs() < 0.2, "dt {} -> {}: order {p}", d[0], d[1]);
        }
    }

    #[test]
    fn step_is_exact_for_cubic_right_hand_sides() {
        // Simpson's rule is exact for cubics (the identity above); the
        // tolerance is rounding: a few ulps of t^4 per step, over ~40 steps.
        let mut rk = Rk4::new(1);
        let mut y = [0.0];
        let mut t = 0.0;
        for h in [0.3, 0.01, 1.7, 1e-6, 0.25] {
            t = rk.advance(&mut quartic(), 0.0, 0.1, t, &mut y, h).unwrap();
            assert!(
                (y[0] - t.powi(4)).abs() < 1e-13 * t.powi(4).max(1.0),
                "t {t}: {}",
                y[0]
            );
        }
    }

    #[test]
    fn a_span_between_grid_points_is_whole_steps() {
        // 0.05 + 0.01 summed is 0.060000000000000005, an ulp off 0.06:
        // both are the grid's 60th point, and the span from 0.05 is 10 steps.
        let (dt, summed) = (1e-3, 0.05 + 0.01);
        assert_ne!(summed, 0.06);
        assert_eq!(span_on_grid(0.0, dt, 0.05, summed), 10.0 * dt);
        assert_eq!(span_on_grid(0.0, dt, 0.05, 0.06), 10.0 * dt);
        // Off the grid (here the end), or a degenerate grid: the plain span.
        assert_eq!(span_on_grid(0.0, dt, 0.05, 0.0623), 0.0623 - 0.05);
        assert_eq!(span_on_grid(0.0, 0.0, 0.05, 0.06), 0.06 - 0.05);
        assert_eq!(span_on_grid(0.0, dt, 0.06, 0.06), 0.0);
        // A grid with another origin.
        assert_eq!(span_on_grid(0.0005, dt, 0.0105, 0.0205), 10.0 * dt);
    }

    #[test]
    fn grid_aligned_splits_are_bitwise_equal() {
        // With splits on grid points every call takes the same steps as one
        // long call, so the states are bitwise equal (an exact requirement,
        // not a tolerance).
        let dt = 1e-3;
        let grid = |k: usize| k as f64 * dt;
        let run = |calls: usize| {
            let per = 1000 / calls;
            let mut rk = Rk4::new(2);
            let mut sys = van_der_pol(1.0);
            let mut y = [2.0, 0.0];
            let mut t_now = 0.0;
            for c in 0..calls {
                let (t, t_next) = (grid(c * per), grid((c + 1) * per));
                assert_eq!(t, t_now);
                t_now = rk
                    .advance(&mut sys, 0.0, dt, t, &mut y, t_next - t)
                    .unwrap();
                assert_eq!(t_now, t_next);
            }
            y
        };
        let one = run(1);
        assert_eq!(bits(&one), bits(&run(10)));
        assert_eq!(bits(&one), bits(&run(1000)));
        // A grid with a non-zero origin behaves the same.
        let t0 = 0.25e-3;
        let shifted = |splits: &[f64]| {
            let mut rk = Rk4::new(2);
            let mut sys = van_der_pol(1.0);
            let mut y = [2.0, 0.0];
            for w in splits.windows(2) {
                rk.advance(&mut sys, t0, dt, w[0], &mut y, w[1] - w[0])
                    .unwrap();
            }
            y
        };
        let g = |k: i64| t0 + k as f64 * dt;
        assert_eq!(
            bits(&shifted(&[g(0), g(500)])),
            bits(&shifted(&[g(0), g(137), g(500)]))
        );
    }

    #[test]
    fn off_grid_splits_agree_to_the_local_error() {
        // Splits off the grid add partial steps; each changes the result by
        // about one local error C dt^5 (dt = 1e-3: 1e-15), far below 1e-9.
        let dt = 1e-3;
        let run = |splits: &[f64]| {
            let mut rk = Rk4::new(2);
            let mut sys = van_der_pol(1.0);
            let mut y = [2.0, 0.0];
            let mut t = splits[0];
            for &s in &splits[1..] {
                t = rk.advance(&mut sys, 0.0, dt, t, &mut y, s - t).unwrap();
                assert_eq!(t, s);
            }
            y
        };
        let reference = run(&[0.0, 1.0]);
        let odd = run(&[0.0, 0.3337, 0.6671, 0.71, 0.999_95, 1.0]);
        // A master that accumulates t += 0.1 drifts off the grid by ulps.
        let mut drifting = vec![0.0];
        for _ in 0..10 {
            let last = *drifting.last().unwrap();
            drifting.push(last + 0.1);
        }
        let drift_end = *drifting.last().unwrap();
        let drifted = run(&drifting);
        let end = run(&[0.0, drift_end]);
        for i in 0..2 {
            let scale = reference[i].abs().max(1.0);
            assert!(
                (odd[i] - reference[i]).abs() < 1e-9 * scale,
                "{odd:?} vs {reference:?}"
            );
            assert!(
                (drifted[i] - end[i]).abs() < 1e-9 * scale,
                "{drifted:?} vs {end:?}"
            );
        }
    }

    #[test]
    fn tiny_and_long_steps() {
        // 1e-9 s from a grid point: one step, y = exp(-1e-9) (RK4 error
        // ~h^5/120, far below rounding).
        let mut rk = Rk4::new(1);
        let mut sys = Decay {
            lambda: -1.0,
            evals: 0,
        };
        let mut y = [1.0];
        let t = rk.advance(&mut sys, 0.0, 1e-3, 0.0, &mut y, 1e-9).unwrap();
        assert_eq!(t, 1e-9);
        assert_eq!(sys.evals, 4);
        assert!((y[0] - (-1e-9_f64).exp()).abs() < 4.0 * f64::EPSILON);

        // 10 s with dt = 1e-3 lands exactly on 10 s in exactly 10 000 steps
        // (4 evaluations each: no sliver step), with the global error
        // T dt^4 / 120 ~ 1e-13 relative.
        let mut sys = Decay {
            lambda: -1.0,
            evals: 0,
        };
        let mut y = [1.0];
        let t = rk.advance(&mut sys, 0.0, 1e-3, 0.0, &mut y, 10.0).unwrap();
        assert_eq!(t.to_bits(), 10.0_f64.to_bits());
        assert_eq!(sys.evals, 4 * 10_000);
        let exact = (-10.0_f64).exp();
        assert!((y[0] - exact).abs() < 1e-11 * exact);
    }

    #[test]
    fn times_near_grid_points_take_no_sliver_steps() {
        // Without the snap tolerance a start an ulp below the grid point 0.3
        // would first take a 5e-17 s step to 0.3, and an end an ulp above 0.4
        // a last 6e-17 s step: 102 steps instead of 100.
        let evals = |t: f64, h: f64| {
            let mut rk = Rk4::new(1);
            let mut sys = Decay {
                lambda: -1.0,
                evals: 0,
            };
            let mut y = [1.0];
            let end = rk.advance(&mut sys, 0.0, 1e-3, t, &mut y, h).unwrap();
            assert_eq!(end, t + h);
            sys.evals
        };
        let (below, above) = (0.3_f64.next_down(), 0.4_f64.next_up());
        assert_eq!(evals(below, 0.4 - below), 4 * 100);
        assert_eq!(evals(0.3, above - 0.3), 4 * 100);
        assert_eq!(evals(below, above - below), 4 * 100);
        // A master's accumulated 0.1 + 0.2 = 0.30000000000000004 (4e-17 s
        // past the grid point) also steps straight to 0.301.
        let t = 0.1 + 0.2;
        assert!(t != 0.3);
        assert_eq!(evals(t, 0.4 - t), 4 * 100);
        // A genuinely off-grid start takes one partial step first:
        // 0.3005 -> 0.301, 99 whole steps to 0.4, and 0.4 -> 0.4005.
        assert_eq!(evals(0.3005, 0.1), 4 * 101);
    }

    #[test]
    fn errors_leave_the_state_untouched() {
        let y0 = [1.0, 0.5];
        // Fail in the middle of the 3rd step of 5, and in the first stage.
        for fail_at in [1, 10, 19] {
            let mut rk = Rk4::new(2);
            let mut sys = Failing { evals: 0, fail_at };
            let mut y = y0;
            let r = rk.advance(&mut sys, 0.0, 0.1, 0.0, &mut y, 0.5);
            assert_eq!(r, Err("flagged"));
            assert_eq!(bits(&y), bits(&y0));
        }
        // A single step failing in its last stage leaves y as it was.
        let mut rk = Rk4::new(2);
        let mut sys = Failing {
            evals: 0,
            fail_at: 4,
        };
        let mut y = y0;
        assert_eq!(rk.step(&mut sys, 0.0, &mut y, 0.1), Err("flagged"));
        assert_eq!(bits(&y), bits(&y0));
        // And without the flag the same call succeeds and moves y.
        let mut sys = Failing {
            evals: 0,
            fail_at: usize::MAX,
        };
        assert_eq!(rk.advance(&mut sys, 0.0, 0.1, 0.0, &mut y, 0.5), Ok(0.5));
        assert!((y[0] - (-0.5_f64).exp()).abs() < 1e-6);
    }

    #[test]
    fn degenerate_arguments_do_not_hang() {
        let mut rk = Rk4::new(1);
        let mut sys = Decay {
            lambda: -1.0,
            evals: 0,
        };
        let mut y = [1.0];
        assert_eq!(rk.advance(&mut sys, 0.0, 1e-3, 2.0, &mut y, 0.0), Ok(2.0));
        assert_eq!(rk.advance(&mut sys, 0.0, 1e-3, 2.0, &mut y, -1.0), Ok(2.0));
        assert_eq!(
            rk.advance(&mut sys, 0.0, 1e-3, 2.0, &mut y, f64::NAN),
            Ok(2.0)
        );
        assert_eq!(sys.evals, 0);
        assert_eq!(y, [1.0]);
        // dt <= 0: a single step over h.
        assert_eq!(rk.advance(&mut sys, 0.0, 0.0, 0.0, &mut y, 0.1), Ok(0.1));
        assert_eq!(sys.evals, 4);
        // NaN start time: terminates, NaN result for the caller to reject.
        let r = rk
            .advance(&mut sys, 0.0, 1e-3, f64::NAN, &mut y, 0.1)
            .unwrap();
        assert!(r.is_nan());
        // A state of another length resizes the scratch instead of panicking.
        let mut y2 = [1.0, 2.0];
        let mut osc = Oscillator { w: 1.0 };
        rk.advance(&mut osc, 0.0, 1e-3, 0.0, &mut y2, 0.1).unwrap();
        assert_eq!(rk.dim(), 2);
    }
}
