//! Why the model could not be built or advanced.

/// Why the model could not be built or advanced.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelError {
    /// A parameter is out of its physical range.
    InvalidParameter(String),
    /// An input is out of its physical range (non-positive wavelength, ...).
    InvalidInput(String),
    /// The state or its derivative became NaN or infinite at this time \[s\].
    NonFinite { time: f64 },
    /// The head pitched to +-90 degrees, where Euler angles are singular.
    PitchSingularity { time: f64 },
    /// The mass matrix lost positive definiteness (a degenerate geometry).
    SingularMassMatrix { time: f64 },
    /// The adaptive integrator's step fell below what it can resolve at
    /// this time \[s\] and step \[s\].
    StepSizeTooSmall { time: f64, step: f64 },
    /// The adaptive integrator attempted its budget of steps for one advance
    /// (see [`adaptive_step_budget`](crate::model::fish::step_policy::adaptive_step_budget))
    /// and reached only this time \[s\].
    TooManySteps { time: f64, attempts: u64 },
    /// A step \[s\] longer than one advance may take (the limit \[s\]: 10^7
    /// internal steps with RK4, the budget with the adaptive integrator, see
    /// [`plan`](crate::model::fish::step_policy::plan)); refused before any work.
    StepTooLong { step: f64, limit: f64 },
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ModelError::InvalidParameter(m) => write!(f, "invalid parameter: {m}"),
            ModelError::InvalidInput(m) => write!(f, "invalid input: {m}"),
            ModelError::NonFinite { time } => {
                write!(f, "the state became non-finite at t = {time} s")
            }
            ModelError::PitchSingularity { time } => {
                write!(
                    f,
                    "pitch reached +-90 degrees (Euler-angle singularity) at t = {time} s"
                )
            }
            ModelError::SingularMassMatrix { time } => {
                write!(
                    f,
                    "the mass matrix is not positive definite at t = {time} s"
                )
            }
            ModelError::StepSizeTooSmall { time, step } => {
                write!(
                    f,
                    "the adaptive integrator's step fell to {step:e} s at t = {time} s \
                     (raise the tolerance or lower the stiffness)"
                )
            }
            ModelError::TooManySteps { time, attempts } => {
                write!(
                    f,
                    "the adaptive integrator attempted {attempts} steps, the budget of this \
                     advance, and reached only t = {time} s (raise the tolerance, make the \
                     model less stiff or take a shorter step)"
                )
            }
            ModelError::StepTooLong { step, limit } => {
                write!(
                    f,
                    "a step of {step} s is longer than the {limit} s one advance may cover \
                     with this integrator: split it"
                )
            }
        }
    }
}

impl std::error::Error for ModelError {}

impl ModelError {
    /// The error with `dt` added to the times it names: an integrator that
    /// runs in time relative to its start reports times from 0.
    pub fn shifted(self, dt: f64) -> ModelError {
        match self {
            ModelError::NonFinite { time } => ModelError::NonFinite { time: time + dt },
            ModelError::PitchSingularity { time } => {
                ModelError::PitchSingularity { time: time + dt }
            }
            ModelError::SingularMassMatrix { time } => {
                ModelError::SingularMassMatrix { time: time + dt }
            }
            ModelError::StepSizeTooSmall { time, step } => ModelError::StepSizeTooSmall {
                time: time + dt,
                step,
            },
            ModelError::TooManySteps { time, attempts } => ModelError::TooManySteps {
                time: time + dt,
                attempts,
            },
            other => other,
        }
    }
}
