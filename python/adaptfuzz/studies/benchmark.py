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
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Callable


from ..config import Experiment, suitefile
from ..config.suitefile import read_suite
from . import montecarlo

__all__ = ["Cell", "Suite", "COLUMNS", "packaged_suites", "load", "run", "write_table"]

#: The columns of table.csv, in order.
COLUMNS = ["controller", "plant", "scenario", "runs", "pass_rate", "held_rate", "rms_e1_steady", "max_abs_u", "u2_integral", "tv_u",
           "adapted_parameters", "state_size", "memory_bytes"]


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
    """The names of the packaged suites (`adaptfuzz.config.suitefile.packaged_suites`).

    Returns
    -------
    list of str
        One per TOML file in ``adaptfuzz/experiments/benchmarks``.
    """
    return suitefile.packaged_suites()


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
    name, cells, runs, seed, description = read_suite(name_or_path, runs=runs)
    return Suite(name, [Cell(*c) for c in cells], runs, seed, description)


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
