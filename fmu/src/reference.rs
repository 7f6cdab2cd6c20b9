//! The reference result in the form of the FMI cross-check rules (version
//! 4.1, section 9.1.4 and appendix B): `<Model>_ref.csv`, `<Model>_ref.opt`
//! and the input file `<Model>_in.csv` for the default experiment.
//!
//! The result holds every output. The cross-check tools accept a result
//! file of at most 1 MB (fmpy's `validate_test_fmu`), so the rows are
//! written every `record_every` communication steps: the run itself steps
//! on the DefaultExperiment's grid, and a comparison interpolates between
//! rows as fmpy's `validate_signal` does.
//!
//! The run goes through the model's [`Slave`] implementation, the same seam
//! the FMI layer calls: start values from the table, `initialize` at the
//! start time, then `do_step` over the DefaultExperiment's communication
//! grid with every input at its start value. The grid points are
//! start + k stepSize, computed from k, and each step runs from one grid
//! point to the next, as fmpy's `simulate` does.

use fmi_layer::slave::{Slave, StepError, Values};
use fmi_layer::variables::{Causality, ModelInfo, Start, VarType};
use fmi_layer::xml::format_f64;

/// The relative tolerance written to `_ref.opt` (`RelTol`): the value the
/// cross-check rules show and their examples use. The number tells a
/// comparison how close an importer's result must come; it is not the
/// tolerance the FMU integrates with (its own `tolerance` parameter, which
/// the reference run leaves at its start value).
pub const REL_TOL: f64 = 1e-4;

/// The largest result or input file the cross-check tools accept (fmpy's
/// `validate_test_fmu`: 1e6 bytes for every file but the FMU).
pub const MAX_FILE_BYTES: usize = 1_000_000;

/// A reference result: the three files' contents.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// `<Model>_ref.csv`: a header of double-quoted names, then one row per
    /// recorded communication point from start to stop time.
    pub csv: String,
    /// `<Model>_ref.opt`: StartTime, StopTime, StepSize, RelTol.
    pub opt: String,
    /// `<Model>_in.csv`: the inputs at their start values, at the start and
    /// the stop time (the reference run holds every input constant).
    pub input_csv: String,
}

impl Reference {
    /// The three files by the suffix of their name after the
    /// modelIdentifier, in the archive's order: `_ref.csv`, `_ref.opt`,
    /// `_in.csv`.
    pub fn files(&self) -> [(&'static str, &str); 3] {
        [
            ("_ref.csv", &self.csv),
            ("_ref.opt", &self.opt),
            ("_in.csv", &self.input_csv),
        ]
    }
}

/// The names of every output of the table, in table order.
pub fn outputs(info: &ModelInfo) -> Vec<&'static str> {
    info.variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.name)
        .collect()
}

/// A start value as the cross-check CSVs write it (booleans as 0 and 1).
fn start_csv(start: Option<Start>) -> Option<String> {
    Some(match start? {
        Start::Real(x) => format_f64(x),
        Start::Integer(i) => i.to_string(),
        Start::Boolean(b) => u8::from(b).to_string(),
        Start::String(_) => return None,
    })
}

/// `<Model>_in.csv`: every input that is not a String at its start value,
/// at the start and the stop time.
pub fn input_csv(info: &ModelInfo) -> Result<String, String> {
    let inputs: Vec<_> = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Input && v.var_type != VarType::String)
        .collect();
    let mut csv = String::from("\"time\"");
    let mut row = String::new();
    for v in &inputs {
        csv.push_str(&format!(",\"{}\"", v.name));
        let x =
            start_csv(v.start).ok_or_else(|| format!("input \"{}\" has no start value", v.name))?;
        row.push(',');
        row.push_str(&x);
    }
    csv.push('\n');
    let de = info.default_experiment;
    for t in [de.start_time, de.stop_time] {
        csv.push_str(&format_f64(t));
        csv.push_str(&row);
        csv.push('\n');
    }
    Ok(csv)
}

/// The number of communication steps of the default experiment:
/// (stop - start) / stepSize, which must be a whole number to within
/// round-off (1e-9 of a step) so that the last row lands on the stop time.
pub fn step_count(info: &ModelInfo) -> Result<u64, String> {
    let de = info.default_experiment;
    let n = (de.stop_time - de.start_time) / de.step_size;
    let rounded = n.round();
    if !(rounded >= 1.0 && (n - rounded).abs() <= 1e-9 * rounded.max(1.0)) {
        return Err(format!(
            "the default experiment ({} to {} s) is not a whole number of steps of {} s",
            de.start_time, de.stop_time, de.step_size
        ));
    }
    Ok(rounded as u64)
}

/// Simulates the default experiment of `S` and records `names` (Real,
/// Integer or Boolean variables of its table) at the start and at every
/// `record_every`-th communication point, the stop time included.
///
/// Fails, naming the cause, if a name is not such a variable, if the model
/// cannot initialize or step, if a recorded value is not finite, or if a
/// file would exceed [`MAX_FILE_BYTES`]: no partial or made-up result is
/// ever returned.
pub fn reference_run<S: Slave>(names: &[&str], record_every: u64) -> Result<Reference, String> {
    let info = S::info();
    if names.is_empty() {
        return Err("no variables to record in the reference result".into());
    }
    let mut vrs = Vec::with_capacity(names.len());
    for name in names {
        let (vr, v) = info
            .variables
            .iter()
            .enumerate()
            .find(|(_, v)| v.name == *name)
            .ok_or_else(|| format!("reference variable \"{name}\" is not in the table"))?;
        if v.var_type == VarType::String {
            return Err(format!("reference variable \"{name}\" is a String"));
        }
        vrs.push((vr as u32, v.var_type));
    }

    let de = info.default_experiment;
    let n = step_count(info)?;
    let h = de.step_size;
    if record_every == 0 || n % record_every != 0 {
        return Err(format!(
            "recording every {record_every} of {n} steps would miss the stop time"
        ));
    }

    let mut csv = String::from("\"time\"");
    for name in names {
        csv.push_str(",\"");
        csv.push_str(name);
        csv.push('"');
    }
    csv.push('\n');

    let mut values = Values::at_start(info);
    let mut slave = S::initialize(&mut values, de.start_time).map_err(|e| {
        format!(
            "the model cannot be initialized for the reference run at t = {}: {e}",
            de.start_time
        )
    })?;
    let mut row = |t: f64, values: &Values| -> Result<(), String> {
        csv.push_str(&format_f64(t));
        for (name, &(vr, ty)) in names.iter().zip(&vrs) {
            let text = match ty {
                VarType::Integer => values.integer(vr).to_string(),
                VarType::Boolean => u8::from(values.boolean(vr)).to_string(),
                _ => {
                    let x = values.real(vr);
                    if !x.is_finite() {
                        return Err(format!("\"{name}\" = {x} at t = {t} in the reference run"));
                    }
                    format_f64(x)
                }
            };
            csv.push(',');
            csv.push_str(&text);
        }
        csv.push('\n');
        Ok(())
    };
    row(de.start_time, &values)?;
    // Communication points on the exact grid t_k = start + k h, each step
    // the difference of two grid points (as fmpy's simulate does), so an
    // importer on the same grid reproduces the result bit for bit and the
    // last point is the stop time to within one rounding.
    let grid = |k: u64| de.start_time + k as f64 * h;
    for k in 0..n {
        let (t, t_next) = (grid(k), grid(k + 1));
        slave.do_step(&mut values, t, t_next - t).map_err(|e| {
            let (kind, msg) = match e {
                StepError::Discard(m) => ("discarded", m),
                StepError::Error(m) => ("failed", m),
            };
            format!("reference run: the step from t = {t} {kind}: {msg}")
        })?;
        if (k + 1) % record_every == 0 {
            row(t_next, &values)?;
        }
    }

    let opt = format!(
        "StartTime,{}\nStopTime,{}\nStepSize,{}\nRelTol,{}\n",
        format_f64(de.start_time),
        format_f64(de.stop_time),
        format_f64(h),
        format_f64(REL_TOL)
    );
    let input_csv = input_csv(info)?;
    for (file, text) in [("_ref.csv", &csv), ("_in.csv", &input_csv)] {
        if text.len() > MAX_FILE_BYTES {
            return Err(format!(
                "{}{file} would be {} bytes, above the cross-check limit of {MAX_FILE_BYTES}: \
                 record fewer rows",
                info.model_identifier,
                text.len()
            ));
        }
    }
    Ok(Reference {
        csv,
        opt,
        input_csv,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_layer::variables::{DefaultExperiment, Variable};

    static VARS: &[Variable] = &[
        Variable::real_parameter("a", -0.5),
        Variable::real_output("x"),
        Variable::real_output("t"),
    ];

    static INFO: ModelInfo = ModelInfo {
        model_name: "decay",
        model_identifier: "decay",
        description: "dx/dt = a x, x(0) = 1",
        version: "0",
        variables: VARS,
        units: &[],
        log_categories: &[],
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            step_size: 0.25,
        },
        can_interpolate_inputs: false,
        max_output_derivative_order: 0,
    };

    /// dx/dt = a x solved exactly per step: x(t + h) = x(t) exp(a h).
    #[derive(Clone)]
    struct Decay;

    impl Slave for Decay {
        fn info() -> &'static ModelInfo {
            &INFO
        }
        fn initialize(values: &mut Values, start_time: f64) -> Result<Self, String> {
            values.set_real(1, 1.0);
            values.set_real(2, start_time);
            Ok(Decay)
        }
        fn do_step(&mut self, values: &mut Values, t: f64, h: f64) -> Result<(), StepError> {
            let x = values.real(1) * (values.real(0) * h).exp();
            values.set_real(1, x);
            values.set_real(2, t + h);
            Ok(())
        }
        fn serialize(&self, _out: &mut Vec<u8>) {}
        fn deserialize(_bytes: &[u8], _values: &Values) -> Result<Self, String> {
            Ok(Decay)
        }
    }

    /// A model that steps once and then blows up.
    #[derive(Clone)]
    struct Unstable;

    impl Slave for Unstable {
        fn info() -> &'static ModelInfo {
            &INFO
        }
        fn initialize(_values: &mut Values, _start_time: f64) -> Result<Self, String> {
            Ok(Unstable)
        }
        fn do_step(&mut self, values: &mut Values, t: f64, _h: f64) -> Result<(), StepError> {
            if t > 0.0 {
                return Err(StepError::Discard("state not finite".into()));
            }
            values.set_real(1, f64::NAN);
            Ok(())
        }
        fn serialize(&self, _out: &mut Vec<u8>) {}
        fn deserialize(_bytes: &[u8], _values: &Values) -> Result<Self, String> {
            Ok(Unstable)
        }
    }

    #[test]
    fn a_failing_model_gives_an_error_not_a_result() {
        // The first step writes NaN: refused when recorded.
        let e = reference_run::<Unstable>(&["x"], 1).expect_err("NaN refused");
        assert!(e.contains("\"x\" = NaN at t = 0.25"), "{e}");
        // Recording only t, the second step's discard is reported.
        let e = reference_run::<Unstable>(&["t"], 1).expect_err("discard reported");
        assert!(
            e.contains("the step from t = 0.25 discarded: state not finite"),
            "{e}"
        );
    }

    #[test]
    fn csv_and_opt_for_exact_decay() {
        let r = reference_run::<Decay>(&["x", "t"], 1).expect("runs");
        let lines: Vec<&str> = r.csv.lines().collect();
        // 1 s / 0.25 s = 4 steps: header plus 5 rows, first at 0, last at 1.
        assert_eq!(lines.len(), 6);
        assert_eq!(lines[0], "\"time\",\"x\",\"t\"");
        for (k, line) in lines[1..].iter().enumerate() {
            let cols: Vec<f64> = line
                .split(',')
                .map(|c| c.parse().expect("number"))
                .collect();
            let t = 0.25 * k as f64;
            assert_eq!(cols[0], t);
            // The model's own clock agrees with the time column.
            assert_eq!(cols[2], t);
            // x = exp(-0.5 t); 4 products of exp(-0.125) stay within a few ulps.
            assert!((cols[1] - (-0.5 * t).exp()).abs() < 1e-15, "{line}");
        }
        assert_eq!(
            r.opt,
            "StartTime,0\nStopTime,1\nStepSize,0.25\nRelTol,0.0001\n"
        );
    }

    #[test]
    fn refuses_unknown_or_too_many_variables() {
        assert!(reference_run::<Decay>(&["nope"], 1).is_err());
        assert!(reference_run::<Decay>(&[], 1).is_err());
        // 4 steps recorded every 3rd would miss the stop time; every 0th is no row.
        assert!(reference_run::<Decay>(&["x"], 3).is_err());
        assert!(reference_run::<Decay>(&["x"], 0).is_err());
    }

    #[test]
    fn recording_every_second_step_keeps_start_and_stop() {
        let every = reference_run::<Decay>(&["x"], 1).expect("runs");
        let half = reference_run::<Decay>(&["x"], 2).expect("runs");
        let all: Vec<&str> = every.csv.lines().collect();
        let kept: Vec<&str> = half.csv.lines().collect();
        // Header, t = 0, 0.5, 1: the same rows as the full result's.
        assert_eq!(kept, [all[0], all[1], all[3], all[5]]);
    }

    #[test]
    fn input_file_holds_every_input_at_its_start() {
        static INPUTS: &[Variable] = &[
            Variable::real_input("u", 1.5),
            Variable::real_output("y"),
            Variable::real_input("w", -2.0),
        ];
        let info = ModelInfo {
            variables: INPUTS,
            ..INFO
        };
        assert_eq!(
            input_csv(&info).expect("inputs"),
            "\"time\",\"u\",\"w\"\n0,1.5,-2\n1,1.5,-2\n"
        );
        assert_eq!(outputs(&info), ["y"]);
    }

    #[test]
    fn step_count_needs_a_whole_number_of_steps() {
        assert_eq!(step_count(&INFO), Ok(4));
        let odd = ModelInfo {
            default_experiment: DefaultExperiment {
                start_time: 0.0,
                stop_time: 1.0,
                step_size: 0.3,
            },
            ..INFO
        };
        assert!(step_count(&odd).is_err());
        // 30 s in steps of 0.01 s is 3000 steps despite 0.01 not being exact.
        let fish = ModelInfo {
            default_experiment: DefaultExperiment {
                start_time: 0.0,
                stop_time: 30.0,
                step_size: 0.01,
            },
            ..INFO
        };
        assert_eq!(step_count(&fish), Ok(3000));
    }
}
