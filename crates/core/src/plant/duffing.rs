//! The forced Duffing oscillator (Duffing 1918; Guckenheimer & Holmes, ch. 2.2): a hardening
//! cubic spring driven by a harmonic force, chaotic at the classic settings, bounded because it
//! dissipates.

use super::{strings, Plant};
use crate::error::check;
use alloc::{boxed::Box, string::String, vec::Vec};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// x'' + delta x' + alpha x + beta x^3 = gamma cos(omega t) + b u + d; state x = [x, x'].
/// Defaults: delta = 0.3, alpha = -1, beta = 1, gamma = 0.5, omega = 1.2 (the two-well
/// oscillator in its chaotic regime), b = 1. With delta > 0 and beta > 0 every forced
/// trajectory enters a bounded set and stays there.
#[derive(Clone, Debug, PartialEq)]
pub struct Duffing {
    /// Damping delta (>= 0).
    pub delta: f64,
    /// Linear stiffness alpha (negative: two wells).
    pub alpha: f64,
    /// Cubic stiffness beta (>= 0).
    pub beta: f64,
    /// Forcing amplitude gamma.
    pub gamma: f64,
    /// Forcing angular frequency omega (rad/s).
    pub omega: f64,
    /// Input gain b (nonzero).
    pub b: f64,
}

impl Default for Duffing {
    fn default() -> Self {
        Duffing { delta: 0.3, alpha: -1.0, beta: 1.0, gamma: 0.5, omega: 1.2, b: 1.0 }
    }
}

impl Duffing {
    /// The divergence bound on both states.
    pub const DEFAULT_BOUND: f64 = 1e3;

    pub fn new(delta: f64, alpha: f64, beta: f64, gamma: f64, omega: f64, b: f64) -> crate::Result<Self> {
        check::finite("b", b)?;
        if b == 0.0 {
            return Err(crate::Error::new("b", "must be nonzero (the plant must be controllable)"));
        }
        Ok(Duffing {
            delta: check::non_negative("delta", delta)?,
            alpha: check::finite("alpha", alpha)?,
            beta: check::non_negative("beta", beta)?,
            gamma: check::finite("gamma", gamma)?,
            omega: check::non_negative("omega", omega)?,
            b,
        })
    }
}

impl Plant for Duffing {
    fn dim(&self) -> usize {
        2
    }

    #[inline]
    fn derivative(&self, t: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]) {
        let (p, v) = (x[0], x[1]);
        dx[0] = v;
        dx[1] = -self.delta * v - self.alpha * p - self.beta * p * p * p + self.gamma * (self.omega * t).cos() + self.b * u + d;
    }

    fn state_names(&self) -> Vec<String> {
        strings(&["position", "velocity"])
    }
    /// A dimensionless oscillator.
    fn state_units(&self) -> Vec<String> {
        alloc::vec![String::new(); 2]
    }
    /// Position and velocity: the model is in companion form (with a time-varying term).
    fn tracked_states(&self) -> Vec<usize> {
        alloc::vec![0, 1]
    }
    fn default_bounds(&self) -> Vec<(usize, f64)> {
        alloc::vec![(0, Self::DEFAULT_BOUND), (1, Self::DEFAULT_BOUND)]
    }
    /// No friction model: a copy.
    fn without_friction(&self) -> Box<dyn Plant> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::string::ToString;

    #[test]
    fn derivative() {
        let p = Duffing::default();
        let mut dx = [0.0; 2];
        p.derivative(0.5, &[1.5, -0.4], 0.2, 0.1, &mut dx);
        let want = -0.3 * -0.4 + 1.5 - 1.5f64.powi(3) + 0.5 * (1.2f64 * 0.5).cos() + 0.2 + 0.1;
        assert_eq!(dx[0], -0.4);
        assert!((dx[1] - want).abs() < 1e-14);
        assert_eq!(Duffing::new(0.3, -1.0, 1.0, 0.5, 1.2, 0.0).unwrap_err().to_string(), "b: must be nonzero (the plant must be controllable)");
        assert_eq!(Duffing::new(-0.3, -1.0, 1.0, 0.5, 1.2, 1.0).unwrap_err().field, "delta");
    }
}
