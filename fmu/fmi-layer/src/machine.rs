//! The FMI 2.0 Co-Simulation call-sequence state machine, in one table.
//!
//! The states and the legal calls in each follow the state diagram and the
//! call table of the FMI 2.0.4 standard, section 4.2.4 ("State Machine of
//! Calling Sequence from Master to Slave"). Two states of the standard are
//! left out because this layer never enters them: *start/end* (there is no
//! instance before fmi2Instantiate or after fmi2FreeInstance) and
//! *slaveBusy/stepInProgress* (fmi2DoStep never returns fmi2Pending, so no
//! step is ever in progress when the importer gets control back).
//!
//! Where this table differs from the standard's, it is on the side of
//! letting the importer release what it owns: `fmi2FreeInstance` and
//! `fmi2FreeFMUstate` are legal in [`State::Fatal`] so that memory can be
//! given back after a fatal error (the standard's *fatal* column is empty).
//!
//! The transitions themselves are made by [`Instance`](super::instance::Instance)
//! when a call succeeds (for example fmi2ExitInitializationMode moves
//! InitializationMode to StepComplete); any call that returns fmi2Error moves
//! the instance to [`State::Error`], any that returns fmi2Fatal (a caught
//! panic) to [`State::Fatal`], and fmi2DoStep returning fmi2Discard moves it
//! to [`State::StepFailed`].

/// The state of an instance (FMI 2.0, section 4.2.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum State {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode,
    /// After a successful fmi2ExitInitializationMode or fmi2DoStep.
    StepComplete,
    /// After fmi2DoStep returned fmi2Discard.
    StepFailed,
    /// After a pending step was cancelled (never entered: no step is ever pending).
    StepCanceled,
    /// After fmi2Terminate.
    Terminated,
    /// After any call returned fmi2Error.
    Error,
    /// After a call returned fmi2Fatal (a panic was caught).
    Fatal,
}

impl State {
    /// Every state, in the column order of [`TABLE`].
    pub const ALL: [State; 8] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    /// Position in [`State::ALL`] and in the columns of [`TABLE`].
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The state at `index` of [`State::ALL`].
    pub fn from_index(index: usize) -> Option<State> {
        State::ALL.get(index).copied()
    }
}

/// Every FMI 2.0 function that takes an instance (the common and the
/// Co-Simulation ones). fmi2GetTypesPlatform, fmi2GetVersion and
/// fmi2Instantiate take none and are legal at any time.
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
}

impl Call {
    /// The C name of the function, for messages.
    pub const fn name(self) -> &'static str {
        TABLE[self as usize].1
    }

    /// Whether this call is legal in `state`.
    pub const fn allowed_in(self, state: State) -> bool {
        TABLE[self as usize].2[state.index()]
    }

    /// Every call, in the row order of [`TABLE`].
    pub fn all() -> impl Iterator<Item = Call> {
        TABLE.iter().map(|row| row.0)
    }
}

const Y: bool = true;
const N: bool = false;

/// The call table: for every function, whether it is legal in each state.
///
/// Columns: Instantiated, InitializationMode, StepComplete, StepFailed,
/// StepCanceled, Terminated, Error, Fatal (the order of [`State::ALL`]).
#[rustfmt::skip]
pub const TABLE: [(Call, &str, [bool; 8]); 31] = [
    //                                                            Inst Init Cmpl Fail Canc Term Err  Fatal
    (Call::SetDebugLogging,          "fmi2SetDebugLogging",          [Y,   Y,   Y,   Y,   Y,   Y,   Y,   N]),
    (Call::FreeInstance,             "fmi2FreeInstance",             [Y,   Y,   Y,   Y,   Y,   Y,   Y,   Y]),
    (Call::SetupExperiment,          "fmi2SetupExperiment",          [Y,   N,   N,   N,   N,   N,   N,   N]),
    (Call::EnterInitializationMode,  "fmi2EnterInitializationMode",  [Y,   N,   N,   N,   N,   N,   N,   N]),
    (Call::ExitInitializationMode,   "fmi2ExitInitializationMode",   [N,   Y,   N,   N,   N,   N,   N,   N]),
    (Call::Terminate,                "fmi2Terminate",                [N,   N,   Y,   Y,   N,   N,   N,   N]),
    (Call::Reset,                    "fmi2Reset",                    [Y,   Y,   Y,   Y,   Y,   Y,   Y,   N]),
    (Call::GetReal,                  "fmi2GetReal",                  [N,   Y,   Y,   Y,   Y,   Y,   Y,   N]),
    (Call::GetInteger,               "fmi2GetInteger",               [N,   Y,   Y,   Y,   Y,   Y,   Y,   N]),
    (Call::GetBoolean,               "fmi2GetBoolean",               [N,   Y,   Y,   Y,   Y,   Y,   Y,   N]),
    (Call::GetString,                "fmi2GetString",                [N,   Y,   Y,   Y,   Y,   Y,   Y,   N]),
    (Call::SetReal,                  "fmi2SetReal",                  [Y,   Y,   Y,   N,   N,   N,   N,   N]),
    (Call::SetInteger,               "fmi2SetInteger",               [Y,   Y,   Y,   N,   N,   N,   N,   N]),
    (Call::SetBoolean,               "fmi2SetBoolean",               [Y,   Y,   Y,   N,   N,   N,   N,   N]),
    (Call::SetString,                "fmi2SetString",                [Y,   Y,   Y,   N,   N,   N,   N,   N]),
    (Call::GetFMUstate,              "fmi2GetFMUstate",              [Y,   Y,   Y,   Y,   Y,   Y,   Y,   N]),
    (Call::SetFMUstate,              "fmi2SetFMUstate",              [Y,   Y,   Y,   Y,   Y,   Y,   Y,   N]),
    (Call::FreeFMUstate,             "fmi2FreeFMUstate",             [Y,   Y,   Y,   Y,   Y,   Y,   Y,   Y]),
    (Call::SerializedFMUstateSize,   "fmi2SerializedFMUstateSize",   [Y,   Y,   Y,   Y,   Y,   Y,   Y,   N]),
    (Call::SerializeFMUstate,        "fmi2SerializeFMUstate",        [Y,   Y,   Y,   Y,   Y,   Y,   Y,   N]),
    (Call::DeSerializeFMUstate,      "fmi2DeSerializeFMUstate",      [Y,   Y,   Y,   Y,   Y,   Y,   Y,   N]),
    (Call::GetDirectionalDerivative, "fmi2GetDirectionalDerivative", [N,   Y,   Y,   Y,   Y,   Y,   Y,   N]),
    (Call::SetRealInputDerivatives,  "fmi2SetRealInputDerivatives",  [Y,   Y,   Y,   N,   N,   N,   N,   N]),
    (Call::GetRealOutputDerivatives, "fmi2GetRealOutputDerivatives", [N,   N,   Y,   Y,   Y,   Y,   Y,   N]),
    (Call::DoStep,                   "fmi2DoStep",                   [N,   N,   Y,   N,   N,   N,   N,   N]),
    // Legal only in stepInProgress, which this layer never enters.
    (Call::CancelStep,               "fmi2CancelStep",               [N,   N,   N,   N,   N,   N,   N,   N]),
    (Call::GetStatus,                "fmi2GetStatus",                [N,   N,   Y,   Y,   N,   Y,   N,   N]),
    (Call::GetRealStatus,            "fmi2GetRealStatus",            [N,   N,   Y,   Y,   N,   Y,   N,   N]),
    (Call::GetIntegerStatus,         "fmi2GetIntegerStatus",         [N,   N,   Y,   Y,   N,   Y,   N,   N]),
    (Call::GetBooleanStatus,         "fmi2GetBooleanStatus",         [N,   N,   Y,   Y,   N,   Y,   N,   N]),
    (Call::GetStringStatus,          "fmi2GetStringStatus",          [N,   N,   Y,   Y,   N,   Y,   N,   N]),
];

// Row i of the table is the call with discriminant i, so that `Call::name`
// and `Call::allowed_in` can index it; checked when the crate compiles.
const _: () = {
    let mut i = 0;
    while i < TABLE.len() {
        assert!(TABLE[i].0 as usize == i, "TABLE rows out of order");
        i += 1;
    }
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_call_has_its_row_and_c_name() {
        let calls: Vec<Call> = Call::all().collect();
        assert_eq!(calls.len(), 31, "31 functions take an instance");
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
        assert_eq!(State::from_index(8), None);
    }
}
