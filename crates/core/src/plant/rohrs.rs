//! Rohrs' example (Rohrs, Valavani, Athans & Stein, IEEE TAC 1985): a first-order nominal plant
//! 2/(s + 1) in series with unmodelled, well-damped second-order dynamics 229/(s^2 + 30 s + 229),
//! the plant on which the pure gradient adaptive laws drift and burst.

use super::{strings, Plant};
use crate::error::check;
use alloc::{boxed::Box, string::String, vec::Vec};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// y = k / (s + a) * w0^2 / (s^2 + c1 s + w0^2) u, realised as
///
/// y' = -a y + k v + d,  v'' = w0^2 (u - v) - c1 v'
///
/// with state x = [y, v, v'] (v the output of the unmodelled dynamics) and d a disturbance added
/// to y'. With `unmodelled` false the second-order part is the identity (v = u) and the state is
/// x = \[y\]: the nominal plant the adaptive design assumes. Defaults: Rohrs' a = 1, k = 2,
/// c1 = 30, w0^2 = 229 (poles -1 and -15 +- 2j, DC gain k / a = 2). The classic reference is
/// r(t) = 0.3 + 1.85 sin(16.1 t) ([`reference`](Rohrs::reference)), whose frequency lies where
/// the unmodelled dynamics' phase lag is large.
#[derive(Clone, Debug, PartialEq)]
pub struct Rohrs {
    /// The nominal pole a (1/s, > 0: a stable nominal plant).
    pub a: f64,
    /// The nominal high-frequency gain k (1/s, nonzero).
    pub k: f64,
    /// The unmodelled dynamics' damping coefficient c1 (1/s, > 0).
    pub c1: f64,
    /// The unmodelled dynamics' squared natural frequency w0^2 (1/s^2, > 0).
    pub w0_sq: f64,
    /// Whether the unmodelled dynamics are in the plant.
    pub unmodelled: bool,
}

impl Default for Rohrs {
    fn default() -> Self {
        Rohrs { a: 1.0, k: 2.0, c1: 30.0, w0_sq: 229.0, unmodelled: true }
    }
}

impl Rohrs {
    /// The constant part of Rohrs' reference.
    pub const R0: f64 = 0.3;
    /// The amplitude of its sinusoid.
    pub const R_AMPLITUDE: f64 = 1.85;
    /// Its angular frequency (rad/s).
    pub const R_OMEGA: f64 = 16.1;
    /// The divergence bound on every state: a guard far above any bounded run.
    pub const DEFAULT_BOUND: f64 = 1e6;

    pub fn new(a: f64, k: f64, c1: f64, w0_sq: f64, unmodelled: bool) -> crate::Result<Self> {
        check::positive("a", a)?;
        check::finite("k", k)?;
        if k == 0.0 {
            return Err(crate::Error::new("k", "must be nonzero (the plant must be controllable)"));
        }
        Ok(Rohrs { a, k, c1: check::positive("c1", c1)?, w0_sq: check::positive("w0_sq", w0_sq)?, unmodelled })
    }

    /// Rohrs' reference r(t) = 0.3 + 1.85 sin(16.1 t).
    pub fn reference(t: f64) -> f64 {
        Self::R0 + Self::R_AMPLITUDE * (Self::R_OMEGA * t).sin()
    }

    /// The DC gain of the whole plant, k / a (the unmodelled part has unit DC gain).
    pub fn dc_gain(&self) -> f64 {
        self.k / self.a
    }
}

impl Plant for Rohrs {
    fn dim(&self) -> usize {
        if self.unmodelled { 3 } else { 1 }
    }

    #[inline]
    fn derivative(&self, _t: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]) {
        if self.unmodelled {
            dx[0] = -self.a * x[0] + self.k * x[1] + d;
            dx[1] = x[2];
            dx[2] = self.w0_sq * (u - x[1]) - self.c1 * x[2];
        } else {
            dx[0] = -self.a * x[0] + self.k * u + d;
        }
    }

    /// x = \[y, v, v'\], or \[y\] for the nominal plant.
    fn state_names(&self) -> Vec<String> {
        let all = strings(&["y", "unmodelled v", "unmodelled v rate"]);
        all[..self.dim()].to_vec()
    }
    /// A mathematical model: no units.
    fn state_units(&self) -> Vec<String> {
        alloc::vec![String::new(); self.dim()]
    }
    /// y only: the design sees a first-order plant (n = 1).
    fn tracked_states(&self) -> Vec<usize> {
        alloc::vec![0]
    }
    /// |x_i| <= [`DEFAULT_BOUND`](Rohrs::DEFAULT_BOUND): a burst large enough to end the run.
    fn default_bounds(&self) -> Vec<(usize, f64)> {
        (0..self.dim()).map(|i| (i, Self::DEFAULT_BOUND)).collect()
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
    fn derivative_and_nominal_plant() {
        let p = Rohrs::default();
        let mut dx = [0.0; 3];
        p.derivative(0.0, &[0.5, 0.2, -1.0], 0.7, 0.1, &mut dx);
        assert_eq!(dx, [-0.5 + 0.4 + 0.1, -1.0, 229.0 * 0.5 + 30.0]);
        let n = Rohrs { unmodelled: false, ..Rohrs::default() };
        let mut dx = [0.0];
        n.derivative(0.0, &[0.5], 0.7, 0.0, &mut dx);
        assert_eq!(dx, [-0.5 + 1.4]);
        assert_eq!((p.dim(), n.dim(), p.dc_gain()), (3, 1, 2.0));
        assert_eq!(n.state_names(), ["y"]);
        assert_eq!(p.tracked_states(), [0]);
        assert!((Rohrs::reference(0.0) - 0.3).abs() < 1e-15);
    }

    #[test]
    fn validation() {
        assert_eq!(Rohrs::new(1.0, 0.0, 30.0, 229.0, true).unwrap_err().to_string(), "k: must be nonzero (the plant must be controllable)");
        assert_eq!(Rohrs::new(-1.0, 2.0, 30.0, 229.0, true).unwrap_err().to_string(), "a: must be > 0, got -1");
        assert_eq!(Rohrs::new(1.0, 2.0, 30.0, 0.0, true).unwrap_err().field, "w0_sq");
    }
}
