"""Reading the benchmark suites: the packaged suites, a suite's TOML file and the checks of its keys,
and the experiment of each cell built and checked by the loader.

`adaptfuzz.studies.benchmark` gets the checked cells from here and reads no file itself; every
error names the key and the file.
"""

from __future__ import annotations

import tomllib
from importlib import resources
from pathlib import Path

from ..errors import ConfigError
from .experiment import Experiment
from .overrides import apply as apply_overrides

__all__ = ["packaged_suites", "read_suite"]

_SUITE_KEYS = ("name", "description", "runs", "seed", "plants")
_PLANT_KEYS = ("experiment", "set", "vary", "controllers", "scenarios", *(k for k in ("plant", "reference", "disturbance", "initial",
               "simulation", "sensor", "actuator", "metrics", "description", "name")))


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


def read_suite(name_or_path: str | Path, *, runs: int | None = None) -> tuple[str, list[tuple], int, int, str]:
    """Read a suite and build the experiment of each cell.

    Parameters
    ----------
    name_or_path : str or Path
        A packaged suite's name (`packaged_suites`) or a TOML file.
    runs : int, optional
        Runs per cell, replacing the suite's ``runs``.

    Returns
    -------
    tuple
        (name, cells, runs, seed, description), each cell (plant, controller, scenario, experiment,
        the ``vary`` table, whether the scenario sets ``sensor.seed``), in the file's order.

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
                cells.append((pname, cname, sname, exp, vary, "sensor.seed" in st))
    if not cells:
        raise ConfigError("plants", "the suite has no cell (give each plant its controllers)", source)
    return str(doc.get("name", Path(source).stem)), cells, runs, seed, str(doc.get("description", ""))


