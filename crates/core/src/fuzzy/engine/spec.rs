//! What a file writes: variables with their terms, rule blocks, the engine's settings. Plain
//! data that [`Engine::new`](super::Engine::new) compiles; the file writers read it back.

use crate::fuzzy::defuzzifier::Defuzzifier;
use crate::fuzzy::function::Remainder;
use crate::fuzzy::fuzzification::Fuzzifier;
use crate::fuzzy::{SNorm, TNorm};
use crate::Error;
use alloc::{format, string::String, vec::Vec};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// A term as a file writes it: fuzzylite class name, parameters (an extra last one is the
/// height), and the expression of a Function term.
#[derive(Clone, Debug, PartialEq)]
pub struct TermSpec {
    pub name: String,
    pub kind: String,
    pub params: Vec<f64>,
    pub text: String,
}

#[derive(Clone, Debug, PartialEq)]
pub struct InputSpec {
    pub name: String,
    pub enabled: bool,
    pub min: f64,
    pub max: f64,
    /// Clamp the input into [min, max] before fuzzification.
    pub lock_range: bool,
    pub terms: Vec<TermSpec>,
    pub fuzzifier: Fuzzifier,
}

#[derive(Clone, Debug, PartialEq)]
pub struct OutputSpec {
    pub name: String,
    pub enabled: bool,
    pub min: f64,
    pub max: f64,
    /// Clamp the defuzzified value into [min, max].
    pub lock_range: bool,
    /// None: activations of a term add up (weighted defuzzifiers only).
    pub aggregation: Option<SNorm>,
    pub defuzzifier: Option<Defuzzifier>,
    /// Value when no rule activates the output.
    pub default: f64,
    /// Keep the last finite value when no rule activates the output.
    pub lock_previous: bool,
    pub terms: Vec<TermSpec>,
}

/// Comparison of fuzzylite's Threshold activation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Comparison {
    Lt,
    Le,
    Eq,
    Ne,
    Ge,
    Gt,
}

impl Comparison {
    pub fn parse(s: &str) -> Option<Comparison> {
        Some(match s {
            "<" => Comparison::Lt,
            "<=" => Comparison::Le,
            "==" => Comparison::Eq,
            "!=" => Comparison::Ne,
            ">=" => Comparison::Ge,
            ">" => Comparison::Gt,
            _ => return None,
        })
    }
    pub fn symbol(self) -> &'static str {
        match self {
            Comparison::Lt => "<",
            Comparison::Le => "<=",
            Comparison::Eq => "==",
            Comparison::Ne => "!=",
            Comparison::Ge => ">=",
            Comparison::Gt => ">",
        }
    }
    pub(crate) fn holds(self, a: f64, b: f64) -> bool {
        match self {
            Comparison::Lt => a < b,
            Comparison::Le => a <= b,
            Comparison::Eq => a == b,
            Comparison::Ne => a != b,
            Comparison::Ge => a >= b,
            Comparison::Gt => a > b,
        }
    }
}

/// Which rules of a block fire (fuzzylite's activation methods).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Activation {
    /// Every rule with a positive degree.
    General,
    /// Degrees divided by their sum.
    Proportional,
    /// The first `n` rules (in order) with degree >= threshold.
    First { n: usize, threshold: f64 },
    /// The last `n` rules with degree >= threshold.
    Last { n: usize, threshold: f64 },
    /// The `n` rules of highest degree.
    Highest(usize),
    /// The `n` rules of lowest positive degree.
    Lowest(usize),
    /// Rules whose degree compares true with the value.
    Threshold(Comparison, f64),
}

impl Activation {
    /// fuzzylite's text: "General", "Proportional", "First 1 0.0", "Last 1 0.0", "Highest 1",
    /// "Lowest 1", "Threshold >= 0.5" (counts and thresholds optional, defaults 1 and 0).
    pub fn parse(text: &str) -> crate::Result<Activation> {
        let w: Vec<&str> = text.split_whitespace().collect();
        let err = |m: String| Error::new("activation", m);
        let num = |i: usize, d: f64| -> crate::Result<f64> {
            match w.get(i) {
                None => Ok(d),
                Some(t) => t.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| err(format!("expected a number, got {t:?} in {text:?}"))),
            }
        };
        let count = |i: usize| -> crate::Result<usize> {
            let v = num(i, 1.0)?;
            if v >= 0.0 && v.fract() == 0.0 && v < 1e9 { Ok(v as usize) } else { Err(err(format!("expected a rule count, got {v} in {text:?}"))) }
        };
        let max_words = match w.first().copied().unwrap_or("General") {
            "General" | "Proportional" | "none" => 1,
            "Highest" | "Lowest" => 2,
            _ => 3,
        };
        if w.len() > max_words {
            return Err(err(format!("too many parameters in {text:?}")));
        }
        Ok(match w.first().copied().unwrap_or("General") {
            "General" | "none" => Activation::General,
            "Proportional" => Activation::Proportional,
            "First" => Activation::First { n: count(1)?, threshold: num(2, 0.0)? },
            "Last" => Activation::Last { n: count(1)?, threshold: num(2, 0.0)? },
            "Highest" => Activation::Highest(count(1)?),
            "Lowest" => Activation::Lowest(count(1)?),
            "Threshold" => {
                let c = w.get(1).map_or(Some(Comparison::Ge), |c| Comparison::parse(c)).ok_or_else(|| err(format!("unknown comparison {:?}; expected one of < <= == != >= >", w[1])))?;
                Activation::Threshold(c, num(2, 0.0)?)
            }
            other => return Err(err(format!("unknown activation {other:?}; expected General, Proportional, First, Last, Highest, Lowest or Threshold"))),
        })
    }

    /// The text [`parse`](Self::parse) reads.
    pub fn to_text(&self) -> String {
        match *self {
            Activation::General => "General".into(),
            Activation::Proportional => "Proportional".into(),
            Activation::First { n, threshold } => format!("First {n} {threshold}"),
            Activation::Last { n, threshold } => format!("Last {n} {threshold}"),
            Activation::Highest(n) => format!("Highest {n}"),
            Activation::Lowest(n) => format!("Lowest {n}"),
            Activation::Threshold(c, v) => format!("Threshold {} {v}", c.symbol()),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct RuleBlockSpec {
    pub name: String,
    pub enabled: bool,
    pub conjunction: Option<TNorm>,
    pub disjunction: Option<SNorm>,
    pub implication: Option<TNorm>,
    pub activation: Activation,
    pub rules: Vec<String>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct EngineSpec {
    pub name: String,
    pub inputs: Vec<InputSpec>,
    pub outputs: Vec<OutputSpec>,
    pub blocks: Vec<RuleBlockSpec>,
    /// A rule fires when its degree is > 0 and >= this threshold. fuzzylite compares with a
    /// tolerance of 1e-6 ([`FUZZYLITE_THRESHOLD`]; the file readers set it), 0 fires every
    /// positive degree (exact, as the grid system does).
    pub firing_threshold: f64,
    /// What `%` means in the Function terms (the dialect of the file).
    pub remainder: Remainder,
    /// Hedges the rules may use beside the built-in ones: (name, expression of x), fuzzylite's
    /// HedgeFunction.
    pub hedges: Vec<(String, String)>,
}

/// fuzzylite's tolerance (macheps) below which a rule's degree counts as 0.
pub const FUZZYLITE_THRESHOLD: f64 = 1e-6;

impl InputSpec {
    pub fn new(name: &str, min: f64, max: f64, terms: Vec<TermSpec>) -> Self {
        InputSpec { name: name.into(), enabled: true, min, max, lock_range: false, terms, fuzzifier: Fuzzifier::Singleton }
    }
}
impl OutputSpec {
    pub fn new(name: &str, min: f64, max: f64, defuzzifier: Defuzzifier, aggregation: Option<SNorm>, terms: Vec<TermSpec>) -> Self {
        OutputSpec { name: name.into(), enabled: true, min, max, lock_range: false, aggregation, defuzzifier: Some(defuzzifier), default: f64::NAN, lock_previous: false, terms }
    }
}
impl TermSpec {
    pub fn new(name: &str, kind: &str, params: &[f64]) -> Self {
        TermSpec { name: name.into(), kind: kind.into(), params: params.to_vec(), text: String::new() }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::super::*;
    use alloc::string::ToString;

    #[test]
    fn text_forms_parse_and_errors_name_the_field() {
        for t in ["General", "Proportional", "First 2 0.5", "Last 1 0", "Highest 3", "Lowest 1", "Threshold >= 0.25"] {
            let a = Activation::parse(t).unwrap();
            assert_eq!(Activation::parse(&a.to_text()).unwrap(), a, "{t}");
        }
        assert!(Activation::parse("Sometimes").unwrap_err().to_string().starts_with("activation: unknown activation \"Sometimes\""));
        assert!(Activation::parse("Highest x").unwrap_err().to_string().contains("expected a number"));
        assert!(Activation::parse("Threshold ~ 1").unwrap_err().to_string().contains("unknown comparison"));
        assert!(Activation::parse("Highest 1 2").unwrap_err().to_string().contains("too many parameters"));
        for t in ["Centroid 200", "Bisector 10", "WeightedAverage TakagiSugeno", "WeightedSum Tsukamoto", "CenterOfSums 50"] {
            assert_eq!(Defuzzifier::parse_text(t).unwrap().to_text(), t);
        }
        assert_eq!(Defuzzifier::parse_text("Centroid").unwrap(), Defuzzifier::Centroid(100));
        assert!(Defuzzifier::parse_text("Centroid ten").unwrap_err().to_string().starts_with("resolution: must be a whole number"));
        assert!(Defuzzifier::parse_text("").unwrap_err().to_string().contains("is empty"));
        assert_eq!(Fuzzifier::parse("gaussian 0.2 AlgebraicProduct").unwrap(), Fuzzifier::Gaussian { sigma: 0.2, tnorm: TNorm::AlgebraicProduct });
        assert_eq!(Fuzzifier::parse("singleton").unwrap(), Fuzzifier::Singleton);
        assert!(Fuzzifier::parse("gaussian -1").unwrap_err().to_string().starts_with("sigma: must be > 0"));
        assert!(Fuzzifier::parse("cauchy 1").unwrap_err().to_string().starts_with("fuzzifier: expected"));
        let mut s = dimmer(true);
        s.firing_threshold = 2.0;
        assert!(Engine::new(s).unwrap_err().to_string().starts_with("firing_threshold: must be in [0, 1)"));
    }
}
