//! Bridges from the general engine to the paper's machinery.
//!
//! - [`to_grid`]: a general system whose inputs are triangular partitions and whose rules are
//!   the complete grid with constant consequents (a zero-order Takagi-Sugeno system, weighted
//!   average, no aggregation) is the grid system of eq. (11)-(13): [`GridFls`] and its
//!   consequents Theta-hat. The two agree on the span of each partition [b_0, b_{N-1}];
//!   beyond it the grid saturates on its shoulder sets (as a lock-range input does).
//! - [`rule_constants`]: the constant consequent of each rule, Theta-hat(0) of the adaptive
//!   version of any constant-consequent system (see `control::AdaptiveGeneralController`).

use super::engine::Engine;
use super::rule::VarRef;
use super::term::Shape;
use super::{Defuzzifier, GridFls, TNorm, TriangularPartition};
use crate::Error;
#[cfg(not(feature = "std"))]
#[allow(unused_imports)]
use num_traits::Float;
use alloc::{format, vec, vec::Vec};

/// Checks that `engine` is a single-output weighted-average system whose every rule has one
/// constant consequent, and returns those constants (in rule order).
pub fn rule_constants(engine: &Engine) -> crate::Result<Vec<f64>> {
    let spec = engine.spec();
    if spec.outputs.len() != 1 {
        return Err(Error::new("system", format!("must have exactly one output, has {}", spec.outputs.len())));
    }
    let out = &spec.outputs[0];
    if !matches!(out.defuzzifier, Some(Defuzzifier::WeightedAverage(_))) || out.aggregation.is_some() {
        return Err(Error::new(&format!("output {:?}", out.name), "must use WeightedAverage without aggregation (a zero-order Takagi-Sugeno output)"));
    }
    if spec.blocks.iter().any(|b| b.activation != super::Activation::General || !b.enabled) {
        return Err(Error::new("rule blocks", "must be enabled with General activation"));
    }
    let terms = engine.output_terms(0);
    engine
        .rules()
        .iter()
        .map(|r| match r.consequents.as_slice() {
            [c] if c.hedges.is_empty() => match terms[c.term].shape {
                Shape::Constant(v) if terms[c.term].height == 1.0 => Ok(v),
                _ => Err(Error::new("rule", format!("{:?}: consequent {:?} is a {}, not a Constant", r.text, terms[c.term].name, terms[c.term].kind()))),
            },
            _ => Err(Error::new("rule", format!("{:?}: must have one consequent without hedges", r.text))),
        })
        .collect()
}

/// The breakpoints of an input whose terms form a triangular partition, and the position of
/// each term in it.
fn partition_of(engine: &Engine, i: usize) -> crate::Result<(TriangularPartition, Vec<usize>)> {
    let name = &engine.spec().inputs[i].name;
    let field = format!("input {name:?}");
    let terms = engine.input_terms(i);
    if terms.len() < 2 {
        return Err(Error::new(&field, "needs at least 2 terms to form a partition"));
    }
    let mut tri: Vec<(f64, f64, f64, usize)> = Vec::new();
    for (j, t) in terms.iter().enumerate() {
        match t.shape {
            Shape::Triangle(a, b, c) if t.height == 1.0 => tri.push((a, b, c, j)),
            _ => return Err(Error::new(&field, format!("term {:?} is a {}, not a Triangle of height 1", t.name, t.kind()))),
        }
    }
    tri.sort_by(|x, y| x.1.total_cmp(&y.1));
    let n = tri.len();
    let peaks: Vec<f64> = tri.iter().map(|t| t.1).collect();
    for k in 0..n {
        let (a, b, c, j) = tri[k];
        let left_ok = if k == 0 { a <= b } else { a == peaks[k - 1] };
        let right_ok = if k == n - 1 { c >= b } else { c == peaks[k + 1] };
        if !(left_ok && right_ok) {
            return Err(Error::new(&field, format!("term {:?} does not fall to zero on its neighbours' peaks, so the terms are not a triangular partition", terms[j].name)));
        }
    }
    let span = peaks[n - 1];
    let step = (peaks[n - 1] - peaks[0]) / (n - 1) as f64;
    let uniform = (peaks[0] + span).abs() <= 1e-12 * span.abs().max(1.0)
        && peaks.iter().enumerate().all(|(k, p)| (p - (peaks[0] + step * k as f64)).abs() <= 1e-12 * span.abs().max(1.0));
    let part = if uniform && span > 0.0 { TriangularPartition::uniform(n, span)? } else { TriangularPartition::new(peaks).map_err(|e| Error::new(&field, e.message))? };
    let mut position = vec![0; n];
    for (k, t) in tri.iter().enumerate() {
        position[t.3] = k;
    }
    Ok((part, position))
}

/// The grid system equal to `engine` and its consequents Theta-hat (rule numbering of
/// [`GridFls`]: C order of the set indices, input 0 slowest).
pub fn to_grid(engine: &Engine) -> crate::Result<(GridFls, Vec<f64>)> {
    let constants = rule_constants(engine)?;
    let spec = engine.spec();
    let p = spec.inputs.len();
    if p == 0 || p > super::grid::MAX_INPUTS {
        return Err(Error::new("system", format!("needs 1 to {} inputs, has {p}", super::grid::MAX_INPUTS)));
    }
    if let Some(v) = spec.inputs.iter().find(|v| !v.enabled || v.fuzzifier != super::Fuzzifier::Singleton) {
        return Err(Error::new(&format!("input {:?}", v.name), "must be enabled with singleton fuzzification"));
    }
    let mut parts = Vec::new();
    let mut positions = Vec::new();
    for i in 0..p {
        let (part, pos) = partition_of(engine, i)?;
        parts.push(part);
        positions.push(pos);
    }
    let blocks: Vec<_> = spec.blocks.iter().filter(|b| !b.rules.is_empty()).collect();
    let tnorm = match blocks.as_slice() {
        [b] => b.conjunction.clone().unwrap_or(TNorm::AlgebraicProduct),
        _ => return Err(Error::new("rule blocks", format!("must be exactly one non-empty block, got {}", blocks.len()))),
    };
    let mut strides = vec![1usize; p];
    for k in (0..p - 1).rev() {
        strides[k] = strides[k + 1] * parts[k + 1].len();
    }
    let n_rules = strides[0] * parts[0].len();
    let mut theta = vec![f64::NAN; n_rules];
    for (r, rule) in engine.rules().iter().enumerate() {
        let bad = || Error::new("rule", format!("{:?}: a grid rule must read 'if x1 is A1 and ... and xp is Ap' with every input once, no hedges, weight 1", rule.text));
        if rule.weight != 1.0 || rule.propositions.len() != p || rule.antecedent.iter().any(|op| matches!(op, super::rule::Op::Or | super::rule::Op::Not)) {
            return Err(bad());
        }
        let mut seen = vec![false; p];
        let mut l = 0;
        for prop in &rule.propositions {
            let (VarRef::Input(i), Some(t), true) = (prop.var, prop.term, prop.hedges.is_empty()) else { return Err(bad()) };
            if seen[i] {
                return Err(bad());
            }
            seen[i] = true;
            l += positions[i][t] * strides[i];
        }
        if !theta[l].is_nan() {
            return Err(Error::new("rule", format!("{:?}: a second rule for the same grid cell", rule.text)));
        }
        theta[l] = constants[r];
    }
    if let Some(l) = theta.iter().position(|v| v.is_nan()) {
        return Err(Error::new("rules", format!("cover {} of the {n_rules} grid cells; cell {l} has no rule", theta.iter().filter(|v| !v.is_nan()).count())));
    }
    Ok((GridFls::new(parts, tnorm)?, theta))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fuzzy::defuzzifier::WeightedKind;
    use crate::fuzzy::engine::{Activation, EngineSpec, InputSpec, OutputSpec, RuleBlockSpec, TermSpec};
    use alloc::string::String;
    use proptest::prelude::*;

    const LABELS: [&str; 5] = ["NL", "NS", "Z", "PS", "PL"];

    /// The paper's 25-rule system (Fig. 5 sets, Table 1 structure) as a general engine.
    pub fn paper_engine(tnorm: TNorm) -> Engine {
        let input = |name: &str, span: f64| {
            let b: Vec<f64> = (0..5).map(|i| -span + span * 0.5 * i as f64).collect();
            let terms = (0..5).map(|i| TermSpec::new(LABELS[i], "Triangle", &[if i == 0 { b[0] } else { b[i - 1] }, b[i], if i == 4 { b[4] } else { b[i + 1] }])).collect();
            InputSpec::new(name, -span, span, terms)
        };
        let table = "e2\\e1 NL NS Z PS PL\nPL Z PL PL PL PL\nPS NL Z PS PL PL\nZ NL NS Z PS PL\nNS NL NL NS Z PL\nNL NL NL NL NL Z\n";
        let rules = crate::fuzzy::rule::table_rules(table, "u").unwrap();
        let out_terms = (0..5).map(|i| TermSpec::new(LABELS[i], "Constant", &[(i as f64 - 2.0) * 5.0])).collect();
        let spec = EngineSpec {
            name: "paper".into(),
            inputs: vec![input("e1", 0.5), input("e2", 2.0)],
            outputs: vec![OutputSpec::new("u", -10.0, 10.0, Defuzzifier::WeightedAverage(WeightedKind::TakagiSugeno), None, out_terms)],
            blocks: vec![RuleBlockSpec { name: String::new(), enabled: true, conjunction: Some(tnorm), disjunction: None, implication: None, activation: Activation::General, rules }],
            firing_threshold: 0.0,
            remainder: Default::default(),
            hedges: Vec::new(),
        };
        Engine::new(spec).unwrap()
    }

    #[test]
    fn paper_system_converts() {
        let e = paper_engine(TNorm::AlgebraicProduct);
        let (g, theta) = to_grid(&e).unwrap();
        assert_eq!(g.n_rules(), 25);
        // rule (e1 = NL, e2 = PL) is Z: cell l = 0 * 5 + 4
        assert_eq!(theta[4], 0.0);
        assert_eq!(theta[4 * 5], 0.0); // (e1 PL, e2 NL) is Z
        assert_eq!(theta[4 * 5 + 4], 10.0); // (PL, PL) is PL
        let err = rule_constants(&Engine::new({
            let mut s = e.spec().clone();
            s.outputs[0].terms[0] = TermSpec::new("NL", "Linear", &[1.0, 0.0]);
            s
        }).unwrap()).unwrap_err();
        assert!(err.to_string().contains("is a Linear, not a Constant"), "{err}");
        let mut s = e.spec().clone();
        s.blocks[0].rules.pop();
        let err = to_grid(&Engine::new(s).unwrap()).unwrap_err();
        assert!(err.to_string().starts_with("rules: cover 24 of the 25 grid cells"), "{err}");
        let mut s = e.spec().clone();
        s.inputs[0].terms[2].params = vec![-0.3, 0.0, 0.25];
        let err = to_grid(&Engine::new(s).unwrap()).unwrap_err();
        assert!(err.to_string().contains("not a triangular partition"), "{err}");
    }

    proptest! {
        #[test]
        fn grid_equals_general_on_the_partition(x0 in -0.5f64..=0.5, x1 in -2.0f64..=2.0, t in 0usize..2) {
            let tn = [TNorm::AlgebraicProduct, TNorm::Minimum][t].clone();
            let e = paper_engine(tn);
            let (g, theta) = to_grid(&e).unwrap();
            let mut ws = e.workspace();
            let mut y = [0.0];
            e.evaluate(&[x0, x1], &mut y, &mut ws).unwrap();
            let yg = g.output(&[x0, x1], &theta).unwrap();
            prop_assert!((y[0] - yg).abs() < 1e-12, "general {} grid {}", y[0], yg);
        }
    }
}
