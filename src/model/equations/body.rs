//! The parts of the model that do not change during a simulation: the
//! head, sized for neutral buoyancy and checked against RK4's stability
//! limit, and the tail.

use nalgebra::{Matrix3, Matrix6, Vector3};

use crate::model::io::error::ModelError;
use crate::model::physics::drag::HeadDrag;
use crate::model::physics::head;
use crate::model::physics::params::Params;
use crate::model::physics::tail::{JointDrive, Link, Tail};

/// The head: a prolate spheroid sized so that the fish is neutrally buoyant.
#[derive(Debug, Clone, PartialEq)]
pub(in crate::model) struct Head {
    /// Semi-axes a > b \[m\].
    pub(in crate::model) a: f64,
    pub(in crate::model) b: f64,
    /// Mass without ballast \[kg\].
    pub(in crate::model) mass: f64,
    /// Displaced volume \[m3\].
    pub(in crate::model) volume: f64,
    /// Inertia about the CG \[kg m2\].
    pub(in crate::model) inertia: Matrix3<f64>,
    /// CG and CB in the body frame \[m\].
    pub(in crate::model) r_g: Vector3<f64>,
    pub(in crate::model) r_b: Vector3<f64>,
    /// Lamb's added mass of the spheroid.
    pub(in crate::model) added_mass: Matrix6<f64>,
    /// Its symmetrised form (M_A + M_A^T) / 2, for C_A(nu_r) nu_r
    /// ([`head::coriolis_force_symmetrised`]).
    pub(in crate::model) added_mass_symmetrised: Matrix6<f64>,
    pub(in crate::model) drag: HeadDrag,
}

/// The parts of the model that do not change during a simulation.
#[derive(Debug, Clone, PartialEq)]
pub(in crate::model) struct Body {
    pub(in crate::model) params: Params,
    pub(in crate::model) tail: Tail,
    pub(in crate::model) head: Head,
    pub(in crate::model) lengths: Vec<f64>,
}

impl Body {
    /// The body of a fish with `links` (n >= 1, each of positive finite
    /// length and mass) and valid `params`.
    pub(in crate::model) fn new(params: Params, links: &[Link]) -> Result<Body, ModelError> {
        if links.is_empty() {
            return Err(ModelError::InvalidParameter(
                "the tail needs at least one link".into(),
            ));
        }
        for (i, l) in links.iter().enumerate() {
            if !(l.length.is_finite() && l.length > 0.0 && l.mass.is_finite() && l.mass > 0.0) {
                return Err(ModelError::InvalidParameter(format!(
                    "link {} needs a positive finite length and mass (got {} m, {} kg)",
                    i + 1,
                    l.length,
                    l.mass
                )));
            }
            if let JointDrive::Passive { stiffness, damping } = l.drive
                && !(stiffness.is_finite()
                    && stiffness >= 0.0
                    && damping.is_finite()
                    && damping >= 0.0)
            {
                return Err(ModelError::InvalidParameter(format!(
                    "joint {} needs a finite stiffness and damping >= 0 (got {stiffness} N m/rad, {damping} N m s/rad)",
                    i + 1
                )));
            }
        }
        let tail = Tail::new(&params, links);
        let head = Head::new(&params, tail.mass())?;
        Ok(Body {
            params,
            tail,
            head,
            lengths: links.iter().map(|l| l.length).collect(),
        })
    }
}

impl Head {
    /// Sizes the spheroid for neutral buoyancy: the links are neutrally
    /// buoyant, so the head displaces the water of its own mass,
    /// (4/3) pi a b^2 rho = m_head.
    pub(in crate::model) fn new(p: &Params, tail_mass: f64) -> Result<Head, ModelError> {
        let mass = p.body_mass - tail_mass;
        if mass.is_nan() || mass <= 0.0 {
            return Err(ModelError::InvalidParameter(format!(
                "body_mass = {} kg must exceed the tail's {} kg",
                p.body_mass, tail_mass
            )));
        }
        let a = 0.5 * p.head_length;
        let volume = mass / p.water_density;
        let b = (3.0 * volume / (4.0 * std::f64::consts::PI * a)).sqrt();
        if b.is_nan() || b >= a {
            return Err(ModelError::InvalidParameter(format!(
                "the head must be a prolate spheroid: head_length = {} m gives a = {a} m, \
                 but neutral buoyancy needs b = {b} m",
                p.head_length
            )));
        }
        let drag = HeadDrag {
            rho: p.water_density,
            cd: p.drag_coefficient,
            cd_cross: p.head_cross_flow_coefficient,
            a,
            b,
            linear: [
                p.linear_damping,
                p.linear_damping,
                p.linear_damping,
                p.roll_damping,
                p.pitch_damping,
                0.0,
            ],
        };
        let inertia = head::ellipsoid_inertia(mass, a, b);
        let added_mass = head::spheroid_added_mass(p.water_density, a, b);
        // The linear damping terms decay at lambda = D / M_ii (rigid plus
        // added mass, the head alone: the tail only adds inertia, so this
        // bounds the fastest decay from above). Explicit RK4 is stable on
        // the negative real axis for lambda h < 2.785 (Hairer, Norsett and
        // Wanner, *Solving ODEs I*, sec. IV.2); refuse what would blow up
        // instead of discarding every step later. The adaptive integrator
        // keeps itself stable by its step control, so the check is RK4's.
        const RK4_REAL_LIMIT: f64 = 2.785;
        let fixed_step = p.tolerance == 0.0;
        let rigid = [mass, mass, mass, inertia[(0, 0)], inertia[(1, 1)]];
        for (i, (name, d)) in [
            ("linear_damping", p.linear_damping),
            ("linear_damping", p.linear_damping),
            ("linear_damping", p.linear_damping),
            ("roll_damping", p.roll_damping),
            ("pitch_damping", p.pitch_damping),
        ]
        .into_iter()
        .enumerate()
        {
            let m_ii = rigid[i] + added_mass[(i, i)];
            let lambda_h = d / m_ii * p.internal_step;
            if fixed_step && lambda_h >= RK4_REAL_LIMIT {
                return Err(ModelError::InvalidParameter(format!(
                    "{name} = {d} decays at {:.4e} 1/s against an inertia of {m_ii:.4e}: \
                     with internal_step = {} s the explicit RK4 is unstable \
                     (stable below {name} = {:.4e} at this step, or internal_step = {:.4e} s \
                     at this damping)",
                    d / m_ii,
                    p.internal_step,
                    RK4_REAL_LIMIT * m_ii / p.internal_step,
                    RK4_REAL_LIMIT * m_ii / d
                )));
            }
        }
        Ok(Head {
            a,
            b,
            mass,
            volume,
            inertia,
            r_g: Vector3::new(0.0, 0.0, p.cg_depth),
            r_b: Vector3::zeros(),
            added_mass,
            added_mass_symmetrised: head::symmetrised(&added_mass),
            drag,
        })
    }
}
