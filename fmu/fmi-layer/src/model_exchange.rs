//! FMI 2.0 Model Exchange, the model's side: the [`ModelExchange`] trait a
//! model implements to offer the interface, and what the layer derives
//! from the variable table for it.
//!
//! A model opts in with two declarations that the compiler keeps together:
//! it implements [`ModelExchange`], and its [`Slave`] implementation sets
//! [`Slave::MODEL_EXCHANGE`] to `Some(ModelExchangeHooks::of())`. The
//! export macro's Model Exchange form (`export_fmi2!(Model, model_exchange)`)
//! refuses to compile for a model without it, and the Co-Simulation-only
//! form (`export_fmi2!(Model)`) for a model with it, so the symbols, the
//! `<ModelExchange>` element of the XML and the GUID always agree.
//!
//! # States and derivatives
//! The continuous states are variables of the table. Each state's time
//! derivative is a variable too, marked with
//! [`Variable::derivative_of`](crate::variables::Variable::derivative_of)
//! (the `derivative` attribute of FMI 2.0). The derivatives in
//! value-reference order are ModelStructure/Derivatives, and their order
//! is the order of the state vector x of fmi2GetContinuousStates,
//! fmi2SetContinuousStates, fmi2GetDerivatives and
//! fmi2GetNominalsOfContinuousStates (FMI 2.0.4, section 2.2.8).
//!
//! # What the layer does, what the model does
//! The layer checks the call sequence (FMI 2.0.4, section 3.2.3, in
//! [`fmi2::machine`](crate::fmi2::machine); FMI 3.0 in
//! [`fmi3::machine`](crate::fmi3::machine)), the array sizes against the
//! table, NULL pointers and non-finite states or times, and keeps the
//! time. The model
//! only computes: its states, their derivatives, its outputs at the current
//! time, states and inputs, and optionally event indicators, the event
//! iteration and what happens after an integrator step.

use super::slave::{Slave, StepError, Values};

pub use super::hooks::{CompletedStep, EventUpdate, ModelExchangeHooks, ModelExchangeInfo};
use super::variables::{ModelInfo, ValueReference};

/// A model behind the Model Exchange interface of the layer (FMI 2.0.4,
/// chapter 3): an ODE `dx/dt = f(x, u, p, t)` with outputs `y = g(x, u, p, t)`.
///
/// The model is built by [`Slave::initialize`] at fmi2ExitInitializationMode,
/// as in Co-Simulation; from then on the importer's integrator owns the
/// time and the continuous states. Every method sees the states through
/// `self`, the inputs and parameters through [`Values`] and the time as
/// `t`; the slices have exactly the lengths the table declares (the layer
/// checks the importer's sizes before calling).
pub trait ModelExchange: Slave {
    /// The number of event indicators (`numberOfEventIndicators`); 0 for a
    /// model without state events.
    const NUMBER_OF_EVENT_INDICATORS: usize = 0;

    /// Writes the continuous states x, in the order of the table's
    /// derivatives.
    fn continuous_states(&self, x: &mut [f64]);

    /// Replaces the continuous states by `x` (finite: the layer has
    /// checked). A state the model cannot use is reported by the next
    /// evaluation ([`derivatives`](ModelExchange::derivatives),
    /// [`outputs`](ModelExchange::outputs)).
    fn set_continuous_states(&mut self, x: &[f64]);

    /// Writes dx/dt at time `t` for the current states and the inputs and
    /// parameters in `values`. [`StepError::Discard`] when the state or
    /// time is outside the model's domain (the integrator may retry with a
    /// smaller step, FMI 2.0.4 section 2.1.3); the layer then keeps `dx`
    /// as it was.
    ///
    /// `&mut self`: a model may keep a workspace or a memo of its last
    /// evaluation in itself (an evaluation changes no state the importer
    /// sees: the continuous states stay as set).
    fn derivatives(&mut self, values: &Values, t: f64, dx: &mut [f64]) -> Result<(), StepError>;

    /// Writes every variable the model computes (outputs, locals, the
    /// derivative variables) into `values`, for time `t` and the current
    /// states and inputs. The layer calls it on a copy of its values
    /// before answering an fmi2Get call whose arguments changed (`&mut
    /// self` for a workspace, as in [`derivatives`](ModelExchange::derivatives)).
    fn outputs(&mut self, values: &mut Values, t: f64) -> Result<(), StepError>;

    /// The nominal values of the continuous states (1 by default, as the
    /// `nominal` attribute's default); legal from fmi2Instantiate on, so
    /// only parameters are at hand.
    fn nominals(values: &Values, nominals: &mut [f64]) {
        let _ = values;
        nominals.fill(1.0);
    }

    /// Writes the event indicators z at time `t` (none by default).
    fn event_indicators(&self, values: &Values, t: f64, z: &mut [f64]) -> Result<(), StepError> {
        let _ = (values, t, z);
        Ok(())
    }

    /// After an accepted integrator step at time `t`: whether an event is
    /// needed (none by default). On `Err`, `self` must be left as it was.
    fn completed_integrator_step(
        &mut self,
        values: &Values,
        t: f64,
    ) -> Result<CompletedStep, String> {
        let _ = (values, t);
        Ok(CompletedStep::default())
    }

    /// One step of the event iteration at time `t` (fmi2NewDiscreteStates):
    /// updates discrete states and outputs in `values`. By default nothing
    /// changes and no time event is known. On `Err`, `self` and `values`
    /// must be left as they were.
    fn update_discrete_states(
        &mut self,
        values: &mut Values,
        t: f64,
    ) -> Result<EventUpdate, String> {
        let _ = (values, t);
        Ok(EventUpdate::default())
    }
}

impl<S: ModelExchange> ModelExchangeHooks<S> {
    /// The hooks of model `S`: what its `Slave` implementation sets
    /// [`Slave::MODEL_EXCHANGE`] to (`Some(ModelExchangeHooks::of())`).
    pub const fn of() -> Self {
        ModelExchangeHooks {
            info: ModelExchangeInfo {
                number_of_event_indicators: S::NUMBER_OF_EVENT_INDICATORS,
            },
            continuous_states: S::continuous_states,
            set_continuous_states: S::set_continuous_states,
            derivatives: S::derivatives,
            outputs: S::outputs,
            nominals: S::nominals,
            event_indicators: S::event_indicators,
            completed_integrator_step: S::completed_integrator_step,
            update_discrete_states: S::update_discrete_states,
        }
    }
}

/// The Model Exchange description of model `S`, `None` for a
/// Co-Simulation-only model.
pub fn info_of<S: Slave>() -> Option<ModelExchangeInfo> {
    S::MODEL_EXCHANGE.map(|h| h.info)
}

/// The continuous states of a table: `(derivative, state)` value-reference
/// pairs, in the order of the state vector (the derivatives' value-reference
/// order).
pub fn states(info: &ModelInfo) -> impl Iterator<Item = (ValueReference, ValueReference)> + '_ {
    (0u32..)
        .zip(info.variables)
        .filter_map(|(vr, v)| v.derivative.map(|state| (vr, state)))
}

/// The number of continuous states of a table (nx).
pub fn number_of_states(info: &ModelInfo) -> usize {
    states(info).count()
}
