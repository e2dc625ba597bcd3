//! Wang's indirect adaptive fuzzy controller (L.-X. Wang, "Adaptive Fuzzy Systems and
//! Control", 1994, ch. 8; "Stable adaptive fuzzy control of nonlinear systems", IEEE TFS 1993):
//! two fuzzy systems identify the plant, f-hat(x) = theta_f . xi(x) and g-hat(x) = theta_g . xi(x),
//! and the control is the certainty-equivalence feedback linearisation of the estimates. The
//! direct controller is in baselines/wang.rs.
//!
//! For x_n' = f(x) + g(x) u: u = (-f-hat + v) / g-hat, v = x*_n' - k . e ([`ReferenceModel`]),
//! xi the fuzzy basis functions on the tracked states ([`GaussianGrid`], normalised). Then
//! e_n' = -k . e - (theta_f - theta_f*) . xi - (theta_g - theta_g*) . xi u (+ the approximation
//! error), and theta_f' = gamma_f E1 xi, theta_g' = gamma_g E1 xi u, E1 = p_n . e, make
//! V = e^T P e / 2 + |theta-tilde_f|^2 / (2 gamma_f) + |theta-tilde_g|^2 / (2 gamma_g) decrease;
//! in the shared [`AdaptiveLaw`]'s form (-Gamma Psi E1) Psi = -[xi, xi u]. A box projection keeps
//! every theta_g in [g_lower, g_upper] (one sign, 0 excluded), so that g-hat, a convex combination
//! of them, never vanishes, and theta_f in [-f_bound, f_bound].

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
pub struct WangIndirectController {
    model: ReferenceModel,
    basis: GaussianGrid,
    /// Theta-hat = [theta_f (rules), theta_g (rules)] with the box projection.
    law: AdaptiveLaw,
    xi: Vec<f64>,
    psi: Vec<f64>,
    x: Vec<f64>,
}

impl WangIndirectController {
    /// `centres`, `widths`: the fuzzy sets on each tracked state (as many inputs as gains);
    /// `gains`, `p`: the reference model and P of eq. (8); `gamma_f`, `gamma_g` > 0;
    /// `f_bound` > 0; `g_bounds`: lower < upper of one sign; `theta0`: [theta_f(0), theta_g(0)]
    /// (2 x rules) inside the box.
    #[allow(clippy::too_many_arguments)]
    pub fn new(centres: Vec<Vec<f64>>, widths: Vec<f64>, gains: Vec<f64>, p: Vec<f64>, gamma_f: f64, gamma_g: f64, f_bound: f64, g_bounds: (f64, f64), theta0: Vec<f64>) -> crate::Result<Self> {
        let basis = GaussianGrid::new(centres, widths, true)?;
        let model = ReferenceModel::new(gains, &p, None)?;
        let n = model.order();
        if basis.inputs() != n {
            return Err(Error::new("centres", alloc::format!("must have one input per tracked state ({n}), got {}", basis.inputs())));
        }
        let m = basis.len();
        let (gamma_f, gamma_g) = (check::positive("gamma_f", gamma_f)?, check::positive("gamma_g", gamma_g)?);
        let f_bound = check::positive("f_bound", f_bound)?;
        let (lo, hi) = g_bounds;
        if !(lo.is_finite() && hi.is_finite() && lo < hi && (lo > 0.0 || hi < 0.0)) {
            return Err(Error::new("g_bounds", alloc::format!("must be lower < upper of one sign (g-hat must not vanish), got ({lo}, {hi})")));
        }
        check::len_of("theta0", theta0.len(), 2 * m, "theta_f then theta_g, one per rule each")?;
        let (mut lower, mut upper) = (alloc::vec![-f_bound; m], alloc::vec![f_bound; m]);
        lower.extend(core::iter::repeat_n(lo, m));
        upper.extend(core::iter::repeat_n(hi, m));
        if let Some(i) = (0..2 * m).find(|&i| !(lower[i] <= theta0[i] && theta0[i] <= upper[i])) {
            return Err(Error::new("theta0", alloc::format!("element {i} = {} lies outside the projection bounds [{}, {}]", theta0[i], lower[i], upper[i])));
        }
        let mut gamma = alloc::vec![gamma_f; m];
        gamma.extend(core::iter::repeat_n(gamma_g, m));
        let law = AdaptiveLaw::new(FilteredError::new(p, n, 1.0)?, 2 * m, gamma, "parameter", theta0, None)?.with_modification(Modification::BoxProjection { lower, upper })?;
        Ok(WangIndirectController { model, basis, law, xi: alloc::vec![0.0; m], psi: alloc::vec![0.0; 2 * m], x: alloc::vec![0.0; n] })
    }

    pub fn law(&self) -> &AdaptiveLaw {
        &self.law
    }
    pub fn n_rules(&self) -> usize {
        self.xi.len()
    }
    /// f-hat and g-hat at the last evaluation.
    pub fn estimates(&self) -> (f64, f64) {
        let m = self.xi.len();
        let th = self.law.theta();
        (self.xi.iter().zip(&th[..m]).map(|(a, b)| a * b).sum(), self.xi.iter().zip(&th[m..]).map(|(a, b)| a * b).sum())
    }

    fn output(&mut self, input: &StepInput<'_>) -> crate::Result<(f64, f64)> {
        self.model.need("wang-indirect", input)?;
        let n = self.model.order();
        self.model.plant_state(input, &mut self.x);
        self.basis.eval(&self.x, &mut self.xi)?;
        let (f, g) = self.estimates();
        let u = (self.model.desired_rate(input) - f) / g;
        let m = self.xi.len();
        for l in 0..m {
            self.psi[l] = -self.xi[l];
            self.psi[m + l] = -self.xi[l] * u;
        }
        let e1 = self.law.observe_with_error_energy(&input.e[..n]);
        Ok((u, e1))
    }
}

law_controller!(WangIndirectController);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::Pendulum;
    use crate::sim::{simulate, Actuator, Sensor, Settings, Signal, Status};
    use alloc::vec;

    fn wang(theta0: Vec<f64>) -> WangIndirectController {
        let c: Vec<f64> = (0..5).map(|i| -1.0 + 0.5 * i as f64).collect();
        WangIndirectController::new(vec![c.clone(), c], vec![0.4, 0.4], vec![4.0, 4.0], vec![1.125, 0.125, 0.125, 0.15625], 50.0, 1.0, 50.0, (0.5, 3.0), theta0).unwrap()
    }

    #[test]
    fn output_is_the_estimates_feedback_linearisation_and_g_hat_stays_positive() {
        let mut w = wang([vec![0.0; 25], vec![1.0; 25]].concat());
        w.params_mut()[12] = 2.0; // f-hat's rule at the origin
        let i = StepInput { t: 0.0, y: &[0.1, 0.2], reference: &[0.0, 0.0, 0.5], e: &[0.1, 0.2] };
        let mut rate = vec![0.0; 50];
        let u = w.evaluate(&i, &mut rate).unwrap();
        let (f, g) = w.estimates();
        assert!((g - 1.0).abs() < 1e-14);
        assert!((u - (0.5 - 4.0 * 0.1 - 4.0 * 0.2 - f) / g).abs() < 1e-14);
        let e1 = 0.125 * 0.1 + 0.15625 * 0.2;
        assert!((rate[12] - 50.0 * e1 * w.xi[12]).abs() < 1e-14);
        assert!((rate[25 + 12] - 1.0 * e1 * w.xi[12] * u).abs() < 1e-14);
        for _ in 0..5000 {
            w.step(&StepInput { e: &[-1.0, -1.0], ..i }, 0.01).unwrap();
        }
        assert!(w.params()[25..].iter().all(|&g| (0.5..=3.0).contains(&g)));
        assert_eq!(WangIndirectController::new(vec![vec![0.0]], vec![1.0], vec![1.0], vec![0.5], 1.0, 1.0, 1.0, (-1.0, 1.0), vec![0.0, 0.5]).unwrap_err().field, "g_bounds");
    }

    /// The pendulum of eq. (24) on the paper's reference (pi/6) sin t: the identified model
    /// holds it, with the error dynamics of the paper's experiment (poles -5, -5).
    #[test]
    fn holds_the_pendulum() {
        let c1: Vec<f64> = (0..5).map(|i| -1.0 + 0.5 * i as f64).collect();
        let c2: Vec<f64> = (0..5).map(|i| -2.0 + 1.0 * i as f64).collect();
        let theta0 = [vec![0.0; 25], vec![1.0; 25]].concat();
        let mut w = WangIndirectController::new(vec![c1, c2], vec![0.5, 1.0], vec![25.0, 10.0], vec![26.25, 2.0, 2.0, 0.25], 500.0, 10.0, 100.0, (0.5, 3.0), theta0).unwrap();
        let s = Settings::new(0.005, 1, 20.0, vec![0, 1]).unwrap();
        let r = Signal::Sine { amplitude: core::f64::consts::PI / 6.0, omega: 1.0, phase: 0.0, offset: 0.0 };
        let (logs, status) = simulate(&Pendulum::default(), &mut w, &r, &Signal::Constant(0.0), &[0.05, 0.0], &s, &Sensor::default(), &Actuator::default()).unwrap();
        assert_eq!(status, Status::Ok);
        let k0 = logs.t.len() / 2;
        let e_max = (k0..logs.t.len()).map(|k| logs.e[2 * k].abs()).fold(0.0, f64::max);
        assert!(e_max < 0.05, "{e_max}");
    }
}
