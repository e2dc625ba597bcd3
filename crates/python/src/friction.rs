//! Friction models: Stribeck (eq. 25), its tanh-smoothed form and LuGre, and the conversion of
//! any of them to and from the core's `Friction` enum (a plant's friction argument).

use crate::convert::{array1, real, vec1};
use crate::errors::{err, value_error};
use crate::pickling::{equal, reduce};
use adaptfuzz_core::plant::{Friction, LuGreFriction, StribeckFriction, TanhFriction};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

/// The Stribeck settings as keyword arguments.
fn stribeck_args<'py>(py: Python<'py>, s: &StribeckFriction) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("fc", s.fc)?;
    d.set_item("fv", s.fv)?;
    d.set_item("fs", s.fs)?;
    d.set_item("vs", s.vs)?;
    Ok(d)
}

/// Stribeck friction, eq. (25): F = fc sign(v) + fv v + fs sign(v) exp(-(v/vs)^2), sign(0) = 0.
#[pyclass(name = "StribeckFriction", module = "adaptfuzz._core", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyStribeckFriction {
    pub inner: StribeckFriction,
}

#[pymethods]
impl PyStribeckFriction {
    #[new]
    #[pyo3(signature = (*, fc, fv, fs, vs))]
    fn new(#[pyo3(from_py_with = real)] fc: f64, #[pyo3(from_py_with = real)] fv: f64, #[pyo3(from_py_with = real)] fs: f64, #[pyo3(from_py_with = real)] vs: f64) -> PyResult<Self> {
        Ok(Self { inner: StribeckFriction::new(fc, fv, fs, vs).map_err(err)? })
    }
    #[getter]
    fn fc(&self) -> f64 {
        self.inner.fc
    }
    #[getter]
    fn fv(&self) -> f64 {
        self.inner.fv
    }
    #[getter]
    fn fs(&self) -> f64 {
        self.inner.fs
    }
    #[getter]
    fn vs(&self) -> f64 {
        self.inner.vs
    }
    /// Friction at each velocity in `v`.
    fn force<'py>(&self, py: Python<'py>, v: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(array1(py, vec1(v, "v")?.iter().map(|&x| self.inner.force(x)).collect()))
    }
    /// The constructor's keyword arguments.
    #[getter]
    fn arguments<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        stribeck_args(py, &self.inner)
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        reduce(slf.get_type().as_any(), &slf.get().arguments(slf.py())?, None)
    }
    fn __eq__(slf: &Bound<'_, Self>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        equal(slf.as_any(), other)
    }
    fn __repr__(&self) -> String {
        let f = &self.inner;
        format!("StribeckFriction(fc={}, fv={}, fs={}, vs={})", f.fc, f.fv, f.fs, f.vs)
    }
}

/// Smooth Stribeck friction: eq. (25) with tanh(v / eps) in place of sign(v).
#[pyclass(name = "TanhFriction", module = "adaptfuzz._core", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyTanhFriction {
    pub inner: TanhFriction,
}

#[pymethods]
impl PyTanhFriction {
    #[new]
    #[pyo3(signature = (*, fc, fv, fs, vs, eps))]
    fn new(#[pyo3(from_py_with = real)] fc: f64, #[pyo3(from_py_with = real)] fv: f64, #[pyo3(from_py_with = real)] fs: f64, #[pyo3(from_py_with = real)] vs: f64, #[pyo3(from_py_with = real)] eps: f64) -> PyResult<Self> {
        let s = StribeckFriction::new(fc, fv, fs, vs).map_err(err)?;
        Ok(Self { inner: TanhFriction::new(s, eps).map_err(err)? })
    }
    #[getter]
    fn eps(&self) -> f64 {
        self.inner.eps
    }
    #[getter]
    fn stribeck(&self) -> PyStribeckFriction {
        PyStribeckFriction { inner: self.inner.stribeck }
    }
    /// Friction at each velocity in `v`.
    fn force<'py>(&self, py: Python<'py>, v: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(array1(py, vec1(v, "v")?.iter().map(|&x| self.inner.force(x)).collect()))
    }
    /// The constructor's keyword arguments.
    #[getter]
    fn arguments<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = stribeck_args(py, &self.inner.stribeck)?;
        d.set_item("eps", self.inner.eps)?;
        Ok(d)
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        reduce(slf.get_type().as_any(), &slf.get().arguments(slf.py())?, None)
    }
    fn __eq__(slf: &Bound<'_, Self>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        equal(slf.as_any(), other)
    }
    fn __repr__(&self) -> String {
        let f = &self.inner.stribeck;
        format!("TanhFriction(fc={}, fv={}, fs={}, vs={}, eps={})", f.fc, f.fv, f.fs, f.vs, self.inner.eps)
    }
}

/// LuGre friction: z' = v - sigma0 |v| z / g(v), F = sigma0 z + sigma1 z' + fv v,
/// g(v) = fc + fs exp(-(v/vs)^2). Its plant appends z to the state vector.
#[pyclass(name = "LuGreFriction", module = "adaptfuzz._core", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyLuGreFriction {
    pub inner: LuGreFriction,
}

#[pymethods]
impl PyLuGreFriction {
    #[new]
    #[pyo3(signature = (*, fc, fv, fs, vs, sigma0, sigma1 = 0.0))]
    fn new(#[pyo3(from_py_with = real)] fc: f64, #[pyo3(from_py_with = real)] fv: f64, #[pyo3(from_py_with = real)] fs: f64, #[pyo3(from_py_with = real)] vs: f64, #[pyo3(from_py_with = real)] sigma0: f64, #[pyo3(from_py_with = real)] sigma1: f64) -> PyResult<Self> {
        let s = StribeckFriction::new(fc, fv, fs, vs).map_err(err)?;
        Ok(Self { inner: LuGreFriction::new(s, sigma0, sigma1).map_err(err)? })
    }
    #[getter]
    fn sigma0(&self) -> f64 {
        self.inner.sigma0
    }
    #[getter]
    fn sigma1(&self) -> f64 {
        self.inner.sigma1
    }
    #[getter]
    fn stribeck(&self) -> PyStribeckFriction {
        PyStribeckFriction { inner: self.inner.stribeck }
    }
    /// Steady-sliding friction at each velocity in `v` (z at its steady state): eq. (25).
    fn force<'py>(&self, py: Python<'py>, v: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(array1(py, vec1(v, "v")?.iter().map(|&x| self.inner.force(x, self.inner.z_steady(x))).collect()))
    }
    /// Force at velocity `v` and bristle state `z`.
    fn force_at(&self, #[pyo3(from_py_with = real)] v: f64, #[pyo3(from_py_with = real)] z: f64) -> f64 {
        self.inner.force(v, z)
    }
    /// The constructor's keyword arguments.
    #[getter]
    fn arguments<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = stribeck_args(py, &self.inner.stribeck)?;
        d.set_item("sigma0", self.inner.sigma0)?;
        d.set_item("sigma1", self.inner.sigma1)?;
        Ok(d)
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        reduce(slf.get_type().as_any(), &slf.get().arguments(slf.py())?, None)
    }
    fn __eq__(slf: &Bound<'_, Self>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        equal(slf.as_any(), other)
    }
    fn __repr__(&self) -> String {
        let f = &self.inner.stribeck;
        format!("LuGreFriction(fc={}, fv={}, fs={}, vs={}, sigma0={}, sigma1={})", f.fc, f.fv, f.fs, f.vs, self.inner.sigma0, self.inner.sigma1)
    }
}

/// Any friction object (Stribeck, Tanh, LuGre) or None -> the core enum.
pub(crate) fn friction_arg(obj: Option<&Bound<'_, PyAny>>, field: &str) -> PyResult<Option<Friction>> {
    let Some(o) = obj else { return Ok(None) };
    if o.is_none() {
        return Ok(None);
    }
    if let Ok(f) = o.extract::<PyStribeckFriction>() {
        return Ok(Some(f.inner.into()));
    }
    if let Ok(f) = o.extract::<PyTanhFriction>() {
        return Ok(Some(f.inner.into()));
    }
    if let Ok(f) = o.extract::<PyLuGreFriction>() {
        return Ok(Some(f.inner.into()));
    }
    Err(value_error(field, "must be a StribeckFriction, TanhFriction or LuGreFriction (or None)"))
}

/// The core enum -> its Python object.
pub(crate) fn friction_to_py(py: Python<'_>, f: Option<Friction>) -> PyResult<Py<PyAny>> {
    Ok(match f {
        None => py.None(),
        Some(Friction::Stribeck(inner)) => Py::new(py, PyStribeckFriction { inner })?.into_any(),
        Some(Friction::Tanh(inner)) => Py::new(py, PyTanhFriction { inner })?.into_any(),
        Some(Friction::LuGre(inner)) => Py::new(py, PyLuGreFriction { inner })?.into_any(),
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyStribeckFriction>()?;
    m.add_class::<PyTanhFriction>()?;
    m.add_class::<PyLuGreFriction>()?;
    Ok(())
}
