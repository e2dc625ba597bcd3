"""Type stubs of the compiled extension ``adaptfuzz._core`` (the Rust core's bindings).

Every class pickles as its constructor and arguments (controllers also carry their current
Theta-hat and their internal state beyond it, so that a copy resumes exactly) and compares equal
by value; none is hashable.
"""

from collections.abc import Callable, Sequence
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

_Vector = NDArray[np.float64]
_Matrix = NDArray[np.float64]
_Friction = StribeckFriction | TanhFriction | LuGreFriction

# ------------------------------------------------------------------ errors

class AdaptfuzzError(ValueError):
    """Base of every error adaptfuzz raises on bad input (`adaptfuzz.errors.AdaptfuzzError`)."""

class ParameterError(AdaptfuzzError):
    """A value refused by a core constructor or call (`adaptfuzz.errors.ParameterError`).

    Parameters
    ----------
    message : str
        The whole message (``"mp: must be > 0, got -1"``).
    field : str, optional
        The argument or field at fault (``"mp"``); ``""`` (and None) when the call as a whole is at fault.
    reason : str, optional
        The message without the field (default the message).
    """
    field: str
    reason: str
    def __init__(self, message: str, field: str | None = None, reason: str | None = None) -> None: ...
    def add_note(self, note: str) -> None:
        """Add a note; the extension's note "while processing 'mp'" names the field of an error that had none.

        Parameters
        ----------
        note : str
            The note; any other note is added as `BaseException.add_note` adds it.
        """
        ...

# ------------------------------------------------------------------ friction

class StribeckFriction:
    """Stribeck friction, eq. (25): F = fc sign(v) + fv v + fs sign(v) exp(-(v/vs)^2), sign(0) = 0.

    The force has the unit of the plant's input (N for a linear joint, N m for a hinge) and the
    velocity that of the joint (m/s or rad/s).

    Parameters
    ----------
    fc : float
        Coulomb level, >= 0.
    fv : float
        Viscous coefficient, >= 0 (force per unit velocity).
    fs : float
        Stribeck (static minus Coulomb) level, >= 0.
    vs : float
        Stribeck velocity, > 0.

    Raises
    ------
    ParameterError
        When a level is negative or not finite, or vs <= 0.
    """
    def __init__(self, *, fc: float, fv: float, fs: float, vs: float) -> None: ...
    @property
    def fc(self) -> float: ...
    @property
    def fv(self) -> float: ...
    @property
    def fs(self) -> float: ...
    @property
    def vs(self) -> float: ...
    @property
    def arguments(self) -> dict[str, Any]:
        """The constructor's keyword arguments."""
    def force(self, v: ArrayLike) -> _Vector:
        """Friction at each velocity.

        Parameters
        ----------
        v : array_like
            Velocities.

        Returns
        -------
        numpy.ndarray
            The forces, one per velocity.
        """
    def __reduce__(self) -> tuple[Any, ...]: ...
    def __eq__(self, other: object) -> bool: ...

class TanhFriction:
    """Smooth Stribeck friction: eq. (25) with tanh(v / eps) in place of sign(v).

    Parameters
    ----------
    fc, fv, fs, vs : float
        As for `StribeckFriction`.
    eps : float
        Velocity scale of the smoothing, > 0.

    Raises
    ------
    ParameterError
        When a setting is out of range.
    """
    def __init__(self, *, fc: float, fv: float, fs: float, vs: float, eps: float) -> None: ...
    @property
    def eps(self) -> float: ...
    @property
    def stribeck(self) -> StribeckFriction:
        """The Stribeck levels (fc, fv, fs, vs) as a `StribeckFriction`."""
    @property
    def arguments(self) -> dict[str, Any]:
        """The constructor's keyword arguments."""
    def force(self, v: ArrayLike) -> _Vector:
        """Friction at each velocity.

        Parameters
        ----------
        v : array_like
            Velocities.

        Returns
        -------
        numpy.ndarray
            The forces, one per velocity.
        """
    def __reduce__(self) -> tuple[Any, ...]: ...
    def __eq__(self, other: object) -> bool: ...

class LuGreFriction:
    """LuGre friction: z' = v - sigma0 |v| z / g(v), F = sigma0 z + sigma1 z' + fv v, g(v) = fc + fs exp(-(v/vs)^2).

    Its plant appends the bristle deflection z to the state vector.

    Parameters
    ----------
    fc, fv, fs, vs : float
        As for `StribeckFriction`.
    sigma0 : float
        Bristle stiffness, > 0 (force per unit deflection).
    sigma1 : float, default 0.0
        Bristle damping, >= 0.

    Raises
    ------
    ParameterError
        When a setting is out of range.
    """
    def __init__(self, *, fc: float, fv: float, fs: float, vs: float, sigma0: float, sigma1: float = 0.0) -> None: ...
    @property
    def sigma0(self) -> float: ...
    @property
    def sigma1(self) -> float: ...
    @property
    def stribeck(self) -> StribeckFriction:
        """The Stribeck levels (fc, fv, fs, vs) as a `StribeckFriction`: its steady-sliding friction."""
    @property
    def arguments(self) -> dict[str, Any]:
        """The constructor's keyword arguments."""
    def force(self, v: ArrayLike) -> _Vector:
        """Steady-sliding friction at each velocity (z at its steady state): eq. (25).

        Parameters
        ----------
        v : array_like
            Velocities.

        Returns
        -------
        numpy.ndarray
            The forces, one per velocity.
        """
    def force_at(self, v: float, z: float) -> float:
        """Friction at one velocity and bristle state.

        Parameters
        ----------
        v : float
            Velocity.
        z : float
            Bristle deflection.

        Returns
        -------
        float
            The force.
        """
    def __reduce__(self) -> tuple[Any, ...]: ...
    def __eq__(self, other: object) -> bool: ...

# ------------------------------------------------------------------ plants

class Plant:
    """Base class of every plant: its state dimension and derivative.

    Plants are immutable values: they pickle as their constructor and arguments and compare equal
    by those.
    """
    @property
    def dim(self) -> int:
        """The state dimension (a LuGre friction adds its bristle state)."""
    @property
    def arguments(self) -> dict[str, Any]:
        """The constructor's keyword arguments, as validated (a copy)."""
    @property
    def state_names(self) -> list[str]:
        """One name per state, as figures label them ("angle", "hinge bristle z")."""
    @property
    def state_units(self) -> list[str]:
        """One SI unit per state ("rad", "rad/s"; "" for unknown or dimensionless)."""
    @property
    def input_name(self) -> str:
        """The control input's name ("u", "voltage")."""
    @property
    def input_unit(self) -> str:
        """The control input's SI unit ("N", "V"; "" for unknown)."""
    @property
    def tracked_states(self) -> list[int]:
        """The state indices the controller tracks, x_1 .. x_n of the error dynamics, in order."""
    @property
    def default_bounds(self) -> list[tuple[int, float]]:
        """Divergence bounds (state index, bound): a run stops when |x_i| exceeds one."""
    @property
    def wrapped_states(self) -> list[int]:
        """The state indices that are angles, whose tracking error is wrapped into (-pi, pi]."""
    def without_friction(self) -> Plant:
        """A copy with every friction model removed, the nominal plant a design linearises.

        Returns
        -------
        Plant
            A plant of the same class from the same arguments with every friction argument None
            (a plant without friction: an equal copy).
        """
    def derivative(self, x: ArrayLike, u: float, t: float = 0.0, d: float = 0.0) -> _Vector:
        """The state derivative x' = f(t, x, u, d).

        Parameters
        ----------
        x : array_like
            The state, length `dim`.
        u : float
            The input (a force, a voltage: the plant's input unit).
        t : float, default 0.0
            Time, s.
        d : float, default 0.0
            The disturbance, as the plant defines it.

        Returns
        -------
        numpy.ndarray
            x', length `dim`.

        Raises
        ------
        ParameterError
            When ``x`` does not have `dim` entries.
        """
    def to_nlsys(self) -> Any:
        """This plant as a python-control `NonlinearIOSystem` (continuous time).

        Returns
        -------
        control.NonlinearIOSystem
            Inputs ``u`` and ``d``, outputs the state, the plant's parameters named (needs the
            ``control`` extra; `adaptfuzz.interop.control.plant_system`).
        """
    def __reduce__(self) -> tuple[Any, ...]: ...
    def __eq__(self, other: object) -> bool: ...

class Pendulum(Plant):
    """Inverted pendulum on a cart, eq. (24).

    State [angle (rad), angular velocity (rad/s)] (then a LuGre friction's bristle state); u the
    cart force (N), d an angular acceleration (rad/s^2) added to x2'. Defaults: the paper's Table 2,
    no friction.

    Parameters
    ----------
    mc : float, default 1.0
        Cart mass, kg, > 0.
    mp : float, default 0.1
        Pole mass, kg, > 0.
    l : float, default 0.5
        Half-length of the pole, m, > 0.
    g : float, default 9.8
        Gravity, m/s^2, > 0.
    friction : StribeckFriction, TanhFriction or LuGreFriction, optional
        Friction at the hinge (N m against rad/s).

    Raises
    ------
    ParameterError
        When a parameter is out of range (the message names it: "mp: must be > 0, got -1").
    """
    def __init__(self, *, mc: float = 1.0, mp: float = 0.1, l: float = 0.5, g: float = 9.8,
                 friction: _Friction | None = None) -> None: ...
    @property
    def mc(self) -> float: ...
    @property
    def mp(self) -> float: ...
    @property
    def l(self) -> float: ...
    @property
    def g(self) -> float: ...
    @property
    def friction(self) -> _Friction | None: ...
    def input_gain(self, x1: ArrayLike) -> _Vector:
        """The control gain b(x1) of eq. (24) at each angle.

        Parameters
        ----------
        x1 : array_like
            Angles, rad.

        Returns
        -------
        numpy.ndarray
            b(x1), (rad/s^2) per N.
        """

class CartPole(Plant):
    """Cart-pole with a track.

    State [cart position (m), cart velocity (m/s), pole angle (rad, 0 upright, pi hanging,
    counter-clockwise), angular velocity (rad/s)], then LuGre states (wheels, hinge); u the force
    on the cart (N), d an angular acceleration on the pole (rad/s^2).

    Parameters
    ----------
    mc : float, default 1.0
        Cart mass, kg, > 0.
    mp : float, default 0.1
        Pole mass, kg, > 0.
    l : float, default 0.5
        Half-length of the pole, m, > 0.
    g : float, default 9.8
        Gravity, m/s^2, > 0.
    wheel_friction : StribeckFriction, TanhFriction or LuGreFriction, optional
        Friction of the cart on the track (N against m/s).
    hinge_friction : StribeckFriction, TanhFriction or LuGreFriction, optional
        Friction at the hinge (N m against rad/s).
    track : float, default 2.4
        Half-length of the track, m (inf for none), reported by `bounds` for the loop's settings.

    Raises
    ------
    ParameterError
        When a parameter is out of range.
    """
    def __init__(self, *, mc: float = 1.0, mp: float = 0.1, l: float = 0.5, g: float = 9.8,
                 wheel_friction: _Friction | None = None, hinge_friction: _Friction | None = None,
                 track: float = 2.4) -> None: ...
    @property
    def mc(self) -> float: ...
    @property
    def mp(self) -> float: ...
    @property
    def l(self) -> float: ...
    @property
    def g(self) -> float: ...
    @property
    def track(self) -> float: ...
    @property
    def wheel_friction(self) -> _Friction | None: ...
    @property
    def hinge_friction(self) -> _Friction | None: ...
    def bounds(self) -> list[tuple[int, float]]:
        """The divergence bounds the track sets.

        Returns
        -------
        list of tuple of (int, float)
            [(state index, bound)]: the track limit on the cart position (empty without a track).
        """
    def pole_energy(self, theta: float, omega: float) -> float:
        """The pole's energy relative to upright rest.

        Parameters
        ----------
        theta : float
            Pole angle, rad (0 upright).
        omega : float
            Angular velocity, rad/s.

        Returns
        -------
        float
            E, J: 0 upright at rest, negative below.
        """

class DcMotor(Plant):
    """DC motor with load.

    J omega' = Kt i - b omega - tau_f(omega) - m g l sin(angle) - tau_load - d and La i' = u - R i -
    Ke omega; state [angle (rad), speed (rad/s), current (A) if la > 0] then a LuGre state; u the
    armature voltage (V), d a load-torque disturbance (N m). Defaults: a small servo.

    Parameters
    ----------
    j : float, default 0.01
        Inertia of rotor and load, kg m^2, > 0.
    b : float, default 0.001
        Viscous coefficient, N m s, >= 0.
    kt : float, default 0.05
        Torque constant, N m / A.
    ke : float, default 0.05
        Back-EMF constant, V s / rad.
    r : float, default 1.0
        Armature resistance, ohm, > 0.
    la : float, default 5e-4
        Armature inductance, H; 0 drops the current state (current in quasi-steady state).
    mgl : float, default 0.0
        Gravity moment of an unbalanced load, N m.
    load_torque : float, default 0.0
        Constant load torque, N m.
    friction : StribeckFriction, TanhFriction or LuGreFriction, optional
        Friction of the shaft (N m against rad/s).

    Raises
    ------
    ParameterError
        When a parameter is out of range.
    """
    def __init__(self, *, j: float = 0.01, b: float = 0.001, kt: float = 0.05, ke: float = 0.05, r: float = 1.0,
                 la: float = 5e-4, mgl: float = 0.0, load_torque: float = 0.0,
                 friction: _Friction | None = None) -> None: ...
    @property
    def friction(self) -> _Friction | None: ...

class CompanionPlant(Plant):
    """Companion-form plant of order n, eq. (1): x_i' = x_{i+1}, x_n' = sum a_i f_i(x_i) + b u + d.

    Parameters
    ----------
    a : array_like
        The coefficients a_1 .. a_n.
    functions : sequence of str
        The functions f_1 .. f_n: identity, sin, cos, signed_square (x|x|), cube, tanh
        (`function_names`).
    b : float
        The input gain, nonzero.

    Raises
    ------
    ParameterError
        When the lengths differ, a function is unknown or b is 0.
    """
    def __init__(self, *, a: ArrayLike, functions: Sequence[str], b: float) -> None: ...
    @property
    def a(self) -> _Vector: ...
    @property
    def b(self) -> float: ...
    @property
    def functions(self) -> list[str]: ...
    @property
    def order(self) -> int:
        """The order n."""
    @property
    def true_parameters(self) -> _Vector:
        """Theta = [1/b, a_1/b, .., a_n/b], what the Theorem 1 controller estimates."""
    @staticmethod
    def function_names() -> list[str]:
        """The names ``functions`` accepts.

        Returns
        -------
        list of str
            identity, sin, cos, signed_square, cube, tanh.
        """

class Rohrs(Plant):
    """Rohrs' example: a first-order nominal plant with unmodelled second-order dynamics.

    y = k/(s + a) * w0_sq/(s^2 + c1 s + w0_sq) u, realised as y' = -a y + k v + d and
    v'' = w0_sq (u - v) - c1 v'; state [y, v, v'] ([y] without the unmodelled dynamics); the
    design tracks y only (n = 1). Defaults: Rohrs et al. (1985), poles -1 and -15 +- 2j, DC gain 2.

    Parameters
    ----------
    a : float, default 1.0
        The nominal pole, > 0.
    k : float, default 2.0
        The nominal gain, nonzero.
    c1 : float, default 30.0
        The unmodelled dynamics' damping coefficient, > 0.
    w0_sq : float, default 229.0
        Their squared natural frequency, > 0.
    unmodelled : bool, default True
        Whether the unmodelled dynamics are in the plant.

    Raises
    ------
    ParameterError
        When a parameter is out of range.
    """
    def __init__(self, *, a: float = 1.0, k: float = 2.0, c1: float = 30.0, w0_sq: float = 229.0,
                 unmodelled: bool = True) -> None: ...
    @property
    def dc_gain(self) -> float:
        """k / a, the DC gain of the whole plant."""
    @property
    def unmodelled(self) -> bool: ...
    @staticmethod
    def reference(t: ArrayLike) -> _Vector:
        """Rohrs' reference r(t) = 0.3 + 1.85 sin(16.1 t).

        Parameters
        ----------
        t : array_like
            Times (s).

        Returns
        -------
        numpy.ndarray
            r at each time.
        """

class Duffing(Plant):
    """The forced Duffing oscillator x'' + delta x' + alpha x + beta x^3 = gamma cos(omega t) + b u + d.

    State [position, velocity]; the defaults are the two-well oscillator in its chaotic regime,
    bounded because it dissipates.

    Parameters
    ----------
    delta : float, default 0.3
        Damping, >= 0.
    alpha : float, default -1.0
        Linear stiffness.
    beta : float, default 1.0
        Cubic stiffness, >= 0.
    gamma : float, default 0.5
        Forcing amplitude.
    omega : float, default 1.2
        Forcing angular frequency (rad/s), >= 0.
    b : float, default 1.0
        Input gain, nonzero.

    Raises
    ------
    ParameterError
        When a parameter is out of range.
    """
    def __init__(self, *, delta: float = 0.3, alpha: float = ..., beta: float = 1.0, gamma: float = 0.5,
                 omega: float = 1.2, b: float = 1.0) -> None: ...

class VanDerPol(Plant):
    """The Van der Pol oscillator x'' - mu (1 - x^2) x' + x = b u + d, state [position, velocity].

    Unforced, its origin is unstable and a limit cycle of amplitude about 2 attracts every other
    trajectory.

    Parameters
    ----------
    mu : float, default 1.0
        The nonlinear damping, >= 0.
    b : float, default 1.0
        Input gain, nonzero.

    Raises
    ------
    ParameterError
        When a parameter is out of range.
    """
    def __init__(self, *, mu: float = 1.0, b: float = 1.0) -> None: ...

class Maglev(Plant):
    """Magnetic levitation: x'' = g - c u / (m x^2) + d, open-loop unstable.

    x the gap between magnet and ball (m, positive downwards), u the coil current squared (A^2,
    >= 0: keep it so with the actuator's saturation); state [gap, velocity]. The equilibrium at
    gap x0 needs u0 = m g x0^2 / c and is a saddle, eigenvalues +-sqrt(2 g / x0).

    Parameters
    ----------
    m : float, default 0.05
        Ball mass (kg), > 0.
    c : float, default 2.5e-5
        Magnet constant (N m^2 / A^2), > 0.
    g : float, default 9.81
        Gravitational acceleration (m/s^2), >= 0.
    gap_max : float, default 0.05
        The divergence bound on the gap (m), > 0.

    Raises
    ------
    ParameterError
        When a parameter is out of range.
    """
    def __init__(self, *, m: float = 0.05, c: float = 2.5e-5, g: float = 9.81, gap_max: float = 0.05) -> None: ...
    def input_gain(self, x: ArrayLike) -> _Vector:
        """The input gain -c / (m x^2).

        Parameters
        ----------
        x : array_like
            Gaps (m).

        Returns
        -------
        numpy.ndarray
            The gain at each gap.
        """
    def equilibrium_input(self, x0: float) -> float:
        """The input that holds the ball at a gap.

        Parameters
        ----------
        x0 : float
            The gap (m), > 0.

        Returns
        -------
        float
            u0 = m g x0^2 / c (A^2).
        """

class FlexibleJoint(Plant):
    """A single-link flexible-joint arm (Spong) in companion coordinates, fourth order.

    I q1'' + MgL sin q1 + K (q1 - q2) = 0 and J q2'' - K (q1 - q2) = u, written in
    z = [q1, q1', q1'', q1'''] (eq. 1's class): z4' = f(z) + K / (I J) u + d. u the motor
    torque (N m).

    Parameters
    ----------
    i_link : float, default 1.0
        Link inertia I (kg m^2), > 0.
    j_motor : float, default 1.0
        Motor inertia J (kg m^2), > 0.
    mgl : float, default 5.0
        The link's gravity moment MgL (N m), >= 0.
    k : float, default 40.0
        Joint stiffness K (N m/rad), > 0.

    Raises
    ------
    ParameterError
        When a parameter is out of range.
    """
    def __init__(self, *, i_link: float = 1.0, j_motor: float = 1.0, mgl: float = 5.0, k: float = 40.0) -> None: ...
    @property
    def input_gain(self) -> float:
        """K / (I J), the companion form's input gain."""
    def to_physical(self, z: ArrayLike) -> _Vector:
        """The physical state at a companion state.

        Parameters
        ----------
        z : array_like
            [q1, q1', q1'', q1'''].

        Returns
        -------
        numpy.ndarray
            [q1, q1', q2, q2'].
        """
    def to_companion(self, q: ArrayLike) -> _Vector:
        """The companion state at a physical state.

        Parameters
        ----------
        q : array_like
            [q1, q1', q2, q2'].

        Returns
        -------
        numpy.ndarray
            [q1, q1', q1'', q1'''].
        """

class PythonPlant(Plant):
    """A user plant from a Python callable f(t, x, u, d) -> x', with the facts the core's plants
    know of themselves.

    The callable is called once per RK4 stage, so the plant is slower than the core's models, but
    runs in the same loop. With ``advance`` the plant steps itself: the sampled-data loop calls
    ``advance(t, x, u, d, h)`` once per control period (u and d held, d sampled at t, h = Ts) and
    takes its result as the state at t + h instead of integrating ``f`` (a co-simulation unit with
    its own solver); the continuous mode still integrates ``f``. An exception raised by ``f`` or
    ``advance`` during a run leaves `simulate` (and the batch runner) as that exception, with its
    traceback; the run is not recorded as diverged.

    Parameters
    ----------
    f : callable
        ``f(t, x, u, d)`` returning x' as ``dim`` numbers.
    dim : int
        The state dimension, > 0.
    state_names : list of str, optional
        One name per state (default "x1" .. "xn").
    state_units : list of str, optional
        One SI unit per state (default "", unknown).
    input_name : str, default "u"
        The input's name.
    input_unit : str, default ""
        The input's SI unit ("" for unknown).
    tracked : list of int, optional
        The tracked states x_1 .. x_n, at least one (default the first two; the first for
        ``dim`` 1).
    bounds : list of tuple of (int, float), default []
        Divergence bounds (state index, bound > 0).
    wrapped : list of int, default []
        The states that are angles (their tracking error is wrapped into (-pi, pi]).
    advance : callable, optional
        ``advance(t, x, u, d, h)`` returning the state at t + h as ``dim`` numbers (None: the loop
        integrates ``f``).

    Raises
    ------
    ParameterError
        When ``f`` or ``advance`` is not callable, ``dim`` is 0, a name or unit list does not have ``dim``
        entries, or an index is not below ``dim``, ``tracked`` is empty or a bound is not > 0.
    """
    def __init__(self, f: Callable[[float, _Vector, float, float], ArrayLike], *, dim: int,
                 state_names: Sequence[str] | None = None, state_units: Sequence[str] | None = None,
                 input_name: str = ..., input_unit: str = ..., tracked: Sequence[int] | None = None,
                 bounds: Sequence[tuple[int, float]] = ..., wrapped: Sequence[int] = ...,
                 advance: Callable[[float, _Vector, float, float, float], ArrayLike] | None = None) -> None: ...
    @property
    def f(self) -> Callable[[float, _Vector, float, float], ArrayLike]:
        """The callable f(t, x, u, d)."""
    @property
    def advance(self) -> Callable[[float, _Vector, float, float, float], ArrayLike] | None:
        """The callable advance(t, x, u, d, h) that steps the plant over a control period (None: the loop integrates f)."""

# ------------------------------------------------------------------ adaptation

class Modification:
    """A robust modification of the gradient adaptation law (docs/theory.md).

    Build one with its factories (`none`, `ball_projection`, `box_projection`, `sigma`,
    `switching_sigma`, `e_modification`, `dead_zone`) and pass it to an adaptive controller.
    """
    @staticmethod
    def none() -> Modification:
        """The pure gradient law.

        Returns
        -------
        Modification
            No modification.
        """
    @staticmethod
    def ball_projection(*, radius: float) -> Modification:
        """Projection onto the ball ||Theta-hat|| <= radius.

        Parameters
        ----------
        radius : float
            The radius, > 0.

        Returns
        -------
        Modification
            The projection.
        """
    @staticmethod
    def box_projection(*, lower: float | ArrayLike, upper: float | ArrayLike) -> Modification:
        """Projection onto the box lower <= Theta-hat <= upper.

        Parameters
        ----------
        lower, upper : float or array_like
            The bounds: numbers, or one per parameter; lower <= upper.

        Returns
        -------
        Modification
            The projection.
        """
    @staticmethod
    def sigma(*, sigma: float) -> Modification:
        """The sigma-modification Theta-hat' = -Gamma (Psi E1 + sigma Theta-hat).

        Parameters
        ----------
        sigma : float
            The leakage, > 0.

        Returns
        -------
        Modification
            The modification.
        """
    @staticmethod
    def switching_sigma(*, sigma: float, threshold: float) -> Modification:
        """The sigma-modification switched on above ||Theta-hat|| = threshold, full from 2 threshold.

        Parameters
        ----------
        sigma : float
            The full leakage, > 0.
        threshold : float
            Where the leakage starts, > 0.

        Returns
        -------
        Modification
            The modification.
        """
    @staticmethod
    def e_modification(*, nu: float) -> Modification:
        """The e-modification Theta-hat' = -Gamma (Psi E1 + nu |E1| Theta-hat).

        Parameters
        ----------
        nu : float
            The gain, > 0.

        Returns
        -------
        Modification
            The modification.
        """
    @staticmethod
    def dead_zone(*, width: float, tau_f: float = 0.0) -> Modification:
        """No adaptation while |E1| <= width.

        Parameters
        ----------
        width : float
            Half-width of the dead zone on E1, >= 0.
        tau_f : float, default 0.0
            With tau_f > 0 (s) the zone and the update act on E1 low-pass filtered with this time
            constant (sampled-data mode only).

        Returns
        -------
        Modification
            The modification.
        """
    @property
    def kind(self) -> Literal["none", "projection", "box", "sigma", "switching-sigma", "e-modification", "dead-zone"]:
        """The modification's ``type`` as an experiment file gives it."""
    @property
    def settings(self) -> dict[str, Any]:
        """The settings by name (radius; lower, upper; sigma; sigma, threshold; nu; width, tau_f)."""
    def __reduce__(self) -> tuple[Any, ...]: ...
    def __eq__(self, other: object) -> bool: ...

class Estimator:
    """An estimator of the tracking error's derivatives e_2 .. e_n from the measured e_1.

    Position-only measurement (docs/theory.md): an adaptive fuzzy controller given one reads only
    e_1 of its input. Build one with `difference` or `high_gain`; sampled-data mode only.
    """
    @staticmethod
    def difference(*, tau: float) -> Estimator:
        """Filtered backward differences, d_k = (tau d_k-1 + (v_k - v_k-1)) / (tau + Ts).

        Parameters
        ----------
        tau : float
            The low-pass time constant, s, >= 0 (0: the raw difference).

        Returns
        -------
        Estimator
            The estimator.
        """
    @staticmethod
    def high_gain(*, epsilon: float, alpha: ArrayLike | None = None) -> Estimator:
        """A high-gain observer of the chain e_1' = e_2, .., one Euler step per control period.

        Parameters
        ----------
        epsilon : float
            The observer's parameter, s, > 0 and > Ts (every pole at -1/epsilon by default).
        alpha : array_like, optional
            The coefficients of s^n + alpha_1 s^(n-1) + .. + alpha_n, Hurwitz (default the
            binomial coefficients of (s + 1)^n).

        Returns
        -------
        Estimator
            The estimator.
        """
    @property
    def kind(self) -> Literal["difference", "high-gain"]:
        """The estimator's ``type`` as an experiment file gives it."""
    @property
    def settings(self) -> dict[str, Any]:
        """The settings by name (tau; epsilon, alpha)."""
    def __reduce__(self) -> tuple[Any, ...]: ...
    def __eq__(self, other: object) -> bool: ...

# ------------------------------------------------------------------ fuzzy systems

class TriangularPartition:
    """N triangular sets with shoulders (Fig. 5), a partition of unity.

    Parameters
    ----------
    breakpoints : array_like
        The sets' peaks, strictly increasing, at least 2.

    Raises
    ------
    ParameterError
        When the breakpoints are too few, not finite or not increasing.
    """
    def __init__(self, breakpoints: ArrayLike) -> None: ...
    @staticmethod
    def uniform(sets: int, span: float) -> TriangularPartition:
        """``sets`` sets evenly spaced on [-span, span].

        Parameters
        ----------
        sets : int
            The number of sets, >= 2.
        span : float
            Half-width of the range, > 0.

        Returns
        -------
        TriangularPartition
            The partition.
        """
    @property
    def breakpoints(self) -> _Vector:
        """The sets' peaks."""
    @property
    def uniform_cell(self) -> tuple[float, float] | None:
        """(first breakpoint, 1 / spacing) of a uniform partition, with which a cell is located in one multiply; None for a partition on given breakpoints."""
    def membership(self, j: int, x: ArrayLike) -> _Vector:
        """Membership of one set at each x.

        Parameters
        ----------
        j : int
            The set's index.
        x : array_like
            The inputs.

        Returns
        -------
        numpy.ndarray
            mu_j(x), in [0, 1].
        """
    def __len__(self) -> int: ...
    def __reduce__(self) -> tuple[Any, ...]: ...
    def __eq__(self, other: object) -> bool: ...

class GridFls:
    """Zero-order fuzzy system on a grid of triangular partitions, eq. (11)-(13).

    Rules are numbered in C order of the set indices (input 0 slowest).

    Parameters
    ----------
    partitions : sequence of TriangularPartition
        One partition per input.
    tnorm : str, default "product"
        The conjunction: "product" or "minimum".

    Raises
    ------
    ParameterError
        When there is no partition or the t-norm is unknown.
    """
    def __init__(self, partitions: Sequence[TriangularPartition], tnorm: str = "product") -> None: ...
    @property
    def n_inputs(self) -> int:
        """The number of inputs."""
    @property
    def n_rules(self) -> int:
        """The number of rules, the product of the partitions' sizes."""
    @property
    def tnorm(self) -> str:
        """The conjunction, "product" or "minimum"."""
    @property
    def partitions(self) -> list[TriangularPartition]:
        """The partitions, one per input."""
    def regressor(self, x: ArrayLike) -> _Vector | _Matrix:
        """The regressor Psi-hat (eq. 13): the normalised firing strengths.

        Parameters
        ----------
        x : array_like
            One input (length `n_inputs`) or one per row (n, n_inputs).

        Returns
        -------
        numpy.ndarray
            (n_rules,) or (n, n_rules).
        """
    def evaluate(self, x: ArrayLike, theta: ArrayLike) -> _Vector:
        """The output Psi-hat^T theta (eq. 12) at each row of X, in parallel with the GIL released.

        Parameters
        ----------
        x : array_like
            (n, n_inputs) inputs (a 1-D input is one row).
        theta : array_like
            One consequent per rule.

        Returns
        -------
        numpy.ndarray
            (n,) outputs.
        """
    def __reduce__(self) -> tuple[Any, ...]: ...
    def __eq__(self, other: object) -> bool: ...

class Variable:
    """A variable of a fuzzy system: name, range and term names.

    Parameters
    ----------
    name : str
        The variable's name.
    range : tuple of (float, float)
        Its range [min, max].
    terms : sequence of str
        Its terms' names.
    """
    def __init__(self, name: str, range: tuple[float, float], terms: Sequence[str]) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def range(self) -> tuple[float, float]: ...
    @property
    def terms(self) -> list[str]: ...
    def __reduce__(self) -> tuple[Any, ...]: ...
    def __eq__(self, other: object) -> bool: ...

class FuzzySystem:
    """A general fuzzy inference system (Mamdani, Larsen, Takagi-Sugeno, Tsukamoto, hybrid) with fuzzylite's semantics.

    Read one with `adaptfuzz.io.read_fis` or `adaptfuzz.io.read_fll`.

    Parameters
    ----------
    spec : dict
        The specification: name, inputs, outputs (with their terms), rule blocks (see `spec`).

    Raises
    ------
    ParameterError
        When the specification is invalid (an unknown term kind, a rule naming an unknown term).
    """
    def __init__(self, spec: dict[str, Any]) -> None: ...
    def spec(self) -> dict[str, Any]:
        """The specification dict this system was built from.

        Returns
        -------
        dict
            Name, inputs, outputs and rule blocks; ``FuzzySystem(system.spec())`` equals ``system``.
        """
    @property
    def name(self) -> str: ...
    @property
    def kind(self) -> Literal["Mamdani", "Larsen", "TakagiSugeno", "Tsukamoto", "Hybrid", "Unknown"]:
        """"Mamdani", "Larsen", "TakagiSugeno", "Tsukamoto", "Hybrid" or "Unknown"."""
    @property
    def inputs(self) -> list[Variable]:
        """The input variables."""
    @property
    def outputs(self) -> list[Variable]:
        """The output variables."""
    @property
    def n_rules(self) -> int:
        """The number of rules over all rule blocks."""
    @property
    def rules(self) -> list[str]:
        """The rule texts, in the order of `firing`."""
    def evaluate(self, x: ArrayLike, detail: bool = False) -> Any:
        """The outputs at X, in parallel with the GIL released; with `detail`, how they came about.

        Parameters
        ----------
        x : array_like
            (n, inputs); a 1-D X of length inputs is one row.
        detail : bool
            Return the inference detail of every row instead of the outputs alone (rows in order,
            one thread).

        Returns
        -------
        numpy.ndarray or dict
            (n, outputs), or (outputs,) for one row. With `detail`, a dict whose arrays all have a
            leading row axis n (n = 1 for a 1-D X): ``y`` (n, outputs); ``inputs``, ``outputs``,
            ``rules`` (names and rule texts); ``membership`` {input: (n, terms)}, each term's degree
            at the input; ``activation`` (n, rules), weight x antecedent degree; ``firing``
            (n, rules), the degree each rule fired with after the firing threshold and its block's
            activation method (0: it did not fire); ``term_degree`` {output: (n, terms)}, each
            output term's aggregated activation; ``term_value`` {output: (n, terms)}, the value z of
            a weighted output's activated terms (NaN otherwise); ``grid`` {output: (samples,)}, for
            outputs whose defuzzifier samples a set, the abscissae it samples; ``aggregated``
            {output: (n, samples)}, the aggregated set on that grid (0 when no rule fired);
            ``fell_back`` (n, outputs) bool, no rule activated the output so that it took its
            no-rule-fired value.
        """
    def rule_terms(self) -> list[tuple[list[tuple[str, str | None]], list[tuple[str, str]]]]:
        """The terms each rule reads and writes.

        Returns
        -------
        list of tuple
            Per rule (order of `rules`): the (variable, term) of each antecedent proposition (term
            None for ``any``) and the (output, term) of each consequent.
        """
    def firing(self, x: Sequence[float]) -> _Vector:
        """The firing strength (weight x antecedent) of each rule at one input.

        Strengths below a rule block's activation threshold are 0 (before any activation method other
        than General).

        Parameters
        ----------
        x : sequence of float
            One input, length inputs.

        Returns
        -------
        numpy.ndarray
            One strength per rule, in the order of `rules`.
        """
    def evaluate_counting(self, x: ArrayLike) -> tuple[_Vector | _Matrix, list[int]]:
        """The outputs at X as `evaluate` gives them, with how often no rule fired.

        Parameters
        ----------
        x : array_like
            (n, inputs); a 1-D X of length inputs is one row.

        Returns
        -------
        y : numpy.ndarray
            The outputs, as `evaluate` returns them.
        counts : list of int
            Per output, the number of rows in which no rule activated it (it took its
            no-rule-fired value).
        """
    @property
    def no_rule_fired(self) -> list[str]:
        """Per output, what it gives when no rule activates it: "midpoint", "nan", "previous" or the default value as text."""
    def with_no_rule_fired(self, policy: str | float, output: str | None = None) -> FuzzySystem:
        """A copy whose outputs take ``policy`` when no rule activates them.

        Parameters
        ----------
        policy : str or float
            "midpoint", "nan", "previous" or a number (the default value).
        output : str, optional
            Only the output of this name (default every output).

        Returns
        -------
        FuzzySystem
            The copy.
        """
    def membership(self, variable: str, term: str, x: ArrayLike) -> _Vector:
        """Membership of one term of one variable at each x (for plots).

        Parameters
        ----------
        variable : str
            The variable's name.
        term : str
            The term's name.
        x : array_like
            The values.

        Returns
        -------
        numpy.ndarray
            mu(x).
        """
    def to_grid(self) -> tuple[GridFls, _Vector]:
        """The equivalent grid system and its consequents.

        For a complete grid of rules with constant consequents on triangular partitions.

        Returns
        -------
        fls : GridFls
            The grid system.
        theta : numpy.ndarray
            Its consequents Theta-hat.

        Raises
        ------
        ParameterError
            When the system is not such a grid.
        """
    def rule_constants(self) -> _Vector:
        """The constant consequent of each rule (Theta-hat(0) of the adaptive version).

        Returns
        -------
        numpy.ndarray
            One value per rule.
        """
    def reset(self) -> None:
        """Forget the state of lock-previous outputs."""
    def __reduce__(self) -> tuple[Any, ...]: ...
    def __eq__(self, other: object) -> bool: ...

def table_rules(table: str, output: str) -> list[str]:
    """Rule texts of a 2-input grid from a table like the paper's Table 1.

    Parameters
    ----------
    table : str
        A header ``row_variable\\column_variable T1 T2 ...``, then one line per row term.
    output : str
        The output variable's name.

    Returns
    -------
    list of str
        One rule text per cell.
    """

def defuzz(x: ArrayLike, mfx: ArrayLike, mode: str) -> float:
    """scikit-fuzzy's defuzz of a sampled set.

    Parameters
    ----------
    x : array_like
        The sample abscissae, sorted.
    mfx : array_like
        The set's degree at each x (finite, >= 0).
    mode : {"centroid", "bisector", "mom", "som", "lom"}
        Centroid or bisector of the set linear between samples; mean, least or greatest x of the
        samples at the maximum.

    Returns
    -------
    float
        The crisp value.

    Raises
    ------
    ParameterError
        When the lengths differ, x is unsorted, mode is unknown or the set is 0 everywhere.
    """

def dcentroid(x: ArrayLike, mfx: ArrayLike, x0: float) -> float:
    """scikit-fuzzy's dcentroid: the centroid of a sampled set computed about ``x0``.

    Parameters
    ----------
    x : array_like
        The sample abscissae, sorted.
    mfx : array_like
        The set's degree at each x.
    x0 : float
        The point the moments are taken about.

    Returns
    -------
    float
        x0 + the centroid of the set shifted by -x0.

    Raises
    ------
    ParameterError
        As `defuzz`.
    """

def lambda_cut(mfx: ArrayLike, level: float) -> NDArray[np.float64]:
    """scikit-fuzzy's lambda_cut of a sampled set.

    Parameters
    ----------
    mfx : array_like
        The degrees.
    level : float
        The cut.

    Returns
    -------
    ndarray
        1 where mfx > level (mfx >= level for a level of 1), else 0.
    """

def lambda_cut_boundaries(x: ArrayLike, mfx: ArrayLike, level: float) -> NDArray[np.float64]:
    """Where a sampled set, linear between samples, crosses its lambda-cut.

    Parameters
    ----------
    x : array_like
        The sample abscissae, sorted.
    mfx : array_like
        The degrees.
    level : float
        The cut.

    Returns
    -------
    ndarray
        The crossing abscissae, sorted.

    Raises
    ------
    ParameterError
        When the lengths differ or x is unsorted.
    """

# ------------------------------------------------------------------ controllers

class Controller:
    """Base class of every controller.

    The object keeps its own state (Theta-hat, and what later steps depend on beyond it: a
    filtered dead zone's low-pass E1, a swing-up's phase); `simulate` works on a copy, so one
    controller can seed many runs. A controller pickles as its constructor and arguments plus
    that state, so that a copy steps exactly as the original would, and compares equal by those.
    """
    @property
    def theta(self) -> _Vector:
        """The current Theta-hat (empty for a controller without parameters)."""
    @property
    def e1(self) -> float:
        """E1 = B^T P E at the last step (0 for a controller without one)."""
    @property
    def arguments(self) -> dict[str, Any]:
        """The constructor's keyword arguments (a copy)."""
    def step(self, e: ArrayLike, *, ts: float, t: float = 0.0, y: ArrayLike | None = None,
             reference: ArrayLike | None = None) -> float:
        """One sampled-data control step (Algorithm 1, steps 3-6).

        Returns u and advances Theta-hat by Ts times the adaptation law: what a user's own loop calls
        once per control period.

        Parameters
        ----------
        e : array_like
            The tracking error e = x - x* of the tracked states.
        ts : float
            The control period Ts, s.
        t : float, default 0.0
            Time, s.
        y : array_like, optional
            The measured plant state (the controllers on the state need it).
        reference : array_like, optional
            x* and its derivatives [x*, x*', ..., x*^(n)] (the model-based controllers need them).

        Returns
        -------
        float
            The control input u.
        """
    def reset(self) -> None:
        """Back to Theta-hat(0) (and the controller's other states to their start)."""
    def __reduce__(self) -> tuple[Any, ...]: ...
    def __setstate__(self, state: dict[str, Any]) -> None: ...
    def __eq__(self, other: object) -> bool: ...

class AdaptiveFuzzyController(Controller):
    """The paper's adaptive fuzzy controller.

    u = Psi-hat^T Theta-hat (eq. 14), Theta-hat' = -Gamma Psi-hat E1 (eq. 16), E1 = B^T P E,
    B = [0 .. 0 b_hat]^T.

    Parameters
    ----------
    fls : GridFls
        The fuzzy system on the tracking errors (one input per tracked state).
    p : array_like
        (n, n) P of eq. (8), symmetric positive definite (`adaptfuzz.design.lyapunov_p`).
    b_hat : float
        Estimate of the input gain, > 0.
    gamma : float or array_like
        The adaptation gain Gamma: a scalar, or one per rule (diagonal), > 0.
    theta0 : array_like
        Theta-hat(0), one value per rule.
    modification : Modification, optional
        A robust modification of the law (none by default).
    estimator : Estimator, optional
        Position-only measurement: e_2 .. e_n estimated from e_1 inside the controller, whose
        steps then read only e_1 (none by default: the error as given).

    Raises
    ------
    ParameterError
        When a shape or value is invalid (b_hat <= 0, P not n x n, an estimator for one input).
    """
    def __init__(self, *, fls: GridFls, p: ArrayLike, b_hat: float, gamma: float | ArrayLike, theta0: ArrayLike,
                 modification: Modification | None = None, estimator: Estimator | None = None) -> None: ...
    @property
    def fls(self) -> GridFls: ...
    @property
    def p(self) -> _Matrix: ...
    @property
    def b_hat(self) -> float: ...
    @property
    def gamma(self) -> _Vector:
        """The adaptation gain, one value per rule."""
    @property
    def theta0(self) -> _Vector:
        """Theta-hat(0), as constructed."""
    @property
    def modification(self) -> Modification:
        """The adaptation law's modification as validated (a box expanded to one bound per rule)."""
    @property
    def estimator(self) -> Estimator | None:
        """The estimator of e_2 .. e_n from e_1 (None: the controller takes the full error)."""
    @property
    def estimator_gains(self) -> _Vector:
        """The high-gain observer's gains alpha_i / epsilon^i as the core computed them (empty otherwise)."""
    def to_nlsys(self, ts: float) -> Any:
        """This controller as a discrete-time python-control `NonlinearIOSystem`.

        Parameters
        ----------
        ts : float
            The control period, s.

        Returns
        -------
        control.NonlinearIOSystem
            States Theta-hat (and any internal state), inputs the tracking error, output u; safe to
            call several times per step (`adaptfuzz.interop.control.controller_system`).
        """

class RegressorAdaptiveController(Controller):
    """The Theorem 1 controller: u = Psi^T Theta-hat.

    Psi = [x*^(n) - k.e, -f_1(x_1), .., -f_n(x_n)], Theta-hat estimating [1/b, a_1/b, .., a_n/b],
    Theta-hat' = -Gamma Psi E1 (eq. 7), E1 = b_hat P[n-1, :] E.

    Parameters
    ----------
    functions : sequence of str
        f_1 .. f_n, as for `CompanionPlant`.
    gains : array_like
        k = [k_1 .. k_n] of the error dynamics.
    p : array_like
        (n, n) P of eq. (8).
    b_hat : float
        Carries the known sign of b (its magnitude scales E1), nonzero.
    gamma : float or array_like
        The adaptation gain: a scalar or one per parameter, > 0.
    theta0 : array_like
        Theta-hat(0), n + 1 values.
    modification : Modification, optional
        A robust modification of the law.
    true_parameters : array_like, optional
        The true [1/b, a_1/b, ..], for the Lyapunov monitor of eq. (9).

    Raises
    ------
    ParameterError
        When a shape or value is invalid.
    """
    def __init__(self, *, functions: Sequence[str], gains: ArrayLike, p: ArrayLike, b_hat: float,
                 gamma: float | ArrayLike, theta0: ArrayLike, modification: Modification | None = None,
                 true_parameters: ArrayLike | None = None) -> None: ...
    @property
    def functions(self) -> list[str]: ...
    @property
    def gains(self) -> _Vector: ...
    @property
    def p(self) -> _Matrix: ...
    @property
    def b_hat(self) -> float: ...
    @property
    def gamma(self) -> _Vector:
        """The adaptation gain, one value per parameter."""
    @property
    def theta0(self) -> _Vector:
        """Theta-hat(0), as constructed."""
    @property
    def true_parameters(self) -> _Vector | None: ...
    @property
    def modification(self) -> Modification:
        """The adaptation law's modification as validated."""
    def to_nlsys(self, ts: float) -> Any:
        """This controller as a discrete-time python-control `NonlinearIOSystem`.

        Parameters
        ----------
        ts : float
            The control period, s.

        Returns
        -------
        control.NonlinearIOSystem
            States Theta-hat (and any internal state), inputs the tracking error, output u; safe to
            call several times per step (`adaptfuzz.interop.control.controller_system`).
        """

class AdaptiveGeneralController(Controller):
    """Any constant-consequent FuzzySystem made adaptive.

    Its rule consequents are Theta-hat, the regressor its normalised firing strengths, the law
    eq. (16) Theta-hat' = -Gamma Psi-hat E1.

    Parameters
    ----------
    system : FuzzySystem
        A system whose inputs are the tracking errors and whose rules have constant consequents.
    p : array_like
        (n, n) P of eq. (8).
    b_hat : float
        Estimate of the input gain, > 0.
    gamma : float or array_like
        The adaptation gain: a scalar or one per rule, > 0.
    theta0 : array_like, optional
        Theta-hat(0); None for the system's rule constants.
    modification : Modification, optional
        A robust modification of the law.
    estimator : Estimator, optional
        Position-only measurement: e_2 .. e_n estimated from e_1 inside the controller.

    Raises
    ------
    ParameterError
        When the system is not of that form or a value is invalid.
    """
    def __init__(self, *, system: FuzzySystem, p: ArrayLike, b_hat: float, gamma: float | ArrayLike,
                 theta0: ArrayLike | None = None, modification: Modification | None = None,
                 estimator: Estimator | None = None) -> None: ...
    @property
    def b_hat(self) -> float: ...
    @property
    def estimator(self) -> Estimator | None:
        """The estimator of e_2 .. e_n from e_1 (None: the controller takes the full error)."""
    def to_nlsys(self, ts: float) -> Any:
        """This controller as a discrete-time python-control `NonlinearIOSystem`.

        Parameters
        ----------
        ts : float
            The control period, s, > 0.

        Returns
        -------
        control.NonlinearIOSystem
            Inputs ``e[0]..e[n-1]`` (one per input of the fuzzy system), output ``u``, states
            Theta-hat (``sys.x0`` the current one); safe to call several times per step
            (`adaptfuzz.interop.control.controller_system`, which names what is refused).
        """

class Pid(Controller):
    """PID with back-calculation anti-windup: u = sat(-(kp e1 + I + kd e2)), I' = ki e1 + (v - sat v)/tt.

    Parameters
    ----------
    kp : float
        Proportional gain.
    ki : float, default 0.0
        Integral gain.
    kd : float, default 0.0
        Derivative gain (on e2, the error's rate).
    u_max : float, default inf
        The saturation of the output.
    tt : float, default 0.1
        Anti-windup time constant, s, > 0.
    """
    def __init__(self, *, kp: float, ki: float = 0.0, kd: float = 0.0, u_max: float = ..., tt: float = 0.1) -> None: ...

class Lqr(Controller):
    """Linear state feedback u = -K s + u0 + F r.

    s is the tracking error e (no setpoint) or the measured state minus the setpoint; the states of
    ``angles`` are wrapped into (-pi, pi]. r = [x*, x*', ..., x*^(n)]. The gains come from the design
    code (`adaptfuzz.design.lqr` on a linearisation).

    Parameters
    ----------
    gains : array_like
        K.
    setpoint : array_like, optional
        One value per plant state; without it the law acts on the tracking error.
    angles : sequence of int, optional
        State indices wrapped after the subtraction.
    u0 : float, default 0.0
        Constant input offset.
    feedforward : array_like, optional
        F on the reference and its derivatives (none by default).
    """
    def __init__(self, *, gains: ArrayLike, setpoint: ArrayLike | None = None, angles: Sequence[int] | None = None,
                 u0: float = 0.0, feedforward: ArrayLike | None = None) -> None: ...
    @property
    def gains(self) -> _Vector: ...

class SlidingMode(Controller):
    """Sliding mode with a boundary layer.

    s = e_n + sum lambda_i e_i, u = (x*^(n) - sum lambda_i e_{i+1}) / b_hat - sign(b_hat) k sat(s / phi).

    Parameters
    ----------
    lambda_ : float or array_like
        The surface's coefficients lambda_1 .. lambda_{n-1} (``lambda`` in an experiment file).
    k : float
        Switching gain, > 0.
    phi : float
        Boundary-layer width, > 0.
    b_hat : float, default 1.0
        Estimate of the input gain, nonzero, of the sign of b (negative when the input pushes
        x_n' the other way); the switching term's sign follows it.
    """
    def __init__(self, *, lambda_: float | ArrayLike, k: float, phi: float, b_hat: float = 1.0) -> None: ...

class FeedbackLinearization(Controller):
    """Feedback linearisation with a model plant: u = (v - f(y)) / b(y), v = x*^(n) - k.e.

    f and b are read off ``model`` at state index ``state`` (x_n).

    Parameters
    ----------
    model : Plant
        The design model (a nominal plant).
    gains : array_like
        k = [k_1 .. k_n].
    state : int, default 1
        The index of x_n in the model's state.
    b_min : float, default 1e-6
        The smallest |b(y)| divided by.
    """
    def __init__(self, *, model: Plant, gains: ArrayLike, state: int = 1, b_min: float = 1e-6) -> None: ...

class WangController(Controller):
    """Wang's (1994) direct adaptive fuzzy controller with supervisory control and projection.

    u = xi(x)^T Theta-hat + u_s: Gaussian sets on the measured states (or the errors with
    ``on_error``), Theta-hat' = -gamma E1 xi(x) projected onto ||Theta-hat|| <= radius, and the
    supervisory term acting only when e^T P e / 2 > v_bar.

    Parameters
    ----------
    centres : sequence of sequence of float
        The set centres on each input.
    widths : array_like
        The common width of the sets of each input.
    p : array_like
        (n, n) P for the error dynamics with ``gains``.
    gains : array_like
        k = [k_1 .. k_n].
    gamma : float
        The adaptation gain, > 0.
    radius : float
        The projection radius, > 0.
    f_upper : float
        A bound f_upper >= |f(x)| of the plant.
    b_lower : float
        A bound 0 < b_lower <= b(x) of the plant.
    v_bar : float
        The level of V_e above which the supervisory control acts.
    theta0 : array_like
        Theta-hat(0), one value per rule (C order of the set indices).
    on_error : bool, default False
        Take the tracking errors as inputs instead of the measured states.
    """
    def __init__(self, *, centres: Sequence[Sequence[float]], widths: ArrayLike, p: ArrayLike, gains: ArrayLike,
                 gamma: float, radius: float, f_upper: float, b_lower: float, v_bar: float, theta0: ArrayLike,
                 on_error: bool = False) -> None: ...
    @property
    def n_rules(self) -> int:
        """The number of rules, the product of the numbers of centres."""

class Hybrid(Controller):
    """The paper's adaptive FLS plus a fixed linear law: u = Psi-hat^T Theta-hat + u_lin.

    Theta-hat, E1 and the Lyapunov monitor are the adaptive part's.

    Parameters
    ----------
    adaptive : AdaptiveFuzzyController
        The adaptive part.
    linear : Lqr
        The linear law (a PD on the error, or a state feedback).
    """
    def __init__(self, *, adaptive: AdaptiveFuzzyController, linear: Lqr) -> None: ...

class SwingUp(Controller):
    """Energy-based swing-up of the cart-pole (Astrom & Furuta), then balance.

    It hands over to ``balance`` when |wrapped angle| < switch_angle and takes over again when it
    exceeds release_angle; the loop must track the angle and its rate with a zero reference.

    Parameters
    ----------
    model : CartPole
        The nominal cart-pole, inverted to get the force.
    balance : Controller
        The balancing controller.
    k_energy : float, default 30.0
        Energy gain.
    a_max : float, default 6.0
        Bound on the cart acceleration asked for, m/s^2.
    kx, kv : float, default 3.0
        Cart-centring gains on position and velocity.
    switch_angle : float, default 0.5
        Hand over below this wrapped angle, rad.
    release_angle : float, default 0.8
        Swing again above this one, rad (>= switch_angle).
    """
    def __init__(self, *, model: CartPole, balance: Controller, k_energy: float = 30.0, a_max: float = 6.0,
                 kx: float = 3.0, kv: float = 3.0, switch_angle: float = 0.5, release_angle: float = 0.8) -> None: ...

# ------------------------------------------------------------------ simulation

class Mrac(Controller):
    """Model reference adaptive control: state feedback u = K_x . x + K_r r, the Lyapunov rule.

    The reference model is the loop's reference, x*_n' = -k . x* + r; Theta-hat = [K_x, K_r],
    Theta-hat' = -Gamma [x, r] E1, E1 = b_sign p_n . e, with sigma-modification and the
    projection onto ||Theta-hat|| <= radius.

    Parameters
    ----------
    gains : array_like
        k = [k_1 .. k_n] of the reference model.
    p : array_like
        (n, n) P solving A^T P + P A = -Q for the gains.
    gamma : float or array_like
        The adaptation rate, one or n + 1.
    theta0 : array_like
        [K_x(0), K_r(0)], n + 1 values.
    b_sign : float, default 1.0
        The sign of the input gain, 1 or -1.
    sigma : float, default 0.0
        The leakage, >= 0 (0: none).
    radius : float, default inf
        The projection radius, > 0 (inf: none).
    """
    def __init__(self, *, gains: ArrayLike, p: ArrayLike, gamma: float | ArrayLike, theta0: ArrayLike,
                 b_sign: float = 1.0, sigma: float = 0.0, radius: float = ...) -> None: ...
    @staticmethod
    def ideal_gains(gains: ArrayLike, a: ArrayLike, b: float) -> list[float]:
        """The gains that match the reference model for x_n' = a . x + b u.

        Parameters
        ----------
        gains : array_like
            k of the reference model.
        a : array_like
            The plant's coefficients a_1 .. a_n.
        b : float
            The plant's input gain.

        Returns
        -------
        list of float
            [-(k + a) / b, 1 / b].
        """

class L1Controller(Controller):
    """L1 adaptive control (Hovakimyan & Cao): state predictor, projection, low-pass filtered control.

    For x_n' = -k . x + omega u + theta . x + sigma: the predictor x-hat_n' = -k . x-hat + eta-hat,
    eta-hat = omega-hat u + theta-hat . x + sigma-hat, Theta-hat = [theta, sigma, omega] adapted on
    the prediction error within its bounds, and u' = -bandwidth (eta-hat - r). Sampled-data mode
    only.

    Parameters
    ----------
    gains : array_like
        k of the reference model (the predictor's dynamics).
    p : array_like
        (n, n) P solving A^T P + P A = -Q for the gains.
    gamma : float or array_like
        The adaptation rate, one or n + 2.
    theta0 : array_like
        [theta(0), sigma(0), omega(0)], n + 2 values within the bounds.
    theta_bound : float
        |theta_i| <= theta_bound, > 0.
    sigma_bound : float
        |sigma| <= sigma_bound, > 0.
    omega_bounds : tuple of float
        0 < lower <= omega <= upper.
    bandwidth : float
        The filter's gain K (1/s), > 0: C(s) = omega K / (s + omega K).
    """
    def __init__(self, *, gains: ArrayLike, p: ArrayLike, gamma: float | ArrayLike, theta0: ArrayLike,
                 theta_bound: float, sigma_bound: float, omega_bounds: tuple[float, float], bandwidth: float) -> None: ...

class RbfNetworkController(Controller):
    """Gaussian RBF network adaptive control (Sanner & Slotine): u = h-hat v + w-hat . phi(x) - k_d E1.

    phi: unnormalised Gaussians on a lattice over the tracked states, v = x*_n' - k . e;
    Theta-hat = [h-hat, w-hat], Theta-hat' = -Gamma [v, phi(x)] E1.

    Parameters
    ----------
    centres : sequence of sequence of float
        The lattice's centres on each tracked state.
    widths : array_like
        The Gaussians' width on each tracked state.
    gains : array_like
        k of the error dynamics.
    p : array_like
        (n, n) P solving A^T P + P A = -Q for the gains.
    gamma : float or array_like
        The adaptation rate, one or 1 + nodes.
    theta0 : array_like
        [h-hat(0), w-hat(0)], 1 + nodes values.
    b_sign : float, default 1.0
        The sign of the input gain, 1 or -1.
    k_d : float, default 0.0
        The damping gain on E1, >= 0.
    modification : Modification, optional
        A robust modification of the law.
    """
    def __init__(self, *, centres: Sequence[Sequence[float]], widths: ArrayLike, gains: ArrayLike, p: ArrayLike,
                 gamma: float | ArrayLike, theta0: ArrayLike, b_sign: float = 1.0, k_d: float = 0.0,
                 modification: Modification | None = None) -> None: ...
    @property
    def nodes(self) -> int:
        """The number of Gaussian nodes."""

class WangIndirectController(Controller):
    """Wang's indirect adaptive fuzzy controller: u = (v - f-hat(x)) / g-hat(x).

    f-hat = theta_f . xi(x) and g-hat = theta_g . xi(x) on the tracked states, theta_f' = gamma_f E1
    xi, theta_g' = gamma_g E1 xi u, E1 = p_n . e, projected onto |theta_f| <= f_bound and theta_g in
    g_bounds.

    Parameters
    ----------
    centres : sequence of sequence of float
        The fuzzy sets' centres on each tracked state.
    widths : array_like
        Their width on each tracked state.
    gains : array_like
        k of the error dynamics.
    p : array_like
        (n, n) P solving A^T P + P A = -Q for the gains.
    gamma_f : float
        The rate of theta_f, > 0.
    gamma_g : float
        The rate of theta_g, > 0.
    f_bound : float
        |theta_f| <= f_bound, > 0.
    g_bounds : tuple of float
        lower <= theta_g <= upper, of one sign.
    theta0 : array_like
        [theta_f(0), theta_g(0)], two values per rule.
    """
    def __init__(self, *, centres: Sequence[Sequence[float]], widths: ArrayLike, gains: ArrayLike, p: ArrayLike,
                 gamma_f: float, gamma_g: float, f_bound: float, g_bounds: tuple[float, float],
                 theta0: ArrayLike) -> None: ...
    @property
    def n_rules(self) -> int:
        """The number of rules of each fuzzy system."""

class ObserverFuzzyController(Controller):
    """Output-feedback adaptive fuzzy control with an observer of the error (e_1 measured only).

    e-hat' = A_0 e-hat + B (b0 u - x*_n') + L (e_1 - e-hat_1); u = theta . xi(e-hat),
    Theta-hat' = -Gamma xi E1-hat, E1-hat = b_hat p_n . e-hat. Sampled-data mode only.

    Parameters
    ----------
    centres : sequence of sequence of float
        The fuzzy sets' centres on each estimated error.
    widths : array_like
        Their width on each input.
    p : array_like
        (n, n) P, symmetric positive definite.
    gamma : float or array_like
        The adaptation rate, one or one per rule.
    theta0 : array_like
        Theta-hat(0), one value per rule.
    observer_gains : array_like
        L, n positive values (s^n + L_1 s^(n-1) + .. + L_n Hurwitz).
    b_hat : float, default 1.0
        Nonzero, of the sign of b.
    b0 : float, default 0.0
        The observer's nominal input gain.
    substeps : int, default 10
        The observer's Euler steps per control period, >= 1.
    """
    def __init__(self, *, centres: Sequence[Sequence[float]], widths: ArrayLike, p: ArrayLike,
                 gamma: float | ArrayLike, theta0: ArrayLike, observer_gains: ArrayLike, b_hat: float = 1.0,
                 b0: float = 0.0, substeps: int = 10) -> None: ...
    @property
    def n_rules(self) -> int:
        """The number of rules."""

class Signal:
    """A signal of time with analytic derivatives (references and disturbances).

    Build one with `constant`, `sine`, `step` or `sum` (or add two with ``+``).
    """
    @staticmethod
    def constant(value: float) -> Signal:
        """A constant signal.

        Parameters
        ----------
        value : float
            Its value.

        Returns
        -------
        Signal
            The signal.
        """
    @staticmethod
    def sine(*, amplitude: float, omega: float = 1.0, phase: float = 0.0, offset: float = 0.0) -> Signal:
        """offset + amplitude sin(omega t + phase).

        Parameters
        ----------
        amplitude : float
            Amplitude.
        omega : float, default 1.0
            Angular frequency, rad/s.
        phase : float, default 0.0
            Phase, rad.
        offset : float, default 0.0
            Offset.

        Returns
        -------
        Signal
            The signal.
        """
    @staticmethod
    def step(*, time: float, after: float, before: float = 0.0) -> Signal:
        """``before`` until ``time``, then ``after``.

        Parameters
        ----------
        time : float
            The step's time, s.
        after : float
            The value from then on.
        before : float, default 0.0
            The value before.

        Returns
        -------
        Signal
            The signal.
        """
    @staticmethod
    def sum(parts: Sequence[Signal]) -> Signal:
        """The sum of several signals.

        Parameters
        ----------
        parts : sequence of Signal
            The signals added.

        Returns
        -------
        Signal
            The sum.
        """
    def value(self, t: float | ArrayLike) -> _Vector:
        """The values at given times.

        Parameters
        ----------
        t : float or array_like
            Times, s.

        Returns
        -------
        numpy.ndarray
            The values.
        """
    def derivative(self, t: float | ArrayLike, order: int) -> _Vector:
        """A derivative at given times.

        Parameters
        ----------
        t : float or array_like
            Times, s.
        order : int
            The order of the derivative (0 is the value).

        Returns
        -------
        numpy.ndarray
            The derivative's values.
        """
    def __add__(self, other: Signal) -> Signal: ...
    def __reduce__(self) -> tuple[Any, ...]: ...
    def __eq__(self, other: object) -> bool: ...

class Settings:
    """Timing, tracked states and divergence bounds of a run.

    Parameters
    ----------
    ts : float
        The control period Ts, s, > 0.
    t_end : float
        The run's length, s, > 0.
    tracked : sequence of int
        The plant states the controller tracks (x_1 .. x_n of the error).
    substeps : int, default 1
        RK4 steps per control period (h = Ts / substeps).
    bounds : sequence of tuple of (int, float), optional
        (state index, bound): the run diverges when |x_i| exceeds its bound.
    mode : {"sampled", "continuous"}, default "sampled"
        Sampled data (the controller steps at Ts and holds u) or continuous (the controller and its
        adaptation are evaluated at every RK4 stage).
    theta_every : int, default 1
        Log Theta-hat every this many control periods.
    wrap : sequence of int, optional
        Positions in ``tracked`` whose error is an angle, wrapped into (-pi, pi].
    log_every : int, default 1
        Log the run every this many control periods, >= 1 (1 logs every period; the last instant
        is always logged); thins the logs of a long run.

    Raises
    ------
    ParameterError
        When a value is out of range.
    """
    def __init__(self, *, ts: float, t_end: float, tracked: Sequence[int], substeps: int = 1,
                 bounds: Sequence[tuple[int, float]] | None = None, mode: Literal["sampled", "continuous"] = "sampled",
                 theta_every: int = 1, wrap: Sequence[int] | None = None, log_every: int = 1) -> None: ...
    @property
    def ts(self) -> float: ...
    @property
    def t_end(self) -> float: ...
    @property
    def substeps(self) -> int: ...
    @property
    def tracked(self) -> list[int]: ...
    @property
    def bounds(self) -> list[tuple[int, float]]: ...
    @property
    def mode(self) -> Literal["sampled", "continuous"]: ...
    @property
    def wrap(self) -> list[int]:
        """Tracked positions whose error is an angle wrapped into (-pi, pi]."""
    @property
    def theta_every(self) -> int: ...
    @property
    def log_every(self) -> int:
        """Log every this many control periods (1 logs every period; the last instant is always logged)."""
    @property
    def n_steps(self) -> int:
        """The number of control periods of a run, t_end / ts."""
    @property
    def log_rows(self) -> int:
        """The rows the logs of a run hold (every `log_every`-th instant and the last)."""
    def log_bytes(self, nx: int, n_theta: int, n_psi: int = 0) -> int:
        """The bytes the logs of a run take, to size it before it starts.

        Parameters
        ----------
        nx : int
            The plant's state dimension.
        n_theta : int
            The controller's number of adapted parameters.
        n_psi : int, default 0
            The length of the logged regressor (0 when none is logged).

        Returns
        -------
        int
            The bytes of every log of the run (Theta-hat's every `theta_every` rows included).
        """
    def __reduce__(self) -> tuple[Any, ...]: ...
    def __eq__(self, other: object) -> bool: ...

class Sensor:
    """Measurement noise and quantisation, seeded.

    Parameters
    ----------
    noise_std : sequence of float, optional
        Standard deviation of Gaussian noise, one per plant state (none by default).
    quantum : sequence of float, optional
        Quantisation step, one per plant state (none by default).
    seed : int, default 0
        The noise generator's seed.
    """
    def __init__(self, *, noise_std: Sequence[float] | None = None, quantum: Sequence[float] | None = None,
                 seed: int = 0) -> None: ...
    @property
    def noise_std(self) -> list[float]: ...
    @property
    def quantum(self) -> list[float]: ...
    @property
    def seed(self) -> int: ...
    @property
    def measurements(self) -> int:
        """The number of measurements taken since the seed: the noise generator's position, which
        a copy or a pickle keeps (restored by drawing that many measurements' noise again)."""
    def measure(self, x: ArrayLike) -> _Vector:
        """One measurement of the state, as the loop takes one per control period.

        quantise(x + noise), state by state: the noise Gaussian of the state's ``noise_std``,
        drawn from this sensor's generator in the loop's order (the n-th call gives the n-th
        control period's sample), then rounded to the nearest multiple of the state's
        ``quantum``. A state without a standard deviation or a step (or with 0) is passed as is.

        Parameters
        ----------
        x : array_like
            The true state, in the plant's state units; one value per ``noise_std`` and
            ``quantum`` entry when they are set.

        Returns
        -------
        numpy.ndarray
            The measured state, same length and units.

        Raises
        ------
        ParameterError
            When ``x`` is not a sequence of numbers, or its length differs from a non-empty
            ``noise_std`` or ``quantum``.
        """
    def reset(self) -> None:
        """The noise generator back to its seed: the next `measure` draws the first period's noise."""
    def __reduce__(self) -> tuple[Any, ...]: ...
    def __eq__(self, other: object) -> bool: ...

class Actuator:
    """The actuator between the controller and the plant.

    Parameters
    ----------
    saturation : float, default inf
        Bound on |u|.
    rate_limit : float, default inf
        Bound on |u'|, input units per second.
    delay : int, default 0
        Transport delay, in control periods.
    """
    def __init__(self, *, saturation: float = ..., rate_limit: float = ..., delay: int = 0) -> None: ...
    @property
    def saturation(self) -> float: ...
    @property
    def rate_limit(self) -> float: ...
    @property
    def delay(self) -> int: ...
    def apply(self, u: float, *, ts: float | None = None) -> float:
        """One control period: the command through the delay line, the rate limit and the saturation.

        As the loop does once per control period: the command of ``delay`` periods ago (0 until
        the first command arrives), moved at most ``rate_limit * ts`` from the input applied the
        period before (0 at rest), then bounded to [-saturation, saturation].

        Parameters
        ----------
        u : float
            The controller's command, in the plant's input unit; finite.
        ts : float, optional
            The control period, s, > 0; needed only when the rate is limited.

        Returns
        -------
        float
            The input applied to the plant over the period.

        Raises
        ------
        ParameterError
            When ``u`` is not finite, ``ts`` is given and is not a finite number > 0, or ``ts``
            is missing and the actuator has a rate limit.
        """
    def reset(self) -> None:
        """Back to rest: an empty delay line and the last applied input 0."""
    def __reduce__(self) -> tuple[Any, ...]: ...
    def __eq__(self, other: object) -> bool: ...

def simulate(*, plant: Plant, controller: Controller, reference: Signal, x0: ArrayLike, settings: Settings,
             disturbance: Signal | None = None, sensor: Sensor | None = None,
             actuator: Actuator | None = None) -> dict[str, Any]:
    """Run one closed loop in the core, with the GIL released.

    The controller is copied, so ``controller`` keeps its Theta-hat(0). `adaptfuzz.simulate` wraps
    this in a `Result`.

    Parameters
    ----------
    plant : Plant
        The plant.
    controller : Controller
        The controller.
    reference : Signal
        The reference x*(t).
    x0 : array_like
        The initial state.
    settings : Settings
        Timing, tracked states and bounds.
    disturbance : Signal, optional
        The disturbance d(t) (none by default).
    sensor : Sensor, optional
        Measurement noise and quantisation (ideal by default).
    actuator : Actuator, optional
        Delay, rate limit and saturation (ideal by default).

    Returns
    -------
    dict
        Named arrays (t, x, x_ref, e, u, u_cmd, theta, theta_t, E1, V, regressor), "status",
        "diverged_at", "reason" and the final Theta-hat ("theta_final").

    Raises
    ------
    ParameterError
        When the inputs do not fit together (x0 of the wrong length).
    Exception
        An exception raised by a Python plant, as it was, with its traceback.
    """
def metrics(t: ArrayLike, e: ArrayLike, u: ArrayLike, *, steady_from: float = 5.0, settling_band: float = 0.01) -> list[float]:
    """The metrics of a run, in the order of `adaptfuzz.metrics.KEYS` (numpy's sums, bit for bit).

    Parameters
    ----------
    t : array_like
        (N,) sample times, s.
    e : array_like
        (N, n) tracking error, column 0 = e1.
    u : array_like
        (N,) applied input.
    steady_from : float, default 5.0
        Start of the steady window, s.
    settling_band : float, default 0.01
        The band of the settling time.

    Returns
    -------
    list of float
        The eleven metrics.

    Raises
    ------
    ParameterError
        When t, e and u do not have as many rows.
    """
def simulate_batch(runs: Sequence[dict[str, Any]], windows: Sequence[tuple[float, float]] | None = None,
                   logs: bool = False, thin: int = 1, lanes: bool = False) -> list[dict[str, Any]]:
    """Run many closed loops in parallel (rayon, GIL released), with ``lanes`` in SIMD lanes.

    With ``lanes``, runs that share a shape (the same core plant model, the adaptive fuzzy controller on the same
    two-input grid, P, b_hat and modification, the sampled-data mode with the same Ts and substeps)
    are stepped together in the lanes of the core's ensemble, each bit-identical to the same run
    alone; the others run alone.

    Parameters
    ----------
    runs : sequence of dict
        The keyword arguments of `simulate`, one dict per run.
    windows : sequence of (float, float), optional
        One ``(steady_from, settling_band)`` per run: each run's metrics are then computed in the
        core (`metrics`), in the thread that ran it, and its logs dropped there unless ``logs``.
    logs : bool, default False
        With ``windows``, keep the logs too.
    thin : int, default 1
        With ``windows`` and ``logs``, keep every ``thin``-th row of the logs (and the last), the
        metrics still computed from the full logs.
    lanes : bool, default False
        Step the runs that share a shape in the core's ensemble (the same results, bit for bit).

    Returns
    -------
    list of dict
        The result dicts, in the order of ``runs``; with ``windows``, each holds only "status",
        "diverged_at", "reason" and "metrics" (a list in the order of `adaptfuzz.metrics.KEYS`),
        with ``windows`` and ``logs`` the logs and "metrics".

    Raises
    ------
    ParameterError
        When the core rejects a run's inputs (the message names the run's index).
    Exception
        The exception of a Python plant, as it was (the first run's in the order of ``runs``).
    """
