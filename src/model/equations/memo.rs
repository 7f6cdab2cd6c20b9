//! The evaluation cache: the last successful derivative evaluation.

use crate::model::io::inputs::Inputs;

/// The last successful derivative evaluation: the inputs in effect and the
/// state y (bit patterns), and f(y). The body is fixed for a [`Fish`](crate::model::Fish) and
/// the derivative depends on t only through the inputs, so an evaluation
/// with the same inputs and y returns this dy bit for bit: the first RK4
/// stage of a step repeats the output refresh that ended the previous
/// advance.
#[derive(Debug, Clone, PartialEq)]
pub(in crate::model) struct Memo {
    valid: bool,
    inputs: [u64; 6],
    y: Vec<u64>,
    dy: Vec<f64>,
}

impl Memo {
    pub(in crate::model) fn new(len: usize) -> Self {
        Memo {
            valid: false,
            inputs: [0; 6],
            y: vec![0; len],
            dy: vec![0.0; len],
        }
    }

    /// dy if (inputs, y) is the stored evaluation's.
    pub(in crate::model) fn get(&self, inputs: &Inputs, y: &[f64]) -> Option<&[f64]> {
        let hit = self.valid
            && self.y.len() == y.len()
            && self.inputs == inputs.bits()
            && self.y.iter().zip(y).all(|(a, b)| *a == b.to_bits());
        hit.then_some(self.dy.as_slice())
    }

    /// Forgets the stored evaluation (the workspace is about to change).
    pub(in crate::model) fn invalidate(&mut self) {
        self.valid = false;
    }

    pub(in crate::model) fn set(&mut self, inputs: &Inputs, y: &[f64], dy: &[f64]) {
        if self.y.len() != y.len() || self.dy.len() != dy.len() {
            self.valid = false;
            return;
        }
        self.inputs = inputs.bits();
        for (a, b) in self.y.iter_mut().zip(y) {
            *a = b.to_bits();
        }
        self.dy.copy_from_slice(dy);
        self.valid = true;
    }
}
