//! Gaussian basis functions on a grid of centres: the fuzzy basis functions of Wang's adaptive
//! fuzzy systems (normalised: product inference and centre-average defuzzification) and the
//! Gaussian radial basis network of Sanner & Slotine (not normalised).

use crate::error::check;
use crate::Error;
use alloc::{format, vec::Vec};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// Most inputs a grid takes (the rules grow as the product of the sets per input).
pub const MAX_INPUTS: usize = 4;

/// One basis function per cell of the grid (input 0 slowest, C order), each
/// prod_j exp(-((x_j - c_j) / w_j)^2), divided by their sum when `normalised`.
#[derive(Clone, Debug, PartialEq)]
pub struct GaussianGrid {
    centres: Vec<Vec<f64>>,
    widths: Vec<f64>,
    strides: Vec<usize>,
    normalised: bool,
    /// Memberships per input, concatenated.
    mu: Vec<f64>,
}

impl GaussianGrid {
    /// `centres[j]`: the centres on input j; `widths[j]`: their common width (> 0).
    pub fn new(centres: Vec<Vec<f64>>, widths: Vec<f64>, normalised: bool) -> crate::Result<Self> {
        let ni = centres.len();
        if ni == 0 || ni > MAX_INPUTS {
            return Err(Error::new("centres", format!("needs 1 to {MAX_INPUTS} inputs, got {ni}")));
        }
        for (j, c) in centres.iter().enumerate() {
            if c.is_empty() {
                return Err(Error::new("centres", format!("input {j} has no centres")));
            }
            check::all_finite("centres", c)?;
        }
        check::len("widths", &widths, ni)?;
        if let Some(j) = widths.iter().position(|w| !(w.is_finite() && *w > 0.0)) {
            return Err(Error::new("widths", format!("element {j} must be > 0, got {}", widths[j])));
        }
        let mut strides = alloc::vec![1usize; ni];
        for j in (0..ni - 1).rev() {
            strides[j] = strides[j + 1] * centres[j + 1].len();
        }
        let mu = alloc::vec![0.0; centres.iter().map(Vec::len).sum()];
        Ok(GaussianGrid { centres, widths, strides, normalised, mu })
    }

    pub fn inputs(&self) -> usize {
        self.centres.len()
    }
    /// The number of basis functions (cells).
    pub fn len(&self) -> usize {
        self.strides[0] * self.centres[0].len()
    }
    pub fn is_empty(&self) -> bool {
        false
    }
    pub fn centres(&self) -> &[Vec<f64>] {
        &self.centres
    }
    pub fn widths(&self) -> &[f64] {
        &self.widths
    }

    /// The basis at `x` (at least [`inputs`](Self::inputs) values) into `out` ([`len`](Self::len)
    /// values). An error names the input that is NaN, or, normalised, a point where every
    /// function underflows.
    pub fn eval(&mut self, x: &[f64], out: &mut [f64]) -> crate::Result<()> {
        let ni = self.centres.len();
        let mut off = 0;
        for j in 0..ni {
            if x[j].is_nan() {
                return Err(Error::new("input", format!("input {j} is NaN")));
            }
            for c in &self.centres[j] {
                let r = (x[j] - c) / self.widths[j];
                self.mu[off] = (-(r * r)).exp();
                off += 1;
            }
        }
        let mut sum = 0.0;
        for (l, o) in out.iter_mut().enumerate() {
            let (mut w, mut off) = (1.0, 0);
            for j in 0..ni {
                w *= self.mu[off + (l / self.strides[j]) % self.centres[j].len()];
                off += self.centres[j].len();
            }
            *o = w;
            sum += w;
        }
        if self.normalised {
            if !(sum > 0.0) {
                return Err(Error::new("input", "outside the support of every fuzzy set (all memberships underflow)"));
            }
            let inv = 1.0 / sum;
            out.iter_mut().for_each(|w| *w *= inv);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec;

    #[test]
    fn normalised_grid_is_a_partition_of_unity_and_cells_are_products() {
        let mut g = GaussianGrid::new(vec![vec![-1.0, 0.0, 1.0], vec![0.0, 2.0]], vec![0.7, 1.5], false).unwrap();
        assert_eq!(g.len(), 6);
        let mut out = vec![0.0; 6];
        g.eval(&[0.3, 0.5], &mut out).unwrap();
        // cell (i, j) = l = 2 i + j
        let want = (-((0.3f64 - 1.0) / 0.7).powi(2)).exp() * (-((0.5f64 - 2.0) / 1.5).powi(2)).exp();
        assert!((out[5] - want).abs() < 1e-15);
        let mut n = GaussianGrid::new(vec![vec![-1.0, 0.0, 1.0], vec![0.0, 2.0]], vec![0.7, 1.5], true).unwrap();
        let mut w = vec![0.0; 6];
        n.eval(&[0.3, 0.5], &mut w).unwrap();
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!((w[5] - out[5] / out.iter().sum::<f64>()).abs() < 1e-15);
        assert_eq!(n.eval(&[f64::NAN, 0.0], &mut w).unwrap_err().field, "input");
        assert!(n.eval(&[1e10, 0.0], &mut w).is_err());
        assert_eq!(GaussianGrid::new(vec![vec![0.0]], vec![0.0], true).unwrap_err().field, "widths");
    }
}
