//! The logs of one run: every row of the loop's true state, reference, error, commands and
//! monitors, and Theta-hat as used, in buffers sized before the first step.

use super::Settings;
use crate::control::baselines::wrap_angle;
use crate::Error;
use alloc::{format, vec::Vec};

/// Logs of one run, row-major, one row per control instant t_k = k Ts (k = 0 ..= n_steps, or up
/// to the last finite row of a diverged run). Row k holds the state at t_k and the command
/// computed there (applied over [t_k, t_k+1)).
#[derive(Clone, Debug, Default)]
pub struct Logs {
    pub rows: usize,
    pub nx: usize,
    pub n: usize,
    pub n_theta: usize,
    pub t: Vec<f64>,
    /// True plant state (rows x nx).
    pub x: Vec<f64>,
    /// Reference on the tracked states (rows x n).
    pub x_ref: Vec<f64>,
    /// True tracking error e = x - x* on the tracked states (rows x n).
    pub e: Vec<f64>,
    /// Controller output before the actuator.
    pub u_cmd: Vec<f64>,
    /// Force applied to the plant.
    pub u: Vec<f64>,
    /// Theta-hat as used at t_k, before that period's update, every `theta_every` rows
    /// (theta_rows x n_theta).
    pub theta: Vec<f64>,
    pub theta_t: Vec<f64>,
    /// E1 = B^T P E as the controller saw it.
    pub e1: Vec<f64>,
    /// The controller's Lyapunov monitor.
    pub v: Vec<f64>,
    /// Length of the controller's exposed regressor (0: none logged).
    pub n_psi: usize,
    /// The controller's regressor Psi at each row (rows x n_psi), for the persistent-excitation
    /// measure of Remark 1.
    pub regressor: Vec<f64>,
}

impl Logs {
    /// Empty logs with room for every row of a run of `settings` (plant of `nx` states, `n`
    /// tracked, `np` parameters, a regressor of `n_psi` values), or an error naming the log that
    /// does not fit in memory.
    pub(crate) fn reserve(settings: &Settings, nx: usize, n: usize, np: usize, n_psi: usize) -> crate::Result<Logs> {
        let rows = settings.log_rows();
        let theta_rows = settings.theta_rows();
        let size = |a: usize, b: usize| a.checked_mul(b).ok_or_else(|| Error::new("t_end", "the logs of this run do not fit in memory"));
        Ok(Logs {
            rows: 0,
            nx,
            n,
            n_theta: np,
            t: reserved("t", rows)?,
            x: reserved("x", size(rows, nx)?)?,
            x_ref: reserved("x_ref", size(rows, n)?)?,
            e: reserved("e", size(rows, n)?)?,
            u_cmd: reserved("u_cmd", rows)?,
            u: reserved("u", rows)?,
            theta: reserved("theta", size(theta_rows, np)?)?,
            theta_t: reserved("theta_t", theta_rows)?,
            e1: reserved("E1", rows)?,
            v: reserved("V", rows)?,
            n_psi,
            regressor: reserved("regressor", size(rows, n_psi)?)?,
        })
    }

    /// Append one row: the true state `x`, the reference `r`, the true error (wrapped where the
    /// settings say), the commands and the controller's monitors `e1`, `v` and regressor `psi`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(crate) fn push_row(&mut self, t: f64, x: &[f64], r: &[f64], settings: &Settings, u_cmd: f64, u: f64, e1: f64, v: f64, psi: &[f64]) {
        let n = self.n;
        self.t.push(t);
        append(&mut self.x, x);
        append(&mut self.x_ref, &r[..n]);
        for (j, (&i, &rj)) in settings.tracked.iter().zip(&r[..n]).enumerate() {
            let e = x[i] - rj;
            self.e.push(if !settings.wrap.is_empty() && settings.wrap.contains(&j) { wrap_angle(e) } else { e });
        }
        self.u_cmd.push(u_cmd);
        self.u.push(u);
        self.e1.push(e1);
        self.v.push(v);
        if self.n_psi > 0 {
            append(&mut self.regressor, psi);
        }
        self.rows += 1;
    }
}

impl Logs {
    /// Every `every`-th row (0, every, 2 every, ...) and the last one, and the Theta-hat rows
    /// thinned alike: the same values at fewer instants, for a batch that keeps a sketch of each
    /// run (its metrics computed from the full logs before).
    pub fn thinned(&self, every: usize) -> Logs {
        let every = every.max(1);
        let keep = |rows: usize| -> Vec<usize> {
            let mut k: Vec<usize> = (0..rows).step_by(every).collect();
            if rows > 0 && k.last() != Some(&(rows - 1)) {
                k.push(rows - 1);
            }
            k
        };
        let pick = |v: &[f64], width: usize, rows: &[usize]| -> Vec<f64> {
            let mut out = Vec::with_capacity(rows.len() * width);
            for &r in rows {
                out.extend_from_slice(&v[r * width..(r + 1) * width]);
            }
            out
        };
        let rows = keep(self.rows);
        let theta_rows = keep(self.theta_t.len());
        Logs {
            rows: rows.len(),
            nx: self.nx,
            n: self.n,
            n_theta: self.n_theta,
            t: pick(&self.t, 1, &rows),
            x: pick(&self.x, self.nx, &rows),
            x_ref: pick(&self.x_ref, self.n, &rows),
            e: pick(&self.e, self.n, &rows),
            u_cmd: pick(&self.u_cmd, 1, &rows),
            u: pick(&self.u, 1, &rows),
            theta: pick(&self.theta, self.n_theta, &theta_rows),
            theta_t: pick(&self.theta_t, 1, &theta_rows),
            e1: pick(&self.e1, 1, &rows),
            v: pick(&self.v, 1, &rows),
            n_psi: self.n_psi,
            regressor: pick(&self.regressor, self.n_psi, &rows),
        }
    }
}

/// A vector of `n` reserved elements, or an error naming the log when the memory is not there.
fn reserved(name: &str, n: usize) -> crate::Result<Vec<f64>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| Error::new("log_every", format!("cannot allocate the {name} log ({n} values): thin the logs (log_every) or shorten t_end")))?;
    Ok(v)
}

/// `src` appended to `dst` in blocks of eight values, each copied by inline moves, and the
/// rest one by one: the copy of a row never goes through memmove, whose wide (AVX-512) copy of a
/// Theta-hat row slows the whole loop down more than the moves it saves.
#[inline(always)]
pub(crate) fn append(dst: &mut Vec<f64>, src: &[f64]) {
    let mut blocks = src.chunks_exact(8);
    for b in &mut blocks {
        dst.extend_from_slice(b);
    }
    for &v in blocks.remainder() {
        dst.push(v);
    }
}

