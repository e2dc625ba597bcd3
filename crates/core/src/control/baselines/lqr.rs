//! Linear state feedback, with gains designed on the plant's linearisation (LQR via scipy's
//! continuous algebraic Riccati solver in Python design code; PD gains are the same law on the
//! tracking error).

use super::{wrap_angle, MAX_STATES};
use crate::control::{Controller, StepInput};
use crate::error::check;
use crate::Error;
use alloc::{format, vec::Vec};

/// u = -K . s + u0 + F . r, with r = [x*, x*', ..., x*^(n)] the reference and its derivatives
/// (F empty: no feedforward; for a linearisation x^(n) = a . x + b u, F = [-a/b, 1/b] makes the
/// reference a trajectory of the linear model), and s either the tracking error e (empty `setpoint`) or the measured state
/// minus a setpoint, y - x_sp (one setpoint entry per plant state). The state entries listed in
/// `angles` are wrapped into (-pi, pi] after the subtraction, so that an upright pole reached
/// after one turn (theta = 2 pi) counts as upright.
#[derive(Clone, Debug)]
pub struct Lqr {
    gains: Vec<f64>,
    setpoint: Vec<f64>,
    angles: Vec<usize>,
    u0: f64,
    feedforward: Vec<f64>,
}

impl Lqr {
    pub fn new(gains: Vec<f64>, setpoint: Vec<f64>, angles: Vec<usize>, u0: f64, feedforward: Vec<f64>) -> crate::Result<Self> {
        check::all_finite("feedforward", &feedforward)?;
        if gains.is_empty() {
            return Err(Error::new("gains", "must have at least one value"));
        }
        check::all_finite("gains", &gains)?;
        check::all_finite("setpoint", &setpoint)?;
        check::finite("u0", u0)?;
        if !setpoint.is_empty() {
            check::len("setpoint", &setpoint, gains.len())?;
        }
        if gains.len() > MAX_STATES {
            return Err(Error::new("gains", format!("at most {MAX_STATES} values, got {}", gains.len())));
        }
        if let Some(&i) = angles.iter().find(|&&i| i >= gains.len()) {
            return Err(Error::new("angles", format!("state index {i} is out of range for {} gains", gains.len())));
        }
        Ok(Lqr { gains, setpoint, angles, u0, feedforward })
    }

    /// A PD law on the tracking error: u = -(kp e1 + kd e2).
    pub fn pd(kp: f64, kd: f64) -> crate::Result<Self> {
        Lqr::new(alloc::vec![check::finite("kp", kp)?, check::finite("kd", kd)?], Vec::new(), Vec::new(), 0.0, Vec::new())
    }

    pub fn gains(&self) -> &[f64] {
        &self.gains
    }
    pub fn setpoint(&self) -> &[f64] {
        &self.setpoint
    }

    /// The control law at one measurement.
    #[inline]
    pub fn output(&self, input: &StepInput<'_>) -> crate::Result<f64> {
        let m = self.gains.len();
        let mut s = [0.0; MAX_STATES];
        if self.setpoint.is_empty() {
            if input.e.len() < m {
                return Err(Error::new("gains", format!("{m} gains on the tracking error, but the loop tracks {} states", input.e.len())));
            }
            s[..m].copy_from_slice(&input.e[..m]);
        } else {
            if input.y.len() < m {
                return Err(Error::new("gains", format!("{m} gains on the state, but the plant has {} states", input.y.len())));
            }
            for i in 0..m {
                s[i] = input.y[i] - self.setpoint[i];
            }
        }
        for &i in &self.angles {
            s[i] = wrap_angle(s[i]);
        }
        let mut u = self.u0;
        if !self.feedforward.is_empty() {
            if input.reference.len() < self.feedforward.len() {
                return Err(Error::new("feedforward", format!("{} gains, but the reference has {} derivatives", self.feedforward.len(), input.reference.len())));
            }
            for (f, r) in self.feedforward.iter().zip(input.reference) {
                u += f * r;
            }
        }
        for i in 0..m {
            u -= self.gains[i] * s[i];
        }
        Ok(u)
    }
}

impl Controller for Lqr {
    fn params(&self) -> &[f64] {
        &[]
    }
    fn params_mut(&mut self) -> &mut [f64] {
        &mut []
    }
    fn evaluate(&mut self, input: &StepInput<'_>, _theta_dot: &mut [f64]) -> crate::Result<f64> {
        self.output(input)
    }
    fn step(&mut self, input: &StepInput<'_>, _ts: f64) -> crate::Result<f64> {
        self.output(input)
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
    use alloc::vec;

    #[test]
    fn law_on_error_and_state() {
        let mut c = Lqr::pd(3.0, 0.5).unwrap();
        let i = StepInput { t: 0.0, y: &[9.0, 9.0], reference: &[0.0; 3], e: &[0.2, -1.0] };
        assert!((c.step(&i, 0.01).unwrap() - -(0.6 - 0.5)).abs() < 1e-15);
        let mut c = Lqr::new(vec![-1.0, -2.0, 30.0, 5.0], vec![0.0; 4], vec![2], 0.0, vec![]).unwrap();
        let y = [0.5, 0.1, 2.0 * core::f64::consts::PI + 0.1, 0.0];
        let i = StepInput { t: 0.0, y: &y, reference: &[0.0; 3], e: &[0.0, 0.0] };
        let want = -(-0.5 - 0.2 + 30.0 * 0.1);
        assert!((c.step(&i, 0.01).unwrap() - want).abs() < 1e-12);
    }

    #[test]
    fn errors() {
        let mut c = Lqr::new(vec![1.0, 1.0], vec![], vec![], 0.5, vec![2.0, 0.0, 3.0]).unwrap();
        let i = StepInput { t: 0.0, y: &[0.0; 2], reference: &[0.1, 0.7, -0.2], e: &[0.0, 0.0] };
        assert!((c.step(&i, 0.01).unwrap() - (0.5 + 0.2 - 0.6)).abs() < 1e-15);
        assert_eq!(Lqr::new(vec![], vec![], vec![], 0.0, vec![]).unwrap_err().to_string(), "gains: must have at least one value");
        assert_eq!(Lqr::new(vec![1.0, 2.0], vec![0.0], vec![], 0.0, vec![]).unwrap_err().to_string(), "setpoint: must have 2 elements, got 1");
        assert_eq!(Lqr::new(vec![1.0, 2.0], vec![], vec![2], 0.0, vec![]).unwrap_err().to_string(), "angles: state index 2 is out of range for 2 gains");
        let mut c = Lqr::new(vec![1.0, 2.0, 3.0], vec![], vec![], 0.0, vec![]).unwrap();
        let i = StepInput { t: 0.0, y: &[0.0, 0.0], reference: &[0.0; 3], e: &[0.0, 0.0] };
        assert_eq!(c.step(&i, 0.01).unwrap_err().to_string(), "gains: 3 gains on the tracking error, but the loop tracks 2 states");
    }
}
