//! FMI 3.0 through the C ABI of `export_fmi3!` (instantiated here for the
//! layer's test model, the lag): the state machine, the array semantics,
//! fmi3DoStep's outputs, FMU states and Model Exchange.

use std::ffi::{CStr, CString, c_void};
use std::ptr;
use std::sync::Mutex;

use fmi_layer::fmi3::fmi3_vr;
use fmi_layer::fmi3::instance::time_vr;
use fmi_layer::fmi3::machine::{Call3, State3};
use fmi_layer::guid::guid_of;
use fmi_layer::testing::{Lag, LagVar, lag_exact};
use fmi_sys::fmi3::*;

mod exports {
    fmi_layer::export_fmi3!(fmi_layer::testing::Lag);
}
use exports::*;

const OK: fmi3Status = fmi3Status_fmi3OK;
const ERROR: fmi3Status = fmi3Status_fmi3Error;

/// The messages an instance logged: (status, category, message).
type Log = Mutex<Vec<(fmi3Status, String, String)>>;

unsafe extern "C" fn log_message(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    // SAFETY: env is the &Log given at instantiation; the strings are valid.
    let (log, category, message) = unsafe {
        (
            &*(env as *const Log),
            CStr::from_ptr(category).to_string_lossy().into_owned(),
            CStr::from_ptr(message).to_string_lossy().into_owned(),
        )
    };
    log.lock().unwrap().push((status, category, message));
}

struct Fmu {
    c: fmi3Instance,
    log: Box<Log>,
}

impl Fmu {
    fn new(me: bool) -> Fmu {
        let log: Box<Log> = Box::default();
        let token = CString::new(guid_of::<Lag>()).unwrap();
        let env = &*log as *const Log as *mut c_void;
        // SAFETY: valid strings; the log outlives the instance.
        let c = unsafe {
            if me {
                fmi3InstantiateModelExchange(
                    c"lag3".as_ptr(),
                    token.as_ptr(),
                    ptr::null(),
                    false,
                    false,
                    env,
                    Some(log_message),
                )
            } else {
                fmi3InstantiateCoSimulation(
                    c"lag3".as_ptr(),
                    token.as_ptr(),
                    ptr::null(),
                    false,
                    false,
                    false,
                    false,
                    ptr::null(),
                    0,
                    env,
                    Some(log_message),
                    None,
                )
            }
        };
        assert!(!c.is_null(), "{:?}", log.lock().unwrap());
        Fmu { c, log }
    }

    fn logged(&self, text: &str) -> bool {
        self.log
            .lock()
            .unwrap()
            .iter()
            .any(|(_, _, m)| m.contains(text))
    }

    fn init(&self, start: f64) {
        // SAFETY: a live instance.
        unsafe {
            assert_eq!(
                fmi3EnterInitializationMode(self.c, false, 0.0, start, false, 0.0),
                OK
            );
            assert_eq!(fmi3ExitInitializationMode(self.c), OK);
        }
    }

    fn get(&self, vr: u32) -> f64 {
        let mut x = [f64::NAN];
        // SAFETY: a live instance and arrays of one element.
        assert_eq!(
            unsafe { fmi3GetFloat64(self.c, &vr, 1, x.as_mut_ptr(), 1) },
            OK
        );
        x[0]
    }

    fn step(&self, t: f64, h: f64) -> (fmi3Status, [bool; 3], f64) {
        let (mut e, mut term, mut early, mut last) = (true, true, true, f64::NAN);
        // SAFETY: a live instance and valid outputs.
        let s = unsafe {
            fmi3DoStep(
                self.c, t, h, false, &mut e, &mut term, &mut early, &mut last,
            )
        };
        (s, [e, term, early], last)
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: a live instance, freed once.
        unsafe { fmi3FreeInstance(self.c) };
    }
}

// The FMI 3.0 value references: the table's plus one.
const U: u32 = fmi3_vr(LagVar::U.vr());
const Y: u32 = fmi3_vr(LagVar::Y.vr());

#[test]
fn the_version_is_3_0_and_every_function_is_exported() {
    // SAFETY: a static string.
    assert_eq!(unsafe { CStr::from_ptr(fmi3GetVersion()) }, c"3.0");
    assert_eq!(fmi_layer::fmi3::FMI3_FUNCTIONS.len(), 75);
    let mut names = fmi_layer::fmi3::FMI3_FUNCTIONS.to_vec();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), 75);
}

#[test]
fn a_co_simulation_step_is_the_fmi2_step_and_reports_its_outputs() {
    let f = Fmu::new(false);
    let u = 1.0;
    // SAFETY: a live instance.
    assert_eq!(unsafe { fmi3SetFloat64(f.c, &U, 1, &u, 1) }, OK);
    f.init(0.0);
    let (s, flags, last) = f.step(0.0, 0.1);
    assert_eq!(s, OK);
    assert_eq!(flags, [false, false, false]);
    assert_eq!(last, 0.1);
    assert_eq!(f.get(Y), lag_exact(0.0, 1.0, 0.0, 0.5, 0.1));
    // The independent variable answers the communication time.
    assert_eq!(f.get(time_vr::<Lag>()), 0.1);
    let t = 0.0;
    // SAFETY: a live instance.
    assert_eq!(
        unsafe { fmi3SetFloat64(f.c, &time_vr::<Lag>(), 1, &t, 1) },
        ERROR
    );
    assert!(f.logged("fmi3SetFloat64: cannot set \"time\""));
}

#[test]
fn value_references_are_the_tables_plus_one_and_messages_name_them() {
    let f = Fmu::new(false);
    let bad = f64::NAN;
    // SAFETY: a live instance.
    assert_eq!(unsafe { fmi3SetFloat64(f.c, &U, 1, &bad, 1) }, ERROR);
    assert!(f.logged(&format!("(value reference {U}) = NaN rejected")));
    assert_eq!(U, LagVar::U.vr() + 1);
    let g = Fmu::new(false);
    let zero = 0;
    let u = 1.0;
    // Below the table: FMI 3.0's first value reference is 1.
    // SAFETY: a live instance.
    assert_eq!(unsafe { fmi3SetFloat64(g.c, &zero, 1, &u, 1) }, ERROR);
    assert!(g.logged("unknown value reference 0"));
}

#[test]
fn wrong_state_calls_are_errors_named_by_their_fmi3_function() {
    let f = Fmu::new(false);
    let (s, _, _) = f.step(0.0, 0.1);
    assert_eq!(s, ERROR);
    assert!(f.logged("fmi3DoStep: Illegal call sequence: not allowed in state Instantiated"));
    // After an error: only gets, FMU states, reset and free.
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(
            fmi3EnterInitializationMode(f.c, false, 0.0, 0.0, false, 0.0),
            ERROR
        );
        assert_eq!(fmi3Reset(f.c), OK);
        assert_eq!(fmi3ExitInitializationMode(f.c), ERROR);
        assert!(f.logged("fmi3ExitInitializationMode: Illegal call sequence"));
        assert_eq!(fmi3Reset(f.c), OK);
        // A Model Exchange function on a Co-Simulation instance.
        assert_eq!(fmi3SetTime(f.c, 0.0), ERROR);
        assert!(f.logged("fmi3SetTime: Illegal call sequence: not a function of Co-Simulation"));
        assert_eq!(fmi3Reset(f.c), OK);
        // Refused where allowed, with a reason.
        assert_eq!(fmi3EnterConfigurationMode(f.c), ERROR);
        assert!(f.logged("fmi3EnterConfigurationMode: not provided by this FMU"));
        assert_eq!(fmi3Reset(f.c), OK);
        f.init(0.0);
        assert_eq!(fmi3Terminate(f.c), OK);
        let u = 1.0;
        assert_eq!(fmi3SetFloat64(f.c, &U, 1, &u, 1), ERROR);
        assert!(f.logged("fmi3SetFloat64: Illegal call sequence: not allowed in state Terminated"));
        // The work of an FMI 2.0 function logs under the FMI 3.0 name.
        assert!(!f.logged("fmi2"));
    }
}

#[test]
fn the_state_machine_follows_the_fmi3_states() {
    let rec = fmi_layer::testing::Recorder::new();
    let log = rec.sink();
    let mut i = fmi_layer::fmi3::instance::Instance3::<Lag>::new(
        "s",
        fmi_layer::interface::Interface::CoSimulation,
        log,
        false,
    )
    .unwrap();
    assert_eq!(i.state(), State3::Instantiated);
    i.enter_initialization_mode(None, 0.0, None);
    assert_eq!(i.state(), State3::InitializationMode);
    i.exit_initialization_mode();
    assert_eq!(i.state(), State3::StepMode);
    assert!(Call3::DoStep.allowed_in(State3::StepMode));
    i.terminate();
    assert_eq!(i.state(), State3::Terminated);
    assert_eq!(
        i.exit_initialization_mode(),
        fmi_layer::logging::Status::Error
    );
    assert_eq!(i.state(), State3::Error);
    assert!(rec.contains(
        "fmi3ExitInitializationMode: Illegal call sequence: not allowed in state Terminated"
    ));
}

#[test]
fn n_values_must_equal_the_number_of_scalars() {
    let f = Fmu::new(false);
    f.init(0.0);
    let mut x = [0.0; 2];
    // SAFETY: a live instance; x has 2 elements.
    assert_eq!(
        unsafe { fmi3GetFloat64(f.c, &Y, 1, x.as_mut_ptr(), 2) },
        ERROR
    );
    assert!(f.logged("nValues is 2 but the 1 value references"));
}

#[test]
fn types_without_variables_answer_no_references_and_refuse_any() {
    let f = Fmu::new(false);
    f.init(0.0);
    let mut b = [0i8; 1];
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(fmi3GetInt8(f.c, ptr::null(), 0, ptr::null_mut(), 0), OK);
        assert_eq!(fmi3GetInt8(f.c, &Y, 1, b.as_mut_ptr(), 1), ERROR);
    }
    assert!(f.logged("is of type Float64, not Int8"));
}

#[test]
fn an_fmu_state_round_trips_in_memory_and_through_its_bytes() {
    let f = Fmu::new(false);
    let u = 2.0;
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(fmi3SetFloat64(f.c, &U, 1, &u, 1), OK);
    }
    f.init(0.0);
    assert_eq!(f.step(0.0, 0.1).0, OK);
    let mut state: fmi3FMUState = ptr::null_mut();
    // SAFETY: a live instance and a NULL slot for a new state.
    unsafe { assert_eq!(fmi3GetFMUState(f.c, &mut state), OK) };
    assert_eq!(f.step(0.1, 0.1).0, OK);
    let y2 = f.get(Y);
    let mut size = 0usize;
    let mut bytes;
    // SAFETY: a live instance and state; buffers of the sizes given.
    unsafe {
        assert_eq!(fmi3SetFMUState(f.c, state), OK);
        assert_eq!(f.step(0.1, 0.1).0, OK);
        assert_eq!(f.get(Y).to_bits(), y2.to_bits());
        assert_eq!(fmi3SerializedFMUStateSize(f.c, state, &mut size), OK);
        bytes = vec![0u8; size];
        assert_eq!(
            fmi3SerializeFMUState(f.c, state, bytes.as_mut_ptr(), size),
            OK
        );
        assert_eq!(fmi3FreeFMUState(f.c, &mut state), OK);
        assert!(state.is_null());
    }
    // Into another instance.
    let g = Fmu::new(false);
    let mut back: fmi3FMUState = ptr::null_mut();
    // SAFETY: a live instance; the bytes of a state of this FMU.
    unsafe {
        assert_eq!(
            fmi3DeserializeFMUState(g.c, bytes.as_ptr(), size, &mut back),
            OK
        );
        assert_eq!(fmi3SetFMUState(g.c, back), OK);
        assert_eq!(g.step(0.1, 0.1).0, OK);
        assert_eq!(g.get(Y).to_bits(), y2.to_bits());
        // A truncated buffer is an error, never undefined behaviour.
        let mut other: fmi3FMUState = ptr::null_mut();
        assert_eq!(
            fmi3DeserializeFMUState(g.c, bytes.as_ptr(), size - 1, &mut other),
            ERROR
        );
        assert!(other.is_null());
        assert_eq!(fmi3FreeFMUState(g.c, &mut back), OK);
    }
}

#[test]
fn model_exchange_runs_its_event_and_continuous_time_modes() {
    let f = Fmu::new(true);
    f.init(0.0);
    let (mut need, mut term, mut nom, mut val, mut def, mut te) =
        (true, true, true, true, true, f64::NAN);
    let (mut nx, mut nz) = (99usize, 99usize);
    // SAFETY: a live instance and valid outputs.
    unsafe {
        assert_eq!(fmi3GetNumberOfContinuousStates(f.c, &mut nx), OK);
        assert_eq!(fmi3GetNumberOfEventIndicators(f.c, &mut nz), OK);
        assert_eq!((nx, nz), (1, 0));
        assert_eq!(
            fmi3UpdateDiscreteStates(
                f.c, &mut need, &mut term, &mut nom, &mut val, &mut def, &mut te
            ),
            OK
        );
        assert_eq!((need, term, def), (false, false, false));
        assert_eq!(fmi3EnterContinuousTimeMode(f.c), OK);
        assert_eq!(fmi3SetTime(f.c, 0.25), OK);
        let x = [1.0];
        assert_eq!(fmi3SetContinuousStates(f.c, x.as_ptr(), 1), OK);
        let mut dx = [f64::NAN];
        assert_eq!(
            fmi3GetContinuousStateDerivatives(f.c, dx.as_mut_ptr(), 1),
            OK
        );
        // dy/dt = (u - y) / T with u = 0, y = 1, T = 0.5.
        assert_eq!(dx[0], -2.0);
        assert_eq!(f.get(time_vr::<Lag>()), 0.25);
        let (mut enter, mut stop) = (true, true);
        assert_eq!(
            fmi3CompletedIntegratorStep(f.c, true, &mut enter, &mut stop),
            OK
        );
        assert_eq!((enter, stop), (false, false));
        assert_eq!(fmi3EnterEventMode(f.c), OK);
        assert_eq!(fmi3Terminate(f.c), OK);
        // A Co-Simulation function on a Model Exchange instance.
        assert_eq!(f.step(0.0, 0.1).0, ERROR);
    }
    assert!(f.logged("fmi3DoStep: Illegal call sequence: not a function of Model Exchange"));
}

#[test]
fn instantiation_checks_the_token_and_refuses_event_mode() {
    let log: Box<Log> = Box::default();
    let env = &*log as *const Log as *mut c_void;
    let good = CString::new(guid_of::<Lag>()).unwrap();
    // SAFETY: valid strings; the log outlives the calls.
    unsafe {
        let c = fmi3InstantiateCoSimulation(
            c"x".as_ptr(),
            c"{not-it}".as_ptr(),
            ptr::null(),
            false,
            false,
            false,
            false,
            ptr::null(),
            0,
            env,
            Some(log_message),
            None,
        );
        assert!(c.is_null());
        let c = fmi3InstantiateCoSimulation(
            c"x".as_ptr(),
            good.as_ptr(),
            ptr::null(),
            false,
            false,
            true,
            false,
            ptr::null(),
            0,
            env,
            Some(log_message),
            None,
        );
        assert!(c.is_null());
        // No logger is allowed in FMI 3.0.
        let c = fmi3InstantiateModelExchange(
            c"x".as_ptr(),
            good.as_ptr(),
            ptr::null(),
            false,
            false,
            ptr::null_mut(),
            None,
        );
        assert!(!c.is_null());
        fmi3FreeInstance(c);
    }
    let messages = log.lock().unwrap();
    assert!(
        messages[0]
            .2
            .contains("instantiationToken {not-it} does not match")
    );
    assert!(messages[1].2.contains("eventModeUsed is true"));
    assert_eq!(messages[0].0, ERROR);
}

#[test]
fn directional_derivatives_are_the_models_with_fmi3_counts() {
    // The lag's analytic Jacobian through fmi3GetDirectionalDerivative: in
    // Model Exchange d der(y) = (du - dy) / T against the input u and the
    // state y (T = 0.5), and d(ky) = k dy; a seed count other than the
    // knowns' and a call before initialization are errors, logged.
    let dy_vr = fmi3_vr(LagVar::Dy.vr());
    let ky_vr = fmi3_vr(LagVar::Ky.vr());
    let f = Fmu::new(true);
    let mut out = [f64::NAN; 2];
    // SAFETY: a live instance and arrays of the given lengths.
    unsafe {
        assert_eq!(
            fmi3GetDirectionalDerivative(
                f.c,
                [dy_vr].as_ptr(),
                1,
                [U].as_ptr(),
                1,
                [1.0].as_ptr(),
                1,
                out.as_mut_ptr(),
                1
            ),
            ERROR
        );
    }
    assert!(f.logged("fmi3GetDirectionalDerivative: Illegal call sequence"));
    let f = Fmu::new(true);
    f.init(0.0);
    let k = f.get(fmi3_vr(LagVar::Gain.vr()));
    // SAFETY: as above.
    unsafe {
        assert_eq!(fmi3EnterContinuousTimeMode(f.c), OK);
        assert_eq!(
            fmi3GetDirectionalDerivative(
                f.c,
                [dy_vr, ky_vr].as_ptr(),
                2,
                [U, Y].as_ptr(),
                2,
                [1.0, 0.25].as_ptr(),
                2,
                out.as_mut_ptr(),
                2
            ),
            OK
        );
        assert_eq!(out, [(1.0 - 0.25) / 0.5, k * 0.25]);
        assert_eq!(
            fmi3GetDirectionalDerivative(
                f.c,
                [dy_vr].as_ptr(),
                1,
                [U].as_ptr(),
                1,
                [1.0, 2.0].as_ptr(),
                2,
                out.as_mut_ptr(),
                1
            ),
            ERROR
        );
    }
    assert!(f.logged("nSeed is 2 but nKnowns is 1"));
}
