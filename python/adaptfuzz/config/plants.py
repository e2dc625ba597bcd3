"""``[plant]`` tables -> core plants, with what the loop, the controllers' design, the figures and
the comparisons read of them. The plant's facts (tracked states, divergence bounds, state names and
units, angles, the input's name and unit, the frictionless copy) are the core plant's own
(`adaptfuzz.plants.Plant`); `PlantBuild` adds what only the file says: each state's role for the
noise scenario, the friction model for the figures, and a bound that replaces the plant's.

``type`` = ``pendulum`` (eq. 24), ``cartpole``, ``dc-motor``, ``companion`` (eq. 1, any order)
or ``python`` (a callable ``module:function``).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Any

from .. import _core
from .frictions import friction
from .registry import register
from .tables import Context, call_core, check_keys, construct, table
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


@register("plant", "pendulum")
def pendulum(tbl: dict, path: str, ctx: Context) -> PlantBuild:
    fr = _friction_at(tbl, "friction", path, ctx)
    plant = construct(_core.Pendulum, tbl, path, ctx, skip=("type", "friction"), extra={"friction": fr})
    return PlantBuild(plant, "pendulum", [POSITION, VELOCITY] + [""] * (plant.dim - 2), friction=fr)


@register("plant", "cartpole")
def cartpole(tbl: dict, path: str, ctx: Context) -> PlantBuild:
    w = _friction_at(tbl, "wheel_friction", path, ctx)
    h = _friction_at(tbl, "hinge_friction", path, ctx)
    plant = construct(_core.CartPole, tbl, path, ctx, skip=("type", "wheel_friction", "hinge_friction"),
                      extra={"wheel_friction": w, "hinge_friction": h})
    return PlantBuild(plant, "cartpole", [POSITION, VELOCITY, POSITION, VELOCITY] + [""] * (plant.dim - 4), friction=h)


@register("plant", "dc-motor")
def dc_motor(tbl: dict, path: str, ctx: Context) -> PlantBuild:
    f = _friction_at(tbl, "friction", path, ctx)
    plant = construct(_core.DcMotor, tbl, path, ctx, skip=("type", "friction"), extra={"friction": f})
    return PlantBuild(plant, "dc-motor", [POSITION, VELOCITY] + [""] * (plant.dim - 2), friction=f)


@register("plant", "companion")
def companion(tbl: dict, path: str, ctx: Context) -> PlantBuild:
    check_keys(tbl, ["type", "a", "functions", "b", "bound"], path, ctx)
    for k in ("a", "functions", "b"):
        if k not in tbl:
            raise ctx.error(f"{path}.{k}", "missing")
    fn = tbl["functions"]
    if not isinstance(fn, list) or not all(isinstance(f, str) for f in fn):
        raise ctx.error(f"{path}.functions", f"must be a list of names ({', '.join(_core.CompanionPlant.function_names())}), got {fn!r}")
    bound = number(f"{path}.bound", tbl["bound"], ctx) if "bound" in tbl else None
    if bound is not None and not bound > 0:
        raise ctx.error(f"{path}.bound", f"must be > 0, got {bound:g}")
    plant = construct(_core.CompanionPlant, tbl, path, ctx, skip=("type", "bound"))
    override = None if bound is None else [(i, bound) for i in range(plant.order)]
    return PlantBuild(plant, "companion", [""] * plant.order, bound_override=override)


@register("plant", "python")
def python_plant(tbl: dict, path: str, ctx: Context) -> PlantBuild:
    check_keys(tbl, ["type", "callable", "dim", "tracked", "bounds", "state_names", "state_units"], path, ctx)
    target = tbl.get("callable")
    if not isinstance(target, str) or ":" not in target:
        raise ctx.error(f"{path}.callable", f"must be 'module:function', got {target!r}")
    mod, _, fn = target.partition(":")
    try:
        f = getattr(importlib.import_module(mod), fn)
    except (ImportError, AttributeError) as exc:
        raise ctx.error(f"{path}.callable", f"cannot import {target!r}: {exc}") from None
    dim = tbl.get("dim")
    if not isinstance(dim, int) or isinstance(dim, bool):
        raise ctx.error(f"{path}.dim", f"must be an integer, got {dim!r}")
    tracked = tbl.get("tracked", [0, 1] if dim >= 2 else [0])
    if not isinstance(tracked, list) or not all(isinstance(i, int) and 0 <= i < dim for i in tracked):
        raise ctx.error(f"{path}.tracked", f"must be a list of state indices below {dim}, got {tracked!r}")
    bounds = [(int(b[0]), float(b[1])) for b in tbl.get("bounds", [])]
    facts = {k: tbl[k] for k in ("state_names", "state_units") if k in tbl}
    # the file has no key for the input: it is labelled a force (N)
    plant = call_core(_core.PythonPlant, {"f": f, "dim": dim, "tracked": tracked, "bounds": bounds, "input_unit": "N", **facts},
                      path, ctx)
    return PlantBuild(plant, "python", [""] * dim)
