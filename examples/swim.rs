//! Swims the default fish for a while and prints a summary every second.
//!
//! `cargo run --release --example swim -- [seconds] [tbf] [servo_voltage] [ideal]`

use fish::model::{Fish, Inputs, Params};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let seconds: f64 = args.get(1).map_or(Ok(30.0), |s| s.parse())?;
    let tbf: f64 = args.get(2).map_or(Ok(1.0), |s| s.parse())?;
    let voltage: f64 = args.get(3).map_or(Ok(6.0), |s| s.parse())?;
    let ideal = args.get(4).is_some_and(|s| s == "ideal");
    let params = Params {
        ideal_servo: ideal,
        ..Params::DEFAULT
    };
    let inputs = Inputs {
        tbf,
        servo_voltage: voltage,
        ..Inputs::DEFAULT
    };
    let mut fish = Fish::new(params)?;
    let (a, b) = fish.head_semi_axes();
    println!("head a = {a:.4} m, b = {b:.4} m");
    let steps = (seconds / 0.01).round() as usize;
    for k in 1..=steps {
        fish.advance(&inputs, 0.01)?;
        if k % 100 == 0 {
            let o = fish.outputs();
            println!(
                "t={:6.2} x={:7.3} y={:7.3} z={:8.5} roll={:8.5} pitch={:8.5} yaw={:7.4} speed={:6.3} thrust={:7.3} side={:7.3} th1={:6.3}/{:6.3} th2={:6.3}/{:6.3} Pel={:6.2}",
                o.time,
                o.eta[0],
                o.eta[1],
                o.eta[2],
                o.eta[3],
                o.eta[4],
                o.eta[5],
                o.speed,
                o.thrust(),
                o.side_force(),
                o.joints[0].theta,
                o.joints[0].theta_ref,
                o.joints[1].theta,
                o.joints[1].theta_ref,
                o.electrical_power
            );
        }
    }
    Ok(())
}
