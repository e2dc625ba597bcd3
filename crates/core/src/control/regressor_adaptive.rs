//! The Theorem 1 controller: adaptive control of the companion-form class (eq. 1) with a known
//! regressor, derived in the style of Slotine & Li (docs/theory.md, "Theorem 1").
//!
//! With h = 1/b, the plant reads h x_n' - sum (h a_i) f_i(x_i) = u. The controller takes
//! v = x*^(n) - k . e, the regressor Psi = [v, -f_1(x_1), .., -f_n(x_n)] and
//! u = Psi^T Theta-hat (eq. 2-4), estimating Theta = [h, h a_1, .., h a_n]. Then
//! e_n' + k_n e_n + .. + k_1 e_1 = b Psi^T Theta-tilde (Theta-tilde = Theta-hat - Theta), and
//! the law Theta-hat' = -Gamma Psi E1 (eq. 7), E1 = B^T P E with B = [0 .. 0 b-hat]^T and b-hat of
//! the sign of b, makes V = E^T P E + (|b|/|b-hat|) Theta-tilde^T Gamma^-1 Theta-tilde decrease as
//! V' = -E^T Q E (eq. 9) for Q = -(A^T P + P A).

use super::adaptation::Modification;
use super::filtered_error::FilteredError;
use super::law::{AdaptiveLaw, Regressor};
use super::linalg::check_spd;
use super::{Controller, StepInput};
use crate::error::check;
use crate::plant::Nonlinearity;
use crate::Error;
use alloc::{format, vec::Vec};

#[derive(Clone, Debug)]
pub struct RegressorAdaptiveController {
    functions: Vec<Nonlinearity>,
    /// k_1 .. k_n: the error dynamics e_n' + k_n e_n + .. + k_1 e_1 = 0 (eq. 5).
    gains: Vec<f64>,
    /// Theta-hat (n + 1 parameters), Gamma, P (A^T P + P A = -Q, eq. 8), b_hat, the modification.
    law: AdaptiveLaw,
    /// The true Theta for the monitor, and |b| / |b-hat|.
    truth: Option<(Vec<f64>, f64)>,
    psi: Vec<f64>,
}

impl RegressorAdaptiveController {
    /// `functions`: the plant's f_1 .. f_n; `gains`: k_1 .. k_n; `p`: n x n row-major, the solution
    /// of eq. (8) for the companion matrix of `gains` (checked: -(A^T P + P A) must be positive
    /// definite); `b_hat`: nonzero, of the (known) sign of b, its magnitude a scale of E1;
    /// `gamma`: one value or one per parameter (n + 1); `theta0`: Theta-hat(0), n + 1 values.
    pub fn new(functions: Vec<Nonlinearity>, gains: Vec<f64>, p: Vec<f64>, b_hat: f64, gamma: Vec<f64>, theta0: Vec<f64>) -> crate::Result<Self> {
        let n = functions.len();
        if n == 0 {
            return Err(Error::new("functions", "must name at least one function (the order n)"));
        }
        check::len_of("gains", gains.len(), n, "one per state")?;
        check::all_finite("gains", &gains)?;
        // P is n x n before the residual indexes it
        if p.len() != n * n {
            return Err(Error::new("p", format!("must be {n}x{n} ({} values), got {}", n * n, p.len())));
        }
        let q = lyapunov_residual(&gains, &p);
        if check_spd("p", &q, n).is_err() {
            return Err(Error::new("p", "does not solve eq. (8) for the gains: -(A^T P + P A) must be positive definite (P = solve_continuous_lyapunov(A.T, -Q))"));
        }
        if b_hat == 0.0 {
            return Err(Error::new("b_hat", "must be nonzero, with the sign of b"));
        }
        let filter = FilteredError::new(p, n, b_hat)?;
        let law = AdaptiveLaw::new(filter, n + 1, gamma, "parameter", theta0, Some("h = 1/b, then h a_1 .. h a_n"))?;
        Ok(RegressorAdaptiveController { functions, gains, law, truth: None, psi: alloc::vec![0.0; n + 1] })
    }

    /// A robust modification of the law (validated against Theta-hat(0)).
    pub fn with_modification(mut self, m: Modification) -> crate::Result<Self> {
        self.law.set_modification(m)?;
        Ok(self)
    }

    /// The true Theta = [1/b, a_1/b, .., a_n/b] (e.g. `CompanionPlant::true_parameters`), for the
    /// full Lyapunov monitor V = E^T P E + (|b|/|b-hat|) Theta-tilde^T Gamma^-1 Theta-tilde.
    pub fn with_true_parameters(mut self, theta: Vec<f64>) -> crate::Result<Self> {
        check::len_of("true_parameters", theta.len(), self.law.n_params(), "h = 1/b, then h a_1 .. h a_n")?;
        check::all_finite("true_parameters", &theta)?;
        if theta[0] == 0.0 {
            return Err(Error::new("true_parameters", "element 0 (h = 1/b) must be nonzero"));
        }
        let b_hat = self.law.b_hat();
        if theta[0].signum() != b_hat.signum() {
            return Err(Error::new("b_hat", format!("must have the sign of b, but b-hat = {} and b = {}", b_hat, 1.0 / theta[0])));
        }
        let scale = (1.0 / theta[0]).abs() / b_hat.abs();
        self.truth = Some((theta, scale));
        Ok(self)
    }

    /// The adaptive law (Theta-hat, Gamma, the modification, the monitors).
    pub fn law(&self) -> &AdaptiveLaw {
        &self.law
    }
    pub fn gains(&self) -> &[f64] {
        &self.gains
    }
    pub fn p(&self) -> &[f64] {
        self.law.p()
    }
    pub fn b_hat(&self) -> f64 {
        self.law.b_hat()
    }
    pub fn gamma(&self) -> &[f64] {
        self.law.gamma()
    }
    pub fn theta0(&self) -> &[f64] {
        self.law.theta0()
    }
    pub fn true_parameters(&self) -> Option<&[f64]> {
        self.truth.as_ref().map(|(t, _)| t.as_slice())
    }
    pub fn modification(&self) -> &Modification {
        self.law.modification()
    }

    /// Regressor Psi (eq. 3), output u = Psi^T Theta-hat (eq. 4) at the current Theta-hat, E1
    /// (returned with u) and the monitor V of eq. (9); the adaptive law then updates or rates
    /// Theta-hat from Psi and E1.
    #[inline]
    fn core(&mut self, input: &StepInput<'_>) -> crate::Result<(f64, f64)> {
        let n = self.functions.len();
        if input.e.len() != n || input.reference.len() < n + 1 {
            return Err(Error::new("tracked", format!("the controller has order {n}, but the loop tracks {} states", input.e.len())));
        }
        let e = input.e;
        let mut v = input.reference[n];
        for i in 0..n {
            v -= self.gains[i] * e[i];
            // x_i as measured = e_i + x*_i
            self.psi[i + 1] = -self.functions[i].apply(e[i] + input.reference[i]);
        }
        self.psi[0] = v;
        let e1 = self.law.observe(e);
        let u: f64 = self.psi.iter().zip(self.law.theta()).map(|(a, b)| a * b).sum();
        let mut vl = self.law.filter().energy(e);
        if let Some((truth, scale)) = &self.truth {
            vl += scale * self.law.parameter_energy(truth);
        }
        self.law.record_lyapunov(vl);
        Ok((u, e1))
    }
}

/// -(A^T P + P A) for the companion matrix A of `gains` (last row -k_1 .. -k_n).
pub fn lyapunov_residual(gains: &[f64], p: &[f64]) -> Vec<f64> {
    let n = gains.len();
    // (P A)_{ij} = sum_m P_im A_mj: A_mj = [j == m+1] for m < n-1, A_{n-1,j} = -k_j
    let mut pa = alloc::vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            let mut s = -p[i * n + n - 1] * gains[j];
            if j > 0 {
                s += p[i * n + j - 1];
            }
            pa[i * n + j] = s;
        }
    }
    let mut q = alloc::vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            q[i * n + j] = -(pa[i * n + j] + pa[j * n + i]);
        }
    }
    q
}

impl Controller for RegressorAdaptiveController {
    fn order(&self) -> Option<usize> {
        Some(self.law.filter().order())
    }
    fn params(&self) -> &[f64] {
        self.law.theta()
    }
    fn params_mut(&mut self) -> &mut [f64] {
        self.law.theta_mut()
    }

    fn evaluate(&mut self, input: &StepInput<'_>, theta_dot: &mut [f64]) -> crate::Result<f64> {
        let (u, e1) = self.core(input)?;
        self.law.rate(Regressor::Dense(&self.psi), e1, theta_dot);
        Ok(u)
    }

    fn step(&mut self, input: &StepInput<'_>, ts: f64) -> crate::Result<f64> {
        let (u, e1) = self.core(input)?;
        self.law.step(Regressor::Dense(&self.psi), e1, ts);
        Ok(u)
    }

    fn e1(&self) -> f64 {
        self.law.e1()
    }
    fn lyapunov(&self) -> f64 {
        self.law.lyapunov()
    }
    fn regressor(&self) -> &[f64] {
        &self.psi
    }
    fn reset(&mut self) {
        self.law.reset();
        self.psi.iter_mut().for_each(|v| *v = 0.0);
    }
    fn state(&self) -> Vec<f64> {
        self.law.state()
    }
    fn set_state(&mut self, state: &[f64]) -> crate::Result<()> {
        self.law.set_state(state)
    }
    fn check_continuous(&self) -> crate::Result<()> {
        self.law.check_continuous()
    }
    fn constrain(&self, theta: &mut [f64]) {
        self.law.constrain(theta);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::linalg::quad_form;
    use alloc::{string::ToString, vec};

    // k = [2, 3] (poles -1, -2), Q = I: P = [[1.25, 0.25], [0.25, 0.25]].
    const P2: [f64; 4] = [1.25, 0.25, 0.25, 0.25];

    fn ctl() -> RegressorAdaptiveController {
        RegressorAdaptiveController::new(vec![Nonlinearity::Sin, Nonlinearity::Identity], vec![2.0, 3.0], P2.to_vec(), 2.0, vec![1.0, 2.0, 4.0], vec![0.5, 0.1, -0.2]).unwrap()
    }

    #[test]
    fn residual_of_the_design_p_is_q() {
        let q = lyapunov_residual(&[2.0, 3.0], &P2);
        for (a, b) in q.iter().zip([1.0, 0.0, 0.0, 1.0]) {
            assert!((a - b).abs() < 1e-14, "{q:?}");
        }
    }

    #[test]
    fn output_regressor_rate_and_monitor() {
        let mut c = ctl().with_true_parameters(vec![0.25, -0.5, 0.75]).unwrap();
        let e = [0.1, -0.2];
        let r = [0.3, 0.4, -0.6];
        let input = StepInput { t: 0.0, y: &[0.4, 0.2], reference: &r, e: &e };
        let mut rate = [0.0; 3];
        let u = c.evaluate(&input, &mut rate).unwrap();
        let v = -0.6 - (2.0 * 0.1 + 3.0 * -0.2);
        let psi = [v, -(0.4f64).sin(), -0.2];
        assert_eq!(c.regressor().len(), 3);
        for i in 0..3 {
            assert!((c.regressor()[i] - psi[i]).abs() < 1e-15);
        }
        let th = [0.5, 0.1, -0.2];
        assert!((u - (psi[0] * th[0] + psi[1] * th[1] + psi[2] * th[2])).abs() < 1e-15);
        let e1 = 2.0 * (0.25 * 0.1 + 0.25 * -0.2);
        assert!((c.e1() - e1).abs() < 1e-15);
        let g = [1.0, 2.0, 4.0];
        for i in 0..3 {
            assert!((rate[i] + g[i] * psi[i] * e1).abs() < 1e-15);
        }
        // |b|/|b-hat| = 4 / 2
        let vt = quad_form(&P2, &e) + 2.0 * ((0.25f64 * 0.25) / 1.0 + (0.6f64 * 0.6) / 2.0 + (0.95f64 * 0.95) / 4.0);
        assert!((c.lyapunov() - vt).abs() < 1e-14, "{} vs {vt}", c.lyapunov());
        // step moves theta by Ts * rate
        let mut c2 = ctl();
        c2.step(&input, 0.01).unwrap();
        for i in 0..3 {
            assert!((c2.params()[i] - (th[i] + 0.01 * rate[i])).abs() < 1e-15);
        }
        assert!((c2.lyapunov() - quad_form(&P2, &e)).abs() < 1e-15);
    }

    #[test]
    fn validation() {
        let f = || vec![Nonlinearity::Sin, Nonlinearity::Identity];
        let e = RegressorAdaptiveController::new(f(), vec![2.0, 3.0], vec![1.0, 0.0, 0.0, 1.0], 1.0, vec![1.0], vec![0.0; 3]).unwrap_err();
        assert!(e.to_string().starts_with("p: does not solve eq. (8)"), "{e}");
        let e = RegressorAdaptiveController::new(f(), vec![2.0], P2.to_vec(), 1.0, vec![1.0], vec![0.0; 3]).unwrap_err();
        assert_eq!(e.to_string(), "gains: must have 2 elements (one per state), got 1");
        let e = RegressorAdaptiveController::new(f(), vec![2.0, 3.0], P2.to_vec(), 0.0, vec![1.0], vec![0.0; 3]).unwrap_err();
        assert_eq!(e.to_string(), "b_hat: must be nonzero, with the sign of b");
        let e = RegressorAdaptiveController::new(f(), vec![2.0, 3.0], P2.to_vec(), 1.0, vec![0.0], vec![0.0; 3]).unwrap_err();
        assert_eq!(e.to_string(), "gamma: must be > 0, got 0 (parameter 0)");
        let e = RegressorAdaptiveController::new(f(), vec![2.0, 3.0], P2.to_vec(), 1.0, vec![-1.0, 1.0, 1.0], vec![0.0; 3]).unwrap_err();
        assert_eq!(e.to_string(), "gamma: must be > 0, got -1 (parameter 0)");
        let e = RegressorAdaptiveController::new(f(), vec![2.0, 3.0], P2.to_vec(), 1.0, vec![1.0], vec![0.0; 2]).unwrap_err();
        assert_eq!(e.to_string(), "theta0: must have 3 elements (h = 1/b, then h a_1 .. h a_n), got 2");
        let e = ctl().with_true_parameters(vec![-1.0, 0.0, 0.0]).unwrap_err();
        assert_eq!(e.to_string(), "b_hat: must have the sign of b, but b-hat = 2 and b = -1");
        let e = ctl().with_modification(Modification::BallProjection { radius: -1.0 }).unwrap_err();
        assert_eq!(e.to_string(), "radius: must be > 0, got -1");
        let mut c = ctl();
        let input = StepInput { t: 0.0, y: &[0.0], reference: &[0.0, 0.0], e: &[0.0] };
        assert_eq!(c.step(&input, 0.1).unwrap_err().to_string(), "tracked: the controller has order 2, but the loop tracks 1 states");
    }
}
