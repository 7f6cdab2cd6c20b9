//! Position-controlled hobby servo (Hitec HS-5646WP) as a lumped DC motor.
//!
//! A hobby servo takes a position command and closes its own loop: the
//! controller drives the motor with an armature voltage saturated at the
//! supply, and the gearbox output is the joint. Everything here is referred
//! to the output shaft (after the gearbox), so the constants already contain
//! the gear ratio N and the gear efficiency.
//!
//! Model (lumped permanent-magnet DC motor, e.g. Franklin, Powell and
//! Emami-Naeini, *Feedback Control of Dynamic Systems*, sec. 2.3), with the
//! joint angle theta and rate dtheta:
//!
//! ```text
//! e     = dz(theta_cmd - theta, e_d)                               error beyond the deadband
//! V_a   = sat(Kp e - Kd dtheta, +-V_supply)                       position loop
//! i     = (V_a - K_e dtheta) / R                                  quasi-static armature
//! tau_f = tau_c tanh(dtheta / omega_s)                            smoothed Coulomb friction
//! tau   = K_t i - tau_f                                           torque on the joint
//! ```
//!
//! `theta_cmd` is the joint reference as the servo receives it: continuous,
//! or sampled every T_u and held ([`ServoParams::command_period`], module
//! [`command`](crate::model::fish::command)); `dz` is the dead zone of width e_d
//! ([`dead_zone`]). The derivative term acts on the measured rate, not on
//! the command's, so a held command needs no rate of its own.
//!
//! The armature inductance is neglected: its time constant L/R (tens to
//! hundreds of microseconds) is far faster than the joint mechanics, so the
//! current follows the voltage quasi-statically and does not set the
//! integrator step.
//!
//! Power balance (an identity of the model, checked by the tests):
//! `V_a i = i^2 R + (K_e - K_t) i dtheta + tau_f dtheta + tau dtheta`, i.e.
//! electrical = copper + gear + friction + shaft. K_e > K_t at the output
//! shaft because the gearbox loses power: `K_t i dtheta` is what reaches the
//! shaft of the `K_e i dtheta` converted by the motor.
//!
//! The rotor inertia (`J_m N^2`) is not used here: it belongs to the joint's
//! equation of motion and is added to the tail's mass matrix by the tail model.
//!
//! **Two data-sheet points.** The HS-5646WP data sheet gives the no-load
//! speed and the stall torque at 6.0 V and at 7.4 V. One set of constants
//! cannot meet both: with the 6 V constants the motor at 7.4 V would run
//! `(7.4 - R I_nl) / K_e = 6.68 rad/s` (data sheet 5.82) and stall at
//! `K_t 7.4 / R = 1.37 N m` (data sheet 1.265), and no fixed drive-voltage
//! drop fixes both (the stall-torque ratio 1.265 / 1.108 = 1.14 below the
//! voltage ratio 1.23 would need a negative drop). The effective constants
//! of the servo (motor and drive electronics lumped) are therefore derived
//! at each data-sheet voltage with the same formulas, and
//! [`ServoParams::constants_at`] interpolates them linearly in the supply
//! between the two points and holds them outside (no data there). This is
//! an empirical fit to the data sheet, not a motor law.

use crate::model::numerics::real::{Real, lit};

/// Servo parameters, all at the output shaft (after the gearbox).
///
/// [`Default`] is the Hitec HS-5646WP from its data sheet: 0.20 / 0.18 s
/// per 60 degrees and 11.3 / 12.9 kg cm (1.108 / 1.265 N m) stall torque at
/// 6.0 / 7.4 V, 330 mA no-load current, 2100 mA stall current. The data
/// sheet as quoted in the project's notes gives one figure for each current;
/// both voltages use it. The constants without suffix hold at
/// `rated_voltage`, the `_high` ones at `high_voltage`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoParams {
    /// Proportional gain of the internal position loop, Kp \[V/rad\].
    /// Default 200 V/rad: the loop saturates at 6 V beyond 0.03 rad
    /// (1.7 deg) of error. The manufacturer does not publish the gain; it is
    /// bounded by the data sheet's transit time: with 40 V/rad the last
    /// degrees of a no-load 60 deg move crawl (the loop's time constant
    /// (Kd + K_e) / Kp is 49 ms, and friction leaves a 1.35 deg dead zone
    /// tau_c R / (K_t Kp)), so the move takes 0.5 s against the data sheet's
    /// 0.20 s; 200 V/rad brings it within 10 % (docs/MODEL.md, section 4).
    pub kp: f64,
    /// Derivative gain on the measured joint rate, Kd \[V s/rad\].
    /// Default 1.0 V s/rad (chosen; with the back-EMF K_e = 0.966 V s/rad
    /// it damps the position loop's resonance).
    pub kd: f64,
    /// Armature resistance R \[Ohm\]. Default 2.86 Ohm = V / I_stall
    /// = 6.0 V / 2.1 A (data sheet).
    pub resistance: f64,
    /// Torque constant at the output shaft K_t \[N m/A\] (includes gear
    /// efficiency). Default 0.528 N m/A = tau_stall / I_stall
    /// = 1.108 N m / 2.1 A (data sheet).
    pub torque_constant: f64,
    /// Back-EMF constant at the output shaft K_e \[V s/rad\].
    /// Default 0.966 V s/rad = (V - R I_nl) / w_nl
    /// = (6.0 V - 2.86 Ohm * 0.33 A) / 5.236 rad/s (data sheet: 0.20 s per
    /// 60 degrees gives w_nl = 5.236 rad/s).
    pub back_emf_constant: f64,
    /// Coulomb friction torque at the output shaft tau_c \[N m\].
    /// Default K_t I_nl = 0.528 N m/A * 0.33 A = 0.174 N m: at no load the
    /// motor current only overcomes friction (data sheet no-load current).
    pub friction_torque: f64,
    /// Rate omega_s below which friction is smoothed \[rad/s\]: the friction is
    /// tau_c tanh(dtheta / omega_s) instead of tau_c sign(dtheta), so the ODE
    /// right-hand side stays smooth (fixed-step RK4 keeps its order).
    /// Default 0.05 rad/s (1 % of the no-load speed; chosen). The fish needs
    /// it > 0 ([`Params::validate`](crate::model::Params::validate) refuses the
    /// rest); [`friction`] alone reads a value <= 0 as the sign function.
    pub friction_smoothing_rate: f64,
    /// Rotor inertia reflected to the output shaft, J_m N^2 \[kg m2\].
    /// Not published by Hitec, and no source for it was found; it is
    /// bounded by the data sheet's no-load transit time (0.20 s per 60 deg
    /// at 6 V, 0.18 s at 7.4 V): with the default loop a 60 deg move from
    /// rest stays within 10 % of both for J_r up to about 0.0036 kg m2
    /// (the 7.4 V figure is the tighter). Default 0.003 kg m2 (transit
    /// +7 % at 6 V, +8 % at 7.4 V; test `no_load_transit_matches_the_data_sheet`).
    pub rotor_inertia: f64,
    /// Supply voltage at which `resistance`, `torque_constant`,
    /// `back_emf_constant` and `friction_torque` hold \[V\]. Default 6.0
    /// (the data sheet's first column).
    pub rated_voltage: f64,
    /// Supply voltage of the second data-sheet point \[V\]. Default 7.4. The
    /// constants are interpolated linearly between the two voltages and
    /// held outside; `high_voltage <= rated_voltage` uses the rated
    /// constants at every supply.
    pub high_voltage: f64,
    /// Armature resistance at `high_voltage` \[Ohm\]. Default 3.52 Ohm
    /// = 7.4 V / 2.1 A (data sheet).
    pub resistance_high: f64,
    /// Torque constant at `high_voltage` \[N m/A\]. Default 0.602 N m/A
    /// = 1.265 N m / 2.1 A (data sheet: 12.9 kg cm at 7.4 V).
    pub torque_constant_high: f64,
    /// Back-EMF constant at `high_voltage` \[V s/rad\]. Default 1.072 V s/rad
    /// = (7.4 V - 3.52 Ohm * 0.33 A) / 5.818 rad/s (data sheet: 0.18 s per
    /// 60 deg at 7.4 V).
    pub back_emf_constant_high: f64,
    /// Coulomb friction torque at `high_voltage` \[N m\]. Default
    /// K_t I_nl = 0.602 N m/A * 0.33 A = 0.199 N m (the no-load current
    /// only overcomes friction, as at 6 V).
    pub friction_torque_high: f64,
    /// Command update period T_u of the servo's pulse train \[s\]: the
    /// position command is sampled every T_u and held (zero-order hold,
    /// `theta_cmd(t) = theta_ref(t_k)` for `t_k <= t < t_k + T_u`, with
    /// `t_k = t_0 + k T_u` from the start time t_0). A hobby servo reads a
    /// pulse of 1 to 2 ms in a frame of 20 ms (50 Hz; 3.3 to 10 ms for
    /// servos that accept faster frames). 0 (the default) is a continuous
    /// command. Unused with ideal servos. See [`crate::model::fish::command`].
    pub command_period: f64,
    /// Deadband e_d of the position loop \[rad\]: the servo does not drive
    /// within +-e_d of its command, `e_eff = sign(e) max(|e| - e_d, 0)`
    /// ([`dead_zone`]). A digital servo's deadband is a few microseconds of
    /// pulse width (about 1 to 8 us, about 0.1 to 0.8 deg at about 10 us per
    /// degree). 0 (the default) is no deadband.
    pub deadband: f64,
}

/// The motor constants in effect at one supply voltage (all at the output
/// shaft): R \[Ohm\], K_t \[N m/A\], K_e \[V s/rad\], tau_c \[N m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorConstants<S = f64> {
    /// Armature resistance R \[Ohm\].
    pub resistance: S,
    /// Torque constant K_t \[N m/A\].
    pub torque_constant: S,
    /// Back-EMF constant K_e \[V s/rad\].
    pub back_emf_constant: S,
    /// Coulomb friction torque tau_c \[N m\].
    pub friction_torque: S,
}

/// Hitec HS-5646WP data sheet figures, used by the defaults.
mod hs5646wp {
    /// No-load current \[A\].
    pub const NO_LOAD_CURRENT: f64 = 0.33;
    /// Torque constant at the output shaft at 6.0 V, tau_stall / I_stall
    /// = 1.108 N m / 2.1 A \[N m/A\].
    pub const TORQUE_CONSTANT: f64 = 0.528;
    /// The same at 7.4 V, 1.265 N m / 2.1 A \[N m/A\].
    pub const TORQUE_CONSTANT_HIGH: f64 = 0.602;
}

impl ServoParams {
    /// The Hitec HS-5646WP (see the field docs for each source).
    pub const HS_5646WP: ServoParams = ServoParams {
        kp: 200.0,
        kd: 1.0,
        resistance: 2.86,
        torque_constant: hs5646wp::TORQUE_CONSTANT,
        back_emf_constant: 0.966,
        friction_torque: hs5646wp::TORQUE_CONSTANT * hs5646wp::NO_LOAD_CURRENT,
        friction_smoothing_rate: 0.05,
        rotor_inertia: 0.003,
        rated_voltage: 6.0,
        high_voltage: 7.4,
        resistance_high: 3.52,
        torque_constant_high: hs5646wp::TORQUE_CONSTANT_HIGH,
        back_emf_constant_high: 1.072,
        friction_torque_high: hs5646wp::TORQUE_CONSTANT_HIGH * hs5646wp::NO_LOAD_CURRENT,
        command_period: 0.0,
        deadband: 0.0,
    };

    /// The constants in effect at supply `supply` \[V\]: with
    /// `s = clamp((supply - V_rated) / (V_high - V_rated), 0, 1)`, each
    /// constant is `c_rated + s (c_high - c_rated)` (module doc: the data
    /// sheet's two points, linearly interpolated, held outside). A NaN
    /// supply gives NaN constants.
    pub fn constants_at<S: Real>(&self, supply: S) -> MotorConstants<S> {
        let span = self.high_voltage - self.rated_voltage;
        let s = if supply.re().is_nan() {
            lit(f64::NAN)
        } else if span > 0.0 {
            ((supply - lit(self.rated_voltage)) / lit(span)).clamp(S::zero(), lit(1.0))
        } else {
            S::zero()
        };
        let lerp = |a: f64, b: f64| lit::<S>(a) + s * lit(b - a);
        MotorConstants {
            resistance: lerp(self.resistance, self.resistance_high),
            torque_constant: lerp(self.torque_constant, self.torque_constant_high),
            back_emf_constant: lerp(self.back_emf_constant, self.back_emf_constant_high),
            friction_torque: lerp(self.friction_torque, self.friction_torque_high),
        }
    }
}

impl Default for ServoParams {
    /// [`ServoParams::HS_5646WP`].
    fn default() -> Self {
        Self::HS_5646WP
    }
}

/// The servo's electrical and mechanical operating point at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoState<S = f64> {
    /// Armature voltage V_a \[V\].
    pub voltage: S,
    /// Motor current i \[A\].
    pub current: S,
    /// Output torque on the joint, K_t i - friction \[N m\].
    pub torque: S,
    /// Electrical power V_a i \[W\].
    pub electrical_power: S,
    /// Copper loss i^2 R \[W\].
    pub copper_loss: S,
    /// Gear loss (K_e - K_t) i dtheta \[W\].
    pub gear_loss: S,
    /// Friction loss friction * dtheta \[W\].
    pub friction_loss: S,
    /// Shaft power torque * dtheta \[W\].
    pub shaft_power: S,
}

impl<S: Real> Default for ServoState<S> {
    /// At rest: every quantity zero.
    fn default() -> Self {
        let zero = S::zero();
        ServoState {
            voltage: zero,
            current: zero,
            torque: zero,
            electrical_power: zero,
            copper_loss: zero,
            gear_loss: zero,
            friction_loss: zero,
            shaft_power: zero,
        }
    }
}

impl<S: Real> ServoState<S> {
    /// Every field mapped by `f` (a dual number's value or derivative part).
    pub fn map(&self, f: impl Fn(S) -> f64) -> ServoState {
        ServoState {
            voltage: f(self.voltage),
            current: f(self.current),
            torque: f(self.torque),
            electrical_power: f(self.electrical_power),
            copper_loss: f(self.copper_loss),
            gear_loss: f(self.gear_loss),
            friction_loss: f(self.friction_loss),
            shaft_power: f(self.shaft_power),
        }
    }
}

/// Saturation sat(u, +-limit) for limit > 0 that propagates NaN (never
/// panics, unlike `f64::clamp` with NaN bounds).
fn saturate<S: Real>(u: S, limit: S) -> S {
    if u.re().is_nan() || limit.re().is_nan() {
        lit(f64::NAN)
    } else {
        u.min(limit).max(-limit)
    }
}

/// Smoothed sign: tanh(x / scale) for scale > 0, sign(x) (0 at 0) otherwise.
fn smooth_sign<S: Real>(x: S, scale: f64) -> S {
    if scale > 0.0 {
        (x / lit(scale)).tanh()
    } else if x.re() > 0.0 {
        lit(1.0)
    } else if x.re() < 0.0 {
        lit(-1.0)
    } else {
        // 0 at rest, NaN stays NaN.
        x
    }
}

/// Coulomb friction torque tau_f = tau_c tanh(dtheta / omega_s) \[N m\]
/// opposing the joint rate `dtheta` \[rad/s\], with the rated tau_c
/// (`friction_torque`; [`servo`] uses the one at its supply).
pub fn friction<S: Real>(p: &ServoParams, dtheta: S) -> S {
    coulomb(lit(p.friction_torque), p.friction_smoothing_rate, dtheta)
}

/// tau_c tanh(dtheta / omega_s) (sign function for omega_s <= 0).
fn coulomb<S: Real>(tau_c: S, omega_s: f64, dtheta: S) -> S {
    tau_c * smooth_sign(dtheta, omega_s)
}

/// Dead zone of width `e_d` on the position error `e` \[rad\]:
/// `e_eff = sign(e) max(|e| - e_d, 0)` (the continuous dead-zone
/// nonlinearity, e.g. Slotine and Li, *Applied Nonlinear Control*, 1991,
/// sec. 5.1, Fig. 5.4; Tao and Kokotovic, *Adaptive Control of Systems with
/// Actuator and Sensor Nonlinearities*, 1996). It is continuous in `e`, so
/// the right-hand side keeps no jump at the band's edges (a jump would cost
/// the adaptive integrator rejected steps and RK4 its order), and outside
/// the band the loop drives with the error beyond the band. `e_d <= 0`
/// returns `e` itself (bit for bit); NaN propagates.
pub fn dead_zone<S: Real>(e: S, e_d: f64) -> S {
    if e_d > 0.0 {
        if e.re() > e_d {
            e - lit(e_d)
        } else if e.re() < -e_d {
            e + lit(e_d)
        } else if e.re().is_nan() {
            e
        } else {
            S::zero()
        }
    } else {
        e
    }
}

/// Servo operating point for supply voltage `supply` \[V\], reference
/// `theta_ref` \[rad\], joint angle `theta` \[rad\] and rate `dtheta` \[rad/s\].
///
/// Powered (`supply > 0`), with R, K_t, K_e and tau_c those at `supply`
/// ([`ServoParams::constants_at`]):
/// `V_a = sat(Kp dz(theta_ref - theta, e_d) - Kd dtheta, +-supply)` with
/// the deadband e_d ([`dead_zone`]; `dz(e, 0) = e`),
/// `i = (V_a - K_e dtheta) / R`, `tau = K_t i - tau_f(dtheta)`, and the
/// power terms of [`ServoState`] (see the module doc for the balance).
///
/// Unpowered (`supply <= 0`): the windings are open, so `V_a = 0`, `i = 0`
/// and the only torque is friction (the rated tau_c),
/// `tau = -tau_f(dtheta)`; all electrical terms are zero and
/// `shaft_power = -friction_loss`.
///
/// Never panics; a NaN input gives NaN outputs (the model checks them).
pub fn servo<S: Real>(
    p: &ServoParams,
    supply: S,
    theta_ref: S,
    theta: S,
    dtheta: S,
) -> ServoState<S> {
    servo_at(p, &p.constants_at(supply), supply, theta_ref, theta, dtheta)
}

/// The position loop's voltage before the supply saturates it,
/// `Kp dz(theta_cmd - theta, e_d) - Kd dtheta` \[V\] (module doc): where it
/// crosses +-V_supply, and where the error crosses +-e_d, the servo's
/// torque has a kink.
pub fn loop_voltage<S: Real>(p: &ServoParams, theta_cmd: S, theta: S, dtheta: S) -> S {
    let error = dead_zone(theta_cmd - theta, p.deadband);
    lit::<S>(p.kp) * error - lit::<S>(p.kd) * dtheta
}

/// [`servo`] with the motor constants `k` at `supply` given
/// (`p.constants_at(supply)`): the servos of one evaluation share the
/// supply, so their constants are computed once for all joints.
pub fn servo_at<S: Real>(
    p: &ServoParams,
    k: &MotorConstants<S>,
    supply: S,
    theta_ref: S,
    theta: S,
    dtheta: S,
) -> ServoState<S> {
    if supply.re() <= 0.0 {
        let tau_f = friction(p, dtheta);
        return ServoState {
            voltage: S::zero(),
            current: S::zero(),
            torque: -tau_f,
            electrical_power: S::zero(),
            copper_loss: S::zero(),
            gear_loss: S::zero(),
            friction_loss: tau_f * dtheta,
            shaft_power: -tau_f * dtheta,
        };
    }
    let tau_f = coulomb(k.friction_torque, p.friction_smoothing_rate, dtheta);
    let voltage = saturate(loop_voltage(p, theta_ref, theta, dtheta), supply);
    let current = (voltage - k.back_emf_constant * dtheta) / k.resistance;
    let torque = k.torque_constant * current - tau_f;
    ServoState {
        voltage,
        current,
        torque,
        electrical_power: voltage * current,
        copper_loss: current * current * k.resistance,
        gear_loss: (k.back_emf_constant - k.torque_constant) * current * dtheta,
        friction_loss: tau_f * dtheta,
        shaft_power: torque * dtheta,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The speed \[rad/s\] at which the servo, fully commanded (error
    /// 10 rad) at `voltage`, delivers no torque: bisection on [0, 20] rad/s,
    /// where the torque changes sign.
    fn no_load_speed(p: &ServoParams, voltage: f64) -> f64 {
        let torque = |w: f64| servo(p, voltage, 10.0, 0.0, w).torque;
        let (mut lo, mut hi) = (0.0, 20.0);
        assert!(torque(lo) > 0.0 && torque(hi) < 0.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if torque(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }
    use crate::model::test_support::Rng;

    /// Data sheet rated supply voltage \[V\].
    const VOLTAGE: f64 = 6.0;
    /// Data sheet, 6.0 V: 0.20 s per 60 degrees -> (pi/3)/0.20 rad/s.
    const NO_LOAD_SPEED: f64 = std::f64::consts::FRAC_PI_3 / 0.20;
    /// Data sheet, 6.0 V: 11.3 kg cm -> 11.3 * 9.80665 / 100 N m.
    const STALL_TORQUE: f64 = 11.3 * 9.806_65 / 100.0;

    /// Data sheet, 7.4 V: 0.18 s per 60 degrees -> (pi/3)/0.18 rad/s.
    const NO_LOAD_SPEED_HIGH: f64 = std::f64::consts::FRAC_PI_3 / 0.18;
    /// Data sheet, 7.4 V: 12.9 kg cm -> 12.9 * 9.80665 / 100 N m.
    const STALL_TORQUE_HIGH: f64 = 12.9 * 9.806_65 / 100.0;

    #[test]
    fn default_constants_follow_from_the_data_sheet() {
        let p = ServoParams::default();
        // R = V / I_stall, K_t = tau_stall / I_stall, K_e = (V - R I_nl) / w_nl
        // at each data-sheet voltage: the rounded defaults agree with the
        // derivation to their printed 3 significant figures (0.5 % covers
        // the rounding).
        for (v, tau, w, r0, kt0, ke0, tc0) in [
            (
                VOLTAGE,
                STALL_TORQUE,
                NO_LOAD_SPEED,
                p.resistance,
                p.torque_constant,
                p.back_emf_constant,
                p.friction_torque,
            ),
            (
                7.4,
                STALL_TORQUE_HIGH,
                NO_LOAD_SPEED_HIGH,
                p.resistance_high,
                p.torque_constant_high,
                p.back_emf_constant_high,
                p.friction_torque_high,
            ),
        ] {
            let r = v / 2.1;
            let kt = tau / 2.1;
            let ke = (v - r * hs5646wp::NO_LOAD_CURRENT) / w;
            let tc = kt * hs5646wp::NO_LOAD_CURRENT;
            for (name, got, want) in [
                ("R", r0, r),
                ("K_t", kt0, kt),
                ("K_e", ke0, ke),
                ("tau_c", tc0, tc),
            ] {
                assert!(
                    (got - want).abs() / want < 5e-3,
                    "{name} at {v} V: {got} vs {want}"
                );
            }
            // Gear efficiency K_t / K_e must be below 1 (a gearbox loses power).
            assert!(kt0 < ke0);
        }
        assert_eq!((p.rated_voltage, p.high_voltage), (6.0, 7.4));
        // Saturation angle 6 V / Kp: 1.72 deg at Kp = 200 V/rad.
        let sat_deg = (VOLTAGE / p.kp).to_degrees();
        assert!(
            (sat_deg - 1.7189).abs() < 1e-3,
            "saturation at {sat_deg} deg"
        );
    }

    #[test]
    fn constants_interpolate_between_the_data_sheet_points() {
        let p = ServoParams::default();
        let rated = p.constants_at(6.0);
        let high = p.constants_at(7.4);
        assert_eq!(rated.resistance, p.resistance);
        assert_eq!(rated.back_emf_constant, p.back_emf_constant);
        assert_eq!(high.torque_constant, p.torque_constant_high);
        assert_eq!(high.friction_torque, p.friction_torque_high);
        // Held outside the two points (no data there).
        assert_eq!(p.constants_at(4.8), rated);
        assert_eq!(p.constants_at(8.4), high);
        // Linear in between: halfway at 6.7 V.
        let mid = p.constants_at(6.7);
        let half = 0.5 * (p.resistance + p.resistance_high);
        assert!((mid.resistance - half).abs() < 1e-12);
        // A degenerate span uses the rated constants everywhere.
        let flat = ServoParams {
            high_voltage: 6.0,
            ..p
        };
        assert_eq!(flat.constants_at(7.4), rated);
        assert!(p.constants_at(f64::NAN).resistance.is_nan());
    }

    /// Time for a no-load 60 deg move from rest \[s\]: the output shaft
    /// carries only the reflected rotor inertia, J_r dw/dt = tau(V, 60 deg,
    /// theta, w) (the joint's equation of motion of the model with no link
    /// and no water), integrated by RK4 at 10 us; the move ends when the
    /// shaft is within 1 deg of the target (1.7 % of the move).
    fn no_load_transit(p: &ServoParams, supply: f64) -> f64 {
        let target = std::f64::consts::FRAC_PI_3;
        let h = 1e-5;
        let (mut th, mut w, mut t) = (0.0_f64, 0.0_f64, 0.0_f64);
        while target - th > 1.0_f64.to_radians() {
            assert!(t < 5.0, "no transit within 5 s");
            (th, w) = rotor_step(p, supply, target, (th, w), h);
            t += h;
        }
        t
    }

    /// One RK4 step of `h` of the servo's shaft carrying only the reflected
    /// rotor inertia, J_r dw/dt = tau(V, target, theta, w), from (theta, w).
    fn rotor_step(
        p: &ServoParams,
        supply: f64,
        target: f64,
        (th, w): (f64, f64),
        h: f64,
    ) -> (f64, f64) {
        let f = |th: f64, w: f64| (w, servo(p, supply, target, th, w).torque / p.rotor_inertia);
        let (a1, b1) = f(th, w);
        let (a2, b2) = f(th + 0.5 * h * a1, w + 0.5 * h * b1);
        let (a3, b3) = f(th + 0.5 * h * a2, w + 0.5 * h * b2);
        let (a4, b4) = f(th + h * a3, w + h * b3);
        (
            th + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4),
            w + h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4),
        )
    }

    #[test]
    fn the_dead_zone_is_continuous_and_zero_width_is_the_identity() {
        let e_d = 0.01;
        assert_eq!(dead_zone(0.005, e_d), 0.0);
        assert_eq!(dead_zone(-0.01, e_d), 0.0);
        assert!((dead_zone(0.03, e_d) - 0.02).abs() < 1e-15);
        assert!((dead_zone(-0.03, e_d) + 0.02).abs() < 1e-15);
        // Continuous at the band's edges.
        for edge in [e_d, -e_d] {
            assert!(dead_zone(edge * (1.0 + 1e-12), e_d).abs() < 1e-13);
        }
        assert!(dead_zone(f64::NAN, e_d).is_nan());
        // e_d = 0: the error itself, bit for bit (the defaults unchanged).
        let mut rng = Rng(14);
        for _ in 0..1000 {
            let e = rng.range(-3.0, 3.0);
            assert_eq!(dead_zone(e, 0.0).to_bits(), e.to_bits());
        }
    }

    /// Settles a frictionless servo (ideal load: the rotor alone) on the
    /// command `target` from rest at 0 with RK4 at 10 us for `duration`;
    /// returns the final error and rate.
    fn settle(p: &ServoParams, target: f64, duration: f64) -> (f64, f64) {
        let h = 1e-5;
        let (mut th, mut w) = (0.0_f64, 0.0_f64);
        for _ in 0..(duration / h).round() as usize {
            (th, w) = rotor_step(p, 6.0, target, (th, w), h);
        }
        (target - th, w)
    }

    #[test]
    fn a_deadband_leaves_a_steady_error_within_it() {
        // Without friction (an ideal load), the loop drives until the error
        // is inside the band; there only the back-EMF and the derivative
        // term brake, so every rest point inside the band is an equilibrium
        // and the servo stops with |e| <= e_d. Without the band it settles
        // on the command.
        let ideal = ServoParams {
            friction_torque: 0.0,
            friction_torque_high: 0.0,
            ..ServoParams::default()
        };
        let (e0, w0) = settle(&ideal, 0.5, 1.0);
        assert!(
            e0.abs() < 1e-6 && w0.abs() < 1e-6,
            "no band: {e0} rad, {w0} rad/s"
        );
        for e_d in [
            0.1_f64.to_radians(),
            0.5_f64.to_radians(),
            1.0_f64.to_radians(),
        ] {
            let p = ServoParams {
                deadband: e_d,
                ..ideal
            };
            let (e, w) = settle(&p, 0.5, 1.0);
            assert!(w.abs() < 1e-6, "still moving at {w} rad/s");
            assert!(
                e.abs() <= e_d * (1.0 + 1e-9),
                "steady error {e} rad against the band {e_d} rad"
            );
            // It stops off the command: inside the band the torque
            // -K_t (Kd + K_e) w / R only brakes, and the servo comes to rest
            // wherever the rate it entered with is spent (short of the
            // command, or past it after an overshoot).
            assert!(e.abs() > 1e-6, "{e} rad, band {e_d} rad");
            eprintln!("deadband {e_d:.5} rad: steady error {e:.5} rad");
        }
    }

    #[test]
    fn no_load_transit_matches_the_data_sheet() {
        // The data sheet's 0.20 s (6.0 V) and 0.18 s (7.4 V) per
        // 60 deg at no load, within 10 %. The move cannot be faster than
        // 60 deg at the no-load speed (0.20 / 0.18 s exactly, the figures
        // K_e is derived from): acceleration through J_r and the approach in
        // the proportional band only add to it.
        let p = ServoParams::default();
        for (v, sheet) in [(6.0, 0.20), (7.4, 0.18)] {
            let t = no_load_transit(&p, v);
            eprintln!("no-load 60 deg transit at {v} V: {t:.4} s (data sheet {sheet} s)");
            assert!(t > sheet && t < 1.10 * sheet, "{t} s at {v} V");
        }
        // The bound on J_r: 0.004 kg m2 already misses 10 % at 7.4 V.
        let heavy = ServoParams {
            rotor_inertia: 0.004,
            ..p
        };
        assert!(no_load_transit(&heavy, 7.4) > 0.198);
        // The former defaults (Kp = 40 V/rad, J_r = 0.02 kg m2) contradict the
        // data sheet: J_r alone adds tau_m = J R / (K_t K_e) = 112 ms.
        let old = ServoParams {
            kp: 40.0,
            rotor_inertia: 0.02,
            ..p
        };
        assert!(no_load_transit(&old, 6.0) > 0.30);
    }

    #[test]
    fn seven_volt_four_meets_the_data_sheet() {
        // Stall at 7.4 V: tau = K_t(7.4) 7.4 / R(7.4) = 1.265 N m (12.9 kg cm),
        // within 1 %; no-load speed (bisection on tau = 0 with V_a pinned)
        // 5.818 rad/s (0.18 s / 60 deg) within 1 %, at the no-load current.
        let p = ServoParams {
            kd: 0.0,
            ..ServoParams::default()
        };
        let s = servo(&p, 7.4, 1.0, 0.0, 0.0);
        assert!(
            (s.torque - STALL_TORQUE_HIGH).abs() / STALL_TORQUE_HIGH < 0.01,
            "{}",
            s.torque
        );
        let w = no_load_speed(&p, 7.4);
        assert!(
            (w - NO_LOAD_SPEED_HIGH).abs() / NO_LOAD_SPEED_HIGH < 0.01,
            "{w} rad/s"
        );
        let i = servo(&p, 7.4, 10.0, 0.0, w).current;
        assert!((i - 0.33).abs() / 0.33 < 0.01, "no-load current {i} A");
    }

    #[test]
    fn power_balance_is_an_identity() {
        // electrical = copper + gear + friction + shaft holds algebraically
        // (module doc); only rounding separates the two sides.
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let base = ServoParams::default();
        for _ in 0..10_000 {
            let p = ServoParams {
                kp: rng.range(1.0, 100.0),
                kd: rng.range(0.0, 2.0),
                friction_smoothing_rate: rng.range(0.0, 0.2),
                ..base
            };
            let supply = rng.range(-1.0, 8.0);
            let theta_ref = rng.range(-1.5, 1.5);
            let theta = rng.range(-1.5, 1.5);
            let dtheta = rng.range(-10.0, 10.0);
            let s = servo(&p, supply, theta_ref, theta, dtheta);
            let sum = s.copper_loss + s.gear_loss + s.friction_loss + s.shaft_power;
            let scale = s.electrical_power.abs()
                + s.copper_loss.abs()
                + s.gear_loss.abs()
                + s.friction_loss.abs()
                + s.shaft_power.abs();
            assert!(
                (s.electrical_power - sum).abs() <= 1e-12 * scale.max(1.0),
                "balance broken at supply {supply}, e {}, dtheta {dtheta}: {s:?}",
                theta_ref - theta
            );
            // The terms are the textbook ones, not just balancing numbers.
            assert_eq!(s.electrical_power, s.voltage * s.current);
            assert_eq!(s.shaft_power, s.torque * dtheta);
            // Copper and friction losses are dissipative.
            assert!(s.copper_loss >= 0.0 && s.friction_loss >= 0.0);
        }
    }

    #[test]
    fn stall_torque_matches_the_data_sheet() {
        // At stall (dtheta = 0) with a large error, V_a = 6 V, no back-EMF and
        // no friction (tanh(0) = 0): tau = K_t 6 / R = 1.108 N m; data sheet
        // 11.3 kg cm = 1.108 N m, within 1 %.
        let p = ServoParams::default();
        let s = servo(&p, 6.0, 1.0, 0.0, 0.0);
        assert_eq!(s.voltage, 6.0);
        assert!(
            (s.torque - STALL_TORQUE).abs() / STALL_TORQUE < 0.01,
            "stall torque {} N m",
            s.torque
        );
        // Stall current = supply / R = 2.1 A (data sheet), within 1 %.
        assert!(
            (s.current - 2.1).abs() / 2.1 < 0.01,
            "stall current {}",
            s.current
        );
    }

    #[test]
    fn no_load_speed_matches_the_data_sheet() {
        // With V_a pinned at 6 V (large error, Kd = 0 so the rate does not
        // reduce the command), find the rate where torque = 0 by bisection:
        // torque is strictly decreasing in dtheta (-K_t K_e / R - friction').
        let p = ServoParams {
            kd: 0.0,
            ..ServoParams::default()
        };
        let w = no_load_speed(&p, 6.0);
        // Data sheet 0.20 s / 60 deg = 5.236 rad/s, within 5 %.
        assert!(
            (w - NO_LOAD_SPEED).abs() / NO_LOAD_SPEED < 0.05,
            "no-load speed {w} rad/s"
        );
        // And the current there is the data sheet's no-load current 0.33 A
        // (friction = K_t I_nl by construction), within 1 %.
        let i = servo(&p, 6.0, 10.0, 0.0, w).current;
        assert!((i - 0.33).abs() / 0.33 < 0.01, "no-load current {i} A");
    }

    #[test]
    fn position_loop_saturates_at_the_supply() {
        let p = ServoParams::default();
        // Small error, at rest: linear region, V_a = Kp e exactly.
        let e = 0.01;
        let s = servo(&p, 6.0, e, 0.0, 0.0);
        assert_eq!(s.voltage, p.kp * e);
        // Derivative term: V_a = Kp e - Kd dtheta in the linear region.
        let s = servo(&p, 6.0, e, 0.0, 0.2);
        assert!((s.voltage - (p.kp * e - p.kd * 0.2)).abs() < 1e-15);
        // Beyond 6 V / Kp the command is pinned at +-supply.
        for supply in [4.8, 6.0, 7.4] {
            let limit = supply / p.kp;
            assert_eq!(servo(&p, supply, 1.5 * limit, 0.0, 0.0).voltage, supply);
            assert_eq!(servo(&p, supply, -1.5 * limit, 0.0, 0.0).voltage, -supply);
            assert!(servo(&p, supply, 0.9 * limit, 0.0, 0.0).voltage < supply);
        }
        // A lower supply gives proportionally lower stall torque (V / R * K_t).
        let t6 = servo(&p, 6.0, 1.0, 0.0, 0.0).torque;
        let t3 = servo(&p, 3.0, 1.0, 0.0, 0.0).torque;
        assert!((t3 / t6 - 0.5).abs() < 1e-14);
    }

    #[test]
    fn unpowered_servo_only_has_friction() {
        let p = ServoParams::default();
        for supply in [0.0, -1.0] {
            let s = servo(&p, supply, 1.0, 0.0, 2.0);
            assert_eq!(s.voltage, 0.0);
            assert_eq!(s.current, 0.0);
            assert_eq!(s.electrical_power, 0.0);
            assert_eq!(s.copper_loss, 0.0);
            assert_eq!(s.gear_loss, 0.0);
            // tau = -tau_c tanh(2 / 0.05): practically the full Coulomb torque.
            let tau_f = p.friction_torque * (2.0_f64 / 0.05).tanh();
            assert_eq!(s.torque, -tau_f);
            assert_eq!(s.friction_loss, tau_f * 2.0);
            assert_eq!(s.shaft_power, -s.friction_loss);
            // At rest, no torque at all.
            assert_eq!(servo(&p, supply, 1.0, 0.0, 0.0).torque, 0.0);
        }
    }

    #[test]
    fn friction_is_smooth_and_odd() {
        let p = ServoParams::default();
        // Well above omega_s the friction is the Coulomb torque (tanh(20) = 1
        // to 1e-17); at omega_s it is tanh(1) of it.
        assert!((friction(&p, 1.0) - p.friction_torque).abs() < 1e-15);
        let at_scale = friction(&p, p.friction_smoothing_rate);
        assert!((at_scale - p.friction_torque * 1.0_f64.tanh()).abs() < 1e-15);
        assert_eq!(friction(&p, -0.3), -friction(&p, 0.3));
        // omega_s <= 0 selects the sign function.
        let sharp = ServoParams {
            friction_smoothing_rate: 0.0,
            ..p
        };
        assert_eq!(friction(&sharp, 1e-9), p.friction_torque);
        assert_eq!(friction(&sharp, 0.0), 0.0);
    }

    #[test]
    fn nan_propagates_without_panic() {
        let p = ServoParams::default();
        assert!(servo(&p, f64::NAN, 1.0, 0.0, 0.0).torque.is_nan());
        assert!(servo(&p, 6.0, f64::NAN, 0.0, 0.0).torque.is_nan());
        assert!(servo(&p, 6.0, 0.0, 0.0, f64::NAN).torque.is_nan());
    }
}
