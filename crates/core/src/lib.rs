//! adaptfuzz-core: every per-step numeric of adaptfuzz.
//!
//! Fuzzy systems ([`fuzzy`]), adaptive controllers ([`control`]), plants ([`plant`]) and the
//! sampled-data simulation loop ([`sim`]). Equation numbers refer to Chaoui & Gualous,
//! "Adaptive Fuzzy Logic Control for a Class of Unknown Nonlinear Dynamic Systems with
//! Guaranteed Stability".
//!
//! The crate is `no_std` + `alloc` without the default `std` feature; allocation happens in
//! constructors and when a simulation sets up its logs, never inside a control step.
#![cfg_attr(not(feature = "std"), no_std)]

extern crate alloc;

pub mod control;
pub mod error;
pub mod fuzzy;
pub mod plant;
pub mod sim;

pub use error::Error;

/// Result type of fallible constructors and evaluations.
pub type Result<T> = core::result::Result<T, Error>;
