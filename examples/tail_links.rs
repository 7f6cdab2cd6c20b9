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
//! triple of successive n and the Richardson limit of the last pair.
//!
//! `cargo run --release --example tail_links > docs/data/tail_links.csv`

use fish::model::tail::Link;
use fish::model::{Fish, Inputs, Params};

/// Settled forward speed with `links` \[m/s\] at 1 Hz.
fn steady_speed(p: &Params, links: &[Link]) -> f64 {
    let inputs = Inputs::DEFAULT;
    let mut fish = Fish::with_links(*p, links).expect("a valid tail");
    fish.place_tail_on_reference(&inputs)
        .expect("the reference");
    let period = 1.0 / inputs.tbf;
    let samples = 50;
    let mut beats: Vec<f64> = Vec::new();
    let mean = |b: &[f64]| b.iter().sum::<f64>() / b.len() as f64;
    while (beats.len() as f64) * period < 240.0 {
        let mut sum = 0.0;
        for _ in 0..samples {
            fish.advance(&inputs, period / samples as f64)
                .expect("the fish swims");
            sum += fish.outputs().speed;
        }
        beats.push(sum / samples as f64);
        let n = beats.len();
        if n >= 10 {
            let (last, before) = (mean(&beats[n - 5..]), mean(&beats[n - 10..n - 5]));
            if (last - before).abs() <= 2e-5 * last.abs() {
                return last;
            }
        }
    }
    mean(&beats[beats.len() - 5..])
}

/// The order q of an error C / n^q from the strides at a < b < c: the
/// root of (a^-q - b^-q) / (b^-q - c^-q) = (S_b - S_a) / (S_c - S_b), by
/// bisection on 0.1 to 10.
fn observed_order(points: [(f64, f64); 3]) -> f64 {
    let [(a, sa), (b, sb), (c, sc)] = points;
    let want = (sb - sa) / (sc - sb);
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
    0.5 * (lo + hi)
}

fn main() {
    let p = Params {
        ideal_servo: true,
        ..Params::DEFAULT
    };
    println!("links,speed,stride");
    let mut strides = Vec::new();
    for n in [1usize, 2, 3, 4, 5, 6, 8, 12, 16, 24, 32] {
        let u = steady_speed(&p, &Link::uniform_tail(&p, n));
        println!("{n},{u},{}", u / Inputs::DEFAULT.tbf);
        strides.push((n as f64, u / Inputs::DEFAULT.tbf));
    }
    for w in strides.windows(3) {
        eprintln!(
            "n = {}, {}, {}: observed order {:.2}",
            w[0].0,
            w[1].0,
            w[2].0,
            observed_order([w[0], w[1], w[2]])
        );
    }
    let [.., (a, sa), (b, sb)] = strides[..] else {
        unreachable!("eleven tails")
    };
    let limit = (b * b * sb - a * a * sa) / (b * b - a * a);
    eprintln!("Richardson limit (C/n^2) from n = {a} and {b}: stride {limit:.5} m");
}
