//! The model alone, without the FMI layer (figures in BENCHMARKS.md,
//! section 1).
//!
//! Every fish is first swum for [`SETTLE`] seconds at the default inputs, so
//! that the tail beats on its periodic steady state, and then advanced
//! again and again from where it is (the cost of a step does not depend on
//! how far the fish has swum).
//!
//! - `internal_step`: `Fish::advance` by exactly one internal step
//!   (`Params::internal_step` = 1 ms): 4 RK4 stages and the evaluation that
//!   refreshes the outputs at the end of an advance; the first stage
//!   repeats the previous refresh (same state and inputs) and is taken from
//!   the model's memo, so 4 derivative evaluations are computed.
//! - `advance_10ms`: `Fish::advance` by 10 ms: 10 internal steps, 40
//!   computed evaluations (41 before the memo).
//! - `evaluation`: `Fish::refresh_outputs`, one computed derivative
//!   evaluation with the outputs recorded (the unit the floor in
//!   BENCHMARKS.md counts). Successive calls alternate the amplitude scale
//!   between 1 and 1 + 2^-40, so that neither the memo of the last
//!   evaluation nor the wave fit's cache (keyed on the wave's parameters)
//!   answers: every call fits the wave and evaluates, which the bench
//!   asserts through `Fish::evaluations`.
//!
//! - `jacobian_column`: `Fish::directional_derivative` along one state
//!   (theta1): one column of the Jacobian of dy/dt and of the outputs, the
//!   same evaluation on dual numbers (a workspace of duals allocated per
//!   call, as fmi2GetDirectionalDerivative does), against `evaluation`;
//!   `jacobian_input_column` the same along an input (tail_offset).
//!
//! each for the paper's fish and for uniform tails of n = 2, 4, 8, 16, 32
//! links (`Link::uniform_tail`), so that the growth with n is visible; and
//! `paper_fish_internal_step/advance_10ms/<ms>`: the paper's fish advanced
//! by 10 ms with internal steps of 2, 5 and 10 ms.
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

/// A fish on its steady swimming cycle.
fn settled(fish: Result<Fish, fish::model::ModelError>) -> Fish {
    let mut fish = fish.expect("the default fish builds");
    fish.advance(&Inputs::DEFAULT, SETTLE)
        .expect("the default fish swims");
    fish
}

fn paper_fish() -> Fish {
    settled(Fish::new(Params::DEFAULT))
}

fn uniform_fish(n: usize) -> Fish {
    settled(Fish::with_links(
        Params::DEFAULT,
        &Link::uniform_tail(&Params::DEFAULT, n),
    ))
}

/// One computed evaluation (see the module documentation): the inputs
/// alternate with `flip`, so the memo and the wave fit's cache miss.
fn evaluate(fish: &mut Fish, flip: &mut bool) {
    *flip = !*flip;
    let inputs = Inputs {
        amplitude_scale: if *flip { 1.0 + 2f64.powi(-40) } else { 1.0 },
        ..Inputs::DEFAULT
    };
    let before = fish.evaluations();
    fish.refresh_outputs(black_box(&inputs))
        .expect("outputs of a steady fish");
    assert_eq!(fish.evaluations(), before + 1, "a computed evaluation");
}

fn advance(fish: &mut Fish, h: f64) {
    fish.advance(black_box(&Inputs::DEFAULT), black_box(h))
        .expect("a steady fish keeps swimming");
}

fn defaults(c: &mut Criterion) {
    let dt = Params::DEFAULT.internal_step;
    let mut g = c.benchmark_group("paper_fish");
    let mut fish = paper_fish();
    g.bench_function("internal_step", |b| b.iter(|| advance(&mut fish, dt)));
    let mut fish = paper_fish();
    g.bench_function("advance_10ms", |b| b.iter(|| advance(&mut fish, 0.01)));
    let (mut fish, mut flip) = (paper_fish(), false);
    g.bench_function("evaluation", |b| b.iter(|| evaluate(&mut fish, &mut flip)));
    let fish = paper_fish();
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

/// The paper's fish advanced by 10 ms with larger internal steps (the
/// parameter `internal_step`; the default is 1 ms): the cost side of the
/// step-size study in BENCHMARKS.md.
fn internal_steps(c: &mut Criterion) {
    let mut g = c.benchmark_group("paper_fish_internal_step");
    for dt_ms in [2u32, 5, 10] {
        let params = Params {
            internal_step: f64::from(dt_ms) * 1e-3,
            ..Params::DEFAULT
        };
        let mut fish = settled(Fish::new(params));
        g.bench_with_input(BenchmarkId::new("advance_10ms", dt_ms), &dt_ms, |b, _| {
            b.iter(|| advance(&mut fish, 0.01))
        });
    }
    g.finish();
}

fn links(c: &mut Criterion) {
    let dt = Params::DEFAULT.internal_step;
    let mut g = c.benchmark_group("uniform_tail");
    for n in LINKS {
        let mut fish = uniform_fish(n);
        g.bench_with_input(BenchmarkId::new("internal_step", n), &n, |b, _| {
            b.iter(|| advance(&mut fish, dt))
        });
        let mut fish = uniform_fish(n);
        g.bench_with_input(BenchmarkId::new("advance_10ms", n), &n, |b, _| {
            b.iter(|| advance(&mut fish, 0.01))
        });
        let (mut fish, mut flip) = (uniform_fish(n), false);
        g.bench_with_input(BenchmarkId::new("evaluation", n), &n, |b, _| {
            b.iter(|| evaluate(&mut fish, &mut flip))
        });
    }
    g.finish();
}

criterion_group!(benches, defaults, internal_steps, links);
criterion_main!(benches);
