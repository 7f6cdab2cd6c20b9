//! [`Lag`], a small model for testing the generic layer without a real
//! one: a first-order lag, `T dy/dt = u - y` (the standard PT1 element,
//! e.g. Åström & Murray, *Feedback Systems*, 2nd ed., section 5.3), with the
//! input extrapolated linearly over a step from its derivative `a`
//! (fmi2SetRealInputDerivatives). Its exact solution over a step of length h
//! from `y(0) = y0` with `u(s) = u0 + a s` is
//!
//! `y(h) = u0 + a (h - T) + (y0 - u0 + a T) exp(-h / T)`
//!
//! (substitute into `T y' = u - y` to check), so tests can compare with a
//! closed form. It exercises every kind of variable: a Real input with a
//! range, fixed and tunable parameters, an Integer, a Boolean and a String
//! parameter, calculated Real and Integer outputs; and every outcome of a
//! step: success, [`StepError::Discard`] when |y| would exceed `y_max`
//! (`StepError::Error` instead when `strict`), and `StepError::Error` once
//! `max_steps` steps are done.
//!
//! It offers Model Exchange too ([`ModelExchange`]): one continuous state,
//! y, whose derivative is the output dy = (u - y) / T (the table marks it
//! with `derivative_of`). The importer's integrator then owns y; the
//! derivatives are discarded (fmi2Discard) for |y| > `y_max` (an error when
//! `strict`), the model's domain. In Model Exchange `steps` stays 0 and
//! `max_steps` is not used (the integrator's steps are the importer's), and
//! the input derivatives of Co-Simulation do not exist.
//!
//! It provides directional derivatives from its analytic Jacobian: with
//! dy = (u - y) / T and ky = k y, d(dy)/du = 1/T, d(dy)/dy = -1/T,
//! d(ky)/dy = k, d(y)/dy = 1 and every other partial 0 (the knowns are u,
//! and in Model Exchange the state y).

use crate::interface::Interface;
use crate::model_exchange::{ModelExchange, ModelExchangeHooks};
use crate::slave::{Slave, StepError, Values};
use crate::variables::{
    BaseUnit, Causality, DefaultExperiment, Initial, LogCategory, ModelInfo, Start, Unit,
    ValueReference, VarType, Variability, Variable,
};
use crate::vrs;

const fn tunable(v: Variable) -> Variable {
    Variable {
        variability: Variability::Tunable,
        ..v
    }
}

const fn string_parameter(name: &'static str, start: &'static str) -> Variable {
    Variable {
        var_type: VarType::String,
        start: Some(Start::String(start)),
        ..Variable::real_parameter(name, 0.0)
    }
}

const fn integer_output(name: &'static str) -> Variable {
    Variable {
        var_type: VarType::Integer,
        variability: Variability::Discrete,
        ..Variable::real_output(name)
    }
}

crate::define_variables! {
    /// The lag's variables.
    pub enum LagVar: LAG_VARIABLES {
        /// Input u.
        U = Variable::real_input("u", 0.0).range(-10.0, 10.0).describe("Input u"),
        /// Time constant T.
        TimeConstant = Variable::real_parameter("time_constant", 0.5).unit("s").range(1e-3, 1e3)
            .describe("Time constant T"),
        /// Initial output.
        Y0 = Variable::real_parameter("y0", 0.0).range(-100.0, 100.0).describe("Initial output y(t0)"),
        /// Output gain (tunable; zero is refused by `check_real`).
        Gain = tunable(Variable::real_parameter("gain", 1.0)).range(-10.0, 10.0)
            .describe("Gain k of ky = k y; must not be zero"),
        /// Bound on |y|.
        YMax = Variable::real_parameter("y_max", 50.0).min(0.0)
            .describe("A step that would make |y| exceed this is discarded"),
        /// Error instead of discard beyond y_max.
        Strict = Variable::boolean_parameter("strict", false)
            .describe("Exceeding y_max is an error instead of a discard"),
        /// A label.
        Label = string_parameter("label", "lag").describe("A label"),
        /// Step budget.
        MaxSteps = Variable::integer_parameter("max_steps", 1_000_000).range(0.0, 1e9)
            .describe("Steps after which a step fails with an error"),
        /// Output y (the continuous state in Model Exchange).
        Y = Variable::real_output("y").describe("Output y").depends_on(vrs![LagVar::Y])
            .initial_depends_on(vrs![LagVar::Y0]),
        /// Derivative of y (at the end of the step in Co-Simulation).
        Dy = Variable::real_output("dy").describe("dy/dt = (u - y) / T")
            .derivative_of(LagVar::Y.vr()).depends_on(vrs![LagVar::U, LagVar::Y])
            .initial_depends_on(vrs![LagVar::U, LagVar::TimeConstant, LagVar::Y0]),
        /// Gain times y.
        Ky = Variable::real_output("ky").describe("k y").depends_on(vrs![LagVar::Y])
            .initial_depends_on(vrs![LagVar::Gain, LagVar::Y0]),
        /// Steps done.
        Steps = integer_output("steps").describe("Number of completed steps"),
    }
}

static LAG_UNITS: &[Unit] = &[Unit::plain("s", BaseUnit::NONE.s(1))];

static LAG_CATEGORIES: &[LogCategory] = crate::log_categories![];

/// The lag's static description.
pub static LAG_INFO: ModelInfo = ModelInfo {
    model_name: "lag",
    model_identifier: "lag",
    description: "First-order lag T dy/dt = u - y (test model of the FMI layer)",
    version: "1.0",
    variables: LAG_VARIABLES,
    units: LAG_UNITS,
    log_categories: LAG_CATEGORIES,
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 10.0,
        step_size: 0.1,
    },
    can_interpolate_inputs: true,
    max_output_derivative_order: 0,
};

/// The lag's state: the output y and the number of steps done.
#[derive(Debug, Clone, PartialEq)]
pub struct Lag {
    y: f64,
    steps: i32,
}

impl Lag {
    fn write_outputs(&self, values: &mut Values, u: f64) {
        let t = values.real(LagVar::TimeConstant.vr());
        let k = values.real(LagVar::Gain.vr());
        values.set_real(LagVar::Y.vr(), self.y);
        values.set_real(LagVar::Dy.vr(), (u - self.y) / t);
        values.set_real(LagVar::Ky.vr(), k * self.y);
        values.set_integer(LagVar::Steps.vr(), self.steps);
    }
}

/// The exact solution of `T y' = u0 + a s - y` after time `h` from `y0`.
pub fn lag_exact(y0: f64, u0: f64, a: f64, t: f64, h: f64) -> f64 {
    u0 + a * (h - t) + (y0 - u0 + a * t) * (-h / t).exp()
}

impl Slave for Lag {
    fn info() -> &'static ModelInfo {
        &LAG_INFO
    }

    const MODEL_EXCHANGE: Option<ModelExchangeHooks<Self>> = Some(ModelExchangeHooks::of());

    fn check_real(vr: ValueReference, value: f64) -> Result<(), String> {
        if vr == LagVar::Gain.vr() && value == 0.0 {
            return Err("gain must not be zero".into());
        }
        Ok(())
    }

    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = true;

    fn directional_derivative(
        &mut self,
        _interface: Interface,
        values: &Values,
        _t: f64,
        known: &[ValueReference],
        dv_known: &[f64],
        unknown: &[ValueReference],
        dv_unknown: &mut [f64],
    ) -> Result<(), StepError> {
        self.check_domain(values)?;
        let t = values.real(LagVar::TimeConstant.vr());
        let k = values.real(LagVar::Gain.vr());
        // The seeds on u and on y (a known listed twice adds up).
        let (mut du, mut dy) = (0.0, 0.0);
        for (&vr, &d) in known.iter().zip(dv_known) {
            if vr == LagVar::U.vr() {
                du += d;
            } else if vr == LagVar::Y.vr() {
                dy += d;
            } else {
                return Err(StepError::Error(format!("{vr} is not a known of the lag")));
            }
        }
        for (&vr, out) in unknown.iter().zip(dv_unknown) {
            *out = if vr == LagVar::Y.vr() {
                dy
            } else if vr == LagVar::Dy.vr() {
                (du - dy) / t
            } else if vr == LagVar::Ky.vr() {
                k * dy
            } else {
                return Err(StepError::Error(format!(
                    "{vr} is not an unknown of the lag"
                )));
            };
        }
        Ok(())
    }

    fn initialize(values: &mut Values, _start_time: f64) -> Result<Self, String> {
        let y0 = values.real(LagVar::Y0.vr());
        let y_max = values.real(LagVar::YMax.vr());
        if y0.abs() > y_max {
            return Err(format!("|y0| = {} exceeds y_max = {y_max}", y0.abs()));
        }
        let lag = Lag { y: y0, steps: 0 };
        lag.write_outputs(values, values.real(LagVar::U.vr()));
        Ok(lag)
    }

    fn do_step(&mut self, values: &mut Values, _t: f64, h: f64) -> Result<(), StepError> {
        if self.steps >= values.integer(LagVar::MaxSteps.vr()) {
            return Err(StepError::Error(format!(
                "max_steps = {} steps done",
                self.steps
            )));
        }
        let u0 = values.real(LagVar::U.vr());
        let a = values.real_derivative(LagVar::U.vr());
        let t = values.real(LagVar::TimeConstant.vr());
        let y = lag_exact(self.y, u0, a, t, h);
        let y_max = values.real(LagVar::YMax.vr());
        if y.is_nan() || y.abs() > y_max {
            let m = format!("|y| would reach {} > y_max = {y_max}", y.abs());
            return Err(if values.boolean(LagVar::Strict.vr()) {
                StepError::Error(m)
            } else {
                StepError::Discard(m)
            });
        }
        self.y = y;
        self.steps += 1;
        self.write_outputs(values, u0 + a * h);
        Ok(())
    }

    fn serialize(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.y.to_bits().to_le_bytes());
        out.extend_from_slice(&self.steps.to_le_bytes());
    }

    fn deserialize(bytes: &[u8], _values: &Values) -> Result<Self, String> {
        let (y, steps) = match bytes {
            [y @ .., s0, s1, s2, s3] if y.len() == 8 => {
                let mut b = [0u8; 8];
                b.copy_from_slice(y);
                (
                    f64::from_bits(u64::from_le_bytes(b)),
                    i32::from_le_bytes([*s0, *s1, *s2, *s3]),
                )
            }
            _ => return Err(format!("lag state must be 12 bytes, got {}", bytes.len())),
        };
        if steps < 0 {
            return Err(format!("lag state has a negative step count {steps}"));
        }
        Ok(Lag { y, steps })
    }
}

impl Lag {
    /// The model's domain |y| <= y_max, as a step error of the kind `strict` asks for.
    fn check_domain(&self, values: &Values) -> Result<(), StepError> {
        let y_max = values.real(LagVar::YMax.vr());
        if self.y.abs() <= y_max {
            return Ok(());
        }
        let m = format!("|y| = {} > y_max = {y_max}", self.y.abs());
        Err(if values.boolean(LagVar::Strict.vr()) {
            StepError::Error(m)
        } else {
            StepError::Discard(m)
        })
    }
}

impl ModelExchange for Lag {
    fn continuous_states(&self, x: &mut [f64]) {
        x[0] = self.y;
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        self.y = x[0];
    }

    fn derivatives(&mut self, values: &Values, _t: f64, dx: &mut [f64]) -> Result<(), StepError> {
        self.check_domain(values)?;
        let u = values.real(LagVar::U.vr());
        dx[0] = (u - self.y) / values.real(LagVar::TimeConstant.vr());
        Ok(())
    }

    fn outputs(&mut self, values: &mut Values, _t: f64) -> Result<(), StepError> {
        self.check_domain(values)?;
        self.write_outputs(values, values.real(LagVar::U.vr()));
        Ok(())
    }
}

/// The lag without Model Exchange: the same table and behaviour, a
/// Co-Simulation-only model (for the tests of what such a model refuses).
#[derive(Debug, Clone, PartialEq)]
pub struct CsOnlyLag(Lag);

impl Slave for CsOnlyLag {
    fn info() -> &'static ModelInfo {
        &LAG_INFO
    }
    fn check_real(vr: ValueReference, value: f64) -> Result<(), String> {
        Lag::check_real(vr, value)
    }
    fn initialize(values: &mut Values, start_time: f64) -> Result<Self, String> {
        Lag::initialize(values, start_time).map(CsOnlyLag)
    }
    fn do_step(&mut self, values: &mut Values, t: f64, h: f64) -> Result<(), StepError> {
        self.0.do_step(values, t, h)
    }
    fn serialize(&self, out: &mut Vec<u8>) {
        self.0.serialize(out);
    }
    fn deserialize(bytes: &[u8], values: &Values) -> Result<Self, String> {
        Lag::deserialize(bytes, values).map(CsOnlyLag)
    }
}

// The table's combinations are legal FMI 2.0 ones (section 2.2.7).
const _: () = {
    assert!(matches!(
        LAG_VARIABLES[LagVar::Y.vr() as usize].initial,
        Some(Initial::Calculated)
    ));
    assert!(matches!(
        LAG_VARIABLES[LagVar::U.vr() as usize].causality,
        Causality::Input
    ));
};
