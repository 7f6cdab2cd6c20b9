//! FMU states (fmi2GetFMUstate and friends) and their serialized form.
//!
//! A [`Snapshot`] is everything fmi2SetFMUstate must restore: the
//! [`Values`], the model, the time, the experiment settings and the
//! state-machine state. In Model Exchange that is also all there is: the
//! time is the instance's time (of the last fmi2SetTime), and the
//! continuous states are part of the model's own bytes
//! ([`Slave::serialize`]); the format is the same for both interfaces, the
//! Model Exchange states having state indices of their own. The instance name, the logger and the debug-logging
//! settings belong to the instance, not to its simulation state, and are
//! not part of it.
//!
//! # Serialized form (format version 1)
//!
//! Position independent (no pointers), every number little-endian:
//!
//! | bytes | field |
//! |-------|-------|
//! | 8 | magic `b"FMI2SNAP"` |
//! | 4 | format version, u32 (= [`FORMAT_VERSION`]) |
//! | 4 | CRC-32 of the FMU's GUID (a state of another FMU is refused) |
//! | 8 | payload length n, u64 |
//! | n | payload |
//! | 4 | CRC-32 (IEEE, as zlib) of all the bytes before it |
//!
//! Payload: state (u8, index in [`State::ALL`]), last DoStep status (u8:
//! 0 OK, 1 Discard), time, start time, last successful time (f64 bits),
//! tolerance and stop time (u8 flag + f64 bits each), the number of
//! variables (u32), each variable's value in value-reference order (Real: f64
//! bits; Integer: i32; Boolean: u8; String: u32 length + UTF-8 bytes), each
//! Real variable's input derivative (f64 bits), and the model (u8 flag; if
//! present u64 length + the bytes of [`Slave::serialize`]).
//!
//! Reading checks the magic, version, GUID, lengths, checksum, every enum
//! and flag (an absent optional time must have the bits 0), the variable
//! count, UTF-8, that every input and parameter holds a value a set call
//! would accept (finite, within [min, max], [`Slave::check_real`]), that
//! only inputs carry a (finite) derivative, and that the payload is used
//! up: any mismatch is an error, never undefined behaviour, and every state
//! that is read serializes back to the same bytes. Bytes after the
//! checksum are ignored, because FMI 2.0 lets the buffer given to
//! fmi2SerializeFMUstate be larger than the size the FMU asked for.

use super::machine::State;
use crate::logging::Status;
use crate::slave::{Slave, Values};
use crate::variables::{Causality, ModelInfo, VarType, Variable};

/// The first 8 bytes of a serialized FMU state.
pub const MAGIC: [u8; 8] = *b"FMI2SNAP";

/// The version of the serialized form written by this layer.
pub const FORMAT_VERSION: u32 = 1;

/// Bytes before the payload: magic, version, GUID hash, payload length.
pub const HEADER_LEN: usize = 8 + 4 + 4 + 8;

/// The saved simulation state of an instance.
#[derive(Debug, Clone)]
pub struct Snapshot<S> {
    pub(crate) state: State,
    pub(crate) last_step_status: Status,
    pub(crate) time: f64,
    pub(crate) start_time: f64,
    pub(crate) last_successful_time: f64,
    pub(crate) tolerance: Option<f64>,
    pub(crate) stop_time: Option<f64>,
    pub(crate) values: Values,
    pub(crate) slave: Option<S>,
}

/// The CRC-32 of a GUID, stored in a serialized state.
pub fn guid_hash(guid: &str) -> u32 {
    crc32fast::hash(guid.as_bytes())
}

impl<S: Slave> Snapshot<S> {
    /// The state-machine state saved.
    pub fn state(&self) -> State {
        self.state
    }

    /// The communication time saved.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The values saved.
    pub fn values(&self) -> &Values {
        &self.values
    }

    /// The serialized form (see the module documentation).
    pub fn to_bytes(&self, guid_hash: u32) -> Vec<u8> {
        let info = S::info();
        let mut p = Vec::with_capacity(64 + 16 * info.variables.len());
        p.push(self.state.index() as u8);
        p.push(u8::from(self.last_step_status != Status::Ok));
        for x in [self.time, self.start_time, self.last_successful_time] {
            p.extend_from_slice(&x.to_bits().to_le_bytes());
        }
        for x in [self.tolerance, self.stop_time] {
            p.push(u8::from(x.is_some()));
            p.extend_from_slice(&x.unwrap_or(0.0).to_bits().to_le_bytes());
        }
        write_values(&mut p, info, &self.values);
        match &self.slave {
            None => p.push(0),
            Some(s) => {
                p.push(1);
                let mut model = Vec::new();
                s.serialize(&mut model);
                p.extend_from_slice(&(model.len() as u64).to_le_bytes());
                p.extend_from_slice(&model);
            }
        }

        let mut out = Vec::with_capacity(HEADER_LEN + p.len() + 4);
        out.extend_from_slice(&MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&guid_hash.to_le_bytes());
        out.extend_from_slice(&(p.len() as u64).to_le_bytes());
        out.extend_from_slice(&p);
        let crc = crc32fast::hash(&out);
        out.extend_from_slice(&crc.to_le_bytes());
        out
    }

    /// Reads a state written by [`Snapshot::to_bytes`] for the FMU whose
    /// GUID hashes to `guid_hash`; any defect is an error describing it.
    pub fn from_bytes(bytes: &[u8], guid_hash: u32) -> Result<Self, String> {
        let info = S::info();
        let mut r = Reader::new(bytes);
        if r.take(8, "magic")? != MAGIC {
            return Err("not a serialized FMU state of this layer (bad magic)".into());
        }
        let version = r.u32("format version")?;
        if version != FORMAT_VERSION {
            return Err(format!(
                "serialized state has format version {version}, this FMU reads version {FORMAT_VERSION}"
            ));
        }
        if r.u32("GUID hash")? != guid_hash {
            return Err("serialized state belongs to another FMU (GUID differs)".into());
        }
        let len = r.u64("payload length")?;
        let len = usize::try_from(len)
            .ok()
            .filter(|&n| n <= bytes.len())
            .ok_or_else(|| {
                format!(
                    "serialized state truncated: payload of {len} bytes, buffer of {}",
                    bytes.len()
                )
            })?;
        let payload = r.take(len, "payload")?;
        let crc_end = HEADER_LEN + len;
        let stored = r.u32("checksum")?;
        let actual = crc32fast::hash(&bytes[..crc_end]);
        if stored != actual {
            return Err(format!(
                "serialized state is corrupt (checksum {stored:08x}, computed {actual:08x})"
            ));
        }

        let mut p = Reader::new(payload);
        let state = State::from_index(usize::from(p.u8("state")?))
            .filter(|s| *s != State::Fatal)
            .ok_or("serialized state has an invalid state-machine state")?;
        let last_step_status = match p.u8("step status")? {
            0 => Status::Ok,
            1 => Status::Discard,
            x => return Err(format!("serialized state has an invalid step status {x}")),
        };
        let time = p.f64("time")?;
        let start_time = p.f64("start time")?;
        let last_successful_time = p.f64("last successful time")?;
        let tolerance = p.opt_f64("tolerance")?;
        let stop_time = p.opt_f64("stop time")?;
        let values = read_values::<S>(&mut p, info)?;
        let slave = match p.u8("model flag")? {
            0 => None,
            1 => {
                let n = p.u64("model length")?;
                let n = usize::try_from(n).map_err(|_| "model length too large".to_string())?;
                let bytes = p.take(n, "model")?;
                Some(S::deserialize(bytes, &values).map_err(|e| format!("model state: {e}"))?)
            }
            x => return Err(format!("serialized state has an invalid model flag {x}")),
        };
        if !p.rest().is_empty() {
            return Err(format!(
                "serialized state has {} unexpected bytes in its payload",
                p.rest().len()
            ));
        }
        let needs_model = matches!(
            state,
            State::StepComplete
                | State::StepFailed
                | State::StepCanceled
                | State::Terminated
                | State::EventMode
                | State::ContinuousTimeMode
        );
        let no_model = matches!(state, State::Instantiated | State::InitializationMode);
        if (needs_model && slave.is_none()) || (no_model && slave.is_some()) {
            return Err(format!(
                "serialized state is inconsistent: state {state:?} with{} a model",
                if slave.is_some() { "" } else { "out" }
            ));
        }
        Ok(Snapshot {
            state,
            last_step_status,
            time,
            start_time,
            last_successful_time,
            tolerance,
            stop_time,
            values,
            slave,
        })
    }
}

fn write_values(p: &mut Vec<u8>, info: &ModelInfo, values: &Values) {
    p.extend_from_slice(&(info.variables.len() as u32).to_le_bytes());
    for (vr, v) in (0u32..).zip(info.variables) {
        match v.var_type {
            VarType::Real => p.extend_from_slice(&values.real(vr).to_bits().to_le_bytes()),
            VarType::Integer => p.extend_from_slice(&values.integer(vr).to_le_bytes()),
            VarType::Boolean => p.push(u8::from(values.boolean(vr))),
            VarType::String => {
                let s = values.string(vr).as_bytes();
                p.extend_from_slice(&(s.len() as u32).to_le_bytes());
                p.extend_from_slice(s);
            }
        }
    }
    for (vr, v) in (0u32..).zip(info.variables) {
        if v.var_type == VarType::Real {
            p.extend_from_slice(&values.real_derivative(vr).to_bits().to_le_bytes());
        }
    }
}

fn read_values<S: Slave>(p: &mut Reader<'_>, info: &ModelInfo) -> Result<Values, String> {
    let n = p.u32("variable count")? as usize;
    if n != info.variables.len() {
        return Err(format!(
            "serialized state has {n} variables, this FMU has {}",
            info.variables.len()
        ));
    }
    let mut values = Values::at_start(info);
    for (vr, v) in (0u32..).zip(info.variables) {
        match v.var_type {
            VarType::Real => {
                let x = p.f64(v.name)?;
                check_settable_value::<S>(vr, v, x)?;
                values.set_real(vr, x);
            }
            VarType::Integer => {
                let x = p.i32(v.name)?;
                check_settable_value::<S>(vr, v, f64::from(x))?;
                values.set_integer(vr, x);
            }
            VarType::Boolean => match p.u8(v.name)? {
                0 => values.set_boolean(vr, false),
                1 => values.set_boolean(vr, true),
                x => return Err(format!("serialized Boolean {} is {x}", v.name)),
            },
            VarType::String => {
                let len = p.u32(v.name)? as usize;
                let s = std::str::from_utf8(p.take(len, v.name)?)
                    .map_err(|_| format!("serialized String {} is not UTF-8", v.name))?;
                values.set_string(vr, s);
            }
        }
    }
    for (vr, v) in (0u32..).zip(info.variables) {
        if v.var_type == VarType::Real {
            let d = p.f64(v.name)?;
            // fmi2SetRealInputDerivatives accepts finite derivatives of
            // inputs only; every other derivative stays 0.
            if !(d.is_finite() && (d == 0.0 || v.causality == Causality::Input)) {
                return Err(format!(
                    "serialized state has the derivative {d:?} for {}, which cannot have it",
                    v.name
                ));
            }
            values.set_real_derivative(vr, d);
        }
    }
    Ok(values)
}

/// A value of an input or parameter in a serialized state must be one that
/// fmi2SetXXX would have accepted (finite, within [min, max], accepted by
/// [`Slave::check_real`]): the model is built from these values, and a
/// forged or damaged state must not get what a set call cannot (an internal
/// step of 1e-300 s, a NaN input). Outputs and other calculated values are
/// the model's own and are not checked.
fn check_settable_value<S: Slave>(vr: u32, v: &Variable, x: f64) -> Result<(), String> {
    if !matches!(v.causality, Causality::Input | Causality::Parameter) {
        return Ok(());
    }
    let in_range =
        x.is_finite() && v.min.is_none_or(|min| x >= min) && v.max.is_none_or(|max| x <= max);
    if !in_range {
        return Err(format!(
            "serialized state has {} = {x:?}, outside its range [{}, {}] or not finite",
            v.name,
            v.min.unwrap_or(f64::NEG_INFINITY),
            v.max.unwrap_or(f64::INFINITY)
        ));
    }
    if v.var_type == VarType::Real {
        S::check_real(vr, x)
            .map_err(|e| format!("serialized state has {} = {x:?}: {e}", v.name))?;
    }
    Ok(())
}

/// Bounds-checked little-endian reading.
struct Reader<'a> {
    bytes: &'a [u8],
}

impl<'a> Reader<'a> {
    fn new(bytes: &'a [u8]) -> Self {
        Reader { bytes }
    }

    fn rest(&self) -> &'a [u8] {
        self.bytes
    }

    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        if n > self.bytes.len() {
            return Err(format!(
                "serialized state truncated: {what} needs {n} bytes, {} left",
                self.bytes.len()
            ));
        }
        let (head, tail) = self.bytes.split_at(n);
        self.bytes = tail;
        Ok(head)
    }

    fn array<const N: usize>(&mut self, what: &str) -> Result<[u8; N], String> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N, what)?);
        Ok(a)
    }

    fn u8(&mut self, what: &str) -> Result<u8, String> {
        Ok(self.array::<1>(what)?[0])
    }

    fn u32(&mut self, what: &str) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.array(what)?))
    }

    fn i32(&mut self, what: &str) -> Result<i32, String> {
        Ok(i32::from_le_bytes(self.array(what)?))
    }

    fn u64(&mut self, what: &str) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.array(what)?))
    }

    fn f64(&mut self, what: &str) -> Result<f64, String> {
        Ok(f64::from_bits(self.u64(what)?))
    }

    fn opt_f64(&mut self, what: &str) -> Result<Option<f64>, String> {
        let flag = self.u8(what)?;
        let x = self.f64(what)?;
        match flag {
            // One encoding of "absent" (bits 0), so that every state that
            // is read serializes back to the same bytes.
            0 if x.to_bits() == 0 => Ok(None),
            0 => Err(format!(
                "serialized {what} is absent but has the bits {:#x}",
                x.to_bits()
            )),
            1 => Ok(Some(x)),
            _ => Err(format!("serialized {what} has an invalid flag {flag}")),
        }
    }
}
