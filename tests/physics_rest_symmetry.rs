//! Rest and symmetry of the free-swimming fish.
//!
//! - Zero amplitude with W = B keeps the fish exactly at rest.
//! - With the CG on the body axis, planar tail motion keeps z, roll and pitch
//!   at zero; at the default CG offset (below the CB) roll and pitch stay
//!   small (the depth: tests/physics_depth.rs).
//! - Shifting the wave phase by pi mirrors the motion in the fish's xz plane.
//!
//! The runs are 10 s of model time (40 s for the CG-offset test) in
//! release; in debug builds they are shortened to 2 s (the properties hold
//! at any time) and the 40 s runs are skipped:
//! `cargo test --release --test physics_rest_symmetry` runs everything.

mod common;

use common::{PITCH, ROLL, X, Y, YAW, Z, fish, max_abs, model_time, phase_index, sample};
use fish::model::physics::tail::Link;
use fish::model::{Fish, Inputs, Params};
use fish::table::Setup;
use std::f64::consts::PI;

#[test]
fn zero_amplitude_keeps_the_neutrally_buoyant_fish_at_rest() {
    // h = 0 gives zero joint references; W = B with the CG below the CB is
    // an equilibrium, and the zero state is a fixed point of the ODE, so
    // every component stays zero (to rounding: 1e-12) for 10 s (2 s in
    // debug). The phase alone advances, at exactly 2 pi f.
    let t_end = model_time(10.0, 2.0);
    for ideal_servo in [false, true] {
        let params = Params {
            ideal_servo,
            ..Params::DEFAULT
        };
        let inputs = Inputs {
            amplitude_scale: 0.0,
            ..Inputs::DEFAULT
        };
        let mut f = fish(params);
        f.advance(&inputs, t_end).expect("finite");
        let n = f.links();
        let y = f.state();
        let worst = max_abs(y[..phase_index(n)].iter().copied());
        let phase = y[phase_index(n)];
        eprintln!("ideal_servo {ideal_servo}: max |y| = {worst:e}, phase {phase}");
        assert!(
            worst < 1e-12,
            "ideal_servo {ideal_servo}: max |y| = {worst:e}"
        );
        let expected = 2.0 * PI * inputs.tbf * t_end;
        assert!(
            (phase - expected).abs() < 1e-9,
            "phase {phase}, expected {expected}"
        );
        let o = f.outputs();
        assert!(o.speed.abs() < 1e-12 && o.thrust().abs() < 1e-12);
    }
}

#[test]
fn cg_on_the_axis_keeps_planar_swimming_planar() {
    // With r_g = r_b = 0 and W = B every force of the model lies in the
    // head's xy plane and every moment about z; the out-of-plane equations
    // then have the zero solution, so z, roll and pitch stay zero (1e-9
    // allows for rounding accumulated over 10 000 steps; 2 s in debug).
    let params = Params {
        cg_depth: 0.0,
        ..Params::DEFAULT
    };
    let mut f = fish(params);
    let out = sample(&mut f, &Inputs::DEFAULT, model_time(10.0, 2.0), 0.01);
    let z = max_abs(out.iter().map(|o| o.eta[Z]));
    let roll = max_abs(out.iter().map(|o| o.eta[ROLL]));
    let pitch = max_abs(out.iter().map(|o| o.eta[PITCH]));
    let wpq = max_abs(out.iter().flat_map(|o| [o.nu[2], o.nu[3], o.nu[4]]));
    let x = f.outputs().eta[X];
    eprintln!(
        "cg_depth 0: max |z| {z:e}, |roll| {roll:e}, |pitch| {pitch:e}, |w,p,q| {wpq:e}; x = {x:.4} m"
    );
    // The fish must actually be swimming for the test to mean anything
    // (0.63 m in 10 s; more than 1 cm in 2 s).
    assert!(x.abs() > 0.01, "x = {x}");
    assert!(z < 1e-9 && roll < 1e-9 && pitch < 1e-9 && wpq < 1e-9);
}

/// Roll natural frequency of the head, sqrt(W BG / I_x) / (2 pi) [Hz]
/// (notes: small-angle restoring moment W BG; a spheroid has no added
/// inertia in roll). I_x about CO = (2/5) m b^2 + m BG^2.
fn roll_natural_frequency(f: &Fish) -> f64 {
    let p = f.params();
    let (_, b) = f.head_semi_axes();
    let m = p.body_mass - p.link1_mass - p.link2_mass;
    let i_x = 0.4 * m * b * b + m * p.cg_depth * p.cg_depth;
    (m * p.gravity * p.cg_depth / i_x).sqrt() / (2.0 * PI)
}

#[test]
#[cfg_attr(debug_assertions, ignore = "40 s of swimming: run with --release")]
fn default_cg_offset_keeps_roll_and_pitch_small() {
    let params = Params::DEFAULT;
    let inputs = Inputs::DEFAULT;
    let mut f = fish(params);
    let out = sample(&mut f, &inputs, 40.0, 0.01);
    let roll = max_abs(out.iter().map(|o| o.eta[ROLL]));
    let pitch = max_abs(out.iter().map(|o| o.eta[PITCH]));
    let x = f.outputs().eta[X];
    // The side force of swimming, after the first second: from joints at
    // zero the Kp = 200 V/rad servos saturate and slam the tail onto its
    // reference, a side-force spike of 2.55 N within the first 0.2 s (the
    // swimming maximum after 1 s is 0.36 N). That spike is a short impulse,
    // not a forcing at the tail-beat frequency, so the amplified estimate
    // below does not apply to it (the roll it causes is in `roll`).
    let side = max_abs(out[100..].iter().map(|o| o.side_force()));
    let fn_roll = roll_natural_frequency(&f);
    // Estimate of the roll: the lateral forces act in the body's xy plane
    // (through the CB) but the head's inertia, m_h a_y, acts at the CG a
    // distance BG below, so the heeling moment is at most of the order of
    // F_side BG against the restoring W BG: phi ~ F_side / W, amplified by
    // 1 / |1 - (f / f_n)^2| (forcing at f below the roll frequency f_n).
    let p = f.params();
    let w = (p.body_mass - p.link1_mass - p.link2_mass) * p.gravity;
    let amplification = 1.0 / (1.0 - (inputs.tbf / fn_roll).powi(2)).abs();
    let estimate = side / w * amplification;
    eprintln!(
        "default CG: max |roll| {roll:.4e} rad, |pitch| {pitch:.4e} rad; x(40 s) {x:.3} m; \
         max side force {side:.4} N, roll f_n {fn_roll:.3} Hz, estimate (F/W) amplification = {estimate:.4e} rad"
    );
    // The fish swims (so the side forces are those of swimming). Expected
    // distance from rest: surge (m + A11) du/dt = T - k u^2 with T = k U^2
    // gives u = U tanh(t / tau), x(t) = U tau ln cosh(t / tau), tau =
    // (m + A11) / (k U). With the data-sheet servo the steady speed at the
    // defaults is U = 0.146 m/s (tests/physics_depth.rs; docs/MODEL.md
    // section 13), m + A11 = 4.5 + 0.110 * 4.25 = 4.97 kg (Lamb's k1 at
    // a/b = 3.24), k = (1/2) rho Cd pi b^2 = 2.54 kg/m: tau = 13.4 s and
    // x(40 s) = 4.48 m (measured 4.58 m). Asserted: more than 4 m (the old
    // "> 5 m" was set for the Kp 40 V/rad servo's faster 1 Hz swimming).
    assert!(x.abs() > 4.0, "x = {x}");
    // Bound: 0.05 rad (2.9 degrees), 1.5 times the estimate with the Kp
    // 40 V/rad servo (0.032 rad) and 2.6 times it with the data-sheet servo
    // (0.36 N / 41.7 N * 2.25 = 0.019 rad), and the estimate itself must
    // stay below it.
    assert!(estimate < 0.05, "the estimate {estimate} exceeds the bound");
    assert!(roll < 0.05, "max |roll| = {roll}");
    // Pitch: the tail's forces and moments about CO have no pitching part
    // (they lie in the xy plane); pitch comes from second-order terms (the
    // Munk moment of a small heave velocity against W BG). Same bound.
    assert!(pitch < 0.05, "max |pitch| = {pitch}");
}

// The depth at the default CG offset: tests/physics_depth.rs. A neutrally
// buoyant body has no depth-restoring force, and the roll at the tail-beat
// frequency gives the tail's lateral forces a mean vertical component
// (about 2e-4 N upward at the defaults, the weight of 22 mg); the tests
// there show that the slow rise is that force (momentum balance, step
// independence, second-order mechanism) and bound it.

/// Runs two fish for `duration`, the second with its wave phase shifted by
/// pi, both from the same tail configuration (see the callers), sampling
/// every 0.01 s; returns the two sample series.
fn mirrored_pair(
    params: Params,
    links: &[Link],
    on_reference: bool,
    duration: f64,
) -> (Vec<fish::model::Outputs>, Vec<fish::model::Outputs>) {
    let inputs = Inputs::DEFAULT;
    let mut a = Fish::with_links(params, links).expect("valid tail");
    let mut b = a.clone();
    let n = b.links();
    let mut y = b.state().to_vec();
    y[phase_index(n)] = PI;
    b.set_state(&y, &inputs).expect("valid state");
    if on_reference {
        a.place_tail_on_reference(&inputs).expect("valid");
        b.place_tail_on_reference(&inputs).expect("valid");
    }
    let sa = sample(&mut a, &inputs, duration, 0.01);
    let sb = sample(&mut b, &inputs, duration, 0.01);
    (sa, sb)
}

/// Mirror image in the xz plane: y, roll, yaw, side force change sign; x,
/// z, pitch and thrust do not. Returns the largest deviations (odd, even).
fn mirror_errors(a: &[fish::model::Outputs], b: &[fish::model::Outputs]) -> (f64, f64) {
    let mut odd: f64 = 0.0;
    let mut even: f64 = 0.0;
    for (oa, ob) in a.iter().zip(b) {
        for k in [Y, ROLL, YAW] {
            odd = odd.max((oa.eta[k] + ob.eta[k]).abs());
        }
        odd = odd.max((oa.side_force() + ob.side_force()).abs());
        odd = odd.max((oa.yaw_moment() + ob.yaw_moment()).abs());
        for k in [X, Z, PITCH] {
            even = even.max((oa.eta[k] - ob.eta[k]).abs());
        }
        even = even.max((oa.thrust() - ob.thrust()).abs());
    }
    (odd, even)
}

#[test]
fn phase_shift_of_pi_mirrors_the_motion_from_rest() {
    // From the straight tail (its own mirror image), h -> -h: the mirrored
    // fish is a solution, and the ODE's solution is unique. The two runs
    // differ only by rounding (sin(s - pi) vs -sin(s)), amplified by the
    // dynamics over 10 s (2 s in debug); 1e-9 absolute (m, rad, N, N m).
    let p = Params::DEFAULT;
    let (a, b) = mirrored_pair(p, &Link::two_link_tail(&p), false, model_time(10.0, 2.0));
    let (odd, even) = mirror_errors(&a, &b);
    let last = a.last().expect("samples");
    eprintln!(
        "from rest: odd error {odd:.2e}, even error {even:.2e}; at the end x {:.4} y {:.4e} yaw {:.4e}, max |side| {:.3}",
        last.eta[X],
        last.eta[Y],
        last.eta[YAW],
        max_abs(a.iter().map(|o| o.side_force()))
    );
    // Not trivially symmetric: the fish swims and sways.
    assert!(last.eta[X].abs() > 0.01);
    assert!(max_abs(a.iter().map(|o| o.eta[Y])) > 1e-4);
    assert!(max_abs(a.iter().map(|o| o.side_force())) > 0.1);
    assert!(odd < 1e-9 && even < 1e-9, "odd {odd:e}, even {even:e}");
}

#[test]
fn phase_shift_of_pi_mirrors_the_motion_with_ideal_servos_on_reference() {
    // With ideal servos both tails start on their (mirrored) references.
    let params = Params {
        ideal_servo: true,
        ..Params::DEFAULT
    };
    let (a, b) = mirrored_pair(
        params,
        &Link::two_link_tail(&params),
        true,
        model_time(10.0, 2.0),
    );
    let (odd, even) = mirror_errors(&a, &b);
    // The runs must not be trivially symmetric: y, yaw and side force of
    // one run are far from zero at some time.
    let y_amp = max_abs(a.iter().map(|o| o.eta[Y]));
    let side_amp = max_abs(a.iter().map(|o| o.side_force()));
    eprintln!(
        "ideal, on reference: odd error {odd:.2e}, even error {even:.2e}; max |y| {y_amp:.3e}, max |side| {side_amp:.3}"
    );
    assert!(y_amp > 1e-3 && side_amp > 0.1);
    assert!(odd < 1e-9 && even < 1e-9, "odd {odd:e}, even {even:e}");
}

#[test]
fn phase_shift_of_pi_mirrors_the_motion_for_tails_of_one_three_and_four_links() {
    // The same mirror, bound and argument for the tails of the archives
    // fish1links, fish3links and fish4links (their default links, as the
    // FMU builds them), free swimming from rest with the servo model.
    fn check<const N: usize>() {
        let links = Setup::<N>::DEFAULT.links();
        let (a, b) = mirrored_pair(Params::DEFAULT, &links, false, model_time(10.0, 2.0));
        let (odd, even) = mirror_errors(&a, &b);
        let y_amp = max_abs(a.iter().map(|o| o.eta[Y]));
        let side_amp = max_abs(a.iter().map(|o| o.side_force()));
        eprintln!(
            "{N} links: odd error {odd:.2e}, even error {even:.2e}; max |y| {y_amp:.3e}, max |side| {side_amp:.3}"
        );
        assert!(
            y_amp > 1e-4 && side_amp > 0.05,
            "{N} links: y {y_amp}, side {side_amp}"
        );
        assert!(
            odd < 1e-9 && even < 1e-9,
            "{N} links: odd {odd:e}, even {even:e}"
        );
    }
    check::<1>();
    check::<3>();
    check::<4>();
}
