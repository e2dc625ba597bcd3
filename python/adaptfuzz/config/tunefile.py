"""Reading the tuning studies: a study's documents and the checks of its ``[tune]`` table against
the declaration (`adaptfuzz.config.documents.TuneTable`, `ParameterSpec`, `ScenariosTable`,
`ObjectiveTable`, `ConstraintSpec`) and the experiment it tunes.

The tuning studies (`adaptfuzz.studies.tune`) get checked values from here and read no file
themselves; every error names the dotted key and the file.
"""

from __future__ import annotations

import difflib
import math
from pathlib import Path
from typing import Any, Callable

from ..errors import ConfigError
from ..metrics import KEYS
from .documents import AGGREGATES, SCALES, SEED_KEYS, ConstraintSpec, ObjectiveTable, ParameterSpec, ScenariosTable, TuneTable
from .experiment import Experiment, packaged_experiments
from .overrides import MISSING, get, parse_key
from .schema import check_keys, keys
from .studyfile import packaged_studies, read_document
from .tables import Context
from .values import as_number

__all__ = ["tune_table", "read_tune"]


def _err(key: str, reason: str, source: str | None) -> ConfigError:
    return ConfigError(key, reason, source)


def _check_keys(tbl: dict, schema: type, where: str, source: str | None) -> None:
    check_keys(tbl, keys(schema), where, Context(source))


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
    cfg, src, text, _ = read_document(ref)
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


def _parameter(key: str, spec: Any, start_cfg: dict, where: str, source: str | None) -> tuple:
    if not isinstance(spec, dict):
        raise _err(where, f"must be a table like {{ bounds = [low, high], scale = \"log\" }}, got {spec!r}", source)
    _check_keys(spec, ParameterSpec, where, source)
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
        return (key, int(lo), int(hi), scale, int(start))
    return (key, lo, hi, scale, start)


def _constraint(metric: str, spec: Any, where: str, source: str | None) -> tuple:
    if not isinstance(spec, dict):
        raise _err(where, f"must be a table like {{ aggregate = \"worst\", max = 25.0 }}, got {spec!r}", source)
    _check_keys(spec, ConstraintSpec, where, source)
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
    return (metric, how, q, bounds["max"], bounds["min"])



def tune_table(start: Experiment, table: Any, scenarios: Callable[[Experiment, dict, str | None], Any], *,
               source: str | None = None, folder: Path | None = None, budget: int | None = None,
               seed: int | None = None) -> dict:
    """Check a ``[tune]`` table against its declaration (`adaptfuzz.config.documents.TuneTable`) and
    the experiment it tunes.

    Parameters
    ----------
    start : Experiment
        The base experiment, before ``[tune.set]``.
    table : dict
        The ``[tune]`` table.
    scenarios : callable
        Builds the scenarios' Monte Carlo study from (experiment, ``[montecarlo]``-like table, source),
        checking that table (`adaptfuzz.studies.montecarlo.MonteCarlo.from_table`); it has ``keys``.
    source : str, optional
        The file the table came from (for messages).
    folder : Path, optional
        The folder that relative paths in the table (reference, scenario study) start from.
    budget, seed : int, optional
        Override the table's.

    Returns
    -------
    dict
        The checked values: ``start`` ([tune.set] applied), ``parameters`` (key, low, high, scale,
        start), ``scenarios`` (the study or None), ``nominal``, ``training``, ``held_out``, ``terms``
        (metric, aggregate, q, weight), ``constraints`` (metric, aggregate, q, max, min), ``stable``,
        ``success_required``, ``success``, ``seed``, ``budget``, ``sigma``, ``population``,
        ``restarts``, ``patience`` and ``reference`` (an Experiment or None).

    Raises
    ------
    ConfigError
        Naming the dotted key and the file of the first value refused.
    """
    if not isinstance(table, dict):
        raise _err("tune", f"must be a table, got {table!r}", source)
    _check_keys(table, TuneTable, "tune", source)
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
    _check_keys(sc, ScenariosTable, "tune.scenarios", source)
    nominal = sc.get("nominal", True)
    if not isinstance(nominal, bool):
        raise _err("tune.scenarios.nominal", f"must be true or false, got {nominal!r}", source)
    training = _int(sc, "training", 0, 0, "tune.scenarios", source)
    held_out = _int(sc, "held_out", 0, 0, "tune.scenarios", source)
    mc_table = {k: sc[k] for k in ("vary", "seed", "vary_theta0_seed", "vary_noise_seed") if k in sc}
    make_scenarios, scenarios = scenarios, None
    if "study" in sc:
        if "vary" in sc:
            raise _err("tune.scenarios.vary", "give the distributions either by study = NAME or by vary = {...}, not both", source)
        ref = sc["study"]
        if not isinstance(ref, str):
            raise _err("tune.scenarios.study", f"must be a packaged study name or a path, got {ref!r}", source)
        if folder is not None and ref not in packaged_studies() and (folder / ref).is_file():
            ref = str(folder / ref)
        scfg, ssrc, _, _ = read_document(ref)
        if "montecarlo" not in scfg:
            raise _err("tune.scenarios.study", f"{ref!r} has no [montecarlo] table", source)
        mc_table = {**{k: v for k, v in scfg["montecarlo"].items() if k not in ("experiment", "runs")}, **mc_table}
    if mc_table.get("vary") or any(mc_table.get(f) for f in SEED_KEYS):
        scenarios = make_scenarios(start, {**mc_table, "runs": max(1, training + held_out)}, source)
        clash = sorted(set(scenarios.keys) & {p[0] for p in parameters})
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
        _check_keys(t, ObjectiveTable, where, source)
        metric = _metric(t.get("metric"), f"{where}.metric", source)
        how, q = _aggregate_of(t, where, source, "mean")
        w = as_number(t.get("weight", 1.0))
        if w is None or not math.isfinite(w) or w <= 0:
            raise _err(f"{where}.weight", f"must be a number > 0, got {t.get('weight')!r}", source)
        terms.append((metric, how, q, w))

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
            if "reference" in (c[3], c[4]):
                raise _err(f"tune.constraints.{c[0]}", "a bound \"reference\" needs tune.reference = EXPERIMENT", source)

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
    return {"start": start, "parameters": parameters, "scenarios": scenarios, "nominal": nominal, "training": training,
            "held_out": held_out, "terms": terms, "constraints": constraints, "stable": stable,
            "success_required": success_required, "success": succ, "seed": seed, "budget": budget, "sigma": sigma,
            "population": population, "restarts": restarts, "patience": patience, "reference": reference}



def read_tune(experiment: str | Path | Experiment, study: str | Path | dict | None = None
              ) -> tuple[Experiment, Any, str | None, Path | None, str | None]:
    """Read a tuning study's documents: its base experiment and its ``[tune]`` table.

    Parameters
    ----------
    experiment : str, Path or Experiment
        A packaged experiment, a packaged study ("paper-literal-tune"), a TOML path or an Experiment.
        Its ``[tune]`` table is the study unless ``study`` is given; a study file without ``[plant]``
        names its base with ``tune.experiment``.
    study : str, Path or dict, optional
        A study file, a packaged study or the ``[tune]`` table itself.

    Returns
    -------
    tuple
        (base experiment, the table without ``experiment``, the file it was read from, the folder
        relative paths start from, the study's name or None).

    Raises
    ------
    ConfigError
        When a file cannot be found or read, there is no ``[tune]`` table or no base.
    """
    folder = None
    name = None
    if isinstance(experiment, Experiment):
        cfg, src = dict(experiment.config), experiment.source
        table = cfg.pop("tune", None)
        base = Experiment.from_dict(cfg, src)
    else:
        cfg, src, text, folder = read_document(experiment)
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
            scfg, table_src, _, folder = read_document(study)
            if "tune" not in scfg:
                raise ConfigError("", "missing [tune] table", table_src)
            table = scfg["tune"]
            name = scfg.get("name") or Path(str(study)).stem
    if table is None:
        raise ConfigError("", "no [tune] table: add one to the experiment or give a study file (--study FILE.toml)", table_src)
    table = {k: v for k, v in table.items() if k != "experiment"} if isinstance(table, dict) else table
    return base, table, table_src, folder, name

