//! Signals, run settings, sensor and actuator, and the closed-loop simulation (one run, or a
//! batch in parallel). A Python plant's exception ends its run and is raised here, once.

use crate::controller::PyController;
use crate::convert::{array1, array2, copy_of, count, counts, instance, list_of, opt_copy_of, opt_counts, opt_pairs, opt_real, opt_reals, real, seed, text, vec1};
use crate::errors::{err, value_error};
use crate::pickling::{equal, kwargs, reduce};
use crate::plant::{take_failure, Failure, PyPlant};
use adaptfuzz_core::metrics::Window;
use adaptfuzz_core::sim::{self, Actuator, ActuatorState, Job, Logs, Sensor, SensorNoise, Settings, Signal, Status, TimeMode};
use std::sync::Mutex;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

/// A signal of time with analytic derivatives (references and disturbances).
#[pyclass(name = "Signal", module = "adaptfuzz._core", frozen, from_py_object)]
#[derive(Clone)]
pub struct PySignal {
    pub inner: Signal,
}

#[pymethods]
impl PySignal {
    #[staticmethod]
    fn constant(#[pyo3(from_py_with = real)] value: f64) -> PyResult<Self> {
        adaptfuzz_core::error::check::finite("value", value).map_err(err)?;
        Ok(Self { inner: Signal::Constant(value) })
    }
    /// offset + amplitude sin(omega t + phase).
    #[staticmethod]
    #[pyo3(signature = (*, amplitude, omega = 1.0, phase = 0.0, offset = 0.0))]
    fn sine(#[pyo3(from_py_with = real)] amplitude: f64, #[pyo3(from_py_with = real)] omega: f64, #[pyo3(from_py_with = real)] phase: f64, #[pyo3(from_py_with = real)] offset: f64) -> PyResult<Self> {
        for (k, v) in [("amplitude", amplitude), ("omega", omega), ("phase", phase), ("offset", offset)] {
            adaptfuzz_core::error::check::finite(k, v).map_err(err)?;
        }
        Ok(Self { inner: Signal::Sine { amplitude, omega, phase, offset } })
    }
    /// `before` until `time`, then `after`.
    #[staticmethod]
    #[pyo3(signature = (*, time, after, before = 0.0))]
    fn step(#[pyo3(from_py_with = real)] time: f64, #[pyo3(from_py_with = real)] after: f64, #[pyo3(from_py_with = real)] before: f64) -> PyResult<Self> {
        for (k, v) in [("time", time), ("after", after), ("before", before)] {
            adaptfuzz_core::error::check::finite(k, v).map_err(err)?;
        }
        Ok(Self { inner: Signal::Step { time, before, after } })
    }
    /// The sum of `parts`.
    #[staticmethod]
    fn sum(#[pyo3(from_py_with = list_of)] parts: Vec<PySignal>) -> Self {
        Self { inner: Signal::Sum(parts.into_iter().map(|p| p.inner).collect()) }
    }
    fn __add__(&self, other: PySignal) -> Self {
        Self { inner: Signal::Sum(vec![self.inner.clone(), other.inner]) }
    }
    /// Values at times `t`.
    fn value<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.derivative(py, t, 0)
    }
    /// `order`-th derivative at times `t`.
    fn derivative<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>, #[pyo3(from_py_with = count)] order: usize) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let ts = match t.extract::<f64>() {
            Ok(v) => vec![v],
            Err(_) => vec1(t, "t")?,
        };
        Ok(array1(py, ts.iter().map(|&x| self.inner.derivative(x, order)).collect()))
    }
    /// Pickles as the factory that made it (`constant`, `sine`, `step` or `sum`).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let (name, args) = match &slf.get().inner {
            Signal::Constant(v) => ("constant", kwargs!(py, "value" => v)),
            Signal::Sine { amplitude, omega, phase, offset } => ("sine", kwargs!(py, "amplitude" => amplitude, "omega" => omega, "phase" => phase, "offset" => offset)),
            Signal::Step { time, before, after } => ("step", kwargs!(py, "time" => time, "after" => after, "before" => before)),
            Signal::Sum(parts) => ("sum", kwargs!(py, "parts" => parts.iter().map(|p| PySignal { inner: p.clone() }).collect::<Vec<_>>())),
            Signal::Scaled(..) => return Err(value_error("signal", "a scaled signal has no Python constructor")),
        };
        reduce(&slf.get_type().getattr(name)?, &args, None)
    }
    fn __eq__(slf: &Bound<'_, Self>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        equal(slf.as_any(), other)
    }
    fn __repr__(&self) -> String {
        format!("Signal({:?})", self.inner)
    }
}

/// Timing, tracked states and divergence bounds of a run.
#[pyclass(name = "Settings", module = "adaptfuzz._core", frozen, from_py_object)]
#[derive(Clone)]
pub struct PySettings {
    pub inner: Settings,
}

#[pymethods]
impl PySettings {
    #[new]
    #[pyo3(signature = (*, ts, t_end, tracked, substeps = 1, bounds = None, mode = "sampled".to_string(), theta_every = 1, wrap = None, log_every = 1),
           text_signature = "(*, ts, t_end, tracked, substeps=1, bounds=None, mode='sampled', theta_every=1, wrap=None, log_every=1)")]
    #[allow(clippy::too_many_arguments)]
    fn new(#[pyo3(from_py_with = real)] ts: f64, #[pyo3(from_py_with = real)] t_end: f64, #[pyo3(from_py_with = counts)] tracked: Vec<usize>, #[pyo3(from_py_with = count)] substeps: usize, #[pyo3(from_py_with = opt_pairs)] bounds: Option<Vec<(usize, f64)>>, #[pyo3(from_py_with = text)] mode: String, #[pyo3(from_py_with = count)] theta_every: usize, #[pyo3(from_py_with = opt_counts)] wrap: Option<Vec<usize>>, #[pyo3(from_py_with = count)] log_every: usize) -> PyResult<Self> {
        let mut s = Settings::new(ts, substeps, t_end, tracked).map_err(err)?;
        s.wrap = wrap.unwrap_or_default();
        s.mode = match mode.as_str() {
            "sampled" => TimeMode::SampledData,
            "continuous" => TimeMode::Continuous,
            other => return Err(value_error("mode", format!("must be \"sampled\" or \"continuous\", got {other:?}"))),
        };
        if theta_every == 0 {
            return Err(value_error("theta_every", "must be >= 1, got 0"));
        }
        s.theta_every = theta_every;
        if log_every == 0 {
            return Err(value_error("log_every", "must be >= 1, got 0"));
        }
        s.log_every = log_every;
        if let Some(b) = bounds {
            if let Some((i, v)) = b.iter().find(|(_, v)| v.is_nan() || *v <= 0.0) {
                return Err(value_error("bounds", format!("bound of state {i} must be > 0, got {v}")));
            }
            s.bounds = b;
        }
        Ok(Self { inner: s })
    }
    #[getter]
    fn ts(&self) -> f64 {
        self.inner.ts
    }
    #[getter]
    fn t_end(&self) -> f64 {
        self.inner.t_end
    }
    #[getter]
    fn substeps(&self) -> usize {
        self.inner.substeps
    }
    #[getter]
    fn tracked(&self) -> Vec<usize> {
        self.inner.tracked.clone()
    }
    #[getter]
    fn bounds(&self) -> Vec<(usize, f64)> {
        self.inner.bounds.clone()
    }
    #[getter]
    fn mode(&self) -> &'static str {
        match self.inner.mode {
            TimeMode::SampledData => "sampled",
            TimeMode::Continuous => "continuous",
        }
    }
    /// Tracked positions whose error is an angle wrapped into (-pi, pi].
    #[getter]
    fn wrap(&self) -> Vec<usize> {
        self.inner.wrap.clone()
    }
    #[getter]
    fn theta_every(&self) -> usize {
        self.inner.theta_every
    }
    #[getter]
    fn log_every(&self) -> usize {
        self.inner.log_every
    }
    #[getter]
    fn n_steps(&self) -> usize {
        self.inner.n_steps()
    }
    /// Rows of the logs (every `log_every`-th control instant and the last).
    #[getter]
    fn log_rows(&self) -> usize {
        self.inner.log_rows()
    }
    /// Bytes of a run's logs for `nx` plant states, `n_theta` consequents and a regressor of
    /// `n_psi` values (8 bytes a value; Theta-hat every `theta_every` rows).
    #[pyo3(signature = (nx, n_theta, n_psi = 0))]
    fn log_bytes(&self, #[pyo3(from_py_with = count)] nx: usize, #[pyo3(from_py_with = count)] n_theta: usize, #[pyo3(from_py_with = count)] n_psi: usize) -> u128 {
        self.inner.log_bytes(nx, n_theta, n_psi).unwrap_or(u128::MAX)
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let s = slf.get();
        let args = kwargs!(slf.py(), "ts" => s.ts(), "t_end" => s.t_end(), "tracked" => s.tracked(), "substeps" => s.substeps(), "bounds" => s.bounds(),
            "mode" => s.mode(), "theta_every" => s.theta_every(), "wrap" => s.wrap(), "log_every" => s.log_every());
        reduce(slf.get_type().as_any(), &args, None)
    }
    fn __eq__(slf: &Bound<'_, Self>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        equal(slf.as_any(), other)
    }
}

/// Measurement noise (std per state) and quantisation (step per state), seeded. `measure(x)`
/// applies them to one sample, as the loop does once per control period.
#[pyclass(name = "Sensor", module = "adaptfuzz._core", frozen, from_py_object)]
pub struct PySensor {
    pub inner: Sensor,
    /// The noise generator of `measure` and the number of measurements it has drawn for (a
    /// clone starts at the seed; a copy or a pickle replays the draws, see `__setstate__`).
    noise: Mutex<(SensorNoise, u64)>,
}

impl Clone for PySensor {
    fn clone(&self) -> Self {
        Self { noise: Mutex::new((self.inner.generator(), 0)), inner: self.inner.clone() }
    }
}

impl PySensor {
    fn noise(&self) -> std::sync::MutexGuard<'_, (SensorNoise, u64)> {
        self.noise.lock().unwrap_or_else(|p| p.into_inner())
    }
}

/// The most measurements a pickled sensor's state may replay (a day of 1 kHz measurement).
const MAX_MEASUREMENTS: u64 = 100_000_000;

#[pymethods]
impl PySensor {
    #[new]
    #[pyo3(signature = (*, noise_std = None, quantum = None, seed = 0))]
    fn new(#[pyo3(from_py_with = opt_reals)] noise_std: Option<Vec<f64>>, #[pyo3(from_py_with = opt_reals)] quantum: Option<Vec<f64>>, #[pyo3(from_py_with = seed)] seed: u64) -> PyResult<Self> {
        let inner = Sensor::new(noise_std.unwrap_or_default(), quantum.unwrap_or_default(), seed).map_err(err)?;
        Ok(Self { noise: Mutex::new((inner.generator(), 0)), inner })
    }
    /// One measurement of the state `x`: quantise(x + noise), the noise drawn from this sensor's
    /// generator in the loop's order (the n-th call gives the n-th control period's sample).
    fn measure<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let x = vec1(x, "x")?;
        for (name, v) in [("noise_std", &self.inner.noise_std), ("quantum", &self.inner.quantum)] {
            if !v.is_empty() && v.len() != x.len() {
                return Err(value_error("x", format!("must have one value per {name} entry ({}), got {}", v.len(), x.len())));
            }
        }
        let mut noise = vec![0.0; x.len()];
        let mut gen = self.noise();
        self.inner.sample_noise(&mut gen.0, &mut noise);
        gen.1 += 1;
        drop(gen);
        Ok(array1(py, x.iter().zip(&noise).enumerate().map(|(i, (v, w))| self.inner.quantise(v + w, i)).collect()))
    }
    /// The noise generator back to its seed.
    fn reset(&self) {
        *self.noise() = (self.inner.generator(), 0);
    }
    /// The number of measurements taken since the seed (the noise generator's position).
    #[getter]
    fn measurements(&self) -> u64 {
        self.noise().1
    }
    #[getter]
    fn noise_std(&self) -> Vec<f64> {
        self.inner.noise_std.clone()
    }
    #[getter]
    fn quantum(&self) -> Vec<f64> {
        self.inner.quantum.clone()
    }
    #[getter]
    fn seed(&self) -> u64 {
        self.inner.seed
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let s = slf.get();
        let state = kwargs!(slf.py(), "measurements" => s.measurements());
        reduce(slf.get_type().as_any(), &kwargs!(slf.py(), "noise_std" => s.noise_std(), "quantum" => s.quantum(), "seed" => s.seed()), Some(state.into_any()))
    }
    /// Restore the generator's position saved by `__reduce__`: the noise of that many
    /// measurements drawn again from the seed (the generator's state is not readable, its
    /// sequence is), so that a copy measures on exactly as the original.
    fn __setstate__(&self, state: &Bound<'_, PyDict>) -> PyResult<()> {
        let n = match state.get_item("measurements")? {
            Some(v) => seed(&v).map_err(|_| value_error("measurements", "must be a whole number >= 0"))?,
            None => return Err(value_error("state", "must hold \"measurements\"")),
        };
        if n > MAX_MEASUREMENTS {
            return Err(value_error("measurements", format!("{n} measurements to replay are over the budget of {MAX_MEASUREMENTS}")));
        }
        let mut gen = self.inner.generator();
        if !self.inner.noise_std.is_empty() {
            let mut scratch = vec![0.0; self.inner.noise_std.len()];
            for _ in 0..n {
                self.inner.sample_noise(&mut gen, &mut scratch);
            }
        }
        *self.noise() = (gen, n);
        Ok(())
    }
    fn __eq__(slf: &Bound<'_, Self>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        equal(slf.as_any(), other)
    }
}

/// Actuator: transport delay (control periods), rate limit (units/s), saturation (|u| bound).
/// `apply(u, ts=...)` passes one command through them, as the loop does once per control period.
#[pyclass(name = "Actuator", module = "adaptfuzz._core", frozen, from_py_object)]
pub struct PyActuator {
    pub inner: Actuator,
    /// The memory of `apply` (a copy starts at rest).
    state: Mutex<ActuatorState>,
}

impl Clone for PyActuator {
    fn clone(&self) -> Self {
        Self { state: Mutex::new(self.inner.rest()), inner: self.inner.clone() }
    }
}

#[pymethods]
impl PyActuator {
    #[new]
    #[pyo3(signature = (*, saturation = f64::INFINITY, rate_limit = f64::INFINITY, delay = 0))]
    fn new(#[pyo3(from_py_with = real)] saturation: f64, #[pyo3(from_py_with = real)] rate_limit: f64, #[pyo3(from_py_with = count)] delay: usize) -> PyResult<Self> {
        let inner = Actuator::new(saturation, rate_limit, delay).map_err(err)?;
        Ok(Self { state: Mutex::new(inner.rest()), inner })
    }
    /// One control period: the command `u` through the delay line, the rate limit over `ts`
    /// (needed only when the rate is limited) and the saturation; returns the applied input.
    #[pyo3(signature = (u, *, ts = None))]
    fn apply(&self, #[pyo3(from_py_with = real)] u: f64, #[pyo3(from_py_with = opt_real)] ts: Option<f64>) -> PyResult<f64> {
        let ts = match ts {
            Some(v) if v.is_finite() && v > 0.0 => v,
            Some(v) => return Err(value_error("ts", format!("must be > 0, got {v}"))),
            None if self.inner.rate_limit.is_finite() => return Err(value_error("ts", "needed: the actuator has a rate limit")),
            None => 1.0,
        };
        if !u.is_finite() {
            return Err(value_error("u", format!("must be finite, got {u}")));
        }
        Ok(self.inner.apply(&mut self.state.lock().unwrap_or_else(|p| p.into_inner()), u, ts))
    }
    /// Back to rest: an empty delay line and u = 0.
    fn reset(&self) {
        *self.state.lock().unwrap_or_else(|p| p.into_inner()) = self.inner.rest();
    }
    #[getter]
    fn saturation(&self) -> f64 {
        self.inner.saturation
    }
    #[getter]
    fn rate_limit(&self) -> f64 {
        self.inner.rate_limit
    }
    #[getter]
    fn delay(&self) -> usize {
        self.inner.delay
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let a = slf.get();
        let state = a.state.lock().unwrap_or_else(|p| p.into_inner()).to_vec();
        let state = kwargs!(slf.py(), "memory" => state);
        reduce(slf.get_type().as_any(), &kwargs!(slf.py(), "saturation" => a.saturation(), "rate_limit" => a.rate_limit(), "delay" => a.delay()), Some(state.into_any()))
    }
    /// Restore the memory saved by `__reduce__` (the delay line, the period count, the last
    /// applied input), so that a copy applies on exactly as the original.
    fn __setstate__(&self, state: &Bound<'_, PyDict>) -> PyResult<()> {
        let memory = match state.get_item("memory")? {
            Some(v) => vec1(&v, "memory")?,
            None => return Err(value_error("state", "must hold \"memory\"")),
        };
        *self.state.lock().unwrap_or_else(|p| p.into_inner()) = ActuatorState::from_slice(&self.inner, &memory).map_err(err)?;
        Ok(())
    }
    fn __eq__(slf: &Bound<'_, Self>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        equal(slf.as_any(), other)
    }
}

/// One run's inputs, copied out of the Python objects (the controller cloned, so that the Python
/// object keeps its Theta-hat(0)), with the slot in which a Python plant leaves its exception.
#[allow(clippy::too_many_arguments)]
fn job(
    plant: &PyPlant,
    controller: &PyController,
    reference: PySignal,
    x0: &Bound<'_, PyAny>,
    settings: PySettings,
    disturbance: Option<PySignal>,
    sensor: Option<PySensor>,
    actuator: Option<PyActuator>,
) -> PyResult<(Job, Option<Failure>)> {
    let (run_plant, failure) = plant.for_run();
    let job = Job {
        plant: run_plant,
        controller: controller.clone_inner(),
        reference: reference.inner,
        disturbance: disturbance.map(|d| d.inner).unwrap_or(Signal::Constant(0.0)),
        x0: vec1(x0, "x0")?,
        settings: settings.inner,
        sensor: sensor.map(|s| s.inner).unwrap_or_default(),
        actuator: actuator.map(|a| a.inner).unwrap_or_default(),
    };
    Ok((job, failure))
}

/// The logs of a run as a dict of named arrays plus "status", "diverged_at", "reason" and the
/// final Theta-hat ("theta_final").
fn result_dict<'py>(py: Python<'py>, logs: Logs, status: Status, theta_final: &[f64]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let rows = logs.rows;
    d.set_item("t", array1(py, logs.t))?;
    d.set_item("x", array2(py, logs.x, rows, logs.nx)?)?;
    d.set_item("x_ref", array2(py, logs.x_ref, rows, logs.n)?)?;
    d.set_item("e", array2(py, logs.e, rows, logs.n)?)?;
    d.set_item("u_cmd", array1(py, logs.u_cmd))?;
    d.set_item("u", array1(py, logs.u))?;
    let th_rows = logs.theta_t.len();
    d.set_item("theta", array2(py, logs.theta, th_rows, logs.n_theta)?)?;
    d.set_item("theta_t", array1(py, logs.theta_t))?;
    d.set_item("E1", array1(py, logs.e1))?;
    d.set_item("V", array1(py, logs.v))?;
    d.set_item("regressor", array2(py, logs.regressor, if logs.n_psi > 0 { rows } else { 0 }, logs.n_psi)?)?;
    d.set_item("theta_final", array1(py, theta_final.to_vec()))?;
    set_status(&d, status)?;
    Ok(d)
}

/// A run's `status` ("ok" or "diverged"), `diverged_at` (None when it held) and `reason`.
fn set_status(d: &Bound<'_, PyDict>, status: Status) -> PyResult<()> {
    match status {
        Status::Ok => {
            d.set_item("status", "ok")?;
            d.set_item("diverged_at", d.py().None())?;
            d.set_item("reason", "")
        }
        Status::Diverged { t, reason } => {
            d.set_item("status", "diverged")?;
            d.set_item("diverged_at", t)?;
            d.set_item("reason", reason)
        }
    }
}

/// Run one closed loop; the controller is copied, so `controller` keeps its Theta-hat(0).
/// Returns a dict of named arrays (see `result_dict`). The GIL is released while the core runs.
/// An exception raised by a Python plant is raised here as it was, with its traceback.
#[pyfunction]
#[pyo3(signature = (*, plant, controller, reference, x0, settings, disturbance = None, sensor = None, actuator = None))]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = instance)] plant: Bound<'py, PyPlant>,
    #[pyo3(from_py_with = instance)] controller: Bound<'py, PyController>,
    #[pyo3(from_py_with = copy_of)] reference: PySignal,
    x0: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = copy_of)] settings: PySettings,
    #[pyo3(from_py_with = opt_copy_of)] disturbance: Option<PySignal>,
    #[pyo3(from_py_with = opt_copy_of)] sensor: Option<PySensor>,
    #[pyo3(from_py_with = opt_copy_of)] actuator: Option<PyActuator>,
) -> PyResult<Bound<'py, PyDict>> {
    let (mut j, failure) = job(plant.get(), &controller.borrow(), reference, x0, settings, disturbance, sensor, actuator)?;
    let out = py.detach(|| sim::simulate(j.plant.as_ref(), j.controller.as_mut(), &j.reference, &j.disturbance, &j.x0, &j.settings, &j.sensor, &j.actuator));
    if let Some(e) = take_failure(&failure) {
        return Err(e);
    }
    let (logs, status) = out.map_err(err)?;
    result_dict(py, logs, status, j.controller.params())
}

/// Run many closed loops in parallel (rayon, GIL released): `runs` is a list of dicts with the
/// keyword arguments of `simulate`. Returns the result dicts in the order of `runs`; a run whose
/// inputs the core rejects raises, naming the run's index; so does, as it was, the exception of
/// a Python plant (the first run's in the order of `runs`).
///
/// With `windows`, one `(steady_from, settling_band)` per run, each run's dict holds only its
/// `status`, `diverged_at`, `reason` and `metrics` (the list of the core's metrics, in the
/// order of `adaptfuzz.metrics.KEYS`), computed in the core: no log reaches Python. With
/// `windows` and `logs`, each dict holds the logs as well, the metrics still computed in the
/// core's threads; with `thin` > 1 as well, from the full logs, which are then thinned to every
/// `thin`-th row and the last. With `lanes`, runs of one shape are stepped together in SIMD lanes
/// (the core's ensemble), each bit-identical to the same run alone.
#[pyfunction]
#[pyo3(signature = (runs, windows = None, logs = false, thin = 1, lanes = false))]
fn simulate_batch<'py>(py: Python<'py>, runs: Vec<Bound<'py, PyDict>>, windows: Option<Vec<(f64, f64)>>, logs: bool, thin: usize, lanes: bool) -> PyResult<Vec<Bound<'py, PyDict>>> {
    if thin == 0 {
        return Err(value_error("thin", "must be >= 1, got 0"));
    }
    if let Some(w) = &windows {
        if w.len() != runs.len() {
            return Err(value_error("windows", format!("must have one window per run, got {} for {} runs", w.len(), runs.len())));
        }
    }
    let mut jobs = Vec::with_capacity(runs.len());
    let mut failures = Vec::with_capacity(runs.len());
    for (i, r) in runs.iter().enumerate() {
        let get = |k: &str| r.get_item(k);
        let need = |k: &str| -> PyResult<Bound<'py, PyAny>> {
            get(k)?.ok_or_else(|| value_error(&format!("runs[{i}]"), format!("missing key {k:?}")))
        };
        let opt = |k: &str| -> PyResult<Option<Bound<'py, PyAny>>> { Ok(get(k)?.filter(|v| !v.is_none())) };
        let plant = need("plant")?;
        let controller = need("controller")?;
        let plant: PyRef<'py, PyPlant> = plant.cast::<PyPlant>().map_err(|_| value_error(&format!("runs[{i}].plant"), "must be a Plant"))?.borrow();
        let controller: PyRef<'py, PyController> =
            controller.cast::<PyController>().map_err(|_| value_error(&format!("runs[{i}].controller"), "must be a Controller"))?.borrow();
        let (j, failure) = job(
            &plant,
            &controller,
            need("reference")?.extract()?,
            &need("x0")?,
            need("settings")?.extract()?,
            match opt("disturbance")? {
                Some(v) => Some(v.extract::<PySignal>()?),
                None => None,
            },
            match opt("sensor")? {
                Some(v) => Some(v.extract::<PySensor>()?),
                None => None,
            },
            match opt("actuator")? {
                Some(v) => Some(v.extract::<PyActuator>()?),
                None => None,
            },
        )?;
        jobs.push(j);
        failures.push(failure);
    }
    let windows: Option<Vec<Window>> =
        windows.map(|w| w.into_iter().map(|(steady_from, settling_band)| Window { steady_from, settling_band }).collect());
    let failed = |i: usize, e: adaptfuzz_core::Error| value_error(&format!("runs[{i}].{}", e.field), e.message);
    if let (Some(w), false) = (&windows, logs) {
        let outs = py.detach(|| sim::simulate_batch_metrics(&mut jobs, w, lanes));
        if let Some(e) = failures.iter().find_map(take_failure) {
            return Err(e);
        }
        let mut dicts = Vec::with_capacity(outs.len());
        for (i, out) in outs.into_iter().enumerate() {
            let (m, status) = out.map_err(|e| failed(i, e))?;
            let d = PyDict::new(py);
            d.set_item("metrics", m.to_vec())?;
            set_status(&d, status)?;
            dicts.push(d);
        }
        return Ok(dicts);
    }
    let outs: Vec<_> = py.detach(|| match &windows {
        Some(w) if thin > 1 => sim::simulate_batch_thinned(&mut jobs, w, thin, lanes).into_iter().map(|r| r.map(|(l, s, m)| (l, s, Some(m)))).collect(),
        Some(w) => sim::simulate_batch_with_metrics(&mut jobs, w, lanes).into_iter().map(|r| r.map(|(l, s, m)| (l, s, Some(m)))).collect(),
        None => sim::simulate_batch(&mut jobs, lanes).into_iter().map(|r| r.map(|(l, s)| (l, s, None))).collect(),
    });
    if let Some(e) = failures.iter().find_map(take_failure) {
        return Err(e);
    }
    let mut dicts = Vec::with_capacity(outs.len());
    for (i, (out, j)) in outs.into_iter().zip(&jobs).enumerate() {
        let (run_logs, status, m) = out.map_err(|e| failed(i, e))?;
        let d = result_dict(py, run_logs, status, j.controller.params())?;
        if let Some(m) = m {
            d.set_item("metrics", m.to_vec())?;
        }
        dicts.push(d);
    }
    Ok(dicts)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySignal>()?;
    m.add_class::<PySettings>()?;
    m.add_class::<PySensor>()?;
    m.add_class::<PyActuator>()?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_batch, m)?)?;
    Ok(())
}
