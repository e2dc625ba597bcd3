//! Operations on fuzzy sets given as samples (x_i, mu_i), as scikit-fuzzy defines them:
//! defuzzification of a sampled set, the centroid about a point, lambda-cuts and their
//! boundaries.
//!
//! scikit-fuzzy takes the set linear between consecutive samples, so its centroid and
//! bisector are those of that piecewise-linear set, computed here with the pieces of
//! [`super::exact`]; its maxima are over the samples themselves.

use super::exact::{self, Piece};
use crate::Error;
use alloc::{format, vec::Vec};

/// scikit-fuzzy's defuzzification modes of `defuzz`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// "centroid": of the set linear between samples.
    Centroid,
    /// "bisector": the first x from the left where the area of that set reaches half.
    Bisector,
    /// "mom": the mean of the samples' x where mu is its maximum.
    MeanOfMaximum,
    /// "som": the least such x.
    SmallestOfMaximum,
    /// "lom": the greatest such x.
    LargestOfMaximum,
}

impl Mode {
    /// scikit-fuzzy's names (case-insensitive): centroid, bisector, mom, som, lom.
    pub fn parse(name: &str) -> crate::Result<Mode> {
        Ok(match name.to_ascii_lowercase().as_str() {
            "centroid" => Mode::Centroid,
            "bisector" => Mode::Bisector,
            "mom" => Mode::MeanOfMaximum,
            "som" => Mode::SmallestOfMaximum,
            "lom" => Mode::LargestOfMaximum,
            _ => return Err(Error::new("mode", format!("must be one of centroid, bisector, mom, som, lom, got {name:?}"))),
        })
    }
}

fn check(xs: &[f64], ys: &[f64]) -> crate::Result<()> {
    if xs.len() != ys.len() || xs.is_empty() {
        return Err(Error::new("mfx", format!("must have one value per x (and at least one), got {} values for {} x", ys.len(), xs.len())));
    }
    if let Some(i) = xs.windows(2).position(|w| !(w[0] <= w[1])) {
        return Err(Error::new("x", format!("must be sorted and free of NaN, but x[{i}] = {} and x[{}] = {}", xs[i], i + 1, xs[i + 1])));
    }
    if let Some(i) = ys.iter().position(|y| !(y.is_finite() && *y >= 0.0)) {
        return Err(Error::new("mfx", format!("must be finite and >= 0, got mfx[{i}] = {}", ys[i])));
    }
    Ok(())
}

/// The pieces of the set linear between samples (repeated x skipped).
fn pieces(xs: &[f64], ys: &[f64]) -> Vec<Piece> {
    (1..xs.len()).filter(|&i| xs[i] > xs[i - 1]).map(|i| Piece { a: xs[i - 1], b: xs[i], ya: ys[i - 1], yb: ys[i] }).collect()
}

/// Defuzzify the sampled set: an error when the lengths differ, x is unsorted, or the set is
/// empty (every mu 0, scikit-fuzzy's EmptyMembershipError).
pub fn defuzzify(xs: &[f64], ys: &[f64], mode: Mode) -> crate::Result<f64> {
    check(xs, ys)?;
    let ymax = ys.iter().fold(0.0f64, |m, &y| m.max(y));
    if ymax == 0.0 {
        return Err(Error::new("mfx", "is 0 everywhere: an empty set has no crisp value"));
    }
    if xs.len() == 1 {
        return Ok(xs[0]);
    }
    let maxima = || xs.iter().zip(ys).filter(|(_, &y)| y == ymax).map(|(&x, _)| x);
    Ok(match mode {
        Mode::Centroid => exact::centroid(&pieces(xs, ys)),
        Mode::Bisector => {
            let p = pieces(xs, ys);
            let total: f64 = p.iter().map(|q| q.area()).sum();
            let (mut run, half) = (0.0, 0.5 * total);
            let mut at = xs[xs.len() - 1];
            for q in &p {
                let a = q.area();
                if a > 0.0 && run + a >= half {
                    at = q.a + q.reach(half - run);
                    break;
                }
                run += a;
            }
            at
        }
        Mode::MeanOfMaximum => {
            let (s, n) = maxima().fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
            s / n as f64
        }
        Mode::SmallestOfMaximum => maxima().fold(f64::INFINITY, f64::min),
        Mode::LargestOfMaximum => maxima().fold(f64::NEG_INFINITY, f64::max),
    })
}

/// scikit-fuzzy's dcentroid: the centroid computed about `x0`, x0 + centroid(x - x0).
pub fn dcentroid(xs: &[f64], ys: &[f64], x0: f64) -> crate::Result<f64> {
    let shifted: Vec<f64> = xs.iter().map(|x| x - x0).collect();
    Ok(x0 + defuzzify(&shifted, ys, Mode::Centroid)?)
}

/// scikit-fuzzy's lambda_cut: 1 where mu > level (mu >= level for level 1), 0 elsewhere.
pub fn lambda_cut(ys: &[f64], level: f64, out: &mut [f64]) {
    for (o, &y) in out.iter_mut().zip(ys) {
        let inside = if level == 1.0 { y >= level } else { y > level };
        *o = if inside { 1.0 } else { 0.0 };
    }
}

/// The x where the set linear between samples crosses into or out of its lambda-cut at
/// `level` (sorted, without repeats).
pub fn lambda_cut_boundaries(xs: &[f64], ys: &[f64], level: f64) -> crate::Result<Vec<f64>> {
    check(xs, ys)?;
    let mut cut = alloc::vec![0.0; ys.len()];
    lambda_cut(ys, level, &mut cut);
    let mut out = Vec::new();
    for i in 1..xs.len() {
        if cut[i] != cut[i - 1] {
            let (x0, x1, y0, y1) = (xs[i - 1], xs[i], ys[i - 1], ys[i]);
            out.push(if y1 == y0 { x0 } else { x0 + (level - y0) * (x1 - x0) / (y1 - y0) });
        }
    }
    out.dedup();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec;

    #[test]
    fn sampled_sets_as_scikit_fuzzy_defines_them() {
        // triangle 0, 2, 10 sampled at its breakpoints: exactly the triangle
        let (x, y) = (vec![0.0, 2.0, 10.0], vec![0.0, 1.0, 0.0]);
        assert!((defuzzify(&x, &y, Mode::Centroid).unwrap() - 4.0).abs() < 1e-15);
        assert!((defuzzify(&x, &y, Mode::Bisector).unwrap() - (10.0 - 40f64.sqrt())).abs() < 1e-14);
        assert!((dcentroid(&x, &y, 3.0).unwrap() - 4.0).abs() < 1e-15);
        let (x, y) = (vec![0.0, 1.0, 2.0, 3.0, 4.0], vec![0.0, 0.5, 0.5, 0.25, 0.0]);
        assert_eq!(defuzzify(&x, &y, Mode::MeanOfMaximum).unwrap(), 1.5);
        assert_eq!(defuzzify(&x, &y, Mode::SmallestOfMaximum).unwrap(), 1.0);
        assert_eq!(defuzzify(&x, &y, Mode::LargestOfMaximum).unwrap(), 2.0);
        let mut cut = vec![0.0; 5];
        lambda_cut(&y, 0.25, &mut cut);
        assert_eq!(cut, vec![0.0, 1.0, 1.0, 0.0, 0.0]);
        lambda_cut(&[1.0, 0.5], 1.0, &mut cut[..2]);
        assert_eq!(&cut[..2], &[1.0, 0.0]);
        assert_eq!(lambda_cut_boundaries(&x, &y, 0.25).unwrap(), vec![0.5, 3.0]);
        assert!(defuzzify(&x, &[0.0; 5], Mode::Centroid).unwrap_err().to_string().contains("empty set"));
        assert!(defuzzify(&x, &y[..3], Mode::Centroid).unwrap_err().to_string().starts_with("mfx: must have one value per x"));
        assert!(defuzzify(&[1.0, 0.0], &[1.0, 1.0], Mode::Centroid).unwrap_err().to_string().starts_with("x: must be sorted"));
        assert!(Mode::parse("median").unwrap_err().to_string().starts_with("mode: must be one of"));
    }
}
