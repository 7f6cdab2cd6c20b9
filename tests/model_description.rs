//! modelDescription.xml at the repository root is generated from the
//! variable table (`fish::table::MODEL_INFO`) and must never drift from it.
//!
//! `UPDATE_MODEL_DESCRIPTION=1 cargo test --test model_description`
//! rewrites the file; without it the test fails on any difference. Two
//! independent XML readers then parse the committed file back: the
//! `fmi-rs` crate (CATIA-Systems, with its FMI 2.0 `validate()`) and
//! rust-fmi's `fmi-schema`.

use std::path::PathBuf;

use fish::slave::FishSlave;
use fish::table::MODEL_INFO;
use fmi_layer::fmi2::model_description::model_description_xml_of;
use fmi_layer::guid::guid_of;
use fmi_layer::rules::{check_table, effective_initial};
use fmi_layer::variables::{Causality, Initial, Start, VarType, Variability};

fn committed_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("modelDescription.xml")
}

fn committed() -> String {
    std::fs::read_to_string(committed_path()).unwrap_or_else(|e| {
        panic!(
            "cannot read {}: {e}; create it with UPDATE_MODEL_DESCRIPTION=1 cargo test --test model_description",
            committed_path().display()
        )
    })
}

#[test]
fn committed_file_matches_the_table() {
    let generated = model_description_xml_of::<FishSlave>();
    if std::env::var_os("UPDATE_MODEL_DESCRIPTION").is_some_and(|v| v == "1") {
        std::fs::write(committed_path(), &generated).expect("write modelDescription.xml");
        eprintln!("rewrote {}", committed_path().display());
        return;
    }
    let on_disk = committed();
    if on_disk != generated {
        let (line, (a, b)) = on_disk
            .lines()
            .zip(generated.lines())
            .enumerate()
            .find(|(_, (a, b))| a != b)
            .map(|(i, ab)| (i + 1, ab))
            .unwrap_or((
                on_disk.lines().count().min(generated.lines().count()) + 1,
                ("<end>", "<end>"),
            ));
        panic!(
            "modelDescription.xml has drifted from the variable table (src/table.rs).\n\
             first difference at line {line}:\n  committed: {a}\n  generated: {b}\n\
             Regenerate it with `UPDATE_MODEL_DESCRIPTION=1 cargo test --test model_description` \
             and commit it."
        );
    }
}

#[test]
fn table_is_legal_fmi_2() {
    assert_eq!(check_table(&MODEL_INFO), Vec::<String>::new());
}

/// Parses an `xs:double` the way an importer would (Rust's parser accepts
/// the decimal and exponent forms the writer uses).
fn number(s: &Option<String>) -> Option<f64> {
    s.as_deref().map(|s| s.parse().expect("a number"))
}

#[test]
fn fmi_rs_parses_and_validates_it() {
    use fmi_rs::model_description::fmi2 as md;

    let xml = committed();
    let d = md::ModelDescription::from_string(&xml).expect("fmi-rs parses modelDescription.xml");
    let problems: Vec<String> = d.validate().into_iter().map(|p| p.message).collect();
    assert_eq!(
        problems,
        Vec::<String>::new(),
        "fmi-rs validate() found problems"
    );

    assert_eq!(d.guid, guid_of::<FishSlave>());
    assert_eq!(d.modelName, MODEL_INFO.model_name);
    assert_eq!(
        d.generationTool.as_deref(),
        Some(fmi_layer::description::generation_tool(&MODEL_INFO).as_str())
    );
    assert_eq!(
        d.generationDateAndTime, None,
        "a timestamp would make the file irreproducible"
    );
    assert_eq!(d.numberOfEventIndicators, 0);
    let cs = d.coSimulation.as_ref().expect("CoSimulation");
    assert_eq!(cs.modelIdentifier, "fish");
    assert!(cs.canHandleVariableCommunicationStepSize);
    assert!(cs.canGetAndSetFMUstate);
    assert!(cs.canSerializeFMUstate);
    assert!(cs.canNotUseMemoryManagementFunctions);
    assert!(!cs.needsExecutionTool);
    assert!(!cs.canBeInstantiatedOnlyOncePerProcess);
    assert!(cs.providesDirectionalDerivative);
    assert_eq!(cs.canInterpolateInputs, MODEL_INFO.can_interpolate_inputs);
    assert_eq!(
        cs.maxOutputDerivativeOrder,
        MODEL_INFO.max_output_derivative_order
    );

    let de = d.defaultExperiment.as_ref().expect("DefaultExperiment");
    assert_eq!(number(&de.startTime), Some(0.0));
    assert_eq!(number(&de.stopTime), Some(30.0));
    assert_eq!(number(&de.stepSize), Some(0.01));

    let categories: Vec<&str> = d.logCategories.iter().map(|c| c.name.as_str()).collect();
    for required in ["logStatusWarning", "logStatusError", "logAll"] {
        assert!(
            categories.contains(&required),
            "LogCategories lacks {required}"
        );
    }

    // Every variable, attribute by attribute, against the table.
    assert_eq!(d.modelVariables.len(), MODEL_INFO.variables.len());
    for (i, (sv, v)) in d
        .modelVariables
        .iter()
        .zip(MODEL_INFO.variables)
        .enumerate()
    {
        assert_eq!(sv.name, v.name);
        assert_eq!(sv.valueReference as usize, i, "{}: vr = index", v.name);
        assert_eq!(
            sv.description.as_deref().unwrap_or(""),
            v.description,
            "{}",
            v.name
        );
        let causality = match v.causality {
            Causality::Parameter => md::Causality::Parameter,
            Causality::CalculatedParameter => md::Causality::CalculatedParameter,
            Causality::Input => md::Causality::Input,
            Causality::Output => md::Causality::Output,
            Causality::Local => md::Causality::Local,
            Causality::Independent => md::Causality::Independent,
        };
        assert_eq!(sv.causality, causality, "{}", v.name);
        let variability = match v.variability {
            Variability::Constant => md::Variability::Constant,
            Variability::Fixed => md::Variability::Fixed,
            Variability::Tunable => md::Variability::Tunable,
            Variability::Discrete => md::Variability::Discrete,
            Variability::Continuous => md::Variability::Continuous,
        };
        assert_eq!(sv.variability, variability, "{}", v.name);
        // fmi-rs fills in the FMI 2.0 default where the attribute is absent,
        // and takes an input (which may not carry the attribute) as exact.
        let initial = if v.causality == Causality::Input {
            Some(Initial::Exact)
        } else {
            effective_initial(v)
        };
        let initial = initial.map(|i| match i {
            Initial::Exact => md::Initial::Exact,
            Initial::Approx => md::Initial::Approx,
            Initial::Calculated => md::Initial::Calculated,
        });
        assert_eq!(sv.initial, initial, "{}", v.name);
        match (&sv.variableType, v.var_type) {
            (
                md::VariableType::Real {
                    unit,
                    displayUnit,
                    min,
                    max,
                    start,
                    ..
                },
                VarType::Real,
            ) => {
                assert_eq!(unit.as_deref(), v.unit, "{}", v.name);
                assert_eq!(displayUnit.as_deref(), v.display_unit, "{}", v.name);
                // Bit-exact round trip of every number.
                assert_eq!(
                    number(min).map(f64::to_bits),
                    v.min.map(f64::to_bits),
                    "{}",
                    v.name
                );
                assert_eq!(
                    number(max).map(f64::to_bits),
                    v.max.map(f64::to_bits),
                    "{}",
                    v.name
                );
                let table_start = match v.start {
                    Some(Start::Real(x)) => Some(x.to_bits()),
                    _ => None,
                };
                assert_eq!(number(start).map(f64::to_bits), table_start, "{}", v.name);
            }
            (md::VariableType::Boolean { start, .. }, VarType::Boolean) => {
                let table_start = match v.start {
                    Some(Start::Boolean(b)) => Some(b.to_string()),
                    _ => None,
                };
                assert_eq!(start.clone(), table_start, "{}", v.name);
            }
            (md::VariableType::Integer { start, .. }, VarType::Integer) => {
                let table_start = match v.start {
                    Some(Start::Integer(n)) => Some(n.to_string()),
                    _ => None,
                };
                assert_eq!(start.clone(), table_start, "{}", v.name);
            }
            (md::VariableType::String { start, .. }, VarType::String) => {
                let table_start = match v.start {
                    Some(Start::String(s)) => Some(s.to_owned()),
                    _ => None,
                };
                assert_eq!(start.clone(), table_start, "{}", v.name);
            }
            (t, ty) => panic!("{}: XML type {} but table type {ty:?}", v.name, t.name()),
        }
    }

    // fmi-rs 0.3.4 reads FMI 2.0 units from an element spelled
    // "UnitDefintions", so it never sees them; fmi_schema_deserializes_it
    // checks the units instead.

    // ModelStructure: outputs in index order with their dependencies.
    let outputs: Vec<(u32, Vec<u32>)> = MODEL_INFO
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| {
            let mut deps: Vec<u32> = v
                .step_dependencies(MODEL_INFO.variables)
                .iter()
                .map(|vr| vr + 1)
                .collect();
            deps.sort_unstable();
            (i as u32 + 1, deps)
        })
        .collect();
    let parsed: Vec<(u32, Vec<u32>)> = d
        .outputs
        .iter()
        .map(|u| {
            (
                u.index,
                u.dependencies
                    .clone()
                    .expect("dependencies present (empty means none)"),
            )
        })
        .collect();
    assert_eq!(parsed, outputs);
    for u in d.outputs.iter().chain(&d.initialUnknowns) {
        let n = u.dependencies.as_ref().map_or(0, Vec::len);
        assert_eq!(u.dependenciesKind.as_ref().map_or(0, Vec::len), n);
    }
    let initial_unknowns: Vec<u32> = d.initialUnknowns.iter().map(|u| u.index).collect();
    let mut sorted = initial_unknowns.clone();
    sorted.sort_unstable();
    assert_eq!(initial_unknowns, sorted, "InitialUnknowns in index order");
}

#[test]
fn fmi_schema_deserializes_it() {
    use fmi_schema::fmi2::{Causality as C, Fmi2ModelDescription, ScalarVariableElement};

    let xml = committed();
    let d: Fmi2ModelDescription =
        fmi_schema::deserialize(&xml).expect("fmi-schema reads modelDescription.xml");
    assert_eq!(d.fmi_version, "2.0");
    assert_eq!(d.guid, guid_of::<FishSlave>());
    assert_eq!(d.variable_naming_convention.as_deref(), Some("flat"));
    let cs = d.co_simulation.as_ref().expect("CoSimulation");
    assert_eq!(cs.model_identifier, MODEL_INFO.model_identifier);
    assert_eq!(cs.can_handle_variable_communication_step_size, Some(true));
    assert_eq!(cs.can_not_use_memory_management_functions, Some(true));

    let vars = &d.model_variables.variables;
    assert_eq!(vars.len(), MODEL_INFO.variables.len());
    for (i, (sv, v)) in vars.iter().zip(MODEL_INFO.variables).enumerate() {
        assert_eq!(sv.name, v.name);
        assert_eq!(sv.value_reference as usize, i);
        let c = match v.causality {
            Causality::Parameter => C::Parameter,
            Causality::CalculatedParameter => C::CalculatedParameter,
            Causality::Input => C::Input,
            Causality::Output => C::Output,
            Causality::Local => C::Local,
            Causality::Independent => C::Independent,
        };
        assert_eq!(sv.causality, c, "{}", v.name);
        match (&sv.elem, v.start) {
            (ScalarVariableElement::Real(r), Some(Start::Real(x))) => {
                assert_eq!(r.start.map(f64::to_bits), Some(x.to_bits()), "{}", v.name);
            }
            (ScalarVariableElement::Real(r), None) => assert_eq!(r.start, None, "{}", v.name),
            (ScalarVariableElement::Boolean(b), Some(Start::Boolean(x))) => {
                assert_eq!(b.start, Some(x), "{}", v.name);
            }
            (ScalarVariableElement::Integer(n), Some(Start::Integer(x))) => {
                assert_eq!(n.start, Some(x), "{}", v.name);
            }
            (e, s) => panic!("{}: element {e:?} with table start {s:?}", v.name),
        }
    }

    let n_outputs = MODEL_INFO
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .count();
    assert_eq!(d.model_structure.outputs.unknowns.len(), n_outputs);
    let units = d.unit_definitions.as_ref().expect("UnitDefinitions");
    let used: std::collections::BTreeSet<&str> =
        MODEL_INFO.variables.iter().filter_map(|v| v.unit).collect();
    let declared: std::collections::BTreeSet<&str> =
        units.units.iter().map(|u| u.name.as_str()).collect();
    assert_eq!(
        declared, used,
        "UnitDefinitions holds exactly the units in use"
    );

    // Every unit used is declared, with the table's exponents and factors.
    for v in MODEL_INFO.variables {
        let Some(unit) = v.unit else { continue };
        let declared = units
            .units
            .iter()
            .find(|u| u.name == unit)
            .unwrap_or_else(|| panic!("unit {unit} of {} not in UnitDefinitions", v.name));
        let table = MODEL_INFO
            .units
            .iter()
            .find(|u| u.name == unit)
            .expect("in table");
        let b = declared.base_unit.as_ref().expect("BaseUnit");
        let t = table.base;
        assert_eq!(
            [b.kg, b.m, b.s, b.a, b.k, b.mol, b.cd, b.rad].map(|e| e.unwrap_or(0)),
            [t.kg, t.m, t.s, t.a, t.k, t.mol, t.cd, t.rad],
            "{unit}"
        );
        assert_eq!((b.factor, b.offset), (None, None), "{unit} is SI");
        if let Some(du) = v.display_unit {
            let x = declared
                .display_unit
                .iter()
                .find(|d| d.name == du)
                .unwrap_or_else(|| panic!("display unit {du} not under {unit}"));
            let t = table
                .display_units
                .iter()
                .find(|d| d.name == du)
                .expect("in table");
            assert_eq!(x.factor.map(f64::to_bits), Some(t.factor.to_bits()), "{du}");
            assert_eq!(
                x.offset.unwrap_or(0.0).to_bits(),
                t.offset.to_bits(),
                "{du}"
            );
        }
    }
}
