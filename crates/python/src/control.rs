//! Controllers: a `Controller` base class holding the core trait object, one subclass per law.

use crate::fuzzy::PyGridFls;
use crate::{array1, err, mat2, value_error, vec1};
use adaptfuzz_core::control::{AdaptiveFuzzyController, Controller, StepInput};
use numpy::PyArray1;
use pyo3::prelude::*;
use std::sync::Mutex;

/// Base class of every controller. The object keeps its own state (Theta-hat); `simulate`
/// works on a copy, so one controller can seed many runs.
#[pyclass(name = "Controller", module = "adaptfuzz._core", subclass)]
pub struct PyController {
    pub inner: Mutex<Box<dyn Controller>>,
}

impl PyController {
    pub fn new(c: Box<dyn Controller>) -> Self {
        Self { inner: Mutex::new(c) }
    }
    pub fn clone_inner(&self) -> Box<dyn Controller> {
        self.inner.lock().unwrap().box_clone()
    }
}

#[pymethods]
impl PyController {
    /// Current Theta-hat.
    #[getter]
    fn theta<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.inner.lock().unwrap().params().to_vec())
    }

    /// One sampled-data control step on tracking error `e` (Algorithm 1, steps 3-6): returns u
    /// and advances Theta-hat by Ts times the adaptation law.
    #[pyo3(signature = (e, *, ts, t = 0.0, y = None, reference = None))]
    fn step(&self, e: &Bound<'_, PyAny>, ts: f64, t: f64, y: Option<&Bound<'_, PyAny>>, reference: Option<&Bound<'_, PyAny>>) -> PyResult<f64> {
        let e = vec1(e, "e")?;
        let y = match y {
            Some(v) => vec1(v, "y")?,
            None => e.clone(),
        };
        let r = match reference {
            Some(v) => vec1(v, "reference")?,
            None => vec![0.0; e.len() + 1],
        };
        if r.len() != e.len() + 1 {
            return Err(value_error("reference", format!("must have {} values (x*_1..x*_n and x*_n'), got {}", e.len() + 1, r.len())));
        }
        let input = StepInput { t, y: &y, reference: &r, e: &e };
        self.inner.lock().unwrap().step(&input, ts).map_err(err)
    }

    /// E1 = B^T P E at the last step.
    #[getter]
    fn e1(&self) -> f64 {
        self.inner.lock().unwrap().e1()
    }

    /// Back to Theta-hat(0).
    fn reset(&self) {
        self.inner.lock().unwrap().reset()
    }
}

/// The paper's adaptive fuzzy controller: u = Psi-hat^T Theta-hat (eq. 14),
/// Theta-hat' = -Gamma Psi-hat E1 (eq. 16), E1 = B^T P E, B = [0 .. 0 b_hat]^T.
#[pyclass(name = "AdaptiveFuzzyController", module = "adaptfuzz._core", extends = PyController)]
pub struct PyAdaptiveFuzzyController {
    /// The controller as constructed (Theta-hat(0)); the base class holds the running copy.
    initial: AdaptiveFuzzyController,
}

impl PyAdaptiveFuzzyController {
    /// The controller as constructed, modification included, for wrappers (the hybrid).
    pub(crate) fn core(&self) -> AdaptiveFuzzyController {
        self.initial.clone()
    }
}

#[pymethods]
impl PyAdaptiveFuzzyController {
    #[new]
    #[pyo3(signature = (*, fls, p, b_hat, gamma, theta0, modification = None))]
    fn new(fls: PyGridFls, p: &Bound<'_, PyAny>, b_hat: f64, gamma: &Bound<'_, PyAny>, theta0: &Bound<'_, PyAny>, modification: Option<crate::theory::PyModification>) -> PyResult<PyClassInitializer<Self>> {
        let (pv, rows, cols) = mat2(p, "p")?;
        if rows != cols {
            return Err(value_error("p", format!("must be square, got {rows}x{cols}")));
        }
        let gamma = match gamma.extract::<f64>() {
            Ok(g) => vec![g],
            Err(_) => vec1(gamma, "gamma")?,
        };
        let theta0 = vec1(theta0, "theta0")?;
        let mut c = AdaptiveFuzzyController::new(fls.inner, pv, b_hat, gamma, theta0).map_err(err)?;
        if let Some(m) = modification {
            c = c.with_modification(m.inner).map_err(err)?;
        }
        Ok(PyClassInitializer::from(PyController::new(Box::new(c.clone()))).add_subclass(Self { initial: c }))
    }
    #[getter]
    fn fls(&self) -> PyGridFls {
        PyGridFls { inner: self.initial.fls().clone() }
    }
    #[getter]
    fn p<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let n = self.initial.fls().n_inputs();
        Ok(crate::array2(py, self.initial.p().to_vec(), n, n)?.into_any())
    }
    #[getter]
    fn b_hat(&self) -> f64 {
        self.initial.b_hat()
    }
    #[getter]
    fn gamma<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.initial.gamma().to_vec())
    }
    #[getter]
    fn theta0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.initial.theta0().to_vec())
    }
    /// The adaptation law's modification as validated (a box expanded to one bound per rule).
    #[getter]
    fn modification(&self) -> crate::theory::PyModification {
        crate::theory::PyModification { inner: self.initial.modification().clone() }
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyController>()?;
    m.add_class::<PyAdaptiveFuzzyController>()?;
    Ok(())
}
