//! The adaptive-control literature's benchmark plants: Rohrs' example, the forced Duffing and
//! the Van der Pol oscillators, magnetic levitation and the flexible-joint arm, as subclasses
//! of `Plant`.

use crate::convert::{array1, vec1};
use crate::errors::{err, value_error};
use crate::pickling::kwargs;
use crate::plant::PyPlant;
use adaptfuzz_core::plant::{Duffing, FlexibleJoint, Maglev, Rohrs, VanDerPol};
use numpy::PyArray1;
use pyo3::prelude::*;

/// Rohrs' example: y = k/(s + a) * w0_sq/(s^2 + c1 s + w0_sq) u; state [y, v, v'] ([y] without
/// the unmodelled dynamics), d added to y'.
#[pyclass(name = "Rohrs", module = "adaptfuzz._core", extends = PyPlant, frozen)]
pub struct PyRohrs {
    inner: Rohrs,
}

#[pymethods]
impl PyRohrs {
    #[new]
    #[pyo3(signature = (*, a = 1.0, k = 2.0, c1 = 30.0, w0_sq = 229.0, unmodelled = true))]
    fn new(py: Python<'_>, a: f64, k: f64, c1: f64, w0_sq: f64, unmodelled: bool) -> PyResult<PyClassInitializer<Self>> {
        let p = Rohrs::new(a, k, c1, w0_sq, unmodelled).map_err(err)?;
        let args = kwargs!(py, "a" => a, "k" => k, "c1" => c1, "w0_sq" => w0_sq, "unmodelled" => unmodelled);
        Ok(PyPlant::init(Box::new(p.clone()), args).add_subclass(Self { inner: p }))
    }
    /// k / a.
    #[getter]
    fn dc_gain(&self) -> f64 {
        self.inner.dc_gain()
    }
    #[getter]
    fn unmodelled(&self) -> bool {
        self.inner.unmodelled
    }
    /// Rohrs' reference 0.3 + 1.85 sin(16.1 t) at each time.
    #[staticmethod]
    fn reference<'py>(py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(array1(py, vec1(t, "t")?.iter().map(|&t| Rohrs::reference(t)).collect()))
    }
    fn __repr__(&self) -> String {
        let p = &self.inner;
        format!("Rohrs(a={}, k={}, c1={}, w0_sq={}, unmodelled={})", p.a, p.k, p.c1, p.w0_sq, p.unmodelled)
    }
}

/// The forced Duffing oscillator x'' + delta x' + alpha x + beta x^3 = gamma cos(omega t) + b u + d.
#[pyclass(name = "Duffing", module = "adaptfuzz._core", extends = PyPlant, frozen)]
pub struct PyDuffing {
    inner: Duffing,
}

#[pymethods]
impl PyDuffing {
    #[new]
    #[pyo3(signature = (*, delta = 0.3, alpha = -1.0, beta = 1.0, gamma = 0.5, omega = 1.2, b = 1.0))]
    fn new(py: Python<'_>, delta: f64, alpha: f64, beta: f64, gamma: f64, omega: f64, b: f64) -> PyResult<PyClassInitializer<Self>> {
        let p = Duffing::new(delta, alpha, beta, gamma, omega, b).map_err(err)?;
        let args = kwargs!(py, "delta" => delta, "alpha" => alpha, "beta" => beta, "gamma" => gamma, "omega" => omega, "b" => b);
        Ok(PyPlant::init(Box::new(p.clone()), args).add_subclass(Self { inner: p }))
    }
    fn __repr__(&self) -> String {
        let p = &self.inner;
        format!("Duffing(delta={}, alpha={}, beta={}, gamma={}, omega={}, b={})", p.delta, p.alpha, p.beta, p.gamma, p.omega, p.b)
    }
}

/// The Van der Pol oscillator x'' - mu (1 - x^2) x' + x = b u + d.
#[pyclass(name = "VanDerPol", module = "adaptfuzz._core", extends = PyPlant, frozen)]
pub struct PyVanDerPol {
    inner: VanDerPol,
}

#[pymethods]
impl PyVanDerPol {
    #[new]
    #[pyo3(signature = (*, mu = 1.0, b = 1.0))]
    fn new(py: Python<'_>, mu: f64, b: f64) -> PyResult<PyClassInitializer<Self>> {
        let p = VanDerPol::new(mu, b).map_err(err)?;
        let args = kwargs!(py, "mu" => mu, "b" => b);
        Ok(PyPlant::init(Box::new(p.clone()), args).add_subclass(Self { inner: p }))
    }
    fn __repr__(&self) -> String {
        format!("VanDerPol(mu={}, b={})", self.inner.mu, self.inner.b)
    }
}

/// Magnetic levitation: x'' = g - c u / (m x^2) + d, x the gap (m), u the coil current squared (A^2).
#[pyclass(name = "Maglev", module = "adaptfuzz._core", extends = PyPlant, frozen)]
pub struct PyMaglev {
    inner: Maglev,
}

#[pymethods]
impl PyMaglev {
    #[new]
    #[pyo3(signature = (*, m = 0.05, c = 2.5e-5, g = 9.81, gap_max = 0.05))]
    fn new(py: Python<'_>, m: f64, c: f64, g: f64, gap_max: f64) -> PyResult<PyClassInitializer<Self>> {
        let p = Maglev::new(m, c, g, gap_max).map_err(err)?;
        let args = kwargs!(py, "m" => m, "c" => c, "g" => g, "gap_max" => gap_max);
        Ok(PyPlant::init(Box::new(p.clone()), args).add_subclass(Self { inner: p }))
    }
    /// The input gain -c / (m x^2) at each gap.
    fn input_gain<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(array1(py, vec1(x, "x")?.iter().map(|&g| self.inner.input_gain(g)).collect()))
    }
    /// The input m g x0^2 / c that holds the ball at gap `x0`.
    fn equilibrium_input(&self, x0: f64) -> PyResult<f64> {
        if !(x0.is_finite() && x0 > 0.0) {
            return Err(value_error("x0", format!("must be > 0, got {x0}")));
        }
        Ok(self.inner.equilibrium_input(x0))
    }
    fn __repr__(&self) -> String {
        let p = &self.inner;
        format!("Maglev(m={}, c={}, g={}, gap_max={})", p.m, p.c, p.g, p.gap_max)
    }
}

/// The single-link flexible-joint arm in companion coordinates [q1, q1', q1'', q1'''].
#[pyclass(name = "FlexibleJoint", module = "adaptfuzz._core", extends = PyPlant, frozen)]
pub struct PyFlexibleJoint {
    inner: FlexibleJoint,
}

/// `v` as the four numbers of a state, or the error naming `field`.
fn four(v: &Bound<'_, PyAny>, field: &str) -> PyResult<[f64; 4]> {
    let v = vec1(v, field)?;
    <[f64; 4]>::try_from(v.as_slice()).map_err(|_| value_error(field, format!("must have 4 values, got {}", v.len())))
}

#[pymethods]
impl PyFlexibleJoint {
    #[new]
    #[pyo3(signature = (*, i_link = 1.0, j_motor = 1.0, mgl = 5.0, k = 40.0))]
    fn new(py: Python<'_>, i_link: f64, j_motor: f64, mgl: f64, k: f64) -> PyResult<PyClassInitializer<Self>> {
        let p = FlexibleJoint::new(i_link, j_motor, mgl, k).map_err(err)?;
        let args = kwargs!(py, "i_link" => i_link, "j_motor" => j_motor, "mgl" => mgl, "k" => k);
        Ok(PyPlant::init(Box::new(p.clone()), args).add_subclass(Self { inner: p }))
    }
    /// K / (I J), the companion form's input gain.
    #[getter]
    fn input_gain(&self) -> f64 {
        self.inner.input_gain()
    }
    /// [q1, q1', q2, q2'] at the companion state `z`.
    fn to_physical<'py>(&self, py: Python<'py>, z: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(array1(py, self.inner.to_physical(&four(z, "z")?).to_vec()))
    }
    /// The companion state at the physical state `q` = [q1, q1', q2, q2'].
    fn to_companion<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(array1(py, self.inner.to_companion(&four(q, "q")?).to_vec()))
    }
    fn __repr__(&self) -> String {
        let p = &self.inner;
        format!("FlexibleJoint(i_link={}, j_motor={}, mgl={}, k={})", p.i_link, p.j_motor, p.mgl, p.k)
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyRohrs>()?;
    m.add_class::<PyDuffing>()?;
    m.add_class::<PyVanDerPol>()?;
    m.add_class::<PyMaglev>()?;
    m.add_class::<PyFlexibleJoint>()?;
    Ok(())
}
