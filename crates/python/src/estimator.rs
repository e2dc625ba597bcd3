//! Position-only measurement: the estimators of the tracking error's derivatives that an
//! adaptive controller takes as its `estimator` argument.

use crate::convert::{array1, numbers, real};
use crate::errors::err;
use crate::pickling::{equal, kwargs, reduce};
use adaptfuzz_core::control::Estimator;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

/// An estimator of e_2 .. e_n from the measured e_1 (docs/theory.md).
#[pyclass(name = "Estimator", module = "adaptfuzz._core", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyEstimator {
    pub inner: Estimator,
}

impl PyEstimator {
    /// The factory that makes this estimator and its keyword arguments.
    fn factory<'py>(&self, py: Python<'py>) -> PyResult<(&'static str, Bound<'py, PyDict>)> {
        Ok(match &self.inner {
            Estimator::Difference { tau } => ("difference", kwargs!(py, "tau" => tau)),
            Estimator::HighGain { epsilon, alpha } => ("high_gain", kwargs!(py, "epsilon" => epsilon, "alpha" => alpha.clone())),
        })
    }
}

#[pymethods]
impl PyEstimator {
    /// Filtered backward differences, low-pass time constant tau (s; 0: the raw difference).
    #[staticmethod]
    #[pyo3(signature = (*, tau))]
    fn difference(#[pyo3(from_py_with = real)] tau: f64) -> PyResult<Self> {
        let inner = Estimator::Difference { tau };
        inner.validate().map_err(err)?;
        Ok(Self { inner })
    }
    /// High-gain observer of parameter epsilon (s) and coefficients alpha (empty: (s + 1)^n).
    #[staticmethod]
    #[pyo3(signature = (*, epsilon, alpha = None))]
    fn high_gain(#[pyo3(from_py_with = real)] epsilon: f64, alpha: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let alpha = match alpha {
            Some(a) if !a.is_none() => numbers(a, "alpha")?,
            _ => Vec::new(),
        };
        let inner = Estimator::HighGain { epsilon, alpha };
        inner.validate().map_err(err)?;
        Ok(Self { inner })
    }
    /// The estimator's name as an experiment file's `type` gives it ("difference", "high-gain").
    #[getter]
    fn kind(&self) -> &'static str {
        match self.inner {
            Estimator::Difference { .. } => "difference",
            Estimator::HighGain { .. } => "high-gain",
        }
    }
    /// The settings by name (tau; epsilon, alpha).
    #[getter]
    fn settings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (_, d) = self.factory(py)?;
        if let Estimator::HighGain { alpha, .. } = &self.inner {
            d.set_item("alpha", array1(py, alpha.clone()))?;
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
        format!("Estimator({:?})", self.inner)
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyEstimator>()?;
    Ok(())
}
