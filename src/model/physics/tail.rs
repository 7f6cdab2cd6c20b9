//! The tail: a chain of n rigid links joined to the head and to each other by
//! revolute joints about the head's body z axis.
//!
//! Geometry, in the head's body frame (x forward, y starboard, z down, origin
//! at the head's centre of buoyancy): joint 0 is at the rear of the head,
//! p_0 = (-a, 0, 0). Link i has absolute angle beta_i = theta_0 + ... + theta_i
//! about +z, unit direction e_i = (-cos beta_i, -sin beta_i, 0) (pointing
//! tailward) and unit normal n_i = z x e_i = (sin beta_i, -cos beta_i, 0);
//! p_{i+1} = p_i + L_i e_i, and the trailing edge (TE) is p_n.
//!
//! Each link is a uniform slender rod (mass m_i, centre at L_i/2, inertia
//! m_i L_i^2 / 12 about its normal axes), neutrally buoyant with its centre
//! of buoyancy at its centre of mass, so it adds no hydrostatic load.
//!
//! The depth of the tail (vertical extent of its sections) is the peduncle
//! depth over every link but the last; over the last link (the caudal fin)
//! it grows linearly to the fin span at the TE.

use super::lighthill::LinkAddedMass;
use super::params::Params;

/// What drives the joint at a link's proximal end.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum JointDrive {
    /// A servo (the paper's tail: every joint).
    #[default]
    Servo,
    /// No actuator: a torsional spring and damper, the joint torque
    /// `tau = -k theta - c dtheta` (a flexible fin root or peduncle as a
    /// lumped compliance). `stiffness` k \[N m/rad\] and `damping` c
    /// \[N m s/rad\], finite and >= 0.
    Passive { stiffness: f64, damping: f64 },
}

/// One rigid link of the tail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// Length L_i \[m\].
    pub length: f64,
    /// Mass m_i \[kg\].
    pub mass: f64,
    /// What drives its proximal joint.
    pub drive: JointDrive,
}

impl Link {
    /// A servo-driven link.
    pub const fn servo(length: f64, mass: f64) -> Link {
        Link {
            length,
            mass,
            drive: JointDrive::Servo,
        }
    }

    /// Whether its joint is driven by a servo.
    pub fn is_servo(&self) -> bool {
        self.drive == JointDrive::Servo
    }

    /// The links of the paper's two-link tail, from the parameters.
    pub fn two_link_tail(p: &Params) -> [Link; 2] {
        [
            Link::servo(p.link1_length, p.link1_mass),
            Link::servo(p.link2_length, p.link2_mass),
        ]
    }

    /// `n` equal links sharing the total length and mass of the parameters'
    /// two-link tail: the same fish with a finer tail (for n-link studies).
    pub fn uniform_tail(p: &Params, n: usize) -> Vec<Link> {
        let n = n.max(1);
        let length = (p.link1_length + p.link2_length) / n as f64;
        let mass = (p.link1_mass + p.link2_mass) / n as f64;
        vec![Link::servo(length, mass); n]
    }
}

/// The tail's fixed geometry and the quantities precomputed from it.
#[derive(Debug, Clone, PartialEq)]
pub struct Tail {
    /// The links, from the head to the TE.
    pub links: Vec<Link>,
    /// Added-mass moments of each link about its proximal joint.
    pub added_mass: Vec<LinkAddedMass>,
    /// Depth of each link at its proximal joint and its gradient along the
    /// link \[m\], \[1\]: depth(s) = depth0 + slope s.
    pub depth: Vec<(f64, f64)>,
    /// Virtual mass per unit length at the TE, m = (pi/4) rho s^2 beta \[kg/m\].
    pub te_virtual_mass: f64,
    /// Each link's rod constants.
    pub rods: Vec<Rod>,
    /// Each link's strips of the cross-flow drag quadrature.
    pub strips: Vec<[DragStrip; 6]>,
}

/// The constants of a link as a uniform rod, computed once from its
/// length L and mass m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Rod {
    /// L / 2 \[m\]: the centre is at (L / 2) e from the proximal joint.
    pub half_length: f64,
    /// m L^2 / 12 \[kg m2\]: the inertia about the centre's normal axes.
    pub inertia: f64,
}

impl Rod {
    fn of_link(link: &Link) -> Rod {
        Rod {
            half_length: 0.5 * link.length,
            inertia: link.mass * link.length * link.length / 12.0,
        }
    }
}

/// One strip of a link's cross-flow drag, at a node of the 6-point
/// Gauss-Legendre rule along the link (|w| w is not polynomial along it),
/// computed once from the link's length and depth.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DragStrip {
    /// Station s from the proximal joint \[m\].
    pub s: f64,
    /// Its weight ds \[m\].
    pub ds: f64,
    /// -(1/2) rho Cd depth(s) \[kg/m2\]
    /// ([`cross_flow_coefficient`](super::drag::cross_flow_coefficient)).
    pub coefficient: f64,
}

/// Gauss-Legendre nodes and weights on \[-1, 1\], 6 points, for the drag
/// strips.
const GAUSS6: [(f64, f64); 6] = [
    (-0.932_469_514_203_152, 0.171_324_492_379_170),
    (-0.661_209_386_466_265, 0.360_761_573_048_139),
    (-0.238_619_186_083_197, 0.467_913_934_572_691),
    (0.238_619_186_083_197, 0.467_913_934_572_691),
    (0.661_209_386_466_265, 0.360_761_573_048_139),
    (0.932_469_514_203_152, 0.171_324_492_379_170),
];

/// The drag strips of a link of `length` with depth d0 + slope s, in water
/// of density `rho` with the cross-flow drag coefficient `cd_c`.
fn drag_strips(rho: f64, cd_c: f64, length: f64, d0: f64, slope: f64) -> [DragStrip; 6] {
    GAUSS6.map(|(node, weight)| {
        let s = 0.5 * length * (1.0 + node);
        DragStrip {
            s,
            ds: 0.5 * length * weight,
            coefficient: super::drag::cross_flow_coefficient(rho, cd_c, d0 + slope * s),
        }
    })
}

impl Tail {
    /// Builds the tail from its links and the depth and added-mass parameters.
    pub fn new(p: &Params, links: &[Link]) -> Tail {
        let n = links.len();
        let mut depth = Vec::with_capacity(n);
        let mut added_mass = Vec::with_capacity(n);
        for (i, link) in links.iter().enumerate() {
            let (d0, slope) = if i + 1 == n {
                (
                    p.peduncle_depth,
                    (p.fin_span - p.peduncle_depth) / link.length,
                )
            } else {
                (p.peduncle_depth, 0.0)
            };
            depth.push((d0, slope));
            added_mass.push(LinkAddedMass::of_link(
                p.water_density,
                p.added_mass_coefficient,
                link.length,
                |s| d0 + slope * s,
            ));
        }
        let strips = depth
            .iter()
            .zip(links)
            .map(|(&(d0, slope), link)| {
                drag_strips(
                    p.water_density,
                    p.tail_drag_coefficient,
                    link.length,
                    d0,
                    slope,
                )
            })
            .collect();
        Tail {
            links: links.to_vec(),
            added_mass,
            rods: links.iter().map(Rod::of_link).collect(),
            strips,
            depth,
            te_virtual_mass: super::lighthill::virtual_mass_per_length(
                p.water_density,
                p.added_mass_coefficient,
                p.fin_span,
            ),
        }
    }

    /// Number of links n.
    pub fn len(&self) -> usize {
        self.links.len()
    }

    /// Whether the tail has no links.
    pub fn is_empty(&self) -> bool {
        self.links.is_empty()
    }

    /// Total length of the tail \[m\].
    pub fn length(&self) -> f64 {
        self.links.iter().map(|l| l.length).sum()
    }

    /// Total mass of the tail \[kg\].
    pub fn mass(&self) -> f64 {
        self.links.iter().map(|l| l.mass).sum()
    }
}
