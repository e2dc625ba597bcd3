//! Bindings of the test bench: friction models, the cart-pole, the DC motor, user plants as
//! Python callables, and the baseline controllers. Constructors and conversions only.

use crate::control::{PyAdaptiveFuzzyController, PyController};
use crate::plant::{PyPlant, PyStribeckFriction};
use crate::{array1, err, mat2, value_error, vec1};
use adaptfuzz_core::control::baselines::{FeedbackLinearization, Hybrid, Lqr, Pid, SlidingMode, SwingUp, WangController};
use adaptfuzz_core::plant::{CartPole, DcMotor, Friction, LuGreFriction, Plant, StribeckFriction, TanhFriction};
use numpy::PyArray1;
use pyo3::prelude::*;

// ------------------------------------------------------------------ friction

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
    fn new(fc: f64, fv: f64, fs: f64, vs: f64, eps: f64) -> PyResult<Self> {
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
    fn new(fc: f64, fv: f64, fs: f64, vs: f64, sigma0: f64, sigma1: f64) -> PyResult<Self> {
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
    fn force_at(&self, v: f64, z: f64) -> f64 {
        self.inner.force(v, z)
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

// ------------------------------------------------------------------ plants

/// Cart-pole: state [cart position (m), cart velocity (m/s), pole angle (rad, 0 upright, pi
/// hanging, counter-clockwise), angular velocity (rad/s)] then LuGre states (wheels, hinge).
/// u the force on the cart (N), d an angular acceleration on the pole. `track`: half-length of
/// the track (m; inf for none), reported by `bounds` for the loop's settings.
#[pyclass(name = "CartPole", module = "adaptfuzz._core", extends = PyPlant, frozen)]
pub struct PyCartPole {
    inner: CartPole,
}

#[pymethods]
impl PyCartPole {
    #[new]
    #[pyo3(signature = (*, mc = 1.0, mp = 0.1, l = 0.5, g = 9.8, wheel_friction = None, hinge_friction = None, track = 2.4))]
    fn new(mc: f64, mp: f64, l: f64, g: f64, wheel_friction: Option<&Bound<'_, PyAny>>, hinge_friction: Option<&Bound<'_, PyAny>>, track: f64) -> PyResult<PyClassInitializer<Self>> {
        let w = friction_arg(wheel_friction, "wheel_friction")?;
        let h = friction_arg(hinge_friction, "hinge_friction")?;
        let p = CartPole::new(mc, mp, l, g, w, h, track).map_err(err)?;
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
    fn track(&self) -> f64 {
        self.inner.track
    }
    #[getter]
    fn wheel_friction(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        friction_to_py(py, self.inner.wheel_friction)
    }
    #[getter]
    fn hinge_friction(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        friction_to_py(py, self.inner.hinge_friction)
    }
    /// [(state index, bound)]: the track limit on the cart position.
    fn bounds(&self) -> Vec<(usize, f64)> {
        self.inner.bounds()
    }
    /// The pole's energy relative to upright rest (J).
    fn pole_energy(&self, theta: f64, omega: f64) -> f64 {
        self.inner.pole_energy(theta, omega)
    }
    fn __repr__(&self) -> String {
        let p = &self.inner;
        format!("CartPole(mc={}, mp={}, l={}, g={}, track={}, wheel_friction={:?}, hinge_friction={:?})", p.mc, p.mp, p.l, p.g, p.track, p.wheel_friction, p.hinge_friction)
    }
}

/// DC motor with load: state [angle (rad), speed (rad/s), current (A) if la > 0] then a LuGre
/// state; u the armature voltage (V), d a load-torque disturbance (N m).
#[pyclass(name = "DcMotor", module = "adaptfuzz._core", extends = PyPlant, frozen)]
pub struct PyDcMotor {
    inner: DcMotor,
}

#[pymethods]
impl PyDcMotor {
    #[new]
    #[pyo3(signature = (*, j = 0.01, b = 0.001, kt = 0.05, ke = 0.05, r = 1.0, la = 5e-4, mgl = 0.0, load_torque = 0.0, friction = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(j: f64, b: f64, kt: f64, ke: f64, r: f64, la: f64, mgl: f64, load_torque: f64, friction: Option<&Bound<'_, PyAny>>) -> PyResult<PyClassInitializer<Self>> {
        let f = friction_arg(friction, "friction")?;
        let p = DcMotor::new(j, b, kt, ke, r, la, mgl, load_torque, f).map_err(err)?;
        Ok(PyClassInitializer::from(PyPlant { inner: Box::new(p.clone()) }).add_subclass(Self { inner: p }))
    }
    #[getter]
    fn friction(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        friction_to_py(py, self.inner.friction)
    }
    fn __repr__(&self) -> String {
        let p = &self.inner;
        format!("DcMotor(j={}, b={}, kt={}, ke={}, r={}, la={}, mgl={}, load_torque={}, friction={:?})", p.j, p.b, p.kt, p.ke, p.r, p.la, p.mgl, p.load_torque, p.friction)
    }
}

/// A plant written in Python: x' = f(t, x, u, d) with `f` a callable returning `dim` numbers.
/// The same loop runs it (slower: one Python call per RK4 stage). An exception or a wrong-sized
/// result makes the derivative NaN, which stops the run as diverged; the exception is printed.
struct CallbackPlant {
    f: Py<PyAny>,
    dim: usize,
}

impl Clone for CallbackPlant {
    /// A new reference to the same callable (taking the GIL for the reference count).
    fn clone(&self) -> Self {
        CallbackPlant { f: Python::attach(|py| self.f.clone_ref(py)), dim: self.dim }
    }
}

impl Plant for CallbackPlant {
    fn dim(&self) -> usize {
        self.dim
    }
    fn derivative(&self, t: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]) {
        let ok = Python::attach(|py| -> PyResult<()> {
            let r = self.f.call1(py, (t, array1(py, x.to_vec()), u, d))?;
            let v = vec1(r.bind(py), "derivative")?;
            if v.len() != dx.len() {
                return Err(value_error("derivative", format!("must return {} values, got {}", dx.len(), v.len())));
            }
            dx.copy_from_slice(&v);
            Ok(())
        });
        if let Err(e) = ok {
            Python::attach(|py| e.print(py));
            dx.iter_mut().for_each(|v| *v = f64::NAN);
        }
    }
}

/// A user plant from a Python callable f(t, x, u, d) -> x' (length `dim`).
#[pyclass(name = "PythonPlant", module = "adaptfuzz._core", extends = PyPlant, frozen)]
pub struct PyPythonPlant {
    f: Py<PyAny>,
}

#[pymethods]
impl PyPythonPlant {
    #[new]
    #[pyo3(signature = (f, *, dim))]
    fn new(f: &Bound<'_, PyAny>, dim: usize) -> PyResult<PyClassInitializer<Self>> {
        if !f.is_callable() {
            return Err(value_error("f", "must be callable as f(t, x, u, d)"));
        }
        if dim == 0 {
            return Err(value_error("dim", "must be >= 1, got 0"));
        }
        let p = CallbackPlant { f: f.clone().unbind(), dim };
        Ok(PyClassInitializer::from(PyPlant { inner: Box::new(p) }).add_subclass(Self { f: f.clone().unbind() }))
    }
    #[getter]
    fn f(&self, py: Python<'_>) -> Py<PyAny> {
        self.f.clone_ref(py)
    }
}

// ------------------------------------------------------------------ controllers

fn ctl(c: Box<dyn adaptfuzz_core::control::Controller>) -> PyClassInitializer<PyController> {
    PyClassInitializer::from(PyController::new(c))
}

/// PID with back-calculation anti-windup: u = sat(-(kp e1 + I + kd e2)), I' = ki e1 + (v - sat v)/tt.
#[pyclass(name = "Pid", module = "adaptfuzz._core", extends = PyController)]
pub struct PyPid;

#[pymethods]
impl PyPid {
    #[new]
    #[pyo3(signature = (*, kp, ki = 0.0, kd = 0.0, u_max = f64::INFINITY, tt = 0.1))]
    fn new(kp: f64, ki: f64, kd: f64, u_max: f64, tt: f64) -> PyResult<PyClassInitializer<Self>> {
        Ok(ctl(Box::new(Pid::new(kp, ki, kd, u_max, tt).map_err(err)?)).add_subclass(Self))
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
    fn new(gains: &Bound<'_, PyAny>, setpoint: Option<&Bound<'_, PyAny>>, angles: Option<Vec<usize>>, u0: f64, feedforward: Option<&Bound<'_, PyAny>>) -> PyResult<PyClassInitializer<Self>> {
        let sp = match setpoint {
            Some(s) if !s.is_none() => vec1(s, "setpoint")?,
            _ => Vec::new(),
        };
        let ff = match feedforward {
            Some(s) if !s.is_none() => vec1(s, "feedforward")?,
            _ => Vec::new(),
        };
        let l = Lqr::new(vec1(gains, "gains")?, sp, angles.unwrap_or_default(), u0, ff).map_err(err)?;
        Ok(ctl(Box::new(l.clone())).add_subclass(Self { inner: l }))
    }
    #[getter]
    fn gains<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.inner.gains().to_vec())
    }
}

/// Sliding mode with a boundary layer: s = e_n + sum lambda_i e_i,
/// u = (x*^(n) - sum lambda_i e_{i+1}) / b_hat - k sat(s / phi).
#[pyclass(name = "SlidingMode", module = "adaptfuzz._core", extends = PyController)]
pub struct PySlidingMode;

#[pymethods]
impl PySlidingMode {
    #[new]
    #[pyo3(signature = (*, lambda_, k, phi, b_hat = 1.0))]
    fn new(lambda_: &Bound<'_, PyAny>, k: f64, phi: f64, b_hat: f64) -> PyResult<PyClassInitializer<Self>> {
        let lam = match lambda_.extract::<f64>() {
            Ok(v) => vec![v],
            Err(_) => vec1(lambda_, "lambda")?,
        };
        Ok(ctl(Box::new(SlidingMode::new(lam, k, phi, b_hat).map_err(err)?)).add_subclass(Self))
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
    fn new(model: PyRef<'_, PyPlant>, gains: &Bound<'_, PyAny>, state: usize, b_min: f64) -> PyResult<PyClassInitializer<Self>> {
        let c = FeedbackLinearization::new(model.inner.box_clone(), vec1(gains, "gains")?, state, b_min).map_err(err)?;
        Ok(ctl(Box::new(c)).add_subclass(Self))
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
        centres: Vec<Vec<f64>>,
        widths: &Bound<'_, PyAny>,
        p: &Bound<'_, PyAny>,
        gains: &Bound<'_, PyAny>,
        gamma: f64,
        radius: f64,
        f_upper: f64,
        b_lower: f64,
        v_bar: f64,
        theta0: &Bound<'_, PyAny>,
        on_error: bool,
    ) -> PyResult<PyClassInitializer<Self>> {
        let (pv, rows, cols) = mat2(p, "p")?;
        if rows != cols {
            return Err(value_error("p", format!("must be square, got {rows}x{cols}")));
        }
        let c = WangController::new(centres, vec1(widths, "widths")?, on_error, pv, vec1(gains, "gains")?, gamma, radius, f_upper, b_lower, v_bar, vec1(theta0, "theta0")?).map_err(err)?;
        let rules = c.n_rules();
        Ok(ctl(Box::new(c)).add_subclass(Self { rules }))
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
    fn new(adaptive: PyRef<'_, PyAdaptiveFuzzyController>, linear: PyRef<'_, PyLqr>) -> PyResult<PyClassInitializer<Self>> {
        Ok(ctl(Box::new(Hybrid::new(adaptive.core(), linear.inner.clone()))).add_subclass(Self))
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
    fn new(model: PyRef<'_, PyCartPole>, balance: PyRef<'_, PyController>, k_energy: f64, a_max: f64, kx: f64, kv: f64, switch_angle: f64, release_angle: f64) -> PyResult<PyClassInitializer<Self>> {
        let c = SwingUp::new(model.inner.clone(), k_energy, a_max, kx, kv, switch_angle, release_angle, balance.clone_inner()).map_err(err)?;
        Ok(ctl(Box::new(c)).add_subclass(Self))
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTanhFriction>()?;
    m.add_class::<PyLuGreFriction>()?;
    m.add_class::<PyCartPole>()?;
    m.add_class::<PyDcMotor>()?;
    m.add_class::<PyPythonPlant>()?;
    m.add_class::<PyPid>()?;
    m.add_class::<PyLqr>()?;
    m.add_class::<PySlidingMode>()?;
    m.add_class::<PyFeedbackLinearization>()?;
    m.add_class::<PyWangController>()?;
    m.add_class::<PyHybrid>()?;
    m.add_class::<PySwingUp>()?;
    Ok(())
}
