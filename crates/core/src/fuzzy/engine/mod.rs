//! The general fuzzy inference system (Section 3), with fuzzylite's semantics: input
//! variables with terms, output variables with an aggregation s-norm, a defuzzifier and a
//! default value, and rule blocks with a conjunction, a disjunction, an implication and an
//! activation method.
//!
//! One engine covers Mamdani (integral defuzzifier, implication minimum), Larsen (implication
//! product), Takagi-Sugeno of order zero (Constant consequents) and one (Linear), Tsukamoto
//! (monotonic consequents with a weighted defuzzifier) and hybrids (outputs of either kind in
//! one system). An output variable may appear in antecedents (chaining): its degree for a term
//! is that term's activation in the output so far, and rule blocks (and rules of a General
//! block) are evaluated in dependency order.
//!
//! [`Engine::new`] compiles an [`EngineSpec`]: names become indices, rules postfix programs,
//! and [`Engine::evaluate`] uses a preallocated [`Workspace`] only: no allocation and no
//! string lookup per call. The engine itself is immutable, so rows evaluate in parallel
//! ([`Engine::evaluate_rows`], feature `std`), one workspace per thread.
//!
//! Conventions for values that are not numbers: a NaN input makes every proposition on it
//! NaN, `and` / `or` / `not` propagate NaN, and a rule whose degree is NaN or 0 does not fire.
//! An output no rule activated takes its previous value (lock-previous) or its default (NaN
//! unless set). Infinite inputs give the terms' limits.
//!
//! The module is split by stage: [`spec`] holds what a file writes (the spec types), `compile`
//! turns a spec into an [`Engine`] (named steps, each with its checks), `evaluate` runs it on a
//! [`Workspace`].

mod activate;
mod aggregate;
mod block;
mod compile;
mod evaluate;
mod exact;
pub mod spec;

pub use evaluate::{Detail, DetailSizes, Workspace};
pub use spec::{Activation, Comparison, EngineSpec, InputSpec, OutputSpec, RuleBlockSpec, TermSpec, FUZZYLITE_THRESHOLD};

use super::defuzzifier::Defuzzifier;
use super::fuzzification::Fuzzifier;
use super::rule::Rule;
use super::term::Term;
use super::{SNorm, TNorm};
use alloc::vec::Vec;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum ZMode {
    Crisp,
    Tsukamoto,
}

#[derive(Clone, Debug)]
struct In {
    enabled: bool,
    lo: f64,
    hi: f64,
    lock: bool,
    terms: Vec<Term>,
    fuzzifier: Fuzzifier,
    mu: usize,
}

#[derive(Clone, Debug)]
struct Out {
    enabled: bool,
    lo: f64,
    hi: f64,
    lock: bool,
    aggregation: Option<SNorm>,
    defuzzifier: Option<Defuzzifier>,
    default: f64,
    lock_previous: bool,
    terms: Vec<Term>,
    z: Vec<ZMode>,
    centers: Vec<f64>,
    acc: usize,
    /// Some(implication) when the aggregated set can be sampled per term instead of per
    /// activation: aggregation Maximum and one implication for every rule writing the output
    /// (then max_i T(d_i, F(x)) = T(max_i d_i, F(x)), t-norms being monotone).
    grouped: Option<Option<TNorm>>,
    /// The abscissae at which the defuzzifier samples the output's set (empty for weighted
    /// defuzzifiers), exactly as the defuzzifier computes them.
    grid: Vec<f64>,
    /// Term-major memberships of every term at every abscissa of `grid` (term t's samples at
    /// t * grid.len()), when no term reads other variables and the table is small: the
    /// aggregated set is then combined from stored rows instead of evaluating terms per sample.
    table: Vec<f64>,
    /// Per term of a tabulated output, the samples [start, end) outside which its membership
    /// is 0 (nothing to combine there).
    support: Vec<(usize, usize)>,
}

#[derive(Clone, Debug)]
struct Block {
    enabled: bool,
    conjunction: Option<TNorm>,
    disjunction: Option<SNorm>,
    implication: Option<TNorm>,
    activation: Activation,
    /// Rule indices in evaluation order.
    rules: Vec<usize>,
}

/// The compiled system.
#[derive(Clone, Debug)]
pub struct Engine {
    spec: EngineSpec,
    inputs: Vec<In>,
    outputs: Vec<Out>,
    rules: Vec<Rule>,
    /// Per rule, per proposition: index into the membership cache or the accumulator.
    slots: Vec<Vec<usize>>,
    /// Per rule: the membership-cache slots when the antecedent is a plain conjunction of
    /// enabled input propositions without hedges (the common case, evaluated as a fold).
    conj: Vec<Option<Vec<usize>>>,
    /// Whether some output samples its activated sets (integral defuzzifiers, centre of sums).
    needs_acts: bool,
    blocks: Vec<Block>,
    /// Blocks in evaluation order.
    order: Vec<usize>,
    n_mu: usize,
    n_acc: usize,
    stack: usize,
    n_acts: usize,
}

impl Engine {
    /// The specification the engine was built from (what the file writers use).
    pub fn spec(&self) -> &EngineSpec {
        &self.spec
    }
    pub fn n_inputs(&self) -> usize {
        self.inputs.len()
    }
    pub fn n_outputs(&self) -> usize {
        self.outputs.len()
    }
    pub fn n_rules(&self) -> usize {
        self.rules.len()
    }
    pub fn rules(&self) -> &[Rule] {
        &self.rules
    }
    pub fn input_terms(&self, i: usize) -> &[Term] {
        &self.inputs[i].terms
    }
    pub fn output_terms(&self, o: usize) -> &[Term] {
        &self.outputs[o].terms
    }

    /// fuzzylite's name for the kind of system: "Mamdani", "Larsen", "TakagiSugeno",
    /// "Tsukamoto", "Hybrid" or "Unknown".
    pub fn kind(&self) -> &'static str {
        let mut kinds: Vec<&'static str> = Vec::new();
        for (o, out) in self.outputs.iter().enumerate() {
            let k = match out.defuzzifier {
                None => continue,
                Some(d) if d.weighted_kind().is_none() => {
                    let imps: Vec<Option<TNorm>> = self.blocks.iter().filter(|b| b.rules.iter().any(|&r| self.rules[r].consequents.iter().any(|c| c.output == o))).map(|b| b.implication.clone()).collect();
                    if !imps.is_empty() && imps.iter().all(|i| *i == Some(TNorm::AlgebraicProduct)) { "Larsen" } else { "Mamdani" }
                }
                Some(_) => {
                    if out.z.iter().all(|z| *z == ZMode::Crisp) {
                        "TakagiSugeno"
                    } else if out.z.iter().all(|z| *z == ZMode::Tsukamoto) {
                        "Tsukamoto"
                    } else {
                        "Hybrid"
                    }
                }
            };
            if !kinds.contains(&k) {
                kinds.push(k);
            }
        }
        match kinds.len() {
            0 => "Unknown",
            1 => kinds[0],
            _ => "Hybrid",
        }
    }

    /// True when an output keeps state between evaluations (lock-previous).
    pub fn is_stateful(&self) -> bool {
        self.outputs.iter().any(|o| o.lock_previous)
    }
}

#[cfg(test)]
pub(crate) mod test_support {
    //! Specs shared by the tests of compile and evaluate.
    use super::*;
    use crate::fuzzy::defuzzifier::WeightedKind;
    use alloc::{string::String, vec};

    pub(crate) fn tri(name: &str, a: f64, b: f64, c: f64) -> TermSpec {
        TermSpec::new(name, "Triangle", &[a, b, c])
    }

    pub(crate) fn block(conj: Option<TNorm>, disj: Option<SNorm>, imp: Option<TNorm>, rules: &[&str]) -> RuleBlockSpec {
        RuleBlockSpec { name: String::new(), enabled: true, conjunction: conj, disjunction: disj, implication: imp, activation: Activation::General, rules: rules.iter().map(|r| String::from(*r)).collect() }
    }

    pub(crate) fn dimmer(sugeno: bool) -> EngineSpec {
        let input = InputSpec::new("Ambient", 0.0, 1.0, vec![tri("DARK", 0.0, 0.25, 0.5), tri("MEDIUM", 0.25, 0.5, 0.75), tri("BRIGHT", 0.5, 0.75, 1.0)]);
        let output = if sugeno {
            OutputSpec::new("Power", 0.0, 1.0, Defuzzifier::WeightedAverage(WeightedKind::TakagiSugeno), None, vec![TermSpec::new("LOW", "Constant", &[0.25]), TermSpec::new("MEDIUM", "Constant", &[0.5]), TermSpec::new("HIGH", "Constant", &[0.75])])
        } else {
            OutputSpec::new("Power", 0.0, 1.0, Defuzzifier::Centroid(200), Some(SNorm::Maximum), vec![tri("LOW", 0.0, 0.25, 0.5), tri("MEDIUM", 0.25, 0.5, 0.75), tri("HIGH", 0.5, 0.75, 1.0)])
        };
        let rules = ["if Ambient is DARK then Power is HIGH", "if Ambient is MEDIUM then Power is MEDIUM", "if Ambient is BRIGHT then Power is LOW"];
        EngineSpec { name: "SimpleDimmer".into(), inputs: vec![input], outputs: vec![output], blocks: vec![block(None, None, if sugeno { None } else { Some(TNorm::Minimum) }, &rules)], firing_threshold: FUZZYLITE_THRESHOLD, remainder: Default::default(), hedges: Vec::new() }
    }

    pub(crate) fn eval1(e: &Engine, x: &[f64]) -> f64 {
        let mut ws = e.workspace();
        let mut out = [0.0];
        e.evaluate(x, &mut out, &mut ws).unwrap();
        out[0]
    }
}
