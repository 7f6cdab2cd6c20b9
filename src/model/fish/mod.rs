//! The whole fish: the Fossen head as a 6-DOF floating base, the n-link tail
//! by Kane's method, fully coupled, with Lighthill's reactive forces, drag,
//! hydrostatics and the servos; integrated by RK4 on a fixed time grid
//! (`tolerance` = 0) or by an adaptive integrator (Dormand-Prince 5(4), the
//! linearly implicit ROS34PW2 with `implicit_servos`, or Dormand-Prince
//! 8(5,3) with `high_order`), whose step
//! controller's proposal is carried from one advance to the next as part of
//! the fish's state ([`Fish::step_proposal`]).
//!
//! # Equations of motion
//!
//! Generalized speeds u = \[nu; dtheta\] = \[u v w p q r, dtheta_1 .. dtheta_n\]
//! (head body frame, NED). For every link i the spatial velocity of its
//! proximal joint p_i is V_i = \[v_{p_i}; omega_i\] = J_i(theta) u with
//!
//! ```text
//! v_{p_i}  = v0 + omega0 x p_i + sum_{j<i} dtheta_j z x (p_i - p_j)
//! omega_i  = omega0 + (sum_{j<=i} dtheta_j) z
//! ```
//!
//! Kane's equations, sum_i J_i^T (F_i - F*_i) = 0 with the generalized
//! inertia forces F*_i of each body, give (Kane and Levinson 1985; the head
//! block in Fossen's form, Fossen 2021 eq. 6.3):
//!
//! ```text
//! M(theta) du/dt = rhs
//! M   = [M_RB + M_A  0; 0  diag(J_r)] + sum_i J_i^T (Lambda_i + Lambda^A_i) J_i
//! rhs = [-C_RB(nu) nu - C_A(nu_r) nu_r + tau_D(nu_r) - g(eta); tau_servo]
//!       + sum_i J_i^T (W_i - B_i)
//! ```
//!
//! where Lambda_i is link i's rigid spatial inertia about p_i, Lambda^A_i its
//! added mass ([`LinkAddedMass`](crate::model::physics::lighthill::LinkAddedMass)), W_i the
//! applied wrench (cross-flow drag, and the Lighthill trailing-edge force on
//! the last link) and B_i the velocity-product (bias) wrench of the rigid
//! link and of the water it carries (Kirchhoff's equations per link, with
//! velocities relative to the water). Nothing is dropped: the head-tail
//! blocks of M give the recoil that the seed paper's block-diagonal model
//! misses (notes, erratum 7), and the tail's added mass is in M, implicit
//! (erratum 8). The pose follows from eta_dot = J(eta) nu (Fossen eq. 2.53).
//!
//! Prescribed coordinates (the head in clamped mode, the joints with ideal
//! servos) have known accelerations; their rows of M u_dot = rhs then give
//! the constraint force or torque needed, which is what is reported.
//!
//! The model is built from small files, each with one job: the inputs
//! (`inputs.rs`), the errors (`error.rs`), the step policy both
//! integrators follow (`step_policy.rs`), the outputs (`outputs.rs`), the
//! fixed body (`body.rs`), the state layout (`layout.rs`), the evaluation
//! workspace and its memo (`workspace.rs`, `memo.rs`), the parameters'
//! validation (`validation.rs`), the assembly of M and rhs in named steps
//! (`assembly.rs`), the dynamics that solve it (`dynamics.rs`,
//! `linalg.rs`) and the recording of the outputs (`record.rs`). This file
//! holds the facade, [`Fish`], and its advance.

pub mod clock;
pub mod command;
pub mod step_policy;
mod validation;

use nalgebra::DMatrix;

use self::clock::Clock;
use self::command::CommandHold;
use self::step_policy::Plan;
use crate::model::equations::body::Body;
use crate::model::equations::dynamics::Dynamics;
use crate::model::equations::jacobian::{self, Tangent};
use crate::model::equations::layout::Layout;
use crate::model::equations::references::joint_references;
use crate::model::equations::workspace::Workspace;
use crate::model::integration::adaptive::{AdaptiveError, Dopri5, StepProposal};
use crate::model::integration::dop853::Dop853;
use crate::model::integration::integrator::{OdeSystem, Rk4, span_on_grid};
use crate::model::integration::rosenbrock::RosenbrockW;
use crate::model::integration::step_control::AdaptiveIntegrator;
use crate::model::physics::params::Params;
use crate::model::physics::tail::Link;

pub use crate::model::io::error::ModelError;
pub use crate::model::io::inputs::Inputs;
pub use crate::model::io::outputs::{JointOutput, Outputs};

/// The robotic fish: parameters, state and the scratch space to advance it.
#[derive(Debug, Clone)]
pub struct Fish {
    body: Body,
    /// The time and the origin of the internal step grid.
    clock: Clock,
    /// State y (see [`Layout`]).
    state: Vec<f64>,
    /// Copy of the state at the start of an advance, to undo a failed one.
    backup: Vec<f64>,
    rk4: Rk4,
    dopri: Dopri5,
    rosenbrock: RosenbrockW,
    dop853: Dop853,
    ws: Workspace,
    outputs: Outputs,
    /// dy/dt of the output refresh, before it is kept in the outputs.
    refresh_dy: Vec<f64>,
    /// The servos' held command (a discrete state, with a command period
    /// T_u > 0 only; see [`command`]); `None` until the first advance
    /// samples it.
    command: Option<CommandHold>,
    /// Copy of `command` at the start of an advance, to undo a failed one.
    command_backup: Option<CommandHold>,
    /// The adaptive integrators' proposed first step of the next advance
    /// (module `step_control`), carried from one advance (and one segment
    /// of a held command) to the next; `None` at the start and with RK4.
    step_proposal: StepProposal,
    /// Copy of `step_proposal` at the start of an advance, to undo a
    /// failed one.
    step_proposal_backup: StepProposal,
}

impl Fish {
    /// The paper's fish (two links from the parameters), at rest at the
    /// origin at time 0 with the default inputs.
    pub fn new(params: Params) -> Result<Fish, ModelError> {
        let links = Link::two_link_tail(&params);
        Fish::with_links(params, &links)
    }

    /// A fish with any tail of n >= 1 links, at rest at time 0.
    pub fn with_links(params: Params, links: &[Link]) -> Result<Fish, ModelError> {
        params.validate()?;
        let body = Body::new(params, links)?;
        let n = links.len();
        let layout = Layout { n };
        let mut fish = Fish {
            body,
            clock: Clock::starting_at(0.0),
            state: vec![0.0; layout.len()],
            backup: vec![0.0; layout.len()],
            rk4: Rk4::new(layout.len()),
            dopri: Dopri5::new(layout.len()),
            rosenbrock: RosenbrockW::new(layout.len(), n),
            dop853: Dop853::new(layout.len()),
            ws: Workspace::new(n),
            outputs: Outputs {
                joints: vec![JointOutput::default(); n],
                state: vec![0.0; layout.len()],
                state_rate: vec![0.0; layout.len()],
                ..Outputs::default()
            },
            refresh_dy: vec![0.0; layout.len()],
            command: None,
            command_backup: None,
            step_proposal: None,
            step_proposal_backup: None,
        };
        fish.refresh_outputs(&Inputs::DEFAULT)?;
        Ok(fish)
    }

    /// Sets the time (and the origin of the internal step grid) and, in
    /// ideal-servo mode, places the joints on their references.
    /// The start time t_0 is also the origin of the servos' command
    /// updates t_k = t_0 + k T_u; the held command is sampled anew at the
    /// next advance, and an adaptive integrator starts afresh at `max_step`
    /// (the step proposal is cleared).
    pub fn set_time(&mut self, t: f64) {
        self.clock = Clock::starting_at(t);
        self.command = None;
        self.step_proposal = None;
    }

    /// Starts the tail on its reference at the current phase (so that an
    /// ideal-servo or a stiff servo run does not begin with a jerk).
    pub fn place_tail_on_reference(&mut self, inputs: &Inputs) -> Result<(), ModelError> {
        let layout = self.layout();
        self.references_now(inputs);
        for i in 0..layout.n {
            self.state[Layout::THETA + i] = self.ws.theta_ref[i];
            self.state[layout.dtheta() + i] = self.ws.dtheta[i];
        }
        self.command = None;
        self.refresh_outputs(inputs)
    }

    /// Origin of the internal step grid \[s\].
    pub fn grid_origin(&self) -> f64 {
        self.clock.grid_origin()
    }

    /// The clock: the time, its carry and the grid origin, to be saved
    /// with an FMU state.
    pub fn clock(&self) -> Clock {
        self.clock
    }

    /// Restores the clock, as saved with an FMU state; the held command and
    /// the step proposal are cleared (restore them with
    /// [`Fish::restore_command`] and [`Fish::restore_step_proposal`]).
    pub fn restore_clock(&mut self, clock: Clock) {
        self.clock = clock;
        self.command = None;
        self.step_proposal = None;
    }

    /// The step \[s\] the adaptive integrator's controller proposed at the
    /// end of the last advance, with which the next one starts (`None`
    /// before the first adaptive advance, after [`Fish::set_time`], and
    /// always with RK4), to be saved with an FMU state: without it a
    /// restored state would start its next advance at `max_step` and not
    /// continue bit for bit.
    pub fn step_proposal(&self) -> Option<f64> {
        self.step_proposal
    }

    /// Restores the step proposal saved by [`Fish::step_proposal`]: a
    /// finite step >= 0 (0 starts at `max_step`, as `None` does), or `None`.
    pub fn restore_step_proposal(&mut self, proposal: Option<f64>) -> Result<(), ModelError> {
        if let Some(h) = proposal
            && !(h.is_finite() && h >= 0.0)
        {
            return Err(ModelError::InvalidInput(format!(
                "a step proposal of {h} s, finite and >= 0 expected"
            )));
        }
        self.step_proposal = proposal;
        Ok(())
    }

    /// The servos' held command (with a command period T_u > 0, after the
    /// first advance), to be saved with an FMU state.
    pub fn command(&self) -> Option<&CommandHold> {
        self.command.as_ref()
    }

    /// Restores the held command saved by [`Fish::command`]: one finite
    /// reference per joint, or `None` (sampled at the next advance).
    pub fn restore_command(&mut self, hold: Option<CommandHold>) -> Result<(), ModelError> {
        if let Some(h) = &hold
            && (h.references.len() != self.links() || h.references.iter().any(|v| !v.is_finite()))
        {
            return Err(ModelError::InvalidInput(format!(
                "a held command of {} references for {} joints, all finite, expected",
                h.references.len(),
                self.links()
            )));
        }
        self.command = hold;
        self.ws.memo.invalidate();
        Ok(())
    }

    /// The command update period T_u in effect \[s\]: the parameter's when
    /// it is > 0 and the servos are real ones (ideal servos follow the
    /// continuous reference), else `None`.
    fn command_period(&self) -> Option<f64> {
        command_period_of(&self.body.params)
    }

    /// The joint references, their rates and accelerations at the state's
    /// phase with `inputs`, into the workspace (which then no longer holds
    /// the last evaluation: its memo is invalidated).
    fn references_now(&mut self, inputs: &Inputs) {
        let phase = self.state[self.layout().phase()];
        self.ws.memo.invalidate();
        // The inputs held, as in an output refresh.
        self.ws.wave_holds = true;
        joint_references(&self.body, inputs, phase, true, &mut self.ws);
    }

    /// Samples the held command at time `t` (the state's phase and the
    /// inputs then) as the one of update instant `index`.
    fn sample_command(&mut self, inputs: &Inputs, index: i64) {
        self.references_now(inputs);
        let references = self.ws.theta_ref.clone();
        self.command = Some(CommandHold { index, references });
    }

    /// Accepted and rejected steps of the adaptive integrators (DOPRI5
    /// and the linearly implicit one, summed) so far (zero with fixed-step
    /// RK4), for studies of their cost.
    pub fn adaptive_steps(&self) -> (u64, u64) {
        let (a, r) = self.dopri.counts();
        let (a_w, r_w) = self.rosenbrock.counts();
        let (a_8, r_8) = self.dop853.counts();
        (a + a_w + a_8, r + r_w + r_8)
    }

    /// Steps DOPRI5 took again to end on a switch of the servos (where
    /// their loop saturates or a joint's rate crosses its friction band's
    /// centre) so far: attempts beyond [`Fish::adaptive_steps`]'s.
    pub fn switch_steps(&self) -> u64 {
        self.dopri.switches()
    }

    /// Derivative evaluations computed so far (those the memo answered do
    /// not count), including the output refreshes.
    pub fn evaluations(&self) -> u64 {
        self.ws.evaluations
    }

    /// Number of tail links n.
    pub fn links(&self) -> usize {
        self.body.tail.len()
    }

    /// Current time \[s\].
    pub fn time(&self) -> f64 {
        self.clock.time()
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.body.params
    }

    /// The state vector y = \[eta(6), nu(6), theta(n), dtheta(n), phase\].
    pub fn state(&self) -> &[f64] {
        &self.state
    }

    /// Replaces the state vector (same length as [`Fish::state`]); the
    /// outputs are refreshed for `inputs`.
    pub fn set_state(&mut self, y: &[f64], inputs: &Inputs) -> Result<(), ModelError> {
        if y.len() != self.state.len() {
            return Err(ModelError::InvalidInput(format!(
                "state of length {} given, {} expected",
                y.len(),
                self.state.len()
            )));
        }
        if y.iter().any(|v| !v.is_finite()) {
            return Err(ModelError::NonFinite {
                time: self.clock.time(),
            });
        }
        let saved = std::mem::replace(&mut self.state, y.to_vec());
        let result = self.refresh_outputs(inputs);
        if result.is_err() {
            self.state = saved;
        }
        result
    }

    /// Replaces the state vector without evaluating it (for an integrator
    /// outside the model, as a Model Exchange importer's): a state the
    /// dynamics cannot use is reported by the next [`Fish::derivative`] or
    /// [`Fish::evaluate`]. The outputs stay those of the last evaluation.
    ///
    /// # Panics
    /// If `y` is not as long as [`Fish::state`].
    pub fn set_state_unchecked(&mut self, y: &[f64]) {
        self.state.copy_from_slice(y);
    }

    /// Runs `f` on the fish at time `t` and puts the clock back exactly as
    /// it was, for an integrator outside the model that owns the time (a
    /// Model Exchange importer's): its derivatives and outputs are queries
    /// that must leave the FMU state, of which the clock is part, as it
    /// was. The dynamics are autonomous (the wave's phase is a state), so
    /// the time only labels the outputs and the messages.
    pub fn at_time<R>(&mut self, t: f64, f: impl FnOnce(&mut Fish) -> R) -> R {
        let clock = self.clock;
        self.clock.set_time(t);
        let result = f(self);
        self.clock = clock;
        result
    }

    /// dy/dt at the current time and state for `inputs` held (the ODE
    /// right-hand side, [`Fish::state`]'s layout), into `dy`, without
    /// recording the outputs. The inputs are validated as in an advance.
    /// Errors as in an advance: a non-finite derivative, the pitch
    /// singularity, a singular mass matrix.
    pub fn derivative(&mut self, inputs: &Inputs, dy: &mut [f64]) -> Result<(), ModelError> {
        inputs.validate()?;
        if dy.len() != self.state.len() {
            return Err(ModelError::InvalidInput(format!(
                "derivative of length {} asked, {} expected",
                dy.len(),
                self.state.len()
            )));
        }
        // Model Exchange has no held command (its importer refuses one in
        // the FMU): the servos follow the continuous reference.
        let mut sys = Dynamics::held(
            &self.body,
            &mut self.ws,
            inputs,
            self.clock.time(),
            None,
            None,
        );
        sys.derivative(self.clock.time(), &self.state, dy)
    }

    /// The outputs (with the state and dy/dt, [`Outputs::state_rate`]) at
    /// the current time and state for `inputs`, validated as in an
    /// advance. After [`Fish::derivative`] at the same state and inputs the
    /// dynamics come from the memo: only the outputs are recorded.
    pub fn evaluate(&mut self, inputs: &Inputs) -> Result<(), ModelError> {
        inputs.validate()?;
        self.refresh_outputs(inputs)
    }

    /// The exact directional derivative of dy/dt and of the outputs at the
    /// current time and state with `inputs` held, along the state direction
    /// `dy` (one value per state) and the input direction `du` (module
    /// [`jacobian`]: forward-mode automatic differentiation of the same
    /// evaluation; the value parts are the `f64` evaluation's). The servos
    /// see the held command if there is one, as the outputs do.
    pub fn directional_derivative(
        &self,
        inputs: &Inputs,
        dy: &[f64],
        du: &Inputs,
    ) -> Result<Tangent, ModelError> {
        let command = held_of(&self.body.params, &self.command);
        jacobian::directional_derivative(
            &self.body,
            command,
            self.clock.time(),
            &self.state,
            inputs,
            dy,
            du,
        )
    }

    /// The outputs at the current time (as of the last advance or refresh).
    pub fn outputs(&self) -> &Outputs {
        &self.outputs
    }

    /// Head semi-axes (a, b) \[m\], derived for neutral buoyancy.
    pub fn head_semi_axes(&self) -> (f64, f64) {
        (self.body.head.a, self.body.head.b)
    }

    /// The mass matrix M(theta) of the current configuration (for tests of
    /// its symmetry and definiteness).
    pub fn mass_matrix(&mut self, inputs: &Inputs) -> Result<DMatrix<f64>, ModelError> {
        let command = held_of(&self.body.params, &self.command);
        let mut sys = Dynamics::held(
            &self.body,
            &mut self.ws,
            inputs,
            self.clock.time(),
            None,
            command,
        );
        sys.assemble(self.clock.time(), &self.state)?;
        Ok(sys.ws.mass.clone())
    }

    fn layout(&self) -> Layout {
        Layout {
            n: self.body.tail.len(),
        }
    }

    /// Advances the fish by `h` seconds with inputs held constant.
    pub fn advance(&mut self, inputs: &Inputs, h: f64) -> Result<(), ModelError> {
        self.advance_interpolated(inputs, &Inputs::CONSTANT, h)
    }

    /// Advances the fish by `h` seconds (any h > 0, landing exactly at t + h)
    /// with inputs `inputs + rates * (t' - t)`: with RK4 (`tolerance` = 0) in
    /// whole internal steps on the grid plus partial steps, with the
    /// adaptive integrator in steps of its own choosing (the first the one
    /// its controller proposed at the end of the last advance,
    /// [`Fish::step_proposal`]), within the budget
    /// of [`adaptive_step_budget`](step_policy::adaptive_step_budget). A
    /// call too long for either ([`step_policy::plan`]) is refused before
    /// any work, as [`ModelError::StepTooLong`]. The step is atomic: on
    /// error, the fish is left exactly as it was (its step proposal too).
    pub fn advance_interpolated(
        &mut self,
        inputs: &Inputs,
        rates: &Inputs,
        h: f64,
    ) -> Result<(), ModelError> {
        if !(h.is_finite() && h >= 0.0) {
            return Err(ModelError::InvalidInput(format!(
                "step size {h} s must be finite and >= 0"
            )));
        }
        // The clock's compensated sum decides where the advance ends; the
        // span differs from h by the rounding the plain sum t + h would
        // have added (module clock), and everything below uses the span.
        let start = self.clock;
        let end = start.after(h);
        let t0 = start.time();
        let span = end.time() - t0;
        let plan = step_policy::plan(&self.body.params, span).map_err(|refused| {
            ModelError::StepTooLong {
                step: h,
                limit: refused.limit,
            }
        })?;
        inputs.validate()?;
        let end_inputs = inputs.extrapolate(rates, span);
        end_inputs.validate()?;
        self.backup.copy_from_slice(&self.state);
        self.command_backup.clone_from(&self.command);
        self.step_proposal_backup = self.step_proposal;
        let result = match self.command_period() {
            None => {
                // An adaptive integrator's span in whole internal steps
                // where the advance starts and ends on their grid, so that
                // it does not depend on how the master rounds its time.
                let span = match plan {
                    Plan::FixedStep { .. } => span,
                    _ => span_on_grid(
                        start.grid_origin(),
                        self.body.params.internal_step,
                        t0,
                        end.time(),
                    ),
                };
                self.integrate(inputs, rates, plan, t0, t0, span)
            }
            Some(period) => self.integrate_held(inputs, rates, plan, period, t0, span),
        };
        let result = result.and_then(|t_end| {
            if self.state.iter().any(|v| !v.is_finite()) {
                return Err(ModelError::NonFinite { time: t_end });
            }
            Ok(t_end)
        });
        if let Err(e) = result {
            self.undo_advance();
            return Err(e);
        }
        self.clock = end;
        if let Err(e) = self.refresh_outputs(&end_inputs) {
            self.undo_advance();
            self.clock = start;
            return Err(e);
        }
        Ok(())
    }

    /// Puts the state, the held command and the step proposal back as they
    /// were at the start of the advance (of which [`Fish::integrate_held`]
    /// may have run several segments).
    fn undo_advance(&mut self) {
        self.state.copy_from_slice(&self.backup);
        self.step_proposal = self.step_proposal_backup;
        if self.command != self.command_backup {
            std::mem::swap(&mut self.command, &mut self.command_backup);
            // The memo may hold an evaluation with the later command.
            self.ws.memo.invalidate();
        }
    }

    /// Integrates from `t` to `t + h` with `plan`, the inputs being
    /// `inputs + rates (t' - t0)`; returns the time reached.
    fn integrate(
        &mut self,
        inputs: &Inputs,
        rates: &Inputs,
        plan: Plan,
        t0: f64,
        t: f64,
        h: f64,
    ) -> Result<f64, ModelError> {
        let command = held_of(&self.body.params, &self.command);
        let mut sys = Dynamics {
            body: &self.body,
            ws: &mut self.ws,
            inputs: *inputs,
            rates: *rates,
            t0,
            record: None,
            command,
        };
        // RK4 runs on the fixed grid of absolute times. The adaptive
        // integrators run in time since the advance's start, t - t0 (with
        // the dynamics' t0 at 0): the dynamics are autonomous (time only
        // labels the inputs' extrapolation and the errors), and a step of
        // milliseconds must not vanish in the rounding of a large absolute
        // time (at 1e15 s the spacing of doubles is 0.125 s).
        let local = t - t0;
        let grid_origin = self.clock.grid_origin();
        let adaptive_error = |e| match e {
            AdaptiveError::System(e) => e,
            AdaptiveError::StepSizeTooSmall { t, h } => {
                ModelError::StepSizeTooSmall { time: t, step: h }
            }
            AdaptiveError::TooManySteps { t, attempts } => {
                ModelError::TooManySteps { time: t, attempts }
            }
        };
        let (state, proposal) = (&mut self.state, &mut self.step_proposal);
        let adaptive = match plan {
            Plan::FixedStep { dt } => {
                return self.rk4.advance(&mut sys, grid_origin, dt, t, state, h);
            }
            Plan::Adaptive(tol) => {
                sys.t0 = 0.0;
                self.dopri
                    .advance_from(&mut sys, &tol, local, state, h, proposal)
            }
            Plan::LinearlyImplicit(tol) => {
                sys.t0 = 0.0;
                self.rosenbrock
                    .advance_from(&mut sys, &tol, local, state, h, proposal)
            }
            Plan::HighOrder(tol) => {
                sys.t0 = 0.0;
                self.dop853
                    .advance_from(&mut sys, &tol, local, state, h, proposal)
            }
        };
        adaptive
            .map(|t_end| t_end + t0)
            .map_err(|e| adaptive_error(e).shifted(t0))
    }

    /// [`Fish::integrate`] over `[t0, t0 + h]` with the servos' command
    /// sampled and held (module [`command`]): in segments that end at each
    /// update instant t_k = t_0 + k T_u (t_0 the grid origin) inside the
    /// call, where the command is sampled anew from the state's phase and
    /// the inputs at t_k, so that no step straddles a jump of the command.
    /// An instant within [`command::tolerance`] of the call's end is taken
    /// at the end. The first advance samples the command at its start time
    /// as that of the last instant at or before it (at t_0 itself, the
    /// usual case, exactly the held value). Returns `t0 + h`.
    fn integrate_held(
        &mut self,
        inputs: &Inputs,
        rates: &Inputs,
        plan: Plan,
        period: f64,
        t0: f64,
        h: f64,
    ) -> Result<f64, ModelError> {
        let origin = self.clock.grid_origin();
        if self.command.is_none() {
            let k = command::last_index(origin, period, t0);
            self.sample_command(inputs, k);
        }
        let t_end = t0 + h;
        let tol = command::tolerance(period, t_end);
        let mut t = t0;
        // Each pass takes one instant or ends the call; at most one pass
        // per period in (t0, t_end], plus the end, plus slack for rounding.
        let passes = (h / period).ceil().min(1e12) as u64 + 3;
        for _ in 0..passes {
            let k = self
                .command
                .as_ref()
                .map_or(0, |c| c.index)
                .saturating_add(1);
            let t_k = command::instant(origin, period, k);
            let (end, takes_instant) = if t_k < t_end - tol {
                (t_k, true)
            } else {
                (t_end, t_k <= t_end + tol)
            };
            if end > t {
                let segment = match plan {
                    Plan::Adaptive(_) | Plan::LinearlyImplicit(_) | Plan::HighOrder(_) => {
                        step_policy::plan(&self.body.params, end - t).map_err(|refused| {
                            ModelError::StepTooLong {
                                step: end - t,
                                limit: refused.limit,
                            }
                        })?
                    }
                    fixed => fixed,
                };
                self.integrate(inputs, rates, segment, t0, t, end - t)?;
            }
            if takes_instant {
                let at = inputs.extrapolate(rates, end - t0);
                self.sample_command(&at, k);
            }
            if end >= t_end {
                return Ok(t_end);
            }
            t = end;
        }
        Err(ModelError::InvalidInput(format!(
            "the command updates from {t0} s by {h} s did not reach the end"
        )))
    }

    /// Recomputes the outputs at the current state for `inputs`.
    pub fn refresh_outputs(&mut self, inputs: &Inputs) -> Result<(), ModelError> {
        // The vectors move from the last outputs to the new ones (no
        // allocation); dy/dt is the refresh's own evaluation, kept only if
        // it succeeds (on error the outputs stay as they were).
        let mut record = Outputs {
            joints: std::mem::take(&mut self.outputs.joints),
            ..Outputs::default()
        };
        let command = held_of(&self.body.params, &self.command);
        let mut sys = Dynamics::held(
            &self.body,
            &mut self.ws,
            inputs,
            self.clock.time(),
            Some(&mut record),
            command,
        );
        self.refresh_dy.resize(self.state.len(), 0.0);
        let result = sys.derivative(self.clock.time(), &self.state, &mut self.refresh_dy);
        match result {
            Ok(()) => {
                record.time = self.clock.time();
                record.state = std::mem::take(&mut self.outputs.state);
                record.state.clone_from(&self.state);
                record.state_rate = std::mem::take(&mut self.outputs.state_rate);
                record.state_rate.clone_from(&self.refresh_dy);
                self.outputs = record;
                Ok(())
            }
            Err(e) => {
                self.outputs.joints = record.joints;
                Err(e)
            }
        }
    }
}

/// T_u \[s\] if it is > 0 and the servos are real ones (ideal servos
/// follow the continuous reference), else `None`.
fn command_period_of(p: &Params) -> Option<f64> {
    (p.servo.command_period > 0.0 && !p.ideal_servo).then_some(p.servo.command_period)
}

/// The held references of `command`, if the command is sampled with `p`.
fn held_of<'a>(p: &Params, command: &'a Option<CommandHold>) -> Option<&'a [f64]> {
    command_period_of(p)?;
    command.as_ref().map(|c| c.references.as_slice())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::fish::step_policy::adaptive_step_budget;

    /// The largest `roll_damping` the model accepts at `internal_step` h,
    /// by bisection on whether `Fish::new` refuses it.
    fn roll_damping_limit(h: f64) -> f64 {
        let accepts = |d: f64| {
            Fish::new(Params {
                roll_damping: d,
                internal_step: h,
                ..Params::RK4_REFERENCE
            })
            .is_ok()
        };
        let (mut lo, mut hi) = (0.0, 1e6);
        assert!(accepts(lo) && !accepts(hi));
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if accepts(mid) { lo = mid } else { hi = mid }
        }
        lo
    }

    /// `duration` seconds of default swimming stay finite, and the roll
    /// below the undamped amplitude bound of the default run (8.1e-3 rad,
    /// tests/physics_rest_symmetry.rs).
    fn assert_rolls_within_the_default_runs_bound(fish: &mut Fish, duration: f64) {
        fish.advance(&Inputs::DEFAULT, duration).expect("stable");
        let roll = fish.state()[3];
        assert!(roll.is_finite() && roll.abs() < 8.1e-3, "{roll}");
    }

    #[test]
    fn damping_beyond_rk4_stability_is_refused_and_below_it_swims() {
        // The bound is 2.785 M_44 / h: halving the step doubles it.
        let limit = roll_damping_limit(1e-3);
        let half = roll_damping_limit(5e-4);
        eprintln!("roll_damping limit: {limit:.4} N m s/rad at 1 ms, {half:.4} at 0.5 ms");
        assert!((half / limit - 2.0).abs() < 1e-9, "{limit} {half}");
        // The default (0.02 N m s/rad) is far inside.
        assert!(limit > 50.0 * Params::DEFAULT.roll_damping, "{limit}");
        // Just inside the bound the explicit step is stable: 2 s of default
        // swimming (which rolls the head at the default CG offset) stay
        // finite and the roll stays below its undamped amplitude bound of
        // the default run (8.1e-3 rad, tests/physics_rest_symmetry.rs).
        let mut fish = Fish::new(Params {
            roll_damping: 0.9 * limit,
            ..Params::RK4_REFERENCE
        })
        .expect("inside the bound");
        assert_rolls_within_the_default_runs_bound(&mut fish, 2.0);
    }

    #[test]
    fn the_adaptive_step_budget_is_in_proportion_to_the_call() {
        // 1 000 plus 1 000 per span of min(max_step, 15 ms).
        assert_eq!(adaptive_step_budget(0.01, 0.015), Some(2000));
        assert_eq!(adaptive_step_budget(1.0, 0.015), Some(1000 + 1000 * 67));
        assert_eq!(adaptive_step_budget(1.0, 1.0), Some(1000 + 1000 * 67));
        assert_eq!(adaptive_step_budget(0.01, 0.001), Some(1000 + 1000 * 10));
        assert_eq!(adaptive_step_budget(149.0, 0.015), Some(1000 + 1000 * 9934));
        assert_eq!(adaptive_step_budget(151.0, 0.015), None);
        assert_eq!(adaptive_step_budget(f64::NAN, 0.015), None);
        assert_eq!(adaptive_step_budget(f64::INFINITY, 0.015), None);
        // A call beyond it is refused before any work: no evaluation, the
        // fish as it was, and the message says what to do.
        let mut fish = Fish::new(Params {
            tolerance: 1e-6,
            ..Params::DEFAULT
        })
        .unwrap();
        let before = fish.state().to_vec();
        let evaluations = fish.evaluations();
        let err = fish.advance(&Inputs::DEFAULT, 1e5).unwrap_err();
        match err {
            ModelError::StepTooLong { step, limit } => {
                assert_eq!(step, 1e5);
                // 9 999 spans of the default max_step (10 ms): 100 s.
                assert!(
                    (limit - 9999.0 * Params::DEFAULT.max_step).abs() < 1e-9,
                    "{limit}"
                );
            }
            ref other => panic!("{other:?}"),
        }
        assert!(err.to_string().contains("split it"), "{err}");
        assert_eq!(fish.evaluations(), evaluations);
        assert_eq!(fish.state(), &before[..]);
        assert_eq!(fish.time(), 0.0);
        // A budget that runs out (the integrator's own test spends one)
        // names the remedies.
        let spent = ModelError::TooManySteps {
            time: 1.5,
            attempts: 2000,
        };
        assert!(spent.to_string().contains("raise the tolerance"), "{spent}");
    }

    #[test]
    fn the_adaptive_integrator_is_not_bound_by_rk4s_damping_limit() {
        // Twice RK4's bound at 1 ms is refused with RK4 and accepted with
        // the adaptive integrator, whose step control keeps the roll decay
        // stable: 1 s of swimming stays finite and the roll inside the
        // default run's amplitude bound (as above).
        let limit = roll_damping_limit(1e-3);
        let stiff = Params {
            roll_damping: 2.0 * limit,
            ..Params::RK4_REFERENCE
        };
        assert!(Fish::new(stiff).is_err());
        let mut fish = Fish::new(Params {
            tolerance: 1e-6,
            ..stiff
        })
        .expect("adaptive accepts it");
        assert_rolls_within_the_default_runs_bound(&mut fish, 1.0);
    }

    /// A fish with DOPRI5 at rtol 1e-5 and `max_step` 10 ms (a setting of
    /// the step study) and the servo command held every 8 ms, after 0.2 s
    /// of 10 ms advances (the next advance runs two segments, 8 and 2 ms).
    fn carrying_fish() -> Fish {
        let mut params = Params {
            tolerance: 1e-5,
            max_step: 0.01,
            ..Params::DEFAULT
        };
        params.servo.command_period = 0.008;
        let mut fish = Fish::new(params).unwrap();
        assert_eq!(fish.step_proposal(), None, "none at the start");
        for _ in 0..20 {
            fish.advance(&Inputs::DEFAULT, 0.01).unwrap();
        }
        fish
    }

    #[test]
    fn the_step_proposal_is_state_undone_with_a_failed_advance() {
        let base = carrying_fish();
        let p = base.step_proposal().expect("carried");
        assert!(p > 0.0 && p <= 0.01, "{p}");
        // The fish with its tail straight and still (amplitude 0, the held
        // command sampled anew: zero), no lateral motion, pitched `offset`
        // short of the singularity (pi/2) and pitching up at 5 rad/s: it
        // stays in its plane of symmetry (roll, yaw and their rates exactly
        // 0), so the pitch passes through pi/2 and DOPRI5 steps over it
        // unless a stage lands within 1e-6 rad of it: then the advance
        // fails. The offset at which the pitch reaches pi/2 at the
        // advance's end is found by bisection: there the last stage of the
        // second of the advance's two segments (a command instant at 8 ms)
        // lands in the singularity, and the advance fails after its first
        // segment carried a new proposal on to the second.
        let still = Inputs {
            amplitude_scale: 0.0,
            ..Inputs::DEFAULT
        };
        let n = base.links();
        let pitched = |offset: f64| {
            let mut fish = base.clone();
            let mut y = fish.state().to_vec();
            for i in [1, 3, 5, 7, 9, 11] {
                y[i] = 0.0;
            }
            y[12..12 + 2 * n].fill(0.0);
            y[4] = std::f64::consts::FRAC_PI_2 - offset;
            y[10] = 5.0;
            fish.restore_command(None).unwrap();
            fish.set_state(&y, &still).unwrap();
            fish
        };
        // 0.02 rad is passed within the 10 ms, 0.1 rad is not.
        let (mut past, mut short) = (0.02, 0.1);
        let mut failed = None;
        for _ in 0..100 {
            let offset = 0.5 * (past + short);
            let mut fish = pitched(offset);
            let (before, steps) = (fish.state().to_vec(), fish.adaptive_steps());
            match fish.advance(&still, 0.01) {
                Ok(()) => {
                    if fish.state()[4] > std::f64::consts::FRAC_PI_2 {
                        past = offset;
                    } else {
                        short = offset;
                    }
                }
                Err(e) => {
                    failed = Some((fish, before, steps, e, offset));
                    break;
                }
            }
        }
        let (fish, before, (accepted, _), err, offset) =
            failed.expect("a stage at the singularity");
        assert!(
            matches!(err, ModelError::PitchSingularity { time } if (time - 0.21).abs() < 1e-12),
            "{err}"
        );
        // At the end of the advance (0.2 s + 10 ms), after steps were
        // accepted in the first segment.
        let accepted_before_failure = fish.adaptive_steps().0 - accepted;
        assert!(accepted_before_failure >= 1, "{accepted_before_failure}");
        // That segment alone, an advance of 8 ms from the same fish, changes
        // the proposal: the failed advance had changed it too.
        let mut first_segment = pitched(offset);
        first_segment.advance(&still, 0.008).unwrap();
        assert_ne!(first_segment.step_proposal(), Some(p));
        assert_eq!(fish.step_proposal().map(f64::to_bits), Some(p.to_bits()));
        assert_eq!(fish.state(), &before[..]);
        assert_eq!(fish.clock(), base.clock());
    }

    #[test]
    fn the_step_proposal_is_cleared_by_a_new_start_and_restored_checked() {
        let mut fish = carrying_fish();
        let p = fish.step_proposal().expect("carried");
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1e-3] {
            let err = fish.restore_step_proposal(Some(bad)).unwrap_err();
            assert!(err.to_string().contains("step proposal"), "{err}");
            assert_eq!(fish.step_proposal(), Some(p), "{bad}: unchanged");
        }
        for good in [None, Some(0.0), Some(2e-3)] {
            fish.restore_step_proposal(good).unwrap();
            assert_eq!(fish.step_proposal(), good);
        }
        fish.restore_clock(fish.clock());
        assert_eq!(fish.step_proposal(), None, "restore_clock clears it");
        fish.advance(&Inputs::DEFAULT, 0.01).unwrap();
        assert!(fish.step_proposal().is_some());
        fish.set_time(0.0);
        assert_eq!(fish.step_proposal(), None, "set_time clears it");
        // Fixed-step RK4 has none.
        let mut rk4 = Fish::new(Params::RK4_REFERENCE).unwrap();
        rk4.advance(&Inputs::DEFAULT, 0.05).unwrap();
        assert_eq!(rk4.step_proposal(), None);
    }

    #[test]
    fn an_output_refresh_from_the_memo_equals_a_full_evaluation() {
        // After an adaptive step the last stage is at the end state, so the
        // output refresh is answered from the memo and the workspace; it
        // must equal a full evaluation bit for bit.
        let inputs = Inputs {
            tbf: 2.0,
            servo_voltage: 7.0,
            ..Inputs::DEFAULT
        };
        let mut fish = Fish::new(Params {
            tolerance: 1e-6,
            ..Params::DEFAULT
        })
        .unwrap();
        let evaluations = fish.evaluations();
        fish.advance(&inputs, 0.73).unwrap();
        let from_memo = fish.outputs().clone();
        // Computed in that advance: the first stage (new inputs, so not from
        // the memo of Fish::new's refresh) and 6 per attempted step (those
        // taken again to end on a switch included); the refresh at its end
        // none.
        let (accepted, rejected) = fish.adaptive_steps();
        let switches = fish.switch_steps();
        assert!(switches > 0, "at 2 Hz and 7 V the servos saturate");
        assert_eq!(
            fish.evaluations() - evaluations,
            1 + 6 * (accepted + rejected + switches)
        );
        // The refresh was a memo hit: a marker planted in the workspace's
        // recorded forces shows up when the memo answers again...
        let mut marked = fish.clone();
        marked.ws.recorded.drag = 12345.0;
        marked.refresh_outputs(&inputs).unwrap();
        assert_eq!(marked.outputs().drag, 12345.0);
        // ...and disappears once the memo is invalidated (mass_matrix
        // assembles, overwriting the workspace), when the refresh runs in
        // full and gives the same outputs bit for bit.
        marked.mass_matrix(&inputs).unwrap();
        marked.refresh_outputs(&inputs).unwrap();
        assert_eq!(*marked.outputs(), from_memo);
        assert!(from_memo.thrust() != 0.0 && from_memo.electrical_power > 0.0);
    }
}
