//! The macros that declare a variable table and bind it to a model:
//! [`define_variables!`](crate::define_variables) (the enum of value
//! references, the table, and with bindings the functions that move values
//! between [`Values`](crate::slave::Values) and the model's structs) and
//! [`vrs!`](crate::vrs) (dependency lists).

/// The value references of variables of a [`define_variables!`](crate::define_variables)
/// enum, as a `&'static` slice for a dependency list: `vrs![Var::U, Var::K]`.
#[macro_export]
macro_rules! vrs {
    ($($var:expr),* $(,)?) => {
        &[$($var.vr()),*]
    };
}

/// Declares a model's variables once: an enum whose discriminants are the
/// value references, and the static table of [`Variable`](crate::variables::Variable)s in the same order.
///
/// ```
/// use fmi_layer::variables::Variable;
/// fmi_layer::define_variables! {
///     /// The example's variables.
///     pub enum Var: EXAMPLE_VARIABLES {
///         Gain = Variable::real_parameter("gain", 2.0),
///         Y = Variable::real_output("y"),
///     }
/// }
/// assert_eq!(Var::Y.vr(), 1);
/// assert_eq!(EXAMPLE_VARIABLES[1].name, "y");
/// ```
///
/// With `=> Parameters, Inputs, Outputs` after the table's name, each
/// variable is also bound to the model: `=> parameter(field.path)` and
/// `=> input(field.path)` name the field of the parameter or input struct
/// that the variable sets, `=> output(|o| expression)` what the output
/// reads from the output struct, `=> local(|o| expression)` the same for a
/// local (a continuous state that is not an output, a state derivative).
/// The enum then gets `read_parameters`, `read_inputs`,
/// `read_input_derivatives` and `write_outputs` (outputs and locals); the
/// compiler checks every field name and type, and a constant assertion
/// that each binding's kind is the variable's causality.
///
/// ```
/// use fmi_layer::slave::Values;
/// use fmi_layer::variables::Variable;
/// #[derive(Default)]
/// struct Gain { k: f64, on: bool }
/// #[derive(Default)]
/// struct In { u: f64 }
/// struct Out { y: f64 }
/// fmi_layer::define_variables! {
///     /// The example's variables.
///     pub enum Var: BOUND_VARIABLES => Gain, In, Out {
///         U = Variable::real_input("u", 0.5) => input(u),
///         K = Variable::real_parameter("k", 2.0) => parameter(k),
///         On = Variable::boolean_parameter("on", true) => parameter(on),
///         Y = Variable::real_output("y") => output(|o| o.y),
///         Y2 = Variable::real_local("y2") => local(|o| o.y * o.y),
///     }
/// }
/// # let info = fmi_layer::variables::ModelInfo {
/// #     model_name: "gain", model_identifier: "gain", description: "", version: "1",
/// #     variables: BOUND_VARIABLES, units: &[], log_categories: &[],
/// #     default_experiment: fmi_layer::variables::DefaultExperiment {
/// #         start_time: 0.0, stop_time: 1.0, step_size: 0.1 },
/// #     can_interpolate_inputs: false, max_output_derivative_order: 0 };
/// let mut values = Values::at_start(&info);
/// let (mut gain, mut input) = (Gain::default(), In::default());
/// Var::read_parameters(&values, &mut gain);
/// Var::read_inputs(&values, &mut input);
/// assert_eq!((gain.k, gain.on, input.u), (2.0, true, 0.5));
/// Var::write_outputs(&Out { y: gain.k * input.u }, &mut values);
/// assert_eq!(values.real(Var::Y.vr()), 1.0);
/// Var::write_outputs(&Out { y: 3.0 }, &mut values);
/// assert_eq!(values.real(Var::Y2.vr()), 9.0);
/// ```
///
/// With `=> Parameters, Inputs, Outputs<S> where S: Bound`, the outputs are
/// a struct generic over the model's scalar, every output and local binding
/// reads an `S` from `&Outputs<S>`, and the enum gets `write_outputs_as`
/// instead of `write_outputs`: each value taken to a Real by a function of
/// the caller's (the value itself; for a model evaluated on dual numbers,
/// the derivative part, so that what a binding computes from the outputs
/// is differentiated along with them).
///
/// ```
/// use fmi_layer::slave::Values;
/// use fmi_layer::variables::Variable;
/// /// A scalar and its derivative along one direction (a dual number).
/// #[derive(Clone, Copy)]
/// struct Dual { re: f64, eps: f64 }
/// trait Number: Copy + std::ops::Mul<Output = Self> {}
/// impl Number for f64 {}
/// impl Number for Dual {}
/// impl std::ops::Mul for Dual {
///     type Output = Dual;
///     fn mul(self, o: Dual) -> Dual {
///         Dual { re: self.re * o.re, eps: self.eps * o.re + self.re * o.eps }
///     }
/// }
/// struct P;
/// struct In;
/// struct Out<S> { y: S }
/// fmi_layer::define_variables! {
///     /// The example's variables.
///     pub enum Var: SQUARES => P, In, Out<S> where S: Number {
///         Y = Variable::real_output("y") => output(|o| o.y),
///         Y2 = Variable::real_local("y2") => local(|o| o.y * o.y),
///     }
/// }
/// # let info = fmi_layer::variables::ModelInfo {
/// #     model_name: "sq", model_identifier: "sq", description: "", version: "1",
/// #     variables: SQUARES, units: &[], log_categories: &[],
/// #     default_experiment: fmi_layer::variables::DefaultExperiment {
/// #         start_time: 0.0, stop_time: 1.0, step_size: 0.1 },
/// #     can_interpolate_inputs: false, max_output_derivative_order: 0 };
/// let mut values = Values::at_start(&info);
/// Var::write_outputs_as(&Out { y: 3.0 }, |v| v, &mut values);
/// assert_eq!(values.real(Var::Y2.vr()), 9.0);
/// // d(y^2) = 2 y dy: the binding differentiated, not applied to dy.
/// Var::write_outputs_as(&Out { y: Dual { re: 3.0, eps: 1.0 } }, |v| v.eps, &mut values);
/// assert_eq!(values.real(Var::Y2.vr()), 6.0);
/// ```
///
/// A binding whose kind is not the variable's causality does not compile:
///
/// ```compile_fail
/// use fmi_layer::variables::Variable;
/// struct P { k: f64 }
/// struct In;
/// struct Out;
/// fmi_layer::define_variables! {
///     pub enum Var: WRONG => P, In, Out {
///         K = Variable::real_output("k") => parameter(k),
///     }
/// }
/// ```
///
/// Nor does a local binding of an output:
///
/// ```compile_fail
/// use fmi_layer::variables::Variable;
/// struct P;
/// struct In;
/// struct Out { y: f64 }
/// fmi_layer::define_variables! {
///     pub enum Var: WRONG_LOCAL => P, In, Out {
///         Y = Variable::real_output("y") => local(|o| o.y),
///     }
/// }
/// ```
#[macro_export]
macro_rules! define_variables {
    (
        $(#[$meta:meta])*
        $vis:vis enum $Enum:ident : $TABLE:ident => $P:ty, $I:ty, $O:ty where $S:ident : $Bound:path {
            $( $(#[$vmeta:meta])* $Var:ident = $def:expr => $kind:ident ( $($bind:tt)* ) ),* $(,)?
        }
    ) => {
        $crate::define_variables! {
            @bound $(#[$meta])* $vis enum $Enum : $TABLE => $P, $I {
                $( $(#[$vmeta])* $Var = $def => $kind ( $($bind)* ) ),*
            }
        }

        impl $Enum {
            /// Writes every output and every local into `values`: what its
            /// binding reads from `source`, the model's outputs in the
            /// scalar `S`, taken to a Real by `part` (the value itself, or
            /// the part of it that a model's own scalar carries, such as
            /// the derivative part of a dual number).
            pub fn write_outputs_as<$S: $Bound>(
                source: &$O,
                part: impl Fn($S) -> f64,
                values: &mut $crate::slave::Values,
            ) {
                $( $crate::__binding!(@output_as [$kind($($bind)*)] $O, $S, $Enum::$Var, source, part, values); )*
            }
        }
    };
    (
        $(#[$meta:meta])*
        $vis:vis enum $Enum:ident : $TABLE:ident => $P:ty, $I:ty, $O:ty {
            $( $(#[$vmeta:meta])* $Var:ident = $def:expr => $kind:ident ( $($bind:tt)* ) ),* $(,)?
        }
    ) => {
        $crate::define_variables! {
            @bound $(#[$meta])* $vis enum $Enum : $TABLE => $P, $I {
                $( $(#[$vmeta])* $Var = $def => $kind ( $($bind)* ) ),*
            }
        }

        impl $Enum {
            /// Writes every output and every local into `values`, read from
            /// `source` as its binding says.
            pub fn write_outputs(source: &$O, values: &mut $crate::slave::Values) {
                $( $crate::__binding!(@output [$kind($($bind)*)] $O, $Enum::$Var, source, values); )*
            }
        }
    };
    (
        @bound $(#[$meta:meta])*
        $vis:vis enum $Enum:ident : $TABLE:ident => $P:ty, $I:ty {
            $( $(#[$vmeta:meta])* $Var:ident = $def:expr => $kind:ident ( $($bind:tt)* ) ),*
        }
    ) => {
        $crate::define_variables! {
            $(#[$meta])*
            $vis enum $Enum : $TABLE {
                $( $(#[$vmeta])* $Var = $def ),*
            }
        }

        impl $Enum {
            /// Sets every field of `target` that a parameter is bound to,
            /// from `values`.
            pub fn read_parameters(values: &$crate::slave::Values, target: &mut $P) {
                $( $crate::__binding!(@parameter [$kind($($bind)*)] $Enum::$Var, values, target); )*
            }

            /// Sets every field of `target` that an input is bound to, from
            /// `values`.
            pub fn read_inputs(values: &$crate::slave::Values, target: &mut $I) {
                $( $crate::__binding!(@input [$kind($($bind)*)] read, $Enum::$Var, values, target); )*
            }

            /// Sets every field of `target` that an input is bound to, to
            /// the input's time derivative (fmi2SetRealInputDerivatives).
            pub fn read_input_derivatives(values: &$crate::slave::Values, target: &mut $I) {
                $( $crate::__binding!(@input [$kind($($bind)*)] derivative, $Enum::$Var, values, target); )*
            }
        }

        const _: () = {
            $( $crate::__binding!(@check [$kind] $Var, $def); )*
        };
    };
    (
        $(#[$meta:meta])*
        $vis:vis enum $Enum:ident : $TABLE:ident {
            $( $(#[$vmeta:meta])* $Var:ident = $def:expr ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        #[repr(u32)]
        $vis enum $Enum {
            $( $(#[$vmeta])* $Var ),*
        }

        impl $Enum {
            /// Every variable, in value-reference order.
            pub const ALL: &'static [$Enum] = &[$($Enum::$Var),*];

            /// The value reference of this variable.
            pub const fn vr(self) -> $crate::variables::ValueReference {
                self as $crate::variables::ValueReference
            }

            /// The table entry of this variable.
            pub fn variable(self) -> &'static $crate::variables::Variable {
                &$TABLE[self as usize]
            }
        }

        /// The variable table, indexed by value reference.
        $vis static $TABLE: &[$crate::variables::Variable] = &[$($def),*];
    };
}

/// One binding of [`define_variables!`](crate::define_variables), expanded
/// for one of the generated functions (or to nothing where its kind is
/// another), or its causality check. Not for direct use.
#[doc(hidden)]
#[macro_export]
macro_rules! __binding {
    (@parameter [parameter($($field:tt)+)] $var:expr, $values:ident, $target:ident) => {
        $target.$($field)+ = $crate::slave::Scalar::read($values, $var.vr());
    };
    (@parameter [$kind:ident($($other:tt)*)] $($rest:tt)*) => {};
    (@input [input($($field:tt)+)] $how:ident, $var:expr, $values:ident, $target:ident) => {
        $target.$($field)+ = $crate::slave::Scalar::$how($values, $var.vr());
    };
    (@input [$kind:ident($($other:tt)*)] $($rest:tt)*) => {};
    (@output [output($read:expr)] $O:ty, $var:expr, $source:ident, $values:ident) => {{
        let read: fn(&$O) -> _ = $read;
        $crate::slave::Scalar::write(read($source), $values, $var.vr());
    }};
    (@output [local($read:expr)] $O:ty, $var:expr, $source:ident, $values:ident) => {
        $crate::__binding!(@output [output($read)] $O, $var, $source, $values)
    };
    (@output [$kind:ident($($other:tt)*)] $($rest:tt)*) => {};
    (@output_as [output($read:expr)] $O:ty, $S:ident, $var:expr, $source:ident, $part:ident, $values:ident) => {{
        let read: fn(&$O) -> $S = $read;
        $values.set_real($var.vr(), $part(read($source)));
    }};
    (@output_as [local($read:expr)] $O:ty, $S:ident, $var:expr, $source:ident, $part:ident, $values:ident) => {
        $crate::__binding!(@output_as [output($read)] $O, $S, $var, $source, $part, $values)
    };
    (@output_as [$kind:ident($($other:tt)*)] $($rest:tt)*) => {};
    (@check [$kind:ident] $var:ident, $def:expr) => {
        assert!(
            matches!({
                // A const item, so that the definition's dependency lists
                // (`vrs!`) are promoted to statics as in the table.
                const DEF: $crate::variables::Variable = $def;
                DEF.causality
            }, $crate::__binding!(@causality $kind)),
            concat!(stringify!($var), " is bound as ", stringify!($kind), " but is not one")
        );
    };
    (@causality parameter) => { $crate::variables::Causality::Parameter };
    (@causality input) => { $crate::variables::Causality::Input };
    (@causality output) => { $crate::variables::Causality::Output };
    (@causality local) => { $crate::variables::Causality::Local };
}
