//! The filtered error that drives every adaptation law: E1 = B^T P E (eq. 7, 16), with
//! B = [0 .. 0 b_hat]^T and P the solution of A^T P + P A = -Q (eq. 8).

use super::linalg::{check_spd, quad_form};
use super::real::{sum, Real};
use crate::error::check;
use crate::Error;
use alloc::vec::Vec;

/// P, b_hat and the weights B^T P of E1, shared by the adaptive controllers.
#[derive(Clone, Debug, PartialEq)]
pub struct FilteredError {
    /// P (row-major n x n), symmetric positive definite.
    p: Vec<f64>,
    b_hat: f64,
    /// B^T P = b_hat * (last row of P): E1 = weights . E.
    weights: Vec<f64>,
}

impl FilteredError {
    /// `p`: n x n row-major, symmetric positive definite; `b_hat`: finite and nonzero (each law
    /// adds its own sign requirement).
    pub fn new(p: Vec<f64>, n: usize, b_hat: f64) -> crate::Result<Self> {
        check_spd("p", &p, n)?;
        check::finite("b_hat", b_hat)?;
        if b_hat == 0.0 {
            return Err(Error::new("b_hat", "must be nonzero"));
        }
        let weights = (0..n).map(|j| b_hat * p[(n - 1) * n + j]).collect();
        Ok(FilteredError { p, b_hat, weights })
    }

    /// E1 = B^T P E.
    #[inline]
    pub fn e1(&self, e: &[f64]) -> f64 {
        self.e1_of(e)
    }

    /// E1 = B^T P E for any number type (the lanes of an ensemble: one E1 per run).
    #[inline(always)]
    pub fn e1_of<T: Real>(&self, e: &[T]) -> T {
        sum(self.weights.iter().zip(e).map(|(&a, &b)| T::splat(a) * b))
    }

    /// E^T P E, the error part of the Lyapunov functions (eq. 9, 17).
    #[inline]
    pub fn energy(&self, e: &[f64]) -> f64 {
        quad_form(&self.p, e)
    }

    /// E1 = B^T P E and E^T P E together.
    #[inline(always)]
    pub fn e1_and_energy(&self, e: &[f64]) -> (f64, f64) {
        self.e1_and_energy_of(e)
    }

    /// E1 = B^T P E and E^T P E together for any number type, unrolled for two errors (the
    /// second-order plants): the same products and sums, in the same order, as
    /// [`e1`](Self::e1) and [`energy`](Self::energy).
    #[inline(always)]
    pub fn e1_and_energy_of<T: Real>(&self, e: &[T]) -> (T, T) {
        if let ([w0, w1], [p00, p01, p10, p11], [x0, x1, ..]) = (self.weights.as_slice(), self.p.as_slice(), e) {
            let s = T::splat;
            let (x0, x1) = (*x0, *x1);
            // a float sum starts from -0.0, which adds nothing to the first term
            let e1 = s(*w0) * x0 + s(*w1) * x1;
            let r0 = s(0.0) + s(*p00) * x0 + s(*p01) * x1;
            let r1 = s(0.0) + s(*p10) * x0 + s(*p11) * x1;
            let v = s(0.0) + x0 * r0 + x1 * r1;
            return (e1, v);
        }
        (self.e1_of(e), quad_form(&self.p, e))
    }

    pub fn p(&self) -> &[f64] {
        &self.p
    }
    pub fn b_hat(&self) -> f64 {
        self.b_hat
    }
    /// B^T P.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }
    pub fn order(&self) -> usize {
        self.weights.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec;

    #[test]
    fn e1_is_bt_p_e() {
        let f = FilteredError::new(vec![22.6, 2.0, 2.0, 0.25], 2, 1.5).unwrap();
        assert!((f.e1(&[0.1, -0.3]) - 1.5 * (2.0 * 0.1 - 0.25 * 0.3)).abs() < 1e-15);
        assert!((f.energy(&[1.0, 0.0]) - 22.6).abs() < 1e-15);
        for e in [[0.1, -0.3], [-0.0, 0.0], [0.0, -0.0], [1e-300, -7.5]] {
            let (e1, v) = f.e1_and_energy(&e);
            assert_eq!((e1.to_bits(), v.to_bits()), (f.e1(&e).to_bits(), f.energy(&e).to_bits()), "{e:?}");
        }
        assert_eq!(FilteredError::new(vec![1.0, 0.0, 0.0, 1.0], 2, 0.0).unwrap_err().to_string(), "b_hat: must be nonzero");
        assert_eq!(FilteredError::new(vec![1.0, 2.0, 2.0, 1.0], 2, 1.0).unwrap_err().to_string(), "p: must be positive definite");
    }
}
