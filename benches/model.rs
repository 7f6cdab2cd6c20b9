//! The model alone, without the FMI layer (figures in BENCHMARKS.md,
//! "The model alone").
//!
//! Every fish is first swum for [`SETTLE`] seconds at the default inputs, so
//! that the tail beats on its periodic steady state, and then advanced
//! again and again from where it is (the cost of a step does not depend on
//! how far the fish has swum).
//!
//! - `advance_10ms`: `Fish::advance` by 10 ms with the default integrator
//!   (DOPRI5 at the default tolerance and `max_step`; the evaluations it
//!   takes vary with the state, about 12 to 17 per 10 ms at the paper
//!   fish's defaults).
//! - `evaluation`: `Fish::refresh_outputs`, one computed derivative
//!   evaluation with the outputs recorded (the unit BENCHMARKS.md's
//!   profile and floor count). Successive calls alternate the wave's phase
//!   (a state) between its value and that plus 2^-40 rad, so that neither
//!   the memo of the last evaluation nor the cached fit at a phase answers,
//!   as at every stage of an adaptive step; the bench asserts one computed
//!   evaluation per call (`Fish::evaluations`).
//! - `evaluation_wave_change`: the same, alternating the amplitude scale
//!   between 1 and 1 + 2^-40 instead: every call meets a new wave, so the
//!   joint references' Fourier series is refitted before the evaluation
//!   (what a master pays at each change of `amplitude_scale` or
//!   `wavelength`).
//! - `jacobian_column`: `Fish::directional_derivative` along one state
//!   (theta1): one column of the Jacobian of dy/dt and of the outputs, the
//!   same evaluation on dual numbers (a workspace of duals allocated per
//!   call, as fmi2GetDirectionalDerivative does), against `evaluation`;
//!   `jacobian_input_column` the same along an input (tail_offset).
//! - `paper_fish_rk4`: the reference setting, RK4 (`tolerance` = 0):
//!   `internal_step`, one 1 ms step (4 computed evaluations; the first
//!   stage repeats the previous refresh and comes from the memo), and
//!   `advance_10ms/<ms>`, 10 ms in internal steps of 1, 2, 5 and 10 ms.
//! - `uniform_tail`: `advance_10ms` (default integrator),
//!   `rk4_advance_10ms` (RK4 at 1 ms: a fixed 40 evaluations, the measure
//!   of growth with n) and `evaluation` for uniform tails of n = 2, 4, 8,
//!   16, 32 links (`Link::uniform_tail`).
//!
//! Run: `cargo bench --bench model -- --warm-up-time 1 --measurement-time 3`.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use fish::model::physics::tail::Link;
use fish::model::{Fish, Inputs, Params};

/// Simulated time swum before measuring [s]: two tail beats at 1 Hz.
const SETTLE: f64 = 2.0;

/// The tail lengths measured.
const LINKS: [usize; 5] = [2, 4, 8, 16, 32];

/// The reference setting: RK4 at 1 ms.
const RK4: Params = Params::RK4_REFERENCE;

/// A fish on its steady swimming cycle.
fn settled(fish: Result<Fish, fish::model::ModelError>) -> Fish {
    let mut fish = fish.expect("the default fish builds");
    fish.advance(&Inputs::DEFAULT, SETTLE)
        .expect("the default fish swims");
    fish
}

fn paper_fish(params: Params) -> Fish {
    settled(Fish::new(params))
}

fn uniform_fish(params: Params, n: usize) -> Fish {
    settled(Fish::with_links(params, &Link::uniform_tail(&params, n)))
}

/// One computed evaluation at a new phase (see the module documentation):
/// the phase alternates with `flip`, so the memo and the cached fit miss.
fn evaluate(fish: &mut Fish, flip: &mut bool) {
    *flip = !*flip;
    let mut y = fish.state().to_vec();
    let phase = y.len() - 1;
    y[phase] += if *flip {
        2f64.powi(-40)
    } else {
        -(2f64.powi(-40))
    };
    fish.set_state_unchecked(&y);
    computed_refresh(fish, &Inputs::DEFAULT);
}

/// One computed evaluation at a new wave: the amplitude scale alternates
/// with `flip`, so the references' series is refitted.
fn evaluate_new_wave(fish: &mut Fish, flip: &mut bool) {
    *flip = !*flip;
    let inputs = Inputs {
        amplitude_scale: if *flip { 1.0 + 2f64.powi(-40) } else { 1.0 },
        ..Inputs::DEFAULT
    };
    computed_refresh(fish, &inputs);
}

fn computed_refresh(fish: &mut Fish, inputs: &Inputs) {
    let before = fish.evaluations();
    fish.refresh_outputs(black_box(inputs))
        .expect("outputs of a steady fish");
    assert_eq!(fish.evaluations(), before + 1, "a computed evaluation");
}

fn advance(fish: &mut Fish, h: f64) {
    fish.advance(black_box(&Inputs::DEFAULT), black_box(h))
        .expect("a steady fish keeps swimming");
}

fn defaults(c: &mut Criterion) {
    let mut g = c.benchmark_group("paper_fish");
    let mut fish = paper_fish(Params::DEFAULT);
    g.bench_function("advance_10ms", |b| b.iter(|| advance(&mut fish, 0.01)));
    let (mut fish, mut flip) = (paper_fish(Params::DEFAULT), false);
    g.bench_function("evaluation", |b| b.iter(|| evaluate(&mut fish, &mut flip)));
    let (mut fish, mut flip) = (paper_fish(Params::DEFAULT), false);
    g.bench_function("evaluation_wave_change", |b| {
        b.iter(|| evaluate_new_wave(&mut fish, &mut flip))
    });
    let fish = paper_fish(Params::DEFAULT);
    let mut dy = vec![0.0; fish.state().len()];
    dy[12] = 1.0;
    let no_input = Inputs::CONSTANT;
    g.bench_function("jacobian_column", |b| {
        b.iter(|| {
            fish.directional_derivative(black_box(&Inputs::DEFAULT), black_box(&dy), &no_input)
                .expect("differentiates")
        })
    });
    let no_state = vec![0.0; fish.state().len()];
    let offset = Inputs {
        tail_offset: 1.0,
        ..Inputs::CONSTANT
    };
    g.bench_function("jacobian_input_column", |b| {
        b.iter(|| {
            fish.directional_derivative(black_box(&Inputs::DEFAULT), &no_state, black_box(&offset))
                .expect("differentiates")
        })
    });
    g.finish();
}

/// The reference setting, RK4: one 1 ms step, and 10 ms in internal steps
/// of 1, 2, 5 and 10 ms (the parameter `internal_step`).
fn rk4(c: &mut Criterion) {
    let mut g = c.benchmark_group("paper_fish_rk4");
    let mut fish = paper_fish(RK4);
    g.bench_function("internal_step", |b| {
        b.iter(|| advance(&mut fish, RK4.internal_step))
    });
    for dt_ms in [1u32, 2, 5, 10] {
        let params = Params {
            internal_step: f64::from(dt_ms) * 1e-3,
            ..RK4
        };
        let mut fish = paper_fish(params);
        g.bench_with_input(BenchmarkId::new("advance_10ms", dt_ms), &dt_ms, |b, _| {
            b.iter(|| advance(&mut fish, 0.01))
        });
    }
    g.finish();
}

fn links(c: &mut Criterion) {
    let mut g = c.benchmark_group("uniform_tail");
    for n in LINKS {
        let mut fish = uniform_fish(Params::DEFAULT, n);
        g.bench_with_input(BenchmarkId::new("advance_10ms", n), &n, |b, _| {
            b.iter(|| advance(&mut fish, 0.01))
        });
        let mut fish = uniform_fish(RK4, n);
        g.bench_with_input(BenchmarkId::new("rk4_advance_10ms", n), &n, |b, _| {
            b.iter(|| advance(&mut fish, 0.01))
        });
        let (mut fish, mut flip) = (uniform_fish(Params::DEFAULT, n), false);
        g.bench_with_input(BenchmarkId::new("evaluation", n), &n, |b, _| {
            b.iter(|| evaluate(&mut fish, &mut flip))
        });
    }
    g.finish();
}

criterion_group!(benches, defaults, rk4, links);
criterion_main!(benches);
