"""The outputs of a tuning study: the tuned experiment as TOML, the summary, the held-out table,
the files written (the figures drawn by the functions handed in), and `tune` from study to files."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Callable



from .search import TuneResult, evaluate_held_out, run
from .study import load, tuned_config
from .summary import heldout_table, summary

__all__ = ["dumps_toml", "write_outputs", "tune"]

# ---------------------------------------------------------------- outputs

_BARE = set("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-")


def _toml_key(k: str) -> str:
    return k if k and set(k) <= _BARE else json.dumps(k)


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{_toml_key(k)} = {_toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(f"no TOML value for {type(v).__name__}")


def dumps_toml(cfg: dict) -> str:
    """A configuration as TOML text that reads back to the same dict.

    Parameters
    ----------
    cfg : dict
        Tables, arrays of tables, numbers (floats by their shortest repr), strings, booleans, lists.

    Returns
    -------
    str
    """
    lines: list[str] = []

    def is_table_array(v):
        return isinstance(v, list) and v and all(isinstance(x, dict) for x in v)

    def emit(tbl: dict, path: list[str], header: str | None) -> None:
        if header is not None:
            if lines:
                lines.append("")
            lines.append(header)
        for k, v in tbl.items():
            if not isinstance(v, dict) and not is_table_array(v):
                lines.append(f"{_toml_key(k)} = {_toml_value(v)}")
        for k, v in tbl.items():
            p = path + [_toml_key(k)]
            if isinstance(v, dict):
                emit(v, p, f"[{'.'.join(p)}]")
            elif is_table_array(v):
                for item in v:
                    emit(item, p, f"[[{'.'.join(p)}]]")

    emit(cfg, [], None)
    return "\n".join(lines) + "\n"


def write_outputs(res: TuneResult, out: str | Path, figures: dict[str, Callable] | None = None) -> list[Path]:
    """Write the outputs of a search.

    Parameters
    ----------
    res : TuneResult
        The result (after :func:`evaluate_held_out` for the held-out table and figure).
    out : str or Path
        The folder: tuned.toml, summary.json, tune-convergence.png and, with held-out scenarios,
        tune-heldout.md and tune-heldout.png.
    figures : dict of str to callable, optional
        The functions that draw the figures, ``"convergence"`` and ``"heldout"``, each called with
        the result and the figure's path and returning the path (`adaptfuzz.reports.TUNE_FIGURES`);
        without them no figure is drawn.

    Returns
    -------
    list of Path
        The files written.
    """
    out = Path(out)
    figures = figures or {}
    out.mkdir(parents=True, exist_ok=True)
    tn = res.tune
    files = []
    head = [f"# {tn.start.name} tuned by adaptfuzz: study {tn.name}, seed {tn.seed}, {res.evaluations} simulations "
            f"({res.generations} generations).",
            f"# Objective on the {tn.n_training} training scenarios: {summary(res)['objective']} = {res.best['objective']:.6g} "
            f"(start: {res.start['objective']:.6g}).",
            *[f"#   {p.key} = {res.best['params'][p.key]!r} (start {p.start!r}, bounds [{p.low:g}, {p.high:g}], {p.scale})"
              for p in tn.parameters]]
    cfg = tuned_config(tn, res.best["params"])
    cfg["description"] = f"{tn.start.config.get('description', tn.start.name)}, tuned ({tn.name})"
    text = "\n".join(head) + "\n" + dumps_toml(cfg)
    p = out / "tuned.toml"
    p.write_text(text)
    files.append(p)
    p = out / "summary.json"
    p.write_text(json.dumps(summary(res), indent=2) + "\n")
    files.append(p)
    if "convergence" in figures:
        files.append(figures["convergence"](res, out / "tune-convergence.png"))
    if res.held_out:
        p = out / "tune-heldout.md"
        p.write_text(heldout_table(res))
        files.append(p)
        if "heldout" in figures:
            files.append(figures["heldout"](res, out / "tune-heldout.png"))
    res.files = files
    return files


def tune(experiment, study=None, *, budget: int | None = None, out: str | Path | None = None, executor=None,
         progress: Callable[[dict], None] | None = None, seed: int | None = None,
         figures: dict[str, Callable] | None = None) -> TuneResult:
    """Tune an experiment: load the study, search, evaluate on the held-out scenarios, write the outputs.

    Parameters
    ----------
    experiment : str, Path or Experiment
        A packaged study ("paper-literal-tune"), a packaged experiment, a TOML path or an Experiment.
    study : str, Path or dict, optional
        The ``[tune]`` table from this file, packaged study or dict instead.
    budget : int, optional
        Simulations to spend (candidates x training scenarios); default the study's.
    out : str or Path, optional
        The folder for tune.db (resumable), tuned.toml, summary.json, the table and the figures;
        without it the database is temporary and nothing is written.
    executor : concurrent.futures.Executor, optional
        Runs the batches instead of the local core.
    progress : callable, optional
        Called after each generation (see :func:`run`).
    seed : int, optional
        The CMA-ES seed; default the study's.
    figures : dict of str to callable, optional
        The functions that draw the figures (see `write_outputs`; `adaptfuzz.tune` hands in
        `adaptfuzz.reports.TUNE_FIGURES`).

    Returns
    -------
    TuneResult
    """
    tn = load(experiment, study, budget=budget, seed=seed)
    if out is not None:
        res = run(tn, Path(out) / "tune.db", executor=executor, progress=progress)
        evaluate_held_out(res, executor=executor)
        write_outputs(res, out, figures)
        return res
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:     # without ``out``: a database for this call only
        res = run(tn, Path(tmp) / "tune.db", executor=executor, progress=progress)
        evaluate_held_out(res, executor=executor)
    res.db = None
    return res
