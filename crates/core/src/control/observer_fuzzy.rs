//! Output-feedback adaptive fuzzy control with an observer of the tracking error (in the line
//! of Leu, Lee & Wang, IEEE TSMC-B 1999, and Tong, Li & Wang, FSS 2000): only e_1 = x_1 - x*_1 is
//! measured; a Luenberger observer estimates e_2 .. e_n, and the direct adaptive fuzzy law runs on
//! the estimate. It is the design the paper avoids (it needs no observer), set beside it.
//!
//! With e = x - x*, e_n' = f(x) + b u - x*_n'. The observer takes the nominal part of that:
//!
//! e-hat' = A_0 e-hat + B (b0 u - x*_n') + L (e_1 - e-hat_1)
//!
//! (A_0 the chain of integrators, B = [0 .. 0 1]^T, b0 a nominal input gain, 0 for none, L the
//! observer's gains: with large L a high-gain observer whose error the unknown f drives only
//! weakly). The control is u = theta . xi(e-hat), xi the normalised fuzzy basis on the estimated
//! error ([`GaussianGrid`], the inputs of the paper's fuzzy system), and the law Theta-hat' = -Gamma xi E1-hat, E1-hat = b_hat p_n . e-hat
//! (the shared [`AdaptiveLaw`]) is the state-feedback law with the estimate put for the error
//! (certainty equivalence). The observer advances over each period in `substeps` Euler steps
//! with u and e_1 held: the controller runs in the sampled-data mode only.

use super::filtered_error::FilteredError;
use super::gaussian_basis::GaussianGrid;
use super::law::{AdaptiveLaw, Regressor};
use super::law_controller::law_accessors;
use super::{Controller, StepInput};
use crate::error::check;
use crate::Error;
use alloc::vec::Vec;

#[derive(Clone, Debug)]
pub struct ObserverFuzzyController {
    basis: GaussianGrid,
    law: AdaptiveLaw,
    /// The observer's gains L (n).
    observer_gains: Vec<f64>,
    /// The nominal input gain b0 of the observer.
    b0: f64,
    /// Euler steps of the observer per control period.
    substeps: usize,
    /// The error's estimate e-hat (n).
    e_hat: Vec<f64>,
    started: bool,
    xi: Vec<f64>,
}

impl ObserverFuzzyController {
    /// `centres`, `widths`: the fuzzy sets on each estimated error (as many inputs as the order
    /// n); `p`: n x n symmetric positive definite (eq. 8); `b_hat`: nonzero, of the sign of b;
    /// `gamma`: one rate or one per rule; `theta0`: one per rule; `observer_gains`: L (n values,
    /// s^n + L_1 s^(n-1) + .. + L_n Hurwitz); `b0`: finite; `substeps` >= 1.
    #[allow(clippy::too_many_arguments)]
    pub fn new(centres: Vec<Vec<f64>>, widths: Vec<f64>, p: Vec<f64>, b_hat: f64, gamma: Vec<f64>, theta0: Vec<f64>, observer_gains: Vec<f64>, b0: f64, substeps: usize) -> crate::Result<Self> {
        let basis = GaussianGrid::new(centres, widths, true)?;
        let n = observer_gains.len();
        if n == 0 {
            return Err(Error::new("observer_gains", "must have one gain per tracked state"));
        }
        if basis.inputs() != n {
            return Err(Error::new("centres", alloc::format!("must have one input per tracked state ({n}, as observer_gains), got {}", basis.inputs())));
        }
        check::all_finite("observer_gains", &observer_gains)?;
        if observer_gains.iter().any(|l| *l <= 0.0) {
            return Err(Error::new("observer_gains", "must all be > 0 (a Hurwitz observer polynomial has positive coefficients)"));
        }
        if substeps == 0 {
            return Err(Error::new("substeps", "must be >= 1, got 0"));
        }
        let law = AdaptiveLaw::new(FilteredError::new(p, n, b_hat)?, basis.len(), gamma, "rule", theta0, None)?;
        let m = basis.len();
        Ok(ObserverFuzzyController { basis, law, observer_gains, b0: check::finite("b0", b0)?, substeps, e_hat: alloc::vec![0.0; n], started: false, xi: alloc::vec![0.0; m] })
    }

    pub fn law(&self) -> &AdaptiveLaw {
        &self.law
    }
    pub fn n_rules(&self) -> usize {
        self.xi.len()
    }
    /// The observer's estimate e-hat of the tracking error.
    pub fn estimate(&self) -> &[f64] {
        &self.e_hat
    }

    /// The observer over `ts` with u and e_1 held.
    fn observe(&mut self, e1: f64, u: f64, r_rate: f64, ts: f64) {
        let n = self.e_hat.len();
        let h = ts / self.substeps as f64;
        for _ in 0..self.substeps {
            let innovation = e1 - self.e_hat[0];
            let last = self.b0 * u - r_rate + self.observer_gains[n - 1] * innovation;
            for i in 0..n - 1 {
                self.e_hat[i] += h * (self.e_hat[i + 1] + self.observer_gains[i] * innovation);
            }
            self.e_hat[n - 1] += h * last;
        }
    }
}

impl Controller for ObserverFuzzyController {
    law_accessors!();
    /// The observer is a sampled-data state: refused (see `check_continuous`).
    fn evaluate(&mut self, _input: &StepInput<'_>, _theta_dot: &mut [f64]) -> crate::Result<f64> {
        self.check_continuous().map(|_| 0.0)
    }
    fn step(&mut self, input: &StepInput<'_>, ts: f64) -> crate::Result<f64> {
        let n = self.e_hat.len();
        if input.e.is_empty() || input.reference.len() < n + 1 {
            return Err(Error::new("observer-fuzzy", alloc::format!("needs {n} tracked states, the loop gives {}", input.e.len())));
        }
        let e1 = input.e[0];
        if !self.started {
            self.e_hat.iter_mut().for_each(|v| *v = 0.0);
            self.e_hat[0] = e1;
            self.started = true;
        }
        self.basis.eval(&self.e_hat, &mut self.xi)?;
        let u: f64 = self.xi.iter().zip(self.law.theta()).map(|(a, b)| a * b).sum();
        let e1_hat = self.law.observe_with_error_energy(&self.e_hat);
        self.law.step(Regressor::Dense(&self.xi), e1_hat, ts);
        self.observe(e1, u, input.reference[n], ts);
        if !self.e_hat.iter().all(|v| v.is_finite()) {
            return Err(Error::new("observer-fuzzy", "the observer's estimate is not finite (observer gains too large for the period: raise substeps)"));
        }
        Ok(u)
    }
    fn regressor(&self) -> &[f64] {
        &self.xi
    }
    fn constrain(&self, theta: &mut [f64]) {
        self.law.constrain(theta);
    }
    fn check_continuous(&self) -> crate::Result<()> {
        Err(Error::new("observer-fuzzy", "runs in the sampled-data mode only (its observer advances once per control period)"))
    }
    fn reset(&mut self) {
        self.law.reset();
        self.e_hat.iter_mut().for_each(|v| *v = 0.0);
        self.started = false;
    }
    /// [the law's state, started (0 or 1), e-hat (n)].
    fn state(&self) -> Vec<f64> {
        let mut s = self.law.state();
        s.push(if self.started { 1.0 } else { 0.0 });
        s.extend_from_slice(&self.e_hat);
        s
    }
    fn set_state(&mut self, state: &[f64]) -> crate::Result<()> {
        let n = self.e_hat.len();
        check::len("state", state, n + 2)?;
        check::all_finite("state", state)?;
        self.law.set_state(&state[..1])?;
        self.started = state[1] != 0.0;
        self.e_hat.copy_from_slice(&state[2..]);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::Pendulum;
    use crate::sim::{simulate, Actuator, Sensor, Settings, Signal, Status};
    use alloc::vec;

    fn controller(l: Vec<f64>) -> ObserverFuzzyController {
        let c: Vec<f64> = (0..7).map(|i| -0.6 + 0.2 * i as f64).collect();
        let w = 0.2;
        // P for k = [2, 1] (ISE-weighted, any SPD works for the law), b_hat 1
        ObserverFuzzyController::new(vec![c.clone(), c], vec![w, w * 5.0], vec![15.0, 5.0, 5.0, 5.0], 1.0, vec![50.0], vec![0.0; 49], l, 1.0, 10).unwrap()
    }

    /// With the input's effect known (b0 = b, f = 0, x*_n' = 0) the observer of a double
    /// integrator converges to the true error from e-hat(0) = [e_1, 0].
    #[test]
    fn the_observer_converges_on_a_known_double_integrator() {
        let mut c = controller(vec![20.0, 100.0]);
        let (mut e, u, ts) = ([0.1, 0.3], 0.0, 0.01);
        c.started = true;
        c.e_hat = vec![0.1, 0.0];
        for _ in 0..200 {
            c.observe(e[0], u, 0.0, ts);
            e[0] += ts * e[1];
        }
        assert!((c.estimate()[1] - e[1]).abs() < 5e-3, "{:?} vs {e:?}", c.estimate());
        assert!((c.estimate()[0] - e[0]).abs() < 5e-3);
        let mut d = controller(vec![20.0, 100.0]);
        d.set_state(&c.state()).unwrap();
        assert_eq!(d.state(), c.state());
        assert!(c.check_continuous().is_err());
    }

    /// Angle measurement only: the pendulum of eq. (24) on the paper's reference (pi/6) sin t,
    /// Gamma and P of the paper's experiment. The faster observer tracks closer: what the
    /// observer's lag costs.
    #[test]
    fn holds_the_pendulum_from_the_angle_alone() {
        let run = |l: Vec<f64>| {
            let c1: Vec<f64> = (0..5).map(|i| -0.5 + 0.25 * i as f64).collect();
            let c2: Vec<f64> = (0..5).map(|i| -2.0 + 1.0 * i as f64).collect();
            let mut c = ObserverFuzzyController::new(vec![c1, c2], vec![0.25, 1.0], vec![26.25, 2.0, 2.0, 0.25], 1.0, vec![3000.0], vec![0.0; 25], l, 1.0, 10).unwrap();
            let s = Settings::new(0.005, 1, 20.0, vec![0, 1]).unwrap();
            let r = Signal::Sine { amplitude: core::f64::consts::PI / 6.0, omega: 1.0, phase: 0.0, offset: 0.0 };
            let (logs, status) = simulate(&Pendulum::default(), &mut c, &r, &Signal::Constant(0.0), &[0.26, 0.0], &s, &Sensor::default(), &Actuator::default()).unwrap();
            assert_eq!(status, Status::Ok);
            let k0 = logs.t.len() / 2;
            (k0..logs.t.len()).map(|k| logs.e[2 * k].abs()).fold(0.0, f64::max)
        };
        let (fast, slow) = (run(vec![100.0, 2500.0]), run(vec![40.0, 400.0]));
        assert!(fast < 0.08, "{fast}");
        assert!(fast < slow, "{fast} vs {slow}");
    }
}
