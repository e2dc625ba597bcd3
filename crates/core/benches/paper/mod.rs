//! The paper's closed loop (Section 4) built once for the criterion bench and the timing example
//! (examples/paper_loop.rs): pendulum eq. (24) with hinge Stribeck friction, the 25-rule adaptive
//! FLS, x1* = (pi/6) sin t, the disturbance 0.5 sin 2t plus a step at 10 s, 20 s at 1 kHz.

use adaptfuzz_core::control::AdaptiveFuzzyController;
use adaptfuzz_core::fuzzy::{GridFls, TNorm, TriangularPartition};
use adaptfuzz_core::plant::{Friction, Pendulum, StribeckFriction};
use adaptfuzz_core::sim::{Settings, Signal};
use std::f64::consts::PI;

/// The adaptive FLS controller: P of poles (-5, -5) and Q = diag(100, 1), gamma = 3000,
/// Theta-hat(0) a fixed small pattern (the C loop of benchmarks/c starts from the same).
pub fn paper_controller() -> AdaptiveFuzzyController {
    let fls = GridFls::new(
        vec![TriangularPartition::uniform(5, 0.5).unwrap(), TriangularPartition::uniform(5, 2.0).unwrap()],
        TNorm::AlgebraicProduct,
    )
    .unwrap();
    let p = vec![22.6, 2.0, 2.0, 0.25];
    let theta0: Vec<f64> = (0..25).map(|i| 0.01 * ((i * 7 % 11) as f64 / 5.0 - 1.0)).collect();
    AdaptiveFuzzyController::new(fls, p, 1.0, vec![3000.0], theta0).unwrap()
}

/// The plant, the reference, the disturbance and the settings (|x1| <= pi/2).
pub fn paper_setup() -> (Pendulum, Signal, Signal, Settings) {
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

/// x(0) = [pi/12, 0].
pub const X0: [f64; 2] = [PI / 12.0, 0.0];
