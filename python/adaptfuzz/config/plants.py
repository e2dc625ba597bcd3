"""``[plant]`` tables -> core plants, with what the loop, the controllers' design, the figures and
the comparisons read of them. The plant's facts (tracked states, divergence bounds, state names and
units, angles, the input's name and unit, the frictionless copy) are the core plant's own
(`adaptfuzz.plants.Plant`); `PlantBuild` adds what only the file says: each state's role for the
noise scenario, the friction model for the figures, and a bound that replaces the plant's.

``type`` = ``pendulum`` (eq. 24), ``cartpole``, ``dc-motor`` or ``companion`` (eq. 1, any order);
the plants of other libraries and of a Python callable are bridges, in `adaptfuzz.interop`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Any

from .. import _core
from .frictions import friction
from .registry import register
from .schema import Table, key, nested
from .tables import Context, construct, table
from .values import number

__all__ = ["PlantBuild"]

POSITION, VELOCITY = "position", "velocity"


@dataclass
class PlantBuild:
    """A core plant with what the file adds to its facts.

    Parameters
    ----------
    plant : adaptfuzz.plants.Plant
        The core plant: its ``tracked_states``, ``default_bounds``, ``state_names``,
        ``state_units``, ``wrapped_states``, ``input_name``, ``input_unit`` and
        ``without_friction()`` are what the accessors below return.
    kind : str
        Its ``type`` in the file ("pendulum", "cartpole", ...).
    roles : list of str
        Each state's role: "position" (a position or an angle), "velocity" (its rate), or ""
        for any other state (a motor current, a friction's bristle deflection, a state of a
        mathematical model).
    friction : object, optional
        The friction model, for the figures.
    bound_override : list of tuple of (int, float), optional
        Divergence bounds that replace the plant's ``default_bounds`` (a companion plant's
        ``bound`` key).
    """

    plant: Any
    kind: str
    roles: list[str]
    friction: Any = None
    bound_override: list[tuple[int, float]] | None = None

    @property
    def tracked(self) -> list[int]:
        """The state indices the controller tracks (x_1 .. x_n of the error dynamics)."""
        return list(self.plant.tracked_states)

    @property
    def bounds(self) -> list[tuple[int, float]]:
        """Default divergence bounds, (state index, bound on its absolute value)."""
        return list(self.plant.default_bounds) if self.bound_override is None else list(self.bound_override)

    @property
    def state_names(self) -> list[str]:
        """One name per state ("angle")."""
        return list(self.plant.state_names)

    @property
    def state_units(self) -> list[str]:
        """One SI unit per state ("rad")."""
        return list(self.plant.state_units)

    @property
    def input_name(self) -> str:
        """The input's name ("u", "voltage")."""
        return self.plant.input_name

    @property
    def input_unit(self) -> str:
        """The input's SI unit ("N", "V"; "" when unknown)."""
        return self.plant.input_unit

    @property
    def angles(self) -> list[int]:
        """The states that are angles taken modulo 2 pi (the plant's ``wrapped_states``)."""
        return list(self.plant.wrapped_states)

    @property
    def wrap(self) -> list[int]:
        """The tracked positions (indices into ``tracked``) whose error is an angle."""
        angles = set(self.angles)
        return [k for k, s in enumerate(self.tracked) if s in angles]

    @property
    def has_cart(self) -> bool:
        """A cart-pole: the figures draw it."""
        return isinstance(self.plant, _core.CartPole)

    def frictionless(self):
        """The same plant without friction: the smooth model a linearisation needs.

        Returns
        -------
        adaptfuzz.plants.Plant
            The plant's ``without_friction()``: a copy of the same class with every friction
            model removed (Coulomb friction has no derivative at rest).
        """
        return self.plant.without_friction()


def _friction_at(tbl: dict, key: str, path: str, ctx: Context):
    return friction(table(tbl, f"{path}.{key}", ctx), f"{path}.{key}", ctx)


_FRICTION = Annotated[dict, nested("friction", "friction at the hinge (N m against rad/s); absent: none")]


class PendulumTable(Table):
    """The inverted pendulum on a cart, eq. (24): state [angle (rad), angular velocity (rad/s)]."""

    mc: Annotated[float, key("cart mass", unit="kg", gt=0)] = 1.0
    mp: Annotated[float, key("pole mass", unit="kg", gt=0)] = 0.1
    l: Annotated[float, key("half-length of the pole", unit="m", gt=0)] = 0.5
    g: Annotated[float, key("gravity", unit="m/s^2", ge=0)] = 9.8
    friction: _FRICTION = {}


class CartPoleTable(Table):
    """The cart-pole: state [cart position (m), cart velocity (m/s), pole angle (rad), its rate (rad/s)]."""

    mc: Annotated[float, key("cart mass", unit="kg", gt=0)] = 1.0
    mp: Annotated[float, key("pole mass", unit="kg", gt=0)] = 0.1
    l: Annotated[float, key("half-length of the pole", unit="m", gt=0)] = 0.5
    g: Annotated[float, key("gravity", unit="m/s^2", ge=0)] = 9.8
    track: Annotated[float, key("half-length of the track (inf for none)", unit="m", gt=0)] = 2.4
    wheel_friction: Annotated[dict, nested("friction", "friction of the cart on the track (N against m/s)")] = {}
    hinge_friction: Annotated[dict, nested("friction", "friction at the hinge (N m against rad/s)")] = {}


class DcMotorTable(Table):
    """A DC motor with a load: state [angle (rad), speed (rad/s), current (A)] (no current when la = 0)."""

    j: Annotated[float, key("inertia of rotor and load", unit="kg m^2", gt=0)] = 0.01
    b: Annotated[float, key("viscous coefficient", unit="N m s", ge=0)] = 0.001
    kt: Annotated[float, key("torque constant", unit="N m/A")] = 0.05
    ke: Annotated[float, key("back-EMF constant", unit="V s/rad")] = 0.05
    r: Annotated[float, key("armature resistance", unit="ohm", gt=0)] = 1.0
    la: Annotated[float, key("armature inductance; 0 drops the current state", unit="H", ge=0)] = 5e-4
    mgl: Annotated[float, key("gravity moment of an unbalanced load", unit="N m")] = 0.0
    load_torque: Annotated[float, key("constant load torque", unit="N m")] = 0.0
    friction: Annotated[dict, nested("friction", "friction of the shaft (N m against rad/s)")] = {}


class CompanionTable(Table):
    """A companion-form plant x_n' = sum a_i f_i(x_i) + b u (eq. 1), of any order."""

    a: Annotated[list[float], key("the coefficients a_1 .. a_n", min_length=1)]
    functions: Annotated[list[str], key("the functions f_1 .. f_n: identity, sin, cos, signed_square, cube, tanh",
                                        min_length=1)]
    b: Annotated[float, key("the input gain, nonzero")]
    bound: Annotated[float | None, key("divergence bound on every |x_i| (default the plant's)", gt=0)] = None


@register("plant", "pendulum", PendulumTable)
def pendulum(tbl: dict, path: str, ctx: Context) -> PlantBuild:
    fr = _friction_at(tbl, "friction", path, ctx)
    plant = construct(_core.Pendulum, tbl, path, ctx, skip=("type", "friction"), extra={"friction": fr})
    return PlantBuild(plant, "pendulum", [POSITION, VELOCITY] + [""] * (plant.dim - 2), friction=fr)


@register("plant", "cartpole", CartPoleTable)
def cartpole(tbl: dict, path: str, ctx: Context) -> PlantBuild:
    w = _friction_at(tbl, "wheel_friction", path, ctx)
    h = _friction_at(tbl, "hinge_friction", path, ctx)
    plant = construct(_core.CartPole, tbl, path, ctx, skip=("type", "wheel_friction", "hinge_friction"),
                      extra={"wheel_friction": w, "hinge_friction": h})
    return PlantBuild(plant, "cartpole", [POSITION, VELOCITY, POSITION, VELOCITY] + [""] * (plant.dim - 4), friction=h)


@register("plant", "dc-motor", DcMotorTable)
def dc_motor(tbl: dict, path: str, ctx: Context) -> PlantBuild:
    f = _friction_at(tbl, "friction", path, ctx)
    plant = construct(_core.DcMotor, tbl, path, ctx, skip=("type", "friction"), extra={"friction": f})
    return PlantBuild(plant, "dc-motor", [POSITION, VELOCITY] + [""] * (plant.dim - 2), friction=f)


@register("plant", "companion", CompanionTable)
def companion(tbl: dict, path: str, ctx: Context) -> PlantBuild:
    fn = tbl["functions"]
    if not isinstance(fn, list) or not all(isinstance(f, str) for f in fn):
        raise ctx.error(f"{path}.functions", f"must be a list of names ({', '.join(_core.CompanionPlant.function_names())}), got {fn!r}")
    bound = number(f"{path}.bound", tbl["bound"], ctx) if "bound" in tbl else None
    if bound is not None and not bound > 0:
        raise ctx.error(f"{path}.bound", f"must be > 0, got {bound:g}")
    plant = construct(_core.CompanionPlant, tbl, path, ctx, skip=("type", "bound"))
    override = None if bound is None else [(i, bound) for i in range(plant.order)]
    return PlantBuild(plant, "companion", [""] * plant.order, bound_override=override)
