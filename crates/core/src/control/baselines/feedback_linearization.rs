//! Feedback linearisation with a model of the plant: with the exact model it cancels the
//! nonlinearity completely, an upper bound no model-free controller can beat.

use super::{need_errors, MAX_STATES};
use crate::control::{Controller, StepInput};
use crate::plant::Plant;
use crate::Error;
use alloc::{boxed::Box, format, vec::Vec};

/// For a plant whose state `state` is the highest tracked derivative x_n (x_n' = f(x) + b(x) u):
///
/// u = (v - f(y)) / b(y),  v = x*^(n) - k_1 e_1 - ... - k_n e_n,
///
/// with f and b read off the model itself (f = x_n' at u = 0, b = x_n' at u = 1 minus f), at the
/// measured state y. With the exact model the tracking error obeys e^(n) + k_n e^(n-1) + ... +
/// k_1 e = d. The law is undefined where b(y) = 0 (the pendulum lying horizontal): |b| below
/// `b_min` is an evaluation error, so the run stops with that reason instead of dividing by zero.
pub struct FeedbackLinearization {
    model: Box<dyn Plant>,
    gains: Vec<f64>,
    state: usize,
    b_min: f64,
}

impl Clone for FeedbackLinearization {
    fn clone(&self) -> Self {
        FeedbackLinearization { model: self.model.box_clone(), gains: self.gains.clone(), state: self.state, b_min: self.b_min }
    }
}

impl core::fmt::Debug for FeedbackLinearization {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("FeedbackLinearization").field("gains", &self.gains).field("state", &self.state).finish()
    }
}

impl FeedbackLinearization {
    pub fn new(model: Box<dyn Plant>, gains: Vec<f64>, state: usize, b_min: f64) -> crate::Result<Self> {
        let nx = model.dim();
        if nx > MAX_STATES {
            return Err(Error::new("model", format!("at most {MAX_STATES} states, got {nx}")));
        }
        if state >= nx {
            return Err(Error::new("state", format!("state index {state} is out of range for a model of dimension {nx}")));
        }
        if gains.is_empty() {
            return Err(Error::new("gains", "must have at least one value"));
        }
        if let Some(i) = gains.iter().position(|g| !(g.is_finite() && *g > 0.0)) {
            return Err(Error::new("gains", format!("element {i} must be > 0, got {}", gains[i])));
        }
        crate::error::check::positive("b_min", b_min)?;
        Ok(FeedbackLinearization { model, gains, state, b_min })
    }

    #[inline]
    fn law(&self, input: &StepInput<'_>) -> crate::Result<f64> {
        let n = self.gains.len();
        let nx = self.model.dim();
        need_errors("feedback-linearization", input.e, n)?;
        if input.y.len() != nx {
            return Err(Error::new("model", format!("has {nx} states, the plant {}", input.y.len())));
        }
        let mut dx = [0.0; MAX_STATES];
        self.model.derivative(input.t, input.y, 0.0, 0.0, &mut dx[..nx]);
        let f = dx[self.state];
        self.model.derivative(input.t, input.y, 1.0, 0.0, &mut dx[..nx]);
        let b = dx[self.state] - f;
        if !(b.abs() >= self.b_min) {
            return Err(Error::new("feedback-linearization", format!("input gain b(y) = {b} is below b_min = {}", self.b_min)));
        }
        let mut v = input.reference[n];
        for i in 0..n {
            v -= self.gains[i] * input.e[i];
        }
        Ok((v - f) / b)
    }
}

impl Controller for FeedbackLinearization {
    fn order(&self) -> Option<usize> {
        Some(self.gains.len())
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
    /// No parameters: nothing to constrain.
    fn constrain(&self, _theta: &mut [f64]) {}
    fn check_continuous(&self) -> crate::Result<()> {
        Ok(())
    }
    /// No internal state.
    fn reset(&mut self) {}
    /// None: the law is memoryless.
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
    use crate::plant::Pendulum;
    use alloc::vec;

    #[test]
    fn cancels_the_model() {
        let p = Pendulum::default();
        let mut c = FeedbackLinearization::new(Box::new(p.clone()), vec![25.0, 10.0], 1, 1e-6).unwrap();
        let y = [0.3, -0.4];
        let r = [0.1, 0.2, -0.5];
        let e = [0.2, -0.6];
        let u = c.step(&StepInput { t: 0.0, y: &y, reference: &r, e: &e }, 0.01).unwrap();
        let mut dx = [0.0; 2];
        p.derivative(0.0, &y, u, 0.0, &mut dx);
        assert!((dx[1] - (-0.5 - 25.0 * 0.2 + 10.0 * 0.6)).abs() < 1e-12);
    }

    #[test]
    fn errors() {
        let p = Box::new(Pendulum::default());
        assert_eq!(FeedbackLinearization::new(p.clone(), vec![1.0], 2, 1e-6).unwrap_err().to_string(), "state: state index 2 is out of range for a model of dimension 2");
        assert_eq!(FeedbackLinearization::new(p.clone(), vec![1.0, -1.0], 1, 1e-6).unwrap_err().to_string(), "gains: element 1 must be > 0, got -1");
        let mut c = FeedbackLinearization::new(p, vec![1.0, 1.0], 1, 1e-6).unwrap();
        let y = [core::f64::consts::FRAC_PI_2, 0.0];
        let err = c.step(&StepInput { t: 0.0, y: &y, reference: &[0.0; 3], e: &[0.0, 0.0] }, 0.01).unwrap_err().to_string();
        assert!(err.starts_with("feedback-linearization: input gain b(y) = "), "{err}");
    }
}
