//! The two interfaces an instance can be of, in FMI 2.0 as in FMI 3.0:
//! Co-Simulation (the FMU steps itself) and Model Exchange (the importer
//! integrates the model's derivatives).

/// The interface of an instance, for its life (the fmuType of
/// fmi2Instantiate; which of fmi3InstantiateCoSimulation and
/// fmi3InstantiateModelExchange made it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Interface {
    /// fmi2CoSimulation, fmi3InstantiateCoSimulation.
    CoSimulation,
    /// fmi2ModelExchange, fmi3InstantiateModelExchange.
    ModelExchange,
}

impl Interface {
    /// The standard's name of the interface, for messages.
    pub const fn name(self) -> &'static str {
        match self {
            Interface::CoSimulation => "Co-Simulation",
            Interface::ModelExchange => "Model Exchange",
        }
    }
}
