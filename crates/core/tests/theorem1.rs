//! Theorem 1 checked numerically on matched companion-form plants (docs/theory.md).
mod common;

use adaptfuzz_core::control::{Controller, Modification, RegressorAdaptiveController};
use adaptfuzz_core::plant::{CompanionPlant, Nonlinearity};
use adaptfuzz_core::sim::{simulate, Actuator, Logs, Sensor, Settings, Signal, Status, TimeMode};
use common::{gains_from_poles, lyapunov_p};

fn sine(a: f64, w: f64, ph: f64) -> Signal {
    Signal::Sine { amplitude: a, omega: w, phase: ph, offset: 0.0 }
}

/// A sum of sinusoids: rich enough to excite n + 1 parameters (n <= 3).
fn rich() -> Signal {
    Signal::Sum(vec![sine(1.0, 0.5, 0.0), sine(0.5, 1.1, 0.5), sine(0.2, 2.0, 1.0)])
}

struct Case {
    plant: CompanionPlant,
    poles: Vec<f64>,
    gamma: Vec<f64>,
    b_hat: f64,
}

fn order2() -> Case {
    Case {
        plant: CompanionPlant::new(vec![-4.0, 0.8], vec![Nonlinearity::Sin, Nonlinearity::SignedSquare], 2.0).unwrap(),
        poles: vec![-2.0, -3.0],
        gamma: vec![20.0],
        b_hat: 2.0,
    }
}

fn order3() -> Case {
    Case {
        plant: CompanionPlant::new(vec![-2.0, 1.0, -0.5], vec![Nonlinearity::Sin, Nonlinearity::Tanh, Nonlinearity::Identity], 1.5).unwrap(),
        poles: vec![-2.0, -2.5, -3.0],
        gamma: vec![100.0],
        b_hat: 1.5,
    }
}

fn run(case: &Case, b_true: f64, reference: &Signal, mode: TimeMode, t_end: f64, ts: f64, substeps: usize) -> (Logs, Status, Vec<f64>) {
    let n = case.plant.order();
    let plant = CompanionPlant::new(case.plant.a().to_vec(), case.plant.functions().to_vec(), b_true).unwrap();
    let k = gains_from_poles(&case.poles);
    let p = lyapunov_p(&k, 1.0);
    let truth = plant.true_parameters();
    let mut c = RegressorAdaptiveController::new(plant.functions().to_vec(), k, p, case.b_hat, case.gamma.clone(), vec![0.0; n + 1])
        .unwrap()
        .with_true_parameters(truth.clone())
        .unwrap();
    let mut s = Settings::new(ts, substeps, t_end, (0..n).collect()).unwrap();
    s.mode = mode;
    let mut x0 = vec![0.0; n];
    x0[0] = 0.3;
    let (logs, status) = simulate(&plant, &mut c, reference, &Signal::Constant(0.0), &x0, &s, &Sensor::default(), &Actuator::default()).unwrap();
    (logs, status, truth)
}

fn max_abs_e_after(l: &Logs, t0: f64) -> f64 {
    let mut m = 0.0f64;
    for r in 0..l.rows {
        if l.t[r] >= t0 {
            for j in 0..l.n {
                m = m.max(l.e[r * l.n + j].abs());
            }
        }
    }
    m
}

fn largest_rise(v: &[f64]) -> f64 {
    v.windows(2).map(|w| w[1] - w[0]).fold(f64::NEG_INFINITY, f64::max)
}

fn final_theta(l: &Logs) -> &[f64] {
    &l.theta[l.theta.len() - l.n_theta..]
}

fn rel_param_error(l: &Logs, truth: &[f64]) -> f64 {
    final_theta(l).iter().zip(truth).map(|(a, b)| ((a - b) / b).abs()).fold(0.0, f64::max)
}

#[test]
fn explore3() {
    for poles in [vec![-1.0, -2.0], vec![-2.0, -3.0]] {
    for g in [3.0, 10.0, 30.0, 100.0] {
        for amp in [1.0] {
            let mut c = order2();
            c.gamma = vec![g];
            c.poles = poles.clone();
            let r = Signal::Scaled(amp, Box::new(rich()));
            let (l, st, truth) = run(&c, c.plant.b(), &r, TimeMode::Continuous, 100.0, 1e-3, 1);
            println!("{poles:?} g={g} amp={amp} {st:?} maxe(>50)={:.3e} maxe(>80)={:.3e} rise={:.3e} param={:.3e}", max_abs_e_after(&l, 50.0), max_abs_e_after(&l, 80.0), largest_rise(&l.v), rel_param_error(&l, &truth));
        }
    }
    }
}

#[test]
fn explore() {
    for (name, case) in [("order2", order2()), ("order3", order3())] {
        for mode in [TimeMode::Continuous, TimeMode::SampledData] {
            let (l, st, truth) = run(&case, case.plant.b(), &rich(), mode, 60.0, 1e-3, 1);
            println!("{name} {mode:?} {st:?} maxe(>30)={:.3e} rise={:.3e} V0={:.3e} Vend={:.3e} param={:.3e} theta={:?} truth={truth:?}",
                max_abs_e_after(&l, 30.0), largest_rise(&l.v), l.v[0], l.v[l.rows-1], rel_param_error(&l, &truth), final_theta(&l));
        }
    }
}
