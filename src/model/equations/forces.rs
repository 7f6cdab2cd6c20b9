//! The applied forces the assembly sums, and the lists that name them: the
//! place a new force joins.
//!
//! Kane's assembly (`assembly.rs`) computes the inertia of the head and of
//! the links itself (rigid body, added mass, their velocity products). The
//! rest acts on the fish from outside, and each such force is a type here
//! that evaluates a formula of `physics/`:
//!
//! - on the head, a [`HeadForce`]: a generalized force tau = \[X Y Z K M
//!   N\] in the body frame about the head origin (Fossen 2021, eq. 6.3),
//!   added to the head's rows of rhs;
//! - on link i, a [`LinkForce`]: a force F and its moment about the joint
//!   p_i, in the head frame ([`Wrench`]), which Kane's tip-to-base sum moves
//!   to the head origin and projects on the joints.
//!
//! [`HeadForces`] and [`LinkForces`] are the lists the assembly sums, in
//! their order. A force is added in one file of `physics/` (its formula,
//! unit and source), one type here implementing the trait on the state it
//! sees ([`HeadMotion`], [`LinkMotion`]), its place in the list, and its
//! parameters in [`Params`](crate::model::Params) with their rows in the
//! variable table. The lists are types (tuples), so the sum is resolved at
//! compile time: a call per force, inlined, the same operations in the same
//! order as a hand-written sum.

use nalgebra::{Vector3, Vector6};

use super::body::Body;
use super::workspace::{LinkKinematics, Recorded};
use crate::model::numerics::real::{Real, lit};
use crate::model::physics::drag;
use crate::model::physics::hydrostatics::gvect_of;
use crate::model::physics::kinematics::EulerTrig;
use crate::model::physics::lighthill::trailing_edge_force;

/// The head's motion at one evaluation, as the forces on it see it.
#[derive(Debug, Clone, Copy)]
pub(in crate::model) struct HeadMotion<'a, S> {
    /// The Euler angles' sines and cosines (of eta).
    pub(in crate::model) euler: &'a EulerTrig<S>,
    /// Body velocities relative to the water nu_r = nu - nu_c \[m/s, rad/s\].
    pub(in crate::model) nu_r: &'a Vector6<S>,
    /// The head's mass with the ballast \[kg\].
    pub(in crate::model) mass: S,
}

/// One link's motion at one evaluation, as the forces on it see it (head
/// frame).
#[derive(Debug, Clone, Copy)]
pub(in crate::model) struct LinkMotion<'a, S> {
    /// The link's index, 0 at the head.
    pub(in crate::model) index: usize,
    /// The link's joint position, direction e and normal n.
    pub(in crate::model) kinematics: &'a LinkKinematics<S>,
    /// The link's angular velocity \[rad/s\].
    pub(in crate::model) omega: Vector3<S>,
    /// The joint's velocity relative to the water \[m/s\].
    pub(in crate::model) v_rel: Vector3<S>,
}

/// A force F on a link and its moment M about the link's joint p_i, head
/// frame \[N, N m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(in crate::model) struct Wrench<S> {
    pub(in crate::model) force: Vector3<S>,
    pub(in crate::model) moment: Vector3<S>,
}

/// A force on the head.
pub(in crate::model) trait HeadForce {
    /// Adds the force's tau to `rhs` (the head's rows, which hold the
    /// terms summed before it) and what it reports to `recorded`.
    fn add<S: Real>(
        body: &Body,
        head: &HeadMotion<S>,
        rhs: &mut Vector6<S>,
        recorded: &mut Recorded<S>,
    );
}

/// A force on the links.
pub(in crate::model) trait LinkForce {
    /// The force on `link` and its moment about the link's joint, or `None`
    /// where it does not act on that link; what it reports goes to
    /// `recorded`.
    fn on<S: Real>(
        body: &Body,
        link: &LinkMotion<S>,
        recorded: &mut Recorded<S>,
    ) -> Option<Wrench<S>>;
}

/// The forces on the head, in the order they are added to rhs.
pub(in crate::model) type HeadForces = (HeadDrag, Restoring);

/// The forces on the links, in the order they are summed.
pub(in crate::model) type LinkForces = (CrossFlowDrag, TrailingEdge);

/// The head's damping and pressure drag tau_D(nu_r)
/// ([`drag::head_drag`]). The first resistive force of the evaluation: it
/// sets the drag and dissipated power the outputs report, which the links'
/// drag then adds to.
#[derive(Debug, Clone, Copy)]
pub(in crate::model) struct HeadDrag;

impl HeadForce for HeadDrag {
    #[inline(always)]
    fn add<S: Real>(
        body: &Body,
        head: &HeadMotion<S>,
        rhs: &mut Vector6<S>,
        recorded: &mut Recorded<S>,
    ) {
        let tau_d = drag::head_drag(&body.head.drag, head.nu_r);
        *rhs += tau_d;
        recorded.drag = -tau_d[0];
        recorded.drag_power = -tau_d.dot(head.nu_r);
    }
}

/// Weight and buoyancy, the restoring forces -g(eta) ([`gvect_of`]), with
/// the ballast in the weight.
#[derive(Debug, Clone, Copy)]
pub(in crate::model) struct Restoring;

impl HeadForce for Restoring {
    #[inline(always)]
    fn add<S: Real>(
        body: &Body,
        head: &HeadMotion<S>,
        rhs: &mut Vector6<S>,
        _recorded: &mut Recorded<S>,
    ) {
        let p = &body.params;
        let weight = head.mass * lit::<S>(p.gravity);
        let buoyancy = lit::<S>(p.water_density * p.gravity * body.head.volume);
        *rhs -= gvect_of(weight, buoyancy, head.euler, &body.head.r_g, &body.head.r_b);
    }
}

/// The cross-flow drag along a link ([`drag::cross_flow`]), by the link's
/// quadrature strips at the normal velocity w_n + s Omega_z.
#[derive(Debug, Clone, Copy)]
pub(in crate::model) struct CrossFlowDrag;

impl LinkForce for CrossFlowDrag {
    #[inline(always)]
    fn on<S: Real>(
        body: &Body,
        link: &LinkMotion<S>,
        recorded: &mut Recorded<S>,
    ) -> Option<Wrench<S>> {
        let nn = link.kinematics.n;
        let w_n = nn.dot(&link.v_rel);
        let omega_z = link.omega.z;
        let mut f_drag = S::zero();
        let mut m_drag = S::zero();
        for strip in &body.tail.strips[link.index] {
            let w_s = w_n + omega_z * lit::<S>(strip.s);
            let f = drag::cross_flow(strip.coefficient, w_s) * lit::<S>(strip.ds);
            f_drag += f;
            m_drag += f * lit::<S>(strip.s);
            recorded.drag_power -= f * w_s;
        }
        let force = nn * f_drag;
        recorded.drag -= force.x;
        Some(Wrench {
            force,
            moment: Vector3::z() * m_drag,
        })
    }
}

/// Lighthill's reactive force at the trailing edge
/// ([`trailing_edge_force`]), on the last link.
#[derive(Debug, Clone, Copy)]
pub(in crate::model) struct TrailingEdge;

impl LinkForce for TrailingEdge {
    #[inline(always)]
    fn on<S: Real>(
        body: &Body,
        link: &LinkMotion<S>,
        recorded: &mut Recorded<S>,
    ) -> Option<Wrench<S>> {
        let n = body.tail.len();
        if link.index + 1 != n {
            return None;
        }
        let k = link.kinematics;
        let r_te = k.e * lit::<S>(body.tail.links[link.index].length);
        let v_te = link.v_rel + link.omega.cross(&r_te);
        let tau = -k.e;
        let f_te = trailing_edge_force(body.tail.te_virtual_mass, &v_te, &tau, &k.n);
        recorded.shed_power -= f_te.dot(&v_te);
        recorded.tail_tip = k.p + r_te;
        recorded.tail_tip_velocity = v_te;
        let m_te = (k.p + r_te).cross(&f_te);
        recorded.reactive += Vector6::new(f_te.x, f_te.y, f_te.z, m_te.x, m_te.y, m_te.z);
        Some(Wrench {
            force: f_te,
            moment: r_te.cross(&f_te),
        })
    }
}

/// A list of head forces: each added in turn.
macro_rules! head_force_list {
    ($($f:ident),+) => {
        impl<$($f: HeadForce),+> HeadForce for ($($f,)+) {
            #[inline(always)]
            fn add<S: Real>(
                body: &Body,
                head: &HeadMotion<S>,
                rhs: &mut Vector6<S>,
                recorded: &mut Recorded<S>,
            ) {
                $( $f::add(body, head, rhs, recorded); )+
            }
        }
    };
}

/// A list of link forces: summed in turn, from the first that acts (so
/// that one force alone is that force, bit for bit).
macro_rules! link_force_list {
    ($($f:ident),+) => {
        impl<$($f: LinkForce),+> LinkForce for ($($f,)+) {
            #[inline(always)]
            fn on<S: Real>(
                body: &Body,
                link: &LinkMotion<S>,
                recorded: &mut Recorded<S>,
            ) -> Option<Wrench<S>> {
                let mut sum: Option<Wrench<S>> = None;
                $(
                    if let Some(w) = $f::on(body, link, recorded) {
                        sum = Some(match sum {
                            Some(s) => Wrench {
                                force: s.force + w.force,
                                moment: s.moment + w.moment,
                            },
                            None => w,
                        });
                    }
                )+
                sum
            }
        }
    };
}

head_force_list!(A);
head_force_list!(A, B);
head_force_list!(A, B, C);
head_force_list!(A, B, C, D);
link_force_list!(A);
link_force_list!(A, B);
link_force_list!(A, B, C);
link_force_list!(A, B, C, D);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Params;
    use crate::model::physics::tail::Link;

    /// A force of (1, 2, 3) N with a moment of (0, 0, 4) N m on link 0 only.
    struct OnFirst;
    impl LinkForce for OnFirst {
        fn on<S: Real>(_: &Body, link: &LinkMotion<S>, _: &mut Recorded<S>) -> Option<Wrench<S>> {
            (link.index == 0).then(|| Wrench {
                force: Vector3::new(lit(1.0), lit(2.0), lit(3.0)),
                moment: Vector3::new(S::zero(), S::zero(), lit(4.0)),
            })
        }
    }

    /// A force of (0.5, 0, 0) N on every link, which also reports itself.
    struct Everywhere;
    impl LinkForce for Everywhere {
        fn on<S: Real>(_: &Body, _: &LinkMotion<S>, rec: &mut Recorded<S>) -> Option<Wrench<S>> {
            rec.drag += lit(0.5);
            Some(Wrench {
                force: Vector3::new(lit(0.5), S::zero(), S::zero()),
                moment: Vector3::zeros(),
            })
        }
    }

    /// Doubles what was summed before it (a test of the order).
    struct Doubling;
    impl HeadForce for Doubling {
        fn add<S: Real>(_: &Body, _: &HeadMotion<S>, rhs: &mut Vector6<S>, _: &mut Recorded<S>) {
            *rhs *= lit::<S>(2.0);
        }
    }
    /// Adds 1 N to X.
    struct Unit;
    impl HeadForce for Unit {
        fn add<S: Real>(_: &Body, _: &HeadMotion<S>, rhs: &mut Vector6<S>, _: &mut Recorded<S>) {
            rhs[0] += lit::<S>(1.0);
        }
    }

    fn body() -> Body {
        let p = Params::DEFAULT;
        Body::new(p, &Link::two_link_tail(&p)).expect("valid")
    }

    #[test]
    fn a_list_of_link_forces_sums_those_that_act_and_none_where_none_does() {
        let body = body();
        let k = LinkKinematics::<f64>::default();
        let at = |index| LinkMotion {
            index,
            kinematics: &k,
            omega: Vector3::zeros(),
            v_rel: Vector3::zeros(),
        };
        let mut rec = Recorded::default();
        let w = <(OnFirst, Everywhere)>::on(&body, &at(0), &mut rec).expect("both act");
        assert_eq!(w.force, Vector3::new(1.5, 2.0, 3.0));
        assert_eq!(w.moment, Vector3::new(0.0, 0.0, 4.0));
        let w = <(OnFirst, Everywhere)>::on(&body, &at(1), &mut rec).expect("one acts");
        assert_eq!(w.force, Vector3::new(0.5, 0.0, 0.0));
        assert_eq!(
            rec.drag, 1.0,
            "each force reports once per link it is asked about"
        );
        assert_eq!(<(OnFirst,)>::on(&body, &at(1), &mut rec), None);
    }

    #[test]
    fn a_list_of_head_forces_adds_them_in_its_order() {
        let body = body();
        let euler = EulerTrig::new(0.0, 0.0, 0.0);
        let nu_r = Vector6::zeros();
        let head = HeadMotion {
            euler: &euler,
            nu_r: &nu_r,
            mass: 1.0,
        };
        let mut rec = Recorded::default();
        let mut rhs = Vector6::repeat(1.0);
        <(Unit, Doubling)>::add(&body, &head, &mut rhs, &mut rec);
        assert_eq!(rhs, Vector6::new(4.0, 2.0, 2.0, 2.0, 2.0, 2.0));
        let mut rhs = Vector6::repeat(1.0);
        <(Doubling, Unit)>::add(&body, &head, &mut rhs, &mut rec);
        assert_eq!(rhs, Vector6::new(3.0, 2.0, 2.0, 2.0, 2.0, 2.0));
    }
}
