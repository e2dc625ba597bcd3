//! Signals and the closed-loop simulation.

#[cfg(feature = "std")]
pub mod batch;
pub mod closed_loop;
pub mod signal;

pub use closed_loop::{simulate, Actuator, ActuatorState, Logs, Sensor, SensorNoise, Settings, Status, TimeMode};
pub use signal::Signal;
#[cfg(feature = "std")]
pub use batch::{simulate_batch, simulate_batch_metrics, simulate_batch_with_metrics, Job};
