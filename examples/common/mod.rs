//! What the examples share (included with `#[path]`; not an example).

use fish::model::{Fish, Inputs};

/// The settled forward speed of `fish` swimming with `inputs` \[m/s\]: the
/// tail is placed on its reference, the speed is averaged over each tail
/// beat (50 samples), and the run ends when the mean of the last five beats
/// is within `rtol` of the mean of the five before (at most 240 s; then
/// the last five beats' mean).
pub fn steady_speed(mut fish: Fish, inputs: &Inputs, rtol: f64) -> f64 {
    fish.place_tail_on_reference(inputs).expect("the reference");
    let period = 1.0 / inputs.tbf;
    let samples = 50;
    let mut beats: Vec<f64> = Vec::new();
    let mean = |b: &[f64]| b.iter().sum::<f64>() / b.len() as f64;
    while (beats.len() as f64) * period < 240.0 {
        let mut sum = 0.0;
        for _ in 0..samples {
            fish.advance(inputs, period / samples as f64)
                .expect("the fish swims");
            sum += fish.outputs().speed;
        }
        beats.push(sum / samples as f64);
        let n = beats.len();
        if n >= 10 {
            let (last, before) = (mean(&beats[n - 5..]), mean(&beats[n - 10..n - 5]));
            if (last - before).abs() <= rtol * last.abs() {
                return last;
            }
        }
    }
    mean(&beats[beats.len() - 5..])
}
