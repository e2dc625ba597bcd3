"""The figures of a benchmark suite: the pass-rate heat map and the effort against the error."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

__all__ = ["write_figures"]


def write_figures(rows: list[dict], out: str | Path) -> list[Path]:
    """The pass-rate heat map (controllers x plant and scenario) and the effort against the error.

    Parameters
    ----------
    rows : list of dict
        The rows (`adaptfuzz.studies.benchmark.run`).
    out : str or Path
        The folder.

    Returns
    -------
    list of Path
        ``pass_rate.png`` and ``effort_error.png``.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    ctrls = list(dict.fromkeys(r["controller"] for r in rows))
    cols = list(dict.fromkeys((r["plant"], r["scenario"]) for r in rows))
    grid = np.full((len(ctrls), len(cols)), np.nan)
    for r in rows:
        grid[ctrls.index(r["controller"]), cols.index((r["plant"], r["scenario"]))] = r["pass_rate"]
    fig, ax = plt.subplots(figsize=(max(6.0, 0.45 * len(cols) + 2), 0.5 * len(ctrls) + 2.5))
    im = ax.imshow(grid, vmin=0, vmax=1, cmap="RdYlGn", aspect="auto")
    ax.set_xticks(range(len(cols)), [f"{p}\n{s}" for p, s in cols], rotation=90, fontsize=7)
    ax.set_yticks(range(len(ctrls)), ctrls)
    fig.colorbar(im, ax=ax, label="pass rate (dimensionless)")
    ax.set_title("Pass rate per cell")
    fig.tight_layout()
    heat = out / "pass_rate.png"
    fig.savefig(heat, dpi=120)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for c in ctrls:
        pts = [(r["rms_e1_steady"], r["u2_integral"]) for r in rows if r["controller"] == c and math.isfinite(r["rms_e1_steady"])]
        if pts:
            e, u = zip(*pts)
            ax.scatter(e, u, label=c, s=18)
    ax.set_xscale("log"), ax.set_yscale("log")
    ax.set_xlabel("median steady-state RMS error e1"), ax.set_ylabel("median control energy (integral of u^2)")
    ax.legend(fontsize=7)
    ax.set_title("Effort against error (cells whose runs held)")
    fig.tight_layout()
    scatter = out / "effort_error.png"
    fig.savefig(scatter, dpi=120)
    plt.close(fig)
    return [heat, scatter]
