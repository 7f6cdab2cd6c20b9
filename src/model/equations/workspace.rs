//! Scratch space for one derivative evaluation, allocated once.

use nalgebra::{DMatrix, DVector, Vector3, Vector6};

use super::layout::{Layout, NH};
use super::memo::Memo;
use crate::model::numerics::real::Real;
use crate::model::physics::kinematics;
use crate::model::physics::servo::ServoState;
use crate::model::physics::wave::{JointReference, ReferenceSeries};

/// Per-link kinematic quantities of one evaluation (head frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(in crate::model) struct LinkKinematics<S = f64> {
    /// Joint position p_i \[m\].
    pub(in crate::model) p: Vector3<S>,
    /// Joint velocity relative to the head frame \[m/s\].
    pub(in crate::model) p_dot: Vector3<S>,
    /// Bias (velocity-product) acceleration of p_i relative to the head frame.
    pub(in crate::model) p_ddot_bias: Vector3<S>,
    /// Link direction e_i and normal n_i.
    pub(in crate::model) e: Vector3<S>,
    pub(in crate::model) n: Vector3<S>,
    /// Sum of joint rates up to and including this link \[rad/s\].
    pub(in crate::model) omega_rel: S,
}

/// Scratch space for one derivative evaluation, allocated once, in the
/// evaluation's scalar `S` (`f64`, or a dual number for derivatives).
#[derive(Debug, Clone, PartialEq)]
pub(in crate::model) struct Workspace<S = f64> {
    pub(in crate::model) mass: DMatrix<S>,
    pub(in crate::model) rhs: DVector<S>,
    /// Rows of M and rhs of the prescribed coordinates, before elimination.
    pub(in crate::model) prescribed_mass: DMatrix<S>,
    pub(in crate::model) prescribed_rhs: DVector<S>,
    /// Sines and cosines of the head's Euler angles at this evaluation.
    pub(in crate::model) euler: kinematics::EulerTrig<S>,
    /// Column i of the head rows of M, Lambda^c_i s_i (see `assemble`).
    pub(in crate::model) joint_force: Vec<Vector6<S>>,
    pub(in crate::model) udot: DVector<S>,
    pub(in crate::model) links: Vec<LinkKinematics<S>>,
    pub(in crate::model) wave_refs: Vec<JointReference<S>>,
    pub(in crate::model) theta: Vec<S>,
    pub(in crate::model) dtheta: Vec<S>,
    pub(in crate::model) ddtheta_ref: Vec<S>,
    pub(in crate::model) theta_ref: Vec<S>,
    pub(in crate::model) servo: Vec<ServoState<S>>,
    /// What the servos were commanded and supplied at this evaluation: the
    /// command of each joint (the held one, or the reference) and the
    /// supply voltage, which the switching functions read
    /// (`Dynamics::switching`).
    pub(in crate::model) theta_cmd: Vec<S>,
    pub(in crate::model) supply: S,
    /// The last successful evaluation, as a pure function of its arguments
    /// (see [`Memo`]).
    pub(in crate::model) memo: Memo,
    /// The outputs `assemble` computed on the way (read by output
    /// evaluations, including one answered from the memo).
    pub(in crate::model) recorded: Recorded<S>,
    /// Derivative evaluations computed in full (not answered by the memo),
    /// for tests and studies of the integrators' cost.
    pub(in crate::model) evaluations: u64,
    /// The last references computed: phase phi, wave (c1, c2, A, k), bit
    /// patterns, and whether from the series (1) or the fit (0), whose
    /// references are in `wave_refs`.
    pub(in crate::model) wave_key: Option<[u64; 6]>,
    /// The joint references' Fourier series of the wave (c1, c2, A, k) in
    /// `series_key` (bit patterns), when it has one
    /// (`ReferenceSeries::refit`): the references of `f64` evaluations
    /// whose wave holds still over the advance (`wave_holds`).
    pub(in crate::model) series: ReferenceSeries,
    pub(in crate::model) series_key: Option<[u64; 4]>,
    pub(in crate::model) series_valid: bool,
    pub(in crate::model) series_refs: Vec<JointReference<f64>>,
    /// Whether the wave's amplitude and wavelength hold still over the
    /// evaluations to come (their input rates are zero): set by the caller
    /// of each evaluation; only then are the references taken from the
    /// series (where they vary, each stage's wave would need a series of
    /// its own).
    pub(in crate::model) wave_holds: bool,
    /// The Cholesky factor of M (d x d) and one column of M^-1, scratch of
    /// the linearly implicit integrator's Jacobian (`implicit.rs`).
    pub(in crate::model) implicit_factor: Vec<f64>,
    pub(in crate::model) implicit_column: Vec<f64>,
    /// Scratch for dy/dt where the stiffness bound makes sure of its
    /// evaluation (`implicit.rs`).
    pub(in crate::model) stiffness_rate: Vec<f64>,
}

/// What `assemble` computes on the way that the outputs report: kept in the
/// workspace with the rest of the evaluation, so that an output refresh at
/// the state of the last evaluation (the last stage of an adaptive step)
/// reads it instead of evaluating again.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(in crate::model) struct Recorded<S = f64> {
    pub(in crate::model) reactive: Vector6<S>,
    pub(in crate::model) drag: S,
    pub(in crate::model) drag_power: S,
    pub(in crate::model) shed_power: S,
    pub(in crate::model) tail_tip: Vector3<S>,
    pub(in crate::model) tail_tip_velocity: Vector3<S>,
    pub(in crate::model) last_link_direction: Vector3<S>,
}

impl<S: Real> Default for LinkKinematics<S> {
    fn default() -> Self {
        LinkKinematics {
            p: Vector3::zeros(),
            p_dot: Vector3::zeros(),
            p_ddot_bias: Vector3::zeros(),
            e: Vector3::zeros(),
            n: Vector3::zeros(),
            omega_rel: S::zero(),
        }
    }
}

impl<S: Real> Default for Recorded<S> {
    fn default() -> Self {
        Recorded {
            reactive: Vector6::zeros(),
            drag: S::zero(),
            drag_power: S::zero(),
            shed_power: S::zero(),
            tail_tip: Vector3::zeros(),
            tail_tip_velocity: Vector3::zeros(),
            last_link_direction: Vector3::zeros(),
        }
    }
}

impl<S: Real> Workspace<S> {
    pub(in crate::model) fn new(n: usize) -> Self {
        let dof = NH + n;
        Workspace {
            mass: DMatrix::zeros(dof, dof),
            rhs: DVector::zeros(dof),
            prescribed_mass: DMatrix::zeros(dof, dof),
            prescribed_rhs: DVector::zeros(dof),
            euler: kinematics::EulerTrig::default(),
            joint_force: vec![Vector6::zeros(); n],
            udot: DVector::zeros(dof),
            links: vec![LinkKinematics::default(); n],
            wave_refs: vec![JointReference::default(); n],
            theta: vec![S::zero(); n],
            dtheta: vec![S::zero(); n],
            ddtheta_ref: vec![S::zero(); n],
            theta_ref: vec![S::zero(); n],
            servo: vec![ServoState::default(); n],
            theta_cmd: vec![S::zero(); n],
            supply: S::zero(),
            memo: Memo::new(Layout { n }.len()),
            recorded: Recorded::default(),
            evaluations: 0,
            wave_key: None,
            series: ReferenceSeries::default(),
            series_key: None,
            series_valid: false,
            series_refs: vec![JointReference::default(); n],
            wave_holds: false,
            implicit_factor: vec![0.0; dof * dof],
            implicit_column: vec![0.0; dof],
            stiffness_rate: vec![0.0; Layout { n }.len()],
        }
    }
}
