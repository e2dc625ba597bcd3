//! PID with back-calculation anti-windup.

use super::need_errors;
use crate::control::{Controller, StepInput};
use crate::error::check;
use crate::Error;
use alloc::{format, vec::Vec};

/// u = sat(-(kp e1 + I + kd e2)), I' = ki e1 + (v - sat(v)) / tt, v = -(kp e1 + I + kd e2),
/// sat clipping at +-u_max.
///
/// The derivative term uses the measured tracked derivative e2 (the loop's second tracking
/// error), not a numerical derivative, so kd > 0 needs two tracked states. Anti-windup is
/// back-calculation (Astrom & Hagglund): while the output is clipped, the integral is driven
/// back at rate 1/tt. u_max should be the actuator's saturation (infinite disables it). The
/// integral I is exposed as the controller's single parameter, so that the continuous time mode
/// integrates it with the plant and the sampled-data mode steps it by forward Euler.
#[derive(Clone, Debug)]
pub struct Pid {
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
    pub u_max: f64,
    pub tt: f64,
    integral: [f64; 1],
}

impl Pid {
    pub fn new(kp: f64, ki: f64, kd: f64, u_max: f64, tt: f64) -> crate::Result<Self> {
        if !(u_max > 0.0) {
            return Err(Error::new("u_max", format!("must be > 0 (inf for no limit), got {u_max}")));
        }
        Ok(Pid {
            kp: check::non_negative("kp", kp)?,
            ki: check::non_negative("ki", ki)?,
            kd: check::non_negative("kd", kd)?,
            u_max,
            tt: check::positive("tt", tt)?,
            integral: [0.0],
        })
    }

    /// The integral term I.
    pub fn integral(&self) -> f64 {
        self.integral[0]
    }

    #[inline]
    fn law(&self, e: &[f64]) -> crate::Result<(f64, f64)> {
        need_errors("pid", e, if self.kd > 0.0 { 2 } else { 1 })?;
        let e2 = if self.kd > 0.0 { e[1] } else { 0.0 };
        let v = -(self.kp * e[0] + self.integral[0] + self.kd * e2);
        let u = v.clamp(-self.u_max, self.u_max);
        let rate = self.ki * e[0] + (v - u) / self.tt;
        Ok((u, rate))
    }
}

impl Controller for Pid {
    fn params(&self) -> &[f64] {
        &self.integral
    }
    fn params_mut(&mut self) -> &mut [f64] {
        &mut self.integral
    }
    fn evaluate(&mut self, input: &StepInput<'_>, theta_dot: &mut [f64]) -> crate::Result<f64> {
        let (u, rate) = self.law(input.e)?;
        theta_dot[0] = rate;
        Ok(u)
    }
    fn step(&mut self, input: &StepInput<'_>, ts: f64) -> crate::Result<f64> {
        let (u, rate) = self.law(input.e)?;
        self.integral[0] += ts * rate;
        Ok(u)
    }
    fn reset(&mut self) {
        self.integral[0] = 0.0;
    }
    /// The integral is unconstrained (anti-windup acts through its rate).
    fn constrain(&self, _theta: &mut [f64]) {}
    fn check_continuous(&self) -> crate::Result<()> {
        Ok(())
    }
    /// The integral is the parameter: no state beyond it.
    fn state(&self) -> Vec<f64> {
        Vec::new()
    }
    fn set_state(&mut self, state: &[f64]) -> crate::Result<()> {
        super::no_state(state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inp<'a>(e: &'a [f64]) -> StepInput<'a> {
        StepInput { t: 0.0, y: &[0.0, 0.0], reference: &[0.0, 0.0, 0.0], e }
    }

    #[test]
    fn law_and_anti_windup() {
        let mut c = Pid::new(10.0, 5.0, 2.0, f64::INFINITY, 1.0).unwrap();
        let u = c.step(&inp(&[0.1, -0.2]), 0.01).unwrap();
        assert!((u - -(1.0 - 0.4)).abs() < 1e-15);
        assert!((c.integral() - 0.01 * 5.0 * 0.1).abs() < 1e-15);

        // a constant error against a clipped output: without anti-windup the integral would grow
        // as ki e t = 50 over 100 s; with back-calculation it settles where (v - sat v)/tt = -ki e.
        let mut c = Pid::new(10.0, 5.0, 0.0, 2.0, 0.1).unwrap();
        for _ in 0..10_000 {
            let u = c.step(&inp(&[1.0]), 0.01).unwrap();
            assert!(u.abs() <= 2.0);
        }
        // v = -(10 + I) and (v + 2)/tt = -5  =>  v = -2.5, I = -7.5
        assert!((c.integral() - -7.5).abs() < 1e-6, "{}", c.integral());
        c.reset();
        assert_eq!(c.integral(), 0.0);
    }

    #[test]
    fn errors() {
        assert_eq!(Pid::new(-1.0, 0.0, 0.0, 1.0, 1.0).unwrap_err().to_string(), "kp: must be >= 0, got -1");
        assert_eq!(Pid::new(1.0, 0.0, 0.0, 0.0, 1.0).unwrap_err().to_string(), "u_max: must be > 0 (inf for no limit), got 0");
        assert_eq!(Pid::new(1.0, 0.0, 0.0, 1.0, 0.0).unwrap_err().to_string(), "tt: must be > 0, got 0");
        let mut c = Pid::new(1.0, 0.0, 1.0, 1.0, 1.0).unwrap();
        assert_eq!(c.step(&inp(&[0.1]), 0.01).unwrap_err().to_string(), "pid: needs 2 tracked states, the loop gives 1");
    }
}
