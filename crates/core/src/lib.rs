//! adaptfuzz-core: every per-step numeric of adaptfuzz.
//!
//! Fuzzy systems ([`fuzzy`]), adaptive controllers ([`control`]), plants ([`plant`]) and the
//! sampled-data simulation loop ([`sim`]). Equation numbers refer to Chaoui & Gualous,
//! "Adaptive Fuzzy Logic Control for a Class of Unknown Nonlinear Dynamic Systems with
//! Guaranteed Stability".
//!
//! The crate is `no_std` + `alloc` without the default `std` feature; allocation happens in
//! constructors and when a simulation sets up its logs, never inside a control step.
// The unit tests link the standard library whatever the features (they print, read the
// conformance files and run proptest); the library itself is no_std without "std".
#![cfg_attr(all(not(feature = "std"), not(test)), no_std)]
// `!(a < b)` is how the checks reject NaN together with a wrong order, on purpose.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// The numerics index several parallel arrays with one loop variable, in the order of the
// formulas (and of their floating-point operations).
#![allow(clippy::needless_range_loop)]

extern crate alloc;

pub mod control;
pub mod error;
pub mod fuzzy;
pub mod metrics;
pub mod plant;
pub mod sim;

pub use error::Error;

/// Result type of fallible constructors and evaluations.
pub type Result<T> = core::result::Result<T, Error>;
