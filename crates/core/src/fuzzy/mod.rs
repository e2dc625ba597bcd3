//! Fuzzy logic systems (Section 3): membership functions, norms, fuzzification, rule bases,
//! engines and defuzzifiers.
//!
//! [`GridFls`] is the fast zero-order system of eq. (11)-(13) on grid partitions, the one the
//! adaptive controller uses: at most 2^p rules fire, so its cost does not grow with the rule count.
//! [`Engine`] is the general system (Mamdani, Larsen, Takagi-Sugeno, Tsukamoto, hybrid) with
//! fuzzylite's semantics, read from MATLAB .fis and fuzzylite .fll files by the Python layer.

pub mod bridge;
pub mod defuzzifier;
pub mod engine;
pub mod exact;
pub mod fallback;
pub mod function;
pub mod fuzzification;
pub mod grid;
pub mod hedge;
pub mod norm;
pub mod partition;
pub mod rule;
pub mod sampled;
pub mod term;

pub use defuzzifier::Defuzzifier;
pub use fallback::NoRuleFired;
pub use engine::{Activation, Engine, EngineSpec, InputSpec, OutputSpec, RuleBlockSpec, TermSpec, Workspace};
pub use fuzzification::Fuzzifier;
pub use grid::GridFls;
pub use hedge::Hedge;
pub use norm::{SNorm, TNorm};
pub use partition::TriangularPartition;
pub use term::Term;
