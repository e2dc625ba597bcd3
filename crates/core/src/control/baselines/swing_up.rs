//! Energy-based swing-up of the cart-pole (Astrom & Furuta, "Swinging up a pendulum by energy
//! control", Automatica 2000), switching to a balancing controller near upright.

use super::{wrap_angle, MAX_STATES};
use crate::control::{Controller, StepInput};
use crate::error::check;
use crate::plant::{CartPole, Plant};
use crate::Error;
use alloc::{boxed::Box, format, vec::Vec};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// Swing-up by energy control, then balance.
///
/// Swing phase: with E = (1/2)(4/3) mp L^2 theta'^2 + mp g L (cos theta - 1) the pole's energy
/// (0 upright at rest), the pole obeys (4/3) L theta'' = g sin theta + a cos theta for a cart
/// acceleration a, so E' = mp L a theta' cos theta. The law asks for
///
/// a = sat_{a_max}(k_energy (0 - E) sgn(theta' cos theta)) - kx x - kv x'
///
/// (E' >= 0 from the first term while E < 0; sgn(0) = +1 so that the law leaves hanging rest, where
/// theta' = 0), clipped again to +-a_max; the cart-centring terms keep the cart on the track. The
/// force that produces a is obtained by inverting the `model`'s (nominal cart-pole's) cart
/// equation x'' = alpha(y) + beta(y) u at the measured state.
///
/// Switch rule: the controller hands over to `balance` when the wrapped angle |theta| falls below
/// `switch_angle`, and takes over again (swing phase) if it exceeds `release_angle` (>=
/// `switch_angle`, a hysteresis that prevents chattering between the two). The balancing
/// controller sees the measurement with the angle (state 2) wrapped into (-pi, pi] and the first
/// tracking error wrapped too: the loop must track states [2, 3] (angle, angular velocity) with a
/// zero reference. Its adaptive parameters (if any) adapt only while it balances.
pub struct SwingUp {
    model: CartPole,
    k_energy: f64,
    a_max: f64,
    kx: f64,
    kv: f64,
    switch_angle: f64,
    release_angle: f64,
    balance: Box<dyn Controller>,
    balancing: bool,
    last_energy: f64,
}

impl Clone for SwingUp {
    fn clone(&self) -> Self {
        SwingUp {
            model: self.model.clone(),
            k_energy: self.k_energy,
            a_max: self.a_max,
            kx: self.kx,
            kv: self.kv,
            switch_angle: self.switch_angle,
            release_angle: self.release_angle,
            balance: self.balance.box_clone(),
            balancing: self.balancing,
            last_energy: self.last_energy,
        }
    }
}

impl SwingUp {
    #[allow(clippy::too_many_arguments)]
    pub fn new(model: CartPole, k_energy: f64, a_max: f64, kx: f64, kv: f64, switch_angle: f64, release_angle: f64, balance: Box<dyn Controller>) -> crate::Result<Self> {
        if model.dim() > MAX_STATES {
            return Err(Error::new("model", format!("at most {MAX_STATES} states, got {}", model.dim())));
        }
        let switch_angle = check::positive("switch_angle", switch_angle)?;
        if !(release_angle >= switch_angle && release_angle.is_finite()) {
            return Err(Error::new("release_angle", format!("must be >= switch_angle ({switch_angle}), got {release_angle}")));
        }
        Ok(SwingUp {
            model,
            k_energy: check::positive("k_energy", k_energy)?,
            a_max: check::positive("a_max", a_max)?,
            kx: check::non_negative("kx", kx)?,
            kv: check::non_negative("kv", kv)?,
            switch_angle,
            release_angle,
            balance,
            balancing: false,
            last_energy: 0.0,
        })
    }

    /// Whether the balancing controller acted at the last evaluation.
    pub fn balancing(&self) -> bool {
        self.balancing
    }

    pub fn balance(&self) -> &dyn Controller {
        &*self.balance
    }

    /// Check the input is a cart-pole state and update the phase from its measured angle.
    fn enter(&mut self, input: &StepInput<'_>) -> crate::Result<()> {
        if input.y.len() < 4 {
            return Err(Error::new("swing-up", format!("needs a cart-pole state, got {} values", input.y.len())));
        }
        self.update_phase(input.y[2]);
        Ok(())
    }

    /// Call `f` with the input the balancing controller sees (angles wrapped, see `wrapped`).
    fn with_wrapped<R>(input: &StepInput<'_>, f: impl FnOnce(&StepInput<'_>) -> crate::Result<R>) -> crate::Result<R> {
        let (mut y, mut e) = ([0.0; MAX_STATES], [0.0; MAX_STATES]);
        let (ny, ne) = Self::wrapped(input, &mut y, &mut e)?;
        f(&StepInput { t: input.t, y: &y[..ny], reference: input.reference, e: &e[..ne] })
    }

    /// Update the phase from the measured angle.
    fn update_phase(&mut self, theta: f64) {
        let a = wrap_angle(theta).abs();
        if self.balancing {
            if a > self.release_angle {
                self.balancing = false;
            }
        } else if a < self.switch_angle {
            self.balancing = true;
        }
    }

    /// The swing-phase force at the measured state.
    fn swing(&mut self, t: f64, y: &[f64]) -> crate::Result<f64> {
        let nx = self.model.dim();
        if y.len() != nx {
            return Err(Error::new("model", format!("has {nx} states, the plant {}", y.len())));
        }
        let (x, v, th, om) = (y[0], y[1], y[2], y[3]);
        let e = self.model.pole_energy(th, om);
        self.last_energy = e;
        let w = om * th.cos();
        let sgn = if w < 0.0 { -1.0 } else { 1.0 };
        let a = (self.k_energy * (-e) * sgn).clamp(-self.a_max, self.a_max) - self.kx * x - self.kv * v;
        let a = a.clamp(-self.a_max, self.a_max);
        let mut dx = [0.0; MAX_STATES];
        self.model.derivative(t, y, 0.0, 0.0, &mut dx[..nx]);
        let alpha = dx[1];
        self.model.derivative(t, y, 1.0, 0.0, &mut dx[..nx]);
        let beta = dx[1] - alpha;
        Ok((a - alpha) / beta)
    }

    /// The balancer's view: angle and first error wrapped.
    fn wrapped<'a>(input: &StepInput<'_>, y: &'a mut [f64; MAX_STATES], e: &'a mut [f64; MAX_STATES]) -> crate::Result<(usize, usize)> {
        let (ny, ne) = (input.y.len(), input.e.len());
        if ny > MAX_STATES || ne > MAX_STATES || ny < 4 || ne == 0 {
            return Err(Error::new("swing-up", format!("needs a cart-pole state (4 to {MAX_STATES} values) and the tracked angle, got {ny} states and {ne} errors")));
        }
        y[..ny].copy_from_slice(input.y);
        y[2] = wrap_angle(y[2]);
        e[..ne].copy_from_slice(input.e);
        e[0] = wrap_angle(e[0]);
        Ok((ny, ne))
    }
}

impl Controller for SwingUp {
    fn params(&self) -> &[f64] {
        self.balance.params()
    }
    fn params_mut(&mut self) -> &mut [f64] {
        self.balance.params_mut()
    }
    fn evaluate(&mut self, input: &StepInput<'_>, theta_dot: &mut [f64]) -> crate::Result<f64> {
        self.enter(input)?;
        if self.balancing {
            let balance = &mut self.balance;
            Self::with_wrapped(input, |w| balance.evaluate(w, theta_dot))
        } else {
            theta_dot.iter_mut().for_each(|v| *v = 0.0);
            self.swing(input.t, input.y)
        }
    }
    fn step(&mut self, input: &StepInput<'_>, ts: f64) -> crate::Result<f64> {
        self.enter(input)?;
        if self.balancing {
            let balance = &mut self.balance;
            Self::with_wrapped(input, |w| balance.step(w, ts))
        } else {
            self.swing(input.t, input.y)
        }
    }
    fn e1(&self) -> f64 {
        if self.balancing { self.balance.e1() } else { 0.0 }
    }
    /// While swinging: the energy deficit -E (J); while balancing: the balancer's monitor.
    fn lyapunov(&self) -> f64 {
        if self.balancing { self.balance.lyapunov() } else { -self.last_energy }
    }
    fn constrain(&self, theta: &mut [f64]) {
        self.balance.constrain(theta);
    }
    fn check_continuous(&self) -> crate::Result<()> {
        self.balance.check_continuous()
    }
    fn reset(&mut self) {
        self.balance.reset();
        self.balancing = false;
        self.last_energy = 0.0;
    }
    /// The phase (1 balancing, 0 swinging: the hysteresis between the switch and release angles
    /// depends on it), then the balancing controller's state.
    fn state(&self) -> Vec<f64> {
        let mut s = alloc::vec![if self.balancing { 1.0 } else { 0.0 }];
        s.extend(self.balance.state());
        s
    }
    fn set_state(&mut self, state: &[f64]) -> crate::Result<()> {
        let phase = match state.first() {
            Some(&p) if p == 0.0 || p == 1.0 => p == 1.0,
            Some(&p) => return Err(Error::new("state", format!("element 0 (the phase) must be 0 or 1, got {p}"))),
            None => return Err(Error::new("state", "must hold the phase, then the balancing controller's state")),
        };
        self.balance.set_state(&state[1..])?;
        self.balancing = phase;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::baselines::Lqr;
    use crate::plant::StribeckFriction;
    use crate::sim::{simulate, Actuator, Sensor, Settings, Signal};
    use alloc::vec;
    use core::f64::consts::PI;

    /// LQR on the upright linearisation of the default cart-pole (scipy solve_continuous_are,
    /// Q = diag(1, 1, 10, 1), R = 0.1; see python/adaptfuzz design code).
    pub(crate) const K_UPRIGHT: [f64; 4] = [-3.16227766, -5.91549435, 49.50716842, 12.84439629];

    const P: [f64; 6] = [30.0, 6.0, 3.0, 3.0, 0.5, 0.8];

    fn run(hinge: Option<StribeckFriction>, wheel: Option<StribeckFriction>) -> (crate::sim::Logs, crate::sim::Status) {
        let plant = CartPole { hinge_friction: hinge.map(Into::into), wheel_friction: wheel.map(Into::into), ..CartPole::default() };
        let balance = Lqr::new(K_UPRIGHT.to_vec(), vec![0.0; 4], vec![2], 0.0, vec![]).unwrap();
        let mut c = SwingUp::new(plant.clone(), P[0], P[1], P[2], P[3], P[4], P[5], Box::new(balance)).unwrap();
        let mut s = Settings::new(0.01, 10, 15.0, vec![2, 3]).unwrap();
        s.bounds = plant.bounds();
        let act = Actuator::new(20.0, f64::INFINITY, 0).unwrap();
        simulate(&plant, &mut c, &Signal::Constant(0.0), &Signal::Constant(0.0), &[0.0, 0.0, PI, 0.0], &s, &Sensor::default(), &act).unwrap()
    }

    #[test]
    fn swings_up_and_holds() {
        let f = StribeckFriction::new(0.1, 0.1, 0.05, 0.05).unwrap();
        let h = StribeckFriction::new(0.002, 0.002, 0.001, 0.1).unwrap();
        for (hinge, wheel) in [(None, None), (Some(h), Some(f))] {
            let (logs, status) = run(hinge, wheel);
            std::println!("{status:?}");
            assert_eq!(status, crate::sim::Status::Ok);
            let rows = logs.rows;
            // the last instant with |angle| >= 0.05: the angle is held below 0.05 rad after it
            let last_out = (0..rows).rev().find(|&k| wrap_angle(logs.x[k * 4 + 2]).abs() >= 0.05).unwrap();
            let t_hold = logs.t[last_out + 1];
            let cart = (0..rows).map(|k| logs.x[k * 4].abs()).fold(0.0, f64::max);
            let umax = logs.u_cmd.iter().fold(0.0f64, |a, u| a.max(u.abs()));
            std::println!("|angle| < 0.05 from t = {t_hold} s to 15 s; max |x| {cart} m; max |u_cmd| {umax} N");
            assert!(t_hold <= 10.0, "held only from {t_hold} s");
            assert!(cart < 2.4 && umax <= 20.0);
            assert!(c_balancing(&logs));
        }
    }

    fn c_balancing(logs: &crate::sim::Logs) -> bool {
        // the final rows are the balancer's: near upright, at rest
        let k = logs.rows - 1;
        wrap_angle(logs.x[k * 4 + 2]).abs() < 0.05 && logs.x[k * 4 + 3].abs() < 0.1
    }

    #[test]
    fn errors() {
        let b = Box::new(Lqr::pd(1.0, 1.0).unwrap());
        let e = SwingUp::new(CartPole::default(), 1.0, 1.0, 0.0, 0.0, 0.5, 0.4, b.clone()).err().unwrap();
        assert_eq!(e.to_string(), "release_angle: must be >= switch_angle (0.5), got 0.4");
        let e = SwingUp::new(CartPole::default(), 0.0, 1.0, 0.0, 0.0, 0.5, 0.5, b).err().unwrap();
        assert_eq!(e.to_string(), "k_energy: must be > 0, got 0");
    }
}
