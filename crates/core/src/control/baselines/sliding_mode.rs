//! Sliding-mode control with a boundary layer (Slotine & Li, ch. 7).

use super::need_errors;
use crate::control::{Controller, StepInput};
use crate::error::check;
use crate::Error;
use alloc::{format, vec::Vec};

/// Sliding surface s = e_n + lambda_{n-1} e_{n-1} + ... + lambda_1 e_1 and
///
/// u = (x*^(n) - sum_{i<n} lambda_i e_{i+1}) / b_hat - sign(b_hat) k sat(s / phi),
///
/// the equivalent control of the nominal model x^(n) = b_hat u (f-hat = 0) plus a switching term
/// smoothed by a boundary layer of width phi (sat clips to [-1, 1]); inside the layer the law is
/// linear, u ~ -sign(b_hat) k s / phi, which removes chattering at the price of a residual
/// |s| <= phi. b_hat carries the sign of the control direction (the sign of b, which may be
/// negative): with it, s' = b u + ... gets the term -|b| k sat(s / phi), so s s' < 0 outside the
/// layer when k dominates the model error, k >= (|f| + |d|) / |b|.
#[derive(Clone, Debug)]
pub struct SlidingMode {
    lambda: Vec<f64>,
    k: f64,
    phi: f64,
    b_hat: f64,
    /// sign(b_hat): the switching term's sign.
    direction: f64,
    last_s: f64,
}

impl SlidingMode {
    /// `lambda`: the surface's coefficients lambda_1 .. lambda_{n-1}, each > 0; `k`, `phi` > 0;
    /// `b_hat`: finite and nonzero, of the sign of b.
    pub fn new(lambda: Vec<f64>, k: f64, phi: f64, b_hat: f64) -> crate::Result<Self> {
        if let Some(i) = lambda.iter().position(|l| !(l.is_finite() && *l > 0.0)) {
            return Err(Error::new("lambda", format!("element {i} must be > 0, got {}", lambda[i])));
        }
        let k = check::positive("k", k)?;
        let phi = check::positive("phi", phi)?;
        if check::finite("b_hat", b_hat)? == 0.0 {
            return Err(Error::new("b_hat", "must be nonzero"));
        }
        Ok(SlidingMode { lambda, k, phi, b_hat, direction: b_hat.signum(), last_s: 0.0 })
    }

    #[inline]
    fn law(&mut self, input: &StepInput<'_>) -> crate::Result<f64> {
        let n = self.lambda.len() + 1;
        need_errors("sliding-mode", input.e, n)?;
        if input.reference.len() < n + 1 {
            return Err(Error::new("sliding-mode", format!("needs the reference's derivative of order {n}")));
        }
        let e = input.e;
        let mut s = e[n - 1];
        let mut eq = input.reference[n];
        for i in 0..n - 1 {
            s += self.lambda[i] * e[i];
            eq -= self.lambda[i] * e[i + 1];
        }
        self.last_s = s;
        Ok(eq / self.b_hat - self.direction * self.k * (s / self.phi).clamp(-1.0, 1.0))
    }

    /// The sliding variable s at the last evaluation.
    pub fn surface(&self) -> f64 {
        self.last_s
    }
}

impl Controller for SlidingMode {
    fn order(&self) -> Option<usize> {
        Some(self.lambda.len() + 1)
    }
    fn params(&self) -> &[f64] {
        &[]
    }
    fn params_mut(&mut self) -> &mut [f64] {
        &mut []
    }
    fn evaluate(&mut self, input: &StepInput<'_>, _theta_dot: &mut [f64]) -> crate::Result<f64> {
        self.law(input)
    }
    fn step(&mut self, input: &StepInput<'_>, _ts: f64) -> crate::Result<f64> {
        self.law(input)
    }
    /// The sliding variable s plays E1's role.
    fn e1(&self) -> f64 {
        self.last_s
    }
    /// s^2 / 2, the sliding condition's Lyapunov function.
    fn lyapunov(&self) -> f64 {
        0.5 * self.last_s * self.last_s
    }
    fn reset(&mut self) {
        self.last_s = 0.0;
    }
    /// No parameters: nothing to constrain.
    fn constrain(&self, _theta: &mut [f64]) {}
    fn check_continuous(&self) -> crate::Result<()> {
        Ok(())
    }
    /// None: the law is memoryless (s is a monitor).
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

    #[test]
    fn law_inside_and_outside_the_layer() {
        let mut c = SlidingMode::new(vec![2.0], 10.0, 0.5, 2.0).unwrap();
        let i = StepInput { t: 0.0, y: &[0.0; 2], reference: &[0.0, 0.0, 1.0], e: &[0.1, 0.05] };
        // s = 0.05 + 0.2 = 0.25, inside: u = (1 - 0.1)/2 - 10 * 0.5
        assert!((c.step(&i, 0.01).unwrap() - (0.45 - 5.0)).abs() < 1e-14);
        assert!((c.surface() - 0.25).abs() < 1e-15);
        let i = StepInput { e: &[1.0, 0.0], ..i };
        assert!((c.step(&i, 0.01).unwrap() - (0.5 - 10.0)).abs() < 1e-14);
    }

    #[test]
    fn a_negative_b_hat_mirrors_the_law() {
        // the same errors with b_hat of the other sign: u negated exactly, s unchanged
        let i = StepInput { t: 0.0, y: &[0.0; 2], reference: &[0.0, 0.0, 1.0], e: &[0.1, 0.05] };
        for e in [[0.1, 0.05], [1.0, 0.0], [-0.3, 0.2]] {
            let i = StepInput { e: &e, ..i };
            let mut pos = SlidingMode::new(vec![2.0], 10.0, 0.5, 2.0).unwrap();
            let mut neg = SlidingMode::new(vec![2.0], 10.0, 0.5, -2.0).unwrap();
            assert_eq!(neg.step(&i, 0.01).unwrap(), -pos.step(&i, 0.01).unwrap());
            assert_eq!(neg.surface(), pos.surface());
        }
        // s = 0.25 inside the layer: u = (1 - 0.1)/(-2) + 10 * 0.5
        let mut c = SlidingMode::new(vec![2.0], 10.0, 0.5, -2.0).unwrap();
        assert!((c.step(&i, 0.01).unwrap() - (-0.45 + 5.0)).abs() < 1e-14);
    }

    #[test]
    fn errors() {
        assert_eq!(SlidingMode::new(vec![1.0], 1.0, 1.0, 0.0).unwrap_err().to_string(), "b_hat: must be nonzero");
        assert_eq!(SlidingMode::new(vec![1.0], 1.0, 1.0, -0.0).unwrap_err().to_string(), "b_hat: must be nonzero");
        assert_eq!(SlidingMode::new(vec![1.0], 1.0, 1.0, f64::NAN).unwrap_err().to_string(), "b_hat: must be finite, got NaN");
        assert_eq!(SlidingMode::new(vec![0.0], 1.0, 1.0, 1.0).unwrap_err().to_string(), "lambda: element 0 must be > 0, got 0");
        assert_eq!(SlidingMode::new(vec![1.0], 1.0, 0.0, 1.0).unwrap_err().to_string(), "phi: must be > 0, got 0");
        let mut c = SlidingMode::new(vec![1.0, 1.0], 1.0, 1.0, 1.0).unwrap();
        let i = StepInput { t: 0.0, y: &[0.0; 2], reference: &[0.0; 3], e: &[0.0, 0.0] };
        assert_eq!(c.step(&i, 0.01).unwrap_err().to_string(), "sliding-mode: needs 3 tracked states, the loop gives 2");
    }
}
