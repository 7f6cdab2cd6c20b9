//! The FMI 3.0 modelDescription.xml, derived from the same [`ModelInfo`]
//! as the FMI 2.0 one: [`model_description_fmi3_xml_of`].
//!
//! The table maps directly: a Real is a `<Float64>`, an Integer an
//! `<Int32>`, a Boolean a `<Boolean>`, a String a `<String>` with a
//! `<Start>` element; causality, variability and initial keep their
//! keywords (FMI 3.0 has the same ones and the same legal combinations for
//! what the table uses); units, log categories and the default experiment
//! are written as for FMI 2.0. The differences FMI 3.0 makes:
//! - the `instantiationToken` is the FMI 2.0 GUID of the same table;
//! - the model identifier is given (the FMI 3.0 library is another file
//!   than the FMI 2.0 one, so it has another name);
//! - value references, not indices, identify variables in ModelStructure
//!   (`<Output>`, `<ContinuousStateDerivative>`, `<InitialUnknown>`), and a
//!   derivative's `derivative` attribute is its state's value reference;
//!   every value reference is the variable's one-based position in
//!   `ModelVariables` ([`VR_BASE`](super::VR_BASE): the table's plus one),
//!   so that a reader that takes them for FMI 2.0's indices (OMSimulator
//!   3.0) still reads the right variables;
//! - FMI 3.0 requires exactly one independent variable: `time`, with the
//!   value reference [`time_vr`] (one past the table's), listed last. Outputs and
//!   derivatives list it among their dependencies (the table's
//!   dependencies are on inputs and states; time is added, an
//!   over-approximation that is always safe);
//! - no input derivatives: FMI 3.0 passes them as variables of their own,
//!   which the table does not have, so `canInterpolateInputs` is false and
//!   inputs are held over a step (what the FMI 2.0 archive does when no
//!   derivative is set, as fmpy does).

use super::fmi3_vr;
use super::instance::{fmi3_type_name, time_vr};
use crate::description::{
    attr, bool_attr, generation_tool, log_categories_and_default_experiment, push_type_attrs,
    unit_definitions, used_units, variable_attrs,
};
use crate::guid::guid_of;
use crate::model_exchange::info_of;
use crate::rules::is_initial_unknown_in;
use crate::slave::Slave;
use crate::variables::{Causality, ModelInfo, Start, ValueReference, Variable};
use crate::xml::XmlWriter;

fn list(vrs: &[ValueReference]) -> String {
    vrs.iter().map(u32::to_string).collect::<Vec<_>>().join(" ")
}

/// The variable `v` of the table, under its FMI 3.0 value reference `vr`.
fn variable(w: &mut XmlWriter, vr: ValueReference, v: &Variable) {
    let mut attrs = variable_attrs(vr as usize, v);
    push_type_attrs(&mut attrs, v);
    let string_start = match v.start {
        Some(Start::String(x)) => Some(x),
        _ => None,
    };
    if let Some(state) = v.derivative {
        attrs.push(attr("derivative", fmi3_vr(state).to_string()));
    }
    let element = fmi3_type_name(v.var_type);
    match string_start {
        Some(s) => {
            w.open(element, &attrs);
            w.empty("Start", &[attr("value", s)]);
            w.close(element);
        }
        None => w.empty(element, &attrs),
    }
}

/// One kind of ModelStructure element (`Output`, ...): one for each
/// variable that `belongs` (given its table value reference), with the
/// dependencies `deps` names (FMI 3.0 value references), written under
/// FMI 3.0 value references.
fn unknowns(
    w: &mut XmlWriter,
    info: &ModelInfo,
    element: &str,
    belongs: impl Fn(ValueReference, &Variable) -> bool,
    deps: impl Fn(&Variable) -> Vec<ValueReference>,
) {
    let known = fmi3_vr(0)..=fmi3_vr(info.variables.len() as ValueReference);
    for (vr, v) in (0u32..).zip(info.variables) {
        if !belongs(vr, v) {
            continue;
        }
        let mut d: Vec<ValueReference> = deps(v);
        d.retain(|k| known.contains(k));
        d.sort_unstable();
        d.dedup();
        w.comment(v.name);
        let mut attrs = vec![
            attr("valueReference", fmi3_vr(vr).to_string()),
            attr("dependencies", list(&d)),
        ];
        if !d.is_empty() {
            attrs.push(attr(
                "dependenciesKind",
                vec!["dependent"; d.len()].join(" "),
            ));
        }
        w.empty(element, &attrs);
    }
}

/// The attributes of the ModelExchange or CoSimulation element: those the
/// two share, then `own`.
fn interface_attrs<S: Slave>(
    model_identifier: &str,
    own: impl IntoIterator<Item = (&'static str, String)>,
) -> Vec<(&'static str, String)> {
    let mut attrs = vec![
        attr("modelIdentifier", model_identifier),
        bool_attr("needsExecutionTool", false),
        bool_attr("canBeInstantiatedOnlyOncePerProcess", false),
        bool_attr("canGetAndSetFMUState", true),
        bool_attr("canSerializeFMUState", true),
        bool_attr(
            "providesDirectionalDerivative",
            S::PROVIDES_DIRECTIONAL_DERIVATIVE,
        ),
        bool_attr("providesAdjointDerivatives", false),
    ];
    attrs.extend(own);
    attrs
}

/// The FMI 3.0 modelDescription.xml of model `S` with `model_identifier`
/// (the name of its FMI 3.0 library): Co-Simulation, and Model Exchange
/// when the model offers it. Deterministic: the same table gives the same
/// bytes.
pub fn model_description_fmi3_xml_of<S: Slave>(model_identifier: &str) -> String {
    let info = S::info();
    let me = info_of::<S>();
    let time = time_vr::<S>();
    let mut w = XmlWriter::new();
    w.open_wrapped(
        "fmiModelDescription",
        &[
            attr("fmiVersion", "3.0"),
            attr("modelName", info.model_name),
            attr("instantiationToken", guid_of::<S>()),
            attr("description", info.description),
            attr("version", info.version),
            attr("generationTool", generation_tool(info)),
            attr("variableNamingConvention", "flat"),
        ],
    );
    if me.is_some() {
        w.blank();
        w.empty_wrapped(
            "ModelExchange",
            &interface_attrs::<S>(
                model_identifier,
                [bool_attr("needsCompletedIntegratorStep", true)],
            ),
        );
    }
    w.blank();
    w.empty_wrapped(
        "CoSimulation",
        &interface_attrs::<S>(
            model_identifier,
            [
                bool_attr("canHandleVariableCommunicationStepSize", true),
                bool_attr("canInterpolateInputs", false),
                attr("maxOutputDerivativeOrder", "0"),
                bool_attr("providesIntermediateUpdate", false),
                bool_attr("canReturnEarlyAfterIntermediateUpdate", false),
                bool_attr("hasEventMode", false),
            ],
        ),
    );

    unit_definitions(&mut w, &used_units(info, &["s"]));
    log_categories_and_default_experiment(&mut w, info);

    w.blank();
    w.open("ModelVariables", &[]);
    let has_seconds = info.units.iter().any(|u| u.name == "s");
    let mut time_attrs = vec![
        attr("name", "time"),
        attr("valueReference", time.to_string()),
        attr("description", "Simulation time (the independent variable)"),
        attr("causality", Causality::Independent.keyword()),
        attr("variability", "continuous"),
    ];
    if has_seconds {
        time_attrs.push(attr("unit", "s"));
    }
    for (vr, v) in (0u32..).zip(info.variables) {
        variable(&mut w, fmi3_vr(vr), v);
    }
    w.empty("Float64", &time_attrs);
    w.close("ModelVariables");

    w.blank();
    w.open("ModelStructure", &[]);
    let in_fmi3 = |d: Vec<ValueReference>| d.into_iter().map(fmi3_vr).collect::<Vec<_>>();
    let with_time = |d: Vec<ValueReference>| {
        let mut d = in_fmi3(d);
        d.push(time);
        d
    };
    unknowns(
        &mut w,
        info,
        "Output",
        |_, v| v.causality == Causality::Output,
        |v| with_time(v.step_dependencies(info.variables)),
    );
    unknowns(
        &mut w,
        info,
        "ContinuousStateDerivative",
        |_, v| v.derivative.is_some(),
        |v| with_time(v.step_dependencies(info.variables)),
    );
    unknowns(
        &mut w,
        info,
        "InitialUnknown",
        |vr, _| is_initial_unknown_in(info, vr),
        |v| in_fmi3(v.initial_dependencies(info.variables)),
    );
    w.close("ModelStructure");
    w.blank();
    w.close("fmiModelDescription");
    w.finish()
}
