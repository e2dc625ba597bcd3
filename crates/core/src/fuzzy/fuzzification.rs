//! Fuzzification of a crisp input x0 (Section 3): singleton (the degree of a term is its
//! membership at x0) or non-singleton, where x0 becomes a fuzzy set A' centred on it and the
//! degree of a term F is the sup-t-norm composition sup_x T(A'(x), F(x)).
//!
//! Closed forms are used for a Gaussian A' against a Gaussian term of height 1:
//! with the product, exp(-(x0 - m)^2 / (2 (s^2 + s'^2))); with the minimum, the value where
//! the two curves cross, exp(-(x0 - m)^2 / (2 (s + s')^2)). Elsewhere the supremum is searched
//! numerically: a scan of the support of A' followed by a golden-section refinement.

use super::term::{Shape, Term};
use super::TNorm;
use crate::error::check;
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// Samples of the numeric scan (odd: x0 itself is one of them).
const SCAN: usize = 129;

#[derive(Clone, Debug, PartialEq)]
pub enum Fuzzifier {
    Singleton,
    /// A'(x) = exp(-(x - x0)^2 / (2 sigma^2)); composed with `tnorm`.
    Gaussian { sigma: f64, tnorm: TNorm },
    /// A'(x) = triangle of feet x0 -/+ half_width, peak x0.
    Triangular { half_width: f64, tnorm: TNorm },
}

impl Fuzzifier {
    pub fn gaussian(sigma: f64, tnorm: TNorm) -> crate::Result<Self> {
        check::positive("sigma", sigma)?;
        Ok(Fuzzifier::Gaussian { sigma, tnorm })
    }
    pub fn triangular(half_width: f64, tnorm: TNorm) -> crate::Result<Self> {
        check::positive("half_width", half_width)?;
        Ok(Fuzzifier::Triangular { half_width, tnorm })
    }

    /// "singleton", `"gaussian SIGMA [TNORM]"`, `"triangular HALF_WIDTH [TNORM]"` (t-norm by
    /// fuzzylite or configuration name, default Minimum).
    pub fn parse(text: &str) -> crate::Result<Fuzzifier> {
        let w: alloc::vec::Vec<&str> = text.split_whitespace().collect();
        let err = |m: alloc::string::String| crate::Error::new("fuzzifier", m);
        match w.first().map(|s| s.to_ascii_lowercase()).as_deref() {
            None | Some("singleton") if w.len() <= 1 => Ok(Fuzzifier::Singleton),
            Some(k @ ("gaussian" | "triangular")) if (2..=3).contains(&w.len()) => {
                let v: f64 = w[1].parse().map_err(|_| err(alloc::format!("width {:?} is not a number", w[1])))?;
                let t = match w.get(2) {
                    Some(n) => TNorm::from_name(n)?,
                    None => TNorm::Minimum,
                };
                if k == "gaussian" { Fuzzifier::gaussian(v, t) } else { Fuzzifier::triangular(v, t) }
            }
            _ => Err(err(alloc::format!("expected 'singleton', 'gaussian SIGMA [TNORM]' or 'triangular HALF_WIDTH [TNORM]', got {text:?}"))),
        }
    }

    /// The text [`parse`](Self::parse) reads.
    pub fn to_text(&self) -> alloc::string::String {
        match self {
            Fuzzifier::Singleton => "singleton".into(),
            Fuzzifier::Gaussian { sigma, tnorm } => alloc::format!("gaussian {sigma} {}", tnorm.fuzzylite_name()),
            Fuzzifier::Triangular { half_width, tnorm } => alloc::format!("triangular {half_width} {}", tnorm.fuzzylite_name()),
        }
    }

    /// The degree of `term` for the crisp input `x0`.
    pub fn degree(&self, term: &Term, x0: f64, vars: &[f64]) -> f64 {
        match self {
            Fuzzifier::Singleton => term.membership(x0, vars),
            _ if x0.is_nan() => f64::NAN,
            Fuzzifier::Gaussian { sigma, tnorm } => {
                let sigma = *sigma;
                if let (Shape::Gaussian(m, s), true) = (&term.shape, term.height == 1.0) {
                    if x0.is_infinite() {
                        return 0.0;
                    }
                    let d = x0 - m;
                    match tnorm {
                        TNorm::AlgebraicProduct => return (-d * d / (2.0 * (sigma * sigma + s * s))).exp(),
                        TNorm::Minimum => return (-d * d / (2.0 * (sigma + s) * (sigma + s))).exp(),
                        _ => {}
                    }
                }
                // at an infinite input the input's own set is 1 there (not inf - inf)
                let a = |x: f64| {
                    if x == x0 {
                        return 1.0;
                    }
                    let z = (x - x0) / sigma;
                    (-0.5 * z * z).exp()
                };
                sup(|x| tnorm.apply(a(x), term.membership(x, vars)), x0, 4.0 * sigma)
            }
            Fuzzifier::Triangular { half_width, tnorm } => {
                let half_width = *half_width;
                let a = |x: f64| (1.0 - (x - x0).abs() / half_width).max(0.0);
                sup(|x| tnorm.apply(a(x), term.membership(x, vars)), x0, half_width)
            }
        }
    }
}

fn sup(g: impl Fn(f64) -> f64, x0: f64, half: f64) -> f64 {
    if !x0.is_finite() {
        return g(x0);
    }
    let dx = 2.0 * half / (SCAN - 1) as f64;
    let (mut best, mut bx) = (f64::NEG_INFINITY, x0);
    for i in 0..SCAN {
        let x = x0 - half + i as f64 * dx;
        let v = g(x);
        if v > best {
            best = v;
            bx = x;
        }
    }
    // golden-section refinement on [bx - dx, bx + dx]
    let r = 0.618_033_988_749_894_9;
    let (mut a, mut b) = (bx - dx, bx + dx);
    let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
    let (mut gc, mut gd) = (g(c), g(d));
    for _ in 0..40 {
        if gc > gd {
            b = d;
            d = c;
            gd = gc;
            c = b - r * (b - a);
            gc = g(c);
        } else {
            a = c;
            c = d;
            gc = gd;
            d = a + r * (b - a);
            gd = g(d);
        }
    }
    best.max(gc).max(gd)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn term(kind: &str, p: &[f64]) -> Term {
        Term::new("t", "A", kind, p, "", &[]).unwrap()
    }

    #[test]
    fn closed_forms_match_the_numeric_supremum() {
        let t = term("Gaussian", &[1.0, 0.5]);
        let tt = term("Gaussian", &[1.0, 0.5, 0.999_999_999_999]); // forces the numeric path
        for tn in [TNorm::AlgebraicProduct, TNorm::Minimum] {
            let f = Fuzzifier::gaussian(0.3, tn.clone()).unwrap();
            for x0 in [-1.0, 0.0, 0.7, 1.0, 2.5] {
                let a = f.degree(&t, x0, &[]);
                let b = f.degree(&tt, x0, &[]);
                assert!((a - b).abs() < 1e-6, "{tn:?} at {x0}: closed {a} numeric {b}");
            }
        }
    }

    #[test]
    fn non_singleton_widens_and_singleton_is_membership() {
        let t = term("Triangle", &[0.0, 1.0, 2.0]);
        assert_eq!(Fuzzifier::Singleton.degree(&t, 0.5, &[]), 0.5);
        let f = Fuzzifier::triangular(0.5, TNorm::Minimum).unwrap();
        // triangles of slopes 1 and 2 crossing: sup min at x with x = 1 - 2 (x - 0.5)... = 2/3
        assert!((f.degree(&t, 0.5, &[]) - 2.0 / 3.0).abs() < 1e-9);
        assert!(f.degree(&t, -0.4, &[]) > 0.0);
        assert!(f.degree(&t, f64::NAN, &[]).is_nan());
        assert_eq!(Fuzzifier::gaussian(0.3, TNorm::Minimum).unwrap().degree(&t, f64::INFINITY, &[]), 0.0);
        assert_eq!(Fuzzifier::gaussian(0.0, TNorm::Minimum).unwrap_err().to_string(), "sigma: must be > 0, got 0");
    }
}
