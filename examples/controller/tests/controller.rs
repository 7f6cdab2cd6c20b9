//! controller.fmu's variable table, its committed modelDescription.xml, and
//! the slave's timing and FMU-state round trip, through the generic layer's
//! [`Slave`] trait (the closed loop with fish.fmu is tested in
//! python/tests/test_system.py, through fmpy's SSP runner).
//!
//! `UPDATE_MODEL_DESCRIPTION=1 cargo test -p controller` rewrites the XML.

use std::path::PathBuf;

use controller::slave::ControllerSlave;
use controller::table::{MODEL_INFO, Var};
use fmi_layer::fmi2::model_description::model_description_xml;
use fmi_layer::rules::check_table;
use fmi_layer::slave::{Slave, Values};

#[test]
fn table_is_legal_and_the_committed_xml_is_current() {
    assert_eq!(check_table(&MODEL_INFO), Vec::<String>::new());
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("modelDescription.xml");
    let generated = model_description_xml(&MODEL_INFO);
    if std::env::var_os("UPDATE_MODEL_DESCRIPTION").is_some_and(|v| v == "1") {
        std::fs::write(&path, &generated).expect("write modelDescription.xml");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "examples/controller/modelDescription.xml has drifted from the table; \
         regenerate it with UPDATE_MODEL_DESCRIPTION=1 cargo test -p controller"
    );
}

/// A fish swimming north at 0.15 m/s from the origin, sampled at `t`.
fn pose(t: f64) -> (f64, f64, f64) {
    (0.15 * t, 0.0, 0.0)
}

fn step(s: &mut ControllerSlave, v: &mut Values, t: f64, h: f64) {
    let (x, y, yaw) = pose(t);
    v.set_real(Var::X.vr(), x);
    v.set_real(Var::Y.vr(), y);
    v.set_real(Var::Yaw.vr(), yaw);
    s.do_step(v, t, h).expect("a controller step");
}

#[test]
fn commands_change_only_at_control_instants() {
    // Defaults: period 0.1 s; at 20 ms steps an update happens at the steps
    // starting at 0.1, 0.2, ... (accumulated times included).
    let mut v = Values::at_start(&MODEL_INFO);
    let mut s = ControllerSlave::initialize(&mut v, 0.0).expect("initialize");
    // Before any update: the feed-forward U_d / stride = 0.15 / 0.145.
    assert_eq!(v.real(Var::Tbf.vr()), 0.15 / 0.145);
    assert_eq!(v.integer(Var::Target.vr()), 1);
    let h = 0.02;
    let mut t = 0.0;
    let mut updates = 0;
    for _ in 0..50 {
        let distance_before = v.real(Var::Distance.vr());
        step(&mut s, &mut v, t, h);
        if v.real(Var::Distance.vr()) != distance_before {
            updates += 1;
        }
        t += h;
    }
    // 50 steps of 20 ms = 1 s: instants 0.1 ... 1.0 s minus the last (the
    // step that starts at 1.0 is not taken): 9 updates, each moving the
    // fish 0.015 m closer to the first waypoint, so each changes distance.
    assert_eq!(updates, 9);
    // Straight at the set speed: no steering, tbf at the feed-forward.
    assert_eq!(v.real(Var::TailOffset.vr()), 0.0);
    assert!((v.real(Var::Tbf.vr()) - 0.15 / 0.145).abs() < 1e-9);
    assert!((v.real(Var::MeanSpeed.vr()) - 0.15).abs() < 1e-9);
}

#[test]
fn a_serialized_state_continues_bit_identically() {
    let mut v = Values::at_start(&MODEL_INFO);
    let mut s = ControllerSlave::initialize(&mut v, 0.0).expect("initialize");
    let h = 0.02;
    for k in 0..37 {
        step(&mut s, &mut v, k as f64 * h, h);
    }
    let mut bytes = Vec::new();
    s.serialize(&mut bytes);
    // 10 scalars and 37 samples of 4 words.
    assert_eq!(bytes.len(), 8 * (10 + 4 * 37));
    let mut copy = ControllerSlave::deserialize(&bytes, &v).expect("deserialize");
    let mut v2 = v.clone();
    for k in 37..120 {
        step(&mut s, &mut v, k as f64 * h, h);
        step(&mut copy, &mut v2, k as f64 * h, h);
    }
    assert_eq!(v, v2);
    // Truncated and inconsistent states are refused.
    assert!(ControllerSlave::deserialize(&bytes[..bytes.len() - 8], &v).is_err());
    assert!(ControllerSlave::deserialize(&bytes[..40], &v).is_err());
    let mut bad = bytes.clone();
    bad[64..72].copy_from_slice(&99.0f64.to_bits().to_le_bytes());
    assert!(
        ControllerSlave::deserialize(&bad, &v).is_err(),
        "target 99 of 4"
    );
}

#[test]
fn inconsistent_tbf_limits_are_refused_at_initialization() {
    let mut v = Values::at_start(&MODEL_INFO);
    v.set_real(Var::TbfMin.vr(), 2.0);
    v.set_real(Var::TbfMax.vr(), 1.0);
    let e = ControllerSlave::initialize(&mut v, 0.0).expect_err("tbf_min > tbf_max");
    assert!(e.contains("tbf_min"), "{e}");
}
