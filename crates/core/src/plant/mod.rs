//! Plant models. A plant is a state-space system x' = f(t, x, u, d) with a scalar control u and
//! a scalar disturbance d whose entry point each model documents.

pub mod cartpole;
pub mod companion;
pub mod dc_motor;
pub mod friction;
pub mod pendulum;

pub use cartpole::CartPole;
pub use companion::{CompanionPlant, Nonlinearity};
pub use dc_motor::DcMotor;
pub use friction::{Friction, LuGreFriction, StribeckFriction, TanhFriction};
pub use pendulum::Pendulum;

use alloc::boxed::Box;

/// A continuous-time plant driven by one control input.
pub trait Plant: Send + Sync + PlantClone {
    /// State dimension.
    fn dim(&self) -> usize;
    /// x' at (t, x, u, d) into `dx` (length [`dim`](Self::dim)). Never allocates.
    fn derivative(&self, t: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]);
}

/// A boxed copy of a plant, so that a simulation can own its plant while the caller keeps one;
/// implemented for every `Clone` plant.
pub trait PlantClone {
    fn box_clone(&self) -> Box<dyn Plant>;
}

impl<T: Plant + Clone + 'static> PlantClone for T {
    fn box_clone(&self) -> Box<dyn Plant> {
        Box::new(self.clone())
    }
}
