//! The closed loop: measure -> controller -> actuator -> plant, with logs preallocated before the
//! first step and a status that says whether and when the run diverged.
//!
//! Two time modes share the loop. Sampled-data (default): every control period Ts the controller
//! steps once (Algorithm 1) and u is held (zero-order hold) while the plant is integrated by
//! `substeps` fixed RK4 steps of h = Ts / substeps. Continuous: the controller and its adaptation
//! law are evaluated at every RK4 stage and Theta-hat is integrated together with the plant
//! state, so that Lyapunov arguments hold up to integration error.

use crate::control::baselines::wrap_angle;
use crate::control::{AdaptiveFuzzyController, Controller, StepInput};
use crate::error::check;
use crate::plant::{CartPole, CompanionPlant, DcMotor, Pendulum, Plant};
use crate::sim::logs::append;
use crate::sim::{Logs, Signal};
use crate::Error;
use alloc::{format, string::String, vec, vec::Vec};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;
use rand_xoshiro::rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// How the controller meets continuous time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimeMode {
    SampledData,
    Continuous,
}

/// Timing, the tracked states and divergence bounds of one run.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Control period Ts (s).
    pub ts: f64,
    /// RK4 steps per control period (h = Ts / substeps).
    pub substeps: usize,
    /// Final time (s); the run has round(t_end / Ts) control periods.
    pub t_end: f64,
    /// Plant state indices that form x_1 .. x_n of the tracking error (x_{i+1} = x_i').
    pub tracked: Vec<usize>,
    /// Positions j in `tracked` whose error e_j is an angle, wrapped into (-pi, pi] (so that an
    /// upright pole after one turn, theta = 2 pi, has zero error). Empty: none.
    pub wrap: Vec<usize>,
    /// (state index, bound): the run diverges when `|x[index]|` exceeds the bound.
    pub bounds: Vec<(usize, f64)>,
    pub mode: TimeMode,
    /// Log Theta-hat every this many logged rows (1 logs every row).
    pub theta_every: usize,
    /// Log one row every this many control periods (1 logs every period); the run's last
    /// instant (k = n_steps) is always logged. A diverged run's logs end at the last logged row
    /// before the divergence (its status gives the time).
    pub log_every: usize,
}

impl Settings {
    pub fn new(ts: f64, substeps: usize, t_end: f64, tracked: Vec<usize>) -> crate::Result<Self> {
        check::positive("ts", ts)?;
        check::positive("t_end", t_end)?;
        if substeps == 0 {
            return Err(Error::new("substeps", "must be >= 1, got 0"));
        }
        if tracked.is_empty() {
            return Err(Error::new("tracked", "must name at least one state"));
        }
        if ts > t_end {
            return Err(Error::new("ts", format!("the control period must not exceed t_end = {t_end}, got {ts}")));
        }
        let periods = t_end / ts;
        if periods > 1e12 {
            return Err(Error::new("t_end", format!("t_end / ts = {periods} control periods is too many")));
        }
        // the run ends at round(t_end / ts) Ts: t_end must be that instant, not a period short or past it
        if (periods.round() - periods).abs() > 1e-6 {
            return Err(Error::new("t_end", format!("must be a whole number of control periods ts = {ts}, got {t_end} ({periods} periods)")));
        }
        Ok(Settings { ts, substeps, t_end, tracked, wrap: Vec::new(), bounds: Vec::new(), mode: TimeMode::SampledData, theta_every: 1, log_every: 1 })
    }

    pub fn n_steps(&self) -> usize {
        (self.t_end / self.ts).round() as usize
    }

    /// Rows the logs hold: every `log_every`-th control instant k = 0, log_every, ... plus the
    /// last one (k = n_steps) when it is not among them.
    pub fn log_rows(&self) -> usize {
        let n = self.n_steps();
        let every = self.log_every.max(1);
        n / every + 1 + usize::from(n % every != 0)
    }

    /// Rows of the Theta-hat log: every `theta_every`-th logged row.
    pub fn theta_rows(&self) -> usize {
        self.log_rows().div_ceil(self.theta_every.max(1))
    }

    /// Bytes the logs of a run take for a plant of `nx` states, `n_theta` consequents and a
    /// regressor of `n_psi` values: 8 bytes per value of t, x, x_ref, e, u_cmd, u, E1, V and the
    /// regressor per row, and of t and Theta-hat per Theta-hat row. None when it overflows.
    pub fn log_bytes(&self, nx: usize, n_theta: usize, n_psi: usize) -> Option<u128> {
        let n = self.tracked.len() as u128;
        let per_row = 6 + nx as u128 + 2 * n + n_psi as u128;
        let rows = self.log_rows() as u128;
        let theta = self.theta_rows() as u128 * (1 + n_theta as u128);
        rows.checked_mul(per_row)?.checked_add(theta)?.checked_mul(8)
    }
}

/// Measurement effects per plant state: additive Gaussian noise and quantisation. The default
/// measures exactly (no noise, no quantisation).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Sensor {
    /// Noise standard deviation per state (empty: no noise).
    pub noise_std: Vec<f64>,
    /// Quantisation step per state, 0 for none (empty: none).
    pub quantum: Vec<f64>,
    /// Seed of the noise generator (xoshiro256++).
    pub seed: u64,
}

impl Sensor {
    pub fn new(noise_std: Vec<f64>, quantum: Vec<f64>, seed: u64) -> crate::Result<Self> {
        for (i, v) in noise_std.iter().enumerate() {
            if !(v.is_finite() && *v >= 0.0) {
                return Err(Error::new("noise_std", format!("element {i} must be >= 0, got {v}")));
            }
        }
        for (i, v) in quantum.iter().enumerate() {
            if !(v.is_finite() && *v >= 0.0) {
                return Err(Error::new("quantum", format!("element {i} must be >= 0, got {v}")));
            }
        }
        Ok(Sensor { noise_std, quantum, seed })
    }

    /// The noise generator at its seed, for [`Sensor::sample_noise`].
    pub fn generator(&self) -> SensorNoise {
        SensorNoise(Noise { rng: Xoshiro256PlusPlus::seed_from_u64(self.seed), spare: None })
    }

    /// One control period's noise sample per state into `out` (0 where a state has no noise).
    #[inline]
    pub fn sample_noise(&self, gen: &mut SensorNoise, out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate() {
            let s = self.noise_std.get(i).copied().unwrap_or(0.0);
            *o = if s > 0.0 { s * gen.0.normal() } else { 0.0 };
        }
    }

    /// The measurement of state `i` whose noisy value is `v`: quantised when a step is set.
    #[inline]
    pub fn quantise(&self, v: f64, i: usize) -> f64 {
        measure(self, true, v, i)
    }
}

/// A sensor's seeded noise generator (xoshiro256++, standard normal by Box-Muller).
#[derive(Clone, Debug)]
pub struct SensorNoise(Noise);

/// Actuator effects, applied to the controller's command in this order: transport delay (whole
/// control periods; 0 is output before the first command arrives), rate limit
/// (|u_k - u_{k-1}| <= rate_limit Ts, from u = 0 at rest), saturation (|u| <= saturation).
#[derive(Clone, Debug, PartialEq)]
pub struct Actuator {
    pub saturation: f64,
    pub rate_limit: f64,
    pub delay: usize,
}

impl Default for Actuator {
    fn default() -> Self {
        Actuator { saturation: f64::INFINITY, rate_limit: f64::INFINITY, delay: 0 }
    }
}

impl Actuator {
    pub fn new(saturation: f64, rate_limit: f64, delay: usize) -> crate::Result<Self> {
        if !(saturation > 0.0) {
            return Err(Error::new("saturation", format!("must be > 0, got {saturation}")));
        }
        if !(rate_limit > 0.0) {
            return Err(Error::new("rate_limit", format!("must be > 0, got {rate_limit}")));
        }
        if delay > MAX_DELAY {
            return Err(Error::new("delay", format!("a delay line of {delay} control periods would take {:.0} MB, over the budget of {MAX_DELAY} periods ({} MB)",
                (delay as f64 + 1.0) * 8e-6, (MAX_DELAY + 1) * 8 / 1_000_000)));
        }
        Ok(Actuator { saturation, rate_limit, delay })
    }

    /// The actuator at rest (no command yet, u = 0), for [`Actuator::apply`].
    pub fn rest(&self) -> ActuatorState {
        ActuatorState { line: vec![0.0; self.delay + 1], k: 0, u_prev: 0.0 }
    }

    /// One control period: the command `u_cmd` through the delay line, the rate limit over `ts`
    /// and the saturation; returns the input applied over the period.
    #[inline(always)]
    pub fn apply(&self, state: &mut ActuatorState, u_cmd: f64, ts: f64) -> f64 {
        let (d, k) = (self.delay, state.k);
        let delayed = if d == 0 {
            u_cmd
        } else {
            let slot = k % (d + 1);
            let out = if k >= d { state.line[(k - d) % (d + 1)] } else { 0.0 };
            state.line[slot] = u_cmd;
            if k >= d { out } else { 0.0 }
        };
        let step = self.rate_limit * ts;
        let limited = clamp(delayed, state.u_prev - step, state.u_prev + step);
        let u = clamp(limited, -self.saturation, self.saturation);
        state.k = k + 1;
        state.u_prev = u;
        u
    }
}

/// `x` clamped to [lo, hi] as `f64::clamp` does it (the same comparisons, so the same bits, a
/// NaN kept), for bounds known to be ordered: without its check of them, which keeps it inline.
#[inline(always)]
fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    let x = if x < lo { lo } else { x };
    if x > hi {
        hi
    } else {
        x
    }
}

/// The longest transport delay an actuator takes, in control periods: its delay line is sized
/// when the actuator is built (8 bytes a period), so a larger one is refused before any allocation.
pub const MAX_DELAY: usize = 10_000_000;

/// An actuator's memory between control periods: the delay line, the period count and the last
/// applied input (the rate limit's reference).
#[derive(Clone, Debug, PartialEq)]
pub struct ActuatorState {
    line: Vec<f64>,
    k: usize,
    u_prev: f64,
}

impl ActuatorState {
    /// The memory as numbers, for a copy or a pickle: the delay line, then the period count and
    /// the last applied input.
    pub fn to_vec(&self) -> Vec<f64> {
        let mut v = self.line.clone();
        v.extend([self.k as f64, self.u_prev]);
        v
    }
    /// The memory of `actuator` from [`to_vec`](ActuatorState::to_vec)'s numbers.
    pub fn from_slice(actuator: &Actuator, v: &[f64]) -> crate::Result<Self> {
        let d = actuator.delay + 1;
        if v.len() != d + 2 {
            return Err(Error::new("state", format!("must have {} values (a delay line of {d}, the period count, the last input), got {}", d + 2, v.len())));
        }
        let k = v[d];
        if !(k >= 0.0 && k.fract() == 0.0 && k < 9.0e15) {
            return Err(Error::new("state", format!("the period count must be a whole number >= 0, got {k}")));
        }
        Ok(ActuatorState { line: v[..d].to_vec(), k: k as usize, u_prev: v[d + 1] })
    }
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    Ok,
    /// The state left its bounds or stopped being finite at time `t`.
    Diverged { t: f64, reason: String },
}

/// Why a state `z` (plant state, then Theta-hat in the continuous mode) ends its run after a
/// period: a value that is not finite, or a state past its bound; None while the run is sound.
/// One pass over the state and the bounds; the reason is formatted only on failure.
#[inline(always)]
pub(crate) fn unsound(z: &[f64], nx: usize, bounds: &[(usize, f64)]) -> Option<String> {
    let mut sound = true;
    for v in z {
        sound &= v.is_finite();
    }
    for &(i, b) in bounds {
        sound &= z[i].abs() <= b;
    }
    if sound {
        return None;
    }
    if let Some(i) = z.iter().position(|v| !v.is_finite()) {
        Some(if i < nx { format!("state {i} is not finite") } else { format!("theta[{}] is not finite", i - nx) })
    } else {
        settings_bound(z, bounds)
    }
}

#[cold]
fn settings_bound(z: &[f64], bounds: &[(usize, f64)]) -> Option<String> {
    bounds.iter().find(|&&(i, b)| z[i].abs() > b).map(|&(i, b)| format!("|x[{i}]| = {:.6} exceeds its bound {b:.6}", z[i].abs()))
}

#[derive(Clone, Debug)]
struct Noise {
    rng: Xoshiro256PlusPlus,
    spare: Option<f64>,
}

impl Noise {
    /// Standard normal by the Box-Muller transform (both values used).
    fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let u1 = ((self.rng.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64);
        let u2 = (self.rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        let r = (-2.0 * u1.ln()).sqrt();
        let a = 2.0 * core::f64::consts::PI * u2;
        self.spare = Some(r * a.sin());
        r * a.cos()
    }
}

/// The checks of a run before its first step (the lengths and indices of the settings, sensor
/// and actuator against the plant, the time mode against the controller): what [`simulate`]
/// refuses, as it refuses it.
pub(crate) fn check_run(plant: &dyn Plant, controller: &dyn Controller, x0: &[f64], settings: &Settings, sensor: &Sensor, actuator: &Actuator) -> crate::Result<()> {
    let nx = plant.dim();
    let n = settings.tracked.len();
    check::len("x0", x0, nx)?;
    check::all_finite("x0", x0)?;
    if let Some(&i) = settings.tracked.iter().find(|&&i| i >= nx) {
        return Err(Error::new("tracked", format!("state index {i} is out of range for a plant of dimension {nx}")));
    }
    if let Some(order) = controller.order().filter(|&o| o != n) {
        return Err(Error::new("tracked", format!("{n} tracked states, but the controller is of order {order} (one tracked state per error)")));
    }
    if let Some(&j) = settings.wrap.iter().find(|&&j| j >= n) {
        return Err(Error::new("wrap", format!("tracked position {j} is out of range for {n} tracked states")));
    }
    if let Some(&(i, _)) = settings.bounds.iter().find(|(i, _)| *i >= nx) {
        return Err(Error::new("bounds", format!("state index {i} is out of range for a plant of dimension {nx}")));
    }
    for (name, v) in [("noise_std", &sensor.noise_std), ("quantum", &sensor.quantum)] {
        if !v.is_empty() && v.len() != nx {
            return Err(Error::new(name, format!("must have one value per plant state ({nx}), got {}", v.len())));
        }
    }
    if settings.mode == TimeMode::Continuous && (actuator.delay > 0 || actuator.rate_limit.is_finite()) {
        return Err(Error::new("mode", "continuous mode takes neither a transport delay nor a rate limit (they are sampled-data effects)"));
    }
    if settings.mode == TimeMode::Continuous {
        controller.check_continuous()?;
    }
    Ok(())
}

/// Run one closed-loop experiment from `x0`. The controller is advanced in place (its final
/// Theta-hat stays in it). Errors are configuration mismatches found before the first step.
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    plant: &dyn Plant,
    controller: &mut dyn Controller,
    reference: &Signal,
    disturbance: &Signal,
    x0: &[f64],
    settings: &Settings,
    sensor: &Sensor,
    actuator: &Actuator,
) -> crate::Result<(Logs, Status)> {
    check_run(plant, controller, x0, settings, sensor, actuator)?;
    // the core's models run through a loop compiled for each (the derivative inlined into the
    // RK4 stages), any other plant through its trait object
    // the adaptive FLS controller, too, is compiled into the loop; any other through its trait object
    if let Some(c) = controller.as_any_mut().and_then(|a| a.downcast_mut::<AdaptiveFuzzyController>()) {
        return with_plant(plant, Run { controller: c, reference, disturbance, x0, settings, sensor, actuator });
    }
    with_plant(plant, Run { controller, reference, disturbance, x0, settings, sensor, actuator })
}

/// [`run`] compiled for the plant's type when it is a core model, else through the trait object.
fn with_plant<C: Controller + ?Sized>(plant: &dyn Plant, job: Run<'_, C>) -> crate::Result<(Logs, Status)> {
    macro_rules! run_as {
        ($($model:ty),*) => {{
            $(if let Some(p) = plant.as_any().and_then(|a| a.downcast_ref::<$model>()) {
                return run(p, job);
            })*
            run(plant, job)
        }};
    }
    run_as!(Pendulum, CartPole, DcMotor, CompanionPlant)
}

/// Everything of a validated run but its plant: the arguments of [`simulate`].
struct Run<'a, C: ?Sized> {
    controller: &'a mut C,
    reference: &'a Signal,
    disturbance: &'a Signal,
    x0: &'a [f64],
    settings: &'a Settings,
    sensor: &'a Sensor,
    actuator: &'a Actuator,
}

/// The closed loop of [`simulate`] for a plant of type `P`.
fn run<P: Plant + ?Sized, C: Controller + ?Sized>(plant: &P, job: Run<'_, C>) -> crate::Result<(Logs, Status)> {
    let Run { controller, reference, disturbance, x0, settings, sensor, actuator } = job;
    let nx = plant.dim();
    let n = settings.tracked.len();
    let np = controller.params().len();
    let continuous = settings.mode == TimeMode::Continuous;
    let theta_every = settings.theta_every.max(1);
    let n_psi = controller.regressor().len();

    let n_steps = settings.n_steps();
    let log_every = settings.log_every.max(1);
    let mut logs = Logs::reserve(settings, nx, n, np, n_psi)?;

    // Scratch, allocated once: the integrated state z = [x, theta (continuous mode)].
    let nz = if continuous { nx + np } else { nx };
    let mut z = vec![0.0; nz];
    z[..nx].copy_from_slice(x0);
    if continuous {
        z[nx..].copy_from_slice(controller.params());
    }
    let mut k1 = vec![0.0; nz];
    let mut k2 = vec![0.0; nz];
    let mut k3 = vec![0.0; nz];
    let mut k4 = vec![0.0; nz];
    let mut zs = vec![0.0; nz];
    let mut obs = Observer::new(sensor, reference, settings, nx);
    let mut line = actuator.rest();
    let mut noise = sensor.generator();
    let has_noise = sensor.noise_std.iter().any(|&s| s > 0.0);

    let ts = settings.ts;
    let h = ts / settings.substeps as f64;
    let h6 = h / 6.0;
    let mut status = Status::Ok;
    // periods until the next logged row, and logged rows until the next Theta-hat row (counters
    // rather than a remainder per period)
    let (mut to_log, mut to_theta) = (0usize, 0usize);
    // (time, value) of the disturbance at the last RK4 stage, reused when the next stage falls on
    // the same instant to the bit (t_k + Ts and (k + 1) Ts often do): a signal is a function of t
    let mut d_end = (f64::NAN, 0.0);

    for k in 0..=n_steps {
        let t = k as f64 * ts;
        if has_noise {
            sensor.sample_noise(&mut noise, &mut obs.noise);
        }
        // row k is logged when k is a multiple of log_every, and at the end; Theta-hat as used at
        // t_k (before this period's update) on every theta_every-th logged row
        let logged = to_log == 0 || k == n_steps;
        to_log = if to_log == 0 { log_every - 1 } else { to_log - 1 };
        if logged {
            if to_theta == 0 {
                logs.theta_t.push(t);
                append(&mut logs.theta, controller.params());
            }
            to_theta = if to_theta == 0 { theta_every - 1 } else { to_theta - 1 };
        }
        let (u_cmd, u) = if continuous {
            // u at the sample instant is the first stage's; the stage closure updates monitors.
            match stage(&mut obs, t, &z, &mut k1, controller, plant, disturbance, actuator.saturation) {
                Ok(u) => (u, u),
                Err(err) => {
                    status = Status::Diverged { t, reason: format!("controller: {err}") };
                    break;
                }
            }
        } else {
            obs.observe(t, &z[..nx]);
            let input = StepInput { t, y: &obs.y, reference: &obs.r, e: &obs.e };
            let u_cmd = match controller.step(&input, ts) {
                Ok(u) if u.is_finite() => u,
                Ok(u) => {
                    status = Status::Diverged { t, reason: format!("controller output is {u}") };
                    break;
                }
                Err(err) => {
                    status = Status::Diverged { t, reason: format!("controller: {err}") };
                    break;
                }
            };
            // actuator: delay line, rate limit, saturation
            (u_cmd, actuator.apply(&mut line, u_cmd, ts))
        };

        // log row k (true state, reference, true error)
        if logged {
            logs.push_row(t, &z[..nx], &obs.r, settings, u_cmd, u, controller.e1(), controller.lyapunov(), controller.regressor());
        }
        if k == n_steps {
            break;
        }


        // integrate over [t_k, t_k+1), unless the plant advances itself over the period
        let mut failed: Option<String> = None;
        // d(t_k): the first RK4 stage's, or the held value of a plant that advances itself
        let d_k = if continuous {
            0.0
        } else if t.to_bits() == d_end.0.to_bits() {
            d_end.1
        } else {
            disturbance.value(t)
        };
        let advanced = !continuous && plant.advance(t, &mut z, u, d_k, ts);
        for s in 0..if advanced { 0 } else { settings.substeps } {
            let t0 = t + s as f64 * h;
            if continuous {
                let res = (|| -> crate::Result<()> {
                    if s > 0 {
                        stage(&mut obs, t0, &z, &mut k1, controller, plant, disturbance, actuator.saturation)?;
                    }
                    axpy(&mut zs, &z, 0.5 * h, &k1);
                    stage(&mut obs, t0 + 0.5 * h, &zs, &mut k2, controller, plant, disturbance, actuator.saturation)?;
                    axpy(&mut zs, &z, 0.5 * h, &k2);
                    stage(&mut obs, t0 + 0.5 * h, &zs, &mut k3, controller, plant, disturbance, actuator.saturation)?;
                    axpy(&mut zs, &z, h, &k3);
                    stage(&mut obs, t0 + h, &zs, &mut k4, controller, plant, disturbance, actuator.saturation)?;
                    Ok(())
                })();
                if let Err(err) = res {
                    failed = Some(format!("controller: {err}"));
                    break;
                }
            } else {
                let d0 = if s == 0 {
                    d_k
                } else if t0.to_bits() == d_end.0.to_bits() {
                    d_end.1
                } else {
                    disturbance.value(t0)
                };
                if let Ok(x) = <&mut [f64; 2]>::try_from(&mut z[..]) {
                    // a two-state plant (the pendulum) on arrays of known length: the stages'
                    // values stay in registers rather than going through the heap scratch
                    let (mut zs2, [mut a, mut b, mut c, mut d]) = ([0.0; 2], [[0.0; 2]; 4]);
                    rk4_sampled(plant, t0, h, h6, u, d0, disturbance, &mut d_end, x, &mut zs2, [&mut a, &mut b, &mut c, &mut d]);
                } else {
                    rk4_sampled(plant, t0, h, h6, u, d0, disturbance, &mut d_end, &mut z, &mut zs, [&mut k1, &mut k2, &mut k3, &mut k4]);
                }
                continue;
            }
            rk4_sum(&mut z, h6, [&k1, &k2, &k3, &k4]);
            controller.constrain(&mut z[nx..]);
        }
        if continuous && failed.is_none() {
            controller.params_mut().copy_from_slice(&z[nx..]);
        }
        let t_next = (k + 1) as f64 * ts;
        if failed.is_none() {
            failed = unsound(&z, nx, &settings.bounds);
        }
        if let Some(reason) = failed {
            status = Status::Diverged { t: t_next, reason };
            break;
        }
    }
    Ok((logs, status))
}

/// Scratch of one measurement: the period's noise sample, measured state, reference and error.
pub(crate) struct Observer<'a> {
    sensor: &'a Sensor,
    reference: &'a Signal,
    tracked: &'a [usize],
    wrap: &'a [usize],
    has_quant: bool,
    pub(crate) noise: Vec<f64>,
    pub(crate) y: Vec<f64>,
    pub(crate) r: Vec<f64>,
    pub(crate) e: Vec<f64>,
}

impl<'a> Observer<'a> {
    /// The scratch of a run of `settings` with `sensor` and `reference`, for a plant of `nx` states.
    pub(crate) fn new(sensor: &'a Sensor, reference: &'a Signal, settings: &'a Settings, nx: usize) -> Self {
        let n = settings.tracked.len();
        Observer {
            sensor,
            reference,
            tracked: &settings.tracked,
            wrap: &settings.wrap,
            has_quant: sensor.quantum.iter().any(|&q| q > 0.0),
            noise: vec![0.0; nx],
            y: vec![0.0; nx],
            r: vec![0.0; n + 1],
            e: vec![0.0; n],
        }
    }

    /// Measure `x` at `t`: y = quantise(x + noise), r = x*, x*', ..., e = y[tracked] - x*.
    #[inline(always)]
    pub(crate) fn observe(&mut self, t: f64, x: &[f64]) {
        for i in 0..x.len() {
            self.y[i] = measure(self.sensor, self.has_quant, x[i] + self.noise[i], i);
        }
        self.reference.derivatives(t, &mut self.r);
        for j in 0..self.e.len() {
            self.e[j] = self.y[self.tracked[j]] - self.r[j];
        }
        for &j in self.wrap {
            self.e[j] = wrap_angle(self.e[j]);
        }
    }
}

/// The continuous-mode right-hand side at one RK4 stage: measurement (with the period's noise
/// sample), controller output and adaptation rate at the stage's Theta-hat, plant derivative.
#[inline]
#[allow(clippy::too_many_arguments)]
fn stage<P: Plant + ?Sized, C: Controller + ?Sized>(obs: &mut Observer<'_>, t: f64, z: &[f64], dz: &mut [f64], controller: &mut C, plant: &P, disturbance: &Signal, saturation: f64) -> crate::Result<f64> {
    let nx = obs.y.len();
    obs.observe(t, &z[..nx]);
    controller.params_mut().copy_from_slice(&z[nx..]);
    let input = StepInput { t, y: &obs.y, reference: &obs.r, e: &obs.e };
    let u = controller.evaluate(&input, &mut dz[nx..])?;
    let u = u.clamp(-saturation, saturation);
    plant.derivative(t, &z[..nx], u, disturbance.value(t), &mut dz[..nx]);
    Ok(u)
}

#[inline]
fn measure(sensor: &Sensor, has_quant: bool, v: f64, i: usize) -> f64 {
    if has_quant {
        let q = sensor.quantum.get(i).copied().unwrap_or(0.0);
        if q > 0.0 {
            return q * (v / q).round();
        }
    }
    v
}

/// One sampled-data RK4 step of `h` (`h6` = h / 6) from `t0` with `u` held and the disturbance at the stage
/// times (`d0` at `t0`, `d_end` left at `t0 + h` for the next step to reuse): `z` advanced in place,
/// `zs` and `k` its scratch.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn rk4_sampled<P: Plant + ?Sized>(plant: &P, t0: f64, h: f64, h6: f64, u: f64, d0: f64, disturbance: &Signal, d_end: &mut (f64, f64), z: &mut [f64], zs: &mut [f64], k: [&mut [f64]; 4]) {
    let [k1, k2, k3, k4] = k;
    plant.derivative(t0, z, u, d0, k1);
    axpy(zs, z, 0.5 * h, k1);
    // the disturbance at the midpoint stages and at the last, in one call
    let (dm, d1) = disturbance.value_pair(t0 + 0.5 * h, t0 + h);
    *d_end = (t0 + h, d1);
    plant.derivative(t0 + 0.5 * h, zs, u, dm, k2);
    axpy(zs, z, 0.5 * h, k2);
    plant.derivative(t0 + 0.5 * h, zs, u, dm, k3);
    axpy(zs, z, h, k3);
    plant.derivative(t0 + h, zs, u, d1, k4);
    rk4_sum(z, h6, [k1, k2, k3, k4]);
}

/// z += h/6 (k1 + 2 (k2 + k3) + k4), with `h6` = h / 6.
#[inline(always)]
fn rk4_sum(z: &mut [f64], h6: f64, k: [&[f64]; 4]) {
    let [k1, k2, k3, k4] = k;
    for ((((zi, &a), &b), &c), &d) in z.iter_mut().zip(k1).zip(k2).zip(k3).zip(k4) {
        *zi += h6 * (a + 2.0 * (b + c) + d);
    }
}

#[inline(always)]
fn axpy(out: &mut [f64], z: &[f64], a: f64, k: &[f64]) {
    for ((o, &zi), &ki) in out.iter_mut().zip(z).zip(k) {
        *o = zi + a * ki;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::baselines::Lqr;
    use crate::plant::CartPole;
    use alloc::vec;

    #[test]
    fn wrapped_error_and_its_validation() {
        let p = CartPole { track: f64::INFINITY, ..CartPole::default() };
        let mut c = Lqr::new(vec![0.0, 0.0], vec![], vec![], 0.0, vec![]).unwrap();
        let mut s = Settings::new(0.01, 1, 0.05, vec![2, 3]).unwrap();
        let x0 = [0.0, 0.0, 2.0 * core::f64::consts::PI + 0.01, 0.0];
        let act = Actuator::default();
        let z = Signal::Constant(0.0);
        let (logs, _) = simulate(&p, &mut c, &z, &z, &x0, &s, &Sensor::default(), &act).unwrap();
        assert!((logs.e[0] - x0[2]).abs() < 1e-15);
        s.wrap = vec![0];
        let (logs, _) = simulate(&p, &mut c, &z, &z, &x0, &s, &Sensor::default(), &act).unwrap();
        assert!((logs.e[0] - 0.01).abs() < 1e-12);
        s.wrap = vec![2];
        let e = simulate(&p, &mut c, &z, &z, &x0, &s, &Sensor::default(), &act).unwrap_err();
        assert_eq!(e.to_string(), "wrap: tracked position 2 is out of range for 2 tracked states");
    }

    #[test]
    fn actuator_delays_then_limits_the_rate_then_saturates() {
        let a = Actuator::new(1.0, 50.0, 2).unwrap();
        let mut st = a.rest();
        let out: Vec<f64> = [5.0, 0.3, -0.2, 0.1, 0.1].iter().map(|&u| a.apply(&mut st, u, 0.01)).collect();
        // two periods of delay, then 5 limited to 0 + 50 * 0.01, then 0.3 reached from 0.5
        assert_eq!(out, vec![0.0, 0.0, 0.5, 0.3, -0.2]);
        assert_eq!(a.rest(), Actuator::new(1.0, 50.0, 2).unwrap().rest());
    }

    #[test]
    fn sensor_noise_is_seeded_and_zero_where_no_std() {
        let s = Sensor::new(vec![0.1, 0.0], vec![0.0, 0.5], 3).unwrap();
        let (mut g1, mut g2) = (s.generator(), s.generator());
        let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
        s.sample_noise(&mut g1, &mut a);
        s.sample_noise(&mut g2, &mut b);
        assert_eq!(a, b);
        assert!(a[0] != 0.0 && a[1] == 0.0);
        assert_eq!(s.quantise(0.74, 1), 0.5);
        assert_eq!(s.quantise(0.74, 0), 0.74);
    }
}

#[cfg(test)]
mod sizing_tests {
    use super::*;
    use crate::control::baselines::Lqr;
    use crate::plant::CartPole;
    use alloc::vec;

    #[test]
    fn settings_refuse_a_period_past_the_end_and_a_fractional_count() {
        assert_eq!(Settings::new(0.3, 1, 0.2, vec![0]).unwrap_err().field, "ts");
        let e = Settings::new(0.12, 1, 0.2, vec![0]).unwrap_err();
        assert_eq!(e.field, "t_end");
        assert!(e.message.contains("whole number of control periods"), "{e}");
        assert_eq!(Settings::new(1e-3, 1, 20.0, vec![0]).unwrap().n_steps(), 20000);
    }

    #[test]
    fn thinned_logs_keep_every_kth_row_and_the_last_and_equal_the_full_ones_there() {
        let p = CartPole { track: f64::INFINITY, ..CartPole::default() };
        let mut c = Lqr::new(vec![1.0, 0.5], vec![], vec![], 0.0, vec![]).unwrap();
        let z = Signal::Constant(0.0);
        let x0 = [0.0, 0.0, 0.1, 0.0];
        let mut s = Settings::new(0.01, 1, 1.0, vec![2, 3]).unwrap();
        let (full, _) = simulate(&p, &mut c.clone(), &z, &z, &x0, &s, &Sensor::default(), &Actuator::default()).unwrap();
        s.log_every = 7;
        s.theta_every = 2;
        assert_eq!(s.log_rows(), 100 / 7 + 2);
        let (thin, _) = simulate(&p, &mut c, &z, &z, &x0, &s, &Sensor::default(), &Actuator::default()).unwrap();
        assert_eq!(thin.rows, s.log_rows());
        assert_eq!(thin.theta_t.len(), s.theta_rows());
        for (r, &t) in thin.t.iter().enumerate() {
            let k = if r + 1 == thin.rows { 100 } else { 7 * r };
            assert_eq!(t, full.t[k]);
            assert_eq!(thin.x[4 * r..4 * r + 4], full.x[4 * k..4 * k + 4]);
            assert_eq!(thin.u[r], full.u[k]);
        }
        assert_eq!(s.log_bytes(4, 0, 0), Some(((16 * (6 + 4 + 4)) + 8) as u128 * 8));
        s.log_every = 1;
        s.t_end = 1e12 * s.ts;
        assert!(s.log_bytes(4, 1 << 20, 0).is_some());
    }
}
