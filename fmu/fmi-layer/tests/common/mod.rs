//! What the layer's test files share: the imports, the test model's value
//! references, the importer type, and instances brought into any state of
//! the machine.

#![allow(dead_code, unused_imports)]

pub use std::ffi::{CStr, CString, c_char};
pub use std::ptr;

pub use fmi_layer::fmi2::ffi;
pub use fmi_layer::fmi2::machine::{Call, State};
pub use fmi_layer::guid::{guid, guid_of};
pub use fmi_layer::interface::Interface;
pub use fmi_layer::testing::importer::{Env, Inst, Msg, callbacks, lossy, run_bits};
pub use fmi_layer::testing::{CsOnlyLag, LAG_INFO, Lag, LagVar, lag_exact};
pub use fmi_sys::fmi2::*;

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;
pub const CS: fmi2Type = fmi2Type_fmi2CoSimulation;
pub const ME: fmi2Type = fmi2Type_fmi2ModelExchange;

pub const U: u32 = LagVar::U.vr();
pub const TC: u32 = LagVar::TimeConstant.vr();
pub const Y0: u32 = LagVar::Y0.vr();
pub const GAIN: u32 = LagVar::Gain.vr();
pub const YMAX: u32 = LagVar::YMax.vr();
pub const STRICT: u32 = LagVar::Strict.vr();
pub const LABEL: u32 = LagVar::Label.vr();
pub const MAX_STEPS: u32 = LagVar::MaxSteps.vr();
pub const Y: u32 = LagVar::Y.vr();
pub const DY: u32 = LagVar::Dy.vr();
pub const KY: u32 = LagVar::Ky.vr();
pub const STEPS: u32 = LagVar::Steps.vr();

pub type L = Inst<Lag>;

/// Drives an instance into `state` (StepCanceled and Fatal are not reachable
/// without a pending step or a panic).
pub fn in_state(state: State) -> L {
    let i = L::new("seq");
    match state {
        State::Instantiated => {}
        State::InitializationMode => {
            assert_eq!(i.setup(0.0, None), OK);
            assert_eq!(i.enter(), OK);
        }
        State::StepComplete => i.init(0.0),
        State::StepFailed => {
            assert_eq!(i.set_real(&[YMAX], &[0.1]), OK);
            assert_eq!(i.set_real(&[U], &[10.0]), OK);
            i.init(0.0);
            assert_eq!(i.step(0.0, 1.0), DISCARD);
        }
        State::Terminated => {
            i.init(0.0);
            assert_eq!(i.terminate(), OK);
        }
        State::Error => {
            assert_eq!(i.set_real(&[9999], &[1.0]), ERROR);
        }
        State::StepCanceled | State::Fatal => unreachable!(),
        State::EventMode | State::ContinuousTimeMode => {
            unreachable!("a Co-Simulation instance never enters {state:?}")
        }
    }
    i.clear();
    i
}

/// Drives a Model Exchange instance into `state` (one of its states but
/// Fatal).
pub fn in_me_state(state: State) -> L {
    let i = L::new_me("me-seq");
    match state {
        State::Instantiated => {}
        State::InitializationMode => {
            assert_eq!(i.setup(0.0, None), OK);
            assert_eq!(i.enter(), OK);
        }
        State::EventMode => i.init(0.0),
        State::ContinuousTimeMode => i.init_me(0.0),
        State::Terminated => {
            i.init_me(0.0);
            assert_eq!(i.terminate(), OK);
        }
        State::Error => {
            assert_eq!(i.set_real(&[9999], &[1.0]), ERROR);
        }
        other => unreachable!("a Model Exchange instance never enters {other:?}"),
    }
    i.clear();
    i
}

/// Every state an instance of `interface` can be driven into.
pub fn reachable_states(interface: Interface) -> Vec<State> {
    match interface {
        Interface::CoSimulation => vec![
            State::Instantiated,
            State::InitializationMode,
            State::StepComplete,
            State::StepFailed,
            State::Terminated,
            State::Error,
        ],
        Interface::ModelExchange => vec![
            State::Instantiated,
            State::InitializationMode,
            State::EventMode,
            State::ContinuousTimeMode,
            State::Terminated,
            State::Error,
        ],
    }
}

/// An instance of `interface` in `state`.
pub fn instance_in(interface: Interface, state: State) -> L {
    match interface {
        Interface::CoSimulation => in_state(state),
        Interface::ModelExchange => in_me_state(state),
    }
}

/// Makes `call` with harmless, valid arguments; returns its status.
pub fn make_call(i: &L, call: Call) -> fmi2Status {
    let c = i.c;
    let vr = [Y];
    let mut real = [0.0];
    let mut int = [0];
    let mut string: [fmi2String; 1] = [ptr::null()];
    let mut st: fmi2FMUstate = ptr::null_mut();
    let mut info = fmi2EventInfo {
        newDiscreteStatesNeeded: 0,
        terminateSimulation: 0,
        nominalsOfContinuousStatesChanged: 0,
        valuesOfContinuousStatesChanged: 0,
        nextEventTimeDefined: 0,
        nextEventTime: 0.0,
    };
    let (mut event, mut terminate) = (0, 0);
    // SAFETY: every pointer is valid for its call.
    unsafe {
        match call {
            Call::SetDebugLogging => ffi::set_debug_logging::<Lag>(c, 0, 0, ptr::null()),
            Call::FreeInstance => unreachable!("tested separately"),
            Call::SetupExperiment => ffi::setup_experiment::<Lag>(c, 0, 0.0, 0.0, 0, 0.0),
            Call::EnterInitializationMode => ffi::enter_initialization_mode::<Lag>(c),
            Call::ExitInitializationMode => ffi::exit_initialization_mode::<Lag>(c),
            Call::Terminate => ffi::terminate::<Lag>(c),
            Call::Reset => ffi::reset::<Lag>(c),
            Call::GetReal => ffi::get_real::<Lag>(c, vr.as_ptr(), 1, real.as_mut_ptr()),
            Call::GetInteger => ffi::get_integer::<Lag>(c, [STEPS].as_ptr(), 1, int.as_mut_ptr()),
            Call::GetBoolean => ffi::get_boolean::<Lag>(c, [STRICT].as_ptr(), 1, int.as_mut_ptr()),
            Call::GetString => ffi::get_string::<Lag>(c, [LABEL].as_ptr(), 1, string.as_mut_ptr()),
            Call::SetReal => ffi::set_real::<Lag>(c, [U].as_ptr(), 1, [0.5].as_ptr()),
            Call::SetInteger => ffi::set_integer::<Lag>(c, [MAX_STEPS].as_ptr(), 0, ptr::null()),
            Call::SetBoolean => ffi::set_boolean::<Lag>(c, ptr::null(), 0, ptr::null()),
            Call::SetString => ffi::set_string::<Lag>(c, ptr::null(), 0, ptr::null()),
            Call::GetFMUstate => {
                let s = ffi::get_fmu_state::<Lag>(c, &mut st);
                ffi::free_fmu_state::<Lag>(c, &mut st);
                s
            }
            Call::SetFMUstate => ffi::set_fmu_state::<Lag>(c, ptr::null_mut()),
            Call::FreeFMUstate => ffi::free_fmu_state::<Lag>(c, &mut st),
            Call::SerializedFMUstateSize => {
                let mut n = 0;
                ffi::serialized_fmu_state_size::<Lag>(c, ptr::null_mut(), &mut n)
            }
            Call::SerializeFMUstate => {
                ffi::serialize_fmu_state::<Lag>(c, ptr::null_mut(), ptr::null_mut(), 0)
            }
            Call::DeSerializeFMUstate => {
                ffi::deserialize_fmu_state::<Lag>(c, ptr::null(), 0, &mut st)
            }
            Call::GetDirectionalDerivative => ffi::get_directional_derivative::<Lag>(
                c,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null(),
                ptr::null_mut(),
            ),
            Call::SetRealInputDerivatives => {
                ffi::set_real_input_derivatives::<Lag>(c, ptr::null(), 0, ptr::null(), ptr::null())
            }
            Call::GetRealOutputDerivatives => ffi::get_real_output_derivatives::<Lag>(
                c,
                ptr::null(),
                0,
                ptr::null(),
                ptr::null_mut(),
            ),
            Call::DoStep => ffi::do_step::<Lag>(c, 0.0, 0.1, 0),
            Call::CancelStep => ffi::cancel_step::<Lag>(c),
            Call::GetStatus => {
                let mut s = 0;
                ffi::get_status::<Lag>(c, fmi2StatusKind_fmi2DoStepStatus, &mut s)
            }
            Call::GetRealStatus => ffi::get_real_status::<Lag>(
                c,
                fmi2StatusKind_fmi2LastSuccessfulTime,
                real.as_mut_ptr(),
            ),
            Call::GetIntegerStatus => {
                ffi::get_integer_status::<Lag>(c, fmi2StatusKind_fmi2DoStepStatus, int.as_mut_ptr())
            }
            Call::GetBooleanStatus => {
                ffi::get_boolean_status::<Lag>(c, fmi2StatusKind_fmi2Terminated, int.as_mut_ptr())
            }
            Call::GetStringStatus => ffi::get_string_status::<Lag>(
                c,
                fmi2StatusKind_fmi2PendingStatus,
                string.as_mut_ptr(),
            ),
            Call::EnterEventMode => ffi::enter_event_mode::<Lag>(c),
            Call::NewDiscreteStates => ffi::new_discrete_states::<Lag>(c, &mut info),
            Call::EnterContinuousTimeMode => ffi::enter_continuous_time_mode::<Lag>(c),
            Call::CompletedIntegratorStep => {
                ffi::completed_integrator_step::<Lag>(c, 1, &mut event, &mut terminate)
            }
            Call::SetTime => ffi::set_time::<Lag>(c, 0.0),
            Call::SetContinuousStates => ffi::set_continuous_states::<Lag>(c, [0.0].as_ptr(), 1),
            Call::GetDerivatives => ffi::get_derivatives::<Lag>(c, real.as_mut_ptr(), 1),
            Call::GetEventIndicators => ffi::get_event_indicators::<Lag>(c, real.as_mut_ptr(), 0),
            Call::GetContinuousStates => ffi::get_continuous_states::<Lag>(c, real.as_mut_ptr(), 1),
            Call::GetNominalsOfContinuousStates => {
                ffi::get_nominals_of_continuous_states::<Lag>(c, real.as_mut_ptr(), 1)
            }
        }
    }
}

pub const OUTS: [u32; 4] = [Y, DY, KY, U];
