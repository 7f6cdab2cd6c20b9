//! The names of the functions [`export_fmi2!`](crate::export_fmi2) defines:
//! the 34 common and Co-Simulation functions of FMI 2.0 (fmi2Functions.h)
//! for every model, and the 10 Model Exchange functions for a model that
//! offers Model Exchange, for the tests and the packager that check a
//! library's exports.

/// The 34 common and Co-Simulation functions of FMI 2.0, in the order of
/// fmi2Functions.h: what `export_fmi2!(Model)` exports.
pub const FMI2_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// The 10 Model Exchange functions of FMI 2.0, in the order of
/// fmi2Functions.h: what `export_fmi2!(Model, model_exchange)` exports
/// besides [`FMI2_FUNCTIONS`].
pub const FMI2_ME_FUNCTIONS: [&str; 10] = [
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
];

/// Every function a model's library exports: [`FMI2_FUNCTIONS`], and
/// [`FMI2_ME_FUNCTIONS`] too when `model_exchange` (the model sets
/// [`Slave::MODEL_EXCHANGE`](crate::slave::Slave::MODEL_EXCHANGE)).
pub fn fmi2_functions(model_exchange: bool) -> Vec<&'static str> {
    let mut names = FMI2_FUNCTIONS.to_vec();
    if model_exchange {
        names.extend_from_slice(&FMI2_ME_FUNCTIONS);
    }
    names
}
