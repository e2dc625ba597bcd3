"""Reading the study files: the packaged studies, a study's documents, and the checks of the
``[montecarlo]`` table against its declaration (`adaptfuzz.config.documents.MonteCarloTable`) and
the experiment it varies.

The studies (`adaptfuzz.studies.montecarlo`) get checked values from here and read no file
themselves; every error names the dotted key and the file.
"""

from __future__ import annotations

import difflib
import math
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any, Callable

from .documents import DISTRIBUTIONS, SEED_KEYS, MonteCarloTable
from .experiment import Experiment, check_name, packaged_experiments
from .overrides import MISSING, get, parse_key
from .schema import check_keys, keys
from .tables import Context
from .values import as_number
from ..errors import ConfigError

__all__ = ["packaged_studies", "read_document", "check_distribution", "montecarlo_table", "check_varied_key",
           "read_montecarlo"]


def packaged_studies() -> list[str]:
    """The names of the packaged study files.

    Returns
    -------
    list of str
        Sorted names ("paper-montecarlo"), each loadable with `adaptfuzz.studies.montecarlo.load`.
    """
    d = resources.files("adaptfuzz").joinpath("experiments", "studies")
    return sorted(p.name[:-5] for p in d.iterdir() if p.name.endswith(".toml")) if d.is_dir() else []


def read_document(name_or_path: str | Path) -> tuple[dict, str, str, Path | None]:
    """Read a packaged experiment, a packaged study or a TOML file.

    Parameters
    ----------
    name_or_path : str or Path
        A packaged experiment's or study's name, or a path.

    Returns
    -------
    tuple
        (config dict, source name, TOML text, folder of the file or None for a packaged one).
    """
    s = str(name_or_path)
    if s in packaged_experiments():
        text = resources.files("adaptfuzz").joinpath("experiments", f"{s}.toml").read_text()
        src, folder = f"{s}.toml", None
    elif s in packaged_studies():
        text = resources.files("adaptfuzz").joinpath("experiments", "studies", f"{s}.toml").read_text()
        src, folder = f"studies/{s}.toml", None
    else:
        path = Path(s)
        if not path.is_file():
            raise ConfigError("", f"no packaged experiment, packaged study or file named {s!r}; packaged experiments: "
                                  f"{', '.join(packaged_experiments())}; studies: {', '.join(packaged_studies()) or 'none'}")
        try:
            text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise ConfigError("", f"cannot read: {exc}", s) from None
        src, folder = s, path.parent
    try:
        cfg = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError("", f"invalid TOML: {exc}", src) from None
    return cfg, src, text, folder


def check_distribution(key: str, spec: Any, base: Any, where: str, source: str | None) -> tuple[str, tuple]:
    """Check one entry of ``[montecarlo.vary]`` (or of ``[tune.scenarios.vary]``).

    Parameters
    ----------
    key : str
        The dotted key drawn.
    spec : object
        The entry: ``{distribution = [parameters]}``.
    base : object
        The experiment's value of the key (`adaptfuzz.config.overrides.MISSING` when it has none),
        which the scale forms multiply.
    where : str
        The dotted key errors name.
    source : str, optional
        The file errors name.

    Returns
    -------
    tuple
        (distribution name, parameters): two numbers (two integers for ``integers``) or the values of
        ``choice``.

    Raises
    ------
    ConfigError
        For an unknown distribution or parameters it does not take.
    """
    def err(reason):
        return ConfigError(where, reason, source)

    names = ", ".join(DISTRIBUTIONS)
    if not isinstance(spec, dict) or len(spec) != 1:
        raise err(f"must be a table with one distribution, e.g. {{ uniform = [0.05, 0.15] }}; one of {names}; got {spec!r}")
    (kind, params), = spec.items()
    if kind not in DISTRIBUTIONS:
        hint = difflib.get_close_matches(kind, list(DISTRIBUTIONS), n=1)
        raise err(f"unknown distribution {kind!r}" + (f"; did you mean {hint[0]!r}?" if hint else f"; expected one of {names}"))
    if not isinstance(params, list):
        raise err(f"{kind} takes a list {DISTRIBUTIONS[kind].split(':')[0]}, got {params!r}")
    if kind == "choice":
        if not params:
            raise err("choice needs at least one value, got []")
        return kind, tuple(params)
    nums = [as_number(v) for v in params]
    if len(params) != 2 or any(v is None for v in nums):
        raise err(f"{kind} takes two numbers {DISTRIBUTIONS[kind].split(':')[0]}, got {params!r}")
    a, b = nums
    if not (math.isfinite(a) and math.isfinite(b)):
        raise err(f"{kind} parameters must be finite, got {params!r}")
    if kind in ("uniform", "loguniform", "integers", "scale_uniform") and not a < b:
        raise err(f"{kind} bounds must satisfy low < high, got [{a:g}, {b:g}]")
    if kind == "loguniform" and not a > 0:
        raise err(f"loguniform bounds must be > 0, got [{a:g}, {b:g}]")
    if kind == "integers" and not (a == int(a) and b == int(b)):
        raise err(f"integers bounds must be integers, got [{a:g}, {b:g}]")
    if kind in ("normal", "scale_normal") and not b > 0:
        raise err(f"{kind} std must be > 0, got {b:g}")
    if kind in ("lognormal", "scale_lognormal") and not b > 0:
        raise err(f"{kind} sigma must be > 0, got {b:g}")
    if kind.startswith("scale_"):
        if base is MISSING:
            raise err(f"{kind} multiplies the experiment's value of {key}, but the experiment does not set {key}")
        ok = as_number(base) is not None or (isinstance(base, list) and base and all(as_number(x) is not None for x in base))
        if not ok:
            raise err(f"{kind} needs a number (or a list of numbers) to scale; the experiment has {key} = {base!r}")
    if kind == "integers":
        return kind, (int(a), int(b))
    return kind, (a, b)


def montecarlo_table(table: Any, cfg: dict, source: str | None, *, runs: int | None = None,
                     seed: int | None = None) -> tuple[int, int, list[tuple[str, str, str, tuple, Any]]]:
    """Check a ``[montecarlo]`` table against the experiment configuration it varies.

    Parameters
    ----------
    table : object
        The table: ``runs``, ``seed``, ``vary``, ``vary_noise_seed``, ``vary_theta0_seed``.
    cfg : dict
        The base experiment's configuration.
    source : str, optional
        The file errors name.
    runs, seed : int, optional
        Override the table's.

    Returns
    -------
    tuple
        (runs, seed, entries), each entry (dotted key, the key errors name, distribution, parameters,
        the experiment's value of the key).

    Raises
    ------
    ConfigError
        For an unknown key, a bad count, seed or distribution, or a study that varies nothing.
    """
    def err(key, reason):
        return ConfigError(key, reason, source)

    if not isinstance(table, dict):
        raise err("montecarlo", f"must be a table, got {table!r}")
    check_keys(table, keys(MonteCarloTable), "montecarlo", Context(source))
    runs = table.get("runs", 100) if runs is None else runs
    if not isinstance(runs, int) or isinstance(runs, bool) or runs <= 0:
        raise err("montecarlo.runs", f"must be an integer > 0, got {runs!r}")
    seed = table.get("seed", 0) if seed is None else seed
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise err("montecarlo.seed", f"must be a non-negative integer, got {seed!r}")
    vary = table.get("vary", {})
    if not isinstance(vary, dict):
        raise err("montecarlo.vary", f"must be a table of dotted keys, got {vary!r}")
    specs = dict(vary)
    for flag, key in SEED_KEYS.items():
        v = table.get(flag, False)
        if not isinstance(v, bool):
            raise err(f"montecarlo.{flag}", f"must be true or false, got {v!r}")
        if v:
            if key in specs:
                raise err(f"montecarlo.{flag}", f"{key} is also in [montecarlo.vary]; keep one")
            specs[key] = {"integers": [0, 2 ** 32]}
    if not specs:
        raise err("montecarlo.vary", "varies nothing: give at least one key, e.g. \"plant.mp\" = { uniform = [0.05, 0.15] }")
    entries = []
    for key, spec in specs.items():
        where = f"montecarlo.vary.{key}" if key in vary else f"montecarlo.{next(f for f, k in SEED_KEYS.items() if k == key)}"
        try:
            tokens = parse_key(key)
        except ConfigError as exc:
            raise err(where, exc.reason) from None
        base = get(cfg, tokens)
        kind, params = check_distribution(key, spec, base, where, source)
        entries.append((key, where, kind, params, base))
    return runs, seed, entries


def check_varied_key(base: Experiment, key: str, sample: Callable[[], Any], where: str, source: str | None) -> None:
    """The experiment must have a varied key: set in its file, or accepted by the loader when set.

    Parameters
    ----------
    base : Experiment
        The experiment varied.
    key : str
        The dotted key.
    sample : callable
        Returns a drawn value of the key (set on the experiment when the file does not set the key).
    where : str
        The dotted key errors name.
    source : str, optional
        The file errors name.

    Raises
    ------
    ConfigError
        When the experiment has no such key.
    """
    tokens = parse_key(key)
    if get(base.config, tokens) is not MISSING:
        return
    parent = get(base.config, tokens[:-1])
    if isinstance(tokens[-1], int) or (parent is not MISSING and not isinstance(parent, dict)):
        raise ConfigError(where, f"the experiment has no key {key}", source)
    try:
        base.with_overrides({key: sample()})
    except ConfigError as exc:
        raise ConfigError(where, f"the experiment has no key {key} ({exc.key}: {exc.reason})", source) from None


def read_montecarlo(experiment: str | Path | Experiment, study: str | Path | dict | None = None
                    ) -> tuple[Experiment, Any, str | None, str | None]:
    """Read a Monte Carlo study's documents: its base experiment and its ``[montecarlo]`` table.

    A file holding only a ``[montecarlo]`` table names its base with ``montecarlo.experiment`` (a
    packaged name, or a path relative to the file).

    Parameters
    ----------
    experiment : str, Path or Experiment
        A packaged experiment, a packaged study, a TOML path, or an Experiment. Its ``[montecarlo]``
        table is the study unless ``study`` is given.
    study : str, Path or dict, optional
        A study file, a packaged study name, or the ``[montecarlo]`` table as a dict.

    Returns
    -------
    tuple
        (base experiment, the table without ``experiment``, the file it was read from, the study's
        name or None).

    Raises
    ------
    ConfigError
        When a file cannot be found or read, there is no ``[montecarlo]`` table or no base.
    """
    table = None
    table_src = None
    name = None
    if isinstance(experiment, Experiment):
        base = Experiment.from_dict({k: v for k, v in experiment.config.items() if k != "montecarlo"}, experiment.source)
        table = experiment.config.get("montecarlo")
        table_src = experiment.source
    else:
        cfg, src, text, folder = read_document(experiment)
        table = cfg.pop("montecarlo", None)
        table_src = src
        if "plant" in cfg:
            base = Experiment(cfg, src, text)
        else:
            if table is None and study is None:
                raise ConfigError("", "neither an experiment (no [plant] table) nor a study (no [montecarlo] table)", src)
            ref = (table or {}).get("experiment")
            if ref is None:
                raise ConfigError("montecarlo.experiment", "a study file without an experiment must name its base, e.g. experiment = \"paper\"", src)
            if not isinstance(ref, str):
                raise ConfigError("montecarlo.experiment", f"must be a packaged name or a path, got {ref!r}", src)
            if folder is not None and ref not in packaged_experiments() and (folder / ref).is_file():
                ref = str(folder / ref)
            bcfg, bsrc, btext, _ = read_document(ref)
            bcfg.pop("montecarlo", None)
            base = Experiment(bcfg, bsrc, btext)
            name = cfg.get("name")
    if study is not None:
        if isinstance(study, dict):
            table, table_src = study.get("montecarlo", study), None
        else:
            scfg, table_src, _, _ = read_document(study)
            if "montecarlo" not in scfg:
                raise ConfigError("", "missing [montecarlo] table", table_src)
            table = scfg["montecarlo"]
            name = scfg.get("name") or Path(str(study)).stem
    if table is None:
        raise ConfigError("", "no [montecarlo] table: add one to the experiment or give a study file (--study FILE.toml)", table_src)
    if isinstance(table, dict):
        table = {k: v for k, v in table.items() if k != "experiment"}
    if name is not None:
        check_name(name, "name", table_src)
    return base, table, table_src, name
