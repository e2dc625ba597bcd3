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
        poles: vec![-1.0, -2.0],
        gamma: vec![10.0],
        b_hat: 2.0,
    }
}

fn order3() -> Case {
    Case {
        plant: CompanionPlant::new(vec![-2.0, 1.0, -0.5], vec![Nonlinearity::Sin, Nonlinearity::Tanh, Nonlinearity::Identity], 1.5).unwrap(),
        poles: vec![-1.0, -1.5, -2.0],
        gamma: vec![30.0],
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

/// Theta-hat stays in the ball that V(t) <= V(0) allows: ||Theta-tilde||^2 <= gamma_max V(0) / (|b|/|b-hat|).
fn assert_bounded(l: &Logs, truth: &[f64], case: &Case, b_true: f64) {
    let scale = b_true.abs() / case.b_hat.abs();
    let g = case.gamma.iter().cloned().fold(0.0, f64::max);
    let bound = (g * l.v[0] / scale).sqrt() * (1.0 + 1e-6);
    for row in l.theta.chunks(l.n_theta) {
        let d: f64 = row.iter().zip(truth).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
        assert!(d <= bound, "||theta - theta*|| = {d} > {bound}");
    }
}

fn check_theorem1(name: &str, case: Case, t_end: f64, steady: f64) {
    let b = case.plant.b();
    let (l, st, truth) = run(&case, b, &rich(), TimeMode::Continuous, t_end, 1e-3, 1);
    assert_eq!(st, Status::Ok);
    let e = max_abs_e_after(&l, steady);
    let rise = largest_rise(&l.v);
    println!("{name} continuous: max|e| after {steady} s = {e:.3e}, largest rise of V = {rise:.3e} (V(0) = {:.4})", l.v[0]);
    assert!(e < 1e-4, "{name}: max |e| after {steady} s = {e}");
    assert!(rise <= 1e-9 * l.v[0], "{name}: V rose by {rise}");
    assert!(l.v[l.rows - 1] < 1e-3 * l.v[0]);
    assert_bounded(&l, &truth, &case, b);
    assert_eq!(l.n_psi, case.plant.order() + 1);
    assert_eq!(l.regressor.len(), l.rows * l.n_psi);

    // sampled-data: the same plant converges; V may rise by O(Ts^2) terms
    let (l, st, _) = run(&case, b, &rich(), TimeMode::SampledData, t_end, 1e-3, 1);
    assert_eq!(st, Status::Ok);
    let e = max_abs_e_after(&l, steady);
    let rise = largest_rise(&l.v);
    println!("{name} sampled-data (Ts = 1 ms): max|e| after {steady} s = {e:.3e}, largest rise of V = {rise:.3e} ({:.3e} of V(0))", rise / l.v[0]);
    assert!(e < 1e-3, "{name} sampled: max |e| after {steady} s = {e}");
}

#[test]
fn theorem1_order2() {
    check_theorem1("order 2", order2(), 80.0, 60.0);
}

#[test]
fn theorem1_order3() {
    check_theorem1("order 3", order3(), 100.0, 80.0);
}

#[test]
fn persistent_excitation_decides_parameter_convergence() {
    let case = order2();
    let (l, _, truth) = run(&case, case.plant.b(), &rich(), TimeMode::Continuous, 80.0, 1e-3, 1);
    let rich_err = rel_param_error(&l, &truth);
    let (l, st, truth) = run(&case, case.plant.b(), &Signal::Constant(1.0), TimeMode::Continuous, 80.0, 1e-3, 1);
    assert_eq!(st, Status::Ok);
    let const_err = rel_param_error(&l, &truth);
    let e = max_abs_e_after(&l, 60.0);
    println!("constant reference: final Theta-hat {:?} against {truth:?}", final_theta(&l));
    println!("rich reference: largest relative parameter error {rich_err:.2e}; constant reference: {const_err:.2e} with max|e| after 60 s = {e:.2e}");
    assert!(rich_err < 0.01, "rich reference: parameters off by {rich_err}");
    assert!(e < 1e-4, "constant reference: error {e}");
    assert!(const_err > 0.1, "constant reference: parameters converged ({const_err}) without excitation");
}

#[test]
fn unknown_b_only_its_sign() {
    let case = order2();
    for f in [0.5, 1.0, 2.0, 5.0] {
        let b = f * case.plant.b();
        let (l, st, _) = run(&case, b, &rich(), TimeMode::Continuous, 150.0, 1e-3, 1);
        assert_eq!(st, Status::Ok, "b = {f} x nominal");
        let e = max_abs_e_after(&l, 120.0);
        println!("b = {f} x nominal (b-hat = nominal): max|e| after 120 s = {e:.2e}, largest rise of V {:.1e} of V(0)", largest_rise(&l.v) / l.v[0]);
        assert!(e < 1e-3, "b = {f} x nominal: {e}");
        assert!(largest_rise(&l.v) <= 1e-9 * l.v[0]);
    }
}

#[test]
fn projection_keeps_theta_in_the_ball() {
    let case = order2();
    let n = case.plant.order();
    let k = gains_from_poles(&case.poles);
    let p = lyapunov_p(&k, 1.0);
    for mode in [TimeMode::SampledData, TimeMode::Continuous] {
        let mut c = RegressorAdaptiveController::new(case.plant.functions().to_vec(), k.clone(), p.clone(), case.b_hat, vec![50.0], vec![0.0; n + 1])
            .unwrap()
            .with_modification(Modification::BallProjection { radius: 1.0 })
            .unwrap();
        let mut s = Settings::new(1e-3, 1, 20.0, (0..n).collect()).unwrap();
        s.mode = mode;
        let (l, st) = simulate(&case.plant, &mut c, &rich(), &Signal::Constant(0.0), &[0.3, 0.0], &s, &Sensor::default(), &Actuator::default()).unwrap();
        assert_eq!(st, Status::Ok);
        let worst = l.theta.chunks(l.n_theta).map(|r| r.iter().map(|v| v * v).sum::<f64>().sqrt()).fold(0.0, f64::max);
        println!("{mode:?}: max ||theta|| = {worst} with radius 1 (true ||theta|| = {})", case.plant.true_parameters().iter().map(|v| v * v).sum::<f64>().sqrt());
        let tol = if mode == TimeMode::SampledData { 1e-12 } else { 1e-6 };
        assert!(worst <= 1.0 + tol, "{mode:?}: {worst}");
        assert!(c.params().iter().all(|v| v.is_finite()));
    }
}
