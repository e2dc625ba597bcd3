"""Benchmarks: controllers x plants x scenarios, each cell a Monte Carlo study over initial states
(and noise seeds) on the study machinery, summarised in one table.

A suite is a TOML file (the packaged ones are in ``adaptfuzz/experiments/benchmarks``)::

    name = "literature"
    runs = 8                     # Monte Carlo runs per cell
    seed = 1
    [plants.pendulum]            # a base experiment: its tables (or ``experiment = "paper"``) ...
    experiment = "paper"
    set = { "simulation.t_end" = 20.0 }
    vary = { "initial.x0[0]" = { uniform = [0.1, 0.4] } }    # ... what each run draws
    [plants.pendulum.controllers.mrac]                          # ... each controller's table
    type = "mrac"
    [plants.pendulum.scenarios]                                 # ... and each scenario's overrides
    nominal = {}
    "sensor noise" = { "sensor.noise_std" = [0.01, 0.05], "sensor.seed" = 0 }

Each cell is the base experiment with the controller's table and the scenario's overrides; its study
runs into ``DIR/cells/<plant>.<controller>.<scenario>.db`` (SQLite), so a run of the suite that is
interrupted resumes where it stopped and a finished cell is read, not run again. A scenario that
sets ``sensor.seed`` draws a fresh noise seed per run. ``table.csv`` has a row per cell: the pass
rate (runs that held and met the base's ``[metrics]`` bounds), the medians over the runs that held
of the steady-state error, the largest input, the control energy and the input's total variation,
and the controller's complexity (adapted parameters, its internal state, the bytes of both).
"""

from __future__ import annotations

import csv
import math
import re
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Callable

import numpy as np

from ..config import ConfigError, Experiment
from ..config.overrides import apply as apply_overrides
from . import montecarlo

__all__ = ["Cell", "Suite", "COLUMNS", "packaged_suites", "load", "run", "write_table", "write_figures"]

#: The columns of table.csv, in order.
COLUMNS = ["controller", "plant", "scenario", "runs", "pass_rate", "held_rate", "rms_e1_steady", "max_abs_u", "u2_integral", "tv_u",
           "adapted_parameters", "state_size", "memory_bytes"]

_SUITE_KEYS = ("name", "description", "runs", "seed", "plants")
_PLANT_KEYS = ("experiment", "set", "vary", "controllers", "scenarios", *(k for k in ("plant", "reference", "disturbance", "initial",
               "simulation", "sensor", "actuator", "metrics", "description", "name")))


@dataclass
class Cell:
    """One cell of a suite: a plant, a controller and a scenario, and the experiment they make.

    Parameters
    ----------
    plant, controller, scenario : str
        The names the suite gives them.
    experiment : Experiment
        The base experiment of the cell's study.
    vary : dict
        The ``[montecarlo.vary]`` table of its study.
    noise_seed : bool
        Whether each run draws a fresh ``sensor.seed``.
    """

    plant: str
    controller: str
    scenario: str
    experiment: Experiment
    vary: dict
    noise_seed: bool

    @property
    def file_stem(self) -> str:
        """The cell's name in file names: ``plant.controller.scenario`` with spaces as dashes."""
        return ".".join(re.sub(r"[^A-Za-z0-9_+-]+", "-", s) for s in (self.plant, self.controller, self.scenario))


@dataclass
class Suite:
    """A benchmark suite: its cells and the Monte Carlo settings shared by them.

    Parameters
    ----------
    name : str
        The suite's name.
    cells : list of Cell
        The cells in the file's order (plant, then controller, then scenario).
    runs : int
        Runs per cell.
    seed : int
        The studies' seed.
    description : str
        One line on what the suite measures.
    """

    name: str
    cells: list[Cell]
    runs: int
    seed: int
    description: str = ""


def packaged_suites() -> list[str]:
    """The names of the packaged suites.

    Returns
    -------
    list of str
        One per TOML file in ``adaptfuzz/experiments/benchmarks``.
    """
    folder = resources.files("adaptfuzz") / "experiments" / "benchmarks"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def _read(name_or_path: str | Path) -> tuple[dict, str]:
    path = Path(name_or_path)
    if str(name_or_path) in packaged_suites():
        res = resources.files("adaptfuzz") / "experiments" / "benchmarks" / f"{name_or_path}.toml"
        text, source = res.read_text(), f"benchmarks/{name_or_path}.toml"
    elif path.suffix == ".toml" and path.is_file():
        text, source = path.read_text(), str(path)
    else:
        raise ConfigError("SUITE", f"no packaged suite or TOML file {str(name_or_path)!r}; packaged: {', '.join(packaged_suites())}")
    try:
        return tomllib.loads(text), source
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError("SUITE", f"{source}: {exc}") from None


def _table(v, key: str, source: str) -> dict:
    if not isinstance(v, dict):
        raise ConfigError(key, f"must be a table, got {v!r}", source)
    return v


def load(name_or_path: str | Path, *, runs: int | None = None) -> Suite:
    """Read a suite and build its cells.

    Parameters
    ----------
    name_or_path : str or Path
        A packaged suite's name (`packaged_suites`) or a TOML file.
    runs : int, optional
        Runs per cell, replacing the suite's ``runs``.

    Returns
    -------
    Suite
        The suite.

    Raises
    ------
    ConfigError
        For an unknown suite or key, or a cell whose experiment does not build (the key is named
        with its plant, controller and scenario).
    """
    doc, source = _read(name_or_path)
    for k in doc:
        if k not in _SUITE_KEYS:
            raise ConfigError(k, f"unknown key; expected one of {', '.join(_SUITE_KEYS)}", source)
    runs = doc.get("runs", 8) if runs is None else runs
    if not isinstance(runs, int) or isinstance(runs, bool) or runs < 1:
        raise ConfigError("runs", f"must be an integer > 0, got {runs!r}", source)
    seed = doc.get("seed", 0)
    cells = []
    for pname, pt in _table(doc.get("plants", {}), "plants", source).items():
        pt = _table(pt, f"plants.{pname}", source)
        for k in pt:
            if k not in _PLANT_KEYS:
                raise ConfigError(f"plants.{pname}.{k}", f"unknown key; expected one of {', '.join(_PLANT_KEYS)}", source)
        if "experiment" in pt:
            base = Experiment.load(pt["experiment"]).config
        else:
            base = {"name": pname}
        base = {**base, **{k: v for k, v in pt.items() if k not in ("experiment", "set", "vary", "controllers", "scenarios")}}
        base.pop("compare", None), base.pop("montecarlo", None), base.pop("tune", None)
        base = apply_overrides(base, _table(pt.get("set", {}), f"plants.{pname}.set", source), source)
        vary = _table(pt.get("vary", {}), f"plants.{pname}.vary", source)
        scenarios = _table(pt.get("scenarios", {"nominal": {}}), f"plants.{pname}.scenarios", source)
        for cname, ct in _table(pt.get("controllers", {}), f"plants.{pname}.controllers", source).items():
            for sname, st in scenarios.items():
                where = f"plants.{pname}.controllers.{cname} in scenario {sname!r}"
                try:
                    cfg = apply_overrides({**base, "name": f"{pname}.{cname}.{sname}", "controller": _table(ct, where, source)},
                                          _table(st, f"plants.{pname}.scenarios.{sname}", source), source)
                    exp = Experiment.from_dict(cfg, source)
                    exp.built
                except ConfigError as exc:
                    raise ConfigError(exc.key, f"{exc.reason} ({where})", source) from None
                cells.append(Cell(pname, cname, sname, exp, vary, "sensor.seed" in st))
    if not cells:
        raise ConfigError("plants", "the suite has no cell (give each plant its controllers)", source)
    return Suite(str(doc.get("name", Path(source).stem)), cells, runs, seed, str(doc.get("description", "")))


def _complexity(exp: Experiment) -> dict:
    c = exp.built.controller.controller
    # the pickled running state: Theta-hat and the internal state beyond it
    saved = c.__reduce__()[2]
    params, state = len(saved["theta"]), len(saved["state"])
    return {"adapted_parameters": params, "state_size": state, "memory_bytes": 8 * (params + state)}


def run_cell(cell: Cell, suite: Suite, folder: Path, executor=None) -> dict:
    """Run (or resume) one cell's study and summarise it.

    Parameters
    ----------
    cell : Cell
        The cell.
    suite : Suite
        Its suite (runs and seed).
    folder : Path
        Where its database goes (``cells/<stem>.db``).
    executor : optional
        An executor for the study's chunks (`adaptfuzz.studies.executors`).

    Returns
    -------
    dict
        The cell's row of table.csv (`COLUMNS`).
    """
    mc = montecarlo.MonteCarlo.from_table(cell.experiment, {"runs": suite.runs, "seed": suite.seed, "vary": cell.vary,
                                                             "vary_noise_seed": cell.noise_seed}, name=cell.file_stem)
    db = folder / "cells" / f"{cell.file_stem}.db"
    db.parent.mkdir(parents=True, exist_ok=True)
    montecarlo.run(mc, db, executor=executor)
    _, rows = montecarlo.read_rows(db, runs=suite.runs)
    s = montecarlo.summarize(rows, criteria=cell.experiment.built.criteria)
    med = {k: s["quantiles"][k]["50%"] for k in ("rms_e1_steady", "max_abs_u", "u2_integral", "tv_u")}
    return {"controller": cell.controller, "plant": cell.plant, "scenario": cell.scenario, "runs": s["runs"],
            "pass_rate": s["verdicts"]["pass"] / s["runs"], "held_rate": s["success_rate"], **med, **_complexity(cell.experiment)}


def run(suite: Suite, out: str | Path, *, executor=None, on_cell: Callable[[int, dict], None] | None = None) -> list[dict]:
    """Run every cell of a suite (resuming finished ones) and write ``table.csv``.

    Parameters
    ----------
    suite : Suite
        The suite.
    out : str or Path
        The output folder.
    executor : optional
        An executor for the studies' chunks.
    on_cell : callable, optional
        ``on_cell(index, row)`` after each cell.

    Returns
    -------
    list of dict
        The rows of the table.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for i, cell in enumerate(suite.cells):
        rows.append(run_cell(cell, suite, out, executor))
        if on_cell is not None:
            on_cell(i, rows[-1])
    write_table(rows, out / "table.csv")
    return rows


def write_table(rows: list[dict], path: str | Path) -> Path:
    """Write the rows as CSV with the `COLUMNS`.

    Parameters
    ----------
    rows : list of dict
        The rows (`run`).
    path : str or Path
        The file.

    Returns
    -------
    Path
        The file written.
    """
    path = Path(path)
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{r[k]:.6g}" if isinstance(r[k], float) else r[k]) for k in COLUMNS})
    return path


def write_figures(rows: list[dict], out: str | Path) -> list[Path]:
    """The pass-rate heat map (controllers x plant and scenario) and the effort against the error.

    Parameters
    ----------
    rows : list of dict
        The rows (`run`).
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
    fig.colorbar(im, ax=ax, label="pass rate")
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
