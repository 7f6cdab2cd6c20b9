//! Does a flexible fin shape the speed curve? (docs/MODEL.md section 13.)
//!
//! The paper's fish at 0.74 m and 6 V, with its tail's last 5 cm (of link
//! 2's 15 cm, and 0.03 of its 0.10 kg) on a passive joint: a torsional
//! spring and damper instead of a servo (`JointDrive::Passive`), the
//! lumped compliance of a flexible fin root. The stiffness is set from the
//! joint's natural frequency in water with the rest of the tail held,
//! `k = M_pp (2 pi f_n)^2` (M_pp from the model's mass matrix: the fin's
//! mass, its added mass and the trailing edge's virtual mass about the
//! joint), and the damping from `zeta = c / (2 sqrt(k M_pp)) = 0.1`.
//!
//! For each variant and TBF from 0.3 to 2.8 Hz the fish swims from rest
//! with the adaptive integrator at 1e-6 until the mean speed over the last
//! five tail beats changes by less than 0.2 % from the five before (at
//! most 240 s), as the sweep settles. Prints a CSV (variant, tbf, speed)
//! and each variant's peak.
//!
//! `cargo run --release --example flexible_fin > docs/data/flexible_fin.csv`

#[path = "common/mod.rs"]
mod common;

use fish::model::physics::tail::{JointDrive, Link};
use fish::model::{Fish, Inputs, Params};
use std::f64::consts::PI;

/// The fin's share of link 2: length and mass.
const FIN_LENGTH: f64 = 0.05;
const FIN_MASS: f64 = 0.03;
/// Damping ratio of the passive joint.
const ZETA: f64 = 0.1;

/// The tail: the paper's two links, or the fin on a passive joint of
/// natural frequency `f_n` (k, c from M_pp).
fn tail(p: &Params, f_n: Option<f64>) -> Vec<Link> {
    let Some(f_n) = f_n else {
        return Link::two_link_tail(p).to_vec();
    };
    let with = |stiffness: f64, damping: f64| {
        vec![
            Link::servo(p.link1_length, p.link1_mass),
            Link::servo(p.link2_length - FIN_LENGTH, p.link2_mass - FIN_MASS),
            Link {
                length: FIN_LENGTH,
                mass: FIN_MASS,
                drive: JointDrive::Passive { stiffness, damping },
            },
        ]
    };
    let mut probe = Fish::with_links(*p, &with(1.0, 0.0)).expect("a valid tail");
    let m_pp = probe.mass_matrix(&Inputs::DEFAULT).expect("M")[(8, 8)];
    let k = m_pp * (2.0 * PI * f_n).powi(2);
    with(k, 2.0 * ZETA * (k * m_pp).sqrt())
}

fn main() {
    let p = Params {
        tolerance: 1e-6,
        ..Params::DEFAULT
    };
    let variants: [(&str, Option<f64>); 6] = [
        ("rigid (defaults)", None),
        ("fin f_n = 20 Hz", Some(20.0)),
        ("fin f_n = 4 Hz", Some(4.0)),
        ("fin f_n = 2 Hz", Some(2.0)),
        ("fin f_n = 1 Hz", Some(1.0)),
        ("fin f_n = 0.5 Hz", Some(0.5)),
    ];
    println!("variant,tbf,speed");
    let mut peaks = Vec::new();
    for (name, f_n) in variants {
        let links = tail(&p, f_n);
        let mut best = (0.0, 0.0);
        for i in 3..=28 {
            let tbf = f64::from(i) / 10.0;
            let inputs = Inputs {
                tbf,
                ..Inputs::DEFAULT
            };
            let fish = Fish::with_links(p, &links).expect("a valid tail");
            let u = common::steady_speed(fish, &inputs, 2e-3);
            println!("{name},{tbf},{u}");
            if u > best.1 {
                best = (tbf, u);
            }
        }
        peaks.push((name, best));
    }
    for (name, (tbf, u)) in peaks {
        eprintln!("{name}: peak {:.1} cm/s at {tbf} Hz", 100.0 * u);
    }
}
