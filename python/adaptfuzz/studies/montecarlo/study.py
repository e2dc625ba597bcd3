"""A Monte Carlo study: its base experiment, its seeded distributions and the draws of each run.

The study's documents are read and checked by `adaptfuzz.config.studyfile`; this module draws.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ...config import Experiment
from ...config.experiment import CRITERIA
from ...config.studyfile import check_varied_key, montecarlo_table, read_montecarlo
from ...config.values import as_number
from ...errors import ParameterError

__all__ = ["Distribution", "MonteCarlo", "load"]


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
        runs, seed, entries = montecarlo_table(table, base.config, source, runs=runs, seed=seed)
        dists = [Distribution(key, kind, params, value) for key, _, kind, params, value in entries]
        mc = cls(base, runs, seed, dists, name or base.name, source)
        for d, (_, where, *_) in zip(dists, entries):
            check_varied_key(mc.base, d.key, lambda d=d: d.draw(mc.generator(0, d.key)), where, source)
        return mc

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
    base, table, table_src, name = read_montecarlo(experiment, study)
    if overrides:
        base = base.with_overrides(overrides)
    return MonteCarlo.from_table(base, table, source=table_src, name=name or f"{base.name}-montecarlo", runs=runs, seed=seed)

