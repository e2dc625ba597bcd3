"""Figures of a tuning study: convergence of the search, and the configurations on held-out scenarios."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ._figure import DIMENSIONLESS, NO_UNIT, label, save, subplots, tight_layout

__all__ = ["convergence_figure", "heldout_figure"]


def convergence_figure(candidates: list[dict], path: str | Path, *, parameters, title: str = "tune",
                       objective: str = "objective", reference: float | None = None, unit: str | None = None) -> Path:
    """The convergence figure: top, every candidate's objective against the simulations spent
    (feasible dots, infeasible crosses), the best feasible so far, the start and the reference;
    bottom, the best-so-far candidate's parameters in the normalised box (0 = low bound, 1 = high).

    Parameters
    ----------
    candidates : list of dict
        kind ("start", "reference", "search"), evaluations, objective, feasible and x of each candidate.
    path : str or Path
        The PNG file.
    parameters : list of Parameter
        The searched keys, in the order of x.
    title : str
        The figure's title.
    objective : str
        The objective's label.
    reference : float, optional
        The reference's objective (a horizontal line).
    unit : str, optional
        The objective's unit ("rad"); without it the axis says that it is not given.

    Returns
    -------
    Path
    """
    fig, (ax, bx) = subplots(2, 1, figsize=(8.5, 7.0), sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    search = [c for c in candidates if c["kind"] == "search"]
    start = next((c for c in candidates if c["kind"] == "start"), None)
    ev = np.array([c["evaluations"] for c in search], dtype=float)
    obj = np.array([c["objective"] for c in search], dtype=float)
    feas = np.array([c["feasible"] for c in search], dtype=bool)
    finite = np.isfinite(obj)
    if (feas & finite).any():
        ax.scatter(ev[feas & finite], obj[feas & finite], s=9, color="C0", alpha=0.6, label="feasible candidate")
    if (~feas & finite).any():
        ax.scatter(ev[~feas & finite], obj[~feas & finite], s=14, color="C3", marker="x", alpha=0.6,
                   label="infeasible candidate (violates a constraint)")
    best_ev, best_obj, best_x = [], [], []
    cur = start if start is not None and start["feasible"] else None
    for c in sorted(([start] if start else []) + search, key=lambda c: c["evaluations"]):
        if c["feasible"] and (cur is None or c["objective"] < cur["objective"]):
            cur = c
        if cur is not None:
            best_ev.append(c["evaluations"])
            best_obj.append(cur["objective"])
            best_x.append(cur["x"])
    if best_ev:
        ax.step(best_ev, best_obj, where="post", color="k", lw=1.6, label="best feasible so far")
    if start is not None and math.isfinite(start["objective"]):
        ax.axhline(start["objective"], color="C1", ls="--", lw=1.0,
                   label=f"start: {start['objective']:.3g}" + ("" if start["feasible"] else " (infeasible)"))
    if reference is not None and math.isfinite(reference):
        ax.axhline(reference, color="C2", ls=":", lw=1.4, label=f"reference: {reference:.3g}")
    vals = obj[finite]
    if vals.size and vals.min() > 0:
        ax.set_yscale("log")
    ax.set_ylabel(f"{objective}\nover the training scenarios\n{'[' + unit + ']' if unit else NO_UNIT}", fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, loc="upper right")
    if best_x:
        bx_arr = np.array(best_x, dtype=float)
        for j, p in enumerate(parameters):
            bx.step(best_ev, bx_arr[:, j], where="post", lw=1.3, label=f"{p.key} ({p.scale})")
    bx.set_ylim(-0.03, 1.03)
    bx.set_ylabel(f"best so far, in the box\n{DIMENSIONLESS}: 0 low, 1 high", fontsize=9)
    bx.set_xlabel("simulations (candidates x training scenarios) [count]")
    bx.grid(alpha=0.3)
    bx.legend(fontsize=7, loc="best")
    fig.suptitle(f"{title}: convergence", fontsize=10)
    tight_layout(fig)
    return save(fig, path)


def heldout_figure(rows: dict[str, list[dict]], path: str | Path, *, metric: str = "rms_e1_steady", success=None,
                   title: str = "tune", labels: dict | None = None, units: dict | None = None) -> Path:
    """The held-out figure: ECDFs of a metric and of max |u| over the scenarios that held, for each
    configuration, the 95 % quantile dotted, and the success rates.

    Parameters
    ----------
    rows : dict
        Configuration name ("start", "tuned", "reference") -> its held-out scenario rows.
    path : str or Path
        The PNG file.
    metric : str
        The metric of the first panel.
    success : callable, optional
        row -> whether the scenario succeeded (default: it held).
    title : str
        The figure's title.
    labels : dict, optional
        Configuration name -> legend label.
    units : dict, optional
        The unit of each metric (`adaptfuzz.metrics.units`); without it the axes say that it is not given.

    Returns
    -------
    Path
    """
    labels = {"start": "start", "tuned": "tuned", "reference": "reference", **(labels or {})}
    colours = {"start": "C1", "tuned": "C0", "reference": "C2"}
    fig, axes = subplots(1, 3, figsize=(12, 3.8), gridspec_kw={"width_ratios": [3, 3, 1.6]})
    units = units or {}
    for j, (key, xlabel) in enumerate(((metric, label(metric, units.get(metric))), ("max_abs_u", label("max |u|", units.get("max_abs_u"))))):
        ax = axes[j]
        for name, rs in rows.items():
            v = np.sort(np.array([r[key] for r in rs if r["status"] == "ok"], dtype=float))
            v = v[np.isfinite(v)]
            if not v.size:
                continue
            ax.step(v, np.arange(1, v.size + 1) / len(rs), where="post", color=colours.get(name), label=labels.get(name, name))
            q = np.quantile(v, 0.95) if v.size == len(rs) else math.nan
            if math.isfinite(q):
                ax.axvline(q, color=colours.get(name), ls=":", lw=0.9)
        finite = [r[key] for rs in rows.values() for r in rs if r["status"] == "ok" and math.isfinite(r[key]) and r[key] > 0]
        if finite and max(finite) / min(finite) > 20:
            ax.set_xscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(f"fraction of held-out scenarios {DIMENSIONLESS}")
        ax.set_ylim(0, 1.02)
        ax.grid(alpha=0.3, which="both")
    axes[0].legend(fontsize=8, loc="lower right")
    axes[0].set_title("ECDF over the scenarios that held (dotted: 95 % quantile)", fontsize=9)
    axes[1].set_title("peak command, scenarios that held", fontsize=9)
    bx = axes[2]
    names = list(rows)
    rates = [100 * np.mean([bool(success(r)) if success else r["status"] == "ok" for r in rows[n]]) for n in names]
    bars = bx.bar(range(len(names)), rates, color=[colours.get(n, "C7") for n in names])
    for b, r in zip(bars, rates):
        bx.text(b.get_x() + b.get_width() / 2, r + 1, f"{r:.0f} %", ha="center", fontsize=8)
    bx.set_xticks(range(len(names)), [n for n in names], fontsize=8)
    bx.set_ylim(0, 112)
    bx.set_ylabel("success rate [%]")
    bx.set_title("success", fontsize=9)
    n = len(next(iter(rows.values()))) if rows else 0
    fig.suptitle(f"{title}: {n} held-out scenarios", fontsize=10)
    tight_layout(fig)
    return save(fig, path)
