//! Identities of the assembled fish: the full mass matrix M(theta) of the
//! head and tail (Kane's method, head-tail blocks kept) is symmetric and
//! positive definite in every configuration, and J1 stays a rotation along a
//! turning run.
//!
//! (nu^T C(nu) nu = 0 and Lamb's factors are unit tests of `model::head`;
//! J1 on arbitrary angles is a unit test of `model::kinematics`.)
//!
//! Fast in debug and release: `cargo test --test physics_identities`.

mod common;

use common::{PITCH, ROLL, YAW, phase_index};
use fish::model::physics::head::{ellipsoid_inertia, rigid_body_mass, spheroid_added_mass};
use fish::model::physics::kinematics::rzyx;
use fish::model::physics::tail::Link;
use fish::model::{Fish, Inputs, Params};
use nalgebra::{DMatrix, Matrix3, Vector3};

/// Joint configurations (radians) at which M is checked: straight, the
/// default wave's range (|theta| up to about 0.8), and beyond it.
const CONFIGS: [[f64; 2]; 5] = [
    [0.0, 0.0],
    [0.3, -0.2],
    [0.5, -0.8],
    [-1.2, 1.0],
    [1.5, 1.5],
];

/// Lower bound on the smallest eigenvalue of M, by Weyl's inequality:
/// M = A + sum_i J_i^T Lambda_i J_i with A = diag(M_RB + M_A, J_r I_n)
/// (head and reflected rotor inertia) and every Lambda_i (link inertia plus
/// its added mass) positive semidefinite, so lambda_min(M) >= lambda_min(A)
/// = min(lambda_min(M_RB + M_A), J_r).
fn weyl_lower_bound(fish: &Fish) -> f64 {
    let p = fish.params();
    let (a, b) = fish.head_semi_axes();
    let tail_mass: f64 = p.link1_mass + p.link2_mass;
    let m_head = p.body_mass - tail_mass;
    let m_rb = rigid_body_mass(
        m_head,
        &Vector3::new(0.0, 0.0, p.cg_depth),
        &ellipsoid_inertia(m_head, a, b),
    );
    let m_a = spheroid_added_mass(p.water_density, a, b);
    let head = (m_rb + m_a).symmetric_eigenvalues().min();
    head.min(p.servo.rotor_inertia)
}

/// Checks symmetry and definiteness of `m`; returns (asymmetry, lambda_min).
fn check_spd(m: &DMatrix<f64>, lower: f64, what: &str) -> (f64, f64) {
    let scale = m.abs().max();
    let asym = (m - m.transpose()).abs().max() / scale;
    // Exact symmetry is expected (M = sum J^T Lambda J with symmetric
    // Lambda); 1e-12 relative allows for rounding in the sums.
    assert!(asym <= 1e-12, "{what}: |M - M^T|/|M| = {asym:e}");
    assert!(
        m.clone().cholesky().is_some(),
        "{what}: Cholesky failed, M not positive definite"
    );
    let lambda_min = m.clone().symmetric_eigen().eigenvalues.min();
    // Weyl's bound, less rounding of the eigen-solver (1e-12 of |M|).
    assert!(
        lambda_min >= lower - 1e-12 * scale,
        "{what}: lambda_min = {lambda_min:e} below Weyl's bound {lower:e}"
    );
    (asym, lambda_min)
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_in_every_configuration() {
    let inputs = Inputs::DEFAULT;
    let mut fish = Fish::new(Params::DEFAULT).expect("defaults are valid");
    let lower = weyl_lower_bound(&fish);
    assert!(lower > 0.0);
    let n = fish.links();
    for cfg in CONFIGS {
        let mut y = fish.state().to_vec();
        // theta, and (irrelevant to M, but not zero) head attitude and rates.
        y[12] = cfg[0];
        y[13] = cfg[1];
        y[ROLL] = 0.1;
        y[PITCH] = -0.05;
        y[YAW] = 2.0;
        y[6] = 0.2;
        y[11] = 0.3;
        y[12 + n] = 1.5;
        y[13 + n] = -2.0;
        y[phase_index(n)] = 0.7;
        fish.set_state(&y, &inputs).expect("valid state");
        let m = fish.mass_matrix(&inputs).expect("assembles");
        assert_eq!(m.nrows(), 6 + n);
        let (asym, lmin) = check_spd(&m, lower, &format!("theta = {cfg:?}"));
        eprintln!(
            "theta = {cfg:?}: asymmetry {asym:.1e}, lambda_min {lmin:.6e} (Weyl bound {lower:.6e}), lambda_max {:.4e}",
            m.clone().symmetric_eigen().eigenvalues.max()
        );
    }
}

#[test]
fn mass_matrix_of_a_four_link_tail_is_symmetric_positive_definite() {
    // The n-link generalisation (Link::uniform_tail): same checks, n = 4.
    let inputs = Inputs::DEFAULT;
    let p = Params::DEFAULT;
    let links = Link::uniform_tail(&p, 4);
    let mut fish = Fish::with_links(p, &links).expect("valid tail");
    let lower = weyl_lower_bound(&fish);
    let n = fish.links();
    assert_eq!(n, 4);
    for cfg in [[0.0; 4], [0.4, -0.3, 0.5, -0.6], [1.2, 1.2, -1.4, 1.0]] {
        let mut y = fish.state().to_vec();
        y[12..16].copy_from_slice(&cfg);
        fish.set_state(&y, &inputs).expect("valid state");
        let m = fish.mass_matrix(&inputs).expect("assembles");
        assert_eq!(m.nrows(), 10);
        let (asym, lmin) = check_spd(&m, lower, &format!("4 links, theta = {cfg:?}"));
        eprintln!("4 links theta = {cfg:?}: asymmetry {asym:.1e}, lambda_min {lmin:.6e}");
    }
}

#[test]
fn mass_matrix_couples_head_and_tail() {
    // The head-tail blocks the seed paper drops (notes, erratum 7) are
    // present: with the tail bent, sway and yaw of the head couple to the
    // joints with a coefficient of the order of the tail's (added) mass
    // times its lever arm; here it must at least not be zero to rounding.
    let inputs = Inputs::DEFAULT;
    let mut fish = Fish::new(Params::DEFAULT).expect("defaults are valid");
    let mut y = fish.state().to_vec();
    y[12] = 0.5;
    y[13] = -0.8;
    fish.set_state(&y, &inputs).expect("valid state");
    let m = fish.mass_matrix(&inputs).expect("assembles");
    let coupling = m.view((0, 6), (6, 2)).abs().max();
    eprintln!("max |M_head,tail| = {coupling:.4e}");
    // The last link alone: added mass mu0 ~ (pi/4) rho d^2 L >= 0.29 kg
    // (depth >= peduncle 0.05 m, L = 0.15 m) at a lever >= L/2 from its joint.
    let floor = std::f64::consts::FRAC_PI_4 * 1000.0 * 0.05f64.powi(2) * 0.15 * 0.075;
    assert!(
        coupling > floor,
        "head-tail coupling {coupling:e} below the last link's added-mass moment {floor:e}"
    );
}

#[test]
fn j1_is_orthonormal_and_moves_the_head_along_a_turning_run() {
    // A turning run (tail_offset 0.2 rad) gives a pose with nonzero yaw,
    // roll and pitch (CG below the CB, default): 8 s (3 s in debug).
    let inputs = Inputs {
        tail_offset: 0.2,
        ..Inputs::DEFAULT
    };
    let mut fish = Fish::new(Params::DEFAULT).expect("defaults are valid");
    fish.advance(&inputs, common::model_time(8.0, 3.0))
        .expect("finite run");
    let eta = fish.outputs().eta;
    eprintln!(
        "pose after turning: roll {:.3e} pitch {:.3e} yaw {:.4}",
        eta[3], eta[4], eta[5]
    );
    assert!(
        eta[5].abs() > 0.05 && eta[3].abs() > 1e-4 && eta[4].abs() > 1e-5,
        "a generic pose is needed: {eta:?}"
    );
    let j1 = rzyx(eta[3], eta[4], eta[5]);
    let err = (j1.transpose() * j1 - Matrix3::identity()).abs().max();
    let det = j1.determinant();
    eprintln!("|J1^T J1 - I| = {err:.1e}, det J1 - 1 = {:.1e}", det - 1.0);
    // Orthonormality to rounding of a product of three rotations.
    assert!(err < 1e-14, "J1^T J1 - I = {err:e}");
    assert!((det - 1.0).abs() < 1e-14, "det J1 = {det}");

    // And the model uses it: the earth-fixed velocity of the head origin,
    // by the one-sided second-order difference (-3 p0 + 4 p1 - p2) / (2 dt)
    // of positions dt = 1 ms apart, equals J1 [u v w]. That difference errs
    // by (dt^2/3) |d3p/dt3| (Taylor); the jerk is estimated from a fourth
    // point by the third difference, and the bound is twice that error plus
    // the positions' rounding (1e-15 m / dt).
    let dt = 1e-3;
    let v_body = fish.outputs().nu.fixed_rows::<3>(0).into_owned();
    let v_ned = j1 * v_body;
    let mut p = vec![fish.outputs().eta];
    for _ in 0..3 {
        fish.advance(&inputs, dt).expect("finite");
        p.push(fish.outputs().eta);
    }
    for k in 0..3 {
        let fd = (-3.0 * p[0][k] + 4.0 * p[1][k] - p[2][k]) / (2.0 * dt);
        let jerk = (p[3][k] - 3.0 * p[2][k] + 3.0 * p[1][k] - p[0][k]) / dt.powi(3);
        let bound = 2.0 * dt * dt / 3.0 * jerk.abs() + 1e-15 / dt;
        let diff = (fd - v_ned[k]).abs();
        eprintln!(
            "axis {k}: finite difference {fd:.9} m/s, J1 v {:.9} m/s, diff {diff:.2e}, jerk {jerk:.3e} m/s3, bound {bound:.2e}",
            v_ned[k]
        );
        assert!(
            diff < bound,
            "axis {k}: d(eta)/dt {fd} vs J1 v {}: {diff:e} > {bound:e}",
            v_ned[k]
        );
    }
}
