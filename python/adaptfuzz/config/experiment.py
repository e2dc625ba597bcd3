"""An experiment: a TOML document, validated and built into core objects.

An experiment has the tables ``[plant]``, ``[reference]``, ``[disturbance]``, ``[initial]``,
``[controller]``, ``[simulation]``, ``[sensor]``, ``[actuator]`` and ``[metrics]``. Each table with a
``type`` maps onto the builder registered for that type (`adaptfuzz.config.registry`); its
other keys are the core constructor's keyword arguments. Validation is the core's: the loader adds
where in the file a problem is ("paper.toml: plant.mp: must be > 0, got -1"). Any number may be
written as an arithmetic expression of ``pi`` in a string, e.g. ``amplitude = "pi/6"``.
"""

from __future__ import annotations

import copy
import difflib
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from .. import _core
from ..metrics import CRITERION_KEY
from ..errors import ConfigError
from . import budgets
from .overrides import apply as apply_overrides, parse_assignment
from .controllers import ControllerBuild
from .estimators import check_measurement
from .plants import PlantBuild
from .registry import REGISTRY
from .signals import signal
from .documents import ActuatorTable, InitialTable, MetricsTable, SensorTable, SimulationTable
from .schema import check
from .tables import Context, construct, table
from .values import number, numbers

__all__ = ["Experiment", "Built", "TOP_LEVEL", "CRITERIA", "packaged_experiments", "packaged_text", "criteria",
           "check_name"]

#: The top-level keys of an experiment file. ``montecarlo`` (a Monte Carlo study of the experiment,
#: `adaptfuzz.studies.montecarlo`), ``compare`` (``[[compare]]`` variants run side by side,
#: `adaptfuzz.studies.variants`) and ``tune`` (a tuning study, `adaptfuzz.studies.tune`) are read
#: by those studies; the build ignores them.
TOP_LEVEL = ["name", "description", "montecarlo", "tune", "plant", "reference", "disturbance", "initial", "controller", "simulation",
             "sensor", "actuator", "metrics", "compare"]


#: The tables of an experiment that no registered kind builds, and their declarations.
_TABLES = {"initial": InitialTable, "simulation": SimulationTable, "sensor": SensorTable, "actuator": ActuatorTable,
           "metrics": MetricsTable}

#: The success criteria a ``[metrics]`` table may set: key -> the metric it bounds from above.
CRITERIA = {key: metric for metric, key in CRITERION_KEY.items()}


def criteria(mt: dict, ctx: Context) -> dict[str, float]:
    """Read the success criteria of a ``[metrics]`` table.

    Parameters
    ----------
    mt : dict
        The ``[metrics]`` table; its ``max_*`` keys (`CRITERIA`) are the criteria, others are ignored.
    ctx : adaptfuzz.config.tables.Context
        The experiment file being read, for errors.

    Returns
    -------
    dict of str to float
        Metric -> largest passing value, for each criterion the table sets.

    Raises
    ------
    ConfigError
        When a criterion is not a number, or not > 0.
    """
    out = {}
    for key, metric in CRITERIA.items():
        if key in mt:
            v = number(f"metrics.{key}", mt[key], ctx)
            if not v > 0:
                raise ctx.error(f"metrics.{key}", f"must be > 0, got {v:g}")
            out[metric] = v
    return out


def check_name(v: Any, key: str, source: str | None) -> str:
    """Check an experiment or study name: it names the output folder, so it must be one plain folder name.

    Parameters
    ----------
    v : Any
        The name read from the file.
    key : str
        The key it was read from, named in the error.
    source : str or None
        The file it was read from, named in the error.

    Returns
    -------
    str
        ``v``, unchanged.

    Raises
    ------
    ConfigError
        When ``v`` is not a non-empty string, or holds a path separator, a NUL or ':', starts with
        a dot, or is "." or "..".
    """
    if not isinstance(v, str) or not v.strip():
        raise ConfigError(key, f"must be a non-empty string, got {v!r}", source)
    if "/" in v or "\\" in v or "\0" in v or v in (".", "..") or v.startswith(".") or ":" in v:
        raise ConfigError(key, f"names the output folder, so it must be a plain folder name (no path separators, no "
                               f"leading dot, no ':'), got {v!r}", source)
    return v


@dataclass
class Built:
    """Core objects of one experiment, ready for the loop.

    Parameters
    ----------
    plant : PlantBuild
        The plant and its facts (tracked states, bounds, state roles).
    controller : ControllerBuild
        The controller and what its builder records (design matrices, true parameters).
    reference : adaptfuzz.signals.Signal
        The reference x*(t) of the first tracked state.
    disturbance : adaptfuzz.signals.Signal
        The disturbance d(t) (zero when the file has no ``[disturbance]``).
    x0 : numpy.ndarray
        The initial plant state.
    settings : adaptfuzz.signals.Settings
        Timing, tracked states and divergence bounds.
    sensor : adaptfuzz.signals.Sensor
        Measurement noise and quantisation.
    actuator : adaptfuzz.signals.Actuator
        Delay, rate limit and saturation of the input.
    steady_from : float
        Start of the metrics' steady window, s.
    settling_band : float
        The band of the settling time.
    criteria : dict of str to float
        The success criteria of ``[metrics]``: metric name -> its largest value that passes.
    log_bytes : int
        The size of the run's logs in bytes (checked against the log budget before the run).
    measured : tuple of int
        The plant states the sensors give (``[sensor] measured``; every state by default).
    """

    plant: PlantBuild
    controller: ControllerBuild
    reference: Any
    disturbance: Any
    x0: np.ndarray
    settings: Any
    sensor: Any
    actuator: Any
    steady_from: float
    settling_band: float
    #: The success criteria of ``[metrics]``: metric name -> its largest value that passes.
    criteria: dict[str, float] = field(default_factory=dict)
    #: The size of the run's logs in bytes (checked against the log budget before the run).
    log_bytes: int = 0
    #: The measured states (``[sensor] measured``); empty: every state is measured.
    measured: tuple = ()


def packaged_experiments() -> list[str]:
    """The names of the packaged experiments.

    Returns
    -------
    list of str
        Sorted names ("drift", "paper", "swingup", ...), each loadable with `Experiment.load`.
    """
    return sorted(p.name[:-5] for p in resources.files("adaptfuzz").joinpath("experiments").iterdir() if p.name.endswith(".toml"))


def packaged_text(name: str) -> str:
    """The TOML text of a packaged experiment.

    Parameters
    ----------
    name : str
        A name of `packaged_experiments` ("paper").

    Returns
    -------
    str
        The file's text (``adaptfuzz config show NAME`` prints it).
    """
    return resources.files("adaptfuzz").joinpath("experiments", f"{name}.toml").read_text()


class Experiment:
    """One experiment: its TOML configuration, validated and built into core objects.

    Building happens at construction, so an invalid file fails here, with a `ConfigError` naming
    the file and key ("paper.toml: plant.mp: must be > 0, got -1").

    Parameters
    ----------
    config : dict
        The parsed TOML document (kept as given; use `from_dict` for a copy).
    source : str, optional
        The file or packaged experiment it came from, named in error messages.
    text : str, optional
        The TOML text it was read from.

    Attributes
    ----------
    built : Built
        The core objects, ready for `adaptfuzz.simulate`.

    Raises
    ------
    ConfigError
        When a table, key or value is invalid.

    Examples
    --------
    >>> from adaptfuzz import Experiment
    >>> exp = Experiment.load("paper")
    >>> exp.name, exp.built.settings.ts
    ('paper', 0.001)
    """

    def __init__(self, config: dict, source: str | None = None, text: str | None = None):
        self.config = config
        self.source = source
        self.text = text
        self.built = self._build()

    @classmethod
    def load(cls, name_or_path: str | Path) -> "Experiment":
        """Load a packaged experiment by name or a TOML file by path.

        Parameters
        ----------
        name_or_path : str or Path
            A name of `packaged_experiments` ("paper") or the path of a UTF-8 TOML file.

        Returns
        -------
        Experiment
            The experiment, validated and built.

        Raises
        ------
        ConfigError
            When there is no such experiment or file, the file is not UTF-8 TOML, or it is invalid.
        """
        if not isinstance(name_or_path, (str, Path)):
            raise ConfigError("", f"an experiment is a packaged name or a TOML path, got {type(name_or_path).__name__}")
        s = str(name_or_path)
        if s in packaged_experiments():
            return cls.from_toml(packaged_text(s), source=f"{s}.toml")
        path = Path(s)
        if not path.exists():
            raise ConfigError("", f"no packaged experiment or file named {s!r}; packaged: {', '.join(packaged_experiments())}")
        if not path.is_file():
            raise ConfigError("", f"{s!r} is not a file (an experiment is a TOML file)")
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError as exc:
            raise ConfigError("", f"not UTF-8 text (byte {exc.start}): a TOML file must be UTF-8", str(path)) from None
        except OSError as exc:
            raise ConfigError("", f"cannot read: {exc.strerror}", str(path)) from None
        return cls.from_toml(text, source=str(path))

    @classmethod
    def from_toml(cls, text: str, source: str | None = None) -> "Experiment":
        """An experiment from TOML text.

        Parameters
        ----------
        text : str
            The TOML document.
        source : str, optional
            Where the text came from, named in error messages.

        Returns
        -------
        Experiment
            The experiment, validated and built.

        Raises
        ------
        ConfigError
            When the text is not TOML or the experiment is invalid.
        """
        try:
            cfg = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise ConfigError("", f"invalid TOML: {exc}", source) from None
        return cls(cfg, source, text)

    @classmethod
    def from_dict(cls, config: dict, source: str | None = None) -> "Experiment":
        """An experiment from a configuration dict (copied deeply).

        Parameters
        ----------
        config : dict
            Tables and keys as an experiment file holds them.
        source : str, optional
            Where the configuration came from, named in error messages.

        Returns
        -------
        Experiment
            The experiment, validated and built.

        Raises
        ------
        ConfigError
            When the configuration is invalid.
        """
        return cls(copy.deepcopy(config), source)

    def with_overrides(self, overrides: dict[str, Any] | list[str]) -> "Experiment":
        """A copy with dotted keys set.

        Parameters
        ----------
        overrides : dict or list of str
            ``{"controller.gamma": 500}``, ``{"controller.design.q[0]": 50}`` or
            ``["controller.gamma=500"]`` (values of the list form are read as TOML values; a bare
            word stays a string). See `adaptfuzz.config.overrides`.

        Returns
        -------
        Experiment
            A new experiment, validated and built; this one is unchanged.

        Raises
        ------
        ConfigError
            When a key is malformed, indexes past a list, or the result is invalid.

        Examples
        --------
        >>> from adaptfuzz import Experiment
        >>> exp = Experiment.load("paper").with_overrides({"controller.gamma": 500, "simulation.t_end": 10})
        >>> exp.config["controller"]["gamma"], exp.built.settings.t_end
        (500, 10.0)
        """
        if isinstance(overrides, str) or not isinstance(overrides, (dict, list, tuple)):
            raise ConfigError("", f"overrides are a dict of dotted keys or a list of \"key=value\", got {type(overrides).__name__}",
                              self.source)
        if not isinstance(overrides, dict):
            overrides = dict(parse_assignment(o, self.source) for o in overrides)
        return Experiment(apply_overrides(self.config, overrides, self.source), self.source)

    @property
    def name(self) -> str:
        """The file's ``name`` key, else the stem of its source."""
        return str(self.config.get("name", Path(self.source or "experiment").stem))

    def _build(self) -> Built:
        cfg = self.config
        ctx = Context(self.source)
        if "name" in cfg:
            check_name(cfg["name"], "name", self.source)
        for k in cfg:
            if k not in TOP_LEVEL:
                hint = difflib.get_close_matches(k, TOP_LEVEL, n=1)
                raise ctx.error(k, "unknown table" + (f"; did you mean {hint[0]!r}?" if hint else f"; expected one of {', '.join(TOP_LEVEL)}"))
        pb = REGISTRY.build("plant", table(cfg, "plant", ctx, required=True), "plant", ctx)
        reference = signal(table(cfg, "reference", ctx, required=True), "reference", ctx)
        dt = table(cfg, "disturbance", ctx)
        disturbance = signal(dt, "disturbance", ctx) if dt else _core.Signal.constant(0.0)

        it = table(cfg, "initial", ctx)
        check(it, InitialTable, "initial", ctx, values=False)
        x0 = np.asarray(numbers("initial.x0", it.get("x0", [0.0] * pb.plant.dim), ctx, pb.plant.dim))
        if not np.all(np.isfinite(x0)):
            i = int(np.argmin(np.isfinite(x0)))
            raise ctx.error(f"initial.x0[{i}]", f"must be finite, got {x0[i]}")

        ct = table(cfg, "controller", ctx, required=True)
        cb = REGISTRY.build("controller", ct, "controller", ctx, pb)

        st = dict(table(cfg, "simulation", ctx))
        # the core's type errors of Settings name no argument: the kinds of value are checked first
        check(st, SimulationTable, "simulation", ctx, values="types")
        max_log_bytes = st.pop("max_log_bytes", None)
        for k in ("substeps", "theta_every", "log_every"):
            if k in st and (not isinstance(st[k], int) or isinstance(st[k], bool)):
                raise ctx.error(f"simulation.{k}", f"must be an integer, got {st[k]!r}")
            if k in st and st[k] < 1:
                raise ctx.error(f"simulation.{k}", f"must be >= 1, got {st[k]}")
        bounds = st.pop("bounds", None)
        if bounds is None:
            bounds = pb.bounds
        else:
            if not isinstance(bounds, list) or not all(isinstance(b, list) and len(b) == 2 for b in bounds):
                raise ctx.error("simulation.bounds", "must be a list of [state index, bound] pairs")
            for i, b in enumerate(bounds):
                if not isinstance(b[0], int) or isinstance(b[0], bool) or not 0 <= b[0] < pb.plant.dim:
                    raise ctx.error(f"simulation.bounds[{i}]", f"the state index must be an integer in [0, {pb.plant.dim}), got {b[0]!r}")
            bounds = [(b[0], number(f"simulation.bounds[{i}]", b[1], ctx)) for i, b in enumerate(bounds)]
        for i, bound in bounds:
            if abs(x0[i]) > bound:
                raise ctx.error(f"initial.x0[{i}]", f"|x0[{i}]| = {abs(x0[i]):g} is already beyond its divergence bound {bound:g} "
                                                    "(simulation.bounds or the plant's)")
        settings = construct(_core.Settings, {"ts": 1e-3, "t_end": 20.0, **st}, "simulation", ctx,
                             extra={"tracked": pb.tracked, "bounds": bounds, "wrap": pb.wrap})
        theta = np.asarray(cb.controller.theta)
        n_psi = theta.size if type(cb.controller).__name__ == "RegressorAdaptiveController" else 0
        log_bytes = budgets.check_logs(settings, pb.plant.dim, theta.size, n_psi, max_log_bytes, ctx)
        mod = ct.get("modification")
        if st.get("mode") == "continuous" and isinstance(mod, dict) and mod.get("type") == "dead-zone" \
                and isinstance(mod.get("tau_f"), (int, float)) and mod["tau_f"] > 0:
            raise ctx.error("controller.modification.tau_f", f"the filtered dead zone (tau_f = {mod['tau_f']:g} > 0) is sampled-data only; "
                            "use simulation.mode = \"sampled\" or tau_f = 0 in the continuous mode")
        # the core's type errors of Sensor and Actuator name no argument: the kinds of value are checked first
        check(table(cfg, "sensor", ctx), SensorTable, "sensor", ctx, values="types", skip=("measured",))
        check(table(cfg, "actuator", ctx), ActuatorTable, "actuator", ctx, values="types")
        sensor = construct(_core.Sensor, table(cfg, "sensor", ctx), "sensor", ctx, skip=("measured",))
        measured = check_measurement(cfg, cb.controller, pb.tracked, pb.plant.dim, settings.ts, st.get("mode") == "continuous", ctx)
        actuator = construct(_core.Actuator, table(cfg, "actuator", ctx), "actuator", ctx)
        for key, obj in (("sensor.noise_std", sensor.noise_std), ("sensor.quantum", sensor.quantum)):
            if obj and len(obj) != pb.plant.dim:
                raise ctx.error(key, f"must have one value per plant state ({pb.plant.dim}), got {len(obj)}")

        mt = table(cfg, "metrics", ctx)
        check(mt, MetricsTable, "metrics", ctx, values=False)
        steady_from = number("metrics.steady_from", mt.get("steady_from", 5.0), ctx)
        band = number("metrics.settling_band", mt.get("settling_band", 0.01), ctx)
        if not band > 0:
            raise ctx.error("metrics.settling_band", f"must be > 0, got {band:g}")
        if not 0 <= steady_from < settings.t_end:
            raise ctx.error("metrics.steady_from", f"must lie in [0, t_end = {settings.t_end:g}), got {steady_from:g}")
        crit = criteria(mt, ctx)
        for name, schema in _TABLES.items():
            check(table(cfg, name, ctx), schema, name, ctx)
        return Built(pb, cb, reference, disturbance, x0, settings, sensor, actuator, steady_from, band, crit, log_bytes, measured)

    def __repr__(self) -> str:
        return f"Experiment({self.name!r}, source={self.source!r})"
