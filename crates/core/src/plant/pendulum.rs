//! Inverted pendulum on a cart, reduced to the pole's angle, eq. (24) (Wang 1994 form).

use super::{Friction, Plant};
use crate::error::check;
#[cfg(not(feature = "std"))]
use num_traits::Float;

/// Inverted pendulum, eq. (24); state x = [angle x1 (rad, 0 upright), angular velocity x2 (rad/s)],
/// u the force on the cart (N), d an angular acceleration (rad/s^2) added to x2':
///
/// x2' = (g sin x1 - mp L x2^2 cos x1 sin x1 / (mc + mp) - tau / (mp L)) / (L (4/3 - mp cos^2 x1 / (mc + mp)))
///       + cos x1 / (mc + mp) / (L (4/3 - mp cos^2 x1 / (mc + mp))) u + d
///
/// with tau the hinge friction torque (eq. 25 at the hinge's angular velocity x2), entering as in
/// Barto, Sutton & Anderson's cart-pole. L is the half-length of the pole. Table 2 defaults.
/// A dynamic (LuGre) hinge friction appends its bristle state: x = [x1, x2, z].
#[derive(Clone, Debug, PartialEq)]
pub struct Pendulum {
    /// Cart mass mc (kg).
    pub mc: f64,
    /// Pole mass mp (kg).
    pub mp: f64,
    /// Pole half-length L (m).
    pub l: f64,
    /// Gravitational acceleration g (m/s^2).
    pub g: f64,
    /// Hinge friction (torque in N m against angular velocity in rad/s); None for none.
    pub friction: Option<Friction>,
}

impl Default for Pendulum {
    /// Table 2 without friction: mc = 1 kg, mp = 0.1 kg, L = 0.5 m, g = 9.8 m/s^2.
    fn default() -> Self {
        Pendulum { mc: 1.0, mp: 0.1, l: 0.5, g: 9.8, friction: None }
    }
}

impl Pendulum {
    pub fn new(mc: f64, mp: f64, l: f64, g: f64, friction: Option<Friction>) -> crate::Result<Self> {
        Ok(Pendulum {
            mc: check::positive("mc", mc)?,
            mp: check::positive("mp", mp)?,
            l: check::positive("l", l)?,
            g: check::non_negative("g", g)?,
            friction,
        })
    }

    /// The control gain of eq. (24), b(x1) = cos x1 / (mc + mp) / (L (4/3 - mp cos^2 x1 / (mc + mp))).
    pub fn input_gain(&self, x1: f64) -> f64 {
        let m = self.mc + self.mp;
        let c = x1.cos();
        c / m / (self.l * (4.0 / 3.0 - self.mp * c * c / m))
    }
}

impl Plant for Pendulum {
    fn dim(&self) -> usize {
        2 + self.friction.as_ref().map_or(0, Friction::states)
    }

    #[inline]
    fn derivative(&self, _t: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]) {
        let (x1, x2) = (x[0], x[1]);
        let m = self.mc + self.mp;
        let (s, c) = x1.sin_cos();
        let den = self.l * (4.0 / 3.0 - self.mp * c * c / m);
        let (tau, z_rate) = Friction::eval_opt(&self.friction, x2, x, 2);
        let num = self.g * s - self.mp * self.l * x2 * x2 * c * s / m - tau / (self.mp * self.l);
        dx[0] = x2;
        dx[1] = num / den + c / m / den * u + d;
        if dx.len() > 2 {
            dx[2] = z_rate;
        }
    }

}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation_names_the_field() {
        let e = Pendulum::new(1.0, -1.0, 0.5, 9.8, None).unwrap_err();
        assert_eq!(e.to_string(), "mp: must be > 0, got -1");
    }

    #[test]
    fn upright_equilibrium() {
        let p = Pendulum::default();
        let mut dx = [0.0; 2];
        p.derivative(0.0, &[0.0, 0.0], 0.0, 0.0, &mut dx);
        assert_eq!(dx, [0.0, 0.0]);
        p.derivative(0.0, &[0.0, 0.0], 1.0, 0.0, &mut dx);
        assert!((dx[1] - p.input_gain(0.0)).abs() < 1e-15);
    }
}
