//! The variable tables of the fish with 1 to 8 tail links, as build.rs
//! generates them from src/table/template.rs.in: each is legal FMI 2.0
//! and valid for an independent validator (fmi-rs), has the variables of
//! every joint under one name pattern and nothing of a joint it lacks, its
//! own GUID, bindings that reach every field of the model, and a model
//! that steps. The two-link table is fish.fmu's: its XML is the committed
//! one (tests/model_description.rs), bit for bit.

use fish::model::{Inputs, Outputs};
use fish::slave::FishSlaveOf;
use fish::table::{self, TailTable};
use fmi_layer::fmi2::model_description::model_description_xml_of;
use fmi_layer::guid::guid_of;
use fmi_layer::model_exchange::states;
use fmi_layer::rules::check_table;
use fmi_layer::slave::{Slave, Values};
use fmi_layer::variables::{Causality, VarType};

/// The per-joint variables, `{j}` the joint's number (1 at the head).
const PER_JOINT: [&str; 9] = [
    "theta{j}",
    "theta{j}_ref",
    "servo_torque{j}",
    "servo_current{j}",
    "link{j}_length",
    "link{j}_mass",
    "dtheta{j}",
    "der(theta{j})",
    "der(dtheta{j})",
];

/// Every check of this file on the table `T` of `n` links; returns its GUID.
fn check<T: TailTable>(n: usize) -> String {
    let info = T::info();
    assert_eq!(T::LINKS, n);
    assert_eq!(check_table(info), Vec::<String>::new(), "{n} links");
    let id = if n == 2 {
        "fish".to_string()
    } else {
        format!("fish{n}links")
    };
    assert_eq!(info.model_identifier, id);

    // The names: every joint's, none of joint n + 1, and the rest of the
    // table as fish.fmu's (9 per-joint variables each).
    let names: Vec<&str> = info.variables.iter().map(|v| v.name).collect();
    for pattern in PER_JOINT {
        for j in 1..=n + 1 {
            let name = pattern.replace("{j}", &j.to_string());
            assert_eq!(names.contains(&name.as_str()), j <= n, "{n} links: {name}");
        }
    }
    assert_eq!(
        names.len(),
        table::links2::VARIABLES.len() + 9 * n - 18,
        "{n} links"
    );

    // fmi-rs parses and validates the XML; its GUID is the table's.
    use fmi_rs::model_description::fmi2 as md;
    let xml = model_description_xml_of::<FishSlaveOf<T>>();
    let d = md::ModelDescription::from_string(&xml).expect("fmi-rs parses it");
    let problems: Vec<String> = d.validate().into_iter().map(|p| p.message).collect();
    assert_eq!(problems, Vec::<String>::new(), "{n} links");
    let guid = guid_of::<FishSlaveOf<T>>();
    assert_eq!(d.guid, guid);

    // The continuous states: the model's y, each with its der(...).
    let pairs: Vec<_> = states(info).collect();
    assert_eq!(pairs.len(), 13 + 2 * n, "{n} links");
    for &(der, state) in &pairs {
        let (d, s) = (
            &info.variables[der as usize],
            &info.variables[state as usize],
        );
        assert_eq!(d.name, format!("der({})", s.name));
    }

    // Every parameter and input, moved off its start value (and each
    // input's derivative off 0), changes what the model is given, and no
    // two change it alike: none is bound to nothing, none to another's
    // field (fish.fmu's bindings are the n = 2 case).
    let start = Values::at_start(info);
    let given = |values: &Values| {
        let (mut inputs, mut rates) = (Inputs::DEFAULT, Inputs::CONSTANT);
        T::read_inputs(values, &mut inputs);
        T::read_input_derivatives(values, &mut rates);
        (T::model_from(values), inputs, rates)
    };
    let mut seen = vec![given(&start)];
    for (vr, v) in (0u32..).zip(info.variables) {
        if !matches!(v.causality, Causality::Parameter | Causality::Input) {
            continue;
        }
        let mut moved = vec![];
        let mut values = start.clone();
        match v.var_type {
            VarType::Real => values.set_real(vr, 1.5 * values.real(vr) + 0.25),
            VarType::Boolean => values.set_boolean(vr, !values.boolean(vr)),
            other => panic!("{}: no {other:?} variables in the fish", v.name),
        }
        moved.push(values);
        if v.causality == Causality::Input {
            let mut values = start.clone();
            values.set_real_derivative(vr, 0.5);
            moved.push(values);
        }
        for values in moved {
            let now = given(&values);
            assert!(
                !seen.contains(&now),
                "{n} links: {} sets no field of its own",
                v.name
            );
            seen.push(now);
        }
    }
    // The default tail: the paper's for two links, else equal shares of
    // its 0.30 m and 0.25 kg.
    let ((_, links), _, _) = &seen[0];
    assert_eq!(links.len(), n);
    let length: f64 = links.iter().map(|l| l.length).sum();
    let mass: f64 = links.iter().map(|l| l.mass).sum();
    assert!((length - 0.30).abs() < 1e-15 && (mass - 0.25).abs() < 1e-15);

    // The slave starts, steps, and writes every joint's outputs.
    let mut values = Values::at_start(info);
    let mut slave = FishSlaveOf::<T>::initialize(&mut values, 0.0).expect("starts");
    slave.do_step(&mut values, 0.0, 0.5).expect("steps");
    assert_eq!(slave.fish().links(), n);
    let o: &Outputs = slave.fish().outputs();
    for j in 0..n {
        let vr = names
            .iter()
            .position(|&name| name == format!("theta{}", j + 1))
            .expect("theta") as u32;
        assert_eq!(values.real(vr).to_bits(), o.joint(j).theta.to_bits());
    }
    guid
}

#[test]
fn every_tail_from_one_to_eight_links_has_a_valid_table_of_its_own() {
    let guids = [
        check::<table::links1::Table>(1),
        check::<table::links2::Table>(2),
        check::<table::links3::Table>(3),
        check::<table::links4::Table>(4),
        check::<table::links5::Table>(5),
        check::<table::links6::Table>(6),
        check::<table::links7::Table>(7),
        check::<table::links8::Table>(8),
    ];
    for (i, a) in guids.iter().enumerate() {
        for b in &guids[i + 1..] {
            assert_ne!(a, b);
        }
    }
    // fish.fmu's table is the two-link one.
    assert_eq!(guids[1], guid_of::<fish::slave::FishSlave>());
}
