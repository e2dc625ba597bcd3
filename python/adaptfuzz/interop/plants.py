"""Plants that live in another library or in a Python function, run through the Python-callback
plant (slower than a core plant, the same loop and Result):

- ``type = "python"``: a callable ``module:function`` giving x' = f(t, x, u, d);
- ``type = "python-control"``: a python-control system (a continuous-time ``NonlinearIOSystem``
  or ``StateSpace``) named ``system = "module:attribute"``, with inputs u, or u and d;
- ``type = "gymnasium"``: a Gymnasium environment ``id`` whose physical state (``state =
  "classic"``: ``env.unwrapped.state``; ``"mujoco"``: qpos then qvel) is the plant's state. The
  environment is stepped once per control period with the held input, so ``simulation.ts`` must be
  its step time ``env.dt``, ``substeps = 1`` and the mode sampled-data; the run is reported
  diverged when the environment terminates. A Gymnasium plant has no model, so only the
  model-free controllers (adaptive fuzzy, PID) can be compared on it.

python-control and Gymnasium are imported only here and only when such a plant is built.
"""

from __future__ import annotations

import importlib
import math
from typing import Annotated, Any, Literal

import numpy as np

from .. import _core
from ..errors import ConfigError, ParameterError
from ..config.plants import PlantBuild
from ..config.registry import register
from ..config.schema import Table, key
from ..config.tables import Context, call_core

__all__ = ["control_plant", "control_callable", "gym_plant", "GymStepper"]


def _attribute(target: Any, key: str, ctx: Context):
    if not isinstance(target, str) or ":" not in target:
        raise ctx.error(key, f"must be 'module:attribute', got {target!r}")
    mod, _, name = target.partition(":")
    try:
        return getattr(importlib.import_module(mod), name)
    except (ImportError, AttributeError) as exc:
        raise ctx.error(key, f"cannot import {target!r}: {exc}") from None


def _indices(tbl: dict, key: str, path: str, ctx: Context, dim: int, default: list[int]) -> list[int]:
    v = tbl.get(key, default)
    if not isinstance(v, list) or not all(isinstance(i, int) and not isinstance(i, bool) and 0 <= i < dim for i in v):
        raise ctx.error(f"{path}.{key}", f"must be a list of state indices below {dim}, got {v!r}")
    return v


def _names(tbl: dict, key: str, path: str, ctx: Context, dim: int, default: list[str]) -> list[str]:
    v = tbl.get(key, default)
    if not isinstance(v, list) or len(v) != dim or not all(isinstance(s, str) for s in v):
        raise ctx.error(f"{path}.{key}", f"must be a list of {dim} strings, got {v!r}")
    return v


def _bounds(tbl: dict, path: str, ctx: Context, dim: int) -> list[tuple[int, float]]:
    b = tbl.get("bounds", [])
    if not isinstance(b, list) or not all(isinstance(p, list) and len(p) == 2 and isinstance(p[0], int) and 0 <= p[0] < dim
                                          and isinstance(p[1], (int, float)) and p[1] > 0 for p in b):
        raise ctx.error(f"{path}.bounds", f"must be a list of [state index below {dim}, bound > 0] pairs, got {b!r}")
    return [(int(i), float(v)) for i, v in b]


def control_callable(system, where: str = "system"):
    """x' = f(t, x, u, d) of a continuous-time python-control system, for `adaptfuzz.plants.PythonPlant`.

    Parameters
    ----------
    system : control.NonlinearIOSystem or control.StateSpace
        A continuous-time system (dt = 0) with one input (u) or two (u, d); its ``dynamics`` is
        called with the inputs in that order.
    where : str, default "system"
        The name of the system in the error messages (the dotted key of a TOML file).

    Returns
    -------
    f : callable
        ``f(t, x, u, d)``: the state derivative as a flat float array (``d`` is ignored by a
        system of one input).
    dim : int
        The number of states.
    names : list of str
        The system's state labels, else ``x1``, ``x2``, ...

    Raises
    ------
    ParameterError
        ``"<where>: ..."``: not a python-control system, not continuous time, or not one or two
        inputs (the callers turn it into a ConfigError naming the key).
    """
    dt = getattr(system, "dt", None)
    if not all(hasattr(system, a) for a in ("dynamics", "nstates", "ninputs")):
        raise ParameterError(f"{where}: must be a python-control NonlinearIOSystem or StateSpace, got {type(system).__name__}")
    if dt not in (0, None):
        raise ParameterError(f"{where}: must be a continuous-time system (dt = 0), got dt = {dt}")
    if system.ninputs not in (1, 2):
        raise ParameterError(f"{where}: must have 1 input (u) or 2 (u, d), got {system.ninputs}")
    two = system.ninputs == 2
    dyn = system.dynamics

    def f(t, x, u, d):
        return np.asarray(dyn(t, x, [u, d] if two else [u]), dtype=float).ravel()

    names = [str(s) for s in getattr(system, "state_labels", [])] or [f"x{i + 1}" for i in range(system.nstates)]
    return f, int(system.nstates), names


def _external(tbl: dict, path: str, ctx: Context, f, dim: int, names: list[str], kind: str, input_unit: str = "") -> PlantBuild:
    if dim < 1:
        raise ctx.error(path, f"the system has no state ({kind})")
    tracked = _indices(tbl, "tracked", path, ctx, dim, [0, 1] if dim >= 2 else [0])
    facts = {"tracked": tracked, "bounds": _bounds(tbl, path, ctx, dim), "state_names": _names(tbl, "state_names", path, ctx, dim, names),
             "state_units": _names(tbl, "state_units", path, ctx, dim, [""] * dim), "wrapped": _indices(tbl, "angles", path, ctx, dim, []),
             "input_unit": input_unit}
    plant = call_core(_core.PythonPlant, {"f": f, "dim": dim, **facts}, path, ctx)
    roles = [""] * dim
    if len(tracked) >= 2:
        roles[tracked[0]], roles[tracked[1]] = "position", "velocity"
    return PlantBuild(plant, kind, roles)


class ExternalPlantTable(Table):
    """The keys every plant of another library has: the facts the loop reads of its state."""

    tracked: Annotated[list[int], key("the tracked state indices (default [0, 1], or [0] for one state)")] = []
    bounds: Annotated[list[list[float]], key("divergence bounds: [state index, bound > 0] pairs")] = []
    state_names: Annotated[list[str], key("one name per state (default the system's labels, or x1 .. xn)")] = []
    state_units: Annotated[list[str], key("one SI unit per state")] = []
    angles: Annotated[list[int], key("the states that are angles, wrapped into (-pi, pi]")] = []


class ControlPlantTable(ExternalPlantTable):
    """A python-control system (a continuous-time NonlinearIOSystem or StateSpace) with inputs u, or u and d."""

    system: Annotated[str, key("the system, as 'module:attribute'")]


class GymnasiumPlantTable(ExternalPlantTable):
    """A Gymnasium environment stepped once per control period (simulation.ts = its dt)."""

    id: Annotated[str, key("the gymnasium.make id, e.g. 'Pendulum-v1'")]
    state: Annotated[Literal["classic", "mujoco"], key("where the physical state is: env.unwrapped.state, or qpos then qvel")] = "classic"
    seed: Annotated[int, key("the seed of the environment's reset")] = 0
    kwargs: Annotated[dict, key("keyword arguments of gymnasium.make")] = {}
    reset_options: Annotated[dict | None, key("the options of the environment's reset")] = None


@register("plant", "python-control", ControlPlantTable)
def control_plant(tbl: dict, path: str, ctx: Context) -> PlantBuild:
    """The ``[plant] type = "python-control"`` builder: a python-control system as a Python-callback plant.

    Parameters
    ----------
    tbl : dict
        The plant table: ``system`` (``"module:attribute"`` naming a continuous-time
        ``NonlinearIOSystem`` or ``StateSpace`` with inputs u, or u and d), and the optional
        ``tracked`` (default [0, 1], or [0] for one state), ``bounds`` (pairs [state index,
        bound > 0]), ``state_names``, ``state_units`` and ``angles``.
    path : str
        The table's dotted key (``"plant"``), for the error messages.
    ctx : Context
        Where the table comes from, for the error messages.

    Returns
    -------
    PlantBuild
        A `adaptfuzz.plants.PythonPlant` on the system's dynamics, with the tracked states,
        bounds, names, units and angles.

    Raises
    ------
    ConfigError
        An unknown key; ``system`` missing, not ``"module:attribute"``, not importable, or not a
        continuous-time python-control system of one or two inputs; a system without states; a
        malformed ``tracked``, ``bounds``, ``state_names``, ``state_units`` or ``angles``.
    """
    if "system" not in tbl:
        raise ctx.error(f"{path}.system", "missing ('module:attribute' naming a python-control system)")
    system = _attribute(tbl["system"], f"{path}.system", ctx)
    try:
        f, dim, names = control_callable(system, f"{path}.system")
    except ValueError as exc:
        raise ctx.error(f"{path}.system", str(exc).split(": ", 1)[1]) from None
    return _external(tbl, path, ctx, f, dim, names, "python-control")


class GymStepper:
    """x' for the loop's RK4 from a Gymnasium environment stepped once per control period.

    The loop integrates each period with one RK4 step (four stages, the input held); the first
    stage steps the environment with u and every stage returns (x_next - x_k) / Ts, so that the
    RK4 step lands on the environment's next state. At t = 0 the environment is reset (seeded)
    and set to the loop's initial state. Termination gives NaN (the loop then reports the run
    diverged); truncation is ignored (the run's length is ``simulation.t_end``).

    Parameters
    ----------
    env : gymnasium.Env
        The environment; its step time is ``env.unwrapped.dt`` (MuJoCo, Pendulum) or ``tau``
        (classic control), in s. It is reset once here (to read the state's size).
    state : str, default "classic"
        Where its physical state is: ``"classic"``, ``env.unwrapped.state``; ``"mujoco"``, qpos
        then qvel (set back with ``set_state``).
    seed : int or None, default 0
        The seed of every ``env.reset``.
    options : dict, optional
        The ``options`` of every ``env.reset``.

    Raises
    ------
    ParameterError
        When ``state`` is neither ``"classic"`` nor ``"mujoco"``.
    ConfigError
        From a call, when the loop integrates a period other than the environment's step time
        (``simulation.ts`` at fault: it must be the step time, with ``substeps = 1`` and the
        sampled-data mode).
    """

    def __init__(self, env, state: str = "classic", seed: int | None = 0, options: dict | None = None):
        if state not in ("classic", "mujoco"):
            raise ParameterError(f"state: must be 'classic' or 'mujoco', got {state!r}")
        self.env, self.state, self.seed, self.options = env, state, seed, options
        self.dt = float(env.unwrapped.dt) if hasattr(env.unwrapped, "dt") else float(env.unwrapped.tau)
        space = env.action_space
        self.low, self.high = float(np.min(space.low)), float(np.max(space.high))
        self._calls = 0
        self._slope = None
        self._t0 = 0.0
        env.reset(seed=seed, options=options)
        self.dim = self._get().size

    def _get(self) -> np.ndarray:
        u = self.env.unwrapped
        if self.state == "mujoco":
            return np.concatenate([u.data.qpos, u.data.qvel]).astype(float)
        return np.asarray(u.state, dtype=float).copy()

    def _set(self, x) -> None:
        u = self.env.unwrapped
        x = np.asarray(x, dtype=float)
        if self.state == "mujoco":
            nq = u.data.qpos.size
            u.set_state(x[:nq], x[nq:])
        else:
            u.state = x.copy() if isinstance(u.state, np.ndarray) else tuple(x)

    def __call__(self, t, x, u, d):
        if t == 0.0 and self._calls % 4 == 0:
            self._calls = 0
            self.env.reset(seed=self.seed, options=self.options)
            self._set(x)
        if self._calls % 4 == 0:
            if self._calls and not math.isclose(t - self._t0, self.dt, rel_tol=1e-9):
                raise ConfigError("simulation.ts", f"must be the environment's step time {self.dt:g} s, with substeps = 1 "
                                  f"and mode = \"sampled\" (a period of {t - self._t0:g} s was integrated)")
            self._t0 = t
            x_k = np.asarray(x, dtype=float)
            a = np.clip(np.full(self.env.action_space.shape, u, dtype=self.env.action_space.dtype), self.low, self.high)
            _, _, terminated, _, _ = self.env.step(a)
            x_next = self._get()
            self._slope = np.full(x_k.size, np.nan) if terminated else (x_next - x_k) / self.dt
        self._calls += 1
        return self._slope


@register("plant", "gymnasium", GymnasiumPlantTable)
def gym_plant(tbl: dict, path: str, ctx: Context) -> PlantBuild:
    """The ``[plant] type = "gymnasium"`` builder: an environment as a Python-callback plant (`GymStepper`).

    Parameters
    ----------
    tbl : dict
        The plant table: ``id`` (a ``gymnasium.make`` id such as ``"Pendulum-v1"``), and the
        optional ``kwargs`` (a table of ``gymnasium.make`` keyword arguments), ``state``
        (``"classic"`` or ``"mujoco"``), ``seed`` (an integer, default 0), ``reset_options``,
        ``tracked``, ``bounds``, ``state_names``, ``state_units`` and ``angles``.
    path : str
        The table's dotted key (``"plant"``), for the error messages.
    ctx : Context
        Where the table comes from, for the error messages.

    Returns
    -------
    PlantBuild
        A `adaptfuzz.plants.PythonPlant` stepping the environment once per control period, its
        states named ``x1``, ``x2``, ... unless ``state_names`` says otherwise.

    Raises
    ------
    ConfigError
        An unknown key; ``id`` missing or not a string; gymnasium not installed; ``kwargs`` not
        a table; ``gymnasium.make`` failing; ``seed`` not an integer; a ``state`` the
        environment does not have; a malformed ``tracked``, ``bounds``, ``state_names``,
        ``state_units`` or ``angles``.
    """
    if not isinstance(tbl.get("id"), str):
        raise ctx.error(f"{path}.id", f"must be a Gymnasium environment id such as 'Pendulum-v1', got {tbl.get('id')!r}")
    try:
        gym = importlib.import_module("gymnasium")
    except ImportError:
        raise ctx.error(f"{path}.type", "needs gymnasium: pip install 'adaptfuzz[gym]'") from None
    kwargs = tbl.get("kwargs", {})
    if not isinstance(kwargs, dict):
        raise ctx.error(f"{path}.kwargs", f"must be a table of gymnasium.make keyword arguments, got {kwargs!r}")
    try:
        env = gym.make(tbl["id"], **kwargs)
    except Exception as exc:  # gymnasium raises its own error types for an unknown id or bad kwargs
        raise ctx.error(f"{path}.id", f"gymnasium.make({tbl['id']!r}) failed: {exc}") from None
    seed = tbl.get("seed", 0)
    if not isinstance(seed, int) or isinstance(seed, bool):
        raise ctx.error(f"{path}.seed", f"must be an integer, got {seed!r}")
    opts = tbl.get("reset_options")
    try:
        stepper = GymStepper(env, tbl.get("state", "classic"), seed, opts)
    except (ValueError, AttributeError, TypeError) as exc:
        raise ctx.error(f"{path}.state", str(exc)) from None
    names = [f"x{i + 1}" for i in range(stepper.dim)]
    return _external(tbl, path, ctx, stepper, stepper.dim, names, "gymnasium")


# ---------------------------------------------------------------- a Python callable

class PythonPlantTable(Table):
    """A plant written in Python: x' = f(t, x, u, d) of a callable ``module:function``."""

    callable: Annotated[str, key("the function f(t, x, u, d), as 'module:function'")]
    dim: Annotated[int, key("the state dimension", gt=0)]
    tracked: Annotated[list[int], key("the tracked state indices (default [0, 1], or [0] for one state)")] = []
    bounds: Annotated[list[list[float]], key("divergence bounds: [state index, bound] pairs")] = []
    state_names: Annotated[list[str], key("one name per state (default x1 .. xn)")] = []
    state_units: Annotated[list[str], key("one SI unit per state")] = []


@register("plant", "python", PythonPlantTable)
def python_plant(tbl: dict, path: str, ctx: Context) -> PlantBuild:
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
