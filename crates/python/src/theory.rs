//! Section 2 (Theorem 1) and robust adaptation: the companion-form plant, the regressor-based
//! adaptive controller and the modifications of the adaptation laws. Bindings only.

use crate::control::PyController;
use crate::plant::PyPlant;
use crate::{array1, err, mat2, value_error, vec1};
use adaptfuzz_core::control::{Modification, RegressorAdaptiveController};
use adaptfuzz_core::plant::{CompanionPlant, Nonlinearity};
use numpy::PyArray1;
use pyo3::prelude::*;

/// Companion-form plant of order n, eq. (1): x_i' = x_{i+1}, x_n' = sum a_i f_i(x_i) + b u + d.
/// ``functions`` names f_1 .. f_n: identity, sin, cos, signed_square (x|x|), cube, tanh.
#[pyclass(name = "CompanionPlant", module = "adaptfuzz._core", extends = PyPlant, frozen)]
pub struct PyCompanionPlant {
    inner: CompanionPlant,
}

#[pymethods]
impl PyCompanionPlant {
    #[new]
    #[pyo3(signature = (*, a, functions, b))]
    fn new(a: &Bound<'_, PyAny>, functions: Vec<String>, b: f64) -> PyResult<PyClassInitializer<Self>> {
        let a = vec1(a, "a")?;
        let p = CompanionPlant::from_names(a, &functions, b).map_err(err)?;
        Ok(PyClassInitializer::from(PyPlant { inner: Box::new(p.clone()) }).add_subclass(Self { inner: p }))
    }
    #[getter]
    fn a<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.inner.a().to_vec())
    }
    #[getter]
    fn b(&self) -> f64 {
        self.inner.b()
    }
    #[getter]
    fn functions(&self) -> Vec<&'static str> {
        self.inner.functions().iter().map(|f| f.name()).collect()
    }
    #[getter]
    fn order(&self) -> usize {
        self.inner.order()
    }
    /// Theta = [1/b, a_1/b, .., a_n/b], what the Theorem 1 controller estimates.
    #[getter]
    fn true_parameters<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.inner.true_parameters())
    }
    /// The names ``functions`` accepts.
    #[staticmethod]
    fn function_names() -> Vec<&'static str> {
        Nonlinearity::ALL.iter().map(|(n, _)| *n).collect()
    }
}

/// A robust modification of the gradient adaptation law (docs/theory.md).
#[pyclass(name = "Modification", module = "adaptfuzz._core", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyModification {
    pub inner: Modification,
}

fn checked(m: Modification) -> PyResult<PyModification> {
    m.validate().map_err(err)?;
    Ok(PyModification { inner: m })
}

fn bounds(obj: &Bound<'_, PyAny>, field: &str) -> PyResult<Vec<f64>> {
    match obj.extract::<f64>() {
        Ok(v) => Ok(vec![v]),
        Err(_) => vec1(obj, field),
    }
}

#[pymethods]
impl PyModification {
    /// The pure gradient law.
    #[staticmethod]
    fn none() -> Self {
        Self { inner: Modification::None }
    }
    /// Projection onto the ball ||Theta-hat|| <= radius.
    #[staticmethod]
    #[pyo3(signature = (*, radius))]
    fn ball_projection(radius: f64) -> PyResult<Self> {
        checked(Modification::BallProjection { radius })
    }
    /// Projection onto the box lower <= Theta-hat <= upper (numbers or one per parameter).
    #[staticmethod]
    #[pyo3(signature = (*, lower, upper))]
    fn box_projection(lower: &Bound<'_, PyAny>, upper: &Bound<'_, PyAny>) -> PyResult<Self> {
        checked(Modification::BoxProjection { lower: bounds(lower, "lower")?, upper: bounds(upper, "upper")? })
    }
    /// Theta-hat' = -Gamma (Psi E1 + sigma Theta-hat).
    #[staticmethod]
    #[pyo3(signature = (*, sigma))]
    fn sigma(sigma: f64) -> PyResult<Self> {
        checked(Modification::Sigma { sigma })
    }
    /// sigma-modification switched on above ||Theta-hat|| = threshold, full from 2 threshold.
    #[staticmethod]
    #[pyo3(signature = (*, sigma, threshold))]
    fn switching_sigma(sigma: f64, threshold: f64) -> PyResult<Self> {
        checked(Modification::SwitchingSigma { sigma, threshold })
    }
    /// Theta-hat' = -Gamma (Psi E1 + nu |E1| Theta-hat).
    #[staticmethod]
    #[pyo3(signature = (*, nu))]
    fn e_modification(nu: f64) -> PyResult<Self> {
        checked(Modification::EModification { nu })
    }
    /// No adaptation while |E1| <= width (continuous dead zone); with tau_f > 0 (s) the zone and
    /// the update act on E1 low-pass filtered with time constant tau_f (sampled-data mode only).
    #[staticmethod]
    #[pyo3(signature = (*, width, tau_f = 0.0))]
    fn dead_zone(width: f64, tau_f: f64) -> PyResult<Self> {
        checked(Modification::DeadZone { width, tau_f })
    }
    /// The modification's name as an experiment file's `type` gives it ("none", "projection", "box",
    /// "sigma", "switching-sigma", "e-modification", "dead-zone").
    #[getter]
    fn kind(&self) -> &'static str {
        match self.inner {
            Modification::None => "none",
            Modification::BallProjection { .. } => "projection",
            Modification::BoxProjection { .. } => "box",
            Modification::Sigma { .. } => "sigma",
            Modification::SwitchingSigma { .. } => "switching-sigma",
            Modification::EModification { .. } => "e-modification",
            Modification::DeadZone { .. } => "dead-zone",
        }
    }
    /// The settings by name (radius; lower, upper; sigma; sigma, threshold; nu; width, tau_f).
    #[getter]
    fn settings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let d = pyo3::types::PyDict::new(py);
        match &self.inner {
            Modification::None => {}
            Modification::BallProjection { radius } => d.set_item("radius", radius)?,
            Modification::BoxProjection { lower, upper } => {
                d.set_item("lower", array1(py, lower.clone()))?;
                d.set_item("upper", array1(py, upper.clone()))?;
            }
            Modification::Sigma { sigma } => d.set_item("sigma", sigma)?,
            Modification::SwitchingSigma { sigma, threshold } => {
                d.set_item("sigma", sigma)?;
                d.set_item("threshold", threshold)?;
            }
            Modification::EModification { nu } => d.set_item("nu", nu)?,
            Modification::DeadZone { width, tau_f } => {
                d.set_item("width", width)?;
                d.set_item("tau_f", tau_f)?;
            }
        }
        Ok(d)
    }
    fn __repr__(&self) -> String {
        format!("Modification({:?})", self.inner)
    }
}

/// Theorem 1: u = Psi^T Theta-hat with Psi = [x*^(n) - k.e, -f_1(x_1), .., -f_n(x_n)],
/// Theta-hat estimating [1/b, a_1/b, .., a_n/b], Theta-hat' = -Gamma Psi E1 (eq. 7),
/// E1 = b_hat P[n-1, :] E; b_hat carries the known sign of b.
#[pyclass(name = "RegressorAdaptiveController", module = "adaptfuzz._core", extends = PyController)]
pub struct PyRegressorAdaptiveController {
    gains: Vec<f64>,
    p: (Vec<f64>, usize),
    b_hat: f64,
    gamma: Vec<f64>,
    theta0: Vec<f64>,
    true_parameters: Option<Vec<f64>>,
    functions: Vec<&'static str>,
}

#[pymethods]
impl PyRegressorAdaptiveController {
    #[new]
    #[pyo3(signature = (*, functions, gains, p, b_hat, gamma, theta0, modification = None, true_parameters = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        functions: Vec<String>,
        gains: &Bound<'_, PyAny>,
        p: &Bound<'_, PyAny>,
        b_hat: f64,
        gamma: &Bound<'_, PyAny>,
        theta0: &Bound<'_, PyAny>,
        modification: Option<PyModification>,
        true_parameters: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let f = functions
            .iter()
            .enumerate()
            .map(|(i, n)| Nonlinearity::from_name(&format!("functions[{i}]"), n))
            .collect::<adaptfuzz_core::Result<Vec<_>>>()
            .map_err(err)?;
        let gains = vec1(gains, "gains")?;
        let (pv, rows, cols) = mat2(p, "p")?;
        if rows != cols {
            return Err(value_error("p", format!("must be square, got {rows}x{cols}")));
        }
        let gamma = bounds(gamma, "gamma")?;
        let theta0 = vec1(theta0, "theta0")?;
        let mut c = RegressorAdaptiveController::new(f.clone(), gains.clone(), pv.clone(), b_hat, gamma, theta0.clone()).map_err(err)?;
        if let Some(m) = modification {
            c = c.with_modification(m.inner).map_err(err)?;
        }
        let truth = match true_parameters {
            Some(t) => {
                let t = vec1(t, "true_parameters")?;
                c = c.with_true_parameters(t.clone()).map_err(err)?;
                Some(t)
            }
            None => None,
        };
        let gamma = c.gamma().to_vec();
        let names = f.iter().map(|x| x.name()).collect();
        Ok(PyClassInitializer::from(PyController::new(Box::new(c)))
            .add_subclass(Self { gains, p: (pv, rows), b_hat, gamma, theta0, true_parameters: truth, functions: names }))
    }
    #[getter]
    fn gains<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.gains.clone())
    }
    #[getter]
    fn p<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(crate::array2(py, self.p.0.clone(), self.p.1, self.p.1)?.into_any())
    }
    #[getter]
    fn b_hat(&self) -> f64 {
        self.b_hat
    }
    #[getter]
    fn gamma<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.gamma.clone())
    }
    #[getter]
    fn theta0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.theta0.clone())
    }
    #[getter]
    fn true_parameters<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.true_parameters.clone().map(|t| array1(py, t))
    }
    #[getter]
    fn functions(&self) -> Vec<&'static str> {
        self.functions.clone()
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyCompanionPlant>()?;
    m.add_class::<PyModification>()?;
    m.add_class::<PyRegressorAdaptiveController>()?;
    Ok(())
}
