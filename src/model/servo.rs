//! Position-controlled hobby servo (Hitec HS-5646WP) as a lumped DC motor. (STUB: being written)

/// Servo parameters, all at the output shaft (after the gearbox).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoParams {
    /// Proportional gain of the internal position loop, Kp [V/rad].
    pub kp: f64,
    /// Derivative gain on the measured joint rate, Kd [V s/rad].
    pub kd: f64,
    /// Armature resistance R [Ohm].
    pub resistance: f64,
    /// Torque constant at the output shaft K_t [N m/A] (includes gear efficiency).
    pub torque_constant: f64,
    /// Back-EMF constant at the output shaft K_e [V s/rad].
    pub back_emf_constant: f64,
    /// Coulomb friction torque at the output shaft [N m].
    pub friction_torque: f64,
    /// Rate below which friction is smoothed (tanh) [rad/s].
    pub friction_smoothing_rate: f64,
    /// Rotor inertia reflected to the output shaft, J_m N^2 [kg m2].
    pub rotor_inertia: f64,
}

impl ServoParams {
    /// Hitec HS-5646WP at 6 V, lumped at the output shaft (data sheet: 0.20 s
    /// per 60 degrees, 11.3 kg cm stall, 330 mA no-load, 2100 mA stall).
    /// R = V / I_stall, K_t = tau_stall / I_stall, K_e = (V - R I_nl) / w_nl,
    /// friction = K_t I_nl. The loop gains and the rotor inertia are not on
    /// the data sheet: kp saturates the 6 V supply beyond 8.6 degrees of
    /// error; J_m N^2 = 0.01 kg m2 is mid-range for a servo of this size.
    pub const HS_5646WP: ServoParams = ServoParams {
        kp: 40.0,
        kd: 0.5,
        resistance: 2.86,
        torque_constant: 0.528,
        back_emf_constant: 0.966,
        friction_torque: 0.528 * 0.33,
        friction_smoothing_rate: 0.05,
        rotor_inertia: 0.01,
    };
}

/// The servo's electrical and mechanical operating point at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ServoState {
    /// Armature voltage V_a [V].
    pub voltage: f64,
    /// Motor current i [A].
    pub current: f64,
    /// Output torque on the joint, K_t i - friction [N m].
    pub torque: f64,
    /// Electrical power V_a i [W].
    pub electrical_power: f64,
    /// Copper loss i^2 R [W].
    pub copper_loss: f64,
    /// Gear loss (K_e - K_t) i dtheta [W].
    pub gear_loss: f64,
    /// Friction loss friction * dtheta [W].
    pub friction_loss: f64,
    /// Shaft power torque * dtheta [W].
    pub shaft_power: f64,
}

/// Servo operating point for supply voltage `supply`, reference `theta_ref`,
/// joint angle `theta` and rate `dtheta`.
pub fn servo(p: &ServoParams, supply: f64, theta_ref: f64, theta: f64, dtheta: f64) -> ServoState {
    let _ = (p, supply, theta_ref, theta, dtheta);
    todo!()
}
