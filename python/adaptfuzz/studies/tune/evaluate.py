"""Evaluating candidates: configurations simulated as one batch in the core (here or on an executor),
the success of a scenario, the constraints' bounds and a candidate's assessment."""

from __future__ import annotations

import math


from ...config import Experiment
from ...errors import AdaptfuzzError
from ...metrics import KEYS

from .study import Tune, PENALTY

__all__ = ["evaluate_configs"]

# ---------------------------------------------------------------- evaluation

def _row(status: str, diverged_at, reason: str, metrics: dict | None) -> dict:
    return {"status": status, "diverged_at": diverged_at, "reason": reason,
            **{k: (float(metrics[k]) if metrics and k in metrics else math.nan) for k in KEYS}}


def evaluate_configs(items: list[tuple[dict, str | None]]) -> list[dict]:
    """Simulate configurations as one batch in the core (a module-level function, so that an
    executor's workers can run it).

    Parameters
    ----------
    items : list of (dict, str or None)
        Experiment configurations and their source files.

    Returns
    -------
    list of dict
        One row per item: status, diverged_at, reason and every metric; a configuration the loader
        rejects is an "invalid" row with the loader's message.
    """
    from ...simulation import run_chunk, run_inputs

    rows: list[dict | None] = [None] * len(items)
    runs, windows, where = [], [], []
    for i, (cfg, src) in enumerate(items):
        try:
            args, window = run_inputs(Experiment(cfg, src), thin=True)
        except AdaptfuzzError as exc:
            rows[i] = _row("invalid", None, str(exc), None)
            continue
        runs.append(args)
        windows.append(window)
        where.append(i)
    if runs:
        # the metrics are computed in the core, which keeps no log of these runs
        _, found = run_chunk(runs, windows)
        for i, f in zip(where, found):
            rows[i] = _row(f["status"], f["diverged_at"], f["reason"], f["metrics"])
    return rows


def evaluate_batch(items: list[tuple[dict, str | None]], executor) -> list[dict]:
    if executor is None:
        return evaluate_configs(items)
    size = max(1, math.ceil(len(items) / 16))
    futures = [executor.submit(evaluate_configs, items[i:i + size]) for i in range(0, len(items), size)]
    return [row for f in futures for row in f.result()]


def succeeded(tn: Tune, row: dict) -> bool:
    """The scenario held and meets every bound of ``[tune.success]``."""
    return row["status"] == "ok" and all(row[k] <= v for k, v in tn.success.items())


def bounds(tn: Tune, reference_rows: list[dict] | None) -> list[tuple[float | None, float | None]]:
    """The numeric (max, min) of each constraint, "reference" read off the reference's rows."""
    out = []
    for c in tn.constraints:
        pair = []
        for b in (c.max, c.min):
            pair.append(c.term.of(reference_rows) if b == "reference" else b)
        out.append(tuple(pair))
    return out


def assess(tn: Tune, rows: list[dict], limits) -> dict:
    """Objective, constraint values, total violation, feasibility and the value told to CMA-ES."""
    n = len(rows)
    objective = float(sum(t.weight * t.of(rows) for t in tn.objective))
    violation = 0.0
    failed = sum(r["status"] != "ok" for r in rows)
    violation += failed / n      # a diverged or invalid scenario always violates: its metrics mean nothing
    if tn.success_required:
        violation += sum(not succeeded(tn, r) for r in rows) / n
    values = []
    for c, (hi, lo) in zip(tn.constraints, limits):
        v = c.term.of(rows)
        values.append(v)
        for bound, excess in ((hi, lambda b: v - b), (lo, lambda b: b - v)):
            if bound is None:
                continue
            if not math.isfinite(v):
                violation += 1e3
            else:
                violation += max(0.0, excess(bound)) / max(abs(bound), 1e-12)
    feasible = violation == 0.0 and math.isfinite(objective)
    value = objective if feasible else PENALTY * (1.0 + violation)
    return {"objective": objective, "constraints": values, "violation": violation, "feasible": feasible, "value": value,
            "success_rate": sum(succeeded(tn, r) for r in rows) / n, "held": (n - failed) / n}
