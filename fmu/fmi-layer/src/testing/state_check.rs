//! The hardening property every test importer checks around a call: **a
//! failed call never half-updates the state**. After fmi2Error or
//! fmi2Discard the instance's serialized FMU state is byte-identical to the
//! one before the call, except for the state-machine state (Error after
//! fmi2Error, StepFailed after a discarded fmi2DoStep) and the last-step
//! status; a query changes nothing at all. The fuzz driver and the
//! hardening tests of a model use it alike.

use fmi_sys::fmi2::{fmi2Status, fmi2Status_fmi2Discard, fmi2Status_fmi2Error, fmi2Status_fmi2OK};

use crate::fmi2::machine::State;
use crate::fmi2::snapshot::HEADER_LEN;
use crate::slave::Slave;
use crate::variables::VarType;

const OK: fmi2Status = fmi2Status_fmi2OK;
const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
const ERROR: fmi2Status = fmi2Status_fmi2Error;

/// A serialized FMU state split into what a failed call may change (the
/// state-machine state and the last step status: the first two payload
/// bytes) and everything else.
#[derive(Debug, Clone, PartialEq)]
pub struct Serialized {
    /// The bytes of fmi2SerializeFMUstate.
    pub bytes: Vec<u8>,
}

impl Serialized {
    /// The state-machine state (index into `State::ALL`).
    pub fn machine(&self) -> u8 {
        self.bytes[HEADER_LEN]
    }

    /// The last-step status byte (0 OK, 1 Discard).
    pub fn step_status(&self) -> u8 {
        self.bytes[HEADER_LEN + 1]
    }

    /// The simulation state: the payload after the two bytes above (the
    /// header and checksum are functions of the payload).
    pub fn simulation(&self) -> &[u8] {
        &self.bytes[HEADER_LEN + 2..self.bytes.len() - 4]
    }
}

/// What a call may have done to the state, for [`check_call`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// Changes nothing, whatever it returns (a failure moves to Error).
    Query,
    /// May change the state when it succeeds.
    Mutation,
    /// fmi2DoStep: may also be discarded.
    Step,
}

/// Checks the before/after states of one call that returned `status`:
/// see the module documentation. Returns whether a comparison was made.
pub fn check_call(
    name: &str,
    kind: Kind,
    status: fmi2Status,
    before: &Serialized,
    after: &Serialized,
) -> bool {
    let error = State::Error.index() as u8;
    let failed = State::StepFailed.index() as u8;
    match status {
        OK if kind == Kind::Query => {
            assert_eq!(
                before, after,
                "{name} returned fmi2OK but changed the state"
            );
            true
        }
        OK => false,
        ERROR => {
            assert_eq!(
                before.simulation(),
                after.simulation(),
                "{name} returned fmi2Error but changed the simulation state"
            );
            assert_eq!(
                before.step_status(),
                after.step_status(),
                "{name}: step status"
            );
            assert_eq!(
                after.machine(),
                error,
                "{name} returned fmi2Error: state Error"
            );
            true
        }
        DISCARD => {
            assert_eq!(
                before.simulation(),
                after.simulation(),
                "{name} returned fmi2Discard but changed the simulation state"
            );
            if kind == Kind::Step {
                assert_eq!(
                    after.machine(),
                    failed,
                    "{name}: discarded step, StepFailed"
                );
                assert_eq!(after.step_status(), 1, "{name}: last step status Discard");
            } else {
                assert_eq!(
                    before, after,
                    "{name} returned fmi2Discard but changed the state"
                );
            }
            true
        }
        other => panic!("{name} returned status {other} (fmi2Fatal is a caught panic)"),
    }
}

/// Rewrites the checksum of a serialized state after a change (the CRC-32
/// of everything before it, in its last four bytes).
pub fn fix_crc(b: &mut [u8]) {
    let n = b.len() - 4;
    let crc = crc32fast::hash(&b[..n]);
    b[n..].copy_from_slice(&crc.to_le_bytes());
}

/// Offset in a serialized state of `S` of the value of Real variable `vr`:
/// after the header, the state and step-status bytes, three times, two
/// optional times (flag + f64 each) and the variable count come the values
/// in value-reference order (see [`snapshot`](crate::fmi2::snapshot)). Strings
/// have no fixed size, so a variable after a String has no fixed offset.
pub fn real_offset<S: Slave>(vr: u32) -> usize {
    let mut at = HEADER_LEN + 2 + 3 * 8 + 2 * 9 + 4;
    for v in &S::info().variables[..vr as usize] {
        at += match v.var_type {
            VarType::Real => 8,
            VarType::Integer => 4,
            VarType::Boolean => 1,
            VarType::String => panic!("no fixed offset after a String variable"),
        };
    }
    at
}
