"""Monte Carlo robustness studies: a base experiment and N seeded draws of its uncertain parameters.

A study is the ``[montecarlo]`` table of an experiment file or of a separate study file::

    [montecarlo]
    runs = 200
    seed = 1
    vary_theta0_seed = true            # a fresh controller.seed (Theta-hat(0)) per run
    vary_noise_seed = true             # a fresh sensor.seed (measurement noise) per run
    [montecarlo.vary]
    "plant.mp" = { uniform = [0.05, 0.15] }
    "plant.friction.fc" = { scale_uniform = [0.5, 3.0] }     # times the base value
    "disturbance.parts[0].amplitude" = { normal = [0.5, 0.1] }

Run ``i`` draws each varied key from its own generator, seeded by
``SeedSequence(seed, spawn_key=(i, crc32(key)))`` (the ``crc32(key)``-th child of the ``i``-th child of
``SeedSequence(seed)``): a draw depends on (seed, run index, key) only, so a study can be resumed,
extended (more runs) or run in any order and gives the same rows, and adding a varied key leaves the
other keys' draws unchanged. Each draw is an Experiment (``with_overrides``, list items by index) and the runs go through
`adaptfuzz.simulate_many` in chunks; each finished chunk is committed to a SQLite database
(tables ``study`` and ``runs``), so an interruption loses nothing committed and a re-run skips the
finished run indices.
"""

from __future__ import annotations

import copy
import difflib
import hashlib
import json
import math
import os
import sqlite3
import tomllib
import zlib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, Callable

import numpy as np

from ..config import ConfigError, Experiment, packaged_experiments
from ..config.experiment import CRITERIA, check_name
from ..config.overrides import MISSING, get, parse_key
from ..config.paths import folder
from ..config.values import as_number
from ..errors import ParameterError
from ..metrics import KEYS

__all__ = ["DISTRIBUTIONS", "MonteCarlo", "Distribution", "Progress", "load", "packaged_studies", "read_document", "connect", "run",
           "read_rows", "summarize", "write_figures", "SEED_KEYS", "StudyInterrupted", "saved_runs", "summarize_db"]

#: The distributions of ``[montecarlo.vary]``: name -> its parameters.
DISTRIBUTIONS = {
    "uniform": "[low, high]: uniform on [low, high)",
    "loguniform": "[low, high]: log-uniform, 0 < low < high",
    "normal": "[mean, std]",
    "lognormal": "[mu, sigma]: exp of a normal (mu, sigma)",
    "integers": "[low, high]: integers low <= k < high",
    "choice": "[v1, v2, ...]: one of the values, equally likely",
    "scale_uniform": "[low, high]: the base value times a uniform factor",
    "scale_normal": "[mean, std]: the base value times a normal factor",
    "scale_lognormal": "[mu, sigma]: the base value times a log-normal factor",
}

#: The keys that ``vary_noise_seed`` and ``vary_theta0_seed`` draw per run (integers in [0, 2^32)).
SEED_KEYS = {"vary_noise_seed": "sensor.seed", "vary_theta0_seed": "controller.seed"}

_TABLE_KEYS = ["experiment", "runs", "seed", "vary", *SEED_KEYS]
# ---------------------------------------------------------------- distributions

@dataclass(frozen=True)
class Distribution:
    """One entry of ``[montecarlo.vary]``: a dotted key and the distribution it is drawn from.

    Parameters
    ----------
    key : str
        The dotted key drawn (``"plant.mp"``, ``"disturbance.parts[0].amplitude"``).
    kind : str
        A name of `DISTRIBUTIONS` ("uniform", "scale_normal", ...).
    params : tuple
        The distribution's parameters, as `DISTRIBUTIONS` describes them.
    base : object, optional
        The experiment's value of the key (a number or a list of numbers), which the scale forms
        multiply.
    """

    key: str
    kind: str
    params: tuple
    base: Any = None

    def spec(self) -> dict:
        """The entry as data, as the study file writes it.

        Returns
        -------
        dict
            ``{kind: [params...]}``.
        """
        return {self.kind: list(self.params)}

    def draw(self, rng: np.random.Generator) -> Any:
        """Draw one value.

        Parameters
        ----------
        rng : numpy.random.Generator
            The generator of this key in this run (`MonteCarlo.generator`).

        Returns
        -------
        object
            A float, an int (``integers``), one of the values (``choice``), or for the scale forms the
            base value (or each item of a base list) times the drawn factor.
        """
        k, p = self.kind, self.params
        if k == "uniform":
            return float(rng.uniform(p[0], p[1]))
        if k == "loguniform":
            return float(math.exp(rng.uniform(math.log(p[0]), math.log(p[1]))))
        if k == "normal":
            return float(rng.normal(p[0], p[1]))
        if k == "lognormal":
            return float(rng.lognormal(p[0], p[1]))
        if k == "integers":
            return int(rng.integers(p[0], p[1]))
        if k == "choice":
            return copy.deepcopy(p[int(rng.integers(0, len(p)))])
        factor = {"scale_uniform": lambda: rng.uniform(p[0], p[1]), "scale_normal": lambda: rng.normal(p[0], p[1]),
                  "scale_lognormal": lambda: rng.lognormal(p[0], p[1])}[k]()
        if isinstance(self.base, list):
            return [float(as_number(b) * factor) for b in self.base]
        return float(as_number(self.base) * factor)


def _distribution(key: str, spec: Any, base: Any, where: str, source: str | None) -> Distribution:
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
        return Distribution(key, kind, tuple(params), base)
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
        return Distribution(key, kind, (int(a), int(b)), base)
    return Distribution(key, kind, (a, b), base)


# ---------------------------------------------------------------- the study

@dataclass
class MonteCarlo:
    """A Monte Carlo study: a base experiment, a number of runs, a seed and the distributions of the varied keys.

    Run ``i`` draws each key from its own generator (`generator`), so its values depend on (seed,
    i, key) only. Build one with `load` or `from_table`; run it with `run`.

    Parameters
    ----------
    base : Experiment
        The experiment every run starts from.
    runs : int
        The number of runs, > 0.
    seed : int
        The study's seed, >= 0.
    vary : list of Distribution
        The varied keys.
    name : str, default "montecarlo"
        The study's name (the progress bar and the figures' title).
    source : str, optional
        The file the study was read from, named in errors.

    Examples
    --------
    >>> from adaptfuzz.studies import montecarlo
    >>> mc = montecarlo.load("paper", study={"runs": 4, "seed": 1, "vary": {"plant.mp": {"uniform": [0.05, 0.15]}}})
    >>> mc.runs, mc.keys
    (4, ['plant.mp'])
    >>> mc.draw(2) == mc.draw(2)
    True
    """

    base: Experiment
    runs: int
    seed: int
    vary: list[Distribution]
    name: str = "montecarlo"
    source: str | None = None
    _key_tokens: dict = field(default_factory=dict, repr=False)

    @classmethod
    def from_table(cls, base: Experiment, table: dict, *, source: str | None = None, name: str | None = None,
                   runs: int | None = None, seed: int | None = None) -> "MonteCarlo":
        """Build a study from a ``[montecarlo]`` table.

        Parameters
        ----------
        base : Experiment
            The base experiment.
        table : dict
            The ``[montecarlo]`` table: ``runs`` (default 100), ``seed`` (default 0), ``vary`` (dotted key
            -> ``{distribution = [params]}``), ``vary_noise_seed``, ``vary_theta0_seed``.
        source : str, optional
            The file the table was read from, named in errors.
        name : str, optional
            The study's name (default the base experiment's).
        runs, seed : int, optional
            Override the table's.

        Returns
        -------
        MonteCarlo
            The study.

        Raises
        ------
        ConfigError
            For an unknown key, a bad count, seed or distribution, a study that varies nothing, or a
            varied key the experiment does not have.
        """
        def err(key, reason):
            return ConfigError(key, reason, source)

        if not isinstance(table, dict):
            raise err("montecarlo", f"must be a table, got {table!r}")
        for k in table:
            if k not in _TABLE_KEYS:
                hint = difflib.get_close_matches(k, _TABLE_KEYS, n=1)
                raise err(f"montecarlo.{k}", "unknown key" + (f"; did you mean {hint[0]!r}?" if hint else f"; expected one of {', '.join(_TABLE_KEYS)}"))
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
        cfg = base.config
        dists = []
        for key, spec in specs.items():
            where = f"montecarlo.vary.{key}" if key in vary else f"montecarlo.{next(f for f, k in SEED_KEYS.items() if k == key)}"
            try:
                tokens = parse_key(key)
            except ConfigError as exc:
                raise err(where, exc.reason) from None
            d = _distribution(key, spec, get(cfg, tokens), where, source)
            dists.append(d)
        mc = cls(base, runs, seed, dists, name or base.name, source)
        for d in dists:
            mc._check_key(d, where=f"montecarlo.vary.{d.key}" if d.key in vary else
                          f"montecarlo.{next(f for f, k in SEED_KEYS.items() if k == d.key)}")
        return mc

    def _check_key(self, d: Distribution, where: str) -> None:
        """The experiment must have the key: set in the file, or accepted by the loader when set."""
        tokens = parse_key(d.key)
        if get(self.base.config, tokens) is not MISSING:
            return
        parent = get(self.base.config, tokens[:-1])
        if isinstance(tokens[-1], int) or (parent is not MISSING and not isinstance(parent, dict)):
            raise ConfigError(where, f"the experiment has no key {d.key}", self.source)
        try:
            self.base.with_overrides({d.key: d.draw(self.generator(0, d.key))})
        except ConfigError as exc:
            raise ConfigError(where, f"the experiment has no key {d.key} ({exc.key}: {exc.reason})", self.source) from None

    @property
    def keys(self) -> list[str]:
        return [d.key for d in self.vary]

    @property
    def log_keys(self) -> list[str]:
        """The keys drawn on a log scale (loguniform, lognormal): plotted on a log axis."""
        return [d.key for d in self.vary if d.kind in ("loguniform", "lognormal")]

    def generator(self, index: int, key: str) -> np.random.Generator:
        """The random generator of one key in one run.

        Parameters
        ----------
        index : int
            The run index.
        key : str
            The varied key.

        Returns
        -------
        numpy.random.Generator
            Seeded by ``SeedSequence(seed, spawn_key=(index, crc32(key)))``.
        """
        return np.random.default_rng(np.random.SeedSequence(self.seed, spawn_key=(index, zlib.crc32(key.encode()))))

    def draw(self, index: int) -> dict[str, Any]:
        """The drawn values of one run.

        Parameters
        ----------
        index : int
            The run index, >= 0.

        Returns
        -------
        dict of str to object
            One value per varied key.

        Raises
        ------
        ParameterError
            When ``index`` is not a non-negative integer.
        """
        if not isinstance(index, int) or index < 0:
            raise ParameterError(f"run index: must be a non-negative integer, got {index!r}")
        return {d.key: d.draw(self.generator(index, d.key)) for d in self.vary}

    def experiment(self, index: int | dict) -> Experiment:
        """The experiment of one run: the base with the run's values set.

        Parameters
        ----------
        index : int or dict
            The run index, or a dict of drawn values (dotted key -> value).

        Returns
        -------
        Experiment
            The run's experiment.

        Raises
        ------
        ConfigError
            When the loader refuses a drawn value.
        """
        values = self.draw(index) if isinstance(index, int) else index
        return self.base.with_overrides(values)

    def spec(self) -> dict:
        """The study as data: what identifies it in a database.

        The success criteria of the base's ``[metrics]`` (``max_*``) do not change a row, so they
        are not part of it (the database keeps them under ``criteria``, and a re-run with other
        bounds resumes).

        Returns
        -------
        dict
            The base configuration, the distributions and the seed (not the number of runs: a study
            can be extended).
        """
        base = _jsonable(self.base.config)
        mt = base.get("metrics")
        if isinstance(mt, dict):
            base["metrics"] = {k: v for k, v in mt.items() if k not in CRITERIA}
        return {"base": base, "vary": {d.key: d.spec() for d in self.vary}, "seed": self.seed}

    def fingerprint(self) -> str:
        """A hash that identifies the study in a database.

        Returns
        -------
        str
            The SHA-256 of `spec` as sorted JSON, in hex.
        """
        return hashlib.sha256(json.dumps(self.spec(), sort_keys=True).encode()).hexdigest()


def _jsonable(v):
    return json.loads(json.dumps(v, sort_keys=True, default=str))


# ---------------------------------------------------------------- loading

def packaged_studies() -> list[str]:
    """The names of the packaged study files.

    Returns
    -------
    list of str
        Sorted names ("paper-montecarlo"), each loadable with `load`.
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


def load(experiment: str | Path | Experiment, *, study: str | Path | dict | None = None, overrides=None,
         runs: int | None = None, seed: int | None = None) -> MonteCarlo:
    """Load a study from files.

    A file holding only a ``[montecarlo]`` table names its base with ``montecarlo.experiment`` (a
    packaged name, or a path relative to the file).

    Parameters
    ----------
    experiment : str, Path or Experiment
        A packaged experiment ("paper"), a packaged study ("paper-montecarlo"), a TOML path, or an
        Experiment. Its ``[montecarlo]`` table is the study unless ``study`` is given.
    study : str, Path or dict, optional
        A study file, a packaged study name, or the ``[montecarlo]`` table as a dict.
    overrides : dict or list of str, optional
        Dotted keys set on the base (``{"controller.gamma": 500}`` or ``["controller.gamma=500"]``).
    runs, seed : int, optional
        Override the study's.

    Returns
    -------
    MonteCarlo
        The study.

    Raises
    ------
    ConfigError
        When a file cannot be found or read, there is no ``[montecarlo]`` table, or the study is
        invalid.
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
    if overrides:
        base = base.with_overrides(overrides)
    return MonteCarlo.from_table(base, table, source=table_src, name=name or f"{base.name}-montecarlo", runs=runs, seed=seed)


# ---------------------------------------------------------------- the database

def _q(name: str) -> str:
    return '"' + name.replace('"', '""') + '"'


def _version() -> str:
    from ..version import __version__
    return __version__


def connect(db: str | Path) -> tuple[sqlite3.Connection, set[str]]:
    """Open a study's SQLite database (its folder created).

    Parameters
    ----------
    db : str or Path
        The database file.

    Returns
    -------
    tuple
        (the connection, the names of its tables); a file that is no SQLite database is a
        ConfigError naming it.
    """
    db = Path(db)
    if db.is_dir():
        raise ConfigError("--db", f"{db} is a folder; give a database file, e.g. {db / 'montecarlo.db'}")
    folder(db.parent, "--db")
    try:
        conn = sqlite3.connect(db)
    except sqlite3.Error as exc:
        raise ConfigError("--db", f"cannot open {db}: {exc}") from None
    try:
        tables = {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
    except sqlite3.DatabaseError as exc:
        conn.close()
        raise ConfigError("", f"not a SQLite database ({exc})", str(db)) from None
    return conn, tables


def _open(db: str | Path, mc: MonteCarlo) -> sqlite3.Connection:
    conn, tables = connect(db)
    spec = mc.spec()
    if tables:
        if not {"study", "runs"} <= tables:
            conn.close()
            raise ConfigError("", "not an adaptfuzz Monte Carlo database (no study and runs tables); use another --db", str(db))
        stored = dict(conn.execute("SELECT key, value FROM study"))
        if stored.get("fingerprint") != mc.fingerprint():
            old = {k: json.loads(stored[k]) for k in ("base", "vary", "seed") if k in stored}
            what = [k for k in ("base", "vary", "seed") if old.get(k) != spec[k]]
            detail = {"base": "the base experiment", "vary": "the varied keys", "seed": "the seed"}
            diff = ", ".join(detail[k] for k in what) or "the study"
            if "seed" in what:
                diff = diff.replace("the seed", f"the seed ({old.get('seed')} there, {mc.seed} here)")
            conn.close()
            raise ConfigError("", f"holds another study ({diff} differ); refusing to mix rows: use another --db or delete it", str(db))
        if stored.get("version") != json.dumps(_version()):
            conn.close()
            raise ConfigError("", f"made with adaptfuzz {json.loads(stored.get('version', 'null'))}, this is {_version()}; "
                                  "refusing to mix rows of two versions: use another --db", str(db))
        runs = max(mc.runs, json.loads(stored.get("runs", "0")))
        try:
            with conn:
                conn.execute("UPDATE study SET value = ? WHERE key = 'runs'", (json.dumps(runs),))
                conn.execute("INSERT OR REPLACE INTO study VALUES ('criteria', ?)", (json.dumps(mc.base.built.criteria),))
        except sqlite3.Error as exc:
            saved = _count(conn, mc.runs)
            conn.close()
            raise StudyInterrupted(db, saved, mc.runs, f"cannot write to the database ({exc})") from None
        return conn
    cols = ", ".join([f"{_q(k)}" for k in mc.keys] + ["status TEXT NOT NULL", "diverged_at REAL", "reason TEXT"]
                     + [f"{_q(k)} REAL" for k in KEYS])
    try:
        _create(conn, mc, spec, cols)
    except sqlite3.Error as exc:
        conn.close()
        raise ConfigError("--db", f"cannot write to {db}: {exc}") from None
    return conn


def _create(conn: sqlite3.Connection, mc: MonteCarlo, spec: dict, cols: str) -> None:
    with conn:
        conn.execute("CREATE TABLE study (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
        conn.execute(f"CREATE TABLE runs (run INTEGER PRIMARY KEY, params TEXT NOT NULL, {cols})")
        rows = {"name": mc.name, "base": spec["base"], "base_source": mc.base.source, "vary": spec["vary"], "seed": mc.seed,
                "runs": mc.runs, "version": _version(), "fingerprint": mc.fingerprint(), "metrics": list(KEYS),
                "seeding": "SeedSequence(seed, spawn_key=(run, crc32(key)))", "criteria": mc.base.built.criteria}
        conn.executemany("INSERT INTO study VALUES (?, ?)", [(k, json.dumps(v) if k != "fingerprint" else v) for k, v in rows.items()])
        if mc.base.text is not None:
            conn.execute("INSERT INTO study VALUES (?, ?)", ("base_toml", mc.base.text))


def _cell(v):
    if isinstance(v, (list, dict)):
        return json.dumps(v)
    if isinstance(v, float) and math.isnan(v):
        return None
    return v


def _row(index: int, values: dict, status: str, diverged_at, reason: str, metrics: dict | None) -> tuple:
    m = [(_cell(float(metrics[k])) if metrics and k in metrics else None) for k in KEYS]
    return (index, json.dumps(values), *[_cell(values[k]) for k in values], status, diverged_at, reason, *m)


class StudyInterrupted(ConfigError):
    """A study stopped before its end (the database could not be written, or the user interrupted
    it): ``saved`` runs are in the database ``db``, and running the same study again resumes.

    Parameters
    ----------
    db : str
        The study database that holds the finished runs.
    saved : int
        Number of runs saved in ``db``.
    total : int
        Number of runs of the study.
    cause : str
        Why the study stopped; it opens the message.
    """

    def __init__(self, db: str, saved: int, total: int, cause: str):
        self.db, self.saved, self.total, self.cause = str(db), saved, total, cause
        super().__init__("", f"{cause}; {saved} of {total} runs are saved in {db}: run the same command again to resume "
                             "(finished runs are kept and skipped)", str(db))

    def __reduce__(self):
        return (type(self), (self.db, self.saved, self.total, self.cause))


#: Run indices looked up in the database at a time while walking a study (memory stays bounded
#: whatever the number of runs).
_WINDOW = 65536


def _pending(conn: sqlite3.Connection, runs: int, wanted: list[int] | None):
    """The run indices in [0, runs) not yet in the database, in order, found window by window (or
    among ``wanted``, sorted), so that neither a list of every index nor a set of the finished
    ones is ever held."""
    if wanted is not None:
        for lo in range(0, len(wanted), _WINDOW):
            part = wanted[lo:lo + _WINDOW]
            have = {r[0] for r in conn.execute(f"SELECT run FROM runs WHERE run IN ({','.join('?' * len(part))})", part)}
            yield from (i for i in part if i not in have)
        return
    for lo in range(0, runs, _WINDOW):
        hi = min(lo + _WINDOW, runs)
        have = {r[0] for r in conn.execute("SELECT run FROM runs WHERE run >= ? AND run < ?", (lo, hi))}
        if len(have) < hi - lo:
            yield from (i for i in range(lo, hi) if i not in have)


def _count(conn: sqlite3.Connection, runs: int) -> int:
    return conn.execute("SELECT COUNT(*) FROM runs WHERE run < ?", (runs,)).fetchone()[0]


def saved_runs(db: str | Path, runs: int | None = None) -> int:
    """Count the runs a study database holds.

    Parameters
    ----------
    db : str or Path
        The study database, opened read-only.
    runs : int, optional
        Count only the runs whose index is below this; all when None.

    Returns
    -------
    int
        The number of runs saved; 0 when the database is absent or cannot be read.
    """
    try:
        conn = sqlite3.connect(f"file:{Path(db)}?mode=ro", uri=True)
    except sqlite3.Error:
        return 0
    try:
        return _count(conn, 2 ** 63 - 1 if runs is None else runs)
    except sqlite3.Error:
        return 0
    finally:
        conn.close()


#: The largest chunk of runs: a chunk's experiments are held in memory together.
MAX_CHUNK = 100_000


def run(mc: MonteCarlo, db: str | Path, *, max_runs: int | None = None, chunk: int | None = None,
        on_result: Callable | None = None, progress: bool | Callable = False, indices=None, executor=None) -> dict:
    """Run the study's unfinished runs into a SQLite database.

    Runs go ``chunk`` at a time to the core (`adaptfuzz.simulation.map_chunks`), here or as tasks of
    ``executor``; only this process writes the database. Each chunk's rows are committed together
    when it finishes, so an interruption loses nothing committed and a re-run skips the finished
    runs. The run indices are streamed (found in the database window by window), so memory does
    not grow with the number of runs. A draw the loader rejects is stored with status "invalid"
    and its message. The rows are the same whatever the executor, the chunking and the number of
    workers.

    Parameters
    ----------
    mc : MonteCarlo
        The study.
    db : str or Path
        The database (created if absent; it must hold this study if it exists).
    max_runs : int, optional
        Run at most this many.
    chunk : int, optional
        Runs per batch, one executor task each (default `adaptfuzz.simulation.default_chunk`).
    on_result : callable, optional
        ``on_result(index, result)``, called for each simulated run; the workers then send the
        runs' logs back, not only their metrics.
    progress : bool, callable or Progress, default False
        True shows a progress bar (tqdm) with the rate, the time left and the failures so far; a
        callable is called as ``progress(info)`` after each committed chunk with the dict of
        `Progress.info`; a `Progress` is updated (and keeps the counts of statuses and verdicts).
    indices : iterable of int, optional
        Only these run indices (a share of the study, e.g. ``range(0, 100)``).
    executor : concurrent.futures.Executor, optional
        Run the chunks as tasks of this executor (a process pool, a Dask client's
        ``get_executor()``, mpi4py's ``MPIPoolExecutor``).

    Returns
    -------
    dict
        ``{"done": runs already in the database, "ran": runs added, "todo": runs still missing}``.

    Raises
    ------
    ConfigError
        When ``max_runs``, ``chunk`` or ``indices`` is invalid.
    ConfigError
        When the database holds another study.
    StudyInterrupted
        When the database cannot be written (a full disk, a read-only folder): it says how many
        runs are saved; a KeyboardInterrupt carries the same count in its ``saved`` attribute.
    Exception
        An exception raised by a Python plant, as it was.
    """
    from itertools import islice

    from ..simulation import default_chunk, map_chunks, run_inputs, summary, to_result

    if max_runs is not None and (not isinstance(max_runs, int) or isinstance(max_runs, bool) or max_runs < 0):
        raise ConfigError("max_runs", f"must be a non-negative integer, got {max_runs!r}")
    chunk = default_chunk(executor) if chunk is None else chunk
    if not isinstance(chunk, int) or isinstance(chunk, bool) or not 1 <= chunk <= MAX_CHUNK:
        raise ConfigError("chunk", f"must be an integer in [1, {MAX_CHUNK}], got {chunk!r}")
    wanted = None
    if indices is not None:
        wanted = sorted(set(indices))
        bad = [i for i in wanted if not (isinstance(i, (int, np.integer)) and not isinstance(i, bool) and 0 <= i < mc.runs)]
        if bad:
            raise ConfigError("indices", f"must be run indices in [0, {mc.runs}), got {bad[:5]}")
        wanted = [int(i) for i in wanted]
    conn = _open(db, mc)
    placeholders = ", ".join("?" * (2 + len(mc.keys) + 3 + len(KEYS)))
    insert = f"INSERT INTO runs VALUES ({placeholders})"
    tracker = None
    done = ran = 0
    try:
        done = _count(conn, mc.runs)
        missing = mc.runs - done if wanted is None else sum(1 for _ in _pending(conn, mc.runs, wanted))
        todo = _pending(conn, mc.runs, wanted)
        planned = missing if max_runs is None else min(missing, max_runs)
        if max_runs is not None:
            todo = islice(todo, max_runs)
        tracker = progress if isinstance(progress, Progress) else \
            Progress(bar=progress is True, callback=progress if callable(progress) else None, name=mc.name)
        tracker.start(mc.runs, done, planned)
        full = on_result is not None

        def chunks():
            # built here, one chunk ahead of the workers: the drawn values are validated with the
            # loader's messages and only the core objects travel
            while True:
                part = list(islice(todo, chunk))
                if not part:
                    return
                invalid, meta, runs, windows = [], [], [], []
                for i in part:
                    values = mc.draw(i)
                    try:
                        exp = mc.experiment(values)
                    except ConfigError as exc:
                        invalid.append(_row(i, values, "invalid", None, str(exc), None))
                        continue
                    meta.append((i, values, exp))
                    args, window = run_inputs(exp, thin=not full)
                    runs.append(args)
                    windows.append(window)
                yield (invalid, meta), runs, windows

        for (rows, meta), outs in map_chunks(chunks(), executor=executor, full=full):
            found = []
            for (i, values, exp), out in zip(meta, outs):
                if full:
                    r = to_result(out, exp)
                    on_result(i, r)
                    out = summary(r)
                rows.append(_row(i, values, out["status"], out["diverged_at"], out["reason"], out["metrics"]))
                found.append(out)
            try:
                with conn:
                    conn.executemany(insert, sorted(rows))
            except sqlite3.Error as exc:
                raise StudyInterrupted(db, done + ran, mc.runs, f"cannot write to the database ({exc})") from None
            ran += len(rows)
            tracker.update(len(rows) - len(found), found)
        return {"done": done, "ran": ran, "todo": missing - ran}
    except KeyboardInterrupt as exc:
        exc.saved = done + ran
        raise
    finally:
        if tracker is not None:
            tracker.close()
        conn.close()


class Progress:
    """Progress of a study: runs done, rate, time left, failures so far, on a tqdm bar and/or a callback.

    Parameters
    ----------
    bar : bool, default False
        Show a tqdm bar.
    callback : callable, optional
        ``callback(info)`` after each chunk, with the dict of `info`.
    name : str, optional
        The bar's label (default the study's name).

    Attributes
    ----------
    counts : dict of str to int
        Runs per status ("ok", "diverged", "invalid") so far.
    verdicts : dict of str to int
        Runs per verdict so far, when the results carry one.
    """

    def __init__(self, *, bar: bool = False, callback: Callable | None = None, name: str | None = None):
        import time

        self._clock = time.perf_counter
        self.bar_wanted, self.callback, self.name = bar, callback, name
        self.total = self.initial = self.planned = self.ran = 0
        self.counts: dict[str, int] = {}
        self.verdicts: dict[str, int] = {}
        self.t0 = self._clock()
        self.bar = None

    def start(self, total: int, initial: int, planned: int) -> None:
        """Start counting.

        Parameters
        ----------
        total : int
            The study's runs.
        initial : int
            Runs already in the database.
        planned : int
            Runs to run now (the rate and the time left count these).
        """
        self.total, self.initial, self.planned, self.ran = total, initial, planned, 0
        self.t0 = self._clock()
        if self.bar_wanted and self.bar is None:
            from tqdm import tqdm

            self.bar = tqdm(total=total, initial=initial, desc=self.name or "montecarlo", unit="run")

    def update(self, invalid: int, summaries: list[dict]) -> None:
        """Count a committed chunk.

        Parameters
        ----------
        invalid : int
            Its draws that the loader refused.
        summaries : list of dict
            Its simulated runs (`adaptfuzz.simulation.summary`).
        """
        if invalid:
            self.counts["invalid"] = self.counts.get("invalid", 0) + invalid
        for s in summaries:
            self.counts[s["status"]] = self.counts.get(s["status"], 0) + 1
            v = s.get("verdict")
            if v is not None:
                v = str(getattr(v, "name", v))
                self.verdicts[v] = self.verdicts.get(v, 0) + 1
        n = invalid + len(summaries)
        self.ran += n
        info = self.info()
        if self.bar is not None:
            self.bar.set_postfix(failures=info["failures"], refresh=False)
            self.bar.update(n)
        if self.callback is not None:
            self.callback(info)

    def info(self) -> dict:
        """The progress so far.

        Returns
        -------
        dict
            ``done`` (runs in the database), ``total``, ``ran`` (this invocation), ``rate`` (runs/s of
            this invocation), ``eta`` (seconds left at that rate, None before the first chunk),
            ``failures`` (runs this invocation that did not hold), ``counts`` (per status) and
            ``verdicts`` (per verdict, when the results carry one).
        """
        dt = self._clock() - self.t0
        rate = self.ran / dt if dt > 0 and self.ran else 0.0
        left = self.planned - self.ran
        return {"done": self.initial + self.ran, "total": self.total, "ran": self.ran, "rate": rate,
                "eta": (left / rate if rate > 0 else None), "failures": self.ran - self.counts.get("ok", 0),
                "counts": dict(self.counts), "verdicts": dict(self.verdicts)}

    def close(self) -> None:
        """Close the bar."""
        if self.bar is not None:
            self.bar.close()


def read_rows(db: str | Path, *, runs: int | None = None, max_rows: int | None = None) -> tuple[dict, list[dict]]:
    """Read a study's database.

    Parameters
    ----------
    db : str or Path
        The database written by `run`.
    runs : int, optional
        Only the runs below this index.
    max_rows : int, optional
        At most this many rows: every k-th run, k the smallest step that keeps at most
        ``max_rows``, so that a figure of a huge study stays within memory.

    Returns
    -------
    study : dict
        The study table (fingerprint, base TOML, distributions, seed, ...).
    rows : list of dict
        One per run, ordered by run: ``run``, ``params`` (the drawn values), ``status``,
        ``diverged_at``, ``reason`` and the metrics (NULL read as nan).

    Raises
    ------
    ConfigError
        When the file does not exist or is not a Monte Carlo database.
    """
    db = Path(db)
    if not db.is_file():
        raise ConfigError("", "no such database", str(db))
    conn = sqlite3.connect(db)
    try:
        study = {k: (v if k in ("fingerprint", "base_toml") else json.loads(v)) for k, v in conn.execute("SELECT key, value FROM study")}
        limit = 2 ** 63 - 1 if runs is None else int(runs)
        step = 1
        if max_rows is not None:
            n = _count(conn, limit)
            step = max(1, -(-n // max(1, max_rows)))
        cur = conn.execute(f"SELECT run, params, status, diverged_at, reason, {', '.join(_q(k) for k in KEYS)} FROM runs "
                           "WHERE run < ? AND run % ? = 0 ORDER BY run", (limit, step))
        rows = []
        for r in cur:
            rows.append({"run": r[0], "params": json.loads(r[1]), "status": r[2], "diverged_at": r[3], "reason": r[4],
                         **{k: (math.nan if v is None else float(v)) for k, v in zip(KEYS, r[5:])}})
    except sqlite3.DatabaseError as exc:
        raise ConfigError("", f"not an adaptfuzz Monte Carlo database ({exc})", str(db)) from None
    finally:
        conn.close()
    return study, rows


# ---------------------------------------------------------------- summary and figures

QUANTILES = (0.05, 0.5, 0.95)


def summarize(rows: list[dict], *, metric: str = "rms_e1_steady", criteria: dict[str, float] | None = None) -> dict:
    """Summarise a study's rows.

    Parameters
    ----------
    rows : list of dict
        The rows of `read_rows`.
    metric : str, default "rms_e1_steady"
        The metric that picks the worst run.
    criteria : dict of str to float, optional
        The success criteria, metric -> largest passing value (the base experiment's
        ``[metrics]`` bounds: `study_criteria`).

    Returns
    -------
    dict
        ``runs``, ``counts`` (per status), ``ok``, ``success_rate``, ``quantiles`` (5/50/95 % of each
        metric over the runs that held), ``worst`` (the held run with the largest ``metric``),
        ``worst_metric``, ``first_failure`` (the earliest divergence) and ``verdicts`` ("pass" /
        "fail" counts against ``criteria``). `summarize_db` gives the same from the database
        without loading its rows.
    """
    from ..metrics import verdict

    criteria = dict(criteria or {})
    n = len(rows)
    ok = [r for r in rows if r["status"] == "ok"]
    counts: dict[str, int] = {}
    for r in rows:
        counts[r["status"]] = counts.get(r["status"], 0) + 1
    quant = {}
    for k in KEYS:
        v = np.array([r[k] for r in ok], dtype=float)
        v = v[np.isfinite(v)]
        quant[k] = {f"{int(round(q * 100))}%": (float(np.quantile(v, q)) if v.size else math.nan) for q in QUANTILES}
    worst = max(ok, key=lambda r: r[metric] if math.isfinite(r[metric]) else -math.inf) if ok else None
    failed = [r for r in rows if r["status"] == "diverged"]
    first = min(failed, key=lambda r: (r["diverged_at"], r["run"])) if failed else None
    passed = sum(verdict(r["status"], r, criteria)[0] == "pass" for r in ok)
    return {"runs": n, "counts": counts, "ok": len(ok), "success_rate": (len(ok) / n if n else math.nan),
            "quantiles": quant, "worst": worst, "worst_metric": metric, "first_failure": first,
            "criteria": criteria, "verdicts": {"pass": passed, "fail": n - passed}}


def study_criteria(study: dict) -> dict[str, float]:
    """The success criteria of a database's base experiment (its ``[metrics]`` bounds, metric ->
    largest passing value), as stored with the study; none for a database written before them."""
    c = study.get("criteria") or {}
    return {k: float(v) for k, v in c.items()} if isinstance(c, dict) else {}


def _quantile(conn: sqlite3.Connection, where: str, args: tuple, col: str, n: int, q: float) -> float:
    """np.quantile (linear) of the ``n`` sorted values of ``col`` selected by ``where``, reading the
    two values it interpolates between only."""
    # numpy's virtual index of the linear method is (n - 1) q; on the pair [v_lo, v_hi] it is the
    # fraction itself, so np.quantile of the pair interpolates exactly as it does on all n values
    vi = (n - 1) * q
    lo = int(np.floor(vi))
    lo = min(max(lo, 0), n - 1)
    hi = min(lo + 1, n - 1)
    vals = [r[0] for r in conn.execute(f"SELECT {col} FROM runs WHERE {where} ORDER BY {col} LIMIT ? OFFSET ?",
                                       (*args, hi - lo + 1, lo))]
    if hi == lo:
        return float(vals[0])
    return float(np.quantile(np.array(vals[:2], dtype=float), vi - np.floor(vi)))


def summarize_db(db: str | Path, *, runs: int | None = None, metric: str = "rms_e1_steady",
                 criteria: dict[str, float] | None = None) -> dict:
    """Summarise the runs of a study database, as `summarize` does its rows, computed in SQL.

    Memory does not grow with the number of runs: nothing but the summary is loaded.

    Parameters
    ----------
    db : str or Path
        The study database, opened read-only.
    runs : int, optional
        Summarise only the runs whose index is below this; all when None.
    metric : str, default "rms_e1_steady"
        The metric that picks the worst run.
    criteria : dict of str to float, optional
        The success criteria, metric -> largest passing value; None means the study's own
        (`study_criteria` of the database's study table).

    Returns
    -------
    dict
        ``runs``, ``counts`` (per status), ``ok``, ``success_rate``, ``quantiles`` (5/50/95 % of each
        metric over the finite values of the runs that held), ``worst`` (the held run with the
        largest finite ``metric``), ``worst_metric``, ``first_failure`` (the earliest divergence),
        ``criteria`` and ``verdicts`` ("pass" / "fail" counts against ``criteria``).

    Raises
    ------
    ConfigError
        When ``db`` is not a file, or not an adaptfuzz Monte Carlo database.
    """
    db = Path(db)
    if not db.is_file():
        raise ConfigError("", "no such database", str(db))
    conn = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    try:
        study = {k: (v if k in ("fingerprint", "base_toml") else json.loads(v)) for k, v in conn.execute("SELECT key, value FROM study")}
        criteria = study_criteria(study) if criteria is None else dict(criteria)
        limit = 2 ** 63 - 1 if runs is None else int(runs)
        counts = dict(conn.execute("SELECT status, COUNT(*) FROM runs WHERE run < ? GROUP BY status ORDER BY status", (limit,)))
        n = sum(counts.values())
        ok = counts.get("ok", 0)
        finite = "{c} IS NOT NULL AND abs({c}) <= 1.7976931348623157e308"
        quant = {}
        for k in KEYS:
            c = _q(k)
            where = f"run < ? AND status = 'ok' AND {finite.format(c=c)}"
            m = conn.execute(f"SELECT COUNT(*) FROM runs WHERE {where}", (limit,)).fetchone()[0]
            quant[k] = {f"{int(round(q * 100))}%": (_quantile(conn, where, (limit,), c, m, q) if m else math.nan) for q in QUANTILES}
        cols = f"run, params, status, diverged_at, reason, {', '.join(_q(k) for k in KEYS)}"

        def as_row(r):
            return None if r is None else {"run": r[0], "params": json.loads(r[1]), "status": r[2], "diverged_at": r[3], "reason": r[4],
                                           **{k: (math.nan if v is None else float(v)) for k, v in zip(KEYS, r[5:])}}

        c = _q(metric)
        worst = conn.execute(f"SELECT {cols} FROM runs WHERE run < ? AND status = 'ok' AND {finite.format(c=c)} "
                             f"ORDER BY {c} DESC, run LIMIT 1", (limit,)).fetchone()
        if worst is None:
            worst = conn.execute(f"SELECT {cols} FROM runs WHERE run < ? AND status = 'ok' ORDER BY run LIMIT 1", (limit,)).fetchone()
        first = conn.execute(f"SELECT {cols} FROM runs WHERE run < ? AND status = 'diverged' ORDER BY diverged_at, run LIMIT 1",
                             (limit,)).fetchone()
        bounds = " AND ".join(f"{finite.format(c=_q(m))} AND {_q(m)} <= ?" for m in criteria) or "1"
        passed = conn.execute(f"SELECT COUNT(*) FROM runs WHERE run < ? AND status = 'ok' AND {bounds}",
                              (limit, *criteria.values())).fetchone()[0]
    except sqlite3.DatabaseError as exc:
        raise ConfigError("", f"not an adaptfuzz Monte Carlo database ({exc})", str(db)) from None
    finally:
        conn.close()
    return {"runs": n, "counts": counts, "ok": ok, "success_rate": (ok / n if n else math.nan), "quantiles": quant,
            "worst": as_row(worst), "worst_metric": metric, "first_failure": as_row(first), "criteria": criteria,
            "verdicts": {"pass": passed, "fail": n - passed}}


def write_figures(rows: list[dict], out: str | Path, *, title: str = "Monte Carlo", metric: str = "rms_e1_steady",
                  log_keys=(), units=None, key_units=None) -> list[Path]:
    """The study's figures: distributions and scatter plots (`adaptfuzz.plotting.montecarlo.write_figures`).

    The seed keys get no scatter plot.

    Parameters
    ----------
    rows : list of dict
        The rows of `read_rows`.
    out : str or Path
        The folder (created if absent).
    title : str, default "Monte Carlo"
        The figures' title.
    metric : str, default "rms_e1_steady"
        The metric of the scatter plots.
    log_keys : iterable of str, optional
        Keys drawn on a log axis (`MonteCarlo.log_keys`).
    units, key_units : dict of str to str, optional
        The units of the metrics and of the varied keys, for the axes.

    Returns
    -------
    list of Path
        The files written.
    """
    from ..plotting.montecarlo import write_figures as draw

    return draw(rows, out, title=title, metric=metric, log_keys=log_keys, skip_keys=tuple(SEED_KEYS.values()),
                quantiles=QUANTILES, units=units, key_units=key_units)


def summary_json(summary: dict) -> str:
    """The summary as JSON, non-finite numbers as null.

    Parameters
    ----------
    summary : dict
        The result of `summarize`.

    Returns
    -------
    str
        Indented JSON text.
    """
    def clean(v):
        if isinstance(v, float) and not math.isfinite(v):
            return None
        if isinstance(v, dict):
            return {k: clean(x) for k, x in v.items()}
        if isinstance(v, list):
            return [clean(x) for x in v]
        return v
    return json.dumps(clean(summary), indent=2) + "\n"
