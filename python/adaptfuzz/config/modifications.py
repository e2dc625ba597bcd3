"""``[controller.modification]``: the robust modifications of the adaptation laws (docs/theory.md).
``type`` = ``none``, ``projection`` (on a ball), ``box``, ``sigma``, ``switching-sigma``,
``e-modification`` or ``dead-zone``; absent, the pure gradient law."""

from __future__ import annotations

from typing import Annotated

from .. import _core
from .registry import REGISTRY, register
from .schema import Table, key
from .tables import Context, call_core, construct
from .values import number, numbers

__all__ = ["modification"]


def modification(tbl: dict, path: str, ctx: Context):
    """The robust modification of a ``[controller.modification]`` table.

    Parameters
    ----------
    tbl : dict
        The table; its ``type`` selects the modification (sigma, e-modification, projection,
        box, dead zone).
    path : str
        Its dotted path, for messages.
    ctx : Context
        The file being read.

    Returns
    -------
    adaptfuzz.controllers.Modification or None
        The modification, None for an empty or absent table.

    Raises
    ------
    ConfigError
        When the type is unknown or the core refuses a key.
    """
    if not tbl:
        return None
    return REGISTRY.build("modification", tbl, path, ctx)


class NoneTable(Table):
    """The pure gradient law."""


class ProjectionTable(Table):
    """Theta-hat projected on the ball |Theta-hat| <= radius."""

    radius: Annotated[float, key("the radius of the ball", unit="N", gt=0)]


class SigmaTable(Table):
    """Leakage -sigma Gamma Theta-hat."""

    sigma: Annotated[float, key("the leakage (0: none)", ge=0)]


class SwitchingSigmaTable(Table):
    """Leakage that switches on beyond |Theta-hat| = threshold."""

    sigma: Annotated[float, key("the full leakage", ge=0)]
    threshold: Annotated[float, key("where the leakage starts", unit="N", gt=0)]


class EModificationTable(Table):
    """Leakage -nu |E1| Gamma Theta-hat."""

    nu: Annotated[float, key("the gain", ge=0)]


class DeadZoneTable(Table):
    """No adaptation while |E1| <= width."""

    width: Annotated[float, key("half-width of the dead zone on E1", ge=0)]
    tau_f: Annotated[float, key("time constant of a low-pass filter of E1 (0: none; sampled-data mode only)", unit="s",
                                ge=0)] = 0.0


class BoxTable(Table):
    """Theta-hat projected on the box lower <= Theta-hat <= upper."""

    lower: Annotated[float | list[float], key("the lower bounds: a number, or one per parameter", unit="N")]
    upper: Annotated[float | list[float], key("the upper bounds: a number, or one per parameter", unit="N")]


def _simple(name: str, factory, schema: type):
    register("modification", name, schema)(lambda tbl, path, ctx: construct(factory, tbl, path, ctx))


_simple("none", _core.Modification.none, NoneTable)
_simple("projection", _core.Modification.ball_projection, ProjectionTable)
_simple("sigma", _core.Modification.sigma, SigmaTable)
_simple("switching-sigma", _core.Modification.switching_sigma, SwitchingSigmaTable)
_simple("e-modification", _core.Modification.e_modification, EModificationTable)
_simple("dead-zone", _core.Modification.dead_zone, DeadZoneTable)


@register("modification", "box", BoxTable)
def box(tbl: dict, path: str, ctx: Context):
    kw = {k: (numbers(f"{path}.{k}", tbl[k], ctx) if isinstance(tbl[k], list) else number(f"{path}.{k}", tbl[k], ctx))
          for k in ("lower", "upper")}
    return call_core(_core.Modification.box_projection, kw, path, ctx)
