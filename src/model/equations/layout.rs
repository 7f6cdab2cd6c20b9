//! Where each coordinate lives in the state vector.

/// Number of head coordinates.
pub(in crate::model) const NH: usize = 6;

/// Index layout of the state vector y = \[eta(6), nu(6), theta(n), dtheta(n), phase\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(in crate::model) struct Layout {
    /// Number of tail links.
    pub(in crate::model) n: usize,
}

impl Layout {
    pub(in crate::model) const ETA: usize = 0;
    pub(in crate::model) const NU: usize = 6;
    pub(in crate::model) const THETA: usize = 12;
    pub(in crate::model) fn dtheta(&self) -> usize {
        Self::THETA + self.n
    }
    pub(in crate::model) fn phase(&self) -> usize {
        Self::THETA + 2 * self.n
    }
    pub(in crate::model) fn len(&self) -> usize {
        Self::THETA + 2 * self.n + 1
    }
}
