//! What the fish reports at one instant.

use nalgebra::{Vector3, Vector6};

use crate::model::numerics::real::Real;
use crate::model::physics::kinematics;
use crate::model::physics::servo::ServoState;

/// What one joint is doing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointOutput<S = f64> {
    /// Joint angle theta_i \[rad\] (about the head's z axis).
    pub theta: S,
    /// Joint rate \[rad/s\].
    pub dtheta: S,
    /// Reference angle \[rad\].
    pub theta_ref: S,
    /// The servo's operating point (with ideal servos: the torque needed,
    /// and zero electrical quantities).
    pub servo: ServoState<S>,
}

/// Everything the fish reports at one instant, in the evaluation's scalar
/// `S` (`f64`; a dual number carries each output's directional derivative).
#[derive(Debug, Clone, PartialEq)]
pub struct Outputs<S = f64> {
    /// Time \[s\].
    pub time: f64,
    /// Pose eta = \[x y z phi theta psi\] (NED) \[m, rad\].
    pub eta: Vector6<S>,
    /// Body velocities nu = \[u v w p q r\] \[m/s, rad/s\].
    pub nu: Vector6<S>,
    /// Horizontal speed over ground \[m/s\].
    pub speed: S,
    /// Lighthill reactive force and moment on the fish about the head origin,
    /// head frame: \[X Y Z K M N\] \[N, N m\].
    pub reactive: Vector6<S>,
    /// Resistive force along the head's x axis, positive backward \[N\].
    pub drag: S,
    /// Power dissipated by resistive forces (>= 0) \[W\].
    pub drag_power: S,
    /// Power shed into the wake at the trailing edge, -F_TE . v_TE \[W\].
    pub shed_power: S,
    /// Mechanical power of all servo shafts, sum tau_i dtheta_i \[W\].
    pub shaft_power: S,
    /// Electrical power of all servos \[W\].
    pub electrical_power: S,
    /// Trailing-edge position in the head frame \[m\].
    pub tail_tip: Vector3<S>,
    /// Trailing-edge velocity relative to the water, head frame \[m/s\].
    pub tail_tip_velocity: Vector3<S>,
    /// Unit direction of the last link (tailward), head frame.
    pub last_link_direction: Vector3<S>,
    /// The joints, from the head to the TE.
    pub joints: Vec<JointOutput<S>>,
    /// The state vector y at this instant, in the layout of
    /// [`Fish::state`](crate::model::Fish::state): \[eta(6), nu(6), theta(n),
    /// dtheta(n), phase\]. With ideal servos its joint angles and rates are
    /// the integrated ones, which follow the references (`joints`) to the
    /// integrator's accuracy.
    pub state: Vec<S>,
    /// Its time derivative dy/dt at this instant (what a Model Exchange
    /// importer integrates): zero for a clamped head, the reference's rates
    /// and accelerations for the joints with ideal servos, 2 pi tbf for the
    /// phase.
    pub state_rate: Vec<S>,
}

impl<S: Real> Default for JointOutput<S> {
    /// A joint at rest at zero.
    fn default() -> Self {
        JointOutput {
            theta: S::zero(),
            dtheta: S::zero(),
            theta_ref: S::zero(),
            servo: ServoState::default(),
        }
    }
}

impl<S: Real> Default for Outputs<S> {
    /// Zeros at time 0, no joints and no state.
    fn default() -> Self {
        Outputs {
            time: 0.0,
            eta: Vector6::zeros(),
            nu: Vector6::zeros(),
            speed: S::zero(),
            reactive: Vector6::zeros(),
            drag: S::zero(),
            drag_power: S::zero(),
            shed_power: S::zero(),
            shaft_power: S::zero(),
            electrical_power: S::zero(),
            tail_tip: Vector3::zeros(),
            tail_tip_velocity: Vector3::zeros(),
            last_link_direction: Vector3::zeros(),
            joints: Vec::new(),
            state: Vec::new(),
            state_rate: Vec::new(),
        }
    }
}

impl<S: Real> Outputs<S> {
    /// Every value mapped by `f` (a dual number's value or derivative
    /// part), the time kept.
    pub fn map(&self, f: impl Fn(S) -> f64 + Copy) -> Outputs {
        Outputs {
            time: self.time,
            eta: self.eta.map(f),
            nu: self.nu.map(f),
            speed: f(self.speed),
            reactive: self.reactive.map(f),
            drag: f(self.drag),
            drag_power: f(self.drag_power),
            shed_power: f(self.shed_power),
            shaft_power: f(self.shaft_power),
            electrical_power: f(self.electrical_power),
            tail_tip: self.tail_tip.map(f),
            tail_tip_velocity: self.tail_tip_velocity.map(f),
            last_link_direction: self.last_link_direction.map(f),
            joints: self
                .joints
                .iter()
                .map(|j| JointOutput {
                    theta: f(j.theta),
                    dtheta: f(j.dtheta),
                    theta_ref: f(j.theta_ref),
                    servo: j.servo.map(f),
                })
                .collect(),
            state: self.state.iter().map(|&v| f(v)).collect(),
            state_rate: self.state_rate.iter().map(|&v| f(v)).collect(),
        }
    }
}

impl<S: Real> Outputs<S> {
    /// Thrust: reactive force along the head's x axis, forward positive \[N\].
    pub fn thrust(&self) -> S {
        self.reactive[0]
    }

    /// Side force: reactive force along the head's y axis \[N\].
    pub fn side_force(&self) -> S {
        self.reactive[1]
    }

    /// Yaw moment of the reactive forces about the head's z axis \[N m\].
    pub fn yaw_moment(&self) -> S {
        self.reactive[5]
    }

    /// Trailing-edge position in the earth frame (NED) \[m\]:
    /// `p_TE = p_head + J1(phi, theta, psi) r_TE`, with `r_TE` the tail tip
    /// in the head frame (Fossen 2021, eq. 2.18) and `p_head`, the angles
    /// from `eta`.
    pub fn tail_tip_earth(&self) -> Vector3<S> {
        let e = &self.eta;
        Vector3::new(e[0], e[1], e[2]) + kinematics::rzyx(e[3], e[4], e[5]) * self.tail_tip
    }

    /// Component `k` of the state vector y ([`Outputs::state`]; 0 past its end).
    pub fn state_at(&self, k: usize) -> S {
        self.state.get(k).copied().unwrap_or(S::zero())
    }

    /// Component `k` of dy/dt ([`Outputs::state_rate`]; 0 past its end).
    pub fn rate_at(&self, k: usize) -> S {
        self.state_rate.get(k).copied().unwrap_or(S::zero())
    }

    /// Index in y of joint `i`'s angle (0 at the head).
    pub fn joint_angle_index(&self, i: usize) -> usize {
        12 + i
    }

    /// Index in y of joint `i`'s rate.
    pub fn joint_rate_index(&self, i: usize) -> usize {
        12 + self.joints.len() + i
    }

    /// Index in y of the wave phase (the last component).
    pub fn phase_index(&self) -> usize {
        12 + 2 * self.joints.len()
    }

    /// Joint `i` (0 at the head), or a joint at rest where the tail has
    /// fewer: a table that names more joints than the tail has reads zeros.
    pub fn joint(&self, i: usize) -> JointOutput<S> {
        self.joints.get(i).copied().unwrap_or_default()
    }
}
