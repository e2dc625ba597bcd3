//! Magnetic levitation of a steel ball under an electromagnet: open-loop unstable, with an input
//! gain that depends on the state (the magnet's pull falls with the square of the gap).

use super::{strings, Plant};
use crate::error::check;
use alloc::{boxed::Box, string::String, vec::Vec};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// m x'' = m g - c u / x^2 + m d: x the gap between magnet and ball (m, positive downwards), u
/// the coil current squared (A^2: the force is c i^2 / x^2, affine in i^2), d an acceleration
/// added to x''. State x = [gap, velocity]. The input gain b(x) = -c / (m x^2) is negative and
/// grows as the ball nears the magnet; the equilibrium at gap x0 holds with u0 = m g x0^2 / c
/// and is a saddle, eigenvalues +-sqrt(2 g / x0). The magnet only attracts: an experiment
/// keeps u >= 0 with the actuator's saturation. Defaults: m = 0.05 kg, c = 2.5e-5 N m^2/A^2,
/// g = 9.81 m/s^2 (u0 = 1.962 A^2 at x0 = 1 cm).
#[derive(Clone, Debug, PartialEq)]
pub struct Maglev {
    /// Ball mass m (kg).
    pub m: f64,
    /// Magnet constant c (N m^2 / A^2).
    pub c: f64,
    /// Gravitational acceleration g (m/s^2).
    pub g: f64,
    /// The largest gap (m): the divergence bound on the gap (the ball has dropped off).
    pub gap_max: f64,
}

impl Default for Maglev {
    fn default() -> Self {
        Maglev { m: 0.05, c: 2.5e-5, g: 9.81, gap_max: 0.05 }
    }
}

impl Maglev {
    /// The divergence bound on the velocity (m/s): a ball this fast has hit the magnet.
    pub const VELOCITY_BOUND: f64 = 100.0;

    pub fn new(m: f64, c: f64, g: f64, gap_max: f64) -> crate::Result<Self> {
        Ok(Maglev { m: check::positive("m", m)?, c: check::positive("c", c)?, g: check::non_negative("g", g)?, gap_max: check::positive("gap_max", gap_max)? })
    }

    /// The input gain b(x) = -c / (m x^2) at gap `x`.
    pub fn input_gain(&self, x: f64) -> f64 {
        -self.c / (self.m * x * x)
    }

    /// The input u0 = m g x0^2 / c that holds the ball at gap `x0`.
    pub fn equilibrium_input(&self, x0: f64) -> f64 {
        self.m * self.g * x0 * x0 / self.c
    }
}

impl Plant for Maglev {
    fn dim(&self) -> usize {
        2
    }

    #[inline]
    fn derivative(&self, _t: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]) {
        let gap = x[0];
        dx[0] = x[1];
        dx[1] = self.g - self.c * u / (self.m * gap * gap) + d;
    }

    fn state_names(&self) -> Vec<String> {
        strings(&["gap", "velocity"])
    }
    fn state_units(&self) -> Vec<String> {
        strings(&["m", "m/s"])
    }
    /// The coil current squared.
    fn input_name(&self) -> String {
        String::from("current squared")
    }
    fn input_unit(&self) -> String {
        String::from("A^2")
    }
    /// Gap and velocity (companion form with b(x) = -c / (m x^2)).
    fn tracked_states(&self) -> Vec<usize> {
        alloc::vec![0, 1]
    }
    /// |gap| <= gap_max (beyond, the ball has dropped off; a gap through 0 has hit the magnet,
    /// where the velocity bound ends the run) and |velocity| <= [`VELOCITY_BOUND`](Maglev::VELOCITY_BOUND).
    fn default_bounds(&self) -> Vec<(usize, f64)> {
        alloc::vec![(0, self.gap_max), (1, Self::VELOCITY_BOUND)]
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
    fn equilibrium_and_gain() {
        let p = Maglev::default();
        let u0 = p.equilibrium_input(0.01);
        assert!((u0 - 1.962).abs() < 1e-12);
        let mut dx = [0.0; 2];
        p.derivative(0.0, &[0.01, 0.0], u0, 0.0, &mut dx);
        assert!(dx[1].abs() < 1e-12);
        p.derivative(0.0, &[0.02, 0.3], 1.0, 0.5, &mut dx);
        assert_eq!(dx[0], 0.3);
        assert!((dx[1] - (9.81 + p.input_gain(0.02) + 0.5)).abs() < 1e-12);
        assert_eq!(Maglev::new(0.0, 1.0, 9.81, 0.05).unwrap_err().field, "m");
    }
}
