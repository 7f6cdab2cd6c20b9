//! The witness of the evaluation's reformulations: the reference setting
//! (RK4 at 1 ms, `tolerance` 0) gives every Real output of fish.fmu's
//! table within 1e-9 of what the evaluation gave before it was
//! reformulated (a reformulation is not an approximation: the same
//! equations, computed otherwise, differ by rounding, amplified along the
//! trajectory), in the default experiment (30 s at the defaults) and with
//! ideal servos at 2.8 Hz (10 s, where the references' rates and
//! accelerations are the joints'), every 0.5 s, through the table's
//! bindings as the FMU reports them.
//!
//! The expected values, `tests/data/rk4_witness.csv`, were written by this
//! test with `WRITE_RK4_WITNESS=1` from the evaluation as it was before
//! its reformulation (the joint references by the wave fit at every
//! evaluation, and the assembly in full), and are committed. "Within 1e-9"
//! is relative to each output's largest magnitude over the run (a
//! relative error of a value that passes through zero means nothing).

use fish::slave::FishSlave;
use fish::table::{MODEL_INFO, Var};
use fmi_layer::slave::{Slave, Values};
use fmi_layer::variables::{Causality, VarType};
use std::path::Path;

/// A run: its name, the Boolean parameters set true, the Real inputs set,
/// and its length \[s\].
type Run = (&'static str, &'static [Var], &'static [(Var, f64)], f64);

const RUNS: &[Run] = &[
    ("default", &[], &[], 30.0),
    ("ideal 2.8 Hz", &[Var::IdealServo], &[(Var::Tbf, 2.8)], 10.0),
];
const EVERY: f64 = 0.5;
const COMM: f64 = 0.01;

fn outputs() -> Vec<(u32, &'static str)> {
    (0u32..)
        .zip(MODEL_INFO.variables)
        .filter(|(_, v)| v.causality == Causality::Output && v.var_type == VarType::Real)
        .map(|(vr, v)| (vr, v.name))
        .collect()
}

/// Every row of every run: the run, the time and the outputs.
fn simulate() -> Vec<(String, f64, Vec<f64>)> {
    let outs = outputs();
    let mut rows = vec![];
    for (name, flags, inputs, length) in RUNS {
        let mut values = Values::at_start(&MODEL_INFO);
        values.set_real(Var::Tolerance.vr(), 0.0);
        values.set_real(Var::InternalStep.vr(), 1e-3);
        for f in *flags {
            values.set_boolean(f.vr(), true);
        }
        for (v, x) in *inputs {
            values.set_real(v.vr(), *x);
        }
        let mut slave = FishSlave::initialize(&mut values, 0.0).expect("valid");
        let per_row = (EVERY / COMM).round() as usize;
        let steps = (length / COMM).round() as usize;
        for k in 0..=steps {
            if k > 0 {
                slave
                    .do_step(&mut values, (k - 1) as f64 * COMM, COMM)
                    .expect("swims");
            }
            if k % per_row == 0 {
                let row = outs.iter().map(|&(vr, _)| values.real(vr)).collect();
                rows.push((name.to_string(), k as f64 * COMM, row));
            }
        }
    }
    rows
}

#[test]
fn the_reference_setting_is_the_evaluation_before_its_reformulation() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/rk4_witness.csv");
    let outs = outputs();
    let rows = simulate();
    if std::env::var_os("WRITE_RK4_WITNESS").is_some() {
        let mut text = format!(
            "run,time,{}\n",
            outs.iter().map(|o| o.1).collect::<Vec<_>>().join(",")
        );
        for (run, t, row) in &rows {
            let cells: Vec<String> = row.iter().map(|v| format!("{v:e}")).collect();
            text += &format!("{run},{t},{}\n", cells.join(","));
        }
        std::fs::write(&path, text).expect("writes the witness");
        return;
    }
    let text = std::fs::read_to_string(&path).expect("tests/data/rk4_witness.csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    assert_eq!(
        header[2..],
        outs.iter().map(|o| o.1).collect::<Vec<_>>()[..],
        "the witness names fish.fmu's Real outputs"
    );
    let expected: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .skip(2)
                .map(|x| x.parse().expect("a number"))
                .collect()
        })
        .collect();
    assert_eq!(expected.len(), rows.len());
    let mut worst: f64 = 0.0;
    for (name, ..) in RUNS {
        let mine: Vec<usize> = (0..rows.len()).filter(|&i| rows[i].0 == *name).collect();
        for c in 0..outs.len() {
            let scale = mine
                .iter()
                .map(|&i| expected[i][c].abs())
                .fold(0.0, f64::max)
                .max(1e-300);
            for &i in &mine {
                let (got, want) = (rows[i].2[c], expected[i][c]);
                worst = worst.max((got - want).abs() / scale);
                assert!(
                    (got - want).abs() <= 1e-9 * scale,
                    "{name}: {} at t = {} s is {got:e}, the witness {want:e} (scale {scale:e})",
                    outs[c].1,
                    rows[i].1
                );
            }
        }
    }
    eprintln!("largest difference from the witness: {worst:.1e} of the output's scale");
}
