//! Small dense helpers for the n x n matrices of the error dynamics (n <= a handful).

use super::real::Real;
use crate::Error;
use alloc::{format, vec::Vec};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// Check that `p` (row-major n x n) is symmetric and positive definite (Cholesky).
pub fn check_spd(field: &str, p: &[f64], n: usize) -> crate::Result<()> {
    if p.len() != n * n {
        return Err(Error::new(field, format!("must be {n}x{n} ({} values), got {}", n * n, p.len())));
    }
    crate::error::check::all_finite(field, p)?;
    let scale = p.iter().fold(0.0f64, |a, &v| a.max(v.abs()));
    for i in 0..n {
        for j in 0..i {
            if (p[i * n + j] - p[j * n + i]).abs() > 1e-9 * scale.max(1e-300) {
                return Err(Error::new(field, format!("must be symmetric, but [{i},{j}] = {} and [{j},{i}] = {}", p[i * n + j], p[j * n + i])));
            }
        }
    }
    let mut l: Vec<f64> = alloc::vec![0.0; n * n];
    for j in 0..n {
        let mut d = p[j * n + j];
        for k in 0..j {
            d -= l[j * n + k] * l[j * n + k];
        }
        if d <= 0.0 {
            return Err(Error::new(field, "must be positive definite"));
        }
        let d = <f64 as Real>::sqrt(d);
        l[j * n + j] = d;
        for i in j + 1..n {
            let mut s = p[i * n + j];
            for k in 0..j {
                s -= l[i * n + k] * l[j * n + k];
            }
            l[i * n + j] = s / d;
        }
    }
    Ok(())
}

/// x^T P x for row-major n x n `p`, for any number type (one value per lane of an ensemble).
#[inline]
pub fn quad_form<T: Real>(p: &[f64], x: &[T]) -> T {
    let n = x.len();
    let mut s = T::splat(0.0);
    for i in 0..n {
        let mut r = T::splat(0.0);
        for j in 0..n {
            r = r + T::splat(p[i * n + j]) * x[j];
        }
        s = s + x[i] * r;
    }
    s
}
