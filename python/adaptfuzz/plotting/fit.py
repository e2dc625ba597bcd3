"""The report figure of a fuzzy system fitted to data: fit against data, and the input sets before
and after."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ._figure import DIMENSIONLESS, label, save, subplots, tight_layout

__all__ = ["fit_report"]


def fit_report(before, after, X, y, path: str | Path, *, held=None, title: str = "fit", points: int = 201) -> Path:
    """The report figure of a fit: top, each system's output against the data (training dots,
    held-out crosses); bottom, each input's sets before (dashed) and after (solid).

    Parameters
    ----------
    before, after : FuzzySystem
        The start and the fitted system.
    X : array_like
        (N, n) training inputs.
    y : array_like
        (N,) training outputs.
    path : str or Path
        The PNG file.
    held : tuple of array_like, optional
        (X, y) held out.
    title : str
        The figure's title.
    points : int
        Points per membership curve.

    Returns
    -------
    Path
    """
    X = np.asarray(X, dtype=float).reshape(len(X), -1)
    y = np.asarray(y, dtype=float).reshape(-1)
    n = X.shape[1]
    ncol = max(2, n)
    fig, axes = subplots(2, ncol, figsize=(4.3 * ncol, 7.2), squeeze=False)
    lo, hi = float(min(y.min(), *(held[1] if held else y))), float(max(y.max(), *(held[1] if held else y)))
    for ax, system, name in ((axes[0, 0], before, "start"), (axes[0, 1], after, "fitted")):
        p = np.asarray(system.evaluate(X), dtype=float).reshape(-1)
        e = np.sqrt(np.mean((p - y) ** 2))
        ax.scatter(y, p, s=7, color="C0", alpha=0.6, label=f"training: RMS {e:.3g}")
        if held is not None:
            Xh, yh = held
            ph = np.asarray(system.evaluate(Xh), dtype=float).reshape(-1)
            eh = np.sqrt(np.mean((ph - yh) ** 2))
            ax.scatter(yh, ph, s=12, color="C3", marker="x", alpha=0.7, label=f"held out: RMS {eh:.3g}")
        ax.plot([lo, hi], [lo, hi], color="k", lw=0.8)
        ax.set_xlabel(label("data output", ""))
        ax.set_ylabel(label(f"{name} system output", ""))
        ax.set_title(f"{name}: fit against data", fontsize=9)
        ax.legend(fontsize=7, loc="upper left")
        ax.grid(alpha=0.3)
    for ax in axes[0, 2:]:
        ax.axis("off")
    for i in range(ncol):
        ax = axes[1, i]
        if i >= n:
            ax.axis("off")
            continue
        vb, va = before.inputs[i], after.inputs[i]
        a, b = va.range
        xs = np.linspace(a, b, points)
        for k, t in enumerate(vb.terms):
            ax.plot(xs, before.membership(vb.name, t, xs), color=f"C{k % 10}", ls="--", lw=1.0)
        for k, t in enumerate(va.terms):
            ax.plot(xs, after.membership(va.name, t, xs), color=f"C{k % 10}", lw=1.6, label=t)
        ax.plot(X[:, i], np.full(len(X), -0.04), "|", color="0.5", ms=4)
        ax.set_xlabel(label(va.name, ""))
        ax.set_ylabel(f"membership {DIMENSIONLESS}")
        ax.set_ylim(-0.08, 1.05)
        ax.set_title(f"{va.name}: sets before (dashed) and after (solid); ticks: data", fontsize=9)
        ax.grid(alpha=0.3)
    fig.suptitle(title, fontsize=10)
    tight_layout(fig)
    return save(fig, path)
