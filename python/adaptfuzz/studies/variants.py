"""``[[compare]]`` variants of an experiment, run side by side: the base and each variant (the base
with a table of dotted keys set), with ||Theta-hat|| and the steady error of each (the drift study
of the robust modifications)::

    [[compare]]
    label = "projection M = 60"
    set = { "controller.modification" = { type = "projection", radius = 60.0 } }
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..analysis import theta_norm
from ..config import ConfigError, Experiment
from ..config.tables import Context, check_keys
from ..simulation import simulate

__all__ = ["variants", "run_variants", "write_variants"]


def variants(experiment: Experiment) -> list[tuple[str, Experiment]]:
    """The ``[[compare]]`` variants of an experiment, each an Experiment.

    Each variant is the base with the variant's ``set`` table of dotted keys applied
    (``{"controller.modification" = {...}}``); the base itself comes first, labelled "base".

    Parameters
    ----------
    experiment : Experiment
        An experiment with ``[[compare]]`` tables (none gives the base only).

    Returns
    -------
    list of (str, Experiment)
        The labelled experiments.

    Raises
    ------
    ConfigError
        When a ``[[compare]]`` table is malformed or sets a key the experiment refuses (the key is
        named as ``compare[i].set.KEY``).
    """
    cfg = experiment.config
    entries = cfg.get("compare", [])
    ctx = Context(experiment.source)
    if not isinstance(entries, list) or not all(isinstance(c, dict) for c in entries):
        raise ctx.error("compare", "must be an array of tables ([[compare]])")
    base = Experiment.from_dict({k: v for k, v in cfg.items() if k != "compare"}, source=experiment.source)
    out = [("base", base)]
    for i, c in enumerate(entries):
        check_keys(c, ["label", "set"], f"compare[{i}]", ctx)
        label = c.get("label", f"variant {i + 1}")
        sets = c.get("set", {})
        if not isinstance(sets, dict):
            raise ctx.error(f"compare[{i}].set", "must be a table of dotted keys and values")
        try:
            out.append((str(label), base.with_overrides(sets)))
        except ConfigError as exc:
            raise ctx.error(f"compare[{i}].set.{exc.key}" if exc.key else f"compare[{i}].set", exc.reason) from None
    return out


def run_variants(experiment: Experiment) -> tuple[list, list[dict]]:
    """Run the base and every variant.

    Parameters
    ----------
    experiment : Experiment
        An experiment with ``[[compare]]`` tables.

    Returns
    -------
    runs : list of (str, Result)
        The labelled runs.
    rows : list of dict
        One per variant: label, status, diverged_at, steady RMS error (None when not finite),
        largest and final ||Theta-hat||.
    """
    runs = [(label, simulate(v)) for label, v in variants(experiment)]
    rows = []
    for label, r in runs:
        n = theta_norm(r.theta)
        rms = r.metrics.get("rms_e1_steady")
        rows.append({"label": label, "status": r.status, "verdict": r.verdict, "diverged_at": r.diverged_at,
                     "rms_e1_steady": rms if rms is not None and np.isfinite(rms) else None,
                     "max_theta_norm": float(n.max()), "final_theta_norm": float(n[-1])})
    return runs, rows


def write_variants(experiment: Experiment, out: Path, figure=None) -> tuple[list[Path], list[dict]]:
    """Run the variants and write compare.json and, with ``figure``, theta_norms.png.

    Parameters
    ----------
    experiment : Experiment
        An experiment with ``[[compare]]`` tables.
    out : Path
        The folder (created if absent).
    figure : callable, optional
        Draws the figure: called with the runs (label -> Result) and the file's path, returns the
        path (`adaptfuzz.reports.theta_norms`); without it no figure is drawn.

    Returns
    -------
    files : list of Path
        The files written.
    rows : list of dict
        The rows of `run_variants`.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    runs, rows = run_variants(experiment)
    p = out / "compare.json"
    p.write_text(json.dumps(rows, indent=2) + "\n")
    written = [p]
    if figure is not None:
        written.append(figure(runs, out / "theta_norms.png"))
    return written, rows
