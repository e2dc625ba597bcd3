//! Fuzzy logic systems (Section 3): membership functions, norms, fuzzification, rule bases,
//! engines and defuzzifiers.
//!
//! [`GridFls`] is the fast zero-order system of eq. (11)-(13) on grid partitions, the one the
//! adaptive controller uses: at most 2^p rules fire, so its cost does not grow with the rule count.

pub mod grid;
pub mod norm;
pub mod partition;

pub use grid::GridFls;
pub use norm::{SNorm, TNorm};
pub use partition::TriangularPartition;
