//! The paper's closed loop per control step (one RK4 substep), and the grid fuzzy system alone.

use adaptfuzz_core::control::{AdaptiveFuzzyController, Controller, StepInput};
use adaptfuzz_core::fuzzy::{GridFls, TNorm, TriangularPartition};
use adaptfuzz_core::plant::{Friction, Pendulum, StribeckFriction};
use adaptfuzz_core::sim::{simulate, Actuator, Sensor, Settings, Signal};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::f64::consts::PI;
use std::hint::black_box;

fn paper_controller() -> AdaptiveFuzzyController {
    let fls = GridFls::new(
        vec![TriangularPartition::uniform(5, 0.5).unwrap(), TriangularPartition::uniform(5, 2.0).unwrap()],
        TNorm::AlgebraicProduct,
    )
    .unwrap();
    // P of poles (-5, -5), Q = diag(100, 1)
    let p = vec![22.6, 2.0, 2.0, 0.25];
    let theta0: Vec<f64> = (0..25).map(|i| 0.01 * ((i * 7 % 11) as f64 / 5.0 - 1.0)).collect();
    AdaptiveFuzzyController::new(fls, p, 1.0, vec![3000.0], theta0).unwrap()
}

fn paper_setup() -> (Pendulum, Signal, Signal, Settings) {
    let plant = Pendulum::new(1.0, 0.1, 0.5, 9.8, Some(Friction::Stribeck(StribeckFriction::new(0.01, 0.005, 0.005, 0.1).unwrap()))).unwrap();
    let reference = Signal::Sine { amplitude: PI / 6.0, omega: 1.0, phase: 0.0, offset: 0.0 };
    let disturbance = Signal::Sum(vec![
        Signal::Sine { amplitude: 0.5, omega: 2.0, phase: 0.0, offset: 0.0 },
        Signal::Step { time: 10.0, before: 0.0, after: 0.5 },
    ]);
    let mut settings = Settings::new(1e-3, 1, 20.0, vec![0, 1]).unwrap();
    settings.bounds = vec![(0, PI / 2.0)];
    (plant, reference, disturbance, settings)
}

fn bench_loop(c: &mut Criterion) {
    let (plant, reference, disturbance, settings) = paper_setup();
    let steps = settings.n_steps() as u64;
    let mut g = c.benchmark_group("closed_loop");
    g.throughput(Throughput::Elements(steps));
    g.bench_function("paper_20s_1kHz_rk4x1", |b| {
        b.iter(|| {
            let mut ctl = paper_controller();
            let out = simulate(&plant, &mut ctl, &reference, &disturbance, &[PI / 12.0, 0.0], &settings, &Sensor::default(), &Actuator::default()).unwrap();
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
