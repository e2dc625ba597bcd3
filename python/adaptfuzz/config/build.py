"""One call from options to a ready controller, for a loop of the user's own.

:func:`build_controller` takes the ``[controller]`` table's keys as keyword arguments, with the
keys of its sub-tables ``[controller.fuzzy]`` (``sets``, ``spans``, ``breakpoints``, ``tnorm``)
and ``[controller.design]`` (``poles``, ``lqr_q``, ``lqr_r``, ``q``, ``method``) given flat, and
validates them exactly as an experiment file is validated (the same builders, the same errors)::

    c = adaptfuzz.build_controller(sets=5, spans=[0.5, 2.0], poles=[-5, -5], q=[100, 1],
                                   gamma=3000, b_hat=1.0, theta0="random", theta0_scale=0.01, seed=1)
    u = c.step([e1, e2], ts=1e-3)     # every control period: u, and Theta-hat moves
    c.theta, c.e1                     # Theta-hat and E1 = B^T P E after the step
    c.reset()                         # back to Theta-hat(0)

With an experiment (an Experiment, a packaged name or a TOML path), its controller table is the
start and the options replace its keys; the controller is designed on the experiment's plant.
Without one, the number of tracked states is ``n`` (default: the length of ``spans``,
``breakpoints``, ``sets`` or ``poles`` when one is a list, else 2), and a controller that
designs on a plant model (LQR, sliding mode without ``b_hat``, feedback linearisation, swing-up)
needs the experiment.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

from .. import _core
from ..errors import ConfigError
from .controllers import ControllerBuild
from .experiment import Experiment
from .plants import PlantBuild
from .registry import REGISTRY
from .tables import Context

__all__ = ["build_controller", "build_controller_design", "FUZZY_KEYS", "DESIGN_KEYS"]

#: Options that go to ``[controller.fuzzy]`` and ``[controller.design]``.
FUZZY_KEYS = ("sets", "spans", "breakpoints", "tnorm")
DESIGN_KEYS = ("poles", "lqr_q", "lqr_r", "q", "method")
#: Types with a fuzzy and a design sub-table (the others take every option at the top).
NESTED = ("adaptive-fuzzy", "hybrid", "regressor-adaptive", "adaptive-general", "wang")
NEEDS_MODEL = ("lqr", "feedback-linearization", "swing-up")
SOURCE = "build_controller"


def _no_plant(t, x, u, d):
    """The dynamics of the plant behind a controller built from its order alone: none is known."""
    raise ConfigError("plant", "the controller was built from n alone: its plant is the caller's own loop", SOURCE)


def _table(base: dict, options: dict[str, Any]) -> dict:
    tbl = copy.deepcopy(base)
    kind = tbl.get("type", "adaptive-fuzzy")
    for k, v in options.items():
        if kind in NESTED and kind != "wang" and k in FUZZY_KEYS:
            tbl.setdefault("fuzzy", {})[k] = v
        elif kind in NESTED and k in DESIGN_KEYS:
            tbl.setdefault("design", {})[k] = v
        else:
            tbl[k] = v
    return tbl


def _order(tbl: dict) -> int:
    for sub, key in (("fuzzy", "spans"), ("fuzzy", "breakpoints"), ("fuzzy", "sets"), ("design", "poles")):
        v = tbl.get(sub, {}).get(key)
        if isinstance(v, list):
            return len(v)
    return 2


def build_controller_design(experiment: Experiment | str | Path | None = None, *, n: int | None = None,
                            **options) -> ControllerBuild:
    """`build_controller`, with the design beside the controller.

    Parameters
    ----------
    experiment : Experiment, str or Path, optional
        Start from this experiment's ``[controller]`` table and design on its plant.
    n : int, optional
        Without an experiment: the number of tracked states (the fuzzy system's inputs); by
        default the length of ``spans``, ``breakpoints``, ``sets`` or ``poles`` when one is a
        list, else 2. Refused with an experiment (its plant sets it).
    **options
        ``type`` (default ``"adaptive-fuzzy"``) and the controller table's keys, those of
        ``[controller.fuzzy]`` and ``[controller.design]`` given flat, as for `build_controller`.

    Returns
    -------
    ControllerBuild
        ``.controller`` the core controller, ``.meta`` the design: gains, P, Q, A, E1 weights,
        the fuzzy system.

    Raises
    ------
    ConfigError
        A key or value the experiment file would refuse, named as in the file; ``n`` given with
        an experiment, or not an integer >= 1; without an experiment, a type that designs on a
        plant model (``lqr``, ``feedback-linearization``, ``swing-up``, ``sliding-mode`` without
        ``b_hat``).
    """
    if experiment is not None:
        exp = experiment if isinstance(experiment, Experiment) else Experiment.load(experiment)
        if n is not None:
            raise ConfigError("n", "is set by the experiment's plant", SOURCE)
        tbl = _table(exp.config.get("controller", {}), options)
        return REGISTRY.build("controller", tbl, "controller", Context(exp.source), exp.built.plant)
    ctx = Context(SOURCE)
    tbl = _table({"type": options.pop("type", "adaptive-fuzzy")}, options)
    if tbl["type"] in NEEDS_MODEL or (tbl["type"] == "sliding-mode" and "b_hat" not in tbl):
        raise ctx.error("controller.type", f"{tbl['type']!r} designs on a plant model: give an experiment")
    if n is None:
        n = _order(tbl)
    if not isinstance(n, int) or isinstance(n, bool) or n < 1:
        raise ctx.error("n", f"must be an integer >= 1 (the number of tracked states), got {n!r}")
    plant = _core.PythonPlant(_no_plant, dim=n, tracked=list(range(n)))
    pb = PlantBuild(plant, "external", ["position", "velocity"][:n] + [""] * (n - 2))
    return REGISTRY.build("controller", tbl, "controller", ctx, pb)


def build_controller(experiment: Experiment | str | Path | None = None, *, n: int | None = None, **options):
    """A ready controller from an experiment and/or the controller table's keys (see the module).

    Parameters
    ----------
    experiment : Experiment, str or Path, optional
        Start from this experiment's ``[controller]`` table and design on its plant.
    n : int, optional
        Without an experiment: the number of tracked states (the fuzzy system's inputs).
    **options
        ``type`` (default ``"adaptive-fuzzy"``) and the TOML keys: ``sets``, ``spans``,
        ``breakpoints``, ``tnorm``, ``poles``, ``lqr_q``, ``lqr_r``, ``q``, ``gamma``, ``b_hat``
        (nonzero, of the sign of the control direction), ``theta0``, ``theta0_scale``, ``seed``,
        ``modification`` (a table such as ``{"type": "sigma", "sigma": 0.1}``), and any other key
        of the chosen type's table (``kp``, ``ki``, ``kd`` for ``"pid"``, ...).

    Returns
    -------
    Controller
        A core controller: ``step(e, ts=...)`` per sample, ``theta``, ``e1``, ``reset()``.

    Raises
    ------
    ConfigError
        A key or value the experiment file would refuse, named as in the file
        (``build_controller: controller.fuzzy.spans: ...``).
    """
    return build_controller_design(experiment, n=n, **options).controller
