//! The ensemble: many runs of one shape stepped `L` at a time in the lanes of one instruction
//! stream (docs/ensemble.md).
//!
//! Runs share a shape when their plant is the same core model with the same number of states,
//! their controller is the adaptive fuzzy controller on a two-input grid (the paper's) with the
//! same sets, P, b_hat and robust modification, and they run in the sampled-data mode with the
//! same Ts and RK4 substeps. Everything else may differ per run: the plant's parameters and
//! friction, x0, Theta-hat(0), Gamma, t_end, the reference and disturbance, the bounds, the
//! sensor's noise, quantisation and seed, the actuator's saturation, rate limit and delay.
//!
//! Layout (structure of arrays): each quantity of the runs in flight is a [`Lanes`] value, one
//! run per lane: the plant state is `nx` lane vectors, Theta-hat and Gamma `n_rules` lane vectors
//! each (rule-major, run-minor), the firing rules one index per lane. The RK4 arithmetic, E1, V
//! and the adaptive law ([`kernel`], the same source the scalar controller runs) step every lane
//! at once; the plant's derivative, the fuzzy cell lookup, the signals, the sensor and the
//! actuator run lane by lane through the scalar code. Every lane therefore computes its run's
//! floating-point operations in the scalar loop's order: each run is bit-identical to the same run
//! simulated alone. A run that ends (its last period, or a divergence) leaves its lane at once
//! and the next waiting run takes it, so a diverged run costs the others nothing.

use super::closed_loop::{check_run, unsound, Observer};
use super::lanes::Lanes;
use super::{Actuator, ActuatorState, Job, Logs, Sensor, SensorNoise, Settings, Signal, Status, TimeMode};
use crate::control::law::kernel;
use crate::control::{Adaptation, AdaptiveFuzzyController, FilteredError, Real};
use crate::fuzzy::GridFls;
use crate::plant::{CartPole, CompanionPlant, DcMotor, Pendulum, Plant};
use alloc::{format, vec, vec::Vec};
use core::any::TypeId;

/// Most plant states a run in a lane may have (the lane's state is gathered into an array of
/// this size for the plant's derivative).
const MAX_STATES: usize = 16;

/// What the runs of one ensemble share.
#[derive(Clone, Debug, PartialEq)]
struct Shape {
    plant: TypeId,
    nx: usize,
    fls: GridFls,
    filter: FilteredError,
    adaptation: Adaptation,
    ts: f64,
    substeps: usize,
}

/// The shape of a job that the ensemble can run, None for one that runs alone.
fn shape(job: &mut Job) -> Option<Shape> {
    let plant_any = job.plant.as_any()?;
    let plant = [TypeId::of::<Pendulum>(), TypeId::of::<CartPole>(), TypeId::of::<DcMotor>(), TypeId::of::<CompanionPlant>()]
        .into_iter()
        .find(|&t| plant_any.type_id() == t)?;
    let nx = job.plant.dim();
    if nx > MAX_STATES || job.settings.mode != TimeMode::SampledData {
        return None;
    }
    check_run(job.plant.as_ref(), job.controller.as_ref(), &job.x0, &job.settings, &job.sensor, &job.actuator).ok()?;
    let c = job.controller.as_any_mut()?.downcast_mut::<AdaptiveFuzzyController>()?;
    if !c.fls().is_bilinear() || c.estimator().is_some() {
        return None;
    }
    let law = c.law();
    let mut adaptation = law.adaptation().clone();
    adaptation.reset();
    Some(Shape { plant, nx, fls: c.fls().clone(), filter: law.filter().clone(), adaptation, ts: job.settings.ts, substeps: job.settings.substeps })
}

/// One run's borrowed inputs while it is in flight.
struct Parts<'j, P> {
    plant: &'j P,
    controller: &'j mut AdaptiveFuzzyController,
    reference: &'j Signal,
    disturbance: &'j Signal,
    x0: &'j [f64],
    settings: &'j Settings,
    sensor: &'j Sensor,
    actuator: &'j Actuator,
}

impl<'j, P: Plant + 'static> Parts<'j, P> {
    fn of(job: &'j mut Job) -> Self {
        let Job { plant, controller, reference, disturbance, x0, settings, sensor, actuator } = job;
        let plant: &'j dyn Plant = &**plant;
        let plant = plant.as_any().and_then(|a| a.downcast_ref::<P>()).expect("the shape checked the plant's type");
        let controller = controller.as_any_mut().and_then(|a| a.downcast_mut::<AdaptiveFuzzyController>()).expect("the shape checked the controller's type");
        Parts { plant, controller, reference, disturbance, x0, settings, sensor, actuator }
    }
}

/// The loop's per-run state of the run in one lane (what is not a lane vector).
struct Slot<'j, P> {
    /// Index of the run in the queue.
    run: usize,
    plant: &'j P,
    settings: &'j Settings,
    sensor: &'j Sensor,
    disturbance: &'j Signal,
    actuator: &'j Actuator,
    obs: Observer<'j>,
    noise: SensorNoise,
    has_noise: bool,
    line: ActuatorState,
    k: usize,
    n_steps: usize,
    to_log: usize,
    to_theta: usize,
    logged: bool,
    /// (time, value) of the disturbance at the last RK4 stage.
    d_end: (f64, f64),
    t: f64,
    u: f64,
    d_k: f64,
    e1: f64,
    v: f64,
    logs: Logs,
}

/// The lane vectors of the runs in flight (structure of arrays).
struct State<const L: usize> {
    x: Vec<Lanes<L>>,
    theta: Vec<Lanes<L>>,
    gamma: Vec<Lanes<L>>,
    /// The filtered dead zone's state, one per lane.
    z: Lanes<L>,
}

impl<const L: usize> State<L> {
    fn lane_x(&self, j: usize, out: &mut [f64; MAX_STATES]) {
        for (o, x) in out.iter_mut().zip(&self.x) {
            *o = x.0[j];
        }
    }
}

/// Run the queue `jobs` (all of `shape`) `L` runs at a time; `done(index, logs, status)` is
/// called as each run ends, with its controller left as the scalar loop leaves it.
#[inline(always)]
fn run_queue<P: Plant + 'static, R, const L: usize>(jobs: &mut [&mut Job], shape: &Shape, done: &mut dyn FnMut(usize, Logs, Status) -> R) -> Vec<(usize, crate::Result<R>)> {
    let nx = shape.nx;
    let n_rules = shape.fls.n_rules();
    let n = shape.filter.order();
    let (ts, substeps) = (shape.ts, shape.substeps);
    let h = ts / substeps as f64;
    let h6 = h / 6.0;
    let mut parts: Vec<Parts<'_, P>> = jobs.iter_mut().map(|j| Parts::of(j)).collect();
    let mut out = Vec::with_capacity(parts.len());
    let lanes0 = || vec![Lanes::<L>::splat(0.0); nx];
    let mut st = State::<L> { x: lanes0(), theta: vec![Lanes::splat(0.0); n_rules], gamma: vec![Lanes::splat(1.0); n_rules], z: Lanes::splat(0.0) };
    let (mut k1, mut k2, mut k3, mut k4, mut zs) = (lanes0(), lanes0(), lanes0(), lanes0(), lanes0());
    let mut e = vec![Lanes::<L>::splat(0.0); n];
    let mut slots: Vec<Option<Slot<'_, P>>> = (0..L).map(|_| None).collect();
    let mut next = 0usize;

    // the run `i` into lane `j`: its state, Theta-hat, Gamma and filter state into the lanes
    macro_rules! load {
        ($j:expr) => {{
            let j = $j;
            slots[j] = None;
            while next < parts.len() {
                let i = next;
                next += 1;
                let p = &parts[i];
                let logs = match Logs::reserve(p.settings, nx, p.settings.tracked.len(), n_rules, 0) {
                    Ok(l) => l,
                    Err(err) => {
                        out.push((i, Err(err)));
                        continue;
                    }
                };
                for (s, &v) in p.x0.iter().enumerate() {
                    st.x[s].0[j] = v;
                }
                let law = p.controller.law();
                for l in 0..n_rules {
                    st.theta[l].0[j] = law.theta()[l];
                    st.gamma[l].0[j] = law.gamma()[l];
                }
                st.z.0[j] = law.adaptation().e1_filtered();
                slots[j] = Some(Slot {
                    run: i,
                    plant: p.plant,
                    settings: p.settings,
                    sensor: p.sensor,
                    disturbance: p.disturbance,
                    actuator: p.actuator,
                    obs: Observer::new(p.sensor, p.reference, p.settings, nx),
                    noise: p.sensor.generator(),
                    has_noise: p.sensor.noise_std.iter().any(|&s| s > 0.0),
                    line: p.actuator.rest(),
                    k: 0,
                    n_steps: p.settings.n_steps(),
                    to_log: 0,
                    to_theta: 0,
                    logged: false,
                    d_end: (f64::NAN, 0.0),
                    t: 0.0,
                    u: 0.0,
                    d_k: 0.0,
                    e1: 0.0,
                    v: 0.0,
                    logs,
                });
                break;
            }
        }};
    }
    // lane `j`'s run ends with `status`: Theta-hat and the law's state back into its controller,
    // the result handed over, the lane to the next run
    macro_rules! finish {
        ($j:expr, $status:expr) => {{
            let j = $j;
            let slot = slots[j].take().expect("an active lane");
            let law = parts[slot.run].controller.law_mut();
            for (l, th) in law.theta_mut().iter_mut().enumerate() {
                *th = st.theta[l].0[j];
            }
            law.set_run_state(st.z.0[j], slot.e1, slot.v);
            out.push((slot.run, Ok(done(slot.run, slot.logs, $status))));
        }};
    }

    let mut idx = [[0usize; L]; 4];
    let mut w = [Lanes::<L>::splat(0.0); 4];
    let mut xj = [0.0; MAX_STATES];
    let mut dx = [0.0; MAX_STATES];
    loop {
        // a lane whose run ended takes the next waiting run, at a period's start
        for j in 0..L {
            if slots[j].is_none() {
                load!(j);
            }
        }
        if slots.iter().all(Option::is_none) {
            break;
        }
        // measure, log Theta-hat as used, locate the fuzzy cell: lane by lane
        for j in 0..L {
            let Some(s) = slots[j].as_mut() else {
                idx.iter_mut().for_each(|i| i[j] = 0);
                w.iter_mut().for_each(|w| w.0[j] = 0.0);
                e.iter_mut().for_each(|e| e.0[j] = 0.0);
                continue;
            };
            let t = s.k as f64 * ts;
            s.t = t;
            if s.has_noise {
                s.sensor.sample_noise(&mut s.noise, &mut s.obs.noise);
            }
            s.logged = s.to_log == 0 || s.k == s.n_steps;
            s.to_log = if s.to_log == 0 { s.settings.log_every.max(1) - 1 } else { s.to_log - 1 };
            if s.logged {
                if s.to_theta == 0 {
                    s.logs.theta_t.push(t);
                    s.logs.theta.extend(st.theta.iter().map(|th| th.0[j]));
                }
                s.to_theta = if s.to_theta == 0 { s.settings.theta_every.max(1) - 1 } else { s.to_theta - 1 };
            }
            st.lane_x(j, &mut xj);
            s.obs.observe(t, &xj[..nx]);
            match shape.fls.bilinear(&s.obs.e) {
                Ok((i, wt)) => {
                    for c in 0..4 {
                        idx[c][j] = i[c];
                        w[c].0[j] = wt[c];
                    }
                    for m in 0..n {
                        e[m].0[j] = s.obs.e[m];
                    }
                }
                Err(err) => {
                    let t = s.t;
                    finish!(j, Status::Diverged { t, reason: format!("controller: {err}") });
                    idx.iter_mut().for_each(|i| i[j] = 0);
                    w.iter_mut().for_each(|w| w.0[j] = 0.0);
                    e.iter_mut().for_each(|e| e.0[j] = 0.0);
                }
            }
        }
        // E1, V, u = Psi-hat^T Theta-hat and the adaptive law, every lane at once
        let (e1, v) = shape.filter.e1_and_energy_of(&e);
        let v = Lanes::splat(0.5) * v;
        let u = kernel::output_and_step(&shape.adaptation, &mut st.theta, &st.gamma, &mut st.z, &idx, &w, e1, ts);
        // the actuator, the log row, the end of a run: lane by lane
        for j in 0..L {
            let Some(s) = slots[j].as_mut() else { continue };
            (s.e1, s.v) = (e1.0[j], v.0[j]);
            let u_cmd = u.0[j];
            if !u_cmd.is_finite() {
                let t = s.t;
                finish!(j, Status::Diverged { t, reason: format!("controller output is {u_cmd}") });
                continue;
            }
            s.u = s.actuator.apply(&mut s.line, u_cmd, ts);
            if s.logged {
                st.lane_x(j, &mut xj);
                s.logs.push_row(s.t, &xj[..nx], &s.obs.r, s.settings, u_cmd, s.u, s.e1, s.v, &[]);
            }
            if s.k == s.n_steps {
                finish!(j, Status::Ok);
                continue;
            }
            s.d_k = if s.t.to_bits() == s.d_end.0.to_bits() { s.d_end.1 } else { s.disturbance.value(s.t) };
        }
        // RK4 over the period with u held: the stages' arithmetic in lanes, the derivative per lane
        for sub in 0..substeps {
            let mut dm = [0.0; L];
            let mut d1 = [0.0; L];
            let mut d0 = [0.0; L];
            let mut u_l = [0.0; L];
            let mut t0 = [0.0; L];
            for j in 0..L {
                let Some(s) = slots[j].as_mut() else { continue };
                t0[j] = s.t + sub as f64 * h;
                d0[j] = if sub == 0 {
                    s.d_k
                } else if t0[j].to_bits() == s.d_end.0.to_bits() {
                    s.d_end.1
                } else {
                    s.disturbance.value(t0[j])
                };
                (dm[j], d1[j]) = s.disturbance.value_pair(t0[j] + 0.5 * h, t0[j] + h);
                s.d_end = (t0[j] + h, d1[j]);
                u_l[j] = s.u;
            }
            let mut stage = |x: &[Lanes<L>], k: &mut [Lanes<L>], dt: f64, d: &[f64; L]| {
                for j in 0..L {
                    let Some(s) = slots[j].as_ref() else { continue };
                    for (o, xi) in xj.iter_mut().zip(x) {
                        *o = xi.0[j];
                    }
                    s.plant.derivative(t0[j] + dt, &xj[..nx], u_l[j], d[j], &mut dx[..nx]);
                    for (ki, &v) in k.iter_mut().zip(&dx[..nx]) {
                        ki.0[j] = v;
                    }
                }
            };
            stage(&st.x, &mut k1, 0.0, &d0);
            axpy(&mut zs, &st.x, 0.5 * h, &k1);
            stage(&zs, &mut k2, 0.5 * h, &dm);
            axpy(&mut zs, &st.x, 0.5 * h, &k2);
            stage(&zs, &mut k3, 0.5 * h, &dm);
            axpy(&mut zs, &st.x, h, &k3);
            stage(&zs, &mut k4, h, &d1);
            let (h6, two) = (Lanes::splat(h6), Lanes::splat(2.0));
            for i in 0..nx {
                st.x[i] = st.x[i] + h6 * (k1[i] + two * (k2[i] + k3[i]) + k4[i]);
            }
        }
        // divergence, the next period: lane by lane
        for j in 0..L {
            let Some(s) = slots[j].as_mut() else { continue };
            st.lane_x(j, &mut xj);
            let t_next = (s.k + 1) as f64 * ts;
            if let Some(reason) = unsound(&xj[..nx], nx, &s.settings.bounds) {
                finish!(j, Status::Diverged { t: t_next, reason });
                continue;
            }
            s.k += 1;
        }
    }
    out
}

/// out = z + a k, lane by lane (the scalar loop's stage update).
#[inline(always)]
fn axpy<const L: usize>(out: &mut [Lanes<L>], z: &[Lanes<L>], a: f64, k: &[Lanes<L>]) {
    let a = Lanes::splat(a);
    for ((o, &zi), &ki) in out.iter_mut().zip(z).zip(k) {
        *o = zi + a * ki;
    }
}

/// [`run_queue`] for the CPU at hand: 8 lanes compiled for AVX-512 where the CPU has it, 4 for
/// AVX2, else 4 lanes of the portable build (two SSE2 registers each).
fn run_queue_here<P: Plant + 'static, R>(jobs: &mut [&mut Job], shape: &Shape, done: &mut dyn FnMut(usize, Logs, Status) -> R) -> Vec<(usize, crate::Result<R>)> {
    #[cfg(target_arch = "x86_64")]
    {
        if std::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU has AVX-512F
            return unsafe { run_queue_avx512::<P, R>(jobs, shape, done) };
        }
        if std::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2
            return unsafe { run_queue_avx2::<P, R>(jobs, shape, done) };
        }
    }
    run_queue::<P, R, 4>(jobs, shape, done)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn run_queue_avx2<P: Plant + 'static, R>(jobs: &mut [&mut Job], shape: &Shape, done: &mut dyn FnMut(usize, Logs, Status) -> R) -> Vec<(usize, crate::Result<R>)> {
    run_queue::<P, R, 4>(jobs, shape, done)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn run_queue_avx512<P: Plant + 'static, R>(jobs: &mut [&mut Job], shape: &Shape, done: &mut dyn FnMut(usize, Logs, Status) -> R) -> Vec<(usize, crate::Result<R>)> {
    run_queue::<P, R, 8>(jobs, shape, done)
}

/// A queue of runs of one shape, by the plant's type.
fn run_shape<R>(jobs: &mut [&mut Job], shape: &Shape, done: &mut dyn FnMut(usize, Logs, Status) -> R) -> Vec<(usize, crate::Result<R>)> {
    macro_rules! by_plant {
        ($($model:ty),*) => {{
            $(if shape.plant == TypeId::of::<$model>() {
                return run_queue_here::<$model, R>(jobs, shape, done);
            })*
            unreachable!("the shape names a core model")
        }};
    }
    by_plant!(Pendulum, CartPole, DcMotor, CompanionPlant)
}

/// A unit of a batch's work: a queue of runs of the shape `Some(g)` (`groups[g]`), or one run
/// alone (`None`), each run with its position in the batch.
type Unit<'j> = (Option<usize>, Vec<(usize, &'j mut Job)>);

/// Runs of one shape fewer than this run alone (a shape of a single run gains nothing in lanes).
const MIN_ENSEMBLE: usize = 2;

/// Run every job: with `lanes`, the runs that share a shape in the lanes of ensembles, the others
/// (every run without `lanes`) alone as [`simulate`](super::simulate) runs them; in parallel over
/// rayon's threads. `done(k, logs,
/// status)` takes each run's outcome in the thread that ran it, as soon as the run ends (so a
/// caller that keeps only metrics holds no run's logs beyond that), and its result comes back at
/// position k. Each job's controller is advanced in place as [`simulate`](super::simulate) leaves
/// it; each run's logs and status are those of the same run alone, bit for bit.
pub fn simulate_jobs<R: Send>(jobs: &mut [Job], lanes: bool, done: &(dyn Fn(usize, Logs, Status) -> R + Sync)) -> Vec<crate::Result<R>> {
    use rayon::prelude::*;
    let shapes: Vec<Option<Shape>> = if lanes { jobs.iter_mut().map(shape).collect() } else { (0..jobs.len()).map(|_| None).collect() };
    let mut groups: Vec<(Shape, Vec<usize>)> = Vec::new();
    for (i, s) in shapes.into_iter().enumerate() {
        if let Some(s) = s {
            match groups.iter_mut().find(|g| g.0 == s) {
                Some(g) => g.1.push(i),
                None => groups.push((s, vec![i])),
            }
        }
    }
    groups.retain(|g| g.1.len() >= MIN_ENSEMBLE);
    // each group in as many queues as there are threads (each queue a few lanes' worth of runs),
    // its runs dealt out in turn; every other run is a unit of its own
    let threads = rayon::current_num_threads().max(1);
    let mut unit_of: Vec<Option<usize>> = vec![None; jobs.len()];
    let mut shape_of_unit: Vec<Option<usize>> = Vec::new();
    for (g, (_, members)) in groups.iter().enumerate() {
        let q = threads.min(members.len().div_ceil(4)).max(1);
        let first = shape_of_unit.len();
        shape_of_unit.extend(core::iter::repeat_n(Some(g), q));
        for (r, &i) in members.iter().enumerate() {
            unit_of[i] = Some(first + r % q);
        }
    }
    let mut units: Vec<Unit<'_>> = shape_of_unit.into_iter().map(|g| (g, Vec::new())).collect();
    for (i, job) in jobs.iter_mut().enumerate() {
        match unit_of[i] {
            Some(u) => units[u].1.push((i, job)),
            None => units.push((None, vec![(i, job)])),
        }
    }
    let found: Vec<Vec<(usize, crate::Result<R>)>> = units
        .into_par_iter()
        .with_max_len(1)
        .map(|(g, members)| {
            let (ids, mut queue): (Vec<usize>, Vec<&mut Job>) = members.into_iter().unzip();
            match g {
                Some(g) => {
                    let mut d = |k: usize, logs: Logs, status: Status| done(ids[k], logs, status);
                    run_shape(&mut queue, &groups[g].0, &mut d).into_iter().map(|(k, r)| (ids[k], r)).collect()
                }
                None => {
                    let j = &mut queue[0];
                    let r = super::simulate(j.plant.as_ref(), j.controller.as_mut(), &j.reference, &j.disturbance, &j.x0, &j.settings, &j.sensor, &j.actuator);
                    vec![(ids[0], r.map(|(logs, status)| done(ids[0], logs, status)))]
                }
            }
        })
        .collect();
    let mut out: Vec<Option<crate::Result<R>>> = (0..jobs.len()).map(|_| None).collect();
    for (i, r) in found.into_iter().flatten() {
        out[i] = Some(r);
    }
    out.into_iter().map(|r| r.expect("every job ran")).collect()
}
