//! The adaptive fuzzy controller per control step: 3 inputs x 5 sets (125 rules, 8 firing) against
//! 2 inputs x 5 sets (25 rules, 4 firing); the controller step alone and the closed loop per
//! step (controller + one RK4 step of a companion-form plant of the same order).

use adaptfuzz_core::control::{AdaptiveFuzzyController, Controller, StepInput};
use adaptfuzz_core::fuzzy::{GridFls, TNorm, TriangularPartition};
use adaptfuzz_core::plant::{CompanionPlant, Nonlinearity};
use adaptfuzz_core::sim::{simulate, Actuator, Sensor, Settings, Signal};
use criterion::{criterion_group, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;

fn controller(n: usize) -> AdaptiveFuzzyController {
    let spans = [0.5, 2.0, 8.0];
    let parts = (0..n).map(|i| TriangularPartition::uniform(5, spans[i]).unwrap()).collect();
    let fls = GridFls::new(parts, TNorm::AlgebraicProduct).unwrap();
    let r = fls.n_rules();
    // any SPD P: the cost does not depend on its values
    let mut p = vec![0.0; n * n];
    for i in 0..n {
        p[i * n + i] = 1.0 + i as f64;
    }
    let theta0: Vec<f64> = (0..r).map(|i| 0.01 * ((i * 7 % 11) as f64 / 5.0 - 1.0)).collect();
    AdaptiveFuzzyController::new(fls, p, 1.0, vec![100.0], theta0).unwrap()
}

fn bench_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("adaptive_fls_step");
    const K: usize = 1024;
    g.throughput(Throughput::Elements(K as u64));
    for n in [2usize, 3] {
        let es: Vec<[f64; 3]> = (0..K)
            .map(|i| [((i * 37) % 100) as f64 / 100.0 - 0.5, ((i * 53) % 100) as f64 / 25.0 - 2.0, ((i * 71) % 100) as f64 / 6.0 - 8.0])
            .collect();
        let rules = 5usize.pow(n as u32);
        g.bench_with_input(BenchmarkId::new("controller_step", format!("order{n}_{rules}_rules")), &es, |b, es| {
            let mut ctl = controller(n);
            let y = [0.0; 3];
            let r = [0.0; 4];
            b.iter(|| {
                let mut s = 0.0;
                for e in es {
                    let input = StepInput { t: 0.0, y: &y[..n], reference: &r[..n + 1], e: &e[..n] };
                    s += ctl.step(black_box(&input), 1e-3).unwrap();
                }
                ctl.reset();
                black_box(s)
            })
        });
    }
    g.finish();
}

fn bench_loop(c: &mut Criterion) {
    let mut g = c.benchmark_group("adaptive_fls_loop");
    let t_end = 5.0;
    g.throughput(Throughput::Elements((t_end / 1e-3) as u64));
    for n in [2usize, 3] {
        let f = [Nonlinearity::Sin, Nonlinearity::SignedSquare, Nonlinearity::Identity];
        let plant = CompanionPlant::new(vec![-1.0; n], f[..n].to_vec(), 1.0).unwrap();
        let reference = Signal::Sine { amplitude: 0.2, omega: 1.0, phase: 0.0, offset: 0.0 };
        let settings = Settings::new(1e-3, 1, t_end, (0..n).collect()).unwrap();
        let rules = 5usize.pow(n as u32);
        g.bench_function(BenchmarkId::new("loop_step", format!("order{n}_{rules}_rules")), |b| {
            b.iter(|| {
                let mut ctl = controller(n);
                let out = simulate(&plant, &mut ctl, &reference, &Signal::Constant(0.0), &vec![0.0; n], &settings, &Sensor::default(), &Actuator::default()).unwrap();
                black_box(out)
            })
        });
    }
    g.finish();
}

/// The ratio on a shared, noisy machine: order-2 and order-3 batches alternate, and the median of
/// the per-round ratios is printed (load changes between rounds cancel).
fn interleaved_ratio() {
    use std::time::Instant;
    const K: usize = 1024;
    let es: Vec<[f64; 3]> = (0..K)
        .map(|i| [((i * 37) % 100) as f64 / 100.0 - 0.5, ((i * 53) % 100) as f64 / 25.0 - 2.0, ((i * 71) % 100) as f64 / 6.0 - 8.0])
        .collect();
    let mut ctls = [controller(2), controller(3)];
    let (y, r) = ([0.0; 3], [0.0; 4]);
    let batch = |n: usize, ctl: &mut AdaptiveFuzzyController| -> f64 {
        let t0 = Instant::now();
        let mut s = 0.0;
        for _ in 0..20 {
            for e in &es {
                let input = StepInput { t: 0.0, y: &y[..n], reference: &r[..n + 1], e: &e[..n] };
                s += ctl.step(black_box(&input), 1e-3).unwrap();
            }
            ctl.reset();
        }
        black_box(s);
        t0.elapsed().as_secs_f64() / (20 * K) as f64
    };
    let (mut t2, mut t3, mut ratio) = (Vec::new(), Vec::new(), Vec::new());
    for round in 0..301 {
        let (a, b) = if round % 2 == 0 {
            let a = batch(2, &mut ctls[0]);
            (a, batch(3, &mut ctls[1]))
        } else {
            let b = batch(3, &mut ctls[1]);
            (batch(2, &mut ctls[0]), b)
        };
        t2.push(a);
        t3.push(b);
        ratio.push(b / a);
    }
    let med = |v: &mut Vec<f64>| {
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v[v.len() / 2]
    };
    println!(
        "interleaved controller step, median of 301 rounds: order 2 (25 rules) {:.1} ns, order 3 (125 rules) {:.1} ns, ratio {:.3}",
        med(&mut t2) * 1e9,
        med(&mut t3) * 1e9,
        med(&mut ratio)
    );
}

criterion_group!(benches, bench_step, bench_loop);

fn main() {
    benches();
    interleaved_ratio();
    Criterion::default().configure_from_args().final_summary();
}
