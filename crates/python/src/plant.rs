//! Plants: a `Plant` base class holding the core trait object, one subclass per model.

use crate::{array1, err, value_error, vec1};
use adaptfuzz_core::plant::{Pendulum, Plant, StribeckFriction};
use numpy::PyArray1;
use pyo3::prelude::*;

/// Base class of every plant: its state dimension and derivative.
#[pyclass(name = "Plant", module = "adaptfuzz._core", subclass, frozen)]
pub struct PyPlant {
    pub inner: Box<dyn Plant>,
}

#[pymethods]
impl PyPlant {
    #[getter]
    fn dim(&self) -> usize {
        self.inner.dim()
    }

    /// x' at state `x` under force `u`, time `t` and disturbance `d`.
    #[pyo3(signature = (x, u, t = 0.0, d = 0.0))]
    fn derivative<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>, u: f64, t: f64, d: f64) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let xs = vec1(x, "x")?;
        if xs.len() != self.inner.dim() {
            return Err(value_error("x", format!("must have {} values, got {}", self.inner.dim(), xs.len())));
        }
        let mut dx = vec![0.0; xs.len()];
        self.inner.derivative(t, &xs, u, d, &mut dx);
        Ok(array1(py, dx))
    }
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
    fn new(fc: f64, fv: f64, fs: f64, vs: f64) -> PyResult<Self> {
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
    fn __repr__(&self) -> String {
        let f = &self.inner;
        format!("StribeckFriction(fc={}, fv={}, fs={}, vs={})", f.fc, f.fv, f.fs, f.vs)
    }
}

/// Inverted pendulum, eq. (24): state [angle (rad), angular velocity (rad/s)], u the cart force (N),
/// d an angular acceleration added to x2'. Defaults: Table 2, no friction.
#[pyclass(name = "Pendulum", module = "adaptfuzz._core", extends = PyPlant, frozen)]
pub struct PyPendulum {
    inner: Pendulum,
}

#[pymethods]
impl PyPendulum {
    #[new]
    #[pyo3(signature = (*, mc = 1.0, mp = 0.1, l = 0.5, g = 9.8, friction = None))]
    fn new(mc: f64, mp: f64, l: f64, g: f64, friction: Option<&Bound<'_, PyAny>>) -> PyResult<PyClassInitializer<Self>> {
        let p = Pendulum::new(mc, mp, l, g, crate::bench::friction_arg(friction, "friction")?).map_err(err)?;
        Ok(PyClassInitializer::from(PyPlant { inner: Box::new(p.clone()) }).add_subclass(Self { inner: p }))
    }
    #[getter]
    fn mc(&self) -> f64 {
        self.inner.mc
    }
    #[getter]
    fn mp(&self) -> f64 {
        self.inner.mp
    }
    #[getter]
    fn l(&self) -> f64 {
        self.inner.l
    }
    #[getter]
    fn g(&self) -> f64 {
        self.inner.g
    }
    #[getter]
    fn friction(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        crate::bench::friction_to_py(py, self.inner.friction)
    }
    /// Control gain b(x1) of eq. (24) at each angle.
    fn input_gain<'py>(&self, py: Python<'py>, x1: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(array1(py, vec1(x1, "x1")?.iter().map(|&a| self.inner.input_gain(a)).collect()))
    }
    fn __repr__(&self) -> String {
        let p = &self.inner;
        format!("Pendulum(mc={}, mp={}, l={}, g={}, friction={:?})", p.mc, p.mp, p.l, p.g, p.friction)
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPlant>()?;
    m.add_class::<PyStribeckFriction>()?;
    m.add_class::<PyPendulum>()?;
    Ok(())
}
