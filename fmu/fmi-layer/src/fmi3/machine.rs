//! The FMI 3.0 call-sequence state machine, Co-Simulation and Model
//! Exchange, in one table ([`TABLE`]).
//!
//! The states are those of the FMI 3.0 standard (section 3.2, "State
//! Machine", and the state machines of Model Exchange, section 3.3, and
//! Co-Simulation, section 4.3) that an instance of this layer can be in:
//! Instantiated, Initialization Mode, Event Mode (Model Exchange),
//! Step Mode (Co-Simulation), Continuous-Time Mode (Model Exchange),
//! Terminated, and the error states. Configuration Mode, Reconfiguration
//! Mode, Clock Activation Mode and Intermediate Update Mode are never
//! entered: the FMU has no structural parameters and no clocks,
//! fmi3EnterConfigurationMode is refused with fmi3Error and a message, and
//! a Co-Simulation instance is refused `eventModeUsed` and
//! `earlyReturnAllowed` does not change its steps (it never returns early).
//!
//! An FMI 3.0 instance is an FMI 2.0
//! [`Instance`](crate::fmi2::instance::Instance) of the same model behind
//! the FMI 3.0 names: its FMI 2.0 state ([`crate::fmi2::machine::State`])
//! maps onto the FMI 3.0 one by
//! [`State3::of`] (StepComplete and StepFailed are Step Mode). This table
//! is checked first; a function that does the work of an FMI 2.0 one then
//! also passes that function's check, which for every function and state
//! allows at least what this table allows (a test checks it). One state
//! of FMI 2.0 narrows Step Mode: after fmi3DoStep returned fmi3Discard,
//! the FMI 2.0 StepFailed state allows only the gets, the FMU-state
//! functions, fmi3Terminate and fmi3Reset (the standard's "the simulation
//! cannot go on from here": restore a state or terminate), and a refused
//! call logs "Illegal call sequence" under its FMI 3.0 name.
//!
//! As in the FMI 2.0 table, fmi3FreeInstance and fmi3FreeFMUState are legal
//! in the Fatal state so that the importer can give memory back.

use crate::call_table::{Serves, call_table};
use crate::fmi2::machine::State;

/// An FMI 3.0 state an instance of this layer can be in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum State3 {
    /// After fmi3Instantiate* or fmi3Reset.
    Instantiated,
    /// Between fmi3EnterInitializationMode and fmi3ExitInitializationMode.
    InitializationMode,
    /// Model Exchange: after fmi3ExitInitializationMode or fmi3EnterEventMode.
    EventMode,
    /// Co-Simulation: after fmi3ExitInitializationMode or fmi3DoStep.
    StepMode,
    /// Model Exchange: after fmi3EnterContinuousTimeMode.
    ContinuousTimeMode,
    /// After fmi3Terminate.
    Terminated,
    /// After a call returned fmi3Error.
    Error,
    /// After a call returned fmi3Fatal (a panic was caught).
    Fatal,
}

impl State3 {
    /// Every state, in the column order of [`TABLE`].
    pub const ALL: [State3; 8] = [
        State3::Instantiated,
        State3::InitializationMode,
        State3::EventMode,
        State3::StepMode,
        State3::ContinuousTimeMode,
        State3::Terminated,
        State3::Error,
        State3::Fatal,
    ];

    /// The FMI 3.0 state of an instance in the FMI 2.0 state `s`.
    pub const fn of(s: State) -> State3 {
        match s {
            State::Instantiated => State3::Instantiated,
            State::InitializationMode => State3::InitializationMode,
            State::StepComplete | State::StepFailed | State::StepCanceled => State3::StepMode,
            State::EventMode => State3::EventMode,
            State::ContinuousTimeMode => State3::ContinuousTimeMode,
            State::Terminated => State3::Terminated,
            State::Error => State3::Error,
            State::Fatal => State3::Fatal,
        }
    }

    /// Position in [`State3::ALL`] and in the columns of [`TABLE`].
    pub const fn index(self) -> usize {
        self as usize
    }
}

/// Which instances a function serves: the FMI 2.0 table's [`Serves`]
/// (both interfaces: the common functions, FMI 3.0 section 2.3; one
/// interface only: Model Exchange section 3.2, Co-Simulation 4.2).
pub type Serves3 = Serves;

/// Every FMI 3.0 function that takes an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum Call3 {
    SetDebugLogging,
    FreeInstance,
    EnterInitializationMode,
    ExitInitializationMode,
    EnterEventMode,
    Terminate,
    Reset,
    GetFloat32,
    GetFloat64,
    GetInt8,
    GetUInt8,
    GetInt16,
    GetUInt16,
    GetInt32,
    GetUInt32,
    GetInt64,
    GetUInt64,
    GetBoolean,
    GetString,
    GetBinary,
    GetClock,
    SetFloat32,
    SetFloat64,
    SetInt8,
    SetUInt8,
    SetInt16,
    SetUInt16,
    SetInt32,
    SetUInt32,
    SetInt64,
    SetUInt64,
    SetBoolean,
    SetString,
    SetBinary,
    SetClock,
    GetNumberOfVariableDependencies,
    GetVariableDependencies,
    GetFMUState,
    SetFMUState,
    FreeFMUState,
    SerializedFMUStateSize,
    SerializeFMUState,
    DeserializeFMUState,
    GetDirectionalDerivative,
    GetAdjointDerivative,
    EnterConfigurationMode,
    ExitConfigurationMode,
    GetIntervalDecimal,
    GetIntervalFraction,
    GetShiftDecimal,
    GetShiftFraction,
    SetIntervalDecimal,
    SetIntervalFraction,
    SetShiftDecimal,
    SetShiftFraction,
    EvaluateDiscreteStates,
    UpdateDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetContinuousStateDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    GetNumberOfEventIndicators,
    GetNumberOfContinuousStates,
    EnterStepMode,
    GetOutputDerivatives,
    DoStep,
    ActivateModelPartition,
}

call_table!(Call3, State3);

/// A get of a variable: from Initialization Mode on.
const GET: [bool; 8] = [N, Y, Y, Y, Y, Y, Y, N];
/// A set of a Float64 (continuous inputs in Continuous-Time Mode too).
const SET_FLOAT: [bool; 8] = [Y, Y, Y, Y, Y, N, N, N];
/// A set of a discrete type: not in Continuous-Time Mode.
const SET_DISCRETE: [bool; 8] = [Y, Y, Y, Y, N, N, N, N];
/// Everything but Fatal.
const LIVE: [bool; 8] = [Y, Y, Y, Y, Y, Y, Y, N];
/// Every state.
const ANY: [bool; 8] = [Y; 8];
/// No state of this layer (the function's states are never entered).
const NEVER: [bool; 8] = [N; 8];

/// The call table: for every function, its C name, the interface it serves
/// and whether it is legal in each state.
///
/// Columns: Instantiated, InitializationMode, EventMode, StepMode,
/// ContinuousTimeMode, Terminated, Error, Fatal (the order of
/// [`State3::ALL`]).
#[rustfmt::skip]
pub const TABLE: [(Call3, &str, Serves3, [bool; 8]); 71] = [
    //                                                                                  Inst Init Event Step Cont Term Err Fatal
    (Call3::SetDebugLogging,                 "fmi3SetDebugLogging",                 BOTH, LIVE),
    (Call3::FreeInstance,                    "fmi3FreeInstance",                    BOTH, ANY),
    (Call3::EnterInitializationMode,         "fmi3EnterInitializationMode",         BOTH, [Y,   N,   N,    N,   N,   N,   N,  N]),
    (Call3::ExitInitializationMode,          "fmi3ExitInitializationMode",          BOTH, [N,   Y,   N,    N,   N,   N,   N,  N]),
    // Model Exchange from Continuous-Time Mode; a Co-Simulation instance
    // never uses Event Mode (eventModeUsed is refused).
    (Call3::EnterEventMode,                  "fmi3EnterEventMode",                  ME,   [N,   N,   N,    N,   Y,   N,   N,  N]),
    (Call3::Terminate,                       "fmi3Terminate",                       BOTH, [N,   N,   Y,    Y,   Y,   N,   N,  N]),
    (Call3::Reset,                           "fmi3Reset",                           BOTH, LIVE),
    (Call3::GetFloat32,                      "fmi3GetFloat32",                      BOTH, GET),
    (Call3::GetFloat64,                      "fmi3GetFloat64",                      BOTH, GET),
    (Call3::GetInt8,                         "fmi3GetInt8",                         BOTH, GET),
    (Call3::GetUInt8,                        "fmi3GetUInt8",                        BOTH, GET),
    (Call3::GetInt16,                        "fmi3GetInt16",                        BOTH, GET),
    (Call3::GetUInt16,                       "fmi3GetUInt16",                       BOTH, GET),
    (Call3::GetInt32,                        "fmi3GetInt32",                        BOTH, GET),
    (Call3::GetUInt32,                       "fmi3GetUInt32",                       BOTH, GET),
    (Call3::GetInt64,                        "fmi3GetInt64",                        BOTH, GET),
    (Call3::GetUInt64,                       "fmi3GetUInt64",                       BOTH, GET),
    (Call3::GetBoolean,                      "fmi3GetBoolean",                      BOTH, GET),
    (Call3::GetString,                       "fmi3GetString",                       BOTH, GET),
    (Call3::GetBinary,                       "fmi3GetBinary",                       BOTH, GET),
    (Call3::GetClock,                        "fmi3GetClock",                        BOTH, GET),
    (Call3::SetFloat32,                      "fmi3SetFloat32",                      BOTH, SET_FLOAT),
    (Call3::SetFloat64,                      "fmi3SetFloat64",                      BOTH, SET_FLOAT),
    (Call3::SetInt8,                         "fmi3SetInt8",                         BOTH, SET_DISCRETE),
    (Call3::SetUInt8,                        "fmi3SetUInt8",                        BOTH, SET_DISCRETE),
    (Call3::SetInt16,                        "fmi3SetInt16",                        BOTH, SET_DISCRETE),
    (Call3::SetUInt16,                       "fmi3SetUInt16",                       BOTH, SET_DISCRETE),
    (Call3::SetInt32,                        "fmi3SetInt32",                        BOTH, SET_DISCRETE),
    (Call3::SetUInt32,                       "fmi3SetUInt32",                       BOTH, SET_DISCRETE),
    (Call3::SetInt64,                        "fmi3SetInt64",                        BOTH, SET_DISCRETE),
    (Call3::SetUInt64,                       "fmi3SetUInt64",                       BOTH, SET_DISCRETE),
    (Call3::SetBoolean,                      "fmi3SetBoolean",                      BOTH, SET_DISCRETE),
    (Call3::SetString,                       "fmi3SetString",                       BOTH, SET_DISCRETE),
    (Call3::SetBinary,                       "fmi3SetBinary",                       BOTH, SET_DISCRETE),
    (Call3::SetClock,                        "fmi3SetClock",                        BOTH, SET_DISCRETE),
    (Call3::GetNumberOfVariableDependencies, "fmi3GetNumberOfVariableDependencies", BOTH, GET),
    (Call3::GetVariableDependencies,         "fmi3GetVariableDependencies",         BOTH, GET),
    (Call3::GetFMUState,                     "fmi3GetFMUState",                     BOTH, LIVE),
    (Call3::SetFMUState,                     "fmi3SetFMUState",                     BOTH, LIVE),
    (Call3::FreeFMUState,                    "fmi3FreeFMUState",                    BOTH, ANY),
    (Call3::SerializedFMUStateSize,          "fmi3SerializedFMUStateSize",          BOTH, LIVE),
    (Call3::SerializeFMUState,               "fmi3SerializeFMUState",               BOTH, LIVE),
    (Call3::DeserializeFMUState,             "fmi3DeserializeFMUState",             BOTH, LIVE),
    (Call3::GetDirectionalDerivative,        "fmi3GetDirectionalDerivative",        BOTH, GET),
    (Call3::GetAdjointDerivative,            "fmi3GetAdjointDerivative",            BOTH, GET),
    // Legal (and refused: no structural parameters) where the standard
    // allows it; Configuration Mode is never entered, so its exit never legal.
    (Call3::EnterConfigurationMode,          "fmi3EnterConfigurationMode",          BOTH, [Y,   N,   Y,    Y,   N,   N,   N,  N]),
    (Call3::ExitConfigurationMode,           "fmi3ExitConfigurationMode",           BOTH, NEVER),
    (Call3::GetIntervalDecimal,              "fmi3GetIntervalDecimal",              BOTH, GET),
    (Call3::GetIntervalFraction,             "fmi3GetIntervalFraction",             BOTH, GET),
    (Call3::GetShiftDecimal,                 "fmi3GetShiftDecimal",                 BOTH, GET),
    (Call3::GetShiftFraction,                "fmi3GetShiftFraction",                BOTH, GET),
    (Call3::SetIntervalDecimal,              "fmi3SetIntervalDecimal",              BOTH, SET_DISCRETE),
    (Call3::SetIntervalFraction,             "fmi3SetIntervalFraction",             BOTH, SET_DISCRETE),
    (Call3::SetShiftDecimal,                 "fmi3SetShiftDecimal",                 BOTH, SET_DISCRETE),
    (Call3::SetShiftFraction,                "fmi3SetShiftFraction",                BOTH, SET_DISCRETE),
    (Call3::EvaluateDiscreteStates,          "fmi3EvaluateDiscreteStates",          BOTH, [N,   Y,   Y,    Y,   Y,   N,   N,  N]),
    (Call3::UpdateDiscreteStates,            "fmi3UpdateDiscreteStates",            ME,   [N,   N,   Y,    N,   N,   N,   N,  N]),
    (Call3::EnterContinuousTimeMode,         "fmi3EnterContinuousTimeMode",         ME,   [N,   N,   Y,    N,   N,   N,   N,  N]),
    (Call3::CompletedIntegratorStep,         "fmi3CompletedIntegratorStep",         ME,   [N,   N,   N,    N,   Y,   N,   N,  N]),
    (Call3::SetTime,                         "fmi3SetTime",                         ME,   [N,   N,   Y,    N,   Y,   N,   N,  N]),
    (Call3::SetContinuousStates,             "fmi3SetContinuousStates",             ME,   [N,   N,   N,    N,   Y,   N,   N,  N]),
    (Call3::GetContinuousStateDerivatives,   "fmi3GetContinuousStateDerivatives",   ME,   [N,   N,   Y,    N,   Y,   Y,   Y,  N]),
    (Call3::GetEventIndicators,              "fmi3GetEventIndicators",              ME,   [N,   Y,   Y,    N,   Y,   Y,   Y,  N]),
    (Call3::GetContinuousStates,             "fmi3GetContinuousStates",             ME,   [N,   Y,   Y,    N,   Y,   Y,   Y,  N]),
    (Call3::GetNominalsOfContinuousStates,   "fmi3GetNominalsOfContinuousStates",   ME,   [Y,   N,   Y,    N,   Y,   Y,   Y,  N]),
    (Call3::GetNumberOfEventIndicators,      "fmi3GetNumberOfEventIndicators",      ME,   LIVE),
    (Call3::GetNumberOfContinuousStates,     "fmi3GetNumberOfContinuousStates",     ME,   LIVE),
    // Legal only in a Co-Simulation instance's Event Mode, never entered.
    (Call3::EnterStepMode,                   "fmi3EnterStepMode",                   CS,   NEVER),
    (Call3::GetOutputDerivatives,            "fmi3GetOutputDerivatives",            CS,   [N,   N,   N,    Y,   N,   Y,   Y,  N]),
    (Call3::DoStep,                          "fmi3DoStep",                          CS,   [N,   N,   N,    Y,   N,   N,   N,  N]),
    // Scheduled Execution only, which this layer does not offer.
    (Call3::ActivateModelPartition,          "fmi3ActivateModelPartition",          BOTH, NEVER),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi2::machine::Call;
    use crate::interface::Interface;

    #[test]
    fn every_call_has_its_row_and_c_name() {
        for (i, c) in Call3::all().enumerate() {
            assert_eq!(c as usize, i);
            assert_eq!(c.name(), format!("fmi3{c:?}"), "C name of {c:?}");
        }
    }

    #[test]
    fn fatal_allows_only_releasing_memory() {
        let legal: Vec<Call3> = Call3::all()
            .filter(|c| c.allowed_in(State3::Fatal))
            .collect();
        assert_eq!(legal, [Call3::FreeInstance, Call3::FreeFMUState]);
    }

    /// The FMI 2.0 function that does the work of an FMI 3.0 one.
    fn worker(c: Call3) -> Option<Call> {
        Some(match c {
            Call3::SetDebugLogging => Call::SetDebugLogging,
            Call3::FreeInstance => Call::FreeInstance,
            Call3::EnterInitializationMode => Call::EnterInitializationMode,
            Call3::ExitInitializationMode => Call::ExitInitializationMode,
            Call3::EnterEventMode => Call::EnterEventMode,
            Call3::Terminate => Call::Terminate,
            Call3::Reset => Call::Reset,
            Call3::GetFloat64 => Call::GetReal,
            Call3::GetInt32 => Call::GetInteger,
            Call3::GetBoolean => Call::GetBoolean,
            Call3::GetString => Call::GetString,
            Call3::SetFloat64 => Call::SetReal,
            Call3::SetInt32 => Call::SetInteger,
            Call3::SetBoolean => Call::SetBoolean,
            Call3::SetString => Call::SetString,
            Call3::GetFMUState => Call::GetFMUstate,
            Call3::SetFMUState => Call::SetFMUstate,
            Call3::FreeFMUState => Call::FreeFMUstate,
            Call3::SerializedFMUStateSize => Call::SerializedFMUstateSize,
            Call3::SerializeFMUState => Call::SerializeFMUstate,
            Call3::DeserializeFMUState => Call::DeSerializeFMUstate,
            Call3::UpdateDiscreteStates => Call::NewDiscreteStates,
            Call3::EnterContinuousTimeMode => Call::EnterContinuousTimeMode,
            Call3::CompletedIntegratorStep => Call::CompletedIntegratorStep,
            Call3::SetTime => Call::SetTime,
            Call3::SetContinuousStates => Call::SetContinuousStates,
            Call3::GetContinuousStateDerivatives => Call::GetDerivatives,
            Call3::GetEventIndicators => Call::GetEventIndicators,
            Call3::GetContinuousStates => Call::GetContinuousStates,
            Call3::GetNominalsOfContinuousStates => Call::GetNominalsOfContinuousStates,
            Call3::GetOutputDerivatives => Call::GetRealOutputDerivatives,
            Call3::DoStep => Call::DoStep,
            _ => return None,
        })
    }

    #[test]
    fn a_legal_call_is_legal_for_the_fmi2_function_that_does_its_work() {
        // Every FMI 2.0 state of an interface, seen as its FMI 3.0 state.
        for interface in [Interface::CoSimulation, Interface::ModelExchange] {
            for s in State::ALL.into_iter().filter(|s| s.belongs_to(interface)) {
                // After a discarded step (StepFailed, Step Mode here) the
                // FMI 2.0 table narrows Step Mode to what a failed step
                // allows (gets, FMU states, terminate, reset).
                if matches!(s, State::StepFailed | State::StepCanceled) {
                    continue;
                }
                for c in Call3::all() {
                    let Some(w) = worker(c) else { continue };
                    if c.legal(interface, State3::of(s)) {
                        assert!(w.legal(interface, s), "{c:?} for {interface:?} in {s:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn each_interface_has_its_own_functions() {
        for s in State3::ALL {
            for c in [
                Call3::DoStep,
                Call3::GetOutputDerivatives,
                Call3::EnterStepMode,
            ] {
                assert!(!c.legal(Interface::ModelExchange, s), "{c:?} in {s:?}");
            }
            for c in [
                Call3::SetTime,
                Call3::UpdateDiscreteStates,
                Call3::EnterContinuousTimeMode,
                Call3::GetContinuousStateDerivatives,
                Call3::GetNumberOfContinuousStates,
            ] {
                assert!(!c.legal(Interface::CoSimulation, s), "{c:?} in {s:?}");
            }
        }
        assert!(Call3::DoStep.legal(Interface::CoSimulation, State3::StepMode));
        assert!(!Call3::DoStep.legal(Interface::ModelExchange, State3::EventMode));
        assert!(!Call3::SetTime.legal(Interface::CoSimulation, State3::StepMode));
    }
}
