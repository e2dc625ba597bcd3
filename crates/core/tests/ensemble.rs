//! Every run of an ensemble is bit-identical to the same run alone: generated batches of the
//! paper's shape (pendulum with each friction model, the adaptive fuzzy controller pure and with
//! each robust modification, sensor noise and quantisation, actuator saturation, rate limit and
//! delay) with per-run parameters, initial states, Theta-hat(0), Gamma, seeds and lengths, some
//! runs diverging, more runs than lanes.
//! Batches and ensembles need the std feature (threads).
#![cfg(feature = "std")]

use adaptfuzz_core::control::{AdaptiveFuzzyController, Modification};
use adaptfuzz_core::fuzzy::{GridFls, TNorm, TriangularPartition};
use adaptfuzz_core::plant::{CartPole, Friction, LuGreFriction, Pendulum, Plant, StribeckFriction, TanhFriction};
use adaptfuzz_core::sim::{simulate, simulate_batch, simulate_jobs, Actuator, Job, Logs, Sensor, Settings, Signal, Status};

/// A small deterministic generator for the runs' draws.
struct Draw(u64);
impl Draw {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn within(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn stribeck(d: &mut Draw) -> StribeckFriction {
    StribeckFriction::new(d.within(0.0, 0.02), d.within(0.0, 0.01), d.within(0.0, 0.01), d.within(0.05, 0.2)).unwrap()
}

fn friction(kind: usize, d: &mut Draw) -> Option<Friction> {
    match kind % 4 {
        0 => None,
        1 => Some(stribeck(d).into()),
        2 => Some(TanhFriction::new(stribeck(d), 0.01).unwrap().into()),
        _ => Some(LuGreFriction::new(stribeck(d), 1e3, 1.0).unwrap().into()),
    }
}

fn modification(kind: usize) -> Modification {
    match kind {
        0 => Modification::None,
        1 => Modification::BallProjection { radius: 40.0 },
        2 => Modification::BoxProjection { lower: vec![-30.0], upper: vec![30.0] },
        3 => Modification::Sigma { sigma: 0.05 },
        4 => Modification::SwitchingSigma { sigma: 0.1, threshold: 5.0 },
        5 => Modification::EModification { nu: 0.1 },
        6 => Modification::DeadZone { width: 0.002, tau_f: 0.0 },
        _ => Modification::DeadZone { width: 0.002, tau_f: 0.01 },
    }
}

/// One run of the paper's shape with the friction `fk` and the modification `m`, its other
/// values drawn; `wild` makes a run likely to diverge (a huge Gamma, a wide x0).
fn job(d: &mut Draw, fk: usize, m: usize, wild: bool) -> Job {
    let fls = GridFls::new(vec![TriangularPartition::uniform(5, 0.5).unwrap(), TriangularPartition::uniform(5, 2.0).unwrap()], TNorm::AlgebraicProduct).unwrap();
    let theta0: Vec<f64> = (0..25).map(|_| d.within(-0.1, 0.1)).collect();
    let gamma = if wild { vec![d.within(1e5, 1e7)] } else { (0..25).map(|_| d.within(300.0, 3000.0)).collect() };
    let c = AdaptiveFuzzyController::new(fls, vec![26.25, 2.0, 2.0, 0.25], 1.0, gamma, theta0).unwrap().with_modification(modification(m)).unwrap();
    let plant = Pendulum::new(d.within(0.9, 1.1), d.within(0.08, 0.12), 0.5, 9.8, friction(fk, d)).unwrap();
    let nx = plant.dim();
    let t_end = (d.within(0.2, 0.6) / 1e-3).round() * 1e-3;
    let mut settings = Settings::new(1e-3, 1 + (m % 2), t_end, vec![0, 1]).unwrap();
    settings.bounds = vec![(0, core::f64::consts::FRAC_PI_2)];
    settings.log_every = 1 + (fk % 3);
    settings.theta_every = 1 + (m % 3);
    let noisy = d.next() < 0.5;
    let sensor = Sensor::new(if noisy { vec![1e-3; nx] } else { vec![] }, if d.next() < 0.5 { vec![1e-4; nx] } else { vec![] }, (d.next() * 1e9) as u64).unwrap();
    let actuator = if d.next() < 0.5 { Actuator::new(d.within(5.0, 30.0), d.within(500.0, 5000.0), (d.next() * 3.0) as usize).unwrap() } else { Actuator::default() };
    let mut x0 = vec![0.0; nx];
    x0[0] = if wild { d.within(1.2, 1.5) } else { d.within(-0.3, 0.3) };
    Job {
        plant: Box::new(plant),
        controller: Box::new(c),
        reference: Signal::Sine { amplitude: core::f64::consts::PI / 6.0, omega: 1.0, phase: 0.0, offset: 0.0 },
        disturbance: if d.next() < 0.5 { Signal::Sine { amplitude: 0.5, omega: 2.0, phase: 0.3, offset: 0.0 } } else { Signal::Constant(0.0) },
        x0,
        settings,
        sensor,
        actuator,
    }
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn assert_same(k: usize, a: &(Logs, Status), b: &(Logs, Status)) {
    assert_eq!(a.1, b.1, "run {k}: status");
    let (a, b) = (&a.0, &b.0);
    assert_eq!(a.rows, b.rows, "run {k}: rows");
    for (name, x, y) in [("t", &a.t, &b.t), ("x", &a.x, &b.x), ("x_ref", &a.x_ref, &b.x_ref), ("e", &a.e, &b.e), ("u_cmd", &a.u_cmd, &b.u_cmd), ("u", &a.u, &b.u), ("theta", &a.theta, &b.theta), ("theta_t", &a.theta_t, &b.theta_t), ("e1", &a.e1, &b.e1), ("v", &a.v, &b.v)] {
        assert_eq!(bits(x), bits(y), "run {k}: {name}");
    }
}

/// The same jobs alone, through `simulate`, with their controllers as the runs left them.
fn alone(jobs: &mut [Job]) -> Vec<(Logs, Status)> {
    jobs.iter_mut().map(|j| simulate(j.plant.as_ref(), j.controller.as_mut(), &j.reference, &j.disturbance, &j.x0, &j.settings, &j.sensor, &j.actuator).unwrap()).collect()
}

#[test]
fn every_lane_is_its_run_alone_for_each_friction_and_modification() {
    let mut d = Draw(0x2545f4914f6cdd1d);
    for m in 0..8 {
        // 11 runs of one shape (more than two ensembles' lanes), every friction model, a few
        // likely to diverge
        let make = |d: &mut Draw| -> Vec<Job> { (0..11).map(|i| job(d, i, m, i % 5 == 4)).collect() };
        let seed = d.0;
        let mut batch = make(&mut d);
        let mut single = make(&mut Draw(seed));
        let got = simulate_batch(&mut batch, true);
        let want = alone(&mut single);
        let mut diverged = 0;
        for (k, (g, w)) in got.iter().zip(&want).enumerate() {
            let g = g.as_ref().unwrap();
            assert_same(k, g, w);
            diverged += usize::from(g.1 != Status::Ok);
            // the controllers are left as the runs alone leave them
            assert_eq!(bits(batch[k].controller.params()), bits(single[k].controller.params()), "run {k}: theta");
            assert_eq!(batch[k].controller.state(), single[k].controller.state(), "run {k}: state");
            assert_eq!(batch[k].controller.e1().to_bits(), single[k].controller.e1().to_bits(), "run {k}: e1");
        }
        assert!(diverged > 0 && diverged < 11, "modification {m}: {diverged} of 11 diverged");
    }
}

/// Runs of two shapes in one batch (pendulums and cart-poles), each result in its place.
#[test]
fn mixed_shapes_keep_their_order() {
    let mut d = Draw(7);
    let make = |d: &mut Draw| -> Vec<Job> {
        let mut v: Vec<Job> = (0..6).map(|i| job(d, 1, i % 2, false)).collect();
        // three cart-poles (a shape of their own, in lanes too) among the pendulums
        for (at, angle) in [(2, 0.1), (4, -0.05), (7, 0.2)] {
            let mut other = job(d, 0, 0, false);
            other.plant = Box::new(CartPole { track: f64::INFINITY, ..CartPole::default() });
            other.x0 = vec![0.0, 0.0, angle, 0.0];
            other.settings.tracked = vec![2, 3];
            other.settings.bounds = vec![(2, 1.0)];
            other.sensor = Sensor::default();
            v.insert(at, other);
        }
        v
    };
    let seed = d.0;
    let mut batch = make(&mut d);
    let mut single = make(&mut Draw(seed));
    let got = simulate_jobs(&mut batch, true, &|k, logs, status| (k, logs, status));
    let want = alone(&mut single);
    for (k, (g, w)) in got.into_iter().zip(&want).enumerate() {
        let (i, logs, status) = g.unwrap();
        assert_eq!(i, k);
        assert_same(k, &(logs, status), w);
    }
}
