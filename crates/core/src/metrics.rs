//! Performance metrics of a run, from its logged time, tracking error and applied input.
//!
//! Every sum is numpy's pairwise summation (blocks of eight partial sums below 128 terms, halves
//! above) in numpy's operation order, so that the metrics are those that `numpy.sum` / `numpy.mean`
//! of the same arrays give, bit for bit; the comparison lives in the Python tests.

use alloc::vec::Vec;
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// The metrics, in this order (the Python package's `metrics.KEYS`).
pub const KEYS: [&str; 11] = [
    "rms_e1_steady",
    "max_abs_e1_steady",
    "rms_e2_steady",
    "iae",
    "ise",
    "itae",
    "settling_time",
    "max_abs_u",
    "u2_integral",
    "tv_u",
    "chatter_u",
];

/// Where the metrics look: the start of the steady window and the band of the settling time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Window {
    /// Start of the steady window, s (the steady metrics use the rows with t >= this).
    pub steady_from: f64,
    /// |e1| at most this counts as settled.
    pub settling_band: f64,
}

impl Default for Window {
    fn default() -> Self {
        Window { steady_from: 5.0, settling_band: 0.01 }
    }
}

/// numpy's pairwise sum of `n` terms given by `term(i)` (`pairwise_sum_DOUBLE`).
fn pairwise(n: usize, term: &impl Fn(usize) -> f64) -> f64 {
    fn go(lo: usize, n: usize, term: &impl Fn(usize) -> f64) -> f64 {
        if n < 8 {
            // numpy starts from -0.0, so that a sum of -0.0 stays -0.0
            let mut res = -0.0;
            for i in 0..n {
                res += term(lo + i);
            }
            res
        } else if n <= 128 {
            let mut r = [0.0; 8];
            for (j, rj) in r.iter_mut().enumerate() {
                *rj = term(lo + j);
            }
            let whole = n - n % 8;
            let mut i = 8;
            while i < whole {
                for (j, rj) in r.iter_mut().enumerate() {
                    *rj += term(lo + i + j);
                }
                i += 8;
            }
            let mut res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
            while i < n {
                res += term(lo + i);
                i += 1;
            }
            res
        } else {
            let mut n2 = n / 2;
            n2 -= n2 % 8;
            go(lo, n2, term) + go(lo + n2, n - n2, term)
        }
    }
    // a reduction starts from the identity: 0 + sum
    0.0 + go(0, n, term)
}

/// numpy's maximum of a non-empty sequence: NaN as soon as one term is NaN.
fn max_of(values: impl Iterator<Item = f64>) -> f64 {
    let mut m = f64::NEG_INFINITY;
    let mut first = true;
    for v in values {
        if v.is_nan() {
            return f64::NAN;
        }
        if first || v > m {
            m = v;
            first = false;
        }
    }
    m
}

/// Trapezoid integral of `y(i)` over the time steps `dt` (`0.5 * (y[1:] + y[:-1]) * dt`, summed).
fn trapz(t: &[f64], dt: &[f64], y: impl Fn(usize) -> f64) -> f64 {
    if t.len() < 2 {
        return 0.0;
    }
    pairwise(dt.len(), &|i| 0.5 * (y(i + 1) + y(i)) * dt[i])
}

/// numpy's sign: -1, 0 or 1, NaN for NaN.
fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else if v == 0.0 {
        0.0
    } else {
        f64::NAN
    }
}

/// The metrics of a run, in the order of [`KEYS`]: `t` its `rows` sample times, `e` its tracking
/// error (`rows` x `n`, row-major, column 0 = e1), `u` the applied input.
///
/// - `rms_e1_steady`, `max_abs_e1_steady`, `rms_e2_steady` over t >= `steady_from` (inf when the
///   window is empty; `rms_e2_steady` NaN for a first-order error);
/// - `iae`, `ise`, `itae`: trapezoid integrals of |e1|, e1^2 and t |e1|;
/// - `settling_time`: the first time after which |e1| stays within the band (inf if never);
/// - `max_abs_u`, `u2_integral` (trapezoid of u^2), `tv_u` (sum of |u_k+1 - u_k|);
/// - `chatter_u`: over the steady window, the fraction of periods at which u's increment changes sign.
pub fn compute(t: &[f64], e: &[f64], n: usize, u: &[f64], window: Window) -> [f64; 11] {
    let rows = t.len();
    let n = n.max(1);
    debug_assert!(e.len() == rows * n && u.len() == rows);
    let e1 = |i: usize| e[i * n];
    let steady: Vec<usize> = (0..rows).filter(|&i| t[i] >= window.steady_from).collect();
    let mut out = [0.0; 11];
    if steady.is_empty() {
        out[0] = f64::INFINITY;
        out[1] = f64::INFINITY;
        out[2] = f64::INFINITY;
    } else {
        let m = steady.len() as f64;
        out[0] = (pairwise(steady.len(), &|k| e1(steady[k]) * e1(steady[k])) / m).sqrt();
        out[1] = max_of(steady.iter().map(|&i| e1(i).abs()));
        out[2] = if n > 1 {
            let e2 = |k: usize| e[steady[k] * n + 1];
            (pairwise(steady.len(), &|k| e2(k) * e2(k)) / m).sqrt()
        } else {
            f64::NAN
        };
    }
    let dt: Vec<f64> = (1..rows).map(|i| t[i] - t[i - 1]).collect();
    out[3] = trapz(t, &dt, |i| e1(i).abs());
    out[4] = trapz(t, &dt, |i| e1(i) * e1(i));
    out[5] = trapz(t, &dt, |i| t[i] * e1(i).abs());
    out[6] = match (0..rows).rev().find(|&i| e1(i).abs() > window.settling_band) {
        None => t.first().copied().unwrap_or(0.0),
        Some(last) if last == rows - 1 => f64::INFINITY,
        Some(last) => t[last + 1],
    };
    out[7] = if rows == 0 { 0.0 } else { max_of(u.iter().map(|v| v.abs())) };
    out[8] = trapz(t, &dt, |i| u[i] * u[i]);
    out[9] = if rows < 2 { 0.0 } else { pairwise(rows - 1, &|i| (u[i + 1] - u[i]).abs()) };
    out[10] = if steady.len() > 2 {
        let du: Vec<f64> = steady.windows(2).map(|w| sign(u[w[1]] - u[w[0]])).collect();
        if du.len() > 1 {
            let flips = du.windows(2).filter(|w| w[1] * w[0] < 0.0).count();
            flips as f64 / (du.len() - 1) as f64
        } else {
            0.0
        }
    } else {
        0.0
    };
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec;

    #[test]
    fn pairwise_of_ones_counts_and_small_sums_run_in_order() {
        for n in [0usize, 1, 7, 8, 9, 127, 128, 129, 1000, 20001] {
            assert_eq!(pairwise(n, &|_| 1.0), n as f64);
        }
        // below eight terms the sum runs left to right: (1e16 + 1) + 1 loses both ones
        let v = [1e16, 1.0, 1.0];
        assert_eq!(pairwise(3, &|i| v[i]), 1e16);
        // eight partial sums: the two ones meet in the second before it meets 1e16
        let mut w = [0.0; 16];
        (w[0], w[1], w[9]) = (1e16, 1.0, 1.0);
        assert_eq!(pairwise(16, &|i| w[i]), 1e16 + 2.0);
    }

    #[test]
    fn metrics_of_a_decaying_error() {
        let t: Vec<f64> = (0..1001).map(|i| i as f64 * 0.01).collect();
        let e: Vec<f64> = t.iter().map(|&s| 0.1 * (-s).exp()).collect();
        let u = vec![1.0; t.len()];
        let m = compute(&t, &e, 1, &u, Window::default());
        assert!((m[6] - 2.31).abs() < 1e-12, "settling time {}", m[6]);
        assert_eq!(m[7], 1.0);
        assert!(m[2].is_nan());
        assert_eq!(m[9], 0.0);
        assert_eq!(m[10], 0.0);
        // iae = integral of 0.1 exp(-t) over [0, 10]
        assert!((m[3] - 0.1 * (1.0 - (-10.0f64).exp())).abs() < 1e-5);
    }

    #[test]
    fn empty_window_and_short_runs() {
        let m = compute(&[0.0, 1.0], &[0.5, 0.0, 0.0, 0.0], 2, &[1.0, -1.0], Window::default());
        assert_eq!(&m[..3], &[f64::INFINITY; 3]);
        assert_eq!(m[9], 2.0);
        assert_eq!(m[6], 1.0);
        let m = compute(&[], &[], 2, &[], Window::default());
        assert_eq!(m[7], 0.0);
        assert_eq!(m[6], 0.0);
    }
}
