"""``[reference]`` and ``[disturbance]`` tables: ``type`` = ``sine``, ``step``, ``constant`` or
``sum`` (an array of ``[[...parts]]`` tables)."""

from __future__ import annotations

from typing import Annotated

from .. import _core
from .registry import REGISTRY, register
from .schema import Table, key, nested
from .tables import Context, call_core, construct
from .values import number

__all__ = ["signal"]


def signal(tbl: dict, path: str, ctx: Context):
    """The core Signal of a ``[reference]`` or ``[disturbance]`` table.

    Parameters
    ----------
    tbl : dict
        The table; its ``type`` selects the builder.
    path : str
        Its dotted path, for messages.
    ctx : Context
        The file being read.

    Returns
    -------
    adaptfuzz.signals.Signal
        The signal.

    Raises
    ------
    ConfigError
        When the type is unknown or the core refuses a key.
    """
    return REGISTRY.build("signal", tbl, path, ctx)


class SineTable(Table):
    """offset + amplitude sin(omega t + phase), in the units of the signal."""

    amplitude: Annotated[float, key("amplitude")]
    omega: Annotated[float, key("angular frequency", unit="rad/s")] = 1.0
    phase: Annotated[float, key("phase", unit="rad")] = 0.0
    offset: Annotated[float, key("offset")] = 0.0


class StepTable(Table):
    """before until ``time``, then after."""

    time: Annotated[float, key("the time of the step", unit="s")]
    after: Annotated[float, key("the value from the step on")]
    before: Annotated[float, key("the value before the step")] = 0.0


class ConstantTable(Table):
    """A constant value."""

    value: Annotated[float, key("the value")] = 0.0


class SumTable(Table):
    """The sum of the signals of its parts."""

    parts: Annotated[list[Annotated[dict, nested("signal", "a part")]], key("the signals summed ([[...parts]] tables)")] = []


@register("signal", "sine", SineTable)
def sine(tbl: dict, path: str, ctx: Context):
    return construct(_core.Signal.sine, tbl, path, ctx)


@register("signal", "step", StepTable)
def step(tbl: dict, path: str, ctx: Context):
    return construct(_core.Signal.step, tbl, path, ctx)


@register("signal", "constant", ConstantTable)
def constant(tbl: dict, path: str, ctx: Context):
    return call_core(_core.Signal.constant, {"value": number(f"{path}.value", tbl.get("value", 0.0), ctx)}, path, ctx)


@register("signal", "sum", SumTable)
def sum_(tbl: dict, path: str, ctx: Context):
    parts = tbl.get("parts", [])
    if not isinstance(parts, list) or not all(isinstance(p, dict) for p in parts):
        raise ctx.error(f"{path}.parts", "must be an array of tables ([[...parts]])")
    return _core.Signal.sum([signal(p, f"{path}.parts[{i}]", ctx) for i, p in enumerate(parts)])
