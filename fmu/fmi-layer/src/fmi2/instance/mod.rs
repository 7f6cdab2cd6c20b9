//! One FMU instance behind the C API, in safe Rust: [`Instance<S>`].
//!
//! Every public method is one FMI 2.0 function. It checks the call against
//! the state table ([`machine`](super::machine)), validates its arguments,
//! does the work, logs why it failed if it did, moves the state machine and
//! returns the FMI status. The C wrappers in [`ffi`](super::ffi) only turn
//! pointers into slices and strings and call these methods.
//!
//! Choices the standard leaves open, made here:
//! - **Communication time.** fmi2DoStep accepts `currentCommunicationPoint`
//!   when it equals the instance's time within [`TIME_TOLERANCE_ULPS`] units
//!   in the last place of the largest of |time|, |currentCommunicationPoint|,
//!   |startTime| and h (importers that compute `t = t0 + n h` instead of
//!   summing `t += h` differ by a few ulps). After a successful step the
//!   instance's time is `currentCommunicationPoint + h`, so the difference
//!   never accumulates. The stop time, when defined, is checked with the same
//!   tolerance.
//! - **Input derivatives.** A derivative set by fmi2SetRealInputDerivatives
//!   holds until it is set again or until the next fmi2DoStep completes
//!   successfully; then it returns to 0 (so a stale slope is never
//!   extrapolated over a step the importer did not describe). fmi2SetReal of
//!   the input leaves its derivative alone (FMI 2.0 section 4.2.1 sets the
//!   derivatives after the values).
//! - **Status queries.** fmi2DoStep never returns fmi2Pending, so no step is
//!   ever in progress: fmi2CancelStep is always an illegal call (it is legal
//!   only in stepInProgress); fmi2GetStatus(fmi2DoStepStatus) answers the
//!   status of the last completed fmi2DoStep (fmi2OK, or fmi2Discard in
//!   StepFailed); fmi2GetStringStatus(fmi2PendingStatus) answers a fixed
//!   text saying so; fmi2GetBooleanStatus(fmi2Terminated) answers fmi2False
//!   (the model never asks to end the simulation early). A status kind that
//!   the standard does not define for a type returns fmi2Discard, as FMI 2.0
//!   section 4.2.3 says for "a status that cannot be retrieved".
//! - **Calculated values in Initialization mode.** A get of a variable with
//!   initial calculated (or approx) in Initialization mode runs
//!   [`Slave::initialize`] on a copy of the values and answers from it; the
//!   copy is kept until the next set call.
//! - **Errors.** Any call that returns fmi2Error moves the instance to the
//!   Error state (FMI 2.0 section 2.1.3: "the simulation cannot be
//!   continued"); from there the get functions, the FMU-state functions
//!   (to restore a state saved earlier, as section 2.1.3 suggests),
//!   fmi2SetDebugLogging, fmi2Reset and fmi2FreeInstance remain. A set call
//!   is all-or-nothing: if one value is rejected, none is applied.
//! - **Memory callbacks** are never called (canNotUseMemoryManagementFunctions).
//!
//! - **Model Exchange** (an instance created with fmi2ModelExchange, for a
//!   model that implements [`ModelExchange`](crate::model_exchange::ModelExchange)):
//!   fmi2ExitInitializationMode builds the model and enters Event mode;
//!   from then on the time is the one of the last fmi2SetTime (any finite
//!   time is accepted: an integrator may step back after a rejected step)
//!   and the states the ones of the last fmi2SetContinuousStates. A get of
//!   a variable answers for the current time, states and inputs: the
//!   model's [`outputs`](crate::model_exchange::ModelExchange::outputs)
//!   runs on a copy of the values when any of them changed since the last
//!   get, and the copy answers until the next change (so a get changes no
//!   saved FMU state). fmi2GetDerivatives, fmi2GetEventIndicators and
//!   fmi2GetNominalsOfContinuousStates answer only once every value is
//!   computed and finite (else fmi2Discard for a derivative or indicator
//!   the model cannot evaluate there, fmi2Error for a nominal that is not
//!   positive), and leave the importer's array as it was when they fail.
//!   fmi2SetReal in Continuous-time mode accepts continuous inputs only,
//!   fmi2SetInteger, fmi2SetBoolean and fmi2SetString only Event mode
//!   (FMI 2.0.4 section 3.2.3). A Model Exchange call that returns
//!   fmi2Discard leaves the state machine where it was.
//!
//! The methods are split by interface, as the standard groups the
//! functions: this file holds instantiation, the frame of every call and
//! the common functions (setup, initialization, terminate, reset, debug
//! logging); `get_set.rs` the variable access, `fmu_states.rs` the FMU
//! states, `co_simulation.rs` the derivatives, fmi2DoStep and the status
//! queries, `model_exchange.rs` the Model Exchange functions.

use std::ffi::{CStr, CString};

use fmi_sys::fmi2::{
    fmi2StatusKind, fmi2StatusKind_fmi2DoStepStatus, fmi2StatusKind_fmi2LastSuccessfulTime,
    fmi2StatusKind_fmi2PendingStatus, fmi2StatusKind_fmi2Terminated, fmi2Type,
    fmi2Type_fmi2CoSimulation, fmi2Type_fmi2ModelExchange,
};

use super::machine::{Call, State};
use super::snapshot::{Snapshot, guid_hash};
use crate::guid::guid_of;
use crate::interface::Interface;
use crate::logging::{CALLS, LogSink, Logger, Status, c_string};
use crate::model_exchange::{CompletedStep, EventUpdate, ModelExchangeHooks, number_of_states};
use crate::slave::{Slave, StepError, Values};
use crate::variables::{Causality, Initial, ValueReference, VarType, Variability, Variable};

mod co_simulation;
mod fmi3;
mod fmu_states;
mod get_set;
mod model_exchange;

/// Tolerance of the communication-point check, in units in the last place
/// (f64::EPSILON relative) of the largest time involved; see the module
/// documentation.
pub const TIME_TOLERANCE_ULPS: f64 = 16.0;

/// The text of fmi2GetStringStatus(fmi2PendingStatus).
pub const PENDING_STATUS: &CStr =
    c"no asynchronous step is pending: fmi2DoStep never returns fmi2Pending";

/// Why a call failed: the status to return and the message to log.
#[derive(Debug)]
struct Fault {
    status: Status,
    message: String,
}

impl Fault {
    fn error(message: impl Into<String>) -> Self {
        Fault {
            status: Status::Error,
            message: message.into(),
        }
    }

    fn discard(message: impl Into<String>) -> Self {
        Fault {
            status: Status::Discard,
            message: message.into(),
        }
    }
}

type Outcome<T> = Result<T, Fault>;

/// The arguments of fmi2Instantiate, already turned into Rust strings
/// (`None` where the C pointer was NULL).
#[derive(Debug, Clone, Copy)]
pub struct InstantiateArgs<'a> {
    pub instance_name: Option<&'a str>,
    pub fmu_type: fmi2Type,
    pub guid: Option<&'a str>,
    pub resource_location: Option<&'a str>,
    pub visible: bool,
    pub logging_on: bool,
}

/// An instance of the FMU for model `S`.
pub struct Instance<S: Slave> {
    logger: Logger,
    resource_location: Option<String>,
    guid_hash: u32,
    /// Co-Simulation or Model Exchange, for the instance's life.
    interface: Interface,
    state: State,
    values: Values,
    slave: Option<S>,
    time: f64,
    start_time: f64,
    tolerance: Option<f64>,
    stop_time: Option<f64>,
    last_successful_time: f64,
    last_step_status: Status,
    /// Whether any input derivative may be non-zero.
    derivatives_set: bool,
    /// Values computed by `S::initialize` for gets in Initialization mode.
    init_cache: Option<Values>,
    /// The strings returned by the last fmi2GetString.
    strings: Vec<CString>,
    /// Model Exchange: the model built on `init_cache` in Initialization
    /// mode, for fmi2GetContinuousStates and fmi2GetEventIndicators there
    /// (boxed: a Co-Simulation instance, which never builds it, stays small).
    init_model: Option<Box<S>>,
    /// Model Exchange: the values computed by the model's outputs at the
    /// current time, states and inputs (valid while `derived_valid`).
    derived: Option<Values>,
    derived_valid: bool,
    /// Model Exchange: scratch space of the vector calls (no allocation
    /// per call once it has grown).
    scratch: Vec<f64>,
    /// The number of continuous states of the table (nx).
    nx: usize,
    /// The importer's value reference of the table's variable k is
    /// `k + vr_base`: 0 in FMI 2.0, [`crate::fmi3::VR_BASE`] in FMI 3.0.
    /// Every value reference the importer passes is mapped back to the
    /// table's at the entry of the call ([`Instance::table_vr`]), and every
    /// message names the importer's.
    vr_base: ValueReference,
}

impl<S: Slave> std::fmt::Debug for Instance<S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance")
            .field("name", &self.logger.instance_name())
            .field("state", &self.state)
            .field("time", &self.time)
            .finish_non_exhaustive()
    }
}

fn describe_type(t: fmi2Type) -> String {
    #[allow(non_upper_case_globals)]
    match t {
        fmi2Type_fmi2ModelExchange => "fmi2ModelExchange".into(),
        fmi2Type_fmi2CoSimulation => "fmi2CoSimulation".into(),
        other => format!("{other} (not an fmi2Type)"),
    }
}

fn same_len(what: &str, a: usize, b: usize) -> Outcome<()> {
    if a == b {
        Ok(())
    } else {
        Err(Fault::error(format!(
            "{what}: {a} value references but {b} values"
        )))
    }
}

impl<S: Slave> Instance<S> {
    /// fmi2Instantiate: checks the arguments (instance name present and not
    /// empty, fmuType fmi2CoSimulation, or fmi2ModelExchange for a model
    /// that sets [`Slave::MODEL_EXCHANGE`], GUID equal to the model's) and
    /// creates the instance, or logs why not (if a sink is given) and
    /// returns `None`. Without a sink (NULL functions or logger) it returns
    /// `None` without a word: FMI 2.0 requires the logger.
    pub fn instantiate(args: InstantiateArgs<'_>, sink: Option<Box<dyn LogSink>>) -> Option<Self> {
        let info = S::info();
        let sink = sink?;
        let name = args.instance_name.unwrap_or("");
        let logger = Logger::new(name, info.log_categories, Some(sink), args.logging_on);
        let fail = |message: String| {
            logger.log(
                Status::Error,
                Status::Error.category(),
                &format!("fmi2Instantiate: {message}"),
            );
            None
        };
        let expected = guid_of::<S>();
        match args.instance_name {
            None => return fail("instanceName is NULL".into()),
            Some("") => return fail("instanceName is empty".into()),
            Some(_) => {}
        }
        #[allow(non_upper_case_globals)]
        let interface = match args.fmu_type {
            fmi2Type_fmi2CoSimulation => Interface::CoSimulation,
            fmi2Type_fmi2ModelExchange if S::MODEL_EXCHANGE.is_some() => Interface::ModelExchange,
            other if S::MODEL_EXCHANGE.is_some() => {
                return fail(format!(
                    "fmuType is {}, but {} offers fmi2ModelExchange and fmi2CoSimulation only",
                    describe_type(other),
                    info.model_identifier
                ));
            }
            other => {
                return fail(format!(
                    "fmuType is {}, but {} is a Co-Simulation FMU only (fmi2CoSimulation)",
                    describe_type(other),
                    info.model_identifier
                ));
            }
        };
        match args.guid {
            None => return fail(format!("fmuGUID is NULL (expected {expected})")),
            Some(g) if g != expected => {
                return fail(format!(
                    "fmuGUID {g} does not match this binary's {expected}: \
                     modelDescription.xml and binary are from different builds"
                ));
            }
            Some(_) => {}
        }
        let instance =
            Instance::new_unchecked(logger, args.resource_location, &expected, interface);
        instance.trace(|| {
            format!(
                "fmi2Instantiate(instanceName=\"{name}\", fmuType={}, fmuGUID=\"{expected}\", \
                 fmuResourceLocation={}, visible={}, loggingOn={})",
                describe_type(args.fmu_type),
                args.resource_location
                    .map_or_else(|| "NULL".to_owned(), |uri| format!("\"{uri}\"")),
                args.visible,
                args.logging_on
            )
        });
        Some(instance)
    }

    /// A Co-Simulation instance for use from Rust (tests, other importers
    /// in-process): like a successful fmi2Instantiate.
    pub fn new(instance_name: &str, sink: Box<dyn LogSink>, logging_on: bool) -> Self {
        let info = S::info();
        let logger = Logger::new(instance_name, info.log_categories, Some(sink), logging_on);
        Instance::new_unchecked(logger, None, &guid_of::<S>(), Interface::CoSimulation)
    }

    /// A Model Exchange instance for use from Rust, like a successful
    /// fmi2Instantiate with fmi2ModelExchange; `None` for a model that does
    /// not offer Model Exchange.
    pub fn new_model_exchange(
        instance_name: &str,
        sink: Box<dyn LogSink>,
        logging_on: bool,
    ) -> Option<Self> {
        S::MODEL_EXCHANGE?;
        let info = S::info();
        let logger = Logger::new(instance_name, info.log_categories, Some(sink), logging_on);
        Some(Instance::new_unchecked(
            logger,
            None,
            &guid_of::<S>(),
            Interface::ModelExchange,
        ))
    }

    fn new_unchecked(
        logger: Logger,
        resource_location: Option<&str>,
        guid: &str,
        interface: Interface,
    ) -> Self {
        Instance {
            logger,
            resource_location: resource_location.map(str::to_owned),
            guid_hash: guid_hash(guid),
            interface,
            state: State::Instantiated,
            values: Values::at_start(S::info()),
            slave: None,
            time: 0.0,
            start_time: 0.0,
            tolerance: None,
            stop_time: None,
            last_successful_time: 0.0,
            last_step_status: Status::Ok,
            derivatives_set: false,
            init_cache: None,
            strings: Vec::new(),
            init_model: None,
            derived: None,
            derived_valid: false,
            scratch: Vec::new(),
            nx: number_of_states(S::info()),
            vr_base: 0,
        }
    }

    // ---- accessors -------------------------------------------------------

    /// The state-machine state.
    pub fn state(&self) -> State {
        self.state
    }

    /// Co-Simulation or Model Exchange.
    pub fn interface(&self) -> Interface {
        self.interface
    }

    /// The instance's communication time.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The current values of all variables.
    pub fn values(&self) -> &Values {
        &self.values
    }

    /// The model, once fmi2ExitInitializationMode has built it.
    pub fn slave(&self) -> Option<&S> {
        self.slave.as_ref()
    }

    /// The instance name given at instantiation.
    pub fn instance_name(&self) -> &CStr {
        self.logger.instance_name()
    }

    /// fmuResourceLocation as given (a URI that may name no existing folder).
    pub fn resource_location(&self) -> Option<&str> {
        self.resource_location.as_deref()
    }

    /// The tolerance and stop time of fmi2SetupExperiment.
    pub fn experiment(&self) -> (Option<f64>, f64, Option<f64>) {
        (self.tolerance, self.start_time, self.stop_time)
    }

    // ---- the frame of every call ----------------------------------------

    /// Logs a call trace under `logCalls` if that is enabled; `message` is
    /// only formatted then.
    pub fn trace(&self, message: impl FnOnce() -> String) {
        if self.logger.enabled(CALLS) {
            self.logger.log(Status::Ok, CALLS, &message());
        }
    }

    fn log_fault(&self, call: Call, status: Status, message: &str) {
        self.logger.log(
            status,
            status.category(),
            &format!("{}: {message}", call.name()),
        );
    }

    /// Checks `call` against the state table, runs `f`, and on failure logs
    /// the reason and moves the state machine (Error on fmi2Error).
    fn run<T>(&mut self, call: Call, f: impl FnOnce(&mut Self) -> Outcome<T>) -> Result<T, Status> {
        if !call.legal(self.interface, self.state) {
            let message = if !call.serves_interface(self.interface) {
                let other = match self.interface {
                    Interface::CoSimulation => Interface::ModelExchange,
                    Interface::ModelExchange => Interface::CoSimulation,
                };
                format!(
                    "Illegal call sequence: a {} function, and this is a {} instance",
                    other.name(),
                    self.interface.name()
                )
            } else {
                let hint = if call == Call::CancelStep {
                    " (no step is ever pending: fmi2DoStep never returns fmi2Pending)"
                } else {
                    ""
                };
                format!(
                    "Illegal call sequence: not allowed in state {:?}{hint}",
                    self.state
                )
            };
            self.log_fault(call, Status::Error, &message);
            if self.state != State::Fatal {
                self.state = State::Error;
            }
            return Err(Status::Error);
        }
        f(self).map_err(|fault| {
            self.log_fault(call, fault.status, &fault.message);
            match fault.status {
                Status::Error if self.state != State::Fatal => self.state = State::Error,
                Status::Fatal => self.state = State::Fatal,
                _ => {}
            }
            fault.status
        })
    }

    fn status(r: Result<(), Status>) -> Status {
        match r {
            Ok(()) => Status::Ok,
            Err(s) => s,
        }
    }

    /// Reports a bad argument of `call` (a NULL pointer, a string that is not
    /// UTF-8, a buffer too small), after the call-sequence check.
    pub fn argument_error(&mut self, call: Call, message: &str) -> Status {
        Self::status(self.run(call, |_| Err(Fault::error(message))))
    }

    /// Enters the Fatal state after a panic was caught in `call`, logging it.
    pub fn fatal(&mut self, call: Call, message: &str) {
        self.state = State::Fatal;
        self.log_fault(call, Status::Fatal, message);
    }

    /// fmi2FreeInstance: only the call check and a trace; the caller drops
    /// the instance if the result is fmi2OK.
    pub fn free_instance(&mut self) -> Status {
        Self::status(self.run(Call::FreeInstance, |_| Ok(())))
    }

    // ---- common functions ------------------------------------------------

    /// fmi2SetDebugLogging.
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> Status {
        Self::status(self.run(Call::SetDebugLogging, |i| {
            #[cfg(feature = "panic-probe")]
            if categories.contains(&"panicProbe") {
                panic!("panic probe: a test asked for a panic inside the boundary");
            }
            i.logger
                .set_debug_logging(logging_on, categories)
                .map_err(Fault::error)
        }))
    }

    /// fmi2SetupExperiment.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        Self::status(self.run(Call::SetupExperiment, |i| {
            if let Some(tol) = tolerance
                && !(tol.is_finite() && tol > 0.0)
            {
                return Err(Fault::error(format!(
                    "tolerance must be finite and > 0, got {tol:?}"
                )));
            }
            if !start_time.is_finite() {
                return Err(Fault::error(format!(
                    "startTime must be finite, got {start_time:?}"
                )));
            }
            if let Some(stop) = stop_time
                && !(stop.is_finite() && stop >= start_time)
            {
                return Err(Fault::error(format!(
                    "stopTime must be finite and >= startTime {start_time:?}, got {stop:?}"
                )));
            }
            i.tolerance = tolerance;
            i.start_time = start_time;
            i.stop_time = stop_time;
            i.time = start_time;
            i.last_successful_time = start_time;
            Ok(())
        }))
    }

    /// Forgets every value computed from the current ones (after any change
    /// of a value, the time, the states or the model).
    fn changed(&mut self) {
        self.init_cache = None;
        self.init_model = None;
        self.derived_valid = false;
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Status {
        Self::status(self.run(Call::EnterInitializationMode, |i| {
            i.time = i.start_time;
            i.changed();
            i.state = State::InitializationMode;
            Ok(())
        }))
    }

    /// fmi2ExitInitializationMode: builds the model with [`Slave::initialize`]
    /// and enters StepComplete (Co-Simulation) or Event mode (Model Exchange).
    pub fn exit_initialization_mode(&mut self) -> Status {
        Self::status(self.run(Call::ExitInitializationMode, |i| {
            let mut values = i.values.clone();
            let slave = S::initialize(&mut values, i.start_time)
                .map_err(|e| Fault::error(format!("the model could not be initialized: {e}")))?;
            i.values = values;
            i.slave = Some(slave);
            i.changed();
            i.time = i.start_time;
            i.last_successful_time = i.start_time;
            i.last_step_status = Status::Ok;
            i.state = match i.interface {
                Interface::CoSimulation => State::StepComplete,
                Interface::ModelExchange => State::EventMode,
            };
            Ok(())
        }))
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Status {
        Self::status(self.run(Call::Terminate, |i| {
            i.state = State::Terminated;
            Ok(())
        }))
    }

    /// fmi2Reset: every value back to its start value and the state to
    /// Instantiated, as after fmi2Instantiate; the instance name, resource
    /// location, logger and debug-logging settings stay.
    pub fn reset(&mut self) -> Status {
        Self::status(self.run(Call::Reset, |i| {
            i.state = State::Instantiated;
            i.values = Values::at_start(S::info());
            i.slave = None;
            i.time = 0.0;
            i.start_time = 0.0;
            i.tolerance = None;
            i.stop_time = None;
            i.last_successful_time = 0.0;
            i.last_step_status = Status::Ok;
            i.derivatives_set = false;
            i.changed();
            i.strings.clear();
            Ok(())
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{Lag, LagVar, Recorder, lag_exact};

    fn lag(rec: &Recorder) -> Instance<Lag> {
        Instance::new("safe", rec.sink(), false)
    }

    #[test]
    fn the_safe_api_runs_a_model_without_pointers() {
        let rec = Recorder::new();
        let mut i = lag(&rec);
        assert_eq!(i.set_real(&[LagVar::U.vr()], &[1.0]), Status::Ok);
        assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        assert_eq!(i.exit_initialization_mode(), Status::Ok);
        assert_eq!(i.do_step(0.0, 0.1, false), Status::Ok);
        let mut y = [0.0];
        assert_eq!(i.get_real(&[LagVar::Y.vr()], &mut y), Status::Ok);
        // One exact step of the lag from 0 with T = 0.5 (the start value).
        assert_eq!(y[0], lag_exact(0.0, 1.0, 0.0, 0.5, 0.1));
        assert_eq!(i.state(), State::StepComplete);
        assert!(rec.messages().is_empty());
    }

    #[test]
    fn mismatched_lengths_are_an_error() {
        let rec = Recorder::new();
        let mut i = lag(&rec);
        assert_eq!(i.set_real(&[0, 1], &[1.0]), Status::Error);
        assert!(rec.contains("2 value references but 1 values"));
        assert_eq!(i.state(), State::Error);
    }

    #[test]
    fn a_snapshot_survives_its_bytes() {
        let rec = Recorder::new();
        let mut i = lag(&rec);
        assert_eq!(i.setup_experiment(Some(1e-6), 0.0, Some(5.0)), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        assert_eq!(i.exit_initialization_mode(), Status::Ok);
        assert_eq!(i.do_step(0.0, 0.5, false), Status::Ok);
        let s = i.get_fmu_state().unwrap();
        let hash = guid_hash(&crate::guid::guid_of::<Lag>());
        let back = Snapshot::<Lag>::from_bytes(&s.to_bytes(hash), hash).unwrap();
        assert_eq!(back.values(), s.values());
        assert_eq!(back.state(), State::StepComplete);
        assert_eq!(back.time().to_bits(), s.time().to_bits());
        assert_eq!(i.experiment(), (Some(1e-6), 0.0, Some(5.0)));
        // Another GUID hash is refused.
        assert!(Snapshot::<Lag>::from_bytes(&s.to_bytes(hash), hash ^ 1).is_err());
    }

    #[test]
    fn fatal_leaves_only_freeing() {
        let rec = Recorder::new();
        let mut i = lag(&rec);
        i.fatal(Call::DoStep, "test");
        assert_eq!(i.state(), State::Fatal);
        assert_eq!(rec.messages()[0].status, Status::Fatal);
        assert_eq!(i.reset(), Status::Error);
        assert_eq!(
            i.state(),
            State::Fatal,
            "an illegal call does not leave Fatal"
        );
        assert_eq!(i.free_instance(), Status::Ok);
    }
}
