//! The variable table: one source of truth for an FMU's interface.
//!
//! A model declares its variables once, with [`define_variables!`](crate::define_variables); the value
//! references, the getters and setters, the start values, the
//! modelDescription.xml and the GUID are all derived from that table.
//!
//! The table speaks FMI 2.0 (its types, causalities, variabilities and
//! value references from 0); the FMI 3.0 side maps it onto FMI 3.0's
//! ([`fmi3::model_description`](crate::fmi3::model_description)).

/// An FMI 2.0 value reference.
pub type ValueReference = u32;

/// The FMI 2.0 base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

impl VarType {
    /// The FMI 2.0 element name of the type (`Real`, `Integer`, ...).
    pub const fn element_name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

/// FMI 2.0 causality.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

impl Causality {
    /// The FMI 2.0 keyword of the causality.
    pub const fn keyword(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

/// FMI 2.0 variability.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    /// The FMI 2.0 keyword of the variability.
    pub const fn keyword(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// FMI 2.0 `initial` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Initial {
    /// The FMI 2.0 keyword of the `initial` attribute.
    pub const fn keyword(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// A start value (or, for a calculated variable, `None`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(&'static str),
}

/// The value references of `parts`, one after the other, as an array of
/// `N`: composes dependency lists in a `const` from named parts instead of
/// copying one into another. `N` must be the total length, else the
/// constant does not compile.
///
/// ```
/// use fmi_layer::variables::{ValueReference, concat_refs};
/// const WAVE: &[ValueReference] = &[1, 2];
/// const STEERED: &[ValueReference] = &concat_refs::<3>(&[WAVE, &[4]]);
/// assert_eq!(STEERED, [1, 2, 4]);
/// ```
pub const fn concat_refs<const N: usize>(parts: &[&[ValueReference]]) -> [ValueReference; N] {
    let mut out = [0; N];
    let mut k = 0;
    let mut p = 0;
    while p < parts.len() {
        let part = parts[p];
        let mut i = 0;
        while i < part.len() {
            assert!(k < N, "concat_refs: more value references than N");
            out[k] = part[i];
            k += 1;
            i += 1;
        }
        p += 1;
    }
    assert!(k == N, "concat_refs: fewer value references than N");
    out
}

/// What an unknown of ModelStructure depends on (FMI 2.0.4, section 2.2.8).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dependencies {
    /// The variables with these value references, in this order.
    On(&'static [ValueReference]),
    /// Every known the list may name, in table order: every input and
    /// every continuous state for an output or a state derivative in Step
    /// and Continuous-time mode ([`Variable::depends_on_every_known`]);
    /// every input, parameter and the independent variable for an initial
    /// unknown ([`Variable::initial_depends_on_every_known`]).
    EveryKnown,
}

impl Dependencies {
    /// Depends on none of the knowns.
    pub const NONE: Dependencies = Dependencies::On(&[]);

    /// Whether the list is empty (as [`Dependencies::NONE`]).
    pub const fn is_empty(self) -> bool {
        match self {
            Dependencies::On(list) => list.is_empty(),
            Dependencies::EveryKnown => false,
        }
    }

    /// The value references this stands for in `variables`: the list as
    /// given, or every variable that `is_known`, in table order.
    pub fn resolve(
        self,
        variables: &[Variable],
        is_known: impl Fn(&Variable) -> bool,
    ) -> Vec<ValueReference> {
        match self {
            Dependencies::On(list) => list.to_vec(),
            Dependencies::EveryKnown => (0..)
                .zip(variables)
                .filter(|(_, v)| is_known(v))
                .map(|(vr, _)| vr)
                .collect(),
        }
    }
}

/// One scalar variable of the FMU.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    /// Unique name, as in modelDescription.xml.
    pub name: &'static str,
    /// Base type.
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` where FMI 2.0 forbids the attribute (inputs, independent).
    pub initial: Option<Initial>,
    /// Start value; required for inputs, parameters and initial exact/approx.
    pub start: Option<Start>,
    /// Unit name, declared in the model's unit table.
    pub unit: Option<&'static str>,
    /// Display unit name, declared under `unit` in the unit table.
    pub display_unit: Option<&'static str>,
    /// Smallest legal value (Real and Integer only).
    pub min: Option<f64>,
    /// Largest legal value (Real and Integer only).
    pub max: Option<f64>,
    /// One-line description.
    pub description: &'static str,
    /// For outputs: the inputs it depends on directly (feed-through) during
    /// Step mode.
    pub depends_on: Dependencies,
    /// For initial unknowns: the parameters and inputs its value depends on
    /// during Initialization mode.
    pub initial_depends_on: Dependencies,
    /// For the derivative of a continuous state: the value reference of that
    /// state (the `derivative` attribute of FMI 2.0, section 2.2.7). The
    /// derivatives, in value-reference order, define the continuous-state
    /// vector of Model Exchange.
    pub derivative: Option<ValueReference>,
}

impl Variable {
    const fn new(
        name: &'static str,
        var_type: VarType,
        causality: Causality,
        variability: Variability,
        initial: Option<Initial>,
        start: Option<Start>,
    ) -> Self {
        Variable {
            name,
            var_type,
            causality,
            variability,
            initial,
            start,
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            description: "",
            depends_on: Dependencies::NONE,
            initial_depends_on: Dependencies::NONE,
            derivative: None,
        }
    }

    /// A continuous Real input with its start value.
    pub const fn real_input(name: &'static str, start: f64) -> Self {
        Self::new(
            name,
            VarType::Real,
            Causality::Input,
            Variability::Continuous,
            None,
            Some(Start::Real(start)),
        )
    }

    /// A fixed Real parameter with its start value.
    pub const fn real_parameter(name: &'static str, start: f64) -> Self {
        Self::new(
            name,
            VarType::Real,
            Causality::Parameter,
            Variability::Fixed,
            Some(Initial::Exact),
            Some(Start::Real(start)),
        )
    }

    /// A fixed Integer parameter with its start value.
    pub const fn integer_parameter(name: &'static str, start: i32) -> Self {
        Self::new(
            name,
            VarType::Integer,
            Causality::Parameter,
            Variability::Fixed,
            Some(Initial::Exact),
            Some(Start::Integer(start)),
        )
    }

    /// A fixed Boolean parameter with its start value.
    pub const fn boolean_parameter(name: &'static str, start: bool) -> Self {
        Self::new(
            name,
            VarType::Boolean,
            Causality::Parameter,
            Variability::Fixed,
            Some(Initial::Exact),
            Some(Start::Boolean(start)),
        )
    }

    /// A continuous Real output computed by the model (initial calculated).
    pub const fn real_output(name: &'static str) -> Self {
        Self::new(
            name,
            VarType::Real,
            Causality::Output,
            Variability::Continuous,
            Some(Initial::Calculated),
            None,
        )
    }

    /// A continuous Real local computed by the model (initial calculated),
    /// such as a continuous state that is not an output or a state's
    /// derivative.
    pub const fn real_local(name: &'static str) -> Self {
        Self::new(
            name,
            VarType::Real,
            Causality::Local,
            Variability::Continuous,
            Some(Initial::Calculated),
            None,
        )
    }

    /// Sets the unit.
    pub const fn unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }

    /// Sets the display unit.
    pub const fn display_unit(mut self, display_unit: &'static str) -> Self {
        self.display_unit = Some(display_unit);
        self
    }

    /// Sets the legal range \[min, max\].
    pub const fn range(mut self, min: f64, max: f64) -> Self {
        self.min = Some(min);
        self.max = Some(max);
        self
    }

    /// Sets the smallest legal value.
    pub const fn min(mut self, min: f64) -> Self {
        self.min = Some(min);
        self
    }

    /// Sets the description.
    pub const fn describe(mut self, description: &'static str) -> Self {
        self.description = description;
        self
    }

    /// Declares the inputs this output depends on directly (their value
    /// references, for example with [`vrs!`](crate::vrs)).
    pub const fn depends_on(mut self, inputs: &'static [ValueReference]) -> Self {
        self.depends_on = Dependencies::On(inputs);
        self
    }

    /// Declares that this output or state derivative depends on every
    /// input and every continuous state (for a model that couples them all).
    pub const fn depends_on_every_known(mut self) -> Self {
        self.depends_on = Dependencies::EveryKnown;
        self
    }

    /// Declares what this initial unknown depends on in Initialization mode
    /// (value references of inputs, parameters or the independent variable).
    pub const fn initial_depends_on(mut self, knowns: &'static [ValueReference]) -> Self {
        self.initial_depends_on = Dependencies::On(knowns);
        self
    }

    /// Declares that this initial unknown depends on every input and
    /// parameter (and the independent variable) in Initialization mode.
    pub const fn initial_depends_on_every_known(mut self) -> Self {
        self.initial_depends_on = Dependencies::EveryKnown;
        self
    }

    /// Whether this is an input: the knowns an output may depend on in Step
    /// mode.
    pub const fn is_input(&self) -> bool {
        matches!(self.causality, Causality::Input)
    }

    /// Whether this is a known of Initialization mode (an input, a
    /// parameter or the independent variable): what an initial unknown may
    /// depend on.
    pub const fn is_initial_known(&self) -> bool {
        matches!(
            self.causality,
            Causality::Input | Causality::Parameter | Causality::Independent
        )
    }

    /// The value references this output or state derivative depends on in
    /// Step (and Continuous-time) mode; every known is every input and
    /// every continuous state (a variable some derivative names).
    pub fn step_dependencies(&self, variables: &[Variable]) -> Vec<ValueReference> {
        match self.depends_on {
            Dependencies::On(list) => list.to_vec(),
            Dependencies::EveryKnown => (0..)
                .zip(variables)
                .filter(|&(vr, v)| {
                    v.is_input() || variables.iter().any(|d| d.derivative == Some(vr))
                })
                .map(|(vr, _)| vr)
                .collect(),
        }
    }

    /// The value references this initial unknown depends on in
    /// Initialization mode.
    pub fn initial_dependencies(&self, variables: &[Variable]) -> Vec<ValueReference> {
        self.initial_depends_on
            .resolve(variables, Variable::is_initial_known)
    }

    /// Declares this variable the time derivative of the continuous state
    /// with value reference `state`.
    pub const fn derivative_of(mut self, state: ValueReference) -> Self {
        self.derivative = Some(state);
        self
    }
}

/// Exponents of the SI base units of a unit (FMI 2.0 `BaseUnit`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct BaseUnit {
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub k: i32,
    pub mol: i32,
    pub cd: i32,
    pub rad: i32,
}

impl BaseUnit {
    /// All exponents zero (a dimensionless unit). Set the non-zero ones with
    /// the methods named after them, e.g. `BaseUnit::NONE.m(1).s(-2)` for
    /// m/s2 (or with struct update, `BaseUnit { m: 1, s: -2, ..BaseUnit::NONE }`).
    pub const NONE: BaseUnit = BaseUnit {
        kg: 0,
        m: 0,
        s: 0,
        a: 0,
        k: 0,
        mol: 0,
        cd: 0,
        rad: 0,
    };

    /// This unit with the exponent of the kilogram set to `kg`.
    pub const fn kg(self, kg: i32) -> BaseUnit {
        BaseUnit { kg, ..self }
    }

    /// This unit with the exponent of the metre set to `m`.
    pub const fn m(self, m: i32) -> BaseUnit {
        BaseUnit { m, ..self }
    }

    /// This unit with the exponent of the second set to `s`.
    pub const fn s(self, s: i32) -> BaseUnit {
        BaseUnit { s, ..self }
    }

    /// This unit with the exponent of the ampere set to `a`.
    pub const fn a(self, a: i32) -> BaseUnit {
        BaseUnit { a, ..self }
    }

    /// This unit with the exponent of the kelvin set to `k`.
    pub const fn k(self, k: i32) -> BaseUnit {
        BaseUnit { k, ..self }
    }

    /// This unit with the exponent of the mole set to `mol`.
    pub const fn mol(self, mol: i32) -> BaseUnit {
        BaseUnit { mol, ..self }
    }

    /// This unit with the exponent of the candela set to `cd`.
    pub const fn cd(self, cd: i32) -> BaseUnit {
        BaseUnit { cd, ..self }
    }

    /// This unit with the exponent of the radian set to `rad`.
    pub const fn rad(self, rad: i32) -> BaseUnit {
        BaseUnit { rad, ..self }
    }
}

/// A display unit: value_display = factor * value + offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisplayUnit {
    pub name: &'static str,
    pub factor: f64,
    pub offset: f64,
}

impl DisplayUnit {
    /// A display unit that is `factor` times the unit, with no offset.
    pub const fn scaled(name: &'static str, factor: f64) -> DisplayUnit {
        DisplayUnit {
            name,
            factor,
            offset: 0.0,
        }
    }
}

/// A unit of the model's UnitDefinitions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    pub name: &'static str,
    pub base: BaseUnit,
    pub display_units: &'static [DisplayUnit],
}

impl Unit {
    /// A unit with no display units.
    pub const fn plain(name: &'static str, base: BaseUnit) -> Unit {
        Unit {
            name,
            base,
            display_units: &[],
        }
    }

    /// This unit with `display_units`.
    pub const fn displayed_as(self, display_units: &'static [DisplayUnit]) -> Unit {
        Unit {
            display_units,
            ..self
        }
    }
}

/// A log category the FMU declares and supports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LogCategory {
    pub name: &'static str,
    pub description: &'static str,
}

/// The DefaultExperiment of modelDescription.xml.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

/// Everything static about an FMU: the source of modelDescription.xml.
#[derive(Debug, Clone, Copy)]
pub struct ModelInfo {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub version: &'static str,
    /// The variables; a variable's value reference is its index here.
    pub variables: &'static [Variable],
    pub units: &'static [Unit],
    pub log_categories: &'static [LogCategory],
    pub default_experiment: DefaultExperiment,
    /// Whether the model uses input derivatives (fmi2SetRealInputDerivatives).
    pub can_interpolate_inputs: bool,
    /// Highest order of fmi2GetRealOutputDerivatives supported (0 = none).
    pub max_output_derivative_order: u32,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_known_of_an_output_or_derivative_is_every_input_and_state() {
        // u input, k parameter, x a state (local, with der(x)), y an
        // output depending on every known: u and x, in table order, not k.
        static TABLE: &[Variable] = &[
            Variable::real_input("u", 0.0),
            Variable::real_parameter("k", 1.0),
            Variable::real_local("x"),
            Variable::real_local("der(x)")
                .derivative_of(2)
                .depends_on_every_known(),
            Variable::real_output("y").depends_on_every_known(),
        ];
        assert_eq!(TABLE[4].step_dependencies(TABLE), vec![0, 2]);
        assert_eq!(TABLE[3].step_dependencies(TABLE), vec![0, 2]);
        assert_eq!(TABLE[2].causality, Causality::Local);
        assert_eq!(TABLE[2].initial, Some(Initial::Calculated));
        // Without states every known is every input, as before.
        assert_eq!(TABLE[4].step_dependencies(&TABLE[..2]), vec![0]);
    }
}
