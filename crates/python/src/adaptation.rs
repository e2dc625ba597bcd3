//! The robust modifications of the gradient adaptation law (projection, leakage, dead zone),
//! which every adaptive controller takes as its `modification` argument.

use crate::convert::{array1, numbers, real};
use crate::errors::err;
use crate::pickling::{equal, kwargs, reduce};
use adaptfuzz_core::control::Modification;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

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

impl PyModification {
    /// The factory that makes this modification and its keyword arguments.
    fn factory<'py>(&self, py: Python<'py>) -> PyResult<(&'static str, Bound<'py, PyDict>)> {
        Ok(match &self.inner {
            Modification::None => ("none", PyDict::new(py)),
            Modification::BallProjection { radius } => ("ball_projection", kwargs!(py, "radius" => radius)),
            Modification::BoxProjection { lower, upper } => ("box_projection", kwargs!(py, "lower" => lower.clone(), "upper" => upper.clone())),
            Modification::Sigma { sigma } => ("sigma", kwargs!(py, "sigma" => sigma)),
            Modification::SwitchingSigma { sigma, threshold } => ("switching_sigma", kwargs!(py, "sigma" => sigma, "threshold" => threshold)),
            Modification::EModification { nu } => ("e_modification", kwargs!(py, "nu" => nu)),
            Modification::DeadZone { width, tau_f } => ("dead_zone", kwargs!(py, "width" => width, "tau_f" => tau_f)),
        })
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
    fn ball_projection(#[pyo3(from_py_with = real)] radius: f64) -> PyResult<Self> {
        checked(Modification::BallProjection { radius })
    }
    /// Projection onto the box lower <= Theta-hat <= upper (numbers or one per parameter).
    #[staticmethod]
    #[pyo3(signature = (*, lower, upper))]
    fn box_projection(lower: &Bound<'_, PyAny>, upper: &Bound<'_, PyAny>) -> PyResult<Self> {
        checked(Modification::BoxProjection { lower: numbers(lower, "lower")?, upper: numbers(upper, "upper")? })
    }
    /// Theta-hat' = -Gamma (Psi E1 + sigma Theta-hat).
    #[staticmethod]
    #[pyo3(signature = (*, sigma))]
    fn sigma(#[pyo3(from_py_with = real)] sigma: f64) -> PyResult<Self> {
        checked(Modification::Sigma { sigma })
    }
    /// sigma-modification switched on above ||Theta-hat|| = threshold, full from 2 threshold.
    #[staticmethod]
    #[pyo3(signature = (*, sigma, threshold))]
    fn switching_sigma(#[pyo3(from_py_with = real)] sigma: f64, #[pyo3(from_py_with = real)] threshold: f64) -> PyResult<Self> {
        checked(Modification::SwitchingSigma { sigma, threshold })
    }
    /// Theta-hat' = -Gamma (Psi E1 + nu |E1| Theta-hat).
    #[staticmethod]
    #[pyo3(signature = (*, nu))]
    fn e_modification(#[pyo3(from_py_with = real)] nu: f64) -> PyResult<Self> {
        checked(Modification::EModification { nu })
    }
    /// No adaptation while |E1| <= width (continuous dead zone); with tau_f > 0 (s) the zone and
    /// the update act on E1 low-pass filtered with time constant tau_f (sampled-data mode only).
    #[staticmethod]
    #[pyo3(signature = (*, width, tau_f = 0.0))]
    fn dead_zone(#[pyo3(from_py_with = real)] width: f64, #[pyo3(from_py_with = real)] tau_f: f64) -> PyResult<Self> {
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
    fn settings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (_, d) = self.factory(py)?;
        if let Modification::BoxProjection { lower, upper } = &self.inner {
            d.set_item("lower", array1(py, lower.clone()))?;
            d.set_item("upper", array1(py, upper.clone()))?;
        }
        Ok(d)
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let (name, args) = slf.get().factory(slf.py())?;
        reduce(&slf.get_type().getattr(name)?, &args, None)
    }
    fn __eq__(slf: &Bound<'_, Self>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        equal(slf.as_any(), other)
    }
    fn __repr__(&self) -> String {
        format!("Modification({:?})", self.inner)
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyModification>()?;
    Ok(())
}
