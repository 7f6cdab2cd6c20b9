//! fish.fmu's variable table, and the same table for every number of tail
//! links: the one source of truth for modelDescription.xml and the value
//! references, each variable bound to the field of the model's [`Params`]
//! (in a [`Setup`]), [`Inputs`] or [`Outputs`] it stands for; the units and
//! log categories every table shares.
//!
//! build.rs writes the table of the fish with n links, n = 1 to 8, from
//! one template, `src/table/template.rs.in`: the per-joint variables
//! (angles, references, servo torques and currents, link lengths and
//! masses, joint rates and their derivatives) once for every joint, each
//! kind in a run of its own, so that every table has the same name pattern
//! and the two-link table, fish.fmu's, is the one it has always been
//! ([`links2`], re-exported here). The module `links<n>` holds the table
//! for n links; the packager builds its archive with `--links n`.

use crate::model::physics::tail::Link;
use crate::model::{Inputs, Outputs, Params, Real};
use fmi_layer::slave::Values;
use fmi_layer::variables::{BaseUnit, DisplayUnit, LogCategory, ModelInfo, Unit};

/// What the parameters of a table with `N` links set: the model's
/// [`Params`] and the length and mass of every link (the two-link fields
/// of [`Params`], `link1_length` to `link2_mass`, are not read: the tail
/// is built from `link_length` and `link_mass`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setup<const N: usize> {
    /// Every parameter but the links'.
    pub model: Params,
    /// The links' lengths from the head to the trailing edge \[m\].
    pub link_length: [f64; N],
    /// The links' masses \[kg\].
    pub link_mass: [f64; N],
}

impl<const N: usize> Setup<N> {
    /// The defaults: [`Params::DEFAULT`] and its tail. Two links are the
    /// paper's robot (0.15 m and 0.15 m, 0.15 kg and 0.10 kg: the first
    /// link carries the heavier servo); any other n shares the same 0.30 m
    /// and 0.25 kg equally among its links (equal links of one density,
    /// [`Link::uniform_tail`]).
    pub const DEFAULT: Setup<N> = {
        let p = Params::DEFAULT;
        let mut link_length = [(p.link1_length + p.link2_length) / N as f64; N];
        let mut link_mass = [(p.link1_mass + p.link2_mass) / N as f64; N];
        if N == 2 {
            link_length[0] = p.link1_length;
            link_length[1] = p.link2_length;
            link_mass[0] = p.link1_mass;
            link_mass[1] = p.link2_mass;
        }
        Setup {
            model: p,
            link_length,
            link_mass,
        }
    };

    /// The links, each driven by a servo.
    pub fn links(&self) -> Vec<Link> {
        self.link_length
            .iter()
            .zip(&self.link_mass)
            .map(|(&length, &mass)| Link::servo(length, mass))
            .collect()
    }
}

/// What the slave needs of a table: its description and the bindings
/// between its variables and the model (implemented by each generated
/// `links<n>::Table`).
pub trait TailTable: std::fmt::Debug + Clone + Send + 'static {
    /// The number of tail links.
    const LINKS: usize;
    /// The static description (the variables, units and identifier).
    fn info() -> &'static ModelInfo;
    /// The model's parameters and tail from the parameter values.
    fn model_from(values: &Values) -> (Params, Vec<Link>);
    /// Sets every input from `values`.
    fn read_inputs(values: &Values, inputs: &mut Inputs);
    /// Sets every input to its time derivative (fmi2SetRealInputDerivatives).
    fn read_input_derivatives(values: &Values, rates: &mut Inputs);
    /// Writes every output and local into `values`, each binding applied
    /// to `outputs` in the evaluation's scalar `S` and taken to a Real by
    /// `part`: for a dual number's derivative part, the binding's own
    /// derivative (a rotation or a product of outputs is differentiated,
    /// not applied to the derivatives).
    fn write_outputs_as<S: Real>(
        outputs: &Outputs<S>,
        part: impl Fn(S) -> f64,
        values: &mut Values,
    );

    /// Writes every output and local into `values`.
    fn write_outputs(outputs: &Outputs, values: &mut Values) {
        Self::write_outputs_as(outputs, Real::re, values);
    }
}

/// The table of the fish with the number of links its name says.
macro_rules! tables {
    ($($module:ident = $n:literal),* $(,)?) => {
        $(
            #[doc = concat!("The variable table of the fish with ", $n, " tail link(s).")]
            pub mod $module {
                include!(concat!(env!("OUT_DIR"), "/table_", $n, "_links.rs"));
            }
        )*
    };
}

tables!(
    links1 = 1,
    links2 = 2,
    links3 = 3,
    links4 = 4,
    links5 = 5,
    links6 = 6,
    links7 = 7,
    links8 = 8
);

/// fish.fmu: the two-link fish of the seed paper.
pub use links2::{MODEL_INFO, VARIABLES, Var};

pub(crate) static UNITS: &[Unit] = &[
    Unit::plain("Hz", BaseUnit::NONE.s(-1)),
    Unit::plain("m", BaseUnit::NONE.m(1)),
    Unit::plain("1/m", BaseUnit::NONE.m(-1)),
    Unit::plain("s", BaseUnit::NONE.s(1)),
    Unit::plain("kg", BaseUnit::NONE.kg(1)),
    Unit::plain("kg/m3", BaseUnit::NONE.kg(1).m(-3)),
    Unit::plain("kg.m2", BaseUnit::NONE.kg(1).m(2)),
    Unit::plain("m/s2", BaseUnit::NONE.m(1).s(-2)),
    Unit::plain("rad/s2", BaseUnit::NONE.s(-2).rad(1)),
    Unit::plain("rad", BaseUnit::NONE.rad(1))
        .displayed_as(&[DisplayUnit::scaled("deg", 180.0 / std::f64::consts::PI)]),
    Unit::plain("rad/s", BaseUnit::NONE.s(-1).rad(1))
        .displayed_as(&[DisplayUnit::scaled("deg/s", 180.0 / std::f64::consts::PI)]),
    Unit::plain("m/s", BaseUnit::NONE.m(1).s(-1))
        .displayed_as(&[DisplayUnit::scaled("cm/s", 100.0)]),
    Unit::plain("N", BaseUnit::NONE.kg(1).m(1).s(-2)),
    Unit::plain("N.m", BaseUnit::NONE.kg(1).m(2).s(-2)),
    Unit::plain("N.s/m", BaseUnit::NONE.kg(1).s(-1)),
    Unit::plain("N.m.s/rad", BaseUnit::NONE.kg(1).m(2).s(-1).rad(-1)),
    Unit::plain("N.m/A", BaseUnit::NONE.kg(1).m(2).s(-2).a(-1)),
    Unit::plain("A", BaseUnit::NONE.a(1)),
    Unit::plain("V", BaseUnit::NONE.kg(1).m(2).s(-3).a(-1)),
    Unit::plain("V/rad", BaseUnit::NONE.kg(1).m(2).s(-3).a(-1).rad(-1)),
    Unit::plain("V.s/rad", BaseUnit::NONE.kg(1).m(2).s(-2).a(-1).rad(-1)),
    Unit::plain("Ohm", BaseUnit::NONE.kg(1).m(2).s(-3).a(-2)),
    Unit::plain("W", BaseUnit::NONE.kg(1).m(2).s(-3)),
];

pub(crate) static LOG_CATEGORIES: &[LogCategory] = fmi_layer::log_categories![LogCategory {
    name: "logEvents",
    description: "Model events: mode changes, clamps and notable physics",
}];
