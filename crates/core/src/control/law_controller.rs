//! The [`Controller`](super::Controller) methods that a controller built on the shared
//! [`AdaptiveLaw`](super::AdaptiveLaw) hands to its law, written once for the literature's
//! controllers (each holds its law in a field `law`).

/// Theta-hat and the monitors of the field `law`: `params`, `params_mut`, `e1`, `lyapunov`.
macro_rules! law_accessors {
    () => {
        fn params(&self) -> &[f64] {
            self.law.theta()
        }
        fn params_mut(&mut self) -> &mut [f64] {
            self.law.theta_mut()
        }
        fn e1(&self) -> f64 {
            self.law.e1()
        }
        fn lyapunov(&self) -> f64 {
            self.law.lyapunov()
        }
    };
}

/// The whole [`Controller`](super::Controller) of a type whose
/// `output(&mut self, &StepInput) -> Result<(u, E1)>` fills its dense regressor `psi`: the
/// law's rate or step on that regressor, and the law's constraint, check, reset and state.
macro_rules! law_controller {
    ($t:ty) => {
        impl Controller for $t {
            $crate::control::law_controller::law_accessors!();
            fn evaluate(&mut self, input: &StepInput<'_>, theta_dot: &mut [f64]) -> crate::Result<f64> {
                let (u, e1) = self.output(input)?;
                self.law.rate(Regressor::Dense(&self.psi), e1, theta_dot);
                Ok(u)
            }
            fn step(&mut self, input: &StepInput<'_>, ts: f64) -> crate::Result<f64> {
                let (u, e1) = self.output(input)?;
                self.law.step(Regressor::Dense(&self.psi), e1, ts);
                Ok(u)
            }
            fn regressor(&self) -> &[f64] {
                &self.psi
            }
            fn constrain(&self, theta: &mut [f64]) {
                self.law.constrain(theta);
            }
            fn check_continuous(&self) -> crate::Result<()> {
                self.law.check_continuous()
            }
            fn reset(&mut self) {
                self.law.reset();
            }
            fn state(&self) -> Vec<f64> {
                self.law.state()
            }
            fn set_state(&mut self, state: &[f64]) -> crate::Result<()> {
                self.law.set_state(state)
            }
        }
    };
}

pub(crate) use {law_accessors, law_controller};
