//! The FMI 2.0 modelDescription.xml, derived from a [`ModelInfo`]:
//! [`model_description_xml`] writes the file from the table, which should
//! pass [`check_table`] first; the parts the FMI 3.0 XML writes alike are
//! in [`crate::description`].
//!
//! The XML is written by hand with [`XmlWriter`]: the `fmi-schema` crate
//! (0.8) was evaluated and set aside because its FMI 2.0 `Real` and
//! `Integer` elements have no `unit`, `displayUnit`, `min` or `max`, its
//! writer omits an empty `dependencies` list (which changes its meaning from
//! "depends on nothing" to "depends on everything"), and it writes
//! `LogCategories` and `DefaultExperiment` before `UnitDefinitions`, an
//! order the FMI 2.0 XSD rejects. A test parses the output with two
//! independent readers instead.

use crate::description::{
    attr, bool_attr, generation_tool, log_categories_and_default_experiment, push_type_attrs,
    unit_definitions, used_units, variable_attrs,
};
use crate::guid::guid_with;
#[cfg(doc)]
use crate::rules::check_table;
use crate::rules::is_initial_unknown_in;
use crate::slave::{Capabilities, Slave};
use crate::variables::{
    Causality, Initial, ModelInfo, Start, ValueReference, VarType, Variability, Variable,
};
use crate::xml::XmlWriter;

/// The FMI 2.0 keyword of a causality ([`Causality::keyword`]).
pub fn causality_name(c: Causality) -> &'static str {
    c.keyword()
}

/// The FMI 2.0 keyword of a variability ([`Variability::keyword`]).
pub fn variability_name(v: Variability) -> &'static str {
    v.keyword()
}

/// The FMI 2.0 keyword of an `initial` attribute ([`Initial::keyword`]).
pub fn initial_name(i: Initial) -> &'static str {
    i.keyword()
}

/// The FMI 2.0 element name of a base type ([`VarType::element_name`]).
pub fn type_name(t: VarType) -> &'static str {
    t.element_name()
}

/// 1-based ScalarVariable indices of `refs`, ascending, without duplicates.
fn indices_of(refs: &[ValueReference], count: usize) -> Vec<usize> {
    // A value reference out of the table names nothing (the rule checks
    // report it); the XML index is the value reference plus one.
    let mut out: Vec<usize> = refs
        .iter()
        .map(|&vr| vr as usize)
        .filter(|&vr| vr < count)
        .map(|vr| vr + 1)
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

fn unknown(w: &mut XmlWriter, index: usize, deps: &[usize]) {
    let list = deps
        .iter()
        .map(usize::to_string)
        .collect::<Vec<_>>()
        .join(" ");
    let mut attrs = vec![attr("index", index.to_string()), attr("dependencies", list)];
    // An empty list means "depends on none of the knowns"; the kinds are
    // left out then, as in the Reference FMUs.
    if !deps.is_empty() {
        attrs.push(attr(
            "dependenciesKind",
            vec!["dependent"; deps.len()].join(" "),
        ));
    }
    w.empty("Unknown", &attrs);
}

/// One list of ModelStructure (`Outputs`, `InitialUnknowns`): an `Unknown`
/// for each variable that `belongs`, with the dependencies `deps` names;
/// absent when no variable belongs.
fn unknowns(
    w: &mut XmlWriter,
    info: &ModelInfo,
    element: &str,
    belongs: impl Fn(u32, &Variable) -> bool,
    deps: impl Fn(&Variable) -> Vec<ValueReference>,
) {
    let members: Vec<(usize, &Variable)> = (0u32..)
        .zip(info.variables)
        .filter(|(vr, v)| belongs(*vr, v))
        .map(|(vr, v)| (vr as usize + 1, v))
        .collect();
    if members.is_empty() {
        return;
    }
    w.open(element, &[]);
    for (index, v) in &members {
        w.comment(v.name);
        unknown(w, *index, &indices_of(&deps(v), info.variables.len()));
    }
    w.close(element);
}

fn scalar_variable(w: &mut XmlWriter, index: usize, v: &Variable) {
    w.comment(&format!("index {index}"));
    w.open("ScalarVariable", &variable_attrs(index - 1, v));

    let mut type_attrs = Vec::new();
    push_type_attrs(&mut type_attrs, v);
    if let Some(Start::String(x)) = v.start {
        type_attrs.push(attr("start", x));
    }
    if let Some(state) = v.derivative {
        // The 1-based ScalarVariable index of the state.
        type_attrs.push(attr("derivative", (u64::from(state) + 1).to_string()));
    }
    w.empty(v.var_type.element_name(), &type_attrs);
    w.close("ScalarVariable");
}

/// The modelDescription.xml of a Co-Simulation FMU described by `info`
/// (a model without Model Exchange; for any model see
/// [`model_description_xml_of`]).
///
/// Deterministic: the same table gives the same bytes (no
/// generationDateAndTime). Variables are written in value-reference order,
/// so a variable's ScalarVariable index is its value reference plus one.
/// The table should pass [`check_table`] first; this function writes what
/// it is given.
pub fn model_description_xml(info: &ModelInfo) -> String {
    model_description_xml_with(info, &Capabilities::CO_SIMULATION)
}

/// The modelDescription.xml of model `S`: with `<ModelExchange>` when it
/// offers Model Exchange.
pub fn model_description_xml_of<S: Slave>() -> String {
    model_description_xml_with(S::info(), &Capabilities::of::<S>())
}

/// The modelDescription.xml of the FMU described by `info`, with a
/// `<ModelExchange>` element (before `<CoSimulation>`, as the XSD orders
/// them) when the `capabilities` have one, and
/// `providesDirectionalDerivative` on both interfaces as they say. Continuous states are written
/// whenever the table has derivatives: the `derivative` attribute of each
/// derivative's Real, ModelStructure/Derivatives (one Unknown per
/// derivative, with its `depends_on`), and the states and derivatives with
/// initial approx or calculated among the InitialUnknowns.
pub fn model_description_xml_with(info: &ModelInfo, capabilities: &Capabilities) -> String {
    let model_exchange = capabilities.model_exchange.as_ref();
    let directional = capabilities.provides_directional_derivative;
    let mut w = XmlWriter::new();
    w.open_wrapped(
        "fmiModelDescription",
        &[
            attr("fmiVersion", "2.0"),
            attr("modelName", info.model_name),
            attr("guid", guid_with(info, capabilities)),
            attr("description", info.description),
            attr("version", info.version),
            attr("generationTool", generation_tool(info)),
            attr("variableNamingConvention", "flat"),
            attr(
                "numberOfEventIndicators",
                model_exchange
                    .map_or(0, |me| me.number_of_event_indicators)
                    .to_string(),
            ),
        ],
    );
    if model_exchange.is_some() {
        w.blank();
        w.empty_wrapped(
            "ModelExchange",
            &[
                attr("modelIdentifier", info.model_identifier),
                bool_attr("needsExecutionTool", false),
                bool_attr("completedIntegratorStepNotNeeded", false),
                bool_attr("canBeInstantiatedOnlyOncePerProcess", false),
                bool_attr("canNotUseMemoryManagementFunctions", true),
                bool_attr("canGetAndSetFMUstate", true),
                bool_attr("canSerializeFMUstate", true),
                bool_attr("providesDirectionalDerivative", directional),
            ],
        );
    }
    w.blank();
    w.empty_wrapped(
        "CoSimulation",
        &[
            attr("modelIdentifier", info.model_identifier),
            bool_attr("needsExecutionTool", false),
            bool_attr("canHandleVariableCommunicationStepSize", true),
            bool_attr("canInterpolateInputs", info.can_interpolate_inputs),
            attr(
                "maxOutputDerivativeOrder",
                info.max_output_derivative_order.to_string(),
            ),
            bool_attr("canRunAsynchronuously", false),
            bool_attr("canBeInstantiatedOnlyOncePerProcess", false),
            bool_attr("canNotUseMemoryManagementFunctions", true),
            bool_attr("canGetAndSetFMUstate", true),
            bool_attr("canSerializeFMUstate", true),
            bool_attr("providesDirectionalDerivative", directional),
        ],
    );

    unit_definitions(&mut w, &used_units(info, &[]));
    log_categories_and_default_experiment(&mut w, info);

    w.blank();
    w.open("ModelVariables", &[]);
    for (i, v) in info.variables.iter().enumerate() {
        scalar_variable(&mut w, i + 1, v);
    }
    w.close("ModelVariables");

    w.blank();
    w.open("ModelStructure", &[]);
    unknowns(
        &mut w,
        info,
        "Outputs",
        |_, v| v.causality == Causality::Output,
        |v| v.step_dependencies(info.variables),
    );
    unknowns(
        &mut w,
        info,
        "Derivatives",
        |_, v| v.derivative.is_some(),
        |v| v.step_dependencies(info.variables),
    );
    unknowns(
        &mut w,
        info,
        "InitialUnknowns",
        |vr, _| is_initial_unknown_in(info, vr),
        |v| v.initial_dependencies(info.variables),
    );
    w.close("ModelStructure");
    w.blank();
    w.close("fmiModelDescription");
    w.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_tables::{GOOD, info};

    #[test]
    fn xml_of_small_table() {
        let xml = model_description_xml(&info(GOOD));
        // The variable u is index 1, k index 2, y index 3.
        assert!(xml.contains(
            "<Real unit=\"rad\" displayUnit=\"deg\" min=\"-1\" max=\"1\" start=\"0.5\"/>"
        ));
        assert!(
            xml.contains(
                "<Unknown index=\"3\" dependencies=\"1\" dependenciesKind=\"dependent\"/>"
            )
        );
        assert!(xml.contains(
            "<Unknown index=\"3\" dependencies=\"1 2\" dependenciesKind=\"dependent dependent\"/>"
        ));
        assert!(
            xml.contains("<DefaultExperiment startTime=\"0\" stopTime=\"1\" stepSize=\"0.1\"/>")
        );
        assert!(xml.contains(concat!(
            "generationTool=\"fmi-layer ",
            env!("CARGO_PKG_VERSION"),
            "\""
        )));
        // Inputs carry no initial attribute.
        assert!(!xml.contains("causality=\"input\" variability=\"continuous\" initial"));
        // The same table gives the same bytes.
        assert_eq!(xml, model_description_xml(&info(GOOD)));
    }

    #[test]
    fn empty_dependencies_are_written_as_empty_list() {
        static T: &[Variable] = &[Variable::real_output("y")];
        let xml = model_description_xml(&info(T));
        // Absent would mean "depends on all knowns"; empty means "on none".
        assert_eq!(
            xml.matches("<Unknown index=\"1\" dependencies=\"\"/>")
                .count(),
            2
        );
    }
}
