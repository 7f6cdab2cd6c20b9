//! What the FMI 2.0 ([`fmi2::model_description`](crate::fmi2::model_description))
//! and FMI 3.0 ([`fmi3::model_description`](crate::fmi3::model_description))
//! modelDescription.xml write alike from a [`ModelInfo`]: the generation
//! tool, a variable's common attributes and those of its type, the
//! UnitDefinitions, the LogCategories and the DefaultExperiment. Each
//! version's writer puts them in its own elements, in the order its XSD
//! asks for.

use std::collections::HashSet;

use crate::rules::allowed_initials;
use crate::variables::{ModelInfo, Start, Unit, VarType, Variable};
use crate::xml::{XmlWriter, format_f64};

/// The `generationTool` attribute: this layer and its version (the model's
/// own version is the `version` attribute).
pub fn generation_tool(_info: &ModelInfo) -> String {
    concat!("fmi-layer ", env!("CARGO_PKG_VERSION")).to_owned()
}

/// An XML attribute.
pub(crate) fn attr(key: &'static str, value: impl Into<String>) -> (&'static str, String) {
    (key, value.into())
}

/// An XML attribute of type boolean.
pub(crate) fn bool_attr(key: &'static str, value: bool) -> (&'static str, String) {
    (key, if value { "true" } else { "false" }.to_owned())
}

/// Integer min/max are stored as `f64` in the table; written as integers.
fn integer_bound(x: f64) -> String {
    if x.fract() == 0.0 && x >= f64::from(i32::MIN) && x <= f64::from(i32::MAX) {
        format!("{}", x as i64)
    } else {
        format_f64(x)
    }
}

/// The units the variables use, and those of `extra`, in the order of the
/// unit table.
pub(crate) fn used_units<'a>(info: &'a ModelInfo, extra: &[&str]) -> Vec<&'a Unit> {
    let used: HashSet<&str> = info
        .variables
        .iter()
        .filter_map(|v| v.unit)
        .chain(extra.iter().copied())
        .collect();
    info.units
        .iter()
        .filter(|u| used.contains(u.name))
        .collect()
}

/// The attributes of a variable that FMI 2.0 and FMI 3.0 write alike, in
/// their order: name, valueReference, description, causality, variability
/// and initial (where the combination allows one).
pub(crate) fn variable_attrs(vr: usize, v: &Variable) -> Vec<(&'static str, String)> {
    let mut attrs = vec![attr("name", v.name), attr("valueReference", vr.to_string())];
    if !v.description.is_empty() {
        attrs.push(attr("description", v.description));
    }
    attrs.push(attr("causality", v.causality.keyword()));
    attrs.push(attr("variability", v.variability.keyword()));
    if let Some(initial) = v.initial
        && !allowed_initials(v.causality, v.variability).is_empty()
    {
        attrs.push(attr("initial", initial.keyword()));
    }
    attrs
}

/// The attributes of a variable's type that FMI 2.0 and FMI 3.0 write
/// alike, appended to `attrs`: unit and displayUnit (of a Real), min and
/// max (of a Real or an Integer), then the start value of a Real, an
/// Integer or a Boolean (a String start is written differently by each).
pub(crate) fn push_type_attrs(attrs: &mut Vec<(&'static str, String)>, v: &Variable) {
    if v.var_type == VarType::Real {
        if let Some(unit) = v.unit {
            attrs.push(attr("unit", unit));
        }
        if let Some(display_unit) = v.display_unit {
            attrs.push(attr("displayUnit", display_unit));
        }
    }
    let bound = |x: f64| match v.var_type {
        VarType::Integer => integer_bound(x),
        _ => format_f64(x),
    };
    if matches!(v.var_type, VarType::Real | VarType::Integer) {
        if let Some(min) = v.min {
            attrs.push(attr("min", bound(min)));
        }
        if let Some(max) = v.max {
            attrs.push(attr("max", bound(max)));
        }
    }
    match v.start {
        Some(Start::Real(x)) => attrs.push(attr("start", format_f64(x))),
        Some(Start::Integer(x)) => attrs.push(attr("start", x.to_string())),
        Some(Start::Boolean(x)) => attrs.push(bool_attr("start", x)),
        Some(Start::String(_)) | None => {}
    }
}

/// UnitDefinitions (after a blank line), absent when `units` is empty.
pub(crate) fn unit_definitions(w: &mut XmlWriter, units: &[&Unit]) {
    if units.is_empty() {
        return;
    }
    w.blank();
    w.open("UnitDefinitions", &[]);
    for unit in units {
        w.open("Unit", &[attr("name", unit.name)]);
        let b = unit.base;
        let exponents = [
            ("kg", b.kg),
            ("m", b.m),
            ("s", b.s),
            ("A", b.a),
            ("K", b.k),
            ("mol", b.mol),
            ("cd", b.cd),
            ("rad", b.rad),
        ];
        let base_attrs: Vec<_> = exponents
            .iter()
            .filter(|(_, e)| *e != 0)
            .map(|(k, e)| (*k, e.to_string()))
            .collect();
        w.empty("BaseUnit", &base_attrs);
        for du in unit.display_units {
            let mut du_attrs = vec![attr("name", du.name), attr("factor", format_f64(du.factor))];
            if du.offset != 0.0 {
                du_attrs.push(attr("offset", format_f64(du.offset)));
            }
            w.empty("DisplayUnit", &du_attrs);
        }
        w.close("Unit");
    }
    w.close("UnitDefinitions");
}

/// LogCategories (after a blank line), absent when the model has none;
/// then DefaultExperiment (after a blank line).
pub(crate) fn log_categories_and_default_experiment(w: &mut XmlWriter, info: &ModelInfo) {
    if !info.log_categories.is_empty() {
        w.blank();
        w.open("LogCategories", &[]);
        for c in info.log_categories {
            let mut attrs = vec![attr("name", c.name)];
            if !c.description.is_empty() {
                attrs.push(attr("description", c.description));
            }
            w.empty("Category", &attrs);
        }
        w.close("LogCategories");
    }

    w.blank();
    let de = info.default_experiment;
    w.empty(
        "DefaultExperiment",
        &[
            attr("startTime", format_f64(de.start_time)),
            attr("stopTime", format_f64(de.stop_time)),
            attr("stepSize", format_f64(de.step_size)),
        ],
    );
}
