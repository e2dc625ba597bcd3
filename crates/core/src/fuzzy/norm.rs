//! Triangular norms (AND, rule activation) and conorms (OR, aggregation), eq. (10).

use crate::Error;
use alloc::format;

/// A t-norm: the conjunction of rule antecedents.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TNorm {
    Minimum,
    AlgebraicProduct,
    BoundedDifference,
    DrasticProduct,
    EinsteinProduct,
    HamacherProduct,
    NilpotentMinimum,
}

/// A t-conorm (s-norm): the disjunction of antecedents and the aggregation of rule outputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            TNorm::Minimum => a.min(b),
            TNorm::AlgebraicProduct => a * b,
            TNorm::BoundedDifference => (a + b - 1.0).max(0.0),
            TNorm::DrasticProduct => {
                if a.max(b) == 1.0 { a.min(b) } else { 0.0 }
            }
            TNorm::EinsteinProduct => (a * b) / (2.0 - (a + b - a * b)),
            TNorm::HamacherProduct => {
                if a + b == 0.0 { 0.0 } else { (a * b) / (a + b - a * b) }
            }
            TNorm::NilpotentMinimum => {
                if a + b > 1.0 { a.min(b) } else { 0.0 }
            }
        }
    }

    /// Name as used in configuration files ("minimum", "product", ...).
    pub fn name(self) -> &'static str {
        match self {
            TNorm::Minimum => "minimum",
            TNorm::AlgebraicProduct => "product",
            TNorm::BoundedDifference => "bounded_difference",
            TNorm::DrasticProduct => "drastic_product",
            TNorm::EinsteinProduct => "einstein_product",
            TNorm::HamacherProduct => "hamacher_product",
            TNorm::NilpotentMinimum => "nilpotent_minimum",
        }
    }

    /// Parse a configuration name; "min" and "prod" are accepted for the two usual ones.
    pub fn parse(name: &str) -> crate::Result<TNorm> {
        match name {
            "min" => return Ok(TNorm::Minimum),
            "prod" | "algebraic_product" => return Ok(TNorm::AlgebraicProduct),
            _ => {}
        }
        TNorm::ALL.iter().copied().find(|t| t.name() == name).ok_or_else(|| {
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
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            SNorm::Maximum => a.max(b),
            SNorm::AlgebraicSum => a + b - a * b,
            SNorm::BoundedSum => (a + b).min(1.0),
            SNorm::DrasticSum => {
                if a.min(b) == 0.0 { a.max(b) } else { 1.0 }
            }
            SNorm::EinsteinSum => (a + b) / (1.0 + a * b),
            SNorm::HamacherSum => {
                if a * b == 1.0 { 1.0 } else { (a + b - 2.0 * a * b) / (1.0 - a * b) }
            }
            SNorm::NilpotentMaximum => {
                if a + b < 1.0 { a.max(b) } else { 1.0 }
            }
            // fuzzylite 7: (a + b) / max(1, a + b)
            SNorm::NormalizedSum => (a + b) / (a + b).max(1.0),
            SNorm::UnboundedSum => a + b,
        }
    }

    pub fn name(self) -> &'static str {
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
        }
    }

    pub fn parse(name: &str) -> crate::Result<SNorm> {
        match name {
            "max" => return Ok(SNorm::Maximum),
            "sum" => return Ok(SNorm::AlgebraicSum),
            _ => {}
        }
        SNorm::ALL.iter().copied().find(|t| t.name() == name).ok_or_else(|| {
            Error::new("snorm", format!("unknown s-norm {name:?}; expected one of {}", names(&SNorm::ALL.map(|t| t.name()))))
        })
    }
}

impl TNorm {
    /// fuzzylite's class name ("Minimum", "AlgebraicProduct", ...).
    pub fn fuzzylite_name(self) -> &'static str {
        match self {
            TNorm::Minimum => "Minimum",
            TNorm::AlgebraicProduct => "AlgebraicProduct",
            TNorm::BoundedDifference => "BoundedDifference",
            TNorm::DrasticProduct => "DrasticProduct",
            TNorm::EinsteinProduct => "EinsteinProduct",
            TNorm::HamacherProduct => "HamacherProduct",
            TNorm::NilpotentMinimum => "NilpotentMinimum",
        }
    }

    /// From fuzzylite's class name (case-insensitive) or a configuration name.
    pub fn from_name(name: &str) -> crate::Result<TNorm> {
        TNorm::ALL.iter().copied().find(|t| t.fuzzylite_name().eq_ignore_ascii_case(name)).map_or_else(|| TNorm::parse(name), Ok)
    }
}

impl SNorm {
    /// fuzzylite's class name ("Maximum", "AlgebraicSum", ...).
    pub fn fuzzylite_name(self) -> &'static str {
        match self {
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

    /// From fuzzylite's class name (case-insensitive) or a configuration name.
    pub fn from_name(name: &str) -> crate::Result<SNorm> {
        SNorm::ALL.iter().copied().find(|t| t.fuzzylite_name().eq_ignore_ascii_case(name)).map_or_else(|| SNorm::parse(name), Ok)
    }
}

fn names(list: &[&str]) -> alloc::string::String {
    list.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn tnorms_are_tnorms(a in 0.0f64..=1.0, b in 0.0f64..=1.0, c in 0.0f64..=1.0) {
            for t in TNorm::ALL {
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
            for s in SNorm::ALL {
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
        let e = TNorm::parse("foo").unwrap_err();
        assert!(e.to_string().contains("unknown t-norm \"foo\""), "{e}");
    }
}
