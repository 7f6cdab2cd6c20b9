//! The C ABI: the 34 common and Co-Simulation functions of FMI 2.0, and
//! for a model that offers Model Exchange the 10 Model Exchange ones too,
//! each a one-line call into [`crate::fmi2::ffi`] with the model type,
//! generated for a model by [`export_fmi2!`](crate::export_fmi2).
//!
//! A model crate (a `cdylib`) exports itself with one line, in a module of
//! its own:
//!
//! ```ignore
//! pub mod exports {
//!     // Co-Simulation only (34 functions):
//!     fmi_layer::export_fmi2!(crate::MySlave);
//!     // or, for a model that implements ModelExchange (44 functions):
//!     // fmi_layer::export_fmi2!(crate::MySlave, model_exchange);
//! }
//! ```
//!
//! Each form checks, when the model crate compiles, that it fits the model:
//! the first refuses a model that sets
//! [`Slave::MODEL_EXCHANGE`](crate::slave::Slave::MODEL_EXCHANGE), the
//! second one that does not, so the library always exports what the XML
//! of [`model_description_xml_of`](crate::fmi2::model_description::model_description_xml_of)
//! declares.
//!
//! Each function is checked against the standard's own typedef
//! (`fmi2FunctionTypes.h`, via fmi-sys) when the model crate compiles.
//! The functions keep the standard's parameter names, so that the header
//! cbindgen makes of them reads like fmi2Functions.h; the header test of
//! fish-fmu (tests/ffi_header.rs) reads the body of this macro between the
//! `BEGIN`/`END` markers (the common and Co-Simulation functions, then the
//! Model Exchange ones).
//!
//! # Safety
//! Every function has the contract the FMI 2.0 standard gives it; the
//! layer checks what a C API can check (NULL pointers, the instance and
//! FMU-state tags, the call sequence, the values) and never lets a panic
//! unwind into the importer.

/// Defines the `fmi2*` functions of FMI 2.0, `#[no_mangle]` and
/// `extern "C"`, for the model `$model` (a type implementing
/// [`Slave`](crate::slave::Slave)), in the module where it is invoked:
/// `export_fmi2!(Model)` the 34 common and Co-Simulation functions,
/// `export_fmi2!(Model, model_exchange)` those and the 10 Model Exchange
/// functions, for a model that implements
/// [`ModelExchange`](crate::model_exchange::ModelExchange).
///
/// Invoke it once per cdylib: two invocations in one library define the
/// same symbols twice.
#[macro_export]
macro_rules! export_fmi2 {
    (@model_exchange $model:ty) => {
        // BEGIN MODEL EXCHANGE EXPORTS (tests/ffi_header.rs of fish-fmu reads from here)
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
            // SAFETY: the importer upholds fmi2EnterEventMode's contract.
            unsafe { $crate::fmi2::ffi::enter_event_mode::<$model>(c) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2NewDiscreteStates(
            c: fmi2Component,
            fmi2eventInfo: *mut fmi2EventInfo,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2NewDiscreteStates's contract.
            unsafe { $crate::fmi2::ffi::new_discrete_states::<$model>(c, fmi2eventInfo) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
            // SAFETY: the importer upholds fmi2EnterContinuousTimeMode's contract.
            unsafe { $crate::fmi2::ffi::enter_continuous_time_mode::<$model>(c) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
            c: fmi2Component,
            noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
            enterEventMode: *mut fmi2Boolean,
            terminateSimulation: *mut fmi2Boolean,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2CompletedIntegratorStep's contract.
            unsafe {
                $crate::fmi2::ffi::completed_integrator_step::<$model>(
                    c,
                    noSetFMUStatePriorToCurrentPoint,
                    enterEventMode,
                    terminateSimulation,
                )
            }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
            // SAFETY: the importer upholds fmi2SetTime's contract.
            unsafe { $crate::fmi2::ffi::set_time::<$model>(c, time) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetContinuousStates(
            c: fmi2Component,
            x: *const fmi2Real,
            nx: usize,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2SetContinuousStates's contract.
            unsafe { $crate::fmi2::ffi::set_continuous_states::<$model>(c, x, nx) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetDerivatives(
            c: fmi2Component,
            derivatives: *mut fmi2Real,
            nx: usize,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2GetDerivatives's contract.
            unsafe { $crate::fmi2::ffi::get_derivatives::<$model>(c, derivatives, nx) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetEventIndicators(
            c: fmi2Component,
            eventIndicators: *mut fmi2Real,
            ni: usize,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2GetEventIndicators's contract.
            unsafe { $crate::fmi2::ffi::get_event_indicators::<$model>(c, eventIndicators, ni) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetContinuousStates(
            c: fmi2Component,
            x: *mut fmi2Real,
            nx: usize,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2GetContinuousStates's contract.
            unsafe { $crate::fmi2::ffi::get_continuous_states::<$model>(c, x, nx) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
            c: fmi2Component,
            x_nominal: *mut fmi2Real,
            nx: usize,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2GetNominalsOfContinuousStates's contract.
            unsafe { $crate::fmi2::ffi::get_nominals_of_continuous_states::<$model>(c, x_nominal, nx) }
        }
        // END MODEL EXCHANGE EXPORTS

        // Every export has the type of the standard's typedef for it.
        const _: fmi2EnterEventModeTYPE = Some(fmi2EnterEventMode);
        const _: fmi2NewDiscreteStatesTYPE = Some(fmi2NewDiscreteStates);
        const _: fmi2EnterContinuousTimeModeTYPE = Some(fmi2EnterContinuousTimeMode);
        const _: fmi2CompletedIntegratorStepTYPE = Some(fmi2CompletedIntegratorStep);
        const _: fmi2SetTimeTYPE = Some(fmi2SetTime);
        const _: fmi2SetContinuousStatesTYPE = Some(fmi2SetContinuousStates);
        const _: fmi2GetDerivativesTYPE = Some(fmi2GetDerivatives);
        const _: fmi2GetEventIndicatorsTYPE = Some(fmi2GetEventIndicators);
        const _: fmi2GetContinuousStatesTYPE = Some(fmi2GetContinuousStates);
        const _: fmi2GetNominalsOfContinuousStatesTYPE = Some(fmi2GetNominalsOfContinuousStates);
    };
    (@co_simulation $model:ty) => {
        use $crate::fmi_sys::fmi2::*;

        // BEGIN EXPORTS (tests/ffi_header.rs of fish-fmu reads from here)
        /// Returns "default".
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            $crate::fmi2::ffi::get_types_platform()
        }

        /// Returns "2.0".
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            $crate::fmi2::ffi::get_version()
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: fmi2Component,
            loggingOn: fmi2Boolean,
            nCategories: usize,
            categories: *const fmi2String,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2SetDebugLogging's contract.
            unsafe {
                $crate::fmi2::ffi::set_debug_logging::<$model>(c, loggingOn, nCategories, categories)
            }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2Instantiate(
            instanceName: fmi2String,
            fmuType: fmi2Type,
            fmuGUID: fmi2String,
            fmuResourceLocation: fmi2String,
            functions: *const fmi2CallbackFunctions,
            visible: fmi2Boolean,
            loggingOn: fmi2Boolean,
        ) -> fmi2Component {
            // SAFETY: the importer upholds fmi2Instantiate's contract.
            unsafe {
                $crate::fmi2::ffi::instantiate::<$model>(
                    instanceName,
                    fmuType,
                    fmuGUID,
                    fmuResourceLocation,
                    functions,
                    visible,
                    loggingOn,
                )
            }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
            // SAFETY: the importer upholds fmi2FreeInstance's contract.
            unsafe { $crate::fmi2::ffi::free_instance::<$model>(c) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: fmi2Component,
            toleranceDefined: fmi2Boolean,
            tolerance: fmi2Real,
            startTime: fmi2Real,
            stopTimeDefined: fmi2Boolean,
            stopTime: fmi2Real,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2SetupExperiment's contract.
            unsafe {
                $crate::fmi2::ffi::setup_experiment::<$model>(
                    c,
                    toleranceDefined,
                    tolerance,
                    startTime,
                    stopTimeDefined,
                    stopTime,
                )
            }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
            // SAFETY: the importer upholds fmi2EnterInitializationMode's contract.
            unsafe { $crate::fmi2::ffi::enter_initialization_mode::<$model>(c) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
            // SAFETY: the importer upholds fmi2ExitInitializationMode's contract.
            unsafe { $crate::fmi2::ffi::exit_initialization_mode::<$model>(c) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
            // SAFETY: the importer upholds fmi2Terminate's contract.
            unsafe { $crate::fmi2::ffi::terminate::<$model>(c) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
            // SAFETY: the importer upholds fmi2Reset's contract.
            unsafe { $crate::fmi2::ffi::reset::<$model>(c) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetReal(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut fmi2Real,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2GetReal's contract.
            unsafe { $crate::fmi2::ffi::get_real::<$model>(c, vr, nvr, value) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut fmi2Integer,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2GetInteger's contract.
            unsafe { $crate::fmi2::ffi::get_integer::<$model>(c, vr, nvr, value) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut fmi2Boolean,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2GetBoolean's contract.
            unsafe { $crate::fmi2::ffi::get_boolean::<$model>(c, vr, nvr, value) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetString(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut fmi2String,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2GetString's contract.
            unsafe { $crate::fmi2::ffi::get_string::<$model>(c, vr, nvr, value) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetReal(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const fmi2Real,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2SetReal's contract.
            unsafe { $crate::fmi2::ffi::set_real::<$model>(c, vr, nvr, value) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const fmi2Integer,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2SetInteger's contract.
            unsafe { $crate::fmi2::ffi::set_integer::<$model>(c, vr, nvr, value) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const fmi2Boolean,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2SetBoolean's contract.
            unsafe { $crate::fmi2::ffi::set_boolean::<$model>(c, vr, nvr, value) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetString(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const fmi2String,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2SetString's contract.
            unsafe { $crate::fmi2::ffi::set_string::<$model>(c, vr, nvr, value) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: fmi2Component,
            FMUstate: *mut fmi2FMUstate,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2GetFMUstate's contract.
            unsafe { $crate::fmi2::ffi::get_fmu_state::<$model>(c, FMUstate) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: fmi2Component,
            FMUstate: fmi2FMUstate,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2SetFMUstate's contract.
            unsafe { $crate::fmi2::ffi::set_fmu_state::<$model>(c, FMUstate) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: fmi2Component,
            FMUstate: *mut fmi2FMUstate,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2FreeFMUstate's contract.
            unsafe { $crate::fmi2::ffi::free_fmu_state::<$model>(c, FMUstate) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: fmi2Component,
            FMUstate: fmi2FMUstate,
            size: *mut usize,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2SerializedFMUstateSize's contract.
            unsafe { $crate::fmi2::ffi::serialized_fmu_state_size::<$model>(c, FMUstate, size) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: fmi2Component,
            FMUstate: fmi2FMUstate,
            serializedState: *mut fmi2Byte,
            size: usize,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2SerializeFMUstate's contract.
            unsafe {
                $crate::fmi2::ffi::serialize_fmu_state::<$model>(c, FMUstate, serializedState, size)
            }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: fmi2Component,
            serializedState: *const fmi2Byte,
            size: usize,
            FMUstate: *mut fmi2FMUstate,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2DeSerializeFMUstate's contract.
            unsafe {
                $crate::fmi2::ffi::deserialize_fmu_state::<$model>(c, serializedState, size, FMUstate)
            }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: fmi2Component,
            vUnknown_ref: *const fmi2ValueReference,
            nUnknown: usize,
            vKnown_ref: *const fmi2ValueReference,
            nKnown: usize,
            dvKnown: *const fmi2Real,
            dvUnknown: *mut fmi2Real,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2GetDirectionalDerivative's contract.
            unsafe {
                $crate::fmi2::ffi::get_directional_derivative::<$model>(
                    c,
                    vUnknown_ref,
                    nUnknown,
                    vKnown_ref,
                    nKnown,
                    dvKnown,
                    dvUnknown,
                )
            }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            order: *const fmi2Integer,
            value: *const fmi2Real,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2SetRealInputDerivatives's contract.
            unsafe { $crate::fmi2::ffi::set_real_input_derivatives::<$model>(c, vr, nvr, order, value) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            order: *const fmi2Integer,
            value: *mut fmi2Real,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2GetRealOutputDerivatives's contract.
            unsafe { $crate::fmi2::ffi::get_real_output_derivatives::<$model>(c, vr, nvr, order, value) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2DoStep(
            c: fmi2Component,
            currentCommunicationPoint: fmi2Real,
            communicationStepSize: fmi2Real,
            noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2DoStep's contract.
            unsafe {
                $crate::fmi2::ffi::do_step::<$model>(
                    c,
                    currentCommunicationPoint,
                    communicationStepSize,
                    noSetFMUStatePriorToCurrentPoint,
                )
            }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
            // SAFETY: the importer upholds fmi2CancelStep's contract.
            unsafe { $crate::fmi2::ffi::cancel_step::<$model>(c) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetStatus(
            c: fmi2Component,
            s: fmi2StatusKind,
            value: *mut fmi2Status,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2GetStatus's contract.
            unsafe { $crate::fmi2::ffi::get_status::<$model>(c, s, value) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: fmi2Component,
            s: fmi2StatusKind,
            value: *mut fmi2Real,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2GetRealStatus's contract.
            unsafe { $crate::fmi2::ffi::get_real_status::<$model>(c, s, value) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: fmi2Component,
            s: fmi2StatusKind,
            value: *mut fmi2Integer,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2GetIntegerStatus's contract.
            unsafe { $crate::fmi2::ffi::get_integer_status::<$model>(c, s, value) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: fmi2Component,
            s: fmi2StatusKind,
            value: *mut fmi2Boolean,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2GetBooleanStatus's contract.
            unsafe { $crate::fmi2::ffi::get_boolean_status::<$model>(c, s, value) }
        }

        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: fmi2Component,
            s: fmi2StatusKind,
            value: *mut fmi2String,
        ) -> fmi2Status {
            // SAFETY: the importer upholds fmi2GetStringStatus's contract.
            unsafe { $crate::fmi2::ffi::get_string_status::<$model>(c, s, value) }
        }

        // Every export has the type of the standard's typedef for it.
        const _: fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
        const _: fmi2GetVersionTYPE = Some(fmi2GetVersion);
        const _: fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
        const _: fmi2InstantiateTYPE = Some(fmi2Instantiate);
        const _: fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
        const _: fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
        const _: fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
        const _: fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
        const _: fmi2TerminateTYPE = Some(fmi2Terminate);
        const _: fmi2ResetTYPE = Some(fmi2Reset);
        const _: fmi2GetRealTYPE = Some(fmi2GetReal);
        const _: fmi2GetIntegerTYPE = Some(fmi2GetInteger);
        const _: fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
        const _: fmi2GetStringTYPE = Some(fmi2GetString);
        const _: fmi2SetRealTYPE = Some(fmi2SetReal);
        const _: fmi2SetIntegerTYPE = Some(fmi2SetInteger);
        const _: fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
        const _: fmi2SetStringTYPE = Some(fmi2SetString);
        const _: fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
        const _: fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
        const _: fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
        const _: fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
        const _: fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
        const _: fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
        const _: fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
        const _: fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
        const _: fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
        const _: fmi2DoStepTYPE = Some(fmi2DoStep);
        const _: fmi2CancelStepTYPE = Some(fmi2CancelStep);
        const _: fmi2GetStatusTYPE = Some(fmi2GetStatus);
        const _: fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
        const _: fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
        const _: fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
        const _: fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
        // END EXPORTS
    };
    ($model:ty, model_exchange) => {
        const _: () = assert!(
            <$model as $crate::slave::Slave>::MODEL_EXCHANGE.is_some(),
            "export_fmi2!(Model, model_exchange) needs a model that implements ModelExchange \
             and sets Slave::MODEL_EXCHANGE to Some(ModelExchangeHooks::of())"
        );
        $crate::export_fmi2!(@co_simulation $model);
        $crate::export_fmi2!(@model_exchange $model);
    };
    ($model:ty) => {
        const _: () = assert!(
            <$model as $crate::slave::Slave>::MODEL_EXCHANGE.is_none(),
            "the model offers Model Exchange (Slave::MODEL_EXCHANGE is Some): \
             export it with export_fmi2!(Model, model_exchange)"
        );
        $crate::export_fmi2!(@co_simulation $model);
    };
}
