"""``[plant.friction]`` tables (and a cart-pole's ``wheel_friction`` / ``hinge_friction``):
``type`` = ``stribeck`` (eq. 25, the default), ``tanh`` or ``lugre``."""

from __future__ import annotations

from typing import Annotated

from .. import _core
from .registry import REGISTRY, register
from .schema import Table, key
from .tables import Context, construct

__all__ = ["friction"]


def friction(tbl: dict, path: str, ctx: Context):
    """The friction model of a friction table (``[plant.friction]``).

    Parameters
    ----------
    tbl : dict
        The table; its ``type`` ("stribeck", "tanh", "lugre") selects the model.
    path : str
        Its dotted path, for messages.
    ctx : Context
        The file being read.

    Returns
    -------
    StribeckFriction, TanhFriction, LuGreFriction or None
        The model, None for an empty or absent table.

    Raises
    ------
    ConfigError
        When the type is unknown or the core refuses a key.
    """
    if not tbl:
        return None
    return REGISTRY.build("friction", tbl, path, ctx)


class StribeckTable(Table):
    """Coulomb, viscous and Stribeck friction (eq. 25), in the force (torque) and velocity units of
    the joint it acts on."""

    fc: Annotated[float, key("Coulomb level", unit="N or N m", ge=0)]
    fv: Annotated[float, key("viscous coefficient (force per unit velocity)", unit="N s/m or N m s/rad", ge=0)]
    fs: Annotated[float, key("Stribeck level: static minus Coulomb", unit="N or N m", ge=0)]
    vs: Annotated[float, key("Stribeck velocity", unit="m/s or rad/s", gt=0)]


class TanhTable(StribeckTable):
    """Stribeck friction with the sign smoothed by tanh(v / eps)."""

    eps: Annotated[float, key("velocity scale of the smoothing", unit="m/s or rad/s", gt=0)]


class LuGreTable(StribeckTable):
    """The LuGre model: a bristle deflection state added to the plant's."""

    sigma0: Annotated[float, key("bristle stiffness (force per unit deflection)", gt=0)]
    sigma1: Annotated[float, key("bristle damping", ge=0)] = 0.0


@register("friction", "stribeck", StribeckTable)
def stribeck(tbl: dict, path: str, ctx: Context):
    return construct(_core.StribeckFriction, tbl, path, ctx)


@register("friction", "tanh", TanhTable)
def tanh(tbl: dict, path: str, ctx: Context):
    return construct(_core.TanhFriction, tbl, path, ctx)


@register("friction", "lugre", LuGreTable)
def lugre(tbl: dict, path: str, ctx: Context):
    return construct(_core.LuGreFriction, tbl, path, ctx)
