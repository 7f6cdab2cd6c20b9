//! Steady forward speed against tail-beat frequency, straight from the model
//! (no FMI): the calibration curve of docs/MODEL.md.
//!
//! `cargo run --release --example speed_curve -- [servo_voltage] [ideal] [settle_s] [average_s] [name=value ...]`
//! (overrides: fin_span, rotor_inertia, kp, kd, tail_drag, cd, peduncle)
//! prints `tbf,speed` lines (speed in m/s, averaged over whole cycles).

use fish::model::{Fish, Inputs, Params};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let voltage: f64 = args.get(1).map_or(Ok(6.0), |s| s.parse())?;
    let ideal = args.get(2).is_some_and(|s| s == "ideal");
    let settle: f64 = args.get(3).map_or(Ok(40.0), |s| s.parse())?;
    let average: f64 = args.get(4).map_or(Ok(10.0), |s| s.parse())?;
    println!("tbf,speed");
    for k in 1..=28 {
        let tbf = 0.1 * k as f64;
        let mut params = Params {
            ideal_servo: ideal,
            ..Params::DEFAULT
        };
        for a in args.iter().skip(5) {
            let (name, value) = a.split_once('=').ok_or("overrides are name=value")?;
            let v: f64 = value.parse()?;
            match name {
                "fin_span" => params.fin_span = v,
                "rotor_inertia" => params.servo.rotor_inertia = v,
                "kp" => params.servo.kp = v,
                "kd" => params.servo.kd = v,
                "tail_drag" => params.tail_drag_coefficient = v,
                "cd" => params.drag_coefficient = v,
                "peduncle" => params.peduncle_depth = v,
                _ => return Err(format!("unknown override {name}").into()),
            }
        }
        let inputs = Inputs {
            tbf,
            servo_voltage: voltage,
            ..Inputs::DEFAULT
        };
        let mut fish = Fish::new(params)?;
        fish.advance(&inputs, settle)?;
        let cycles = (average * tbf).ceil().max(1.0);
        let steps = 200 * cycles as usize;
        let dt = cycles / tbf / steps as f64;
        let mut sum = 0.0;
        for _ in 0..steps {
            fish.advance(&inputs, dt)?;
            sum += fish.outputs().speed;
        }
        println!("{tbf:.1},{:.5}", sum / steps as f64);
    }
    Ok(())
}
