//! Model Exchange through the C ABI, as an importer drives it: the lag
//! integrated by forward Euler against its closed form, the ME state
//! machine, the argument checks, atomicity, FMU states and the XML.

#![cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]

mod common;

use common::*;
use fmi_layer::fmi2::model_description::{model_description_xml, model_description_xml_of};
use fmi_layer::rules::check_table;
use fmi_layer::testing::state_check::{Kind, check_call};

/// The lag's time constant and the Euler step of these tests.
const T: f64 = 0.5;
const H: f64 = 1e-3;

/// One forward-Euler step as an importer takes it (fmpy's Euler solver):
/// derivatives at (t, x), x += h dx, then the new time and states, the
/// event indicators and fmi2CompletedIntegratorStep. Returns the new time.
fn euler_step(i: &L, t: f64, h: f64) -> f64 {
    let (s, x) = i.continuous_states(1);
    assert_eq!(s, OK, "{:?}", i.messages());
    let (s, dx) = i.derivatives(1);
    assert_eq!(s, OK, "{:?}", i.messages());
    let t = t + h;
    assert_eq!(i.set_time(t), OK);
    assert_eq!(i.set_continuous_states(&[x[0] + h * dx[0]]), OK);
    assert_eq!(i.event_indicators(0).0, OK);
    let (s, event, terminate) = i.completed_integrator_step();
    assert_eq!(s, OK, "{:?}", i.messages());
    assert_eq!((event, terminate), (0, 0), "no step event, no terminate");
    t
}

#[test]
fn forward_euler_through_the_abi_meets_the_closed_form_within_eulers_error() {
    // T y' = u - y, y(0) = y0 = 0, u = 1. Euler: y_n = u + (y0 - u)(1 - r)^n
    // with r = h / T; exact: u + (y0 - u) e^(-n r). With
    // -ln(1 - r) - r <= r^2 / (2 (1 - r)) (series, 0 < r < 1):
    //   0 <= e^(-n r) - (1 - r)^n <= e^(-n r) n r^2 / (2 (1 - r)),
    // and (t/T) e^(-t/T) <= 1/e, so the global error is at most
    //   |y0 - u| r / (2 e (1 - r))   (3.7e-4 here),
    // reached to first order in r at t = T.
    let (u, y0): (f64, f64) = (1.0, 0.0);
    let r = H / T;
    let bound = (y0 - u).abs() * r / (2.0 * std::f64::consts::E * (1.0 - r));
    let i = L::new_me("euler");
    assert_eq!(i.set_real(&[U, Y0, TC], &[u, y0, T]), OK);
    i.init_me(0.0);
    let mut t = 0.0;
    let mut worst: f64 = 0.0;
    let mut euler = y0;
    for n in 1..=2000 {
        t = euler_step(&i, t, H);
        euler += H * (u - euler) / T;
        let (s, v) = i.get_real(&[Y, DY, KY]);
        assert_eq!(s, OK);
        let [y, dy, ky] = [v[0], v[1], v[2]];
        assert!(
            (y - euler).abs() <= 1e-12,
            "step {n}: {y} vs the Euler recursion {euler}"
        );
        assert_eq!(dy, (u - y) / T, "dy at step {n}");
        assert_eq!(ky, y, "ky = gain y, gain 1");
        let exact = lag_exact(y0, u, 0.0, T, t);
        let error = (y - exact).abs();
        assert!(error <= bound, "t = {t}: error {error} > bound {bound}");
        worst = worst.max(error);
    }
    // The bound is tight: Euler's error really is there (this is Euler,
    // not the exact solution of Co-Simulation).
    assert!(worst >= 0.99 * bound, "worst error {worst}, bound {bound}");
    assert_eq!(i.terminate(), OK);
    assert_eq!(i.real(Y), euler, "gets still answer after terminate");
    assert!(i.messages().is_empty(), "{:?}", i.messages());
}

#[test]
fn the_start_is_instantiated_init_event_mode_then_continuous_time() {
    let i = L::new_me("start");
    // Nominals from the start (1: the table declares none).
    assert_eq!(i.nominals(1), (OK, vec![1.0]));
    assert_eq!(i.set_real(&[Y0], &[2.0]), OK);
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter(), OK);
    // Initialization mode: the states and indicators of the initial model.
    assert_eq!(i.continuous_states(1), (OK, vec![2.0]));
    assert_eq!(i.event_indicators(0).0, OK);
    assert_eq!(i.real(DY), (0.0 - 2.0) / 0.5, "calculated dy");
    assert_eq!(i.exit(), OK);
    // Event mode: the event iteration reports nothing to do.
    let (s, info) = i.new_discrete_states();
    assert_eq!(s, OK);
    assert_eq!(info.newDiscreteStatesNeeded, 0);
    assert_eq!(info.terminateSimulation, 0);
    assert_eq!(info.nominalsOfContinuousStatesChanged, 0);
    assert_eq!(info.valuesOfContinuousStatesChanged, 0);
    assert_eq!(info.nextEventTimeDefined, 0, "no time event");
    assert_eq!(i.derivatives(1), (OK, vec![-4.0]));
    assert_eq!(i.enter_continuous_time_mode(), OK);
    assert_eq!(i.enter_event_mode(), OK, "back to Event mode");
    assert_eq!(i.enter_continuous_time_mode(), OK);
    assert!(i.messages().is_empty(), "{:?}", i.messages());
}

#[test]
fn each_model_exchange_call_in_a_wrong_state_is_an_error_with_a_log_line() {
    type Case = (State, &'static str, fn(&L) -> fmi2Status);
    let cases: [Case; 8] = [
        (State::Instantiated, "fmi2SetTime", |i| i.set_time(0.0)),
        (State::InitializationMode, "fmi2GetDerivatives", |i| {
            i.derivatives(1).0
        }),
        (State::EventMode, "fmi2SetContinuousStates", |i| {
            i.set_continuous_states(&[0.0])
        }),
        (State::EventMode, "fmi2CompletedIntegratorStep", |i| {
            i.completed_integrator_step().0
        }),
        (State::ContinuousTimeMode, "fmi2NewDiscreteStates", |i| {
            i.new_discrete_states().0
        }),
        (
            State::ContinuousTimeMode,
            "fmi2EnterContinuousTimeMode",
            |i| i.enter_continuous_time_mode(),
        ),
        (State::Terminated, "fmi2EnterEventMode", |i| {
            i.enter_event_mode()
        }),
        (
            State::InitializationMode,
            "fmi2GetNominalsOfContinuousStates",
            |i| i.nominals(1).0,
        ),
    ];
    for (state, name, call) in cases {
        let i = in_me_state(state);
        assert_eq!(call(&i), ERROR, "{name} in {state:?}");
        let m = i.messages();
        assert_eq!(m.len(), 1, "{m:?}");
        assert_eq!(
            m[0].text,
            format!("{name}: Illegal call sequence: not allowed in state {state:?}")
        );
        assert_eq!(m[0].status, ERROR);
        assert_eq!(m[0].category.as_deref(), Some("logStatusError"));
    }
}

#[test]
fn a_function_of_the_other_interface_is_refused_in_every_state() {
    let i = in_me_state(State::EventMode);
    assert_eq!(i.step(0.0, 0.1), ERROR);
    assert!(i.logged(
        "fmi2DoStep: Illegal call sequence: a Co-Simulation function, and this is a Model \
         Exchange instance"
    ));
    let i = in_me_state(State::Terminated);
    assert_eq!(
        i.real_status(fmi2StatusKind_fmi2LastSuccessfulTime).0,
        ERROR
    );
    let i = in_state(State::StepComplete);
    assert_eq!(i.set_time(0.0), ERROR);
    assert!(i.logged(
        "fmi2SetTime: Illegal call sequence: a Model Exchange function, and this is a \
         Co-Simulation instance"
    ));
}

/// Runs `call` on a fresh instance in Continuous-time mode at y = 1, t =
/// 0.25 and checks that it fails with `status`, logs `text`, and changes
/// nothing but what a failed call may (the state-machine state on an error).
fn refused(what: &str, status: fmi2Status, text: &str, call: impl FnOnce(&L) -> fmi2Status) {
    let i = in_me_state(State::ContinuousTimeMode);
    assert_eq!(i.set_time(0.25), OK);
    assert_eq!(i.set_continuous_states(&[1.0]), OK);
    i.clear();
    let before = i.state();
    assert_eq!(call(&i), status, "{what}: {:?}", i.messages());
    assert!(i.logged(text), "{what}: {:?}", i.messages());
    let after = i.state();
    assert!(check_call(what, Kind::Mutation, status, &before, &after));
}

#[test]
fn sizes_null_pointers_and_non_finite_values_are_refused_atomically() {
    let c = |i: &L| i.c;
    refused(
        "nx 2",
        ERROR,
        "nx = 2, but the model has 1 continuous state",
        |i| i.set_continuous_states(&[1.0, 2.0]),
    );
    refused(
        "nx 0",
        ERROR,
        "nx = 0, but the model has 1 continuous state",
        |i| i.set_continuous_states(&[]),
    );
    refused(
        "NaN state",
        ERROR,
        "x[0] (state \"y\") = NaN rejected",
        |i| i.set_continuous_states(&[f64::NAN]),
    );
    refused("inf time", ERROR, "fmi2SetTime: time = inf rejected", |i| {
        i.set_time(f64::INFINITY)
    });
    refused(
        "derivatives nx",
        ERROR,
        "fmi2GetDerivatives: nx = 2, but the model has 1",
        |i| i.derivatives(2).0,
    );
    refused("states nx", ERROR, "fmi2GetContinuousStates: nx = 0", |i| {
        i.continuous_states(0).0
    });
    refused(
        "nominals nx",
        ERROR,
        "fmi2GetNominalsOfContinuousStates: nx = 3",
        |i| i.nominals(3).0,
    );
    refused(
        "indicators ni",
        ERROR,
        "fmi2GetEventIndicators: ni = 1, but the model has 0",
        |i| i.event_indicators(1).0,
    );
    // SAFETY (all below): NULL arrays with a non-zero size, which the layer refuses.
    refused(
        "NULL x",
        ERROR,
        "fmi2SetContinuousStates: x[] is NULL",
        |i| unsafe { ffi::set_continuous_states::<Lag>(c(i), ptr::null(), 1) },
    );
    refused(
        "NULL dx",
        ERROR,
        "fmi2GetDerivatives: derivatives[] is NULL",
        |i| unsafe { ffi::get_derivatives::<Lag>(c(i), ptr::null_mut(), 1) },
    );
    refused("NULL flags", ERROR, "enterEventMode is NULL", |i| unsafe {
        let mut t = 0;
        ffi::completed_integrator_step::<Lag>(c(i), 0, ptr::null_mut(), &mut t)
    });
    refused(
        "NULL eventInfo",
        ERROR,
        "fmi2eventInfo is NULL",
        |i| unsafe {
            assert_eq!(i.enter_event_mode(), OK);
            ffi::new_discrete_states::<Lag>(c(i), ptr::null_mut())
        },
    );
    refused(
        "NaN input",
        ERROR,
        "\"u\" (value reference 0) = NaN rejected",
        |i| i.set_real(&[U], &[f64::NAN]),
    );
    refused("fixed parameter", ERROR, "it is a fixed parameter", |i| {
        i.set_real(&[TC], &[1.0])
    });
    refused(
        "tunable in Continuous-time",
        ERROR,
        "only continuous inputs",
        |i| i.set_real(&[GAIN], &[2.0]),
    );
    refused(
        "an Integer in Continuous-time",
        ERROR,
        "not allowed in state ContinuousTimeMode",
        |i| i.set_integer(&[MAX_STEPS], &[3]),
    );
    // A NULL array with size 0 is an empty array: only the size is wrong.
    refused(
        "NULL, 0",
        ERROR,
        "nx = 0, but the model has 1",
        |i| unsafe { ffi::get_derivatives::<Lag>(c(i), ptr::null_mut(), 0) },
    );
}

#[test]
fn a_state_outside_the_domain_is_discarded_and_the_integrator_can_go_on() {
    let i = in_me_state(State::ContinuousTimeMode);
    assert_eq!(
        i.set_continuous_states(&[60.0]),
        OK,
        "y_max = 50 is the model's business"
    );
    i.clear();
    let before = i.state();
    let (s, dx) = i.derivatives(1);
    assert_eq!(s, DISCARD);
    assert!(dx[0].is_nan(), "the array is left as it was");
    assert!(
        i.logged("fmi2GetDerivatives: the derivatives at t = 0.0 discarded: |y| = 60 > y_max = 50")
    );
    assert_eq!(
        i.get_real(&[Y]).0,
        DISCARD,
        "nor can the outputs be computed there"
    );
    assert!(check_call(
        "discarded derivatives",
        Kind::Query,
        DISCARD,
        &before,
        &i.state()
    ));
    // A smaller step: back in the domain, all is well.
    assert_eq!(i.set_continuous_states(&[40.0]), OK);
    assert_eq!(i.derivatives(1), (OK, vec![(0.0 - 40.0) / T]));
    assert_eq!(i.real(Y), 40.0);
    // strict: the same is an error.
    let i = L::new_me("strict");
    assert_eq!(i.set_boolean(&[STRICT], &[1]), OK);
    i.init_me(0.0);
    assert_eq!(i.set_continuous_states(&[60.0]), OK);
    assert_eq!(i.derivatives(1).0, ERROR);
    assert!(i.logged("the derivatives at t = 0.0 failed"));
}

#[test]
fn gets_answer_for_the_current_time_states_and_inputs_without_changing_the_state() {
    let i = in_me_state(State::ContinuousTimeMode);
    assert_eq!(i.set_continuous_states(&[3.0]), OK);
    assert_eq!(
        i.set_real(&[U], &[1.0]),
        OK,
        "a continuous input in Continuous-time mode"
    );
    let before = i.state();
    let (s, v) = i.get_real(&[Y, DY, KY]);
    assert_eq!(s, OK);
    assert_eq!(v, [3.0, (1.0 - 3.0) / T, 3.0]);
    assert!(check_call(
        "fmi2GetReal",
        Kind::Query,
        OK,
        &before,
        &i.state()
    ));
    assert_eq!(i.derivatives(1), (OK, vec![(1.0 - 3.0) / T]));
    // Tunable parameters and discrete variables change in Event mode.
    assert_eq!(i.enter_event_mode(), OK);
    assert_eq!(i.set_real(&[GAIN], &[2.0]), OK);
    assert_eq!(i.real(KY), 6.0);
    assert_eq!(i.event_iteration().newDiscreteStatesNeeded, 0);
    assert_eq!(i.enter_continuous_time_mode(), OK);
    assert_eq!(i.real(KY), 6.0);
}

#[test]
fn fmu_states_round_trip_in_model_exchange_time_and_states_included() {
    /// `n` Euler steps from `t0`: the bits of (t, y, dy) after each.
    fn run(i: &L, t0: f64, n: usize) -> Vec<u64> {
        let mut t = t0;
        let mut out = Vec::new();
        for _ in 0..n {
            t = euler_step(i, t, 0.01);
            let (s, v) = i.get_real(&[Y, DY]);
            assert_eq!(s, OK);
            out.extend([t.to_bits(), v[0].to_bits(), v[1].to_bits()]);
        }
        out
    }
    let a = L::new_me("me-a");
    assert_eq!(a.set_real(&[U], &[1.0]), OK);
    a.init_me(0.0);
    let first = run(&a, 0.0, 50);
    let t_n = f64::from_bits(first[first.len() - 3]);
    let mut s = ptr::null_mut();
    assert_eq!(a.get_state(&mut s), OK);
    let bytes = a.serialize(s);
    let tail = run(&a, t_n, 50);
    // The time is restored with the states: the derivatives after the set
    // are those at t_n (checked by running on from t_n).
    assert_eq!(a.set_state(s), OK);
    assert_eq!(
        a.continuous_states(1).1[0].to_bits(),
        first[first.len() - 2]
    );
    assert_eq!(run(&a, t_n, 50), tail, "set state");
    let b = L::new_me("me-b");
    let mut t = ptr::null_mut();
    assert_eq!(b.deserialize(&bytes, &mut t), OK, "{:?}", b.messages());
    assert_eq!(b.set_state(t), OK);
    assert_eq!(run(&b, t_n, 50), tail, "deserialized state");
    // The state was saved in Continuous-time mode: a Co-Simulation
    // instance never is, and refuses it.
    let cs = L::new("cs");
    let (d, set) = cs.restore(&bytes);
    assert_eq!((d, set), (OK, ERROR));
    assert!(
        cs.logged("which a Co-Simulation instance never enters"),
        "{:?}",
        cs.messages()
    );
    // Reset brings the start back.
    assert_eq!(a.reset(), OK);
    assert_eq!(a.set_real(&[U], &[1.0]), OK);
    a.init_me(0.0);
    assert_eq!(run(&a, 0.0, 50), first, "reset");
    assert_eq!(a.free_state(&mut s), OK);
    assert_eq!(b.free_state(&mut t), OK);
}

#[test]
fn an_error_state_can_be_left_by_restoring_an_event_mode_state() {
    let i = in_me_state(State::EventMode);
    let mut s = ptr::null_mut();
    assert_eq!(i.get_state(&mut s), OK);
    assert_eq!(i.set_time(f64::NAN), ERROR);
    assert_eq!(i.enter_continuous_time_mode(), ERROR, "in Error now");
    assert_eq!(i.set_state(s), OK);
    assert_eq!(
        i.enter_continuous_time_mode(),
        OK,
        "back in Event mode, then on"
    );
    assert_eq!(i.free_state(&mut s), OK);
}

#[test]
fn the_xml_with_model_exchange_passes_the_rules() {
    assert_eq!(check_table(&LAG_INFO), Vec::<String>::new());
    let xml = model_description_xml_of::<Lag>();
    assert!(xml.contains(&format!("guid=\"{}\"", guid_of::<Lag>())));
    assert!(xml.contains("numberOfEventIndicators=\"0\""));
    let me = xml.find("<ModelExchange").expect("a ModelExchange element");
    let cs = xml.find("<CoSimulation").expect("a CoSimulation element");
    assert!(me < cs, "the XSD puts ModelExchange first");
    assert!(xml[me..cs].contains("modelIdentifier=\"lag\""));
    assert!(xml[me..cs].contains("canGetAndSetFMUstate=\"true\""));
    // y is value reference 8 (index 9), dy 9 (index 10), u index 1.
    assert!(xml.contains("<Real derivative=\"9\"/>"), "{xml}");
    let derivatives = &xml[xml.find("<Derivatives>").unwrap()..xml.find("</Derivatives>").unwrap()];
    assert!(derivatives.contains(
        "<Unknown index=\"10\" dependencies=\"1 9\" dependenciesKind=\"dependent dependent\"/>"
    ));
    assert_eq!(derivatives.matches("<Unknown").count(), 1);
    let outputs = xml.find("<Outputs>").unwrap();
    let initial = xml.find("<InitialUnknowns>").unwrap();
    assert!(
        outputs < xml.find("<Derivatives>").unwrap()
            && xml.find("</Derivatives>").unwrap() < initial
    );
    assert!(
        xml[initial..]
            .contains("<Unknown index=\"9\" dependencies=\"3\" dependenciesKind=\"dependent\"/>")
    );
    // The same table without Model Exchange: the states and derivatives
    // stay (FMI 2.0 allows them in Co-Simulation), the element and the
    // GUID's Model Exchange part go.
    let cs_only = model_description_xml(&LAG_INFO);
    assert_eq!(cs_only, model_description_xml_of::<CsOnlyLag>());
    assert!(!cs_only.contains("<ModelExchange"));
    assert!(cs_only.contains("<Derivatives>"));
    assert!(cs_only.contains(&format!("guid=\"{}\"", guid(&LAG_INFO))));
    // (and the lag's directional derivatives, which CsOnlyLag lacks).
    assert_eq!(
        xml.replace(&guid_of::<Lag>(), "G")
            .replace(&xml[me..cs], "")
            .replace(
                "providesDirectionalDerivative=\"true\"",
                "providesDirectionalDerivative=\"false\""
            ),
        cs_only.replace(&guid(&LAG_INFO), "G"),
        "the XMLs differ only by the GUID, the ModelExchange element and the directional \
         derivatives"
    );
}

#[test]
fn the_export_lists_are_the_standards() {
    assert_eq!(
        fmi_layer::fmi2::fmi2_functions(false),
        fmi_layer::fmi2::FMI2_FUNCTIONS.to_vec()
    );
    let all = fmi_layer::fmi2::fmi2_functions(true);
    assert_eq!(all.len(), 44);
    let mut unique = all.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), 44);
    // Every Model Exchange function has its row in the call table, of the
    // Model Exchange interface.
    for name in fmi_layer::fmi2::FMI2_ME_FUNCTIONS {
        let call = Call::all().find(|c| c.name() == name).expect(name);
        assert_eq!(
            call.serves(),
            fmi_layer::call_table::Serves::Only(Interface::ModelExchange)
        );
    }
}

#[test]
fn model_exchange_directional_derivatives_are_the_lags_jacobian() {
    // The lag's analytic Jacobian (testing::lag) against the knowns u and
    // the state y: d(dy)/du = 1/T, d(dy)/dy = -1/T, d(y)/dy = 1,
    // d(ky)/dy = k; the seeds (du, dy) = (2, 0.5) give exactly these sums.
    let i = L::new_me("dd-me");
    assert_eq!(i.set_real(&[TC], &[0.25]), OK);
    assert_eq!(i.set_real(&[GAIN], &[3.0]), OK);
    i.init_me(0.0);
    assert_eq!(i.set_continuous_states(&[0.7]), OK);
    assert_eq!(i.set_real(&[U], &[1.5]), OK);
    let (s, v) = i.directional_derivative(&[DY, Y, KY], &[U, Y], &[2.0, 0.5]);
    assert_eq!(s, OK, "{:?}", i.messages());
    assert_eq!(v, [(2.0 - 0.5) / 0.25, 0.5, 3.0 * 0.5]);
    // Each column of J by a unit seed.
    let (_, du) = i.directional_derivative(&[DY, Y, KY], &[U], &[1.0]);
    let (_, dx) = i.directional_derivative(&[DY, Y, KY], &[Y], &[1.0]);
    assert_eq!(du, [4.0, 0.0, 0.0]);
    assert_eq!(dx, [-4.0, 1.0, 3.0]);
    // In Event mode too.
    assert_eq!(i.enter_event_mode(), OK);
    assert_eq!(
        i.directional_derivative(&[DY], &[Y], &[1.0]),
        (OK, vec![-4.0])
    );
    // A parameter is no known; the Integer output no Real unknown.
    assert_eq!(i.directional_derivative(&[DY], &[GAIN], &[1.0]).0, ERROR);
    assert!(i.logged("only Real inputs and continuous states can"));
}

#[test]
fn a_directional_derivative_outside_the_models_domain_is_discarded() {
    // |y| > y_max: the lag's derivatives are discarded (testing::lag), and
    // so is its Jacobian there; the importer's array stays as it was and
    // the state machine where it was.
    let i = L::new_me("dd-me-domain");
    assert_eq!(i.set_real(&[YMAX], &[1.0]), OK);
    i.init_me(0.0);
    assert_eq!(i.set_continuous_states(&[2.0]), OK);
    let (s, v) = i.directional_derivative(&[DY], &[Y], &[1.0]);
    assert_eq!(s, DISCARD);
    assert!(v[0].is_nan());
    assert!(i.logged("the directional derivative at t = 0.0 discarded"));
    assert_eq!(i.set_continuous_states(&[0.5]), OK);
    assert_eq!(i.directional_derivative(&[DY], &[Y], &[1.0]).0, OK);
}

#[test]
fn the_xml_says_which_models_provide_directional_derivatives() {
    let xml = model_description_xml_of::<Lag>();
    assert_eq!(
        xml.matches("providesDirectionalDerivative=\"true\"")
            .count(),
        2
    );
    let xml = model_description_xml_of::<CsOnlyLag>();
    assert_eq!(
        xml.matches("providesDirectionalDerivative=\"false\"")
            .count(),
        1
    );
    assert_ne!(guid_of::<Lag>(), guid_of::<CsOnlyLag>());
}
