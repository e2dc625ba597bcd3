"""Position-only measurement: ``[controller.estimator]`` and ``[sensor] measured``.

``[controller.estimator]`` makes the adaptive fuzzy controller estimate the tracking error's
derivatives e_2 .. e_n from the measured e_1 (docs/theory.md): ``type = "difference"`` (filtered
backward differences, ``tau`` in s, 0 for the raw difference) or ``type = "high-gain"`` (a
high-gain observer, ``epsilon`` in s and optional ``alpha``, default the coefficients of
(s + 1)^n). ``[sensor] measured`` lists the plant states the sensors give (default: all); a
tracked state beyond the first that is not measured needs the estimator.
"""

from __future__ import annotations

from typing import Annotated

from .. import _core
from .registry import REGISTRY, register
from .schema import Table, key
from .tables import Context, construct

__all__ = ["estimator", "check_measurement"]


def estimator(tbl: dict, path: str, ctx: Context):
    """The estimator of a ``[controller.estimator]`` table.

    Parameters
    ----------
    tbl : dict
        The table; its ``type`` selects the estimator ("difference", "high-gain").
    path : str
        Its dotted path, for messages.
    ctx : Context
        The file being read.

    Returns
    -------
    adaptfuzz.controllers.Estimator or None
        The estimator, None for an empty or absent table.

    Raises
    ------
    ConfigError
        When the type is unknown or the core refuses a key.
    """
    if not tbl:
        return None
    return REGISTRY.build("estimator", tbl, path, ctx)


class DifferenceTable(Table):
    """Filtered backward differences of the measured e_1."""

    tau: Annotated[float, key("the low-pass time constant (0: the raw difference)", unit="s", ge=0)]


class HighGainTable(Table):
    """A high-gain observer of e_1's derivatives."""

    epsilon: Annotated[float, key("the observer's parameter (every pole at -1/epsilon); > simulation.ts", unit="s", gt=0)]
    alpha: Annotated[list[float] | None, key("the coefficients of s^n + alpha_1 s^(n-1) + .. + alpha_n, Hurwitz "
                                             "(default those of (s + 1)^n)")] = None


register("estimator", "difference", DifferenceTable)(lambda tbl, path, ctx: construct(_core.Estimator.difference, tbl, path, ctx))
register("estimator", "high-gain", HighGainTable)(lambda tbl, path, ctx: construct(_core.Estimator.high_gain, tbl, path, ctx))


def check_measurement(cfg: dict, controller, tracked, dim: int, ts: float, continuous: bool, ctx: Context) -> tuple[int, ...]:
    """The measured plant states of ``[sensor] measured``, checked against the controller.

    Parameters
    ----------
    cfg : dict
        The experiment's document (its ``sensor`` and ``controller`` tables are read).
    controller : adaptfuzz.controllers.Controller
        The built controller (its ``estimator``, when it has one).
    tracked : sequence of int
        The tracked plant states x_1 .. x_n.
    dim : int
        The plant's dimension.
    ts : float
        The control period, s.
    continuous : bool
        Whether the run is in the continuous time mode.
    ctx : Context
        The file being read.

    Returns
    -------
    tuple of int
        The measured state indices, sorted (every state when the key is absent).

    Raises
    ------
    ConfigError
        When ``measured`` is not a list of distinct state indices, leaves out the first tracked
        state, or leaves out another tracked state while the controller has no estimator; when
        the estimator is used in the continuous mode, or a high-gain observer's epsilon does not
        exceed Ts.
    """
    est = getattr(controller, "estimator", None)
    if est is not None:
        if continuous:
            raise ctx.error("controller.estimator", "estimates the error once per control period: use simulation.mode = \"sampled\"")
        eps = est.settings.get("epsilon")
        if eps is not None and not ts < eps:
            raise ctx.error("controller.estimator.epsilon", f"must exceed simulation.ts = {ts:g} s (the observer's Euler step), got {eps:g}")
    sensor = cfg.get("sensor", {})
    if not isinstance(sensor, dict) or "measured" not in sensor:
        return tuple(range(dim))
    m = sensor["measured"]
    if not isinstance(m, list) or not m or not all(isinstance(i, int) and not isinstance(i, bool) for i in m):
        raise ctx.error("sensor.measured", f"must be a non-empty list of plant state indices, got {m!r}")
    bad = [i for i in m if not 0 <= i < dim]
    if bad:
        raise ctx.error("sensor.measured", f"state index {bad[0]} is out of range for a plant of dimension {dim}")
    if len(set(m)) != len(m):
        raise ctx.error("sensor.measured", f"lists a state twice: {m}")
    if tracked[0] not in m:
        raise ctx.error("sensor.measured", f"must include the first tracked state {tracked[0]} (the error e_1 is measured)")
    missing = [i for i in tracked[1:] if i not in m]
    if missing and est is None:
        raise ctx.error("sensor.measured", f"tracked state {missing[0]} is not measured: give [controller.estimator] "
                        "(type = \"difference\" or \"high-gain\") so that the controller estimates its error")
    return tuple(sorted(m))
