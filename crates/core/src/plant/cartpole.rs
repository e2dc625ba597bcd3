//! The 4-state cart-pole with friction at the wheels and the hinge, and track limits.

use super::{strings, Friction, Plant};
use crate::error::check;
use crate::Error;
use alloc::{boxed::Box, format, string::String, vec::Vec};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// Cart-pole: a cart of mass mc on a straight track, pushed by the force u (N), carrying a
/// uniform pole of mass mp and half-length L on a hinge.
///
/// State x = [cart position (m), cart velocity (m/s), pole angle theta (rad), angular velocity
/// (rad/s)], then the bristle state of each LuGre model (wheels first, then hinge). theta = 0 is
/// upright, pi hanging; theta grows counter-clockwise, so that a positive force raises theta'' as
/// in eq. (24): with the cart states dropped this is exactly [`Pendulum`](super::Pendulum).
/// (Gymnasium's CartPole measures the angle clockwise: theta_gym = -theta.)
///
/// With M = mc + mp, F_w the wheel friction force (at the cart velocity) and tau the hinge torque
/// (at the angular velocity), as in Barto, Sutton & Anderson (1983):
///
/// tmp = (u - F_w - mp L theta'^2 sin theta) / M
/// theta'' = (g sin theta + cos theta tmp - tau / (mp L)) / (L (4/3 - mp cos^2 theta / M)) + d
/// x'' = tmp + mp L theta''_0 cos theta / M,  theta''_0 = theta'' without d
///
/// The disturbance d is an angular acceleration (rad/s^2) on the pole, as in eq. (24).
#[derive(Clone, Debug, PartialEq)]
pub struct CartPole {
    /// Cart mass mc (kg).
    pub mc: f64,
    /// Pole mass mp (kg).
    pub mp: f64,
    /// Pole half-length L (m).
    pub l: f64,
    /// Gravitational acceleration g (m/s^2).
    pub g: f64,
    /// Friction at the wheels (force in N against cart velocity in m/s).
    pub wheel_friction: Option<Friction>,
    /// Friction at the hinge (torque in N m against angular velocity in rad/s).
    pub hinge_friction: Option<Friction>,
    /// Half-length of the track (m): the run stops when |cart position| exceeds it (infinite:
    /// no track limit). See [`bounds`](Self::bounds).
    pub track: f64,
}

impl Default for CartPole {
    /// Table 2 masses and length, no friction, a track of +-2.4 m (Gymnasium's).
    fn default() -> Self {
        CartPole { mc: 1.0, mp: 0.1, l: 0.5, g: 9.8, wheel_friction: None, hinge_friction: None, track: 2.4 }
    }
}

impl CartPole {
    pub fn new(mc: f64, mp: f64, l: f64, g: f64, wheel_friction: Option<Friction>, hinge_friction: Option<Friction>, track: f64) -> crate::Result<Self> {
        if !(track > 0.0) {
            return Err(Error::new("track", format!("must be > 0 (or inf for no limit), got {track}")));
        }
        Ok(CartPole {
            mc: check::positive("mc", mc)?,
            mp: check::positive("mp", mp)?,
            l: check::positive("l", l)?,
            g: check::non_negative("g", g)?,
            wheel_friction,
            hinge_friction,
            track,
        })
    }

    /// Divergence bounds for the loop's settings: the track limit on the cart position (state 0).
    pub fn bounds(&self) -> Vec<(usize, f64)> {
        if self.track.is_finite() {
            alloc::vec![(0, self.track)]
        } else {
            Vec::new()
        }
    }

    /// State names and units. The bristle states are labelled in metres, wheel and hinge alike.
    fn labels(&self) -> (Vec<String>, Vec<String>) {
        let mut names = strings(&["cart position", "cart velocity", "angle", "angular velocity"]);
        let mut units = strings(&["m", "m/s", "rad", "rad/s"]);
        super::friction_states(&[(&self.wheel_friction, "wheel ", "m"), (&self.hinge_friction, "hinge ", "m")], &mut names, &mut units);
        (names, units)
    }

    fn wheel_states(&self) -> usize {
        self.wheel_friction.as_ref().map_or(0, Friction::states)
    }

    /// The pole's mechanical energy relative to upright rest, with the cart held still:
    /// E = 1/2 (4/3) mp L^2 theta'^2 + mp g L (cos theta - 1) (0 upright at rest, -2 mp g L hanging).
    pub fn pole_energy(&self, theta: f64, omega: f64) -> f64 {
        let m = self.mp;
        0.5 * (4.0 / 3.0) * m * self.l * self.l * omega * omega + m * self.g * self.l * (theta.cos() - 1.0)
    }
}

impl Plant for CartPole {
    fn dim(&self) -> usize {
        4 + self.wheel_states() + self.hinge_friction.as_ref().map_or(0, Friction::states)
    }

    #[inline]
    fn derivative(&self, _t: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]) {
        let (v, th, om) = (x[1], x[2], x[3]);
        let zw = 4;
        let zh = 4 + self.wheel_states();
        let (fw, zw_rate) = Friction::eval_opt(&self.wheel_friction, v, x, zw);
        let (tau, zh_rate) = Friction::eval_opt(&self.hinge_friction, om, x, zh);
        let m = self.mc + self.mp;
        let ml = self.mp * self.l;
        let (s, c) = th.sin_cos();
        let tmp = (u - fw - ml * om * om * s) / m;
        let den = self.l * (4.0 / 3.0 - self.mp * c * c / m);
        let thdd = (self.g * s + c * tmp - tau / ml) / den;
        dx[0] = v;
        dx[1] = tmp + ml * thdd * c / m;
        dx[2] = om;
        dx[3] = thdd + d;
        if zw < zh {
            dx[zw] = zw_rate;
        }
        if dx.len() > zh {
            dx[zh] = zh_rate;
        }
    }

    /// x = [cart position, cart velocity, angle, angular velocity], then the bristle states of
    /// LuGre frictions (wheels, then hinge).
    fn state_names(&self) -> Vec<String> {
        self.labels().0
    }
    fn state_units(&self) -> Vec<String> {
        self.labels().1
    }
    /// The force on the cart.
    fn input_name(&self) -> String {
        String::from("u")
    }
    fn input_unit(&self) -> String {
        String::from("N")
    }
    /// The pole's angle and its rate (the cart states are left to a balancing baseline).
    fn tracked_states(&self) -> Vec<usize> {
        alloc::vec![2, 3]
    }
    /// The track limit on the cart position (see [`CartPole::bounds`]).
    fn default_bounds(&self) -> Vec<(usize, f64)> {
        self.bounds()
    }
    /// The pole's angle: hanging is pi, and a full turn is the same pose.
    fn wrapped_states(&self) -> Vec<usize> {
        alloc::vec![2]
    }
    fn as_any(&self) -> Option<&dyn core::any::Any> {
        Some(self)
    }
    fn without_friction(&self) -> Box<dyn Plant> {
        Box::new(CartPole { wheel_friction: None, hinge_friction: None, ..self.clone() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::{LuGreFriction, Pendulum, StribeckFriction};

    /// Gymnasium's CartPole (classic_control/cartpole.py), written out independently, in its
    /// own angle convention (clockwise): returns (x'', theta_gym'').
    fn gym(x_dot: f64, th: f64, th_dot: f64, force: f64) -> (f64, f64) {
        let _ = x_dot;
        let (gravity, masscart, masspole, length) = (9.8, 1.0, 0.1, 0.5);
        let total_mass = masspole + masscart;
        let polemass_length = masspole * length;
        let costheta = th.cos();
        let sintheta = th.sin();
        let temp = (force + polemass_length * th_dot * th_dot * sintheta) / total_mass;
        let thetaacc = (gravity * sintheta - costheta * temp) / (length * (4.0 / 3.0 - masspole * costheta * costheta / total_mass));
        let xacc = temp - polemass_length * thetaacc * costheta / total_mass;
        (xacc, thetaacc)
    }

    #[test]
    fn matches_gymnasium_without_friction() {
        let p = CartPole::default();
        let mut dx = [0.0; 4];
        let mut worst = 0.0f64;
        for i in 0..200 {
            let f = i as f64;
            let x = [(f * 0.37).sin(), (f * 1.3).cos() * 2.0, (f * 0.71).sin() * 3.5, (f * 0.53).cos() * 4.0];
            let u = (f * 0.29).sin() * 10.0;
            p.derivative(0.0, &x, u, 0.0, &mut dx);
            let (xacc, thacc_gym) = gym(x[1], -x[2], -x[3], u);
            worst = worst.max((dx[1] - xacc).abs()).max((dx[3] + thacc_gym).abs());
            assert_eq!(dx[0], x[1]);
            assert_eq!(dx[2], x[3]);
        }
        assert!(worst <= 1e-12, "worst {worst}");
    }

    #[test]
    fn angle_subsystem_is_eq_24() {
        let h = StribeckFriction::new(0.02, 0.01, 0.01, 0.1).unwrap();
        let cp = CartPole { hinge_friction: Some(h.into()), ..CartPole::default() };
        let pe = Pendulum::new(1.0, 0.1, 0.5, 9.8, Some(h.into())).unwrap();
        let (mut a, mut b) = ([0.0; 4], [0.0; 2]);
        for i in 0..50 {
            let f = i as f64;
            let (th, om, u, d) = ((f * 0.7).sin() * 1.5, (f * 0.3).cos() * 2.0, (f * 0.9).sin() * 5.0, 0.1 * f.cos());
            cp.derivative(0.0, &[0.3, -0.2, th, om], u, d, &mut a);
            pe.derivative(0.0, &[th, om], u, d, &mut b);
            assert!((a[3] - b[1]).abs() < 1e-12);
        }
    }

    #[test]
    fn wheel_friction_opposes_cart_motion_and_enters_with_u() {
        let w = StribeckFriction::new(0.5, 0.2, 0.3, 0.05).unwrap();
        let cp = CartPole { wheel_friction: Some(w.into()), ..CartPole::default() };
        let free = CartPole::default();
        let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
        let x = [0.0, 0.8, 0.2, -0.3];
        cp.derivative(0.0, &x, 1.0, 0.0, &mut a);
        free.derivative(0.0, &x, 1.0 - w.force(0.8), 0.0, &mut b);
        assert!((a[1] - b[1]).abs() < 1e-14 && (a[3] - b[3]).abs() < 1e-14);
        // at rest with the pole upright and no force: sign(0) = 0, nothing moves
        cp.derivative(0.0, &[0.0; 4], 0.0, 0.0, &mut a);
        assert_eq!(a, [0.0; 4]);
    }

    #[test]
    fn lugre_states_are_appended_and_energy_is_conserved_without_friction() {
        let s = StribeckFriction::new(0.5, 0.2, 0.3, 0.05).unwrap();
        let l = LuGreFriction::new(s, 1e3, 1.0).unwrap();
        let cp = CartPole { wheel_friction: Some(l.into()), hinge_friction: Some(l.into()), ..CartPole::default() };
        assert_eq!(cp.dim(), 6);
        let mut dx = [0.0; 6];
        cp.derivative(0.0, &[0.0, 0.5, 0.1, 0.2, 0.0, 0.0], 0.0, 0.0, &mut dx);
        assert!((dx[4] - 0.5).abs() < 1e-15 && (dx[5] - 0.2).abs() < 1e-15);
        let hinge_only = CartPole { hinge_friction: Some(l.into()), ..CartPole::default() };
        assert_eq!(hinge_only.dim(), 5);

        // Total energy of the frictionless cart-pole is conserved (checks the model's physics):
        // T = 1/2 M v^2 - mp L v omega cos(theta) + 1/2 (4/3) mp L^2 omega^2, V = mp g L cos(theta).
        let p = CartPole::default();
        let energy = |x: &[f64; 4]| {
            let m = p.mc + p.mp;
            0.5 * m * x[1] * x[1] - p.mp * p.l * x[1] * x[3] * x[2].cos() + 0.5 * (4.0 / 3.0) * p.mp * p.l * p.l * x[3] * x[3]
                + p.mp * p.g * p.l * x[2].cos()
        };
        let mut x = [0.0, 0.3, 2.0, 1.0];
        let e0 = energy(&x);
        let h = 1e-4;
        let (mut k1, mut k2, mut k3, mut k4, mut xs) = ([0.0; 4], [0.0; 4], [0.0; 4], [0.0; 4], [0.0; 4]);
        for _ in 0..20000 {
            p.derivative(0.0, &x, 0.0, 0.0, &mut k1);
            for i in 0..4 { xs[i] = x[i] + 0.5 * h * k1[i]; }
            p.derivative(0.0, &xs, 0.0, 0.0, &mut k2);
            for i in 0..4 { xs[i] = x[i] + 0.5 * h * k2[i]; }
            p.derivative(0.0, &xs, 0.0, 0.0, &mut k3);
            for i in 0..4 { xs[i] = x[i] + h * k3[i]; }
            p.derivative(0.0, &xs, 0.0, 0.0, &mut k4);
            for i in 0..4 { x[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]); }
        }
        assert!((energy(&x) - e0).abs() < 1e-9, "drift {}", energy(&x) - e0);
    }

    #[test]
    fn validation_and_bounds() {
        assert_eq!(CartPole::new(1.0, 0.1, 0.5, 9.8, None, None, 0.0).unwrap_err().to_string(), "track: must be > 0 (or inf for no limit), got 0");
        assert_eq!(CartPole::new(0.0, 0.1, 0.5, 9.8, None, None, 1.0).unwrap_err().to_string(), "mc: must be > 0, got 0");
        assert_eq!(CartPole::default().bounds(), alloc::vec![(0, 2.4)]);
        assert!(CartPole::new(1.0, 0.1, 0.5, 9.8, None, None, f64::INFINITY).unwrap().bounds().is_empty());
        let p = CartPole::default();
        assert!((p.pole_energy(core::f64::consts::PI, 0.0) + 2.0 * 0.1 * 9.8 * 0.5).abs() < 1e-15);
    }

    /// The facts the configuration layer declares for the cart-pole.
    #[test]
    fn facts() {
        let p = CartPole::default();
        assert_eq!(p.state_names(), ["cart position", "cart velocity", "angle", "angular velocity"]);
        assert_eq!(p.state_units(), ["m", "m/s", "rad", "rad/s"]);
        assert_eq!((p.input_name().as_str(), p.input_unit().as_str()), ("u", "N"));
        assert_eq!(p.tracked_states(), [2, 3]);
        assert_eq!(p.default_bounds(), [(0, 2.4)]);
        assert_eq!(p.wrapped_states(), [2]);
        let free = CartPole { track: f64::INFINITY, ..CartPole::default() };
        assert!(free.default_bounds().is_empty());
        let lugre = CartPole { wheel_friction: Some(LuGreFriction::new(StribeckFriction::new(0.5, 0.2, 0.3, 0.05).unwrap(), 1e3, 1.0).unwrap().into()), hinge_friction: Some(LuGreFriction::new(StribeckFriction::new(0.5, 0.2, 0.3, 0.05).unwrap(), 1e3, 1.0).unwrap().into()), ..CartPole::default() };
        assert_eq!(lugre.state_names()[4..], ["wheel bristle z", "hinge bristle z"]);
        assert_eq!(lugre.state_units()[4..], ["m", "m"]);
        assert_eq!(lugre.state_names().len(), lugre.dim());
        let hinge = CartPole { hinge_friction: Some(LuGreFriction::new(StribeckFriction::new(0.5, 0.2, 0.3, 0.05).unwrap(), 1e3, 1.0).unwrap().into()), ..CartPole::default() };
        assert_eq!(hinge.state_names()[4..], ["hinge bristle z"]);
        let nominal = lugre.without_friction();
        assert_eq!((nominal.dim(), nominal.default_bounds()), (4, alloc::vec![(0, 2.4)]));
    }

}
