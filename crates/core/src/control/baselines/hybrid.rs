//! The paper's adaptive FLS plus a linear term (a PD on the tracking error, or a full-state
//! feedback): the linear term gives the proportional action eq. (14) lacks (PAPER.md, Section
//! 3 note), the FLS adapts to what the linear term leaves.

use super::Lqr;
use crate::control::{AdaptiveFuzzyController, Controller, StepInput};
use alloc::vec::Vec;

/// u = Psi-hat(E)^T Theta-hat + u_lin, Theta-hat' = -Gamma Psi-hat E1 (eqs. 14, 16), with u_lin
/// the output of a fixed linear law ([`Lqr`]: -(kp e1 + kd e2) for a PD). Theta-hat, E1 and the
/// Lyapunov monitor are the adaptive part's.
#[derive(Clone, Debug)]
pub struct Hybrid {
    fls: AdaptiveFuzzyController,
    linear: Lqr,
}

impl Hybrid {
    pub fn new(fls: AdaptiveFuzzyController, linear: Lqr) -> Self {
        Hybrid { fls, linear }
    }
    pub fn adaptive(&self) -> &AdaptiveFuzzyController {
        &self.fls
    }
    pub fn linear(&self) -> &Lqr {
        &self.linear
    }
}

impl Controller for Hybrid {
    fn order(&self) -> Option<usize> {
        self.fls.order()
    }
    fn params(&self) -> &[f64] {
        self.fls.params()
    }
    fn params_mut(&mut self) -> &mut [f64] {
        self.fls.params_mut()
    }
    fn evaluate(&mut self, input: &StepInput<'_>, theta_dot: &mut [f64]) -> crate::Result<f64> {
        Ok(self.fls.evaluate(input, theta_dot)? + self.linear.output(input)?)
    }
    fn step(&mut self, input: &StepInput<'_>, ts: f64) -> crate::Result<f64> {
        let lin = self.linear.output(input)?;
        Ok(self.fls.step(input, ts)? + lin)
    }
    fn e1(&self) -> f64 {
        self.fls.e1()
    }
    fn lyapunov(&self) -> f64 {
        self.fls.lyapunov()
    }
    fn constrain(&self, theta: &mut [f64]) {
        self.fls.constrain(theta);
    }
    fn check_continuous(&self) -> crate::Result<()> {
        self.fls.check_continuous()
    }
    fn reset(&mut self) {
        self.fls.reset();
    }
    /// The adaptive part's (the LQR term has none).
    fn state(&self) -> Vec<f64> {
        self.fls.state()
    }
    fn set_state(&mut self, state: &[f64]) -> crate::Result<()> {
        self.fls.set_state(state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fuzzy::{GridFls, TNorm, TriangularPartition};
    use alloc::vec;

    #[test]
    fn is_the_sum_and_adapts_like_the_fls() {
        let fls = GridFls::new(vec![TriangularPartition::uniform(5, 0.5).unwrap(), TriangularPartition::uniform(5, 2.0).unwrap()], TNorm::AlgebraicProduct).unwrap();
        let a = AdaptiveFuzzyController::new(fls, vec![2.0, 0.5, 0.5, 1.0], 1.5, vec![10.0], vec![0.1; 25]).unwrap();
        let mut h = Hybrid::new(a.clone(), Lqr::pd(20.0, 5.0).unwrap());
        let mut alone = a;
        let e = [0.13, -0.4];
        let i = StepInput { t: 0.0, y: &[0.0, 0.0], reference: &[0.0; 3], e: &e };
        let uh = h.step(&i, 1e-3).unwrap();
        let ua = alone.step(&i, 1e-3).unwrap();
        assert!((uh - (ua - (20.0 * 0.13 - 5.0 * 0.4))).abs() < 1e-14);
        assert_eq!(h.params(), alone.params());
        assert_eq!(h.e1(), alone.e1());
    }
}
