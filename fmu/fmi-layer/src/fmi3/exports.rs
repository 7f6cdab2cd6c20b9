//! The C ABI of FMI 3.0: every function of `fmi3Functions.h` (common,
//! Model Exchange, Co-Simulation and Scheduled Execution), each a one-line
//! call into [`crate::fmi3::ffi`] with the model type, generated for a
//! model by [`export_fmi3!`](crate::export_fmi3).
//!
//! ```ignore
//! pub mod exports {
//!     fmi_layer::export_fmi3!(crate::MySlave);
//! }
//! ```
//!
//! Each function is checked against the standard's own typedef
//! (`fmi3FunctionTypes.h`, via fmi-sys) when the model crate compiles.
//! The functions keep the standard's parameter names (an argument the
//! FMU never reads has a leading underscore). What the FMU answers for
//! each is in docs/FMI_FUNCTIONS.md; the functions of what this layer does
//! not offer (Scheduled Execution, clocks, Configuration Mode, derivatives)
//! log why and return fmi3Error (an instantiate function NULL).
//!
//! # Safety
//! Every function has the contract the FMI 3.0 standard gives it; the
//! layer checks what a C API can check (NULL pointers, the instance and
//! FMU-state tags, the call sequence, the values) and never lets a panic
//! unwind into the importer.

/// The names of the functions [`export_fmi3!`](crate::export_fmi3) defines,
/// in its order: every function of the FMI 3.0 headers.
pub const FMI3_FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

/// Defines the `fmi3*` functions of FMI 3.0, `#[no_mangle]` and
/// `extern "C"`, for the model `$model` (a type implementing
/// [`Slave`](crate::slave::Slave); Model Exchange instances for a model
/// that implements [`ModelExchange`](crate::model_exchange::ModelExchange)),
/// in the module where it is invoked. Once per cdylib, and not in a
/// library that also exports FMI 2.0 from the same crate's version script.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        #[allow(unused_imports)]
        use $crate::fmi_sys::fmi3::*;

        #[unsafe(no_mangle)]
        #[allow(
            non_snake_case,
            unused_unsafe,
            clippy::missing_safety_doc,
            clippy::too_many_arguments
        )]
        pub unsafe extern "C" fn fmi3GetVersion() -> *const ::std::os::raw::c_char {
            // SAFETY: the importer upholds fmi3GetVersion's contract.
            unsafe { $crate::fmi3::ffi::get_version() }
        }

        $crate::__export_fmi3_functions! {
            $model;
            fn fmi3SetDebugLogging(
                instance: fmi3Instance,
                loggingOn: fmi3Boolean,
                nCategories: usize,
                categories: *const fmi3String,
            ) -> fmi3Status => set_debug_logging(instance, loggingOn, nCategories, categories);
            fn fmi3InstantiateModelExchange(
                instanceName: fmi3String,
                instantiationToken: fmi3String,
                resourcePath: fmi3String,
                visible: fmi3Boolean,
                loggingOn: fmi3Boolean,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: fmi3LogMessageCallback,
            ) -> fmi3Instance => instantiate_model_exchange(
                instanceName, instantiationToken, resourcePath, visible, loggingOn,
                instanceEnvironment, logMessage,
            );
            fn fmi3InstantiateCoSimulation(
                instanceName: fmi3String,
                instantiationToken: fmi3String,
                resourcePath: fmi3String,
                visible: fmi3Boolean,
                loggingOn: fmi3Boolean,
                eventModeUsed: fmi3Boolean,
                earlyReturnAllowed: fmi3Boolean,
                _requiredIntermediateVariables: *const fmi3ValueReference,
                _nRequiredIntermediateVariables: usize,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: fmi3LogMessageCallback,
                _intermediateUpdate: fmi3IntermediateUpdateCallback,
            ) -> fmi3Instance => instantiate_co_simulation(
                instanceName, instantiationToken, resourcePath, visible, loggingOn, eventModeUsed,
                earlyReturnAllowed, instanceEnvironment, logMessage,
            );
            fn fmi3InstantiateScheduledExecution(
                _instanceName: fmi3String,
                _instantiationToken: fmi3String,
                _resourcePath: fmi3String,
                _visible: fmi3Boolean,
                _loggingOn: fmi3Boolean,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: fmi3LogMessageCallback,
                _clockUpdate: fmi3ClockUpdateCallback,
                _lockPreemption: fmi3LockPreemptionCallback,
                _unlockPreemption: fmi3UnlockPreemptionCallback,
            ) -> fmi3Instance => instantiate_scheduled_execution(instanceEnvironment, logMessage);
            fn fmi3FreeInstance(instance: fmi3Instance) => free_instance(instance);
            fn fmi3EnterInitializationMode(
                instance: fmi3Instance,
                toleranceDefined: fmi3Boolean,
                tolerance: fmi3Float64,
                startTime: fmi3Float64,
                stopTimeDefined: fmi3Boolean,
                stopTime: fmi3Float64,
            ) -> fmi3Status => enter_initialization_mode(
                instance, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime,
            );
            fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status
                => exit_initialization_mode(instance);
            fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status
                => enter_event_mode(instance);
            fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status => terminate(instance);
            fn fmi3Reset(instance: fmi3Instance) -> fmi3Status => reset(instance);
        }

        // The gets and sets of the values, one type each.
        $crate::__export_fmi3_functions! {
            $model;
            values fmi3GetFloat32(*mut fmi3Float32) => get_float32;
            values fmi3GetFloat64(*mut fmi3Float64) => get_float64;
            values fmi3GetInt8(*mut fmi3Int8) => get_int8;
            values fmi3GetUInt8(*mut fmi3UInt8) => get_uint8;
            values fmi3GetInt16(*mut fmi3Int16) => get_int16;
            values fmi3GetUInt16(*mut fmi3UInt16) => get_uint16;
            values fmi3GetInt32(*mut fmi3Int32) => get_int32;
            values fmi3GetUInt32(*mut fmi3UInt32) => get_uint32;
            values fmi3GetInt64(*mut fmi3Int64) => get_int64;
            values fmi3GetUInt64(*mut fmi3UInt64) => get_uint64;
            values fmi3GetBoolean(*mut fmi3Boolean) => get_boolean;
            values fmi3GetString(*mut fmi3String) => get_string;
            fn fmi3GetBinary(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                _valueSizes: *mut usize,
                values: *mut fmi3Binary,
                nValues: usize,
            ) -> fmi3Status => get_binary(
                instance, valueReferences, nValueReferences, values, nValues,
            );
            clock fmi3GetClock(_values: *mut fmi3Clock) => GetClock;
            values fmi3SetFloat32(*const fmi3Float32) => set_float32;
            values fmi3SetFloat64(*const fmi3Float64) => set_float64;
            values fmi3SetInt8(*const fmi3Int8) => set_int8;
            values fmi3SetUInt8(*const fmi3UInt8) => set_uint8;
            values fmi3SetInt16(*const fmi3Int16) => set_int16;
            values fmi3SetUInt16(*const fmi3UInt16) => set_uint16;
            values fmi3SetInt32(*const fmi3Int32) => set_int32;
            values fmi3SetUInt32(*const fmi3UInt32) => set_uint32;
            values fmi3SetInt64(*const fmi3Int64) => set_int64;
            values fmi3SetUInt64(*const fmi3UInt64) => set_uint64;
            values fmi3SetBoolean(*const fmi3Boolean) => set_boolean;
            values fmi3SetString(*const fmi3String) => set_string;
            fn fmi3SetBinary(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                _valueSizes: *const usize,
                values: *const fmi3Binary,
                nValues: usize,
            ) -> fmi3Status => set_binary(
                instance, valueReferences, nValueReferences, values, nValues,
            );
            clock fmi3SetClock(_values: *const fmi3Clock) => SetClock;
        }

        // Dependencies, FMU states, derivatives, configuration and clocks.
        $crate::__export_fmi3_functions! {
            $model;
            fn fmi3GetNumberOfVariableDependencies(
                instance: fmi3Instance,
                valueReference: fmi3ValueReference,
                _nDependencies: *mut usize,
            ) -> fmi3Status => variable_dependencies(
                instance, $crate::fmi3::machine::Call3::GetNumberOfVariableDependencies,
                valueReference,
            );
            fn fmi3GetVariableDependencies(
                instance: fmi3Instance,
                dependent: fmi3ValueReference,
                _elementIndicesOfDependent: *mut usize,
                _independents: *mut fmi3ValueReference,
                _elementIndicesOfIndependents: *mut usize,
                _dependencyKinds: *mut fmi3DependencyKind,
                _nDependencies: usize,
            ) -> fmi3Status => variable_dependencies(
                instance, $crate::fmi3::machine::Call3::GetVariableDependencies, dependent,
            );
            fn fmi3GetFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status
                => get_fmu_state(instance, FMUState);
            fn fmi3SetFMUState(instance: fmi3Instance, FMUState: fmi3FMUState) -> fmi3Status
                => set_fmu_state(instance, FMUState);
            fn fmi3FreeFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status
                => free_fmu_state(instance, FMUState);
            fn fmi3SerializedFMUStateSize(
                instance: fmi3Instance,
                FMUState: fmi3FMUState,
                size: *mut usize,
            ) -> fmi3Status => serialized_fmu_state_size(instance, FMUState, size);
            fn fmi3SerializeFMUState(
                instance: fmi3Instance,
                FMUState: fmi3FMUState,
                serializedState: *mut fmi3Byte,
                size: usize,
            ) -> fmi3Status => serialize_fmu_state(instance, FMUState, serializedState, size);
            fn fmi3DeserializeFMUState(
                instance: fmi3Instance,
                serializedState: *const fmi3Byte,
                size: usize,
                FMUState: *mut fmi3FMUState,
            ) -> fmi3Status => deserialize_fmu_state(instance, serializedState, size, FMUState);
            fn fmi3GetDirectionalDerivative(
                instance: fmi3Instance,
                unknowns: *const fmi3ValueReference,
                nUnknowns: usize,
                knowns: *const fmi3ValueReference,
                nKnowns: usize,
                seed: *const fmi3Float64,
                nSeed: usize,
                sensitivity: *mut fmi3Float64,
                nSensitivity: usize,
            ) -> fmi3Status => get_directional_derivative(
                instance, unknowns, nUnknowns, knowns, nKnowns, seed, nSeed, sensitivity,
                nSensitivity,
            );
            fn fmi3GetAdjointDerivative(
                instance: fmi3Instance,
                _unknowns: *const fmi3ValueReference,
                _nUnknowns: usize,
                _knowns: *const fmi3ValueReference,
                _nKnowns: usize,
                _seed: *const fmi3Float64,
                _nSeed: usize,
                _sensitivity: *mut fmi3Float64,
                _nSensitivity: usize,
            ) -> fmi3Status => derivative_call(
                instance, $crate::fmi3::machine::Call3::GetAdjointDerivative,
            );
            fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status
                => enter_configuration_mode(instance);
            fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status
                => exit_configuration_mode(instance);
            clock fmi3GetIntervalDecimal(
                _intervals: *mut fmi3Float64,
                _qualifiers: *mut fmi3IntervalQualifier,
            ) => GetIntervalDecimal;
            clock fmi3GetIntervalFraction(
                _counters: *mut fmi3UInt64,
                _resolutions: *mut fmi3UInt64,
                _qualifiers: *mut fmi3IntervalQualifier,
            ) => GetIntervalFraction;
            clock fmi3GetShiftDecimal(_shifts: *mut fmi3Float64) => GetShiftDecimal;
            clock fmi3GetShiftFraction(
                _counters: *mut fmi3UInt64,
                _resolutions: *mut fmi3UInt64,
            ) => GetShiftFraction;
            clock fmi3SetIntervalDecimal(_intervals: *const fmi3Float64) => SetIntervalDecimal;
            clock fmi3SetIntervalFraction(
                _counters: *const fmi3UInt64,
                _resolutions: *const fmi3UInt64,
            ) => SetIntervalFraction;
            clock fmi3SetShiftDecimal(_shifts: *const fmi3Float64) => SetShiftDecimal;
            clock fmi3SetShiftFraction(
                _counters: *const fmi3UInt64,
                _resolutions: *const fmi3UInt64,
            ) => SetShiftFraction;
        }

        // Model Exchange, Co-Simulation and Scheduled Execution.
        $crate::__export_fmi3_functions! {
            $model;
            fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status
                => evaluate_discrete_states(instance);
            fn fmi3UpdateDiscreteStates(
                instance: fmi3Instance,
                discreteStatesNeedUpdate: *mut fmi3Boolean,
                terminateSimulation: *mut fmi3Boolean,
                nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
                valuesOfContinuousStatesChanged: *mut fmi3Boolean,
                nextEventTimeDefined: *mut fmi3Boolean,
                nextEventTime: *mut fmi3Float64,
            ) -> fmi3Status => update_discrete_states(
                instance, discreteStatesNeedUpdate, terminateSimulation,
                nominalsOfContinuousStatesChanged, valuesOfContinuousStatesChanged,
                nextEventTimeDefined, nextEventTime,
            );
            fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status
                => enter_continuous_time_mode(instance);
            fn fmi3CompletedIntegratorStep(
                instance: fmi3Instance,
                noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
                enterEventMode: *mut fmi3Boolean,
                terminateSimulation: *mut fmi3Boolean,
            ) -> fmi3Status => completed_integrator_step(
                instance, noSetFMUStatePriorToCurrentPoint, enterEventMode, terminateSimulation,
            );
            fn fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status
                => set_time(instance, time);
            fn fmi3SetContinuousStates(
                instance: fmi3Instance,
                continuousStates: *const fmi3Float64,
                nContinuousStates: usize,
            ) -> fmi3Status => set_continuous_states(instance, continuousStates, nContinuousStates);
            fn fmi3GetContinuousStateDerivatives(
                instance: fmi3Instance,
                derivatives: *mut fmi3Float64,
                nContinuousStates: usize,
            ) -> fmi3Status => get_continuous_state_derivatives(
                instance, derivatives, nContinuousStates,
            );
            fn fmi3GetEventIndicators(
                instance: fmi3Instance,
                eventIndicators: *mut fmi3Float64,
                nEventIndicators: usize,
            ) -> fmi3Status => get_event_indicators(instance, eventIndicators, nEventIndicators);
            fn fmi3GetContinuousStates(
                instance: fmi3Instance,
                continuousStates: *mut fmi3Float64,
                nContinuousStates: usize,
            ) -> fmi3Status => get_continuous_states(instance, continuousStates, nContinuousStates);
            fn fmi3GetNominalsOfContinuousStates(
                instance: fmi3Instance,
                nominals: *mut fmi3Float64,
                nContinuousStates: usize,
            ) -> fmi3Status => get_nominals_of_continuous_states(
                instance, nominals, nContinuousStates,
            );
            fn fmi3GetNumberOfEventIndicators(
                instance: fmi3Instance,
                nEventIndicators: *mut usize,
            ) -> fmi3Status => get_number_of(
                instance, $crate::fmi3::machine::Call3::GetNumberOfEventIndicators,
                nEventIndicators,
            );
            fn fmi3GetNumberOfContinuousStates(
                instance: fmi3Instance,
                nContinuousStates: *mut usize,
            ) -> fmi3Status => get_number_of(
                instance, $crate::fmi3::machine::Call3::GetNumberOfContinuousStates,
                nContinuousStates,
            );
            fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status => enter_step_mode(instance);
            fn fmi3GetOutputDerivatives(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                _orders: *const fmi3Int32,
                _values: *mut fmi3Float64,
                _nValues: usize,
            ) -> fmi3Status => get_output_derivatives(instance);
            fn fmi3DoStep(
                instance: fmi3Instance,
                currentCommunicationPoint: fmi3Float64,
                communicationStepSize: fmi3Float64,
                noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
                eventHandlingNeeded: *mut fmi3Boolean,
                terminateSimulation: *mut fmi3Boolean,
                earlyReturn: *mut fmi3Boolean,
                lastSuccessfulTime: *mut fmi3Float64,
            ) -> fmi3Status => do_step(
                instance, currentCommunicationPoint, communicationStepSize,
                noSetFMUStatePriorToCurrentPoint, eventHandlingNeeded, terminateSimulation,
                earlyReturn, lastSuccessfulTime,
            );
            fn fmi3ActivateModelPartition(
                instance: fmi3Instance,
                _clockReference: fmi3ValueReference,
                _activationTime: fmi3Float64,
            ) -> fmi3Status => activate_model_partition(instance);
        }

        // The standard's typedefs: a signature that differs does not compile.
        const _: fmi3GetVersionTYPE = Some(fmi3GetVersion);
        const _: fmi3SetDebugLoggingTYPE = Some(fmi3SetDebugLogging);
        const _: fmi3InstantiateModelExchangeTYPE = Some(fmi3InstantiateModelExchange);
        const _: fmi3InstantiateCoSimulationTYPE = Some(fmi3InstantiateCoSimulation);
        const _: fmi3InstantiateScheduledExecutionTYPE = Some(fmi3InstantiateScheduledExecution);
        const _: fmi3FreeInstanceTYPE = Some(fmi3FreeInstance);
        const _: fmi3EnterInitializationModeTYPE = Some(fmi3EnterInitializationMode);
        const _: fmi3ExitInitializationModeTYPE = Some(fmi3ExitInitializationMode);
        const _: fmi3EnterEventModeTYPE = Some(fmi3EnterEventMode);
        const _: fmi3TerminateTYPE = Some(fmi3Terminate);
        const _: fmi3ResetTYPE = Some(fmi3Reset);
        const _: fmi3GetFloat32TYPE = Some(fmi3GetFloat32);
        const _: fmi3GetFloat64TYPE = Some(fmi3GetFloat64);
        const _: fmi3GetInt8TYPE = Some(fmi3GetInt8);
        const _: fmi3GetUInt8TYPE = Some(fmi3GetUInt8);
        const _: fmi3GetInt16TYPE = Some(fmi3GetInt16);
        const _: fmi3GetUInt16TYPE = Some(fmi3GetUInt16);
        const _: fmi3GetInt32TYPE = Some(fmi3GetInt32);
        const _: fmi3GetUInt32TYPE = Some(fmi3GetUInt32);
        const _: fmi3GetInt64TYPE = Some(fmi3GetInt64);
        const _: fmi3GetUInt64TYPE = Some(fmi3GetUInt64);
        const _: fmi3GetBooleanTYPE = Some(fmi3GetBoolean);
        const _: fmi3GetStringTYPE = Some(fmi3GetString);
        const _: fmi3GetBinaryTYPE = Some(fmi3GetBinary);
        const _: fmi3GetClockTYPE = Some(fmi3GetClock);
        const _: fmi3SetFloat32TYPE = Some(fmi3SetFloat32);
        const _: fmi3SetFloat64TYPE = Some(fmi3SetFloat64);
        const _: fmi3SetInt8TYPE = Some(fmi3SetInt8);
        const _: fmi3SetUInt8TYPE = Some(fmi3SetUInt8);
        const _: fmi3SetInt16TYPE = Some(fmi3SetInt16);
        const _: fmi3SetUInt16TYPE = Some(fmi3SetUInt16);
        const _: fmi3SetInt32TYPE = Some(fmi3SetInt32);
        const _: fmi3SetUInt32TYPE = Some(fmi3SetUInt32);
        const _: fmi3SetInt64TYPE = Some(fmi3SetInt64);
        const _: fmi3SetUInt64TYPE = Some(fmi3SetUInt64);
        const _: fmi3SetBooleanTYPE = Some(fmi3SetBoolean);
        const _: fmi3SetStringTYPE = Some(fmi3SetString);
        const _: fmi3SetBinaryTYPE = Some(fmi3SetBinary);
        const _: fmi3SetClockTYPE = Some(fmi3SetClock);
        const _: fmi3GetNumberOfVariableDependenciesTYPE =
            Some(fmi3GetNumberOfVariableDependencies);
        const _: fmi3GetVariableDependenciesTYPE = Some(fmi3GetVariableDependencies);
        const _: fmi3GetFMUStateTYPE = Some(fmi3GetFMUState);
        const _: fmi3SetFMUStateTYPE = Some(fmi3SetFMUState);
        const _: fmi3FreeFMUStateTYPE = Some(fmi3FreeFMUState);
        const _: fmi3SerializedFMUStateSizeTYPE = Some(fmi3SerializedFMUStateSize);
        const _: fmi3SerializeFMUStateTYPE = Some(fmi3SerializeFMUState);
        const _: fmi3DeserializeFMUStateTYPE = Some(fmi3DeserializeFMUState);
        const _: fmi3GetDirectionalDerivativeTYPE = Some(fmi3GetDirectionalDerivative);
        const _: fmi3GetAdjointDerivativeTYPE = Some(fmi3GetAdjointDerivative);
        const _: fmi3EnterConfigurationModeTYPE = Some(fmi3EnterConfigurationMode);
        const _: fmi3ExitConfigurationModeTYPE = Some(fmi3ExitConfigurationMode);
        const _: fmi3GetIntervalDecimalTYPE = Some(fmi3GetIntervalDecimal);
        const _: fmi3GetIntervalFractionTYPE = Some(fmi3GetIntervalFraction);
        const _: fmi3GetShiftDecimalTYPE = Some(fmi3GetShiftDecimal);
        const _: fmi3GetShiftFractionTYPE = Some(fmi3GetShiftFraction);
        const _: fmi3SetIntervalDecimalTYPE = Some(fmi3SetIntervalDecimal);
        const _: fmi3SetIntervalFractionTYPE = Some(fmi3SetIntervalFraction);
        const _: fmi3SetShiftDecimalTYPE = Some(fmi3SetShiftDecimal);
        const _: fmi3SetShiftFractionTYPE = Some(fmi3SetShiftFraction);
        const _: fmi3EvaluateDiscreteStatesTYPE = Some(fmi3EvaluateDiscreteStates);
        const _: fmi3UpdateDiscreteStatesTYPE = Some(fmi3UpdateDiscreteStates);
        const _: fmi3EnterContinuousTimeModeTYPE = Some(fmi3EnterContinuousTimeMode);
        const _: fmi3CompletedIntegratorStepTYPE = Some(fmi3CompletedIntegratorStep);
        const _: fmi3SetTimeTYPE = Some(fmi3SetTime);
        const _: fmi3SetContinuousStatesTYPE = Some(fmi3SetContinuousStates);
        const _: fmi3GetContinuousStateDerivativesTYPE = Some(fmi3GetContinuousStateDerivatives);
        const _: fmi3GetEventIndicatorsTYPE = Some(fmi3GetEventIndicators);
        const _: fmi3GetContinuousStatesTYPE = Some(fmi3GetContinuousStates);
        const _: fmi3GetNominalsOfContinuousStatesTYPE = Some(fmi3GetNominalsOfContinuousStates);
        const _: fmi3GetNumberOfEventIndicatorsTYPE = Some(fmi3GetNumberOfEventIndicators);
        const _: fmi3GetNumberOfContinuousStatesTYPE = Some(fmi3GetNumberOfContinuousStates);
        const _: fmi3EnterStepModeTYPE = Some(fmi3EnterStepMode);
        const _: fmi3GetOutputDerivativesTYPE = Some(fmi3GetOutputDerivatives);
        const _: fmi3DoStepTYPE = Some(fmi3DoStep);
        const _: fmi3ActivateModelPartitionTYPE = Some(fmi3ActivateModelPartition);
    };
}

/// The functions of [`export_fmi3!`](crate::export_fmi3), each
/// `#[no_mangle]`, `extern "C"` and a one-line call into
/// [`crate::fmi3::ffi`] for the model: `fn name(parameters) -> status =>
/// function(arguments);` calls `function::<model>(arguments)`, and
/// `values name(type) => function;` is a get or set of one value type (the
/// instance, the value references, the values of `type` and their count,
/// passed on in that order), `clock name(parameters) => Call3;` a clock
/// function (the instance and the value references, then `parameters`,
/// which are not read; [`clock_call`](crate::fmi3::ffi::clock_call)).
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi3_functions {
    ($model:ty;) => {};
    ($model:ty; clock $name:ident($($arg:ident: $t:ty),* $(,)?) => $call:ident; $($rest:tt)*) => {
        $crate::__export_fmi3_functions! {
            $model;
            fn $name(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                $($arg: $t),*
            ) -> fmi3Status => clock_call(
                instance,
                $crate::fmi3::machine::Call3::$call,
                valueReferences,
                nValueReferences,
            );
            $($rest)*
        }
    };
    ($model:ty; values $name:ident($t:ty) => $f:ident; $($rest:tt)*) => {
        $crate::__export_fmi3_functions! {
            $model;
            fn $name(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: $t,
                nValues: usize,
            ) -> fmi3Status => $f(instance, valueReferences, nValueReferences, values, nValues);
            $($rest)*
        }
    };
    (
        $model:ty;
        fn $name:ident($($arg:ident: $t:ty),* $(,)?) $(-> $ret:ty)? => $f:ident($($a:expr),* $(,)?);
        $($rest:tt)*
    ) => {
        #[unsafe(no_mangle)]
        #[allow(
            non_snake_case,
            unused_unsafe,
            clippy::missing_safety_doc,
            clippy::too_many_arguments
        )]
        pub unsafe extern "C" fn $name($($arg: $t),*) $(-> $ret)? {
            // SAFETY: the importer upholds the function's contract (FMI 3.0).
            unsafe { $crate::fmi3::ffi::$f::<$model>($($a),*) }
        }

        $crate::__export_fmi3_functions! { $model; $($rest)* }
    };
}
