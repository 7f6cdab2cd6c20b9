//! The seam between the generic FMI layer and a model: the [`Slave`] trait
//! and the [`Values`] store that the layer keeps for every variable.

use super::hooks::{ModelExchangeHooks, ModelExchangeInfo};
use super::variables::{ModelInfo, ValueReference};
use crate::interface::Interface;

pub use super::values::{Scalar, StepError, Values};

/// A model behind the generic FMI layer: FMI 2.0 and FMI 3.0, Co-Simulation
/// (and Model Exchange for a model that implements
/// [`ModelExchange`](crate::model_exchange::ModelExchange)).
///
/// The layer checks everything generic (call sequence, value references,
/// causality and variability, NaN and infinities, min and max) before it
/// calls these methods, and keeps the [`Values`] store; a model only does
/// what only it can.
pub trait Slave: Clone + Send + Sized + 'static {
    /// The static description of the FMU (the source of modelDescription.xml).
    fn info() -> &'static ModelInfo;

    /// The model's Model Exchange interface: `None` (the default) for a
    /// Co-Simulation-only model; a model that implements
    /// [`ModelExchange`](crate::model_exchange::ModelExchange) sets it to
    /// `Some(ModelExchangeHooks::of())`. It decides whether fmi2Instantiate
    /// accepts fmi2ModelExchange, whether the XML has `<ModelExchange>`,
    /// and which symbols the packager expects.
    const MODEL_EXCHANGE: Option<ModelExchangeHooks<Self>> = None;

    /// Model-specific validation of a Real value about to be set (beyond
    /// finiteness and [min, max], which the layer has checked). An `Err`
    /// names the problem; the layer rejects the value and keeps the old one.
    fn check_real(vr: ValueReference, value: f64) -> Result<(), String> {
        let _ = (vr, value);
        Ok(())
    }

    /// Whether the model computes directional derivatives
    /// ([`Slave::directional_derivative`]): `providesDirectionalDerivative`
    /// of modelDescription.xml (Co-Simulation and Model Exchange alike) and
    /// part of the GUID. False by default: fmi2GetDirectionalDerivative then
    /// logs that it is not provided and returns fmi2Error.
    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = false;

    /// The directional derivative `dv_unknown = (d unknown / d known) dv_known`
    /// (FMI 2.0.4, section 2.1.9) at time `t`, the model's current states
    /// and the inputs and parameters in `values`: for every value reference
    /// in `unknown` (a Real output, or a state derivative of the table),
    /// the derivative along the seed `dv_known[k]` on `known[k]` (a Real
    /// input, or in Model Exchange a continuous state, the variable its
    /// derivative is [`derivative_of`](crate::variables::Variable::derivative_of)),
    /// written to `dv_unknown` in the order of `unknown`. A known listed
    /// twice contributes both seeds. `interface` is the instance's: in
    /// Model Exchange the states are knowns and a state variable's value is
    /// the importer's state (as [`ModelExchange::outputs`](crate::model_exchange::ModelExchange::outputs)
    /// writes it), in Co-Simulation only the inputs are knowns.
    ///
    /// The layer has checked the call sequence, that `known` and `dv_known`
    /// have the same length and `unknown` and `dv_unknown` too, that every
    /// unknown and known is one the standard allows in the current mode,
    /// and that every seed is finite; it checks the results for finiteness.
    /// Called only when [`Slave::PROVIDES_DIRECTIONAL_DERIVATIVE`] is true
    /// (the default answers that it is not provided). `&mut self` for a
    /// workspace, as in [`ModelExchange::derivatives`](crate::model_exchange::ModelExchange::derivatives):
    /// the states stay as they were.
    #[allow(clippy::too_many_arguments)]
    fn directional_derivative(
        &mut self,
        interface: Interface,
        values: &Values,
        t: f64,
        known: &[ValueReference],
        dv_known: &[f64],
        unknown: &[ValueReference],
        dv_unknown: &mut [f64],
    ) -> Result<(), StepError> {
        let _ = (interface, values, t, known, dv_known, unknown, dv_unknown);
        Err(StepError::Error(
            "directional derivatives are not provided by this model".into(),
        ))
    }

    /// Builds the model from the parameters and inputs in `values` at
    /// `start_time` and writes the initial outputs into `values`. Called at
    /// fmi2ExitInitializationMode, and in Initialization mode to answer a get
    /// of a calculated output.
    fn initialize(values: &mut Values, start_time: f64) -> Result<Self, String>;

    /// Advances from `t` to `t + h`, reading inputs from `values` (and their
    /// derivatives, [`Values::real_derivative`], where it interpolates: u +
    /// du/dt (t' - t), FMI 2.0 section 4.2.1) and writing outputs.
    /// On `Err`, `self` and `values` must be left exactly as they were (the
    /// step is atomic: integrate into scratch space, commit on success), so
    /// the layer needs no copy and the hot path allocates nothing.
    fn do_step(&mut self, values: &mut Values, t: f64, h: f64) -> Result<(), StepError>;

    /// Appends the model's internal state (not the [`Values`]) to `out`, as
    /// position-independent bytes.
    fn serialize(&self, out: &mut Vec<u8>);

    /// Rebuilds a model from bytes written by [`Slave::serialize`]; `values`
    /// have already been restored.
    fn deserialize(bytes: &[u8], values: &Values) -> Result<Self, String>;
}

/// What a model offers beyond its table and Co-Simulation, which the XML
/// and the GUID describe: its Model Exchange interface, if any, and
/// whether it computes directional derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Capabilities {
    /// The Model Exchange description (`None`: Co-Simulation only).
    pub model_exchange: Option<ModelExchangeInfo>,
    /// `providesDirectionalDerivative` of both interfaces.
    pub provides_directional_derivative: bool,
}

impl Capabilities {
    /// A Co-Simulation-only model without directional derivatives.
    pub const CO_SIMULATION: Capabilities = Capabilities {
        model_exchange: None,
        provides_directional_derivative: false,
    };

    /// The capabilities of model `S`, from its [`Slave`] implementation.
    pub fn of<S: Slave>() -> Capabilities {
        Capabilities {
            model_exchange: S::MODEL_EXCHANGE.map(|h| h.info),
            provides_directional_derivative: S::PROVIDES_DIRECTIONAL_DERIVATIVE,
        }
    }
}
