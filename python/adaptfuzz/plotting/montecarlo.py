"""Figures of a Monte Carlo study: metric distributions and the metric against each varied key."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ._figure import DIMENSIONLESS, label, save, subplots, tight_layout

__all__ = ["write_figures"]


def _numeric(values: list) -> tuple[np.ndarray, list[str] | None]:
    """Numbers as they are; other values (choices of strings or lists) as category indices."""
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return np.asarray(values, dtype=float), None
    labels = []
    for v in values:
        s = json.dumps(v) if not isinstance(v, str) else v
        if s not in labels:
            labels.append(s)
    return np.array([labels.index(json.dumps(v) if not isinstance(v, str) else v) for v in values], dtype=float), labels


def write_figures(rows: list[dict], out: str | Path, *, title: str = "Monte Carlo", metric: str = "rms_e1_steady",
                  log_keys=(), skip_keys=(), quantiles=(0.05, 0.5, 0.95), units=None, key_units=None) -> list[Path]:
    """The figures of a Monte Carlo study.

    montecarlo-distributions.png (histogram and ECDF of steady RMS |e1| and max |u| over the runs
    that held) and montecarlo-scatter.png (``metric`` against each varied key, status colour-coded).

    Parameters
    ----------
    rows : list of dict
        The study's rows (`adaptfuzz.studies.montecarlo.read_rows`).
    out : str or Path
        The folder (created if absent).
    title : str, default "Monte Carlo"
        The figures' title.
    metric : str, default "rms_e1_steady"
        The metric of the scatter plots.
    log_keys : iterable of str, optional
        Varied keys drawn on a log axis (those drawn log-uniformly: `MonteCarlo.log_keys`).
    skip_keys : iterable of str, optional
        Varied keys with no scatter plot.
    quantiles : tuple of float, default (0.05, 0.5, 0.95)
        The quantiles marked on the distributions.
    units : dict of str to str, optional
        The unit of each metric (`adaptfuzz.metrics.units` of the base experiment); without it
        the metric axes say that the unit is not given.
    key_units : dict of str to str, optional
        The unit of each varied key; a key without one is labelled ``[SI]``: its value is in the
        experiment file's SI units.

    Returns
    -------
    list of Path
        The files written.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    ok = [r for r in rows if r["status"] == "ok"]
    units = units or {}
    key_units = key_units or {}
    labels = {"rms_e1_steady": label("steady RMS |e₁|", units.get("rms_e1_steady")),
              "max_abs_u": label("max |u|", units.get("max_abs_u"))}
    fig, axes = subplots(2, 2, figsize=(9, 6))
    for j, k in enumerate(("rms_e1_steady", "max_abs_u")):
        v = np.sort(np.array([r[k] for r in ok], dtype=float))
        v = v[np.isfinite(v)]
        ax_h, ax_c = axes[0, j], axes[1, j]
        if v.size:
            ax_h.hist(v, bins=min(30, max(5, v.size // 5)), color="C0", alpha=0.8)
            ax_c.step(v, np.arange(1, v.size + 1) / v.size, where="post", color="C0")
            for q, ls in zip(quantiles, (":", "--", ":")):
                ax_c.axvline(np.quantile(v, q), color="k", ls=ls, lw=0.8)
        ax_h.set_title(f"{len(ok)} of {len(rows)} runs held", fontsize=9)
        ax_h.set_ylabel("runs [count]")
        ax_h.set_xlabel(labels[k])
        ax_c.set_xlabel(labels[k])
        ax_c.set_ylabel(f"fraction of held runs {DIMENSIONLESS}")
        ax_c.set_ylim(0, 1.02)
        for ax in (ax_h, ax_c):
            ax.grid(alpha=0.3)
    fig.suptitle(f"{title}: distributions (ECDF lines at 5, 50, 95 %)", fontsize=10)
    tight_layout(fig)
    p1 = out / "montecarlo-distributions.png"
    save(fig, p1)

    keys = [k for k in (rows[0]["params"] if rows else []) if k not in skip_keys]  # a seed is no axis
    ncol = min(3, max(1, len(keys)))
    nrow = max(1, math.ceil(len(keys) / ncol))
    fig, axes = subplots(nrow, ncol, figsize=(4.2 * ncol, 3.3 * nrow), squeeze=False)
    finite = [r[metric] for r in ok if math.isfinite(r[metric])]
    top = (max(finite) * 2 if finite else 1.0)
    colours = {"ok": "C0", "diverged": "C3", "invalid": "C7"}
    for ax, key in zip(axes.flat, keys):
        x, cats = _numeric([r["params"][key] for r in rows])
        for status, c in colours.items():
            sel = np.array([r["status"] == status for r in rows])
            if not sel.any():
                continue
            y = np.array([r[metric] if status == "ok" and math.isfinite(r[metric]) else top for r in rows])[sel]
            ax.scatter(x[sel], y, s=12, color=c, marker="o" if status == "ok" else "x",
                       label=status if status == "ok" else f"{status} (plotted at top)")
        if cats is not None:
            ax.set_xticks(range(len(cats)), cats, fontsize=7)
        elif key in log_keys and (x > 0).all():
            ax.set_xscale("log")
            _label_log(ax.xaxis, x)
        if finite and min(finite) > 0:
            ax.set_yscale("log")
            _label_log(ax.yaxis, finite + [top] if len(ok) < len(rows) else finite)
        ax.set_xlabel(f"{key} [{key_units[key]}]" if key_units.get(key) else f"{key} [SI]")
        ax.set_ylabel(label(metric, units.get(metric)))
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(keys):]:
        ax.axis("off")
    if keys:
        axes.flat[0].legend(fontsize=7, loc="best")
    fig.suptitle(f"{title}: {metric} against each varied key", fontsize=10)
    tight_layout(fig)
    p2 = out / "montecarlo-scatter.png"
    save(fig, p2)
    return [p1, p2]


def _label_log(axis, values) -> None:
    """Label a log axis along its whole length: at 1, 2 and 5 times each power of ten over a wide
    range, at every integer multiple over less than two decades (the default labels only the
    powers of ten, so a range within one decade showed one label)."""
    from matplotlib import ticker

    v = np.asarray([x for x in values if np.isfinite(x) and x > 0], dtype=float)
    decades = np.log10(v.max() / v.min()) if v.size else 3.0
    if decades < 1:   # within a decade: a few round values spread over the range
        ticks = [x for x in ticker.MaxNLocator(5).tick_values(v.min(), v.max()) if x > 0]
        axis.set_major_locator(ticker.FixedLocator(ticks))
    else:
        subs = tuple(float(k) for k in range(1, 10)) if decades < 2 else (1.0, 2.0, 5.0)
        axis.set_major_locator(ticker.LogLocator(base=10, subs=subs))
    axis.set_major_formatter(ticker.FuncFormatter(lambda x, _: f"{x:.2g}"))
    axis.set_minor_locator(ticker.LogLocator(base=10, subs=tuple(float(k) for k in range(1, 10))))
    axis.set_minor_formatter(ticker.NullFormatter())
