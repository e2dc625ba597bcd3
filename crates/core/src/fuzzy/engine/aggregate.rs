//! Aggregation and defuzzification of the outputs: the aggregated set of an output (from
//! its membership table or by evaluating its terms), the sampling defuzzifiers over it, and
//! the weighted defuzzifiers over the activated terms.

use super::evaluate::Workspace;
use super::{Engine, ZMode};
use crate::fuzzy::defuzzifier::{self, Defuzzifier, Maximum};
use crate::fuzzy::{SNorm, TNorm};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)]
use num_traits::Float;

/// agg_i = s(agg_i, imp(d, row_i)) for every sample i (imp None: row_i itself), with the usual
/// pairs of norms as loops of their own (the norms chosen once, not per sample). Every value is
/// a number here (the table is finite, a fired degree is a number and the sums start at 0), so
/// min and max are plain comparisons (what `f64::min`/`max` give on numbers, vectorised).
#[inline]
fn combine(agg: &mut [f64], row: &[f64], d: f64, imp: Option<&TNorm>, s: &SNorm) {
    #[inline(always)]
    fn max(a: f64, b: f64) -> f64 {
        if a > b { a } else { b }
    }
    #[inline(always)]
    fn min(a: f64, b: f64) -> f64 {
        if a < b { a } else { b }
    }
    match (imp, s) {
        (Some(TNorm::Minimum), SNorm::Maximum) => agg.iter_mut().zip(row).for_each(|(a, &y)| *a = max(*a, min(d, y))),
        (Some(TNorm::AlgebraicProduct), SNorm::Maximum) => agg.iter_mut().zip(row).for_each(|(a, &y)| *a = max(*a, d * y)),
        (None, SNorm::Maximum) => agg.iter_mut().zip(row).for_each(|(a, &y)| *a = max(*a, y)),
        (Some(TNorm::Minimum), SNorm::UnboundedSum) => agg.iter_mut().zip(row).for_each(|(a, &y)| *a += min(d, y)),
        (Some(TNorm::AlgebraicProduct), SNorm::UnboundedSum) => agg.iter_mut().zip(row).for_each(|(a, &y)| *a += d * y),
        _ => agg.iter_mut().zip(row).for_each(|(a, &y)| *a = s.apply(*a, imp.map_or(y, |t| t.apply(d, y)))),
    }
}

impl Engine {
    /// outputs without a table, and of Bisector).
    pub(super) fn aggregated_at<'a>(&'a self, o: usize, ws: &'a Workspace) -> impl Fn(f64) -> f64 + 'a {
        let out = &self.outputs[o];
        move |x: f64| {
            let vars = &ws.values;
            let mut m = 0.0f64;
            if matches!(out.defuzzifier, Some(Defuzzifier::CenterOfSums(_))) {
                for a in ws.acts.iter().filter(|a| a.out == o) {
                    let y = out.terms[a.term].membership(x, vars);
                    m += self.blocks[a.block].implication.as_ref().map_or(y, |t| t.apply(a.degree, y));
                }
                return m;
            }
            if let Some(imp) = &out.grouped {
                for (t, term) in out.terms.iter().enumerate() {
                    if ws.hits[out.acc + t] > 0 {
                        let y = term.membership(x, vars);
                        m = m.max(imp.as_ref().map_or(y, |i| i.apply(ws.acc[out.acc + t], y)));
                    }
                }
                return m;
            }
            let s = out.aggregation.as_ref().unwrap_or(&SNorm::Maximum);
            for a in ws.acts.iter().filter(|a| a.out == o) {
                let y = out.terms[a.term].membership(x, vars);
                m = s.apply(m, self.blocks[a.block].implication.as_ref().map_or(y, |t| t.apply(a.degree, y)));
            }
            m
        }
    }

    /// The aggregated set of tabulated output `o` at its abscissae, into `agg`: the same
    /// operations in the same order as [`aggregated_at`](Self::aggregated_at) per sample, with
    /// the terms read from the table and the norms chosen once per activated term. With
    /// Minimum or product implication (or none) and Maximum or sum aggregation, a term adds
    /// nothing where its membership is 0, so only its support is combined; the samples
    /// [start, end) returned (aligned to 4 from `start`, as [`centroid_samples`] sums) hold
    /// the set, which is 0 outside them. `agg` is written on [start, end) only.
    ///
    /// [`centroid_samples`]: defuzzifier::centroid_samples
    fn aggregate_table(&self, o: usize, ws: &Workspace, agg: &mut [f64]) -> (usize, usize) {
        let out = &self.outputs[o];
        let n = out.grid.len();
        let sparse = |imp: Option<&TNorm>, s: &SNorm| matches!(imp, None | Some(TNorm::Minimum) | Some(TNorm::AlgebraicProduct)) && matches!(s, SNorm::Maximum | SNorm::UnboundedSum);
        let sum = matches!(out.defuzzifier, Some(Defuzzifier::CenterOfSums(_)));
        let s = if sum { &SNorm::UnboundedSum } else { out.aggregation.as_ref().unwrap_or(&SNorm::Maximum) };
        // the contributions in order: (term, degree, implication)
        let grouped = out.grouped.as_ref().filter(|_| !sum);
        let contributions = |f: &mut dyn FnMut(usize, f64, Option<&TNorm>)| {
            if let Some(imp) = grouped {
                for t in 0..out.terms.len() {
                    if ws.hits[out.acc + t] > 0 {
                        f(t, ws.acc[out.acc + t], imp.as_ref());
                    }
                }
            } else {
                for a in ws.acts.iter().filter(|a| a.out == o) {
                    f(a.term, a.degree, self.blocks[a.block].implication.as_ref());
                }
            }
        };
        let (mut lo, mut hi) = (n, 0usize);
        contributions(&mut |t, _, imp| {
            let (a, b) = if sparse(imp, s) { out.support[t] } else { (0, n) };
            if a < b {
                lo = lo.min(a);
                hi = hi.max(b);
            }
        });
        if lo >= hi {
            return (0, 0);
        }
        let (lo, hi) = (lo / 4 * 4, (hi.div_ceil(4) * 4).min(n));
        agg[lo..hi].iter_mut().for_each(|v| *v = 0.0);
        contributions(&mut |t, d, imp| {
            let (a, b) = if sparse(imp, s) { out.support[t] } else { (0, n) };
            combine(&mut agg[a..b], &out.table[t * n + a..t * n + b], d, imp, s);
        });
        (lo, hi)
    }

    pub(super) fn defuzzify(&self, o: usize, ws: &mut Workspace) -> f64 {
        let out = &self.outputs[o];
        let Some(d) = out.defuzzifier else { return f64::NAN };
        let (lo, hi) = (out.lo, out.hi);
        if !out.table.is_empty() {
            let mut agg = core::mem::take(&mut ws.agg);
            let (a, b) = self.aggregate_table(o, ws, &mut agg);
            let at = |i: usize, _: f64| if (a..b).contains(&i) { agg[i] } else { 0.0 };
            let y = match d {
                Defuzzifier::Centroid(_) | Defuzzifier::CenterOfSums(_) => defuzzifier::centroid_samples(&out.grid[a..b], &agg[a..b]),
                Defuzzifier::MeanOfMaximum(r) => defuzzifier::maximum_at(at, lo, hi, r, Maximum::Mean),
                Defuzzifier::SmallestOfMaximum(r) => defuzzifier::maximum_at(at, lo, hi, r, Maximum::Smallest),
                Defuzzifier::LargestOfMaximum(r) => defuzzifier::maximum_at(at, lo, hi, r, Maximum::Largest),
                Defuzzifier::Discrete(m, n) => defuzzifier::discrete_at(at, lo, hi, n, m),
                _ => unreachable!("only sampling defuzzifiers have a table"),
            };
            ws.agg = agg;
            return y;
        }
        // centre of sets needs no set: its exact centres are computed once
        if d.is_exact() && !matches!(d, Defuzzifier::CenterOfSets(_)) {
            return self.defuzzify_exact(o, d, ws);
        }
        let vars = &ws.values;
        let mu = self.aggregated_at(o, ws);
        match d {
            Defuzzifier::Centroid(r) | Defuzzifier::CenterOfSums(r) => defuzzifier::centroid(mu, lo, hi, r),
            Defuzzifier::Bisector(r) => defuzzifier::bisector(mu, lo, hi, r),
            Defuzzifier::MeanOfMaximum(r) => defuzzifier::maximum(mu, lo, hi, r, Maximum::Mean),
            Defuzzifier::SmallestOfMaximum(r) => defuzzifier::maximum(mu, lo, hi, r, Maximum::Smallest),
            Defuzzifier::LargestOfMaximum(r) => defuzzifier::maximum(mu, lo, hi, r, Maximum::Largest),
            Defuzzifier::Discrete(m, n) => defuzzifier::discrete(mu, lo, hi, n, m),
            Defuzzifier::WeightedAverage(_) | Defuzzifier::WeightedSum(_) => {
                let (mut sum, mut wsum) = (0.0, 0.0);
                for t in 0..out.terms.len() {
                    if let Some((w, z)) = self.weighted_term(o, t, ws, vars) {
                        sum += w * z;
                        wsum += w;
                    }
                }
                if matches!(d, Defuzzifier::WeightedAverage(_)) { sum / wsum } else { sum }
            }
            Defuzzifier::CenterOfSets(_) => {
                let (mut sum, mut wsum) = (0.0, 0.0);
                for t in 0..out.terms.len() {
                    if let Some((w, z)) = self.weighted_term(o, t, ws, vars) {
                        sum += w * z;
                        wsum += w;
                    }
                }
                sum / wsum
            }
        }
    }

    /// Of an activated term `t` of a weighted output (or of centre of sets) `o`: its degree w
    /// and value z (Takagi-Sugeno: the term's value; Tsukamoto: where it reaches w; centre of
    /// sets: its centroid). None when no rule activated it.
    #[inline(always)]
    pub(super) fn weighted_term(&self, o: usize, t: usize, ws: &Workspace, vars: &[f64]) -> Option<(f64, f64)> {
        let out = &self.outputs[o];
        if ws.hits[out.acc + t] == 0 {
            return None;
        }
        let w = ws.acc[out.acc + t];
        let z = match out.defuzzifier {
            Some(Defuzzifier::CenterOfSets(_)) => out.centers[t],
            _ => match out.z[t] {
                ZMode::Crisp => out.terms[t].membership(w, vars),
                ZMode::Tsukamoto => out.terms[t].tsukamoto(w),
            },
        };
        Some((w, z))
    }
}
