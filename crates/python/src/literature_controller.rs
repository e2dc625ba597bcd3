//! The adaptive controllers of the literature set beside the paper's: model reference adaptive
//! control, L1 adaptive control, the Gaussian RBF network, Wang's indirect adaptive fuzzy
//! controller and the observer-based output-feedback fuzzy controller. Constructors only;
//! stepping and pickling are the base class's.

use crate::adaptation::PyModification;
use crate::controller::PyController;
use crate::convert::{numbers, rows, square, vec1};
use crate::errors::err;
use crate::pickling::kwargs;
use adaptfuzz_core::control::{L1Controller, Mrac, ObserverFuzzyController, RbfNetworkController, WangIndirectController};
use pyo3::prelude::*;

/// Model reference adaptive control, state feedback u = K_x . x + K_r r with the Lyapunov rule,
/// sigma-modification and ball projection.
#[pyclass(name = "Mrac", module = "adaptfuzz._core", extends = PyController)]
pub struct PyMrac;

#[pymethods]
impl PyMrac {
    #[new]
    #[pyo3(signature = (*, gains, p, gamma, theta0, b_sign = 1.0, sigma = 0.0, radius = f64::INFINITY))]
    #[allow(clippy::too_many_arguments)]
    fn new(py: Python<'_>, gains: &Bound<'_, PyAny>, p: &Bound<'_, PyAny>, gamma: &Bound<'_, PyAny>, theta0: &Bound<'_, PyAny>, b_sign: f64, sigma: f64, radius: f64) -> PyResult<PyClassInitializer<Self>> {
        let (pv, n) = square(p, "p")?;
        let (gains, gamma, theta0) = (vec1(gains, "gains")?, numbers(gamma, "gamma")?, vec1(theta0, "theta0")?);
        let c = Mrac::new(gains.clone(), pv.clone(), b_sign, gamma, theta0.clone(), sigma, radius).map_err(err)?;
        let args = kwargs!(py, "gains" => gains, "p" => rows(&pv, n), "gamma" => c.law().gamma().to_vec(), "theta0" => theta0, "b_sign" => b_sign,
            "sigma" => sigma, "radius" => radius);
        Ok(PyController::init(Box::new(c), args).add_subclass(Self))
    }
    /// The gains that match the reference model for x_n' = a . x + b u: [-(k + a) / b, 1 / b].
    #[staticmethod]
    fn ideal_gains(gains: &Bound<'_, PyAny>, a: &Bound<'_, PyAny>, b: f64) -> PyResult<Vec<f64>> {
        Ok(Mrac::ideal_gains(&vec1(gains, "gains")?, &vec1(a, "a")?, b))
    }
}

/// L1 adaptive control: state predictor, projection-based adaptation of [theta, sigma, omega],
/// low-pass filtered control (sampled-data mode only).
#[pyclass(name = "L1Controller", module = "adaptfuzz._core", extends = PyController)]
pub struct PyL1Controller;

#[pymethods]
impl PyL1Controller {
    #[new]
    #[pyo3(signature = (*, gains, p, gamma, theta0, theta_bound, sigma_bound, omega_bounds, bandwidth))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        gains: &Bound<'_, PyAny>,
        p: &Bound<'_, PyAny>,
        gamma: &Bound<'_, PyAny>,
        theta0: &Bound<'_, PyAny>,
        theta_bound: f64,
        sigma_bound: f64,
        omega_bounds: (f64, f64),
        bandwidth: f64,
    ) -> PyResult<PyClassInitializer<Self>> {
        let (pv, n) = square(p, "p")?;
        let (gains, gamma, theta0) = (vec1(gains, "gains")?, numbers(gamma, "gamma")?, vec1(theta0, "theta0")?);
        let c = L1Controller::new(gains.clone(), pv.clone(), gamma, theta_bound, sigma_bound, omega_bounds, bandwidth, theta0.clone()).map_err(err)?;
        let args = kwargs!(py, "gains" => gains, "p" => rows(&pv, n), "gamma" => c.law().gamma().to_vec(), "theta0" => theta0, "theta_bound" => theta_bound,
            "sigma_bound" => sigma_bound, "omega_bounds" => omega_bounds, "bandwidth" => bandwidth);
        Ok(PyController::init(Box::new(c), args).add_subclass(Self))
    }
}

/// Gaussian RBF network adaptive control (Sanner & Slotine): u = h-hat v + w-hat . phi(x) - k_d E1.
#[pyclass(name = "RbfNetworkController", module = "adaptfuzz._core", extends = PyController)]
pub struct PyRbfNetworkController {
    nodes: usize,
}

#[pymethods]
impl PyRbfNetworkController {
    #[new]
    #[pyo3(signature = (*, centres, widths, gains, p, gamma, theta0, b_sign = 1.0, k_d = 0.0, modification = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        centres: Vec<Vec<f64>>,
        widths: &Bound<'_, PyAny>,
        gains: &Bound<'_, PyAny>,
        p: &Bound<'_, PyAny>,
        gamma: &Bound<'_, PyAny>,
        theta0: &Bound<'_, PyAny>,
        b_sign: f64,
        k_d: f64,
        modification: Option<PyModification>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let (pv, n) = square(p, "p")?;
        let (widths, gains, gamma, theta0) = (vec1(widths, "widths")?, vec1(gains, "gains")?, numbers(gamma, "gamma")?, vec1(theta0, "theta0")?);
        let mut c = RbfNetworkController::new(centres.clone(), widths.clone(), gains.clone(), pv.clone(), b_sign, gamma, theta0.clone(), k_d).map_err(err)?;
        if let Some(m) = modification {
            c = c.with_modification(m.inner).map_err(err)?;
        }
        let args = kwargs!(py, "centres" => centres, "widths" => widths, "gains" => gains, "p" => rows(&pv, n), "gamma" => c.law().gamma().to_vec(),
            "theta0" => theta0, "b_sign" => b_sign, "k_d" => k_d, "modification" => PyModification { inner: c.law().modification().clone() });
        let nodes = c.nodes();
        Ok(PyController::init(Box::new(c), args).add_subclass(Self { nodes }))
    }
    /// The number of Gaussian nodes.
    #[getter]
    fn nodes(&self) -> usize {
        self.nodes
    }
}

/// Wang's indirect adaptive fuzzy controller: u = (v - f-hat) / g-hat with f-hat, g-hat adapted.
#[pyclass(name = "WangIndirectController", module = "adaptfuzz._core", extends = PyController)]
pub struct PyWangIndirectController {
    rules: usize,
}

#[pymethods]
impl PyWangIndirectController {
    #[new]
    #[pyo3(signature = (*, centres, widths, gains, p, gamma_f, gamma_g, f_bound, g_bounds, theta0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        centres: Vec<Vec<f64>>,
        widths: &Bound<'_, PyAny>,
        gains: &Bound<'_, PyAny>,
        p: &Bound<'_, PyAny>,
        gamma_f: f64,
        gamma_g: f64,
        f_bound: f64,
        g_bounds: (f64, f64),
        theta0: &Bound<'_, PyAny>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let (pv, n) = square(p, "p")?;
        let (widths, gains, theta0) = (vec1(widths, "widths")?, vec1(gains, "gains")?, vec1(theta0, "theta0")?);
        let c = WangIndirectController::new(centres.clone(), widths.clone(), gains.clone(), pv.clone(), gamma_f, gamma_g, f_bound, g_bounds, theta0.clone()).map_err(err)?;
        let args = kwargs!(py, "centres" => centres, "widths" => widths, "gains" => gains, "p" => rows(&pv, n), "gamma_f" => gamma_f, "gamma_g" => gamma_g,
            "f_bound" => f_bound, "g_bounds" => g_bounds, "theta0" => theta0);
        let rules = c.n_rules();
        Ok(PyController::init(Box::new(c), args).add_subclass(Self { rules }))
    }
    #[getter]
    fn n_rules(&self) -> usize {
        self.rules
    }
}

/// Output-feedback adaptive fuzzy control: an observer of the error from e_1 alone, the direct
/// adaptive fuzzy law on the estimate (sampled-data mode only).
#[pyclass(name = "ObserverFuzzyController", module = "adaptfuzz._core", extends = PyController)]
pub struct PyObserverFuzzyController {
    rules: usize,
}

#[pymethods]
impl PyObserverFuzzyController {
    #[new]
    #[pyo3(signature = (*, centres, widths, p, gamma, theta0, observer_gains, b_hat = 1.0, b0 = 0.0, substeps = 10))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        centres: Vec<Vec<f64>>,
        widths: &Bound<'_, PyAny>,
        p: &Bound<'_, PyAny>,
        gamma: &Bound<'_, PyAny>,
        theta0: &Bound<'_, PyAny>,
        observer_gains: &Bound<'_, PyAny>,
        b_hat: f64,
        b0: f64,
        substeps: usize,
    ) -> PyResult<PyClassInitializer<Self>> {
        let (pv, n) = square(p, "p")?;
        let (widths, gamma, theta0, l) = (vec1(widths, "widths")?, numbers(gamma, "gamma")?, vec1(theta0, "theta0")?, vec1(observer_gains, "observer_gains")?);
        let c = ObserverFuzzyController::new(centres.clone(), widths.clone(), pv.clone(), b_hat, gamma, theta0.clone(), l.clone(), b0, substeps).map_err(err)?;
        let args = kwargs!(py, "centres" => centres, "widths" => widths, "p" => rows(&pv, n), "gamma" => c.law().gamma().to_vec(), "theta0" => theta0,
            "observer_gains" => l, "b_hat" => b_hat, "b0" => b0, "substeps" => substeps);
        let rules = c.n_rules();
        Ok(PyController::init(Box::new(c), args).add_subclass(Self { rules }))
    }
    #[getter]
    fn n_rules(&self) -> usize {
        self.rules
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyMrac>()?;
    m.add_class::<PyL1Controller>()?;
    m.add_class::<PyRbfNetworkController>()?;
    m.add_class::<PyWangIndirectController>()?;
    m.add_class::<PyObserverFuzzyController>()?;
    Ok(())
}
