//! The fuzz targets: each takes any bytes, reads them as text (invalid UTF-8 is skipped: the
//! parsers take `&str`) and must return, never panic. A parse either fails with an error whose
//! message is not empty, or gives a value that the engine evaluates without panicking.

use adaptfuzz_core::fuzzy::engine::{Activation, Engine, EngineSpec, InputSpec, OutputSpec, RuleBlockSpec, TermSpec};
use adaptfuzz_core::fuzzy::function::Function;
use adaptfuzz_core::fuzzy::rule::table_rules;
use adaptfuzz_core::fuzzy::Defuzzifier;

/// Points at which a parsed system or expression is evaluated: the ends, inside, beyond, NaN.
const POINTS: [f64; 7] = [-1.0, -0.3, 0.0, 0.5, 1.0, 1e300, f64::NAN];

fn text(data: &[u8]) -> Option<&str> {
    core::str::from_utf8(data).ok()
}

fn tri(name: &str, a: f64, b: f64, c: f64) -> TermSpec {
    TermSpec::new(name, "Triangle", &[a, b, c])
}

/// A system of two inputs (e, de: N, Z, P) and one output (u: a, b, c) whose rules are `rules`.
fn system(rules: Vec<String>) -> EngineSpec {
    let terms = || vec![tri("N", -2.0, -1.0, 0.0), tri("Z", -1.0, 0.0, 1.0), tri("P", 0.0, 1.0, 2.0)];
    EngineSpec {
        name: "fuzz".into(),
        inputs: vec![InputSpec::new("e", -1.0, 1.0, terms()), InputSpec::new("de", -1.0, 1.0, terms())],
        outputs: vec![OutputSpec::new("u", -1.0, 1.0, Defuzzifier::Centroid(50), None,
                                      vec![tri("a", -1.5, -1.0, -0.5), tri("b", -0.5, 0.0, 0.5), tri("c", 0.5, 1.0, 1.5)])],
        blocks: vec![RuleBlockSpec { name: String::new(), enabled: true, conjunction: None, disjunction: None, implication: None,
                                     activation: Activation::General, rules }],
        firing_threshold: 0.0,
        remainder: Default::default(),
        hedges: Vec::new(),
    }
}

/// The rule parser: each line of the input is a rule of a two-input system; a system that
/// compiles is evaluated at every pair of `POINTS`.
pub fn rule(data: &[u8]) {
    let Some(t) = text(data) else { return };
    let rules: Vec<String> = t.lines().take(64).map(String::from).collect();
    match Engine::new(system(rules)) {
        Ok(engine) => {
            let mut ws = engine.workspace();
            let mut out = [0.0];
            for &a in &POINTS {
                for &b in &POINTS {
                    let _ = engine.evaluate(&[a, b], &mut out, &mut ws);
                }
            }
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

/// The Function-term expression parser, over the variables e and de; an expression that parses
/// is evaluated at every pair of `POINTS`.
pub fn function(data: &[u8]) {
    let Some(t) = text(data) else { return };
    match Function::parse(t, &["e", "de"]) {
        Ok(f) => {
            for &a in &POINTS {
                for &b in &POINTS {
                    let _ = f.eval(a, &[a, b]);
                }
            }
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

/// The text of a rule table (Table 1 written as rows of labels) to rules, which a system then
/// compiles.
pub fn table(data: &[u8]) {
    let Some(t) = text(data) else { return };
    match table_rules(t, "u") {
        Ok(rules) => {
            let _ = Engine::new(system(rules.into_iter().take(256).collect()));
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}
