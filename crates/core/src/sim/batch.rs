//! Many independent closed-loop runs (sweeps, Monte Carlo), in parallel over runs with rayon;
//! the runs that share a shape are stepped together in the lanes of an ensemble
//! ([`super::ensemble::simulate_jobs`]), each bit-identical to the same run alone.

use super::ensemble::simulate_jobs;
use super::{Actuator, Logs, Sensor, Settings, Signal, Status};
use crate::control::Controller;
use crate::metrics::{self, Window};
use crate::plant::Plant;
use alloc::{boxed::Box, vec::Vec};

/// One run of a batch: everything [`simulate`](crate::sim::simulate) takes, owned.
pub struct Job {
    pub plant: Box<dyn Plant>,
    pub controller: Box<dyn Controller>,
    pub reference: Signal,
    pub disturbance: Signal,
    pub x0: Vec<f64>,
    pub settings: Settings,
    pub sensor: Sensor,
    pub actuator: Actuator,
}

/// Run every job, in parallel over jobs (with `lanes`, runs of one shape in the lanes of an
/// ensemble); results in the order of `jobs`, each as [`simulate`](crate::sim::simulate) returns it, with or without
/// `lanes`. Each job's controller is advanced in place (its final Theta-hat stays in it).
pub fn simulate_batch(jobs: &mut [Job], lanes: bool) -> Vec<crate::Result<(Logs, Status)>> {
    simulate_jobs(jobs, lanes, &|_, logs, status| (logs, status))
}

/// Run every job as [`simulate_batch`] does, keeping of each run its status and its metrics
/// ([`metrics::compute`] over `windows[k]`, in the order of [`metrics::KEYS`]) only: the logs are
/// dropped as soon as a run's metrics are taken, so a batch holds the logs of the runs in flight
/// only.
pub fn simulate_batch_metrics(jobs: &mut [Job], windows: &[Window], lanes: bool) -> Vec<crate::Result<([f64; 11], Status)>> {
    debug_assert_eq!(jobs.len(), windows.len());
    simulate_jobs(jobs, lanes, &|k, logs: Logs, status| (metrics::compute(&logs.t, &logs.e, logs.n, &logs.u, windows[k]), status))
}

/// Run every job as [`simulate_batch`] does, keeping each run's logs and computing its metrics
/// ([`metrics::compute`] over `windows[k]`) in the thread that ran it, right after the run.
pub fn simulate_batch_with_metrics(jobs: &mut [Job], windows: &[Window], lanes: bool) -> Vec<crate::Result<(Logs, Status, [f64; 11])>> {
    debug_assert_eq!(jobs.len(), windows.len());
    simulate_jobs(jobs, lanes, &|k, logs: Logs, status| {
        let m = metrics::compute(&logs.t, &logs.e, logs.n, &logs.u, windows[k]);
        (logs, status, m)
    })
}

/// Run every job as [`simulate_batch_with_metrics`] does, the metrics computed from each run's
/// full logs and the logs then thinned to every `every`-th row ([`Logs::thinned`]): a large batch
/// keeps a sketch of each run, in the thread that ran it, right after the run.
pub fn simulate_batch_thinned(jobs: &mut [Job], windows: &[Window], every: usize, lanes: bool) -> Vec<crate::Result<(Logs, Status, [f64; 11])>> {
    debug_assert_eq!(jobs.len(), windows.len());
    simulate_jobs(jobs, lanes, &|k, logs: Logs, status| {
        let m = metrics::compute(&logs.t, &logs.e, logs.n, &logs.u, windows[k]);
        (logs.thinned(every), status, m)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::simulate;
    use crate::control::AdaptiveFuzzyController;
    use crate::fuzzy::{GridFls, TNorm, TriangularPartition};
    use crate::plant::Pendulum;
    use alloc::vec;

    fn job(gamma: f64) -> Job {
        let fls = GridFls::new(vec![TriangularPartition::uniform(5, 0.5).unwrap(), TriangularPartition::uniform(5, 2.0).unwrap()], TNorm::AlgebraicProduct).unwrap();
        let c = AdaptiveFuzzyController::new(fls, vec![22.6, 2.0, 2.0, 0.25], 1.0, vec![gamma], vec![0.0; 25]).unwrap();
        let mut settings = Settings::new(1e-3, 1, 2.0, vec![0, 1]).unwrap();
        settings.bounds = vec![(0, core::f64::consts::FRAC_PI_2)];
        Job {
            plant: Box::new(Pendulum::default()),
            controller: Box::new(c),
            reference: Signal::Sine { amplitude: 0.5, omega: 1.0, phase: 0.0, offset: 0.0 },
            disturbance: Signal::Constant(0.0),
            x0: vec![0.2, 0.0],
            settings,
            sensor: Sensor::default(),
            actuator: Actuator::default(),
        }
    }

    #[test]
    fn batch_equals_one_by_one_in_order() {
        let gammas = [1.0, 300.0, 3000.0, 10.0, 1000.0];
        let mut jobs: Vec<Job> = gammas.iter().map(|&g| job(g)).collect();
        let out = simulate_batch(&mut jobs, true);
        for (k, &g) in gammas.iter().enumerate() {
            let mut j = job(g);
            let (logs, status) = simulate(j.plant.as_ref(), j.controller.as_mut(), &j.reference, &j.disturbance, &j.x0, &j.settings, &j.sensor, &j.actuator).unwrap();
            let (blogs, bstatus) = out[k].as_ref().unwrap();
            assert_eq!(&status, bstatus);
            assert_eq!(logs.x, blogs.x);
            assert_eq!(logs.u, blogs.u);
            assert_eq!(j.controller.params(), jobs[k].controller.params());
        }
    }

    #[test]
    fn batch_metrics_equal_the_metrics_of_the_logs() {
        // with and without the logs kept: the same metrics, bit for bit, and the same logs
        let gammas = [1.0, 3000.0, 1e9];
        let windows: Vec<Window> = gammas.iter().map(|_| Window { steady_from: 1.0, settling_band: 0.02 }).collect();
        let mut jobs: Vec<Job> = gammas.iter().map(|&g| job(g)).collect();
        let only = simulate_batch_metrics(&mut jobs, &windows, true);
        let mut jobs: Vec<Job> = gammas.iter().map(|&g| job(g)).collect();
        let kept = simulate_batch_with_metrics(&mut jobs, &windows, false);
        for (k, &g) in gammas.iter().enumerate() {
            let mut j = job(g);
            let (logs, status) = simulate(j.plant.as_ref(), j.controller.as_mut(), &j.reference, &j.disturbance, &j.x0, &j.settings, &j.sensor, &j.actuator).unwrap();
            let want = metrics::compute(&logs.t, &logs.e, logs.n, &logs.u, windows[k]).map(f64::to_bits);
            let (m, bstatus) = only[k].as_ref().unwrap();
            assert_eq!((&status, m.map(f64::to_bits)), (bstatus, want));
            let (blogs, bstatus, m) = kept[k].as_ref().unwrap();
            assert_eq!((&status, m.map(f64::to_bits)), (bstatus, want));
            assert_eq!((&logs.t, &logs.x, &logs.u, &logs.theta), (&blogs.t, &blogs.x, &blogs.u, &blogs.theta));
        }
    }
}
