//! Linguistic terms (membership functions) of fuzzylite and of MATLAB's Fuzzy Logic Toolbox.
//!
//! A [`Term`] is built from its fuzzylite class name and parameters, as a .fll file writes them
//! (`Triangle 0 0.5 1`); MATLAB names map onto them in the .fis reader (trimf -> Triangle,
//! gaussmf [s c] -> Gaussian c s, ...). Every shape takes an optional last parameter, the
//! height (default 1): Discrete takes it as an odd last value after its pairs, Function as its
//! one parameter. Memberships are in [0, height] for every x except NaN, which gives NaN (and a
//! Ramp whose start equals its end, NaN everywhere as in fuzzylite; a SemiEllipse whose start
//! equals its end is NaN at that point).
//! `Constant`, `Linear` and `Function` are consequent terms of Takagi-Sugeno systems: their
//! "membership" is a crisp value (a Function's scaled by its height).
//!
//! `Piecewise`, `InversePiecewise` and `GeneralPiecewise` are scikit-fuzzy's piecemf, ipiecemf
//! and gpiecemf (parameters a b c, and e f g for the general one).

pub mod piecewise;
pub mod smooth;

use super::function::{Function, Remainder};
use crate::Error;
use alloc::{boxed::Box, format, string::String, vec::Vec};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// The shape of a term and its parameters, in fuzzylite's order.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Triangle(f64, f64, f64),
    Trapezoid(f64, f64, f64, f64),
    Rectangle(f64, f64),
    /// Points sorted by x: xs, ys.
    Discrete(Vec<f64>, Vec<f64>),
    Bell(f64, f64, f64),
    Cosine(f64, f64),
    Gaussian(f64, f64),
    GaussianProduct(f64, f64, f64, f64),
    PiShape(f64, f64, f64, f64),
    SigmoidDifference(f64, f64, f64, f64),
    SigmoidProduct(f64, f64, f64, f64),
    Spike(f64, f64),
    Binary(f64, f64),
    Concave(f64, f64),
    Ramp(f64, f64),
    Sigmoid(f64, f64),
    SShape(f64, f64),
    ZShape(f64, f64),
    Constant(f64),
    /// Coefficients over the input variables, optionally followed by a constant; and the
    /// number of input variables (the engine sets it; the leading values of `vars`).
    Linear(Vec<f64>, usize),
    Function(Box<Function>),
    Arc(f64, f64),
    SemiEllipse(f64, f64),
    Piecewise(f64, f64, f64),
    InversePiecewise(f64, f64, f64),
    GeneralPiecewise([f64; 6]),
}

/// A named term of a variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Term {
    pub name: String,
    pub shape: Shape,
    pub height: f64,
}

/// (fuzzylite class name, number of shape parameters; None = variable).
pub const KINDS: [(&str, Option<usize>); 26] = [
    ("Triangle", Some(3)),
    ("Trapezoid", Some(4)),
    ("Rectangle", Some(2)),
    ("Discrete", None),
    ("Bell", Some(3)),
    ("Cosine", Some(2)),
    ("Gaussian", Some(2)),
    ("GaussianProduct", Some(4)),
    ("PiShape", Some(4)),
    ("SigmoidDifference", Some(4)),
    ("SigmoidProduct", Some(4)),
    ("Spike", Some(2)),
    ("Binary", Some(2)),
    ("Concave", Some(2)),
    ("Ramp", Some(2)),
    ("Sigmoid", Some(2)),
    ("SShape", Some(2)),
    ("ZShape", Some(2)),
    ("Constant", Some(1)),
    ("Linear", None),
    ("Function", Some(0)),
    ("Arc", Some(2)),
    ("SemiEllipse", Some(2)),
    ("Piecewise", Some(3)),
    ("InversePiecewise", Some(3)),
    ("GeneralPiecewise", Some(6)),
];

/// scikit-fuzzy's requirement on piecemf's [a, b, c], made strict where its formula would
/// divide by zero or leave [0, 1]: 0 <= b, a < b <= c, c > 0.
fn piece_params(field: &str, kind: &str, a: f64, b: f64, c: f64) -> crate::Result<()> {
    if !(a < b && b <= c && b >= 0.0 && c > 0.0) {
        return Err(Error::new(field, format!("{kind} needs a < b <= c with b >= 0 and c > 0, got [{a}, {b}, {c}]")));
    }
    Ok(())
}

fn ordered(field: &str, kind: &str, p: &[f64]) -> crate::Result<()> {
    if let Some(i) = p.windows(2).position(|w| !(w[0] <= w[1])) {
        return Err(Error::new(field, format!("{kind} parameters must be non-decreasing, but {} > {} (parameters {} and {})", p[i], p[i + 1], i + 1, i + 2)));
    }
    Ok(())
}

fn positive(field: &str, kind: &str, what: &str, v: f64) -> crate::Result<()> {
    if v > 0.0 && v.is_finite() { Ok(()) } else { Err(Error::new(field, format!("{kind} {what} must be > 0, got {v}"))) }
}

impl Term {
    /// Build a term from its class name (case-insensitive) and parameters. `Function` takes
    /// its expression in `text`, compiled over `names` (the engine's variables, inputs then
    /// outputs); `field` names the term in errors.
    pub fn new(field: &str, name: &str, kind: &str, params: &[f64], text: &str, names: &[&str]) -> crate::Result<Term> {
        Term::new_with(field, name, kind, params, text, names, Remainder::Truncated)
    }

    /// [`new`](Self::new) with a Function's `%` read as `remainder` defines it.
    pub fn new_with(field: &str, name: &str, kind: &str, params: &[f64], text: &str, names: &[&str], remainder: Remainder) -> crate::Result<Term> {
        let Some(&(kind, n)) = KINDS.iter().find(|(k, _)| k.eq_ignore_ascii_case(kind)) else {
            let all: Vec<&str> = KINDS.iter().map(|k| k.0).collect();
            return Err(Error::new(field, format!("unknown term type {kind:?}; expected one of {}", all.join(", "))));
        };
        if let Some(i) = params.iter().position(|v| v.is_nan()) {
            return Err(Error::new(field, format!("{kind} parameter {} is NaN", i + 1)));
        }
        let mut height = 1.0;
        let p: &[f64] = match n {
            None if kind == "Discrete" && params.len() % 2 == 1 && params.len() >= 3 => {
                height = params[params.len() - 1];
                &params[..params.len() - 1]
            }
            Some(n) if params.len() == n + 1 && kind != "Constant" => {
                height = params[n];
                &params[..n]
            }
            Some(n) if params.len() != n => {
                return Err(Error::new(field, format!("{kind} takes {n} parameters{}, got {}", if kind != "Constant" { format!(" (or {} with a height)", n + 1) } else { String::new() }, params.len())));
            }
            _ => params,
        };
        if !(height.is_finite() && (0.0..=1.0).contains(&height)) && kind != "Constant" {
            return Err(Error::new(field, format!("{kind} height must be in [0, 1], got {height}")));
        }
        let shape = match kind {
            "Triangle" => {
                ordered(field, kind, p)?;
                Shape::Triangle(p[0], p[1], p[2])
            }
            "Trapezoid" => {
                ordered(field, kind, p)?;
                Shape::Trapezoid(p[0], p[1], p[2], p[3])
            }
            "Rectangle" => {
                ordered(field, kind, p)?;
                Shape::Rectangle(p[0], p[1])
            }
            "Discrete" => {
                if p.len() < 2 || p.len() % 2 != 0 {
                    return Err(Error::new(field, format!("Discrete takes pairs x1 y1 x2 y2 ... (at least one) and an optional height, got {} values", params.len())));
                }
                let mut pts: Vec<(f64, f64)> = p.chunks(2).map(|c| (c[0], c[1])).collect();
                if let Some(i) = pts.iter().position(|(x, y)| !x.is_finite() || !(0.0..=1.0).contains(y)) {
                    return Err(Error::new(field, format!("Discrete point {} must have a finite x and y in [0, 1], got ({}, {})", i + 1, pts[i].0, pts[i].1)));
                }
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                Shape::Discrete(pts.iter().map(|q| q.0).collect(), pts.iter().map(|q| q.1).collect())
            }
            "Bell" => {
                positive(field, kind, "width", p[1].abs())?;
                Shape::Bell(p[0], p[1].abs(), p[2])
            }
            "Cosine" => {
                positive(field, kind, "width", p[1])?;
                Shape::Cosine(p[0], p[1])
            }
            "Gaussian" => {
                positive(field, kind, "standard deviation", p[1].abs())?;
                Shape::Gaussian(p[0], p[1].abs())
            }
            "GaussianProduct" => {
                positive(field, kind, "first standard deviation", p[1].abs())?;
                positive(field, kind, "second standard deviation", p[3].abs())?;
                Shape::GaussianProduct(p[0], p[1].abs(), p[2], p[3].abs())
            }
            "PiShape" => {
                ordered(field, kind, p)?;
                Shape::PiShape(p[0], p[1], p[2], p[3])
            }
            "SigmoidDifference" => Shape::SigmoidDifference(p[0], p[1], p[2], p[3]),
            "SigmoidProduct" => Shape::SigmoidProduct(p[0], p[1], p[2], p[3]),
            "Spike" => {
                positive(field, kind, "width", p[1])?;
                Shape::Spike(p[0], p[1])
            }
            "Binary" => Shape::Binary(p[0], p[1]),
            "Concave" => Shape::Concave(p[0], p[1]),
            "Ramp" => Shape::Ramp(p[0], p[1]),
            "Sigmoid" => Shape::Sigmoid(p[0], p[1]),
            "SShape" => {
                ordered(field, kind, p)?;
                Shape::SShape(p[0], p[1])
            }
            "ZShape" => {
                ordered(field, kind, p)?;
                Shape::ZShape(p[0], p[1])
            }
            "Constant" => Shape::Constant(p[0]),
            "Linear" => Shape::Linear(p.to_vec(), usize::MAX),
            "Function" => {
                let f = Function::parse_with(text, names, remainder).map_err(|e| Error::new(field, e.message))?;
                Shape::Function(Box::new(f))
            }
            "Arc" => Shape::Arc(p[0], p[1]),
            "SemiEllipse" => Shape::SemiEllipse(p[0], p[1]),
            "Piecewise" | "InversePiecewise" => {
                piece_params(field, kind, p[0], p[1], p[2])?;
                if kind == "Piecewise" { Shape::Piecewise(p[0], p[1], p[2]) } else { Shape::InversePiecewise(p[0], p[1], p[2]) }
            }
            "GeneralPiecewise" => {
                piece_params(field, kind, p[0], p[1], p[2])?;
                piece_params(field, kind, p[3], p[4], p[5])?;
                if !(p[2] <= p[3] || p[5] <= p[0]) {
                    return Err(Error::new(field, format!("GeneralPiecewise needs c <= e or g <= a, got [{}, {}, {}] and [{}, {}, {}]", p[0], p[1], p[2], p[3], p[4], p[5])));
                }
                Shape::GeneralPiecewise([p[0], p[1], p[2], p[3], p[4], p[5]])
            }
            _ => unreachable!(),
        };
        if let Shape::Triangle(..) | Shape::Trapezoid(..) | Shape::Rectangle(..) | Shape::Constant(_) = shape {
            // infinite breakpoints are open shoulders; fine.
        } else if let Some(i) = p.iter().position(|v| v.is_infinite()) {
            if !matches!(shape, Shape::Binary(..)) {
                return Err(Error::new(field, format!("{kind} parameter {} must be finite, got {}", i + 1, p[i])));
            }
        }
        Ok(Term { name: String::from(name), shape, height })
    }

    /// Tell a Linear term how many input variables lead the value array.
    pub fn bind_inputs(&mut self, n_inputs: usize) {
        if let Shape::Linear(_, n) = &mut self.shape {
            *n = n_inputs;
        }
    }

    /// The fuzzylite class name.
    pub fn kind(&self) -> &'static str {
        match &self.shape {
            Shape::Triangle(..) => "Triangle",
            Shape::Trapezoid(..) => "Trapezoid",
            Shape::Rectangle(..) => "Rectangle",
            Shape::Discrete(..) => "Discrete",
            Shape::Bell(..) => "Bell",
            Shape::Cosine(..) => "Cosine",
            Shape::Gaussian(..) => "Gaussian",
            Shape::GaussianProduct(..) => "GaussianProduct",
            Shape::PiShape(..) => "PiShape",
            Shape::SigmoidDifference(..) => "SigmoidDifference",
            Shape::SigmoidProduct(..) => "SigmoidProduct",
            Shape::Spike(..) => "Spike",
            Shape::Binary(..) => "Binary",
            Shape::Concave(..) => "Concave",
            Shape::Ramp(..) => "Ramp",
            Shape::Sigmoid(..) => "Sigmoid",
            Shape::SShape(..) => "SShape",
            Shape::ZShape(..) => "ZShape",
            Shape::Constant(_) => "Constant",
            Shape::Linear(..) => "Linear",
            Shape::Function(_) => "Function",
            Shape::Arc(..) => "Arc",
            Shape::SemiEllipse(..) => "SemiEllipse",
            Shape::Piecewise(..) => "Piecewise",
            Shape::InversePiecewise(..) => "InversePiecewise",
            Shape::GeneralPiecewise(_) => "GeneralPiecewise",
        }
    }

    /// Shape parameters in fuzzylite's order (without the height).
    pub fn params(&self) -> Vec<f64> {
        use alloc::vec;
        match &self.shape {
            Shape::Triangle(a, b, c) | Shape::Bell(a, b, c) | Shape::Piecewise(a, b, c) | Shape::InversePiecewise(a, b, c) => vec![*a, *b, *c],
            Shape::GeneralPiecewise(p) => p.to_vec(),
            Shape::Trapezoid(a, b, c, d)
            | Shape::GaussianProduct(a, b, c, d)
            | Shape::PiShape(a, b, c, d)
            | Shape::SigmoidDifference(a, b, c, d)
            | Shape::SigmoidProduct(a, b, c, d) => vec![*a, *b, *c, *d],
            Shape::Rectangle(a, b)
            | Shape::Cosine(a, b)
            | Shape::Gaussian(a, b)
            | Shape::Spike(a, b)
            | Shape::Binary(a, b)
            | Shape::Concave(a, b)
            | Shape::Ramp(a, b)
            | Shape::Sigmoid(a, b)
            | Shape::SShape(a, b)
            | Shape::ZShape(a, b)
            | Shape::Arc(a, b)
            | Shape::SemiEllipse(a, b) => vec![*a, *b],
            Shape::Discrete(xs, ys) => xs.iter().zip(ys).flat_map(|(x, y)| [*x, *y]).collect(),
            Shape::Constant(c) => vec![*c],
            Shape::Linear(c, _) => c.clone(),
            Shape::Function(_) => Vec::new(),
        }
    }

    /// The expression of a Function term ("" otherwise).
    pub fn text(&self) -> &str {
        match &self.shape {
            Shape::Function(f) => f.text(),
            _ => "",
        }
    }

    /// True for the crisp-valued consequents of Takagi-Sugeno systems.
    pub fn is_crisp(&self) -> bool {
        matches!(self.shape, Shape::Constant(_) | Shape::Linear(..) | Shape::Function(_))
    }

    /// True for the shapes made of lines (the ones exact defuzzification takes).
    pub fn is_piecewise_linear(&self) -> bool {
        matches!(
            self.shape,
            Shape::Triangle(..) | Shape::Trapezoid(..) | Shape::Rectangle(..) | Shape::Discrete(..) | Shape::Ramp(..) | Shape::Binary(..) | Shape::Piecewise(..) | Shape::InversePiecewise(..) | Shape::GeneralPiecewise(_)
        )
    }

    /// Append the x at which a piecewise-linear term changes slope or jumps (between two of
    /// them it is one line); nothing for the other shapes.
    pub fn breakpoints(&self, out: &mut Vec<f64>) {
        match &self.shape {
            Shape::Triangle(a, b, c) | Shape::Piecewise(a, b, c) | Shape::InversePiecewise(a, b, c) => out.extend_from_slice(&[*a, *b, *c]),
            Shape::Trapezoid(a, b, c, d) => out.extend_from_slice(&[*a, *b, *c, *d]),
            Shape::Rectangle(a, b) | Shape::Ramp(a, b) => out.extend_from_slice(&[*a, *b]),
            Shape::Binary(a, _) => out.push(*a),
            Shape::Discrete(xs, _) => out.extend_from_slice(xs),
            Shape::GeneralPiecewise(p) => out.extend_from_slice(p),
            _ => {}
        }
    }

    /// True for the monotonic shapes a Tsukamoto consequent may use.
    pub fn is_monotonic(&self) -> bool {
        matches!(self.shape, Shape::Ramp(..) | Shape::Sigmoid(..) | Shape::SShape(..) | Shape::ZShape(..) | Shape::Concave(..) | Shape::Arc(..))
    }

    /// Membership at `x` (crisp value for Constant/Linear/Function). `vars` are the engine's
    /// values (inputs then outputs), read by Linear (inputs 0..k) and Function.
    #[inline]
    pub fn membership(&self, x: f64, vars: &[f64]) -> f64 {
        use piecewise as p;
        use smooth as s;
        let m = match &self.shape {
            Shape::Triangle(a, b, c) => p::triangle(x, *a, *b, *c),
            Shape::Trapezoid(a, b, c, d) => p::trapezoid(x, *a, *b, *c, *d),
            Shape::Rectangle(a, b) => p::rectangle(x, *a, *b),
            Shape::Discrete(xs, ys) => p::discrete(x, xs, ys),
            Shape::Bell(c, w, sl) => s::bell(x, *c, *w, *sl),
            Shape::Cosine(c, w) => s::cosine(x, *c, *w),
            Shape::Gaussian(m, sd) => s::gaussian(x, *m, *sd),
            Shape::GaussianProduct(a, b, c, d) => s::gaussian_product(x, *a, *b, *c, *d),
            Shape::PiShape(a, b, c, d) => s::pi_shape(x, *a, *b, *c, *d),
            Shape::SigmoidDifference(a, b, c, d) => s::sigmoid_difference(x, *a, *b, *c, *d),
            Shape::SigmoidProduct(a, b, c, d) => s::sigmoid_product(x, *a, *b, *c, *d),
            Shape::Spike(c, w) => s::spike(x, *c, *w),
            Shape::Binary(a, d) => p::binary(x, *a, *d),
            Shape::Concave(i, e) => p::concave(x, *i, *e),
            Shape::Ramp(a, b) => p::ramp(x, *a, *b),
            Shape::Sigmoid(i, sl) => s::sigmoid(x, *i, *sl),
            Shape::SShape(a, b) => s::s_shape(x, *a, *b),
            Shape::ZShape(a, b) => s::z_shape(x, *a, *b),
            Shape::Constant(c) => return *c,
            Shape::Linear(c, n) => {
                let k = c.len().min(vars.len()).min(*n);
                let mut v: f64 = c.iter().zip(vars).take(k).map(|(a, b)| a * b).sum();
                if c.len() > k {
                    v += c[k];
                }
                return v;
            }
            Shape::Function(f) => return self.height * f.eval(x, vars),
            Shape::Arc(a, b) => p::arc(x, *a, *b),
            Shape::SemiEllipse(a, b) => p::semi_ellipse(x, *a, *b),
            Shape::Piecewise(a, b, c) => p::piece(x, *a, *b, *c),
            Shape::InversePiecewise(a, b, c) => 1.0 - p::piece(x, *a, *b, *c),
            Shape::GeneralPiecewise(q) => p::general_piece(x, *q),
        };
        self.height * m
    }

    /// Tsukamoto: the x at which a monotonic term reaches `w` (not clamped, as fuzzylite: a
    /// Concave term's x runs off to infinity as w -> 0).
    pub fn tsukamoto(&self, w: f64) -> f64 {
        let h = self.height;
        let w = if h > 0.0 { w / h } else { w };
        match self.shape {
            Shape::Ramp(a, b) => a + w * (b - a),
            Shape::Sigmoid(i, s) => {
                if s == 0.0 { f64::NAN } else { i + (w / (1.0 - w)).ln() / s }
            }
            Shape::SShape(a, b) => {
                if w <= 0.5 { a + (b - a) * (w / 2.0).sqrt() } else { b - (b - a) * ((1.0 - w) / 2.0).sqrt() }
            }
            Shape::ZShape(a, b) => {
                if w >= 0.5 { a + (b - a) * ((1.0 - w) / 2.0).sqrt() } else { b - (b - a) * (w / 2.0).sqrt() }
            }
            Shape::Concave(i, e) => {
                if i <= e { 2.0 * e - i - (e - i) / w } else { (i - e) / w + 2.0 * e - i }
            }
            // fuzzylite: x = c -+ sqrt(r^2 - (w r)^2), c = end, r = end - start
            Shape::Arc(s, e) => {
                let r = e - s;
                let d = (r * r - (w * r) * (w * r)).sqrt();
                if s < e { e - d } else { e + d }
            }
            _ => f64::NAN,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec;
    use proptest::prelude::*;

    fn t(kind: &str, p: &[f64]) -> Term {
        Term::new("term", "A", kind, p, "", &[]).unwrap()
    }

    #[test]
    fn known_values() {
        assert_eq!(t("Triangle", &[0.0, 1.0, 2.0]).membership(0.5, &[]), 0.5);
        assert_eq!(t("Triangle", &[0.0, 0.0, 1.0]).membership(0.0, &[]), 1.0);
        assert_eq!(t("Trapezoid", &[0.0, 0.0, 1.0, 3.0]).membership(2.0, &[]), 0.5);
        assert_eq!(t("Trapezoid", &[f64::NEG_INFINITY, f64::NEG_INFINITY, 1.0, 3.0]).membership(-1e300, &[]), 1.0);
        assert!((t("Gaussian", &[5.0, 1.5]).membership(6.5, &[]) - (-0.5f64).exp()).abs() < 1e-15);
        assert!((t("Bell", &[0.0, 2.0, 1.0]).membership(2.0, &[]) - 0.5).abs() < 1e-15);
        assert_eq!(t("Ramp", &[1.0, 0.0]).membership(0.25, &[]), 0.75);
        assert_eq!(t("SShape", &[0.0, 1.0]).membership(0.5, &[]), 0.5);
        assert_eq!(t("ZShape", &[0.0, 1.0]).membership(0.25, &[]), 0.875);
        assert_eq!(t("PiShape", &[0.0, 1.0, 2.0, 3.0]).membership(1.5, &[]), 1.0);
        assert_eq!(t("Sigmoid", &[0.0, 3.0]).membership(0.0, &[]), 0.5);
        assert_eq!(t("Spike", &[0.0, 1.0]).membership(0.0, &[]), 1.0);
        assert_eq!(t("Binary", &[0.0, f64::INFINITY]).membership(0.0, &[]), 1.0);
        assert_eq!(t("Concave", &[0.0, 1.0]).membership(0.0, &[]), 0.5);
        assert_eq!(t("Cosine", &[0.0, 2.0]).membership(0.5, &[]), 0.5);
        assert_eq!(t("Discrete", &[0.0, 0.0, 1.0, 1.0, 2.0, 0.0]).membership(1.5, &[]), 0.5);
        assert_eq!(t("Triangle", &[0.0, 1.0, 2.0, 0.5]).membership(1.0, &[]), 0.5);
        assert_eq!(t("Constant", &[-3.0]).membership(0.0, &[]), -3.0);
        assert_eq!(t("Linear", &[2.0, 3.0, 1.0]).membership(0.0, &[1.0, 2.0]), 9.0);
        let f = Term::new("t", "f", "Function", &[], "sin(u)/u", &["u"]).unwrap();
        assert!((f.membership(0.0, &[0.5]) - 0.5f64.sin() / 0.5).abs() < 1e-15);
    }

    #[test]
    fn arc_semi_ellipse_piecewise_and_heights() {
        // Arc 0 2: quarter circle centred at (2, 0) of radius 2: sqrt(4 - (x - 2)^2) / 2
        let a = t("Arc", &[0.0, 2.0]);
        assert_eq!(a.membership(0.0, &[]), 0.0);
        assert_eq!(a.membership(2.0, &[]), 1.0);
        assert!((a.membership(1.0, &[]) - 3f64.sqrt() / 2.0).abs() < 1e-15);
        assert_eq!(a.membership(-1.0, &[]), 0.0);
        assert_eq!(a.membership(f64::INFINITY, &[]), 1.0);
        assert_eq!(a.membership(f64::NEG_INFINITY, &[]), 0.0);
        let d = t("Arc", &[2.0, 0.0, 0.5]);
        assert!((d.membership(1.0, &[]) - 0.5 * 3f64.sqrt() / 2.0).abs() < 1e-15);
        assert_eq!(d.membership(-5.0, &[]), 0.5);
        assert_eq!(d.membership(f64::NEG_INFINITY, &[]), 0.5);
        assert_eq!(t("Arc", &[1.0, 1.0]).membership(1.0, &[]), 0.0);
        // SemiEllipse 0 2: sqrt(1 - (x - 1)^2)
        let e = t("SemiEllipse", &[0.0, 2.0, 0.8]);
        assert!((e.membership(0.5, &[]) - 0.8 * 0.75f64.sqrt()).abs() < 1e-15);
        assert_eq!(e.membership(1.0, &[]), 0.8);
        assert_eq!(e.membership(2.5, &[]), 0.0);
        assert_eq!(e.membership(f64::INFINITY, &[]), 0.0);
        assert!(t("SemiEllipse", &[1.0, 1.0]).membership(1.0, &[]).is_nan());
        assert_eq!(t("SemiEllipse", &[1.0, 1.0]).membership(1.5, &[]), 0.0);
        // piecemf [1, 2, 4]: 0, 2 (x - 1) / 4 on [1, 2], x / 4 on [2, 4], 1
        let p = t("Piecewise", &[1.0, 2.0, 4.0]);
        for (x, y) in [(0.0, 0.0), (1.0, 0.0), (1.5, 0.25), (2.0, 0.5), (3.0, 0.75), (4.0, 1.0), (9.0, 1.0)] {
            assert_eq!(p.membership(x, &[]), y, "piecemf at {x}");
            assert_eq!(t("InversePiecewise", &[1.0, 2.0, 4.0]).membership(x, &[]), 1.0 - y, "ipiecemf at {x}");
        }
        let g = t("GeneralPiecewise", &[1.0, 2.0, 4.0, 5.0, 6.0, 8.0]);
        for (x, y) in [(0.0, 0.0), (1.5, 0.25), (3.0, 0.75), (4.5, 1.0), (5.5, 1.0 - 6.0 * 0.5 / 8.0), (7.0, 1.0 - 7.0 / 8.0), (9.0, 0.0)] {
            assert!((g.membership(x, &[]) - y).abs() < 1e-15, "gpiecemf at {x}: {}", g.membership(x, &[]));
        }
        let g = t("GeneralPiecewise", &[5.0, 6.0, 8.0, 1.0, 2.0, 4.0]);
        for (x, y) in [(0.0, 1.0), (3.0, 0.25), (4.5, 0.0), (7.0, 7.0 / 8.0), (9.0, 1.0)] {
            assert!((g.membership(x, &[]) - y).abs() < 1e-15, "gpiecemf (g <= a) at {x}");
        }
        // heights: Discrete's odd last value, Function's one parameter
        let d = t("Discrete", &[0.0, 0.0, 1.0, 1.0, 0.5]);
        assert_eq!(d.membership(0.5, &[]), 0.25);
        assert_eq!(d.params(), vec![0.0, 0.0, 1.0, 1.0]);
        let f = Term::new("t", "f", "Function", &[0.5], "x * 2", &[]).unwrap();
        assert_eq!(f.membership(0.25, &[]), 0.25);
        // fuzzylite: a Ramp of equal ends is NaN everywhere
        assert!(t("Ramp", &[1.0, 1.0]).membership(0.0, &[]).is_nan());
        assert!(t("Ramp", &[1.0, 1.0]).membership(f64::INFINITY, &[]).is_nan());
        for (k, p) in [("Piecewise", vec![2.0, 1.0, 4.0]), ("Piecewise", vec![-2.0, -1.0, 4.0]), ("Piecewise", vec![-2.0, 0.0, 0.0]), ("GeneralPiecewise", vec![1.0, 2.0, 4.0, 3.0, 6.0, 8.0])] {
            assert!(Term::new("f", "A", k, &p, "", &[]).is_err(), "{k} {p:?}");
        }
        assert!(Term::new("f", "A", "Discrete", &[0.0, 0.0, 1.0, 1.0, 2.0], "", &[]).unwrap_err().to_string().contains("height must be in [0, 1]"));
    }

    #[test]
    fn errors_name_the_problem() {
        let e = Term::new("input.x.term A", "A", "Triangel", &[0.0], "", &[]).unwrap_err().to_string();
        assert!(e.starts_with("input.x.term A: unknown term type \"Triangel\""), "{e}");
        let e = Term::new("f", "A", "Triangle", &[0.0, 1.0], "", &[]).unwrap_err().to_string();
        assert!(e.contains("Triangle takes 3 parameters (or 4 with a height), got 2"), "{e}");
        let e = Term::new("f", "A", "Triangle", &[2.0, 1.0, 3.0], "", &[]).unwrap_err().to_string();
        assert!(e.contains("non-decreasing"), "{e}");
        let e = Term::new("f", "A", "Gaussian", &[0.0, 0.0], "", &[]).unwrap_err().to_string();
        assert!(e.contains("standard deviation must be > 0"), "{e}");
        let e = Term::new("f", "A", "Gaussian", &[f64::NAN, 1.0], "", &[]).unwrap_err().to_string();
        assert!(e.contains("parameter 1 is NaN"), "{e}");
        let e = Term::new("f", "A", "Function", &[], "y + 1", &["x1"]).unwrap_err().to_string();
        assert!(e.contains("unknown variable \"y\""), "{e}");
    }

    #[test]
    fn tsukamoto_inverts() {
        for (k, p) in [("Arc", vec![0.0, 2.0]), ("Arc", vec![3.0, -1.0, 0.7]), ("Ramp", vec![0.0, 2.0]), ("Ramp", vec![2.0, 0.0]), ("Sigmoid", vec![1.0, 4.0]), ("SShape", vec![0.0, 2.0]), ("ZShape", vec![0.0, 2.0]), ("Concave", vec![0.0, 2.0]), ("Concave", vec![2.0, 0.0])] {
            let term = t(k, &p);
            for w in [0.1, 0.3, 0.5, 0.7, 0.9].map(|w| w * term.height) {
                let x = term.tsukamoto(w);
                assert!((term.membership(x, &[]) - w).abs() < 1e-9, "{k} {p:?} at {w}: x {x}");
            }
        }
    }

    fn shapes() -> impl Strategy<Value = Term> {
        let a = -5.0f64..5.0;
        (0usize..23, proptest::collection::vec(-5.0f64..5.0, 4), 0.01f64..3.0, a, 0.0f64..=1.0).prop_map(|(k, mut v, w, c, h)| {
            v.sort_by(|a, b| a.total_cmp(b));
            let (kind, p): (&str, Vec<f64>) = match k {
                0 => ("Triangle", v[..3].to_vec()),
                1 => ("Trapezoid", v.clone()),
                2 => ("Rectangle", v[..2].to_vec()),
                3 => ("Discrete", vec![v[0], 0.2, v[1], 1.0, v[2], 0.0]),
                4 => ("Bell", vec![c, w, w * 2.0]),
                5 => ("Cosine", vec![c, w]),
                6 => ("Gaussian", vec![c, w]),
                7 => ("GaussianProduct", vec![v[0], w, v[1], w * 0.5]),
                8 => ("PiShape", v.clone()),
                9 => ("SigmoidDifference", vec![v[0], 1.0 / w, 2.0 / w, v[2]]),
                10 => ("SigmoidProduct", vec![v[0], 1.0 / w, -2.0 / w, v[2]]),
                11 => ("Spike", vec![c, w]),
                12 => ("Binary", vec![c, if w > 1.0 { f64::INFINITY } else { f64::NEG_INFINITY }]),
                13 => ("Concave", vec![v[0], v[1] + 0.01 * w]),
                14 => ("Ramp", vec![v[0], v[3]]),
                15 => ("Sigmoid", vec![c, (w - 1.5) * 10.0]),
                16 => ("SShape", vec![v[0], v[2]]),
                17 => ("ZShape", vec![v[0], v[2]]),
                18 => ("Arc", if w > 1.5 { vec![v[0], v[3] + 0.01] } else { vec![v[3] + 0.01, v[0]] }),
                19 => ("SemiEllipse", vec![v[0], v[3] + 0.01]),
                20 => ("Piecewise", vec![v[0] - 6.0, w, w + c.abs()]),
                21 => ("InversePiecewise", vec![-w, v[1].abs(), v[1].abs() + w]),
                _ => ("GeneralPiecewise", vec![v[0] - 20.0, w, w + 1.0, w + 2.0, w + 3.0, w + 3.5]),
            };
            let mut p = p;
            p.push(h);
            Term::new("t", "A", kind, &p, "", &[]).unwrap()
        })
    }

    proptest! {
        #[test]
        fn memberships_are_in_unit_interval(term in shapes(), x in -20.0f64..20.0) {
            for x in [x, f64::INFINITY, f64::NEG_INFINITY, 1e308, -1e308] {
                let m = term.membership(x, &[]);
                prop_assert!((0.0..=term.height).contains(&m), "{:?} at {x}: {m}", term);
            }
            prop_assert!(term.membership(f64::NAN, &[]).is_nan());
        }
    }
}
