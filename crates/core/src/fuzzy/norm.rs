//! Triangular norms (AND, rule activation) and conorms (OR, aggregation), eq. (10).
//!
//! Values that are not numbers follow pyfuzzylite (numpy's NaN-propagating minimum and
//! maximum): a NaN operand of Minimum or Maximum gives NaN, the bounded norms of opposite
//! infinities give NaN, and the drastic and nilpotent norms, defined by a comparison that NaN
//! fails, give their "otherwise" value: 0 for DrasticProduct and NilpotentMinimum of
//! (NaN, NaN), 1 for DrasticSum and NilpotentMaximum.
//!
//! `NormFunction` is fuzzylite's norm given as an expression of `a` and `b`
//! (`NormFunction max(a + b - 1, 0)`); it is a t-norm or an s-norm by where it is used, and
//! the checks of a norm (commutativity, the identity) are the author's to keep.

use super::function::Function;
use crate::Error;
use alloc::{format, string::String, sync::Arc};

/// numpy's minimum: NaN when either is NaN.
#[inline]
fn nmin(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() { f64::NAN } else { a.min(b) }
}

/// numpy's maximum: NaN when either is NaN.
#[inline]
fn nmax(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() { f64::NAN } else { a.max(b) }
}

/// A norm given as an expression of `a` and `b` (fuzzylite's NormFunction).
#[derive(Clone, Debug, PartialEq)]
pub struct NormFunction(Arc<Function>);

impl NormFunction {
    /// Parse `text` over the variables `a` and `b`; errors name the expression's fault.
    pub fn parse(text: &str) -> crate::Result<NormFunction> {
        Function::parse(text, &["a", "b"]).map(|f| NormFunction(Arc::new(f))).map_err(|e| Error::new("NormFunction", e.message))
    }

    #[inline]
    pub fn apply(&self, a: f64, b: f64) -> f64 {
        self.0.eval(f64::NAN, &[a, b])
    }

    pub fn text(&self) -> &str {
        self.0.text()
    }
}

/// "NormFunction <expression>" as a .fll file writes it: the expression, or None.
fn function_text(name: &str) -> Option<&str> {
    let t = name.trim_start();
    let head = t.get(..12)?;
    if head.eq_ignore_ascii_case("NormFunction") && t[12..].starts_with(char::is_whitespace) { Some(t[12..].trim()) } else { None }
}

/// A t-norm: the conjunction of rule antecedents.
#[derive(Clone, Debug, PartialEq)]
pub enum TNorm {
    Minimum,
    AlgebraicProduct,
    BoundedDifference,
    DrasticProduct,
    EinsteinProduct,
    HamacherProduct,
    NilpotentMinimum,
    /// An expression of `a` and `b`.
    Function(NormFunction),
}

/// A t-conorm (s-norm): the disjunction of antecedents and the aggregation of rule outputs.
#[derive(Clone, Debug, PartialEq)]
pub enum SNorm {
    Maximum,
    AlgebraicSum,
    BoundedSum,
    DrasticSum,
    EinsteinSum,
    HamacherSum,
    NilpotentMaximum,
    NormalizedSum,
    UnboundedSum,
    /// An expression of `a` and `b`.
    Function(NormFunction),
}

impl TNorm {
    /// Every t-norm, in declaration order.
    pub const ALL: [TNorm; 7] = [
        TNorm::Minimum,
        TNorm::AlgebraicProduct,
        TNorm::BoundedDifference,
        TNorm::DrasticProduct,
        TNorm::EinsteinProduct,
        TNorm::HamacherProduct,
        TNorm::NilpotentMinimum,
    ];

    #[inline]
    pub fn apply(&self, a: f64, b: f64) -> f64 {
        match self {
            TNorm::Minimum => nmin(a, b),
            TNorm::AlgebraicProduct => a * b,
            TNorm::BoundedDifference => nmax(a + b - 1.0, 0.0),
            TNorm::DrasticProduct => {
                if nmax(a, b) == 1.0 { nmin(a, b) } else { 0.0 }
            }
            TNorm::EinsteinProduct => (a * b) / (2.0 - (a + b - a * b)),
            TNorm::HamacherProduct => {
                if a + b == 0.0 { 0.0 } else { (a * b) / (a + b - a * b) }
            }
            TNorm::NilpotentMinimum => {
                if a + b > 1.0 { nmin(a, b) } else { 0.0 }
            }
            TNorm::Function(f) => f.apply(a, b),
        }
    }

    /// Name as used in configuration files ("minimum", "product", ...; "function" for a
    /// NormFunction, whose text is [`to_text`](Self::to_text)).
    pub fn name(&self) -> &'static str {
        match self {
            TNorm::Minimum => "minimum",
            TNorm::AlgebraicProduct => "product",
            TNorm::BoundedDifference => "bounded_difference",
            TNorm::DrasticProduct => "drastic_product",
            TNorm::EinsteinProduct => "einstein_product",
            TNorm::HamacherProduct => "hamacher_product",
            TNorm::NilpotentMinimum => "nilpotent_minimum",
            TNorm::Function(_) => "function",
        }
    }

    /// Parse a configuration name; "min" and "prod" are accepted for the two usual ones.
    pub fn parse(name: &str) -> crate::Result<TNorm> {
        match name {
            "min" => return Ok(TNorm::Minimum),
            "prod" | "algebraic_product" => return Ok(TNorm::AlgebraicProduct),
            _ => {}
        }
        TNorm::ALL.iter().find(|t| t.name() == name).cloned().ok_or_else(|| {
            Error::new("tnorm", format!("unknown t-norm {name:?}; expected one of {}", names(&TNorm::ALL.map(|t| t.name()))))
        })
    }
}

impl SNorm {
    pub const ALL: [SNorm; 9] = [
        SNorm::Maximum,
        SNorm::AlgebraicSum,
        SNorm::BoundedSum,
        SNorm::DrasticSum,
        SNorm::EinsteinSum,
        SNorm::HamacherSum,
        SNorm::NilpotentMaximum,
        SNorm::NormalizedSum,
        SNorm::UnboundedSum,
    ];

    #[inline]
    pub fn apply(&self, a: f64, b: f64) -> f64 {
        match self {
            SNorm::Maximum => nmax(a, b),
            SNorm::AlgebraicSum => a + b - a * b,
            SNorm::BoundedSum => nmin(a + b, 1.0),
            SNorm::DrasticSum => {
                if nmin(a, b) == 0.0 { nmax(a, b) } else { 1.0 }
            }
            SNorm::EinsteinSum => (a + b) / (1.0 + a * b),
            SNorm::HamacherSum => {
                if a * b == 1.0 { 1.0 } else { (a + b - 2.0 * a * b) / (1.0 - a * b) }
            }
            SNorm::NilpotentMaximum => {
                if a + b < 1.0 { nmax(a, b) } else { 1.0 }
            }
            // fuzzylite 7: (a + b) / max(1, a + b)
            SNorm::NormalizedSum => (a + b) / nmax(a + b, 1.0),
            SNorm::UnboundedSum => a + b,
            SNorm::Function(f) => f.apply(a, b),
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            SNorm::Maximum => "maximum",
            SNorm::AlgebraicSum => "algebraic_sum",
            SNorm::BoundedSum => "bounded_sum",
            SNorm::DrasticSum => "drastic_sum",
            SNorm::EinsteinSum => "einstein_sum",
            SNorm::HamacherSum => "hamacher_sum",
            SNorm::NilpotentMaximum => "nilpotent_maximum",
            SNorm::NormalizedSum => "normalized_sum",
            SNorm::UnboundedSum => "unbounded_sum",
            SNorm::Function(_) => "function",
        }
    }

    pub fn parse(name: &str) -> crate::Result<SNorm> {
        match name {
            "max" => return Ok(SNorm::Maximum),
            "sum" => return Ok(SNorm::AlgebraicSum),
            _ => {}
        }
        SNorm::ALL.iter().find(|t| t.name() == name).cloned().ok_or_else(|| {
            Error::new("snorm", format!("unknown s-norm {name:?}; expected one of {}", names(&SNorm::ALL.map(|t| t.name()))))
        })
    }
}

impl TNorm {
    /// fuzzylite's class name ("Minimum", "AlgebraicProduct", ...).
    pub fn fuzzylite_name(&self) -> &'static str {
        match self {
            TNorm::Function(_) => "NormFunction",
            TNorm::Minimum => "Minimum",
            TNorm::AlgebraicProduct => "AlgebraicProduct",
            TNorm::BoundedDifference => "BoundedDifference",
            TNorm::DrasticProduct => "DrasticProduct",
            TNorm::EinsteinProduct => "EinsteinProduct",
            TNorm::HamacherProduct => "HamacherProduct",
            TNorm::NilpotentMinimum => "NilpotentMinimum",
        }
    }

    /// From fuzzylite's class name (case-insensitive), a configuration name, or
    /// `"NormFunction <expression of a and b>"`.
    pub fn from_name(name: &str) -> crate::Result<TNorm> {
        if let Some(text) = function_text(name) {
            return NormFunction::parse(text).map(TNorm::Function);
        }
        TNorm::ALL.iter().find(|t| t.fuzzylite_name().eq_ignore_ascii_case(name)).cloned().map_or_else(|| TNorm::parse(name), Ok)
    }

    /// The text [`from_name`](Self::from_name) reads: the class name, or "NormFunction" and
    /// the expression.
    pub fn to_text(&self) -> String {
        match self {
            TNorm::Function(f) => format!("NormFunction {}", f.text()),
            t => String::from(t.fuzzylite_name()),
        }
    }
}

impl SNorm {
    /// fuzzylite's class name ("Maximum", "AlgebraicSum", ...).
    pub fn fuzzylite_name(&self) -> &'static str {
        match self {
            SNorm::Function(_) => "NormFunction",
            SNorm::Maximum => "Maximum",
            SNorm::AlgebraicSum => "AlgebraicSum",
            SNorm::BoundedSum => "BoundedSum",
            SNorm::DrasticSum => "DrasticSum",
            SNorm::EinsteinSum => "EinsteinSum",
            SNorm::HamacherSum => "HamacherSum",
            SNorm::NilpotentMaximum => "NilpotentMaximum",
            SNorm::NormalizedSum => "NormalizedSum",
            SNorm::UnboundedSum => "UnboundedSum",
        }
    }

    /// From fuzzylite's class name (case-insensitive), a configuration name, or
    /// `"NormFunction <expression of a and b>"`.
    pub fn from_name(name: &str) -> crate::Result<SNorm> {
        if let Some(text) = function_text(name) {
            return NormFunction::parse(text).map(SNorm::Function);
        }
        SNorm::ALL.iter().find(|t| t.fuzzylite_name().eq_ignore_ascii_case(name)).cloned().map_or_else(|| SNorm::parse(name), Ok)
    }

    /// The text [`from_name`](Self::from_name) reads.
    pub fn to_text(&self) -> String {
        match self {
            SNorm::Function(f) => format!("NormFunction {}", f.text()),
            s => String::from(s.fuzzylite_name()),
        }
    }
}

fn names(list: &[&str]) -> String {
    list.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec::Vec;
    use proptest::prelude::*;

    /// Every built-in norm and a NormFunction equal to one of them.
    fn tnorms() -> Vec<TNorm> {
        let mut v = TNorm::ALL.to_vec();
        v.push(TNorm::from_name("NormFunction max(a + b - 1, 0)").unwrap());
        v
    }
    fn snorms() -> Vec<SNorm> {
        let mut v = SNorm::ALL.to_vec();
        v.push(SNorm::from_name("NormFunction a + b - a * b").unwrap());
        v
    }

    #[test]
    fn not_a_number_and_infinities_as_fuzzylite() {
        let nan = f64::NAN;
        assert_eq!(TNorm::DrasticProduct.apply(nan, nan), 0.0);
        assert_eq!(TNorm::NilpotentMinimum.apply(nan, nan), 0.0);
        assert_eq!(SNorm::DrasticSum.apply(nan, nan), 1.0);
        assert_eq!(SNorm::NilpotentMaximum.apply(nan, nan), 1.0);
        // numpy's maximum(nan, 1) is nan, so max(a, b) == 1 fails
        assert_eq!(TNorm::DrasticProduct.apply(nan, 1.0), 0.0);
        assert_eq!(SNorm::DrasticSum.apply(nan, 0.0), 1.0);
        let (inf, ninf) = (f64::INFINITY, f64::NEG_INFINITY);
        assert!(SNorm::BoundedSum.apply(inf, ninf).is_nan());
        assert!(TNorm::BoundedDifference.apply(ninf, inf).is_nan());
        assert_eq!(SNorm::BoundedSum.apply(inf, inf), 1.0);
        assert_eq!(TNorm::BoundedDifference.apply(ninf, ninf), 0.0);
        for t in TNorm::ALL {
            if !matches!(t, TNorm::DrasticProduct | TNorm::NilpotentMinimum | TNorm::HamacherProduct) {
                assert!(t.apply(nan, 0.5).is_nan() && t.apply(0.5, nan).is_nan(), "{t:?}");
            }
        }
        for s in SNorm::ALL {
            if !matches!(s, SNorm::DrasticSum | SNorm::NilpotentMaximum | SNorm::HamacherSum) {
                assert!(s.apply(nan, 0.5).is_nan() && s.apply(0.5, nan).is_nan(), "{s:?}");
            }
        }
    }

    #[test]
    fn norm_functions_parse_write_and_evaluate() {
        let t = TNorm::from_name("NormFunction a * b").unwrap();
        assert_eq!(t.apply(0.5, 0.25), 0.125);
        assert_eq!(t.to_text(), "NormFunction a * b");
        assert_eq!(TNorm::from_name(&t.to_text()).unwrap(), t);
        assert_eq!(t.fuzzylite_name(), "NormFunction");
        let s = SNorm::from_name("normfunction  min(a + b, 1)").unwrap();
        assert_eq!(s.apply(0.75, 0.5), 1.0);
        assert_eq!(SNorm::from_name(&s.to_text()).unwrap(), s);
        let e = TNorm::from_name("NormFunction a * c").unwrap_err().to_string();
        assert!(e.starts_with("NormFunction: unknown variable \"c\""), "{e}");
        assert!(SNorm::from_name("NormFunction").unwrap_err().to_string().contains("unknown s-norm"));
        for t in TNorm::ALL { assert_eq!(TNorm::from_name(&t.to_text()).unwrap(), t); }
        for s in SNorm::ALL { assert_eq!(SNorm::from_name(&s.to_text()).unwrap(), s); }
    }

    proptest! {
        #[test]
        fn tnorms_are_tnorms(a in 0.0f64..=1.0, b in 0.0f64..=1.0, c in 0.0f64..=1.0) {
            for t in tnorms() {
                let ab = t.apply(a, b);
                prop_assert!((0.0..=1.0).contains(&ab), "{:?}({a},{b}) = {ab}", t);
                prop_assert!((ab - t.apply(b, a)).abs() < 1e-12, "{:?} not commutative", t);
                prop_assert!((t.apply(a, 1.0) - a).abs() < 1e-12, "{:?}: 1 is not the identity", t);
                let l = t.apply(t.apply(a, b), c);
                let r = t.apply(a, t.apply(b, c));
                prop_assert!((l - r).abs() < 1e-9, "{:?} not associative: {l} vs {r}", t);
                let hi = a.max(c);
                prop_assert!(t.apply(hi, b) + 1e-12 >= ab, "{:?} not monotone", t);
            }
        }

        #[test]
        fn snorms_are_snorms(a in 0.0f64..=1.0, b in 0.0f64..=1.0, c in 0.0f64..=1.0) {
            for s in snorms() {
                let ab = s.apply(a, b);
                prop_assert!((ab - s.apply(b, a)).abs() < 1e-12, "{:?} not commutative", s);
                prop_assert!((s.apply(a, 0.0) - a).abs() < 1e-12, "{:?}: 0 is not the identity", s);
                let hi = a.max(c);
                prop_assert!(s.apply(hi, b) + 1e-12 >= ab, "{:?} not monotone", s);
                if s != SNorm::UnboundedSum {
                    prop_assert!((0.0..=1.0).contains(&ab), "{:?}({a},{b}) = {ab}", s);
                    let l = s.apply(s.apply(a, b), c);
                    let r = s.apply(a, s.apply(b, c));
                    prop_assert!((l - r).abs() < 1e-9, "{:?} not associative: {l} vs {r}", s);
                }
            }
        }
    }

    #[test]
    fn identities_at_the_corners() {
        for t in TNorm::ALL {
            assert_eq!(t.apply(0.0, 0.0), 0.0, "{t:?}");
            assert_eq!(t.apply(1.0, 1.0), 1.0, "{t:?}");
            assert_eq!(t.apply(0.3, 0.0), 0.0, "{t:?}: 0 absorbs");
            assert_eq!(TNorm::from_name(t.fuzzylite_name()).unwrap(), t);
        }
        for s in SNorm::ALL {
            assert_eq!(s.apply(0.0, 0.0), 0.0, "{s:?}");
            assert_eq!(SNorm::from_name(s.fuzzylite_name()).unwrap(), s);
        }
        for s in [SNorm::Maximum, SNorm::AlgebraicSum, SNorm::BoundedSum, SNorm::DrasticSum, SNorm::EinsteinSum, SNorm::HamacherSum, SNorm::NilpotentMaximum] {
            assert!((s.apply(0.3, 1.0) - 1.0).abs() < 1e-12, "{s:?}: 1 absorbs");
        }
        assert!(TNorm::from_name("Foo").unwrap_err().to_string().contains("unknown t-norm"));
    }

    #[test]
    fn parse_names() {
        for t in TNorm::ALL { assert_eq!(TNorm::parse(t.name()).unwrap(), t); }
        for s in SNorm::ALL { assert_eq!(SNorm::parse(s.name()).unwrap(), s); }
        assert!(TNorm::parse("function").is_err());
        let e = TNorm::parse("foo").unwrap_err();
        assert!(e.to_string().contains("unknown t-norm \"foo\""), "{e}");
    }
}
