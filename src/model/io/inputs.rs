//! The control inputs of the fish, their extrapolation over a step and
//! their validation.

use super::error::ModelError;
use crate::model::numerics::real::{Real, lit};

/// The control inputs of the fish. Defaults: the FMU's start values.
#[derive(Debug, Clone, Copy, PartialEq)]
///
/// The scalar `S` is `f64`, or a dual number for the derivatives with
/// respect to the inputs ([`Real`]).
pub struct Inputs<S = f64> {
    /// Tail-beat frequency f \[Hz\]. Default 1.
    pub tbf: S,
    /// Wavelength lambda of the body wave \[m\]. Default 0.74 (one body length).
    pub wavelength: S,
    /// Supply voltage of the servos \[V\]; <= 0 leaves the tail unpowered. Default 6.
    pub servo_voltage: S,
    /// Scale A of the body-wave envelope \[1\]. Default 1.
    pub amplitude_scale: S,
    /// Offset added to the first joint's reference \[rad\]; positive turns the
    /// fish toward positive yaw. Default 0.
    pub tail_offset: S,
    /// Ballast mass above neutral buoyancy \[kg\]; positive sinks. Default 0.
    pub ballast: S,
}

impl<S: Copy> Inputs<S> {
    /// The fields as an array, in the order of [`Inputs::NAMES`]: the one
    /// place besides the struct and [`Inputs::from_array`] that lists them.
    pub const fn to_array(&self) -> [S; 6] {
        [
            self.tbf,
            self.wavelength,
            self.servo_voltage,
            self.amplitude_scale,
            self.tail_offset,
            self.ballast,
        ]
    }

    /// The inputs from an array in the order of [`Inputs::NAMES`].
    pub const fn from_array(a: [S; 6]) -> Inputs<S> {
        Inputs {
            tbf: a[0],
            wavelength: a[1],
            servo_voltage: a[2],
            amplitude_scale: a[3],
            tail_offset: a[4],
            ballast: a[5],
        }
    }
}

impl<S: Real> Inputs<S> {
    /// The wave's angular frequency omega = 2 pi f \[rad/s\]: the rate of
    /// its phase and the factor from d/dphi to d/dt.
    pub fn omega(&self) -> S {
        lit::<S>(std::f64::consts::TAU) * self.tbf
    }

    /// The wavenumber k = 2 pi / lambda \[rad/m\].
    pub fn wavenumber(&self) -> S {
        lit::<S>(std::f64::consts::TAU) / self.wavelength
    }
}

impl Inputs {
    /// The FMU's start values.
    pub const DEFAULT: Inputs = Inputs {
        tbf: 1.0,
        wavelength: 0.74,
        servo_voltage: 6.0,
        amplitude_scale: 1.0,
        tail_offset: 0.0,
        ballast: 0.0,
    };

    /// The fields' names, in the order of [`Inputs::to_array`].
    pub const NAMES: [&'static str; 6] = [
        "tbf",
        "wavelength",
        "servo_voltage",
        "amplitude_scale",
        "tail_offset",
        "ballast",
    ];

    /// `self + rate * dt`, field by field.
    pub(in crate::model) fn extrapolate(&self, rate: &Inputs, dt: f64) -> Inputs {
        let (u, du) = (self.to_array(), rate.to_array());
        Inputs::from_array(std::array::from_fn(|i| u[i] + du[i] * dt))
    }

    /// Rates that are all zero: inputs held constant over a step.
    pub const CONSTANT: Inputs = Inputs::from_array([0.0; 6]);

    /// The bit patterns of the fields (for exact comparisons: -0.0 and 0.0
    /// differ, NaN never matches a finite key because a NaN evaluation is
    /// never stored).
    pub(in crate::model) fn bits(&self) -> [u64; 6] {
        self.to_array().map(f64::to_bits)
    }

    /// Checks the inputs' physical ranges: every input finite, `tbf` >= 0
    /// and `wavelength` > 0. The FMU's variable table declares narrower
    /// ranges of its own, which the FMI layer checks on every set; these are
    /// the limits of the physics, for any caller.
    pub fn validate(&self) -> Result<(), ModelError> {
        let i = self;
        for (name, v) in Inputs::NAMES.into_iter().zip(i.to_array()) {
            if !v.is_finite() {
                return Err(ModelError::InvalidInput(format!(
                    "{name} = {v} must be finite"
                )));
            }
        }
        if i.tbf < 0.0 {
            return Err(ModelError::InvalidInput(format!(
                "tbf = {} Hz must be >= 0",
                i.tbf
            )));
        }
        if i.wavelength.is_nan() || i.wavelength <= 0.0 {
            return Err(ModelError::InvalidInput(format!(
                "wavelength = {} m must be > 0",
                i.wavelength
            )));
        }
        Ok(())
    }
}

impl Default for Inputs<f64> {
    fn default() -> Self {
        Self::DEFAULT
    }
}
