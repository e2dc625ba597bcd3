"""Performance metrics of a run (computed in the core) and the success verdict."""

from __future__ import annotations

import math

import numpy as np

from . import _core

#: Keys every metrics dict has, in display order.
KEYS = (
    "rms_e1_steady", "max_abs_e1_steady", "rms_e2_steady", "iae", "ise", "itae", "settling_time",
    "max_abs_u", "u2_integral", "tv_u", "chatter_u",
)


def units(e_units=("", ""), u_unit: str = "") -> dict[str, str]:
    """The unit of each metric of `KEYS`, from the units of the tracked states and of the input.

    Parameters
    ----------
    e_units : sequence of str, default ("", "")
        Units of e1 and e2 (the first two tracked states: "rad", "rad/s"); "" for unknown, a
        missing e2 for a first-order error.
    u_unit : str, default ""
        Unit of the input u ("N"); "" for unknown.

    Returns
    -------
    dict of str to str
        One unit per key of `KEYS`: "1" for a dimensionless ratio (``chatter_u``), "" where a
        unit the product is made of is unknown.

    Examples
    --------
    >>> from adaptfuzz.metrics import units
    >>> u = units(("rad", "rad/s"), "N")
    >>> u["rms_e1_steady"], u["itae"], u["u2_integral"], u["chatter_u"]
    ('rad', 'rad s^2', 'N^2 s', '1')
    """
    e1 = e_units[0] if len(e_units) else ""
    e2 = e_units[1] if len(e_units) > 1 else ""

    def times(unit: str, suffix: str) -> str:
        return f"{unit} {suffix}" if unit else ""

    return {
        "rms_e1_steady": e1, "max_abs_e1_steady": e1, "rms_e2_steady": e2,
        "iae": times(e1, "s"), "ise": times(f"{e1}^2" if e1 else "", "s"), "itae": times(e1, "s^2"),
        "settling_time": "s", "max_abs_u": u_unit, "u2_integral": times(f"{u_unit}^2" if u_unit else "", "s"),
        "tv_u": u_unit, "chatter_u": "1",
    }


def compute(t, e, u, *, steady_from: float = 5.0, settling_band: float = 0.01) -> dict[str, float]:
    """Metrics of a run from its time, tracking error and applied input.

    - ``rms_e1_steady``, ``max_abs_e1_steady``, ``rms_e2_steady``: over t >= steady_from.
    - ``iae``, ``ise``, ``itae``: integrals of |e1|, e1^2 and t |e1| over the run (trapezoid).
    - ``settling_time``: first time after which |e1| stays within ``settling_band`` (inf if never).
    - ``max_abs_u``; ``u2_integral``, the control energy integral of u^2; ``tv_u``, the total
      variation sum |u_k+1 - u_k|.
    - ``chatter_u``: over the steady window, the fraction of control periods at which the
      increment of u changes sign. A smooth command has a few reversals per period of the
      reference (about 0.001 at 1 kHz for a 1 rad/s reference); chattering at the controller
      rate gives values near 1.

    Parameters
    ----------
    t : array_like
        (N,) sample times, s.
    e : array_like
        (N, n) tracking error e = x - x*, column 0 = e1 (a vector is one column).
    u : array_like
        (N,) applied input.
    steady_from : float, default 5.0
        Start of the steady window, s.
    settling_band : float, default 0.01
        The band of the settling time.

    Returns
    -------
    dict of str to float
        One value per key of `KEYS`; the steady metrics are inf when the window is empty, and
        ``rms_e2_steady`` is nan for a first-order error.

    Examples
    --------
    >>> import numpy as np
    >>> from adaptfuzz.metrics import compute
    >>> t = np.linspace(0.0, 10.0, 1001)
    >>> m = compute(t, 0.1 * np.exp(-t), np.ones_like(t))
    >>> m["settling_time"], m["max_abs_u"]
    (2.31, 1.0)
    """
    t = np.ascontiguousarray(t, dtype=float)
    e = np.asarray(e, dtype=float)
    e = e.reshape(len(t), -1) if e.ndim != 2 else e
    values = _core.metrics(t, e, np.ascontiguousarray(u, dtype=float), steady_from=steady_from, settling_band=settling_band)
    return dict(zip(KEYS, values))


#: The metrics that keep their value after a divergence (they measure what was applied and the
#: error until then); the others are inf.
KEPT_AFTER_DIVERGENCE = ("max_abs_u", "tv_u", "u2_integral", "iae", "ise", "itae")


def of_status(status: str, metrics: dict[str, float]) -> dict[str, float]:
    """The metrics a run reports given its status: after a divergence the tracking metrics are inf.

    Parameters
    ----------
    status : str
        The run's status ("ok" when it held).
    metrics : dict of str to float
        Its metrics (`compute`).

    Returns
    -------
    dict of str to float
        ``metrics`` itself when the run held, else a copy whose metrics outside
        `KEPT_AFTER_DIVERGENCE` are inf.
    """
    if status == "ok":
        return metrics
    return {k: (v if k in KEPT_AFTER_DIVERGENCE else math.inf) for k, v in metrics.items()}


#: The ``[metrics]`` key that bounds each metric (the success criteria).
CRITERION_KEY = {"rms_e1_steady": "max_rms_e1_steady", "max_abs_e1_steady": "max_abs_e1_steady",
                 "rms_e2_steady": "max_rms_e2_steady", "max_abs_u": "max_abs_u", "settling_time": "max_settling_time"}


def verdict(status: str, metrics: dict[str, float], criteria: dict[str, float], *, diverged_at: float | None = None,
            reason: str = "") -> tuple[str, list[str]]:
    """The success verdict of a run: ("pass" or "fail", the reasons it failed).

    A run passes when it held (status "ok") and each metric of ``criteria`` (metric -> largest
    passing value, the ``[metrics]`` table's ``max_*`` keys) is finite and at most its bound.
    Without criteria, a run that held passes: the verdict is then the stability status.

    Parameters
    ----------
    status : str
        The run's status: "ok" when it held, else why not ("diverged", "invalid").
    metrics : dict of str to float
        The run's metrics (`compute`); a metric of ``criteria`` that is absent counts as NaN.
    criteria : dict of str to float
        The success criteria, metric -> largest passing value.
    diverged_at : float, optional
        Time of the divergence, s, quoted in the reason.
    reason : str, optional
        Why the run did not hold, quoted in the reason.

    Returns
    -------
    tuple of (str, list of str)
        "pass" or "fail", and the reasons it failed (empty when it passes): the status of a run
        that did not hold, or each metric that is not finite or over its bound.
    """
    reasons = []
    if status != "ok":
        at = f" at t = {diverged_at:.4g} s" if diverged_at is not None else ""
        reasons.append(f"{status}{at}" + (f": {reason}" if reason else ""))
    else:
        for k, bound in criteria.items():
            v = metrics.get(k, math.nan)
            if not (math.isfinite(v) and v <= bound):
                reasons.append(f"{k} = {v:.4g} > {bound:.4g} (metrics.{CRITERION_KEY[k]})"
                               if math.isfinite(v) else f"{k} = {v} is not finite (bound {bound:.4g})")
    return ("fail" if reasons else "pass"), reasons
