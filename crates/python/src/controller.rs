//! Controllers: a `Controller` base class holding the core trait object, the constructor's
//! arguments and the running state, and the adaptive controllers that share the paper's law
//! (the grid FLS of eq. 14-16, the Theorem 1 regressor and any constant-consequent fuzzy system).

use crate::adaptation::PyModification;
use crate::estimator::PyEstimator;
use crate::convert::{array1, array2, copy_of, instance, numbers, opt_copy_of, real, rows, square, texts, vec1};
use crate::errors::{err, value_error};
use crate::fis::PyFuzzySystem;
use crate::fuzzy::PyGridFls;
use crate::pickling::{copied, equal, kwargs, reduce};
use adaptfuzz_core::control::{AdaptiveFuzzyController, AdaptiveGeneralController, Controller, RegressorAdaptiveController, StepInput};
use adaptfuzz_core::plant::Nonlinearity;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::sync::Mutex;

/// Base class of every controller. The object keeps its own state (Theta-hat and the internal
/// state beyond it); `simulate` works on a copy, so one controller can seed many runs. A
/// controller pickles as its constructor and arguments plus that state, and compares equal by
/// those.
#[pyclass(name = "Controller", module = "adaptfuzz._core", subclass)]
pub struct PyController {
    pub inner: Mutex<Box<dyn Controller>>,
    /// The constructor's keyword arguments, as validated.
    args: Py<PyDict>,
}

impl PyController {
    pub(crate) fn init(c: Box<dyn Controller>, args: Bound<'_, PyDict>) -> PyClassInitializer<Self> {
        PyClassInitializer::from(Self { inner: Mutex::new(c), args: args.unbind() })
    }
    pub fn clone_inner(&self) -> Box<dyn Controller> {
        self.lock().box_clone()
    }
    fn lock(&self) -> std::sync::MutexGuard<'_, Box<dyn Controller>> {
        self.inner.lock().unwrap_or_else(|p| p.into_inner())
    }
}

/// A snapshot of a controller argument (its state now), so that later steps of the caller's
/// object do not change what this controller was built from.
pub(crate) fn snapshot<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    obj.py().import("copy")?.call_method1("copy", (obj,))
}

#[pymethods]
impl PyController {
    /// Current Theta-hat.
    #[getter]
    fn theta<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.lock().params().to_vec())
    }

    /// One sampled-data control step on tracking error `e` (Algorithm 1, steps 3-6): returns u
    /// and advances Theta-hat by Ts times the adaptation law.
    #[pyo3(signature = (e, *, ts, t = 0.0, y = None, reference = None))]
    fn step(&self, e: &Bound<'_, PyAny>, #[pyo3(from_py_with = real)] ts: f64, #[pyo3(from_py_with = real)] t: f64, y: Option<&Bound<'_, PyAny>>, reference: Option<&Bound<'_, PyAny>>) -> PyResult<f64> {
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
        let mut c = self.lock();
        c.check_step(&input, ts).map_err(err)?;
        c.step(&input, ts).map_err(err)
    }

    /// E1 = B^T P E at the last step.
    #[getter]
    fn e1(&self) -> f64 {
        self.lock().e1()
    }

    /// Back to Theta-hat(0).
    fn reset(&self) {
        self.lock().reset()
    }

    /// The constructor's keyword arguments (a copy).
    #[getter]
    fn arguments<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        copied(self.args.bind(py))
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let c = slf.borrow();
        let c = c.lock();
        let state = kwargs!(py, "theta" => c.params().to_vec(), "state" => c.state());
        reduce(slf.get_type().as_any(), slf.borrow().args.bind(py), Some(state.into_any()))
    }
    /// Restore the running state saved by `__reduce__`: Theta-hat ("theta") and the internal
    /// state beyond it ("state": a filtered dead zone's E1, a swing-up's phase; optional, the
    /// initial one when absent). Nothing changes on an error.
    fn __setstate__(&self, state: &Bound<'_, PyDict>) -> PyResult<()> {
        let theta = match state.get_item("theta")? {
            Some(t) => vec1(&t, "theta")?,
            None => return Err(value_error("state", "missing key \"theta\"")),
        };
        let internal = state.get_item("state")?.map(|s| vec1(&s, "state")).transpose()?;
        let mut c = self.lock();
        if c.params().len() != theta.len() {
            return Err(value_error("theta", format!("must have {} values, got {}", c.params().len(), theta.len())));
        }
        if let Some(s) = internal {
            c.set_state(&s).map_err(err)?;
        }
        c.params_mut().copy_from_slice(&theta);
        Ok(())
    }
    fn __eq__(slf: &Bound<'_, Self>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        equal(slf.as_any(), other)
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
    #[pyo3(signature = (*, fls, p, b_hat, gamma, theta0, modification = None, estimator = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        #[pyo3(from_py_with = copy_of)] fls: PyGridFls,
        p: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = real)] b_hat: f64,
        gamma: &Bound<'_, PyAny>,
        theta0: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = opt_copy_of)] modification: Option<PyModification>,
        #[pyo3(from_py_with = opt_copy_of)] estimator: Option<PyEstimator>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let (pv, _) = square(p, "p")?;
        let mut c = AdaptiveFuzzyController::new(fls.inner, pv, b_hat, numbers(gamma, "gamma")?, vec1(theta0, "theta0")?).map_err(err)?;
        if let Some(m) = modification {
            c = c.with_modification(m.inner).map_err(err)?;
        }
        if let Some(k) = estimator {
            c = c.with_estimator(k.inner).map_err(err)?;
        }
        let args = kwargs!(py, "fls" => PyGridFls { inner: c.fls().clone() }, "p" => rows(c.p(), c.fls().n_inputs()), "b_hat" => c.b_hat(),
            "gamma" => c.gamma().to_vec(), "theta0" => c.theta0().to_vec(), "modification" => PyModification { inner: c.modification().clone() });
        if let Some(est) = c.estimator() {
            args.set_item("estimator", PyEstimator { inner: est.kind().clone() })?;
        }
        Ok(PyController::init(Box::new(c.clone()), args).add_subclass(Self { initial: c }))
    }
    #[getter]
    fn fls(&self) -> PyGridFls {
        PyGridFls { inner: self.initial.fls().clone() }
    }
    #[getter]
    fn p<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let n = self.initial.fls().n_inputs();
        Ok(array2(py, self.initial.p().to_vec(), n, n)?.into_any())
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
    fn modification(&self) -> PyModification {
        PyModification { inner: self.initial.modification().clone() }
    }
    /// The estimator of e_2 .. e_n from e_1 (None: the controller takes the full error).
    #[getter]
    fn estimator(&self) -> Option<PyEstimator> {
        self.initial.estimator().map(|e| PyEstimator { inner: e.kind().clone() })
    }
    /// The high-gain observer's gains alpha_i / epsilon^i as the core computed them (empty for
    /// the difference and without an estimator), for the C export.
    #[getter]
    fn estimator_gains<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.initial.estimator().map(|e| e.gains().to_vec()).unwrap_or_default())
    }
}

/// Theorem 1: u = Psi^T Theta-hat with Psi = [x*^(n) - k.e, -f_1(x_1), .., -f_n(x_n)],
/// Theta-hat estimating [1/b, a_1/b, .., a_n/b], Theta-hat' = -Gamma Psi E1 (eq. 7),
/// E1 = b_hat P[n-1, :] E; b_hat carries the known sign of b.
#[pyclass(name = "RegressorAdaptiveController", module = "adaptfuzz._core", extends = PyController)]
pub struct PyRegressorAdaptiveController {
    initial: RegressorAdaptiveController,
    functions: Vec<&'static str>,
}

#[pymethods]
impl PyRegressorAdaptiveController {
    #[new]
    #[pyo3(signature = (*, functions, gains, p, b_hat, gamma, theta0, modification = None, true_parameters = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        #[pyo3(from_py_with = texts)] functions: Vec<String>,
        gains: &Bound<'_, PyAny>,
        p: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = real)] b_hat: f64,
        gamma: &Bound<'_, PyAny>,
        theta0: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = opt_copy_of)] modification: Option<PyModification>,
        true_parameters: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let f = functions
            .iter()
            .enumerate()
            .map(|(i, n)| Nonlinearity::from_name(&format!("functions[{i}]"), n))
            .collect::<adaptfuzz_core::Result<Vec<_>>>()
            .map_err(err)?;
        let (pv, n) = square(p, "p")?;
        let mut c = RegressorAdaptiveController::new(f.clone(), vec1(gains, "gains")?, pv, b_hat, numbers(gamma, "gamma")?, vec1(theta0, "theta0")?).map_err(err)?;
        if let Some(m) = modification {
            c = c.with_modification(m.inner).map_err(err)?;
        }
        if let Some(t) = true_parameters {
            c = c.with_true_parameters(vec1(t, "true_parameters")?).map_err(err)?;
        }
        let names: Vec<&'static str> = f.iter().map(|x| x.name()).collect();
        let args = kwargs!(py, "functions" => names.clone(), "gains" => c.gains().to_vec(), "p" => rows(c.p(), n), "b_hat" => c.b_hat(),
            "gamma" => c.gamma().to_vec(), "theta0" => c.theta0().to_vec(), "modification" => PyModification { inner: c.modification().clone() },
            "true_parameters" => c.true_parameters().map(|t| t.to_vec()));
        Ok(PyController::init(Box::new(c.clone()), args).add_subclass(Self { initial: c, functions: names }))
    }
    #[getter]
    fn gains<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.initial.gains().to_vec())
    }
    #[getter]
    fn p<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let n = self.initial.gains().len();
        Ok(array2(py, self.initial.p().to_vec(), n, n)?.into_any())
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
    #[getter]
    fn true_parameters<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.initial.true_parameters().map(|t| array1(py, t.to_vec()))
    }
    #[getter]
    fn functions(&self) -> Vec<&'static str> {
        self.functions.clone()
    }
    /// The adaptation law's modification as validated.
    #[getter]
    fn modification(&self) -> PyModification {
        PyModification { inner: self.initial.modification().clone() }
    }
}

/// Any constant-consequent FuzzySystem made adaptive: its rule consequents are Theta-hat,
/// the regressor its normalised firing strengths, the law eq. (16) Theta-hat' = -Gamma Psi-hat E1.
#[pyclass(name = "AdaptiveGeneralController", module = "adaptfuzz._core", extends = PyController)]
pub struct PyAdaptiveGeneralController {
    #[pyo3(get)]
    b_hat: f64,
    estimator: Option<PyEstimator>,
}

#[pymethods]
impl PyAdaptiveGeneralController {
    /// `system`: FuzzySystem whose inputs are the tracking errors; `theta0` None for its rule constants.
    #[new]
    #[pyo3(signature = (*, system, p, b_hat, gamma, theta0 = None, modification = None, estimator = None))]
    fn new(
        #[pyo3(from_py_with = instance)] system: Bound<'_, PyFuzzySystem>,
        p: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = real)] b_hat: f64,
        gamma: &Bound<'_, PyAny>,
        theta0: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = opt_copy_of)] modification: Option<PyModification>,
        #[pyo3(from_py_with = opt_copy_of)] estimator: Option<PyEstimator>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let (pv, n) = square(p, "p")?;
        let theta0 = match theta0 {
            Some(t) if !t.is_none() => Some(vec1(t, "theta0")?),
            _ => None,
        };
        let mut c = AdaptiveGeneralController::new(system.get().inner.clone(), pv.clone(), b_hat, numbers(gamma, "gamma")?, theta0).map_err(err)?;
        if let Some(m) = modification {
            c = c.with_modification(m.inner).map_err(err)?;
        }
        if let Some(k) = estimator {
            c = c.with_estimator(k.inner).map_err(err)?;
        }
        let py = system.py();
        let args = kwargs!(py, "system" => system, "p" => rows(&pv, n), "b_hat" => b_hat, "gamma" => numbers(gamma, "gamma")?,
            "theta0" => c.theta0().to_vec(), "modification" => PyModification { inner: c.modification().clone() });
        let estimator = c.estimator().map(|e| PyEstimator { inner: e.kind().clone() });
        if let Some(est) = &estimator {
            args.set_item("estimator", est.clone())?;
        }
        Ok(PyController::init(Box::new(c), args).add_subclass(Self { b_hat, estimator }))
    }
    /// The estimator of e_2 .. e_n from e_1 (None: the controller takes the full error).
    #[getter]
    fn estimator(&self) -> Option<PyEstimator> {
        self.estimator.clone()
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyController>()?;
    m.add_class::<PyAdaptiveFuzzyController>()?;
    m.add_class::<PyRegressorAdaptiveController>()?;
    m.add_class::<PyAdaptiveGeneralController>()?;
    Ok(())
}
