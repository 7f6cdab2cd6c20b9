//! The servo command as a hobby servo receives it: sampled every T_u and
//! held (zero-order hold).
//!
//! A hobby servo reads its position command from a pulse of 1 to 2 ms
//! repeated every 20 ms (50 Hz); it can act on a new command only when a
//! pulse arrives. With the update period T_u
//! ([`ServoParams::command_period`](crate::model::physics::servo::ServoParams::command_period))
//! and the update instants `t_k = t_0 + k T_u` (t_0 the start time, the
//! fish's grid origin), the command each servo sees is
//!
//! ```text
//! theta_cmd(t) = theta_ref(t_k)      for t_k <= t < t_{k+1}
//! ```
//!
//! (the zero-order hold, e.g. Franklin, Powell and Workman, *Digital Control
//! of Dynamic Systems*, 3rd ed., sec. 4.3.1), with `theta_ref(t_k)` the
//! joint reference at the phase and inputs of t_k. Held, the command has no
//! rate between updates; the servo's derivative term acts on the measured
//! joint rate only ([`servo`](crate::model::physics::servo::servo)), so nothing else
//! changes. Averaged over a frame the hold lags the reference by T_u / 2, a
//! phase lag of `360 f T_u / 2` degrees at TBF f (3.6 deg at 1 Hz, 7.2 deg at
//! 2 Hz for T_u = 20 ms).
//!
//! **Integration.** The held command jumps at each t_k, so the right-hand
//! side is discontinuous there. The fish therefore ends an integration
//! segment at every update instant and samples the new command only then
//! ([`Fish::advance_interpolated`](super::Fish::advance_interpolated)):
//! no RK4 or Dormand-Prince step straddles an instant, and each step sees
//! a smooth right-hand side. With RK4, instants that fall on the internal
//! step's grid (T_u a multiple of `internal_step`, the default 1 ms grid
//! and T_u = 20 ms or 10 ms) add no step; other periods add one partial step
//! per instant. The adaptive integrator restarts its step control at each
//! instant. An update instant within [`SNAP`] of the end of a call counts as
//! that end (a master's accumulated times, 0.1 + 0.2, do not leave a sliver
//! segment).

/// Relative tolerance (in units of T_u) within which a time counts as an
/// update instant, plus a few ulps of the time (as the RK4 grid does).
pub const SNAP: f64 = 1e-9;

/// The held command: the index k of the last update instant t_k taken and
/// the joint references sampled there.
#[derive(Debug, Clone, PartialEq)]
pub struct CommandHold {
    /// Index k of the update instant t_k = t_0 + k T_u of the sample.
    pub index: i64,
    /// The joint references at t_k \[rad\], one per joint.
    pub references: Vec<f64>,
}

/// The update instant t_k = t_0 + k T_u \[s\] (computed from k, never by
/// accumulation).
pub fn instant(origin: f64, period: f64, k: i64) -> f64 {
    origin + k as f64 * period
}

/// The time tolerance at `t` for a period T_u: [`SNAP`] T_u plus four ulps.
pub fn tolerance(period: f64, t: f64) -> f64 {
    SNAP * period + 4.0 * f64::EPSILON * t.abs()
}

/// Index of the last update instant at or before `t` (an instant within
/// [`tolerance`] after `t` counts as reached). `period` > 0 and finite.
pub fn last_index(origin: f64, period: f64, t: f64) -> i64 {
    let tol = tolerance(period, t);
    // The float estimate is off by at most one either way; bounded loops.
    let mut k = ((t - origin) / period).floor() as i64;
    for _ in 0..4 {
        if instant(origin, period, k.saturating_add(1)) <= t + tol {
            k = k.saturating_add(1);
        } else {
            break;
        }
    }
    for _ in 0..4 {
        if instant(origin, period, k) > t + tol {
            k = k.saturating_sub(1);
        } else {
            break;
        }
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Fish, Inputs, Params};

    /// The defaults at TBF 2 Hz with the servo command updated every `tu`.
    fn fish(tu: f64, tolerance: f64) -> Fish {
        let mut p = Params::DEFAULT;
        p.servo.command_period = tu;
        p.tolerance = tolerance;
        Fish::new(p).unwrap()
    }

    const INPUTS: Inputs = Inputs {
        tbf: 2.0,
        ..Inputs::DEFAULT
    };

    #[test]
    fn the_last_index_snaps_to_instants_and_floors_between_them() {
        let (t0, tu) = (0.5, 0.02);
        assert_eq!(last_index(t0, tu, 0.5), 0);
        assert_eq!(last_index(t0, tu, 0.519), 0);
        // 0.5 + 0.02 computed otherwise: within the tolerance of t_1.
        assert_eq!(last_index(t0, tu, 0.1 + 0.2 + 0.22), 1);
        assert_eq!(last_index(t0, tu, 0.52 - 1e-13), 1);
        assert_eq!(last_index(t0, tu, 0.52 - 1e-6), 0);
        assert_eq!(last_index(t0, tu, 10.5), 500);
        assert_eq!(last_index(t0, tu, 0.49), -1);
    }

    #[test]
    fn the_held_command_is_piecewise_constant_and_the_reference_at_the_instants() {
        // T_u = 20 ms, communication steps of 5 ms: the held command changes
        // only at t_k = k T_u, where it is the continuous reference (the
        // fitted wave at the state's phase) bit for bit, and between them it
        // is the value of the last instant. The servos are driven by it.
        let mut f = fish(0.02, 0.0);
        let p = *f.params();
        let mut last: Option<Vec<f64>> = None;
        for step in 1..=80 {
            f.advance(&INPUTS, 0.005).unwrap();
            let hold = f.command().unwrap().clone();
            let o = f.outputs();
            if last.is_none() {
                // The first advance samples the command at t_0.
                assert_eq!(hold.index, 0);
            }
            if step % 4 == 0 {
                assert_eq!(hold.index, step / 4);
                for (i, r) in hold.references.iter().enumerate() {
                    assert_eq!(
                        r.to_bits(),
                        o.joints[i].theta_ref.to_bits(),
                        "t_{}",
                        hold.index
                    );
                }
                if let Some(prev) = &last {
                    assert_ne!(prev, &hold.references, "the command moves at 2 Hz");
                }
            } else if let Some(prev) = &last {
                assert_eq!(&hold.references, prev, "step {step}");
                // Between instants the continuous reference has moved on.
                assert_ne!(hold.references[1], o.joints[1].theta_ref);
            }
            // The servo's voltage is that of the held command.
            for (i, j) in o.joints.iter().enumerate() {
                let expect = crate::model::physics::servo::servo(
                    &p.servo,
                    INPUTS.servo_voltage,
                    hold.references[i],
                    j.theta,
                    j.dtheta,
                );
                assert_eq!(j.servo.voltage.to_bits(), expect.voltage.to_bits());
            }
            last = Some(hold.references);
        }
    }

    #[test]
    fn rk4_steps_on_the_grid_do_not_depend_on_the_communication_steps() {
        // T_u = 20 ms is a multiple of the 1 ms grid: the instants are grid
        // points, so one 0.3 s advance and 60 of 5 ms take the same steps
        // (bit for bit), as without the hold.
        let mut a = fish(0.02, 0.0);
        let mut b = fish(0.02, 0.0);
        a.advance(&INPUTS, 0.3).unwrap();
        for _ in 0..60 {
            b.advance(&INPUTS, 0.005).unwrap();
        }
        assert_eq!(a.state(), b.state());
        assert_eq!(a.command(), b.command());
    }

    #[test]
    fn the_adaptive_integrator_stops_at_the_instants_and_agrees_with_rk4() {
        // Both integrators end their steps at the instants, so each
        // integrates a smooth right-hand side and takes the same samples:
        // after 1 s they agree to the accuracy of RK4 at 1 ms (about 1e-4
        // relative, physics notes). A period off the 1 ms grid (7.5 ms)
        // takes partial RK4 steps.
        for tu in [0.02, 0.0075] {
            let mut rk = fish(tu, 0.0);
            let mut dp = fish(tu, 1e-8);
            rk.advance(&INPUTS, 1.0).unwrap();
            dp.advance(&INPUTS, 1.0).unwrap();
            assert_eq!(rk.command().unwrap().index, dp.command().unwrap().index);
            let (x_rk, x_dp) = (rk.outputs().eta[0], dp.outputs().eta[0]);
            let (u_rk, u_dp) = (rk.outputs().nu[0], dp.outputs().nu[0]);
            let th_rk = rk.outputs().joints[1].theta;
            let th_dp = dp.outputs().joints[1].theta;
            assert!(
                (x_rk - x_dp).abs() < 1e-6,
                "T_u {tu}: x {x_rk} against {x_dp}"
            );
            assert!(
                (u_rk - u_dp).abs() < 1e-5,
                "T_u {tu}: u {u_rk} against {u_dp}"
            );
            assert!(
                (th_rk - th_dp).abs() < 1e-5,
                "T_u {tu}: theta_2 {th_rk} against {th_dp}"
            );
        }
    }

    #[test]
    fn a_zero_period_and_ideal_servos_leave_the_command_continuous() {
        let mut f = fish(0.0, 0.0);
        f.advance(&INPUTS, 0.05).unwrap();
        assert!(f.command().is_none());
        let mut p = Params::DEFAULT;
        p.servo.command_period = 0.02;
        p.ideal_servo = true;
        let mut g = Fish::new(p).unwrap();
        let mut q = Params::DEFAULT;
        q.ideal_servo = true;
        let mut h = Fish::new(q).unwrap();
        g.advance(&INPUTS, 0.05).unwrap();
        h.advance(&INPUTS, 0.05).unwrap();
        assert!(g.command().is_none());
        assert_eq!(g.state(), h.state());
    }
}
