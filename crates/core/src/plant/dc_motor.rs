//! A permanent-magnet DC motor driving an inertial load against friction, gravity and a
//! constant load torque.

use super::{strings, Friction, Plant};
use alloc::{boxed::Box, string::String, vec::Vec};
use crate::error::check;
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// DC motor with load, u the armature voltage (V), d a load-torque disturbance (N m):
///
/// J omega' = Kt i - b omega - tau_f(omega) - m g l sin(angle) - tau_load - d
/// La i' = u - R i - Ke omega        (La > 0: state [angle, omega, i])
/// i = (u - Ke omega) / R             (La = 0: state [angle, omega], current in quasi-steady state)
///
/// J is the inertia of rotor plus load (kg m^2), b the viscous coefficient (N m s), tau_f the
/// friction (N m against rad/s), m g l the gravity moment of an unbalanced load (N m, 0 for a
/// balanced one), tau_load a constant load torque. A LuGre friction appends its bristle state.
#[derive(Clone, Debug, PartialEq)]
pub struct DcMotor {
    pub j: f64,
    pub b: f64,
    /// Torque constant Kt (N m / A).
    pub kt: f64,
    /// Back-EMF constant Ke (V s / rad).
    pub ke: f64,
    /// Armature resistance R (ohm).
    pub r: f64,
    /// Armature inductance La (H); 0 drops the current state.
    pub la: f64,
    /// Gravity moment of the load m g l (N m).
    pub mgl: f64,
    /// Constant load torque (N m).
    pub load_torque: f64,
    pub friction: Option<Friction>,
}

impl Default for DcMotor {
    /// A small servo: J = 0.01 kg m^2, b = 0.001 N m s, Kt = Ke = 0.05, R = 1 ohm, La = 0.5 mH,
    /// no gravity moment or load torque, no friction.
    fn default() -> Self {
        DcMotor { j: 0.01, b: 0.001, kt: 0.05, ke: 0.05, r: 1.0, la: 5e-4, mgl: 0.0, load_torque: 0.0, friction: None }
    }
}

impl DcMotor {
    #[allow(clippy::too_many_arguments)]
    pub fn new(j: f64, b: f64, kt: f64, ke: f64, r: f64, la: f64, mgl: f64, load_torque: f64, friction: Option<Friction>) -> crate::Result<Self> {
        Ok(DcMotor {
            j: check::positive("j", j)?,
            b: check::non_negative("b", b)?,
            kt: check::positive("kt", kt)?,
            ke: check::non_negative("ke", ke)?,
            r: check::positive("r", r)?,
            la: check::non_negative("la", la)?,
            mgl: check::finite("mgl", mgl)?,
            load_torque: check::finite("load_torque", load_torque)?,
            friction,
        })
    }

    /// State names and units.
    fn labels(&self) -> (Vec<String>, Vec<String>) {
        let (mut names, mut units) = (strings(&["angle", "speed"]), strings(&["rad", "rad/s"]));
        if self.la > 0.0 {
            names.push(String::from("current"));
            units.push(String::from("A"));
        }
        super::friction_states(&[(&self.friction, "", "rad")], &mut names, &mut units);
        (names, units)
    }

    fn electrical_states(&self) -> usize {
        if self.la > 0.0 { 1 } else { 0 }
    }
}

impl Plant for DcMotor {
    fn dim(&self) -> usize {
        2 + self.electrical_states() + self.friction.as_ref().map_or(0, Friction::states)
    }

    #[inline]
    fn derivative(&self, _t: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]) {
        let (angle, omega) = (x[0], x[1]);
        let zi = 2 + self.electrical_states();
        let (tau_f, z_rate) = Friction::eval_opt(&self.friction, omega, x, zi);
        let i = if self.la > 0.0 { x[2] } else { (u - self.ke * omega) / self.r };
        dx[0] = omega;
        dx[1] = (self.kt * i - self.b * omega - tau_f - self.mgl * angle.sin() - self.load_torque - d) / self.j;
        if self.la > 0.0 {
            dx[2] = (u - self.r * i - self.ke * omega) / self.la;
        }
        if dx.len() > zi {
            dx[zi] = z_rate;
        }
    }

    /// x = [angle, speed], the current when La > 0, then the bristle state of a LuGre friction.
    fn state_names(&self) -> Vec<String> {
        self.labels().0
    }
    fn state_units(&self) -> Vec<String> {
        self.labels().1
    }
    /// The armature voltage.
    fn input_name(&self) -> String {
        String::from("voltage")
    }
    fn input_unit(&self) -> String {
        String::from("V")
    }
    /// The shaft angle and speed.
    fn tracked_states(&self) -> Vec<usize> {
        alloc::vec![0, 1]
    }
    /// None: the shaft may turn any number of times.
    fn default_bounds(&self) -> Vec<(usize, f64)> {
        Vec::new()
    }
    /// None: the angle is a position over many turns, not a pose.
    fn wrapped_states(&self) -> Vec<usize> {
        Vec::new()
    }
    /// The friction model removed; the viscous coefficient b is the motor's damping and stays.
    fn as_any(&self) -> Option<&dyn core::any::Any> {
        Some(self)
    }
    fn without_friction(&self) -> Box<dyn Plant> {
        Box::new(DcMotor { friction: None, ..self.clone() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::{LuGreFriction, StribeckFriction};

    #[test]
    fn steady_speed_and_current() {
        // constant voltage, no friction, no load: omega_ss = Kt u / (b R + Kt Ke)
        let m = DcMotor::default();
        let mut x = [0.0; 3];
        let mut dx = [0.0; 3];
        let h = 1e-4;
        for _ in 0..400_000 {
            m.derivative(0.0, &x, 2.0, 0.0, &mut dx);
            for k in 0..3 {
                x[k] += h * dx[k];
            }
        }
        let w = m.kt * 2.0 / (m.b * m.r + m.kt * m.ke);
        assert!((x[1] - w).abs() < 1e-3 * w, "{} vs {w}", x[1]);
        assert!((x[2] - (2.0 - m.ke * w) / m.r).abs() < 1e-4);
    }

    #[test]
    fn reduced_model_and_dims() {
        let f = StribeckFriction::new(0.01, 0.0, 0.005, 0.1).unwrap();
        let m = DcMotor { la: 0.0, friction: Some(f.into()), mgl: 0.2, load_torque: 0.01, ..DcMotor::default() };
        assert_eq!(m.dim(), 2);
        let mut dx = [0.0; 2];
        m.derivative(0.0, &[0.5, 1.0], 3.0, 0.02, &mut dx);
        let i = (3.0 - 0.05) / 1.0;
        let want = (0.05 * i - 0.001 - f.force(1.0) - 0.2 * 0.5f64.sin() - 0.01 - 0.02) / 0.01;
        assert!((dx[1] - want).abs() < 1e-12);
        let l = LuGreFriction::new(f, 100.0, 0.0).unwrap();
        assert_eq!(DcMotor { friction: Some(l.into()), ..DcMotor::default() }.dim(), 4);
        assert_eq!(DcMotor::new(0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, None).unwrap_err().to_string(), "j: must be > 0, got 0");
        assert_eq!(DcMotor::new(1.0, 0.0, 1.0, 1.0, 1.0, -1.0, 0.0, 0.0, None).unwrap_err().to_string(), "la: must be >= 0, got -1");
    }

    /// The facts the configuration layer declares for the DC motor.
    #[test]
    fn facts() {
        let m = DcMotor::default();
        assert_eq!(m.state_names(), ["angle", "speed", "current"]);
        assert_eq!(m.state_units(), ["rad", "rad/s", "A"]);
        assert_eq!((m.input_name().as_str(), m.input_unit().as_str()), ("voltage", "V"));
        assert_eq!(m.tracked_states(), [0, 1]);
        assert!(m.default_bounds().is_empty() && m.wrapped_states().is_empty());
        let quasi = DcMotor { la: 0.0, ..DcMotor::default() };
        assert_eq!(quasi.state_names(), ["angle", "speed"]);
        assert_eq!(quasi.state_units(), ["rad", "rad/s"]);
        let lugre = DcMotor { friction: Some(LuGreFriction::new(StribeckFriction::new(0.5, 0.2, 0.3, 0.05).unwrap(), 1e3, 1.0).unwrap().into()), ..DcMotor::default() };
        assert_eq!(lugre.state_names(), ["angle", "speed", "current", "bristle z"]);
        assert_eq!(lugre.state_units().len(), lugre.dim());
        assert_eq!(lugre.without_friction().dim(), 3);
    }

}
