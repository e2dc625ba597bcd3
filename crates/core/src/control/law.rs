//! The adaptive law shared by every adaptive controller: Theta-hat' = -Gamma Psi E1 (eq. 7 for
//! Theorem 1, eq. 16 for the fuzzy controllers), E1 = B^T P E, with the robust modifications of
//! [`Modification`] applied in one place.
//!
//! A controller computes its regressor Psi (and its output u = Psi^T Theta-hat from it); the law
//! holds Theta-hat, Theta-hat(0), Gamma, the modification and its state, the filtered error and
//! the monitors, and does the rest: the continuous-time rate, the sampled-data step (Algorithm 1,
//! steps 5-6: Theta-hat <- P(Theta-hat + Ts Theta-hat')), constrain, reset and the check of the
//! continuous mode.

use super::adaptation::{check_gamma, Adaptation, Modification};
use super::filtered_error::FilteredError;
use super::real::Real;
use crate::error::check;
use alloc::vec::Vec;

/// Which entries of Psi a regressor gives: every one (dense), or only the firing rules of a
/// grid system (sparse: indices with their weights; the other entries are 0). `T` is the number
/// type of the law ([`Real`]): `f64` for a run alone, the lanes of an ensemble, whose sparse
/// indices are one per lane.
#[derive(Clone, Copy, Debug)]
pub enum Regressor<'a, T: Real = f64> {
    /// Psi itself, one entry per parameter.
    Dense(&'a [T]),
    /// The nonzero entries of Psi: `Psi_{index[k]} = weight[k]`. The indices are distinct, or a
    /// repeated one carries weight 0 (in each lane).
    Sparse { index: &'a [T::Index], weight: &'a [T] },
}

/// The adaptive law itself, written once for every number type: the continuous-time rate, the
/// sampled-data update and the grid controllers' output-and-update, on Theta-hat `theta`, Gamma
/// `gamma` and the modification `adaptation` (its filtered dead zone's state in `z`). The scalar
/// [`AdaptiveLaw`] and every lane of an ensemble run these functions, so a run in a lane takes
/// the floating-point operations of the same run alone.
pub mod kernel {
    use super::{Adaptation, Real, Regressor};

    /// One parameter's gradient step: theta + gamma w s (s = -g Ts).
    #[inline(always)]
    fn moved<T: Real>(theta: T, gamma: T, w: T, s: T) -> T {
        theta + gamma * w * s
    }

    /// The dense gradient term -Gamma Psi `g` into `out`.
    #[inline]
    pub fn gradient<T: Real>(gamma: &[T], psi: &[T], g: T, out: &mut [T]) {
        for (i, o) in out.iter_mut().enumerate().take(psi.len()) {
            *o = -gamma[i] * psi[i] * g;
        }
    }

    /// Continuous-time law: Theta-hat' at `theta` into `theta_dot`: the gradient term
    /// -Gamma Psi E1 with the modification's E1, then the leakage or the projection operator.
    #[inline]
    pub fn rate<T: Real>(adaptation: &Adaptation, theta: &[T], gamma: &[T], psi: Regressor<'_, T>, e1: T, theta_dot: &mut [T]) {
        let g = adaptation.gradient_e1(e1);
        match psi {
            Regressor::Dense(psi) => gradient(gamma, psi, g, theta_dot),
            Regressor::Sparse { index, weight } => {
                theta_dot.iter_mut().for_each(|v| *v = T::splat(0.0));
                for (&l, &w) in index.iter().zip(weight) {
                    let d = T::gather(theta_dot, l) - T::gather(gamma, l) * w * g;
                    T::scatter(theta_dot, l, d);
                }
            }
        }
        if !adaptation.is_pure() {
            adaptation.modify_rate(theta, gamma, e1, theta_dot);
        }
    }

    /// One sampled-data update of period `ts` (Algorithm 1, step 6): the leakage at the current
    /// Theta-hat, Theta-hat += Gamma Psi (-g Ts) with g the modification's sampled E1, then back
    /// onto the projection set.
    #[inline(always)]
    pub fn step<T: Real>(adaptation: &Adaptation, theta: &mut [T], gamma: &[T], z: &mut T, psi: Regressor<'_, T>, e1: T, ts: f64) {
        // The pure law (the paper's) skips the no-op leakage, dead zone and projection: the same
        // operations on Theta-hat, fewer branches in the loop's hottest call.
        let s = if adaptation.is_pure() {
            -e1 * T::splat(ts)
        } else {
            adaptation.leak(theta, gamma, e1, ts);
            -adaptation.sampled_gradient_e1_at(z, e1, ts) * T::splat(ts)
        };
        match psi {
            Regressor::Dense(psi) => {
                for (l, th) in theta.iter_mut().enumerate() {
                    *th = moved(*th, gamma[l], psi[l], s);
                }
            }
            Regressor::Sparse { index, weight } => {
                for (&l, &w) in index.iter().zip(weight) {
                    let th = moved(T::gather(theta, l), T::gather(gamma, l), w, s);
                    T::scatter(theta, l, th);
                }
            }
        }
        if !adaptation.is_pure() {
            adaptation.project(theta);
        }
    }

    /// The output u = Psi^T Theta-hat of a sparse regressor at the current Theta-hat, then the
    /// sampled-data update of [`step`]: what a grid controller does once per period. The pure
    /// law does both in one pass over the firing rules, each consequent entering u and then
    /// moving; the indices are distinct cells (a repeated one carries weight 0), so u sees every
    /// consequent before its update, and u and Theta-hat are those of the two passes, in the
    /// same floating-point operations.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn output_and_step<T: Real>(adaptation: &Adaptation, theta: &mut [T], gamma: &[T], z: &mut T, index: &[T::Index], weight: &[T], e1: T, ts: f64) -> T {
        let mut u = T::splat(0.0);
        if adaptation.is_pure() {
            let s = -e1 * T::splat(ts);
            // Gamma as long as Theta-hat (one rate per consequent)
            let gamma = &gamma[..theta.len()];
            for (&l, &w) in index.iter().zip(weight) {
                let th = T::gather(theta, l);
                u = u + w * th;
                T::scatter(theta, l, moved(th, T::gather(gamma, l), w, s));
            }
        } else {
            for (&l, &w) in index.iter().zip(weight) {
                u = u + w * T::gather(theta, l);
            }
            step(adaptation, theta, gamma, z, Regressor::Sparse { index, weight }, e1, ts);
        }
        u
    }
}

/// Theta-hat, Theta-hat(0), Gamma = diag(gamma), the modification with its state, E1 = B^T P E
/// and the monitors (E1 and V at the last evaluation).
#[derive(Clone, Debug)]
pub struct AdaptiveLaw {
    /// P, b_hat and E1 = B^T P E.
    filter: FilteredError,
    /// Gamma = diag(gamma), one per parameter.
    gamma: Vec<f64>,
    theta0: Vec<f64>,
    theta: Vec<f64>,
    /// The robust modification (pure gradient by default) and its state.
    adaptation: Adaptation,
    last_e1: f64,
    last_v: f64,
}

impl AdaptiveLaw {
    /// The pure gradient law from Theta-hat(0) = `theta0`. `gamma`: one value for every parameter
    /// or one per parameter (`per` names a parameter in the error message: "rule", "parameter").
    /// `theta0` must have `n_params` values; `layout`, if given, says what they are in the
    /// length error. Errors name the argument: "gamma: must be > 0, got 0 (rule 3)".
    pub fn new(filter: FilteredError, n_params: usize, gamma: Vec<f64>, per: &str, theta0: Vec<f64>, layout: Option<&str>) -> crate::Result<Self> {
        let gamma = check_gamma(gamma, n_params, per)?;
        match layout {
            Some(why) => check::len_of("theta0", theta0.len(), n_params, why)?,
            None => check::len("theta0", &theta0, n_params)?,
        }
        check::all_finite("theta0", &theta0)?;
        Ok(AdaptiveLaw { filter, gamma, theta: theta0.clone(), theta0, adaptation: Adaptation::pure(), last_e1: 0.0, last_v: 0.0 })
    }

    /// The same law with a robust modification, validated against Theta-hat(0) (see
    /// [`Modification`]).
    pub fn with_modification(mut self, m: Modification) -> crate::Result<Self> {
        self.set_modification(m)?;
        Ok(self)
    }

    /// Replace the robust modification (validated against Theta-hat(0)); the law is unchanged on
    /// an error.
    pub fn set_modification(&mut self, m: Modification) -> crate::Result<()> {
        self.adaptation = Adaptation::new(m, self.theta.len(), &self.theta0)?;
        Ok(())
    }

    pub fn modification(&self) -> &Modification {
        self.adaptation.modification()
    }
    /// The validated modification with its state.
    pub fn adaptation(&self) -> &Adaptation {
        &self.adaptation
    }
    /// P, b_hat and the weights of E1 = B^T P E.
    pub fn filter(&self) -> &FilteredError {
        &self.filter
    }
    pub fn p(&self) -> &[f64] {
        self.filter.p()
    }
    pub fn b_hat(&self) -> f64 {
        self.filter.b_hat()
    }
    pub fn gamma(&self) -> &[f64] {
        &self.gamma
    }
    pub fn theta0(&self) -> &[f64] {
        &self.theta0
    }
    /// Theta-hat.
    pub fn theta(&self) -> &[f64] {
        &self.theta
    }
    pub fn theta_mut(&mut self) -> &mut [f64] {
        &mut self.theta
    }
    pub fn n_params(&self) -> usize {
        self.theta.len()
    }
    /// E1 at the last evaluation.
    pub fn e1(&self) -> f64 {
        self.last_e1
    }
    /// The Lyapunov monitor at the last evaluation.
    pub fn lyapunov(&self) -> f64 {
        self.last_v
    }

    /// E1 = B^T P E at the tracking errors `e`, recorded as the last E1.
    #[inline]
    pub fn observe(&mut self, e: &[f64]) -> f64 {
        let e1 = self.filter.e1(e);
        self.last_e1 = e1;
        e1
    }

    /// E1 at `e` with the fuzzy controllers' monitor V_e = E^T P E / 2 (the error part of eq. 17),
    /// both recorded.
    #[inline]
    pub fn observe_with_error_energy(&mut self, e: &[f64]) -> f64 {
        let (e1, energy) = self.filter.e1_and_energy(e);
        self.last_e1 = e1;
        self.last_v = 0.5 * energy;
        e1
    }

    /// Record `v` as the Lyapunov monitor (a controller with its own V, e.g. eq. 9).
    #[inline]
    pub fn record_lyapunov(&mut self, v: f64) {
        self.last_v = v;
    }

    /// Theta-tilde^T Gamma^-1 Theta-tilde for Theta-tilde = Theta-hat - `truth` (the parameter
    /// part of eq. 9).
    #[inline]
    pub fn parameter_energy(&self, truth: &[f64]) -> f64 {
        let mut s = 0.0;
        for i in 0..self.theta.len() {
            let d = self.theta[i] - truth[i];
            s += d * d / self.gamma[i];
        }
        s
    }

    /// The E1 that drives the gradient term of the continuous-time law (the dead zone's output,
    /// E1 itself otherwise).
    #[inline]
    pub fn gradient_e1(&self, e1: f64) -> f64 {
        self.adaptation.gradient_e1(e1)
    }

    /// The E1 that drives one sampled-data update of period `ts` (call once per period: the
    /// filtered dead zone advances its filter).
    #[inline]
    pub fn sampled_gradient_e1(&mut self, e1: f64, ts: f64) -> f64 {
        self.adaptation.sampled_gradient_e1(e1, ts)
    }

    /// The dense gradient term -Gamma Psi `g` into `out`, g the modification's E1
    /// ([`gradient_e1`](Self::gradient_e1) or [`sampled_gradient_e1`](Self::sampled_gradient_e1)).
    #[inline]
    pub fn gradient(&self, psi: &[f64], g: f64, out: &mut [f64]) {
        kernel::gradient(&self.gamma, psi, g, out);
    }

    /// Continuous-time law: Theta-hat' at the current Theta-hat into `theta_dot` (length
    /// n_params), for the regressor `psi` and E1 = `e1` ([`kernel::rate`]).
    #[inline]
    pub fn rate(&self, psi: Regressor<'_>, e1: f64, theta_dot: &mut [f64]) {
        kernel::rate(&self.adaptation, &self.theta, &self.gamma, psi, e1, theta_dot);
    }

    /// Apply the modification to a rate that holds the gradient term: add the leakage or apply
    /// the projection operator at the current Theta-hat, in place (a no-op for the pure law).
    #[inline]
    pub fn modify_rate(&self, e1: f64, theta_dot: &mut [f64]) {
        if !self.adaptation.is_pure() {
            self.adaptation.modify_rate(&self.theta, &self.gamma, e1, theta_dot);
        }
    }

    /// One sampled-data update of period `ts` for the regressor `psi` and E1 = `e1`
    /// ([`kernel::step`]). Call after the output.
    #[inline]
    pub fn step(&mut self, psi: Regressor<'_>, e1: f64, ts: f64) {
        let mut z = self.adaptation.e1_filtered();
        kernel::step(&self.adaptation, &mut self.theta, &self.gamma, &mut z, psi, e1, ts);
        self.adaptation.set_e1_filtered_unchecked(z);
    }

    /// The output u = Psi^T Theta-hat of a sparse regressor at the current Theta-hat, then the
    /// sampled-data update ([`kernel::output_and_step`]): what a grid controller does once per
    /// period.
    #[inline(always)]
    pub fn output_and_step(&mut self, index: &[usize], weight: &[f64], e1: f64, ts: f64) -> f64 {
        let mut z = self.adaptation.e1_filtered();
        let u = kernel::output_and_step(&self.adaptation, &mut self.theta, &self.gamma, &mut z, index, weight, e1, ts);
        self.adaptation.set_e1_filtered_unchecked(z);
        u
    }

    /// Continuous mode: back onto the modification's constraint set after an integration step
    /// (projections; a no-op otherwise).
    #[inline]
    pub fn constrain(&self, theta: &mut [f64]) {
        self.adaptation.project(theta);
    }

    /// Whether the law can be integrated with the plant (the filtered dead zone cannot).
    pub fn check_continuous(&self) -> crate::Result<()> {
        self.adaptation.check_continuous()
    }

    /// The law's state beyond Theta-hat, what a later step depends on: the filtered dead zone's
    /// low-pass E1 (0 for the other modifications). The monitors are not part of it: every
    /// evaluation recomputes them.
    pub fn state(&self) -> Vec<f64> {
        alloc::vec![self.adaptation.e1_filtered()]
    }

    /// Restore a [`state`](Self::state): one finite value.
    pub fn set_state(&mut self, state: &[f64]) -> crate::Result<()> {
        check::len("state", state, 1)?;
        self.adaptation.set_e1_filtered(state[0])
    }

    /// The filtered dead zone's state `z` and the monitors E1 and V as a run in an ensemble's
    /// lane left them (the values the law computed, unchecked).
    pub(crate) fn set_run_state(&mut self, z: f64, e1: f64, v: f64) {
        self.adaptation.set_e1_filtered_unchecked(z);
        self.last_e1 = e1;
        self.last_v = v;
    }

    /// Back to Theta-hat(0), the modification's initial state and zero monitors.
    pub fn reset(&mut self) {
        self.theta.copy_from_slice(&self.theta0);
        self.adaptation.reset();
        self.last_e1 = 0.0;
        self.last_v = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::{string::ToString, vec};

    fn law() -> AdaptiveLaw {
        let f = FilteredError::new(vec![2.0, 0.5, 0.5, 1.0], 2, 1.5).unwrap();
        AdaptiveLaw::new(f, 3, vec![1.0, 2.0, 4.0], "parameter", vec![0.5, 0.1, -0.2], None).unwrap()
    }

    #[test]
    fn dense_and_sparse_regressors_agree() {
        let psi = [0.0, 0.3, 0.7];
        let (mut a, mut b) = (law(), law());
        let (mut ra, mut rb) = ([0.0; 3], [0.0; 3]);
        a.rate(Regressor::Dense(&psi), 0.2, &mut ra);
        b.rate(Regressor::Sparse { index: &[1, 2], weight: &[0.3, 0.7] }, 0.2, &mut rb);
        assert_eq!(ra, rb);
        for i in 0..3 {
            assert_eq!(ra[i], -a.gamma()[i] * psi[i] * 0.2);
        }
        a.step(Regressor::Dense(&psi), 0.2, 0.01);
        b.step(Regressor::Sparse { index: &[1, 2], weight: &[0.3, 0.7] }, 0.2, 0.01);
        assert_eq!(a.theta(), b.theta());
        for i in 0..3 {
            assert!((a.theta()[i] - (a.theta0()[i] + 0.01 * ra[i])).abs() < 1e-15);
        }
        a.reset();
        assert_eq!(a.theta(), a.theta0());
    }

    /// The one-pass output and step of the pure law gives the two passes' u and Theta-hat to
    /// the bit, as does the modified law.
    #[test]
    fn output_and_step_is_the_output_then_the_step() {
        let (index, weight) = ([2usize, 0], [0.625, 0.375]);
        for m in [Modification::None, Modification::Sigma { sigma: 0.1 }] {
            let (mut a, mut b) = (law().with_modification(m.clone()).unwrap(), law().with_modification(m).unwrap());
            for k in 0..5 {
                let e1 = 0.3 - 0.1 * k as f64;
                let u = a.output_and_step(&index, &weight, e1, 0.01);
                let want: f64 = index.iter().zip(&weight).fold(0.0, |s, (&l, &w)| s + w * b.theta()[l]);
                b.step(Regressor::Sparse { index: &index, weight: &weight }, e1, 0.01);
                assert_eq!(u.to_bits(), want.to_bits());
                assert_eq!(a.theta(), b.theta());
            }
        }
    }

    #[test]
    fn the_state_is_the_filtered_e1() {
        let mut a = law().with_modification(Modification::DeadZone { width: 0.01, tau_f: 0.05 }).unwrap();
        a.step(Regressor::Dense(&[0.1, 0.2, 0.3]), 0.4, 0.01);
        let z = a.state();
        assert!(z[0] != 0.0);
        let mut b = law().with_modification(Modification::DeadZone { width: 0.01, tau_f: 0.05 }).unwrap();
        b.set_state(&z).unwrap();
        assert_eq!(b.state(), z);
        assert_eq!(b.set_state(&[]).unwrap_err().to_string(), "state: must have 1 elements, got 0");
        assert_eq!(b.set_state(&[f64::NAN]).unwrap_err().to_string(), "state: must be finite, got NaN");
        a.reset();
        assert_eq!(a.state(), [0.0]);
    }

    #[test]
    fn monitors_and_validation() {
        let mut a = law();
        let e1 = a.observe_with_error_energy(&[0.1, -0.2]);
        assert!((e1 - 1.5 * (0.5 * 0.1 - 0.2)).abs() < 1e-15);
        assert_eq!(a.e1(), e1);
        assert!((a.lyapunov() - 0.5 * (2.0 * 0.01 - 2.0 * 0.5 * 0.02 + 0.04)).abs() < 1e-15);
        assert!((a.parameter_energy(&[0.0; 3]) - (0.25 + 0.01 / 2.0 + 0.04 / 4.0)).abs() < 1e-15);
        let f = || FilteredError::new(vec![1.0], 1, 1.0).unwrap();
        let e = AdaptiveLaw::new(f(), 2, vec![1.0], "rule", vec![0.0; 3], None).unwrap_err();
        assert_eq!(e.to_string(), "theta0: must have 2 elements, got 3");
        let e = AdaptiveLaw::new(f(), 2, vec![1.0], "rule", vec![0.0], Some("h, then h a")).unwrap_err();
        assert_eq!(e.to_string(), "theta0: must have 2 elements (h, then h a), got 1");
        let e = AdaptiveLaw::new(f(), 2, vec![0.0], "rule", vec![0.0; 3], None).unwrap_err();
        assert_eq!(e.to_string(), "gamma: must be > 0, got 0 (rule 0)");
        let e = AdaptiveLaw::new(f(), 2, vec![1.0], "rule", vec![0.0, f64::NAN], None).unwrap_err();
        assert_eq!(e.to_string(), "theta0: element 1 must be finite, got NaN");
        let mut a = law();
        assert!(a.set_modification(Modification::BallProjection { radius: 0.1 }).is_err());
        assert_eq!(a.modification(), &Modification::None);
        let a = law().with_modification(Modification::DeadZone { width: 0.1, tau_f: 0.5 }).unwrap();
        assert!(a.check_continuous().is_err());
    }
}
