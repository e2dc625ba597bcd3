//! The paper's closed loop per control step (one RK4 substep), and the grid fuzzy system alone.

mod paper;

use adaptfuzz_core::control::{Controller, StepInput};
use adaptfuzz_core::sim::{simulate, Actuator, Sensor};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use paper::{paper_controller, paper_setup, X0};
use std::hint::black_box;

fn bench_loop(c: &mut Criterion) {
    let (plant, reference, disturbance, settings) = paper_setup();
    let steps = settings.n_steps() as u64;
    let mut g = c.benchmark_group("closed_loop");
    g.throughput(Throughput::Elements(steps));
    g.bench_function("paper_20s_1kHz_rk4x1", |b| {
        b.iter(|| {
            let mut ctl = paper_controller();
            let out = simulate(&plant, &mut ctl, &reference, &disturbance, &X0, &settings, &Sensor::default(), &Actuator::default()).unwrap();
            black_box(out)
        })
    });
    g.finish();
}

fn bench_fls(c: &mut Criterion) {
    let ctl = paper_controller();
    let fls = ctl.fls().clone();
    let theta = ctl.params().to_vec();
    let xs: Vec<[f64; 2]> = (0..1024).map(|i| [((i * 37) % 100) as f64 / 100.0 - 0.5, ((i * 53) % 100) as f64 / 25.0 - 2.0]).collect();
    let mut g = c.benchmark_group("grid_fls");
    g.throughput(Throughput::Elements(xs.len() as u64));
    g.bench_with_input(BenchmarkId::new("output_25_rules", xs.len()), &xs, |b, xs| {
        b.iter(|| {
            let mut s = 0.0;
            for x in xs {
                s += fls.output(black_box(x), &theta).unwrap();
            }
            black_box(s)
        })
    });
    let mut ctl2 = paper_controller();
    g.bench_with_input(BenchmarkId::new("controller_step", xs.len()), &xs, |b, xs| {
        b.iter(|| {
            let mut s = 0.0;
            for x in xs {
                let input = StepInput { t: 0.0, y: x, reference: &[0.0; 3], e: black_box(x) };
                s += ctl2.step(&input, 1e-9).unwrap();
            }
            black_box(s)
        })
    });
    g.finish();
}

criterion_group!(benches, bench_loop, bench_fls);
criterion_main!(benches);
