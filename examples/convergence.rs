//! Convergence study of the fixed-step RK4 integrator (`fish::model::integration::integrator`).
//!
//! Prints, for test problems with known solutions, the error at the final
//! time for a sequence of halved grid steps dt and the observed order
//! p = log2(e(2 dt) / e(dt)), which tends to 4 for classical RK4.
//! The tables are recorded in docs/convergence.md.
//!
//! Run: `cargo run --release --example convergence`

use fish::model::integration::integrator::{OdeSystem, Rk4};
use std::convert::Infallible;

/// y' = -y, y(0) = 1: y(t) = exp(-t).
struct Decay;
impl OdeSystem for Decay {
    type Error = Infallible;
    fn derivative(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Infallible> {
        dy[0] = -y[0];
        Ok(())
    }
}

/// y'' = -w^2 y, (y, y')(0) = (1, 0): y(t) = cos(w t).
struct Oscillator {
    w: f64,
}
impl OdeSystem for Oscillator {
    type Error = Infallible;
    fn derivative(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Infallible> {
        dy[0] = y[1];
        dy[1] = -self.w * self.w * y[0];
        Ok(())
    }
}

/// Van der Pol, x'' - mu (1 - x^2) x' + x = 0, (x, x')(0) = (2, 0).
struct VanDerPol {
    mu: f64,
}
impl OdeSystem for VanDerPol {
    type Error = Infallible;
    fn derivative(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Infallible> {
        dy[0] = y[1];
        dy[1] = self.mu * (1.0 - y[0] * y[0]) * y[1] - y[0];
        Ok(())
    }
}

/// Integrates `sys` from 0 to `t_end` on the grid of step `dt` (one call).
fn solve<S: OdeSystem<Error = Infallible>>(
    sys: &mut S,
    y0: &[f64],
    dt: f64,
    t_end: f64,
) -> Vec<f64> {
    let mut y = y0.to_vec();
    let mut rk = Rk4::new(y.len());
    let Ok(_) = rk.advance(sys, 0.0, dt, 0.0, &mut y, t_end);
    y
}

fn table(title: &str, dts: &[f64], error: impl Fn(f64) -> f64) {
    println!("\n### {title}\n");
    println!("| dt [s] | error | observed order |");
    println!("| ---: | ---: | ---: |");
    let mut prev: Option<f64> = None;
    for &dt in dts {
        let e = error(dt);
        let order = prev.map_or_else(|| "".to_string(), |p| format!("{:.3}", (p / e).log2()));
        println!("| {dt} | {e:.3e} | {order} |");
        prev = Some(e);
    }
}

fn main() {
    let t_end = 10.0;
    let dts = [0.2, 0.1, 0.05, 0.025, 0.0125, 0.00625];
    table("y' = -y, y(0) = 1, error |y(10) - exp(-10)|", &dts, |dt| {
        let y = solve(&mut Decay, &[1.0], dt, t_end);
        (y[0] - (-t_end).exp()).abs()
    });

    let w = 2.0;
    table(
        "y'' = -w^2 y, w = 2 rad/s, (1, 0), error |(y, y'/w)(10) - (cos 20, -sin 20)|",
        &[0.05, 0.025, 0.0125, 0.00625, 0.003125, 0.0015625],
        |dt| {
            let y = solve(&mut Oscillator { w }, &[1.0, 0.0], dt, t_end);
            (y[0] - (w * t_end).cos()).hypot(y[1] / w + (w * t_end).sin())
        },
    );

    // No closed form: the reference is the same integrator at dt = 1e-4 s,
    // whose own error (~1e-4^4 times the constant) is far below the table's.
    let reference = solve(&mut VanDerPol { mu: 1.0 }, &[2.0, 0.0], 1e-4, t_end);
    table(
        "Van der Pol, mu = 1, (2, 0), error |x(10) - x_ref(10)| (x_ref: dt = 1e-4 s)",
        &[0.1, 0.05, 0.025, 0.0125, 0.00625, 0.003125],
        |dt| {
            let y = solve(&mut VanDerPol { mu: 1.0 }, &[2.0, 0.0], dt, t_end);
            (y[0] - reference[0]).hypot(y[1] - reference[1])
        },
    );
}
