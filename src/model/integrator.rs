//! Fixed-step integration on a time grid. (STUB: being written)

/// A first-order ODE system dy/dt = f(t, y).
pub trait OdeSystem {
    /// The error a derivative evaluation may return.
    type Error;
    /// Writes f(t, y) into `dy` (same length as `y`).
    fn derivative(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Self::Error>;
}
