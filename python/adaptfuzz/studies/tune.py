"""Tuning: CMA-ES over an experiment's dotted keys, robust over a family of scenarios, under constraints.

A tuning study is the ``[tune]`` table of an experiment file or of a separate study file::

    [tune]
    experiment = "paper"            # the base (a study file without [plant]); a path is relative to the file
    reference = "paper"             # optional: a configuration to compare with (and to bound constraints by)
    seed = 1                        # CMA-ES seed: the same seed gives the same search
    budget = 6000                   # simulations (candidates x training scenarios), --budget overrides
    sigma = 0.25                    # initial step in the normalised [0, 1]^d box
    population = 8                  # candidates per generation (default 4 + 3 ln d)
    restarts = 2                    # IPOP restarts (population doubled each time) on stagnation
    patience = 15                   # generations without improvement that count as stagnation
    [tune.set]                      # overrides of the base: the start of the search
    "controller.design.q" = [1.0, 1.0]
    [tune.parameters]               # dotted keys (list items by index), bounds and scale
    "controller.gamma" = { bounds = [100.0, 1e5], scale = "log" }
    "controller.fuzzy.spans[0]" = { bounds = [0.05, 2.0] }            # scale = "linear" (default)
    "controller.fuzzy.sets" = { bounds = [3, 9], scale = "integer" }
    [tune.scenarios]
    study = "paper-montecarlo"      # the [montecarlo] distributions (or vary = {...} and seed here)
    nominal = true                  # the base itself is training scenario 0
    training = 31                   # draws 0 .. 30 of the study
    held_out = 64                   # draws 31 .. 94: never seen by the search
    [[tune.objective]]              # one or more terms, summed with their weights
    metric = "rms_e1_steady"
    aggregate = "quantile"          # mean, median, worst, best or quantile (with q)
    q = 0.95
    weight = 1.0
    [tune.constraints]
    stable = true                   # every scenario holds (always: a diverged or invalid scenario violates)
    success = false                 # every scenario meets [tune.success]
    max_abs_u = { aggregate = "worst", max = "reference" }   # a number, or the reference's value
    [tune.success]                  # a scenario succeeds when it holds and each metric <= its bound
    rms_e1_steady = 0.01

Scenarios are the Monte Carlo draws of :mod:`adaptfuzz.studies.montecarlo` (a draw depends on (seed,
run index, key) only), applied on top of each candidate's values. The search runs CMA-ES (the
``cmaes`` package) in the box [0, 1]^d, each coordinate mapped onto its key linearly, logarithmically
or to integers; each generation is one batch of simulations (candidates x training scenarios)
through the core's batch (`adaptfuzz.simulation.run_chunk`), here or on an executor. A candidate's value is its objective when it
satisfies every constraint; otherwise ``PENALTY x (1 + total violation)``, so that infeasible candidates
rank after every feasible one, and among themselves by how far they miss (feasible-seeking).

Every generation is committed to SQLite in one transaction (tables ``study``, ``candidates``,
``scenarios``). A resumed run replays the stored generations into a fresh optimiser (the same asks,
told the stored values), so that an interruption, even kill -9, then the same command gives the
same result as one uninterrupted run; a larger budget continues a finished search.
"""

from __future__ import annotations

import difflib
import hashlib
import json
import math
import sqlite3
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np

from ..config import ConfigError, Experiment, packaged_experiments
from ..config.overrides import MISSING, get, parse_key
from ..config.values import as_number
from ..errors import AdaptfuzzError
from ..metrics import KEYS
from ..version import __version__
from . import montecarlo

__all__ = ["Parameter", "Term", "Constraint", "Tune", "TuneResult", "load", "from_table", "run", "evaluate_held_out",
           "tune", "dumps_toml", "write_outputs", "aggregate", "evaluate_configs", "AGGREGATES", "SCALES", "PENALTY"]

#: Scales of a parameter: how a coordinate in [0, 1] maps onto [low, high].
SCALES = ("linear", "log", "integer")
#: Aggregates of a metric over scenarios.
AGGREGATES = ("mean", "median", "worst", "best", "quantile")
#: The value of an infeasible candidate is PENALTY x (1 + its total violation): above any feasible
#: objective, and ordered by the violation (a sum would lose it to rounding).
PENALTY = 1e30

_TUNE_KEYS = ["experiment", "reference", "seed", "budget", "sigma", "population", "restarts", "patience", "set",
              "parameters", "scenarios", "objective", "constraints", "success"]
_SCENARIO_KEYS = ["study", "vary", "seed", "vary_theta0_seed", "vary_noise_seed", "nominal", "training", "held_out"]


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
        from ..config.overrides import apply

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

def _err(key: str, reason: str, source: str | None) -> ConfigError:
    return ConfigError(key, reason, source)


def _check_keys(tbl: dict, allowed: list[str], where: str, source: str | None) -> None:
    for k in tbl:
        if k not in allowed:
            hint = difflib.get_close_matches(k, allowed, n=1)
            raise _err(f"{where}.{k}", "unknown key" + (f"; did you mean {hint[0]!r}?" if hint else f"; expected one of {', '.join(allowed)}"), source)


def _int(tbl: dict, key: str, default: int, minimum: int, where: str, source: str | None) -> int:
    v = tbl.get(key, default)
    if not isinstance(v, int) or isinstance(v, bool) or v < minimum:
        raise _err(f"{where}.{key}", f"must be an integer >= {minimum}, got {v!r}", source)
    return v


def _experiment_at(ref: Any, folder: Path | None, where: str, source: str | None) -> Experiment:
    if not isinstance(ref, str):
        raise _err(where, f"must be a packaged experiment name or a path, got {ref!r}", source)
    if folder is not None and ref not in packaged_experiments() and (folder / ref).is_file():
        ref = str(folder / ref)
    cfg, src, text, _ = montecarlo.read_document(ref)
    if "plant" not in cfg:
        raise _err(where, f"{ref!r} is not an experiment (no [plant] table)", source)
    for k in ("tune", "montecarlo"):
        cfg.pop(k, None)
    return Experiment(cfg, src, text)


def _aggregate_of(tbl: dict, where: str, source: str | None, default: str) -> tuple[str, float | None]:
    how = tbl.get("aggregate", default)
    if how not in AGGREGATES:
        hint = difflib.get_close_matches(str(how), AGGREGATES, n=1)
        raise _err(f"{where}.aggregate", f"unknown aggregate {how!r}" + (f"; did you mean {hint[0]!r}?" if hint else f"; expected one of {', '.join(AGGREGATES)}"), source)
    q = tbl.get("q")
    if how == "quantile":
        qv = as_number(q)
        if qv is None or not 0 <= qv <= 1:
            raise _err(f"{where}.q", f"a quantile needs q in [0, 1], got {q!r}", source)
        return how, qv
    if q is not None:
        raise _err(f"{where}.q", f"q is for aggregate = \"quantile\", not {how!r}", source)
    return how, None


def _metric(name: Any, where: str, source: str | None) -> str:
    if name not in KEYS:
        hint = difflib.get_close_matches(str(name), KEYS, n=1)
        raise _err(where, f"unknown metric {name!r}" + (f"; did you mean {hint[0]!r}?" if hint else f"; expected one of {', '.join(KEYS)}"), source)
    return name


def _parameter(key: str, spec: Any, start_cfg: dict, where: str, source: str | None) -> Parameter:
    if not isinstance(spec, dict):
        raise _err(where, f"must be a table like {{ bounds = [low, high], scale = \"log\" }}, got {spec!r}", source)
    _check_keys(spec, ["bounds", "scale", "start"], where, source)
    try:
        parse_key(key)
    except ConfigError as exc:
        raise _err(where, exc.reason, source) from None
    scale = spec.get("scale", "linear")
    if scale not in SCALES:
        raise _err(f"{where}.scale", f"must be one of {', '.join(SCALES)}, got {scale!r}", source)
    b = spec.get("bounds")
    nums = [as_number(v) for v in b] if isinstance(b, list) else []
    if len(nums) != 2 or any(v is None or not math.isfinite(v) for v in nums) or not nums[0] < nums[1]:
        raise _err(f"{where}.bounds", f"must be two finite numbers [low, high] with low < high, got {b!r}", source)
    lo, hi = nums
    if scale == "log" and not lo > 0:
        raise _err(f"{where}.bounds", f"a log scale needs low > 0, got [{lo:g}, {hi:g}]", source)
    if scale == "integer" and not (lo == int(lo) and hi == int(hi)):
        raise _err(f"{where}.bounds", f"an integer scale needs integer bounds, got [{lo:g}, {hi:g}]", source)
    raw = spec["start"] if "start" in spec else get(start_cfg, key)
    if raw is MISSING:
        raise _err(where, f"the experiment has no key {key}: set it in the experiment or give start = VALUE", source)
    start = as_number(raw)
    if start is None:
        raise _err(where, f"{key} must hold a number to be tuned, the experiment has {raw!r}", source)
    if not lo <= start <= hi:
        raise _err(where, f"the start value {start:g} of {key} lies outside the bounds [{lo:g}, {hi:g}]", source)
    if scale == "integer":
        return Parameter(key, int(lo), int(hi), scale, int(start))
    return Parameter(key, lo, hi, scale, start)


def _constraint(metric: str, spec: Any, where: str, source: str | None) -> Constraint:
    if not isinstance(spec, dict):
        raise _err(where, f"must be a table like {{ aggregate = \"worst\", max = 25.0 }}, got {spec!r}", source)
    _check_keys(spec, ["aggregate", "q", "max", "min"], where, source)
    how, q = _aggregate_of(spec, where, source, "worst")
    bounds = {}
    for side in ("max", "min"):
        v = spec.get(side)
        if v is None or v == "reference":
            bounds[side] = v
            continue
        x = as_number(v)
        if x is None or not math.isfinite(x):
            raise _err(f"{where}.{side}", f"must be a finite number or \"reference\", got {v!r}", source)
        bounds[side] = x
    if bounds["max"] is None and bounds["min"] is None:
        raise _err(where, "give max = NUMBER or min = NUMBER (or \"reference\")", source)
    return Constraint(metric, how, q, bounds["max"], bounds["min"])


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
    """
    if not isinstance(table, dict):
        raise _err("tune", f"must be a table, got {table!r}", source)
    _check_keys(table, _TUNE_KEYS, "tune", source)
    sets = table.get("set", {})
    if not isinstance(sets, dict):
        raise _err("tune.set", f"must be a table of dotted keys, got {sets!r}", source)
    if sets:
        try:
            start = start.with_overrides(sets)
        except ConfigError as exc:
            raise _err(f"tune.set.{exc.key}" if exc.key else "tune.set", exc.reason, source) from None
    reference = None
    if "reference" in table:
        reference = _experiment_at(table["reference"], folder, "tune.reference", source)

    params_tbl = table.get("parameters")
    if not isinstance(params_tbl, dict) or not params_tbl:
        raise _err("tune.parameters", "give at least one parameter, e.g. \"controller.gamma\" = { bounds = [100.0, 1e5], scale = \"log\" }", source)
    parameters = [_parameter(k, v, start.config, f"tune.parameters.{k}", source) for k, v in params_tbl.items()]

    sc = table.get("scenarios", {})
    if not isinstance(sc, dict):
        raise _err("tune.scenarios", f"must be a table, got {sc!r}", source)
    _check_keys(sc, _SCENARIO_KEYS, "tune.scenarios", source)
    nominal = sc.get("nominal", True)
    if not isinstance(nominal, bool):
        raise _err("tune.scenarios.nominal", f"must be true or false, got {nominal!r}", source)
    training = _int(sc, "training", 0, 0, "tune.scenarios", source)
    held_out = _int(sc, "held_out", 0, 0, "tune.scenarios", source)
    mc_table = {k: sc[k] for k in ("vary", "seed", "vary_theta0_seed", "vary_noise_seed") if k in sc}
    scenarios = None
    if "study" in sc:
        if "vary" in sc:
            raise _err("tune.scenarios.vary", "give the distributions either by study = NAME or by vary = {...}, not both", source)
        ref = sc["study"]
        if not isinstance(ref, str):
            raise _err("tune.scenarios.study", f"must be a packaged study name or a path, got {ref!r}", source)
        if folder is not None and ref not in montecarlo.packaged_studies() and (folder / ref).is_file():
            ref = str(folder / ref)
        scfg, ssrc, _, _ = montecarlo.read_document(ref)
        if "montecarlo" not in scfg:
            raise _err("tune.scenarios.study", f"{ref!r} has no [montecarlo] table", source)
        mc_table = {**{k: v for k, v in scfg["montecarlo"].items() if k not in ("experiment", "runs")}, **mc_table}
    if mc_table.get("vary") or any(mc_table.get(f) for f in montecarlo.SEED_KEYS):
        scenarios = montecarlo.MonteCarlo.from_table(start, {**mc_table, "runs": max(1, training + held_out)},
                                                     source=source, name=f"{start.name}-scenarios")
        clash = sorted(set(scenarios.keys) & {p.key for p in parameters})
        if clash:
            raise _err("tune.scenarios", f"{clash[0]} is both tuned and varied; keep one", source)
    elif training or held_out:
        raise _err("tune.scenarios", f"training = {training} and held_out = {held_out} draws need distributions: "
                                     "study = \"paper-montecarlo\" or vary = {...}", source)
    if not nominal and training == 0:
        raise _err("tune.scenarios", "no training scenario: set nominal = true or training >= 1", source)

    obj = table.get("objective", {"metric": "rms_e1_steady", "aggregate": "mean"})
    obj = [obj] if isinstance(obj, dict) else obj
    if not isinstance(obj, list) or not obj or not all(isinstance(t, dict) for t in obj):
        raise _err("tune.objective", f"must be a table (or an array of tables) with metric and aggregate, got {obj!r}", source)
    terms = []
    for i, t in enumerate(obj):
        where = "tune.objective" if len(obj) == 1 else f"tune.objective[{i}]"
        _check_keys(t, ["metric", "aggregate", "q", "weight"], where, source)
        metric = _metric(t.get("metric"), f"{where}.metric", source)
        how, q = _aggregate_of(t, where, source, "mean")
        w = as_number(t.get("weight", 1.0))
        if w is None or not math.isfinite(w) or w <= 0:
            raise _err(f"{where}.weight", f"must be a number > 0, got {t.get('weight')!r}", source)
        terms.append(Term(metric, how, q, w))

    ct = table.get("constraints", {})
    if not isinstance(ct, dict):
        raise _err("tune.constraints", f"must be a table, got {ct!r}", source)
    stable = ct.get("stable", True)
    success_required = ct.get("success", False)
    for k, v in (("stable", stable), ("success", success_required)):
        if not isinstance(v, bool):
            raise _err(f"tune.constraints.{k}", f"must be true or false, got {v!r}", source)
    if not stable:
        raise _err("tune.constraints.stable", "cannot be false: a diverged scenario has no metrics to optimise, "
                                              "so every scenario must hold", source)
    constraints = []
    for k, v in ct.items():
        if k in ("stable", "success"):
            continue
        constraints.append(_constraint(_metric(k, f"tune.constraints.{k}", source), v, f"tune.constraints.{k}", source))
    if reference is None:
        for c in constraints:
            if "reference" in (c.max, c.min):
                raise _err(f"tune.constraints.{c.metric}", "a bound \"reference\" needs tune.reference = EXPERIMENT", source)

    success = table.get("success", {})
    if not isinstance(success, dict):
        raise _err("tune.success", f"must be a table of metric = upper bound, got {success!r}", source)
    succ = {}
    for k, v in success.items():
        _metric(k, f"tune.success.{k}", source)
        x = as_number(v)
        if x is None:
            raise _err(f"tune.success.{k}", f"must be a number, got {v!r}", source)
        succ[k] = x

    seed = table.get("seed", 0) if seed is None else seed
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise _err("tune.seed", f"must be a non-negative integer, got {seed!r}", source)
    budget = table.get("budget", 2000) if budget is None else budget
    if not isinstance(budget, int) or isinstance(budget, bool) or budget < 1:
        raise _err("tune.budget", f"must be an integer >= 1 (simulations), got {budget!r}", source)
    sigma = as_number(table.get("sigma", 0.25))
    if sigma is None or not 0 < sigma <= 1:
        raise _err("tune.sigma", f"must be a number in (0, 1] (a step in the normalised box), got {table.get('sigma')!r}", source)
    d = len(parameters)
    population = _int(table, "population", 4 + int(3 * math.log(d)), 2, "tune", source)
    restarts = _int(table, "restarts", 2, 0, "tune", source)
    patience = _int(table, "patience", 15, 1, "tune", source)
    return Tune(start, parameters, scenarios, nominal, training, held_out, terms, constraints, stable, success_required, succ,
                seed, budget, sigma, population, restarts, patience, reference, name or f"{start.name}-tune", source)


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
    """
    folder = None
    name = None
    if isinstance(experiment, Experiment):
        cfg, src = dict(experiment.config), experiment.source
        table = cfg.pop("tune", None)
        base = Experiment.from_dict(cfg, src)
    else:
        cfg, src, text, folder = montecarlo.read_document(experiment)
        table = cfg.pop("tune", None)
        if "plant" in cfg:
            base = Experiment(cfg, src, text)
        else:
            if table is None and study is None:
                raise ConfigError("", "neither an experiment (no [plant] table) nor a tuning study (no [tune] table)", src)
            if table is None or "experiment" not in table:
                raise ConfigError("tune.experiment", "a study file without an experiment must name its base, e.g. experiment = \"paper\"", src)
            base = _experiment_at(table["experiment"], folder, "tune.experiment", src)
            name = cfg.get("name")
    table_src = src
    if study is not None:
        if isinstance(study, dict):
            table, table_src = study.get("tune", study), None
        else:
            scfg, table_src, _, folder = montecarlo.read_document(study)
            if "tune" not in scfg:
                raise ConfigError("", "missing [tune] table", table_src)
            table = scfg["tune"]
            name = scfg.get("name") or Path(str(study)).stem
    if table is None:
        raise ConfigError("", "no [tune] table: add one to the experiment or give a study file (--study FILE.toml)", table_src)
    table = {k: v for k, v in table.items() if k != "experiment"} if isinstance(table, dict) else table
    return from_table(base, table, source=table_src, folder=folder, name=name, budget=budget, seed=seed)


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
    from ..simulation import run_chunk, run_inputs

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


def _evaluate(items: list[tuple[dict, str | None]], executor) -> list[dict]:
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


# ---------------------------------------------------------------- the database

def _q(name: str) -> str:
    return f'"{name}"'        # the metric names are plain identifiers


def _open(db, tn: Tune) -> sqlite3.Connection:
    conn, tables = montecarlo.connect(db)
    if tables:
        if not {"study", "candidates", "scenarios"} <= tables:
            conn.close()
            raise ConfigError("", "not an adaptfuzz tuning database (no study, candidates and scenarios tables); use another --out", str(db))
        stored = dict(conn.execute("SELECT key, value FROM study"))
        if stored.get("fingerprint") != tn.fingerprint():
            old = json.loads(stored.get("spec", "{}"))
            new = tn.spec()
            what = [k for k in new if old.get(k) != new[k]]
            conn.close()
            raise ConfigError("", f"holds another tuning study ({', '.join(what) or 'the study'} differ); refusing to mix: "
                                  "use another --out or delete it", str(db))
        if stored.get("version") != json.dumps(__version__):
            conn.close()
            raise ConfigError("", f"made with adaptfuzz {json.loads(stored.get('version', 'null'))}, this is {__version__}; "
                                  "use another --out", str(db))
        return conn
    metric_cols = ", ".join(f"{_q(k)} REAL" for k in KEYS)
    with conn:
        conn.execute("CREATE TABLE study (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
        conn.execute("CREATE TABLE candidates (id INTEGER PRIMARY KEY, generation INTEGER NOT NULL, restart INTEGER NOT NULL, "
                     "kind TEXT NOT NULL, x TEXT NOT NULL, params TEXT NOT NULL, objective REAL, violation REAL NOT NULL, "
                     "feasible INTEGER NOT NULL, value REAL NOT NULL, success_rate REAL, evaluations INTEGER NOT NULL)")
        conn.execute(f"CREATE TABLE scenarios (candidate INTEGER NOT NULL, \"set\" TEXT NOT NULL, scenario INTEGER NOT NULL, "
                     f"status TEXT NOT NULL, diverged_at REAL, reason TEXT, {metric_cols}, PRIMARY KEY (candidate, \"set\", scenario))")
        rows = {"name": tn.name, "spec": json.dumps(tn.spec()), "version": json.dumps(__version__),
                "fingerprint": tn.fingerprint(), "metrics": json.dumps(list(KEYS)),
                "seeding": json.dumps("CMA-ES seed per restart k: SeedSequence(seed, spawn_key=(k,)); scenarios: the Monte Carlo draws")}
        conn.executemany("INSERT INTO study VALUES (?, ?)", list(rows.items()))
    return conn


def _cell(v):
    return None if isinstance(v, float) and not math.isfinite(v) else v


def _real(v):
    return math.inf if v is None else float(v)


def _store(conn, tn: Tune, cands: list[dict], which: str = "train") -> None:
    """Candidates (with their scenario rows) in one transaction."""
    next_id = conn.execute("SELECT COALESCE(MAX(id) + 1, 0) FROM candidates").fetchone()[0]
    with conn:
        for c in cands:
            if "id" not in c:
                c["id"] = next_id
                next_id += 1
                a = c["assessment"]
                conn.execute("INSERT INTO candidates VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                             (c["id"], c["generation"], c["restart"], c["kind"], json.dumps([float(v) for v in c["x"]]),
                              json.dumps(c["params"]), _cell(a["objective"]), a["violation"], int(a["feasible"]), a["value"],
                              a["success_rate"], c["evaluations"]))
            conn.executemany(f"INSERT INTO scenarios VALUES ({', '.join('?' * (6 + len(KEYS)))})",
                             [(c["id"], which, s, r["status"], r["diverged_at"], r["reason"], *[_cell(r[k]) for k in KEYS])
                              for s, r in enumerate(c["rows"])])


def _rows_of(conn, cid: int, which: str) -> list[dict]:
    cur = conn.execute(f"SELECT status, diverged_at, reason, {', '.join(_q(k) for k in KEYS)} FROM scenarios "
                       "WHERE candidate = ? AND \"set\" = ? ORDER BY scenario", (cid, which))
    return [{"status": r[0], "diverged_at": r[1], "reason": r[2], **{k: _real(v) for k, v in zip(KEYS, r[3:])}} for r in cur]


def _candidates(conn) -> list[dict]:
    cur = conn.execute("SELECT id, generation, restart, kind, x, params, objective, violation, feasible, value, success_rate, "
                       "evaluations FROM candidates ORDER BY id")
    return [{"id": r[0], "generation": r[1], "restart": r[2], "kind": r[3], "x": json.loads(r[4]), "params": json.loads(r[5]),
             "objective": _real(r[6]), "violation": r[7], "feasible": bool(r[8]), "value": r[9], "success_rate": r[10],
             "evaluations": r[11]} for r in cur]


# ---------------------------------------------------------------- the search

class _Search:
    """CMA-ES with IPOP restarts in [0, 1]^d, driven by told values only (so that it replays)."""

    def __init__(self, tn: Tune):
        self.tn = tn
        self.restart = -1
        self.opt = None
        self._new()

    def _new(self) -> None:
        try:
            from cmaes import CMA
        except ImportError:
            raise ImportError("tuning needs the cmaes package: pip install 'adaptfuzz[tune]' (or pip install cmaes)") from None

        self.restart += 1
        tn, d = self.tn, len(self.tn.parameters)
        ss = np.random.SeedSequence(tn.seed, spawn_key=(self.restart,))
        cma_seed = int(ss.generate_state(1)[0])
        mean = tn.start_unit() if self.restart == 0 else np.random.default_rng(ss).uniform(0.0, 1.0, d)
        self.opt = CMA(mean=mean, sigma=tn.sigma, bounds=np.array([[0.0, 1.0]] * d), seed=cma_seed,
                       population_size=tn.population * 2 ** self.restart)
        self.best = math.inf
        self.stall = 0

    @property
    def size(self) -> int:
        return self.opt.population_size

    @property
    def exhausted(self) -> bool:
        return self.restart > self.tn.restarts

    def ask(self) -> list[np.ndarray]:
        return [self.opt.ask() for _ in range(self.size)]

    def tell(self, xs, values) -> None:
        self.opt.tell(list(zip(xs, values)))
        top = min(values)
        if top < self.best - 1e-12 * abs(self.best):
            self.best, self.stall = top, 0
        else:
            self.stall += 1
        if self.opt.should_stop() or self.stall >= self.tn.patience:
            self._new()


@dataclass
class TuneResult:
    """The outcome of a search.

    Parameters
    ----------
    tune : Tune
        The study.
    best, start : dict
        The best candidate and the start (values, objective, violation, feasibility, training rows).
    reference : dict or None
        The reference's training assessment.
    candidates : list of dict
        Every evaluated candidate, in order.
    evaluations : int
        Simulations spent on the training scenarios.
    generations : int
        CMA-ES generations run.
    held_out : dict
        After :func:`evaluate_held_out`: "start", "tuned" and "reference" -> rows and assessment.
    files : list of Path
        What :func:`write_outputs` wrote.
    db : str, Path or None
        The database (None when it was temporary).
    """

    tune: Tune
    best: dict
    start: dict
    reference: dict | None
    candidates: list[dict]
    evaluations: int
    generations: int
    held_out: dict = field(default_factory=dict)
    files: list[Path] = field(default_factory=list)
    db: str | Path | None = None

    @property
    def values(self) -> dict:
        return self.best["params"]

    @property
    def experiment(self) -> Experiment:
        """The tuned experiment."""
        return tuned_experiment(self.tune, self.best["params"])

    def summary(self) -> dict:
        """What summary.json holds.

        Returns
        -------
        dict
            The parameters, the start's, tuned candidate's and reference's assessments, the held-out metrics.
        """
        return summary(self)


def _candidate(tn, kind, generation, restart, x, params, rows, limits, evaluations):
    return {"kind": kind, "generation": generation, "restart": restart, "x": list(map(float, x)), "params": params,
            "rows": rows, "assessment": assess(tn, rows, limits), "evaluations": evaluations}


def _flat(c: dict) -> dict:
    a = c.get("assessment")
    if a is None:
        return c
    out = {k: v for k, v in c.items() if k not in ("assessment", "rows")}
    out.update({k: a[k] for k in ("objective", "violation", "feasible", "value", "success_rate")})
    return out


def run(tn: Tune, db: str | Path, *, executor=None, progress: Callable[[dict], None] | None = None) -> TuneResult:
    """Search until the budget or the restarts are spent, resuming what the database holds.

    Parameters
    ----------
    tn : Tune
        The study.
    db : str or Path
        The SQLite database (created if absent; stored generations are replayed).
    executor : concurrent.futures.Executor, optional
        Runs the batches instead of the local core.
    progress : callable, optional
        Called after each generation with a dict: generation, restart, evaluations, budget, best (the
        best feasible objective so far, nan if none), feasible, elapsed and time_left (s).

    Returns
    -------
    TuneResult
        The budget counts simulations on the training scenarios, the start's and the reference's included.
    """
    conn = _open(db, tn)
    try:
        t0 = time.perf_counter()
        stored = _candidates(conn)
        n = tn.n_training
        by_kind = {c["kind"]: c for c in stored if c["kind"] in ("start", "reference")}
        evaluations = 0
        if "start" not in by_kind:
            x0 = tn.start_unit()
            start_vals = {p.key: p.start for p in tn.parameters}
            items = [(c, tn.start.source) for c in tn.configs(tn.start, start_vals, "train")]
            if tn.reference is not None:
                items += [(c, tn.reference.source) for c in tn.configs(tn.reference, {}, "train")]
            rows = _evaluate(items, executor)
            ref_rows = rows[n:] if tn.reference is not None else None
            limits = bounds(tn, ref_rows)
            first = [_candidate(tn, "start", 0, 0, x0, start_vals, rows[:n], limits, n)]
            if tn.reference is not None:
                first.append(_candidate(tn, "reference", 0, 0, [math.nan] * len(tn.parameters), {}, ref_rows, limits, 2 * n))
            _store(conn, tn, first)
            stored = _candidates(conn)
            by_kind = {c["kind"]: c for c in stored if c["kind"] in ("start", "reference")}
        ref_rows = _rows_of(conn, by_kind["reference"]["id"], "train") if "reference" in by_kind else None
        limits = bounds(tn, ref_rows)
        evaluations = n * (2 if tn.reference is not None else 1)
        searched = [c for c in stored if c["kind"] == "search"]
        gens: dict[int, list[dict]] = {}
        for c in searched:
            gens.setdefault(c["generation"], []).append(c)

        search = _Search(tn)
        generation = 0
        best = by_kind["start"]
        kept = list(stored[:len(by_kind)])
        # replay: the same asks, told the stored values
        for g in sorted(gens):
            if search.exhausted or evaluations + search.size * n > tn.budget:
                break
            cs = gens[g]
            xs = search.ask()
            if len(cs) != len(xs) or cs[0]["restart"] != search.restart or any(
                    not np.array_equal(np.asarray(c["x"]), x) for c, x in zip(cs, xs)):
                raise ConfigError("", f"generation {g} does not replay (another cmaes version?); use another --out", str(db))
            search.tell(xs, [c["value"] for c in cs])
            evaluations += len(cs) * n
            generation = g
            kept += cs
            best = min([best, *cs], key=_rank)
        session = 0
        session_time = 0.0
        while not search.exhausted and evaluations + search.size * n <= tn.budget:
            xs = search.ask()
            generation += 1
            vals = [tn.values(x) for x in xs]
            items = [(cfg, tn.start.source) for v in vals for cfg in tn.configs(tn.start, v, "train")]
            t1 = time.perf_counter()
            rows = _evaluate(items, executor)
            session_time += time.perf_counter() - t1
            session += len(items)
            cands = []
            for k, (x, v) in enumerate(zip(xs, vals)):
                evaluations += n
                cands.append(_candidate(tn, "search", generation, search.restart, x, v, rows[k * n:(k + 1) * n], limits, evaluations))
            _store(conn, tn, cands)
            flat = [_flat(c) for c in cands]
            restart = search.restart
            search.tell(xs, [c["value"] for c in flat])
            kept += flat
            best = min([best, *flat], key=_rank)
            if progress is not None:
                rate = session_time / session if session else 0.0
                progress({"generation": generation, "restart": restart, "evaluations": evaluations, "budget": tn.budget,
                          "best": best["objective"] if best["feasible"] else math.nan, "feasible": best["feasible"],
                          "elapsed": time.perf_counter() - t0, "time_left": max(0, tn.budget - evaluations) * rate})
        start, reference = by_kind["start"], by_kind.get("reference")
        start, best, reference = [None if c is None else
                                  {**_flat(c), "rows": (rows := _rows_of(conn, c["id"], "train")), "assessment": assess(tn, rows, limits)}
                                  for c in (start, best, reference)]
        return TuneResult(tn, best, start, reference, kept, evaluations, generation, db=db)
    finally:
        conn.close()


def _rank(c: dict):
    """Feasible candidates first, by objective; then the others by violation; ties: the earlier."""
    return (0, c["objective"], c.get("id", 0)) if c["feasible"] else (1, c["violation"], c.get("id", 0))


def evaluate_held_out(res: TuneResult, *, executor=None) -> dict:
    """The start, the tuned candidate and the reference on the held-out scenarios, stored in the
    database so that a resumed run does not repeat them.

    Parameters
    ----------
    res : TuneResult
        A search's result (its ``held_out`` is set).
    executor : concurrent.futures.Executor, optional
        Runs the batch instead of the local core.

    Returns
    -------
    dict
        "start", "tuned" and "reference" (when given) -> {"rows", "assessment"}; {} without held-out scenarios.
    """
    tn = res.tune
    if tn.held_out == 0:
        res.held_out = {}
        return {}
    conn = _open(res.db, tn)
    try:
        limits_ref = None
        who = [("start", res.start, tn.start), ("tuned", res.best, tn.start)]
        if res.reference is not None:
            who.append(("reference", res.reference, tn.reference))
        todo = [(name, c, base) for name, c, base in who if not _rows_of(conn, c["id"], "held")]
        seen = set()
        items, owners = [], []
        for name, c, base in todo:
            if c["id"] in seen:
                continue
            seen.add(c["id"])
            params = c["params"]
            items += [(cfg, base.source) for cfg in tn.configs(base, params, "held")]
            owners.append(c)
        if items:
            rows = _evaluate(items, executor)
            m = tn.held_out
            with conn:
                for k, c in enumerate(owners):
                    conn.executemany(f"INSERT INTO scenarios VALUES ({', '.join('?' * (6 + len(KEYS)))})",
                                     [(c["id"], "held", s, r["status"], r["diverged_at"], r["reason"], *[_cell(r[x]) for x in KEYS])
                                      for s, r in enumerate(rows[k * m:(k + 1) * m])])
        out = {}
        if res.reference is not None:
            limits_ref = _rows_of(conn, res.reference["id"], "held")
        limits = bounds(tn, limits_ref)
        for name, c, _ in who:
            rows = _rows_of(conn, c["id"], "held")
            out[name] = {"rows": rows, "assessment": assess(tn, rows, limits)}
    finally:
        conn.close()
    res.held_out = out
    return out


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


def tuned_config(tn: Tune, values: dict) -> dict:
    """The start configuration with the tuned values set (no [tune] table)."""
    from ..config.overrides import apply

    cfg = apply(tn.start.config, values, tn.start.source)
    cfg.pop("tune", None)
    cfg["name"] = f"{tn.start.name}-tuned"
    return cfg


def tuned_experiment(tn: Tune, values: dict) -> Experiment:
    return Experiment.from_dict(tuned_config(tn, values), tn.start.source)


def _clean(v):
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    return v


def _view(tn: Tune, a: dict) -> dict:
    return {"objective": a["objective"], "constraints": {f"{c.aggregate} {c.metric}": v for c, v in zip(tn.constraints, a["constraints"])},
            "violation": a["violation"], "feasible": a["feasible"], "success_rate": a["success_rate"], "held": a["held"]}


def held_metrics(tn: Tune, rows: list[dict]) -> dict:
    """What the before/after table shows of a configuration on a set of scenarios."""
    a = {t.label: t.of(rows) for t in tn.objective}
    return {**a, "worst max_abs_u": aggregate([r["max_abs_u"] for r in rows], "worst"),
            "success_rate": sum(succeeded(tn, r) for r in rows) / len(rows),
            "held": sum(r["status"] == "ok" for r in rows) / len(rows)}


def summary(res: TuneResult) -> dict:
    tn = res.tune
    out = {"name": tn.name, "seed": tn.seed, "budget": tn.budget, "evaluations": res.evaluations, "generations": res.generations,
           "restarts": max([c["restart"] for c in res.candidates] + [0]),
           "parameters": {p.key: p.spec() for p in tn.parameters},
           "objective": " + ".join((f"{t.weight:g} x " if t.weight != 1 else "") + t.label for t in tn.objective),
           "scenarios": {"nominal": tn.nominal, "training": tn.training, "held_out": tn.held_out,
                         "vary": tn.scenarios.spec()["vary"] if tn.scenarios else {}, "seed": tn.scenarios.seed if tn.scenarios else None},
           "start": {"params": res.start["params"], "training": _view(tn, _assessment(res.start))},
           "tuned": {"params": res.best["params"], "candidate": res.best.get("id"), "generation": res.best["generation"],
                     "evaluations": res.best["evaluations"], "training": _view(tn, _assessment(res.best))}}
    if res.reference is not None:
        out["reference"] = {"source": tn.reference.source, "training": _view(tn, _assessment(res.reference))}
    if res.held_out:
        out["held_out"] = {k: held_metrics(tn, v["rows"]) for k, v in res.held_out.items()}
    return _clean(out)


def _assessment(c: dict) -> dict:
    if "assessment" in c:
        return c["assessment"]
    return {"objective": c["objective"], "constraints": [], "violation": c["violation"], "feasible": c["feasible"],
            "success_rate": c["success_rate"], "held": math.nan}


def heldout_table(res: TuneResult) -> str:
    """The before/after table on the held-out scenarios (markdown)."""
    tn = res.tune
    names = [k for k in ("start", "tuned", "reference") if k in res.held_out]
    cols = {k: held_metrics(tn, res.held_out[k]["rows"]) for k in names}
    heads = list(cols[names[0]])
    label = {"start": "start", "tuned": "tuned", "reference": f"reference ({tn.reference.name if tn.reference else ''})"}
    lines = [f"Held-out scenarios: {tn.held_out} draws (indices {tn.training} .. {tn.training + tn.held_out - 1}"
             f" of the scenario study, seed {tn.scenarios.seed if tn.scenarios else '-'})", "",
             "| configuration | " + " | ".join(heads) + " |", "|---" * (len(heads) + 1) + "|"]
    for k in names:
        cells = []
        for h in heads:
            v = cols[k][h]
            cells.append(f"{100 * v:.1f} %" if h in ("success_rate", "held") else f"{v:.4g}")
        lines.append(f"| {label[k]} | " + " | ".join(cells) + " |")
    lines += ["", "| parameter | start | tuned |", "|---|---|---|"]
    for p in tn.parameters:
        lines.append(f"| {p.key} | {p.start:.6g} | {res.best['params'][p.key]:.6g} |")
    return "\n".join(lines) + "\n"


def write_outputs(res: TuneResult, out: str | Path) -> list[Path]:
    """Write the outputs of a search.

    Parameters
    ----------
    res : TuneResult
        The result (after :func:`evaluate_held_out` for the held-out table and figure).
    out : str or Path
        The folder: tuned.toml, summary.json, tune-convergence.png and, with held-out scenarios,
        tune-heldout.md and tune-heldout.png.

    Returns
    -------
    list of Path
        The files written.
    """
    from ..plotting.tune import convergence_figure, heldout_figure

    out = Path(out)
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
    from ..metrics import units

    plant = tn.start.built.plant
    unit = units([plant.state_units[i] for i in plant.tracked], plant.input_unit)
    files.append(convergence_figure(res.candidates, out / "tune-convergence.png", parameters=tn.parameters,
                                    title=tn.name, objective=summary(res)["objective"], unit=unit.get(tn.objective[0].metric, ""),
                                    reference=res.reference["objective"] if res.reference and res.reference["feasible"] else None))
    if res.held_out:
        p = out / "tune-heldout.md"
        p.write_text(heldout_table(res))
        files.append(p)
        files.append(heldout_figure({k: v["rows"] for k, v in res.held_out.items()}, out / "tune-heldout.png",
                                    metric=tn.objective[0].metric, success=lambda r: succeeded(tn, r), title=tn.name, units=unit,
                                    labels={"reference": f"reference ({tn.reference.name})" if tn.reference else "reference"}))
    res.files = files
    return files


def tune(experiment, study=None, *, budget: int | None = None, out: str | Path | None = None, executor=None,
         progress: Callable[[dict], None] | None = None, seed: int | None = None) -> TuneResult:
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

    Returns
    -------
    TuneResult
    """
    tn = load(experiment, study, budget=budget, seed=seed)
    if out is not None:
        res = run(tn, Path(out) / "tune.db", executor=executor, progress=progress)
        evaluate_held_out(res, executor=executor)
        write_outputs(res, out)
        return res
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:     # without ``out``: a database for this call only
        res = run(tn, Path(tmp) / "tune.db", executor=executor, progress=progress)
        evaluate_held_out(res, executor=executor)
    res.db = None
    return res
