//! Linguistic hedges modifying a membership degree: `not`, `very`, `somewhat`, `extremely`,
//! `seldom`, `any` (fuzzylite's set). In a proposition `x is very not A` they apply from the
//! term outwards: very(not(A(x))).
//!
//! A [`HedgeFunction`] is fuzzylite's hedge given as an expression of `x`, the degree it
//! modifies (`sqrt(x)`), under a name the rules use like a built-in hedge's.
use super::function::Function;
use crate::Error;
use alloc::{format, string::String, sync::Arc};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// A named hedge given as an expression of `x` (fuzzylite's HedgeFunction).
#[derive(Clone, Debug, PartialEq)]
pub struct HedgeFunction(Arc<(String, Function)>);

impl HedgeFunction {
    /// The hedge `name` (a word that is no built-in hedge) computing `text` of `x` (which may
    /// lead with fuzzylite's class name, "HedgeFunction x^4").
    pub fn new(name: &str, text: &str) -> crate::Result<HedgeFunction> {
        let text = text.trim();
        let text = match text.strip_prefix("HedgeFunction") {
            Some(rest) if rest.starts_with(char::is_whitespace) => rest.trim(),
            _ => text,
        };
        let field = format!("hedge {name:?}");
        let word = !name.is_empty() && name.chars().all(|c| c.is_alphanumeric() || c == '_') && !name.starts_with(|c: char| c.is_ascii_digit());
        if !word {
            return Err(Error::new(&field, "name must be a word of letters, digits and '_', not starting with a digit"));
        }
        if Hedge::parse(name).is_some() || matches!(name, "if" | "then" | "is" | "and" | "or" | "with") {
            return Err(Error::new(&field, "name is a built-in hedge or a keyword of the rule language"));
        }
        let f = Function::parse(text, &[]).map_err(|e| Error::new(&field, e.message))?;
        Ok(HedgeFunction(Arc::new((String::from(name), f))))
    }

    pub fn name(&self) -> &str {
        &self.0 .0
    }

    pub fn text(&self) -> &str {
        self.0 .1.text()
    }

    #[inline]
    pub fn apply(&self, mu: f64) -> f64 {
        self.0 .1.eval(mu, &[])
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum Hedge {
    /// 1 - mu
    Not,
    /// mu^2
    Very,
    /// sqrt(mu)
    Somewhat,
    /// 2 mu^2 for mu <= 1/2, 1 - 2 (1 - mu)^2 above (contrast intensification)
    Extremely,
    /// sqrt(mu / 2) for mu <= 1/2, 1 - sqrt((1 - mu) / 2) above (the inverse of Extremely)
    Seldom,
    /// Always 1: `x is any` holds for every x.
    Any,
    /// A user's hedge.
    Function(HedgeFunction),
}

impl Hedge {
    pub const ALL: [Hedge; 6] = [Hedge::Not, Hedge::Very, Hedge::Somewhat, Hedge::Extremely, Hedge::Seldom, Hedge::Any];

    #[inline]
    pub fn apply(&self, mu: f64) -> f64 {
        match self {
            Hedge::Not => 1.0 - mu,
            Hedge::Very => mu * mu,
            Hedge::Somewhat => mu.sqrt(),
            Hedge::Extremely => {
                if mu <= 0.5 { 2.0 * mu * mu } else { 1.0 - 2.0 * (1.0 - mu) * (1.0 - mu) }
            }
            Hedge::Seldom => {
                if mu <= 0.5 { (0.5 * mu).sqrt() } else { 1.0 - (0.5 * (1.0 - mu)).sqrt() }
            }
            Hedge::Any => 1.0,
            Hedge::Function(f) => f.apply(mu),
        }
    }

    pub fn name(&self) -> &str {
        match self {
            Hedge::Not => "not",
            Hedge::Very => "very",
            Hedge::Somewhat => "somewhat",
            Hedge::Extremely => "extremely",
            Hedge::Seldom => "seldom",
            Hedge::Any => "any",
            Hedge::Function(f) => f.name(),
        }
    }

    /// A built-in hedge by name.
    pub fn parse(name: &str) -> Option<Hedge> {
        Hedge::ALL.iter().find(|h| h.name() == name).cloned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn values() {
        assert_eq!(Hedge::Not.apply(0.25), 0.75);
        assert_eq!(Hedge::Very.apply(0.5), 0.25);
        assert_eq!(Hedge::Somewhat.apply(0.25), 0.5);
        assert_eq!(Hedge::Extremely.apply(0.25), 0.125);
        assert!((Hedge::Seldom.apply(0.125) - 0.25).abs() < 1e-15);
        assert_eq!(Hedge::Any.apply(f64::NAN), 1.0);
        for h in Hedge::ALL { assert_eq!(Hedge::parse(h.name()), Some(h.clone())); }
    }

    #[test]
    fn hedge_functions() {
        let h = Hedge::Function(HedgeFunction::new("twice_very", "x^4").unwrap());
        assert_eq!(h.apply(0.5), 0.0625);
        assert_eq!(h.name(), "twice_very");
        assert_eq!(HedgeFunction::new("q", "HedgeFunction x^4").unwrap().text(), "x^4");
        assert!(h.apply(f64::NAN).is_nan());
        let e = HedgeFunction::new("very", "x").unwrap_err().to_string();
        assert!(e.starts_with("hedge \"very\": name is a built-in hedge"), "{e}");
        let e = HedgeFunction::new("h", "y + 1").unwrap_err().to_string();
        assert!(e.starts_with("hedge \"h\": unknown variable \"y\""), "{e}");
        assert!(HedgeFunction::new("2h", "x").is_err());
    }

    proptest! {
        #[test]
        fn hedges_stay_in_unit_interval(mu in 0.0f64..=1.0) {
            for h in Hedge::ALL {
                let v = h.apply(mu);
                prop_assert!((0.0..=1.0).contains(&v), "{:?}({mu}) = {v}", h);
            }
            prop_assert!((Hedge::Seldom.apply(Hedge::Extremely.apply(mu)) - mu).abs() < 1e-9);
            let f = Hedge::Function(HedgeFunction::new("sq", "x * x").unwrap());
            prop_assert_eq!(f.apply(mu), Hedge::Very.apply(mu));
        }
    }
}
