"""Budgets: work is sized before it starts, and refused with the estimate and the way out.

A run's logs (rows x values x 8 bytes, Theta-hat included), a grid fuzzy system's rule count
(sets^inputs) and a figure's sample grid are checked against a budget before anything of that size
is allocated. Each budget has a default, an environment variable and, for the logs, a key:

- logs: 2 GiB, ``[simulation] max_log_bytes`` or ``ADAPTFUZZ_MAX_LOG_BYTES``;
- integration steps of a run (control periods x substeps): 10^9 (minutes of the core's time),
  ``ADAPTFUZZ_MAX_STEPS``;
- rules of a grid fuzzy system: 1,000,000, ``ADAPTFUZZ_MAX_RULES``;
- points of a figure's sample grid: 1,000,000, ``ADAPTFUZZ_MAX_GRID_POINTS``;
- runs of a study whose list of runs is built up front (a sweep): 100,000, ``ADAPTFUZZ_MAX_RUNS``
  (a Monte Carlo study streams its runs and has no such limit);
- sessions (browser tabs) the app serves at once: 32, ``ADAPTFUZZ_MAX_SESSIONS``.

A budget is a number, or a number with a unit: ``4e9``, ``"4 GiB"``, ``"500 MB"``.
"""

from __future__ import annotations

import math
import os
import re
from typing import TYPE_CHECKING, Any

from ..errors import ConfigError

if TYPE_CHECKING:
    from .tables import Context

__all__ = ["MAX_STEPS", "MAX_LOG_BYTES", "MAX_RULES", "MAX_GRID_POINTS", "size", "human", "limit", "check_logs", "check_rules",
           "check_grid", "MAX_RUNS", "check_runs", "MAX_SESSIONS"]

#: Default budgets: log bytes of one run, rules of a grid fuzzy system, points of a figure's grid.
MAX_LOG_BYTES = 2 * 2 ** 30
MAX_STEPS = 10 ** 9
MAX_RULES = 1_000_000
MAX_GRID_POINTS = 1_000_000
MAX_RUNS = 100_000
MAX_SESSIONS = 32

_UNITS = {"": 1, "b": 1, "kb": 10 ** 3, "mb": 10 ** 6, "gb": 10 ** 9, "tb": 10 ** 12,
          "kib": 2 ** 10, "mib": 2 ** 20, "gib": 2 ** 30, "tib": 2 ** 40}
_SIZE = re.compile(r"^\s*([0-9.eE+\-]+)\s*([A-Za-z]*)\s*$")


def size(v: Any) -> float | None:
    """Read a budget value: a positive number, or a string such as "4 GiB", "500 MB" or "4e9".

    Parameters
    ----------
    v : Any
        The value: an int or float, or a string of a number with an optional unit (b, kb, mb, gb,
        tb, kib, mib, gib, tib; any case). A bool is not a number here.

    Returns
    -------
    float or None
        The value in plain units (bytes for a size), or None when ``v`` is not a positive number
        (NaN is not one) or a string of one with a known unit.
    """
    if isinstance(v, bool):
        return None
    if isinstance(v, (int, float)):
        x = float(v)
    elif isinstance(v, str):
        m = _SIZE.match(v)
        if not m or m.group(2).lower() not in _UNITS:
            return None
        try:
            x = float(m.group(1)) * _UNITS[m.group(2).lower()]
        except ValueError:
            return None
    else:
        return None
    return x if x > 0 and not math.isnan(x) else None


def human(n: float) -> str:
    """Write a number of bytes in words: 2147483648 -> "2 GiB".

    Parameters
    ----------
    n : float
        The number of bytes.

    Returns
    -------
    str
        ``n`` in the largest binary unit (KiB, MiB, GiB, TiB) it reaches, to 3 significant digits,
        or "N bytes" below 1 KiB.
    """
    for unit, f in (("TiB", 2 ** 40), ("GiB", 2 ** 30), ("MiB", 2 ** 20), ("KiB", 2 ** 10)):
        if n >= f:
            return f"{n / f:.3g} {unit}"
    return f"{n:.0f} bytes"


def limit(env: str, default: float, configured: Any = None, key: str = "", ctx: "Context | None" = None) -> float:
    """The budget in force: ``configured`` (the file's key) if given, else the environment variable
    ``env``, else ``default``.

    Parameters
    ----------
    env : str
        The environment variable that sets the budget (e.g. ``ADAPTFUZZ_MAX_RULES``); unset or blank
        means ``default``.
    default : float
        The budget when neither ``configured`` nor ``env`` gives one.
    configured : Any, optional
        The value of the file's key, if it has one; None when the key is absent.
    key : str, optional
        The dotted key ``configured`` came from, named in the error.
    ctx : adaptfuzz.config.tables.Context or None, optional
        The file being read, whose source is named in the error.

    Returns
    -------
    float
        The budget (see `size` for the accepted forms).

    Raises
    ------
    ConfigError
        When ``configured`` or the environment variable is not a positive size; it names the key
        or the variable.
    """
    if configured is not None:
        x = size(configured)
        if x is None:
            raise ConfigError(key, f"must be a positive size (a number of bytes, or e.g. \"4 GiB\"), got {configured!r}",
                              ctx.source if ctx else None)
        return x
    raw = os.environ.get(env)
    if raw is None or not raw.strip():
        return float(default)
    x = size(raw)
    if x is None:
        raise ConfigError(env, f"must be a positive size (a number, or e.g. \"4 GiB\"), got {raw!r}")
    return x


def check_logs(settings, nx: int, n_theta: int, n_psi: int, configured: Any, ctx: "Context") -> int:
    """Refuse a run of more integration steps than the step budget, or whose logs exceed the log budget.

    Parameters
    ----------
    settings : adaptfuzz.signals.Settings
        The run's timing and logging (control periods, substeps, ``log_every``, log rows and bytes).
    nx : int
        Number of plant states.
    n_theta : int
        Number of consequents (columns of Theta-hat).
    n_psi : int
        Number of regressor columns logged (0 when the controller logs none).
    configured : Any
        The value of ``[simulation] max_log_bytes``, or None when the file has none.
    ctx : adaptfuzz.config.tables.Context
        The experiment file being read, for errors.

    Returns
    -------
    int
        The logs' size in bytes.

    Raises
    ------
    ConfigError
        When control periods x substeps exceed ``ADAPTFUZZ_MAX_STEPS``, when the logs exceed the log
        budget (the message proposes a ``simulation.log_every`` that fits), or when a budget value
        is not a positive size.
    """
    steps = settings.n_steps * settings.substeps
    most = limit("ADAPTFUZZ_MAX_STEPS", MAX_STEPS)
    if steps > most:
        raise ctx.error("simulation", f"{settings.n_steps:,} control periods x {settings.substeps} substeps = {steps:.3g} "
                        f"integration steps, over the budget of {most:.3g}: shorten t_end, lengthen ts, use fewer substeps, "
                        "or raise ADAPTFUZZ_MAX_STEPS")
    budget = limit("ADAPTFUZZ_MAX_LOG_BYTES", MAX_LOG_BYTES, configured, "simulation.max_log_bytes", ctx)
    need = settings.log_bytes(nx, n_theta, n_psi)
    if need <= budget:
        return need
    every = max(2, math.ceil(settings.log_every * need / budget))
    raise ctx.error("simulation", f"the logs of this run would take {human(need)} ({settings.log_rows:,} rows of {nx} states, "
                    f"{n_theta} consequents), over the budget of {human(budget)}: thin them with simulation.log_every = "
                    f"{every} (or theta_every), shorten t_end, or raise simulation.max_log_bytes or ADAPTFUZZ_MAX_LOG_BYTES")


def check_rules(sets: list[int], key: str, ctx: "Context") -> int:
    """Refuse a grid fuzzy system of more rules than the rule budget.

    Parameters
    ----------
    sets : list of int
        Number of fuzzy sets on each input; the rule count is their product.
    key : str
        The dotted key of the fuzzy system, named in the error.
    ctx : adaptfuzz.config.tables.Context
        The experiment file being read, for errors.

    Returns
    -------
    int
        The rule count.

    Raises
    ------
    ConfigError
        When the rule count exceeds the rule budget (``ADAPTFUZZ_MAX_RULES``), or that variable is
        not a positive size.
    """
    budget = limit("ADAPTFUZZ_MAX_RULES", MAX_RULES)
    rules = math.prod(sets)
    if rules <= budget:
        return rules
    raise ctx.error(key, f"{' x '.join(map(str, sets))} sets make {rules:.4g} rules, over the budget of {budget:,.0f}: "
                         "use fewer sets, or raise ADAPTFUZZ_MAX_RULES")


def check_grid(points: int, key: str, *, per_axis: int | None = None, source: str | None = None) -> int:
    """Refuse a figure whose sample grid has more points than the grid budget.

    Parameters
    ----------
    points : int
        Number of points of the sample grid.
    key : str
        The dotted key that sets the grid, named in the error.
    per_axis : int or None, optional
        Points per axis of a square grid; when given, the error proposes the largest count per axis
        that fits.
    source : str or None, optional
        The file the key comes from, named in the error.

    Returns
    -------
    int
        ``points``.

    Raises
    ------
    ConfigError
        When ``points`` exceeds the grid budget (``ADAPTFUZZ_MAX_GRID_POINTS``), or that variable is
        not a positive size.
    """
    budget = limit("ADAPTFUZZ_MAX_GRID_POINTS", MAX_GRID_POINTS)
    if points <= budget:
        return points
    way = f"use at most {math.isqrt(int(budget))} points per axis" if per_axis else "use fewer points"
    raise ConfigError(key, f"{points:,} samples are over the budget of {budget:,.0f}: {way}, or raise ADAPTFUZZ_MAX_GRID_POINTS",
                      source)


def check_runs(runs: int, key: str) -> int:
    """Refuse a study whose list of runs (built up front) is longer than the run budget.

    Parameters
    ----------
    runs : int
        Number of runs of the study.
    key : str
        The dotted key that sets the runs, named in the error.

    Returns
    -------
    int
        ``runs``.

    Raises
    ------
    ConfigError
        When ``runs`` exceeds the run budget (``ADAPTFUZZ_MAX_RUNS``), or that variable is not a
        positive size.
    """
    budget = limit("ADAPTFUZZ_MAX_RUNS", MAX_RUNS)
    if runs <= budget:
        return runs
    raise ConfigError(key, f"{runs:,} runs are over the budget of {budget:,.0f}: use fewer, or raise ADAPTFUZZ_MAX_RUNS")
