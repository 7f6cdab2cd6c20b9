//! A passive joint in the tail (a torsional spring and damper, no servo:
//! `JointDrive::Passive`). With the head clamped in still water, the servo
//! joints held on a still reference (ideal servos) and no cross-flow drag,
//! the passive joint is the only moving coordinate, and its own inertia
//! M_pp (the link's mass and added mass about the joint, and the trailing
//! edge's virtual mass) does not depend on its angle: the motion is the
//! linear oscillator M_pp theta'' + c theta' + k theta = 0. Its period is
//! 2 pi sqrt(M_pp / k) / sqrt(1 - zeta^2), zeta = c / (2 sqrt(k M_pp)), and
//! successive maxima shrink by exp(-2 pi zeta / sqrt(1 - zeta^2)).

use fish::model::physics::tail::{JointDrive, Link};
use fish::model::{Fish, Inputs, Params};
use std::f64::consts::PI;

const STILL: Inputs = Inputs {
    tbf: 0.0,
    amplitude_scale: 0.0,
    ..Inputs::DEFAULT
};

/// The paper's tail with its last 5 cm on a passive joint of stiffness
/// `k` and damping `c`, released from 0.02 rad; returns the fish and M_pp.
fn released(k: f64, c: f64) -> (Fish, f64) {
    let p = Params {
        clamped: true,
        flow_speed: 0.0,
        ideal_servo: true,
        tail_drag_coefficient: 0.0,
        ..Params::DEFAULT
    };
    let links = [
        Link::servo(0.15, 0.15),
        Link::servo(0.10, 0.07),
        Link {
            length: 0.05,
            mass: 0.03,
            drive: JointDrive::Passive {
                stiffness: k,
                damping: c,
            },
        },
    ];
    let mut fish = Fish::with_links(p, &links).expect("a valid tail");
    fish.place_tail_on_reference(&STILL).expect("the reference");
    let mut y = fish.state().to_vec();
    y[12 + 2] = 0.02; // theta_3: the state is [eta, nu, theta, dtheta, phase]
    fish.set_state(&y, &STILL).expect("a valid state");
    let m = fish.mass_matrix(&STILL).expect("the mass matrix");
    (fish, m[(8, 8)])
}

/// theta_3 every `dt` for `duration` seconds.
fn swing(fish: &mut Fish, dt: f64, duration: f64) -> Vec<f64> {
    let steps = (duration / dt).round() as usize;
    (0..steps)
        .map(|_| {
            fish.advance(&STILL, dt).expect("the passive tail swings");
            fish.outputs().joints[2].theta
        })
        .collect()
}

#[test]
fn a_passive_joint_swings_at_the_spring_frequency_on_its_own_inertia() {
    // Downward zero crossings, linearly interpolated between 0.1 ms
    // samples: the interpolation's error is O((omega dt)^2 / 8) ~ 1e-7 of a
    // step, RK4's phase error O((omega dt)^4) per step; 1e-6 of the period
    // leaves a wide margin.
    let k = 0.01;
    let (mut fish, m_pp) = released(k, 0.0);
    let expected = 2.0 * PI * (m_pp / k).sqrt();
    let dt = 1e-4;
    let theta = swing(&mut fish, dt, 10.0 * expected);
    let crossings: Vec<f64> = theta
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0] > 0.0 && w[1] <= 0.0)
        .map(|(i, w)| dt * (i as f64 + 1.0 + w[0] / (w[0] - w[1])))
        .collect();
    assert!(crossings.len() >= 9, "{} crossings", crossings.len());
    let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    assert!(
        (period / expected - 1.0).abs() < 1e-6,
        "period {period} s against 2 pi sqrt(M_pp / k) = {expected} s"
    );
}

#[test]
fn a_damped_passive_joint_decays_by_the_logarithmic_decrement() {
    // zeta = 0.05: successive maxima in the ratio exp(-2 pi zeta /
    // sqrt(1 - zeta^2)) = 0.7304. The sampled maxima miss the true ones by
    // O((omega dt)^2 / 2) ~ 5e-7 relative; 1e-4 on the ratio is ample.
    let (k, zeta) = (0.01, 0.05);
    let m_pp = released(k, 0.0).1;
    let c = 2.0 * zeta * (k * m_pp).sqrt();
    let (mut fish, _) = released(k, c);
    let period = 2.0 * PI * (m_pp / k).sqrt() / (1.0 - zeta * zeta).sqrt();
    let theta = swing(&mut fish, 1e-4, 4.0 * period);
    let maxima: Vec<f64> = theta
        .windows(3)
        .filter(|w| w[1] > w[0] && w[1] >= w[2] && w[1] > 0.0)
        .map(|w| w[1])
        .collect();
    assert!(maxima.len() >= 3, "{maxima:?}");
    let expected = (-2.0 * PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
    for pair in maxima.windows(2) {
        let ratio = pair[1] / pair[0];
        assert!(
            (ratio - expected).abs() < 1e-4,
            "maxima ratio {ratio} against {expected}"
        );
    }
}

#[test]
fn a_passive_joint_with_negative_stiffness_is_refused() {
    let links = [
        Link::servo(0.15, 0.15),
        Link {
            length: 0.15,
            mass: 0.1,
            drive: JointDrive::Passive {
                stiffness: -1.0,
                damping: 0.0,
            },
        },
    ];
    let err = Fish::with_links(Params::DEFAULT, &links).expect_err("refused");
    assert!(err.to_string().contains("stiffness"), "{err}");
}
