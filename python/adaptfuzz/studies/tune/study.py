"""A tuning study: its parameters and their search boxes, the objective's terms, the constraints, the
scenarios, and the study built from the ``[tune]`` table that `adaptfuzz.config.tunefile` reads and checks."""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ...config import Experiment
from ...config.documents import AGGREGATES, SCALES
from .. import montecarlo
from ...config.tunefile import read_tune, tune_table

__all__ = ["Parameter", "Term", "Constraint", "Tune", "load", "from_table", "aggregate", "PENALTY", "AGGREGATES", "SCALES"]

#: SCALES (how a coordinate in [0, 1] maps onto [low, high]) and AGGREGATES (of a metric over the
#: scenarios) are declared with the tuning table, in `adaptfuzz.config.documents`.
#: The value of an infeasible candidate is PENALTY x (1 + its total violation): above any feasible
#: objective, and ordered by the violation (a sum would lose it to rounding).
PENALTY = 1e30



# ---------------------------------------------------------------- the study's parts

@dataclass(frozen=True)
class Parameter:
    """A dotted key searched over [low, high] on a scale.

    Parameters
    ----------
    key : str
        The dotted key (``controller.design.q[0]``).
    low, high : float
        The bounds (integers for the integer scale).
    scale : str
        "linear", "log" or "integer" (see SCALES).
    start : float
        The key's value at the start of the search.
    """

    key: str
    low: float
    high: float
    scale: str
    start: float

    def value(self, x: float) -> float | int:
        """The key's value at a coordinate.

        Parameters
        ----------
        x : float
            The coordinate in [0, 1] (clipped into it).

        Returns
        -------
        float or int
            low at 0, high at 1; log-spaced on the log scale; equal cells per integer.
        """
        x = min(max(float(x), 0.0), 1.0)
        if self.scale == "log":
            return float(math.exp(math.log(self.low) + x * (math.log(self.high) - math.log(self.low))))
        if self.scale == "integer":
            return int(min(max(math.floor(self.low + x * (self.high - self.low + 1)), self.low), self.high))
        return float(self.low + x * (self.high - self.low))

    def unit(self, v: float) -> float:
        """The coordinate of a value, the inverse of :meth:`value`.

        Parameters
        ----------
        v : float
            A value of the key (an integer maps to its cell's centre).

        Returns
        -------
        float
            The coordinate, in [0, 1] for a value within the bounds.
        """
        if self.scale == "log":
            return (math.log(v) - math.log(self.low)) / (math.log(self.high) - math.log(self.low))
        if self.scale == "integer":
            return (v - self.low + 0.5) / (self.high - self.low + 1)
        return (v - self.low) / (self.high - self.low)

    def spec(self) -> dict:
        """The parameter as data.

        Returns
        -------
        dict
            bounds, scale and start.
        """
        return {"bounds": [self.low, self.high], "scale": self.scale, "start": self.start}


@dataclass(frozen=True)
class Term:
    """A term of the objective: ``weight`` times the aggregate of a metric over the scenarios.

    Parameters
    ----------
    metric : str
        One of adaptfuzz.metrics.KEYS.
    aggregate : str
        One of AGGREGATES.
    q : float, optional
        The quantile's level in [0, 1] (aggregate "quantile" only).
    weight : float
        The term's weight in the objective (> 0).
    """

    metric: str
    aggregate: str
    q: float | None = None
    weight: float = 1.0

    def of(self, rows: list[dict]) -> float:
        """The aggregate of the metric over scenario rows.

        Parameters
        ----------
        rows : list of dict
            One row per scenario, with the metric's key.

        Returns
        -------
        float
            The aggregate (unweighted); infinite when a diverged scenario enters it.
        """
        return aggregate([r[self.metric] for r in rows], self.aggregate, self.q)

    @property
    def label(self) -> str:
        agg = f"{100 * self.q:g} % quantile" if self.aggregate == "quantile" else self.aggregate
        return f"{agg} of {self.metric}"

    def spec(self) -> dict:
        """The term as data.

        Returns
        -------
        dict
            metric, aggregate, q and weight.
        """
        return {"metric": self.metric, "aggregate": self.aggregate, "q": self.q, "weight": self.weight}


@dataclass(frozen=True)
class Constraint:
    """The aggregate of a metric over the scenarios kept at most ``max`` (or at least ``min``).

    Parameters
    ----------
    metric : str
        One of adaptfuzz.metrics.KEYS.
    aggregate : str
        One of AGGREGATES.
    q : float, optional
        The quantile's level (aggregate "quantile" only).
    max, min : float or "reference", optional
        The bounds; "reference" is the reference configuration's aggregate on the same scenarios.
    """

    metric: str
    aggregate: str
    q: float | None = None
    max: float | str | None = None
    min: float | str | None = None

    @property
    def term(self) -> Term:
        return Term(self.metric, self.aggregate, self.q)

    def spec(self) -> dict:
        """The constraint as data.

        Returns
        -------
        dict
            metric, aggregate, q, max and min.
        """
        return {"metric": self.metric, "aggregate": self.aggregate, "q": self.q, "max": self.max, "min": self.min}


def aggregate(values, how: str, q: float | None = None) -> float:
    """An aggregate of values over scenarios.

    Parameters
    ----------
    values : array_like
        One value per scenario (nan is read as inf: a metric a run does not have).
    how : str
        One of AGGREGATES: mean, median, worst (the largest), best (the smallest), quantile.
    q : float, optional
        The quantile's level in [0, 1] (linear interpolation between order statistics).

    Returns
    -------
    float
        The aggregate; inf when an infinite value (a diverged run) enters it, nan for no values.
    """
    v = np.asarray(values, dtype=float)
    if v.size == 0:
        return math.nan
    if np.isnan(v).any():
        v = np.where(np.isnan(v), np.inf, v)
    if how == "mean":
        return float(np.mean(v))
    if how == "worst":
        return float(np.max(v))
    if how == "best":
        return float(np.min(v))
    q = 0.5 if how == "median" else q
    s = np.sort(v)
    pos = q * (s.size - 1)
    lo, hi = int(math.floor(pos)), int(math.ceil(pos))
    if not (math.isfinite(s[lo]) and math.isfinite(s[hi])):
        return math.inf
    return float(s[lo] + (pos - lo) * (s[hi] - s[lo]))


# ---------------------------------------------------------------- the study

@dataclass
class Tune:
    """A tuning study: the start experiment, its parameters, the scenarios, the objective and the
    constraints, and the optimiser's settings (built by :func:`load` or :func:`from_table`).

    Parameters
    ----------
    start : Experiment
        The start of the search ([tune.set] applied).
    parameters : list of Parameter
        The searched keys.
    scenarios : MonteCarlo or None
        The distributions of the scenario draws (None: the nominal experiment only).
    nominal : bool
        Whether the start itself is training scenario 0.
    training, held_out : int
        The number of training and held-out draws.
    objective : list of Term
        Summed with their weights.
    constraints : list of Constraint
        The metric constraints.
    stable : bool
        Every scenario must hold (always true).
    success_required : bool
        Every scenario must meet ``success``.
    success : dict
        Metric -> upper bound: what a successful scenario meets.
    seed : int
        The CMA-ES seed.
    budget : int
        Simulations to spend on the training scenarios.
    sigma : float
        The initial step in the normalised box.
    population : int
        Candidates per generation before any restart.
    restarts : int
        IPOP restarts allowed.
    patience : int
        Generations without improvement that end a restart.
    reference : Experiment, optional
        The configuration compared with.
    name : str
        The study's name.
    source : str, optional
        The file the table came from.
    """

    start: Experiment
    parameters: list[Parameter]
    scenarios: montecarlo.MonteCarlo | None
    nominal: bool
    training: int
    held_out: int
    objective: list[Term]
    constraints: list[Constraint]
    stable: bool
    success_required: bool
    success: dict[str, float]
    seed: int
    budget: int
    sigma: float
    population: int
    restarts: int
    patience: int
    reference: Experiment | None = None
    name: str = "tune"
    source: str | None = None
    _draws: dict = field(default_factory=dict, repr=False)

    @property
    def keys(self) -> list[str]:
        return [p.key for p in self.parameters]

    @property
    def n_training(self) -> int:
        return int(self.nominal) + self.training

    def values(self, x) -> dict[str, Any]:
        """The parameter values at a point of the normalised box.

        Parameters
        ----------
        x : array_like
            A point of [0, 1]^d, one coordinate per parameter.

        Returns
        -------
        dict
            Dotted key -> value.
        """
        return {p.key: p.value(xi) for p, xi in zip(self.parameters, x)}

    def start_unit(self) -> np.ndarray:
        """The start's point in the normalised box.

        Returns
        -------
        numpy.ndarray
            One coordinate per parameter, in [0, 1].
        """
        return np.array([min(max(p.unit(p.start), 0.0), 1.0) for p in self.parameters])

    def draw(self, index: int) -> dict:
        """The varied values of a scenario draw (cached).

        Parameters
        ----------
        index : int
            The Monte Carlo run index of the draw.

        Returns
        -------
        dict
            Dotted key -> drawn value.
        """
        if index not in self._draws:
            self._draws[index] = self.scenarios.draw(index)
        return self._draws[index]

    def scenario_values(self, which: str) -> list[dict]:
        """The overrides of each scenario of a set, in order.

        Parameters
        ----------
        which : str
            "train" (the nominal experiment, then draws 0 .. training-1) or "held" (the next held_out draws).

        Returns
        -------
        list of dict
            One dict of dotted keys per scenario ({} for the nominal one).
        """
        if which == "train":
            out = [{}] if self.nominal else []
            return out + [self.draw(i) for i in range(self.training)]
        return [self.draw(self.training + i) for i in range(self.held_out)]

    def configs(self, base: Experiment, values: dict, which: str) -> list[dict]:
        """The configuration of each scenario of a set for a candidate.

        Parameters
        ----------
        base : Experiment
            The start (or the reference).
        values : dict
            The candidate's parameter values (dotted keys).
        which : str
            "train" or "held".

        Returns
        -------
        list of dict
            One experiment configuration per scenario.
        """
        from ...config.overrides import apply

        cfg = apply(base.config, values, base.source)
        return [apply(cfg, d, base.source) if d else cfg for d in self.scenario_values(which)]

    def spec(self) -> dict:
        """What identifies the study in a database (the budget may grow: it is not part of it).

        Returns
        -------
        dict
            The start, reference, parameters, scenarios, objective, constraints and optimiser settings.
        """
        sc = self.scenarios.spec() if self.scenarios is not None else None
        return {"start": _jsonable(self.start.config), "reference": _jsonable(self.reference.config) if self.reference else None,
                "parameters": {p.key: p.spec() for p in self.parameters},
                "scenarios": {"vary": sc and sc["vary"], "seed": sc and sc["seed"], "nominal": self.nominal,
                              "training": self.training, "held_out": self.held_out},
                "objective": [t.spec() for t in self.objective], "constraints": [c.spec() for c in self.constraints],
                "stable": self.stable, "success_required": self.success_required, "success": self.success,
                "optimiser": {"seed": self.seed, "sigma": self.sigma, "population": self.population,
                              "restarts": self.restarts, "patience": self.patience}}

    def fingerprint(self) -> str:
        """The SHA-256 of :meth:`spec`.

        Returns
        -------
        str
            64 hexadecimal digits.
        """
        return hashlib.sha256(json.dumps(self.spec(), sort_keys=True).encode()).hexdigest()


def _jsonable(v):
    return json.loads(json.dumps(v, sort_keys=True, default=str))


# ---------------------------------------------------------------- loading

def _scenarios(start: Experiment, table: dict, source: str | None) -> montecarlo.MonteCarlo:
    return montecarlo.MonteCarlo.from_table(start, table, source=source, name=f"{start.name}-scenarios")


def from_table(start: Experiment, table: dict, *, source: str | None = None, folder: Path | None = None,
               name: str | None = None, budget: int | None = None, seed: int | None = None) -> Tune:
    """A study from a ``[tune]`` table.

    Parameters
    ----------
    start : Experiment
        The base experiment, before ``[tune.set]``.
    table : dict
        The ``[tune]`` table.
    source : str, optional
        The file the table came from (for messages).
    folder : Path, optional
        The folder that relative paths in the table (reference, scenario study) start from.
    name : str, optional
        The study's name (default: the start's name + "-tune").
    budget, seed : int, optional
        Override the table's.

    Returns
    -------
    Tune

    Raises
    ------
    ConfigError
        Naming the dotted key and the file of the first value refused (`adaptfuzz.config.tunefile`).
    """
    v = tune_table(start, table, _scenarios, source=source, folder=folder, budget=budget, seed=seed)
    return Tune(v["start"], [Parameter(*p) for p in v["parameters"]], v["scenarios"], v["nominal"], v["training"],
                v["held_out"], [Term(*t) for t in v["terms"]], [Constraint(*c) for c in v["constraints"]], v["stable"],
                v["success_required"], v["success"], v["seed"], v["budget"], v["sigma"], v["population"], v["restarts"],
                v["patience"], v["reference"], name or f"{v['start'].name}-tune", source)


def load(experiment: str | Path | Experiment, study: str | Path | dict | None = None, *, budget: int | None = None,
         seed: int | None = None) -> Tune:
    """A tuning study from files.

    Parameters
    ----------
    experiment : str, Path or Experiment
        A packaged experiment, a packaged study ("paper-literal-tune"), a TOML path or an Experiment.
        Its ``[tune]`` table is the study unless ``study`` is given; a study file without ``[plant]``
        names its base with ``tune.experiment``.
    study : str, Path or dict, optional
        A study file, a packaged study or the ``[tune]`` table itself.
    budget, seed : int, optional
        Override the table's.

    Returns
    -------
    Tune

    Raises
    ------
    ConfigError
        When a file cannot be found or read, or the study is invalid (`adaptfuzz.config.tunefile`).
    """
    base, table, table_src, folder, name = read_tune(experiment, study)
    return from_table(base, table, source=table_src, folder=folder, name=name, budget=budget, seed=seed)


def tuned_config(tn: Tune, values: dict) -> dict:
    """The start configuration with the tuned values set (no [tune] table)."""
    from ...config.overrides import apply

    cfg = apply(tn.start.config, values, tn.start.source)
    cfg.pop("tune", None)
    cfg["name"] = f"{tn.start.name}-tuned"
    return cfg


def tuned_experiment(tn: Tune, values: dict) -> Experiment:
    return Experiment.from_dict(tuned_config(tn, values), tn.start.source)
