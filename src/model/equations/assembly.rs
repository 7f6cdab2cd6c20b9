//! Kane's assembly of M(theta) u_dot = rhs at one (t, y), in named steps
//! (the equations are in the doc of [`fish`](crate::model::fish)):
//!
//! 1. [`joint_angles`]: the references, and the joints' actual angles and
//!    rates (on the references with ideal servos);
//! 2. [`link_kinematics`]: each joint's position, velocity and bias
//!    acceleration relative to the head, from the head to the TE;
//! 3. [`head_terms`]: Fossen's rigid body with added mass, and the applied
//!    forces on the head ([`HeadForces`](super::forces::HeadForces));
//! 4. [`tip_to_base`]: the composite inertia and wrench of links i..n about
//!    the head origin, with the applied forces on each link
//!    ([`LinkForces`](super::forces::LinkForces)), each joint's column of the
//!    head rows and its generalized force;
//! 5. [`mass_matrix_and_rhs`]: M and rhs from the head block and the
//!    composite sums, plus the servos' torques and rotor inertia.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use super::body::Body;
use super::forces::{HeadForce, HeadForces, HeadMotion, LinkForce, LinkForces, LinkMotion, Wrench};
use super::layout::{Layout, NH};
use super::references::joint_references;
use super::workspace::{LinkKinematics, Recorded, Workspace};
use crate::model::io::inputs::Inputs;
use crate::model::numerics::real::{Real, lit};
use crate::model::physics::head;
use crate::model::physics::kinematics;
use crate::model::physics::servo::{ServoState, servo_at};
use crate::model::physics::tail::JointDrive;

/// Builds M and rhs at state `y` for `inputs` (and the held servo
/// `command`, if any), in any scalar `S`; leaves theta, dtheta (actual),
/// references and servo states in the workspace.
pub(in crate::model) fn assemble<S: Real>(
    body: &Body,
    inputs: &Inputs<S>,
    command: Option<&[f64]>,
    y: &[S],
    ws: &mut Workspace<S>,
) {
    let p = &body.params;
    // The workspace is overwritten from here on: until this evaluation
    // succeeds, no memo may answer for it.
    ws.memo.invalidate();

    let eta = Vector6::from_column_slice(&y[Layout::ETA..Layout::ETA + 6]);
    let nu = if p.clamped {
        Vector6::zeros()
    } else {
        Vector6::from_column_slice(&y[Layout::NU..Layout::NU + 6])
    };
    let flow = if p.clamped {
        Vector3::new(lit(p.flow_speed), S::zero(), S::zero())
    } else {
        Vector3::zeros()
    };
    let mut nu_r = nu;
    nu_r[0] += flow[0];

    joint_angles(body, inputs, y, ws);
    link_kinematics(body, ws);
    let mut recorded = Recorded::default();
    let head = head_terms(body, inputs, &eta, &nu, &nu_r, ws, &mut recorded);
    let composite = tip_to_base(body, &nu, &flow, ws, &mut recorded);
    mass_matrix_and_rhs(body, inputs, &head, &composite, command, ws);

    recorded.last_link_direction = ws.links[body.tail.len() - 1].e;
    ws.recorded = recorded;
}

/// The joint references at the phase in y; the joints' actual angles and
/// rates, which with ideal servos are the references.
fn joint_angles<S: Real>(body: &Body, inputs: &Inputs<S>, y: &[S], ws: &mut Workspace<S>) {
    let n = body.tail.len();
    let layout = Layout { n };
    let phase = y[layout.phase()];
    // The references' rates drive only the joints of ideal servos (a
    // servo's loop reads the measured rate, a passive joint none).
    joint_references(body, inputs, phase, body.params.ideal_servo, ws);
    for i in 0..n {
        if body.params.ideal_servo && body.tail.links[i].is_servo() {
            ws.theta[i] = ws.theta_ref[i];
            // ws.dtheta already holds the reference rates.
        } else {
            ws.theta[i] = y[Layout::THETA + i];
            ws.dtheta[i] = y[layout.dtheta() + i];
        }
    }
}

/// Link kinematics, from the head to the TE: with beta_i = sum_{j<=i}
/// theta_j, the link direction e_i = -(cos beta_i, sin beta_i, 0) and
/// normal n_i = (sin beta_i, -cos beta_i, 0); p_{i+1} = p_i + L_i e_i, its
/// velocity relative to the head p_dot_{i+1} = p_dot_i + L_i Omega_i n_i and
/// bias acceleration p_ddot_{i+1} = p_ddot_i - L_i Omega_i^2 e_i, from the
/// tail root p_1 = (-a, 0, 0).
fn link_kinematics<S: Real>(body: &Body, ws: &mut Workspace<S>) {
    let mut beta = S::zero();
    let mut omega_rel = S::zero();
    let mut joint = Vector3::new(lit(-body.head.a), S::zero(), S::zero());
    let mut joint_dot = Vector3::zeros();
    let mut joint_ddot = Vector3::zeros();
    for i in 0..body.tail.len() {
        beta += ws.theta[i];
        omega_rel += ws.dtheta[i];
        let (s, c) = beta.sin_cos();
        let e = Vector3::new(-c, -s, S::zero());
        let nrm = Vector3::new(s, -c, S::zero());
        ws.links[i] = LinkKinematics {
            p: joint,
            p_dot: joint_dot,
            p_ddot_bias: joint_ddot,
            e,
            n: nrm,
            omega_rel,
        };
        let l = lit::<S>(body.tail.links[i].length);
        // p_{i+1} = p_i + L e_i; relative velocity and bias acceleration.
        joint += e * l;
        joint_dot += nrm * (omega_rel * l);
        joint_ddot -= e * (omega_rel * omega_rel * l);
    }
}

/// The head's block of M and of rhs.
struct HeadTerms<S> {
    /// M_RB + M_A (Fossen eq. 6.3).
    mass: Matrix6<S>,
    /// -C_RB(nu) nu - C_A(nu_r) nu_r + the applied forces on the head
    /// ([`HeadForces`]: tau_D(nu_r) - g(eta)).
    rhs: Vector6<S>,
}

/// Fossen's rigid body with added mass (Fossen 2021, eq. 6.3) and the
/// applied forces on the head ([`HeadForces`]); leaves the Euler angles'
/// sines and cosines in the workspace.
fn head_terms<S: Real>(
    body: &Body,
    inputs: &Inputs<S>,
    eta: &Vector6<S>,
    nu: &Vector6<S>,
    nu_r: &Vector6<S>,
    ws: &mut Workspace<S>,
    recorded: &mut Recorded<S>,
) -> HeadTerms<S> {
    let m_head = lit::<S>(body.head.mass) + inputs.ballast;
    let m_rb = head::rigid_body_mass(m_head, &body.head.r_g.map(lit), &body.head.inertia.map(lit));
    let m_a = body.head.added_mass.map(lit::<S>);
    let c_rb = head::coriolis_force(&m_rb, nu);
    let c_a = head::coriolis_force_symmetrised(&body.head.added_mass_symmetrised, nu_r);
    ws.euler = kinematics::EulerTrig::new(eta[3], eta[4], eta[5]);
    let mut rhs = -c_rb - c_a;
    let motion = HeadMotion {
        euler: &ws.euler,
        nu_r,
        mass: m_head,
    };
    HeadForces::add(body, &motion, &mut rhs, recorded);
    HeadTerms {
        mass: m_rb + m_a,
        rhs,
    }
}

/// The composite sums at the tail root, about the head origin O.
struct Composite<S> {
    /// Lambda^c_1 = sum_k X_k^T (Lambda_k + Lambda^A_k) X_k.
    inertia: Matrix6<S>,
    /// W^c_1 = sum_k X_k^T (W_k - B_k).
    wrench: Vector6<S>,
}

/// Composite inertia and wrench of links i..n about the head origin O (tip
/// to base): Lambda^c_i = sum_{k>=i} X_k^T Lambda_k X_k and W^c_i =
/// sum_{k>=i} X_k^T (W_k - B_k), with X_k the motion transform from O to
/// p_k (see [`LinkKinematics`] and the model's doc). On the way, column i of
/// the head rows of M goes to `ws.joint_force[i]` and joint i's row of rhs
/// to `ws.rhs`; the drag, the shed power and the trailing edge are recorded.
fn tip_to_base<S: Real>(
    body: &Body,
    nu: &Vector6<S>,
    flow: &Vector3<S>,
    ws: &mut Workspace<S>,
    recorded: &mut Recorded<S>,
) -> Composite<S> {
    let n = body.tail.len();
    let z = Vector3::z();
    let v0 = nu.fixed_rows::<3>(0).into_owned();
    let w0 = nu.fixed_rows::<3>(3).into_owned();
    let mut lambda_c = Matrix6::<S>::zeros();
    let mut wrench_c = Vector6::<S>::zeros();
    for i in (0..n).rev() {
        let k = ws.links[i];
        let link = body.tail.links[i];
        let am = body.tail.added_mass[i];
        let omega_i = w0 + z * k.omega_rel;
        // Spatial velocity of the joint and bias accelerations.
        let v_p = v0 + w0.cross(&k.p) + k.p_dot;
        let v_rel = v_p + flow;
        let a_bias = w0.cross(&v_p) + w0.cross(&k.p_dot) + k.p_ddot_bias;
        let alpha_bias = w0.cross(&(z * k.omega_rel));

        // Rigid link: uniform rod, centre c = (L/2) e from the joint.
        let rod = body.tail.rods[i];
        let mass = lit::<S>(link.mass);
        let cvec = k.e * lit::<S>(rod.half_length);
        let i_p = rod_inertia_about(mass, lit(rod.inertia), &k.e, &cvec);
        let f_rigid =
            (a_bias + alpha_bias.cross(&cvec) + omega_i.cross(&omega_i.cross(&cvec))) * mass;
        let t_rigid =
            i_p * alpha_bias + cvec.cross(&a_bias) * mass + omega_i.cross(&(i_p * omega_i));

        // Water carried by the link (Kirchhoff per link, relative velocity).
        let nn = k.n;
        let (f_added, t_added) = am.momentum_rate(&nn, &omega_i, &w0, &v_rel, &a_bias, &alpha_bias);

        // The applied forces on the link (the cross-flow drag along it,
        // Lighthill's reactive force at the trailing edge).
        let motion = LinkMotion {
            index: i,
            kinematics: &k,
            omega: omega_i,
            v_rel,
        };
        let applied = LinkForces::on(body, &motion, recorded).unwrap_or(Wrench {
            force: Vector3::zeros(),
            moment: Vector3::zeros(),
        });
        let (wrench_f, wrench_m) = (applied.force, applied.moment);

        // Link i's inertia about O. Rigid: M_RB of the rod with its CG at
        // p + c (Fossen eq. 3.44, parallel-axis theorem), equal to
        // X^T Lambda_rigid X. Added: the spatial inertia
        // [mu0 n n^T, mu1 n z^T; mu1 z n^T, mu2 z z^T] about p is
        // mu0 a a^T + mu1 (a b^T + b a^T) + mu2 b b^T with a = [n; 0],
        // b = [0; z]; X^T maps a to [n; p x n] and b to itself.
        add_planar_rod_mass(&mut lambda_c, mass, lit(rod.inertia), &k.e, &(k.p + cvec));
        add_planar_added_mass(&mut lambda_c, &am, &k.p, &nn);

        // Link i's applied minus bias wrench, moment moved from p to O:
        // X^T [f; m] = [f; m + p x f].
        let f_i = wrench_f - f_rigid - f_added;
        let m_i = wrench_m - t_rigid - t_added + k.p.cross(&f_i);
        wrench_c += Vector6::new(f_i.x, f_i.y, f_i.z, m_i.x, m_i.y, m_i.z);

        // Joint i's motion axis at O: s_i = [p_i x z; z] (a rotation
        // about z through p_i), so that J_k u = X_k (nu + sum_{i<=k}
        // s_i dtheta_i). Kane's sums then collapse to
        // M_{h,i} = Lambda^c_i s_i, M_{ij} = s_i^T Lambda^c_j s_j (i <= j)
        // and rhs_i = s_i^T W^c_i; column i of the head rows is kept
        // in `joint_force[i]`.
        let force = lambda_c.column(0) * k.p.y - lambda_c.column(1) * k.p.x + lambda_c.column(5);
        ws.joint_force[i] =
            Vector6::new(force[0], force[1], force[2], force[3], force[4], force[5]);
        ws.rhs[NH + i] = k.p.y * wrench_c[0] - k.p.x * wrench_c[1] + wrench_c[5];
    }
    Composite {
        inertia: lambda_c,
        wrench: wrench_c,
    }
}

/// The inertia matrix I_rod - m S(c)^2 of a uniform rod about its joint
/// (the parallel-axis theorem, Fossen 2021, eq. 3.37), the rod in the head's
/// x-y plane: direction `e` and centre `c` = (L/2) e with zero z components,
/// `inertia` = m L^2 / 12 its inertia about a transverse axis through the
/// centre, I_rod = inertia (I - e e^T). With e and c in the plane the
/// products with their z components vanish and I_rod - m S(c)^2 has five
/// non-zero entries:
///
/// ```text
/// [ inertia (1 - ex^2) + m cy^2,   -inertia ex ey - m cx cy,    0                         ]
/// [ -inertia ex ey - m cx cy,      inertia (1 - ey^2) + m cx^2, 0                         ]
/// [ 0,                             0,                           inertia + m (cx^2 + cy^2) ]
/// ```
fn rod_inertia_about<S: Real>(m: S, inertia: S, e: &Vector3<S>, c: &Vector3<S>) -> Matrix3<S> {
    let one = S::one();
    let xy = -(inertia * e.x * e.y) - m * c.x * c.y;
    Matrix3::new(
        inertia * (one - e.x * e.x) + m * c.y * c.y,
        xy,
        S::zero(),
        xy,
        inertia * (one - e.y * e.y) + m * c.x * c.x,
        S::zero(),
        S::zero(),
        S::zero(),
        inertia + m * (c.x * c.x + c.y * c.y),
    )
}

/// Adds to `lambda` the rigid-body mass matrix about the head origin of a
/// uniform rod in the head's x-y plane, of mass `m`, direction `e` and
/// centre `r` (Fossen 2021, eq. 3.44: [m I3, -m S(r); m S(r), I_rod - m
/// S(r)^2], `inertia` as for [`rod_inertia_about`]): the sixteen entries that
/// are not zero for e and r in the plane.
fn add_planar_rod_mass<S: Real>(
    lambda: &mut Matrix6<S>,
    m: S,
    inertia: S,
    e: &Vector3<S>,
    r: &Vector3<S>,
) {
    for d in 0..3 {
        lambda[(d, d)] += m;
    }
    // m S(r), r = (rx, ry, 0), and its transpose with the minus sign.
    let (mx, my) = (m * r.x, m * r.y);
    for (row, col, v) in [(0, 5, -my), (1, 5, mx), (2, 3, my), (2, 4, -mx)] {
        lambda[(row, col)] += v;
        lambda[(col, row)] += v;
    }
    let i_o = rod_inertia_about(m, inertia, e, r);
    lambda[(3, 3)] += i_o[(0, 0)];
    lambda[(3, 4)] += i_o[(0, 1)];
    lambda[(4, 3)] += i_o[(1, 0)];
    lambda[(4, 4)] += i_o[(1, 1)];
    lambda[(5, 5)] += i_o[(2, 2)];
}

/// Adds to `lambda` the added mass of the water a link carries, about the
/// head origin: the spatial inertia [mu0 n n^T, mu1 n z^T; mu1 z n^T, mu2 z
/// z^T] about the joint p is mu0 a a^T + mu1 (a b^T + b a^T) + mu2 b b^T with
/// a = [n; 0], b = [0; z], and the motion transform to the origin maps a
/// to [n; p x n] and b to itself. With p and n in the head's x-y plane, a =
/// (nx, ny, 0, 0, 0, (p x n)_z) and b = (0, 0, 0, 0, 0, 1): only the rows and
/// columns 0, 1 and 5 change.
fn add_planar_added_mass<S: Real>(
    lambda: &mut Matrix6<S>,
    am: &crate::model::physics::lighthill::LinkAddedMass,
    p: &Vector3<S>,
    n: &Vector3<S>,
) {
    let (mu0, mu1, mu2) = (lit::<S>(am.mu0), lit::<S>(am.mu1), lit::<S>(am.mu2));
    let a = [(0, n.x), (1, n.y), (5, p.x * n.y - p.y * n.x)];
    for &(r, ar) in &a {
        for &(c, ac) in &a {
            lambda[(r, c)] += mu0 * ar * ac;
        }
    }
    for &(r, ar) in &a {
        lambda[(r, 5)] += mu1 * ar;
        lambda[(5, r)] += mu1 * ar;
    }
    lambda[(5, 5)] += mu2;
}

/// M and rhs: the head block M_hh = M_RB + M_A + Lambda^c_1 with rhs_h =
/// rhs_head + W^c_1, the head-joint blocks M_{h,j} = Lambda^c_j s_j, the
/// joint-joint block M_ij = s_i . (Lambda^c_j s_j) for i <= j; then the
/// servos: their torques join the joints' rows of rhs and the reflected
/// rotor inertia the diagonal (a passive joint's spring and damper torque
/// joins rhs instead). Each servo is commanded with the held
/// `command` if there is one, else with the continuous reference.
fn mass_matrix_and_rhs<S: Real>(
    body: &Body,
    inputs: &Inputs<S>,
    head: &HeadTerms<S>,
    composite: &Composite<S>,
    command: Option<&[f64]>,
    ws: &mut Workspace<S>,
) {
    let p = &body.params;
    let n = body.tail.len();
    let dof = NH + n;
    let m_hh = head.mass + composite.inertia;
    ws.mass.fixed_view_mut::<NH, NH>(0, 0).copy_from(&m_hh);
    let rhs_h = head.rhs + composite.wrench;
    ws.rhs.fixed_rows_mut::<NH>(0).copy_from(&rhs_h);
    for j in 0..n {
        let f = ws.joint_force[j];
        ws.mass.fixed_view_mut::<NH, 1>(0, NH + j).copy_from(&f);
        ws.mass
            .fixed_view_mut::<1, NH>(NH + j, 0)
            .copy_from(&f.transpose());
        // s_i . F_j for i <= j.
        for i in 0..=j {
            let pi = ws.links[i].p;
            let m_ij = pi.y * f[0] - pi.x * f[1] + f[5];
            ws.mass[(NH + i, NH + j)] = m_ij;
            ws.mass[(NH + j, NH + i)] = m_ij;
        }
    }
    debug_assert_eq!(ws.mass.nrows(), dof);

    // Servos drive the joints; the reflected rotor inertia adds to M. A
    // passive joint's spring and damper act instead.
    let motor = p.servo.constants_at(inputs.servo_voltage);
    ws.supply = inputs.servo_voltage;
    for i in 0..n {
        if let JointDrive::Passive { stiffness, damping } = body.tail.links[i].drive {
            let torque = lit::<S>(-stiffness) * ws.theta[i] - lit::<S>(damping) * ws.dtheta[i];
            ws.servo[i] = ServoState {
                torque,
                shaft_power: torque * ws.dtheta[i],
                ..ServoState::default()
            };
            ws.rhs[NH + i] += torque;
            continue;
        }
        ws.mass[(NH + i, NH + i)] += lit::<S>(p.servo.rotor_inertia);
        if !p.ideal_servo {
            let theta_cmd = command.map_or(ws.theta_ref[i], |c| lit(c[i]));
            ws.theta_cmd[i] = theta_cmd;
            ws.servo[i] = servo_at(
                &p.servo,
                &motor,
                inputs.servo_voltage,
                theta_cmd,
                ws.theta[i],
                ws.dtheta[i],
            );
            ws.rhs[NH + i] += ws.servo[i].torque;
        }
    }
}
