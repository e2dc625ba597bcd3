"""The figure of a gamma sweep: steady error against the adaptation gain."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ._figure import save, subplots, tight_layout

__all__ = ["gamma_sweep"]


def gamma_sweep(study: dict, path) -> Path:
    """Steady RMS |e1| against gamma (log-log), the runs that fell marked, the smallest gamma that holds as a vertical line.

    Parameters
    ----------
    study : dict
        A sweep as `adaptfuzz.studies.gamma.gamma_sweep` returns it.
    path : str or Path
        The PNG file to write.

    Returns
    -------
    Path
        ``path``.
    """
    rows = study["rows"]
    g = np.array([r["gamma"] for r in rows])
    rms = np.array([r["rms_e1_steady"] for r in rows])
    ok = np.array([r["status"] == "ok" for r in rows])
    fig, ax = subplots(figsize=(7, 4.2))
    ax.loglog(g[ok], rms[ok], "o-", label="holds (status ok)")
    if (~ok).any():
        ymax = np.nanmax(rms[ok]) if ok.any() else 1.0
        ax.plot(g[~ok], np.full((~ok).sum(), ymax * 2), "x", color="C3", label="falls (diverged)")
    if study["gamma_min"] is not None:
        ax.axvline(study["gamma_min"], color="k", ls="--", lw=0.8, label=f"smallest gamma that holds: {study['gamma_min']:.3g}")
    ax.set_xlabel("adaptation gain γ (Γ = γI), in the SI unit of controller.gamma")
    ax.set_ylabel("steady RMS |e₁|, t ≥ 5 s [rad]")
    ax.set_title(f"{study['experiment']}: steady error against gamma, " + "θ\u0302(0) = " + study["theta0"])
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="best")
    tight_layout(fig)
    return save(fig, path)
