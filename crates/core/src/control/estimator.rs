//! Position-only measurement: the tracking error's derivatives e_2 .. e_n estimated inside the
//! controller from the measured e_1 alone, as a loop with an encoder and no tachometer runs.
//!
//! The adaptive law needs E = [e_1 .. e_n] (E1 = B^T P E, eq. 7 and 16, and the fuzzy system's
//! inputs); the paper's "without states measurement or estimation" covers the regressor, which
//! needs no plant state, but not E. With an estimator the controller reads only `e[0]` of its
//! input and replaces e_2 .. e_n by estimates; e_1 is passed through as measured.
//!
//! Two estimators, both evaluated once per control period Ts (sampled-data mode only):
//! - filtered difference: each derivative is the backward difference of the one before it
//!   through a first-order low-pass, the backward-Euler discretisation of s / (tau s + 1):
//!   d_k = (tau d_{k-1} + (v_k - v_{k-1})) / (tau + Ts), v = e_1 for e_2, v = e_2-hat for e_3, ..
//!   tau = 0 is the raw difference (v_k - v_{k-1}) / Ts.
//! - high-gain observer (Khalil): xi_i' = xi_{i+1} + (alpha_i / epsilon^i) (e_1 - xi_1),
//!   xi_n' = (alpha_n / epsilon^n) (e_1 - xi_1), one forward-Euler step per period with the new
//!   sample in the innovation; s^n + alpha_1 s^(n-1) + .. + alpha_n Hurwitz (default (s + 1)^n,
//!   every observer pole at -1/epsilon; the Euler step is then stable for Ts < 2 epsilon, and
//!   the estimator asks Ts < epsilon).
//!
//! Both start from the first sample: no derivative (0), xi_1 = e_1. A sample whose e_1 is not
//! finite is refused (an error) and leaves the estimator as it was.
//!
//! Only divisions, products and sums of IEEE doubles, in a fixed order: the exported C
//! (`adaptfuzz export c`) computes the same values bit for bit.

use super::law::AdaptiveLaw;
use crate::error::check;
use crate::Error;
use alloc::{format, vec, vec::Vec};

/// Which estimator, with its settings as the user gives them.
#[derive(Clone, Debug, PartialEq)]
pub enum Estimator {
    /// Filtered backward differences, low-pass time constant `tau` (s), 0 for none.
    Difference { tau: f64 },
    /// High-gain observer of parameter `epsilon` (s) and coefficients `alpha` (empty: the
    /// binomial coefficients of (s + 1)^n).
    HighGain { epsilon: f64, alpha: Vec<f64> },
}

impl Estimator {
    /// Signs and finiteness of the settings (the length of `alpha` is checked against the order
    /// by [`ErrorEstimator::new`]).
    pub fn validate(&self) -> crate::Result<()> {
        match self {
            Estimator::Difference { tau } => {
                check::non_negative("tau", *tau)?;
            }
            Estimator::HighGain { epsilon, alpha } => {
                check::positive("epsilon", *epsilon)?;
                for (i, a) in alpha.iter().enumerate() {
                    if !(a.is_finite() && *a > 0.0) {
                        return Err(Error::new("alpha", format!("element {i} must be > 0, got {a}")));
                    }
                }
            }
        }
        Ok(())
    }
}

/// An estimator sized for n tracked states, with its memory in plain fields (the previous
/// inputs, the estimates, whether a first sample was seen), so that a controller's saved state
/// can carry it.
#[derive(Clone, Debug, PartialEq)]
pub struct ErrorEstimator {
    kind: Estimator,
    /// High-gain observer gains alpha_i / epsilon^i (empty for the difference).
    gains: Vec<f64>,
    /// Difference: the previous input of each stage, v_{k-1} (n - 1 values). Unused otherwise.
    prev: Vec<f64>,
    /// The estimate [e_1, e_2-hat .. e_n-hat] (difference) or the observer state xi (high gain).
    state: Vec<f64>,
    /// The error as the controller uses it: e_1 measured, e_2-hat .. e_n-hat.
    out: Vec<f64>,
    started: bool,
}

/// The coefficients of (s + 1)^n after the leading one: C(n, 1) .. C(n, n).
fn binomial(n: usize) -> Vec<f64> {
    let mut c = vec![0.0; n];
    let mut v = 1.0;
    for (i, ci) in c.iter_mut().enumerate() {
        v = v * (n - i) as f64 / (i + 1) as f64;
        *ci = v;
    }
    c
}

/// Whether s^n + a_1 s^(n-1) + .. + a_n has every root in the open left half-plane (Routh's
/// first column all positive).
fn hurwitz(a: &[f64]) -> bool {
    let n = a.len();
    let mut coef = vec![1.0];
    coef.extend_from_slice(a);
    let mut r0: Vec<f64> = coef.iter().step_by(2).copied().collect();
    let mut r1: Vec<f64> = coef.iter().skip(1).step_by(2).copied().collect();
    for _ in 0..n {
        if !(r1.first().copied().unwrap_or(0.0) > 0.0) {
            return false;
        }
        let next: Vec<f64> = (0..r0.len().saturating_sub(1))
            .map(|j| r0[j + 1] - r0[0] / r1[0] * r1.get(j + 1).copied().unwrap_or(0.0))
            .collect();
        r0 = r1;
        r1 = next;
    }
    true
}

impl ErrorEstimator {
    /// `kind` for `n` >= 2 tracked states (e_1 measured, n - 1 derivatives estimated).
    pub fn new(kind: Estimator, n: usize) -> crate::Result<Self> {
        kind.validate()?;
        if n < 2 {
            return Err(Error::new("estimator", format!("needs at least 2 tracked states (e_1 measured, its derivatives estimated), got {n}")));
        }
        let gains = match &kind {
            Estimator::Difference { .. } => Vec::new(),
            Estimator::HighGain { epsilon, alpha } => {
                let a = if alpha.is_empty() { binomial(n) } else { alpha.clone() };
                check::len_of("alpha", a.len(), n, "one per tracked state")?;
                if !hurwitz(&a) {
                    return Err(Error::new("alpha", format!("s^{n} + alpha_1 s^{} + .. + alpha_{n} must be Hurwitz, got {a:?}", n - 1)));
                }
                let mut g = Vec::with_capacity(n);
                let mut p = 1.0;
                for ai in &a {
                    p *= epsilon;
                    g.push(ai / p);
                }
                g
            }
        };
        Ok(ErrorEstimator { kind, gains, prev: vec![0.0; n - 1], state: vec![0.0; n], out: vec![0.0; n], started: false })
    }

    /// [`new`](Self::new) for a controller of `n` inputs, its errors named under `estimator`
    /// ("estimator.alpha: ...").
    pub fn for_controller(kind: Estimator, n: usize) -> crate::Result<Self> {
        Self::new(kind, n).map_err(|e| match e.field.as_str() {
            "estimator" => e,
            f => Error::new(&format!("estimator.{f}"), e.message),
        })
    }

    pub fn kind(&self) -> &Estimator {
        &self.kind
    }
    /// The number of tracked states n.
    pub fn order(&self) -> usize {
        self.out.len()
    }
    /// The high-gain observer's gains alpha_i / epsilon^i (empty for the difference).
    pub fn gains(&self) -> &[f64] {
        &self.gains
    }

    /// The length of [`save_memory`](Self::save_memory)'s output: 2 n.
    pub fn memory_len(&self) -> usize {
        self.prev.len() + self.state.len() + 1
    }

    /// The estimator's memory as numbers, for a controller's saved state: the previous inputs
    /// (n - 1), the estimates or observer state (n), and 1 once a sample was seen, else 0.
    pub fn save_memory(&self, out: &mut [f64]) -> crate::Result<()> {
        check::len_of("memory", out.len(), self.memory_len(), "2 n values")?;
        let (a, rest) = out.split_at_mut(self.prev.len());
        let (b, c) = rest.split_at_mut(self.state.len());
        a.copy_from_slice(&self.prev);
        b.copy_from_slice(&self.state);
        c[0] = if self.started { 1.0 } else { 0.0 };
        Ok(())
    }

    /// Restore what [`save_memory`](Self::save_memory) gave: the next estimate is the one the
    /// saved estimator would have made.
    pub fn load_memory(&mut self, from: &[f64]) -> crate::Result<()> {
        check::len_of("memory", from.len(), self.memory_len(), "2 n values")?;
        check::all_finite("memory", from)?;
        let flag = from[from.len() - 1];
        if flag != 0.0 && flag != 1.0 {
            return Err(Error::new("memory", format!("the last value (started) must be 0 or 1, got {flag}")));
        }
        let (np, ns) = (self.prev.len(), self.state.len());
        self.prev.copy_from_slice(&from[..np]);
        self.state.copy_from_slice(&from[np..np + ns]);
        self.started = flag == 1.0;
        Ok(())
    }

    /// Back to before the first sample.
    pub fn reset(&mut self) {
        self.prev.iter_mut().for_each(|v| *v = 0.0);
        self.state.iter_mut().for_each(|v| *v = 0.0);
        self.out.iter_mut().for_each(|v| *v = 0.0);
        self.started = false;
    }

    /// One control period: the measured error `e` (only `e[0]` is read) and the period `ts`;
    /// returns [e_1, e_2-hat .. e_n-hat].
    #[inline]
    pub fn estimate(&mut self, e: &[f64], ts: f64) -> crate::Result<&[f64]> {
        let n = self.out.len();
        if e.is_empty() {
            return Err(Error::new("e", format!("must have {n} elements, got 0")));
        }
        let e1 = e[0];
        if !e1.is_finite() {
            // the estimator's memory would keep a NaN or infinity for good: refuse the sample
            return Err(Error::new("e", format!("e_1 must be finite, got {e1}")));
        }
        match self.kind {
            Estimator::Difference { tau } => {
                self.state[0] = e1;
                for j in 1..n {
                    let v = self.state[j - 1];
                    self.state[j] = if self.started { (tau * self.state[j] + (v - self.prev[j - 1])) / (tau + ts) } else { 0.0 };
                    self.prev[j - 1] = v;
                }
                self.out.copy_from_slice(&self.state);
            }
            Estimator::HighGain { epsilon, .. } => {
                if !self.started {
                    if !(ts < epsilon) {
                        return Err(Error::new("epsilon", format!("must exceed the control period ts = {ts} s (the observer's Euler step), got {epsilon}")));
                    }
                    self.state[0] = e1;
                } else {
                    let innov = e1 - self.state[0];
                    for i in 0..n - 1 {
                        self.state[i] += ts * (self.state[i + 1] + self.gains[i] * innov);
                    }
                    self.state[n - 1] += ts * (self.gains[n - 1] * innov);
                }
                self.out.copy_from_slice(&self.state);
                self.out[0] = e1;
            }
        }
        self.started = true;
        Ok(&self.out)
    }
}

/// A controller's [`state`](super::Controller::state): its adaptive law's state, then the
/// estimator's memory when it has one (see [`ErrorEstimator::save_memory`]).
pub(crate) fn state_with_memory(law: &AdaptiveLaw, estimator: Option<&ErrorEstimator>) -> Vec<f64> {
    let mut state = law.state();
    if let Some(est) = estimator {
        let n = state.len();
        state.resize(n + est.memory_len(), 0.0);
        // the length is the estimator's own: saving cannot fail
        let _ = est.save_memory(&mut state[n..]);
    }
    state
}

/// Restore what [`state_with_memory`] gave, the law's state and the estimator's memory together:
/// on an error neither changes.
pub(crate) fn set_state_with_memory(law: &mut AdaptiveLaw, estimator: Option<&mut ErrorEstimator>, state: &[f64]) -> crate::Result<()> {
    let Some(est) = estimator else {
        return law.set_state(state);
    };
    let n = law.state().len();
    let want = n + est.memory_len();
    if state.len() != want {
        return Err(Error::new("state", format!("must have {want} elements (the adaptive law's {n}, then the estimator's memory of {}), got {}", est.memory_len(), state.len())));
    }
    let mut restored = est.clone();
    restored.load_memory(&state[n..]).map_err(|e| Error::new("state", format!("the estimator's memory: {}", e.message)))?;
    law.set_state(&state[..n])?;
    *est = restored;
    Ok(())
}

/// One sampled-data step of controller `ctl` on the error it uses: `e` itself when `slot` holds
/// no estimator, else [e_1, e_2-hat .. e_n-hat]. The estimator is moved out of the controller for
/// the call (no allocation), so that its output can be borrowed while `step` updates the rest;
/// without one, `step` runs on `e` directly.
#[inline]
pub(crate) fn step_with_estimate<C>(
    ctl: &mut C,
    slot: fn(&mut C) -> &mut Option<ErrorEstimator>,
    e: &[f64],
    ts: f64,
    step: fn(&mut C, &[f64], f64) -> crate::Result<f64>,
) -> crate::Result<f64> {
    let Some(mut est) = slot(ctl).take() else {
        return step(ctl, e, ts);
    };
    let u = est.estimate(e, ts).and_then(|eh| step(ctl, eh, ts));
    *slot(ctl) = Some(est);
    u
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs `est` over e_1 = sin(w t) sampled at `ts` up to `t_end`; returns the largest
    /// |e_2-hat - w cos(w t)| (and |e_3-hat + w^2 sin(w t)| for n = 3) after `from` seconds.
    fn worst(mut est: ErrorEstimator, w: f64, ts: f64, t_end: f64, from: f64, quantum: f64) -> Vec<f64> {
        let n = est.order();
        let mut worst = vec![0.0f64; n];
        let steps = (t_end / ts).round() as usize;
        for k in 0..=steps {
            let t = k as f64 * ts;
            let mut e1 = (w * t).sin();
            if quantum > 0.0 {
                e1 = (e1 / quantum).round() * quantum;
            }
            let out = est.estimate(&[e1, f64::NAN, f64::NAN], ts).unwrap().to_vec();
            assert_eq!(out[0], e1);
            if t >= from {
                let truth = [(w * t).sin(), w * (w * t).cos(), -w * w * (w * t).sin()];
                for j in 1..n {
                    worst[j] = worst[j].max((out[j] - truth[j]).abs());
                }
            }
        }
        worst
    }

    #[test]
    fn raw_difference_of_a_sine_is_within_its_truncation_error() {
        // (sin(w t) - sin(w (t - ts))) / ts = w cos(w t) + O(w^2 ts / 2): bound w^2 ts / 2 (+ rounding)
        let (w, ts) = (2.0, 1e-3);
        let est = ErrorEstimator::new(Estimator::Difference { tau: 0.0 }, 2).unwrap();
        let err = worst(est, w, ts, 5.0, ts, 0.0)[1];
        assert!(err <= w * w * ts / 2.0 + 1e-9, "{err}");
        assert!(err > 0.5 * w * w * ts / 2.0, "{err}");
    }

    #[test]
    fn filtered_difference_lags_by_tau() {
        // s / (tau s + 1) at w: gain 1/sqrt(1 + (w tau)^2), phase lag atan(w tau); the error
        // amplitude of w cos(w t) is w |1 - 1/(1 + j w tau)| = w^2 tau / sqrt(1 + (w tau)^2)
        // plus the difference's O(w^2 ts) and the transient, which has died out after 20 tau.
        let (w, ts, tau) = (2.0, 1e-3, 0.02);
        let est = ErrorEstimator::new(Estimator::Difference { tau }, 2).unwrap();
        let err = worst(est, w, ts, 5.0, 20.0 * tau, 0.0)[1];
        let bound = w * w * tau / (1.0 + (w * tau).powi(2)).sqrt();
        assert!(err <= bound + w * w * ts, "{err} > {bound}");
        assert!(err >= 0.9 * bound, "{err} < {bound}");
    }

    /// |1 - (1 + j x)^-n|: the relative error of xi_n = s^(n-1) e_1 / (eps s + 1)^n, the last
    /// estimate of the binomial observer, at x = w eps.
    fn last_stage_error(n: usize, x: f64) -> f64 {
        let (mut re, mut im) = (1.0, 0.0);
        for _ in 0..n {
            (re, im) = (re - im * x, im + re * x);
        }
        let m2 = re * re + im * im;
        let (ir, ii) = (re / m2, -im / m2);
        ((1.0 - ir).powi(2) + ii * ii).sqrt()
    }

    #[test]
    fn high_gain_observer_tracks_a_sine_and_its_acceleration() {
        // binomial poles at -1/eps: the last estimate is s^(n-1) e_1 / (eps s + 1)^n, so its steady
        // error on e_1 = sin(w t) has amplitude w^(n-1) |1 - (1 + j w eps)^-n| (within 10 % for
        // the Euler step, Ts / eps = 0.05); for n = 3 the middle estimate errs by O((w eps)^2 w)
        let (w, ts, eps) = (2.0, 1e-3, 0.02);
        for n in [2usize, 3] {
            let est = ErrorEstimator::new(Estimator::HighGain { epsilon: eps, alpha: vec![] }, n).unwrap();
            let err = worst(est, w, ts, 5.0, 1.0, 0.0);
            let want = w.powi(n as i32 - 1) * last_stage_error(n, w * eps);
            assert!((err[n - 1] - want).abs() <= 0.1 * want, "n = {n}: {} vs {want}", err[n - 1]);
            if n == 3 {
                assert!(err[1] <= 4.0 * (w * eps).powi(2) * w, "{err:?}");
            }
        }
        assert_eq!(ErrorEstimator::new(Estimator::HighGain { epsilon: 0.5, alpha: vec![] }, 3).unwrap().gains(), &[3.0 / 0.5, 3.0 / 0.25, 1.0 / 0.125]);
    }

    #[test]
    fn quantised_position_noise_is_bounded_by_quantum_over_tau() {
        // a 4096-count encoder: each count step moves the filtered difference by at most q / (tau + ts)
        let q = 2.0 * core::f64::consts::PI / 4096.0;
        let (w, ts, tau) = (1.0, 1e-3, 0.02);
        let est = ErrorEstimator::new(Estimator::Difference { tau }, 2).unwrap();
        let err = worst(est, w, ts, 10.0, 1.0, q)[1];
        assert!(err <= q / (tau + ts) + w * w * tau, "{err}");
        let raw = ErrorEstimator::new(Estimator::Difference { tau: 0.0 }, 2).unwrap();
        let err_raw = worst(raw, w, ts, 10.0, 1.0, q)[1];
        assert!(err_raw > 0.9 * q / ts, "{err_raw}"); // the raw difference jumps by whole counts / ts
    }

    #[test]
    fn reset_repeats_and_first_sample_has_no_derivative() {
        let mut est = ErrorEstimator::new(Estimator::HighGain { epsilon: 0.01, alpha: vec![] }, 2).unwrap();
        let first = est.estimate(&[0.3, 7.0], 1e-3).unwrap().to_vec();
        assert_eq!(first, vec![0.3, 0.0]);
        let second = est.estimate(&[0.31, 7.0], 1e-3).unwrap().to_vec();
        est.reset();
        assert_eq!(est.estimate(&[0.3, 7.0], 1e-3).unwrap(), &first[..]);
        assert_eq!(est.estimate(&[0.31, 7.0], 1e-3).unwrap(), &second[..]);
    }

    #[test]
    fn saved_memory_resumes_identically() {
        for kind in [Estimator::Difference { tau: 0.01 }, Estimator::HighGain { epsilon: 0.01, alpha: vec![] }] {
            let mut a = ErrorEstimator::new(kind.clone(), 3).unwrap();
            for k in 0..50 {
                a.estimate(&[(0.02 * k as f64).sin()], 1e-3).unwrap();
            }
            let mut mem = vec![0.0; a.memory_len()];
            assert_eq!(mem.len(), 6);
            a.save_memory(&mut mem).unwrap();
            let mut b = ErrorEstimator::new(kind, 3).unwrap();
            b.load_memory(&mem).unwrap();
            for k in 50..80 {
                let e = [(0.02 * k as f64).sin()];
                assert_eq!(a.estimate(&e, 1e-3).unwrap(), b.estimate(&e, 1e-3).unwrap());
            }
            assert_eq!(b.load_memory(&[0.0; 5]).unwrap_err().to_string(), "memory: must have 6 elements (2 n values), got 5");
            let mut bad = mem.clone();
            bad[5] = 0.5;
            assert_eq!(b.load_memory(&bad).unwrap_err().to_string(), "memory: the last value (started) must be 0 or 1, got 0.5");
        }
    }

    #[test]
    fn validation() {
        let msg = |k: Estimator, n: usize| ErrorEstimator::new(k, n).unwrap_err().to_string();
        assert_eq!(msg(Estimator::Difference { tau: -1.0 }, 2), "tau: must be >= 0, got -1");
        assert_eq!(msg(Estimator::HighGain { epsilon: 0.0, alpha: vec![] }, 2), "epsilon: must be > 0, got 0");
        assert_eq!(msg(Estimator::HighGain { epsilon: 0.1, alpha: vec![1.0, -1.0] }, 2), "alpha: element 1 must be > 0, got -1");
        assert_eq!(msg(Estimator::HighGain { epsilon: 0.1, alpha: vec![1.0] }, 2), "alpha: must have 2 elements (one per tracked state), got 1");
        assert_eq!(msg(Estimator::HighGain { epsilon: 0.1, alpha: vec![1.0, 1.0, 2.0] }, 3), "alpha: s^3 + alpha_1 s^2 + .. + alpha_3 must be Hurwitz, got [1.0, 1.0, 2.0]");
        assert!(ErrorEstimator::new(Estimator::HighGain { epsilon: 0.1, alpha: vec![2.0, 2.0, 2.0] }, 3).is_ok());
        assert_eq!(msg(Estimator::Difference { tau: 0.0 }, 1), "estimator: needs at least 2 tracked states (e_1 measured, its derivatives estimated), got 1");
        let mut hg = ErrorEstimator::new(Estimator::HighGain { epsilon: 1e-3, alpha: vec![] }, 2).unwrap();
        let mut d = ErrorEstimator::new(Estimator::Difference { tau: 0.01 }, 2).unwrap();
        d.estimate(&[0.5, 0.0], 1e-3).unwrap();
        assert_eq!(d.estimate(&[f64::NAN, 0.0], 1e-3).unwrap_err().to_string(), "e: e_1 must be finite, got NaN");
        assert_eq!(d.estimate(&[0.5, 0.0], 1e-3).unwrap(), &[0.5, 0.0]); // the NaN left no trace
        assert_eq!(hg.estimate(&[0.0, 0.0], 1e-3).unwrap_err().to_string(), "epsilon: must exceed the control period ts = 0.001 s (the observer's Euler step), got 0.001");
    }
}
