"""Figures of the controller comparison: e1 and u of several runs overlaid."""

from __future__ import annotations

import numpy as np

from ._figure import label, log_axis, plot, save, subplots, tight_layout


def overlay(runs: dict, path, title: str = ""):
    """|e1| and u of several runs on shared axes, with units (the controller comparison).

    |e1| is drawn on a log axis: the initial transient is orders of magnitude above the steady
    error, and a linear axis scaled by it draws steady errors 4x apart alike.

    When the actuator saturates, its limits are drawn and the legend says how much of each run
    was clipped.

    Parameters
    ----------
    runs : dict of str to Result
        The runs by name; a run that diverged is labelled with the time it fell.
    path : str or Path
        The PNG file to write.
    title : str, default ""
        The figure's title (the scenario).

    Returns
    -------
    Path
        ``path``.
    """
    fig, ax = subplots(2, 1, figsize=(10, 6.5), sharex=True)
    first = next(iter(runs.values()), None)
    b = first.experiment.built if first is not None and first.experiment is not None else None
    e_unit = b.plant.state_units[b.plant.tracked[0]] if b else ""
    u_unit = b.plant.input_unit if b else ""
    sat = b.actuator.saturation if b else float("inf")
    for i, (name, r) in enumerate(runs.items()):
        lab = name if r.ok else f"{name} (diverged at {r.diverged_at:.2f} s)"
        lab += "" if r.passed else " [fail]"
        ae = np.abs(r.e[:, 0])
        pos = ae > 0
        plot(ax[0], r.t[pos], ae[pos], lw=1.0, label=lab, color=f"C{i}")
        clipped = float(np.mean(np.abs(r.u) >= sat * (1 - 1e-12))) if np.isfinite(sat) and r.u.size else 0.0
        share = f"{100 * clipped:.0f} %" if clipped >= 0.01 else "< 1 %"
        ulab = name + (f" (clipped at the limit {share} of the time)" if clipped > 0 else "")
        plot(ax[1], r.t, r.u, lw=0.7, label=ulab, color=f"C{i}", alpha=0.8)
    us = np.concatenate([r.u for r in runs.values()]) if runs else np.zeros(1)
    lo, hi = np.percentile(us, [0.5, 99.5])
    pad = 0.15 * max(hi - lo, 1e-9)
    lo, hi = lo - pad, hi + pad
    if np.isfinite(sat):   # a saturated input lies within the limits: show both
        lo, hi = -1.12 * sat, 1.12 * sat
    ax[1].set_ylim(lo, hi)
    cut = bool(np.any(us < lo) or np.any(us > hi))
    if np.isfinite(sat):
        for s in (-sat, sat):
            ax[1].axhline(s, color="k", lw=0.8, ls="--")
        ax[1].text(0.01, 0.92, f"actuator saturation ±{sat:g} {u_unit}", transform=ax[1].transAxes, fontsize=8, va="top")
    if cut:
        ax[1].text(0.99, 0.03, f"axis cut at the 0.5/99.5 % quantiles; peaks in max_abs_u of metrics.md",
                   transform=ax[1].transAxes, fontsize=7, ha="right", va="bottom", color="0.3")
    log_axis(ax[0])
    ax[0].set_ylabel(label("tracking error |e₁| (log scale)", e_unit))
    ax[1].set_ylabel(label("applied input u", u_unit))
    ax[1].set_xlabel("time [s]")
    for a in ax:
        a.grid(alpha=0.3)
    # the legends beside the axes: the runs' curves fill them
    ax[0].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    if any("clipped" in line.get_label() for line in ax[1].lines):   # the top legend names the runs otherwise
        ax[1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    ax[0].set_title(title)
    tight_layout(fig)
    return save(fig, path)
