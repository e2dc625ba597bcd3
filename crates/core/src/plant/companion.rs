//! Companion-form plant of any order n, eq. (1): the class for which Theorem 1 holds.

use super::Plant;
use crate::error::check;
use crate::Error;
use alloc::{boxed::Box, format, string::String, vec::Vec};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// A known scalar nonlinearity f_i of eq. (1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Nonlinearity {
    /// f(x) = x
    Identity,
    /// f(x) = sin x
    Sin,
    /// f(x) = cos x
    Cos,
    /// f(x) = x |x| (quadratic drag)
    SignedSquare,
    /// f(x) = x^3
    Cube,
    /// f(x) = tanh x
    Tanh,
}

impl Nonlinearity {
    /// Every nonlinearity with the name the configuration layer uses for it.
    pub const ALL: [(&'static str, Nonlinearity); 6] = [
        ("identity", Nonlinearity::Identity),
        ("sin", Nonlinearity::Sin),
        ("cos", Nonlinearity::Cos),
        ("signed_square", Nonlinearity::SignedSquare),
        ("cube", Nonlinearity::Cube),
        ("tanh", Nonlinearity::Tanh),
    ];

    /// The nonlinearity called `name` (see [`ALL`](Self::ALL)); an error naming `field` and
    /// listing the valid names otherwise.
    pub fn from_name(field: &str, name: &str) -> crate::Result<Self> {
        match Self::ALL.iter().find(|(n, _)| *n == name) {
            Some((_, f)) => Ok(*f),
            None => {
                let names: Vec<&str> = Self::ALL.iter().map(|(n, _)| *n).collect();
                Err(Error::new(field, format!("unknown function {name:?}, expected one of {}", names.join(", "))))
            }
        }
    }

    pub fn name(self) -> &'static str {
        Self::ALL.iter().find(|(_, f)| *f == self).map(|(n, _)| *n).unwrap_or("?")
    }

    #[inline]
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Nonlinearity::Identity => x,
            Nonlinearity::Sin => x.sin(),
            Nonlinearity::Cos => x.cos(),
            Nonlinearity::SignedSquare => x * x.abs(),
            Nonlinearity::Cube => x * x * x,
            Nonlinearity::Tanh => x.tanh(),
        }
    }
}

/// x_i' = x_{i+1} (i < n), x_n' = a_1 f_1(x_1) + ... + a_n f_n(x_n) + b u + d (eq. 1), with
/// constant a_i and b (b != 0) and known f_i. The state is x = [x_1 .. x_n]; d enters x_n'.
#[derive(Clone, Debug, PartialEq)]
pub struct CompanionPlant {
    a: Vec<f64>,
    functions: Vec<Nonlinearity>,
    b: f64,
}

impl CompanionPlant {
    /// `a` and `functions` have one entry per state (the order n).
    pub fn new(a: Vec<f64>, functions: Vec<Nonlinearity>, b: f64) -> crate::Result<Self> {
        if a.is_empty() {
            return Err(Error::new("a", "must have at least one coefficient (the order n)"));
        }
        check::all_finite("a", &a)?;
        check::len_of("functions", functions.len(), a.len(), "one per coefficient of a")?;
        check::finite("b", b)?;
        if b == 0.0 {
            return Err(Error::new("b", "must be nonzero (the plant must be controllable)"));
        }
        Ok(CompanionPlant { a, functions, b })
    }

    /// The plant from function names (see [`Nonlinearity::ALL`]).
    pub fn from_names(a: Vec<f64>, functions: &[String], b: f64) -> crate::Result<Self> {
        let f = functions
            .iter()
            .enumerate()
            .map(|(i, n)| Nonlinearity::from_name(&format!("functions[{i}]"), n))
            .collect::<crate::Result<Vec<_>>>()?;
        Self::new(a, f, b)
    }

    /// The divergence bound on every state unless an experiment sets one.
    pub const DEFAULT_BOUND: f64 = 1e6;

    pub fn order(&self) -> usize {
        self.a.len()
    }
    pub fn a(&self) -> &[f64] {
        &self.a
    }
    pub fn b(&self) -> f64 {
        self.b
    }
    pub fn functions(&self) -> &[Nonlinearity] {
        &self.functions
    }

    /// The parameters of the regression form that the Theorem 1 controller estimates:
    /// Theta = [h, h a_1, .., h a_n] with h = 1/b (docs/theory.md).
    pub fn true_parameters(&self) -> Vec<f64> {
        let h = 1.0 / self.b;
        core::iter::once(h).chain(self.a.iter().map(|a| h * a)).collect()
    }
}

impl Plant for CompanionPlant {
    fn dim(&self) -> usize {
        self.a.len()
    }

    #[inline]
    fn derivative(&self, _t: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]) {
        let n = self.a.len();
        let mut f = self.b * u + d;
        for i in 0..n {
            f += self.a[i] * self.functions[i].apply(x[i]);
        }
        dx[..n - 1].copy_from_slice(&x[1..n]);
        dx[n - 1] = f;
    }

    /// x_1 .. x_n: the model is abstract, so are its states ("x1" .. "xn", no unit).
    fn state_names(&self) -> Vec<String> {
        (1..=self.order()).map(|i| format!("x{i}")).collect()
    }
    fn state_units(&self) -> Vec<String> {
        alloc::vec![String::new(); self.order()]
    }
    fn input_name(&self) -> String {
        String::from("u")
    }
    fn input_unit(&self) -> String {
        String::new()
    }
    /// Every state: eq. (1) is in companion form, x_{i+1} = x_i'.
    fn tracked_states(&self) -> Vec<usize> {
        (0..self.order()).collect()
    }
    /// |x_i| <= [`DEFAULT_BOUND`](CompanionPlant::DEFAULT_BOUND) on every state: a guard against
    /// finite escape, far from any trajectory of a stable run.
    fn default_bounds(&self) -> Vec<(usize, f64)> {
        (0..self.order()).map(|i| (i, Self::DEFAULT_BOUND)).collect()
    }
    fn wrapped_states(&self) -> Vec<usize> {
        Vec::new()
    }
    /// The model has no friction: a copy.
    fn as_any(&self) -> Option<&dyn core::any::Any> {
        Some(self)
    }
    fn without_friction(&self) -> Box<dyn Plant> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::{string::ToString, vec};

    #[test]
    fn derivative_is_eq1() {
        let p = CompanionPlant::new(vec![-2.0, 0.5, 1.5], vec![Nonlinearity::Sin, Nonlinearity::SignedSquare, Nonlinearity::Tanh], 3.0).unwrap();
        let x = [0.3, -0.7, 1.1];
        let mut dx = [0.0; 3];
        p.derivative(0.0, &x, 0.4, 0.1, &mut dx);
        let want = -2.0 * 0.3f64.sin() + 0.5 * (-0.7 * 0.7) + 1.5 * 1.1f64.tanh() + 3.0 * 0.4 + 0.1;
        assert_eq!(&dx[..2], &[-0.7, 1.1]);
        assert!((dx[2] - want).abs() < 1e-15);
        assert_eq!(p.true_parameters(), vec![1.0 / 3.0, -2.0 / 3.0, 0.5 / 3.0, 1.5 / 3.0]);
        for (name, f) in Nonlinearity::ALL {
            assert_eq!(Nonlinearity::from_name("f", name).unwrap(), f);
            assert_eq!(f.name(), name);
        }
        assert_eq!(Nonlinearity::Cube.apply(-2.0), -8.0);
        assert_eq!(Nonlinearity::Cos.apply(0.0), 1.0);
        assert_eq!(Nonlinearity::Identity.apply(0.25), 0.25);
    }

    #[test]
    fn first_order_plant() {
        let p = CompanionPlant::new(vec![-1.0], vec![Nonlinearity::Identity], 2.0).unwrap();
        let mut dx = [0.0];
        p.derivative(0.0, &[0.5], 1.0, 0.0, &mut dx);
        assert_eq!(dx[0], -0.5 + 2.0);
    }

    #[test]
    fn validation() {
        let e = CompanionPlant::new(vec![1.0], vec![Nonlinearity::Sin], 0.0).unwrap_err();
        assert_eq!(e.to_string(), "b: must be nonzero (the plant must be controllable)");
        let e = CompanionPlant::new(vec![1.0, 2.0], vec![Nonlinearity::Sin], 1.0).unwrap_err();
        assert_eq!(e.to_string(), "functions: must have 2 elements (one per coefficient of a), got 1");
        let e = CompanionPlant::new(vec![], vec![], 1.0).unwrap_err();
        assert_eq!(e.field, "a");
        let e = CompanionPlant::new(vec![f64::NAN], vec![Nonlinearity::Sin], 1.0).unwrap_err();
        assert_eq!(e.to_string(), "a: element 0 must be finite, got NaN");
        let e = CompanionPlant::from_names(vec![1.0], &["sinh".to_string()], 1.0).unwrap_err();
        assert_eq!(e.to_string(), "functions[0]: unknown function \"sinh\", expected one of identity, sin, cos, signed_square, cube, tanh");
    }

    /// The facts the configuration layer declares for the companion-form plant.
    #[test]
    fn facts() {
        let p = CompanionPlant::new(vec![1.0, -2.0, 0.5], vec![Nonlinearity::Sin, Nonlinearity::Identity, Nonlinearity::Cube], 2.0).unwrap();
        assert_eq!(p.state_names(), ["x1", "x2", "x3"]);
        assert_eq!(p.state_units(), ["", "", ""]);
        assert_eq!((p.input_name().as_str(), p.input_unit().as_str()), ("u", ""));
        assert_eq!(p.tracked_states(), [0, 1, 2]);
        assert_eq!(p.default_bounds(), [(0, 1e6), (1, 1e6), (2, 1e6)]);
        assert!(p.wrapped_states().is_empty());
        let copy = p.without_friction();
        let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
        copy.derivative(0.0, &[0.1, 0.2, 0.3], 1.0, 0.0, &mut a);
        p.derivative(0.0, &[0.1, 0.2, 0.3], 1.0, 0.0, &mut b);
        assert_eq!(a, b);
    }

}
