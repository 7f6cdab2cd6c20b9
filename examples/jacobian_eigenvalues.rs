//! What limits the integrator's step: the eigenvalues of the Jacobian
//! df/dy of the fish's right-hand side (BENCHMARKS.md, "What limits the step").
//!
//! At three operating points (the defaults; the servo limit, 2.8 Hz; a
//! turn, tail_offset 0.3 rad), and at the defaults without the servos'
//! Coulomb friction, the fish swims 20 s from rest, then the
//! Jacobian is taken by central differences (`Fish::derivative`, step
//! 1e-6 max(|y_j|, 1)) at 20 instants of one more tail beat. Printed per
//! point: the largest |lambda| over the beat, the most positive real part,
//! and |lambda| h for RK4 at the default 1 ms (its stability region reaches
//! |lambda h| of about 2.8 on the real axis).
//!
//! `cargo run --release --example jacobian_eigenvalues`

use fish::model::{Fish, Inputs, Params};
use nalgebra::DMatrix;

/// The Jacobian df/dy at the fish's state by central differences.
fn jacobian(fish: &mut Fish, inputs: &Inputs) -> DMatrix<f64> {
    let y0 = fish.state().to_vec();
    let n = y0.len();
    let mut jac = DMatrix::zeros(n, n);
    let (mut plus, mut minus) = (vec![0.0; n], vec![0.0; n]);
    for j in 0..n {
        let h = 1e-6 * y0[j].abs().max(1.0);
        let mut y = y0.clone();
        y[j] = y0[j] + h;
        fish.set_state_unchecked(&y);
        fish.derivative(inputs, &mut plus).expect("f(y + h e_j)");
        y[j] = y0[j] - h;
        fish.set_state_unchecked(&y);
        fish.derivative(inputs, &mut minus).expect("f(y - h e_j)");
        for i in 0..n {
            jac[(i, j)] = (plus[i] - minus[i]) / (2.0 * h);
        }
    }
    fish.set_state_unchecked(&y0);
    jac
}

fn main() {
    let frictionless = {
        let mut p = Params::DEFAULT;
        p.servo.friction_torque = 0.0;
        p.servo.friction_torque_high = 0.0;
        p
    };
    let points = [
        ("defaults (1 Hz)", Params::DEFAULT, Inputs::DEFAULT),
        ("defaults, no servo friction", frictionless, Inputs::DEFAULT),
        (
            "servo limit (2.8 Hz)",
            Params::DEFAULT,
            Inputs {
                tbf: 2.8,
                ..Inputs::DEFAULT
            },
        ),
        (
            "turning (tail_offset 0.3)",
            Params::DEFAULT,
            Inputs {
                tail_offset: 0.3,
                ..Inputs::DEFAULT
            },
        ),
    ];
    println!(
        "| point | largest abs(lambda) [1/s] | most positive Re(lambda) [1/s] | abs(lambda) h at 1 ms |"
    );
    println!("| --- | ---: | ---: | ---: |");
    for (name, p, inputs) in points {
        let mut fish = Fish::new(p).expect("the default fish builds");
        fish.advance(&inputs, 20.0).expect("the fish swims");
        let beat = 1.0 / inputs.tbf;
        let (mut largest, mut rightmost) = (0.0_f64, f64::NEG_INFINITY);
        for _ in 0..20 {
            fish.advance(&inputs, beat / 20.0).expect("the fish swims");
            let eigenvalues = jacobian(&mut fish, &inputs).complex_eigenvalues();
            for l in eigenvalues.iter() {
                largest = largest.max(l.norm());
                rightmost = rightmost.max(l.re);
            }
        }
        println!(
            "| {name} | {largest:.1} | {rightmost:.2} | {:.3} |",
            largest * p.internal_step
        );
    }
}
