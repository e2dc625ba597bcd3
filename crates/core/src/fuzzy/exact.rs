//! Exact defuzzification of piecewise-linear fuzzy sets.
//!
//! A set built from piecewise-linear terms (Triangle, Trapezoid, Rectangle, Ramp, Binary,
//! Discrete, scikit-fuzzy's piecewise family) by a minimum or product implication (or none)
//! and a maximum or sum aggregation is itself piecewise linear. Its knots are the terms'
//! breakpoints and, between two of them, the crossings of the lines the implied sets are made
//! of (a term's line, the constant degree that clips it, their product); on each piece between
//! knots the set is one line, read from two interior points (so that a jump at a knot, as a
//! Rectangle's, is taken from the correct side). Centroid, bisector and the maxima then follow
//! from the pieces in closed form: no sampling step, rounding error only.

use alloc::vec::Vec;
#[cfg(not(feature = "std"))]
#[allow(unused_imports)]
use num_traits::Float;

/// One linear piece of a set: from (a, ya) to (b, yb), a < b (one-sided limits at the ends).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piece {
    pub a: f64,
    pub b: f64,
    pub ya: f64,
    pub yb: f64,
}

impl Piece {
    #[inline]
    pub fn area(&self) -> f64 {
        0.5 * (self.b - self.a) * (self.ya + self.yb)
    }
    #[inline]
    fn moment(&self) -> f64 {
        (self.b - self.a) / 6.0 * (self.ya * (2.0 * self.a + self.b) + self.yb * (self.a + 2.0 * self.b))
    }
    /// The t in [0, b - a] at which the area from a reaches `r` (0 <= r <= area).
    pub fn reach(&self, r: f64) -> f64 {
        let w = self.b - self.a;
        let m = (self.yb - self.ya) / w;
        // (m / 2) t^2 + ya t = r, in the form without cancellation
        let disc = (self.ya * self.ya + 2.0 * m * r).max(0.0);
        let den = self.ya + disc.sqrt();
        if den > 0.0 { (2.0 * r / den).min(w) } else { 0.0 }
    }
    /// The same piece seen from the right: x -> -x.
    fn mirrored(&self) -> Piece {
        Piece { a: -self.b, b: -self.a, ya: self.yb, yb: self.ya }
    }
}

/// The points of (u, v) where two of `lines` (slope, intercept) cross, appended to `out`.
pub fn crossings(u: f64, v: f64, lines: &[(f64, f64)], out: &mut Vec<f64>) {
    for (i, &(m1, c1)) in lines.iter().enumerate() {
        for &(m2, c2) in &lines[i + 1..] {
            if m1 != m2 {
                let x = (c2 - c1) / (m1 - m2);
                if x > u && x < v {
                    out.push(x);
                }
            }
        }
    }
}

/// The line (slope, intercept) through `f` at two interior points of (u, v) (u < v).
#[inline]
pub fn line(f: impl Fn(f64) -> f64, u: f64, v: f64) -> (f64, f64) {
    let (p, q) = (u + (v - u) / 3.0, u + 2.0 * (v - u) / 3.0);
    let (yp, yq) = (f(p), f(q));
    let m = (yq - yp) / (q - p);
    (m, yp - m * p)
}

/// The pieces of `mu` between consecutive `knots` (sorted, distinct), appended to `out`.
pub fn linearize(mu: impl Fn(f64) -> f64, knots: &[f64], out: &mut Vec<Piece>) {
    for w in knots.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (p, q) = (a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0);
        let (yp, yq) = (mu(p), mu(q));
        // the line through (p, yp) and (q, yq), at a and b
        let (ya, yb) = (yp - (yq - yp), yq + (yq - yp));
        out.push(Piece { a, b, ya: ya.max(0.0), yb: yb.max(0.0) });
    }
}

/// Centroid of the pieces (NaN when the area is 0).
pub fn centroid(pieces: &[Piece]) -> f64 {
    let (area, moment) = pieces.iter().fold((0.0, 0.0), |(s, m), p| (s + p.area(), m + p.moment()));
    moment / area
}

/// The first x from the left at which the area reaches half the total (up to rounding).
fn half_from_left(pieces: impl Iterator<Item = Piece> + Clone) -> f64 {
    let total: f64 = pieces.clone().map(|p| p.area()).sum();
    let half = 0.5 * total;
    let mut run = 0.0;
    let mut last = f64::NAN;
    for p in pieces {
        let a = p.area();
        // a half reached up to rounding counts as reached: the zeros after it are no part of
        // the left half
        if a > 0.0 && run + a >= half - 1e-13 * total {
            let r = (half - run).max(0.0);
            // the half at the piece's end up to rounding: its end (where the set may be 0, the
            // area flat, and the quadratic's root off by the square root of the rounding)
            return if a - r <= 1e-13 * total { p.b } else { p.a + p.reach(r) };
        }
        run += a;
        last = p.b;
    }
    last
}

/// The bisector: the middle of the set of points that halve the area (a single point, or an
/// interval where the set is 0 between two halves); NaN when the area is 0.
pub fn bisector(pieces: &[Piece]) -> f64 {
    let total: f64 = pieces.iter().map(|p| p.area()).sum();
    if !(total > 0.0) {
        return f64::NAN;
    }
    let left = half_from_left(pieces.iter().copied());
    let right = -half_from_left(pieces.iter().rev().map(|p| p.mirrored()));
    0.5 * (left + right)
}

/// Which maximum of a set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Which {
    Smallest,
    Largest,
    /// The middle of the first plateau of maxima (fuzzylite's mean of maximum).
    Mean,
}

/// The smallest, largest or mean-of-first-plateau maximiser (NaN when the set is 0). Values
/// within 1e-12 of the maximum (relative) count as maximal.
pub fn maximum(pieces: &[Piece], which: Which) -> f64 {
    let ymax = pieces.iter().fold(0.0f64, |m, p| m.max(p.ya).max(p.yb));
    if !(ymax > 0.0) {
        return f64::NAN;
    }
    let top = |y: f64| y >= ymax * (1.0 - 1e-12);
    match which {
        Which::Smallest | Which::Mean => {
            let Some(i) = pieces.iter().position(|p| top(p.ya) || top(p.yb)) else { return f64::NAN };
            let p = pieces[i];
            let start = if top(p.ya) { p.a } else { p.b };
            if which == Which::Smallest {
                return start;
            }
            let mut end = if top(p.yb) { p.b } else { start };
            if top(p.yb) {
                for q in &pieces[i + 1..] {
                    if q.a == end && top(q.ya) && top(q.yb) {
                        end = q.b;
                    } else {
                        break;
                    }
                }
            }
            0.5 * (start + end)
        }
        Which::Largest => {
            let Some(p) = pieces.iter().rev().find(|p| top(p.ya) || top(p.yb)) else { return f64::NAN };
            if top(p.yb) { p.b } else { p.a }
        }
    }
}

/// Sort `knots`, keep those in [lo, hi] with lo and hi, and drop repeats.
pub fn tidy(knots: &mut Vec<f64>, lo: f64, hi: f64) {
    knots.retain(|x| *x > lo && *x < hi);
    knots.push(lo);
    knots.push(hi);
    knots.sort_by(|a, b| a.total_cmp(b));
    knots.dedup();
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fuzzy::defuzzifier as sampled;
    use crate::fuzzy::term::piecewise::{rectangle, trapezoid, triangle};
    use alloc::vec;
    use proptest::prelude::*;

    fn pieces_of(mu: impl Fn(f64) -> f64, knots: &[f64], lo: f64, hi: f64) -> Vec<Piece> {
        let mut k = knots.to_vec();
        tidy(&mut k, lo, hi);
        let mut out = Vec::new();
        linearize(mu, &k, &mut out);
        out
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-300)
    }

    #[test]
    fn closed_forms() {
        // triangle (a, b, c): centroid (a + b + c) / 3; bisector of (0, 2, 10): the area 10 is
        // halved where the right part (10 - x)^2 / 8 ... = 5: x = 10 - sqrt(40)
        let (a, b, c) = (0.0, 2.0, 10.0);
        let p = pieces_of(|x| triangle(x, a, b, c), &[a, b, c], 0.0, 10.0);
        assert!(rel(centroid(&p), 4.0) < 1e-12);
        assert!(rel(bisector(&p), 10.0 - 40f64.sqrt()) < 1e-12, "{}", bisector(&p));
        assert_eq!(maximum(&p, Which::Smallest), 2.0);
        assert_eq!(maximum(&p, Which::Largest), 2.0);
        assert_eq!(maximum(&p, Which::Mean), 2.0);
        // symmetric trapezoid 0 2 4 10 at height 1: centroid by moments
        // area = 2/2 + 2 + 6/2 = 6; moment = 1 * 4/3 + 2 * 3 + 3 * 6 = 4/3 + 6 + 18
        let p = pieces_of(|x| trapezoid(x, 0.0, 2.0, 4.0, 10.0), &[0.0, 2.0, 4.0, 10.0], -1.0, 11.0);
        assert!(rel(centroid(&p), (4.0 / 3.0 + 6.0 + 18.0) / 6.0) < 1e-12);
        assert_eq!(maximum(&p, Which::Smallest), 2.0);
        assert_eq!(maximum(&p, Which::Largest), 4.0);
        assert_eq!(maximum(&p, Which::Mean), 3.0);
        // a triangle clipped at 0.5 has its plateau [1, 3] of (0, 2, 4) through the crossings
        let mu = |x: f64| triangle(x, 0.0, 2.0, 4.0).min(0.5);
        let mut knots = vec![0.0, 2.0, 4.0];
        for w in [(0.0, 2.0), (2.0, 4.0)] {
            let l = line(|x| triangle(x, 0.0, 2.0, 4.0), w.0, w.1);
            crossings(w.0, w.1, &[l, (0.0, 0.5)], &mut knots);
        }
        let p = pieces_of(mu, &knots, 0.0, 4.0);
        assert!(rel(centroid(&p), 2.0) < 1e-12);
        assert!(rel(maximum(&p, Which::Smallest), 1.0) < 1e-12 && rel(maximum(&p, Which::Largest), 3.0) < 1e-12);
        assert!(rel(maximum(&p, Which::Mean), 2.0) < 1e-12);
        // a rectangle's jumps are taken from the inside
        let p = pieces_of(|x| rectangle(x, 1.0, 3.0), &[1.0, 3.0], 0.0, 5.0);
        assert!(rel(centroid(&p), 2.0) < 1e-12 && rel(bisector(&p), 2.0) < 1e-12);
        // two equal triangles with zeros between: the bisector is the middle of the gap
        let mu = |x: f64| triangle(x, 0.0, 1.0, 2.0) + triangle(x, 6.0, 7.0, 8.0);
        let p = pieces_of(mu, &[0.0, 1.0, 2.0, 6.0, 7.0, 8.0], 0.0, 8.0);
        assert!(rel(bisector(&p), 4.0) < 1e-12, "{}", bisector(&p));
        // the empty set
        let p = pieces_of(|_| 0.0, &[], 0.0, 1.0);
        assert!(centroid(&p).is_nan() && bisector(&p).is_nan() && maximum(&p, Which::Mean).is_nan());
    }

    /// A random set: the maximum of clipped triangles and trapezoids.
    fn set() -> impl Strategy<Value = Vec<(f64, f64, f64, f64, f64)>> {
        proptest::collection::vec((-4.0f64..4.0, 0.05f64..2.0, 0.0f64..1.0, 0.05f64..2.0, 0.05f64..1.0), 1..5)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]
        #[test]
        fn exact_agrees_with_sampling_at_high_resolution(terms in set()) {
            let shapes: Vec<[f64; 5]> = terms.iter().map(|&(a, w1, p, w2, d)| [a, a + w1, a + w1 + p, a + w1 + p + w2, d]).collect();
            let mu = |x: f64| shapes.iter().fold(0.0f64, |m, s| m.max(trapezoid(x, s[0], s[1], s[2], s[3]).min(s[4])));
            let (lo, hi) = (-5.0, 10.0);
            let mut knots: Vec<f64> = shapes.iter().flat_map(|s| s[..4].to_vec()).collect();
            let mut base = knots.clone();
            tidy(&mut base, lo, hi);
            for w in base.windows(2) {
                let mut lines = Vec::new();
                for s in &shapes {
                    lines.push(line(|x| trapezoid(x, s[0], s[1], s[2], s[3]), w[0], w[1]));
                    lines.push((0.0, s[4]));
                }
                crossings(w[0], w[1], &lines, &mut knots);
            }
            let p = pieces_of(mu, &knots, lo, hi);
            let n = 1 << 20;
            let span = hi - lo;
            let c = centroid(&p);
            prop_assert!((c - sampled::centroid(mu, lo, hi, n)).abs() < 1e-8 * span, "centroid {c}");
            let b = bisector(&p);
            prop_assert!((b - sampled::bisector(mu, lo, hi, n)).abs() < 1e-5 * span, "bisector {b}");
            let dx = span / n as f64;
            for (w, m) in [(Which::Smallest, sampled::Maximum::Smallest), (Which::Largest, sampled::Maximum::Largest)] {
                let (e, s) = (maximum(&p, w), sampled::maximum(mu, lo, hi, n, m));
                prop_assert!((e - s).abs() <= dx + 1e-9, "{w:?}: {e} vs {s}");
            }
        }
    }
}
