"""Gymnasium interop (extra ``adaptfuzz[gym]``): ``import adaptfuzz.interop.gym`` registers the environments.

Both ways:

- :func:`policy`: an adaptfuzz controller as a policy for any environment with Box observation
  and action spaces: ``policy(obs) -> action`` within the action space, ``policy.reset()``,
  ``policy.controller``; ts is the environment's step time.
- :class:`AdaptfuzzEnv`: adaptfuzz's plants as environments with continuous actions, registered
  on import as ``adaptfuzz/Pendulum-v0``, ``adaptfuzz/CartPole-v0``, ``adaptfuzz/DcMotor-v0``
  and ``adaptfuzz/Experiment-v0`` (``gymnasium.make("adaptfuzz/Experiment-v0",
  experiment="paper")``), so that the sampled-data effects, friction and disturbances of an
  experiment come along.

The environment, step by step: the action is the controller's command u (shape (1,), within
[-max_input, max_input]); it passes the experiment's actuator (``Actuator.apply``: delay, rate
limit, saturation), is held over one control period Ts while fixed-step RK4 (the experiment's
substeps) integrates the plant with the disturbance at each stage, as adaptfuzz's loop does.
Observation: the measured state y (the experiment's sensor: ``Sensor.measure``) followed by the
tracking error e = y[tracked] - x* (angles wrapped), float64, shape (nx + n,). Reward: the
negative tracking cost -(e . e + input_weight u^2) Ts of the period, with the true error.
Terminated when a state leaves the experiment's divergence bounds or stops being finite;
truncated at the experiment's t_end. ``reset(seed=...)`` starts from the experiment's x0 with
each tracked state moved by a uniform draw in [-init_noise, init_noise] (init_noise = 0.05 by
default, in the state's unit).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from .. import _core
from ..config import Experiment, build_controller
from .plants import GymStepper
from ..errors import ConfigError
from . import require

__all__ = ["policy", "Policy", "Atan2", "PRESETS", "AdaptfuzzEnv", "ENV_IDS", "register_envs", "plant", "GymStepper"]

gym = require("gymnasium", "gym")
spaces = gym.spaces


@dataclass(frozen=True)
class Atan2:
    """An angle observed as its cosine and sine: theta = atan2(obs[sin], obs[cos]).

    As ``angle`` of `policy`, read from the observation's values without numpy (cheaper than
    a function of the observation); called, it is that function.

    Parameters
    ----------
    sin : int
        The observation index of sin(theta).
    cos : int
        The observation index of cos(theta).

    Examples
    --------
    >>> from adaptfuzz.interop.gym import Atan2
    >>> round(Atan2(sin=1, cos=0)([0.0, 1.0, 0.5]), 4)
    1.5708
    """

    sin: int
    cos: int

    def __call__(self, obs) -> float:
        return math.atan2(float(obs[self.sin]), float(obs[self.cos]))


#: Presets of the balancing tasks, by environment id: how to read the angle and its rate, the
#: cart's outer loop and the controller's options. Used when ``angle`` is not given.
PRESETS: dict[str, dict[str, Any]] = {
    # Pendulum-v1: theta = 0 upright, theta'' = 15 sin theta + 3 u, |u| <= 2, Ts = 0.05 s; balances
    # within |theta| < ~0.4 rad (the torque limit), from Theta-hat(0) = the paper's rule table.
    "Pendulum-v1": dict(angle=Atan2(sin=1, cos=0), rate=2, direction=1,
                        options=dict(sets=5, spans=[0.5, 3.0], poles=[-3.0, -3.0], q=[10.0, 1.0], gamma=50.0,
                                     theta0="table", table_scale=1.0)),
    # MuJoCo InvertedPendulum-v5: obs [x, theta, x', theta'], a push of +x tips the pole to -theta.
    "InvertedPendulum-v5": dict(angle=1, rate=3, cart=(0, 2), direction=-1,
                                options=dict(sets=5, spans=[0.2, 1.0], poles=[-4.0, -4.0], q=[10.0, 1.0], gamma=5.0,
                                             theta0="table", table_scale=1.0)),
}


@dataclass
class Policy:
    """``policy(obs) -> action``: the tracking error of the angle (and its rate) from the
    observation, one controller step, the output times ``direction`` clipped to the action space.

    With ``cart = (position_index, velocity_index)`` an outer loop moves the angle reference to
    keep the cart near the centre: x*_angle = clip(kx x_cart + kv v_cart, -lean, lean), the pole
    leaning towards the centre so that catching it moves the cart there (``cart_gains = (kx, kv)``,
    default (0.1, 0.1), ``lean`` default 0.1 rad; the gains' sign follows ``direction``).
    Made by `policy`, which reads the step time and the action space from the environment.

    Parameters
    ----------
    controller : adaptfuzz.controllers.Controller
        The controller, stepped once per call (``policy.controller``).
    ts : float
        The environment's step time, s: the controller's sampling period.
    angle : int, Atan2 or callable
        The observation index of the balanced angle, its cosine and sine (`Atan2`), or a
        function of the observation.
    rate : int or callable
        The observation index (or a function of the observation) of the angle's rate.
    low, high : numpy.ndarray
        The action space's bounds.
    dtype : numpy.dtype
        The action space's dtype.
    shape : tuple
        The action space's shape; every entry of the action is the same command.
    cart : (int, int), optional
        Observation indices of the cart's position and velocity, for the outer loop.
    direction : float, default 1.0
        +1 or -1: the sign of the action that increases the angle's acceleration.
    cart_gains : (float, float), default (0.1, 0.1)
        (kx, kv) of the outer loop, rad per m and rad per m/s.
    lean : float, default 0.1
        Bound on the outer loop's angle reference, rad.
    """

    controller: Any
    ts: float
    angle: int | Callable
    rate: int | Callable
    low: np.ndarray
    high: np.ndarray
    dtype: Any
    shape: tuple
    cart: tuple[int, int] | None = None
    direction: float = 1.0
    cart_gains: tuple[float, float] = (0.1, 0.1)
    lean: float = 0.1

    def __post_init__(self):
        self._kx, self._kv = (self.direction * float(g) for g in self.cart_gains)
        self._lo, self._hi = float(np.min(self.low)), float(np.max(self.high))
        self._act = self._compile()

    def _compile(self) -> Callable:
        """obs -> action with the fewest Python and numpy operations per call, everything bound
        as locals. With indices (and `Atan2`) the observation is read as a list of floats, one
        ``tolist()`` (cheaper than numpy scalars); the cart loop's gains are pre-signed floats;
        a single action value is clipped on floats and written into a copy of a preallocated
        array (cheaper than building one: each call still returns a fresh array). A function of
        the observation gets the observation as given."""
        step, ts, sign = self.controller.step, self.ts, self.direction
        lo, hi, low, high = self._lo, self._hi, self.low, self.high
        new = np.zeros(self.shape, dtype=self.dtype).copy
        one = tuple(self.shape) == (1,)
        e = [0.0, 0.0]
        angle, rate, cart, lean, kx, kv = self.angle, self.rate, self.cart, self.lean, self._kx, self._kv
        ic, iv = cart if cart is not None else (0, 0)
        polar = isinstance(angle, Atan2)
        isin, icos = (angle.sin, angle.cos) if polar else (0, 0)
        ndarray, atan2, clip = np.ndarray, math.atan2, np.clip

        def output(u):
            a = new()
            if one:
                a[0] = lo if u < lo else (hi if u > hi else u)
                return a
            a.fill(u)
            return clip(a, low, high, out=a)

        if callable(rate) or (callable(angle) and not polar):
            def act(obs):
                e0 = float(angle(obs) if callable(angle) else obs[angle])
                e[1] = float(rate(obs) if callable(rate) else obs[rate])
                if cart is not None:
                    r = kx * float(obs[ic]) + kv * float(obs[iv])
                    e0 -= lean if r > lean else (-lean if r < -lean else r)
                e[0] = e0
                return output(sign * step(e, ts=ts))
            return act

        def act(obs):
            o = obs.tolist() if type(obs) is ndarray else obs
            e0 = atan2(o[isin], o[icos]) if polar else o[angle]
            if cart is not None:
                r = kx * o[ic] + kv * o[iv]
                e0 -= lean if r > lean else (-lean if r < -lean else r)
            e[0] = e0
            e[1] = o[rate]
            u = sign * step(e, ts=ts)
            if one:
                a = new()
                a[0] = lo if u < lo else (hi if u > hi else u)
                return a
            return output(u)
        return act

    def reference(self, obs) -> float:
        """The angle reference for an observation: 0, or the cart loop's lean.

        Parameters
        ----------
        obs : array_like
            An observation of the environment.

        Returns
        -------
        float
            x*_angle, rad: 0 without ``cart``, else clip(kx x_cart + kv v_cart, -lean, lean)
            with the gains signed by ``direction``.
        """
        if self.cart is None:
            return 0.0
        r = self._kx * float(obs[self.cart[0]]) + self._kv * float(obs[self.cart[1]])
        return self.lean if r > self.lean else (-self.lean if r < -self.lean else r)

    def __call__(self, obs) -> np.ndarray:
        return self._act(obs)

    def reset(self) -> None:
        """The controller back to Theta-hat(0)."""
        self.controller.reset()


def env_dt(env) -> float:
    """An environment's step time: ``env.unwrapped.dt`` (MuJoCo, Pendulum) or ``tau``."""
    u = env.unwrapped
    for k in ("dt", "tau"):
        v = getattr(u, k, None)
        if isinstance(v, (int, float)) and v > 0:
            return float(v)
    raise ConfigError("env", f"{type(u).__name__} has no step time (dt or tau)")


def policy(env, experiment=None, *, angle=None, rate=None, cart=None, direction=None, cart_gains=(0.1, 0.1),
           lean: float = 0.1, **controller_options) -> Policy:
    """An adaptfuzz controller as a policy for ``env`` (Box observation and action spaces).

    Parameters
    ----------
    env : gymnasium.Env
    experiment : Experiment, str or Path, optional
        Start the controller from this experiment's controller table (see
        :func:`adaptfuzz.build_controller`).
    angle : int, Atan2 or callable
        The observation index of the balanced angle, its cosine and sine (`Atan2`), or a
        function of the observation. Without ``angle``, the preset of the environment's id
        (:data:`PRESETS`) gives angle, rate, cart, direction and the controller's options
        (options given here win).
    rate : int or callable
        The observation index (or a function of the observation) of the angle's rate.
    cart : (int, int), optional
        Observation indices of the cart's position and velocity: adds the outer loop that keeps
        the cart near the centre (see :class:`Policy`).
    direction : float
        +1 or -1: the sign of the action that increases the angle's acceleration (default 1).
    cart_gains : (float, float), default (0.1, 0.1)
        (kx, kv) of the cart's outer loop, rad per m and rad per m/s.
    lean : float, default 0.1
        Bound on the outer loop's angle reference, rad.
    **controller_options
        The controller's options, named as the TOML keys (``sets``, ``spans``, ``breakpoints``,
        ``tnorm``, ``poles``, ``q``, ``gamma``, ``b_hat``, ``theta0``, ``modification``, ...).

    Returns
    -------
    Policy
        ``policy(obs) -> action`` within the action space, of its dtype and shape;
        ``policy.reset()``; ``policy.controller``. The step time is ``env.unwrapped.dt`` (or
        ``tau``).

    Raises
    ------
    ConfigError
        When a space is not a Box, ``angle`` is missing and the environment's id has no preset,
        ``rate`` is missing, ``direction`` is not 1 or -1, the environment has no step time, or
        `adaptfuzz.build_controller` refuses the options.
    """
    if not isinstance(env.observation_space, spaces.Box) or not isinstance(env.action_space, spaces.Box):
        raise ConfigError("env", "needs Box observation and action spaces")
    spec_id = getattr(getattr(env, "spec", None), "id", None)
    if angle is None:
        if spec_id not in PRESETS:
            raise ConfigError("angle", f"missing (no preset for {spec_id!r}; presets: {', '.join(sorted(PRESETS))})")
        p = PRESETS[spec_id]
        angle, rate = p["angle"], p["rate"]
        cart = p.get("cart") if cart is None else cart
        direction = p.get("direction", 1) if direction is None else direction
        controller_options = {**p["options"], **controller_options} if experiment is None else controller_options
    if rate is None:
        raise ConfigError("rate", "missing (the observation index of the angle's rate)")
    direction = 1.0 if direction is None else float(direction)
    if direction not in (1.0, -1.0):
        raise ConfigError("direction", f"must be 1 or -1, got {direction:g}")
    controller = build_controller(experiment, **({} if experiment is not None else {"n": 2}), **controller_options)
    a = env.action_space
    return Policy(controller, env_dt(env), angle, rate, np.asarray(a.low), np.asarray(a.high), a.dtype, a.shape,
                  None if cart is None else (int(cart[0]), int(cart[1])), direction, tuple(cart_gains), float(lean))


def plant(env, *, state: str = "classic", seed: int | None = 0, options: dict | None = None):
    """A Gymnasium environment as an adaptfuzz plant for ``simulate`` (Python-callback plant).

    The environment's physical state is the plant's state, set from the loop's x0 at the start;
    the environment is stepped once per control period with the held input, so the run's
    settings must be ``Settings(ts=env.unwrapped.dt, substeps=1)`` in the sampled-data mode (see
    `GymStepper` and `adaptfuzz.interop.plants`).

    Parameters
    ----------
    env : gymnasium.Env
        The environment (reset once here, to read the state's size).
    state : str, default "classic"
        Where its physical state is: ``"classic"``, ``env.unwrapped.state``; ``"mujoco"``, qpos
        then qvel.
    seed : int or None, default 0
        The seed of every ``env.reset``.
    options : dict, optional
        The ``options`` of every ``env.reset``.

    Returns
    -------
    adaptfuzz.plants.PythonPlant
        The plant, of the environment's state size; a terminated episode makes the run
        diverge.

    Raises
    ------
    ValueError
        When ``state`` is neither ``"classic"`` nor ``"mujoco"``.
    """
    stepper = GymStepper(env, state, seed, options)
    return _core.PythonPlant(f=stepper, dim=stepper.dim)


# ------------------------------------------------------------------ adaptfuzz plants as environments

DC_MOTOR = {"name": "dc-motor", "plant": {"type": "dc-motor"}, "reference": {"type": "sine", "amplitude": 1.0, "omega": 1.0},
            "controller": {"type": "pid", "kp": 10.0}, "simulation": {"ts": 1e-3, "t_end": 10.0}}
ENV_IDS = {"adaptfuzz/Pendulum-v0": "paper", "adaptfuzz/CartPole-v0": "swingup", "adaptfuzz/DcMotor-v0": DC_MOTOR,
           "adaptfuzz/Experiment-v0": None}


class AdaptfuzzEnv(gym.Env):
    """An adaptfuzz experiment's plant as a Gymnasium environment (see the module).

    One step is one control period: the action through the experiment's actuator, the plant
    integrated by RK4 with the disturbance, the state measured by the experiment's sensor.

    Parameters
    ----------
    experiment : Experiment, str, Path or dict, default "paper"
        The experiment: an `Experiment`, a packaged name, a TOML path, or a configuration dict.
    max_input : float, optional
        The action bound, in the plant's input unit, > 0; by default the actuator's saturation,
        else 50.
    input_weight : float, default 1e-3
        The weight of u^2 in the reward.
    init_noise : float, default 0.05
        Half-width of the uniform draw added to each tracked state of x0 at ``reset``, in the
        state's unit.
    render_mode : None
        Gymnasium's render mode; the environment does not render.

    Raises
    ------
    ConfigError
        When ``max_input`` is not > 0, and as the experiment's loading and building.

    Examples
    --------
    >>> from adaptfuzz.interop.gym import AdaptfuzzEnv
    >>> env = AdaptfuzzEnv("paper", init_noise=0.0)
    >>> obs, info = env.reset(seed=0)
    >>> obs.shape, float(env.action_space.high[0]), info["t"]
    ((4,), 50.0, 0.0)
    """

    metadata = {"render_modes": []}

    def __init__(self, experiment="paper", *, max_input: float | None = None, input_weight: float = 1e-3,
                 init_noise: float = 0.05, render_mode=None):
        if isinstance(experiment, dict):
            experiment = Experiment.from_dict(experiment, source=str(experiment.get("name", "experiment")))
        exp = experiment if isinstance(experiment, Experiment) else Experiment.load(experiment)
        self.experiment = exp
        b = exp.built
        self._plant, self._ref, self._dist = b.plant.plant, b.reference, b.disturbance
        self._sensor, self._actuator = copy.copy(b.sensor), copy.copy(b.actuator)
        s = b.settings
        self.ts, self.substeps, self.t_end = s.ts, s.substeps, s.t_end
        self._tracked, self._wrap, self._bounds = list(s.tracked), set(s.wrap), list(s.bounds)
        self._x0 = np.asarray(b.x0, dtype=float)
        nx, n = self._plant.dim, len(self._tracked)
        sat = b.actuator.saturation
        u_max = float(max_input if max_input is not None else (sat if math.isfinite(sat) else 50.0))
        if not u_max > 0:
            raise ConfigError("max_input", f"must be > 0, got {u_max:g}")
        self.input_weight, self.init_noise = float(input_weight), float(init_noise)
        self.action_space = spaces.Box(-u_max, u_max, shape=(1,), dtype=np.float64)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(nx + n,), dtype=np.float64)
        self.render_mode = render_mode
        self._x = self._x0.copy()
        self._k = 0

    def _observe(self, x: np.ndarray, measured: bool = True) -> tuple[np.ndarray, np.ndarray]:
        y = np.asarray(self._sensor.measure(x), dtype=float) if measured else x
        t = self._k * self.ts
        e = np.array([y[i] - float(self._ref.derivative(t, j)[0]) for j, i in enumerate(self._tracked)])
        for j in self._wrap:
            e[j] = (e[j] + math.pi) % (2 * math.pi) - math.pi
        return y, e

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start an episode: the sensor and actuator at rest, the state x0 with the tracked states moved.

        Parameters
        ----------
        seed : int, optional
            Seeds the environment's generator (``np_random``) of the initial draw.
        options : dict, optional
            Accepted for Gymnasium's interface; not read.

        Returns
        -------
        observation : numpy.ndarray
            The measured state y then the tracking error e = y[tracked] - x*(0), float64.
        info : dict
            ``{"t": 0.0, "x": the true initial state}``.
        """
        super().reset(seed=seed)
        self._sensor.reset()
        self._actuator.reset()
        self._k = 0
        x = self._x0.copy()
        x[self._tracked] += self.np_random.uniform(-self.init_noise, self.init_noise, size=len(self._tracked))
        self._x = x
        y, e = self._observe(x)
        return np.concatenate([y, e]), {"t": 0.0, "x": x.copy()}

    def step(self, action):
        """One control period with the command ``action``.

        Parameters
        ----------
        action : array_like
            The command u, shape (1,); clipped into [-max_input, max_input], then passed
            through the experiment's actuator (delay, rate limit, saturation).

        Returns
        -------
        observation : numpy.ndarray
            The measured state then the tracking error at the period's end, float64 (zeros once
            the state is no longer finite).
        reward : float
            -(e . e + input_weight u^2) Ts, with the true error e and the applied input u.
        terminated : bool
            A state left the experiment's divergence bounds or is not finite.
        truncated : bool
            The episode reached the experiment's t_end.
        info : dict
            ``{"t": time at the period's end, s, "x": the true state, "u": the applied input}``.
        """
        u_cmd = float(np.clip(np.asarray(action, dtype=float).reshape(-1)[0], self.action_space.low[0], self.action_space.high[0]))
        u = self._actuator.apply(u_cmd, ts=self.ts)
        h = self.ts / self.substeps
        x = self._x
        t = self._k * self.ts
        f = lambda s, z: self._plant.derivative(z, u, s, float(self._dist.value(s)[0]))  # noqa: E731
        for j in range(self.substeps):
            t0 = t + j * h
            k1 = f(t0, x)
            k2 = f(t0 + 0.5 * h, x + 0.5 * h * k1)
            k3 = f(t0 + 0.5 * h, x + 0.5 * h * k2)
            k4 = f(t0 + h, x + h * k3)
            x = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        self._x = x
        self._k += 1
        _, e_true = self._observe(x, measured=False)
        y, e = self._observe(x)
        reward = -float(e_true @ e_true + self.input_weight * u * u) * self.ts
        finite = bool(np.all(np.isfinite(x)))
        terminated = not finite or any(abs(x[i]) > bound for i, bound in self._bounds)
        truncated = self._k * self.ts >= self.t_end - 0.5 * self.ts
        obs = np.concatenate([y, e]) if finite else np.zeros(self.observation_space.shape)
        return obs, reward, terminated, truncated, {"t": self._k * self.ts, "x": x.copy(), "u": u}


def register_envs() -> None:
    """Register :data:`ENV_IDS` with Gymnasium (done on ``import adaptfuzz.interop.gym``; again is a no-op)."""
    for env_id, exp in ENV_IDS.items():
        if env_id in gym.registry:
            continue
        kwargs = {} if exp is None else {"experiment": exp}
        gym.register(id=env_id, entry_point="adaptfuzz.interop.gym:AdaptfuzzEnv", kwargs=kwargs, disable_env_checker=False)


register_envs()
