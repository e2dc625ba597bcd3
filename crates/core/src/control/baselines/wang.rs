//! Wang's direct adaptive fuzzy controller (L.-X. Wang, "Stable adaptive fuzzy control of
//! nonlinear systems", IEEE TFS 1993; "Adaptive Fuzzy Systems and Control", 1994, ch. 9) with
//! its supervisory control and the projection that keeps Theta-hat in a ball (the
//! [`Modification::BallProjection`] of the adaptive law).

use crate::control::adaptation::Modification;
use crate::control::filtered_error::FilteredError;
use crate::control::law::{AdaptiveLaw, Regressor};
use crate::control::{Controller, StepInput};
use crate::error::check;
use crate::Error;
use alloc::{format, vec::Vec};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// Most fuzzy inputs (and so most tracked states) the controller takes.
const MAX_INPUTS: usize = 4;

/// u = u_c + u_s with
///
/// - u_c = xi(x)^T Theta-hat, xi the fuzzy basis functions of a grid of Gaussian sets
///   mu(x) = exp(-((x - c)/w)^2) on each input (product inference, centre-average
///   defuzzification); the inputs are the measured states y_0 .. y_{p-1} (Wang's choice) or the
///   tracking errors (`on_error`);
/// - adaptation Theta-hat' = -gamma E1 xi(x), E1 = p_n^T e (the last row of P times e, Wang's
///   e^T P b_c with b_c = [0 .. 0 1]^T and e = x - x*);
/// - projection: Theta-hat stays in the ball |Theta-hat| <= radius (continuous time: the
///   radial component of the rate is removed on the sphere when it points outwards; sampled
///   data: the Euler step is followed by a radial projection onto the ball), the
///   [`Modification::BallProjection`] that the adaptive fuzzy controllers use;
/// - supervisory control u_s = -I* sign(E1) (|u_c| + (f_upper + |x*^(n)| + |k.e|) / b_lower),
///   I* = 1 when V_e = e^T P e / 2 > v_bar, else 0: it acts only when the error leaves the
///   level set V_e <= v_bar, with f_upper >= |f(x)| and 0 < b_lower <= b(x) bounds of the plant.
#[derive(Clone, Debug)]
pub struct WangController {
    centres: Vec<Vec<f64>>,
    widths: Vec<f64>,
    strides: Vec<usize>,
    on_error: bool,
    gains: Vec<f64>,
    /// The adaptive law: Theta-hat, Theta-hat(0), Gamma = gamma I, E1 = p_n^T e (b_hat = 1),
    /// V_e = e^T P e / 2 and the ball projection of radius M.
    law: AdaptiveLaw,
    f_upper: f64,
    b_lower: f64,
    v_bar: f64,
    xi: Vec<f64>,
    mu: Vec<f64>,
    supervising: bool,
}

impl WangController {
    /// `centres[j]`: the set centres on input j, `widths[j]`: their common width; `p`: P (n x n,
    /// row-major) for the error dynamics with gains `gains` (k_1 .. k_n); `theta0`: one value per
    /// rule (rules in C order of the set indices, input 0 slowest).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        centres: Vec<Vec<f64>>,
        widths: Vec<f64>,
        on_error: bool,
        p: Vec<f64>,
        gains: Vec<f64>,
        gamma: f64,
        radius: f64,
        f_upper: f64,
        b_lower: f64,
        v_bar: f64,
        theta0: Vec<f64>,
    ) -> crate::Result<Self> {
        let ni = centres.len();
        if ni == 0 || ni > MAX_INPUTS {
            return Err(Error::new("centres", format!("needs 1 to {MAX_INPUTS} inputs, got {ni}")));
        }
        for (j, c) in centres.iter().enumerate() {
            if c.is_empty() {
                return Err(Error::new("centres", format!("input {j} has no sets")));
            }
            check::all_finite("centres", c)?;
        }
        check::len("widths", &widths, ni)?;
        if let Some(j) = widths.iter().position(|w| !(w.is_finite() && *w > 0.0)) {
            return Err(Error::new("widths", format!("element {j} must be > 0, got {}", widths[j])));
        }
        let n = gains.len();
        if n == 0 {
            return Err(Error::new("gains", "must have at least one value"));
        }
        let filter = FilteredError::new(p, n, 1.0)?;
        check::all_finite("gains", &gains)?;
        let mut strides = alloc::vec![1usize; ni];
        for j in (0..ni - 1).rev() {
            strides[j] = strides[j + 1] * centres[j + 1].len();
        }
        let rules = strides[0] * centres[0].len();
        check::len("theta0", &theta0, rules)?;
        check::all_finite("theta0", &theta0)?;
        let radius = check::positive("radius", radius)?;
        let norm0 = theta0.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm0 > radius {
            return Err(Error::new("theta0", format!("|theta0| = {norm0} exceeds the projection radius {radius}")));
        }
        let gamma = check::positive("gamma", gamma)?;
        let law = AdaptiveLaw::new(filter, rules, alloc::vec![gamma], "rule", theta0, None)?.with_modification(Modification::BallProjection { radius })?;
        let n_mu = centres.iter().map(Vec::len).sum();
        Ok(WangController {
            centres,
            widths,
            strides,
            on_error,
            gains,
            law,
            f_upper: check::non_negative("f_upper", f_upper)?,
            b_lower: check::positive("b_lower", b_lower)?,
            v_bar: check::positive("v_bar", v_bar)?,
            xi: alloc::vec![0.0; rules],
            mu: alloc::vec![0.0; n_mu],
            supervising: false,
        })
    }

    pub fn n_rules(&self) -> usize {
        self.law.n_params()
    }

    /// Whether the supervisory term acted at the last evaluation.
    pub fn supervising(&self) -> bool {
        self.supervising
    }

    /// Fuzzy basis functions at x into self.xi (memberships per input into self.mu first).
    fn basis(&mut self, x: &[f64]) -> crate::Result<()> {
        let ni = self.centres.len();
        let mut off = 0;
        for j in 0..ni {
            if x[j].is_nan() {
                return Err(Error::new("input", format!("input {j} is NaN")));
            }
            for ci in &self.centres[j] {
                let r = (x[j] - ci) / self.widths[j];
                self.mu[off] = (-(r * r)).exp();
                off += 1;
            }
        }
        let mut sum = 0.0;
        for l in 0..self.xi.len() {
            let mut w = 1.0;
            let mut off = 0;
            for j in 0..ni {
                let i = (l / self.strides[j]) % self.centres[j].len();
                w *= self.mu[off + i];
                off += self.centres[j].len();
            }
            self.xi[l] = w;
            sum += w;
        }
        if !(sum > 0.0) {
            return Err(Error::new("input", "outside the support of every fuzzy set (all memberships underflow)"));
        }
        let inv = 1.0 / sum;
        self.xi.iter_mut().for_each(|w| *w *= inv);
        Ok(())
    }

    /// u and E1 (the basis xi, E1 and V_e recorded).
    fn output(&mut self, input: &StepInput<'_>) -> crate::Result<(f64, f64)> {
        let n = self.gains.len();
        let ni = self.centres.len();
        super::need_errors("wang", input.e, n)?;
        let src = if self.on_error { input.e } else { input.y };
        if src.len() < ni {
            return Err(Error::new("centres", format!("{ni} fuzzy inputs, but only {} values to read", src.len())));
        }
        self.basis(src)?;
        let e = &input.e[..n];
        let e1 = self.law.observe_with_error_energy(e);
        let v = self.law.lyapunov();
        let uc: f64 = self.xi.iter().zip(self.law.theta()).map(|(a, b)| a * b).sum();
        self.supervising = v > self.v_bar;
        let us = if self.supervising {
            let ke: f64 = self.gains.iter().zip(e).map(|(k, e)| k * e).sum();
            let mag = uc.abs() + (self.f_upper + input.reference[n].abs() + ke.abs()) / self.b_lower;
            if e1 > 0.0 {
                -mag
            } else if e1 < 0.0 {
                mag
            } else {
                0.0
            }
        } else {
            0.0
        };
        Ok((uc + us, e1))
    }

    #[cfg(test)]
    fn norm(&self) -> f64 {
        self.law.theta().iter().map(|v| v * v).sum::<f64>().sqrt()
    }
}

impl Controller for WangController {
    fn order(&self) -> Option<usize> {
        Some(self.gains.len())
    }
    fn params(&self) -> &[f64] {
        self.law.theta()
    }
    fn params_mut(&mut self) -> &mut [f64] {
        self.law.theta_mut()
    }

    fn evaluate(&mut self, input: &StepInput<'_>, theta_dot: &mut [f64]) -> crate::Result<f64> {
        let (u, e1) = self.output(input)?;
        self.law.rate(Regressor::Dense(&self.xi), e1, theta_dot);
        Ok(u)
    }

    fn step(&mut self, input: &StepInput<'_>, ts: f64) -> crate::Result<f64> {
        let (u, e1) = self.output(input)?;
        self.law.step(Regressor::Dense(&self.xi), e1, ts);
        Ok(u)
    }

    fn constrain(&self, theta: &mut [f64]) {
        self.law.constrain(theta);
    }
    fn check_continuous(&self) -> crate::Result<()> {
        Ok(())
    }
    fn e1(&self) -> f64 {
        self.law.e1()
    }
    fn lyapunov(&self) -> f64 {
        self.law.lyapunov()
    }
    fn reset(&mut self) {
        self.law.reset();
        self.supervising = false;
    }
    /// None beyond Theta-hat: the supervisor's switch is decided anew at every evaluation.
    fn state(&self) -> Vec<f64> {
        Vec::new()
    }
    fn set_state(&mut self, state: &[f64]) -> crate::Result<()> {
        super::no_state(state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec;

    fn wang(radius: f64) -> WangController {
        let c: Vec<f64> = (0..5).map(|i| -core::f64::consts::PI / 6.0 + i as f64 * core::f64::consts::PI / 12.0).collect();
        let w = core::f64::consts::PI / 24.0;
        WangController::new(vec![c.clone(), c], vec![w, w], false, vec![15.0, 5.0, 5.0, 5.0], vec![2.0, 1.0], 50.0, radius, 20.0, 0.5, 0.1, vec![0.0; 25]).unwrap()
    }

    #[test]
    fn basis_is_a_partition_of_unity_and_law_is_gradient() {
        let mut c = wang(100.0);
        let i = StepInput { t: 0.0, y: &[0.1, -0.05], reference: &[0.0; 3], e: &[0.02, 0.01] };
        let mut rate = vec![0.0; 25];
        c.evaluate(&i, &mut rate).unwrap();
        let s: f64 = c.xi.iter().sum();
        assert!((s - 1.0).abs() < 1e-14);
        let e1 = 5.0 * 0.02 + 5.0 * 0.01;
        for l in 0..25 {
            assert!((rate[l] + 50.0 * e1 * c.xi[l]).abs() < 1e-14);
        }
        assert!(!c.supervising());
    }

    #[test]
    fn projection_keeps_theta_in_the_ball() {
        let mut c = wang(0.5);
        let i = StepInput { t: 0.0, y: &[0.1, -0.05], reference: &[0.0; 3], e: &[0.2, 0.1] };
        for _ in 0..1000 {
            c.step(&i, 0.01).unwrap();
            assert!(c.norm() <= 0.5 + 1e-12);
        }
        assert!((c.norm() - 0.5).abs() < 1e-9);
        // continuous rate on the sphere has no outward component: Theta-hat = -M at the rule
        // that fires most, where the gradient (E1 > 0) points outwards
        let mut rate = vec![0.0; 25];
        c.evaluate(&i, &mut rate).unwrap();
        let l = (0..25).max_by(|&a, &b| c.xi[a].total_cmp(&c.xi[b])).unwrap();
        c.params_mut().iter_mut().for_each(|v| *v = 0.0);
        c.params_mut()[l] = -0.5;
        c.evaluate(&i, &mut rate).unwrap();
        assert!(rate.iter().any(|&r| r != 0.0));
        let outward: f64 = c.params().iter().zip(&rate).map(|(a, b)| a * b).sum();
        assert!(outward.abs() < 1e-12, "{outward}");
        // after an integration step outside the ball, constrain brings it back onto the sphere
        let mut th: Vec<f64> = c.params().to_vec();
        th[l] = -0.7;
        c.constrain(&mut th);
        assert!((th.iter().map(|v| v * v).sum::<f64>().sqrt() - 0.5).abs() < 1e-15);
    }

    #[test]
    fn supervisor_acts_outside_the_level_set_and_opposes_e1() {
        let mut c = wang(100.0);
        // V_e = 0.5 e^T P e with e = [0.3, 0.2]: 0.5 (15*0.09 + 2*5*0.06 + 5*0.04) = 1.075 > 0.1
        let i = StepInput { t: 0.0, y: &[0.3, 0.2], reference: &[0.0, 0.0, 1.0], e: &[0.3, 0.2] };
        let u = c.step(&i, 0.01).unwrap();
        assert!(c.supervising());
        let mag = (20.0 + 1.0 + (0.6f64 + 0.2).abs()) / 0.5;
        assert!((u - -mag).abs() < 1e-12, "{u}");
    }

    #[test]
    fn errors() {
        let c = vec![vec![0.0, 1.0]];
        let mk = |w: Vec<f64>, theta0: Vec<f64>, radius: f64| WangController::new(c.clone(), w, false, vec![1.0], vec![1.0], 1.0, radius, 0.0, 1.0, 1.0, theta0);
        assert_eq!(mk(vec![0.0], vec![0.0; 2], 1.0).unwrap_err().to_string(), "widths: element 0 must be > 0, got 0");
        assert_eq!(mk(vec![1.0], vec![0.0; 3], 1.0).unwrap_err().to_string(), "theta0: must have 2 elements, got 3");
        assert_eq!(mk(vec![1.0], vec![3.0, 4.0], 1.0).unwrap_err().to_string(), "theta0: |theta0| = 5 exceeds the projection radius 1");
    }
}
