//! Plants: a `Plant` base class holding the core trait object and the constructor's arguments,
//! one subclass per model (pendulum, cart-pole, DC motor, companion form) and `PythonPlant`, a
//! model written in Python that the same loop integrates through a callback.

use crate::convert::{array1, count, counts, opt_counts, opt_texts, pairs, real, text, texts, type_name, vec1};
use crate::errors::{err, value_error};
use crate::friction::{friction_arg, friction_to_py};
use crate::pickling::{copied, equal, kwargs, reduce};
use adaptfuzz_core::plant::{MAX_DIM, CartPole, CompanionPlant, DcMotor, Nonlinearity, Pendulum, Plant};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::sync::{Arc, Mutex};

/// The constructor arguments that hold a friction model, set to None by `without_friction`.
const FRICTION_ARGUMENTS: [&str; 3] = ["friction", "wheel_friction", "hinge_friction"];

/// Where a Python plant keeps the first exception of a run, for the binding to raise after it.
pub(crate) type Failure = Arc<Mutex<Option<PyErr>>>;

/// Base class of every plant: its state dimension and derivative. Plants are immutable values:
/// they pickle as their constructor and arguments and compare equal by those.
#[pyclass(name = "Plant", module = "adaptfuzz._core", subclass, frozen)]
pub struct PyPlant {
    pub inner: Box<dyn Plant>,
    /// The constructor's keyword arguments, as validated.
    args: Py<PyDict>,
    /// The callback plant of a `PythonPlant` (None for the core's models).
    python: Option<CallbackPlant>,
}

impl PyPlant {
    pub(crate) fn init(inner: Box<dyn Plant>, args: Bound<'_, PyDict>) -> PyClassInitializer<Self> {
        PyClassInitializer::from(Self { inner, args: args.unbind(), python: None })
    }

    /// The plant for one run, with the slot in which a Python plant leaves its exception.
    pub(crate) fn for_run(&self) -> (Box<dyn Plant>, Option<Failure>) {
        match &self.python {
            Some(cb) => {
                let run = cb.clone();
                let slot = run.failure.clone();
                (Box::new(run), Some(slot))
            }
            None => (self.inner.box_clone(), None),
        }
    }
}

/// The exception a Python plant raised during a run, if any (taken out of its slot).
pub(crate) fn take_failure(slot: &Option<Failure>) -> Option<PyErr> {
    slot.as_ref().and_then(|s| s.lock().unwrap_or_else(|p| p.into_inner()).take())
}

#[pymethods]
impl PyPlant {
    #[getter]
    fn dim(&self) -> usize {
        self.inner.dim()
    }

    /// x' at state `x` under force `u`, time `t` and disturbance `d`.
    #[pyo3(signature = (x, u, t = 0.0, d = 0.0))]
    fn derivative<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>, #[pyo3(from_py_with = real)] u: f64, #[pyo3(from_py_with = real)] t: f64, #[pyo3(from_py_with = real)] d: f64) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let xs = vec1(x, "x")?;
        if xs.len() != self.inner.dim() {
            return Err(value_error("x", format!("must have {} values, got {}", self.inner.dim(), xs.len())));
        }
        let mut dx = vec![0.0; xs.len()];
        match &self.python {
            Some(cb) => cb.call(py, t, &xs, u, d, &mut dx)?,
            None => self.inner.derivative(t, &xs, u, d, &mut dx),
        }
        Ok(array1(py, dx))
    }

    /// One name per state, as figures label them.
    #[getter]
    fn state_names(&self) -> Vec<String> {
        self.inner.state_names()
    }
    /// One SI unit per state ("" for unknown or dimensionless).
    #[getter]
    fn state_units(&self) -> Vec<String> {
        self.inner.state_units()
    }
    #[getter]
    fn input_name(&self) -> String {
        self.inner.input_name()
    }
    #[getter]
    fn input_unit(&self) -> String {
        self.inner.input_unit()
    }
    /// The state indices the controller tracks, x_1 .. x_n of the error dynamics.
    #[getter]
    fn tracked_states(&self) -> Vec<usize> {
        self.inner.tracked_states()
    }
    /// [(state index, bound)]: the run diverges when |x_i| exceeds a bound.
    #[getter]
    fn default_bounds(&self) -> Vec<(usize, f64)> {
        self.inner.default_bounds()
    }
    /// The state indices that are angles, whose tracking error is wrapped into (-pi, pi].
    #[getter]
    fn wrapped_states(&self) -> Vec<usize> {
        self.inner.wrapped_states()
    }
    /// The same class built from the same arguments with every friction argument None: the
    /// core's frictionless copy, as a plant of this class (checked to have the core copy's
    /// dimension).
    fn without_friction<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let args = copied(slf.get().args.bind(py))?;
        for key in FRICTION_ARGUMENTS {
            if args.contains(key)? {
                args.set_item(key, py.None())?;
            }
        }
        let copy = slf.get_type().call((), Some(&args))?;
        let dim = copy.cast::<PyPlant>()?.get().inner.dim();
        if dim != slf.get().inner.without_friction().dim() {
            return Err(value_error("without_friction", format!("the copy has {dim} states, the core's frictionless plant {}", slf.get().inner.without_friction().dim())));
        }
        Ok(copy)
    }

    /// The constructor's keyword arguments (a copy).
    #[getter]
    fn arguments<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        copied(self.args.bind(py))
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        reduce(slf.get_type().as_any(), slf.get().args.bind(slf.py()), None)
    }
    fn __eq__(slf: &Bound<'_, Self>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        equal(slf.as_any(), other)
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
    fn new(py: Python<'_>, #[pyo3(from_py_with = real)] mc: f64, #[pyo3(from_py_with = real)] mp: f64, #[pyo3(from_py_with = real)] l: f64, #[pyo3(from_py_with = real)] g: f64, friction: Option<&Bound<'_, PyAny>>) -> PyResult<PyClassInitializer<Self>> {
        let p = Pendulum::new(mc, mp, l, g, friction_arg(friction, "friction")?).map_err(err)?;
        let args = kwargs!(py, "mc" => p.mc, "mp" => p.mp, "l" => p.l, "g" => p.g, "friction" => friction_to_py(py, p.friction)?);
        Ok(PyPlant::init(Box::new(p.clone()), args).add_subclass(Self { inner: p }))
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
        friction_to_py(py, self.inner.friction)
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

/// Cart-pole: state [cart position (m), cart velocity (m/s), pole angle (rad, 0 upright, pi
/// hanging, counter-clockwise), angular velocity (rad/s)] then LuGre states (wheels, hinge).
/// u the force on the cart (N), d an angular acceleration on the pole. `track`: half-length of
/// the track (m; inf for none), reported by `bounds` for the loop's settings.
#[pyclass(name = "CartPole", module = "adaptfuzz._core", extends = PyPlant, frozen)]
pub struct PyCartPole {
    pub(crate) inner: CartPole,
}

#[pymethods]
impl PyCartPole {
    #[new]
    #[pyo3(signature = (*, mc = 1.0, mp = 0.1, l = 0.5, g = 9.8, wheel_friction = None, hinge_friction = None, track = 2.4))]
    #[allow(clippy::too_many_arguments)]
    fn new(py: Python<'_>, #[pyo3(from_py_with = real)] mc: f64, #[pyo3(from_py_with = real)] mp: f64, #[pyo3(from_py_with = real)] l: f64, #[pyo3(from_py_with = real)] g: f64, wheel_friction: Option<&Bound<'_, PyAny>>, hinge_friction: Option<&Bound<'_, PyAny>>, #[pyo3(from_py_with = real)] track: f64) -> PyResult<PyClassInitializer<Self>> {
        let w = friction_arg(wheel_friction, "wheel_friction")?;
        let h = friction_arg(hinge_friction, "hinge_friction")?;
        let p = CartPole::new(mc, mp, l, g, w, h, track).map_err(err)?;
        let args = kwargs!(py, "mc" => p.mc, "mp" => p.mp, "l" => p.l, "g" => p.g, "wheel_friction" => friction_to_py(py, p.wheel_friction)?,
            "hinge_friction" => friction_to_py(py, p.hinge_friction)?, "track" => p.track);
        Ok(PyPlant::init(Box::new(p.clone()), args).add_subclass(Self { inner: p }))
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
    fn pole_energy(&self, #[pyo3(from_py_with = real)] theta: f64, #[pyo3(from_py_with = real)] omega: f64) -> f64 {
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
    fn new(py: Python<'_>, #[pyo3(from_py_with = real)] j: f64, #[pyo3(from_py_with = real)] b: f64, #[pyo3(from_py_with = real)] kt: f64, #[pyo3(from_py_with = real)] ke: f64, #[pyo3(from_py_with = real)] r: f64, #[pyo3(from_py_with = real)] la: f64, #[pyo3(from_py_with = real)] mgl: f64, #[pyo3(from_py_with = real)] load_torque: f64, friction: Option<&Bound<'_, PyAny>>) -> PyResult<PyClassInitializer<Self>> {
        let f = friction_arg(friction, "friction")?;
        let p = DcMotor::new(j, b, kt, ke, r, la, mgl, load_torque, f).map_err(err)?;
        let args = kwargs!(py, "j" => p.j, "b" => p.b, "kt" => p.kt, "ke" => p.ke, "r" => p.r, "la" => p.la, "mgl" => p.mgl,
            "load_torque" => p.load_torque, "friction" => friction_to_py(py, p.friction)?);
        Ok(PyPlant::init(Box::new(p.clone()), args).add_subclass(Self { inner: p }))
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

/// Companion-form plant of order n, eq. (1): x_i' = x_{i+1}, x_n' = sum a_i f_i(x_i) + b u + d.
/// ``functions`` names f_1 .. f_n: identity, sin, cos, signed_square (x|x|), cube, tanh.
#[pyclass(name = "CompanionPlant", module = "adaptfuzz._core", extends = PyPlant, frozen)]
pub struct PyCompanionPlant {
    inner: CompanionPlant,
}

#[pymethods]
impl PyCompanionPlant {
    #[new]
    #[pyo3(signature = (*, a, functions, b))]
    fn new(py: Python<'_>, a: &Bound<'_, PyAny>, #[pyo3(from_py_with = texts)] functions: Vec<String>, #[pyo3(from_py_with = real)] b: f64) -> PyResult<PyClassInitializer<Self>> {
        let a = vec1(a, "a")?;
        let p = CompanionPlant::from_names(a, &functions, b).map_err(err)?;
        let names: Vec<&str> = p.functions().iter().map(|f| f.name()).collect();
        let args = kwargs!(py, "a" => p.a().to_vec(), "functions" => names, "b" => p.b());
        Ok(PyPlant::init(Box::new(p.clone()), args).add_subclass(Self { inner: p }))
    }
    #[getter]
    fn a<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.inner.a().to_vec())
    }
    #[getter]
    fn b(&self) -> f64 {
        self.inner.b()
    }
    #[getter]
    fn functions(&self) -> Vec<&'static str> {
        self.inner.functions().iter().map(|f| f.name()).collect()
    }
    #[getter]
    fn order(&self) -> usize {
        self.inner.order()
    }
    /// Theta = [1/b, a_1/b, .., a_n/b], what the Theorem 1 controller estimates.
    #[getter]
    fn true_parameters<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.inner.true_parameters())
    }
    /// The names ``functions`` accepts.
    #[staticmethod]
    fn function_names() -> Vec<&'static str> {
        Nonlinearity::ALL.iter().map(|(n, _)| *n).collect()
    }
}

/// x' = f(t, x, u, d) computed by a Python callable (one call per RK4 stage), or, when `advance`
/// is given, the state after one control period from `advance(t, x, u, d, h)` (one call per
/// period in the sampled-data mode). The first exception of a run, or a result that is not `dim`
/// numbers, is kept in `failure`; from then on every derivative or advanced state is NaN without
/// calling back, so the loop ends the run at that step, and the binding raises the kept exception
/// (with the plant's traceback) instead of returning the run.
struct CallbackPlant {
    f: Py<PyAny>,
    advance: Option<Py<PyAny>>,
    dim: usize,
    /// The callable's name, for messages.
    name: String,
    facts: Arc<Facts>,
    failure: Failure,
}

/// What a Python plant declares about itself (the core's plants know it of their own).
struct Facts {
    state_names: Vec<String>,
    state_units: Vec<String>,
    input_name: String,
    input_unit: String,
    tracked: Vec<usize>,
    bounds: Vec<(usize, f64)>,
    wrapped: Vec<usize>,
}

impl CallbackPlant {
    /// One evaluation of the callable into `dx`, with its exception or a clear error.
    fn call(&self, py: Python<'_>, t: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]) -> PyResult<()> {
        let r = self.f.bind(py).call1((t, array1(py, x.to_vec()), u, d))?;
        self.numbers(&r, "", dx)
    }

    /// `r` as `out.len()` numbers into `out`, or the error naming the callable.
    fn numbers(&self, r: &Bound<'_, PyAny>, which: &str, out: &mut [f64]) -> PyResult<()> {
        let field = format!("PythonPlant({}){which}", self.name);
        let v = vec1(r, &field).map_err(|_| value_error(&field, format!("must return a sequence of {} numbers, got {}", self.dim, type_name(r))))?;
        if v.len() != out.len() {
            return Err(value_error(&field, format!("must return {} numbers (dim), got {}", out.len(), v.len())));
        }
        out.copy_from_slice(&v);
        Ok(())
    }

    /// `work` through the callbacks unless an earlier one failed; NaN into `out` on a failure.
    fn guarded(&self, out: &mut [f64], work: impl FnOnce(Python<'_>, &mut [f64]) -> PyResult<()>) {
        let mut failure = self.failure.lock().unwrap_or_else(|p| p.into_inner());
        if failure.is_none() {
            match Python::attach(|py| work(py, out)) {
                Ok(()) => return,
                Err(e) => *failure = Some(e),
            }
        }
        out.iter_mut().for_each(|v| *v = f64::NAN);
    }
}

impl Clone for CallbackPlant {
    /// The same callable with a failure slot of its own (one per run).
    fn clone(&self) -> Self {
        let (f, advance) = Python::attach(|py| (self.f.clone_ref(py), self.advance.as_ref().map(|a| a.clone_ref(py))));
        CallbackPlant { f, advance, dim: self.dim, name: self.name.clone(), facts: self.facts.clone(), failure: Failure::default() }
    }
}

impl Plant for CallbackPlant {
    fn dim(&self) -> usize {
        self.dim
    }
    fn derivative(&self, t: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]) {
        self.guarded(dx, |py, dx| self.call(py, t, x, u, d, dx));
    }
    fn advance(&self, t: f64, x: &mut [f64], u: f64, d: f64, h: f64) -> bool {
        let Some(advance) = &self.advance else {
            return false;
        };
        self.guarded(x, |py, x| {
            let r = advance.bind(py).call1((t, array1(py, x.to_vec()), u, d, h))?;
            self.numbers(&r, ".advance", x)
        });
        true
    }
    fn state_names(&self) -> Vec<String> {
        self.facts.state_names.clone()
    }
    fn state_units(&self) -> Vec<String> {
        self.facts.state_units.clone()
    }
    fn input_name(&self) -> String {
        self.facts.input_name.clone()
    }
    fn input_unit(&self) -> String {
        self.facts.input_unit.clone()
    }
    fn tracked_states(&self) -> Vec<usize> {
        self.facts.tracked.clone()
    }
    fn default_bounds(&self) -> Vec<(usize, f64)> {
        self.facts.bounds.clone()
    }
    fn wrapped_states(&self) -> Vec<usize> {
        self.facts.wrapped.clone()
    }
    /// The callable as it is: a Python plant has no friction model the core could remove.
    fn without_friction(&self) -> Box<dyn Plant> {
        Box::new(self.clone())
    }
}

/// A user plant from a Python callable f(t, x, u, d) -> x' (length `dim`), with the facts the
/// core's plants know of themselves: state names and units, the input's name and unit, the
/// tracked states (default the first two, the first for dim 1), divergence bounds and the
/// states that are angles. With `advance`, a callable advance(t, x, u, d, h) -> the state at
/// t + h, the plant steps itself: the sampled-data loop calls it once per control period with u
/// and d held (d sampled at t, h = Ts) instead of integrating f (a co-simulation unit with its
/// own solver); the continuous mode still integrates f. An exception raised by `f` or `advance`
/// during a run leaves `simulate` (and the batch runner) as that exception.
#[pyclass(name = "PythonPlant", module = "adaptfuzz._core", extends = PyPlant, frozen)]
pub struct PyPythonPlant {
    f: Py<PyAny>,
}

/// `v`, or the error naming `field` when an index is not below `dim`.
fn indices(v: Vec<usize>, field: &str, dim: usize) -> PyResult<Vec<usize>> {
    match v.iter().find(|&&i| i >= dim) {
        Some(i) => Err(value_error(field, format!("must hold state indices below {dim}, got {i}"))),
        None => Ok(v),
    }
}

/// `v`, or the error naming `field` when it does not hold `dim` strings.
fn per_state(v: Option<Vec<String>>, field: &str, dim: usize, default: impl Fn(usize) -> String) -> PyResult<Vec<String>> {
    match v {
        Some(v) if v.len() != dim => Err(value_error(field, format!("must hold {dim} strings (dim), got {}", v.len()))),
        Some(v) => Ok(v),
        None => Ok((0..dim).map(default).collect()),
    }
}

#[pymethods]
impl PyPythonPlant {
    #[new]
    #[pyo3(signature = (f, *, dim, state_names = None, state_units = None, input_name = "u".to_string(), input_unit = String::new(), tracked = None, bounds = Vec::new(), wrapped = Vec::new(), advance = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        f: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = count)] dim: usize,
        #[pyo3(from_py_with = opt_texts)] state_names: Option<Vec<String>>,
        #[pyo3(from_py_with = opt_texts)] state_units: Option<Vec<String>>,
        #[pyo3(from_py_with = text)] input_name: String,
        #[pyo3(from_py_with = text)] input_unit: String,
        #[pyo3(from_py_with = opt_counts)] tracked: Option<Vec<usize>>,
        #[pyo3(from_py_with = pairs)] bounds: Vec<(usize, f64)>,
        #[pyo3(from_py_with = counts)] wrapped: Vec<usize>,
        advance: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        if !f.is_callable() {
            return Err(value_error("f", "must be callable as f(t, x, u, d)"));
        }
        let advance = advance.filter(|a| !a.is_none());
        if advance.is_some_and(|a| !a.is_callable()) {
            return Err(value_error("advance", "must be None or callable as advance(t, x, u, d, h)"));
        }
        if dim == 0 {
            return Err(value_error("dim", "must be >= 1, got 0"));
        }
        if dim > MAX_DIM {
            return Err(value_error("dim", format!("{dim} states are over the budget of {MAX_DIM}: the loop holds about 10 vectors of dim values per run (here {:.0} MB) before its logs", dim as f64 * 80e-6)));
        }
        let tracked = indices(tracked.unwrap_or_else(|| (0..dim.min(2)).collect()), "tracked", dim)?;
        if tracked.is_empty() {
            return Err(value_error("tracked", "must name at least one state"));
        }
        if let Some(&(i, b)) = bounds.iter().find(|&&(i, b)| i >= dim || b.is_nan() || b <= 0.0) {
            return Err(value_error("bounds", format!("must be (state index below {dim}, bound > 0) pairs, got ({i}, {b})")));
        }
        let facts = Facts {
            state_names: per_state(state_names, "state_names", dim, |i| format!("x{}", i + 1))?,
            state_units: per_state(state_units, "state_units", dim, |_| String::new())?,
            input_name,
            input_unit,
            tracked,
            bounds,
            wrapped: indices(wrapped, "wrapped", dim)?,
        };
        let name = f
            .getattr("__qualname__")
            .or_else(|_| f.getattr("__name__"))
            .and_then(|n| n.extract::<String>())
            .unwrap_or_else(|_| type_name(f));
        let args = kwargs!(py, "f" => f, "dim" => dim, "state_names" => &facts.state_names, "state_units" => &facts.state_units,
            "input_name" => &facts.input_name, "input_unit" => &facts.input_unit, "tracked" => &facts.tracked, "bounds" => &facts.bounds,
            "wrapped" => &facts.wrapped, "advance" => advance);
        let advance = advance.map(|a| a.clone().unbind());
        let cb = CallbackPlant { f: f.clone().unbind(), advance, dim, name, facts: Arc::new(facts), failure: Failure::default() };
        let base = PyPlant { inner: Box::new(cb.clone()), args: args.unbind(), python: Some(cb) };
        Ok(PyClassInitializer::from(base).add_subclass(Self { f: f.clone().unbind() }))
    }
    #[getter]
    fn f(&self, py: Python<'_>) -> Py<PyAny> {
        self.f.clone_ref(py)
    }
    /// The callable that advances the plant over a control period (None: the loop integrates f).
    #[getter]
    fn advance(slf: &Bound<'_, Self>) -> Option<Py<PyAny>> {
        let base = slf.as_super().get();
        let py = slf.py();
        base.python.as_ref().and_then(|cb| cb.advance.as_ref().map(|a| a.clone_ref(py)))
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPlant>()?;
    m.add_class::<PyPendulum>()?;
    m.add_class::<PyCartPole>()?;
    m.add_class::<PyDcMotor>()?;
    m.add_class::<PyCompanionPlant>()?;
    m.add_class::<PyPythonPlant>()?;
    Ok(())
}
