//! L1 adaptive control (Cao & Hovakimyan, IEEE TAC 2008; Hovakimyan & Cao, "L1 Adaptive
//! Control Theory", SIAM 2010, ch. 2): a state predictor, fast projection-based adaptation
//! driven by the prediction error, and a control signal low-pass filtered so that the
//! adaptation's speed does not reach the plant.
//!
//! The plant's tracked states obey x_n' = -k . x + omega u + theta . x + sigma (k the reference
//! model's gains, omega > 0, theta and sigma unknown and bounded). With Theta-hat =
//! [theta-hat (n), sigma-hat, omega-hat] and Psi = [x, 1, u], eta-hat = Psi^T Theta-hat:
//!
//! - predictor: x-hat_n' = -k . x-hat + eta-hat (x-hat_i' = x-hat_{i+1} below);
//! - adaptation: Theta-hat' = Proj(Theta-hat, -Gamma Psi E1), E1 = p_n . (x-hat - x), the shared
//!   [`AdaptiveLaw`] with the box projection onto the known bounds;
//! - control: u' = -K (eta-hat - r), r = x*_n' + k . x* the reference model's command
//!   ([`ReferenceModel`]), i.e. u = C(s) (r - theta-hat . x - sigma-hat) / omega-hat through
//!   C(s) = omega K / (s + omega K), the filter that bounds the transient.
//!
//! The predictor and the filter are states of the controller, advanced once per control period
//! (the filter exactly for eta-hat held over the period, the predictor by Euler): the controller
//! runs in the sampled-data mode only.

use super::adaptation::Modification;
use super::filtered_error::FilteredError;
use super::law::{AdaptiveLaw, Regressor};
use super::law_controller::law_accessors;
use super::reference_model::ReferenceModel;
use super::{Controller, StepInput};
use crate::error::check;
use crate::Error;
use alloc::vec::Vec;
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

#[derive(Clone, Debug)]
pub struct L1Controller {
    model: ReferenceModel,
    law: AdaptiveLaw,
    /// The filter's gain K (1/s).
    bandwidth: f64,
    /// The predictor x-hat (n).
    x_hat: Vec<f64>,
    /// The filtered control u.
    u: f64,
    /// Whether the predictor has been started at the measured state.
    started: bool,
    psi: Vec<f64>,
    x: Vec<f64>,
    /// The prediction error x-hat - x.
    x_tilde: Vec<f64>,
}

impl L1Controller {
    /// `gains`, `p`: the reference model and P of eq. (8); `gamma`: one rate or n + 2;
    /// `theta_bound`, `sigma_bound` > 0: |theta_i| and |sigma| bounds; `omega_bounds`:
    /// 0 < lower < upper; `bandwidth` K > 0; `theta0`: Theta-hat(0), n + 2 values inside the box.
    #[allow(clippy::too_many_arguments)]
    pub fn new(gains: Vec<f64>, p: Vec<f64>, gamma: Vec<f64>, theta_bound: f64, sigma_bound: f64, omega_bounds: (f64, f64), bandwidth: f64, theta0: Vec<f64>) -> crate::Result<Self> {
        let model = ReferenceModel::new(gains, &p, None)?;
        let n = model.order();
        let theta_bound = check::positive("theta_bound", theta_bound)?;
        let sigma_bound = check::positive("sigma_bound", sigma_bound)?;
        let (lo, hi) = omega_bounds;
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo < hi) {
            return Err(Error::new("omega_bounds", alloc::format!("must be 0 < lower < upper, got ({lo}, {hi})")));
        }
        let mut lower = alloc::vec![-theta_bound; n];
        lower.extend([-sigma_bound, lo]);
        let mut upper = alloc::vec![theta_bound; n];
        upper.extend([sigma_bound, hi]);
        if let Some(i) = theta0.iter().enumerate().position(|(i, v)| i < n + 2 && !(lower[i] <= *v && *v <= upper[i])) {
            return Err(Error::new("theta0", alloc::format!("element {i} = {} lies outside the projection bounds [{}, {}]", theta0[i], lower[i], upper[i])));
        }
        let filter = FilteredError::new(p, n, 1.0)?;
        let law = AdaptiveLaw::new(filter, n + 2, gamma, "parameter", theta0, Some("theta (one per state), sigma, omega"))?
            .with_modification(Modification::BoxProjection { lower, upper })?;
        Ok(L1Controller {
            model,
            law,
            bandwidth: check::positive("bandwidth", bandwidth)?,
            x_hat: alloc::vec![0.0; n],
            u: 0.0,
            started: false,
            psi: alloc::vec![0.0; n + 2],
            x: alloc::vec![0.0; n],
            x_tilde: alloc::vec![0.0; n],
        })
    }

    pub fn law(&self) -> &AdaptiveLaw {
        &self.law
    }
    pub fn bandwidth(&self) -> f64 {
        self.bandwidth
    }
    /// The predictor's state x-hat.
    pub fn prediction(&self) -> &[f64] {
        &self.x_hat
    }
}

impl Controller for L1Controller {
    law_accessors!();
    /// The predictor and the filter are sampled-data states: refused (see `check_continuous`).
    fn evaluate(&mut self, _input: &StepInput<'_>, _theta_dot: &mut [f64]) -> crate::Result<f64> {
        self.check_continuous().map(|_| 0.0)
    }
    fn step(&mut self, input: &StepInput<'_>, ts: f64) -> crate::Result<f64> {
        self.model.need("l1", input)?;
        let n = self.model.order();
        self.model.plant_state(input, &mut self.x);
        if !self.started {
            self.x_hat.copy_from_slice(&self.x);
            self.started = true;
        }
        for i in 0..n {
            self.x_tilde[i] = self.x_hat[i] - self.x[i];
        }
        let e1 = self.law.observe_with_error_energy(&self.x_tilde);
        let u = self.u;
        self.psi[..n].copy_from_slice(&self.x);
        self.psi[n] = 1.0;
        self.psi[n + 1] = u;
        let th = self.law.theta();
        let known: f64 = self.x.iter().zip(th).map(|(a, b)| a * b).sum::<f64>() + th[n];
        let omega = th[n + 1];
        let eta = known + omega * u;
        // the filter u' = -K (omega-hat u + known - r), exact over the period with both held
        let u_star = (self.model.command(input) - known) / omega;
        self.u = u_star + (u - u_star) * (-self.bandwidth * omega * ts).exp();
        // the predictor, one Euler step
        let kx: f64 = self.model.gains().iter().zip(&self.x_hat).map(|(k, x)| k * x).sum();
        for i in 0..n - 1 {
            self.x_hat[i] += ts * self.x_hat[i + 1];
        }
        self.x_hat[n - 1] += ts * (eta - kx);
        self.law.step(Regressor::Dense(&self.psi), e1, ts);
        if !u.is_finite() || !self.u.is_finite() {
            return Err(Error::new("l1", "the filtered control is not finite"));
        }
        Ok(u)
    }
    fn regressor(&self) -> &[f64] {
        &self.psi
    }
    fn constrain(&self, theta: &mut [f64]) {
        self.law.constrain(theta);
    }
    fn check_continuous(&self) -> crate::Result<()> {
        Err(Error::new("l1", "runs in the sampled-data mode only (its state predictor and low-pass filter advance once per control period)"))
    }
    fn reset(&mut self) {
        self.law.reset();
        self.x_hat.iter_mut().for_each(|v| *v = 0.0);
        self.u = 0.0;
        self.started = false;
    }
    /// [the law's state, started (0 or 1), x-hat (n), u].
    fn state(&self) -> Vec<f64> {
        let mut s = self.law.state();
        s.push(if self.started { 1.0 } else { 0.0 });
        s.extend_from_slice(&self.x_hat);
        s.push(self.u);
        s
    }
    fn set_state(&mut self, state: &[f64]) -> crate::Result<()> {
        let n = self.model.order();
        check::len("state", state, n + 3)?;
        check::all_finite("state", state)?;
        self.law.set_state(&state[..1])?;
        self.started = state[1] != 0.0;
        self.x_hat.copy_from_slice(&state[2..2 + n]);
        self.u = state[2 + n];
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::{CompanionPlant, Nonlinearity};
    use crate::sim::{simulate, Actuator, Sensor, Settings, Signal, Status};
    use alloc::vec;

    /// k = [1, 2] with Q = I: P = [[1.5, 0.5], [0.5, 0.5]].
    fn l1(gamma: f64) -> L1Controller {
        L1Controller::new(vec![1.0, 2.0], vec![1.5, 0.5, 0.5, 0.5], vec![gamma], 10.0, 10.0, (0.5, 5.0), 20.0, vec![0.0, 0.0, 0.0, 1.0]).unwrap()
    }

    #[test]
    fn one_step_by_hand() {
        let mut c = l1(100.0);
        let i = StepInput { t: 0.0, y: &[0.3, 0.1], reference: &[0.2, 0.0, 0.5], e: &[0.1, 0.1] };
        // first step: x-hat = x, u = 0; eta-hat = 0, r = 0.5 + 0.2 = 0.7, u* = 0.7
        assert_eq!(c.step(&i, 0.01).unwrap(), 0.0);
        let want_u = 0.7 * (1.0 - (-20.0f64 * 0.01).exp());
        assert!((c.state()[4] - want_u).abs() < 1e-15);
        // x-hat_1 += ts x-hat_2, x-hat_2 += ts (0 - (0.3 + 0.2))
        assert!((c.prediction()[0] - 0.301).abs() < 1e-15 && (c.prediction()[1] - (0.1 - 0.005)).abs() < 1e-15);
        assert!(c.check_continuous().is_err());
        let mut d = l1(100.0);
        d.set_state(&c.state()).unwrap();
        assert_eq!(d.step(&i, 0.01).unwrap(), c.step(&i, 0.01).unwrap());
    }

    /// An open-loop unstable plant x'' = 2 x - x' + 2 u (omega = 2, theta = [3, 1] against k):
    /// the loop tracks, and faster adaptation leaves the control as smooth (its filter bounds it).
    #[test]
    fn tracks_an_unstable_plant_and_the_filter_bounds_the_control() {
        let plant = CompanionPlant::new(vec![2.0, -1.0], vec![Nonlinearity::Identity; 2], 2.0).unwrap();
        let r = Signal::Sine { amplitude: 0.5, omega: 1.0, phase: 0.0, offset: 0.0 };
        let s = Settings::new(0.001, 1, 20.0, vec![0, 1]).unwrap();
        let mut tv = vec![];
        for gamma in [1e3, 1e4] {
            let mut c = l1(gamma);
            let (logs, status) = simulate(&plant, &mut c, &r, &Signal::Constant(0.0), &[0.1, 0.0], &s, &Sensor::default(), &Actuator::default()).unwrap();
            assert_eq!(status, Status::Ok);
            let k0 = logs.u.len() / 2;
            let e_max = (k0..logs.u.len()).map(|k| (logs.x[2 * k] - 0.5 * logs.t[k].sin()).abs()).fold(0.0, f64::max);
            assert!(e_max < 0.05, "gamma {gamma}: {e_max}");
            tv.push(logs.u.windows(2).map(|w| (w[1] - w[0]).abs()).sum::<f64>());
        }
        assert!(tv[1] < 1.5 * tv[0], "{tv:?}");
    }
}
