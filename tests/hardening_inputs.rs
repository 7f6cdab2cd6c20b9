//! What every input and parameter of fish.fmu gets for NaN, infinities,
//! negative, zero and out-of-range values: the table in
//! docs/HARDENING.md ("Inputs and parameters"), checked row by row against
//! the FMU through the layer's C functions (the test importer
//! `fmi_layer::testing::importer`). The test walks the variable table, so a
//! variable without a row, a row without a variable, or a cell that the FMU
//! does not do fails it.
//!
//! `PRINT_TABLE=1 cargo test --release --test hardening_inputs -- --nocapture`
//! prints the rows as the FMU behaves, for the documentation.

#![cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]

use std::collections::BTreeMap;

use fish::slave::FishSlave;
use fish::table::{MODEL_INFO, Var};
use fmi_layer::fmi_sys::fmi2::*;
use fmi_layer::testing::floats::{next_down, next_up};
use fmi_layer::testing::importer::{Inst, output_vrs};
use fmi_layer::testing::state_check::{Kind, check_call};
use fmi_layer::variables::{Causality, VarType, Variable};

/// fish.fmu through the layer's test importer.
type Fmu = Inst<FishSlave>;

const OK: fmi2Status = fmi2Status_fmi2OK;
const DISCARD: fmi2Status = fmi2Status_fmi2Discard;

/// Simulated time after initialization for an accepted value \[s\]
/// (shorter in debug builds, where the fish is 30 to 100 times slower).
const RUN: f64 = if cfg!(debug_assertions) { 0.05 } else { 0.5 };
const H: f64 = 0.01;

/// The columns of the table, in order: a header and the value tried.
fn columns(v: &Variable) -> Vec<(&'static str, f64)> {
    let (min, max) = (v.min.unwrap_or(f64::NAN), v.max.unwrap_or(f64::NAN));
    vec![
        ("NaN", f64::NAN),
        ("+inf", f64::INFINITY),
        ("-inf", f64::NEG_INFINITY),
        ("-1", -1.0),
        ("0", 0.0),
        ("below min", next_down(min)),
        ("above max", next_up(max)),
        ("min", min),
        ("max", max),
    ]
}

/// What the FMU does with `value` for `vr`, in the table's words:
/// `rejected` (fmi2SetReal returns fmi2Error, the value is kept),
/// `init error` (set accepted, fmi2ExitInitializationMode fails),
/// `step error` / `discard` (a step of the run fails), or `ok` (accepted,
/// initialized, RUN seconds swum with every output finite).
fn outcome(vr: u32, value: f64, boolean: bool) -> String {
    let f = Fmu::new("fish");
    let before = f.state();
    let st = if boolean {
        f.set_boolean(&[vr], &[i32::from(value != 0.0)])
    } else {
        f.set_real(&[vr], &[value])
    };
    if st != OK {
        // Nothing changed: the old value is kept.
        check_call("fmi2SetReal", Kind::Mutation, st, &before, &f.state());
        return "rejected".into();
    }
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter(), OK);
    if f.exit() != OK {
        return "init error".into();
    }
    let n = (RUN / H).round() as usize;
    for k in 0..n {
        match f.step(k as f64 * H, H) {
            OK => {}
            DISCARD => return "discard".into(),
            _ => return "step error".into(),
        }
    }
    if f.outputs().iter().all(|y| y.is_finite()) {
        "ok".into()
    } else {
        "NON-FINITE OUTPUT".into()
    }
}

/// The row of the table for variable `vr` as the FMU behaves.
fn observed_row(vr: u32, v: &Variable) -> Vec<String> {
    let kind = match v.causality {
        Causality::Input => "input",
        _ => "parameter",
    };
    match v.var_type {
        VarType::Real => {
            let range = format!(
                "[{}, {}]",
                v.min.unwrap_or(f64::NEG_INFINITY),
                v.max.unwrap_or(f64::INFINITY)
            );
            let mut row = vec![kind.to_string(), range];
            row.extend(columns(v).into_iter().map(|(_, x)| outcome(vr, x, false)));
            row
        }
        VarType::Boolean => {
            // Booleans have no NaN or ranges; false and true are the
            // "min" and "max" columns.
            let mut row = vec![kind.to_string(), "false, true".to_string()];
            row.extend(std::iter::repeat_n("n/a".to_string(), 7));
            row.push(outcome(vr, 0.0, true));
            row.push(outcome(vr, 1.0, true));
            row
        }
        other => panic!("{}: the table has no rows for {other:?} variables", v.name),
    }
}

/// The rows of the table in docs/HARDENING.md: name -> cells (the notes
/// column, the last, is free text and not compared).
fn documented_rows() -> BTreeMap<String, Vec<String>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/HARDENING.md");
    let doc = std::fs::read_to_string(path).expect("docs/HARDENING.md");
    let section = doc
        .split("\n## Inputs and parameters")
        .nth(1)
        .expect("a section \"Inputs and parameters\"");
    let section = section.split("\n## ").next().unwrap_or(section);
    section
        .lines()
        .filter(|l| l.starts_with("| `"))
        .map(|l| {
            let cells: Vec<String> = l
                .trim_matches('|')
                .split('|')
                .map(|c| c.trim().to_string())
                .collect();
            let name = cells[0].trim_matches('`').to_string();
            (name, cells[1..cells.len() - 1].to_vec())
        })
        .collect()
}

fn settable() -> impl Iterator<Item = (u32, &'static Variable)> {
    (0u32..)
        .zip(MODEL_INFO.variables)
        .filter(|(_, v)| matches!(v.causality, Causality::Input | Causality::Parameter))
}

#[test]
fn every_input_and_parameter_does_what_the_table_says() {
    let documented = documented_rows();
    let print = std::env::var_os("PRINT_TABLE").is_some();
    let mut missing = Vec::new();
    let mut wrong = Vec::new();
    for (vr, v) in settable() {
        let row = observed_row(vr, v);
        if print {
            println!("| `{}` | {} | |", v.name, row.join(" | "));
        }
        match documented.get(v.name) {
            None => missing.push(v.name),
            Some(doc) if *doc != row => wrong.push(format!(
                "{}:\n  documented {doc:?}\n  observed   {row:?}",
                v.name
            )),
            Some(_) => {}
        }
    }
    let known: Vec<&str> = settable().map(|(_, v)| v.name).collect();
    let extra: Vec<&String> = documented
        .keys()
        .filter(|k| !known.contains(&k.as_str()))
        .collect();
    assert!(missing.is_empty(), "variables without a row: {missing:?}");
    assert!(extra.is_empty(), "rows without a variable: {extra:?}");
    assert!(
        wrong.is_empty(),
        "rows the FMU does not do:\n{}",
        wrong.join("\n")
    );
}

/// The rows of the table hold while stepping too: an input rejected at the
/// start is rejected when set between steps (and the old value is kept),
/// and every fixed parameter is refused once initialization is over.
#[test]
fn inputs_are_checked_the_same_between_steps_and_parameters_are_fixed() {
    let f = Fmu::new("fish");
    f.init(0.0);
    let mut t = 0.0;
    for (vr, v) in settable() {
        let before = f.state();
        if v.causality == Causality::Parameter {
            let st = if v.var_type == VarType::Boolean {
                f.set_boolean(&[vr], &[1])
            } else {
                f.set_real(&[vr], &[v.min.unwrap_or(0.0)])
            };
            assert_ne!(st, OK, "{}: a fixed parameter set while stepping", v.name);
        } else {
            for (col, x) in columns(v) {
                let expect_reject =
                    matches!(col, "NaN" | "+inf" | "-inf" | "below min" | "above max")
                        || !(v.min.unwrap_or(f64::NEG_INFINITY)..=v.max.unwrap_or(f64::INFINITY))
                            .contains(&x);
                let st = f.set_real(&[vr], &[x]);
                assert_eq!(st != OK, expect_reject, "{} = {x:?} while stepping", v.name);
                assert_eq!(f.restore(&before.bytes), (OK, OK));
            }
        }
        // Back to a clean, stepping instance with the state from before.
        assert_eq!(f.restore(&before.bytes), (OK, OK));
        assert_eq!(f.step(t, H), OK, "{}", v.name);
        t += H;
    }
}

/// Input derivatives (fmi2SetRealInputDerivatives): non-finite ones are
/// rejected; finite ones are accepted, and a step over which the
/// extrapolated input becomes physically impossible (tbf < 0,
/// wavelength <= 0) fails with fmi2Error before anything is integrated.
#[test]
fn input_derivatives_are_checked_and_bound_the_extrapolation() {
    for (vr, v) in settable().filter(|(_, v)| v.causality == Causality::Input) {
        let f = Fmu::new("fish");
        f.init(0.0);
        let good = f.state();
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_ne!(f.derivative(vr, bad), OK, "{} derivative {bad}", v.name);
            assert_eq!(f.restore(&good.bytes), (OK, OK));
        }
        assert_eq!(f.derivative(vr, 1e-3), OK, "{}", v.name);
        assert_eq!(f.step(0.0, H), OK, "{}", v.name);
    }
    for (var, rate) in [(Var::Tbf, -10.0), (Var::Wavelength, -10.0)] {
        let f = Fmu::new("fish");
        f.init(0.0);
        assert_eq!(f.derivative(var.vr(), rate), OK);
        assert_eq!(
            f.step(0.0, 0.5),
            fmi2Status_fmi2Error,
            "{var:?} falling at {rate}/s"
        );
        assert!(f.logged("must be"), "{:?}", f.messages());
    }
}

/// Outputs are the model's: setting one is refused in every state.
#[test]
fn no_output_can_be_set_in_any_state() {
    let outs = output_vrs::<FishSlave>();
    let f = Fmu::new("fish");
    for vr in &outs {
        assert_ne!(
            f.set_real(&[*vr], &[0.0]),
            OK,
            "output {vr} in Instantiated"
        );
        assert_eq!(f.restore(&Fmu::new("fish").state().bytes), (OK, OK));
    }
    f.init(0.0);
    let stepping = f.state();
    for vr in &outs {
        assert_ne!(f.set_real(&[*vr], &[0.0]), OK, "output {vr} while stepping");
        assert_eq!(f.restore(&stepping.bytes), (OK, OK));
    }
}
