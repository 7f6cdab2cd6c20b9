//! The outputs at the end of an evaluation: what needs the solved
//! accelerations (the reactive force of the water the links carry, the
//! torques of ideal servos, the powers), and what the assembly recorded.

use nalgebra::{Vector3, Vector6};

use super::body::Body;
use super::layout::NH;
use super::workspace::Workspace;
use crate::model::io::outputs::{JointOutput, Outputs};
use crate::model::numerics::real::{Real, lit};
use crate::model::physics::kinematics;
use crate::model::physics::servo::ServoState;

pub(in crate::model) fn record_outputs<S: Real>(
    body: &Body,
    ws: &Workspace<S>,
    t: f64,
    y: &[S],
    rec: &mut Outputs<S>,
) {
    let r = &ws.recorded;
    rec.reactive = r.reactive;
    rec.drag = r.drag;
    rec.drag_power = r.drag_power;
    rec.shed_power = r.shed_power;
    rec.tail_tip = r.tail_tip;
    rec.tail_tip_velocity = r.tail_tip_velocity;
    rec.last_link_direction = r.last_link_direction;
    let p = &body.params;
    let n = body.tail.len();
    let z = Vector3::z();
    let eta = Vector6::from_column_slice(&y[0..6]);
    let nu = if p.clamped {
        Vector6::zeros()
    } else {
        Vector6::from_column_slice(&y[6..12])
    };
    let flow = if p.clamped {
        Vector3::new(lit(p.flow_speed), S::zero(), S::zero())
    } else {
        Vector3::zeros()
    };
    let v0 = nu.fixed_rows::<3>(0).into_owned();
    let w0 = nu.fixed_rows::<3>(3).into_owned();
    let a0 = Vector3::new(ws.udot[0], ws.udot[1], ws.udot[2]);
    let alpha0 = Vector3::new(ws.udot[3], ws.udot[4], ws.udot[5]);

    // Reactive force of the water carried by each link: -dP/dt and -dH/dt.
    let mut omega_dot_rel = S::zero();
    for i in 0..n {
        let k = ws.links[i];
        let am = body.tail.added_mass[i];
        omega_dot_rel += ws.udot[NH + i];
        let omega_i = w0 + z * k.omega_rel;
        let v_p = v0 + w0.cross(&k.p) + k.p_dot;
        let v_rel = v_p + flow;
        // Acceleration of p_i: J_i u_dot + bias.
        let mut a_p = a0 + alpha0.cross(&k.p) + w0.cross(&v_p) + w0.cross(&k.p_dot) + k.p_ddot_bias;
        for j in 0..i {
            let d = k.p - ws.links[j].p;
            a_p += z.cross(&d) * ws.udot[NH + j];
        }
        let alpha_i = alpha0 + z * omega_dot_rel + w0.cross(&(z * k.omega_rel));
        let (dp, dh) = am.momentum_rate(&k.n, &omega_i, &w0, &v_rel, &a_p, &alpha_i);
        let f = -dp;
        let m_co = k.p.cross(&f) - dh;
        rec.reactive += Vector6::new(f.x, f.y, f.z, m_co.x, m_co.y, m_co.z);
    }

    // Joints: torques (the ones needed, with ideal servos) and powers.
    let mut shaft = S::zero();
    let mut electrical = S::zero();
    for i in 0..n {
        let servo = if p.ideal_servo && body.tail.links[i].is_servo() {
            // tau = M_row u_dot - rhs_row of the joint, before elimination.
            let row = NH + i;
            let mut tau = -ws.prescribed_rhs[row];
            for c in 0..(NH + n) {
                tau += ws.prescribed_mass[(row, c)] * ws.udot[c];
            }
            ServoState {
                torque: tau,
                shaft_power: tau * ws.dtheta[i],
                ..ServoState::default()
            }
        } else {
            ws.servo[i]
        };
        shaft += servo.shaft_power;
        electrical += servo.electrical_power;
        rec.joints[i] = JointOutput {
            theta: ws.theta[i],
            dtheta: ws.dtheta[i],
            theta_ref: ws.theta_ref[i],
            servo,
        };
    }
    rec.shaft_power = shaft;
    rec.electrical_power = electrical;
    rec.eta = eta;
    rec.nu = nu;
    let horizontal = if p.clamped {
        S::zero()
    } else {
        let r = kinematics::rzyx_of(&ws.euler) * v0;
        (r.x * r.x + r.y * r.y).sqrt()
    };
    rec.speed = horizontal;
    rec.time = t;
}
