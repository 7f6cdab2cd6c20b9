//! documentation/index.html: the template in `fmu/documentation/` filled
//! with the tables generated from the [`ModelInfo`].
//!
//! Placeholders are `{{key}}` for the values listed in [`render`], and
//! `{{var:NAME}}` for a variable name used in the prose or the examples:
//! it renders as `NAME` and fails the build if the table has no such
//! variable, so the documentation cannot drift from the interface.

use fmi_layer::description::generation_tool;
use fmi_layer::fmi2::model_description::{causality_name, type_name, variability_name};
use fmi_layer::variables::{Causality, ModelInfo, Start, Variable};
use fmi_layer::xml::{XmlWriter, format_f64};

/// Escapes text for HTML element content and double-quoted attributes:
/// the XML writer's escaping (`&`, `<`, `>`, `"` as entities; tab and line
/// breaks as character references, which HTML reads back unchanged).
pub fn escape(text: &str) -> String {
    XmlWriter::escape(text)
}

fn start_text(v: &Variable) -> String {
    match v.start {
        None => "calculated".to_owned(),
        Some(Start::Real(x)) => format_f64(x),
        Some(Start::Integer(x)) => x.to_string(),
        Some(Start::Boolean(x)) => x.to_string(),
        Some(Start::String(x)) => format!("\"{x}\""),
    }
}

fn range_text(v: &Variable) -> String {
    match (v.min, v.max) {
        (Some(a), Some(b)) => format!("[{}, {}]", format_f64(a), format_f64(b)),
        (Some(a), None) => format!("&ge; {}", format_f64(a)),
        (None, Some(b)) => format!("&le; {}", format_f64(b)),
        (None, None) => String::new(),
    }
}

fn unit_text(v: &Variable) -> String {
    match (v.unit, v.display_unit) {
        (Some(u), Some(d)) => format!("{} (shown in {})", escape(u), escape(d)),
        (Some(u), None) => escape(u),
        _ => String::new(),
    }
}

/// One table per causality present, in the order inputs, outputs,
/// parameters, calculated parameters, locals, independent.
pub fn variable_tables(info: &ModelInfo) -> String {
    let groups = [
        (Causality::Input, "Inputs"),
        (Causality::Output, "Outputs"),
        (Causality::Parameter, "Parameters"),
        (Causality::CalculatedParameter, "Calculated parameters"),
        (Causality::Local, "Local variables"),
        (Causality::Independent, "Independent variable"),
    ];
    let mut html = String::new();
    for (causality, title) in groups {
        let rows: Vec<(usize, &Variable)> = info
            .variables
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == causality)
            .collect();
        if rows.is_empty() {
            continue;
        }
        html.push_str(&format!(
            "<h3 id=\"{}\">{title} ({})</h3>\n<table>\n<thead><tr><th>Name</th><th>VR</th>\
             <th>Type</th><th>Variability</th><th>Unit</th><th>Start</th><th>Range</th>\
             <th>Description</th></tr></thead>\n<tbody>\n",
            causality_name(causality),
            rows.len()
        ));
        for (vr, v) in rows {
            html.push_str(&format!(
                "<tr><td><code>{}</code></td><td>{vr}</td><td>{}</td><td>{}</td><td>{}</td>\
                 <td>{}</td><td>{}</td><td>{}</td></tr>\n",
                escape(v.name),
                type_name(v.var_type),
                variability_name(v.variability),
                unit_text(v),
                escape(&start_text(v)),
                range_text(v),
                escape(v.description),
            ));
        }
        html.push_str("</tbody>\n</table>\n");
    }
    html
}

fn log_category_list(info: &ModelInfo) -> String {
    let mut html = String::from("<ul>\n");
    for c in info.log_categories {
        html.push_str(&format!(
            "<li><code>{}</code>: {}</li>\n",
            escape(c.name),
            escape(c.description)
        ));
    }
    html.push_str("</ul>\n");
    html
}

/// What the archive holds besides the table, for the documentation.
#[derive(Debug, Clone, Copy)]
pub struct Archive<'a> {
    /// The names recorded in the reference result.
    pub reference_variables: &'a [&'a str],
    /// The time between the reference result's rows, in seconds.
    pub record_interval: f64,
    /// The libraries' paths in the archive (`binaries/linux64/fish.so`, ...).
    pub binaries: &'a [String],
    /// The GUID of the XML (which depends on the interfaces the model
    /// offers: [`guid_of`](fmi_layer::guid::guid_of)).
    pub guid: &'a str,
}

/// Renders the template.
///
/// Keys: `model_name`, `model_identifier`, `description`, `version`,
/// `guid`, `generation_tool`, `start_time`, `stop_time`, `step_size`,
/// `step_count`, `variable_count`, `variable_tables`, `log_categories`,
/// `reference_variables` (the names recorded in the reference result),
/// `record_interval`, `binaries` (the libraries' paths), plus `var:NAME`.
/// An unknown key or variable is an error.
pub fn render(info: &ModelInfo, template: &str, archive: &Archive) -> Result<String, String> {
    let reference_variables = archive.reference_variables;
    let binaries = archive
        .binaries
        .iter()
        .map(|b| format!("<code>{}</code>", escape(b)))
        .collect::<Vec<_>>()
        .join(", ");
    let de = info.default_experiment;
    let steps = ((de.stop_time - de.start_time) / de.step_size).round();
    let reference = reference_variables
        .iter()
        .map(|n| format!("<code>{}</code>", escape(n)))
        .collect::<Vec<_>>()
        .join(", ");
    let value = |key: &str| -> Result<String, String> {
        if let Some(name) = key.strip_prefix("var:") {
            return if info.variables.iter().any(|v| v.name == name) {
                Ok(escape(name))
            } else {
                Err(format!(
                    "the documentation template names variable \"{name}\", which is not in the table"
                ))
            };
        }
        Ok(match key {
            "model_name" => escape(info.model_name),
            "model_identifier" => escape(info.model_identifier),
            "description" => escape(info.description),
            "version" => escape(info.version),
            "guid" => escape(archive.guid),
            "generation_tool" => escape(&generation_tool(info)),
            "start_time" => format_f64(de.start_time),
            "stop_time" => format_f64(de.stop_time),
            "step_size" => format_f64(de.step_size),
            "step_count" => format!("{steps}"),
            "variable_count" => info.variables.len().to_string(),
            "variable_tables" => variable_tables(info),
            "log_categories" => log_category_list(info),
            "reference_variables" => reference.clone(),
            "record_interval" => format_f64(archive.record_interval),
            "binaries" => binaries.clone(),
            _ => {
                return Err(format!(
                    "unknown placeholder {{{{{key}}}}} in the documentation template"
                ));
            }
        })
    };
    let mut out = String::with_capacity(template.len() * 2);
    let mut rest = template;
    while let Some(open) = rest.find("{{") {
        out.push_str(&rest[..open]);
        let after = &rest[open + 2..];
        let close = after
            .find("}}")
            .ok_or("unclosed {{ in the documentation template")?;
        out.push_str(&value(after[..close].trim())?);
        rest = &after[close + 2..];
    }
    out.push_str(rest);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use fish::slave::FishSlave;
    use fish::table::MODEL_INFO;
    use fmi_layer::guid::guid_of;

    const TEMPLATE: &str = include_str!("../documentation/index.html");

    const ARCHIVE: Archive = Archive {
        reference_variables: &["x", "y"],
        record_interval: 0.05,
        binaries: &[],
        guid: "{00000000-0000-0000-0000-000000000000}",
    };

    #[test]
    fn template_renders_with_the_fish_table() {
        let binaries = ["binaries/win64/fish.dll".to_owned()];
        let guid = guid_of::<FishSlave>();
        let archive = Archive {
            binaries: &binaries,
            guid: &guid,
            ..ARCHIVE
        };
        let html = render(&MODEL_INFO, TEMPLATE, &archive).expect("renders");
        assert!(html.contains("<code>binaries/win64/fish.dll</code>"));
        assert!(!html.contains("{{"), "a placeholder was left");
        // Every variable of the table has its row.
        for v in MODEL_INFO.variables {
            assert!(
                html.contains(&format!("<tr><td><code>{}</code></td>", escape(v.name))),
                "no row for {}",
                v.name
            );
        }
        assert!(html.contains(&guid));
    }

    #[test]
    fn unknown_variable_or_key_is_an_error() {
        assert!(render(&MODEL_INFO, "{{var:no_such_variable}}", &ARCHIVE).is_err());
        assert!(render(&MODEL_INFO, "{{no_such_key}}", &ARCHIVE).is_err());
        assert!(render(&MODEL_INFO, "{{var:tbf", &ARCHIVE).is_err());
        assert_eq!(
            render(
                &MODEL_INFO,
                "a {{var:tbf}} b {{step_size}} {{record_interval}}",
                &ARCHIVE
            )
            .as_deref(),
            Ok("a tbf b 0.01 0.05")
        );
    }

    #[test]
    fn escaping() {
        assert_eq!(escape("<a & \"b\">"), "&lt;a &amp; &quot;b&quot;&gt;");
    }
}
