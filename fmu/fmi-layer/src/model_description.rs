//! modelDescription.xml, derived from a [`ModelInfo`], and the checks that
//! keep a variable table legal under FMI 2.0.
//!
//! [`model_description_xml`] writes the file; [`check_table`] lists what is
//! wrong with a table (duplicate names, illegal causality / variability /
//! initial combinations, start values missing or forbidden, undeclared
//! units, dependencies on variables that are not knowns, ranges). The rules
//! are those of the FMI 2.0.4 standard, section 2.2 (fmiModelDescription,
//! UnitDefinitions, ModelVariables, ModelStructure) and its XSD.
//!
//! The XML is written by hand with [`XmlWriter`]: the `fmi-schema` crate
//! (0.8) was evaluated and set aside because its FMI 2.0 `Real` and
//! `Integer` elements have no `unit`, `displayUnit`, `min` or `max`, its
//! writer omits an empty `dependencies` list (which changes its meaning from
//! "depends on nothing" to "depends on everything"), and it writes
//! `LogCategories` and `DefaultExperiment` before `UnitDefinitions`, an
//! order the FMI 2.0 XSD rejects. A test parses the output with two
//! independent readers instead.

use std::collections::{HashMap, HashSet};
use std::fmt::Write as _;

use super::guid::guid;
use super::variables::{
    Causality, Initial, ModelInfo, Start, Unit, VarType, Variability, Variable,
};

/// The `generationTool` attribute: this layer and its version (the model's
/// own version is the `version` attribute).
pub fn generation_tool(_info: &ModelInfo) -> String {
    concat!("fmi-layer ", env!("CARGO_PKG_VERSION"), " (fish-fmu)").to_owned()
}

/// The FMI 2.0 keyword of a causality.
pub fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

/// The FMI 2.0 keyword of a variability.
pub fn variability_name(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

/// The FMI 2.0 keyword of an `initial` attribute.
pub fn initial_name(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

/// The FMI 2.0 element name of a base type.
pub fn type_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Real",
        VarType::Integer => "Integer",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

/// Formats an `f64` as an `xs:double` that parses back to the same bits.
///
/// Rust's `{}` and `{:e}` print the shortest digits that round-trip; `{}`
/// is used in [1e-5, 1e16) (plain decimals such as `0.01` or `30`), `{:e}`
/// outside it (`1e-6`, `2.5e20`), both valid `xs:double` lexical forms. The
/// non-finite values get the XSD spellings `INF`, `-INF` and `NaN`.
pub fn format_f64(x: f64) -> String {
    if x.is_nan() {
        "NaN".to_owned()
    } else if x.is_infinite() {
        if x > 0.0 { "INF" } else { "-INF" }.to_owned()
    } else if x == 0.0 || (1e-5..1e16).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// The `initial` FMI 2.0 assumes when the attribute is absent (FMI 2.0.4,
/// section 2.2.7, table of default values), or `None` where the combination
/// has no initial at all (inputs, the independent variable, illegal pairs).
pub fn default_initial(causality: Causality, variability: Variability) -> Option<Initial> {
    use Causality as C;
    use Variability as V;
    match (causality, variability) {
        (C::Output | C::Local, V::Constant) => Some(Initial::Exact),
        (C::Parameter, V::Fixed | V::Tunable) => Some(Initial::Exact),
        (C::CalculatedParameter | C::Local, V::Fixed | V::Tunable) => Some(Initial::Calculated),
        (C::Output | C::Local, V::Discrete | V::Continuous) => Some(Initial::Calculated),
        _ => None,
    }
}

/// Whether FMI 2.0 allows this causality with this variability (FMI 2.0.4,
/// section 2.2.7, the causality x variability table).
pub fn legal_combination(causality: Causality, variability: Variability) -> bool {
    use Causality as C;
    use Variability as V;
    match causality {
        C::Parameter | C::CalculatedParameter => matches!(variability, V::Fixed | V::Tunable),
        C::Input => matches!(variability, V::Discrete | V::Continuous),
        C::Output => matches!(variability, V::Constant | V::Discrete | V::Continuous),
        C::Local => true,
        C::Independent => variability == V::Continuous,
    }
}

/// The values of `initial` FMI 2.0 allows for a legal causality and
/// variability; empty where the attribute must be absent.
pub fn allowed_initials(causality: Causality, variability: Variability) -> &'static [Initial] {
    use Causality as C;
    use Initial as I;
    use Variability as V;
    match (causality, variability) {
        (C::Input | C::Independent, _) => &[],
        (_, V::Constant) => &[I::Exact],
        (C::Parameter, _) => &[I::Exact],
        (C::CalculatedParameter, _) => &[I::Calculated, I::Approx],
        (C::Local, V::Fixed | V::Tunable) => &[I::Calculated, I::Approx],
        (C::Output | C::Local, _) => &[I::Calculated, I::Exact, I::Approx],
    }
}

/// The effective `initial` of a variable: the declared one, else the default.
pub fn effective_initial(v: &Variable) -> Option<Initial> {
    v.initial
        .or_else(|| default_initial(v.causality, v.variability))
}

/// Whether the variable belongs to ModelStructure/InitialUnknowns: an output
/// with initial approx or calculated, or a calculatedParameter (FMI 2.0.4,
/// section 2.2.8; a Co-Simulation FMU exposes no states or derivatives).
pub fn is_initial_unknown(v: &Variable) -> bool {
    match v.causality {
        Causality::Output => matches!(
            effective_initial(v),
            Some(Initial::Approx | Initial::Calculated)
        ),
        Causality::CalculatedParameter => true,
        _ => false,
    }
}

/// Whether a variable may appear in the dependencies of an initial unknown:
/// the knowns of Initialization mode (inputs, parameters, the independent
/// variable).
fn is_initial_known(v: &Variable) -> bool {
    matches!(
        v.causality,
        Causality::Input | Causality::Parameter | Causality::Independent
    )
}

/// A minimal XML writer: indentation, attributes with escaped values.
pub struct XmlWriter {
    out: String,
    depth: usize,
}

impl Default for XmlWriter {
    fn default() -> Self {
        Self::new()
    }
}

impl XmlWriter {
    /// A writer that starts with the XML declaration (UTF-8).
    pub fn new() -> Self {
        XmlWriter {
            out: String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"),
            depth: 0,
        }
    }

    /// Escapes text for a double-quoted attribute value: `&`, `<`, `>` and
    /// `"` become entities; tab, line feed and carriage return become
    /// character references so that attribute-value normalization (XML 1.0,
    /// section 3.3.3) keeps them.
    pub fn escape(text: &str) -> String {
        let mut s = String::with_capacity(text.len());
        for c in text.chars() {
            match c {
                '&' => s.push_str("&amp;"),
                '<' => s.push_str("&lt;"),
                '>' => s.push_str("&gt;"),
                '"' => s.push_str("&quot;"),
                '\t' => s.push_str("&#9;"),
                '\n' => s.push_str("&#10;"),
                '\r' => s.push_str("&#13;"),
                c => s.push(c),
            }
        }
        s
    }

    fn indent(&mut self) {
        for _ in 0..self.depth {
            self.out.push_str("  ");
        }
    }

    fn tag(&mut self, name: &str, attrs: &[(&str, String)], close: &str, wrap: bool) {
        self.indent();
        self.out.push('<');
        self.out.push_str(name);
        for (key, value) in attrs {
            if wrap {
                self.out.push('\n');
                self.indent();
                self.out.push_str("   ");
            }
            let _ = write!(self.out, " {key}=\"{}\"", Self::escape(value));
        }
        self.out.push_str(close);
        self.out.push('\n');
    }

    /// `<name attrs...>` and one level deeper.
    pub fn open(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.tag(name, attrs, ">", false);
        self.depth += 1;
    }

    /// `<name` with one attribute per line `>`, and one level deeper.
    pub fn open_wrapped(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.tag(name, attrs, ">", true);
        self.depth += 1;
    }

    /// `<name attrs.../>`.
    pub fn empty(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.tag(name, attrs, "/>", false);
    }

    /// `<name` with one attribute per line `/>`.
    pub fn empty_wrapped(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.tag(name, attrs, "/>", true);
    }

    /// `</name>` one level up.
    pub fn close(&mut self, name: &str) {
        self.depth = self.depth.saturating_sub(1);
        self.indent();
        let _ = writeln!(self.out, "</{name}>");
    }

    /// `<!-- text -->` (the text must not contain `--`).
    pub fn comment(&mut self, text: &str) {
        self.indent();
        let _ = writeln!(self.out, "<!-- {} -->", text.replace("--", "- -"));
    }

    /// A blank line, for readability.
    pub fn blank(&mut self) {
        self.out.push('\n');
    }

    /// The document.
    pub fn finish(self) -> String {
        self.out
    }
}

fn attr(key: &'static str, value: impl Into<String>) -> (&'static str, String) {
    (key, value.into())
}

fn bool_attr(key: &'static str, value: bool) -> (&'static str, String) {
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

/// The units the variables use, in the order of the unit table.
fn used_units(info: &ModelInfo) -> Vec<&Unit> {
    let used: HashSet<&str> = info.variables.iter().filter_map(|v| v.unit).collect();
    info.units
        .iter()
        .filter(|u| used.contains(u.name))
        .collect()
}

/// 1-based ScalarVariable indices of `names`, ascending, without duplicates;
/// unknown names are skipped ([`check_table`] reports them).
fn indices_of(info: &ModelInfo, names: &[&str]) -> Vec<usize> {
    let index: HashMap<&str, usize> = info
        .variables
        .iter()
        .enumerate()
        .map(|(i, v)| (v.name, i + 1))
        .collect();
    let mut out: Vec<usize> = names.iter().filter_map(|n| index.get(n).copied()).collect();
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

fn scalar_variable(w: &mut XmlWriter, index: usize, v: &Variable) {
    w.comment(&format!("index {index}"));
    let mut attrs = vec![
        attr("name", v.name),
        attr("valueReference", (index - 1).to_string()),
    ];
    if !v.description.is_empty() {
        attrs.push(attr("description", v.description));
    }
    attrs.push(attr("causality", causality_name(v.causality)));
    attrs.push(attr("variability", variability_name(v.variability)));
    if let Some(initial) = v.initial
        && !allowed_initials(v.causality, v.variability).is_empty()
    {
        attrs.push(attr("initial", initial_name(initial)));
    }
    w.open("ScalarVariable", &attrs);

    let mut type_attrs = Vec::new();
    if v.var_type == VarType::Real {
        if let Some(unit) = v.unit {
            type_attrs.push(attr("unit", unit));
        }
        if let Some(display_unit) = v.display_unit {
            type_attrs.push(attr("displayUnit", display_unit));
        }
    }
    let bound = |x: f64| match v.var_type {
        VarType::Integer => integer_bound(x),
        _ => format_f64(x),
    };
    if matches!(v.var_type, VarType::Real | VarType::Integer) {
        if let Some(min) = v.min {
            type_attrs.push(attr("min", bound(min)));
        }
        if let Some(max) = v.max {
            type_attrs.push(attr("max", bound(max)));
        }
    }
    match v.start {
        Some(Start::Real(x)) => type_attrs.push(attr("start", format_f64(x))),
        Some(Start::Integer(x)) => type_attrs.push(attr("start", x.to_string())),
        Some(Start::Boolean(x)) => type_attrs.push(bool_attr("start", x)),
        Some(Start::String(x)) => type_attrs.push(attr("start", x)),
        None => {}
    }
    w.empty(type_name(v.var_type), &type_attrs);
    w.close("ScalarVariable");
}

/// The modelDescription.xml of a Co-Simulation FMU described by `info`.
///
/// Deterministic: the same table gives the same bytes (no
/// generationDateAndTime). Variables are written in value-reference order,
/// so a variable's ScalarVariable index is its value reference plus one.
/// The table should pass [`check_table`] first; this function writes what
/// it is given.
pub fn model_description_xml(info: &ModelInfo) -> String {
    let mut w = XmlWriter::new();
    w.open_wrapped(
        "fmiModelDescription",
        &[
            attr("fmiVersion", "2.0"),
            attr("modelName", info.model_name),
            attr("guid", guid(info)),
            attr("description", info.description),
            attr("version", info.version),
            attr("generationTool", generation_tool(info)),
            attr("variableNamingConvention", "flat"),
            attr("numberOfEventIndicators", "0"),
        ],
    );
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
            bool_attr("providesDirectionalDerivative", false),
        ],
    );

    let units = used_units(info);
    if !units.is_empty() {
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
                let mut du_attrs =
                    vec![attr("name", du.name), attr("factor", format_f64(du.factor))];
                if du.offset != 0.0 {
                    du_attrs.push(attr("offset", format_f64(du.offset)));
                }
                w.empty("DisplayUnit", &du_attrs);
            }
            w.close("Unit");
        }
        w.close("UnitDefinitions");
    }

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

    w.blank();
    w.open("ModelVariables", &[]);
    for (i, v) in info.variables.iter().enumerate() {
        scalar_variable(&mut w, i + 1, v);
    }
    w.close("ModelVariables");

    w.blank();
    w.open("ModelStructure", &[]);
    let outputs: Vec<(usize, &Variable)> = info
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| (i + 1, v))
        .collect();
    if !outputs.is_empty() {
        w.open("Outputs", &[]);
        for (index, v) in &outputs {
            w.comment(v.name);
            unknown(&mut w, *index, &indices_of(info, v.depends_on));
        }
        w.close("Outputs");
    }
    let initial_unknowns: Vec<(usize, &Variable)> = info
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| is_initial_unknown(v))
        .map(|(i, v)| (i + 1, v))
        .collect();
    if !initial_unknowns.is_empty() {
        w.open("InitialUnknowns", &[]);
        for (index, v) in &initial_unknowns {
            w.comment(v.name);
            unknown(&mut w, *index, &indices_of(info, v.initial_depends_on));
        }
        w.close("InitialUnknowns");
    }
    w.close("ModelStructure");
    w.blank();
    w.close("fmiModelDescription");
    w.finish()
}

/// Whether `s` can be written into XML 1.0 (no control characters other
/// than tab, line feed and carriage return).
fn xml_safe(s: &str) -> bool {
    s.chars()
        .all(|c| matches!(c, '\t' | '\n' | '\r') || !c.is_control())
}

/// Whether `s` is a C identifier (the modelIdentifier names the binary and,
/// for static linking, prefixes every function).
fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c == '_' || c.is_ascii_alphabetic())
        && chars.all(|c| c == '_' || c.is_ascii_alphanumeric())
}

fn start_matches_type(t: VarType, s: Start) -> bool {
    matches!(
        (t, s),
        (VarType::Real, Start::Real(_))
            | (VarType::Integer, Start::Integer(_))
            | (VarType::Boolean, Start::Boolean(_))
            | (VarType::String, Start::String(_))
    )
}

fn check_variable(
    v: &Variable,
    by_name: &HashMap<&str, &Variable>,
    units: &HashMap<&str, &Unit>,
    errors: &mut Vec<String>,
) {
    let name = v.name;
    let mut err = |msg: String| errors.push(format!("variable \"{name}\": {msg}"));
    if name.is_empty() {
        err("empty name".into());
    }
    if name.chars().any(char::is_control) {
        err("the name contains a control character".into());
    }
    if !xml_safe(v.description) {
        err("the description contains a control character XML cannot hold".into());
    }
    if v.variability == Variability::Continuous && v.var_type != VarType::Real {
        err(format!(
            "only Real variables may be continuous, this one is {}",
            type_name(v.var_type)
        ));
    }

    let (c, var) = (causality_name(v.causality), variability_name(v.variability));
    let legal = legal_combination(v.causality, v.variability);
    if !legal {
        err(format!(
            "causality \"{c}\" with variability \"{var}\" is illegal in FMI 2.0"
        ));
    }
    if let Some(initial) = v.initial {
        let allowed = allowed_initials(v.causality, v.variability);
        if allowed.is_empty() && legal {
            err(format!(
                "initial \"{}\" is not allowed for causality \"{c}\"",
                initial_name(initial)
            ));
        } else if legal && !allowed.contains(&initial) {
            err(format!(
                "initial \"{}\" is illegal for causality \"{c}\" with variability \"{var}\"",
                initial_name(initial)
            ));
        }
    }

    let initial = effective_initial(v);
    let start_required = matches!(initial, Some(Initial::Exact | Initial::Approx))
        || v.causality == Causality::Input;
    let start_forbidden =
        initial == Some(Initial::Calculated) || v.causality == Causality::Independent;
    match v.start {
        None if start_required => err("a start value is required".into()),
        Some(_) if start_forbidden => err(format!(
            "a start value is forbidden ({})",
            if v.causality == Causality::Independent {
                "independent variable"
            } else {
                "initial calculated"
            }
        )),
        Some(s) if !start_matches_type(v.var_type, s) => err(format!(
            "the start value is not of type {}",
            type_name(v.var_type)
        )),
        Some(Start::String(s)) if !xml_safe(s) => {
            err("the start string contains a control character XML cannot hold".into());
        }
        _ => {}
    }

    // Units.
    if v.var_type != VarType::Real && (v.unit.is_some() || v.display_unit.is_some()) {
        err("only Real variables have units".into());
    }
    match (v.unit, v.display_unit) {
        (None, Some(du)) => err(format!("display unit \"{du}\" without a unit")),
        (Some(u), du) => match units.get(u) {
            None => err(format!("unit \"{u}\" is not declared in the unit table")),
            Some(unit) => {
                if let Some(du) = du
                    && !unit.display_units.iter().any(|d| d.name == du)
                {
                    err(format!(
                        "display unit \"{du}\" is not declared under unit \"{u}\""
                    ));
                }
            }
        },
        (None, None) => {}
    }

    // Ranges.
    if matches!(v.var_type, VarType::Boolean | VarType::String)
        && (v.min.is_some() || v.max.is_some())
    {
        err(format!(
            "a {} variable has no min or max",
            type_name(v.var_type)
        ));
    }
    for (what, bound) in [("min", v.min), ("max", v.max)] {
        if let Some(x) = bound {
            if !x.is_finite() {
                err(format!("{what} {x} is not finite"));
            } else if v.var_type == VarType::Integer
                && (x.fract() != 0.0 || x < f64::from(i32::MIN) || x > f64::from(i32::MAX))
            {
                err(format!("{what} {x} is not a 32-bit integer"));
            }
        }
    }
    if let (Some(min), Some(max)) = (v.min, v.max)
        && min > max
    {
        err(format!("min {min} > max {max}"));
    }
    let start_number = match v.start {
        Some(Start::Real(x)) => Some(x),
        Some(Start::Integer(x)) => Some(f64::from(x)),
        _ => None,
    };
    if let Some(x) = start_number {
        if !x.is_finite() {
            err(format!("start {x} is not finite"));
        }
        if let Some(min) = v.min
            && x < min
        {
            err(format!("start {x} < min {min}"));
        }
        if let Some(max) = v.max
            && x > max
        {
            err(format!("start {x} > max {max}"));
        }
    }

    // Dependencies.
    if !v.depends_on.is_empty() && v.causality != Causality::Output {
        err("depends_on is only for outputs (ModelStructure/Outputs)".into());
    } else {
        check_dependencies(
            v.depends_on,
            "depends_on",
            by_name,
            &mut err,
            |d| d.causality == Causality::Input,
            "an input",
        );
    }
    if !v.initial_depends_on.is_empty() && !is_initial_unknown(v) {
        err("initial_depends_on is only for initial unknowns \
             (outputs with initial approx or calculated, calculatedParameters)"
            .into());
    } else {
        check_dependencies(
            v.initial_depends_on,
            "initial_depends_on",
            by_name,
            &mut err,
            is_initial_known,
            "an input, parameter or the independent variable",
        );
    }
}

/// Reports duplicates, unknown names and names that are not knowns in a
/// dependency list.
fn check_dependencies(
    list: &[&str],
    what: &str,
    by_name: &HashMap<&str, &Variable>,
    err: &mut impl FnMut(String),
    is_known: impl Fn(&Variable) -> bool,
    known: &str,
) {
    let mut seen = HashSet::new();
    for dep in list {
        if !seen.insert(*dep) {
            err(format!("{what} lists \"{dep}\" twice"));
        }
        match by_name.get(dep) {
            None => err(format!("{what} names \"{dep}\", which is not a variable")),
            Some(d) if !is_known(d) => err(format!(
                "{what} names \"{dep}\", which is a {} and not {known}",
                causality_name(d.causality)
            )),
            Some(_) => {}
        }
    }
}

/// Every problem of `info` that would make its modelDescription.xml illegal
/// or inconsistent under FMI 2.0; empty when the table is clean.
///
/// Checked: unique variable names; causality x variability legal and the
/// `initial` allowed for it; start present where FMI 2.0 requires it
/// (initial exact or approx, every input) and absent where it forbids it
/// (initial calculated, independent), of the variable's type; only Real
/// continuous; every unit declared, every display unit declared under its
/// unit, units only on Real variables; min <= max, start within
/// [min, max], bounds finite (and integral for Integer); `depends_on` only
/// on outputs and naming inputs; `initial_depends_on` only on initial
/// unknowns and naming inputs, parameters or the independent variable; at
/// most one independent variable; a modelIdentifier that is a C identifier;
/// unique unit, display-unit and log-category names; a DefaultExperiment
/// with start < stop and a positive step.
pub fn check_table(info: &ModelInfo) -> Vec<String> {
    let mut errors = Vec::new();

    if !is_c_identifier(info.model_identifier) {
        errors.push(format!(
            "modelIdentifier \"{}\" is not a C identifier",
            info.model_identifier
        ));
    }
    if info.model_name.is_empty() {
        errors.push("empty modelName".into());
    }
    for (what, s) in [
        ("modelName", info.model_name),
        ("description", info.description),
        ("version", info.version),
    ] {
        if !xml_safe(s) {
            errors.push(format!("the {what} contains a control character"));
        }
    }
    if info.variables.is_empty() {
        errors.push("no variables (ModelVariables needs at least one)".into());
    }

    let mut units: HashMap<&str, &Unit> = HashMap::new();
    for unit in info.units {
        if units.insert(unit.name, unit).is_some() {
            errors.push(format!("unit \"{}\" is declared twice", unit.name));
        }
        if unit.name.is_empty() {
            errors.push("a unit has an empty name".into());
        }
        let mut seen = HashSet::new();
        for du in unit.display_units {
            if !seen.insert(du.name) {
                errors.push(format!(
                    "display unit \"{}\" is declared twice under unit \"{}\"",
                    du.name, unit.name
                ));
            }
            if !du.factor.is_finite() || du.factor == 0.0 || !du.offset.is_finite() {
                errors.push(format!(
                    "display unit \"{}\" of unit \"{}\": factor must be finite and non-zero, \
                     offset finite",
                    du.name, unit.name
                ));
            }
        }
    }

    let mut seen = HashSet::new();
    for c in info.log_categories {
        if !seen.insert(c.name) {
            errors.push(format!("log category \"{}\" is declared twice", c.name));
        }
        if c.name.is_empty() {
            errors.push("a log category has an empty name".into());
        }
    }

    let de = info.default_experiment;
    if !(de.start_time.is_finite() && de.stop_time.is_finite() && de.start_time < de.stop_time) {
        errors.push(format!(
            "DefaultExperiment: startTime {} must be finite and below stopTime {}",
            de.start_time, de.stop_time
        ));
    }
    if !(de.step_size.is_finite() && de.step_size > 0.0) {
        errors.push(format!(
            "DefaultExperiment: stepSize {} must be positive",
            de.step_size
        ));
    }

    let mut by_name: HashMap<&str, &Variable> = HashMap::new();
    for v in info.variables {
        if by_name.insert(v.name, v).is_some() {
            errors.push(format!("variable \"{}\" is declared twice", v.name));
        }
    }
    let independents = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Independent)
        .count();
    if independents > 1 {
        errors.push(format!(
            "{independents} independent variables; FMI 2.0 allows at most one"
        ));
    }
    for v in info.variables {
        check_variable(v, &by_name, &units, &mut errors);
    }
    errors
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{
        BaseUnit, DefaultExperiment, DisplayUnit, LogCategory, ModelInfo, Unit, Variable,
    };

    static UNITS: &[Unit] = &[Unit::plain("rad", BaseUnit::NONE.rad(1))
        .displayed_as(&[DisplayUnit::scaled("deg", 180.0 / std::f64::consts::PI)])];

    static LOG: &[LogCategory] = &[LogCategory {
        name: "logAll",
        description: "Every message",
    }];

    /// A small legal table: a gain y = k u with a unit and a range.
    static GOOD: &[Variable] = &[
        Variable::real_input("u", 0.5)
            .unit("rad")
            .display_unit("deg")
            .range(-1.0, 1.0)
            .describe("Input angle"),
        Variable::real_parameter("k", 2.0).range(0.0, 10.0),
        Variable::real_output("y")
            .unit("rad")
            .depends_on(&["u"])
            .initial_depends_on(&["u", "k"]),
    ];

    fn info(variables: &'static [Variable]) -> ModelInfo {
        ModelInfo {
            model_name: "gain",
            model_identifier: "gain",
            description: "y = k u",
            version: "1.0.0",
            variables,
            units: UNITS,
            log_categories: LOG,
            default_experiment: DefaultExperiment {
                start_time: 0.0,
                stop_time: 1.0,
                step_size: 0.1,
            },
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
        }
    }

    /// Asserts that `variables` give exactly one error, containing `needle`.
    fn assert_one_error(variables: &'static [Variable], needle: &str) {
        let errors = check_table(&info(variables));
        assert_eq!(
            errors.len(),
            1,
            "expected one error with {needle:?}, got {errors:#?}"
        );
        assert!(
            errors[0].contains(needle),
            "expected an error with {needle:?}, got {errors:#?}"
        );
    }

    #[test]
    fn good_table_is_clean() {
        assert_eq!(check_table(&info(GOOD)), Vec::<String>::new());
    }

    #[test]
    fn duplicate_name() {
        static T: &[Variable] = &[
            Variable::real_parameter("k", 1.0),
            Variable::real_parameter("k", 2.0),
        ];
        assert_one_error(T, "declared twice");
    }

    #[test]
    fn illegal_causality_variability() {
        // FMI 2.0 table: an input cannot be fixed.
        static T: &[Variable] = &[Variable {
            variability: Variability::Fixed,
            ..Variable::real_input("u", 1.0)
        }];
        assert_one_error(T, "is illegal in FMI 2.0");
        // ... and a parameter cannot be continuous.
        static P: &[Variable] = &[Variable {
            variability: Variability::Continuous,
            ..Variable::real_parameter("k", 1.0)
        }];
        assert_one_error(P, "is illegal in FMI 2.0");
    }

    #[test]
    fn illegal_initial() {
        // A parameter must be initial exact.
        static T: &[Variable] = &[Variable {
            initial: Some(Initial::Calculated),
            start: None,
            ..Variable::real_parameter("k", 1.0)
        }];
        assert_one_error(T, "initial \"calculated\" is illegal");
        // An input may not carry the attribute at all.
        static I: &[Variable] = &[Variable {
            initial: Some(Initial::Exact),
            ..Variable::real_input("u", 1.0)
        }];
        assert_one_error(I, "is not allowed for causality \"input\"");
    }

    #[test]
    fn missing_start() {
        static T: &[Variable] = &[Variable {
            start: None,
            ..Variable::real_input("u", 1.0)
        }];
        assert_one_error(T, "start value is required");
        // An output with initial exact needs one too.
        static O: &[Variable] = &[Variable {
            initial: Some(Initial::Exact),
            ..Variable::real_output("y")
        }];
        assert_one_error(O, "start value is required");
    }

    #[test]
    fn forbidden_start() {
        static T: &[Variable] = &[Variable {
            start: Some(Start::Real(1.0)),
            ..Variable::real_output("y")
        }];
        assert_one_error(T, "forbidden (initial calculated)");
    }

    #[test]
    fn start_of_wrong_type() {
        static T: &[Variable] = &[Variable {
            start: Some(Start::Integer(1)),
            ..Variable::real_parameter("k", 1.0)
        }];
        assert_one_error(T, "not of type Real");
    }

    #[test]
    fn only_real_is_continuous() {
        static T: &[Variable] = &[Variable {
            var_type: VarType::Integer,
            initial: None,
            ..Variable::real_output("n")
        }];
        assert_one_error(T, "only Real variables may be continuous");
    }

    #[test]
    fn undeclared_unit() {
        static T: &[Variable] = &[Variable::real_output("y").unit("furlong")];
        assert_one_error(T, "unit \"furlong\" is not declared");
    }

    #[test]
    fn display_unit_not_under_its_unit() {
        static T: &[Variable] = &[Variable::real_output("y").unit("rad").display_unit("grad")];
        assert_one_error(
            T,
            "display unit \"grad\" is not declared under unit \"rad\"",
        );
        static N: &[Variable] = &[Variable::real_output("y").display_unit("deg")];
        assert_one_error(N, "without a unit");
    }

    #[test]
    fn depends_on_a_non_input() {
        static T: &[Variable] = &[
            Variable::real_parameter("k", 1.0),
            Variable::real_output("y").depends_on(&["k"]),
        ];
        assert_one_error(T, "which is a parameter and not an input");
        static U: &[Variable] = &[Variable::real_output("y").depends_on(&["nothing"])];
        assert_one_error(U, "which is not a variable");
    }

    #[test]
    fn initial_depends_on_a_non_known() {
        static T: &[Variable] = &[
            Variable::real_output("a"),
            Variable::real_output("y").initial_depends_on(&["a"]),
        ];
        assert_one_error(T, "which is a output and not an input, parameter");
    }

    #[test]
    fn depends_on_on_a_non_output() {
        static T: &[Variable] = &[
            Variable::real_input("u", 0.0),
            Variable::real_parameter("k", 1.0).depends_on(&["u"]),
        ];
        assert_one_error(T, "depends_on is only for outputs");
    }

    #[test]
    fn min_above_max() {
        static T: &[Variable] = &[Variable::real_output("y").range(2.0, 1.0)];
        assert_one_error(T, "min 2 > max 1");
    }

    #[test]
    fn start_outside_range() {
        static LOW: &[Variable] = &[Variable::real_input("u", -2.0).range(-1.0, 1.0)];
        assert_one_error(LOW, "start -2 < min -1");
        static HIGH: &[Variable] = &[Variable::real_parameter("k", 3.0).range(-1.0, 1.0)];
        assert_one_error(HIGH, "start 3 > max 1");
    }

    #[test]
    fn bad_default_experiment_and_identifier() {
        let mut i = info(GOOD);
        i.default_experiment.step_size = 0.0;
        i.model_identifier = "9lives";
        let errors = check_table(&i);
        assert_eq!(errors.len(), 2, "{errors:#?}");
    }

    #[test]
    fn float_format_round_trips() {
        // Every value must parse back to the same bits (xs:double lexical
        // space accepts both plain decimals and exponents).
        for x in [
            0.0,
            -0.0,
            0.01,
            30.0,
            1e-6,
            1e-5,
            2.5e20,
            180.0 / std::f64::consts::PI,
            f64::MIN_POSITIVE,
            f64::MAX,
            -123.456,
        ] {
            let s = format_f64(x);
            let back: f64 = s.parse().expect("parses");
            assert_eq!(back.to_bits(), x.to_bits(), "{x} printed as {s}");
        }
        assert_eq!(format_f64(1e-6), "1e-6");
        assert_eq!(format_f64(0.01), "0.01");
        assert_eq!(format_f64(f64::INFINITY), "INF");
    }

    #[test]
    fn escaping() {
        assert_eq!(
            XmlWriter::escape("a<b & \"c\" > d\n"),
            "a&lt;b &amp; &quot;c&quot; &gt; d&#10;"
        );
    }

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
            " (fish-fmu)\""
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
