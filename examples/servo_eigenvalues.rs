//! Eigenvalues of the linearized joint dynamics (BENCHMARKS.md, "What limits the step"):
//! the joint block of M^-1 from `Fish::mass_matrix` at the defaults with the
//! tail on its reference, the servo's stiffness K_t K_p / R and damping
//! K_t (K_d + K_e) / R, without and with the friction slope tau_c / omega_s
//! (a joint rate within the friction band). For the former servo (Kp 40 V/rad,
//! J_r 0.02 kg m2) and the data-sheet defaults (Kp 200 V/rad, J_r 0.003 kg m2).
//!
//! `cargo run --release --example servo_eigenvalues`
use fish::model::{Fish, Inputs, Params};
use nalgebra::DMatrix;
fn main() {
    for (name, kp, jr) in [("old", 40.0, 0.02), ("new", 200.0, 0.003)] {
        let mut p = Params::DEFAULT;
        p.servo.kp = kp;
        p.servo.rotor_inertia = jr;
        let inputs = Inputs::DEFAULT;
        let mut f = Fish::new(p).unwrap();
        f.place_tail_on_reference(&inputs).unwrap();
        let m = f.mass_matrix(&inputs).unwrap();
        let nt = m.nrows();
        let minv = m.clone().try_inverse().unwrap();
        let n = 2;
        let o = nt - n;
        let mj = minv.view((o, o), (n, n)).into_owned();
        let s = p.servo;
        let kt_r = s.torque_constant / s.resistance;
        let k = kt_r * s.kp;
        for (label, c) in [
            ("loop", kt_r * (s.kd + s.back_emf_constant)),
            (
                "loop+friction",
                kt_r * (s.kd + s.back_emf_constant) + s.friction_torque / s.friction_smoothing_rate,
            ),
        ] {
            let mut a = DMatrix::<f64>::zeros(2 * n, 2 * n);
            for i in 0..n {
                a[(i, n + i)] = 1.0;
            }
            for i in 0..n {
                for j in 0..n {
                    a[(n + i, j)] = -mj[(i, j)] * k;
                    a[(n + i, n + j)] = -mj[(i, j)] * c;
                }
            }
            let ev = a.complex_eigenvalues();
            println!(
                "{name} {label}: M size {nt}, Jeff^-1 diag {:.1} {:.1}, k {k:.2} c {c:.3}, eig {:?}",
                mj[(0, 0)],
                mj[(1, 1)],
                ev.iter()
                    .map(|z| format!("{:.1}{:+.1}i", z.re, z.im))
                    .collect::<Vec<_>>()
            );
        }
    }
}
