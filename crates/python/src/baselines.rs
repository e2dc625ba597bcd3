//! The baseline controllers the adaptive law is compared with: PID, state feedback (LQR), sliding
//! mode, feedback linearisation, Wang's adaptive fuzzy controller, the adaptive-plus-linear hybrid
//! and the cart-pole swing-up. Constructors only; stepping and pickling are the base class's.

use crate::controller::{snapshot, PyAdaptiveFuzzyController, PyController};
use crate::convert::{array1, count, instance, numbers, opt_counts, opt_vec1, real, rows, square, vec1};
use crate::errors::err;
use crate::pickling::kwargs;
use crate::plant::{PyCartPole, PyPlant};
use adaptfuzz_core::control::baselines::{FeedbackLinearization, Hybrid, Lqr, Pid, SlidingMode, SwingUp, WangController};
use numpy::PyArray1;
use pyo3::prelude::*;

/// PID with back-calculation anti-windup: u = sat(-(kp e1 + I + kd e2)), I' = ki e1 + (v - sat v)/tt.
#[pyclass(name = "Pid", module = "adaptfuzz._core", extends = PyController)]
pub struct PyPid;

#[pymethods]
impl PyPid {
    #[new]
    #[pyo3(signature = (*, kp, ki = 0.0, kd = 0.0, u_max = f64::INFINITY, tt = 0.1))]
    fn new(py: Python<'_>, #[pyo3(from_py_with = real)] kp: f64, #[pyo3(from_py_with = real)] ki: f64, #[pyo3(from_py_with = real)] kd: f64, #[pyo3(from_py_with = real)] u_max: f64, #[pyo3(from_py_with = real)] tt: f64) -> PyResult<PyClassInitializer<Self>> {
        let c = Pid::new(kp, ki, kd, u_max, tt).map_err(err)?;
        let args = kwargs!(py, "kp" => c.kp, "ki" => c.ki, "kd" => c.kd, "u_max" => c.u_max, "tt" => c.tt);
        Ok(PyController::init(Box::new(c), args).add_subclass(Self))
    }
}

/// Linear state feedback u = -K s + u0 + F r, s = e (no setpoint) or y - setpoint; `angles` are
/// wrapped into (-pi, pi]. Gains from Python design code (LQR on the linearisation).
#[pyclass(name = "Lqr", module = "adaptfuzz._core", extends = PyController)]
pub struct PyLqr {
    pub inner: Lqr,
}

#[pymethods]
impl PyLqr {
    #[new]
    #[pyo3(signature = (*, gains, setpoint = None, angles = None, u0 = 0.0, feedforward = None))]
    fn new(py: Python<'_>, gains: &Bound<'_, PyAny>, setpoint: Option<&Bound<'_, PyAny>>, #[pyo3(from_py_with = opt_counts)] angles: Option<Vec<usize>>, #[pyo3(from_py_with = real)] u0: f64, feedforward: Option<&Bound<'_, PyAny>>) -> PyResult<PyClassInitializer<Self>> {
        let (sp, ff, angles) = (opt_vec1(setpoint, "setpoint")?, opt_vec1(feedforward, "feedforward")?, angles.unwrap_or_default());
        let l = Lqr::new(vec1(gains, "gains")?, sp.clone(), angles.clone(), u0, ff.clone()).map_err(err)?;
        let args = kwargs!(py, "gains" => l.gains().to_vec(), "setpoint" => sp, "angles" => angles, "u0" => u0, "feedforward" => ff);
        Ok(PyController::init(Box::new(l.clone()), args).add_subclass(Self { inner: l }))
    }
    #[getter]
    fn gains<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.inner.gains().to_vec())
    }
}

/// Sliding mode with a boundary layer: s = e_n + sum lambda_i e_i,
/// u = (x*^(n) - sum lambda_i e_{i+1}) / b_hat - sign(b_hat) k sat(s / phi), b_hat nonzero of
/// the sign of b.
#[pyclass(name = "SlidingMode", module = "adaptfuzz._core", extends = PyController)]
pub struct PySlidingMode;

#[pymethods]
impl PySlidingMode {
    #[new]
    #[pyo3(signature = (*, lambda_, k, phi, b_hat = 1.0))]
    fn new(py: Python<'_>, lambda_: &Bound<'_, PyAny>, #[pyo3(from_py_with = real)] k: f64, #[pyo3(from_py_with = real)] phi: f64, #[pyo3(from_py_with = real)] b_hat: f64) -> PyResult<PyClassInitializer<Self>> {
        let lam = numbers(lambda_, "lambda")?;
        let c = SlidingMode::new(lam.clone(), k, phi, b_hat).map_err(err)?;
        let args = kwargs!(py, "lambda_" => lam, "k" => k, "phi" => phi, "b_hat" => b_hat);
        Ok(PyController::init(Box::new(c), args).add_subclass(Self))
    }
}

/// Feedback linearisation with a model plant: u = (v - f(y)) / b(y), v = x*^(n) - k.e, with f
/// and b read off `model` at state index `state` (x_n).
#[pyclass(name = "FeedbackLinearization", module = "adaptfuzz._core", extends = PyController)]
pub struct PyFeedbackLinearization;

#[pymethods]
impl PyFeedbackLinearization {
    #[new]
    #[pyo3(signature = (*, model, gains, state = 1, b_min = 1e-6))]
    fn new(#[pyo3(from_py_with = instance)] model: Bound<'_, PyPlant>, gains: &Bound<'_, PyAny>, #[pyo3(from_py_with = count)] state: usize, #[pyo3(from_py_with = real)] b_min: f64) -> PyResult<PyClassInitializer<Self>> {
        let gains = vec1(gains, "gains")?;
        let c = FeedbackLinearization::new(model.get().inner.box_clone(), gains.clone(), state, b_min).map_err(err)?;
        let args = kwargs!(model.py(), "model" => &model, "gains" => gains, "state" => state, "b_min" => b_min);
        Ok(PyController::init(Box::new(c), args).add_subclass(Self))
    }
}

/// Wang's (1994) direct adaptive fuzzy controller with supervisory control and projection.
#[pyclass(name = "WangController", module = "adaptfuzz._core", extends = PyController)]
pub struct PyWangController {
    rules: usize,
}

#[pymethods]
impl PyWangController {
    #[new]
    #[pyo3(signature = (*, centres, widths, p, gains, gamma, radius, f_upper, b_lower, v_bar, theta0, on_error = false))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        centres: Vec<Vec<f64>>,
        widths: &Bound<'_, PyAny>,
        p: &Bound<'_, PyAny>,
        gains: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = real)] gamma: f64,
        #[pyo3(from_py_with = real)] radius: f64,
        #[pyo3(from_py_with = real)] f_upper: f64,
        #[pyo3(from_py_with = real)] b_lower: f64,
        #[pyo3(from_py_with = real)] v_bar: f64,
        theta0: &Bound<'_, PyAny>,
        on_error: bool,
    ) -> PyResult<PyClassInitializer<Self>> {
        let (pv, n) = square(p, "p")?;
        let (widths, gains, theta0) = (vec1(widths, "widths")?, vec1(gains, "gains")?, vec1(theta0, "theta0")?);
        let c = WangController::new(centres.clone(), widths.clone(), on_error, pv.clone(), gains.clone(), gamma, radius, f_upper, b_lower, v_bar, theta0.clone()).map_err(err)?;
        let rules = c.n_rules();
        let args = kwargs!(py, "centres" => centres, "widths" => widths, "p" => rows(&pv, n), "gains" => gains, "gamma" => gamma, "radius" => radius,
            "f_upper" => f_upper, "b_lower" => b_lower, "v_bar" => v_bar, "theta0" => theta0, "on_error" => on_error);
        Ok(PyController::init(Box::new(c), args).add_subclass(Self { rules }))
    }
    #[getter]
    fn n_rules(&self) -> usize {
        self.rules
    }
}

/// The paper's adaptive FLS plus a linear law (PD on the error, or a state feedback).
#[pyclass(name = "Hybrid", module = "adaptfuzz._core", extends = PyController)]
pub struct PyHybrid;

#[pymethods]
impl PyHybrid {
    #[new]
    #[pyo3(signature = (*, adaptive, linear))]
    fn new(#[pyo3(from_py_with = instance)] adaptive: Bound<'_, PyAdaptiveFuzzyController>, #[pyo3(from_py_with = instance)] linear: Bound<'_, PyLqr>) -> PyResult<PyClassInitializer<Self>> {
        let c = Hybrid::new(adaptive.borrow().core(), linear.borrow().inner.clone());
        let args = kwargs!(adaptive.py(), "adaptive" => snapshot(adaptive.as_any())?, "linear" => snapshot(linear.as_any())?);
        Ok(PyController::init(Box::new(c), args).add_subclass(Self))
    }
}

/// Energy-based swing-up of the cart-pole (Astrom & Furuta), handing over to `balance` when
/// |wrapped angle| < switch_angle and back when it exceeds release_angle.
#[pyclass(name = "SwingUp", module = "adaptfuzz._core", extends = PyController)]
pub struct PySwingUp;

#[pymethods]
impl PySwingUp {
    #[new]
    #[pyo3(signature = (*, model, balance, k_energy = 30.0, a_max = 6.0, kx = 3.0, kv = 3.0, switch_angle = 0.5, release_angle = 0.8))]
    #[allow(clippy::too_many_arguments)]
    fn new(#[pyo3(from_py_with = instance)] model: Bound<'_, PyCartPole>, #[pyo3(from_py_with = instance)] balance: Bound<'_, PyController>, #[pyo3(from_py_with = real)] k_energy: f64, #[pyo3(from_py_with = real)] a_max: f64, #[pyo3(from_py_with = real)] kx: f64, #[pyo3(from_py_with = real)] kv: f64, #[pyo3(from_py_with = real)] switch_angle: f64, #[pyo3(from_py_with = real)] release_angle: f64) -> PyResult<PyClassInitializer<Self>> {
        let c = SwingUp::new(model.get().inner.clone(), k_energy, a_max, kx, kv, switch_angle, release_angle, balance.borrow().clone_inner()).map_err(err)?;
        let args = kwargs!(model.py(), "model" => &model, "balance" => snapshot(balance.as_any())?, "k_energy" => k_energy, "a_max" => a_max, "kx" => kx, "kv" => kv,
            "switch_angle" => switch_angle, "release_angle" => release_angle);
        Ok(PyController::init(Box::new(c), args).add_subclass(Self))
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPid>()?;
    m.add_class::<PyLqr>()?;
    m.add_class::<PySlidingMode>()?;
    m.add_class::<PyFeedbackLinearization>()?;
    m.add_class::<PyWangController>()?;
    m.add_class::<PyHybrid>()?;
    m.add_class::<PySwingUp>()?;
    Ok(())
}
