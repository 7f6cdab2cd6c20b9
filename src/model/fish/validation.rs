//! The physical ranges of the parameters.

use super::step_policy::{MAX_TOLERANCE, MIN_TOLERANCE};
use crate::model::io::error::ModelError;
use crate::model::physics::params::Params;

impl Params {
    /// Checks every parameter's physical range; the error names the first
    /// offending parameter.
    pub fn validate(&self) -> Result<(), ModelError> {
        let positive = [
            ("water_density", self.water_density),
            ("body_mass", self.body_mass),
            ("head_length", self.head_length),
            ("link1_length", self.link1_length),
            ("link2_length", self.link2_length),
            ("link1_mass", self.link1_mass),
            ("link2_mass", self.link2_mass),
            ("peduncle_depth", self.peduncle_depth),
            ("fin_span", self.fin_span),
            ("internal_step", self.internal_step),
            ("max_step", self.max_step),
            ("servo_resistance", self.servo.resistance),
            ("servo_torque_constant", self.servo.torque_constant),
            ("servo_back_emf_constant", self.servo.back_emf_constant),
            ("servo_rated_voltage", self.servo.rated_voltage),
            ("servo_high_voltage", self.servo.high_voltage),
            ("servo_resistance_high", self.servo.resistance_high),
            (
                "servo_torque_constant_high",
                self.servo.torque_constant_high,
            ),
            (
                "servo_back_emf_constant_high",
                self.servo.back_emf_constant_high,
            ),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(ModelError::InvalidParameter(format!(
                    "{name} = {v} must be finite and > 0"
                )));
            }
        }
        let non_negative = [
            ("gravity", self.gravity),
            ("cg_depth", self.cg_depth),
            ("roll_damping", self.roll_damping),
            ("pitch_damping", self.pitch_damping),
            ("linear_damping", self.linear_damping),
            ("drag_coefficient", self.drag_coefficient),
            (
                "head_cross_flow_coefficient",
                self.head_cross_flow_coefficient,
            ),
            ("tail_drag_coefficient", self.tail_drag_coefficient),
            ("added_mass_coefficient", self.added_mass_coefficient),
            ("flow_speed", self.flow_speed),
            ("servo_kp", self.servo.kp),
            ("servo_kd", self.servo.kd),
            ("servo_friction_torque", self.servo.friction_torque),
            ("servo_rotor_inertia", self.servo.rotor_inertia),
            ("servo_command_period", self.servo.command_period),
            ("servo_deadband", self.servo.deadband),
            (
                "servo_friction_torque_high",
                self.servo.friction_torque_high,
            ),
        ];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(ModelError::InvalidParameter(format!(
                    "{name} = {v} must be finite and >= 0"
                )));
            }
        }
        // 0 (fixed-step RK4) or a relative tolerance the error control can
        // meet in f64: below 1e-12 the error estimate is rounding noise.
        let t = self.tolerance;
        if !(t == 0.0 || (MIN_TOLERANCE..=MAX_TOLERANCE).contains(&t)) {
            return Err(ModelError::InvalidParameter(format!(
                "tolerance = {t} must be 0 (fixed-step RK4) or within \
                 [{MIN_TOLERANCE:e}, {MAX_TOLERANCE:e}] (adaptive)"
            )));
        }
        for (name, v) in [
            ("c1", self.c1),
            ("c2", self.c2),
            (
                "servo_friction_smoothing_rate",
                self.servo.friction_smoothing_rate,
            ),
        ] {
            if !v.is_finite() {
                return Err(ModelError::InvalidParameter(format!(
                    "{name} = {v} must be finite"
                )));
            }
        }
        if self.servo.friction_smoothing_rate.is_nan() || self.servo.friction_smoothing_rate <= 0.0
        {
            return Err(ModelError::InvalidParameter(
                "the friction smoothing rate must be > 0".into(),
            ));
        }
        // Each of the two selects the adaptive integrator: both at once
        // would leave one of them silently unused.
        if self.implicit_servos && self.high_order {
            return Err(ModelError::InvalidParameter(
                "implicit_servos and high_order each select an adaptive integrator \
                 (ROS34PW2 and DOP853): set at most one of them"
                    .into(),
            ));
        }
        Ok(())
    }
}
