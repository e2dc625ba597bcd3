//! The companion-form reference model that the literature's adaptive controllers track: the
//! loop's reference x* (x*_1 .. x*_n and x*_n') is the output of
//! x*_n' = -k_1 x*_1 - .. - k_n x*_n + r, so that the model's command is r = x*_n' + k . x*, and
//! the error dynamics e_n' + k_n e_n + .. + k_1 e_1 = 0 are the model's (eq. 5).

use super::linalg::check_spd;
use super::regressor_adaptive::lyapunov_residual;
use super::StepInput;
use crate::error::check;
use crate::Error;
use alloc::vec::Vec;

/// The gains k_1 .. k_n of the model and P with A^T P + P A = -Q < 0 for its companion matrix A.
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceModel {
    gains: Vec<f64>,
}

impl ReferenceModel {
    /// `gains`: k_1 .. k_n (n >= 1, at most `max` when given); `p`, n x n row-major, must solve
    /// eq. (8) for them (checked).
    pub fn new(gains: Vec<f64>, p: &[f64], max: Option<usize>) -> crate::Result<Self> {
        let n = gains.len();
        if n == 0 {
            return Err(Error::new("gains", "must have at least one value (the order n)"));
        }
        if let Some(m) = max.filter(|&m| n > m) {
            return Err(Error::new("gains", alloc::format!("must have at most {m} values, got {n}")));
        }
        check::all_finite("gains", &gains)?;
        check::len_of("p", p.len(), n * n, "n x n for n gains")?;
        if check_spd("p", &lyapunov_residual(&gains, p), n).is_err() {
            return Err(Error::new("p", "does not solve eq. (8) for the gains: -(A^T P + P A) must be positive definite"));
        }
        Ok(ReferenceModel { gains })
    }

    pub fn order(&self) -> usize {
        self.gains.len()
    }
    pub fn gains(&self) -> &[f64] {
        &self.gains
    }

    /// The tracked plant states x = x* + e into `x` (length n).
    #[inline]
    pub fn plant_state(&self, input: &StepInput<'_>, x: &mut [f64]) {
        for (i, xi) in x.iter_mut().enumerate() {
            *xi = input.reference[i] + input.e[i];
        }
    }

    /// The model's command r = x*_n' + k . x*.
    #[inline]
    pub fn command(&self, input: &StepInput<'_>) -> f64 {
        let n = self.gains.len();
        input.reference[n] + self.gains.iter().zip(input.reference).map(|(k, r)| k * r).sum::<f64>()
    }

    /// The desired x_n' of the error dynamics, v = x*_n' - k . e.
    #[inline]
    pub fn desired_rate(&self, input: &StepInput<'_>) -> f64 {
        let n = self.gains.len();
        input.reference[n] - self.gains.iter().zip(input.e).map(|(k, e)| k * e).sum::<f64>()
    }

    /// Error unless the loop gives the n tracking errors (and x*_1 .. x*_n, x*_n').
    #[inline]
    pub fn need(&self, name: &str, input: &StepInput<'_>) -> crate::Result<()> {
        let n = self.gains.len();
        if input.e.len() < n || input.reference.len() < n + 1 {
            return Err(Error::new(name, alloc::format!("needs {n} tracked states, the loop gives {}", input.e.len())));
        }
        Ok(())
    }
}
