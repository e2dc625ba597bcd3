//! Signals and the closed-loop simulation.

#[cfg(feature = "std")]
pub mod batch;
pub mod closed_loop;
#[cfg(feature = "std")]
pub mod ensemble;
pub mod lanes;
pub mod logs;
pub mod signal;

pub use closed_loop::{simulate, Actuator, ActuatorState, Sensor, SensorNoise, Settings, Status, TimeMode};
pub use logs::Logs;
pub use signal::Signal;
#[cfg(feature = "std")]
pub use batch::{simulate_batch, simulate_batch_metrics, simulate_batch_thinned, simulate_batch_with_metrics, Job};
#[cfg(feature = "std")]
pub use ensemble::simulate_jobs;
