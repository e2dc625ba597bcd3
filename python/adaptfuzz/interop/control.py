"""python-control interop (extra ``adaptfuzz[control]``).

- :func:`plant_system` (``plant.to_nlsys()``): a core plant as a continuous-time
  ``control.NonlinearIOSystem`` with inputs ``u`` and ``d`` and the state as output; its
  parameters are the plant's numeric constructor arguments, so ``params={"mp": 0.2}`` in a
  python-control call simulates the same plant with another pole mass;
- :func:`controller_system` (``controller.to_nlsys(ts)``): an adaptive controller as a
  discrete-time system of period ts, inputs e_1..e_n, output u, states Theta-hat. Its update and
  output functions compute from the state they are handed only (the controller object itself is
  never stepped), so python-control may call them as often as it likes;
- :func:`sampled`: a continuous-time system held and integrated over each period by fixed-step
  RK4, as adaptfuzz's loop integrates a plant, so that it closes a loop with a discrete controller;
- :func:`experiment_loop`: an experiment's loop (plant, error, controller) closed with
  ``control.interconnect``, to run with ``control.input_output_response``;
- :func:`as_plant`: a python-control system as an adaptfuzz plant for simulate, compare and
  Monte Carlo (in TOML: ``[plant] type = "python-control"``, ``system = "module:attribute"``);
- :func:`linearise`, :func:`lqr`, :func:`place`: design on ``control.StateSpace`` objects; they are
  :func:`adaptfuzz.design.statespace`, :func:`adaptfuzz.design.lqr` and
  :func:`adaptfuzz.design.place`, named here too.
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np

from .. import _core
from ..config import Experiment
from .plants import control_callable
from .. import design
from ..errors import ConfigError
from . import require

__all__ = ["plant_system", "controller_system", "sampled", "experiment_loop", "as_plant", "linearise", "lqr", "place"]


def _ct():
    return require("control", "control")


def _state_labels(plant) -> list[str]:
    return [s.replace(" ", "_") for s in plant.state_names]


def plant_system(plant, name: str | None = None):
    """A core plant as a continuous-time ``control.NonlinearIOSystem`` (what ``plant.to_nlsys()`` returns).

    x' = f(t, x, u, d) is the plant's ``derivative``; a call with ``params`` (``{"mp": 0.2}``)
    evaluates a copy of the plant built with those constructor arguments changed.

    Parameters
    ----------
    plant : adaptfuzz.plants.Plant
        The core plant.
    name : str, optional
        The system's name; by default the plant's class name in lower case (``"pendulum"``).

    Returns
    -------
    control.NonlinearIOSystem
        Continuous time (dt = 0), inputs ``u`` and ``d``, outputs the state, states and outputs
        labelled by the plant's state names (spaces as underscores) or ``x1``, ``x2``, ...,
        parameters the plant's numeric constructor arguments.

    Raises
    ------
    ImportError
        When python-control is not installed (extra ``adaptfuzz[control]``).

    Examples
    --------
    >>> from adaptfuzz.interop.control import plant_system
    >>> from adaptfuzz.plants import Pendulum
    >>> sys = plant_system(Pendulum())
    >>> sys.name, sys.input_labels, sys.params["mp"]
    ('pendulum', ['u', 'd'], 0.1)
    """
    ct = _ct()
    args = dict(plant.arguments)
    numeric = {k: float(v) for k, v in args.items() if isinstance(v, (int, float)) and not isinstance(v, bool)}
    cache: dict[tuple, Any] = {}

    def with_params(params) -> Any:
        if not params:
            return plant
        changed = tuple(sorted((k, float(v)) for k, v in params.items() if k in numeric and float(v) != numeric[k]))
        if not changed:
            return plant
        if changed not in cache:
            cache[changed] = type(plant)(**{**args, **dict(changed)})
        return cache[changed]

    def updfcn(t, x, u, params):
        return with_params(params).derivative(x, float(u[0]), t, float(u[1]))

    def outfcn(t, x, u, params):
        return np.asarray(x, dtype=float)

    labels = _state_labels(plant)
    return ct.nlsys(updfcn, outfcn, inputs=["u", "d"], outputs=labels, states=labels, params=numeric,
                    name=name or type(plant).__name__.lower(), dt=0)


def _inputs(controller) -> tuple[int, bool]:
    """(n, whether the controller also reads the reference x*_1..x*_n, x*_n')."""
    if isinstance(controller, _core.RegressorAdaptiveController):
        return len(controller.functions), True
    fls = getattr(controller, "fls", None)
    if fls is not None:
        return fls.n_inputs, False
    system = getattr(controller, "arguments", {}).get("system")
    if isinstance(controller, _core.AdaptiveGeneralController) and system is not None:
        return len(system.spec()["inputs"]), False
    raise ConfigError("controller", f"{type(controller).__name__} has no python-control form (the adaptive controllers only)")


def controller_system(controller, ts: float, name: str = "controller"):
    """An adaptive controller as a discrete-time ``control.NonlinearIOSystem`` of period ``ts``.

    One update is one sampled-data step (Algorithm 1). The update and output functions step a
    copy of the controller from the state they are handed, so the controller itself is never
    stepped and python-control may call them as often as it likes.

    Parameters
    ----------
    controller : adaptfuzz.controllers.Controller
        An adaptive controller: `AdaptiveFuzzyController`, `AdaptiveGeneralController` or
        `RegressorAdaptiveController` (Theorem 1).
    ts : float
        The control period, s, > 0.
    name : str, default "controller"
        The system's name.

    Returns
    -------
    control.NonlinearIOSystem
        Discrete time of period ``ts``; inputs ``e[0]..e[n-1]`` (and, for the Theorem 1
        controller, the reference ``r[0]..r[n]`` = x*_1..x*_n, x*_n'), output ``u``, states
        ``theta[0]..`` (Theta-hat), ``sys.x0`` the controller's current Theta-hat.

    Raises
    ------
    ConfigError
        When ``ts`` is not a finite number > 0, the controller is not an adaptive one, or its
        modification is the filtered dead zone (``tau_f > 0``: its filter state is outside
        Theta-hat), or it has an error estimator (its state is outside Theta-hat too).
    ImportError
        When python-control is not installed (extra ``adaptfuzz[control]``).
    """
    ct = _ct()
    if not (isinstance(ts, (int, float)) and np.isfinite(ts) and ts > 0):
        raise ConfigError("ts", f"must be > 0, got {ts!r}")
    mod = getattr(controller, "modification", None)
    if mod is not None and mod.kind == "dead-zone" and mod.settings.get("tau_f", 0.0) > 0:
        raise ConfigError("controller.modification.tau_f", "the filtered dead zone keeps a filter state outside Theta-hat; "
                          "use tau_f = 0 for a python-control system")
    if getattr(controller, "estimator", None) is not None:
        raise ConfigError("controller.estimator", "the error estimator keeps its state outside Theta-hat; "
                          "build the python-control system from a controller without one")
    n, reads_reference = _inputs(controller)
    work = copy.deepcopy(controller)
    theta0 = np.asarray(controller.theta, dtype=float)

    def step(t, x, v):
        work.__setstate__({"theta": np.asarray(x, dtype=float)})
        v = np.asarray(v, dtype=float)
        if reads_reference:
            u = work.step(v[:n], ts=float(ts), t=float(t), reference=v[n:])
        else:
            u = work.step(v, ts=float(ts), t=float(t))
        return u, work.theta

    def updfcn(t, x, v, params):
        return step(t, x, v)[1]

    def outfcn(t, x, v, params):
        return np.array([step(t, x, v)[0]])

    inputs = [f"e[{i}]" for i in range(n)] + ([f"r[{i}]" for i in range(n + 1)] if reads_reference else [])
    sys = ct.nlsys(updfcn, outfcn, inputs=inputs, outputs=["u"],
                   states=[f"theta[{i}]" for i in range(theta0.size)], dt=float(ts), name=name)
    sys.x0 = theta0
    return sys


def _rk4(f, t: float, x: np.ndarray, h: float) -> np.ndarray:
    k1 = f(t, x)
    k2 = f(t + 0.5 * h, x + 0.5 * h * k1)
    k3 = f(t + 0.5 * h, x + 0.5 * h * k2)
    k4 = f(t + h, x + h * k3)
    return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


def sampled(system, ts: float, *, substeps: int = 1, disturbance=None, name: str | None = None):
    """A continuous-time system as a discrete-time one of period ``ts``, integrated as adaptfuzz's loop integrates a plant.

    The input is held over the period (zero-order hold) while ``substeps`` fixed-step RK4 steps
    integrate the system; the output is the system's output at the start of the period.

    Parameters
    ----------
    system : control.NonlinearIOSystem
        A continuous-time system (dt = 0), such as `plant_system`'s (inputs ``u`` and ``d``).
    ts : float
        The period, s.
    substeps : int, default 1
        RK4 steps per period, >= 1.
    disturbance : Signal or callable, optional
        The second input ``d`` as a function of time: an adaptfuzz `Signal` (its first
        component) or a function of t returning a float, evaluated at every RK4 stage. The
        sampled system's only input is then the first one (``u``).
    name : str, optional
        The system's name; by default the system's name followed by ``_sampled``.

    Returns
    -------
    control.NonlinearIOSystem
        Discrete time of period ``ts``, with the system's states, outputs and parameters.

    Raises
    ------
    ConfigError
        When the system is not continuous time or ``substeps`` is not an integer >= 1.
    ImportError
        When python-control is not installed (extra ``adaptfuzz[control]``).
    """
    ct = _ct()
    if system.dt not in (0, None):
        raise ConfigError("system", f"must be continuous-time (dt = 0), got dt = {system.dt}")
    if not (isinstance(substeps, int) and substeps >= 1):
        raise ConfigError("substeps", f"must be an integer >= 1, got {substeps!r}")
    h = float(ts) / substeps
    dfun = None
    if disturbance is not None:
        dfun = (lambda t: float(disturbance.value(t)[0])) if isinstance(disturbance, _core.Signal) else disturbance
    labels = system.input_labels

    def updfcn(t, x, u, params):
        x = np.asarray(x, dtype=float)
        for j in range(substeps):
            t0 = t + j * h
            if dfun is None:
                x = _rk4(lambda s, z: np.asarray(system.dynamics(s, z, u, params), dtype=float), t0, x, h)
            else:
                x = _rk4(lambda s, z: np.asarray(system.dynamics(s, z, [u[0], dfun(s)], params), dtype=float), t0, x, h)
        return x

    def outfcn(t, x, u, params):
        full = u if dfun is None else [u[0], dfun(t)]
        return system.output(t, x, full, params)

    inputs = list(labels) if dfun is None else [labels[0]]
    return ct.nlsys(updfcn, outfcn, inputs=inputs, outputs=system.output_labels, states=system.state_labels,
                    params=getattr(system, "params", {}), dt=float(ts), name=name or f"{system.name}_sampled")


def experiment_loop(experiment: Experiment | str):
    """An experiment's sampled-data loop as python-control systems.

    ``control.interconnect`` of the plant (`plant_system`, `sampled` with the experiment's
    substeps and disturbance), the tracking error (the reference's derivatives, angles wrapped)
    and the controller (`controller_system`). Its response at T, ``input_output_response(loop,
    T, 0, X0)``, matches ``adaptfuzz.simulate``'s run of the experiment at every sample.

    Parameters
    ----------
    experiment : Experiment or str
        The experiment, or a packaged name or TOML path to load.

    Returns
    -------
    loop : control.InterconnectedSystem
        Discrete time of period Ts, no inputs, outputs the plant state x then ``u``, states
        [x, Theta-hat].
    T : numpy.ndarray
        The control instants k Ts, s, k = 0 .. n_steps.
    X0 : numpy.ndarray
        The initial state [x0, Theta-hat(0)].

    Raises
    ------
    ConfigError
        When the experiment's mode is not sampled-data, it has sensor or actuator effects (they
        are adaptfuzz's loop's own), or its controller has no python-control form (see
        `controller_system`); and the errors of `Experiment.load` for a name or path.
    ImportError
        When python-control is not installed (extra ``adaptfuzz[control]``).
    """
    ct = _ct()
    exp = experiment if isinstance(experiment, Experiment) else Experiment.load(experiment)
    b = exp.built
    s = b.settings
    if s.mode != "sampled":
        raise ConfigError("simulation.mode", "a python-control loop is the sampled-data loop")
    if b.sensor.noise_std or b.sensor.quantum or b.actuator.delay or np.isfinite(b.actuator.saturation) \
            or np.isfinite(b.actuator.rate_limit):
        raise ConfigError("sensor", "a python-control loop has no sensor or actuator effects; remove [sensor] and [actuator]")
    plant = sampled(plant_system(b.plant.plant, "plant"), s.ts, substeps=s.substeps, disturbance=b.disturbance)
    ctrl = controller_system(b.controller.controller, s.ts)
    tracked, wrap, ref = list(s.tracked), set(s.wrap), b.reference
    labels = list(plant.output_labels)

    n = len(tracked)
    reads_reference = "r[0]" in ctrl.input_labels

    def error(t, x, y, params):
        r = np.array([float(ref.derivative(t, j)[0]) for j in range(n + 1)])
        e = np.array([y[i] - r[j] for j, i in enumerate(tracked)])
        for j in wrap:
            e[j] = (e[j] + np.pi) % (2 * np.pi) - np.pi
        return np.concatenate([e, r]) if reads_reference else e

    outputs = [f"e[{j}]" for j in range(n)] + ([f"r[{j}]" for j in range(n + 1)] if reads_reference else [])
    err = ct.nlsys(None, error, inputs=labels, outputs=outputs, dt=s.ts, name="error")
    loop = ct.interconnect([plant, err, ctrl], inplist=[], outlist=labels + ["u"], name="loop")
    T = np.arange(s.n_steps + 1) * s.ts
    X0 = np.concatenate([b.x0, ctrl.x0])
    return loop, T, X0


def as_plant(system):
    """A continuous-time python-control system as an adaptfuzz plant for ``simulate``.

    Parameters
    ----------
    system : control.NonlinearIOSystem or control.StateSpace
        Continuous time (dt = 0), with one input (u) or two (u, d).

    Returns
    -------
    adaptfuzz.plants.PythonPlant
        The Python-callback plant on the system's dynamics, of the system's number of states,
        its states named by the system's state labels.

    Raises
    ------
    ConfigError
        When ``system`` is not a python-control system, not continuous time, or has neither one
        nor two inputs.

    Examples
    --------
    >>> from adaptfuzz.interop.control import as_plant, linearise
    >>> from adaptfuzz.plants import Pendulum
    >>> as_plant(linearise(Pendulum())).dim
    2
    """
    try:
        f, dim, names = control_callable(system)
    except ValueError as exc:
        raise ConfigError("system", str(exc).split(": ", 1)[1]) from None
    return _core.PythonPlant(f=f, dim=dim, state_names=names)


#: A core plant's linearisation at (x_eq, u_eq) as a ``control.StateSpace``: `adaptfuzz.design.statespace`.
linearise = design.statespace
#: LQR gains of a StateSpace, ``lqr(system, q, r=1.0)``: `adaptfuzz.design.lqr`, which takes one as control.lqr does.
lqr = design.lqr
#: Pole-placement gains of a StateSpace, ``place(system, poles)``: `adaptfuzz.design.place`.
place = design.place
