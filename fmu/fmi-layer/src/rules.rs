//! The rules of FMI 2.0 (FMI 2.0.4, section 2.2: fmiModelDescription,
//! UnitDefinitions, ModelVariables, ModelStructure, and its XSD) that keep a
//! variable table legal: the causality x variability table, the defaults
//! and allowed values of `initial`, the initial unknowns, and
//! [`check_table`], which lists what is wrong with a table (duplicate
//! names, illegal combinations, start values missing or forbidden,
//! undeclared units, dependencies on variables that are not knowns,
//! ranges, continuous states and their derivatives). Both versions' XML
//! are written from a table that passes them.

use std::collections::{HashMap, HashSet};

use super::variables::{
    Causality, Initial, ModelInfo, Start, Unit, ValueReference, VarType, Variability, Variable,
};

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

/// Whether the variable belongs to ModelStructure/InitialUnknowns in a
/// table without continuous states: an output with initial approx or
/// calculated, or a calculatedParameter (FMI 2.0.4, section 2.2.8). With
/// states, see [`is_initial_unknown_in`].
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

/// The value references of the continuous states of a table (the
/// variables that a `derivative` names).
pub fn continuous_states(info: &ModelInfo) -> HashSet<ValueReference> {
    info.variables.iter().filter_map(|v| v.derivative).collect()
}

/// Whether variable `vr` of `info` belongs to ModelStructure/InitialUnknowns
/// (FMI 2.0.4, section 2.2.8): the [`is_initial_unknown`] ones, and the
/// continuous states and state derivatives with initial approx or
/// calculated.
pub fn is_initial_unknown_in(info: &ModelInfo, vr: ValueReference) -> bool {
    let Some(v) = info.variables.get(vr as usize) else {
        return false;
    };
    is_initial_unknown(v) || {
        let state_or_derivative =
            v.derivative.is_some() || info.variables.iter().any(|d| d.derivative == Some(vr));
        state_or_derivative
            && matches!(
                effective_initial(v),
                Some(Initial::Approx | Initial::Calculated)
            )
    }
}

/// Whether a variable may appear in the dependencies of an initial unknown:
/// the knowns of Initialization mode ([`Variable::is_initial_known`]), and
/// continuous states with initial exact.
fn may_be_initial_known(v: &Variable, is_state: bool) -> bool {
    v.is_initial_known() || (is_state && effective_initial(v) == Some(Initial::Exact))
}

/// What the table knows of itself that one variable's check needs.
struct Context<'a> {
    info: &'a ModelInfo,
    units: HashMap<&'a str, &'a Unit>,
    states: HashSet<ValueReference>,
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

fn check_variable(vr: ValueReference, v: &Variable, cx: &Context<'_>, errors: &mut Vec<String>) {
    let (variables, units) = (cx.info.variables, &cx.units);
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
            v.var_type.element_name()
        ));
    }

    let (c, var) = (v.causality.keyword(), v.variability.keyword());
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
                initial.keyword()
            ));
        } else if legal && !allowed.contains(&initial) {
            err(format!(
                "initial \"{}\" is illegal for causality \"{c}\" with variability \"{var}\"",
                initial.keyword()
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
            v.var_type.element_name()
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
            v.var_type.element_name()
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

    // Dependencies. With continuous states, the knowns of Outputs and
    // Derivatives include the states, those of InitialUnknowns the states
    // with initial exact (FMI 2.0.4, section 2.2.8).
    let with_states = !cx.states.is_empty();
    if !v.depends_on.is_empty() && v.causality != Causality::Output && v.derivative.is_none() {
        err(if with_states {
            "depends_on is only for outputs and state derivatives \
             (ModelStructure/Outputs and Derivatives)"
        } else {
            "depends_on is only for outputs (ModelStructure/Outputs)"
        }
        .into());
    } else {
        check_dependencies(
            &v.step_dependencies(variables),
            "depends_on",
            variables,
            &mut err,
            |dvr, d| d.causality == Causality::Input || cx.states.contains(&dvr),
            if with_states {
                "an input or a continuous state"
            } else {
                "an input"
            },
        );
    }
    if !v.initial_depends_on.is_empty() && !is_initial_unknown_in(cx.info, vr) {
        err(if with_states {
            "initial_depends_on is only for initial unknowns \
             (outputs with initial approx or calculated, calculatedParameters, \
             states and state derivatives with initial approx or calculated)"
        } else {
            "initial_depends_on is only for initial unknowns \
             (outputs with initial approx or calculated, calculatedParameters)"
        }
        .into());
    } else {
        check_dependencies(
            &v.initial_dependencies(variables),
            "initial_depends_on",
            variables,
            &mut err,
            |dvr, d| may_be_initial_known(d, cx.states.contains(&dvr)),
            if with_states {
                "an input, parameter, the independent variable or a state with initial exact"
            } else {
                "an input, parameter or the independent variable"
            },
        );
    }

    // A state derivative (FMI 2.0.4, section 2.2.7, attribute derivative):
    // both it and its state continuous Reals computed by the model.
    let computed = |c: Causality| matches!(c, Causality::Output | Causality::Local);
    if let Some(state) = v.derivative {
        if v.var_type != VarType::Real
            || v.variability != Variability::Continuous
            || !computed(v.causality)
        {
            err("a state derivative must be a continuous Real output or local".into());
        }
        match cx.info.variables.get(state as usize) {
            None => err(format!(
                "derivative_of names value reference {state}, which is not a variable"
            )),
            Some(_) if state == vr => err("a variable cannot be its own derivative".into()),
            Some(x)
                if x.var_type != VarType::Real
                    || x.variability != Variability::Continuous
                    || !computed(x.causality) =>
            {
                err(format!(
                    "its state \"{}\" must be a continuous Real output or local",
                    x.name
                ));
            }
            Some(_) => {}
        }
    }
}

/// Reports duplicates, value references out of the table and variables
/// that are not knowns in a dependency list.
fn check_dependencies(
    list: &[ValueReference],
    what: &str,
    variables: &[Variable],
    err: &mut impl FnMut(String),
    is_known: impl Fn(ValueReference, &Variable) -> bool,
    known: &str,
) {
    let mut seen = HashSet::new();
    for &vr in list {
        let Some(d) = variables.get(vr as usize) else {
            err(format!(
                "{what} names value reference {vr}, which is not a variable"
            ));
            continue;
        };
        if !seen.insert(vr) {
            err(format!("{what} lists \"{}\" twice", d.name));
        }
        if !is_known(vr, d) {
            err(format!(
                "{what} names \"{}\", which is a {} and not {known}",
                d.name,
                d.causality.keyword()
            ));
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
/// with start < stop and a positive step. Continuous states: a derivative
/// and its state are continuous Real outputs or locals, a state has one
/// derivative at most and is not its own; with states, `depends_on` is
/// also for derivatives and may name states, `initial_depends_on` is also
/// for states and derivatives with initial approx or calculated and may
/// name states with initial exact.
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

    let mut names = HashSet::new();
    for v in info.variables {
        if !names.insert(v.name) {
            errors.push(format!("variable \"{}\" is declared twice", v.name));
        }
    }
    let mut derivative_of: HashMap<ValueReference, &str> = HashMap::new();
    for v in info.variables {
        if let Some(state) = v.derivative
            && let Some(first) = derivative_of.insert(state, v.name)
        {
            errors.push(format!(
                "variables \"{first}\" and \"{}\" are both the derivative of value reference {state}",
                v.name
            ));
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
    let cx = Context {
        info,
        units,
        states: continuous_states(info),
    };
    for (vr, v) in (0u32..).zip(info.variables) {
        check_variable(vr, v, &cx, &mut errors);
    }
    errors
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_tables::{GOOD, info};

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
            Variable::real_output("y").depends_on(&[0]),
        ];
        assert_one_error(T, "which is a parameter and not an input");
        static U: &[Variable] = &[Variable::real_output("y").depends_on(&[7])];
        assert_one_error(U, "value reference 7, which is not a variable");
    }

    #[test]
    fn initial_depends_on_a_non_known() {
        static T: &[Variable] = &[
            Variable::real_output("a"),
            Variable::real_output("y").initial_depends_on(&[0]),
        ];
        assert_one_error(T, "which is a output and not an input, parameter");
    }

    #[test]
    fn depends_on_on_a_non_output() {
        static T: &[Variable] = &[
            Variable::real_input("u", 0.0),
            Variable::real_parameter("k", 1.0).depends_on(&[0]),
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

    const fn local(name: &'static str) -> Variable {
        Variable {
            causality: Causality::Local,
            ..Variable::real_output(name)
        }
    }

    #[test]
    fn a_state_and_its_derivative_are_clean_and_extend_the_knowns() {
        // x (vr 1) local with initial exact, der(x) (vr 2) depends on u and x.
        static T: &[Variable] = &[
            Variable::real_input("u", 0.0),
            Variable {
                initial: Some(Initial::Exact),
                start: Some(Start::Real(1.0)),
                ..local("x")
            },
            local("der_x")
                .derivative_of(1)
                .depends_on(&[0, 1])
                .initial_depends_on(&[0, 1]),
            Variable::real_output("y").depends_on(&[1]),
        ];
        assert_eq!(check_table(&info(T)), Vec::<String>::new());
        assert!(
            is_initial_unknown_in(&info(T), 2),
            "a calculated derivative"
        );
        assert!(
            !is_initial_unknown_in(&info(T), 1),
            "a state with initial exact"
        );
        assert_eq!(continuous_states(&info(T)), HashSet::from([1]));
    }

    #[test]
    fn derivatives_of_the_wrong_kind() {
        static PARAMETER: &[Variable] = &[
            Variable::real_parameter("k", 1.0),
            Variable::real_output("d").derivative_of(0),
        ];
        assert_one_error(
            PARAMETER,
            "its state \"k\" must be a continuous Real output or local",
        );
        static NOT_CONTINUOUS: &[Variable] = &[
            Variable::real_output("x"),
            Variable {
                variability: Variability::Discrete,
                ..Variable::real_output("d").derivative_of(0)
            },
        ];
        assert_one_error(
            NOT_CONTINUOUS,
            "a state derivative must be a continuous Real",
        );
        static OWN: &[Variable] = &[Variable::real_output("x").derivative_of(0)];
        assert_one_error(OWN, "cannot be its own derivative");
        static NOWHERE: &[Variable] = &[Variable::real_output("d").derivative_of(7)];
        assert_one_error(NOWHERE, "names value reference 7, which is not a variable");
        static TWICE: &[Variable] = &[
            Variable::real_output("x"),
            Variable::real_output("d1").derivative_of(0),
            Variable::real_output("d2").derivative_of(0),
        ];
        assert_one_error(TWICE, "\"d1\" and \"d2\" are both the derivative");
    }

    #[test]
    fn with_states_the_knowns_are_inputs_and_states_only() {
        static T: &[Variable] = &[
            Variable::real_output("x"),
            local("z"),
            local("der_x").derivative_of(0).depends_on(&[1]),
        ];
        assert_one_error(T, "which is a local and not an input or a continuous state");
        static I: &[Variable] = &[
            Variable::real_output("x"),
            local("der_x").derivative_of(0).initial_depends_on(&[0]),
        ];
        // x is calculated, so not a known of Initialization mode.
        assert_one_error(
            I,
            "not an input, parameter, the independent variable or a state",
        );
    }

    #[test]
    fn bad_default_experiment_and_identifier() {
        let mut i = info(GOOD);
        i.default_experiment.step_size = 0.0;
        i.model_identifier = "9lives";
        let errors = check_table(&i);
        assert_eq!(errors.len(), 2, "{errors:#?}");
    }
}
