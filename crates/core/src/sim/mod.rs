//! Signals and the closed-loop simulation.

pub mod closed_loop;
pub mod signal;

pub use closed_loop::{simulate, Actuator, Logs, Sensor, Settings, Status, TimeMode};
pub use signal::Signal;
