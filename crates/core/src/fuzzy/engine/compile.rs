//! Compilation of an [`EngineSpec`] into an [`Engine`]: names become indices, rules postfix
//! programs with their membership-cache slots, blocks and rules an evaluation order. Each step
//! checks what it builds and names the variable, term, block or rule at fault.

use super::spec::{Activation, EngineSpec, InputSpec, OutputSpec, RuleBlockSpec, TermSpec};
use super::{Block, Engine, In, Out, ZMode};
use crate::fuzzy::defuzzifier::{self, Defuzzifier, WeightedKind};
use crate::fuzzy::function::Remainder;
use crate::fuzzy::hedge::{Hedge, HedgeFunction};
use crate::fuzzy::rule::{Names, Op, Rule, VarRef};
use crate::fuzzy::term::Term;
use crate::fuzzy::SNorm;
use crate::Error;
use alloc::{format, string::String, vec, vec::Vec};

struct Resolver<'a> {
    inputs: &'a [InputSpec],
    outputs: &'a [OutputSpec],
    hedges: &'a [HedgeFunction],
}

impl Names for Resolver<'_> {
    fn hedge(&self, name: &str) -> Option<Hedge> {
        self.hedges.iter().find(|h| h.name() == name).map(|h| Hedge::Function(h.clone())).or_else(|| Hedge::parse(name))
    }
    fn variable(&self, name: &str) -> Option<VarRef> {
        if let Some(i) = self.inputs.iter().position(|v| v.name == name) {
            return Some(VarRef::Input(i));
        }
        self.outputs.iter().position(|v| v.name == name).map(VarRef::Output)
    }
    fn term(&self, var: VarRef, name: &str) -> Option<usize> {
        match var {
            VarRef::Input(i) => self.inputs[i].terms.iter().position(|t| t.name == name),
            VarRef::Output(o) => self.outputs[o].terms.iter().position(|t| t.name == name),
        }
    }
    fn term_name(&self, var: VarRef, index: usize) -> Option<&str> {
        match var {
            VarRef::Input(i) => self.inputs[i].terms.get(index).map(|t| t.name.as_str()),
            VarRef::Output(o) => self.outputs[o].terms.get(index).map(|t| t.name.as_str()),
        }
    }
}

fn check_name(field: &str, name: &str) -> crate::Result<()> {
    let ok = !name.is_empty() && name.chars().all(|c| c.is_alphanumeric() || c == '_' || c == '.') && !name.starts_with(|c: char| c.is_ascii_digit());
    if !ok {
        return Err(Error::new(field, format!("name {name:?} must be a non-empty word of letters, digits, '_' or '.', not starting with a digit")));
    }
    if matches!(name, "if" | "then" | "is" | "and" | "or" | "with" | "not" | "any" | "very" | "somewhat" | "extremely" | "seldom") {
        return Err(Error::new(field, format!("name {name:?} is a keyword of the rule language")));
    }
    Ok(())
}

fn check_range(field: &str, min: f64, max: f64) -> crate::Result<()> {
    if min.is_nan() || max.is_nan() || min > max {
        return Err(Error::new(field, format!("range must have min <= max, got [{min}, {max}]")));
    }
    Ok(())
}

fn topo(n: usize, edge: impl Fn(usize, usize) -> bool) -> core::result::Result<Vec<usize>, (usize, usize)> {
    // Kahn's algorithm, smallest index first (keeps the written order when nothing depends).
    let mut indeg = vec![0usize; n];
    for a in 0..n {
        for b in 0..n {
            if a != b && edge(a, b) {
                indeg[b] += 1;
            }
        }
    }
    let mut done = vec![false; n];
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let Some(next) = (0..n).find(|&i| !done[i] && indeg[i] == 0) else {
            let a = (0..n).find(|&i| !done[i]).unwrap_or(0);
            let b = (0..n).find(|&b| !done[b] && b != a && edge(b, a)).unwrap_or(a);
            return Err((b, a));
        };
        done[next] = true;
        out.push(next);
        for b in 0..n {
            if b != next && edge(next, b) {
                indeg[b] -= 1;
            }
        }
    }
    Ok(out)
}

/// The rules of every block, compiled: the rules in written order, their slots (per
/// proposition, the index into the membership cache or the accumulator), the blocks, and the
/// workspace sizes they need.
struct CompiledRules {
    rules: Vec<Rule>,
    slots: Vec<Vec<usize>>,
    blocks: Vec<Block>,
    stack: usize,
    n_acts: usize,
}

impl Engine {
    /// Compile `spec`. Errors name the variable, term, block or rule at fault.
    pub fn new(spec: EngineSpec) -> crate::Result<Engine> {
        let names = check_variables(&spec)?;
        let (inputs, n_mu) = compile_inputs(&spec.inputs, &names, spec.remainder)?;
        let (mut outputs, n_acc) = compile_outputs(&spec.outputs, &names, spec.inputs.len(), spec.remainder)?;
        let hedges = compile_hedges(&spec.hedges)?;
        let CompiledRules { rules, slots, blocks, stack, n_acts } = compile_blocks(&spec, &inputs, &outputs, &hedges)?;
        super::exact::check(&outputs, &blocks, &rules, &names[spec.inputs.len()..])?;
        group_aggregations(&mut outputs, &blocks, &rules);
        tabulate_outputs(&mut outputs);
        let order = block_order(&spec.blocks, &blocks, &rules, outputs.len())?;
        let conj = conjunction_slots(&rules, &slots, &inputs);
        let needs_acts = outputs.iter().any(|o| o.defuzzifier.is_some_and(|d| d.samples_aggregate() || matches!(d, Defuzzifier::CenterOfSums(_))));
        Ok(Engine { spec, inputs, outputs, rules, slots, conj, needs_acts, blocks, order, n_mu, n_acc, stack, n_acts })
    }
}

/// Names and ranges of the variables (unique across inputs and outputs), the firing threshold,
/// and that there is a variable at all; the variable names, inputs first.
fn check_variables(spec: &EngineSpec) -> crate::Result<Vec<&str>> {
    let mut names: Vec<&str> = Vec::new();
    for (i, v) in spec.inputs.iter().enumerate() {
        let f = format!("input {:?}", v.name);
        check_name(&f, &v.name)?;
        check_range(&f, v.min, v.max)?;
        if spec.inputs[..i].iter().any(|w| w.name == v.name) {
            return Err(Error::new(&f, "is defined twice"));
        }
        names.push(&v.name);
    }
    for (i, v) in spec.outputs.iter().enumerate() {
        let f = format!("output {:?}", v.name);
        check_name(&f, &v.name)?;
        check_range(&f, v.min, v.max)?;
        if spec.outputs[..i].iter().any(|w| w.name == v.name) || spec.inputs.iter().any(|w| w.name == v.name) {
            return Err(Error::new(&f, "is defined twice"));
        }
        names.push(&v.name);
    }
    if !(spec.firing_threshold.is_finite() && (0.0..1.0).contains(&spec.firing_threshold)) {
        return Err(Error::new("firing_threshold", format!("must be in [0, 1), got {}", spec.firing_threshold)));
    }
    if spec.inputs.is_empty() && spec.outputs.is_empty() {
        return Err(Error::new("engine", "has no variables"));
    }
    Ok(names)
}

/// The system's own hedges, names unique and none a variable's or a built-in hedge's.
fn compile_hedges(specs: &[(String, String)]) -> crate::Result<Vec<HedgeFunction>> {
    let mut out: Vec<HedgeFunction> = Vec::with_capacity(specs.len());
    for (name, text) in specs {
        let h = HedgeFunction::new(name, text)?;
        if out.iter().any(|o| o.name() == name) {
            return Err(Error::new(&format!("hedge {name:?}"), "is defined twice"));
        }
        out.push(h);
    }
    Ok(out)
}

/// The terms of one variable (`kind` "input" or "output"), names unique; a Function term's
/// expression may name any variable of `names`, the first `n_inputs` of them inputs.
fn compile_terms(kind: &str, var: &str, terms: &[TermSpec], names: &[&str], n_inputs: usize, remainder: Remainder) -> crate::Result<Vec<Term>> {
    let mut out: Vec<Term> = Vec::with_capacity(terms.len());
    for t in terms {
        let f = format!("{kind} {var:?} term {:?}", t.name);
        check_name(&f, &t.name)?;
        let mut term = Term::new_with(&f, &t.name, &t.kind, &t.params, &t.text, names, remainder)?;
        term.bind_inputs(n_inputs);
        out.push(term);
    }
    Ok(out)
}

/// The input variables, each with its slice of the membership cache; the cache's size.
fn compile_inputs(specs: &[InputSpec], names: &[&str], remainder: Remainder) -> crate::Result<(Vec<In>, usize)> {
    let mut inputs = Vec::new();
    let mut n_mu = 0;
    for v in specs {
        let terms = compile_terms("input", &v.name, &v.terms, names, specs.len(), remainder)?;
        // a Function may serve as a membership function of x (fuzzylite allows it)
        if let Some(t) = terms.iter().find(|t| t.is_crisp() && t.kind() != "Function") {
            return Err(Error::new(&format!("input {:?} term {:?}", v.name, t.name), format!("{} is a consequent term, not a membership function", t.kind())));
        }
        let k = terms.len();
        inputs.push(In { enabled: v.enabled, lo: v.min, hi: v.max, lock: v.lock_range, terms, fuzzifier: v.fuzzifier.clone(), mu: n_mu });
        n_mu += k;
    }
    Ok((inputs, n_mu))
}

/// The output variables, each with its slice of the accumulator, its defuzzifier checked
/// against its range and terms, and each term's consequent mode; the accumulator's size.
fn compile_outputs(specs: &[OutputSpec], names: &[&str], n_inputs: usize, remainder: Remainder) -> crate::Result<(Vec<Out>, usize)> {
    let mut outputs = Vec::new();
    let mut n_acc = 0;
    for v in specs {
        let f = format!("output {:?}", v.name);
        let terms = compile_terms("output", &v.name, &v.terms, names, n_inputs, remainder)?;
        let mut z = Vec::with_capacity(terms.len());
        let mut centers = vec![f64::NAN; terms.len()];
        if let Some(d) = v.defuzzifier {
            check_defuzzifier(&f, v, d, &terms)?;
            if let Defuzzifier::CenterOfSets(r) = d {
                for (c, t) in centers.iter_mut().zip(&terms) {
                    *c = if d.is_exact() { super::exact::term_centroid(t, v.min, v.max) } else { defuzzifier::centroid(|x| t.membership(x, &[]), v.min, v.max, r) };
                }
            }
            for t in &terms {
                z.push(consequent_mode(&f, d, t)?);
            }
        } else if v.enabled {
            return Err(Error::new(&f, "has no defuzzifier"));
        }
        let k = terms.len();
        outputs.push(Out {
            enabled: v.enabled,
            lo: v.min,
            hi: v.max,
            lock: v.lock_range,
            aggregation: v.aggregation.clone(),
            defuzzifier: v.defuzzifier,
            default: v.default,
            lock_previous: v.lock_previous,
            terms,
            z,
            centers,
            acc: n_acc,
            grouped: None,
            grid: Vec::new(),
            table: Vec::new(),
            support: Vec::new(),
        });
        n_acc += k;
    }
    Ok((outputs, n_acc))
}

/// A defuzzifier that samples sets needs a finite range, membership-function terms and (for
/// the aggregate) an aggregation s-norm. `f` names the output.
fn check_defuzzifier(f: &str, v: &OutputSpec, d: Defuzzifier, terms: &[Term]) -> crate::Result<()> {
    if d.samples_aggregate() || matches!(d, Defuzzifier::CenterOfSums(_) | Defuzzifier::CenterOfSets(_)) {
        if !(v.min.is_finite() && v.max.is_finite() && v.min < v.max) {
            return Err(Error::new(f, format!("{} needs a finite range with min < max, got [{}, {}]", d.name(), v.min, v.max)));
        }
        // its sums (areas, moments x mu) over r samples must stay finite: |x| <= MAX / (2 r)
        let r = d.resolution().unwrap_or(1).max(1) as f64;
        let most = f64::MAX / (2.0 * r);
        if v.min.abs().max(v.max.abs()) > most {
            return Err(Error::new(f, format!("{} sums {r} samples of the range [{:e}, {:e}], which overflows a double: use a range within +-{most:.3e}", d.name(), v.min, v.max)));
        }
        if let Some(t) = terms.iter().find(|t| t.is_crisp() && t.kind() != "Function") {
            return Err(Error::new(&format!("{f} term {:?}", t.name), format!("{} needs membership functions, not {} terms (use WeightedAverage)", d.name(), t.kind())));
        }
    }
    if d.samples_aggregate() && v.aggregation.is_none() {
        return Err(Error::new(f, format!("{} needs an aggregation s-norm", d.name())));
    }
    Ok(())
}

/// How a weighted defuzzifier reads the term: its crisp value (Takagi-Sugeno) or the inverse of
/// its monotonic membership (Tsukamoto). `f` names the output.
fn consequent_mode(f: &str, d: Defuzzifier, t: &Term) -> crate::Result<ZMode> {
    Ok(match d.weighted_kind() {
        None => ZMode::Crisp,
        Some(k) => {
            let tsuk = match k {
                WeightedKind::TakagiSugeno => false,
                WeightedKind::Tsukamoto => true,
                WeightedKind::Automatic => !t.is_crisp(),
            };
            if tsuk && !t.is_monotonic() {
                return Err(Error::new(&format!("{f} term {:?}", t.name), format!("{} {} cannot be a Tsukamoto consequent: use Ramp, Sigmoid, SShape, ZShape or Concave, or a Constant/Linear/Function term", d.name(), t.kind())));
            }
            if tsuk { ZMode::Tsukamoto } else { ZMode::Crisp }
        }
    })
}

/// Parse every block's rules against the variables and check them against the block's
/// operators; a General block's rules in dependency order.
fn compile_blocks(spec: &EngineSpec, inputs: &[In], outputs: &[Out], hedges: &[HedgeFunction]) -> crate::Result<CompiledRules> {
    let resolver = Resolver { inputs: &spec.inputs, outputs: &spec.outputs, hedges };
    let mut c = CompiledRules { rules: Vec::new(), slots: Vec::new(), blocks: Vec::new(), stack: 1, n_acts: 0 };
    for (bi, b) in spec.blocks.iter().enumerate() {
        let bname = if b.name.is_empty() { format!("rule block {}", bi + 1) } else { format!("rule block {:?}", b.name) };
        let mut members = Vec::new();
        for text in &b.rules {
            let r = Rule::parse(text, &resolver).map_err(|e| Error::new(&bname, format!("{e}")))?;
            check_rule_operators(&bname, b, &r, outputs, &spec.outputs)?;
            let s: Vec<usize> = r
                .propositions
                .iter()
                .map(|p| match (p.var, p.term) {
                    (VarRef::Input(i), Some(t)) => inputs[i].mu + t,
                    (VarRef::Output(o), Some(t)) => outputs[o].acc + t,
                    _ => usize::MAX,
                })
                .collect();
            c.stack = c.stack.max(r.depth);
            c.n_acts += r.consequents.len();
            members.push(c.rules.len());
            c.rules.push(r);
            c.slots.push(s);
        }
        if b.activation == Activation::General {
            members = order_general_block(&bname, members, &c.rules, &spec.outputs)?;
        }
        c.blocks.push(Block { enabled: b.enabled, conjunction: b.conjunction.clone(), disjunction: b.disjunction.clone(), implication: b.implication.clone(), activation: b.activation, rules: members });
    }
    Ok(c)
}

/// A rule's 'and', 'or' and implied fuzzy sets need the block's conjunction, disjunction and
/// implication.
fn check_rule_operators(bname: &str, b: &RuleBlockSpec, r: &Rule, outputs: &[Out], output_specs: &[OutputSpec]) -> crate::Result<()> {
    let uses = |op: Op| r.antecedent.contains(&op);
    if uses(Op::And) && b.conjunction.is_none() {
        return Err(Error::new(bname, format!("rule {:?} uses 'and' but the block has no conjunction", r.text)));
    }
    if uses(Op::Or) && b.disjunction.is_none() {
        return Err(Error::new(bname, format!("rule {:?} uses 'or' but the block has no disjunction", r.text)));
    }
    for c in &r.consequents {
        let o = &outputs[c.output];
        if b.implication.is_none() && o.defuzzifier.is_some_and(|d| d.weighted_kind().is_none() && !matches!(d, Defuzzifier::CenterOfSets(_))) {
            return Err(Error::new(bname, format!("rule {:?} implies a fuzzy set of output {:?} but the block has no implication", r.text, output_specs[c.output].name)));
        }
    }
    Ok(())
}

/// The rules `members` of a General block in dependency order when some read an output
/// (chaining): a rule that writes an output comes before the rules that read it. A rule that
/// reads what it writes, or a cycle, is an error naming the block.
fn order_general_block(bname: &str, members: Vec<usize>, rules: &[Rule], output_specs: &[OutputSpec]) -> crate::Result<Vec<usize>> {
    let chained = members.iter().any(|&m| rules[m].reads().any(|v| matches!(v, VarRef::Output(_))));
    if !chained {
        return Ok(members);
    }
    let reads_written = |a: usize, c: usize| {
        let ra: &Rule = &rules[members[a]];
        let rc: &Rule = &rules[members[c]];
        ra.consequents.iter().any(|cq| rc.reads().any(|v| v == VarRef::Output(cq.output)))
    };
    for &m in &members {
        let r = &rules[m];
        if let Some(cq) = r.consequents.iter().find(|cq| r.reads().any(|v| v == VarRef::Output(cq.output))) {
            return Err(Error::new(bname, format!("rule {:?} reads output {:?}, which it writes", r.text, output_specs[cq.output].name)));
        }
    }
    let ord = topo(members.len(), reads_written)
        .map_err(|(a, c)| Error::new(bname, format!("rules {:?} and {:?} read each other's outputs (a cycle)", rules[members[a]].text, rules[members[c]].text)))?;
    Ok(ord.into_iter().map(|i| members[i]).collect())
}

/// Mark the outputs whose aggregated set can be sampled per term instead of per activation:
/// aggregation Maximum and one implication for every rule writing the output.
fn group_aggregations(outputs: &mut [Out], blocks: &[Block], rules: &[Rule]) {
    for (o, out) in outputs.iter_mut().enumerate() {
        if out.aggregation != Some(SNorm::Maximum) {
            continue;
        }
        let mut imps = blocks.iter().filter(|b| b.rules.iter().any(|&r| rules[r].consequents.iter().any(|c| c.output == o))).map(|b| &b.implication);
        if let Some(first) = imps.next() {
            if imps.all(|i| i == first) {
                out.grouped = Some(first.clone());
            }
        }
    }
}

/// Most stored samples (terms x abscissae) of one output's membership table.
const MAX_TABLE: usize = 1 << 16;

/// The sample abscissae of each output whose defuzzifier samples a set, and the membership
/// table of the outputs whose terms depend on x only (no Function term) and fit in
/// [`MAX_TABLE`]. Bisector samples from both ends (abscissae computed from max downwards) and
/// keeps evaluating its terms per sample.
fn tabulate_outputs(outputs: &mut [Out]) {
    for out in outputs.iter_mut() {
        let (lo, hi) = (out.lo, out.hi);
        out.grid = match out.defuzzifier {
            Some(Defuzzifier::Centroid(r) | Defuzzifier::Bisector(r) | Defuzzifier::MeanOfMaximum(r) | Defuzzifier::SmallestOfMaximum(r) | Defuzzifier::LargestOfMaximum(r) | Defuzzifier::CenterOfSums(r)) => {
                (0..r).map(|i| defuzzifier::midpoint(lo, hi, r, i)).collect()
            }
            Some(Defuzzifier::Discrete(_, n)) => (0..n).map(|i| defuzzifier::discrete_point(lo, hi, n, i)).collect(),
            _ => Vec::new(),
        };
        let n = out.grid.len();
        let static_terms = out.terms.iter().all(|t| t.kind() != "Function");
        let bisector = matches!(out.defuzzifier, Some(Defuzzifier::Bisector(_)));
        if n > 0 && !bisector && static_terms && n * out.terms.len() <= MAX_TABLE {
            let table: Vec<f64> = out.terms.iter().flat_map(|t| out.grid.iter().map(move |&x| t.membership(x, &[]))).collect();
            if table.iter().all(|m| m.is_finite()) {
                out.support = table
                    .chunks(n)
                    .map(|row| match row.iter().position(|&m| m != 0.0) {
                        Some(a) => (a, n - row.iter().rev().position(|&m| m != 0.0).unwrap_or(0)),
                        None => (0, 0),
                    })
                    .collect();
                out.table = table;
            }
        }
    }
}

/// The blocks in evaluation order: a block that writes an output before the blocks that read
/// it (written order otherwise); a cycle is an error naming both blocks.
fn block_order(block_specs: &[RuleBlockSpec], blocks: &[Block], rules: &[Rule], n_outputs: usize) -> crate::Result<Vec<usize>> {
    let writes = |b: &Block, o: usize| b.rules.iter().any(|&r| rules[r].consequents.iter().any(|c| c.output == o));
    let reads = |b: &Block, o: usize| b.rules.iter().any(|&r| rules[r].reads().any(|v| v == VarRef::Output(o)));
    topo(blocks.len(), |a, c| (0..n_outputs).any(|o| writes(&blocks[a], o) && reads(&blocks[c], o))).map_err(|(a, c)| {
        let label = |i: usize| if block_specs[i].name.is_empty() { format!("{}", i + 1) } else { format!("{} ({:?})", i + 1, block_specs[i].name) };
        Error::new("rule blocks", format!("blocks {} and {} read each other's outputs (a cycle)", label(a), label(c)))
    })
}

/// Per rule, the membership-cache slots of its antecedent when that is a plain conjunction of
/// enabled input propositions without hedges (the common case, evaluated as a fold).
fn conjunction_slots(rules: &[Rule], slots: &[Vec<usize>], inputs: &[In]) -> Vec<Option<Vec<usize>>> {
    rules
        .iter()
        .zip(slots)
        .map(|(r, s)| {
            let plain = r.antecedent.iter().all(|op| matches!(op, Op::Prop(_) | Op::And))
                && r.propositions.iter().all(|p| p.hedges.is_empty() && matches!(p.var, VarRef::Input(i) if inputs[i].enabled) && p.term.is_some());
            plain.then(|| r.antecedent.iter().filter_map(|op| if let Op::Prop(k) = op { Some(s[*k as usize]) } else { None }).collect())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::super::*;
    use crate::fuzzy::defuzzifier::WeightedKind;
    use alloc::{string::ToString, vec};

    #[test]
    fn construction_errors_name_the_culprit() {
        let mut s = dimmer(false);
        s.outputs[0].aggregation = None;
        assert_eq!(Engine::new(s).unwrap_err().to_string(), "output \"Power\": Centroid needs an aggregation s-norm");
        let mut s = dimmer(false);
        s.blocks[0].rules.push("if Ambient is DARK and Ambient is BRIGHT then Power is LOW".into());
        assert!(Engine::new(s).unwrap_err().to_string().contains("uses 'and' but the block has no conjunction"));
        let mut s = dimmer(false);
        s.blocks[0].implication = None;
        assert!(Engine::new(s).unwrap_err().to_string().contains("has no implication"));
        let mut s = dimmer(false);
        s.blocks[0].rules.push("if Ambient is DIM then Power is LOW".into());
        let e = Engine::new(s).unwrap_err().to_string();
        assert!(e.starts_with("rule block 1: rule: variable \"Ambient\" has no term \"DIM\""), "{e}");
        let mut s = dimmer(false);
        s.inputs[0].terms[1].kind = "Constant".into();
        s.inputs[0].terms[1].params = vec![1.0];
        assert!(Engine::new(s).unwrap_err().to_string().contains("is a consequent term"));
        let mut s = dimmer(false);
        s.inputs[0].min = 2.0;
        assert!(Engine::new(s).unwrap_err().to_string().starts_with("input \"Ambient\": range must have min <= max"));
        let mut s = dimmer(false);
        s.inputs[0].name = "my var".into();
        assert!(Engine::new(s).unwrap_err().to_string().contains("must be a non-empty word"));
        let mut s = dimmer(true);
        s.outputs[0].defuzzifier = Some(Defuzzifier::WeightedAverage(WeightedKind::Tsukamoto));
        assert!(Engine::new(s).unwrap_err().to_string().contains("cannot be a Tsukamoto consequent"));
        let mut s = dimmer(true);
        s.blocks[0].rules.push("if Power is HIGH then Power is LOW".into());
        assert!(Engine::new(s).unwrap_err().to_string().contains("which it writes"));
        let e = Engine::new(dimmer(true)).unwrap();
        let mut ws = e.workspace();
        assert_eq!(e.evaluate(&[1.0, 2.0], &mut [0.0], &mut ws).unwrap_err().to_string(), "inputs: expected 1 values, got 2");
    }
}
