//! Model reference adaptive control with state feedback and the Lyapunov rule (Parks 1966;
//! Narendra & Annaswamy, "Stable Adaptive Systems", ch. 3; Ioannou & Sun, ch. 6), with the
//! sigma-modification (Ioannou & Kokotovic) and the projection onto a ball that keep the gains
//! bounded under disturbances and unmodelled dynamics.
//!
//! The plant's tracked states obey x_n' = a . x + b u (+ what the model leaves out); the
//! reference model is the loop's reference, x*_n' = -k . x* + r ([`ReferenceModel`]). With
//! u = K_x . x + K_r r the closed loop matches the model at the ideal gains
//! K_x = -(k + a) / b, K_r = 1 / b; with e = x - x*,
//! e_n' = -k . e + b Theta-tilde^T Psi, Psi = [x, r], and the law
//! Theta-hat' = -Gamma Psi E1, E1 = sign(b) p_n . e (the shared [`AdaptiveLaw`]) makes
//! V = e^T P e + |b| Theta-tilde^T Gamma^-1 Theta-tilde non-increasing.

use super::adaptation::{Adaptation, Modification};
use super::filtered_error::FilteredError;
use super::law::{AdaptiveLaw, Regressor};
use super::law_controller::law_accessors;
use super::reference_model::ReferenceModel;
use super::{Controller, StepInput};
use crate::error::check;
use crate::Error;
use alloc::vec::Vec;

#[derive(Clone, Debug)]
pub struct Mrac {
    model: ReferenceModel,
    /// Theta-hat = [K_x (n), K_r], Gamma, P, sign(b) and the sigma-modification.
    law: AdaptiveLaw,
    /// The projection onto the ball ||Theta-hat|| <= radius (pure when the radius is infinite).
    projection: Adaptation,
    psi: Vec<f64>,
}

impl Mrac {
    /// `gains`: k_1 .. k_n of the reference model; `p`: n x n, solving eq. (8) for them; `b_sign`:
    /// the sign of b (+1 or -1); `gamma`: one rate or n + 1; `theta0`: [K_x(0), K_r(0)] (n + 1);
    /// `sigma` >= 0: the leakage (0: none); `radius` > 0: the projection ball (infinite: none).
    pub fn new(gains: Vec<f64>, p: Vec<f64>, b_sign: f64, gamma: Vec<f64>, theta0: Vec<f64>, sigma: f64, radius: f64) -> crate::Result<Self> {
        let model = ReferenceModel::new(gains, &p, None)?;
        let n = model.order();
        if b_sign != 1.0 && b_sign != -1.0 {
            return Err(Error::new("b_sign", alloc::format!("must be 1 or -1 (the sign of b), got {b_sign}")));
        }
        let filter = FilteredError::new(p, n, b_sign)?;
        let m = if check::non_negative("sigma", sigma)? > 0.0 { Modification::Sigma { sigma } } else { Modification::None };
        let law = AdaptiveLaw::new(filter, n + 1, gamma, "parameter", theta0, Some("K_x (one per state), then K_r"))?.with_modification(m)?;
        if radius.is_nan() || radius <= 0.0 {
            return Err(Error::new("radius", alloc::format!("must be > 0 (inf for no projection), got {radius}")));
        }
        let projection = if radius.is_finite() { Adaptation::new(Modification::BallProjection { radius }, n + 1, law.theta0())? } else { Adaptation::pure() };
        Ok(Mrac { model, law, projection, psi: alloc::vec![0.0; n + 1] })
    }

    /// The gains that match the reference model for the plant x_n' = a . x + b u: K_x = -(k + a) / b,
    /// K_r = 1 / b.
    pub fn ideal_gains(gains: &[f64], a: &[f64], b: f64) -> Vec<f64> {
        gains.iter().zip(a).map(|(k, a)| -(k + a) / b).chain(core::iter::once(1.0 / b)).collect()
    }

    pub fn law(&self) -> &AdaptiveLaw {
        &self.law
    }
    pub fn gains(&self) -> &[f64] {
        self.model.gains()
    }

    /// Psi = [x, r] and u = Psi^T Theta-hat; E1 observed.
    fn output(&mut self, input: &StepInput<'_>) -> crate::Result<(f64, f64)> {
        self.model.need("mrac", input)?;
        let n = self.model.order();
        self.model.plant_state(input, &mut self.psi[..n]);
        self.psi[n] = self.model.command(input);
        let u = self.psi.iter().zip(self.law.theta()).map(|(a, b)| a * b).sum();
        let e1 = self.law.observe_with_error_energy(&input.e[..n]);
        Ok((u, e1))
    }
}

impl Controller for Mrac {
    law_accessors!();
    fn evaluate(&mut self, input: &StepInput<'_>, theta_dot: &mut [f64]) -> crate::Result<f64> {
        let (u, e1) = self.output(input)?;
        self.law.rate(Regressor::Dense(&self.psi), e1, theta_dot);
        self.projection.modify_rate(self.law.theta(), self.law.gamma(), e1, theta_dot);
        Ok(u)
    }
    fn step(&mut self, input: &StepInput<'_>, ts: f64) -> crate::Result<f64> {
        let (u, e1) = self.output(input)?;
        self.law.step(Regressor::Dense(&self.psi), e1, ts);
        self.projection.project(self.law.theta_mut());
        Ok(u)
    }
    fn regressor(&self) -> &[f64] {
        &self.psi
    }
    fn constrain(&self, theta: &mut [f64]) {
        self.law.constrain(theta);
        self.projection.project(theta);
    }
    fn check_continuous(&self) -> crate::Result<()> {
        self.law.check_continuous()
    }
    fn reset(&mut self) {
        self.law.reset();
    }
    fn state(&self) -> Vec<f64> {
        self.law.state()
    }
    fn set_state(&mut self, state: &[f64]) -> crate::Result<()> {
        self.law.set_state(state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::{CompanionPlant, Nonlinearity};
    use crate::sim::{simulate, Actuator, Sensor, Settings, Signal};
    use alloc::vec;

    /// P for k = [1, 2] and Q = I (A^T P + P A = -I): P = [[1.5, 0.5], [0.5, 0.5]].
    fn mrac(sigma: f64, radius: f64) -> Mrac {
        Mrac::new(vec![1.0, 2.0], vec![1.5, 0.5, 0.5, 0.5], 1.0, vec![5.0], vec![0.0; 3], sigma, radius).unwrap()
    }

    #[test]
    fn the_rate_is_the_lyapunov_rule() {
        let mut c = mrac(0.0, f64::INFINITY);
        let (r, e) = ([0.2, -0.1, 0.4], [0.05, 0.02]);
        let i = StepInput { t: 0.0, y: &[0.25, -0.08], reference: &r, e: &e };
        let mut rate = [0.0; 3];
        c.params_mut().copy_from_slice(&[0.1, 0.2, 0.3]);
        let u = c.evaluate(&i, &mut rate).unwrap();
        let (x, cmd) = ([0.25, -0.08], 0.4 + 1.0 * 0.2 + 2.0 * -0.1);
        assert!((u - (0.1 * x[0] + 0.2 * x[1] + 0.3 * cmd)).abs() < 1e-15);
        let e1 = 0.5 * 0.05 + 0.5 * 0.02;
        for (k, psi) in [x[0], x[1], cmd].iter().enumerate() {
            assert!((rate[k] + 5.0 * psi * e1).abs() < 1e-15);
        }
        assert_eq!(Mrac::ideal_gains(&[1.0, 2.0], &[-0.5, 0.3], 2.0), vec![-0.25, -1.15, 0.5]);
        assert_eq!(Mrac::new(vec![1.0, 2.0], vec![1.5, 0.5, 0.5, 0.5], 0.5, vec![1.0], vec![0.0; 3], 0.0, 1.0).unwrap_err().field, "b_sign");
        assert_eq!(Mrac::new(vec![1.0, 2.0], vec![1.0, 0.0, 0.0, 1.0], 1.0, vec![1.0], vec![0.0; 3], 0.0, 1.0).unwrap_err().field, "p");
    }

    /// Under a reference rich in two frequencies the gains converge to the ideal ones (PE).
    #[test]
    fn gains_converge_to_the_ideal_ones_under_persistent_excitation() {
        let plant = CompanionPlant::new(vec![1.0, -0.5], vec![Nonlinearity::Identity; 2], 2.0).unwrap();
        let mut c = Mrac::new(vec![1.0, 2.0], vec![1.5, 0.5, 0.5, 0.5], 1.0, vec![20.0], vec![0.0; 3], 0.0, f64::INFINITY).unwrap();
        let r = Signal::Sum(vec![Signal::Sine { amplitude: 1.0, omega: 0.7, phase: 0.0, offset: 0.0 }, Signal::Sine { amplitude: 0.5, omega: 2.3, phase: 0.0, offset: 0.0 }]);
        let s = Settings::new(0.001, 1, 300.0, vec![0, 1]).unwrap();
        let (_, status) = simulate(&plant, &mut c, &r, &Signal::Constant(0.0), &[0.0, 0.0], &s, &Sensor::default(), &Actuator::default()).unwrap();
        assert_eq!(status, crate::sim::Status::Ok);
        let ideal = Mrac::ideal_gains(&[1.0, 2.0], &[1.0, -0.5], 2.0);
        for (got, want) in c.params().iter().zip(&ideal) {
            assert!((got - want).abs() < 0.05, "{:?} vs {ideal:?}", c.params());
        }
    }

    #[test]
    fn projection_keeps_the_gains_in_the_ball() {
        let mut c = mrac(0.1, 0.5);
        let i = StepInput { t: 0.0, y: &[1.0, 1.0], reference: &[0.0, 0.0, 1.0], e: &[1.0, 1.0] };
        for _ in 0..2000 {
            c.step(&i, 0.01).unwrap();
            assert!(c.params().iter().map(|v| v * v).sum::<f64>().sqrt() <= 0.5 + 1e-12);
        }
    }
}
