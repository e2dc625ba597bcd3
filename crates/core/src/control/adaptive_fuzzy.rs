//! The paper's adaptive fuzzy logic controller (Section 3, Theorem 3, Algorithm 1).

use super::adaptation::Modification;
use super::estimator::{set_state_with_memory, state_with_memory, step_with_estimate, ErrorEstimator, Estimator};
use super::filtered_error::FilteredError;
use super::law::{AdaptiveLaw, Regressor};
use super::{Controller, StepInput};
use crate::fuzzy::grid::GridFls;
use alloc::vec::Vec;

/// u = Psi-hat(E)^T Theta-hat (eq. 14) with Theta-hat' = -Gamma Psi-hat E1 (eq. 16),
/// E1 = B^T P E, B = [0 .. 0 b-hat]^T; the fuzzy system's inputs are the tracking errors
/// e_1 .. e_n, so P is n x n with n the number of inputs. The regressor is sparse: only the
/// 2^n rules of the cell around E fire.
#[derive(Clone, Debug)]
pub struct AdaptiveFuzzyController {
    fls: GridFls,
    /// Theta-hat (one consequent per rule), Gamma = diag(gamma_l), P, b_hat, the modification.
    law: AdaptiveLaw,
    /// Scratch for the firing rules (2^p entries), so that a step never allocates.
    idx: Vec<usize>,
    w: Vec<f64>,
    /// Position-only measurement: e_2 .. e_n estimated from e_1 (None: the error as given).
    estimator: Option<ErrorEstimator>,
}

impl AdaptiveFuzzyController {
    /// `gamma`: one value for every rule, or one per rule; `theta0`: Theta-hat(0), one per rule.
    pub fn new(fls: GridFls, p: Vec<f64>, b_hat: f64, gamma: Vec<f64>, theta0: Vec<f64>) -> crate::Result<Self> {
        let n = fls.n_inputs();
        let r = fls.n_rules();
        let filter = FilteredError::new(p, n, b_hat)?;
        let law = AdaptiveLaw::new(filter, r, gamma, "rule", theta0, None)?;
        Ok(AdaptiveFuzzyController { law, idx: alloc::vec![0; fls.n_active()], w: alloc::vec![0.0; fls.n_active()], fls, estimator: None })
    }

    /// A robust modification of eq. (16) (validated against Theta-hat(0)); see
    /// [`Modification`].
    pub fn with_modification(mut self, m: Modification) -> crate::Result<Self> {
        self.law.set_modification(m)?;
        Ok(self)
    }

    pub fn modification(&self) -> &Modification {
        self.law.modification()
    }

    /// Estimate e_2 .. e_n from e_1 inside the controller (position-only measurement; see
    /// [`ErrorEstimator`]): the steps then read only `e[0]` of their input. Sampled-data only.
    /// Errors name the estimator's field under `estimator` ("estimator.alpha: ...").
    pub fn with_estimator(mut self, kind: Estimator) -> crate::Result<Self> {
        self.estimator = Some(ErrorEstimator::for_controller(kind, self.fls.n_inputs())?);
        Ok(self)
    }

    /// The error estimator, when the controller measures e_1 only.
    pub fn estimator(&self) -> Option<&ErrorEstimator> {
        self.estimator.as_ref()
    }
    /// The error estimator, to save or restore its memory with the controller's state.
    pub fn estimator_mut(&mut self) -> Option<&mut ErrorEstimator> {
        self.estimator.as_mut()
    }

    /// The adaptive law (Theta-hat, Gamma, the modification, the monitors).
    pub fn law(&self) -> &AdaptiveLaw {
        &self.law
    }
    /// The adaptive law, for an ensemble that stepped this controller's run in a lane.
    pub(crate) fn law_mut(&mut self) -> &mut AdaptiveLaw {
        &mut self.law
    }
    pub fn fls(&self) -> &GridFls {
        &self.fls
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

    /// The firing rules at `e` into the scratch, and E1 (with the monitors).
    #[inline]
    fn fire(&mut self, e: &[f64]) -> crate::Result<f64> {
        self.fls.active(e, &mut self.idx, &mut self.w)?;
        Ok(self.law.observe_with_error_energy(e))
    }

    /// The firing rules at `e` into the scratch, then u = Psi-hat^T Theta-hat (eq. 14) and E1.
    #[inline]
    fn output(&mut self, e: &[f64]) -> crate::Result<(f64, f64)> {
        let e1 = self.fire(e)?;
        let theta = self.law.theta();
        let mut u = 0.0;
        for (&l, &w) in self.idx.iter().zip(&self.w) {
            u += w * theta[l];
        }
        Ok((u, e1))
    }

    /// Steps 3-6 of Algorithm 1 on the error `e` the controller uses.
    #[inline(always)]
    fn step_on(&mut self, e: &[f64], ts: f64) -> crate::Result<f64> {
        if self.fls.is_bilinear() {
            // the paper's case: the four firing rules in fixed-size arrays, no scratch
            let (idx, w) = self.fls.bilinear(e)?;
            let e1 = self.law.observe_with_error_energy(e);
            return Ok(self.law.output_and_step(&idx, &w, e1, ts));
        }
        let e1 = self.fire(e)?;
        Ok(self.law.output_and_step(&self.idx, &self.w, e1, ts))
    }
}

impl Controller for AdaptiveFuzzyController {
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
        let (u, e1) = self.output(input.e)?;
        self.law.rate(Regressor::Sparse { index: &self.idx, weight: &self.w }, e1, theta_dot);
        Ok(u)
    }

    /// Algorithm 1, steps 3-6: u at the current Theta-hat (eq. 14), then the law's update.
    #[inline]
    fn step(&mut self, input: &StepInput<'_>, ts: f64) -> crate::Result<f64> {
        if self.estimator.is_none() {
            return self.step_on(input.e, ts);
        }
        step_with_estimate(self, |c| &mut c.estimator, input.e, ts, Self::step_on)
    }

    fn e1(&self) -> f64 {
        self.law.e1()
    }
    fn lyapunov(&self) -> f64 {
        self.law.lyapunov()
    }
    fn reset(&mut self) {
        self.law.reset();
        if let Some(est) = self.estimator.as_mut() {
            est.reset();
        }
    }
    /// The adaptive law's state (the filtered dead zone's E1), then the estimator's memory.
    fn state(&self) -> Vec<f64> {
        state_with_memory(&self.law, self.estimator.as_ref())
    }
    fn set_state(&mut self, state: &[f64]) -> crate::Result<()> {
        set_state_with_memory(&mut self.law, self.estimator.as_mut(), state)
    }
    fn check_continuous(&self) -> crate::Result<()> {
        if self.estimator.is_some() {
            return Err(crate::Error::new("estimator", "estimates the error once per control period: sampled-data mode only"));
        }
        self.law.check_continuous()
    }
    fn constrain(&self, theta: &mut [f64]) {
        self.law.constrain(theta);
    }
    fn as_any_mut(&mut self) -> Option<&mut dyn core::any::Any> {
        Some(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fuzzy::{TNorm, TriangularPartition};
    use alloc::vec;

    fn ctl() -> AdaptiveFuzzyController {
        let fls = GridFls::new(
            vec![TriangularPartition::uniform(5, 0.5).unwrap(), TriangularPartition::uniform(5, 2.0).unwrap()],
            TNorm::AlgebraicProduct,
        )
        .unwrap();
        AdaptiveFuzzyController::new(fls, vec![2.0, 0.5, 0.5, 1.0], 1.5, vec![10.0], vec![0.1; 25]).unwrap()
    }

    #[test]
    fn one_step_is_minus_gamma_psi_e1_ts() {
        let mut c = ctl();
        let e = [0.13, -0.4];
        let mut psi = vec![0.0; 25];
        c.fls().regressor(&e, &mut psi).unwrap();
        let before = c.params().to_vec();
        let input = StepInput { t: 0.0, y: &[0.0, 0.0], reference: &[0.0; 3], e: &e };
        let u = c.step(&input, 1e-3).unwrap();
        let e1 = 1.5 * (0.5 * e[0] + 1.0 * e[1]);
        assert!((u - 0.1).abs() < 1e-15);
        for l in 0..25 {
            let want = before[l] - 10.0 * psi[l] * e1 * 1e-3;
            assert!((c.params()[l] - want).abs() < 1e-15, "rule {l}");
        }
        // evaluate gives the same rate without moving theta
        let mut c2 = ctl();
        let mut rate = vec![0.0; 25];
        c2.evaluate(&input, &mut rate).unwrap();
        for l in 0..25 {
            assert!((rate[l] + 10.0 * psi[l] * e1).abs() < 1e-15);
        }
    }

    #[test]
    fn modifications_change_rate_and_step_as_documented() {
        let e = [0.13, -0.4];
        let input = StepInput { t: 0.0, y: &[0.0, 0.0], reference: &[0.0; 3], e: &e };
        let mut pure_rate = vec![0.0; 25];
        ctl().evaluate(&input, &mut pure_rate).unwrap();
        // sigma: rate - sigma gamma theta (theta = 0.1 everywhere, gamma = 10)
        let mut c = ctl().with_modification(Modification::Sigma { sigma: 0.5 }).unwrap();
        let mut rate = vec![0.0; 25];
        c.evaluate(&input, &mut rate).unwrap();
        for l in 0..25 {
            assert!((rate[l] - (pure_rate[l] - 0.5 * 10.0 * 0.1)).abs() < 1e-14, "rule {l}");
        }
        // pure step = theta + ts * pure rate; sigma step adds the leak at the old theta
        let mut p = ctl();
        p.step(&input, 1e-3).unwrap();
        c.step(&input, 1e-3).unwrap();
        for l in 0..25 {
            assert!((c.params()[l] - (p.params()[l] - 1e-3 * 0.5 * 10.0 * 0.1)).abs() < 1e-15);
        }
        // ball projection: one huge step lands on the sphere
        let mut b = ctl().with_modification(Modification::BallProjection { radius: 1.0 }).unwrap();
        b.step(&input, 10.0).unwrap();
        let n: f64 = b.params().iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!((n - 1.0).abs() < 1e-12, "{n}");
        // dead zone wider than |E1|: no adaptation at all
        let mut d = ctl().with_modification(Modification::DeadZone { width: 10.0, tau_f: 0.0 }).unwrap();
        d.step(&input, 1e-3).unwrap();
        assert!(d.params().iter().all(|&v| v == 0.1));
        // filtered dead zone: the first update sees z_0 = 0, the second the filtered first E1;
        // reset clears the filter, so a second run repeats the first exactly
        let mut f = ctl().with_modification(Modification::DeadZone { width: 0.0, tau_f: 0.01 }).unwrap();
        let run = |f: &mut AdaptiveFuzzyController| {
            f.step(&input, 1e-3).unwrap();
            let first = f.params().to_vec();
            f.step(&input, 1e-3).unwrap();
            (first, f.params().to_vec())
        };
        let (first, second) = run(&mut f);
        assert!(first.iter().all(|&v| v == 0.1));
        let c = 1.0 - (-0.1f64).exp();
        let mut pure = ctl();
        pure.step(&input, 1e-3).unwrap();
        for l in 0..25 {
            let want = 0.1 + c * (pure.params()[l] - 0.1);
            assert!((second[l] - want).abs() < 1e-15, "rule {l}");
        }
        assert!(f.check_continuous().is_err());
        f.reset();
        assert_eq!(run(&mut f), (first, second));
        let err = ctl().with_modification(Modification::BallProjection { radius: 0.1 }).unwrap_err().to_string();
        assert!(err.starts_with("theta0: lies outside the projection ball: ||theta0|| = 0.5") && err.ends_with("> radius = 0.1"), "{err}");
    }

    #[test]
    fn estimator_replaces_the_error_derivative_and_reads_e1_only() {
        // with a raw difference, step k uses [e1_k, (e1_k - e1_{k-1}) / ts]: the same as a plain
        // controller given that error, whatever the input's e_2 says (NaN here)
        let ts = 1e-3;
        let mut est = ctl().with_estimator(Estimator::Difference { tau: 0.0 }).unwrap();
        let mut plain = ctl();
        let e1s = [0.1, 0.1004, 0.1011, 0.1013];
        for (k, &e1) in e1s.iter().enumerate() {
            let measured = [e1, f64::NAN];
            let de = if k == 0 { 0.0 } else { (e1 - e1s[k - 1]) / ts };
            let full = [e1, de];
            let ue = est.step(&StepInput { t: 0.0, y: &measured, reference: &[0.0; 3], e: &measured }, ts).unwrap();
            let up = plain.step(&StepInput { t: 0.0, y: &full, reference: &[0.0; 3], e: &full }, ts).unwrap();
            assert_eq!(ue, up, "step {k}");
            assert_eq!(est.params(), plain.params());
        }
        assert!(est.check_continuous().unwrap_err().to_string().starts_with("estimator: "));
        est.reset();
        plain.reset();
        assert_eq!(est.params(), plain.params());
        assert_eq!(est.estimator().unwrap().order(), 2);
        let err = ctl().with_estimator(Estimator::HighGain { epsilon: 0.1, alpha: vec![1.0] }).unwrap_err().to_string();
        assert_eq!(err, "estimator.alpha: must have 2 elements (one per tracked state), got 1");
    }

    #[test]
    fn the_state_carries_the_estimators_memory() {
        // a copy made mid-run from Theta-hat and the state continues bit for bit; without the
        // memory it would restart its difference (no derivative at its first sample)
        let ts = 1e-3;
        let e1 = |k: usize| [0.1 * (0.01 * k as f64).sin(), f64::NAN];
        let step = |c: &mut AdaptiveFuzzyController, k: usize| c.step(&StepInput { t: 0.0, y: &e1(k), reference: &[0.0; 3], e: &e1(k) }, ts).unwrap();
        for kind in [Estimator::Difference { tau: 0.02 }, Estimator::HighGain { epsilon: 0.01, alpha: vec![] }] {
            let mut a = ctl().with_estimator(kind.clone()).unwrap();
            for k in 0..40 {
                step(&mut a, k);
            }
            let state = a.state();
            assert_eq!(state.len(), 1 + 4);
            let mut b = ctl().with_estimator(kind).unwrap();
            b.params_mut().copy_from_slice(a.params());
            b.set_state(&state).unwrap();
            for k in 40..80 {
                assert_eq!(step(&mut a, k).to_bits(), step(&mut b, k).to_bits(), "step {k}");
            }
            assert_eq!(a.params(), b.params());
            let before = b.state();
            let e = b.set_state(&state[..4]).unwrap_err();
            assert_eq!(e.to_string(), "state: must have 5 elements (the adaptive law's 1, then the estimator's memory of 4), got 4");
            let mut bad = state.clone();
            bad[4] = 0.5;
            let e = b.set_state(&bad).unwrap_err();
            assert_eq!(e.to_string(), "state: the estimator's memory: the last value (started) must be 0 or 1, got 0.5");
            bad[4] = 1.0;
            bad[0] = f64::NAN;
            assert!(b.set_state(&bad).is_err());
            assert_eq!(b.state(), before);
        }
        assert_eq!(ctl().state().len(), 1);
    }

    #[test]
    fn validation() {
        let fls = ctl().fls().clone();
        let e = AdaptiveFuzzyController::new(fls.clone(), vec![1.0, 2.0, 2.0, 1.0], 1.0, vec![1.0], vec![0.0; 25]).unwrap_err();
        assert_eq!(e.to_string(), "p: must be positive definite");
        let e = AdaptiveFuzzyController::new(fls.clone(), vec![1.0, 0.0, 0.0, 1.0], 1.0, vec![0.0], vec![0.0; 25]).unwrap_err();
        assert!(e.to_string().starts_with("gamma: must be > 0, got 0"), "{e}");
        let e = AdaptiveFuzzyController::new(fls, vec![1.0, 0.0, 0.0, 1.0], 1.0, vec![1.0], vec![0.0; 3]).unwrap_err();
        assert_eq!(e.to_string(), "theta0: must have 25 elements, got 3");
    }
}
