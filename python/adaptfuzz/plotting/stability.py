"""Figures of the stability monitors: V(t), estimates against the true parameters, the
persistent-excitation eigenvalues (Remark 1) and ||Theta-hat|| over time (drift)."""

from __future__ import annotations

from functools import partial
from pathlib import Path
from typing import Callable

import numpy as np

from ..analysis import excitation, theta_norm
from ._figure import HAT, label, log_axis, plot, save, subplots, tight_layout


def lyapunov(result, path):
    """V(t) on a log scale, with its largest rise between samples, beside ||Theta-hat||(t).

    The title says which V is drawn: the whole V of Theorem 1 where the true parameters are known,
    else its error part (1/2 E^T P E for the adaptive fuzzy controller, eq. 17 without the
    Theta-tilde part, which needs the unknown Theta*). It reports the largest rise between samples
    and why V may rise: in the sampled-data mode the update at Ts adds O(Ts^2) terms, and the error
    part alone need not decrease; in the continuous mode the whole V rises only by integration
    error. V is in the unit of e1 squared (rad^2), P and Q taken in the SI units that make each
    term of E^T P E such.

    Parameters
    ----------
    result : Result
        A run of an adaptive controller (``V`` and ``theta`` logged).
    path : str or Path
        The PNG file to write.

    Returns
    -------
    Path
        ``path``.
    """
    fig, ax = subplots(1, 2, figsize=(11, 3.8))
    v = np.asarray(result.V)
    pos = v > 0
    log_axis(ax[0])
    plot(ax[0], result.t[pos], v[pos], lw=1.2)
    rise = float(np.max(np.diff(v))) if v.size > 1 else 0.0
    full = result.theta_true is not None
    fuzzy = result.meta.get("fls") is not None and result.experiment is not None
    exp = result.experiment
    b = exp.built.plant if exp is not None else None
    continuous = exp is not None and (exp.config.get("simulation") or {}).get("mode") == "continuous"
    what = ("the whole V = EᵀPE + (|b|/|b̂|) Θ̃ᵀΓ⁻¹Θ̃ (Θ* known)" if full else
            f"its error part {'½ ' if fuzzy else ''}EᵀPE (the Θ̃ part needs the unknown Θ*)")
    why = ("continuous mode: V rises only by integration error" if continuous else
           "sampled-data mode: the update at Ts adds O(Ts²) terms" + ("" if full else "; the error part alone may rise"))
    ax[0].set_title(f"V(t), {what}\nlargest rise between samples {rise:.2e} ({rise / v[0]:.1e} of V(0))\n{why}"
                    if v.size and v[0] > 0 else f"V(t), {what}", fontsize=9)
    ax[0].set_xlabel("time [s]")
    e1 = b.state_units[b.tracked[0]] if b is not None else ""
    ax[0].set_ylabel(label("V", f"{e1}²" if e1 else ""))
    ax[0].grid(alpha=0.3)
    plot(ax[1], result.theta_t, theta_norm(result.theta), lw=1.2, color="C2")
    # grid consequents are forces (the input's unit); the Theorem 1 estimates have mixed units
    ax[1].set_title(f"norm of the {'consequents' if fuzzy else 'parameter estimates'} ||θ{HAT}||(t)", fontsize=9)
    ax[1].set_xlabel("time [s]")
    unit = result.experiment.built.plant.input_unit if fuzzy else ""
    ax[1].set_ylabel(label(f"||θ{HAT}||", unit) if fuzzy else f"||θ{HAT}|| (unit not given), of 1/b and a_i/b")
    ax[1].grid(alpha=0.3)
    tight_layout(fig)
    return save(fig, path)


def estimates(result, path):
    """Theta-hat against the true parameters it estimates (a matched plant).

    Parameters
    ----------
    result : Result
        A run whose ``theta_true`` is known (the Theorem 1 controller on a companion-form plant).
    path : str or Path
        The PNG file to write.

    Returns
    -------
    Path
        ``path``.
    """
    truth = np.asarray(result.theta_true)
    fig, ax = subplots(figsize=(8, 4))
    names = ["h = 1/b"] + [f"h a_{i}" for i in range(1, truth.size)]
    for i in range(truth.size):
        plot(ax, result.theta_t, result.theta[:, i], lw=1.2, color=f"C{i}", label=f"{names[i]} estimate")
        ax.axhline(truth[i], ls="--", lw=1.0, color=f"C{i}")
    err = np.max(np.abs(result.theta_final - truth) / np.maximum(np.abs(truth), 1e-300))
    ax.set_title(f"estimates (solid) against the true parameters (dashed); final largest relative error {err:.1e}", fontsize=9)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(label("estimate and true value", ""))
    ax.legend(fontsize=8, ncol=2, loc="best")
    ax.grid(alpha=0.3)
    tight_layout(fig)
    return save(fig, path)


def pe(result, path, window: float | None = None):
    """Persistent excitation (Remark 1): the extreme eigenvalues of the regressor's windowed Gram matrix.

    Parameters
    ----------
    result : Result
        A run whose controller logs its regressor (`Result.regressor`).
    path : str or Path
        The PNG file to write.
    window : float, optional
        Window length, s (default: the smaller of 10 s and a quarter of the run).

    Returns
    -------
    Path
        ``path``.

    See Also
    --------
    adaptfuzz.analysis.excitation : the measure drawn.
    """
    t = result.t
    window = window or min(10.0, 0.25 * (t[-1] - t[0]))
    every = max(1, t.size // 400)
    t0, lo, hi = excitation(t, result.regressor, window, every=every)
    fig, ax = subplots(figsize=(8, 4))
    log_axis(ax)
    ax.plot(t0, np.maximum(lo, 1e-300), label="α₀ = λ_min", lw=1.2)
    ax.plot(t0, hi, label="α₁ = λ_max", lw=1.2)
    ax.set_title(f"persistent excitation (Remark 1): eigenvalues of ∫ Ψ Ψ^T dt over windows of {window:g} s", fontsize=9)
    ax.set_xlabel("window start t0 [s]")
    ax.set_ylabel("eigenvalue [s] (Ψ dimensionless)" if result.meta.get("fls") is not None
                  else "eigenvalue [s × Ψ's unit²]")
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    tight_layout(fig)
    return save(fig, path)


def theta_norms(runs, path, radius: float | None = None):
    """||Theta-hat||(t) of several labelled runs on one axis (the drift comparison), and their steady RMS error side by side.

    Parameters
    ----------
    runs : sequence of (str, Result)
        Labelled runs, as `adaptfuzz.studies.variants.run_variants` returns them.
    path : str or Path
        The PNG file to write.
    radius : float, optional
        A projection radius; the figure does not draw it.

    Returns
    -------
    Path
        ``path``.
    """
    fig, ax = subplots(1, 2, figsize=(13, 6.0), gridspec_kw={"width_ratios": [1.6, 1]})
    labels, values, colors = [], [], []
    log_axis(ax[0])
    for i, (name, r) in enumerate(runs):
        n = theta_norm(r.theta)
        status = "" if r.ok else f" (lost at {r.diverged_at:.0f} s)"
        (line,) = plot(ax[0], r.theta_t, np.maximum(n, 1e-12), lw=1.1, label=name + status)
        rms = r.metrics.get("rms_e1_steady", np.nan)
        labels.append(name + ("" if r.ok else " (lost)"))
        values.append(rms if r.ok and np.isfinite(rms) else np.nan)
        colors.append(line.get_color())
    first = runs[0][1].experiment if runs else None
    unit = first.built.plant.input_unit if first is not None else ""
    e1 = first.built.plant.state_units[first.built.plant.tracked[0]] if first is not None else ""
    ax[0].set_xlabel("time [s]")
    ax[0].set_ylabel(label(f"||θ{HAT}||", unit))
    ax[0].set_title(f"||θ{HAT}|| under measurement noise")
    ax[0].grid(alpha=0.3)
    # below the axes, not on the curves: the norms of several runs fill them
    ax[0].legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2, borderaxespad=0.0)
    y = np.arange(len(labels))
    ax[1].barh(y, np.nan_to_num(values, nan=0.0), color=colors)
    ax[1].set_yticks(y, labels, fontsize=7)
    ax[1].invert_yaxis()
    ax[1].set_xscale("log")
    ax[1].set_xlabel(label("steady RMS |e1|", e1) + " (no bar: lost)")
    ax[1].grid(alpha=0.3, axis="x", which="both")
    tight_layout(fig)
    return save(fig, path)


def figures(result, out: Path) -> list[tuple[Path, Callable[[], Path]]]:
    """The stability monitors' figures a run supports (those `write` draws), not yet drawn.

    Parameters
    ----------
    result : Result
        A run (adaptive controllers have V and Theta-hat; known true parameters and a logged
        regressor add their figures).
    out : Path
        Where they will be written.

    Returns
    -------
    list of (Path, callable)
        Each figure's file, and the call of no arguments that writes it.
    """
    out = Path(out)
    jobs = []
    if result.V is not None and len(result.V) > 1 and result.theta.shape[1] > 0:
        jobs.append((out / "lyapunov.png", partial(lyapunov, result, out / "lyapunov.png")))
    if result.theta_true is not None:
        jobs.append((out / "estimates.png", partial(estimates, result, out / "estimates.png")))
    if result.regressor is not None and result.regressor.size and result.t[-1] > 0:
        jobs.append((out / "excitation.png", partial(pe, result, out / "excitation.png")))
    return jobs


def write(result, out: Path) -> list[Path]:
    """The stability monitors' figures a run supports, into a folder.

    lyapunov.png (adaptive controllers), estimates.png (known true parameters) and excitation.png
    (a logged regressor).

    Parameters
    ----------
    result : Result
        The run.
    out : Path
        The folder (it must exist).

    Returns
    -------
    list of Path
        The files written.
    """
    return [draw() for _, draw in figures(result, out)]
