//! Baseline controllers behind the same [`Controller`](super::Controller) interface as the
//! paper's adaptive FLS, so that a comparison changes one table of a configuration.
//!
//! Sign convention (all of them): e = x - x*. The PID and Wang's controller assume the plant's
//! input gain on the highest tracked derivative positive (eq. 24 and the cart-pole's angle
//! channel), so a positive error calls for a negative u. The sliding mode takes the sign of that
//! gain as its `b_hat`'s, the hybrid through its adaptive FLS's `b_hat`; the LQR and feedback
//! linearisation read it off their model.

pub mod feedback_linearization;
pub mod hybrid;
pub mod lqr;
pub mod pid;
pub mod sliding_mode;
pub mod swing_up;
pub mod wang;

pub use feedback_linearization::FeedbackLinearization;
pub use hybrid::Hybrid;
pub use lqr::Lqr;
pub use pid::Pid;
pub use sliding_mode::SlidingMode;
pub use swing_up::SwingUp;
pub use wang::WangController;

use crate::Error;
use alloc::format;

/// `set_state` of a controller without state: only the empty state.
pub(crate) fn no_state(state: &[f64]) -> crate::Result<()> {
    crate::error::check::len("state", state, 0)
}

/// Most plant states a baseline handles with its fixed-size scratch.
pub const MAX_STATES: usize = 8;

/// Wrap an angle into (-pi, pi].
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    #[cfg(not(feature = "std"))]
    #[allow(unused_imports)] // unused when a dev-dependency brings std into the build
    use num_traits::Float;
    let s = a.sin();
    let c = a.cos();
    s.atan2(c)
}

/// Error unless the input carries at least `n` tracking errors.
#[inline]
pub(crate) fn need_errors(name: &str, e: &[f64], n: usize) -> crate::Result<()> {
    if e.len() < n {
        return Err(Error::new(name, format!("needs {n} tracked states, the loop gives {}", e.len())));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    //! Each baseline holds the nominal pendulum (eq. 24, Table 2) on the paper's reference
    //! (pi/6) sin t from x(0) = [pi/12, 0]; gains from the design notes in each test.
    use super::*;
    use crate::control::{AdaptiveFuzzyController, Controller};
    use crate::fuzzy::{GridFls, TNorm, TriangularPartition};
    use crate::plant::Pendulum;
    use crate::sim::{simulate, Actuator, Sensor, Settings, Signal, Status};
    use alloc::{boxed::Box, vec, vec::Vec};
    use core::f64::consts::PI;

    pub(crate) fn afc() -> AdaptiveFuzzyController {
        let fls = GridFls::new(vec![TriangularPartition::uniform(5, 0.5).unwrap(), TriangularPartition::uniform(5, 2.0).unwrap()], TNorm::AlgebraicProduct).unwrap();
        // P for k = [25, 10], Q = diag(10, 1) (scipy solve_continuous_lyapunov)
        AdaptiveFuzzyController::new(fls, vec![3.75, 0.2, 0.2, 0.07], 1.0, vec![20000.0], vec![0.0; 25]).unwrap()
    }

    pub(crate) fn wang_default() -> WangController {
        let c: Vec<f64> = (0..7).map(|i| -PI / 4.0 + i as f64 * PI / 12.0).collect();
        // k = [2, 1], Q = diag(10, 10): P = 10 [[1.75, 0.25], [0.25, 0.75]]
        WangController::new(vec![c.clone(), c], vec![PI / 24.0 * 2.0; 2], false, vec![17.5, 2.5, 2.5, 7.5], vec![2.0, 1.0], 1000.0, 50.0, 16.0, 1.1, 2.0, vec![0.0; 49]).unwrap()
    }

    pub(crate) fn all() -> Vec<(&'static str, Box<dyn Controller>)> {
        vec![
            ("pid", Box::new(Pid::new(400.0, 400.0, 40.0, f64::INFINITY, 0.1).unwrap())),
            // scipy solve_continuous_are on the upright linearisation, Q = diag(100, 1), R = 0.01
            // feedforward [-a/b, 0, 1/b] of the same linearisation x'' = 15.7756 x + 1.46341 u
            ("lqr", Box::new(Lqr::new(vec![111.35936369, 15.88052677], vec![], vec![], 0.0, vec![-15.77560976 / 1.46341463, 0.0, 1.0 / 1.46341463]).unwrap())),
            ("sliding-mode", Box::new(SlidingMode::new(vec![5.0], 30.0, 0.1, 1.46).unwrap())),
            ("feedback-linearization", Box::new(FeedbackLinearization::new(Box::new(Pendulum::default()), vec![25.0, 10.0], 1, 1e-6).unwrap())),
            ("wang", Box::new(wang_default())),
            ("hybrid", Box::new(Hybrid::new(afc(), Lqr::pd(40.0, 8.0).unwrap()))),
        ]
    }

    /// RMS of e1 over the last half of a 20 s run, or the failure.
    pub(crate) fn rms_tail(c: &mut dyn Controller) -> Result<(f64, f64), Status> {
        let p = Pendulum::default();
        let s = Settings::new(0.01, 10, 20.0, vec![0, 1]).unwrap();
        let r = Signal::Sine { amplitude: PI / 6.0, omega: 1.0, phase: 0.0, offset: 0.0 };
        let (logs, status) = simulate(&p, c, &r, &Signal::Constant(0.0), &[PI / 12.0, 0.0], &s, &Sensor::default(), &Actuator::default()).unwrap();
        if status != Status::Ok {
            return Err(status);
        }
        let half = logs.rows / 2;
        let rms = ((half..logs.rows).map(|k| logs.e[2 * k].powi(2)).sum::<f64>() / (logs.rows - half) as f64).sqrt();
        let umax = logs.u.iter().fold(0.0f64, |a, u| a.max(u.abs()));
        Ok((rms, umax))
    }

    #[test]
    fn each_baseline_holds_the_nominal_pendulum() {
        for (name, mut c) in all() {
            let (rms, umax) = rms_tail(&mut *c).unwrap_or_else(|s| panic!("{name}: {s:?}"));
            std::println!("{name}: rms e1 over 10-20 s = {rms:.2e} rad, max |u| = {umax:.1} N");
            assert!(rms < 0.03, "{name}: rms {rms}");
        }
    }

    #[test]
    fn wrap() {
        assert!((wrap_angle(2.0 * PI + 0.1) - 0.1).abs() < 1e-12);
        assert!((wrap_angle(-PI - 0.1) - (PI - 0.1)).abs() < 1e-12);
    }
}
