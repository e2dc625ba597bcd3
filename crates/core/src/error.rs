//! Errors raised by constructors and evaluations. Each names the offending field so that the
//! configuration layer can prefix where in a file it came from ("plant.mp: must be > 0, got -1").

use alloc::string::{String, ToString};
use core::fmt;

/// A validation or evaluation error: the field (parameter name) and what is wrong with it.
#[derive(Debug, Clone, PartialEq)]
pub struct Error {
    /// Parameter name as the constructor spells it (empty when no single field is to blame).
    pub field: String,
    /// What is wrong, with the offending value.
    pub message: String,
}

impl Error {
    pub fn new(field: &str, message: impl ToString) -> Self {
        Error { field: field.to_string(), message: message.to_string() }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.field.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.field, self.message)
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for Error {}

/// Check helpers shared by every constructor.
pub mod check {
    use super::Error;
    use alloc::format;

    pub fn finite(field: &str, v: f64) -> crate::Result<f64> {
        if v.is_finite() { Ok(v) } else { Err(Error::new(field, format!("must be finite, got {v}"))) }
    }
    pub fn positive(field: &str, v: f64) -> crate::Result<f64> {
        if v.is_finite() && v > 0.0 { Ok(v) } else { Err(Error::new(field, format!("must be > 0, got {v}"))) }
    }
    pub fn non_negative(field: &str, v: f64) -> crate::Result<f64> {
        if v.is_finite() && v >= 0.0 { Ok(v) } else { Err(Error::new(field, format!("must be >= 0, got {v}"))) }
    }
    pub fn all_finite(field: &str, v: &[f64]) -> crate::Result<()> {
        match v.iter().position(|x| !x.is_finite()) {
            None => Ok(()),
            Some(i) => Err(Error::new(field, format!("element {i} must be finite, got {}", v[i]))),
        }
    }
    /// A length check with a word on what the length must match.
    pub fn len_of(field: &str, got: usize, n: usize, why: &str) -> crate::Result<()> {
        if got == n { Ok(()) } else { Err(Error::new(field, format!("must have {n} elements ({why}), got {got}"))) }
    }
    pub fn len(field: &str, v: &[f64], n: usize) -> crate::Result<()> {
        if v.len() == n { Ok(()) } else { Err(Error::new(field, format!("must have {n} elements, got {}", v.len()))) }
    }
}
