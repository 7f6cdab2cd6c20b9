//! Exact directional derivatives of the right-hand side and the outputs by
//! forward-mode automatic differentiation: the model's evaluation
//! (`dynamics::evaluate`, generic over
//! [`Real`](crate::model::Real)) run once on dual numbers `y + eps dy`,
//! `u + eps du` gives f(y, u) and the outputs in the value parts and
//! `J_y dy + J_u du` in the derivative parts, to rounding (Griewank and
//! Walther, *Evaluating Derivatives*, 2nd ed., 2008, section 3.1). No step
//! size, no truncation error: the derivative of every elementary operation
//! is applied exactly. At a kink of the model (the servo's voltage limit,
//! a dead zone's edge) it is the one-sided derivative of the branch the
//! value takes.

use num_dual::Dual64;

use super::body::Body;
use super::dynamics::evaluate;
use super::layout::Layout;
use super::workspace::Workspace;
use crate::model::io::error::ModelError;
use crate::model::io::inputs::Inputs;
use crate::model::io::outputs::{JointOutput, Outputs};

/// What one directional derivative gives: the outputs, with the state
/// ([`Outputs::state`]) and dy/dt ([`Outputs::state_rate`]), evaluated on
/// dual numbers: each value's real part is the output at the point (equal
/// to an `f64` evaluation), its derivative part the output's derivative
/// along the direction. Whatever is computed from the outputs is computed
/// from these dual values, so that its derivative is differentiated too
/// (the FMU's output variables: [`crate::table::TailTable::write_outputs_as`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Tangent {
    /// The outputs in dual numbers: `state` carries the direction of the
    /// state itself, `state_rate` the derivative of dy/dt.
    pub outputs: Outputs<Dual64>,
}

impl Tangent {
    /// The outputs at the point (the value parts).
    pub fn value(&self) -> Outputs {
        self.outputs.map(|v| v.re)
    }

    /// The derivatives of the outputs' own fields along the direction (the
    /// derivative parts).
    pub fn derivative(&self) -> Outputs {
        self.outputs.map(|v| v.eps)
    }
}

/// The directional derivative at state `y` (time `t`, which only labels
/// the outputs) with `inputs` held, along `dy` (one value per state, in
/// the layout of [`Fish::state`](crate::model::Fish::state)) and `du`, with the
/// held servo `command` if there is one. Errors as for an evaluation (and
/// for the direction's length or a non-finite direction).
pub(in crate::model) fn directional_derivative(
    body: &Body,
    command: Option<&[f64]>,
    t: f64,
    y: &[f64],
    inputs: &Inputs,
    dy: &[f64],
    du: &Inputs,
) -> Result<Tangent, ModelError> {
    inputs.validate()?;
    if dy.len() != y.len() {
        return Err(ModelError::InvalidInput(format!(
            "a state direction of length {} given, {} expected",
            dy.len(),
            y.len()
        )));
    }
    if dy.iter().chain(&du.to_array()).any(|v| !v.is_finite()) {
        return Err(ModelError::InvalidInput(
            "the direction must be finite".into(),
        ));
    }
    let n = body.tail.len();
    let y_dual: Vec<Dual64> = y.iter().zip(dy).map(|(&v, &d)| Dual64::new(v, d)).collect();
    let (u, d) = (inputs.to_array(), du.to_array());
    let inputs_dual = Inputs::from_array(std::array::from_fn(|i| Dual64::new(u[i], d[i])));
    let mut ws = Workspace::<Dual64>::new(n);
    let mut rate = vec![Dual64::from(0.0); Layout { n }.len()];
    let mut record = Outputs::<Dual64> {
        joints: vec![JointOutput::default(); n],
        ..Outputs::default()
    };
    evaluate(
        body,
        &inputs_dual,
        command,
        t,
        &y_dual,
        &mut rate,
        &mut ws,
        Some(&mut record),
    )?;
    record.time = t;
    record.state = y_dual;
    record.state_rate = rate;
    Ok(Tangent { outputs: record })
}
