//! One FMI 3.0 instance in safe Rust: [`Instance3<S>`], an FMI 2.0
//! [`Instance`] of the same model behind the FMI 3.0 functions.
//!
//! Every public method is one FMI 3.0 function: it checks the call against
//! the FMI 3.0 table ([`machine`](super::machine)), then either does the
//! work of the FMI 2.0 method that has the same job (fmi3GetFloat64 is
//! fmi2GetReal's work, fmi3EnterInitializationMode fmi2SetupExperiment's
//! and fmi2EnterInitializationMode's, fmi3UpdateDiscreteStates
//! fmi2NewDiscreteStates') or answers itself. So the checks of values,
//! the steps, the FMU states and the Model Exchange evaluations are the
//! ones the FMI 2.0 archive has, and the results are the same bit for bit.
//!
//! Choices made here, beyond those of [`Instance`]:
//! - **Value references** are the table's plus one
//!   ([`VR_BASE`](super::VR_BASE): each variable's one-based position in
//!   `ModelVariables`); the FMI 2.0 instance maps them back at the entry of
//!   every call and names the importer's in its messages.
//! - **Messages** name the FMI 3.0 function: the FMI 2.0 names in the
//!   messages of the work done by an FMI 2.0 method are rewritten
//!   ([`fmi3_names`]) before they reach the importer's logger.
//! - **Arrays.** Every variable is a scalar, so `nValues` must equal
//!   `nValueReferences`; otherwise the call is refused with fmi3Error.
//! - **The independent variable** `time` is not a variable of the table
//!   (FMI 2.0 needs none); FMI 3.0 requires one, so the FMI 3.0 XML
//!   declares `time` with the value reference [`time_vr`] (one past the
//!   table's, last in `ModelVariables`), fmi3GetFloat64 answers the instance's time for it (the start
//!   time in Initialization Mode, the communication point in Step Mode,
//!   the time of fmi3SetTime in Model Exchange), and no set accepts it.
//! - **Types without variables** (Float32, the integer types but Int32,
//!   Binary, Clock): a call with no value references is fmi3OK, any value
//!   reference is refused with fmi3Error naming its type.
//! - **Directional derivatives** are the FMI 2.0 instance's, for a model
//!   that provides them (nSeed = nKnowns and nSensitivity = nUnknowns).
//! - **Not provided, refused with fmi3Error and a message where the
//!   standard allows the call:** adjoint derivatives
//!   (`providesAdjointDerivatives` is false), Configuration Mode (no structural parameters), clocks and
//!   fmi3EvaluateDiscreteStates (no clocks), output derivatives
//!   (`maxOutputDerivativeOrder` 0), fmi3GetNumberOfVariableDependencies and
//!   fmi3GetVariableDependencies (the dependencies are in
//!   modelDescription.xml's ModelStructure).
//! - **Co-Simulation with events** (`eventModeUsed`, `hasEventMode`) is not
//!   offered: fmi3InstantiateCoSimulation with eventModeUsed = true fails.
//!   `earlyReturnAllowed` is accepted and never used: fmi3DoStep never
//!   returns early, never needs event handling and never asks to terminate.
//!   The intermediate-update callback is never called.

use std::ffi::CString;

use super::machine::{Call3, State3};
use crate::fmi2::instance::Instance;
use crate::fmi2::snapshot::Snapshot;
use crate::interface::Interface;
use crate::logging::{LogSink, Status};
use crate::model_exchange::{CompletedStep, EventUpdate, number_of_states};
use crate::slave::Slave;
use crate::variables::{ValueReference, VarType};

/// The FMI 3.0 name of a type of the table.
pub const fn fmi3_type_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

/// The value reference of the independent variable `time` of model `S`'s
/// FMI 3.0 description: the last of `ModelVariables`, one past the table's
/// last variable ([`VR_BASE`](super::VR_BASE)).
pub fn time_vr<S: Slave>() -> ValueReference {
    super::fmi3_vr(S::info().variables.len() as ValueReference)
}

/// FMI 2.0 names whose FMI 3.0 function has another name.
const RENAMED: &[(&str, &str)] = &[
    ("fmi2GetReal", "fmi3GetFloat64"),
    ("fmi2SetReal", "fmi3SetFloat64"),
    ("fmi2GetInteger", "fmi3GetInt32"),
    ("fmi2SetInteger", "fmi3SetInt32"),
    ("fmi2GetFMUstate", "fmi3GetFMUState"),
    ("fmi2SetFMUstate", "fmi3SetFMUState"),
    ("fmi2FreeFMUstate", "fmi3FreeFMUState"),
    ("fmi2SerializedFMUstateSize", "fmi3SerializedFMUStateSize"),
    ("fmi2SerializeFMUstate", "fmi3SerializeFMUState"),
    ("fmi2DeSerializeFMUstate", "fmi3DeserializeFMUState"),
    ("fmi2NewDiscreteStates", "fmi3UpdateDiscreteStates"),
    ("fmi2GetDerivatives", "fmi3GetContinuousStateDerivatives"),
    ("fmi2SetupExperiment", "fmi3EnterInitializationMode"),
    ("fmi2GetRealOutputDerivatives", "fmi3GetOutputDerivatives"),
];

/// `message` with every FMI 2.0 name (`fmi2` and the letters and digits
/// that follow) replaced by the FMI 3.0 name of the same job: from
/// a table of the renamed ones, else the same name with `fmi3`.
pub fn fmi3_names(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    while let Some(at) = rest.find("fmi2") {
        out.push_str(&rest[..at]);
        let word = &rest[at..];
        let len = word
            .char_indices()
            .find(|(_, c)| !c.is_ascii_alphanumeric())
            .map_or(word.len(), |(i, _)| i);
        let name = &word[..len];
        match RENAMED.iter().find(|(old, _)| *old == name) {
            Some((_, new)) => out.push_str(new),
            None => {
                out.push_str("fmi3");
                out.push_str(&name[4..]);
            }
        }
        rest = &word[len..];
    }
    out.push_str(rest);
    out
}

/// The importer's logger behind the FMI 3.0 names.
struct Fmi3Names(Box<dyn LogSink>);

impl LogSink for Fmi3Names {
    fn log(
        &self,
        instance_name: &std::ffi::CStr,
        status: Status,
        category: &std::ffi::CStr,
        message: &std::ffi::CStr,
    ) {
        let text = message.to_string_lossy();
        if text.contains("fmi2") {
            let renamed = crate::logging::c_string(&fmi3_names(&text));
            self.0.log(instance_name, status, category, &renamed);
        } else {
            self.0.log(instance_name, status, category, message);
        }
    }
}

/// The arguments of fmi3InstantiateCoSimulation and
/// fmi3InstantiateModelExchange, as Rust values (`None` for NULL).
#[derive(Debug, Clone, Copy)]
pub struct Instantiate3Args<'a> {
    pub interface: Interface,
    pub instance_name: Option<&'a str>,
    pub instantiation_token: Option<&'a str>,
    pub resource_path: Option<&'a str>,
    pub visible: bool,
    pub logging_on: bool,
    /// Co-Simulation only (false for Model Exchange).
    pub event_mode_used: bool,
    /// Co-Simulation only (false for Model Exchange).
    pub early_return_allowed: bool,
}

/// What fmi3DoStep reports besides its status.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    pub event_handling_needed: bool,
    pub terminate_simulation: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

/// An FMI 3.0 instance of model `S`.
pub struct Instance3<S: Slave> {
    inner: Instance<S>,
}

impl<S: Slave> std::fmt::Debug for Instance3<S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance3")
            .field("state", &self.state())
            .field("inner", &self.inner)
            .finish()
    }
}

type Checked<T> = Result<T, Status>;

fn status_of(r: Checked<()>) -> Status {
    r.err().unwrap_or(Status::Ok)
}

fn failed(s: Status) -> bool {
    s >= Status::Error
}

impl<S: Slave> Instance3<S> {
    /// fmi3InstantiateCoSimulation or fmi3InstantiateModelExchange: checks
    /// the arguments (an instance name, the instantiation token equal to
    /// the model's GUID, an interface the model offers, no event mode) and
    /// creates the instance, or logs why not and returns `None`. FMI 3.0
    /// allows a NULL logger: then nothing is logged.
    pub fn instantiate(args: Instantiate3Args<'_>, sink: Option<Box<dyn LogSink>>) -> Option<Self> {
        let function = match args.interface {
            Interface::CoSimulation => "fmi3InstantiateCoSimulation",
            Interface::ModelExchange => "fmi3InstantiateModelExchange",
        };
        let name = args.instance_name.unwrap_or("");
        let sink = sink.map(|s| Box::new(Fmi3Names(s)) as Box<dyn LogSink>);
        // An instance of the interface asked for when the model offers it,
        // else of Co-Simulation, only to log the refusal through it.
        let offered = match args.interface {
            Interface::ModelExchange if S::MODEL_EXCHANGE.is_some() => Interface::ModelExchange,
            _ => Interface::CoSimulation,
        };
        let mut inner =
            Instance::<S>::for_fmi3(name, args.resource_path, offered, sink, args.logging_on)?;
        let expected = crate::guid::guid_of::<S>();
        let problem = match (args.instance_name, args.instantiation_token) {
            (None, _) => Some("instanceName is NULL".to_owned()),
            (Some(""), _) => Some("instanceName is empty".to_owned()),
            (_, None) => Some(format!("instantiationToken is NULL (expected {expected})")),
            (_, Some(t)) if t != expected => Some(format!(
                "instantiationToken {t} does not match this binary's {expected}: \
                 modelDescription.xml and binary are from different builds"
            )),
            _ if args.interface != offered => Some(format!(
                "{} offers Co-Simulation only",
                S::info().model_identifier
            )),
            _ if args.event_mode_used => Some(
                "eventModeUsed is true, but this FMU has no Event Mode in Co-Simulation \
                 (hasEventMode is false in modelDescription.xml)"
                    .to_owned(),
            ),
            _ => None,
        };
        if let Some(p) = problem {
            inner.refuse(function, Status::Error, &p);
            return None;
        }
        let i = Instance3 { inner };
        i.trace(|| {
            format!(
                "{function}(instanceName=\"{name}\", instantiationToken=\"{expected}\", \
                 resourcePath={}, visible={}, loggingOn={}, eventModeUsed={}, \
                 earlyReturnAllowed={})",
                args.resource_path
                    .map_or_else(|| "NULL".to_owned(), |p| format!("\"{p}\"")),
                args.visible,
                args.logging_on,
                args.event_mode_used,
                args.early_return_allowed
            )
        });
        Some(i)
    }

    /// An instance for use from Rust (tests): like a successful
    /// fmi3Instantiate* of `interface` (`None` if the model does not offer it).
    pub fn new(
        instance_name: &str,
        interface: Interface,
        sink: Box<dyn LogSink>,
        logging_on: bool,
    ) -> Option<Self> {
        let sink = Some(Box::new(Fmi3Names(sink)) as Box<dyn LogSink>);
        Instance::for_fmi3(instance_name, None, interface, sink, logging_on)
            .map(|inner| Instance3 { inner })
    }

    /// The FMI 3.0 state.
    pub fn state(&self) -> State3 {
        State3::of(self.inner.state())
    }

    /// The FMI 2.0 instance that does the work.
    pub fn inner(&self) -> &Instance<S> {
        &self.inner
    }

    /// Logs a call trace under `logCalls` if that is enabled.
    pub fn trace(&self, message: impl FnOnce() -> String) {
        self.inner.trace(message);
    }

    /// Checks `call` against the FMI 3.0 table; an illegal call is logged
    /// and moves the instance to the Error state.
    fn check(&mut self, call: Call3) -> Checked<()> {
        let interface = self.inner.interface();
        let state = self.state();
        if call.legal(interface, state) {
            return Ok(());
        }
        let message = if !call.serves_interface(interface) {
            format!(
                "Illegal call sequence: not a function of {} instances",
                interface.name()
            )
        } else {
            format!("Illegal call sequence: not allowed in state {state:?}")
        };
        Err(self.inner.refuse(call.name(), Status::Error, &message))
    }

    /// Reports a bad argument of `call`, after the call-sequence check.
    pub fn argument_error(&mut self, call: Call3, message: &str) -> Status {
        if let Err(s) = self.check(call) {
            return s;
        }
        self.inner.refuse(call.name(), Status::Error, message)
    }

    /// Checks `call`, then refuses it: what the FMU does not provide.
    fn not_provided(&mut self, call: Call3, why: &str) -> Status {
        self.argument_error(call, &format!("not provided by this FMU: {why}"))
    }

    /// Enters the Fatal state after a panic was caught in `call`.
    pub fn fatal(&mut self, call: Call3, message: &str) {
        self.inner.fatal_in(call.name(), message);
    }

    fn same_len(&mut self, call: Call3, nvr: usize, n_values: usize) -> Checked<()> {
        if nvr == n_values {
            return Ok(());
        }
        Err(self.inner.refuse(
            call.name(),
            Status::Error,
            &format!(
                "nValues is {n_values} but the {nvr} value references name {nvr} scalar \
                 values (every variable of this FMU is a scalar)"
            ),
        ))
    }

    // ---- common functions ----------------------------------------------

    /// fmi3FreeInstance: the call check; the caller drops the instance.
    pub fn free_instance(&mut self) -> Status {
        status_of(self.check(Call3::FreeInstance))
    }

    /// fmi3SetDebugLogging.
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> Status {
        match self.check(Call3::SetDebugLogging) {
            Ok(()) => self.inner.set_debug_logging(logging_on, categories),
            Err(s) => s,
        }
    }

    /// fmi3EnterInitializationMode: the experiment (fmi2SetupExperiment's
    /// checks) and Initialization Mode.
    pub fn enter_initialization_mode(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        if let Err(s) = self.check(Call3::EnterInitializationMode) {
            return s;
        }
        let s = self
            .inner
            .setup_experiment(tolerance, start_time, stop_time);
        if failed(s) {
            return s;
        }
        self.inner.enter_initialization_mode()
    }

    /// fmi3ExitInitializationMode: builds the model; Step Mode
    /// (Co-Simulation) or Event Mode (Model Exchange).
    pub fn exit_initialization_mode(&mut self) -> Status {
        match self.check(Call3::ExitInitializationMode) {
            Ok(()) => self.inner.exit_initialization_mode(),
            Err(s) => s,
        }
    }

    /// fmi3EnterEventMode (Model Exchange).
    pub fn enter_event_mode(&mut self) -> Status {
        match self.check(Call3::EnterEventMode) {
            Ok(()) => self.inner.enter_event_mode(),
            Err(s) => s,
        }
    }

    /// fmi3Terminate.
    pub fn terminate(&mut self) -> Status {
        match self.check(Call3::Terminate) {
            Ok(()) => self.inner.terminate(),
            Err(s) => s,
        }
    }

    /// fmi3Reset: as after instantiation.
    pub fn reset(&mut self) -> Status {
        match self.check(Call3::Reset) {
            Ok(()) => self.inner.reset(),
            Err(s) => s,
        }
    }

    // ---- variables -------------------------------------------------------

    /// fmi3GetFloat64: the table's Real variables and the independent
    /// variable `time`.
    pub fn get_float64(&mut self, vrs: &[ValueReference], out: &mut [f64]) -> Status {
        const CALL: Call3 = Call3::GetFloat64;
        if let Err(s) = self
            .check(CALL)
            .and_then(|()| self.same_len(CALL, vrs.len(), out.len()))
        {
            return s;
        }
        let time = time_vr::<S>();
        if !vrs.contains(&time) {
            return self.inner.get_real(vrs, out);
        }
        let others: Vec<ValueReference> = vrs.iter().copied().filter(|&vr| vr != time).collect();
        let mut values = vec![0.0; others.len()];
        let s = self.inner.get_real(&others, &mut values);
        if failed(s) {
            return s;
        }
        let mut values = values.into_iter();
        let t = self.inner.time();
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            *o = if vr == time {
                t
            } else {
                values.next().unwrap_or(f64::NAN)
            };
        }
        s
    }

    /// fmi3GetInt32.
    pub fn get_int32(&mut self, vrs: &[ValueReference], out: &mut [i32]) -> Status {
        const CALL: Call3 = Call3::GetInt32;
        match self
            .check(CALL)
            .and_then(|()| self.same_len(CALL, vrs.len(), out.len()))
        {
            Ok(()) => self.inner.get_integer(vrs, out),
            Err(s) => s,
        }
    }

    /// fmi3GetBoolean.
    pub fn get_boolean(&mut self, vrs: &[ValueReference], out: &mut [bool]) -> Status {
        const CALL: Call3 = Call3::GetBoolean;
        match self
            .check(CALL)
            .and_then(|()| self.same_len(CALL, vrs.len(), out.len()))
        {
            Ok(()) => self.inner.get_boolean(vrs, out),
            Err(s) => s,
        }
    }

    /// fmi3GetString: the strings stay valid until the next call.
    pub fn get_string(&mut self, vrs: &[ValueReference], n_values: usize) -> Checked<&[CString]> {
        const CALL: Call3 = Call3::GetString;
        self.check(CALL)?;
        self.same_len(CALL, vrs.len(), n_values)?;
        self.inner.get_string(vrs)
    }

    fn refuse_time(&mut self, call: Call3, vrs: &[ValueReference]) -> Checked<()> {
        if vrs.contains(&time_vr::<S>()) {
            return Err(self.inner.refuse(
                call.name(),
                Status::Error,
                &format!(
                    "cannot set \"time\" (value reference {}): it is the independent \
                     variable, set by fmi3EnterInitializationMode, fmi3DoStep and fmi3SetTime",
                    time_vr::<S>()
                ),
            ));
        }
        Ok(())
    }

    /// fmi3SetFloat64.
    pub fn set_float64(&mut self, vrs: &[ValueReference], values: &[f64]) -> Status {
        const CALL: Call3 = Call3::SetFloat64;
        match self
            .check(CALL)
            .and_then(|()| self.same_len(CALL, vrs.len(), values.len()))
            .and_then(|()| self.refuse_time(CALL, vrs))
        {
            Ok(()) => self.inner.set_real(vrs, values),
            Err(s) => s,
        }
    }

    /// fmi3SetInt32.
    pub fn set_int32(&mut self, vrs: &[ValueReference], values: &[i32]) -> Status {
        const CALL: Call3 = Call3::SetInt32;
        match self
            .check(CALL)
            .and_then(|()| self.same_len(CALL, vrs.len(), values.len()))
            .and_then(|()| self.refuse_time(CALL, vrs))
        {
            Ok(()) => self.inner.set_integer(vrs, values),
            Err(s) => s,
        }
    }

    /// fmi3SetBoolean.
    pub fn set_boolean(&mut self, vrs: &[ValueReference], values: &[bool]) -> Status {
        const CALL: Call3 = Call3::SetBoolean;
        match self
            .check(CALL)
            .and_then(|()| self.same_len(CALL, vrs.len(), values.len()))
            .and_then(|()| self.refuse_time(CALL, vrs))
        {
            Ok(()) => self.inner.set_boolean(vrs, values),
            Err(s) => s,
        }
    }

    /// fmi3SetString.
    pub fn set_string(&mut self, vrs: &[ValueReference], values: &[&str]) -> Status {
        const CALL: Call3 = Call3::SetString;
        match self
            .check(CALL)
            .and_then(|()| self.same_len(CALL, vrs.len(), values.len()))
            .and_then(|()| self.refuse_time(CALL, vrs))
        {
            Ok(()) => self.inner.set_string(vrs, values),
            Err(s) => s,
        }
    }

    /// A get or set of a type no variable of this FMU has (`type_name`,
    /// the FMI 3.0 name: Float32, Int8, ..., Binary, Clock): fmi3OK for no
    /// value references, else fmi3Error naming what the first one is.
    pub fn absent_type(
        &mut self,
        call: Call3,
        type_name: &str,
        vrs: &[ValueReference],
        n_values: usize,
    ) -> Status {
        if let Err(s) = self.check(call) {
            return s;
        }
        if vrs.is_empty() && n_values == 0 {
            return Status::Ok;
        }
        let vars = S::info().variables;
        let message = match vrs.first() {
            None => format!("nValues is {n_values} but there are no value references"),
            Some(&vr) if vr == time_vr::<S>() => format!(
                "variable \"time\" (value reference {vr}) is of type Float64, not {type_name}"
            ),
            Some(&vr) => match vr
                .checked_sub(super::VR_BASE)
                .and_then(|k| vars.get(k as usize))
            {
                Some(v) => format!(
                    "variable \"{}\" (value reference {vr}) is of type {}, not {type_name} \
                     (this FMU has no {type_name} variables)",
                    v.name,
                    fmi3_type_name(v.var_type)
                ),
                None => {
                    format!("unknown value reference {vr} (this FMU has no {type_name} variables)")
                }
            },
        };
        self.inner.refuse(call.name(), Status::Error, &message)
    }

    /// fmi3GetNumberOfVariableDependencies, fmi3GetVariableDependencies.
    pub fn variable_dependencies(&mut self, call: Call3) -> Status {
        self.not_provided(
            call,
            "the dependencies of the outputs, derivatives and initial unknowns are \
             in modelDescription.xml's ModelStructure",
        )
    }

    // ---- FMU states ------------------------------------------------------

    /// fmi3GetFMUState.
    pub fn get_fmu_state(&mut self) -> Checked<Snapshot<S>> {
        self.check(Call3::GetFMUState)?;
        self.inner.get_fmu_state()
    }

    /// fmi3SetFMUState.
    pub fn set_fmu_state(&mut self, snapshot: &Snapshot<S>) -> Status {
        match self.check(Call3::SetFMUState) {
            Ok(()) => self.inner.set_fmu_state(snapshot),
            Err(s) => s,
        }
    }

    /// fmi3FreeFMUState: the call check; the caller drops the state.
    pub fn free_fmu_state(&mut self) -> Status {
        match self.check(Call3::FreeFMUState) {
            Ok(()) => self.inner.free_fmu_state(),
            Err(s) => s,
        }
    }

    /// fmi3SerializedFMUStateSize.
    pub fn serialized_fmu_state_size(&mut self, snapshot: &Snapshot<S>) -> Checked<usize> {
        self.check(Call3::SerializedFMUStateSize)?;
        self.inner.serialized_fmu_state_size(snapshot)
    }

    /// fmi3SerializeFMUState.
    pub fn serialize_fmu_state(&mut self, snapshot: &Snapshot<S>, out: &mut [u8]) -> Status {
        match self.check(Call3::SerializeFMUState) {
            Ok(()) => self.inner.serialize_fmu_state(snapshot, out),
            Err(s) => s,
        }
    }

    /// fmi3DeserializeFMUState.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Checked<Snapshot<S>> {
        self.check(Call3::DeserializeFMUState)?;
        self.inner.deserialize_fmu_state(bytes)
    }

    // ---- what is not provided -------------------------------------------

    /// fmi3GetDirectionalDerivative: `sensitivity = J seed`, the FMI 2.0
    /// instance's directional derivative (the same unknowns and knowns,
    /// checks and model, [`Slave::directional_derivative`]), after the FMI
    /// 3.0 state check. Every variable is a scalar, so nSeed must equal
    /// nKnowns and nSensitivity nUnknowns. Not provided (fmi3Error) for a
    /// model without [`Slave::PROVIDES_DIRECTIONAL_DERIVATIVE`].
    pub fn get_directional_derivative(
        &mut self,
        unknowns: &[ValueReference],
        knowns: &[ValueReference],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Status {
        const CALL: Call3 = Call3::GetDirectionalDerivative;
        if !S::PROVIDES_DIRECTIONAL_DERIVATIVE {
            return self.not_provided(
                CALL,
                "providesDirectionalDerivative is false in modelDescription.xml",
            );
        }
        if let Err(s) = self.check(CALL) {
            return s;
        }
        for (what, n, of, m) in [
            ("nSeed", seed.len(), "nKnowns", knowns.len()),
            (
                "nSensitivity",
                sensitivity.len(),
                "nUnknowns",
                unknowns.len(),
            ),
        ] {
            if n != m {
                return self.argument_error(
                    CALL,
                    &format!(
                        "{what} is {n} but {of} is {m} (every variable of this FMU is a scalar)"
                    ),
                );
            }
        }
        self.inner
            .get_directional_derivative(unknowns, knowns, seed, sensitivity)
    }

    /// fmi3GetAdjointDerivative.
    pub fn get_adjoint_derivative(&mut self) -> Status {
        self.not_provided(
            Call3::GetAdjointDerivative,
            "providesAdjointDerivatives is false in modelDescription.xml",
        )
    }

    /// fmi3EnterConfigurationMode.
    pub fn enter_configuration_mode(&mut self) -> Status {
        self.not_provided(
            Call3::EnterConfigurationMode,
            "it has no structural parameters, so no Configuration Mode",
        )
    }

    /// fmi3ExitConfigurationMode: never legal (Configuration Mode is never
    /// entered).
    pub fn exit_configuration_mode(&mut self) -> Status {
        status_of(self.check(Call3::ExitConfigurationMode))
    }

    /// The clock functions with value references (fmi3GetIntervalDecimal
    /// and the others): this FMU has no clocks.
    pub fn clock_call(&mut self, call: Call3, vrs: &[ValueReference]) -> Status {
        self.absent_type(call, "Clock", vrs, vrs.len())
    }

    /// fmi3EvaluateDiscreteStates.
    pub fn evaluate_discrete_states(&mut self) -> Status {
        self.not_provided(
            Call3::EvaluateDiscreteStates,
            "it has no clocks and no clocked partitions to evaluate",
        )
    }

    /// fmi3EnterStepMode: never legal (a Co-Simulation instance never
    /// enters Event Mode).
    pub fn enter_step_mode(&mut self) -> Status {
        status_of(self.check(Call3::EnterStepMode))
    }

    /// fmi3ActivateModelPartition: never legal (no Scheduled Execution).
    pub fn activate_model_partition(&mut self) -> Status {
        status_of(self.check(Call3::ActivateModelPartition))
    }

    /// fmi3GetOutputDerivatives.
    pub fn get_output_derivatives(&mut self) -> Status {
        match self.check(Call3::GetOutputDerivatives) {
            Ok(()) => self.inner.get_real_output_derivatives(),
            Err(s) => s,
        }
    }

    // ---- Co-Simulation ---------------------------------------------------

    /// fmi3DoStep: fmi2DoStep's work; the report is filled in for fmi3OK
    /// and fmi3Discard (then the last successful time is where the
    /// instance still is: a step is atomic).
    pub fn do_step(&mut self, t: f64, h: f64, no_set_prior: bool) -> (Status, Option<StepReport>) {
        if let Err(s) = self.check(Call3::DoStep) {
            return (s, None);
        }
        let s = self.inner.do_step(t, h, no_set_prior);
        if failed(s) {
            return (s, None);
        }
        let report = StepReport {
            event_handling_needed: false,
            terminate_simulation: false,
            early_return: false,
            last_successful_time: self.inner.last_successful_time(),
        };
        (s, Some(report))
    }

    // ---- Model Exchange --------------------------------------------------

    /// fmi3UpdateDiscreteStates: fmi2NewDiscreteStates' work.
    pub fn update_discrete_states(&mut self) -> Checked<EventUpdate> {
        self.check(Call3::UpdateDiscreteStates)?;
        self.inner.new_discrete_states()
    }

    /// fmi3EnterContinuousTimeMode.
    pub fn enter_continuous_time_mode(&mut self) -> Status {
        match self.check(Call3::EnterContinuousTimeMode) {
            Ok(()) => self.inner.enter_continuous_time_mode(),
            Err(s) => s,
        }
    }

    /// fmi3CompletedIntegratorStep.
    pub fn completed_integrator_step(&mut self, no_set_prior: bool) -> Checked<CompletedStep> {
        self.check(Call3::CompletedIntegratorStep)?;
        self.inner.completed_integrator_step(no_set_prior)
    }

    /// fmi3SetTime.
    pub fn set_time(&mut self, t: f64) -> Status {
        match self.check(Call3::SetTime) {
            Ok(()) => self.inner.set_time(t),
            Err(s) => s,
        }
    }

    /// fmi3SetContinuousStates.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        match self.check(Call3::SetContinuousStates) {
            Ok(()) => self.inner.set_continuous_states(x),
            Err(s) => s,
        }
    }

    /// fmi3GetContinuousStateDerivatives.
    pub fn get_continuous_state_derivatives(&mut self, out: &mut [f64]) -> Status {
        match self.check(Call3::GetContinuousStateDerivatives) {
            Ok(()) => self.inner.get_derivatives(out),
            Err(s) => s,
        }
    }

    /// fmi3GetEventIndicators.
    pub fn get_event_indicators(&mut self, out: &mut [f64]) -> Status {
        match self.check(Call3::GetEventIndicators) {
            Ok(()) => self.inner.get_event_indicators(out),
            Err(s) => s,
        }
    }

    /// fmi3GetContinuousStates.
    pub fn get_continuous_states(&mut self, out: &mut [f64]) -> Status {
        match self.check(Call3::GetContinuousStates) {
            Ok(()) => self.inner.get_continuous_states(out),
            Err(s) => s,
        }
    }

    /// fmi3GetNominalsOfContinuousStates.
    pub fn get_nominals_of_continuous_states(&mut self, out: &mut [f64]) -> Status {
        match self.check(Call3::GetNominalsOfContinuousStates) {
            Ok(()) => self.inner.get_nominals_of_continuous_states(out),
            Err(s) => s,
        }
    }

    /// fmi3GetNumberOfEventIndicators.
    pub fn number_of_event_indicators(&mut self) -> Checked<usize> {
        self.check(Call3::GetNumberOfEventIndicators)?;
        Ok(S::MODEL_EXCHANGE.map_or(0, |h| h.info.number_of_event_indicators))
    }

    /// fmi3GetNumberOfContinuousStates.
    pub fn number_of_continuous_states(&mut self) -> Checked<usize> {
        self.check(Call3::GetNumberOfContinuousStates)?;
        Ok(number_of_states(S::info()))
    }
}
