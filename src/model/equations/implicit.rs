//! The stiff part of the fish's Jacobian, for the linearly implicit
//! integrator ([`rosenbrock`](crate::model::integration::rosenbrock)).
//!
//! The only stiff mode of the fish is the servos' smoothed Coulomb friction
//! tau_f = tau_c tanh(dtheta / omega_s): inside its band |dtheta| < omega_s
//! its slope tau_c / omega_s (3.5 N m s at the defaults) adds to the joint's
//! damping and makes eigenvalues of about -1070 and -258 1/s, against about
//! 100 1/s for the rest of the spectrum (BENCHMARKS.md, "What limits the step").
//! The friction torque enters the joint rows of M(theta) u_dot = rhs, so
//!
//! ```text
//! A[:, dtheta_j] = - M^-1 e_j (tau_c / omega_s) sech^2(dtheta_j / omega_s)     (speed rows)
//! A[theta_j, dtheta_j] = 1                                                   (theta_j' = dtheta_j)
//! ```
//!
//! (e_j the joint's unit vector among the 6 + n generalized speeds; the
//! column of M^-1 reaches the head's rows too, the recoil) is the part of
//! df/dy that makes the system stiff; tau_c is the one at the supply
//! ([`ServoParams::constants_at`](crate::model::physics::servo::ServoParams::constants_at),
//! the rated one unpowered). A passive joint contributes its damper the
//! same way; a joint with an ideal servo (prescribed) nothing, as its rows
//! do not depend on its state.
//!
//! Everything else in df/dy is left out, on purpose: the W-method keeps its
//! order with any A, but its error constants grow with A. Measured with
//! `max_step` 2 ms and the tolerance loose (every step at 2 ms), the
//! position error after 4 s at the defaults against RK4 at 0.1 ms was
//! 1.7e-6 m with this A, 3.2e-6 m with the whole d tau / d dtheta (adding
//! back-EMF and Kd) and 1.2e-5 m with d tau / d theta as well (the loop's
//! stiffness); 1.1e-8 m with A = 0, where the method is explicit (and
//! unstable in the band at steps beyond about 3 ms). A is thus the least
//! that removes the band's stability limit (BENCHMARKS.md, "Linearly implicit: ROS34PW2").

use super::assembly::assemble;
use super::dynamics::{Dynamics, eliminate_prescribed};
use super::layout::{Layout, NH};
use crate::model::integration::integrator::OdeSystem;
use crate::model::integration::rosenbrock::ColumnJacobian;
use crate::model::io::error::ModelError;
use crate::model::io::inputs::Inputs;
use crate::model::numerics::linalg::{cholesky_in_place, cholesky_solve_in_place};
use crate::model::physics::tail::JointDrive;

use super::body::Body;

/// The slope d tau / d dtheta of joint `j`'s damping torque at the rate
/// `dtheta`, with the sign of a damping (>= 0): the servo's smoothed Coulomb
/// friction (tau_c / omega_s) sech^2(dtheta / omega_s), tau_c at the supply
/// (the rated one unpowered), or a passive joint's damper; `None` for a
/// joint with an ideal servo, whose rows do not depend on its state.
pub(in crate::model) fn damping_slope(
    body: &Body,
    inputs: &Inputs,
    j: usize,
    dtheta: f64,
) -> Option<f64> {
    let p = &body.params;
    match body.tail.links[j].drive {
        JointDrive::Passive { damping, .. } => Some(damping),
        _ if p.ideal_servo => None,
        _ => {
            let supply = inputs.servo_voltage;
            let tau_c = if supply > 0.0 {
                p.servo.constants_at(supply).friction_torque
            } else {
                p.servo.friction_torque
            };
            let w = p.servo.friction_smoothing_rate;
            let th = (dtheta / w).tanh();
            Some(tau_c / w * (1.0 - th * th))
        }
    }
}

/// The Cholesky factor of the mass matrix M at the workspace's evaluation
/// (t, y), in `ws.implicit_factor` (`solve_spd` leaves M itself in
/// `ws.mass` for 7 to 10 generalized speeds; for other sizes M is
/// assembled again at the same (t, y), which leaves the workspace as the
/// evaluation left it). The evaluation at (t, y) must be the workspace's
/// (normally a memo hit).
fn factor_mass(
    dynamics: &mut Dynamics<'_>,
    t: f64,
    y: &[f64],
    f: &[f64],
) -> Result<usize, ModelError> {
    let n = dynamics.body.tail.len();
    let dof = NH + n;
    let inputs = dynamics
        .inputs
        .extrapolate(&dynamics.rates, t - dynamics.t0);
    if !(7..=10).contains(&dof) {
        dynamics.ws.wave_holds = dynamics.wave_holds();
        assemble(dynamics.body, &inputs, dynamics.command, y, dynamics.ws);
        eliminate_prescribed(dynamics.body, dof, dynamics.ws);
        dynamics.ws.memo.set(&inputs, y, f);
    }
    let ws = &mut *dynamics.ws;
    ws.implicit_factor.resize(dof * dof, 0.0);
    ws.implicit_column.resize(dof, 0.0);
    ws.implicit_factor.copy_from_slice(ws.mass.as_slice());
    if !cholesky_in_place(&mut ws.implicit_factor, dof) {
        return Err(ModelError::SingularMassMatrix { time: t });
    }
    Ok(dof)
}

impl Dynamics<'_> {
    /// An upper bound of the stiff modes' |lambda| at (t, y) \[1/s\]
    /// ([`OdeSystem::stiffness`]): the joints' damping slopes through M^-1,
    /// sum_j (c_j + K_t (K_e + K_d) / R) (M^-1)_jj, c_j the friction's or
    /// damper's slope ([`damping_slope`]) and K_t (K_e + K_d) / R the
    /// servo's electrical damping (its back-EMF and the loop's derivative
    /// gain). These are the stiff part of df/dy (the module doc); with one
    /// joint in the friction's band its eigenvalue is -c_j (M^-1)_jj
    /// exactly, with more the sum bounds the largest (the trace of a
    /// positive semidefinite M^-1 D). 0 when no joint is within the band,
    /// where the electrical damping alone (about 70 1/s) limits no step of
    /// 10 ms or less.
    pub(in crate::model) fn stiffness_at(&mut self, t: f64, y: &[f64]) -> Result<f64, ModelError> {
        let mut f = std::mem::take(&mut self.ws.stiffness_rate);
        f.resize(y.len(), 0.0);
        let bound = self.stiffness_with(t, y, &mut f);
        self.ws.stiffness_rate = f;
        bound
    }

    fn stiffness_with(&mut self, t: f64, y: &[f64], f: &mut [f64]) -> Result<f64, ModelError> {
        self.derivative(t, y, f)?;
        let n = self.body.tail.len();
        let p = &self.body.params;
        // Outside 3 omega_s of every band the friction's slope is below 1 %
        // of its peak (sech^2 3 = 0.0099), under the electrical damping: no
        // joint is stiff, and the slopes need not be computed.
        let band = 3.0 * p.servo.friction_smoothing_rate;
        let passive = self.body.tail.links.iter().any(|l| !l.is_servo());
        if !passive && (p.ideal_servo || self.ws.dtheta.iter().all(|w| w.abs() > band)) {
            return Ok(0.0);
        }
        let inputs = self.inputs.extrapolate(&self.rates, t - self.t0);
        let motor = p.servo.constants_at(inputs.servo_voltage.max(0.0));
        let electrical = if inputs.servo_voltage > 0.0 {
            motor.torque_constant * (motor.back_emf_constant + p.servo.kd) / motor.resistance
        } else {
            0.0
        };
        let slope = |d: &Dynamics<'_>, j: usize| damping_slope(d.body, &inputs, j, d.ws.dtheta[j]);
        if (0..n).all(|j| slope(self, j).is_none_or(|c| c <= electrical)) {
            return Ok(0.0);
        }
        let dof = factor_mass(self, t, y, f)?;
        let mut bound = 0.0;
        for j in 0..n {
            let Some(c) = slope(self, j) else { continue };
            let ws = &mut *self.ws;
            let column = &mut ws.implicit_column;
            column.fill(0.0);
            column[NH + j] = 1.0;
            cholesky_solve_in_place(&ws.implicit_factor, dof, column);
            bound += (c + electrical) * column[NH + j];
        }
        Ok(bound)
    }
}

impl ColumnJacobian for Dynamics<'_> {
    /// The joints' rates: n columns.
    fn jacobian_columns(&self) -> usize {
        self.body.tail.len()
    }

    fn approximate_jacobian(
        &mut self,
        t: f64,
        y: &[f64],
        f: &mut [f64],
        cols: &mut [usize],
        a: &mut [f64],
    ) -> Result<(), ModelError> {
        let n = self.body.tail.len();
        let layout = Layout { n };
        let len = y.len();
        let dof = NH + n;
        if cols.len() != n || a.len() != n * len || len != layout.len() {
            return Err(ModelError::InvalidInput(format!(
                "a Jacobian of {} columns of {len} asked, {n} of {} expected",
                cols.len(),
                layout.len()
            )));
        }
        // The workspace is y's evaluation after this (normally a memo hit:
        // the integrator has just evaluated f(t, y)).
        self.derivative(t, y, f)?;
        let inputs = self.inputs.extrapolate(&self.rates, t - self.t0);
        factor_mass(self, t, y, f)?;
        let ws = &mut *self.ws;
        a.fill(0.0);
        for j in 0..n {
            cols[j] = layout.dtheta() + j;
            let Some(slope) = damping_slope(self.body, &inputs, j, ws.dtheta[j]) else {
                continue;
            };
            let d_rate = -slope;
            // theta_j' = dtheta_j.
            a[j * len + Layout::THETA + j] = 1.0;
            if !d_rate.is_finite() {
                return Err(ModelError::NonFinite { time: t });
            }
            let column = &mut ws.implicit_column;
            column.fill(0.0);
            column[NH + j] = 1.0;
            cholesky_solve_in_place(&ws.implicit_factor, dof, column);
            for (k, &m_inv) in column.iter().enumerate() {
                let row = if k < NH {
                    Layout::NU + k
                } else {
                    layout.dtheta() + (k - NH)
                };
                a[j * len + row] = m_inv * d_rate;
            }
        }
        Ok(())
    }
}
