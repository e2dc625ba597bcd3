//! Inverted pendulum on a cart, reduced to the pole's angle, eq. (24) (Wang 1994 form).

use super::{strings, Friction, Plant};
use alloc::{boxed::Box, string::String, vec::Vec};
use crate::error::check;
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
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

    #[inline(always)]
    fn derivative(&self, _t: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]) {
        let (x1, x2) = (x[0], x[1]);
        // the constants' reciprocals and products depend on no state: they stay off the chain of
        // dependent operations that links one RK4 stage to the next (and the loop computes them
        // once), so that the chain holds a single division (13-20 cycles, a product 4)
        let inv_m = 1.0 / (self.mc + self.mp);
        let mpl = self.mp * self.l;
        let (a, inv_mpl, l43) = (mpl * inv_m, 1.0 / mpl, 4.0 / 3.0 * self.l);
        let (s, c) = x1.sin_cos();
        let (tau, z_rate) = Friction::eval_opt(&self.friction, x2, x, 2);
        let num = self.g * s - a * x2 * x2 * c * s - tau * inv_mpl + c * inv_m * u;
        dx[0] = x2;
        dx[1] = num / (l43 - a * c * c) + d;
        if dx.len() > 2 {
            dx[2] = z_rate;
        }
    }

    /// x = [angle, angular velocity], then the hinge's bristle state of a LuGre friction.
    fn state_names(&self) -> Vec<String> {
        let (mut names, mut units) = (strings(&["angle", "angular velocity"]), Vec::new());
        super::friction_states(&[(&self.friction, "hinge ", "rad")], &mut names, &mut units);
        names
    }
    fn state_units(&self) -> Vec<String> {
        let (mut names, mut units) = (Vec::new(), strings(&["rad", "rad/s"]));
        super::friction_states(&[(&self.friction, "hinge ", "rad")], &mut names, &mut units);
        units
    }
    /// The force on the cart.
    fn input_name(&self) -> String {
        String::from("u")
    }
    fn input_unit(&self) -> String {
        String::from("N")
    }
    /// The angle and its rate (eq. 24 is second order in the angle).
    fn tracked_states(&self) -> Vec<usize> {
        alloc::vec![0, 1]
    }
    /// |angle| <= pi/2: beyond, the pole has fallen below the horizontal and the input gain
    /// b(x1) of eq. (24) has changed sign.
    fn default_bounds(&self) -> Vec<(usize, f64)> {
        alloc::vec![(0, core::f64::consts::FRAC_PI_2)]
    }
    /// None: within its bound of pi/2 wrapping the angle would change nothing.
    fn wrapped_states(&self) -> Vec<usize> {
        Vec::new()
    }
    fn as_any(&self) -> Option<&dyn core::any::Any> {
        Some(self)
    }
    fn without_friction(&self) -> Box<dyn Plant> {
        Box::new(Pendulum { friction: None, ..self.clone() })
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

    /// The facts the configuration layer declares for the pendulum.
    #[test]
    fn facts() {
        use crate::plant::{LuGreFriction, StribeckFriction};
        let p = Pendulum::default();
        assert_eq!(p.state_names(), ["angle", "angular velocity"]);
        assert_eq!(p.state_units(), ["rad", "rad/s"]);
        assert_eq!((p.input_name().as_str(), p.input_unit().as_str()), ("u", "N"));
        assert_eq!(p.tracked_states(), [0, 1]);
        assert_eq!(p.default_bounds(), [(0, core::f64::consts::PI / 2.0)]);
        assert!(p.wrapped_states().is_empty());
        let lugre = Pendulum { friction: Some(LuGreFriction::new(StribeckFriction::new(0.5, 0.2, 0.3, 0.05).unwrap(), 1e3, 1.0).unwrap().into()), ..Pendulum::default() };
        assert_eq!(lugre.state_names(), ["angle", "angular velocity", "hinge bristle z"]);
        assert_eq!(lugre.state_units(), ["rad", "rad/s", "rad"]);
        assert_eq!(lugre.without_friction().dim(), 2);
        // the frictionless copy has the same dynamics without the friction torque
        let f = Pendulum { friction: Some(StribeckFriction::new(0.5, 0.2, 0.3, 0.05).unwrap().into()), ..Pendulum::default() };
        let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
        f.without_friction().derivative(0.0, &[0.1, 0.5], 2.0, 0.0, &mut a);
        Pendulum::default().derivative(0.0, &[0.1, 0.5], 2.0, 0.0, &mut b);
        assert_eq!(a, b);
    }

}
