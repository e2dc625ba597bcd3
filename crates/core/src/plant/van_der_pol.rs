//! The Van der Pol oscillator (van der Pol 1926): negative damping at small amplitude, positive
//! at large, and a stable limit cycle of amplitude close to 2 in between.

use super::{strings, Plant};
use crate::error::check;
use alloc::{boxed::Box, string::String, vec::Vec};

/// x'' - mu (1 - x^2) x' + x = b u + d; state x = [x, x']. Defaults: mu = 1, b = 1. The
/// unforced oscillator has an unstable equilibrium at the origin and a limit cycle whose
/// amplitude tends to 2 as mu -> 0 (2.01 at mu = 1).
#[derive(Clone, Debug, PartialEq)]
pub struct VanDerPol {
    /// The nonlinear damping mu (>= 0).
    pub mu: f64,
    /// Input gain b (nonzero).
    pub b: f64,
}

impl Default for VanDerPol {
    fn default() -> Self {
        VanDerPol { mu: 1.0, b: 1.0 }
    }
}

impl VanDerPol {
    /// The divergence bound on both states.
    pub const DEFAULT_BOUND: f64 = 1e3;

    pub fn new(mu: f64, b: f64) -> crate::Result<Self> {
        check::finite("b", b)?;
        if b == 0.0 {
            return Err(crate::Error::new("b", "must be nonzero (the plant must be controllable)"));
        }
        Ok(VanDerPol { mu: check::non_negative("mu", mu)?, b })
    }
}

impl Plant for VanDerPol {
    fn dim(&self) -> usize {
        2
    }

    #[inline]
    fn derivative(&self, _t: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]) {
        let (p, v) = (x[0], x[1]);
        dx[0] = v;
        dx[1] = self.mu * (1.0 - p * p) * v - p + self.b * u + d;
    }

    fn state_names(&self) -> Vec<String> {
        strings(&["position", "velocity"])
    }
    /// A dimensionless oscillator.
    fn state_units(&self) -> Vec<String> {
        alloc::vec![String::new(); 2]
    }
    /// Position and velocity (companion form).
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

    #[test]
    fn derivative() {
        let p = VanDerPol { mu: 2.0, b: 0.5 };
        let mut dx = [0.0; 2];
        p.derivative(0.0, &[0.5, 1.0], 2.0, 0.1, &mut dx);
        assert_eq!(dx, [1.0, 2.0 * 0.75 * 1.0 - 0.5 + 1.0 + 0.1]);
        assert_eq!(VanDerPol::new(-1.0, 1.0).unwrap_err().field, "mu");
        assert_eq!(VanDerPol::new(1.0, 0.0).unwrap_err().field, "b");
    }
}
