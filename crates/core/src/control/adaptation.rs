//! Robust modifications of the gradient adaptation laws (7) and (16), applied in one place by
//! [`AdaptiveLaw`](super::AdaptiveLaw) for every adaptive controller; Wang's controller uses the
//! ball projection. docs/theory.md gives each formula and why.
//!
//! The pure law is Theta-hat' = tau with tau = -Gamma Psi E1. A modification changes it to:
//! - ball projection (radius M): tau - Gamma Theta (Theta^T tau) / (Theta^T Gamma Theta) when
//!   ||Theta|| >= M and Theta^T tau > 0, tau otherwise; sampled-data: Euler step, then radial
//!   scaling back onto the ball.
//! - box projection [lower, upper]: tau_i set to 0 where Theta_i sits on a face and tau_i points
//!   out; sampled-data: Euler step, then clamping.
//! - sigma-modification: tau - sigma Gamma Theta.
//! - switching sigma: tau - sigma_s(||Theta||) Gamma Theta, sigma_s = 0 below M0, rising linearly
//!   to sigma at 2 M0, sigma above.
//! - e-modification: tau - nu |E1| Gamma Theta.
//! - dead zone of width e0 on E1: tau computed with E1 replaced by sign(E1) max(|E1| - e0, 0)
//!   (the continuous dead zone, so that RK4 integrates a continuous right-hand side).
//! - filtered dead zone (tau_f > 0, sampled-data only): the same on z, E1 low-pass filtered,
//!   tau_f z' = E1 - z discretised with E1 held over each period (zero-order hold), so that z_k
//!   depends on E1 up to the previous sample only: z_{k+1} = z_k + (1 - exp(-Ts/tau_f)) (E1_k - z_k),
//!   update with sign(z_k) max(|z_k| - e0, 0). No sample's noise enters both Psi_k and z_k.

use super::real::{norm2, sum, Real};
use crate::error::check;
use crate::Error;
use alloc::{format, vec::Vec};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// Which modification of the gradient law, with its settings (as the user gives them).
#[derive(Clone, Debug, PartialEq, Default)]
pub enum Modification {
    /// The pure gradient law (the paper's).
    #[default]
    None,
    /// Projection onto the ball ||Theta-hat|| <= radius (M).
    BallProjection { radius: f64 },
    /// Projection onto the box lower <= Theta-hat <= upper; one bound for every parameter or one
    /// per parameter.
    BoxProjection { lower: Vec<f64>, upper: Vec<f64> },
    /// Fixed leakage sigma >= 0 (Ioannou & Kokotovic).
    Sigma { sigma: f64 },
    /// Leakage switched on above ||Theta-hat|| = threshold (M0), full sigma from 2 M0 (Ioannou & Tsakalis).
    SwitchingSigma { sigma: f64, threshold: f64 },
    /// Leakage proportional to |E1| (Narendra & Annaswamy).
    EModification { nu: f64 },
    /// No adaptation while |E1| <= width (e0). With `tau_f` > 0 (s) the zone and the update act
    /// on E1 low-pass filtered with time constant tau_f (sampled-data mode only); 0 is the plain
    /// dead zone on E1.
    DeadZone { width: f64, tau_f: f64 },
}

impl Modification {
    /// The checks that need no parameter vector: signs and finiteness of the settings. The
    /// lengths of a box and Theta-hat(0) are checked by [`Adaptation::new`].
    pub fn validate(&self) -> crate::Result<()> {
        match self {
            Modification::None => {}
            Modification::BallProjection { radius } => {
                check::positive("radius", *radius)?;
            }
            Modification::BoxProjection { lower, upper } => {
                for (field, v) in [("lower", lower), ("upper", upper)] {
                    if v.is_empty() {
                        return Err(Error::new(field, "must have at least one value"));
                    }
                    if let Some(i) = v.iter().position(|x| x.is_nan()) {
                        return Err(Error::new(field, format!("element {i} is NaN")));
                    }
                }
                let n = lower.len().max(upper.len());
                if lower.len() == 1 || upper.len() == 1 || lower.len() == upper.len() {
                    for i in 0..n {
                        let (lo, hi) = (lower[i.min(lower.len() - 1)], upper[i.min(upper.len() - 1)]);
                        if !(lo < hi) {
                            return Err(Error::new("upper", format!("must be > lower, got upper = {hi} and lower = {lo} (parameter {i})")));
                        }
                    }
                }
            }
            Modification::Sigma { sigma } => {
                check::non_negative("sigma", *sigma)?;
            }
            Modification::SwitchingSigma { sigma, threshold } => {
                check::non_negative("sigma", *sigma)?;
                check::positive("threshold", *threshold)?;
            }
            Modification::EModification { nu } => {
                check::non_negative("nu", *nu)?;
            }
            Modification::DeadZone { width, tau_f, .. } => {
                check::non_negative("width", *width)?;
                check::non_negative("tau_f", *tau_f)?;
            }
        }
        Ok(())
    }
}

/// A validated modification for a parameter vector of known length (the box expanded).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Adaptation {
    modification: Modification,
    /// The filtered dead zone's state z: E1 low-pass filtered (0 at the start and after reset).
    e1_filtered: f64,
}

impl Adaptation {
    /// The pure gradient law.
    pub fn pure() -> Self {
        Adaptation { modification: Modification::None, e1_filtered: 0.0 }
    }

    /// Validate `modification` for `n_params` parameters starting at `theta0`. Errors name the
    /// setting: "radius: must be > 0, got 0".
    pub fn new(modification: Modification, n_params: usize, theta0: &[f64]) -> crate::Result<Self> {
        modification.validate()?;
        let modification = match modification {
            Modification::None => Modification::None,
            Modification::BallProjection { radius } => {
                check::positive("radius", radius)?;
                let norm = <f64 as Real>::sqrt(norm2(theta0));
                if norm > radius {
                    return Err(Error::new("theta0", format!("lies outside the projection ball: ||theta0|| = {norm} > radius = {radius}")));
                }
                Modification::BallProjection { radius }
            }
            Modification::BoxProjection { lower, upper } => {
                let expand = |field: &str, v: Vec<f64>| -> crate::Result<Vec<f64>> {
                    match v.len() {
                        1 => Ok(alloc::vec![v[0]; n_params]),
                        k if k == n_params => Ok(v),
                        k => Err(Error::new(field, format!("must have 1 or {n_params} (one per parameter) values, got {k}"))),
                    }
                };
                let lower = expand("lower", lower)?;
                let upper = expand("upper", upper)?;
                for i in 0..n_params {
                    if lower[i].is_nan() || upper[i].is_nan() || !(lower[i] < upper[i]) {
                        return Err(Error::new("upper", format!("must be > lower, got upper = {} and lower = {} (parameter {i})", upper[i], lower[i])));
                    }
                    if !(lower[i] <= theta0[i] && theta0[i] <= upper[i]) {
                        return Err(Error::new("theta0", format!("lies outside the projection box: theta0[{i}] = {} not in [{}, {}]", theta0[i], lower[i], upper[i])));
                    }
                }
                Modification::BoxProjection { lower, upper }
            }
            Modification::Sigma { sigma } => Modification::Sigma { sigma: check::non_negative("sigma", sigma)? },
            Modification::SwitchingSigma { sigma, threshold } => Modification::SwitchingSigma {
                sigma: check::non_negative("sigma", sigma)?,
                threshold: check::positive("threshold", threshold)?,
            },
            Modification::EModification { nu } => Modification::EModification { nu: check::non_negative("nu", nu)? },
            Modification::DeadZone { width, tau_f } => Modification::DeadZone {
                width: check::non_negative("width", width)?,
                tau_f: check::non_negative("tau_f", tau_f)?,
            },
        };
        Ok(Adaptation { modification, e1_filtered: 0.0 })
    }

    /// Back to the initial state (the dead zone's filter at 0).
    pub fn reset(&mut self) {
        self.e1_filtered = 0.0;
    }

    /// The filtered dead zone's state z, E1 low-pass filtered up to the last update's sample (0
    /// for the other modifications).
    pub fn e1_filtered(&self) -> f64 {
        self.e1_filtered
    }

    /// Set the filtered dead zone's state z (a saved [`e1_filtered`](Self::e1_filtered), so that
    /// a copy resumes where its original stopped); it must be finite.
    pub fn set_e1_filtered(&mut self, z: f64) -> crate::Result<()> {
        self.e1_filtered = check::finite("state", z)?;
        Ok(())
    }

    /// Set z without the check (a value the law computed itself).
    #[inline(always)]
    pub(crate) fn set_e1_filtered_unchecked(&mut self, z: f64) {
        self.e1_filtered = z;
    }

    /// The continuous-time mode takes memoryless laws only: the filtered dead zone (a filter with
    /// its own dynamics, not integrated with the plant) is sampled-data only.
    pub fn check_continuous(&self) -> crate::Result<()> {
        match self.modification {
            Modification::DeadZone { tau_f, .. } if tau_f > 0.0 => Err(Error::new(
                "tau_f",
                format!("the filtered dead zone (tau_f = {tau_f} > 0) is sampled-data only; use the sampled mode or tau_f = 0 in the continuous mode"),
            )),
            _ => Ok(()),
        }
    }

    pub fn modification(&self) -> &Modification {
        &self.modification
    }

    #[inline]
    pub fn is_pure(&self) -> bool {
        matches!(self.modification, Modification::None)
    }

    /// The E1 that drives the gradient term of the continuous-time law: the dead zone's output,
    /// E1 itself otherwise. (The filtered dead zone is sampled-data only, see
    /// [`sampled_gradient_e1`](Self::sampled_gradient_e1); here it is the plain one.)
    #[inline]
    pub fn gradient_e1<T: Real>(&self, e1: T) -> T {
        match self.modification {
            Modification::DeadZone { width, .. } => dead_zone(e1, T::splat(width)),
            _ => e1,
        }
    }

    /// The E1 that drives the gradient term of one sampled-data update, for the measurement E1
    /// at this sample (call once per period). The filtered dead zone returns the zone's output on
    /// z_k, which holds E1 up to the previous sample, then advances z by `ts` with this E1.
    #[inline]
    pub fn sampled_gradient_e1(&mut self, e1: f64, ts: f64) -> f64 {
        let mut z = self.e1_filtered;
        let g = self.sampled_gradient_e1_at(&mut z, e1, ts);
        self.e1_filtered = z;
        g
    }

    /// [`sampled_gradient_e1`](Self::sampled_gradient_e1) with the filtered dead zone's state
    /// `z` held by the caller (one per lane of an ensemble).
    #[inline]
    pub fn sampled_gradient_e1_at<T: Real>(&self, z: &mut T, e1: T, ts: f64) -> T {
        match self.modification {
            Modification::DeadZone { width, tau_f } if tau_f > 0.0 => {
                let g = dead_zone(*z, T::splat(width));
                // tau_f z' = E1 - z, exact for E1 held over the period
                let a = -(-ts / tau_f).exp_m1();
                *z = *z + T::splat(a) * (e1 - *z);
                g
            }
            _ => self.gradient_e1(e1),
        }
    }

    /// The leakage coefficient at `theta` (the factor of -Gamma Theta-hat), 0 without leakage;
    /// None when the modification has no leakage at all.
    #[inline]
    fn leakage<T: Real>(&self, theta: &[T], e1: T) -> Option<T> {
        match self.modification {
            Modification::Sigma { sigma } => Some(T::splat(sigma)),
            Modification::SwitchingSigma { sigma, threshold } => {
                let r = norm2(theta).sqrt() / T::splat(threshold);
                let (one, two, sigma) = (T::splat(1.0), T::splat(2.0), T::splat(sigma));
                Some(T::select(r.le(one), T::splat(0.0), T::select(r.le(two), sigma * (r - one), sigma)))
            }
            Modification::EModification { nu } => Some(T::splat(nu) * e1.abs()),
            _ => None,
        }
    }

    /// Continuous-time law: `rate` holds the gradient term -Gamma Psi gradient_e1(E1); add the
    /// leakage or apply the projection operator, in place.
    pub fn modify_rate<T: Real>(&self, theta: &[T], gamma: &[T], e1: T, rate: &mut [T]) {
        match &self.modification {
            Modification::None | Modification::DeadZone { .. } => {}
            Modification::BallProjection { radius } => {
                let n2 = norm2(theta);
                let on = n2.ge(T::splat(radius * radius));
                if T::any(on) {
                    let dot = sum(theta.iter().zip(rate.iter()).map(|(&a, &b)| a * b));
                    let out = T::and(on, dot.gt(T::splat(0.0)));
                    if T::any(out) {
                        let tgt = sum(theta.iter().zip(gamma).map(|(&t, &g)| g * t * t));
                        let c = dot / tgt;
                        for i in 0..rate.len() {
                            rate[i] = T::select(out, rate[i] - c * gamma[i] * theta[i], rate[i]);
                        }
                    }
                }
            }
            Modification::BoxProjection { lower, upper } => {
                let zero = T::splat(0.0);
                for i in 0..rate.len() {
                    let up = T::and(theta[i].ge(T::splat(upper[i])), rate[i].gt(zero));
                    let down = T::and(theta[i].le(T::splat(lower[i])), rate[i].lt(zero));
                    rate[i] = T::select(T::or(up, down), zero, rate[i]);
                }
            }
            _ => {
                if let Some(s) = self.leakage(theta, e1) {
                    let on = s.ne(T::splat(0.0));
                    if T::any(on) {
                        for i in 0..rate.len() {
                            rate[i] = T::select(on, rate[i] - s * gamma[i] * theta[i], rate[i]);
                        }
                    }
                }
            }
        }
    }

    /// Sampled-data law, first half: the leakage part of Theta-hat += Ts Theta-hat', evaluated at
    /// the current Theta-hat (call before adding Ts times the gradient term).
    pub fn leak<T: Real>(&self, theta: &mut [T], gamma: &[T], e1: T, ts: f64) {
        if let Some(s) = self.leakage(theta, e1) {
            let on = s.ne(T::splat(0.0));
            if T::any(on) {
                let c = s * T::splat(ts);
                for i in 0..theta.len() {
                    theta[i] = T::select(on, theta[i] - c * gamma[i] * theta[i], theta[i]);
                }
            }
        }
    }

    /// Sampled-data law, second half: after the Euler step, back onto the projection set.
    pub fn project<T: Real>(&self, theta: &mut [T]) {
        match &self.modification {
            Modification::BallProjection { radius } => {
                let n = norm2(theta).sqrt();
                let r = T::splat(*radius);
                let out = n.gt(r);
                if T::any(out) {
                    let c = r / n;
                    theta.iter_mut().for_each(|v| *v = T::select(out, *v * c, *v));
                }
            }
            Modification::BoxProjection { lower, upper } => {
                for i in 0..theta.len() {
                    theta[i] = theta[i].clamp_to(T::splat(lower[i]), T::splat(upper[i]));
                }
            }
            _ => {}
        }
    }
}

/// The continuous dead zone sign(x) max(|x| - width, 0).
#[inline]
fn dead_zone<T: Real>(x: T, width: T) -> T {
    let a = x.abs() - width;
    T::select(a.gt(T::splat(0.0)), a.copysign(x), T::splat(0.0))
}

/// Validate Gamma: one value for every parameter or one per parameter, each > 0.
pub fn check_gamma(gamma: Vec<f64>, n_params: usize, what: &str) -> crate::Result<Vec<f64>> {
    let gamma = match gamma.len() {
        1 => alloc::vec![gamma[0]; n_params],
        k if k == n_params => gamma,
        k => return Err(Error::new("gamma", format!("must have 1 or {n_params} (one per {what}) values, got {k}"))),
    };
    if let Some(i) = gamma.iter().position(|g| !(g.is_finite() && *g > 0.0)) {
        return Err(Error::new("gamma", format!("must be > 0, got {} ({what} {i})", gamma[i])));
    }
    Ok(gamma)
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::{string::ToString, vec};

    /// Theta-hat <- P(Theta-hat + Ts gradient) after the leakage, as the law's update does it.
    fn euler(a: &Adaptation, theta: &mut [f64], gradient: &[f64], gamma: &[f64], e1: f64, ts: f64) {
        a.leak(theta, gamma, e1, ts);
        for i in 0..theta.len() {
            theta[i] += ts * gradient[i];
        }
        a.project(theta);
    }

    fn ad(m: Modification) -> Adaptation {
        Adaptation::new(m, 3, &[0.0; 3]).unwrap()
    }

    #[test]
    fn validation_names_the_key() {
        let z = [0.0; 3];
        let cases: [(Modification, &str); 9] = [
            (Modification::BallProjection { radius: 0.0 }, "radius: must be > 0, got 0"),
            (Modification::BallProjection { radius: -1.0 }, "radius: must be > 0, got -1"),
            (Modification::Sigma { sigma: -0.1 }, "sigma: must be >= 0, got -0.1"),
            (Modification::SwitchingSigma { sigma: -1.0, threshold: 1.0 }, "sigma: must be >= 0, got -1"),
            (Modification::SwitchingSigma { sigma: 1.0, threshold: 0.0 }, "threshold: must be > 0, got 0"),
            (Modification::EModification { nu: -2.0 }, "nu: must be >= 0, got -2"),
            (Modification::DeadZone { width: f64::NAN, tau_f: 0.0 }, "width: must be >= 0, got NaN"),
            (Modification::DeadZone { width: 0.1, tau_f: -1.0 }, "tau_f: must be >= 0, got -1"),
            (Modification::BoxProjection { lower: vec![1.0], upper: vec![0.0] }, "upper: must be > lower, got upper = 0 and lower = 1 (parameter 0)"),
        ];
        for (m, msg) in cases {
            assert_eq!(Adaptation::new(m, 3, &z).unwrap_err().to_string(), msg);
        }
        let e = Adaptation::new(Modification::BoxProjection { lower: vec![0.0; 2], upper: vec![1.0] }, 3, &z).unwrap_err();
        assert_eq!(e.to_string(), "lower: must have 1 or 3 (one per parameter) values, got 2");
        let e = Adaptation::new(Modification::BallProjection { radius: 1.0 }, 3, &[1.0, 1.0, 0.0]).unwrap_err();
        assert!(e.to_string().starts_with("theta0: lies outside the projection ball"), "{e}");
        let e = Adaptation::new(Modification::BoxProjection { lower: vec![-1.0], upper: vec![1.0] }, 3, &[0.0, 2.0, 0.0]).unwrap_err();
        assert_eq!(e.to_string(), "theta0: lies outside the projection box: theta0[1] = 2 not in [-1, 1]");
        assert_eq!(check_gamma(vec![1.0, -1.0, 1.0], 3, "parameter").unwrap_err().to_string(), "gamma: must be > 0, got -1 (parameter 1)");
        assert_eq!(check_gamma(vec![1.0, 1.0], 3, "parameter").unwrap_err().to_string(), "gamma: must have 1 or 3 (one per parameter) values, got 2");
    }

    #[test]
    fn ball_projection_keeps_the_norm_on_the_boundary() {
        let a = ad(Modification::BallProjection { radius: 1.0 });
        let theta = [0.6, 0.8, 0.0];
        let gamma = [1.0, 2.0, 3.0];
        let mut rate = [1.0, 1.0, 1.0];
        a.modify_rate(&theta, &gamma, 0.0, &mut rate);
        let d: f64 = theta.iter().zip(&rate).map(|(a, b)| a * b).sum();
        assert!(d.abs() < 1e-15, "d||theta||^2/dt = {d}");
        // pointing inwards: untouched
        let mut rate = [-1.0, -1.0, 0.5];
        a.modify_rate(&theta, &gamma, 0.0, &mut rate);
        assert_eq!(rate, [-1.0, -1.0, 0.5]);
        // discrete: radial scaling
        let mut th = [0.6, 0.8, 0.0];
        euler(&a, &mut th, &[3.0, 4.0, 0.0], &gamma, 0.0, 1.0);
        assert!((norm2(&th) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn box_projection_and_leakages() {
        let a = Adaptation::new(Modification::BoxProjection { lower: vec![-1.0], upper: vec![1.0, 2.0, 1.0] }, 3, &[0.0; 3]).unwrap();
        let mut rate = [1.0, 1.0, -1.0];
        a.modify_rate(&[1.0, 1.0, -1.0], &[1.0; 3], 0.0, &mut rate);
        assert_eq!(rate, [0.0, 1.0, 0.0]);
        let mut th = [0.9, 0.0, 0.0];
        euler(&a, &mut th, &[1.0, 5.0, -5.0], &[1.0; 3], 0.0, 1.0);
        assert_eq!(th, [1.0, 2.0, -1.0]);

        let gamma = [2.0, 1.0, 1.0];
        let theta = [1.0, -2.0, 0.5];
        let mut rate = [0.0; 3];
        ad(Modification::Sigma { sigma: 0.1 }).modify_rate(&theta, &gamma, 5.0, &mut rate);
        assert_eq!(rate, [-0.2, 0.2, -0.05]);
        let mut rate = [0.0; 3];
        ad(Modification::EModification { nu: 0.1 }).modify_rate(&theta, &gamma, -3.0, &mut rate);
        for (r, w) in rate.iter().zip([-0.6, 0.6, -0.15]) {
            assert!((r - w).abs() < 1e-15);
        }
        // switching sigma: ||theta|| = 1.5 M0 -> half of sigma
        let s = ad(Modification::SwitchingSigma { sigma: 0.4, threshold: 1.0 });
        let mut rate = [0.0; 3];
        s.modify_rate(&[1.5, 0.0, 0.0], &[1.0; 3], 0.0, &mut rate);
        assert!((rate[0] + 0.2 * 1.5).abs() < 1e-15);
        let mut rate = [0.0; 3];
        s.modify_rate(&[0.9, 0.0, 0.0], &[1.0; 3], 0.0, &mut rate);
        assert_eq!(rate[0], 0.0);
        let mut rate = [0.0; 3];
        s.modify_rate(&[3.0, 0.0, 0.0], &[1.0; 3], 0.0, &mut rate);
        assert!((rate[0] + 0.4 * 3.0).abs() < 1e-15);
        // sampled-data leakage uses the current theta
        let mut th = [1.0, -2.0, 0.5];
        euler(&ad(Modification::Sigma { sigma: 0.1 }), &mut th, &[1.0, 0.0, 0.0], &gamma, 0.0, 0.5);
        assert_eq!(th, [1.0 - 0.5 * 0.2 + 0.5, -2.0 + 0.5 * 0.2, 0.5 - 0.5 * 0.05]);
    }

    #[test]
    fn dead_zone_is_continuous() {
        let a = ad(Modification::DeadZone { width: 0.5, tau_f: 0.0 });
        assert_eq!(a.gradient_e1(0.3f64), 0.0);
        assert_eq!(a.gradient_e1(-0.5f64), 0.0);
        assert!((a.gradient_e1(0.75f64) - 0.25).abs() < 1e-15);
        assert!((a.gradient_e1(-2.0f64) + 1.5).abs() < 1e-15);
        assert_eq!(Adaptation::pure().gradient_e1(0.3f64), 0.3);
        // tau_f = 0: the sampled law is the plain dead zone, no state
        let mut a = ad(Modification::DeadZone { width: 0.5, tau_f: 0.0 });
        assert_eq!(a.sampled_gradient_e1(0.75, 1e-3), 0.25);
        assert_eq!(a.e1_filtered(), 0.0);
        assert!(a.check_continuous().is_ok());
    }

    #[test]
    fn filtered_dead_zone_is_strictly_causal_and_resets() {
        let (ts, tau): (f64, f64) = (0.1, 0.2);
        let c = 1.0 - (-ts / tau).exp();
        let mut a = ad(Modification::DeadZone { width: 0.1, tau_f: tau });
        // z_0 = 0: no adaptation on the first sample, whatever E1
        assert_eq!(a.sampled_gradient_e1(1.0, ts), 0.0);
        assert!((a.e1_filtered() - c).abs() < 1e-15);
        // the next update uses z_1 = c, not the new sample
        let g = a.sampled_gradient_e1(-5.0, ts);
        assert!((g - (c - 0.1)).abs() < 1e-15, "{g}");
        let z2 = c + c * (-5.0 - c);
        assert!((a.e1_filtered() - z2).abs() < 1e-15);
        // a constant E1 is reached with the filter's time constant
        let mut b = ad(Modification::DeadZone { width: 0.0, tau_f: tau });
        for _ in 0..200 {
            b.sampled_gradient_e1(0.3, ts);
        }
        assert!((b.sampled_gradient_e1(0.3, ts) - 0.3).abs() < 1e-15);
        a.reset();
        assert_eq!(a.e1_filtered(), 0.0);
        assert_eq!(a.check_continuous().unwrap_err().to_string(), "tau_f: the filtered dead zone (tau_f = 0.2 > 0) is sampled-data only; use the sampled mode or tau_f = 0 in the continuous mode");
    }
}
