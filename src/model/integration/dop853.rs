//! Adaptive integration with error control of order 8: Dormand-Prince
//! 8(5,3), "DOP853".
//!
//! The explicit Runge-Kutta method of order 8 of Dormand and Prince (1981)
//! with the error estimators of Hairer, Norsett and Wanner, *Solving
//! Ordinary Differential Equations I*, 2nd ed., sec. II.10 ("DOP853"): 12
//! stages
//!
//! ```text
//! k_i     = f(t + c_i h, y + h sum_{j<i} a_ij k_j)     i = 1 .. 12
//! y_{n+1} = y_n + h sum_i b_i k_i                      (order 8)
//! e5      = h sum_i E5_i k_i,   e3 = h sum_i E3_i k_i  (order-5 and order-3 estimators)
//! ```
//!
//! and the error norm of HNW's code, which uses the order-3 estimator to
//! keep the order-5 one from being small by accident:
//!
//! ```text
//! ||err|| = ||e5||^2 / sqrt( ||e5||^2 + 0.01 ||e3||^2 ) / sqrt(N),
//! ||e||^2 = sum_i (e_i / sc_i)^2,   sc_i = atol + rtol max(|y_n,i|, |y_n+1,i|)
//! ```
//!
//! which behaves as O(h^8), so the step factor is 0.9 ||err||^(-1/8). The
//! shared controller, the landing on the call's end and the step carried
//! between calls are those of DOPRI5 ([`step_control`](super::step_control)).
//!
//! # Why an order-8 method here
//!
//! Where the right-hand side is smooth, a communication step of 10 ms is
//! 0.06 to 0.18 rad of the tail beat's phase at 1 to 2.8 Hz, and the error
//! of a method of order p falls as (omega h)^p: order 8 reaches at one step
//! per communication step what DOPRI5 needs several for. The fish's
//! right-hand side is not smooth everywhere, and that is what limits this
//! method (BENCHMARKS.md, "Higher order: DOP853 and the cross-flow drag"): the
//! quadratic cross-flow drag |w| w at the tail's quadrature points has a
//! jump in its second derivative where w changes sign, across which any
//! Runge-Kutta step's local error is O(h^3) whatever its order (with ideal
//! servos, 140x RK4-at-1-ms's position error at one 10 ms step per
//! communication step; 20x less than RK4's with that drag set to zero), and
//! the servos' friction band and saturation switches need short steps.
//!
//! # Evaluations
//!
//! An accepted step costs 12 evaluations, a rejected one 11: the derivative
//! at the new point (the next step's k_1; unlike DOPRI5's, no stage of the
//! step is evaluated there, so it is an evaluation of its own) is computed
//! only when the next step begins, since a rejected step does not need it.
//! A call computes k_1 at its start, so the
//! derivative at the end of a call is left to the caller: the fish's output
//! refresh computes it, and the next call's k_1 is then the fish's memo.

use super::integrator::OdeSystem;
pub use super::step_control::{AdaptiveError, LANDING_SNAP, StepProposal, Tolerances};
use super::step_control::{EmbeddedMethod, StepCounts};

/// The coefficients of DOP853 (HNW sec. II.10 and the authors' code
/// `dop853.f`, to 30 digits; zeros written out).
#[allow(clippy::excessive_precision)]
mod tableau {
    /// The number of stages s.
    pub const STAGES: usize = 12;

    /// The nodes c_1 .. c_12.
    pub const C: [f64; STAGES] = [
        0.0,
        0.526001519587677318785587544488e-1,
        0.789002279381515978178381316732e-1,
        0.118350341907227396726757197510,
        0.281649658092772603273242802490,
        1.0 / 3.0,
        0.25,
        0.307692307692307692307692307692,
        0.651282051282051282051282051282,
        0.6,
        0.857142857142857142857142857142,
        1.0,
    ];

    /// The rows a_i1 .. a_i,i-1 for stages i = 2 .. 12.
    pub const A: [&[f64]; STAGES - 1] = [
        &[5.26001519587677318785587544488e-2],
        &[
            1.97250569845378994544595329183e-2,
            5.91751709536136983633785987549e-2,
        ],
        &[
            2.95875854768068491816892993775e-2,
            0.0,
            8.87627564304205475450678981324e-2,
        ],
        &[
            2.41365134159266685502369798665e-1,
            0.0,
            -8.84549479328286085344864962717e-1,
            9.24834003261792003115737966543e-1,
        ],
        &[
            3.7037037037037037037037037037e-2,
            0.0,
            0.0,
            1.70828608729473871279604482173e-1,
            1.25467687566822425016691814123e-1,
        ],
        &[
            3.7109375e-2,
            0.0,
            0.0,
            1.70252211019544039314978060272e-1,
            6.02165389804559606850219397283e-2,
            -1.7578125e-2,
        ],
        &[
            3.70920001185047927108779319836e-2,
            0.0,
            0.0,
            1.70383925712239993810214054705e-1,
            1.07262030446373284651809199168e-1,
            -1.53194377486244017527936158236e-2,
            8.27378916381402288758473766002e-3,
        ],
        &[
            6.24110958716075717114429577812e-1,
            0.0,
            0.0,
            -3.36089262944694129406857109825,
            -8.68219346841726006818189891453e-1,
            2.75920996994467083049415600797e1,
            2.01540675504778934086186788979e1,
            -4.34898841810699588477366255144e1,
        ],
        &[
            4.77662536438264365890433908527e-1,
            0.0,
            0.0,
            -2.48811461997166764192642586468,
            -5.90290826836842996371446475743e-1,
            2.12300514481811942347288949897e1,
            1.52792336328824235832596922938e1,
            -3.32882109689848629194453265587e1,
            -2.03312017085086261358222928593e-2,
        ],
        &[
            -9.3714243008598732571704021658e-1,
            0.0,
            0.0,
            5.18637242884406370830023853209,
            1.09143734899672957818500254654,
            -8.14978701074692612513997267357,
            -1.85200656599969598641566180701e1,
            2.27394870993505042818970056734e1,
            2.49360555267965238987089396762,
            -3.0467644718982195003823669022,
        ],
        &[
            2.27331014751653820792359768449,
            0.0,
            0.0,
            -1.05344954667372501984066689879e1,
            -2.00087205822486249909675718444,
            -1.79589318631187989172765950534e1,
            2.79488845294199600508499808837e1,
            -2.85899827713502369474065508674,
            -8.87285693353062954433549289258,
            1.23605671757943030647266201528e1,
            6.43392746015763530355970484046e-1,
        ],
    ];

    /// The weights b_1 .. b_12 of the order-8 solution.
    pub const B: [f64; STAGES] = [
        5.42937341165687622380535766363e-2,
        0.0,
        0.0,
        0.0,
        0.0,
        4.45031289275240888144113950566,
        1.89151789931450038304281599044,
        -5.8012039600105847814672114227,
        3.1116436695781989440891606237e-1,
        -1.52160949662516078556178806805e-1,
        2.01365400804030348374776537501e-1,
        4.47106157277725905176885569043e-2,
    ];

    /// The weights of the order-3 solution that differ from zero, at
    /// stages 1, 9 and 12 ("bhh" in `dop853.f`); E3 = b - bhh.
    pub const BHH: [(usize, f64); 3] = [
        (0, 0.244094488188976377952755905512),
        (8, 0.733846688281611857341361741547),
        (11, 0.220588235294117647058823529412e-1),
    ];

    /// The order-5 error weights E5_1 .. E5_12 ("er" in `dop853.f`).
    pub const E5: [f64; STAGES] = [
        0.1312004499419488073250102996e-1,
        0.0,
        0.0,
        0.0,
        0.0,
        -0.1225156446376204440720569753e1,
        -0.4957589496572501915214079952,
        0.1664377182454986536961530415e1,
        -0.3503288487499736816886487290,
        0.3341791187130174790297318841,
        0.8192320648511571246570742613e-1,
        -0.2235530786388629525884427845e-1,
    ];

    /// The order-3 error weights E3 = b - bhh.
    pub const fn e3() -> [f64; STAGES] {
        let mut e = B;
        let mut i = 0;
        while i < BHH.len() {
            e[BHH[i].0] -= BHH[i].1;
            i += 1;
        }
        e
    }
}

/// Dormand-Prince 8(5,3) with its scratch allocated once (no allocation per
/// step as long as the state length stays [`Dop853::dim`]).
#[derive(Debug, Clone)]
pub struct Dop853 {
    /// The stage derivatives k_1 .. k_12.
    k: [Vec<f64>; tableau::STAGES],
    /// Stage states, then the new state.
    tmp: Vec<f64>,
    /// The sums sum_j E5_j k_j and sum_j E3_j k_j of the error estimate.
    e5: Vec<f64>,
    e3: Vec<f64>,
    /// The state at the start of a call, restored on error.
    start: Vec<f64>,
    /// Whether k_1 must be computed at the current point before the next
    /// attempt (after an accepted step: the derivative at the new point,
    /// deferred until it is needed).
    k1_stale: bool,
    /// Accepted and rejected steps since creation (for studies and tests).
    counts: StepCounts,
}

impl Dop853 {
    /// An integrator for states of length `n`.
    pub fn new(n: usize) -> Self {
        Self {
            k: std::array::from_fn(|_| vec![0.0; n]),
            tmp: vec![0.0; n],
            e5: vec![0.0; n],
            e3: vec![0.0; n],
            start: vec![0.0; n],
            k1_stale: false,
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

impl<S: OdeSystem> EmbeddedMethod<S> for Dop853 {
    /// The error norm behaves as O(h^8).
    const EXPONENT: f64 = -0.125;

    fn begin(&mut self, sys: &mut S, t: f64, y: &[f64]) -> Result<(), AdaptiveError<S::Error>> {
        self.k1_stale = false;
        sys.derivative(t, y, &mut self.k[0])
            .map_err(AdaptiveError::System)
    }

    /// One attempted step from (t, y) to `t_next` = t + h: the order-8
    /// result in `tmp`; returns the error norm of the module documentation
    /// (infinite if a stage or the result is not finite). The stage with
    /// c = 1 is evaluated at `t_next` itself.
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
        if self.k1_stale {
            sys.derivative(t, y, &mut self.k[0])
                .map_err(AdaptiveError::System)?;
            self.k1_stale = false;
        }
        // Each sum runs over the stages column by column (a whole k_j at a
        // time, skipping the tableau's zeros), which gives every component
        // the same sums in the same order as a loop over j per component,
        // with loops the compiler can vectorize.
        for (s, row) in A.iter().enumerate() {
            let stage = s + 1;
            self.tmp.fill(0.0);
            for (&a, k) in row.iter().zip(&self.k) {
                if a != 0.0 {
                    axpy(&mut self.tmp, a, k);
                }
            }
            for (out, &yi) in self.tmp.iter_mut().zip(y) {
                *out = yi + h * *out;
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
        const E3: [f64; STAGES] = e3();
        self.tmp.fill(0.0);
        self.e5.fill(0.0);
        self.e3.fill(0.0);
        for (j, k) in self.k.iter().enumerate() {
            if B[j] != 0.0 {
                axpy(&mut self.tmp, B[j], k);
            }
            if E5[j] != 0.0 {
                axpy(&mut self.e5, E5[j], k);
            }
            if E3[j] != 0.0 {
                axpy(&mut self.e3, E3[j], k);
            }
        }
        let (mut sum5, mut sum3) = (0.0, 0.0);
        for (((out, &yi), e5), e3) in self.tmp.iter_mut().zip(y).zip(&self.e5).zip(&self.e3) {
            let y_new = yi + h * *out;
            *out = y_new;
            let sc = tol.atol + tol.rtol * yi.abs().max(y_new.abs());
            sum5 += (e5 / sc).powi(2);
            sum3 += (e3 / sc).powi(2);
        }
        if self.tmp.iter().any(|v| !v.is_finite()) {
            return Ok(f64::INFINITY);
        }
        let denominator = sum5 + 0.01 * sum3;
        let denominator = if denominator > 0.0 { denominator } else { 1.0 };
        let norm = h.abs() * sum5 / (denominator * y.len().max(1) as f64).sqrt();
        Ok(norm)
    }

    /// y <- the order-8 result; k_1 at the new point is computed when the
    /// next step begins.
    fn accept(&mut self, y: &mut [f64]) {
        y.copy_from_slice(&self.tmp);
        self.k1_stale = true;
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
}

/// acc += a x, component by component.
fn axpy(acc: &mut [f64], a: f64, x: &[f64]) {
    for (s, &xi) in acc.iter_mut().zip(x) {
        *s += a * xi;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::integration::step_control::AdaptiveIntegrator;
    use crate::model::test_support::{Decay, Oscillator};

    fn tol(rtol: f64, h_max: f64) -> Tolerances {
        Tolerances {
            rtol,
            atol: rtol,
            h_max,
            max_steps: 1_000_000,
        }
    }

    /// One call over 1 s of y' = -1000 y from 1 at `rtol` (h_max 1 s): the
    /// integrator, y(1) and the evaluations.
    fn stiff_decay_over_one_second(rtol: f64) -> (Dop853, f64, usize) {
        let mut m = Dop853::new(1);
        let mut y = [1.0];
        let mut sys = Decay {
            lambda: -1000.0,
            evals: 0,
        };
        m.advance(&mut sys, &tol(rtol, 1.0), 0.0, &mut y, 1.0)
            .unwrap();
        (m, y[0], sys.evals)
    }

    /// sum_i w_i c_i^(k-1).
    fn moment(w: &[f64], k: i32) -> f64 {
        w.iter()
            .zip(&tableau::C)
            .map(|(w, c)| w * c.powi(k - 1))
            .sum()
    }

    #[test]
    fn tableau_satisfies_the_order_conditions() {
        use tableau::*;
        // Row sums equal the nodes (sum_j a_ij = c_i); the quadrature
        // conditions sum b_i c_i^(k-1) = 1/k hold for k = 1 .. 8 (order 8,
        // HNW sec. II.2); so do the two conditions with A that a
        // transcription error in a row would break first:
        // sum b_i a_ij c_j = 1/6 and sum b_i a_ij c_j^6 = 1/56 (the trees
        // of order 3 and 8 whose root has one child with 1 and 6 leaves:
        // 1 / gamma = 1 / (3 * 2) and 1 / (8 * 7)).
        for (i, row) in A.iter().enumerate() {
            let sum: f64 = row.iter().sum();
            assert!((sum - C[i + 1]).abs() < 1e-14, "row {}: {sum}", i + 2);
        }
        for k in 1..=8 {
            let m = moment(&B, k);
            assert!((m - 1.0 / k as f64).abs() < 1e-13, "b, k = {k}: {m}");
        }
        assert!((moment(&B, 9) - 1.0 / 9.0).abs() > 1e-9);
        let a_c = |power: i32| -> Vec<f64> {
            std::iter::once(0.0)
                .chain(
                    A.iter()
                        .map(|row| row.iter().zip(&C).map(|(a, c)| a * c.powi(power)).sum()),
                )
                .collect()
        };
        let bac: f64 = B.iter().zip(a_c(1)).map(|(b, x)| b * x).sum();
        assert!((bac - 1.0 / 6.0).abs() < 1e-13, "{bac}");
        let bac6: f64 = B.iter().zip(a_c(6)).map(|(b, x)| b * x).sum();
        assert!((bac6 - 1.0 / 56.0).abs() < 1e-13, "{bac6}");
        // The estimators: the order-5 weights are those of a method exact
        // to order 5 minus b (so E5 is orthogonal to c^(k-1), k <= 5), the
        // order-3 weights bhh are a quadrature exact to k = 3.
        for k in 1..=5 {
            assert!(moment(&E5, k).abs() < 1e-13, "E5, k = {k}");
        }
        for k in 1..=3 {
            let bhh: f64 = BHH.iter().map(|&(i, w)| w * C[i].powi(k - 1)).sum();
            assert!((bhh - 1.0 / k as f64).abs() < 1e-13, "bhh, k = {k}: {bhh}");
        }
    }

    #[test]
    fn the_global_error_falls_as_h_to_the_eighth() {
        // The harmonic oscillator over one period at fixed steps (a loose
        // tolerance accepts every step, h_max sets it): halving h divides
        // the error by 2^8 = 256, to within the asymptotic range's spread.
        let error = |steps: usize| {
            let period = 2.0 * std::f64::consts::PI;
            let h = period / steps as f64;
            let mut m = Dop853::new(2);
            let mut y = [1.0, 0.0];
            let mut t = 0.0;
            for _ in 0..steps {
                t = m
                    .advance(&mut Oscillator { w: 1.0 }, &tol(1e3, h), t, &mut y, h)
                    .unwrap();
            }
            assert_eq!(m.counts().1, 0, "no rejection at rtol 1e3");
            ((y[0] - 1.0).powi(2) + y[1].powi(2)).sqrt()
        };
        let (e1, e2) = (error(8), error(16));
        let ratio = e1 / e2;
        assert!((180.0..400.0).contains(&ratio), "{e1:e} / {e2:e} = {ratio}");
        assert!(e2 < 1e-7, "{e2:e}");
    }

    #[test]
    fn an_accepted_step_costs_twelve_evaluations() {
        // One call of one accepted step: k_1 at the start and 11 stages;
        // the next call's k_1 is computed at its start, so n calls of one
        // step each cost 12 n.
        let mut sys = Decay {
            lambda: -1.0,
            evals: 0,
        };
        let mut m = Dop853::new(1);
        let mut y = [1.0];
        let mut t = 0.0;
        for _ in 0..3 {
            t = m
                .advance(&mut sys, &tol(1e-3, 0.1), t, &mut y, 0.1)
                .unwrap();
        }
        assert_eq!(m.counts(), (3, 0));
        assert_eq!(sys.evals, 36);
        assert!((y[0] - (-0.3f64).exp()).abs() < 1e-10, "{}", y[0]);
    }

    #[test]
    fn a_call_of_many_steps_costs_eleven_per_attempt_and_one_per_acceptance() {
        // One call over 1 s of y' = -1000 y with rejections: k_1 once at
        // the start, 11 stages per attempted step, and k_1 at the new point
        // before every attempt that follows an accepted step: 1 + 11
        // (accepted + rejected) + (accepted - 1) evaluations.
        let (m, _, evals) = stiff_decay_over_one_second(1e-8);
        let (accepted, rejected) = m.counts();
        assert!(rejected > 0 && accepted > 10, "{accepted}, {rejected}");
        let expected = 11 * (accepted + rejected) + accepted;
        assert_eq!(evals as u64, expected, "{accepted}, {rejected}");
    }

    #[test]
    fn the_tolerance_is_met_and_stiff_decay_stays_stable() {
        // y' = -lambda y, lambda = 1000: the step control keeps |lambda h|
        // inside the stability region (about 6 on the negative real axis),
        // so over 1 s the solution decays as it must, at a cost of about
        // 1000 / 6 steps per second, not less.
        let (m, y, _) = stiff_decay_over_one_second(1e-6);
        assert!(y.abs() < 1e-6, "{y}");
        let (accepted, _) = m.counts();
        assert!((100..1000).contains(&accepted), "{accepted}");
    }
}
