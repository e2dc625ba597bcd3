"""Design-time maths of the error dynamics (eq. 5-8): gains, the Lyapunov matrix P, E1 weights.

The closed-loop error obeys e_n' + k_n e_n + ... + k_1 e_1 = (input) (eq. 5), i.e. E' = A E + B U
(eq. 6) with A the companion matrix whose last row is -k (``k = [k_1 .. k_n]``, k_1 multiplying
e_1) and B = [0 .. 0 b_hat]^T. P = P^T > 0 solves A^T P + P A = -Q (eq. 8). Note that
``scipy.linalg.solve_continuous_lyapunov(a, q)`` solves a X + X a^H = q, so P is
``solve_continuous_lyapunov(A.T, -Q)``.

Design on a plant's linearisation takes and gives python-control objects where they fit:
`statespace` is a plant's linearisation as a ``control.StateSpace`` (extra
``adaptfuzz[control]``, imported only there), and `lqr` and `place` take either the matrices
or such a system. The maths is scipy's and numpy's either way.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np


from .errors import DesignError
from .extras import require


def companion_matrix(gains) -> np.ndarray:
    """The companion matrix A of eq. (6).

    Parameters
    ----------
    gains : array_like
        k = [k_1 .. k_n], k_1 multiplying e_1.

    Returns
    -------
    numpy.ndarray
        (n, n): ones on the super-diagonal, last row -[k_1 .. k_n].

    Examples
    --------
    >>> from adaptfuzz.design import companion_matrix
    >>> companion_matrix([25.0, 10.0])
    array([[  0.,   1.],
           [-25., -10.]])
    """
    k = np.asarray(gains, dtype=float)
    n = k.size
    a = np.zeros((n, n))
    a[np.arange(n - 1), np.arange(1, n)] = 1.0
    a[-1, :] = -k
    return a


def input_matrix(n: int, b_hat: float = 1.0) -> np.ndarray:
    """The input matrix B of eq. (6).

    Parameters
    ----------
    n : int
        The order of the error dynamics.
    b_hat : float, default 1.0
        The estimate of the input gain.

    Returns
    -------
    numpy.ndarray
        (n, 1): [0 .. 0 b_hat]^T.
    """
    b = np.zeros((n, 1))
    b[-1, 0] = b_hat
    return b


def gains_from_poles(poles) -> np.ndarray:
    """Gains that give the companion matrix A the characteristic roots ``poles``.

    Parameters
    ----------
    poles : sequence of complex
        The n roots of s^n + k_n s^(n-1) + ... + k_1, all with negative real parts; complex
        poles in conjugate pairs.

    Returns
    -------
    numpy.ndarray
        k = [k_1 .. k_n].

    Raises
    ------
    DesignError
        When ``poles`` is empty, a pole is not in the open left half-plane, or a complex pole
        has no conjugate.

    Examples
    --------
    >>> from adaptfuzz.design import gains_from_poles
    >>> gains_from_poles([-5.0, -5.0])
    array([25., 10.])
    """
    c = _characteristic(poles, hurwitz=True)  # [1, k_n, ..., k_1]
    return c[1:][::-1].copy()


def _characteristic(poles, hurwitz: bool) -> np.ndarray:
    """The real coefficients [1, c_1 .. c_n] of prod (s - p_i), highest power first; with
    ``hurwitz``, every pole must have a negative real part."""
    p = np.asarray(poles, dtype=complex)
    if p.ndim != 1 or p.size == 0:
        raise DesignError("poles", f"must be a non-empty list, got {poles!r}")
    if not np.all(np.isfinite(p)):
        raise DesignError("poles", f"must be finite, got {np.real_if_close(p).tolist()}")
    if hurwitz and np.any(p.real >= 0):
        raise DesignError("poles", f"must all have negative real parts for A to be Hurwitz, got {np.real_if_close(p).tolist()}")
    coeffs = np.poly(p)
    if np.max(np.abs(coeffs.imag)) > 1e-9 * max(1.0, np.max(np.abs(coeffs.real))):
        raise DesignError("poles", "complex poles must come in conjugate pairs")
    c = coeffs.real
    if not np.all(np.isfinite(c)) or np.max(np.abs(c)) > 1e150:
        raise DesignError("poles", f"are too large: the gains overflow, got {np.real_if_close(p).tolist()}")
    return c


def lqr(a, b=None, q=None, r=None) -> np.ndarray:
    """State-feedback gains of the continuous-time LQR, u = -K x.

    Called as ``lqr(a, b, q, r)`` on the matrices or, as ``control.lqr`` is, ``lqr(system, q,
    r)`` on a ``control.StateSpace`` (such as `statespace`'s): then the second and third
    arguments are q and r, and A and B are the system's.

    Parameters
    ----------
    a : array_like or control.StateSpace
        (n, n) state matrix; or the system, continuous time (dt = 0), one input.
    b : array_like, optional
        (n, 1) input matrix; after a system, the state weight q.
    q : array_like, optional
        State weight: its diagonal (length n) or the full (n, n) matrix; after a system given
        with its q, the input weight r.
    r : float, optional
        Input weight (default 1.0).

    Returns
    -------
    numpy.ndarray
        K = R^-1 B^T X, X the stabilising solution of the algebraic Riccati equation, length n.

    Raises
    ------
    DesignError
        When the weights are missing or given twice, or the system is not continuous time, has
        other than one input, or is not a StateSpace (linearise a ``NonlinearIOSystem`` first).
    numpy.linalg.LinAlgError, ValueError
        From scipy, when the Riccati equation has no stabilising solution.

    Examples
    --------
    >>> from adaptfuzz.design import lqr, statespace
    >>> from adaptfuzz.plants import Pendulum
    >>> lqr(statespace(Pendulum()), [10.0, 1.0]).round(3)
    array([22.014,  5.575])
    """
    import scipy.linalg

    if _is_system(a):
        if b is not None:  # lqr(system, q[, r]) as control.lqr takes it
            if q is not None and r is not None:
                raise DesignError("r", "given twice: lqr(system, q, r) takes the weights after the system")
            q, r = b, (q if q is not None else r)
        a, b = _system_matrices(a, continuous=True)
    elif b is None:
        raise DesignError("b", "missing: lqr(a, b, q, r), or lqr(system, q, r) with a control.StateSpace")
    if q is None:
        raise DesignError("q", "missing: the state weight")
    qm = np.asarray(q, dtype=float)
    qm = np.diag(qm) if qm.ndim == 1 else qm
    rm = np.array([[1.0 if r is None else float(r)]])
    x = scipy.linalg.solve_continuous_are(np.asarray(a, dtype=float), np.asarray(b, dtype=float), qm, rm)
    return np.linalg.solve(rm, np.asarray(b, dtype=float).T @ x).ravel()


def place(a, b=None, poles=None) -> np.ndarray:
    """Pole-placement gains K (u = -K x): the eigenvalues of A - B K are ``poles``.

    Called as ``place(a, b, poles)`` on the matrices or, as ``control.place`` is,
    ``place(system, poles)`` on a ``control.StateSpace`` (continuous or discrete time: the
    poles are the user's to choose for either). With one input the gains are unique: Ackermann's
    formula K = [0 .. 0 1] W^-1 p(A), W = [B, A B, .., A^(n-1) B] the controllability matrix and
    p the polynomial with roots ``poles``, which takes repeated poles too.

    Parameters
    ----------
    a : array_like or control.StateSpace
        (n, n) state matrix; or the system, of one input.
    b : array_like, optional
        (n, 1) input matrix; after a system, the poles.
    poles : array_like, optional
        The n closed-loop poles, complex ones in conjugate pairs.

    Returns
    -------
    numpy.ndarray
        K, one gain per state.

    Raises
    ------
    DesignError
        When the poles are missing, given twice, not n, not finite or not in conjugate pairs,
        (A, B) is not controllable, or there is other than one input, or the system is not a
        StateSpace.

    Examples
    --------
    >>> from adaptfuzz.design import place, statespace
    >>> from adaptfuzz.plants import Pendulum
    >>> place(statespace(Pendulum()), [-3.0, -4.0]).round(3)
    array([18.98 ,  4.783])
    """
    field = "b"
    if _is_system(a):
        if b is not None:  # place(system, poles) as control.place takes it
            if poles is not None:
                raise DesignError("poles", "given twice: place(system, poles) takes the poles after the system")
            poles = b
        a, b = _system_matrices(a, continuous=False)
        field = "system"
    elif b is None:
        raise DesignError("b", "missing: place(a, b, poles), or place(system, poles) with a control.StateSpace")
    if poles is None:
        raise DesignError("poles", "missing: the closed-loop poles")
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    b = b.reshape(-1, 1) if b.ndim == 1 else b
    n = a.shape[0] if a.ndim == 2 else 0
    if a.shape != (n, n) or b.shape != (n, 1):
        raise DesignError(field, f"A must be n x n and B n x 1 (one input), got A {a.shape} and B {b.shape}")
    c = _characteristic(poles, hurwitz=False)
    if c.size != n + 1:
        raise DesignError("poles", f"must have {n} values (one per state), got {c.size - 1}")
    w = np.hstack([np.linalg.matrix_power(a, i) @ b for i in range(n)])
    rank = np.linalg.matrix_rank(w)
    if rank < n:
        raise DesignError(field, f"(A, B) is not controllable: the controllability matrix has rank {rank} < {n}")
    p_of_a = np.zeros((n, n))
    for coeff in c:  # Horner: p(A) = (..((A + c_1 I) A + c_2 I) A + ..) + c_n I
        p_of_a = p_of_a @ a + coeff * np.eye(n)
    last = np.zeros(n)
    last[-1] = 1.0
    return np.linalg.solve(w.T, last) @ p_of_a


def _is_system(obj) -> bool:
    """Whether ``obj`` is a python-control system rather than an array: it has ``ninputs``."""
    return not isinstance(obj, (np.ndarray, list, tuple)) and hasattr(obj, "ninputs")


def _system_matrices(system, continuous: bool) -> tuple[np.ndarray, np.ndarray]:
    """A and B of a python-control StateSpace of one input (and continuous time if asked)."""
    if not (hasattr(system, "A") and hasattr(system, "B")):
        raise DesignError("system", f"{type(system).__name__} is not a StateSpace: linearise a nonlinear system first "
                          "(statespace, control.linearize), convert a transfer function with control.ss")
    if system.ninputs != 1:
        raise DesignError("system", f"must have one input, got {system.ninputs}")
    dt = getattr(system, "dt", 0)
    if continuous and dt not in (0, None):
        raise DesignError("system", f"must be continuous-time (dt = 0) for the continuous-time LQR, got dt = {dt}")
    return np.asarray(system.A, dtype=float), np.asarray(system.B, dtype=float)


def linearise(plant, x_eq=None, u_eq: float = 0.0, h: float = 1e-6, *, friction: str = "refuse"):
    """Linearise a plant about an equilibrium by central differences of its derivative.

    A derivative that is not differentiable at the point (a Coulomb or Stribeck friction's
    jump of sign(velocity) at zero velocity, any other jump or kink) has no linearisation there:
    central differences across a jump give entries of the order of jump / h (A22 = -482,927 for
    the paper's pendulum), and are refused. The test compares, for each state, the central
    differences at h and 2h (a jump scales them as 1/h) and the one-sided ones (a kink makes
    them differ); a smooth derivative passes both to within 1e-3 (1 + |entry|).

    Parameters
    ----------
    plant : adaptfuzz.plants.Plant
        Any plant (its ``derivative(x, u)`` is evaluated).
    x_eq : array_like, optional
        The state to linearise about (default zero).
    u_eq : float, default 0.0
        The input there.
    h : float, default 1e-6
        The difference step, finite and > 0.
    friction : {"refuse", "remove"}, default "refuse"
        What to do with a plant whose derivative is not differentiable at the point: refuse it
        with a `DesignError` that says which state and why, or linearise the plant's frictionless
        model (``plant.without_friction()``) instead, as the LQR designs of experiment files do.

    Returns
    -------
    a : numpy.ndarray
        (n, n), d x' / d x.
    b : numpy.ndarray
        (n, 1), d x' / d u; so that x' ~ A (x - x_eq) + B (u - u_eq).

    Raises
    ------
    DesignError
        When the derivative is not differentiable at the point (and ``friction`` is "refuse",
        or the frictionless model is not either), ``friction`` or ``h`` is not one of the values
        above, or ``x_eq`` is not of the plant's dimension.

    Examples
    --------
    >>> from adaptfuzz.design import linearise
    >>> from adaptfuzz.plants import Pendulum
    >>> a, b = linearise(Pendulum())
    >>> round(float(a[1, 0]), 2), round(float(b[1, 0]), 3)
    (15.78, 1.463)
    """
    if friction not in ("refuse", "remove"):
        raise DesignError("friction", f"must be 'refuse' or 'remove', got {friction!r}")
    if isinstance(h, bool) or not isinstance(h, (int, float, np.floating)) or not (np.isfinite(h) and h > 0):
        raise DesignError("h", f"must be a finite difference step > 0, got {h!r}")
    if friction == "remove":
        plant = plant.without_friction()
    n = plant.dim
    x_eq = np.zeros(n) if x_eq is None else np.asarray(x_eq, dtype=float)
    if x_eq.shape != (n,):
        raise DesignError("x_eq", f"must have {n} values (the plant's states), got shape {x_eq.shape}")
    f0 = plant.derivative(x_eq, u_eq)
    a = np.zeros((n, n))
    for i in range(n):
        d = np.zeros(n)
        d[i] = h
        up, down = plant.derivative(x_eq + d, u_eq), plant.derivative(x_eq - d, u_eq)
        a[:, i] = (up - down) / (2 * h)
        wide = (plant.derivative(x_eq + 2 * d, u_eq) - plant.derivative(x_eq - 2 * d, u_eq)) / (4 * h)
        forward, backward = (up - f0) / h, (f0 - down) / h
        tol = 1e-3 * (1 + np.abs(a[:, i]))
        bad = (np.abs(wide - a[:, i]) > tol) | (np.abs(forward - backward) > tol)
        if bad.any():
            j = int(np.flatnonzero(bad)[0])
            names = list(plant.state_names)
            what = (f"d {names[j]}' / d {names[i]} is not defined at {names[i]} = {x_eq[i]:g}: the derivative jumps or "
                    f"kinks there (central differences give {a[j, i]:.6g}, {wide[j]:.6g} at twice the step)")
            way = ("a Coulomb or Stribeck friction's sign(velocity) jumps at zero velocity; linearise the frictionless "
                   "model with friction='remove' (plant.without_friction()), use a smooth friction (tanh), or linearise "
                   "about a point off the jump")
            if friction == "remove":
                raise DesignError("plant", f"{what}, even without friction")
            raise DesignError("plant", f"{what}; {way}")
    b = (plant.derivative(x_eq, u_eq + h) - plant.derivative(x_eq, u_eq - h)) / (2 * h)
    return a, b.reshape(n, 1)


def statespace(plant, x_eq=None, u_eq: float = 0.0, h: float = 1e-6, *, friction: str = "refuse"):
    """The linearisation of a plant about (x_eq, u_eq) as a ``control.StateSpace``.

    A and B are `linearise`'s central differences of the plant's derivative (the disturbance
    d = 0), C the identity and D zero. python-control (extra ``adaptfuzz[control]``) is imported
    here, not with the module.

    Parameters
    ----------
    plant : adaptfuzz.plants.Plant
        Any plant, a core one or a `PythonPlant`.
    x_eq : array_like, optional
        The point's state (default zero).
    u_eq : float, default 0.0
        The point's input.
    h : float, default 1e-6
        `linearise`'s difference step.
    friction : {"refuse", "remove"}, default "refuse"
        `linearise`'s choice for a derivative that is not differentiable at the point (a
        Coulomb or Stribeck friction at zero velocity): refuse, or linearise the frictionless
        model.

    Returns
    -------
    control.StateSpace
        Continuous time, input ``u``, states and outputs labelled by the plant's state names
        (spaces as underscores), so that x' ~ A (x - x_eq) + B (u - u_eq).

    Raises
    ------
    ImportError
        When python-control is not installed: the message names the extra ``adaptfuzz[control]``.
    DesignError
        As `linearise`: the paper's pendulum with its Stribeck friction at zero velocity is
        refused unless ``friction="remove"``.

    Examples
    --------
    >>> from adaptfuzz.design import statespace
    >>> from adaptfuzz.plants import Pendulum
    >>> ss = statespace(Pendulum())
    >>> round(float(ss.A[1, 0]), 2), ss.input_labels, ss.state_labels
    (15.78, ['u'], ['angle', 'angular_velocity'])
    """
    ct = require("control", "control")
    if friction == "remove":
        plant = plant.without_friction()
    a, b = linearise(plant, x_eq, u_eq, h, friction=friction)
    n = a.shape[0]
    labels = [name.replace(" ", "_") for name in plant.state_names]
    return ct.ss(a, b, np.eye(n), np.zeros((n, 1)), inputs=["u"], states=labels, outputs=labels)


def lqr_gains(q, r: float = 1.0) -> np.ndarray:
    """Gains of the error dynamics by LQR on the chain of integrators E' = A0 E + B0 v.

    The gains K make A = A0 - B0 K Hurwitz.

    Parameters
    ----------
    q : array_like
        State weight: diagonal (length n) or full (n, n), symmetric positive definite.
    r : float, default 1.0
        Input weight, > 0.

    Returns
    -------
    numpy.ndarray
        k = [k_1 .. k_n].

    Raises
    ------
    DesignError
        When ``q`` is not symmetric positive definite or ``r`` <= 0.
    """
    qm = _weight("q", q)
    n = qm.shape[0]
    if not (np.isfinite(r) and r > 0):
        raise DesignError("r", f"must be > 0, got {r}")
    return lqr(companion_matrix(np.zeros(n)), input_matrix(n), qm, r)


def lyapunov_p(a: np.ndarray, q, field: str = "q") -> np.ndarray:
    """The Lyapunov matrix P = P^T > 0 with A^T P + P A = -Q (eq. 8).

    Parameters
    ----------
    a : numpy.ndarray
        (n, n) Hurwitz matrix.
    q : array_like
        Q: diagonal (length n) or full (n, n), symmetric positive definite.
    field : str, default "q"
        The design input named in errors about Q.

    Returns
    -------
    numpy.ndarray
        (n, n) P, symmetrised.

    Raises
    ------
    DesignError
        When A is not Hurwitz, or Q or P is not positive definite.
    """
    a = np.asarray(a, dtype=float)
    check_hurwitz(a)
    import scipy.linalg

    qm = _weight(field, q, a.shape[0])
    if not np.all(np.isfinite(qm)):
        raise DesignError(field, "must be finite")
    p = scipy.linalg.solve_continuous_lyapunov(a.T, -qm)
    p = 0.5 * (p + p.T)
    if not np.all(np.isfinite(p)):
        raise DesignError(field, "gives a P that is not finite (the weights or the gains are too large)")
    if np.min(np.linalg.eigvalsh(p)) <= 0:
        raise DesignError(field, "gave a P that is not positive definite")
    return p


def check_hurwitz(a: np.ndarray, field: str = "gains") -> None:
    """Refuse a matrix with an eigenvalue in the closed right half-plane.

    Parameters
    ----------
    a : numpy.ndarray
        (n, n) matrix.
    field : str, default "gains"
        The design input named in the error.

    Raises
    ------
    DesignError
        When A is not Hurwitz (the message lists its eigenvalues).
    """
    if not np.all(np.isfinite(a)):
        raise DesignError(field, "gives a matrix A that is not finite")
    eig = np.linalg.eigvals(a)
    if np.any(eig.real >= 0):
        raise DesignError(field, f"A is not Hurwitz: eigenvalues {np.round(eig, 6).tolist()}")


def _weight(field: str, q, n: int | None = None) -> np.ndarray:
    qa = np.asarray(q, dtype=float)
    if qa.ndim == 1:
        qa = np.diag(qa)
    if qa.ndim != 2 or qa.shape[0] != qa.shape[1]:
        raise DesignError(field, f"must be a list (diagonal) or a square matrix, got shape {qa.shape}")
    if n is not None and qa.shape[0] != n:
        raise DesignError(field, f"must be {n}x{n} (one weight per error state), got {qa.shape[0]}x{qa.shape[1]}")
    if not np.all(np.isfinite(qa)):
        raise DesignError(field, "must be finite")
    if not np.allclose(qa, qa.T):
        raise DesignError(field, "must be symmetric")
    if np.min(np.linalg.eigvalsh(qa)) <= 0:
        raise DesignError(field, f"Q must be positive definite, eigenvalues {np.round(np.linalg.eigvalsh(qa), 6).tolist()}")
    return qa


@dataclass(frozen=True)
class ErrorDynamics:
    """The designed error dynamics (eq. 5-8), as `error_dynamics` returns it.

    Parameters
    ----------
    gains : numpy.ndarray
        k = [k_1 .. k_n].
    a : numpy.ndarray
        (n, n) companion matrix A.
    b : numpy.ndarray
        (n, 1) input matrix B = [0 .. 0 b_hat]^T.
    q : numpy.ndarray
        (n, n) Q.
    p : numpy.ndarray
        (n, n) P with A^T P + P A = -Q.
    """

    gains: np.ndarray
    a: np.ndarray
    b: np.ndarray
    q: np.ndarray
    p: np.ndarray

    @property
    def e1_weights(self) -> np.ndarray:
        """The weights of E1 = B^T P E, length n."""
        return (self.b.T @ self.p).ravel()


def error_dynamics(n: int, *, poles=None, lqr_q=None, lqr_r: float = 1.0, q=None, b_hat: float = 1.0) -> ErrorDynamics:
    """Design the error dynamics of order n: the gains, then P.

    Parameters
    ----------
    n : int
        The order (the number of tracked states).
    poles : sequence of complex, optional
        Gains by pole placement (`gains_from_poles`).
    lqr_q : array_like, optional
        Gains by LQR (`lqr_gains`) with this state weight; give exactly one of ``poles`` and
        ``lqr_q``.
    lqr_r : float, default 1.0
        The LQR input weight.
    q : array_like, optional
        Q of eq. (8), diagonal or full (default identity).
    b_hat : float, default 1.0
        The estimate of the input gain in B, nonzero, of the sign of b (P does not depend on it).

    Returns
    -------
    ErrorDynamics
        Gains, A, B, Q and P.

    Raises
    ------
    DesignError
        When both or neither of ``poles`` and ``lqr_q`` are given, their size is not n,
        ``b_hat`` is zero or not finite, or a design step fails.

    Examples
    --------
    >>> from adaptfuzz.design import error_dynamics
    >>> dyn = error_dynamics(2, poles=[-5.0, -5.0], q=[100.0, 1.0])
    >>> dyn.gains, dyn.e1_weights.round(4)
    (array([25., 10.]), array([2.  , 0.25]))
    """
    n = check_order(n)
    # A study builds the same design for each of its runs: the scipy maths runs once per distinct input
    # (a few microseconds instead of half a millisecond) and each caller gets its own arrays.
    try:
        key = (n, _frozen(poles), _frozen(lqr_q), float(lqr_r), _frozen(q), float(b_hat))
        hash(key)
    except (TypeError, ValueError):
        return _error_dynamics(n, poles, lqr_q, lqr_r, q, b_hat)
    dyn = _DESIGNS.get(key)
    if dyn is None:
        dyn = _error_dynamics(n, poles, lqr_q, lqr_r, q, b_hat)
        if len(_DESIGNS) >= 256:
            _DESIGNS.clear()
        _DESIGNS[key] = dyn
    return ErrorDynamics(**{f: getattr(dyn, f).copy() for f in ("gains", "a", "b", "q", "p")})


_DESIGNS: dict = {}

#: The largest order of error dynamics designed (``ADAPTFUZZ_MAX_ORDER``): the design solves
#: n x n Lyapunov and Riccati equations (n^3 work, seconds at n = 1000), and a companion form
#: of a higher order has gains no double holds to any accuracy.
MAX_ORDER = 100


def check_order(n) -> int:
    """The order ``n`` of an error dynamics, refused before any work when it is not a whole
    number >= 1 or exceeds the order budget.

    Parameters
    ----------
    n : int
        The order (the number of tracked states).

    Returns
    -------
    int
        ``n``.

    Raises
    ------
    DesignError
        When ``n`` is a bool, not an integer, below 1, or above the budget (`MAX_ORDER`, or the
        environment variable ``ADAPTFUZZ_MAX_ORDER``); the message says the budget and how to
        raise it.
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
        raise DesignError("n", f"must be a whole number >= 1 (the order), got {type(n).__name__} {n!r}"[:200])
    if n < 1:
        raise DesignError("n", f"must be >= 1 (the order), got {n}")
    raw = os.environ.get("ADAPTFUZZ_MAX_ORDER", "").strip()
    try:
        most = int(float(raw)) if raw else MAX_ORDER
    except ValueError:
        raise DesignError("ADAPTFUZZ_MAX_ORDER", f"must be a whole number, got {raw!r}") from None
    if n > most:
        size = f"{n:.3g}" if n >= 10 ** 6 else str(n)
        raise DesignError("n", f"an error dynamics of order {size} would solve {size} x {size} matrix equations "
                               f"(about {float(n) ** 3:.2g} operations), over the order budget of {most}: "
                               "use a lower order, or raise ADAPTFUZZ_MAX_ORDER")
    return int(n)


def _frozen(v):
    """A hashable image of a design input (None, a number, or nested sequences of numbers)."""
    if v is None:
        return None
    a = np.asarray(v)
    if a.dtype == object:
        raise TypeError("not a numeric array")
    return (a.shape, str(a.dtype), a.tobytes())


def _error_dynamics(n, poles, lqr_q, lqr_r, q, b_hat) -> ErrorDynamics:
    if (poles is None) == (lqr_q is None):
        raise DesignError("design", "give exactly one of poles or lqr_q")
    if not (np.isfinite(b_hat) and b_hat != 0):
        raise DesignError("b_hat", f"must be finite and nonzero (the sign of the control direction), got {b_hat}")
    if poles is not None:
        if len(poles) != n:
            raise DesignError("poles", f"must have {n} values (one per error state), got {len(poles)}")
        k = gains_from_poles(poles)
    else:
        k = lqr_gains(lqr_q, lqr_r)
        if k.size != n:
            raise DesignError("lqr_q", f"must be {n}x{n}, got {k.size}")
    a = companion_matrix(k)
    qm = _weight("q", np.ones(n) if q is None else q, n)
    p = lyapunov_p(a, qm)
    return ErrorDynamics(gains=k, a=a, b=input_matrix(n, b_hat), q=qm, p=p)


# Table 1 of the paper as printed: rows e2 = PL, PS, Z, NS, NL; columns e1 = NL, NS, Z, PS, PL.
LABELS = ("NL", "NS", "Z", "PS", "PL")
TABLE1 = (
    ("Z", "PL", "PL", "PL", "PL"),
    ("NL", "Z", "PS", "PL", "PL"),
    ("NL", "NS", "Z", "PS", "PL"),
    ("NL", "NL", "NS", "Z", "PL"),
    ("NL", "NL", "NL", "NL", "Z"),
)


def table_to_theta(table=TABLE1, *, scale: float, sign: float = -1.0, labels=LABELS) -> np.ndarray:
    """Consequents from a 2-input rule table laid out as the paper's Table 1.

    Rows are e2 from the largest label down, columns e1 from the smallest up; label i of
    ``labels`` is worth (i - centre) * scale * sign. The table's labels read as those of -u when
    e = x - x* (PAPER.md), hence ``sign = -1`` by default.

    Parameters
    ----------
    table : sequence of sequence of str, default TABLE1
        The rule table, a rectangular list of rows of labels.
    scale : float
        The value of one label step.
    sign : float, default -1.0
        The sign of the labels' values.
    labels : sequence of str, default LABELS
        The labels from the smallest up ("NL", "NS", "Z", "PS", "PL").

    Returns
    -------
    numpy.ndarray
        Theta-hat in the grid's rule order, l = i_e1 * N + i_e2.

    Raises
    ------
    DesignError
        When the table is not rectangular or holds an unknown label.
    """
    rows = [list(r) for r in table]
    nlab = len(labels)
    centre = (nlab - 1) / 2
    value = {lab: (i - centre) * scale * sign for i, lab in enumerate(labels)}
    n2 = len(rows)
    n1 = len(rows[0]) if rows else 0
    if n2 == 0 or any(len(r) != n1 for r in rows):
        raise DesignError("table", "must be a non-empty rectangular list of rows")
    theta = np.zeros((n1, n2))
    for r, row in enumerate(rows):
        i2 = n2 - 1 - r
        for i1, lab in enumerate(row):
            if lab not in value:
                raise DesignError("table", f"row {r + 1}, column {i1 + 1}: unknown label {lab!r}; expected one of {', '.join(labels)}")
            theta[i1, i2] = value[lab]
    return theta.ravel()
