"""The adaptation-gain sweep: steady error and divergence against gamma, the smallest gamma that holds."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from ..config import Experiment
from ..simulation import simulate_many


def gamma_sweep(experiment: Experiment, gammas, *, theta0: str = "zeros", progress: bool = False, csv_path: Path | None = None) -> dict:
    """Run an experiment for each adaptation gain and find the smallest gamma that holds.

    Each run sets a scalar Gamma = gamma I and records status, divergence time and steady metrics.
    The smallest gamma that holds is the first gamma of the grid, in increasing order, from which
    every larger gamma of the grid also ends "ok" (so that an isolated lucky run below the
    threshold does not count). The runs go in parallel in the core.

    Parameters
    ----------
    experiment : Experiment
        The experiment (an adaptive controller with a ``gamma`` key).
    gammas : array_like
        The grid (sorted here).
    theta0 : str, default "zeros"
        Theta-hat(0) of every run: "zeros", "random" or "config" (keep the file's).
    progress : bool, default False
        Show a progress bar (tqdm).
    csv_path : Path, optional
        A CSV file the rows are appended to as they finish.

    Returns
    -------
    dict
        ``experiment`` (its name), ``theta0``, ``rows`` (gamma, status, diverged_at,
        rms_e1_steady, max_abs_e1_steady, max_abs_u per run, in increasing gamma) and
        ``gamma_min`` (None when the largest gamma fails).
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


def write_gamma_study(study: dict, out: Path, figure=None) -> list[Path]:
    """Write a sweep as gamma_sweep.json and, with ``figure``, gamma_sweep.png.

    Parameters
    ----------
    study : dict
        The result of `gamma_sweep`.
    out : Path
        The folder (created if absent).
    figure : callable, optional
        Draws the figure: called with the sweep and the file's path, returns the path
        (`adaptfuzz.reports.gamma_figure`); without it no figure is drawn.

    Returns
    -------
    list of Path
        The files written.
    """
    out.mkdir(parents=True, exist_ok=True)
    written = []
    if figure is not None:
        written.append(figure(study, out / "gamma_sweep.png"))
    p = out / "gamma_sweep.json"
    clean = [{k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in r.items()} for r in study["rows"]]
    p.write_text(json.dumps({**study, "rows": clean}, indent=2) + "\n")
    return written + [p]
