//! Evaluation of rows in blocks, for the common shape of system whose per-row work is small
//! (Takagi-Sugeno and Tsukamoto): stateless, every input a singleton whose terms depend on x
//! only, every rule a plain conjunction of input propositions in a General block, every output
//! weighted (average or sum) without hedged consequents. Stage by stage over a block of rows,
//! in structure-of-arrays form (each term's membership over the block's inputs, each rule's
//! degree over the block), with the norm chosen once per loop instead of once per row.
//!
//! Every value is what [`Engine::evaluate`] computes for the row, with the same operations in
//! the same order: the block path changes how the loops run, not what they compute.

use super::{Engine, ZMode};
use crate::fuzzy::defuzzifier::Defuzzifier;
use crate::fuzzy::fuzzification::Fuzzifier;
use crate::fuzzy::term::piecewise as p;
use crate::fuzzy::term::{Shape, Term};
use crate::fuzzy::TNorm;
use super::spec::Activation;
use alloc::{vec, vec::Vec};

/// Rows per block: the scratch of a block (memberships, degrees, accumulators) stays in L1.
pub(super) const ROWS: usize = 64;

/// The scratch of one thread's block evaluation, structure of arrays (slot s of row k at
/// s * ROWS + k).
#[derive(Clone, Debug)]
pub(super) struct BlockScratch {
    xs: Vec<f64>,
    mu: Vec<f64>,
    deg: Vec<f64>,
    nan: Vec<bool>,
    acc: Vec<f64>,
    hits: Vec<u32>,
    count: Vec<u32>,
    vals: Vec<f64>,
}

/// `out[k] = term(x[k])` for a term that depends on x only; the usual shapes as loops of
/// their own (the shape matched once per block), what [`Term::membership`] computes.
fn memberships(term: &Term, x: &[f64], out: &mut [f64]) {
    let h = term.height;
    match term.shape {
        Shape::Triangle(a, b, c) => x.iter().zip(out).for_each(|(&x, m)| *m = h * p::triangle(x, a, b, c)),
        Shape::Trapezoid(a, b, c, d) => x.iter().zip(out).for_each(|(&x, m)| *m = h * p::trapezoid(x, a, b, c, d)),
        Shape::Rectangle(a, b) => x.iter().zip(out).for_each(|(&x, m)| *m = h * p::rectangle(x, a, b)),
        _ => x.iter().zip(out).for_each(|(&x, m)| *m = term.membership(x, &[])),
    }
}

/// `v[k] = t(v[k], m[k])`, the usual t-norms as loops of their own.
fn conjoin(t: &TNorm, v: &mut [f64], m: &[f64]) {
    match t {
        TNorm::Minimum => v.iter_mut().zip(m).for_each(|(v, &m)| *v = TNorm::Minimum.apply(*v, m)),
        TNorm::AlgebraicProduct => v.iter_mut().zip(m).for_each(|(v, &m)| *v *= m),
        _ => v.iter_mut().zip(m).for_each(|(v, &m)| *v = t.apply(*v, m)),
    }
}

impl Engine {
    /// Whether [`evaluate_blocks`](Self::evaluate_blocks) applies (see the module text).
    pub(super) fn blockable(&self) -> bool {
        let static_term = |t: &Term| t.kind() != "Function";
        !self.inputs.is_empty()
            && !self.is_stateful()
            && !self.needs_acts
            && self.inputs.iter().all(|v| v.enabled && matches!(v.fuzzifier, Fuzzifier::Singleton) && v.terms.iter().all(static_term))
            && self.outputs.iter().all(|o| o.enabled && matches!(o.defuzzifier, Some(Defuzzifier::WeightedAverage(_) | Defuzzifier::WeightedSum(_))) && o.terms.iter().all(static_term))
            && self.blocks.iter().all(|b| b.enabled && matches!(b.activation, Activation::General))
            && self.conj.iter().all(|c| c.is_some())
            && self.rules.iter().all(|r| r.consequents.iter().all(|c| c.hedges.is_empty()))
    }

    pub(super) fn block_scratch(&self) -> BlockScratch {
        let (ni, no) = (self.inputs.len(), self.outputs.len());
        BlockScratch {
            xs: vec![0.0; ni * ROWS],
            mu: vec![0.0; self.n_mu * ROWS],
            deg: vec![0.0; ROWS],
            nan: vec![false; ROWS],
            acc: vec![0.0; self.n_acc * ROWS],
            hits: vec![0; self.n_acc * ROWS],
            count: vec![0; no * ROWS],
            vals: vec![f64::NAN; ni + no],
        }
    }

    /// Rows of `x` (row-major, whole rows) into rows of `out`, ROWS at a time; only for a
    /// [`blockable`](Self::blockable) engine.
    pub(super) fn evaluate_blocks(&self, x: &[f64], out: &mut [f64], bs: &mut BlockScratch) {
        let (ni, no) = (self.inputs.len(), self.outputs.len());
        for (xb, ob) in x.chunks(ni * ROWS).zip(out.chunks_mut(no * ROWS)) {
            self.evaluate_block(xb, ob, bs);
        }
    }

    fn evaluate_block(&self, x: &[f64], out: &mut [f64], bs: &mut BlockScratch) {
        let (ni, no) = (self.inputs.len(), self.outputs.len());
        let m = x.len() / ni;
        // inputs, clamped as evaluate clamps them
        for (i, v) in self.inputs.iter().enumerate() {
            let xs = &mut bs.xs[i * ROWS..i * ROWS + m];
            for (k, xi) in xs.iter_mut().enumerate() {
                let x = x[k * ni + i];
                *xi = if v.lock && !x.is_nan() { x.clamp(v.lo, v.hi) } else { x };
            }
        }
        for (i, v) in self.inputs.iter().enumerate() {
            for (t, term) in v.terms.iter().enumerate() {
                let s = v.mu + t;
                memberships(term, &bs.xs[i * ROWS..i * ROWS + m], &mut bs.mu[s * ROWS..s * ROWS + m]);
            }
        }
        bs.acc.iter_mut().for_each(|v| *v = 0.0);
        bs.hits.iter_mut().for_each(|v| *v = 0);
        bs.count.iter_mut().for_each(|v| *v = 0);
        let th = self.spec.firing_threshold;
        for &bi in &self.order {
            let b = &self.blocks[bi];
            let t = b.conjunction.as_ref().unwrap_or(&TNorm::Minimum);
            for &r in &b.rules {
                let Some(slots) = &self.conj[r] else { continue };
                let rule = &self.rules[r];
                let (deg, nan) = (&mut bs.deg[..m], &mut bs.nan[..m]);
                let first = &bs.mu[slots[0] * ROWS..slots[0] * ROWS + m];
                deg.copy_from_slice(first);
                nan.iter_mut().zip(first).for_each(|(n, v)| *n = v.is_nan());
                for &s in &slots[1..] {
                    let ms = &bs.mu[s * ROWS..s * ROWS + m];
                    nan.iter_mut().zip(ms).for_each(|(n, v)| *n |= v.is_nan());
                    conjoin(t, deg, ms);
                }
                let w = rule.weight;
                deg.iter_mut().zip(nan.iter()).for_each(|(d, &n)| *d = if n { f64::NAN } else { w * *d });
                for c in &rule.consequents {
                    let o = &self.outputs[c.output];
                    let slot = (o.acc + c.term) * ROWS;
                    let (acc, hits) = (&mut bs.acc[slot..slot + m], &mut bs.hits[slot..slot + m]);
                    let count = &mut bs.count[c.output * ROWS..c.output * ROWS + m];
                    let Some(agg) = &o.aggregation else {
                        // no aggregation: the sum, without branches (a row that does not fire
                        // keeps its accumulator)
                        for k in 0..m {
                            let d = deg[k];
                            let fires = d > 0.0 && d >= th;
                            acc[k] = if fires { acc[k] + d } else { acc[k] };
                            hits[k] += fires as u32;
                            count[k] += fires as u32;
                        }
                        continue;
                    };
                    for k in 0..m {
                        let d = deg[k];
                        if !(d > 0.0 && d >= th) {
                            continue;
                        }
                        acc[k] = if hits[k] > 0 { agg.apply(acc[k], d) } else { d };
                        hits[k] += 1;
                        count[k] += 1;
                    }
                }
            }
        }
        for k in 0..m {
            for i in 0..ni {
                bs.vals[i] = bs.xs[i * ROWS + k];
            }
            for (o, v) in self.outputs.iter().enumerate() {
                let mut y = if bs.count[o * ROWS + k] == 0 {
                    v.default
                } else {
                    let (mut sum, mut wsum) = (0.0, 0.0);
                    for (t, term) in v.terms.iter().enumerate() {
                        let s = (v.acc + t) * ROWS + k;
                        if bs.hits[s] == 0 {
                            continue;
                        }
                        let w = bs.acc[s];
                        let z = match (v.z[t], &term.shape) {
                            (ZMode::Crisp, Shape::Constant(c)) => *c,
                            (ZMode::Crisp, _) => term.membership(w, &bs.vals),
                            (ZMode::Tsukamoto, _) => term.tsukamoto(w),
                        };
                        sum += w * z;
                        wsum += w;
                    }
                    if matches!(v.defuzzifier, Some(Defuzzifier::WeightedAverage(_))) { sum / wsum } else { sum }
                };
                if v.lock && !y.is_nan() {
                    y = y.clamp(v.lo, v.hi);
                }
                bs.vals[ni + o] = y;
                out[k * no + o] = y;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::super::*;
    use super::ROWS;
    use crate::fuzzy::defuzzifier::WeightedKind;
    use crate::fuzzy::{SNorm, TNorm};
    use alloc::{vec, vec::Vec};
    use proptest::prelude::*;

    /// Engines of the block path's class: the Takagi-Sugeno dimmer and variations of each
    /// feature the path handles (two inputs and a t-norm, weights, lock-range, an aggregation,
    /// weighted sum, Linear and Tsukamoto consequents, a default).
    fn engines() -> Vec<Engine> {
        let mut specs = vec![dimmer(true)];
        let mut s = dimmer(true);
        s.inputs.push(InputSpec::new("Other", -1.0, 1.0, vec![TermSpec::new("NEG", "Trapezoid", &[-1.0, -1.0, -0.5, 0.25]), TermSpec::new("POS", "Gaussian", &[0.5, 0.3]), TermSpec::new("ZERO", "Rectangle", &[-0.2, 0.2])]));
        s.inputs[1].lock_range = true;
        s.outputs[0].terms[0] = TermSpec::new("LOW", "Linear", &[0.5, -0.25, 0.1]);
        s.outputs[0].default = -7.0;
        s.outputs[0].lock_range = true;
        s.outputs[0].min = 0.2;
        s.blocks[0].rules = vec!["if Ambient is DARK and Other is NEG then Power is HIGH with 0.7".into(), "if Ambient is MEDIUM and Other is POS then Power is MEDIUM".into(), "if Ambient is BRIGHT and Other is ZERO then Power is LOW".into(), "if Other is POS then Power is HIGH with 0.4".into()];
        for (t, agg, d) in [(TNorm::AlgebraicProduct, None, WeightedKind::TakagiSugeno), (TNorm::Minimum, Some(SNorm::Maximum), WeightedKind::TakagiSugeno), (TNorm::HamacherProduct, Some(SNorm::AlgebraicSum), WeightedKind::Automatic)] {
            s.blocks[0].conjunction = Some(t);
            s.outputs[0].aggregation = agg;
            for sum in [false, true] {
                s.outputs[0].defuzzifier = Some(if sum { Defuzzifier::WeightedSum(d) } else { Defuzzifier::WeightedAverage(d) });
                specs.push(s.clone());
            }
        }
        let mut s = dimmer(true);
        s.outputs[0].terms = vec![TermSpec::new("LOW", "Ramp", &[1.0, 0.0]), TermSpec::new("MEDIUM", "SShape", &[0.0, 1.0]), TermSpec::new("HIGH", "Concave", &[0.0, 1.0])];
        s.outputs[0].defuzzifier = Some(Defuzzifier::WeightedAverage(WeightedKind::Automatic));
        specs.push(s);
        specs.into_iter().map(|s| Engine::new(s).unwrap()).collect()
    }

    #[test]
    fn the_block_path_takes_its_class_and_leaves_the_rest() {
        assert!(engines().iter().all(Engine::blockable));
        assert!(!Engine::new(dimmer(false)).unwrap().blockable());
        let mut s = dimmer(true);
        s.blocks[0].rules[0] = "if Ambient is very DARK then Power is HIGH".into();
        assert!(!Engine::new(s).unwrap().blockable());
        let mut s = dimmer(true);
        s.outputs[0].lock_previous = true;
        assert!(!Engine::new(s).unwrap().blockable());
    }

    fn value() -> impl Strategy<Value = f64> {
        prop_oneof![6 => -1.5f64..1.5, 1 => Just(f64::NAN), 1 => Just(f64::INFINITY), 1 => Just(f64::NEG_INFINITY), 1 => prop::sample::select(vec![0.0, 0.25, 0.5, 0.75, 1.0, -0.5, -0.2, 0.2])]
    }

    proptest! {
        /// Block evaluation equals row-by-row evaluation bit for bit, on blocks both full and
        /// partial, at NaN and infinite inputs too.
        #[test]
        fn blocks_equal_rows_bit_for_bit(x in prop::collection::vec(value(), 2 * (2 * ROWS + 5))) {
            for e in engines() {
                let ni = e.n_inputs();
                let n = x.len() / 2;
                let x = &x[..n * ni];
                let mut blocks = vec![0.0; n];
                e.evaluate_blocks(x, &mut blocks, &mut e.block_scratch());
                let mut ws = e.workspace();
                for k in 0..n {
                    let mut y = [0.0];
                    e.evaluate(&x[k * ni..(k + 1) * ni], &mut y, &mut ws).unwrap();
                    prop_assert_eq!(y[0].to_bits(), blocks[k].to_bits(), "row {} at {:?}: {} vs {}", k, &x[k * ni..(k + 1) * ni], y[0], blocks[k]);
                }
                let mut rows = vec![0.0; n];
                e.evaluate_rows(x, &mut rows).unwrap();
                prop_assert!(rows.iter().zip(&blocks).all(|(a, b)| a.to_bits() == b.to_bits()));
            }
        }
    }
}
