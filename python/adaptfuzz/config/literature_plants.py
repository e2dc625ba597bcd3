"""``[plant]`` tables of the adaptive-control literature's benchmark plants -> core plants.

``type`` = ``rohrs`` (Rohrs et al. 1985: 2/(s+1) with unmodelled 229/(s^2+30s+229)),
``duffing`` (the forced Duffing oscillator), ``van-der-pol``, ``maglev`` (magnetic levitation,
u the coil current squared) or ``flexible-joint`` (a single-link flexible-joint arm in companion
coordinates). Each key is the core constructor's keyword argument of the same name; each table
is declared (type, unit, default, range and description of every key) by the class registered
with its builder.
"""

from __future__ import annotations

from typing import Annotated

from .. import _core
from .plants import POSITION, VELOCITY, PlantBuild
from .registry import register
from .schema import Table, key
from .tables import Context, construct
from .values import boolean

__all__ = ["RohrsTable", "DuffingTable", "VanDerPolTable", "MaglevTable", "FlexibleJointTable"]


class RohrsTable(Table):
    """Rohrs' example (1985): k/(s + a) with unmodelled w0_sq/(s^2 + c1 s + w0_sq); state [y, v, v'] ([y] without them)."""

    a: Annotated[float, key("the nominal pole", unit="1/s", gt=0)] = 1.0
    k: Annotated[float, key("the nominal gain, nonzero")] = 2.0
    c1: Annotated[float, key("the unmodelled dynamics' damping coefficient", unit="1/s", gt=0)] = 30.0
    w0_sq: Annotated[float, key("the unmodelled dynamics' squared natural frequency", unit="1/s^2", gt=0)] = 229.0
    unmodelled: Annotated[bool, key("whether the unmodelled dynamics are in the plant")] = True


class DuffingTable(Table):
    """The forced Duffing oscillator x'' + delta x' + alpha x + beta x^3 = gamma cos(omega t) + b u: state [position, velocity]."""

    delta: Annotated[float, key("damping", ge=0)] = 0.3
    alpha: Annotated[float, key("linear stiffness")] = -1.0
    beta: Annotated[float, key("cubic stiffness", ge=0)] = 1.0
    gamma: Annotated[float, key("forcing amplitude")] = 0.5
    omega: Annotated[float, key("forcing angular frequency", unit="rad/s", ge=0)] = 1.2
    b: Annotated[float, key("the input gain, nonzero")] = 1.0


class VanDerPolTable(Table):
    """The Van der Pol oscillator x'' - mu (1 - x^2) x' + x = b u: state [position, velocity]."""

    mu: Annotated[float, key("the nonlinear damping", ge=0)] = 1.0
    b: Annotated[float, key("the input gain, nonzero")] = 1.0


class MaglevTable(Table):
    """Magnetic levitation x'' = g - c u / (m x^2), u the coil current squared (A^2): state [gap (m), velocity (m/s)]."""

    m: Annotated[float, key("ball mass", unit="kg", gt=0)] = 0.05
    c: Annotated[float, key("magnet constant", unit="N m^2/A^2", gt=0)] = 2.5e-5
    g: Annotated[float, key("gravity", unit="m/s^2", ge=0)] = 9.81
    gap_max: Annotated[float, key("the divergence bound on the gap", unit="m", gt=0)] = 0.05


class FlexibleJointTable(Table):
    """A single-link flexible-joint arm (Spong) in companion coordinates z = [q1, q1', q1'', q1''']."""

    i_link: Annotated[float, key("link inertia I", unit="kg m^2", gt=0)] = 1.0
    j_motor: Annotated[float, key("motor inertia J", unit="kg m^2", gt=0)] = 1.0
    mgl: Annotated[float, key("the link's gravity moment MgL", unit="N m", ge=0)] = 5.0
    k: Annotated[float, key("joint stiffness K", unit="N m/rad", gt=0)] = 40.0


@register("plant", "rohrs", RohrsTable)
def rohrs(tbl: dict, path: str, ctx: Context) -> PlantBuild:
    unmodelled = boolean(f"{path}.unmodelled", tbl.get("unmodelled", True), ctx)
    plant = construct(_core.Rohrs, tbl, path, ctx, skip=("type", "unmodelled"), extra={"unmodelled": unmodelled})
    return PlantBuild(plant, "rohrs", [POSITION] + [""] * (plant.dim - 1))


def _second_order(cls, kind: str, schema: type):
    def build(tbl: dict, path: str, ctx: Context) -> PlantBuild:
        return PlantBuild(construct(cls, tbl, path, ctx), kind, [POSITION, VELOCITY])
    build.__name__ = build.__qualname__ = kind.replace("-", "_")
    build.__doc__ = f"The ``{kind}`` plant table: `adaptfuzz.plants.{cls.__name__}`'s keyword arguments."
    return register("plant", kind, schema)(build)


duffing = _second_order(_core.Duffing, "duffing", DuffingTable)
van_der_pol = _second_order(_core.VanDerPol, "van-der-pol", VanDerPolTable)
maglev = _second_order(_core.Maglev, "maglev", MaglevTable)


@register("plant", "flexible-joint", FlexibleJointTable)
def flexible_joint(tbl: dict, path: str, ctx: Context) -> PlantBuild:
    return PlantBuild(construct(_core.FlexibleJoint, tbl, path, ctx), "flexible-joint", [POSITION, VELOCITY, "", ""])
