//! Evaluation of a compiled [`Engine`]: fuzzify the inputs, activate the rule blocks
//! (`activate`), aggregate and defuzzify (`aggregate`), in a preallocated [`Workspace`] (no
//! allocation, no string lookup).

use super::activate::Act;
use super::block::ROWS;
use super::Engine;
use crate::fuzzy::defuzzifier::Defuzzifier;
use crate::Error;
#[cfg(not(feature = "std"))]
#[allow(unused_imports)]
use num_traits::Float;
use alloc::{format, vec, vec::Vec};

/// Scratch space of one evaluation thread, and the state lock-previous needs.
#[derive(Clone, Debug)]
pub struct Workspace {
    pub(super) values: Vec<f64>,
    pub(super) mu: Vec<f64>,
    pub(super) acc: Vec<f64>,
    pub(super) hits: Vec<u32>,
    pub(super) count: Vec<u32>,
    pub(super) acts: Vec<Act>,
    pub(super) stack: Vec<f64>,
    pub(super) degrees: Vec<f64>,
    pub(super) picked: Vec<bool>,
    pub(super) prev: Vec<f64>,
    /// The aggregated set of a tabulated output at its sample abscissae.
    pub(super) agg: Vec<f64>,
    /// Per rule, the degree it fired with in the last detailed evaluation (0: did not fire).
    pub(super) fired: Vec<f64>,
    /// Scratch of exact defuzzification: knots, lines, pieces (grown on first use, then
    /// reused).
    pub(super) exact: (Vec<f64>, Vec<(f64, f64)>, Vec<crate::fuzzy::exact::Piece>),
}

/// How one evaluation came about, written by [`Engine::evaluate_detail`] into buffers the
/// caller owns (sizes from [`Engine::detail_sizes`]).
#[derive(Debug)]
pub struct Detail<'a> {
    /// Per input term (inputs in order, each input's terms in order): its degree at the input
    /// (0 for a disabled input).
    pub membership: &'a mut [f64],
    /// Per rule ([`Engine::rules`] order): weight x degree of the antecedent (fuzzylite's
    /// activation degree; NaN for a NaN input).
    pub activation: &'a mut [f64],
    /// Per rule: the degree it fired into its consequents with, after the firing threshold and
    /// the block's activation method (Proportional: divided by the sum); 0 when it did not fire.
    pub firing: &'a mut [f64],
    /// Per output term (outputs in order): its aggregated activation, 0 when no rule
    /// activated it.
    pub term_degree: &'a mut [f64],
    /// Per output term of a weighted output: its value z (Takagi-Sugeno: the consequent's value
    /// at the inputs; Tsukamoto: where it reaches its degree; centre of sets: its centroid),
    /// NaN when not activated or for a sampled output.
    pub term_value: &'a mut [f64],
    /// The aggregated set of each sampled output at [`Engine::sample_grid`], outputs
    /// concatenated in order (all 0 when no rule activated it).
    pub aggregated: &'a mut [f64],
    /// Per output: true when no rule activated it, so that it took its no-rule-fired value.
    pub fell_back: &'a mut [bool],
}

/// The buffer sizes of a [`Detail`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DetailSizes {
    pub membership: usize,
    pub rules: usize,
    pub output_terms: usize,
    pub samples: usize,
    pub outputs: usize,
}

impl Workspace {
    /// The scratch of exact defuzzification, emptied.
    pub(super) fn take_exact(&mut self) -> (Vec<f64>, Vec<(f64, f64)>, Vec<crate::fuzzy::exact::Piece>) {
        let (mut k, mut l, mut p) = core::mem::take(&mut self.exact);
        k.clear();
        l.clear();
        p.clear();
        (k, l, p)
    }

    pub(super) fn put_exact(&mut self, k: Vec<f64>, l: Vec<(f64, f64)>, p: Vec<crate::fuzzy::exact::Piece>) {
        self.exact = (k, l, p);
    }

    /// Whether some rule activated output `o` in the last evaluation (false: the output took
    /// its no-rule-fired value).
    pub fn activated(&self, o: usize) -> bool {
        self.count[o] > 0
    }
}


impl Engine {
    /// A workspace sized for this engine (allocate once, reuse for every evaluation).
    pub fn workspace(&self) -> Workspace {
        let nv = self.inputs.len() + self.outputs.len();
        Workspace {
            values: vec![f64::NAN; nv],
            mu: vec![0.0; self.n_mu],
            acc: vec![0.0; self.n_acc],
            hits: vec![0; self.n_acc],
            count: vec![0; self.outputs.len()],
            acts: Vec::with_capacity(self.n_acts),
            stack: vec![0.0; self.stack + 1],
            degrees: vec![0.0; self.rules.len()],
            picked: vec![false; self.rules.len()],
            prev: vec![f64::NAN; self.outputs.len()],
            agg: vec![0.0; self.outputs.iter().filter(|o| !o.table.is_empty()).map(|o| o.grid.len()).max().unwrap_or(0)],
            fired: vec![0.0; self.rules.len()],
            exact: (Vec::new(), Vec::new(), Vec::new()),
        }
    }


    fn set_inputs(&self, x: &[f64], ws: &mut Workspace) {
        for (i, v) in self.inputs.iter().enumerate() {
            let xi = if v.lock && !x[i].is_nan() { x[i].clamp(v.lo, v.hi) } else { x[i] };
            ws.values[i] = xi;
        }
        for (i, v) in self.inputs.iter().enumerate() {
            if !v.enabled {
                continue;
            }
            let xi = ws.values[i];
            for (t, term) in v.terms.iter().enumerate() {
                ws.mu[v.mu + t] = v.fuzzifier.degree(term, xi, &ws.values);
            }
        }
    }


    /// Evaluate at inputs `x` (length n_inputs) into `out` (length n_outputs).
    pub fn evaluate(&self, x: &[f64], out: &mut [f64], ws: &mut Workspace) -> crate::Result<()> {
        self.run::<false>(x, out, ws)
    }

    /// The sizes of the buffers of a [`Detail`].
    pub fn detail_sizes(&self) -> DetailSizes {
        DetailSizes { membership: self.n_mu, rules: self.rules.len(), output_terms: self.n_acc, samples: self.outputs.iter().map(|o| o.grid.len()).sum(), outputs: self.outputs.len() }
    }

    /// The abscissae at which output `o`'s defuzzifier samples its aggregated set (empty for
    /// weighted defuzzifiers and centre of sets): the grid of [`Detail::aggregated`].
    pub fn sample_grid(&self, o: usize) -> &[f64] {
        &self.outputs[o].grid
    }

    /// Like [`evaluate`](Self::evaluate), and writes how the outputs came about into `detail`
    /// (buffers sized by [`detail_sizes`](Self::detail_sizes)). The outputs are the ones
    /// `evaluate` gives.
    pub fn evaluate_detail(&self, x: &[f64], out: &mut [f64], ws: &mut Workspace, detail: &mut Detail<'_>) -> crate::Result<()> {
        let z = self.detail_sizes();
        let lens = [detail.membership.len(), detail.activation.len(), detail.firing.len(), detail.term_degree.len(), detail.term_value.len(), detail.aggregated.len(), detail.fell_back.len()];
        let want = [z.membership, z.rules, z.rules, z.output_terms, z.output_terms, z.samples, z.outputs];
        if lens != want {
            return Err(Error::new("detail", format!("expected buffers of {want:?} values, got {lens:?}")));
        }
        self.run::<true>(x, out, ws)?;
        for v in &self.inputs {
            for t in 0..v.terms.len() {
                detail.membership[v.mu + t] = if v.enabled { ws.mu[v.mu + t] } else { 0.0 };
            }
        }
        detail.activation.copy_from_slice(&ws.degrees);
        detail.firing.copy_from_slice(&ws.fired);
        let mut k = 0;
        for (o, v) in self.outputs.iter().enumerate() {
            detail.fell_back[o] = v.enabled && ws.count[o] == 0;
            let weighted = v.defuzzifier.is_some_and(|d| d.weighted_kind().is_some() || matches!(d, Defuzzifier::CenterOfSets(_)));
            for t in 0..v.terms.len() {
                let hit = ws.hits[v.acc + t] > 0;
                detail.term_degree[v.acc + t] = if hit { ws.acc[v.acc + t] } else { 0.0 };
                detail.term_value[v.acc + t] = if weighted { self.weighted_term(o, t, ws, &ws.values).map_or(f64::NAN, |(_, z)| z) } else { f64::NAN };
            }
            let n = v.grid.len();
            let set = &mut detail.aggregated[k..k + n];
            if v.enabled && ws.count[o] > 0 {
                let mu = self.aggregated_at(o, ws);
                set.iter_mut().zip(&v.grid).for_each(|(m, &x)| *m = mu(x));
            } else {
                set.iter_mut().for_each(|m| *m = 0.0);
            }
            k += n;
        }
        Ok(())
    }

    fn run<const DETAIL: bool>(&self, x: &[f64], out: &mut [f64], ws: &mut Workspace) -> crate::Result<()> {
        if x.len() != self.inputs.len() {
            return Err(Error::new("inputs", format!("expected {} values, got {}", self.inputs.len(), x.len())));
        }
        if out.len() != self.outputs.len() {
            return Err(Error::new("outputs", format!("expected room for {} values, got {}", self.outputs.len(), out.len())));
        }
        self.set_inputs(x, ws);
        self.activate_blocks::<DETAIL>(ws);
        let ni = self.inputs.len();
        for (o, v) in self.outputs.iter().enumerate() {
            if !v.enabled {
                out[o] = ws.values[ni + o];
                continue;
            }
            let mut y = if ws.count[o] == 0 {
                if v.lock_previous && !ws.prev[o].is_nan() { ws.prev[o] } else { v.default }
            } else {
                self.defuzzify(o, ws)
            };
            if v.lock && !y.is_nan() {
                y = y.clamp(v.lo, v.hi);
            }
            if y.is_finite() {
                ws.prev[o] = y;
            }
            ws.values[ni + o] = y;
            out[o] = y;
        }
        Ok(())
    }

    /// Firing strength (weight x antecedent) of every rule, in the order of
    /// [`rules`](Self::rules), at `x`; 0 below the firing threshold. The degrees before any
    /// activation method other than General; used by the regressor of adaptive systems.
    pub fn firing(&self, x: &[f64], ws: &mut Workspace, degrees: &mut [f64]) -> crate::Result<()> {
        if x.len() != self.inputs.len() {
            return Err(Error::new("inputs", format!("expected {} values, got {}", self.inputs.len(), x.len())));
        }
        self.set_inputs(x, ws);
        self.activate_blocks::<false>(ws);
        let th = self.spec.firing_threshold;
        for (d, w) in degrees.iter_mut().zip(&ws.degrees) {
            *d = if *w > 0.0 && *w >= th { *w } else { 0.0 };
        }
        Ok(())
    }

    /// Rows of `x` (row-major, n x n_inputs) into rows of `out` (n x n_outputs); in parallel
    /// over rows unless an output is lock-previous (then in order, one workspace).
    pub fn evaluate_rows(&self, x: &[f64], out: &mut [f64]) -> crate::Result<()> {
        let (ni, no) = (self.inputs.len().max(1), self.outputs.len());
        let n = if self.inputs.is_empty() { out.len() / no.max(1) } else { x.len() / ni };
        if x.len() != n * self.inputs.len() || out.len() != n * no {
            return Err(Error::new("x", format!("expected {} x {} inputs and {} x {} outputs, got {} and {}", n, self.inputs.len(), n, no, x.len(), out.len())));
        }
        if no == 0 {
            return Ok(());
        }
        if self.blockable() {
            let (rows_x, rows_o) = (ROWS * ni, ROWS * no);
            #[cfg(feature = "std")]
            if n >= 2 * ROWS {
                use rayon::prelude::*;
                // 16 blocks a task: few enough tasks to spread over the threads, each long
                // enough to make its scratch worth allocating
                out.par_chunks_mut(16 * rows_o).zip(x.par_chunks(16 * rows_x)).for_each_init(|| self.block_scratch(), |bs, (o, xi)| self.evaluate_blocks(xi, o, bs));
                return Ok(());
            }
            self.evaluate_blocks(x, out, &mut self.block_scratch());
            return Ok(());
        }
        #[cfg(feature = "std")]
        if !self.is_stateful() && n >= 64 && !self.inputs.is_empty() {
            use rayon::prelude::*;
            return out
                .par_chunks_mut(no)
                .zip(x.par_chunks(ni))
                .with_min_len(256)
                .try_for_each_init(|| self.workspace(), |ws, (o, xi)| self.evaluate(xi, o, ws));
        }
        let mut ws = self.workspace();
        for (k, o) in out.chunks_mut(no).enumerate() {
            self.evaluate(&x[k * self.inputs.len()..(k + 1) * self.inputs.len()], o, &mut ws)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::super::*;
    use crate::fuzzy::defuzzifier::WeightedKind;
    use crate::fuzzy::{Fuzzifier, SNorm, TNorm};
    use alloc::{vec, vec::Vec};
    use proptest::prelude::*;

    /// Golden outputs of fuzzylite when ADAPTFUZZ_CONFORMANCE is set (the Python suite covers
    /// every file; this one checks the core without the parsers).
    #[test]
    fn simple_dimmer_matches_fuzzylite() {
        let Ok(dir) = std::env::var("ADAPTFUZZ_CONFORMANCE") else {
            eprintln!("skipped: ADAPTFUZZ_CONFORMANCE is not set");
            return;
        };
        for (file, sugeno, tol) in [("mamdani_SimpleDimmer.fld", false, 1e-4), ("takagi-sugeno_SimpleDimmer.fld", true, 1e-7)] {
            let e = Engine::new(dimmer(sugeno)).unwrap();
            let text = std::fs::read_to_string(format!("{dir}/{file}")).unwrap();
            for line in text.lines().skip(1) {
                let v: Vec<f64> = line.split_whitespace().map(|t| t.parse().unwrap()).collect();
                let y = eval1(&e, &v[..1]);
                assert!((y.is_nan() && v[1].is_nan()) || (y - v[1]).abs() <= tol, "{file} at {}: {y} vs {}", v[0], v[1]);
            }
        }
    }

    #[test]
    fn dimmer_values_and_defaults() {
        let m = Engine::new(dimmer(false)).unwrap();
        let s = Engine::new(dimmer(true)).unwrap();
        assert_eq!(m.kind(), "Mamdani");
        assert_eq!(s.kind(), "TakagiSugeno");
        assert!((eval1(&m, &[0.25]) - 0.75).abs() < 1e-12);
        assert!((eval1(&s, &[0.375]) - 0.625).abs() < 1e-12);
        // no rule fires: the default (NaN), or the previous value with lock-previous
        assert!(eval1(&m, &[0.0]).is_nan());
        assert!(eval1(&s, &[f64::NAN]).is_nan());
        let mut spec = dimmer(true);
        spec.outputs[0].default = 0.1;
        assert_eq!(eval1(&Engine::new(spec.clone()).unwrap(), &[1.0]), 0.1);
        spec.outputs[0].lock_previous = true;
        let e = Engine::new(spec).unwrap();
        let mut ws = e.workspace();
        let mut out = [0.0];
        e.evaluate(&[0.375], &mut out, &mut ws).unwrap();
        e.evaluate(&[1.0], &mut out, &mut ws).unwrap();
        assert!((out[0] - 0.625).abs() < 1e-12);
        // lock-range on the input clamps before fuzzification
        let mut spec = dimmer(true);
        spec.inputs[0].lock_range = true;
        spec.inputs[0].min = 0.3;
        assert!((eval1(&Engine::new(spec).unwrap(), &[-5.0]) - eval1(&s, &[0.3])).abs() < 1e-15);
    }

    #[test]
    fn defuzzifiers_weights_hedges_activation() {
        let mut spec = dimmer(false);
        for d in ["Bisector", "MeanOfMaximum", "SmallestOfMaximum", "LargestOfMaximum", "CenterOfSets", "CenterOfSums"] {
            spec.outputs[0].defuzzifier = Some(Defuzzifier::parse(d, 200, "").unwrap());
            let e = Engine::new(spec.clone()).unwrap();
            let y = eval1(&e, &[0.25]);
            assert!((y - 0.75).abs() < 1e-2, "{d}: {y}");
            let y = eval1(&e, &[0.4]);
            assert!((0.0..=1.0).contains(&y), "{d}: {y}");
        }
        // weight and hedges on a Sugeno system
        let mut spec = dimmer(true);
        spec.blocks[0].rules = vec!["if Ambient is very DARK then Power is HIGH with 0.5".into(), "if Ambient is not DARK then Power is LOW".into()];
        let e = Engine::new(spec.clone()).unwrap();
        let mu = 0.8f64; // DARK at 0.2
        let (w1, w2) = (0.5 * mu * mu, 1.0 - mu);
        assert!((eval1(&e, &[0.2]) - (w1 * 0.75 + w2 * 0.25) / (w1 + w2)).abs() < 1e-12);
        spec.outputs[0].defuzzifier = Some(Defuzzifier::WeightedSum(WeightedKind::TakagiSugeno));
        assert!((eval1(&Engine::new(spec.clone()).unwrap(), &[0.2]) - (w1 * 0.75 + w2 * 0.25)).abs() < 1e-12);
        // Highest(1): only the strongest rule
        spec.outputs[0].defuzzifier = Some(Defuzzifier::WeightedAverage(WeightedKind::TakagiSugeno));
        spec.blocks[0].activation = Activation::Highest(1);
        assert!((eval1(&Engine::new(spec.clone()).unwrap(), &[0.2]) - 0.75).abs() < 1e-12);
        spec.blocks[0].activation = Activation::Lowest(1);
        assert!((eval1(&Engine::new(spec.clone()).unwrap(), &[0.2]) - 0.25).abs() < 1e-12);
        spec.blocks[0].activation = Activation::Threshold(Comparison::Gt, 0.3);
        assert!((eval1(&Engine::new(spec.clone()).unwrap(), &[0.2]) - 0.75).abs() < 1e-12);
        spec.blocks[0].activation = Activation::First { n: 1, threshold: 0.0 };
        assert!((eval1(&Engine::new(spec.clone()).unwrap(), &[0.2]) - 0.75).abs() < 1e-12);
        spec.blocks[0].activation = Activation::Last { n: 1, threshold: 0.0 };
        assert!((eval1(&Engine::new(spec.clone()).unwrap(), &[0.2]) - 0.25).abs() < 1e-12);
        spec.blocks[0].activation = Activation::Proportional;
        assert!((eval1(&Engine::new(spec).unwrap(), &[0.2]) - (w1 * 0.75 + w2 * 0.25) / (w1 + w2)).abs() < 1e-12);
    }

    #[test]
    fn tsukamoto_linear_function_and_chaining() {
        // Tsukamoto: a ramp consequent gives z where the ramp reaches the degree
        let mut spec = dimmer(true);
        spec.outputs[0].terms = vec![TermSpec::new("LOW", "Ramp", &[1.0, 0.0]), TermSpec::new("MEDIUM", "Ramp", &[0.0, 1.0]), TermSpec::new("HIGH", "Ramp", &[0.0, 1.0])];
        spec.outputs[0].defuzzifier = Some(Defuzzifier::WeightedAverage(WeightedKind::Automatic));
        let e = Engine::new(spec).unwrap();
        assert_eq!(e.kind(), "Tsukamoto");
        assert!((eval1(&e, &[0.2]) - 0.8).abs() < 1e-12);
        // Linear and Function consequents (order one)
        let mut spec = dimmer(true);
        spec.outputs[0].terms = vec![TermSpec::new("LOW", "Linear", &[2.0, 1.0]), TermSpec { name: "MEDIUM".into(), kind: "Function".into(), params: vec![], text: "sin(Ambient)/Ambient".into() }, TermSpec::new("HIGH", "Constant", &[0.75])];
        let e = Engine::new(spec).unwrap();
        assert!((eval1(&e, &[0.75]) - 2.5).abs() < 1e-12);
        assert!((eval1(&e, &[0.5]) - 0.5f64.sin() / 0.5).abs() < 1e-12);
        // chaining: a second block reads the first output; written out of order on purpose
        let mut spec = dimmer(true);
        spec.outputs.push(OutputSpec::new("Alarm", 0.0, 1.0, Defuzzifier::WeightedAverage(WeightedKind::TakagiSugeno), None, vec![TermSpec::new("ON", "Constant", &[1.0]), TermSpec::new("OFF", "Constant", &[0.0])]));
        let b0 = spec.blocks[0].clone();
        spec.blocks = vec![block(None, None, None, &["if Power is HIGH then Alarm is ON", "if Power is not HIGH then Alarm is OFF"]), b0];
        let e = Engine::new(spec).unwrap();
        let mut ws = e.workspace();
        let mut out = [0.0; 2];
        e.evaluate(&[0.2], &mut out, &mut ws).unwrap();
        // HIGH activated at 0.8 by the dimmer rule: Alarm = 0.8 * 1 + 0.2 * 0
        assert!((out[1] - 0.8).abs() < 1e-12, "{out:?}");
    }

    #[test]
    fn non_singleton_disabled_and_consequent_hedges() {
        // A Gaussian input set widens the support: at 0 (where no singleton rule fires) DARK now fires.
        let mut spec = dimmer(true);
        assert!(eval1(&Engine::new(spec.clone()).unwrap(), &[0.0]).is_nan());
        spec.inputs[0].fuzzifier = Fuzzifier::gaussian(0.05, TNorm::Minimum).unwrap();
        let y = eval1(&Engine::new(spec.clone()).unwrap(), &[0.0]);
        assert!((y - 0.75).abs() < 1e-12, "{y}");
        // a disabled input's propositions are 0: nothing fires, default
        spec.inputs[0].enabled = false;
        assert!(eval1(&Engine::new(spec).unwrap(), &[0.3]).is_nan());
        // hedge on the consequent modifies the degree: weights 0.8^2 and 0.2 at 0.2
        let mut spec = dimmer(true);
        spec.blocks[0].rules = vec!["if Ambient is DARK then Power is very HIGH".into(), "if Ambient is MEDIUM then Power is LOW".into()];
        let y = eval1(&Engine::new(spec).unwrap(), &[0.2]);
        let (w1, w2) = (0.8f64 * 0.8, 0.0); // MEDIUM(0.2) = 0
        assert!((y - (w1 * 0.75 + w2 * 0.25) / (w1 + w2)).abs() < 1e-12);
        // centre of sets: the activated terms' centroids weighted by their degrees
        let mut spec = dimmer(false);
        spec.outputs[0].defuzzifier = Some(Defuzzifier::CenterOfSets(1000));
        let y = eval1(&Engine::new(spec).unwrap(), &[0.3]);
        let (d, m) = (0.8, 0.2); // DARK(0.3), MEDIUM(0.3)
        assert!((y - (d * 0.75 + m * 0.5) / (d + m)).abs() < 1e-9, "{y}");
    }

    #[test]
    fn function_terms_as_membership_functions() {
        let mut spec = dimmer(false);
        spec.inputs[0].terms[0] = TermSpec { name: "DARK".into(), kind: "Function".into(), params: vec![], text: "max(0, 1 - 4 * abs(x - 0.25))".into() };
        spec.outputs[0].terms[2] = TermSpec { name: "HIGH".into(), kind: "Function".into(), params: vec![], text: "max(0, 1 - 4 * abs(x - 0.75))".into() };
        let e = Engine::new(spec).unwrap();
        let m = Engine::new(dimmer(false)).unwrap();
        for x in [0.1, 0.2, 0.3, 0.45] {
            assert!((eval1(&e, &[x]) - eval1(&m, &[x])).abs() < 1e-12, "at {x}");
        }
    }

    #[test]
    fn grouped_sampling_equals_per_activation_sampling() {
        // three rules on the same output term: per-term sampling (aggregation Maximum) must give
        // what sampling every activation gives
        let mut spec = dimmer(false);
        spec.blocks[0].rules = vec![
            "if Ambient is DARK then Power is HIGH".into(),
            "if Ambient is MEDIUM then Power is HIGH with 0.6".into(),
            "if Ambient is BRIGHT then Power is LOW".into(),
            "if Ambient is very MEDIUM then Power is MEDIUM".into(),
        ];
        for imp in TNorm::ALL {
            spec.blocks[0].implication = Some(imp.clone());
            let e = Engine::new(spec.clone()).unwrap();
            assert!(e.outputs[0].grouped.is_some());
            let mut ungrouped = e.clone();
            ungrouped.outputs[0].grouped = None;
            for i in 0..50 {
                let x = i as f64 / 49.0;
                let (a, b) = (eval1(&e, &[x]), eval1(&ungrouped, &[x]));
                assert!((a.is_nan() && b.is_nan()) || (a - b).abs() < 1e-12, "{imp:?} at {x}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn tabulated_sets_equal_sets_sampled_per_term() {
        // the membership table (with supports and the vectorised norms) against evaluating
        // every term at every sample, for each sampling defuzzifier and pair of norms
        let mut spec = dimmer(false);
        spec.blocks[0].rules.push("if Ambient is very MEDIUM then Power is HIGH with 0.6".into());
        for d in ["Centroid", "MeanOfMaximum", "SmallestOfMaximum", "LargestOfMaximum", "CenterOfSums", "DiscreteCentroid", "DiscreteBisector", "DiscreteMeanOfMaximum"] {
            for (imp, agg) in [(TNorm::Minimum, SNorm::Maximum), (TNorm::AlgebraicProduct, SNorm::Maximum), (TNorm::Minimum, SNorm::AlgebraicSum), (TNorm::HamacherProduct, SNorm::BoundedSum)] {
                spec.outputs[0].defuzzifier = Some(Defuzzifier::parse(d, 101, "").unwrap());
                spec.outputs[0].aggregation = Some(agg.clone());
                spec.blocks[0].implication = Some(imp.clone());
                let e = Engine::new(spec.clone()).unwrap();
                assert!(!e.outputs[0].table.is_empty(), "{d}");
                let mut plain = e.clone();
                plain.outputs[0].table.clear();
                for i in 0..60 {
                    let x = i as f64 / 59.0;
                    let (a, b) = (eval1(&e, &[x]), eval1(&plain, &[x]));
                    assert!((a.is_nan() && b.is_nan()) || (a - b).abs() < 1e-12, "{d} {imp:?} {agg:?} at {x}: {a} vs {b}");
                }
            }
        }
        // Bisector and Function terms keep sampling per term
        spec.outputs[0].defuzzifier = Some(Defuzzifier::Bisector(100));
        assert!(Engine::new(spec).unwrap().outputs[0].table.is_empty());
    }

    #[test]
    fn detail_reports_degrees_sets_and_fallback() {
        use crate::fuzzy::term::piecewise::triangle;
        let e = Engine::new(dimmer(false)).unwrap();
        let z = e.detail_sizes();
        assert_eq!(z, DetailSizes { membership: 3, rules: 3, output_terms: 3, samples: 200, outputs: 1 });
        let (mut mu, mut act, mut fir, mut td, mut tv, mut agg, mut fb) = (vec![0.0; 3], vec![0.0; 3], vec![0.0; 3], vec![0.0; 3], vec![0.0; 3], vec![0.0; 200], vec![false; 1]);
        let mut ws = e.workspace();
        let mut out = [0.0];
        let mut d = Detail { membership: &mut mu, activation: &mut act, firing: &mut fir, term_degree: &mut td, term_value: &mut tv, aggregated: &mut agg, fell_back: &mut fb };
        e.evaluate_detail(&[0.3], &mut out, &mut ws, &mut d).unwrap();
        assert_eq!(out[0], eval1(&e, &[0.3]));
        assert!((mu[0] - 0.8).abs() < 1e-12 && (mu[1] - 0.2).abs() < 1e-12 && mu[2] == 0.0, "{mu:?}");
        assert_eq!(act, mu);
        assert_eq!(fir, mu);
        // rule 1 writes HIGH (term 2), rule 2 MEDIUM (term 1)
        assert!((td[2] - 0.8).abs() < 1e-12 && (td[1] - 0.2).abs() < 1e-12 && td[0] == 0.0);
        assert!(tv.iter().all(|v| v.is_nan()) && !fb[0]);
        for (i, &x) in e.sample_grid(0).iter().enumerate() {
            let want = triangle(x, 0.5, 0.75, 1.0).min(0.8).max(triangle(x, 0.25, 0.5, 0.75).min(0.2));
            assert!((agg[i] - want).abs() < 1e-12, "at {x}");
        }
        let c: f64 = e.sample_grid(0).iter().zip(&agg).map(|(x, m)| x * m).sum::<f64>() / agg.iter().sum::<f64>();
        assert!((c - out[0]).abs() < 1e-12);
        // nothing fires at 0: fell back, empty set
        let mut d = Detail { membership: &mut mu, activation: &mut act, firing: &mut fir, term_degree: &mut td, term_value: &mut tv, aggregated: &mut agg, fell_back: &mut fb };
        e.evaluate_detail(&[0.0], &mut out, &mut ws, &mut d).unwrap();
        assert!(fb[0] && agg.iter().all(|m| *m == 0.0) && fir.iter().all(|f| *f == 0.0));
        // Sugeno: term values; Highest(1) fires one rule only though two are active
        let mut spec = dimmer(true);
        spec.blocks[0].activation = Activation::Highest(1);
        let e = Engine::new(spec).unwrap();
        let mut ws = e.workspace();
        let mut d = Detail { membership: &mut mu, activation: &mut act, firing: &mut fir, term_degree: &mut td, term_value: &mut tv, aggregated: &mut [], fell_back: &mut fb };
        e.evaluate_detail(&[0.3], &mut out, &mut ws, &mut d).unwrap();
        assert!((act[1] - 0.2).abs() < 1e-12 && fir[1] == 0.0 && (fir[0] - 0.8).abs() < 1e-12);
        assert!(tv[2] == 0.75 && tv[1].is_nan() && (out[0] - 0.75).abs() < 1e-12);
        let mut d = Detail { membership: &mut mu, activation: &mut act, firing: &mut fir, term_degree: &mut td, term_value: &mut tv, aggregated: &mut [0.0], fell_back: &mut fb };
        assert!(e.evaluate_detail(&[0.3], &mut out, &mut ws, &mut d).unwrap_err().to_string().starts_with("detail: expected buffers"));
    }

    #[test]
    fn hybrid_and_larsen_kinds() {
        let mut spec = dimmer(false);
        let ts = dimmer(true);
        let mut out2 = ts.outputs[0].clone();
        out2.name = "Power2".into();
        spec.outputs.push(out2);
        spec.blocks.push(RuleBlockSpec { rules: vec!["if Ambient is DARK then Power2 is HIGH".into(), "if Ambient is BRIGHT then Power2 is LOW".into()], implication: None, ..ts.blocks[0].clone() });
        let e = Engine::new(spec.clone()).unwrap();
        assert_eq!(e.kind(), "Hybrid");
        let mut ws = e.workspace();
        let mut out = [0.0; 2];
        e.evaluate(&[0.25], &mut out, &mut ws).unwrap();
        assert!((out[0] - 0.75).abs() < 1e-12 && (out[1] - 0.75).abs() < 1e-12, "{out:?}");
        spec.outputs.pop();
        spec.blocks.pop();
        spec.blocks[0].implication = Some(TNorm::AlgebraicProduct);
        assert_eq!(Engine::new(spec).unwrap().kind(), "Larsen");
    }

    #[test]
    fn rows_agree_with_single_evaluations() {
        let e = Engine::new(dimmer(false)).unwrap();
        let x: Vec<f64> = (0..1000).map(|i| i as f64 / 999.0).collect();
        let mut out = vec![0.0; 1000];
        e.evaluate_rows(&x, &mut out).unwrap();
        for (xi, yi) in x.iter().zip(&out) {
            let y = eval1(&e, &[*xi]);
            assert!((y.is_nan() && yi.is_nan()) || y == *yi);
        }
    }

    proptest! {
        #[test]
        fn mamdani_outputs_stay_in_range(x in -2.0f64..3.0, d in 0usize..7, s in 0usize..9, t in 0usize..7) {
            let mut spec = dimmer(false);
            spec.outputs[0].defuzzifier = Some(Defuzzifier::parse(["Centroid", "Bisector", "MeanOfMaximum", "SmallestOfMaximum", "LargestOfMaximum", "CenterOfSets", "CenterOfSums"][d], 101, "").unwrap());
            spec.outputs[0].aggregation = Some(SNorm::ALL[s].clone());
            spec.blocks[0].implication = Some(TNorm::ALL[t].clone());
            let e = Engine::new(spec).unwrap();
            let y = eval1(&e, &[x]);
            prop_assert!(y.is_nan() || (0.0..=1.0).contains(&y), "{y}");
            for xx in [f64::INFINITY, f64::NEG_INFINITY] {
                let y = eval1(&e, &[xx]);
                prop_assert!(y.is_nan() || (0.0..=1.0).contains(&y));
            }
        }
    }
}
