//! The scalar of the model's evaluation: `f64` for simulation, or a dual
//! number ([`num_dual::Dual64`], `a + b eps` with `eps^2 = 0`) for exact
//! first derivatives by forward-mode automatic differentiation (Griewank
//! and Walther, *Evaluating Derivatives*, 2nd ed., 2008, chapter 3): the
//! right-hand side and the outputs are written once, generic over
//! [`Real`], and evaluated with duals seeded along a direction they give
//! the value and the directional derivative in one pass, to rounding.
//!
//! The `f64` monomorphization is the model as it was, operation for
//! operation (nalgebra's `RealField` for `f64` calls the same `std`
//! functions), so simulation results stay bit for bit the same.

use nalgebra::RealField;
use num_dual::Dual64;

/// A scalar the model's evaluation runs on: `f64` or [`Dual64`].
///
/// Branches of the model (saturation, dead zone, the wave fit's
/// iteration, the pitch singularity) test the value part ([`Real::re`]),
/// so a dual number takes the branch its value takes and carries the
/// derivative of that branch: the one-sided derivative on a kink, exact
/// everywhere else.
pub trait Real: RealField + Copy + From<f64> {
    /// Whether this is a dual number (which the model's caches skip).
    const DUAL: bool;

    /// The value: `f64` itself, a dual number's real part.
    fn re(self) -> f64;

    /// The number with value `re` and the derivative part of `self` (for
    /// `f64`, `re`): where the model corrects a value to rounding by a
    /// series whose derivative would be less accurate than the value's
    /// (the wave fit's last Newton step), the derivative is taken from
    /// the exact expression and the value from the series.
    fn with_re(self, re: f64) -> Self;

    /// The bit pattern of an `f64`, for the model's caches; `None` for a
    /// dual number, which is never cached.
    fn bits(self) -> Option<u64>;
}

impl Real for f64 {
    const DUAL: bool = false;

    #[inline]
    fn re(self) -> f64 {
        self
    }

    #[inline]
    fn with_re(self, re: f64) -> Self {
        re
    }

    #[inline]
    fn bits(self) -> Option<u64> {
        Some(self.to_bits())
    }
}

impl Real for Dual64 {
    const DUAL: bool = true;

    #[inline]
    fn re(self) -> f64 {
        self.re
    }

    #[inline]
    fn with_re(self, re: f64) -> Self {
        Dual64::new(re, self.eps)
    }

    #[inline]
    fn bits(self) -> Option<u64> {
        None
    }
}

/// `x` as a scalar `S` (exact: `f64` is a subset of every [`Real`]).
#[inline]
pub fn lit<S: Real>(x: f64) -> S {
    S::from(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dual_number_carries_the_derivative_of_a_composition() {
        // d/dx (sin x cos x + x^2) = cos 2x + 2x; at x = 0.3 exactly
        // cos(0.6) + 0.6 to rounding (a few ulps of a number near 1.4).
        fn f<S: Real>(x: S) -> S {
            let (s, co) = x.sin_cos();
            s * co + x * x
        }
        let x = Dual64::new(0.3, 1.0);
        let y = f(x);
        assert_eq!(y.re, f(0.3));
        assert!((y.eps - (0.6f64.cos() + 0.6)).abs() < 4.0 * f64::EPSILON);
        assert_eq!(x.with_re(2.0), Dual64::new(2.0, 1.0));
        assert_eq!(Real::bits(x), None);
        assert_eq!(Real::bits(0.5f64), Some(0.5f64.to_bits()));
    }
}
