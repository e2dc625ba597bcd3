//! Defuzzifiers: from an output's fuzzy set (or its activated terms) to a crisp value.
//!
//! Integral defuzzifiers sample the aggregated set at the midpoints of `resolution` equal
//! cells of the output range, x_i = min + (i + 1/2) dx, as fuzzylite does. Weighted
//! defuzzifiers combine each activated term's value z (Takagi-Sugeno: the term's crisp value;
//! Tsukamoto: the x where a monotonic term reaches the degree) with its degree w.
//! An output no rule activated takes its default instead (see the engine).
//!
//! The discrete defuzzifiers are MATLAB's (evalfis): the aggregated set is sampled on `n`
//! evenly spaced points from min to max, both included (evalfisOptions' NumSamplePoints,
//! default 101), and reduced as MATLAB defines each method over those samples.

use crate::Error;
#[cfg(not(feature = "std"))]
#[allow(unused_imports)]
use num_traits::Float;
use alloc::format;

/// Tolerance of fuzzylite's comparisons when looking for maxima (its `macheps`).
pub const MACHEPS: f64 = 1e-6;

/// How a weighted defuzzifier gets z from a term.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WeightedKind {
    /// Per term: Takagi-Sugeno for Constant/Linear/Function, Tsukamoto for monotonic shapes.
    Automatic,
    TakagiSugeno,
    Tsukamoto,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Defuzzifier {
    Centroid(usize),
    Bisector(usize),
    MeanOfMaximum(usize),
    SmallestOfMaximum(usize),
    LargestOfMaximum(usize),
    /// sum w z / sum w
    WeightedAverage(WeightedKind),
    /// sum w z
    WeightedSum(WeightedKind),
    /// Centre of sets: sum over activated terms of w c / sum w, c the term's centroid over the
    /// output range (computed once at the given resolution).
    CenterOfSets(usize),
    /// Centre of sums: the centroid of the sum of the implied sets (overlaps counted twice).
    CenterOfSums(usize),
    /// MATLAB's discrete defuzzifiers on `n` samples from min to max, both included.
    Discrete(DiscreteMethod, usize),
}

/// MATLAB's defuzzification methods over samples x_0 = min, ..., x_{n-1} = max with values
/// m_i. When every m_i is 0 (an empty output set) each gives the midpoint of the range, as
/// evalfis does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DiscreteMethod {
    /// "centroid": sum m_i x_i / sum m_i.
    Centroid,
    /// "bisector": the first x_k at which the running sum of m_i reaches half the total.
    Bisector,
    /// "mom": the mean of the x_i where m_i equals the maximum.
    MeanOfMaximum,
    /// "som": of the x_i where m_i equals the maximum, the one smallest in absolute value (the
    /// first of equals): MATLAB's documented example gives -2 for a plateau over [-8, -2].
    SmallestOfMaximum,
    /// "lom": of the x_i where m_i equals the maximum, the one largest in absolute value (the
    /// first of equals): -8 for that plateau.
    LargestOfMaximum,
}

impl DiscreteMethod {
    pub const ALL: [DiscreteMethod; 5] = [DiscreteMethod::Centroid, DiscreteMethod::Bisector, DiscreteMethod::MeanOfMaximum, DiscreteMethod::SmallestOfMaximum, DiscreteMethod::LargestOfMaximum];

    /// MATLAB's name: "centroid", "bisector", "mom", "som", "lom".
    pub fn matlab_name(self) -> &'static str {
        match self {
            DiscreteMethod::Centroid => "centroid",
            DiscreteMethod::Bisector => "bisector",
            DiscreteMethod::MeanOfMaximum => "mom",
            DiscreteMethod::SmallestOfMaximum => "som",
            DiscreteMethod::LargestOfMaximum => "lom",
        }
    }

    /// The defuzzifier's name in adaptfuzz's text: "DiscreteCentroid", ...
    pub fn name(self) -> &'static str {
        match self {
            DiscreteMethod::Centroid => "DiscreteCentroid",
            DiscreteMethod::Bisector => "DiscreteBisector",
            DiscreteMethod::MeanOfMaximum => "DiscreteMeanOfMaximum",
            DiscreteMethod::SmallestOfMaximum => "DiscreteSmallestOfMaximum",
            DiscreteMethod::LargestOfMaximum => "DiscreteLargestOfMaximum",
        }
    }
}

/// evalfis's default number of sample points.
pub const MATLAB_SAMPLE_POINTS: usize = 101;

/// Default resolution of integral defuzzifiers (fuzzylite's).
pub const DEFAULT_RESOLUTION: usize = 100;
/// Most samples an integral defuzzifier takes.
pub const MAX_RESOLUTION: usize = 1 << 20;
/// The resolution that stands for exact defuzzification (text: "exact"): for sets made of
/// piecewise-linear terms, computed from their breakpoints (see [`exact`](super::exact)).
pub const EXACT: usize = 0;

impl Defuzzifier {
    pub const NAMES: [&'static str; 14] = [
        "Centroid",
        "Bisector",
        "MeanOfMaximum",
        "SmallestOfMaximum",
        "LargestOfMaximum",
        "WeightedAverage",
        "WeightedSum",
        "CenterOfSets",
        "CenterOfSums",
        "DiscreteCentroid",
        "DiscreteBisector",
        "DiscreteMeanOfMaximum",
        "DiscreteSmallestOfMaximum",
        "DiscreteLargestOfMaximum",
    ];

    /// From fuzzylite's class name; `resolution` for the integral ones, `kind` for the
    /// weighted ones ("Automatic", "TakagiSugeno", "Tsukamoto").
    pub fn parse(name: &str, resolution: usize, kind: &str) -> crate::Result<Defuzzifier> {
        let n = Self::NAMES.iter().find(|n| n.eq_ignore_ascii_case(name)).ok_or_else(|| {
            Error::new("defuzzifier", format!("unknown defuzzifier {name:?}; expected one of {}", Self::NAMES.join(", ")))
        })?;
        let integral = !matches!(*n, "WeightedAverage" | "WeightedSum");
        let exact_ok = integral && !n.starts_with("Discrete");
        if resolution == EXACT && exact_ok {
            // exact: no samples
        } else if integral && !(2..=MAX_RESOLUTION).contains(&resolution) {
            return Err(Error::new("resolution", format!("must be in 2..={MAX_RESOLUTION}{}, got {resolution}", if exact_ok { " or \"exact\"" } else { "" })));
        }
        let k = match kind {
            "" | "Automatic" => WeightedKind::Automatic,
            "TakagiSugeno" => WeightedKind::TakagiSugeno,
            "Tsukamoto" => WeightedKind::Tsukamoto,
            _ => return Err(Error::new("defuzzifier", format!("unknown weighted type {kind:?}; expected Automatic, TakagiSugeno or Tsukamoto"))),
        };
        Ok(match *n {
            "Centroid" => Defuzzifier::Centroid(resolution),
            "Bisector" => Defuzzifier::Bisector(resolution),
            "MeanOfMaximum" => Defuzzifier::MeanOfMaximum(resolution),
            "SmallestOfMaximum" => Defuzzifier::SmallestOfMaximum(resolution),
            "LargestOfMaximum" => Defuzzifier::LargestOfMaximum(resolution),
            "WeightedAverage" => Defuzzifier::WeightedAverage(k),
            "WeightedSum" => Defuzzifier::WeightedSum(k),
            "CenterOfSets" => Defuzzifier::CenterOfSets(resolution),
            "CenterOfSums" => Defuzzifier::CenterOfSums(resolution),
            d => Defuzzifier::Discrete(DiscreteMethod::ALL.into_iter().find(|m| m.name() == d).unwrap_or(DiscreteMethod::Centroid), resolution),
        })
    }

    /// fuzzylite's text: "Centroid 200", "WeightedAverage TakagiSugeno", "Bisector" (the
    /// resolution defaults to [`DEFAULT_RESOLUTION`], the weighted type to Automatic).
    pub fn parse_text(text: &str) -> crate::Result<Defuzzifier> {
        let w: alloc::vec::Vec<&str> = text.split_whitespace().collect();
        let Some(name) = w.first() else { return Err(Error::new("defuzzifier", "is empty")) };
        if w.len() > 2 {
            return Err(Error::new("defuzzifier", format!("too many parameters in {text:?}")));
        }
        let weighted = matches!(name.to_ascii_lowercase().as_str(), "weightedaverage" | "weightedsum");
        if weighted {
            return Defuzzifier::parse(name, DEFAULT_RESOLUTION, w.get(1).copied().unwrap_or(""));
        }
        let res = match w.get(1) {
            None => DEFAULT_RESOLUTION,
            Some(t) if t.eq_ignore_ascii_case("exact") => EXACT,
            Some(t) => match t.parse::<usize>() {
                // a count of samples; 0 is no count (exact is spelt out)
                Ok(r) if r != EXACT => r,
                _ => return Err(Error::new("resolution", format!("must be a whole number >= 2 or \"exact\", got {t:?}"))),
            },
        };
        Defuzzifier::parse(name, res, "")
    }

    /// The text [`parse_text`](Self::parse_text) reads.
    pub fn to_text(&self) -> alloc::string::String {
        match (self.resolution(), self.weighted_kind()) {
            (Some(EXACT), _) => format!("{} exact", self.name()),
            (Some(r), _) => format!("{} {r}", self.name()),
            (None, Some(k)) => format!("{} {}", self.name(), match k {
                WeightedKind::Automatic => "Automatic",
                WeightedKind::TakagiSugeno => "TakagiSugeno",
                WeightedKind::Tsukamoto => "Tsukamoto",
            }),
            _ => alloc::string::String::from(self.name()),
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            Defuzzifier::Centroid(_) => "Centroid",
            Defuzzifier::Bisector(_) => "Bisector",
            Defuzzifier::MeanOfMaximum(_) => "MeanOfMaximum",
            Defuzzifier::SmallestOfMaximum(_) => "SmallestOfMaximum",
            Defuzzifier::LargestOfMaximum(_) => "LargestOfMaximum",
            Defuzzifier::WeightedAverage(_) => "WeightedAverage",
            Defuzzifier::WeightedSum(_) => "WeightedSum",
            Defuzzifier::CenterOfSets(_) => "CenterOfSets",
            Defuzzifier::CenterOfSums(_) => "CenterOfSums",
            Defuzzifier::Discrete(m, _) => m.name(),
        }
    }

    /// Resolution of an integral defuzzifier (None for the weighted ones).
    pub fn resolution(&self) -> Option<usize> {
        match *self {
            Defuzzifier::Centroid(r)
            | Defuzzifier::Bisector(r)
            | Defuzzifier::MeanOfMaximum(r)
            | Defuzzifier::SmallestOfMaximum(r)
            | Defuzzifier::LargestOfMaximum(r)
            | Defuzzifier::CenterOfSets(r)
            | Defuzzifier::CenterOfSums(r)
            | Defuzzifier::Discrete(_, r) => Some(r),
            _ => None,
        }
    }

    pub fn weighted_kind(&self) -> Option<WeightedKind> {
        match *self {
            Defuzzifier::WeightedAverage(k) | Defuzzifier::WeightedSum(k) => Some(k),
            _ => None,
        }
    }

    /// True for the exact (unsampled) form of an integral defuzzifier.
    pub fn is_exact(&self) -> bool {
        self.resolution() == Some(EXACT)
    }

    /// True when the defuzzifier samples the aggregated set (needs an aggregation s-norm).
    pub fn samples_aggregate(&self) -> bool {
        matches!(self, Defuzzifier::Centroid(_) | Defuzzifier::Bisector(_) | Defuzzifier::MeanOfMaximum(_) | Defuzzifier::SmallestOfMaximum(_) | Defuzzifier::LargestOfMaximum(_) | Defuzzifier::Discrete(..))
    }
}

/// MATLAB's discrete defuzzification of `mu` sampled at `n` >= 2 points from `min` to `max`,
/// both included (NaN for an infinite range, the midpoint for an empty set).
pub fn discrete(mu: impl Fn(f64) -> f64, min: f64, max: f64, n: usize, method: DiscreteMethod) -> f64 {
    discrete_at(|_, x| mu(x), min, max, n, method)
}

/// Sample `i` of `n` that [`discrete`] takes on [min, max]: min + i (max - min) / (n - 1), and
/// max exactly for the last.
#[inline]
pub fn discrete_point(min: f64, max: f64, n: usize, i: usize) -> f64 {
    if i + 1 == n { max } else { min + i as f64 * ((max - min) / (n - 1) as f64) }
}

/// Sample `i` of `resolution` that [`centroid`] and [`maximum`] take on [min, max]: the
/// midpoint of cell i, min + (i + 1/2) (max - min) / resolution.
#[inline]
pub fn midpoint(min: f64, max: f64, resolution: usize, i: usize) -> f64 {
    min + (i as f64 + 0.5) * ((max - min) / resolution as f64)
}

/// [`discrete`] of a set given by its value at sample `i` (abscissa x): `mu(i, x)`.
#[inline]
pub fn discrete_at(mu: impl Fn(usize, f64) -> f64, min: f64, max: f64, n: usize, method: DiscreteMethod) -> f64 {
    if !(min + max).is_finite() {
        return f64::NAN;
    }
    let x = |i: usize| discrete_point(min, max, n, i);
    let mu = |i: usize| mu(i, x(i));
    let midpoint = 0.5 * (min + max);
    match method {
        DiscreteMethod::Centroid => {
            let (mut area, mut moment) = (0.0, 0.0);
            for i in 0..n {
                let (xi, y) = (x(i), mu(i));
                area += y;
                moment += y * xi;
            }
            if area == 0.0 { midpoint } else { moment / area }
        }
        DiscreteMethod::Bisector => {
            let total: f64 = (0..n).map(&mu).sum();
            if total == 0.0 {
                return midpoint;
            }
            let mut run = 0.0;
            for i in 0..n {
                run += mu(i);
                if run >= 0.5 * total {
                    return x(i);
                }
            }
            max
        }
        _ => {
            let mut ymax = f64::NEG_INFINITY;
            // over the maximisers: the sum and count of x, the x of least and of greatest |x|
            let (mut small, mut large, mut sum, mut count) = (0.0f64, 0.0f64, 0.0f64, 0usize);
            for i in 0..n {
                let (xi, y) = (x(i), mu(i));
                if y > ymax {
                    ymax = y;
                    (small, large, sum, count) = (xi, xi, 0.0, 0);
                }
                if y == ymax {
                    if xi.abs() < small.abs() {
                        small = xi;
                    }
                    if xi.abs() > large.abs() {
                        large = xi;
                    }
                    sum += xi;
                    count += 1;
                }
            }
            if !(ymax > 0.0) {
                return midpoint;
            }
            match method {
                DiscreteMethod::SmallestOfMaximum => small,
                DiscreteMethod::LargestOfMaximum => large,
                _ => sum / count as f64,
            }
        }
    }
}

/// Centroid of `mu` on [min, max] by the midpoint rule (NaN when the area is 0).
#[inline]
pub fn centroid(mu: impl Fn(f64) -> f64, min: f64, max: f64, resolution: usize) -> f64 {
    centroid_at(|_, x| mu(x), min, max, resolution)
}

/// [`centroid`] of a set given by its value at sample `i` (abscissa x): `mu(i, x)`.
#[inline]
pub fn centroid_at(mu: impl Fn(usize, f64) -> f64, min: f64, max: f64, resolution: usize) -> f64 {
    if !(min + max).is_finite() {
        return f64::NAN;
    }
    let (mut area, mut moment) = (0.0, 0.0);
    for i in 0..resolution {
        let x = midpoint(min, max, resolution, i);
        let y = mu(i, x);
        area += y;
        moment += y * x;
    }
    moment / area
}

/// [`centroid`] of a set sampled as `ys` at abscissae `xs` (the same samples), summed in four
/// interleaved partial sums (independent additions pipeline; the result may differ from the
/// sequential sum of [`centroid`] in the last bits). NaN when the area is 0.
#[inline]
pub fn centroid_samples(xs: &[f64], ys: &[f64]) -> f64 {
    let n = xs.len().min(ys.len());
    let (xs, ys) = (&xs[..n], &ys[..n]);
    let (mut area, mut moment) = ([0.0f64; 4], [0.0f64; 4]);
    let (xc, yc) = (xs.chunks_exact(4), ys.chunks_exact(4));
    let (xr, yr) = (xc.remainder(), yc.remainder());
    for (x, y) in xc.zip(yc) {
        for k in 0..4 {
            area[k] += y[k];
            moment[k] += y[k] * x[k];
        }
    }
    for (x, y) in xr.iter().zip(yr) {
        area[0] += y;
        moment[0] += y * x;
    }
    ((moment[0] + moment[1]) + (moment[2] + moment[3])) / ((area[0] + area[1]) + (area[2] + area[3]))
}

/// The x splitting the area in two halves: cells are added from the side with the smaller
/// area so far, and the two last abscissae are averaged with inverse area weights. When that x
/// falls where the set is 0 (a plateau of zeros between two halves), every sample of the
/// plateau halves the area (their running sums tie), and the bisector is the middle of those
/// samples, as pyfuzzylite takes it.
pub fn bisector(mu: impl Fn(f64) -> f64, min: f64, max: f64, resolution: usize) -> f64 {
    let x = two_sided_bisector(&mu, min, max, resolution);
    // at (or within rounding of) a zero of the set: look for a plateau of halving points
    if !(x.is_finite() && mu(x) < MACHEPS) {
        return x;
    }
    // the samples whose running area is nearest half the total, and their mean
    let total: f64 = (0..resolution).map(|i| mu(midpoint(min, max, resolution, i))).sum();
    let (mut run, mut best, mut sum, mut count) = (0.0, f64::INFINITY, 0.0, 0usize);
    for i in 0..resolution {
        let xi = midpoint(min, max, resolution, i);
        run += mu(xi);
        let gap = (run / total - 0.5).abs();
        if gap < best {
            (best, sum, count) = (gap, xi, 1);
        } else if gap == best {
            sum += xi;
            count += 1;
        }
    }
    // one nearest sample is no plateau: the two-sided result stands
    if count > 1 { sum / count as f64 } else { x }
}

fn two_sided_bisector(mu: impl Fn(f64) -> f64, min: f64, max: f64, resolution: usize) -> f64 {
    if !(min + max).is_finite() {
        return f64::NAN;
    }
    let dx = (max - min) / resolution as f64;
    let (mut left, mut right) = (0usize, 0usize);
    let (mut la, mut ra) = (0.0f64, 0.0f64);
    let (mut xl, mut xr) = (min, max);
    for _ in 0..resolution {
        if la <= ra || (la - ra).abs() < MACHEPS {
            xl = min + (left as f64 + 0.5) * dx;
            la += mu(xl);
            left += 1;
        } else {
            xr = max - (right as f64 + 0.5) * dx;
            ra += mu(xr);
            right += 1;
        }
    }
    (la * xr + ra * xl) / (la + ra)
}

/// Which maximum: the smallest, the largest or the mean of the first plateau of maxima.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Maximum {
    Smallest,
    Largest,
    Mean,
}

pub fn maximum(mu: impl Fn(f64) -> f64, min: f64, max: f64, resolution: usize, which: Maximum) -> f64 {
    maximum_at(|_, x| mu(x), min, max, resolution, which)
}

/// [`maximum`] of a set given by its value at sample `i` (abscissa x): `mu(i, x)`.
#[inline]
pub fn maximum_at(mu: impl Fn(usize, f64) -> f64, min: f64, max: f64, resolution: usize, which: Maximum) -> f64 {
    if !(min + max).is_finite() {
        return f64::NAN;
    }
    let mut ymax = -1.0f64;
    let (mut xs, mut xl) = (min, max);
    let mut plateau = false;
    let eq = |a: f64, b: f64| a == b || (a - b).abs() < MACHEPS;
    for i in 0..resolution {
        let x = midpoint(min, max, resolution, i);
        let y = mu(i, x);
        match which {
            Maximum::Smallest => {
                if y > ymax && !eq(y, ymax) {
                    ymax = y;
                    xs = x;
                }
            }
            Maximum::Largest => {
                if y > ymax || eq(y, ymax) {
                    ymax = y;
                    xl = x;
                }
            }
            Maximum::Mean => {
                if y > ymax && !eq(y, ymax) {
                    ymax = y;
                    xs = x;
                    xl = x;
                    plateau = true;
                } else if eq(y, ymax) && plateau {
                    xl = x;
                } else if y < ymax {
                    plateau = false;
                }
            }
        }
    }
    match which {
        Maximum::Smallest => xs,
        Maximum::Largest => xl,
        Maximum::Mean => 0.5 * (xs + xl),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fuzzy::term::piecewise::triangle;
    use proptest::prelude::*;

    #[test]
    fn midpoint_rule() {
        // symmetric triangle: centroid and bisector at the peak
        let c = centroid(|x| triangle(x, 0.0, 0.5, 1.0), 0.0, 1.0, 200);
        assert!((c - 0.5).abs() < 1e-12);
        let b = bisector(|x| triangle(x, 0.0, 0.5, 1.0), 0.0, 1.0, 200);
        assert!((b - 0.5).abs() < 1e-12, "{b}");
        // clipped triangle: plateau [0.4, 0.6] at 0.5
        let mu = |x: f64| triangle(x, 0.0, 0.5, 1.0).min(0.8);
        let s = maximum(mu, 0.0, 1.0, 100, Maximum::Smallest);
        let l = maximum(mu, 0.0, 1.0, 100, Maximum::Largest);
        let m = maximum(mu, 0.0, 1.0, 100, Maximum::Mean);
        assert!((s - 0.405).abs() < 1e-12 && (l - 0.595).abs() < 1e-12 && (m - 0.5).abs() < 1e-12, "{s} {l} {m}");
        assert!(centroid(|_| 0.0, 0.0, 1.0, 10).is_nan());
        assert!(centroid(|_| 1.0, 0.0, f64::INFINITY, 10).is_nan());
    }

    #[test]
    fn bisector_of_a_plateau_of_zeros_is_its_middle() {
        // two equal triangles on [0, 2] and [6, 8]: every x of [2, 6] halves the area; the
        // samples whose running sums tie are 1.995 (the last of the left triangle, whose sum
        // already holds the half), 2.005, ..., 5.995: their mean 3.995 (pyfuzzylite's value)
        let mu = |x: f64| triangle(x, 0.0, 1.0, 2.0) + triangle(x, 6.0, 7.0, 8.0);
        let b = bisector(mu, 0.0, 8.0, 800);
        assert!((b - 3.995).abs() < 1e-9, "{b}");
        // unequal ones: the ordinary bisector, inside the larger
        let mu = |x: f64| triangle(x, 0.0, 1.0, 2.0) + 2.0 * triangle(x, 6.0, 7.0, 8.0) / 2.0 + triangle(x, 6.0, 7.0, 8.0);
        assert!(bisector(mu, 0.0, 8.0, 800) > 6.0);
    }

    #[test]
    fn centroid_of_samples_equals_the_sequential_centroid() {
        let mu = |x: f64| triangle(x, -0.3, 0.2, 0.9).min(0.7) + 0.1 * triangle(x, 0.5, 0.8, 1.0);
        for r in [2usize, 3, 7, 100, 201] {
            let xs: alloc::vec::Vec<f64> = (0..r).map(|i| midpoint(-1.0, 1.0, r, i)).collect();
            let ys: alloc::vec::Vec<f64> = xs.iter().map(|&x| mu(x)).collect();
            let (a, b) = (centroid_samples(&xs, &ys), centroid(mu, -1.0, 1.0, r));
            assert!((a - b).abs() <= 1e-14, "{r}: {a} vs {b}");
        }
        assert!(centroid_samples(&[0.0, 1.0], &[0.0, 0.0]).is_nan());
    }

    #[test]
    fn exact_text() {
        for n in ["Centroid", "Bisector", "MeanOfMaximum", "SmallestOfMaximum", "LargestOfMaximum", "CenterOfSets", "CenterOfSums"] {
            let d = Defuzzifier::parse_text(&format!("{n} exact")).unwrap();
            assert!(d.is_exact(), "{n}");
            assert_eq!(d.to_text(), format!("{n} exact"));
        }
        let e = Defuzzifier::parse_text("DiscreteCentroid exact").unwrap_err().to_string();
        assert!(e.starts_with("resolution: must be in 2..="), "{e}");
        assert!(!Defuzzifier::parse_text("Centroid 100").unwrap().is_exact());
        assert!(Defuzzifier::parse_text("Centroid 0").unwrap_err().to_string().contains("or \"exact\", got \"0\""));
        assert!(Defuzzifier::parse("Centroid", EXACT, "").unwrap().is_exact());
    }

    #[test]
    fn parse_names() {
        assert_eq!(Defuzzifier::parse("centroid", 200, "").unwrap(), Defuzzifier::Centroid(200));
        assert_eq!(Defuzzifier::parse("WeightedAverage", 0, "TakagiSugeno").unwrap(), Defuzzifier::WeightedAverage(WeightedKind::TakagiSugeno));
        assert!(Defuzzifier::parse("Centroid", 1, "").unwrap_err().to_string().starts_with("resolution: must be in 2..="));
        assert!(Defuzzifier::parse("Foo", 1, "").unwrap_err().to_string().contains("unknown defuzzifier \"Foo\""));
        assert!(Defuzzifier::parse("WeightedSum", 1, "Bar").unwrap_err().to_string().contains("unknown weighted type"));
        for n in Defuzzifier::NAMES { assert_eq!(Defuzzifier::parse(n, 10, "").unwrap().name(), n); }
    }

    #[test]
    fn discrete_methods_as_matlab_defines_them() {
        // samples 0, 0.25, 0.5, 0.75, 1 of a set with values 0, 0.5, 1, 1, 0
        let vals = [0.0, 0.5, 1.0, 1.0, 0.0];
        let mu = |x: f64| vals[(x * 4.0).round() as usize];
        let d = |m| discrete(mu, 0.0, 1.0, 5, m);
        assert!((d(DiscreteMethod::Centroid) - (0.5 * 0.25 + 0.5 + 0.75) / 2.5).abs() < 1e-15);
        // running sums 0, 0.5, 1.5 >= 1.25 at x = 0.5
        assert_eq!(d(DiscreteMethod::Bisector), 0.5);
        assert_eq!(d(DiscreteMethod::MeanOfMaximum), 0.625);
        // MATLAB's documented examples (defuzz over x = -10:0.1:10, 201 samples): the centroid of
        // trapmf [-10 -8 -4 7] is -3.2857; max(0.5 trapmf[-5 -3 2 4], 0.9 trapmf[-10 -8 -2 2],
        // 0.1 trapmf[2 3 8 9]) has mom -5, som -2, lom -8.
        let trap = |x: f64, a: f64, b: f64, c: f64, e: f64| ((x - a) / (b - a)).min(1.0).min((e - x) / (e - c)).max(0.0);
        let c = discrete(|x| trap(x, -10.0, -8.0, -4.0, 7.0), -10.0, 10.0, 201, DiscreteMethod::Centroid);
        assert!((c - -3.2857).abs() < 5e-5, "{c}");
        let mf = |x: f64| (0.5 * trap(x, -5.0, -3.0, 2.0, 4.0)).max(0.9 * trap(x, -10.0, -8.0, -2.0, 2.0)).max(0.1 * trap(x, 2.0, 3.0, 8.0, 9.0));
        let at = |m| discrete(mf, -10.0, 10.0, 201, m);
        assert!((at(DiscreteMethod::MeanOfMaximum) - -5.0).abs() < 1e-9);
        assert!((at(DiscreteMethod::SmallestOfMaximum) - -2.0).abs() < 1e-9);
        assert!((at(DiscreteMethod::LargestOfMaximum) - -8.0).abs() < 1e-9);
        assert_eq!(d(DiscreteMethod::SmallestOfMaximum), 0.5);
        assert_eq!(d(DiscreteMethod::LargestOfMaximum), 0.75);
        // the last sample is max exactly, the first min
        assert_eq!(discrete(|x| if x == 3.0 { 1.0 } else { 0.0 }, -1.0, 3.0, 7, DiscreteMethod::LargestOfMaximum), 3.0);
        // an empty set gives the midpoint, an infinite range NaN
        for m in DiscreteMethod::ALL {
            assert_eq!(discrete(|_| 0.0, 2.0, 4.0, 11, m), 3.0, "{m:?}");
        }
        assert!(discrete(|_| 1.0, 0.0, f64::INFINITY, 11, DiscreteMethod::Centroid).is_nan());
        // 101 samples of a symmetric triangle: centroid and bisector at the peak
        let c = discrete(|x| triangle(x, 0.0, 0.5, 1.0), 0.0, 1.0, 101, DiscreteMethod::Centroid);
        assert!((c - 0.5).abs() < 1e-15, "{c}");
        assert!((discrete(|x| triangle(x, 0.0, 0.5, 1.0), 0.0, 1.0, 101, DiscreteMethod::Bisector) - 0.5).abs() < 1e-15);
        // text form
        for m in DiscreteMethod::ALL {
            let t = Defuzzifier::Discrete(m, 101).to_text();
            assert_eq!(Defuzzifier::parse_text(&t).unwrap(), Defuzzifier::Discrete(m, 101), "{t}");
        }
        assert!(Defuzzifier::parse("DiscreteCentroid", 1, "").is_err());
    }

    proptest! {
        #[test]
        fn discrete_results_are_in_range(a in -5.0f64..5.0, w in 0.01f64..3.0, h in 0.01f64..1.0, lo in -10.0f64..0.0, span in 0.1f64..10.0, n in 2usize..300) {
            let hi = lo + span;
            let mu = |x: f64| triangle(x, a - w, a, a + w).min(h);
            // a weighted mean of samples in [lo, hi], up to its rounding
            let tol = 1e-12 * (1.0 + lo.abs() + hi.abs());
            for m in DiscreteMethod::ALL {
                let v = discrete(mu, lo, hi, n, m);
                prop_assert!(v >= lo - tol && v <= hi + tol, "{m:?}: {v} outside [{lo}, {hi}]");
            }
        }

        #[test]
        fn integral_results_are_in_range(a in -5.0f64..5.0, w in 0.01f64..3.0, h in 0.01f64..1.0, lo in -10.0f64..0.0, span in 0.1f64..10.0) {
            let hi = lo + span;
            let mu = |x: f64| triangle(x, a - w, a, a + w).min(h) + 0.001 * h;
            for v in [centroid(mu, lo, hi, 97), bisector(mu, lo, hi, 97), maximum(mu, lo, hi, 97, Maximum::Smallest), maximum(mu, lo, hi, 97, Maximum::Largest), maximum(mu, lo, hi, 97, Maximum::Mean)] {
                prop_assert!(v >= lo && v <= hi, "{v} outside [{lo}, {hi}]");
            }
        }
    }
}
