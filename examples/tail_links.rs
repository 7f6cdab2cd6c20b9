//! To what does the stride converge as the tail gets more links?
//! (docs/MODEL.md, section 14.)
//!
//! With ideal servos every joint lies on the body wave (the joint
//! references' rule), so the n-link tail is the wave's inscribed polygon,
//! and as n grows it becomes the continuous carangiform body whose
//! midline is the wave itself. The fish of the archives fish<n>links.fmu
//! (n equal links sharing the 0.30 m and 0.25 kg of the paper's tail,
//! `Setup::DEFAULT`) swims from rest at 1 Hz with ideal servos until the
//! mean speed over the last five tail beats changes by less than 2e-5 from
//! the five before (at most 240 s). Prints a CSV (links, speed, stride),
//! then on standard error the observed order of convergence of each
//! triple of successive n and the least-squares fit
//! S(n) = S_inf + b / n + c / n^2 + d / n^3 on n >= 4: the limit S_inf and
//! the coefficients of the chord error (c, the O((L/n)^2) deviation of
//! the inscribed polygon from the wave, which dominates at small n) and of
//! the slope error (b: the last chord's slope misses the wave's tangent at
//! the trailing edge by O(L/n)).
//!
//! `cargo run --release --example tail_links > docs/data/tail_links.csv`

#[path = "common/mod.rs"]
mod common;

use fish::model::physics::tail::Link;
use fish::model::{Fish, Inputs, Params};
use nalgebra::{DMatrix, DVector};

/// The order q of an error C / n^q from the strides at a < b < c: the
/// root of (a^-q - b^-q) / (b^-q - c^-q) = (S_b - S_a) / (S_c - S_b), by
/// bisection on 0.1 to 10; `None` where the two gains differ in sign (no
/// single power fits).
fn observed_order(points: [(f64, f64); 3]) -> Option<f64> {
    let [(a, sa), (b, sb), (c, sc)] = points;
    let want = (sb - sa) / (sc - sb);
    if want <= 0.0 {
        return None;
    }
    let ratio = |q: f64| (a.powf(-q) - b.powf(-q)) / (b.powf(-q) - c.powf(-q));
    let (mut lo, mut hi) = (0.1, 10.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        // The ratio grows with q.
        if ratio(mid) < want {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

fn main() {
    let p = Params {
        ideal_servo: true,
        ..Params::DEFAULT
    };
    println!("links,speed,stride");
    let mut strides = Vec::new();
    for n in [1usize, 2, 3, 4, 5, 6, 8, 12, 16, 24, 32] {
        let fish = Fish::with_links(p, &Link::uniform_tail(&p, n)).expect("a valid tail");
        let u = common::steady_speed(fish, &Inputs::DEFAULT, 2e-5);
        println!("{n},{u},{}", u / Inputs::DEFAULT.tbf);
        strides.push((n as f64, u / Inputs::DEFAULT.tbf));
    }
    for w in strides.windows(3) {
        let order = match observed_order([w[0], w[1], w[2]]) {
            Some(q) => format!("observed order {q:.2}"),
            None => "the gains change sign".into(),
        };
        eprintln!("n = {}, {}, {}: {order}", w[0].0, w[1].0, w[2].0);
    }
    let fitted: Vec<_> = strides.iter().filter(|(n, _)| *n >= 4.0).collect();
    let basis = DMatrix::from_fn(fitted.len(), 4, |r, c| fitted[r].0.powi(-(c as i32)));
    let s = DVector::from_iterator(fitted.len(), fitted.iter().map(|(_, s)| *s));
    let coef = basis
        .clone()
        .svd(true, true)
        .solve(&s, 1e-14)
        .expect("a least-squares solution");
    let worst = (&basis * &coef - &s).amax();
    eprintln!(
        "S(n) = {:.5} + {:.4} / n + {:.4} / n^2 + {:.4} / n^3 m on n >= 4 (largest residual {worst:.1e} m)",
        coef[0], coef[1], coef[2], coef[3]
    );
}
