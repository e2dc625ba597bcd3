//! Gaussian radial basis function network adaptive control (Sanner & Slotine, "Gaussian
//! networks for direct adaptive control", IEEE TNN 1992): a network of Gaussians on a lattice
//! over the state learns the feedback that cancels the unknown dynamics, with a Lyapunov law
//! and a linear damping term.
//!
//! For x_n' = f(x) + b u, the ideal control is u* = h v - h f(x), h = 1/b, v = x*_n' - k . e
//! ([`ReferenceModel`]). The controller takes u = h-hat v + w-hat . phi(x) - k_d E1, phi the
//! (unnormalised) Gaussian basis on the tracked states ([`GaussianGrid`]), so that with
//! Theta-hat = [h-hat, w-hat], Psi = [v, phi(x)], the law Theta-hat' = -Gamma Psi E1 (the shared
//! [`AdaptiveLaw`], E1 = sign(b) p_n . e) makes V = e^T P e + |b| Theta-tilde^T Gamma^-1 Theta-tilde
//! decrease up to the network's approximation error on its lattice, which k_d E1 and a
//! modification of the law bound.

use super::adaptation::Modification;
use super::filtered_error::FilteredError;
use super::gaussian_basis::GaussianGrid;
use super::law::{AdaptiveLaw, Regressor};
use super::law_controller::law_controller;
use super::reference_model::ReferenceModel;
use super::{Controller, StepInput};
use crate::error::check;
use crate::Error;
use alloc::vec::Vec;

#[derive(Clone, Debug)]
pub struct RbfNetworkController {
    model: ReferenceModel,
    network: GaussianGrid,
    law: AdaptiveLaw,
    /// The damping gain k_d >= 0 on E1.
    k_d: f64,
    psi: Vec<f64>,
    x: Vec<f64>,
}

impl RbfNetworkController {
    /// `centres[j]`, `widths[j]`: the lattice on tracked state j (as many inputs as gains);
    /// `gains`, `p`: the reference model and P of eq. (8); `b_sign`: +1 or -1; `gamma`: one rate
    /// or one per parameter (1 + nodes); `theta0`: [h-hat(0), w-hat(0)]; `k_d` >= 0.
    #[allow(clippy::too_many_arguments)]
    pub fn new(centres: Vec<Vec<f64>>, widths: Vec<f64>, gains: Vec<f64>, p: Vec<f64>, b_sign: f64, gamma: Vec<f64>, theta0: Vec<f64>, k_d: f64) -> crate::Result<Self> {
        let network = GaussianGrid::new(centres, widths, false)?;
        let model = ReferenceModel::new(gains, &p, None)?;
        let n = model.order();
        if network.inputs() != n {
            return Err(Error::new("centres", alloc::format!("must have one lattice axis per tracked state ({n}), got {}", network.inputs())));
        }
        if b_sign != 1.0 && b_sign != -1.0 {
            return Err(Error::new("b_sign", alloc::format!("must be 1 or -1 (the sign of b), got {b_sign}")));
        }
        let m = network.len();
        let law = AdaptiveLaw::new(FilteredError::new(p, n, b_sign)?, m + 1, gamma, "parameter", theta0, Some("h-hat, then one weight per node"))?;
        Ok(RbfNetworkController { model, network, law, k_d: check::non_negative("k_d", k_d)?, psi: alloc::vec![0.0; m + 1], x: alloc::vec![0.0; n] })
    }

    /// A robust modification of the law (validated against Theta-hat(0)).
    pub fn with_modification(mut self, m: Modification) -> crate::Result<Self> {
        self.law.set_modification(m)?;
        Ok(self)
    }

    pub fn law(&self) -> &AdaptiveLaw {
        &self.law
    }
    pub fn nodes(&self) -> usize {
        self.network.len()
    }

    /// Psi = [v, phi(x)] and u; E1 observed.
    fn output(&mut self, input: &StepInput<'_>) -> crate::Result<(f64, f64)> {
        self.model.need("rbf-nn", input)?;
        let n = self.model.order();
        self.model.plant_state(input, &mut self.x);
        self.psi[0] = self.model.desired_rate(input);
        self.network.eval(&self.x, &mut self.psi[1..])?;
        let e1 = self.law.observe_with_error_energy(&input.e[..n]);
        let u = self.psi.iter().zip(self.law.theta()).map(|(a, b)| a * b).sum::<f64>() - self.k_d * e1;
        Ok((u, e1))
    }
}

law_controller!(RbfNetworkController);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::VanDerPol;
    use crate::sim::{simulate, Actuator, Sensor, Settings, Signal, Status};
    use alloc::vec;

    fn lattice() -> (Vec<Vec<f64>>, Vec<f64>) {
        let c: Vec<f64> = (0..7).map(|i| -3.0 + i as f64).collect();
        (vec![c.clone(), c], vec![1.0, 1.0])
    }

    #[test]
    fn output_and_rate_by_hand() {
        let (c, w) = lattice();
        let mut r = RbfNetworkController::new(c, w, vec![1.0, 2.0], vec![1.5, 0.5, 0.5, 0.5], 1.0, vec![2.0], vec![0.0; 50], 3.0).unwrap();
        r.params_mut()[0] = 0.5;
        r.params_mut()[1 + 3 * 7 + 3] = 1.0; // the node at the origin
        let i = StepInput { t: 0.0, y: &[0.1, -0.2], reference: &[0.0, 0.0, 1.0], e: &[0.1, -0.2] };
        let mut rate = vec![0.0; 50];
        let u = r.evaluate(&i, &mut rate).unwrap();
        let (v, e1) = (1.0 - (0.1 - 0.4), 0.5 * 0.1 - 0.5 * 0.2);
        let phi0 = (-(0.01f64 + 0.04)).exp();
        assert!((u - (0.5 * v + phi0 - 3.0 * e1)).abs() < 1e-14);
        assert!((rate[0] + 2.0 * v * e1).abs() < 1e-15);
        assert!((rate[1 + 24] + 2.0 * phi0 * e1).abs() < 1e-15);
    }

    /// The network learns to hold the Van der Pol oscillator on a reference inside its lattice.
    #[test]
    fn tracks_the_van_der_pol_oscillator() {
        let (c, w) = lattice();
        let mut r = RbfNetworkController::new(c, w, vec![4.0, 4.0], vec![1.125, 0.125, 0.125, 0.15625], 1.0, vec![50.0], vec![0.0; 50], 5.0).unwrap();
        let s = Settings::new(0.001, 1, 40.0, vec![0, 1]).unwrap();
        let rf = Signal::Sine { amplitude: 1.0, omega: 1.0, phase: 0.0, offset: 0.0 };
        let (logs, status) = simulate(&VanDerPol::default(), &mut r, &rf, &Signal::Constant(0.0), &[0.5, 0.0], &s, &Sensor::default(), &Actuator::default()).unwrap();
        assert_eq!(status, Status::Ok);
        let k0 = logs.t.len() * 3 / 4;
        let e_max = (k0..logs.t.len()).map(|k| logs.e[2 * k].abs()).fold(0.0, f64::max);
        assert!(e_max < 0.05, "{e_max}");
    }
}
