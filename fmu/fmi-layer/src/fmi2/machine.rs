//! The FMI 2.0 call-sequence state machine, Co-Simulation and Model
//! Exchange, in one table.
//!
//! The states and the legal calls in each follow the state diagrams and the
//! call tables of the FMI 2.0.4 standard, section 4.2.4 ("State Machine of
//! Calling Sequence from Master to Slave") and section 3.2.3 ("State
//! Machine of Calling Sequence", Model Exchange). An instance is of one
//! interface for its life (the fmuType of fmi2Instantiate): a
//! Co-Simulation instance lives in the states Instantiated,
//! InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated,
//! Error and Fatal; a Model Exchange instance in Instantiated,
//! InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error and
//! Fatal. Every row of [`TABLE`] also names the interface of its function
//! ([`Interface`]): a Co-Simulation function on a Model Exchange instance
//! (or the reverse) is an illegal call in every state.
//!
//! Two states of the standard are left out because this layer never enters
//! them: *start/end* (there is no instance before fmi2Instantiate or after
//! fmi2FreeInstance) and *slaveBusy/stepInProgress* (fmi2DoStep never
//! returns fmi2Pending, so no step is ever in progress when the importer
//! gets control back).
//!
//! Where this table differs from the standard's, it is on the side of
//! letting the importer release what it owns: `fmi2FreeInstance` and
//! `fmi2FreeFMUstate` are legal in [`State::Fatal`] so that memory can be
//! given back after a fatal error (the standard's *fatal* column is empty).
//!
//! The transitions themselves are made by [`Instance`](super::instance::Instance)
//! when a call succeeds (for example fmi2ExitInitializationMode moves
//! InitializationMode to StepComplete, or to EventMode in Model Exchange);
//! any call that returns fmi2Error moves the instance to [`State::Error`],
//! any that returns fmi2Fatal (a caught panic) to [`State::Fatal`], and
//! fmi2DoStep returning fmi2Discard moves it to [`State::StepFailed`]. A
//! Model Exchange call that returns fmi2Discard (a state outside the
//! model's domain) leaves the state as it is.

use crate::call_table::{Serves, call_table};
use crate::interface::Interface;

/// The state of an instance (FMI 2.0, sections 3.2.3 and 4.2.4).
///
/// The two Model Exchange states come last so that the index of every
/// Co-Simulation state, which serialized FMU states store, is the one it
/// had before Model Exchange was added.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum State {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode,
    /// Co-Simulation: after a successful fmi2ExitInitializationMode or fmi2DoStep.
    StepComplete,
    /// Co-Simulation: after fmi2DoStep returned fmi2Discard.
    StepFailed,
    /// Co-Simulation: after a pending step was cancelled (never entered: no
    /// step is ever pending).
    StepCanceled,
    /// After fmi2Terminate.
    Terminated,
    /// After any call returned fmi2Error.
    Error,
    /// After a call returned fmi2Fatal (a panic was caught).
    Fatal,
    /// Model Exchange: after fmi2ExitInitializationMode or fmi2EnterEventMode.
    EventMode,
    /// Model Exchange: after fmi2EnterContinuousTimeMode.
    ContinuousTimeMode,
}

impl State {
    /// Every state, in the column order of [`TABLE`].
    pub const ALL: [State; 10] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
        State::EventMode,
        State::ContinuousTimeMode,
    ];

    /// Position in [`State::ALL`] and in the columns of [`TABLE`].
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The state at `index` of [`State::ALL`].
    pub fn from_index(index: usize) -> Option<State> {
        State::ALL.get(index).copied()
    }

    /// Whether an instance of `interface` can be in this state.
    pub const fn belongs_to(self, interface: Interface) -> bool {
        match self {
            State::StepComplete | State::StepFailed | State::StepCanceled => {
                matches!(interface, Interface::CoSimulation)
            }
            State::EventMode | State::ContinuousTimeMode => {
                matches!(interface, Interface::ModelExchange)
            }
            _ => true,
        }
    }
}

/// Every FMI 2.0 function that takes an instance (the common, the
/// Co-Simulation and the Model Exchange ones). fmi2GetTypesPlatform,
/// fmi2GetVersion and fmi2Instantiate take none and are legal at any time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum Call {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
}

call_table!(Call, State);

/// The call table: for every function, the interface it serves and whether
/// it is legal in each state.
///
/// Columns: Instantiated, InitializationMode, StepComplete, StepFailed,
/// StepCanceled, Terminated, Error, Fatal, EventMode, ContinuousTimeMode
/// (the order of [`State::ALL`]). The Co-Simulation columns (Cmpl, Fail,
/// Canc) are FMI 2.0.4 section 4.2.4's, the Model Exchange ones (Event,
/// Cont) section 3.2.3's; the shared columns are the same in both.
#[rustfmt::skip]
pub const TABLE: [(Call, &str, Serves, [bool; 10]); 41] = [
    //                                                                        Inst Init Cmpl Fail Canc Term Err  Fatal Event Cont
    (Call::SetDebugLogging,          "fmi2SetDebugLogging",          BOTH, [Y,   Y,   Y,   Y,   Y,   Y,   Y,   N,    Y,    Y]),
    (Call::FreeInstance,             "fmi2FreeInstance",             BOTH, [Y,   Y,   Y,   Y,   Y,   Y,   Y,   Y,    Y,    Y]),
    (Call::SetupExperiment,          "fmi2SetupExperiment",          BOTH, [Y,   N,   N,   N,   N,   N,   N,   N,    N,    N]),
    (Call::EnterInitializationMode,  "fmi2EnterInitializationMode",  BOTH, [Y,   N,   N,   N,   N,   N,   N,   N,    N,    N]),
    (Call::ExitInitializationMode,   "fmi2ExitInitializationMode",   BOTH, [N,   Y,   N,   N,   N,   N,   N,   N,    N,    N]),
    (Call::Terminate,                "fmi2Terminate",                BOTH, [N,   N,   Y,   Y,   N,   N,   N,   N,    Y,    Y]),
    (Call::Reset,                    "fmi2Reset",                    BOTH, [Y,   Y,   Y,   Y,   Y,   Y,   Y,   N,    Y,    Y]),
    (Call::GetReal,                  "fmi2GetReal",                  BOTH, [N,   Y,   Y,   Y,   Y,   Y,   Y,   N,    Y,    Y]),
    (Call::GetInteger,               "fmi2GetInteger",               BOTH, [N,   Y,   Y,   Y,   Y,   Y,   Y,   N,    Y,    Y]),
    (Call::GetBoolean,               "fmi2GetBoolean",               BOTH, [N,   Y,   Y,   Y,   Y,   Y,   Y,   N,    Y,    Y]),
    (Call::GetString,                "fmi2GetString",                BOTH, [N,   Y,   Y,   Y,   Y,   Y,   Y,   N,    Y,    Y]),
    (Call::SetReal,                  "fmi2SetReal",                  BOTH, [Y,   Y,   Y,   N,   N,   N,   N,   N,    Y,    Y]),
    // Model Exchange: discrete variables change only in Event mode.
    (Call::SetInteger,               "fmi2SetInteger",               BOTH, [Y,   Y,   Y,   N,   N,   N,   N,   N,    Y,    N]),
    (Call::SetBoolean,               "fmi2SetBoolean",               BOTH, [Y,   Y,   Y,   N,   N,   N,   N,   N,    Y,    N]),
    (Call::SetString,                "fmi2SetString",                BOTH, [Y,   Y,   Y,   N,   N,   N,   N,   N,    Y,    N]),
    (Call::GetFMUstate,              "fmi2GetFMUstate",              BOTH, [Y,   Y,   Y,   Y,   Y,   Y,   Y,   N,    Y,    Y]),
    (Call::SetFMUstate,              "fmi2SetFMUstate",              BOTH, [Y,   Y,   Y,   Y,   Y,   Y,   Y,   N,    Y,    Y]),
    (Call::FreeFMUstate,             "fmi2FreeFMUstate",             BOTH, [Y,   Y,   Y,   Y,   Y,   Y,   Y,   Y,    Y,    Y]),
    (Call::SerializedFMUstateSize,   "fmi2SerializedFMUstateSize",   BOTH, [Y,   Y,   Y,   Y,   Y,   Y,   Y,   N,    Y,    Y]),
    (Call::SerializeFMUstate,        "fmi2SerializeFMUstate",        BOTH, [Y,   Y,   Y,   Y,   Y,   Y,   Y,   N,    Y,    Y]),
    (Call::DeSerializeFMUstate,      "fmi2DeSerializeFMUstate",      BOTH, [Y,   Y,   Y,   Y,   Y,   Y,   Y,   N,    Y,    Y]),
    (Call::GetDirectionalDerivative, "fmi2GetDirectionalDerivative", BOTH, [N,   Y,   Y,   Y,   Y,   Y,   Y,   N,    Y,    Y]),
    (Call::SetRealInputDerivatives,  "fmi2SetRealInputDerivatives",  CS,   [Y,   Y,   Y,   N,   N,   N,   N,   N,    N,    N]),
    (Call::GetRealOutputDerivatives, "fmi2GetRealOutputDerivatives", CS,   [N,   N,   Y,   Y,   Y,   Y,   Y,   N,    N,    N]),
    (Call::DoStep,                   "fmi2DoStep",                   CS,   [N,   N,   Y,   N,   N,   N,   N,   N,    N,    N]),
    // Legal only in stepInProgress, which this layer never enters.
    (Call::CancelStep,               "fmi2CancelStep",               CS,   [N,   N,   N,   N,   N,   N,   N,   N,    N,    N]),
    (Call::GetStatus,                "fmi2GetStatus",                CS,   [N,   N,   Y,   Y,   N,   Y,   N,   N,    N,    N]),
    (Call::GetRealStatus,            "fmi2GetRealStatus",            CS,   [N,   N,   Y,   Y,   N,   Y,   N,   N,    N,    N]),
    (Call::GetIntegerStatus,         "fmi2GetIntegerStatus",         CS,   [N,   N,   Y,   Y,   N,   Y,   N,   N,    N,    N]),
    (Call::GetBooleanStatus,         "fmi2GetBooleanStatus",         CS,   [N,   N,   Y,   Y,   N,   Y,   N,   N,    N,    N]),
    (Call::GetStringStatus,          "fmi2GetStringStatus",          CS,   [N,   N,   Y,   Y,   N,   Y,   N,   N,    N,    N]),
    (Call::EnterEventMode,           "fmi2EnterEventMode",           ME,   [N,   N,   N,   N,   N,   N,   N,   N,    Y,    Y]),
    (Call::NewDiscreteStates,        "fmi2NewDiscreteStates",        ME,   [N,   N,   N,   N,   N,   N,   N,   N,    Y,    N]),
    (Call::EnterContinuousTimeMode,  "fmi2EnterContinuousTimeMode",  ME,   [N,   N,   N,   N,   N,   N,   N,   N,    Y,    N]),
    (Call::CompletedIntegratorStep,  "fmi2CompletedIntegratorStep",  ME,   [N,   N,   N,   N,   N,   N,   N,   N,    N,    Y]),
    (Call::SetTime,                  "fmi2SetTime",                  ME,   [N,   N,   N,   N,   N,   N,   N,   N,    Y,    Y]),
    (Call::SetContinuousStates,      "fmi2SetContinuousStates",      ME,   [N,   N,   N,   N,   N,   N,   N,   N,    N,    Y]),
    (Call::GetDerivatives,           "fmi2GetDerivatives",           ME,   [N,   N,   N,   N,   N,   Y,   Y,   N,    Y,    Y]),
    (Call::GetEventIndicators,       "fmi2GetEventIndicators",       ME,   [N,   Y,   N,   N,   N,   Y,   Y,   N,    Y,    Y]),
    (Call::GetContinuousStates,      "fmi2GetContinuousStates",      ME,   [N,   Y,   N,   N,   N,   Y,   Y,   N,    Y,    Y]),
    (Call::GetNominalsOfContinuousStates, "fmi2GetNominalsOfContinuousStates", ME, [Y, N, N, N, N, Y, Y, N, Y, Y]),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_call_has_its_row_and_c_name() {
        let calls: Vec<Call> = Call::all().collect();
        assert_eq!(calls.len(), 41, "41 functions take an instance");
        for (i, c) in calls.iter().enumerate() {
            assert_eq!(*c as usize, i);
            assert_eq!(c.name(), format!("fmi2{c:?}"), "C name of {c:?}");
        }
    }

    #[test]
    fn fatal_allows_only_releasing_memory() {
        let legal: Vec<Call> = Call::all().filter(|c| c.allowed_in(State::Fatal)).collect();
        assert_eq!(legal, [Call::FreeInstance, Call::FreeFMUstate]);
    }

    #[test]
    fn error_allows_gets_reset_free_and_state_restore_only() {
        for c in Call::all() {
            let expected = matches!(
                c,
                Call::GetReal
                    | Call::GetInteger
                    | Call::GetBoolean
                    | Call::GetString
                    | Call::GetDirectionalDerivative
                    | Call::GetRealOutputDerivatives
                    | Call::Reset
                    | Call::FreeInstance
                    | Call::SetDebugLogging
                    | Call::GetFMUstate
                    | Call::SetFMUstate
                    | Call::FreeFMUstate
                    | Call::SerializedFMUstateSize
                    | Call::SerializeFMUstate
                    | Call::DeSerializeFMUstate
                    | Call::GetDerivatives
                    | Call::GetEventIndicators
                    | Call::GetContinuousStates
                    | Call::GetNominalsOfContinuousStates
            );
            assert_eq!(c.allowed_in(State::Error), expected, "{c:?} in Error");
        }
    }

    #[test]
    fn do_step_only_after_a_completed_step() {
        for s in State::ALL {
            assert_eq!(
                Call::DoStep.allowed_in(s),
                s == State::StepComplete,
                "{s:?}"
            );
        }
    }

    #[test]
    fn state_index_round_trips() {
        for (i, s) in State::ALL.iter().enumerate() {
            assert_eq!(s.index(), i);
            assert_eq!(State::from_index(i), Some(*s));
        }
        assert_eq!(State::from_index(10), None);
        // The Co-Simulation states keep the indices serialized states hold.
        assert_eq!(State::Terminated.index(), 5);
        assert_eq!(State::Error.index(), 6);
        assert_eq!(State::Fatal.index(), 7);
    }

    #[test]
    fn each_interface_reaches_its_own_states_only() {
        // A function of one interface is legal in no state of the other.
        for call in Call::all() {
            if let Serves::Only(i) = call.serves() {
                for s in State::ALL.into_iter().filter(|s| !s.belongs_to(i)) {
                    assert!(!call.allowed_in(s), "{call:?} in {s:?}");
                }
            }
        }
        assert!(!Call::DoStep.legal(Interface::ModelExchange, State::EventMode));
        assert!(!Call::GetRealStatus.legal(Interface::ModelExchange, State::Terminated));
        assert!(Call::GetRealStatus.legal(Interface::CoSimulation, State::Terminated));
        assert!(!Call::SetTime.legal(Interface::CoSimulation, State::StepComplete));
    }

    #[test]
    fn model_exchange_follows_section_3_2_3() {
        use State::*;
        let me = |c: Call| -> Vec<State> {
            State::ALL
                .into_iter()
                .filter(|s| {
                    c.legal(Interface::ModelExchange, *s) && s.belongs_to(Interface::ModelExchange)
                })
                .collect()
        };
        assert_eq!(me(Call::EnterEventMode), [EventMode, ContinuousTimeMode]);
        assert_eq!(me(Call::NewDiscreteStates), [EventMode]);
        assert_eq!(me(Call::EnterContinuousTimeMode), [EventMode]);
        assert_eq!(me(Call::CompletedIntegratorStep), [ContinuousTimeMode]);
        assert_eq!(me(Call::SetTime), [EventMode, ContinuousTimeMode]);
        assert_eq!(me(Call::SetContinuousStates), [ContinuousTimeMode]);
        assert_eq!(
            me(Call::GetDerivatives),
            [Terminated, Error, EventMode, ContinuousTimeMode]
        );
        assert_eq!(
            me(Call::GetContinuousStates),
            [
                InitializationMode,
                Terminated,
                Error,
                EventMode,
                ContinuousTimeMode
            ]
        );
        assert_eq!(
            me(Call::GetNominalsOfContinuousStates),
            [
                Instantiated,
                Terminated,
                Error,
                EventMode,
                ContinuousTimeMode
            ]
        );
        assert_eq!(
            me(Call::SetInteger),
            [Instantiated, InitializationMode, EventMode]
        );
        assert_eq!(me(Call::Terminate), [EventMode, ContinuousTimeMode]);
    }
}
