//! Depth of the free-swimming fish at the default CG offset (docs/MODEL.md,
//! Section 8, "Depth at the default CG offset").
//!
//! At zero ballast W = B, so nothing holds the fish at a depth. With the CG
//! below the CB the head rolls at the tail-beat frequency, and the tail's
//! lateral forces that are not potential-flow added mass (Lighthill's
//! trailing-edge force and the cross-flow drag), which act in the head's xy
//! plane, get the earth-vertical component cos(theta) sin(phi) Y. Its mean
//! over a cycle, second order in the amplitudes of roll and side force, is
//! what the fish's vertical momentum (body and water) gains: at the
//! defaults about -2e-4 N (upward, the weight of 22 mg). These tests show
//! that the slow rise is that force, and not a numerical or a modelling
//! artefact:
//! - the depth after 40 s is independent of `internal_step` (RK4's fourth
//!   order convergence);
//! - the vertical momentum of the fish and its water changes exactly by the
//!   impulse of the external forces, recomputed here from the outputs and
//!   the public force laws (no spurious internal force);
//! - the mean external vertical force is the roll-correlated side force and
//!   equals the product of the first harmonics of roll and side force; the
//!   heave it drives accelerates the added mass m + k2 m_f;
//! - it falls faster than the amplitude squared (its bound, the product of
//!   roll and side-force amplitudes, as the cube in free swimming);
//! - the rise is bounded by a terminal climb of 2 % of the distance swum,
//!   and a ballast of 22 mg (what a robot trims with) cancels it.
//!
//! (With the CG on the body axis the fish stays exactly planar:
//! `physics_rest_symmetry::cg_on_the_axis_keeps_planar_swimming_planar`.)
//!
//! Every test swims tens of seconds: they run in release builds,
//! `cargo test --release --test physics_depth` (about 5 s in all).

mod common;

use common::{PITCH, ROLL, YAW, Z, fish, phase_index};
use fish::model::physics::drag::{HeadDrag, cross_flow_per_length, head_drag};
use fish::model::physics::head::spheroid_added_mass;
use fish::model::physics::kinematics::rzyx;
use fish::model::physics::lighthill::{
    LinkAddedMass, trailing_edge_force, virtual_mass_per_length,
};
use fish::model::{Fish, Inputs, Outputs, Params};
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Sampling interval of the force series \[s\]: 1000 samples per cycle at
/// the default 1 Hz.
const DT: f64 = 0.001;

/// The external (not potential-flow) forces on the fish and the momentum of
/// the fish and of the water it carries, at one instant, recomputed from the
/// outputs with the model's public force laws (docs/MODEL.md, Sections 5-7).
#[derive(Debug, Clone, Copy)]
struct Balance {
    /// Head-frame force of the head's resistive drag \[N\].
    head_drag: Vector3<f64>,
    /// Head-frame cross-flow drag of all links \[N\].
    tail_drag: Vector3<f64>,
    /// Head-frame Lighthill trailing-edge force \[N\].
    te: Vector3<f64>,
    /// Momentum of the head, the links and the water they carry (the head's
    /// M_A, Lighthill's m w n along the links), head frame \[N s\].
    impulse: Vector3<f64>,
    /// Third row of J1 = Rzyx: the earth-z (down) component of each head
    /// axis, [-s th, c th s phi, c th c phi].
    down: Vector3<f64>,
    /// The full J1.
    j1: nalgebra::Matrix3<f64>,
}

impl Balance {
    fn external(&self) -> Vector3<f64> {
        self.head_drag + self.tail_drag + self.te
    }
    /// Earth-vertical (down) external force, plus the net weight of a
    /// ballast `ballast` kg \[N\] (W - B = ballast g, vertical in NED).
    fn vertical(&self, ballast_weight: f64) -> f64 {
        self.down.dot(&self.external()) + ballast_weight
    }
    /// Lateral (head-y) external force \[N\].
    fn side(&self) -> f64 {
        self.external().y
    }
    fn vertical_impulse(&self) -> f64 {
        (self.j1 * self.impulse).z
    }
}

/// The integral of `f` over \[0, l\] by 6-point Gauss-Legendre, the rule
/// docs/MODEL.md (Section 6) gives for the links' cross-flow drag. Nodes
/// and weights: Abramowitz and Stegun, Table 25.4.
fn gauss6(l: f64, f: impl Fn(f64) -> f64) -> f64 {
    const NODES: [(f64, f64); 3] = [
        (0.238_619_186_083_197, 0.467_913_934_572_691),
        (0.661_209_386_466_265, 0.360_761_573_048_139),
        (0.932_469_514_203_152, 0.171_324_492_379_170),
    ];
    let half = 0.5 * l;
    NODES
        .iter()
        .map(|&(x, w)| w * (f(half * (1.0 - x)) + f(half * (1.0 + x))))
        .sum::<f64>()
        * half
}

/// Recomputes the [`Balance`] of a free-swimming fish from its outputs.
///
/// Kinematics (docs/MODEL.md, Section 6): the first joint at p_1 =
/// (-a, 0, 0); link i has the absolute angle beta_i = sum_{j<=i} theta_j,
/// direction e_i = (-cos beta_i, -sin beta_i, 0), normal n_i = (sin beta_i,
/// -cos beta_i, 0); p_{i+1} = p_i + L_i e_i and its velocity relative to the
/// head p_dot_{i+1} = p_dot_i + Omega_i L_i n_i with Omega_i = sum_{j<=i}
/// dtheta_j. A section at s along link i moves normally at
/// w(s) = n_i . v_p_i + s (r + Omega_i).
fn balance(f: &Fish, o: &Outputs, ballast: f64) -> Balance {
    let p = f.params();
    let (a, b) = f.head_semi_axes();
    let nu = o.nu;
    let v0 = Vector3::new(nu[0], nu[1], nu[2]);
    let w0 = Vector3::new(nu[3], nu[4], nu[5]);
    let lin = p.linear_damping;
    let hd = head_drag(
        &HeadDrag {
            rho: p.water_density,
            cd: p.drag_coefficient,
            cd_cross: p.head_cross_flow_coefficient,
            a,
            b,
            linear: [lin, lin, lin, p.roll_damping, p.pitch_damping, 0.0],
        },
        &nu,
    );
    let m_a = spheroid_added_mass(p.water_density, a, b);
    let m_head = p.body_mass - p.link1_mass - p.link2_mass + ballast;
    let r_g = Vector3::new(0.0, 0.0, p.cg_depth);
    let mut impulse = (v0 + w0.cross(&r_g)) * m_head
        + Vector3::new(
            m_a[(0, 0)] * nu[0],
            m_a[(1, 1)] * nu[1],
            m_a[(2, 2)] * nu[2],
        );

    let lengths = [p.link1_length, p.link2_length];
    let masses = [p.link1_mass, p.link2_mass];
    let n_links = lengths.len();
    let mut joint = Vector3::new(-a, 0.0, 0.0);
    let mut joint_dot = Vector3::zeros();
    let (mut beta, mut omega_rel) = (0.0, 0.0);
    let mut tail_drag = Vector3::zeros();
    let mut te = Vector3::zeros();
    for i in 0..n_links {
        beta += o.joints[i].theta;
        omega_rel += o.joints[i].dtheta;
        let (s, c) = f64::sin_cos(beta);
        let e = Vector3::new(-c, -s, 0.0);
        let n = Vector3::new(s, -c, 0.0);
        let l = lengths[i];
        let last = i + 1 == n_links;
        // Depth: uniform peduncle_depth; the last link tapers to fin_span.
        let slope = if last {
            (p.fin_span - p.peduncle_depth) / l
        } else {
            0.0
        };
        let depth = |x: f64| p.peduncle_depth + slope * x;
        let omega = w0 + Vector3::z() * omega_rel;
        let v_p = v0 + w0.cross(&joint) + joint_dot;
        let w_n = n.dot(&v_p);
        // Cross-flow drag, by the model's documented rule.
        let drag = gauss6(l, |x| {
            cross_flow_per_length(
                p.water_density,
                p.tail_drag_coefficient,
                depth(x),
                w_n + x * omega.z,
            )
        });
        tail_drag += n * drag;
        let mu = LinkAddedMass::of_link(p.water_density, p.added_mass_coefficient, l, depth);
        let v_c = v_p + omega.cross(&(e * (0.5 * l)));
        impulse += v_c * masses[i] + n * (mu.mu0 * w_n + mu.mu1 * omega.z);
        if last {
            let v_te = v_p + omega.cross(&(e * l));
            let m_te =
                virtual_mass_per_length(p.water_density, p.added_mass_coefficient, p.fin_span);
            te = trailing_edge_force(m_te, &v_te, &(-e), &n);
        }
        joint += e * l;
        joint_dot += n * (omega_rel * l);
    }
    let j1 = rzyx(o.eta[ROLL], o.eta[PITCH], o.eta[YAW]);
    Balance {
        head_drag: Vector3::new(hd[0], hd[1], hd[2]),
        tail_drag,
        te,
        impulse,
        down: Vector3::new(j1[(2, 0)], j1[(2, 1)], j1[(2, 2)]),
        j1,
    }
}

/// Advances `f` by `duration` in steps of [`DT`], returning the outputs and
/// the recomputed balance after each step.
fn run(f: &mut Fish, inputs: &Inputs, duration: f64) -> Vec<(Outputs, Balance)> {
    let steps = (duration / DT).round() as usize;
    (0..steps)
        .map(|_| {
            f.advance(inputs, DT).expect("the run stays finite");
            let o = f.outputs().clone();
            let b = balance(f, &o, inputs.ballast);
            (o, b)
        })
        .collect()
}

/// A fish with the CG `cg_depth` below the CB, started from the periodic
/// planar state of the same fish with its CG on the axis after `settle`
/// seconds (the speed's time constant is about 15 s at the defaults): the
/// roll then settles within a few of its damping times (0.9 s), and the
/// measurement sees the steady second-order force, not the start-up.
fn from_planar_steady_state(params: Params, inputs: &Inputs, settle: f64) -> Fish {
    let mut planar = fish(Params {
        cg_depth: 0.0,
        ..params
    });
    planar
        .advance(inputs, settle)
        .expect("settling run stays finite");
    let mut f = fish(params);
    f.set_state(planar.state(), inputs).expect("valid state");
    assert_eq!(f.state().len(), phase_index(2) + 1);
    f
}

/// Cycle statistics of the vertical force over whole cycles.
#[derive(Debug)]
struct Stats {
    /// Mean earth-vertical external force F_z (down positive) \[N\].
    f_z: f64,
    /// Mean of c th s phi Y, the roll-correlated side force \[N\].
    roll_side: f64,
    /// (1/2) Re(S_1 conj(Y_1)) from the first harmonics of c th s phi and
    /// Y \[N\], and their amplitudes |S_1| \[1\], |Y_1| \[N\].
    first_harmonic: f64,
    s1: f64,
    y1: f64,
    /// Means of the pitch term -s th X and the heave term c th c phi Z \[N\].
    pitch_part: f64,
    heave_part: f64,
    /// Mean head-x speed u \[m/s\].
    u: f64,
    /// Cycle means of the earth-vertical velocity over the first and the
    /// last cycle \[m/s\].
    zdot_first: f64,
    zdot_last: f64,
}

fn stats(samples: &[(Outputs, Balance)], tbf: f64) -> Stats {
    let per = (1.0 / (tbf * DT)).round() as usize;
    let n = samples.len() / per * per;
    let s = &samples[samples.len() - n..];
    let w = 2.0 * PI * tbf;
    let (mut f_z, mut roll_side, mut u) = (0.0, 0.0, 0.0);
    let (mut pitch_part, mut heave_part) = (0.0, 0.0);
    let (mut sr, mut si, mut yr, mut yi) = (0.0, 0.0, 0.0, 0.0);
    for (k, (o, b)) in s.iter().enumerate() {
        let phase = w * k as f64 * DT;
        let sy = b.down.y;
        f_z += b.vertical(0.0);
        roll_side += sy * b.side();
        pitch_part += b.down.x * b.external().x;
        heave_part += b.down.z * b.external().z;
        u += o.nu[0];
        sr += sy * phase.cos();
        si -= sy * phase.sin();
        yr += b.side() * phase.cos();
        yi -= b.side() * phase.sin();
    }
    let nf = n as f64;
    let (sr, si, yr, yi) = (2.0 * sr / nf, 2.0 * si / nf, 2.0 * yr / nf, 2.0 * yi / nf);
    let zdot = |win: &[(Outputs, Balance)]| {
        win.iter()
            .map(|(o, b)| (b.j1 * Vector3::new(o.nu[0], o.nu[1], o.nu[2])).z)
            .sum::<f64>()
            / win.len() as f64
    };
    Stats {
        f_z: f_z / nf,
        roll_side: roll_side / nf,
        pitch_part: pitch_part / nf,
        heave_part: heave_part / nf,
        first_harmonic: 0.5 * (sr * yr + si * yi),
        s1: sr.hypot(si),
        y1: yr.hypot(yi),
        u: u / nf,
        zdot_first: zdot(&s[..per]),
        zdot_last: zdot(&s[n - per..]),
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "40 s of swimming, three times: run with --release"
)]
fn depth_drift_is_independent_of_the_internal_step() {
    // RK4's global error is O(h^4): the depth after 40 s from rest changes
    // between h = 0.5 and 1 ms by 16 times its change between 0.25 and
    // 0.5 ms (Richardson), if the drift is a property of the ODE's solution
    // and not of the step. Accept a ratio 8 to 32 (orders 3 to 5), and the
    // default 1 ms run within 1e-4 of the 0.5 ms one (docs/convergence.md:
    // 1e-4 relative at 1 ms for the servo loop, the stiffest part).
    // The steps are 0.25, 0.5, 1 ms, not 0.5, 1, 2 ms as with the former
    // servo (J_r 0.02 kg m2): with J_r 0.003 kg m2 the friction band's
    // eigenvalue is -1070 1/s (BENCHMARKS.md, "What limits the step"), and
    // at 2 ms (lambda h = -2.1) RK4 is stable but far from its asymptotic
    // range (it damps that mode by 0.39 per step against the exact 0.12),
    // so the 2 ms run is not O(h^4): measured
    // ratio 5.36 over 0.5, 1, 2 ms and 18.9 over 0.25, 0.5, 1 ms.
    let z_at = |h: f64| {
        let mut f = fish(Params {
            internal_step: h,
            ..Params::RK4_REFERENCE
        });
        f.advance(&Inputs::DEFAULT, 40.0).expect("finite");
        f.outputs().eta[Z]
    };
    let (z025, z05, z1) = (z_at(0.00025), z_at(0.0005), z_at(0.001));
    let ratio = (z1 - z05) / (z05 - z025);
    eprintln!(
        "z(40 s): h 0.25 ms {z025:.12e}, 0.5 ms {z05:.12e}, 1 ms {z1:.12e}; ratio {ratio:.2}"
    );
    // The fish has risen (z < 0) by a measurable amount (8 mm).
    assert!(z1 < -1e-3, "z(40 s) = {z1}");
    assert!((z1 - z05).abs() < 1e-4 * z05.abs());
    assert!((8.0..32.0).contains(&ratio), "Richardson ratio {ratio}");
}

#[test]
#[cfg_attr(debug_assertions, ignore = "30 s of swimming: run with --release")]
fn vertical_momentum_changes_by_the_impulse_of_the_external_forces() {
    // Momentum theorem for the fish and the water it carries (Kirchhoff;
    // Lighthill 1971): d/dt (P_body + P_water) = F_external, where, at
    // W = B, the external forces are the resistive drag of head and tail
    // and the trailing-edge force (momentum shed into the wake); the
    // potential-flow added-mass forces are part of P_water. The earth-z
    // component over [1 s, 30 s] from rest at the default CG offset: the
    // change of the vertical momentum equals the trapezoid integral of the
    // vertical external force. A model with a force that has no reaction,
    // a sign error in a bias term, or a vertical force where there is none,
    // breaks this. Tolerance 1e-3 of the change: the trapezoid rule's end
    // correction (DT^2 / 12) |dF/dt| is below 1e-6 N s for |dF/dt| < 6 N/s,
    // and the change is about 4e-3 N s.
    let inputs = Inputs::DEFAULT;
    let mut f = fish(Params::RK4_REFERENCE);
    f.advance(&inputs, 1.0).expect("finite");
    let start = balance(&f, f.outputs(), 0.0);
    let samples = run(&mut f, &inputs, 29.0);
    let mut integral = 0.0;
    let mut prev = start.vertical(0.0);
    for (_, b) in &samples {
        let now = b.vertical(0.0);
        integral += 0.5 * (prev + now) * DT;
        prev = now;
    }
    let end = samples.last().expect("samples").1;
    let change = end.vertical_impulse() - start.vertical_impulse();
    eprintln!(
        "vertical momentum change {change:.9e} N s, impulse of the external forces {integral:.9e} N s"
    );
    assert!(
        change < -1e-3,
        "the fish must be gaining upward momentum: {change}"
    );
    assert!(
        (change - integral).abs() < 1e-3 * change.abs(),
        "momentum change {change} vs impulse {integral}"
    );
}

#[test]
#[cfg_attr(debug_assertions, ignore = "4 x 20 s of swimming: run with --release")]
fn mean_vertical_force_is_the_roll_correlated_side_force() {
    // Steady swimming (speed settled; see from_planar_steady_state), 10 s for
    // the roll to settle, then 10 cycles, for three CG offsets. The mean
    // earth-vertical external force
    //   F_z = mean(-s th X) + mean(c th s phi Y) + mean(c th c phi Z)
    // is the roll term, the second: in steady swimming mean X = 0 (thrust
    // balances drag) and the pitch is of order 1e-3 rad, so the pitch term
    // is within 5 % of it; the third is the head's heave drag, the response
    // to the heave the roll term drives: it opposes the heave velocity and
    // stays below 15 % of the roll term this early (quadratic in W, which is
    // still small). The roll term is second order: the product of the first
    // harmonics of c th s phi and Y, (1/2) Re(S_1 Y_1*), within 10 % (the
    // 3f harmonics of roll and side force add the rest). Its size is below
    // (1/2) |S_1| |Y_1| (|cos| <= 1), itself below 1e-3 N here.
    let inputs = Inputs::DEFAULT;
    let settled = from_planar_steady_state(Params::RK4_REFERENCE, &inputs, 60.0);
    for cg_depth in [0.0075, 0.015, 0.03] {
        let params = Params {
            cg_depth,
            ..Params::RK4_REFERENCE
        };
        let mut f = fish(params);
        f.set_state(settled.state(), &inputs).expect("valid");
        f.advance(&inputs, 10.0).expect("finite");
        let samples = run(&mut f, &inputs, 10.0);
        let st = stats(&samples, inputs.tbf);
        let bound = 0.5 * st.s1 * st.y1;
        eprintln!(
            "BG {cg_depth}: F_z {:.4e} N = roll {:.4e} + pitch {:.3e} + heave {:.3e}; first harmonic {:.4e} N \
             (|S1| {:.3e}, |Y1| {:.3e} N, cos {:.3}), u {:.4} m/s",
            st.f_z,
            st.roll_side,
            st.pitch_part,
            st.heave_part,
            st.first_harmonic,
            st.s1,
            st.y1,
            st.first_harmonic / bound,
            st.u
        );
        assert!(st.f_z.abs() > 1e-5, "no vertical force at BG {cg_depth}");
        assert!(
            st.pitch_part.abs() < 0.05 * st.roll_side.abs(),
            "BG {cg_depth}: pitch term {} vs roll term {}",
            st.pitch_part,
            st.roll_side
        );
        assert!(
            st.heave_part.abs() < 0.15 * st.roll_side.abs(),
            "BG {cg_depth}: heave term {} vs roll term {}",
            st.heave_part,
            st.roll_side
        );
        // Drag opposes the heave velocity: down-positive force, up-moving fish.
        assert!(st.heave_part * st.zdot_last <= 0.0);
        assert!(
            (st.roll_side - st.first_harmonic).abs() < 0.1 * st.roll_side.abs(),
            "BG {cg_depth}: roll term {} vs first harmonics {}",
            st.roll_side,
            st.first_harmonic
        );
        assert!(st.first_harmonic.abs() <= bound && bound < 1e-3);
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "2 x 60 s of swimming: run with --release")]
fn heave_accelerates_at_the_mean_vertical_force_over_the_added_mass() {
    // The drift itself: at the defaults, after settling, the cycle-mean
    // vertical velocity changes over 20 cycles by F_z T / (m + k2 m_f), the
    // heave mass of the fish and the water its head carries (the vertical
    // plates of the tail carry none in heave). k2 m_f from M_A. Tolerance
    // 10 %: the heave drag (quadratic, about 1e-5 N at these speeds) and the
    // cycle-to-cycle change of the oscillating momentum.
    let inputs = Inputs::DEFAULT;
    let mut f = from_planar_steady_state(Params::RK4_REFERENCE, &inputs, 60.0);
    f.advance(&inputs, 10.0).expect("finite");
    let samples = run(&mut f, &inputs, 21.0);
    let st = stats(&samples, inputs.tbf);
    let p = f.params();
    let (a, b) = f.head_semi_axes();
    let m_a = spheroid_added_mass(p.water_density, a, b);
    let heave_mass = p.body_mass + m_a[(2, 2)];
    let measured = (st.zdot_last - st.zdot_first) / 20.0;
    let expected = st.f_z / heave_mass;
    eprintln!(
        "heave acceleration {measured:.4e} m/s2, F_z / (m + A33) = {:.4e} / {heave_mass:.3} = {expected:.4e} m/s2",
        st.f_z
    );
    assert!(
        (measured - expected).abs() < 0.1 * expected.abs(),
        "measured {measured}, expected {expected}"
    );
}

/// The mean vertical force of the steady fish at amplitude `a` (speed
/// settled for `settle` s, 10 s of roll, 10 cycles measured).
fn steady_stats(amplitude_scale: f64, settle: f64) -> Stats {
    let inputs = Inputs {
        amplitude_scale,
        ..Inputs::DEFAULT
    };
    let mut f = from_planar_steady_state(Params::RK4_REFERENCE, &inputs, settle);
    f.advance(&inputs, 10.0).expect("finite");
    stats(&run(&mut f, &inputs, 10.0), inputs.tbf)
}

#[test]
#[cfg_attr(debug_assertions, ignore = "200 s of swimming: run with --release")]
fn vertical_force_falls_faster_than_the_amplitude_squared() {
    // Halving amplitude_scale: the side force Y = TE force + cross-flow drag
    // is m u w and rho Cd d |w| w, with w ~ A f and u ~ U ~ A f (Lighthill
    // with quadratic drag: constant stride), so |Y_1| falls 4 times (within
    // 20 %: the rigid-link fit and the servo are nonlinear in A); the roll,
    // a linear response to the lateral forces, at least 2 times (a linear
    // part ~ A plus second-order heeling terms). So the bound
    // (1/2)|S_1||Y_1| on |F_z| falls at least 8 times, and F_z with it
    // (measured 11.7; cos(Delta), the phase between roll and side force,
    // also changes: F_z changes sign near A = 0.25, so the ratio of F_z
    // itself is only checked at this halving). The speed's time constant
    // doubles at half amplitude: settle 120 s.
    let full = steady_stats(1.0, 60.0);
    let half = steady_stats(0.5, 120.0);
    eprintln!(
        "A 1: F_z {:.4e} N, |S1| {:.4e}, |Y1| {:.4e} N, u {:.4}; A 0.5: F_z {:.4e} N, |S1| {:.4e}, |Y1| {:.4e} N, u {:.4}",
        full.f_z, full.s1, full.y1, full.u, half.f_z, half.s1, half.y1, half.u
    );
    let y_ratio = full.y1 / half.y1;
    let s_ratio = full.s1 / half.s1;
    assert!((y_ratio - 4.0).abs() < 0.8, "side force ratio {y_ratio}");
    assert!(s_ratio > 2.0, "roll ratio {s_ratio}");
    assert!(
        half.f_z.abs() < full.f_z.abs() / 8.0,
        "F_z {} at A = 1, {} at A = 0.5",
        full.f_z,
        half.f_z
    );
}

#[test]
#[cfg_attr(debug_assertions, ignore = "60 s of swimming: run with --release")]
fn depth_drift_is_bounded_and_trimmed_by_ballast() {
    // What "the depth does not drift" can honestly mean for a neutrally
    // buoyant body, which has no depth-restoring force:
    // 1. The rise is the mean force F_z at work: at worst the fish reaches
    //    the terminal heave speed where the head's cross-flow drag
    //    (1/2) rho Cd_c (pi a b) W^2 (docs/MODEL.md, Section 5) balances
    //    F_z, so its path climbs by at most W_t / U of the distance swum
    //    (about 2 %; about 1.4 cm per body length). From rest over 40 s the
    //    depth change stays within that bound times the distance swum.
    // 2. A robot trims with ballast: ballast = -F_z / g (22 mg; the
    //    ballast input, positive sinks, adds W - B = ballast g) cancels the
    //    mean force. Over the same 10 steady cycles, the trimmed fish's
    //    cycle-mean vertical velocity changes less than 10 % as much as the
    //    untrimmed one's: the residual is the 5 % by which the cycle means
    //    of F_z vary over the window, and the heave drag.
    let inputs = Inputs::DEFAULT;
    let mut f = from_planar_steady_state(Params::RK4_REFERENCE, &inputs, 60.0);
    let trimmed_start = f.clone();
    f.advance(&inputs, 10.0).expect("finite");
    let samples = run(&mut f, &inputs, 10.0);
    let st = stats(&samples, inputs.tbf);
    let p = *f.params();
    let (a, b) = f.head_semi_axes();
    let w_t = (2.0 * st.f_z.abs() / (p.water_density * p.head_cross_flow_coefficient * PI * a * b))
        .sqrt();
    let slope = w_t / st.u;
    let ballast = -st.f_z / p.gravity;
    eprintln!(
        "F_z {:.4e} N: terminal heave {w_t:.3e} m/s at u {:.4} m/s, climb slope {slope:.4}; trim ballast {ballast:.3e} kg",
        st.f_z, st.u
    );
    assert!(slope < 0.03, "climb slope {slope}");

    // 1. From rest.
    let mut from_rest = fish(Params::RK4_REFERENCE);
    from_rest.advance(&inputs, 40.0).expect("finite");
    let o = from_rest.outputs();
    let distance = o.eta[0].hypot(o.eta[1]);
    eprintln!(
        "from rest, 40 s: z {:.4e} m over {distance:.3} m swum (bound {:.4e} m)",
        o.eta[Z],
        slope * distance
    );
    assert!(o.eta[Z].abs() < slope * distance);

    // 2. Trimmed, the same protocol from the same state.
    let trimmed_inputs = Inputs { ballast, ..inputs };
    let mut t = trimmed_start;
    t.advance(&trimmed_inputs, 10.0).expect("finite");
    let trimmed = stats(&run(&mut t, &trimmed_inputs, 10.0), inputs.tbf);
    let dw_untrimmed = st.zdot_last - st.zdot_first;
    let dw_trimmed = trimmed.zdot_last - trimmed.zdot_first;
    eprintln!(
        "over 9 cycles the mean heave speed changes by {dw_untrimmed:.4e} m/s untrimmed, {dw_trimmed:.4e} m/s trimmed; \
         residual mean vertical force {:.3e} N",
        trimmed.f_z + ballast * p.gravity
    );
    assert!(dw_untrimmed < 0.0);
    assert!(dw_trimmed.abs() < 0.1 * dw_untrimmed.abs());
}
