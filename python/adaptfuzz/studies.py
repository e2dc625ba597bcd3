"""Parameter studies built on simulate(): the adaptation-gain sweep of the paper experiment."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from .config import Experiment
from .simulation import simulate_many


def gamma_sweep(experiment: Experiment, gammas, *, theta0: str = "zeros", progress: bool = False, csv_path: Path | None = None) -> dict:
    """Run ``experiment`` for each gamma (scalar Gamma = gamma I) and record status, divergence
    time and steady metrics. ``theta0``: "zeros", "random" or "config" (keep the file's).

    The smallest gamma that holds is the first gamma of the grid, in increasing order, from
    which every larger gamma of the grid also ends "ok" (so that an isolated lucky run below the
    threshold does not count). The runs go in parallel in the core; rows are appended to ``csv_path``
    as they finish.
    """
    gammas = np.sort(np.asarray(gammas, dtype=float))
    over = {} if theta0 == "config" else {"controller.theta0": theta0}
    rows = []
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(gammas), desc="gamma sweep", unit="run")
    writer = fh = None
    if csv_path is not None:
        csv_path.parent.mkdir(parents=True, exist_ok=True)
        fh = open(csv_path, "w", newline="")
        writer = csv.writer(fh)
        writer.writerow(["gamma", "status", "diverged_at", "rms_e1_steady", "max_abs_e1_steady", "max_abs_u"])

    def record(_, r):
        row = {"gamma": float(r.experiment.config["controller"]["gamma"]), "status": r.status, "diverged_at": r.diverged_at,
               **{k: r.metrics[k] for k in ("rms_e1_steady", "max_abs_e1_steady", "max_abs_u")}}
        rows.append(row)
        if writer:
            writer.writerow([row[k] for k in ("gamma", "status", "diverged_at", "rms_e1_steady", "max_abs_e1_steady", "max_abs_u")])
            fh.flush()
        if bar:
            bar.update(1)

    try:
        simulate_many([experiment.with_overrides({**over, "controller.gamma": float(g)}) for g in gammas],
                      on_result=record, keep=False)
    finally:
        if bar:
            bar.close()
        if fh:
            fh.close()
    ok = np.array([r["status"] == "ok" for r in rows])
    gamma_min = None
    for i in range(len(rows)):
        if ok[i:].all():
            gamma_min = rows[i]["gamma"]
            break
    return {"experiment": experiment.name, "theta0": theta0, "rows": rows, "gamma_min": gamma_min}


def write_gamma_study(study: dict, out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    rows = study["rows"]
    g = np.array([r["gamma"] for r in rows])
    rms = np.array([r["rms_e1_steady"] for r in rows])
    ok = np.array([r["status"] == "ok" for r in rows])
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.loglog(g[ok], rms[ok], "o-", label="holds (status ok)")
    if (~ok).any():
        ymax = np.nanmax(rms[ok]) if ok.any() else 1.0
        ax.plot(g[~ok], np.full((~ok).sum(), ymax * 2), "x", color="C3", label="falls (diverged)")
    if study["gamma_min"] is not None:
        ax.axvline(study["gamma_min"], color="k", ls="--", lw=0.8, label=f"smallest gamma that holds: {study['gamma_min']:.3g}")
    ax.set_xlabel(r"adaptation gain $\gamma$ ($\Gamma = \gamma I$)")
    ax.set_ylabel(r"steady RMS $|e_1|$, $t \geq 5$ s [rad]")
    ax.set_title(f"{study['experiment']}: steady error against gamma, " + r"$\hat\Theta(0)$ = " + study["theta0"])
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    p1 = out / "gamma_sweep.png"
    fig.savefig(p1, dpi=110)
    plt.close(fig)
    p2 = out / "gamma_sweep.json"
    clean = [{k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in r.items()} for r in rows]
    p2.write_text(json.dumps({**study, "rows": clean}, indent=2) + "\n")
    return [p1, p2]
