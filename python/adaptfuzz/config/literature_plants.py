"""``[plant]`` tables of the adaptive-control literature's benchmark plants -> core plants.

``type`` = ``rohrs`` (Rohrs et al. 1985: 2/(s+1) with unmodelled 229/(s^2+30s+229)),
``duffing`` (the forced Duffing oscillator), ``van-der-pol``, ``maglev`` (magnetic levitation,
u the coil current squared) or ``flexible-joint`` (a single-link flexible-joint arm in companion
coordinates). Each key is the core constructor's keyword argument of the same name.
"""

from __future__ import annotations

from .. import _core
from .plants import POSITION, VELOCITY, PlantBuild
from .registry import register
from .tables import Context, construct
from .values import boolean

__all__: list[str] = []


@register("plant", "rohrs")
def rohrs(tbl: dict, path: str, ctx: Context) -> PlantBuild:
    unmodelled = boolean(f"{path}.unmodelled", tbl.get("unmodelled", True), ctx)
    plant = construct(_core.Rohrs, tbl, path, ctx, skip=("type", "unmodelled"), extra={"unmodelled": unmodelled})
    return PlantBuild(plant, "rohrs", [POSITION] + [""] * (plant.dim - 1))


def _second_order(cls, kind: str):
    def build(tbl: dict, path: str, ctx: Context) -> PlantBuild:
        return PlantBuild(construct(cls, tbl, path, ctx), kind, [POSITION, VELOCITY])
    build.__name__ = build.__qualname__ = kind.replace("-", "_")
    build.__doc__ = f"The ``{kind}`` plant table: `adaptfuzz.plants.{cls.__name__}`'s keyword arguments."
    return register("plant", kind)(build)


duffing = _second_order(_core.Duffing, "duffing")
van_der_pol = _second_order(_core.VanDerPol, "van-der-pol")
maglev = _second_order(_core.Maglev, "maglev")


@register("plant", "flexible-joint")
def flexible_joint(tbl: dict, path: str, ctx: Context) -> PlantBuild:
    return PlantBuild(construct(_core.FlexibleJoint, tbl, path, ctx), "flexible-joint", [POSITION, VELOCITY, "", ""])
