//! What one core of this machine does per nanosecond, for the floor of the
//! physics in BENCHMARKS.md ("A floor of the physics"): scalar multiply-adds (a multiply
//! then an add, 2 flops: the crate is built for baseline x86-64, SSE2
//! without FMA, and rustc does not fuse them; `f64::mul_add` would call
//! libm's software `fma`) in eight independent chains (the throughput a
//! well-scheduled evaluation can reach) and in one dependent chain (the
//! latency a sequential one pays), and the transcendentals and roots an
//! evaluation needs (libm's `sin_cos`, `tanh`, `atan2`; `sqrt` and a
//! division), each over 256 varied arguments so that no call is folded
//! away.
//!
//! Run: `cargo bench --bench core -- --warm-up-time 1 --measurement-time 3`.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};

/// Multiply-adds per benchmark iteration.
const FMAS: usize = 4096;
/// Arguments per transcendental benchmark iteration.
const ARGS: usize = 256;

fn arguments() -> Vec<f64> {
    (0..ARGS)
        .map(|k| -3.0 + 6.0 * k as f64 / ARGS as f64)
        .collect()
}

fn fma(c: &mut Criterion) {
    let mut g = c.benchmark_group("core");
    g.throughput(Throughput::Elements(FMAS as u64));
    let (a, b) = (black_box(0.999_999_9), black_box(1e-9));
    g.bench_function("mul_add_8_chains", |bench| {
        bench.iter(|| {
            let mut acc = [1.0f64, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0];
            for _ in 0..FMAS / 8 {
                for x in &mut acc {
                    *x = *x * a + b;
                }
            }
            black_box(acc)
        })
    });
    g.bench_function("mul_add_1_chain", |bench| {
        bench.iter(|| {
            let mut x = 1.0f64;
            for _ in 0..FMAS {
                x = x * a + b;
            }
            black_box(x)
        })
    });
    g.finish();
}

fn transcendentals(c: &mut Criterion) {
    let args = arguments();
    let mut g = c.benchmark_group("core");
    g.throughput(Throughput::Elements(ARGS as u64));
    g.bench_function("sin_cos", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for &x in black_box(&args) {
                let (sin, cos) = x.sin_cos();
                s += sin + cos;
            }
            s
        })
    });
    g.bench_function("tanh", |b| {
        b.iter(|| black_box(&args).iter().map(|x| x.tanh()).sum::<f64>())
    });
    g.bench_function("atan2", |b| {
        b.iter(|| black_box(&args).iter().map(|x| x.atan2(0.7)).sum::<f64>())
    });
    g.bench_function("sqrt", |b| {
        b.iter(|| black_box(&args).iter().map(|x| x.abs().sqrt()).sum::<f64>())
    });
    g.bench_function("division", |b| {
        b.iter(|| {
            black_box(&args)
                .iter()
                .map(|x| 1.0 / (x + 3.5))
                .sum::<f64>()
        })
    });
    g.finish();
}

criterion_group!(benches, fma, transcendentals);
criterion_main!(benches);
