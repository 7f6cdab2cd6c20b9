//! Helpers shared by the model's unit tests (compiled only for tests).

use nalgebra::Vector6;

/// Deterministic pseudo-random numbers (xorshift64*, Vigna 2016, "An
/// experimental exploration of Marsaglia's xorshift generators, scrambled",
/// shifts 12/25/27 and multiplier 0x2545F4914F6CDD1D), so the tests sample
/// many inputs without a dependency and are reproducible. The tuple field is
/// the state; seed it with any non-zero value.
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    /// Advances the state and returns its scrambled 64-bit output.
    fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// The next number in [-1, 1): the top 53 bits over 2^52, minus 1.
    pub(crate) fn next(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    /// The next number in [0, 1): the top 53 bits over 2^53.
    pub(crate) fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// The next number in [lo, hi), from [`Rng::unit`].
    pub(crate) fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// A vector of six numbers from [`Rng::next`], in nalgebra's fill order.
    pub(crate) fn vec6(&mut self) -> Vector6<f64> {
        Vector6::from_fn(|_, _| self.next())
    }
}

/// An ODE `y' = f(t, y)` that cannot fail, from a closure `f(t, y, dy)`:
/// the small systems of the integrators' tests. Build it with [`ode`].
pub(crate) struct Ode<F>(F);

/// The ODE whose right-hand side `f(t, y, dy)` writes `dy`.
pub(crate) fn ode<F: FnMut(f64, &[f64], &mut [f64])>(f: F) -> Ode<F> {
    Ode(f)
}

impl<F: FnMut(f64, &[f64], &mut [f64])> crate::model::integration::integrator::OdeSystem
    for Ode<F>
{
    type Error = std::convert::Infallible;
    fn derivative(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Self::Error> {
        (self.0)(t, y, dy);
        Ok(())
    }
}

/// y' = lambda y, exact solution y0 exp(lambda t); counts its evaluations.
/// (The integrators' tests share it.)
pub(crate) struct Decay {
    pub(crate) lambda: f64,
    pub(crate) evals: usize,
}

impl crate::model::integration::integrator::OdeSystem for Decay {
    type Error = std::convert::Infallible;
    fn derivative(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Self::Error> {
        self.evals += 1;
        dy[0] = self.lambda * y[0];
        Ok(())
    }
}

/// y'' = -w^2 y as (y, y'), exact solution cos(w t) for (1, 0).
pub(crate) struct Oscillator {
    pub(crate) w: f64,
}

impl crate::model::integration::integrator::OdeSystem for Oscillator {
    type Error = std::convert::Infallible;
    fn derivative(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Self::Error> {
        dy[0] = y[1];
        dy[1] = -self.w * self.w * y[0];
        Ok(())
    }
}

/// y' = (-y0, y0), failing on its `fail_at`-th evaluation (counting from 1).
pub(crate) struct Failing {
    pub(crate) evals: usize,
    pub(crate) fail_at: usize,
}

impl crate::model::integration::integrator::OdeSystem for Failing {
    type Error = &'static str;
    fn derivative(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), &'static str> {
        self.evals += 1;
        if self.evals == self.fail_at {
            return Err("flagged");
        }
        dy[0] = -y[0];
        dy[1] = y[0];
        Ok(())
    }
}
