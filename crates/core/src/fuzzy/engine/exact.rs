//! Exact defuzzification in the engine (resolution "exact"): the aggregated set of an output
//! split into its linear pieces (see [`crate::fuzzy::exact`]) instead of sampled. The
//! compiler admits it for piecewise-linear terms, implications Minimum, AlgebraicProduct or
//! none, and aggregation Maximum or UnboundedSum (centre of sums adds the implied sets).

use super::evaluate::Workspace;
use super::{Block, Engine, Out};
use crate::fuzzy::defuzzifier::Defuzzifier;
use crate::fuzzy::exact::{self, Which};
use crate::fuzzy::rule::Rule;
use crate::fuzzy::term::Term;
use crate::fuzzy::{SNorm, TNorm};
use crate::Error;
use alloc::{format, vec::Vec};

/// The exact centroid of one term over [lo, hi] (centre of sets); NaN when its area is 0.
pub(super) fn term_centroid(term: &Term, lo: f64, hi: f64) -> f64 {
    let mut knots = Vec::new();
    term.breakpoints(&mut knots);
    exact::tidy(&mut knots, lo, hi);
    let mut pieces = Vec::new();
    exact::linearize(|x| term.membership(x, &[]), &knots, &mut pieces);
    exact::centroid(&pieces)
}

/// Exact outputs need piecewise-linear terms, an aggregation whose result stays piecewise
/// linear, and implications that keep it so; errors name the output, term or block.
pub(super) fn check(outputs: &[Out], blocks: &[Block], rules: &[Rule], names: &[&str]) -> crate::Result<()> {
    for (o, out) in outputs.iter().enumerate() {
        let Some(d) = out.defuzzifier.filter(|d| d.is_exact()) else { continue };
        let f = format!("output {:?}", names[o]);
        if let Some(t) = out.terms.iter().find(|t| !t.is_piecewise_linear()) {
            return Err(Error::new(&format!("{f} term {:?}", t.name), format!("{} exact needs piecewise-linear terms (Triangle, Trapezoid, Rectangle, Ramp, Binary, Discrete, Piecewise, InversePiecewise, GeneralPiecewise), not {}", d.name(), t.kind())));
        }
        if d.samples_aggregate() && !matches!(out.aggregation, Some(SNorm::Maximum | SNorm::UnboundedSum)) {
            let got = out.aggregation.as_ref().map_or_else(|| "none".into(), |s| s.to_text());
            return Err(Error::new(&f, format!("{} exact needs aggregation Maximum or UnboundedSum, got {got}", d.name())));
        }
        if matches!(d, Defuzzifier::CenterOfSets(_)) {
            continue;
        }
        for (bi, b) in blocks.iter().enumerate() {
            let writes = b.rules.iter().any(|&r| rules[r].consequents.iter().any(|c| c.output == o));
            if writes && !matches!(b.implication, None | Some(TNorm::Minimum | TNorm::AlgebraicProduct)) {
                let got = b.implication.as_ref().map_or_else(|| "none".into(), |t| t.to_text());
                return Err(Error::new(&format!("rule block {}", bi + 1), format!("{} exact on output {:?} needs implication Minimum or AlgebraicProduct, got {got}", d.name(), names[o])));
            }
        }
    }
    Ok(())
}

impl Engine {
    /// Every activation of output `o` as its aggregated set combines them: (term, degree,
    /// implication).
    fn contributions(&self, o: usize, ws: &Workspace, mut f: impl FnMut(usize, f64, Option<&TNorm>)) {
        let out = &self.outputs[o];
        let sum = matches!(out.defuzzifier, Some(Defuzzifier::CenterOfSums(_)));
        match (&out.grouped, sum) {
            (Some(imp), false) => {
                for t in 0..out.terms.len() {
                    if ws.hits[out.acc + t] > 0 {
                        f(t, ws.acc[out.acc + t], imp.as_ref());
                    }
                }
            }
            _ => {
                for a in ws.acts.iter().filter(|a| a.out == o) {
                    f(a.term, a.degree, self.blocks[a.block].implication.as_ref());
                }
            }
        }
    }

    /// The exact defuzzification of output `o` (some rule activated it).
    pub(super) fn defuzzify_exact(&self, o: usize, d: Defuzzifier, ws: &mut Workspace) -> f64 {
        let out = &self.outputs[o];
        let (lo, hi) = (out.lo, out.hi);
        let (mut knots, mut lines, mut pieces) = ws.take_exact();
        self.contributions(o, ws, |t, _, _| out.terms[t].breakpoints(&mut knots));
        exact::tidy(&mut knots, lo, hi);
        // between two breakpoints every implied set is made of lines: where two cross, the
        // aggregate may bend
        for i in 0..knots.len() - 1 {
            let (u, v) = (knots[i], knots[i + 1]);
            lines.clear();
            self.contributions(o, ws, |t, deg, imp| {
                let (m, c) = exact::line(|x| out.terms[t].membership(x, &[]), u, v);
                match imp {
                    Some(TNorm::AlgebraicProduct) => lines.push((deg * m, deg * c)),
                    Some(_) => lines.extend_from_slice(&[(m, c), (0.0, deg)]),
                    None => lines.push((m, c)),
                }
            });
            exact::crossings(u, v, &lines, &mut knots);
        }
        exact::tidy(&mut knots, lo, hi);
        exact::linearize(self.aggregated_at(o, ws), &knots, &mut pieces);
        let y = match d {
            Defuzzifier::Centroid(_) | Defuzzifier::CenterOfSums(_) => exact::centroid(&pieces),
            Defuzzifier::Bisector(_) => exact::bisector(&pieces),
            Defuzzifier::MeanOfMaximum(_) => exact::maximum(&pieces, Which::Mean),
            Defuzzifier::SmallestOfMaximum(_) => exact::maximum(&pieces, Which::Smallest),
            Defuzzifier::LargestOfMaximum(_) => exact::maximum(&pieces, Which::Largest),
            _ => f64::NAN,
        };
        ws.put_exact(knots, lines, pieces);
        y
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::super::*;
    use alloc::string::ToString;

    #[test]
    fn exact_engine_agrees_with_fine_sampling_and_closed_forms() {
        for d in ["Centroid", "Bisector", "MeanOfMaximum", "SmallestOfMaximum", "LargestOfMaximum", "CenterOfSums"] {
            for imp in [TNorm::Minimum, TNorm::AlgebraicProduct] {
                for agg in [SNorm::Maximum, SNorm::UnboundedSum] {
                    let mut spec = dimmer(false);
                    spec.blocks[0].implication = Some(imp.clone());
                    spec.outputs[0].aggregation = Some(agg.clone());
                    spec.outputs[0].defuzzifier = Some(Defuzzifier::parse_text(&alloc::format!("{d} exact")).unwrap());
                    let e = Engine::new(spec.clone()).unwrap();
                    spec.outputs[0].defuzzifier = Some(Defuzzifier::parse_text(&alloc::format!("{d} 100000")).unwrap());
                    let s = Engine::new(spec).unwrap();
                    for i in 0..23 {
                        let x = i as f64 / 22.0;
                        let (a, b) = (eval1(&e, &[x]), eval1(&s, &[x]));
                        // the sampled maxima and bisector are off by up to a cell (1e-5), the centroids by its square
                        let tol = if d.starts_with("Cent") { 1e-8 } else { 2e-5 };
                        assert!((a.is_nan() && b.is_nan()) || (a - b).abs() < tol, "{d} {imp:?} {agg:?} at {x}: exact {a} vs sampled {b}");
                    }
                }
            }
        }
        // one rule at full degree: the output is its triangle (0.5, 0.75, 1.0), centroid 0.75
        let mut spec = dimmer(false);
        spec.outputs[0].defuzzifier = Some(Defuzzifier::parse_text("Centroid exact").unwrap());
        let e = Engine::new(spec).unwrap();
        assert!((eval1(&e, &[0.25]) - 0.75).abs() < 1e-15);
    }

    #[test]
    fn exact_centre_of_sets_and_discrete_terms() {
        // centre of sets with exact centroids: a triangle's is (a + b + c) / 3
        let mut spec = dimmer(false);
        spec.outputs[0].defuzzifier = Some(Defuzzifier::parse_text("CenterOfSets exact").unwrap());
        let e = Engine::new(spec).unwrap();
        assert!((eval1(&e, &[0.25]) - 0.75).abs() < 1e-15);
        assert!((eval1(&e, &[0.375]) - 0.625).abs() < 1e-15, "{}", eval1(&e, &[0.375]));
        // a Discrete output term is as exact as the triangle it draws
        let mut spec = dimmer(false);
        spec.outputs[0].terms[2] = TermSpec::new("HIGH", "Discrete", &[0.5, 0.0, 0.75, 1.0, 1.0, 0.0]);
        spec.outputs[0].defuzzifier = Some(Defuzzifier::parse_text("Centroid exact").unwrap());
        let d = Engine::new(spec.clone()).unwrap();
        spec.outputs[0].terms[2] = tri("HIGH", 0.5, 0.75, 1.0);
        let t = Engine::new(spec).unwrap();
        for i in 0..11 {
            let x = i as f64 / 10.0;
            let (a, b) = (eval1(&d, &[x]), eval1(&t, &[x]));
            assert!((a.is_nan() && b.is_nan()) || (a - b).abs() < 1e-14, "{x}: {a} vs {b}");
        }
    }

    #[test]
    fn exact_refuses_what_it_cannot_compute() {
        let mut spec = dimmer(false);
        spec.outputs[0].defuzzifier = Some(Defuzzifier::parse_text("Centroid exact").unwrap());
        let mut s = spec.clone();
        s.outputs[0].terms[1] = TermSpec::new("MEDIUM", "Gaussian", &[0.5, 0.1]);
        let e = Engine::new(s).unwrap_err().to_string();
        assert!(e.starts_with("output \"Power\" term \"MEDIUM\": Centroid exact needs piecewise-linear terms"), "{e}");
        let mut s = spec.clone();
        s.outputs[0].aggregation = Some(SNorm::AlgebraicSum);
        assert_eq!(Engine::new(s).unwrap_err().to_string(), "output \"Power\": Centroid exact needs aggregation Maximum or UnboundedSum, got AlgebraicSum");
        let mut s = spec;
        s.blocks[0].implication = Some(TNorm::HamacherProduct);
        let e = Engine::new(s).unwrap_err().to_string();
        assert!(e.starts_with("rule block 1: Centroid exact on output \"Power\" needs implication Minimum or AlgebraicProduct"), "{e}");
    }
}
