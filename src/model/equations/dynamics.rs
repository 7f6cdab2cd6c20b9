//! The fish's equations of motion as an ODE right-hand side: the assembled
//! M u_dot = rhs with its prescribed coordinates eliminated, its solution
//! and the state derivative (see the model's equations in
//! [`fish`](crate::model::fish)).

use nalgebra::Vector6;

use super::assembly::assemble;
use super::body::Body;
use super::layout::{Layout, NH};
use super::record::record_outputs;
use super::workspace::Workspace;
use crate::model::integration::integrator::OdeSystem;
use crate::model::io::error::ModelError;
use crate::model::io::inputs::Inputs;
use crate::model::io::outputs::Outputs;
use crate::model::numerics::linalg::solve_spd;
use crate::model::numerics::real::Real;
use crate::model::physics::kinematics;
use crate::model::physics::servo;

/// The ODE right-hand side: the fish's dynamics with its inputs over a step.
pub(in crate::model) struct Dynamics<'a> {
    /// The fixed parts of the fish.
    pub(in crate::model) body: &'a Body,
    /// Scratch space, the memo and what the outputs read.
    pub(in crate::model) ws: &'a mut Workspace,
    /// The inputs at `t0` and their rates: `inputs + rates * (t - t0)`.
    pub(in crate::model) inputs: Inputs,
    pub(in crate::model) rates: Inputs,
    pub(in crate::model) t0: f64,
    /// Where to record forces and servo states (output evaluations only).
    pub(in crate::model) record: Option<&'a mut Outputs>,
    /// The held servo command, one reference per joint, when the servos
    /// sample their command ([`command`](crate::model::fish::command)); `None`: the
    /// servos see the continuous references.
    pub(in crate::model) command: Option<&'a [f64]>,
}

impl<'a> Dynamics<'a> {
    /// The dynamics with `inputs` held constant from `t0` (an output
    /// refresh or a look at M), recording the outputs into `record` if given.
    pub(in crate::model) fn held(
        body: &'a Body,
        ws: &'a mut Workspace,
        inputs: &Inputs,
        t0: f64,
        record: Option<&'a mut Outputs>,
        command: Option<&'a [f64]>,
    ) -> Self {
        Dynamics {
            body,
            ws,
            inputs: *inputs,
            rates: Inputs::CONSTANT,
            t0,
            record,
            command,
        }
    }
}

impl Dynamics<'_> {
    /// Whether the wave's amplitude and wavelength hold still over this
    /// dynamics' evaluations (their input rates are zero), so that the
    /// joint references may come from the wave's series
    /// (`references.rs`).
    pub(in crate::model) fn wave_holds(&self) -> bool {
        self.rates.amplitude_scale == 0.0 && self.rates.wavelength == 0.0
    }

    /// Builds M and rhs at (t, y) ([`assemble`]) with the inputs at t.
    /// Returns the inputs used.
    pub(in crate::model) fn assemble(&mut self, t: f64, y: &[f64]) -> Result<Inputs, ModelError> {
        let inputs = self.inputs.extrapolate(&self.rates, t - self.t0);
        self.ws.wave_holds = self.wave_holds();
        assemble(self.body, &inputs, self.command, y, self.ws);
        Ok(inputs)
    }
}

impl OdeSystem for Dynamics<'_> {
    type Error = ModelError;

    fn derivative(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), ModelError> {
        // An evaluation at the arguments of the last one repeats it: dy from
        // the memo, and the outputs from the workspace that evaluation left
        // (the memo is valid only while the workspace is that evaluation's).
        let inputs = self.inputs.extrapolate(&self.rates, t - self.t0);
        if let Some(memo) = self.ws.memo.get(&inputs, y)
            && memo.len() == dy.len()
        {
            dy.copy_from_slice(memo);
            if let Some(rec) = self.record.as_deref_mut() {
                record_outputs(self.body, self.ws, t, y, rec);
            }
            return Ok(());
        }
        self.ws.evaluations += 1;
        self.ws.wave_holds = self.wave_holds();
        let record = self.record.as_deref_mut();
        evaluate(self.body, &inputs, self.command, t, y, dy, self.ws, record)?;
        self.ws.memo.set(&inputs, y, dy);
        Ok(())
    }

    /// Three per servo-driven joint (none with ideal servos): where the
    /// position loop's voltage reaches the supply, `u - V` and `u + V`
    /// ([`servo::loop_voltage`]), and the joint's rate, at the centre of
    /// the friction's band (where tau_c tanh(dtheta / omega_s) turns within
    /// a few milliseconds); with a deadband two more, where the error
    /// reaches its edges, `e - e_d` and `e + e_d`.
    fn switching_count(&self) -> usize {
        let p = &self.body.params;
        if p.ideal_servo {
            return 0;
        }
        servo_switches(&p.servo) * self.body.tail.links.iter().filter(|l| l.is_servo()).count()
    }

    fn stiffness(&mut self, t: f64, y: &[f64]) -> Result<f64, ModelError> {
        self.stiffness_at(t, y)
    }

    fn switching(&self, out: &mut [f64]) {
        let p = &self.body.params.servo;
        let ws = &*self.ws;
        let joints = (0..self.body.tail.len()).filter(|&i| self.body.tail.links[i].is_servo());
        for (g, i) in out.chunks_mut(servo_switches(p)).zip(joints) {
            let u = servo::loop_voltage(p, ws.theta_cmd[i], ws.theta[i], ws.dtheta[i]);
            g[0] = u - ws.supply;
            g[1] = u + ws.supply;
            g[2] = ws.dtheta[i];
            if let [_, _, _, below, above] = g {
                let e = ws.theta_cmd[i] - ws.theta[i];
                *below = e - p.deadband;
                *above = e + p.deadband;
            }
        }
    }
}

/// The switching functions of one servo-driven joint (`Dynamics::switching`).
fn servo_switches(p: &servo::ServoParams) -> usize {
    if p.deadband > 0.0 { 5 } else { 3 }
}

/// The right-hand side dy = f(y, inputs) at time `t` (which only labels
/// the outputs and the errors: the dynamics are autonomous) in any scalar
/// `S`, and the outputs into `record` if given: M and rhs assembled
/// ([`assemble`]), the prescribed coordinates eliminated, M u_dot = rhs
/// solved by Cholesky, the pose rates eta_dot = J(eta) nu and the phase
/// rate 2 pi tbf. Errors: the singular mass matrix, the pitch singularity,
/// a value that is not finite (of the value part, for a dual number).
#[allow(clippy::too_many_arguments)]
pub(in crate::model) fn evaluate<S: Real>(
    body: &Body,
    inputs: &Inputs<S>,
    command: Option<&[f64]>,
    t: f64,
    y: &[S],
    dy: &mut [S],
    ws: &mut Workspace<S>,
    record: Option<&mut Outputs<S>>,
) -> Result<(), ModelError> {
    assemble(body, inputs, command, y, ws);
    let p = &body.params;
    let n = body.tail.len();
    let layout = Layout { n };
    let dof = NH + n;

    eliminate_prescribed(body, dof, ws);

    // Solve M u_dot = rhs by Cholesky (M is symmetric positive definite).
    if !solve_spd(&mut ws.mass, &ws.rhs, &mut ws.udot) {
        return Err(ModelError::SingularMassMatrix { time: t });
    }

    // eta_dot = J(eta) nu (the Euler angles' sines and cosines are those of
    // `assemble`, from the same y).
    if p.clamped {
        dy[0..12].fill(S::zero());
    } else {
        let nu = Vector6::from_column_slice(&y[6..12]);
        let eta_dot = kinematics::eta_dot_of(&ws.euler, &nu)
            .ok_or(ModelError::PitchSingularity { time: t })?;
        dy[0..6].copy_from_slice(eta_dot.as_slice());
        dy[6..12].copy_from_slice(&ws.udot.as_slice()[0..6]);
    }
    for i in 0..n {
        dy[Layout::THETA + i] = ws.dtheta[i];
        dy[layout.dtheta() + i] = ws.udot[NH + i];
    }
    dy[layout.phase()] = inputs.omega();
    if dy.iter().any(|v| !v.re().is_finite()) {
        return Err(ModelError::NonFinite { time: t });
    }

    if let Some(rec) = record {
        record_outputs(body, ws, t, y, rec);
    }
    Ok(())
}

/// Moves the prescribed coordinates (the clamped head, the joints with
/// ideal servos) to the right-hand side: their known accelerations times
/// their columns of M leave rhs, and their rows become `u_dot_c = a_c`.
/// The rows before elimination are kept in `ws.prescribed_mass` and
/// `ws.prescribed_rhs`, from which the constraint forces are recorded.
pub(in crate::model) fn eliminate_prescribed<S: Real>(
    body: &Body,
    dof: usize,
    ws: &mut Workspace<S>,
) {
    // Prescribed accelerations: the clamped head, the ideal joints (the
    // servo-driven ones: a passive joint moves freely).
    let p = &body.params;
    let head_prescribed = p.clamped;
    let joints_prescribed = p.ideal_servo;
    let is_prescribed = |c: usize| {
        if c < NH {
            head_prescribed
        } else {
            joints_prescribed && body.tail.links[c - NH].is_servo()
        }
    };
    let prescribed_acc = |c: usize, ws: &Workspace<S>| {
        if c < NH {
            S::zero()
        } else {
            ws.ddtheta_ref[c - NH]
        }
    };
    if head_prescribed || joints_prescribed {
        ws.prescribed_mass.copy_from(&ws.mass);
        ws.prescribed_rhs.copy_from(&ws.rhs);
        for c in 0..dof {
            if !is_prescribed(c) {
                continue;
            }
            let acc = prescribed_acc(c, ws);
            for r in 0..dof {
                if !is_prescribed(r) {
                    let m = ws.mass[(r, c)];
                    ws.rhs[r] -= m * acc;
                }
            }
        }
        for c in 0..dof {
            if !is_prescribed(c) {
                continue;
            }
            for r in 0..dof {
                ws.mass[(r, c)] = S::zero();
                ws.mass[(c, r)] = S::zero();
            }
            ws.mass[(c, c)] = S::one();
            ws.rhs[c] = prescribed_acc(c, ws);
        }
    }
}
