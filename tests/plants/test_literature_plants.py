"""The literature's benchmark plants: each derivative against the equations worked by hand at
generated states, and each model's published qualitative property (Rohrs' poles and DC gain, the
Van der Pol limit cycle of amplitude about 2, the Duffing oscillator's bounded forced response,
the maglev's unstable equilibrium, the flexible joint's companion form)."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from adaptfuzz import _core, errors

RNG = np.random.default_rng(7)
STATES = 20


def _jacobian(plant, x, u, t=0.0, h=1e-6):
    """(A, B) of the plant's derivative at (x, u), by central differences."""
    n = len(x)
    a = np.zeros((n, n))
    for j in range(n):
        dx = np.zeros(n)
        dx[j] = h
        a[:, j] = (plant.derivative(x + dx, u, t=t) - plant.derivative(x - dx, u, t=t)) / (2 * h)
    b = (plant.derivative(x, u + h, t=t) - plant.derivative(x, u - h, t=t)) / (2 * h)
    return a, b


def _open_loop(plant, x0, t_end, u=0.0, max_step=0.01):
    sol = solve_ivp(lambda t, x: plant.derivative(x, u, t=t), (0.0, t_end), x0, max_step=max_step, rtol=1e-8, atol=1e-10)
    return sol.t, sol.y


def test_rohrs_derivative_by_hand():
    p = _core.Rohrs()
    for x, u, d in zip(RNG.normal(size=(STATES, 3)), RNG.normal(size=STATES), RNG.normal(size=STATES)):
        want = [-x[0] + 2.0 * x[1] + d, x[2], 229.0 * (u - x[1]) - 30.0 * x[2]]
        np.testing.assert_allclose(p.derivative(x, u, d=d), want, rtol=1e-14, atol=1e-13)
    nominal = _core.Rohrs(unmodelled=False)
    assert nominal.dim == 1 and nominal.derivative([0.5], 0.25)[0] == pytest.approx(-0.5 + 0.5)


def test_rohrs_poles_and_dc_gain_by_linearisation_and_simulation():
    """y = 2/(s+1) * 229/(s^2 + 30 s + 229) u: poles -1, -15 +- 2j, DC gain 2."""
    p = _core.Rohrs()
    a, b = _jacobian(p, np.zeros(3), 0.0)
    poles = np.sort_complex(np.linalg.eigvals(a))
    np.testing.assert_allclose(poles, np.sort_complex([-15 - 2j, -15 + 2j, -1.0]), atol=1e-6)
    c = np.array([1.0, 0.0, 0.0])
    assert -c @ np.linalg.solve(a, b) == pytest.approx(2.0, rel=1e-6) == pytest.approx(p.dc_gain)
    _, y = _open_loop(p, np.zeros(3), 15.0, u=0.7)
    assert y[0, -1] == pytest.approx(1.4, rel=1e-4)
    np.testing.assert_allclose(_core.Rohrs.reference([0.0, math.pi / 32.2]), [0.3, 0.3 + 1.85])


def test_duffing_derivative_by_hand():
    p = _core.Duffing(delta=0.2, alpha=-1.5, beta=0.8, gamma=0.4, omega=1.1, b=2.0)
    for (x, v), u, t in zip(RNG.normal(size=(STATES, 2)), RNG.normal(size=STATES), RNG.uniform(0, 50, STATES)):
        want = -0.2 * v + 1.5 * x - 0.8 * x**3 + 0.4 * math.cos(1.1 * t) + 2.0 * u
        np.testing.assert_allclose(p.derivative([x, v], u, t=t), [v, want], rtol=1e-13, atol=1e-13)


def test_duffing_forced_response_is_bounded():
    """Damped and hardening: every forced trajectory enters a bounded set (the chaotic attractor
    of the defaults lies within |x| < 2, |x'| < 2) and never leaves it."""
    p = _core.Duffing()
    for x0 in ([0.0, 0.0], [2.5, -1.0], [-1.0, 3.0]):
        t, y = _open_loop(p, np.array(x0), 200.0, max_step=0.05)
        late = t > 50.0
        assert np.abs(y[0, late]).max() < 2.0 and np.abs(y[1, late]).max() < 2.0
        # and not at rest: the forcing keeps it moving
        assert np.ptp(y[0, late]) > 0.5


def test_van_der_pol_derivative_and_limit_cycle():
    p = _core.VanDerPol(mu=1.0)
    for (x, v), u in zip(RNG.normal(size=(STATES, 2)), RNG.normal(size=STATES)):
        np.testing.assert_allclose(p.derivative([x, v], u), [v, (1 - x * x) * v - x + u], rtol=1e-14, atol=1e-14)
    # from inside and from outside, the trajectory settles on the cycle of amplitude ~2 (2.009 at mu = 1)
    for x0 in ([0.1, 0.0], [4.0, 0.0]):
        t, y = _open_loop(p, np.array(x0), 60.0)
        assert np.abs(y[0, t > 40.0]).max() == pytest.approx(2.009, abs=0.01)
    a, _ = _jacobian(p, np.zeros(2), 0.0)
    assert np.linalg.eigvals(a).real.min() > 0  # the origin repels


def test_maglev_unstable_equilibrium_and_state_dependent_gain():
    p = _core.Maglev()
    x0 = 0.01
    u0 = p.equilibrium_input(x0)
    assert u0 == pytest.approx(0.05 * 9.81 * x0**2 / 2.5e-5)
    np.testing.assert_allclose(p.derivative([x0, 0.0], u0), [0.0, 0.0], atol=1e-12)
    a, b = _jacobian(p, np.array([x0, 0.0]), u0)
    eig = np.sort(np.linalg.eigvals(a).real)
    np.testing.assert_allclose(eig, [-math.sqrt(2 * 9.81 / x0), math.sqrt(2 * 9.81 / x0)], rtol=1e-5)
    assert b[1] == pytest.approx(p.input_gain([x0])[0], rel=1e-6)
    gaps = np.array([0.005, 0.01, 0.02])
    np.testing.assert_allclose(p.input_gain(gaps), -2.5e-5 / (0.05 * gaps**2))
    # a micrometre off the equilibrium the ball leaves it at the unstable eigenvalue's rate
    t, y = _open_loop(p, np.array([x0 + 1e-6, 0.0]), 0.1, u=u0, max_step=1e-3)
    assert y[0, -1] - x0 == pytest.approx(1e-6 * math.cosh(math.sqrt(2 * 9.81 / x0) * 0.1), rel=0.05)
    with pytest.raises(errors.ParameterError, match="x0"):
        p.equilibrium_input(0.0)


def test_flexible_joint_is_the_physical_model_in_companion_coordinates():
    p = _core.FlexibleJoint(i_link=0.9, j_motor=1.2, mgl=4.0, k=35.0)
    assert p.input_gain == pytest.approx(35.0 / (0.9 * 1.2))
    for q, u in zip(RNG.normal(size=(STATES, 4)), RNG.normal(size=STATES)):
        z = p.to_companion(q)
        np.testing.assert_allclose(p.to_physical(z), q, atol=1e-12)
        qdot = np.array([q[1], -(4.0 * math.sin(q[0]) + 35.0 * (q[0] - q[2])) / 0.9, q[3], (35.0 * (q[0] - q[2]) + u) / 1.2])
        h = 1e-6
        jac = np.column_stack([(p.to_companion(q + h * e) - p.to_companion(q - h * e)) / (2 * h) for e in np.eye(4)])
        np.testing.assert_allclose(p.derivative(z, u), jac @ qdot, rtol=1e-6, atol=1e-6)
    with pytest.raises(errors.ParameterError, match="z"):
        p.to_physical([0.0, 1.0])


def test_facts_pickling_and_errors():
    facts = [
        (_core.Rohrs(), ["y", "unmodelled v", "unmodelled v rate"], [0]),
        (_core.Duffing(), ["position", "velocity"], [0, 1]),
        (_core.VanDerPol(), ["position", "velocity"], [0, 1]),
        (_core.Maglev(), ["gap", "velocity"], [0, 1]),
        (_core.FlexibleJoint(), ["link angle", "link velocity", "link acceleration", "link jerk"], [0, 1, 2, 3]),
    ]
    for plant, names, tracked in facts:
        assert (plant.state_names, plant.tracked_states) == (names, tracked)
        assert len(plant.state_units) == plant.dim and plant.wrapped_states == []
        assert pickle.loads(pickle.dumps(plant)) == plant
        assert type(plant.without_friction()) is type(plant)
    m = _core.Maglev()
    assert (m.input_name, m.input_unit, m.state_units, m.default_bounds) == ("current squared", "A^2", ["m", "m/s"], [(0, 0.05), (1, 100.0)])
    for ctor, kw, field in [(_core.Rohrs, {"k": 0.0}, "k"), (_core.Duffing, {"delta": -1.0}, "delta"), (_core.VanDerPol, {"b": 0.0}, "b"),
                            (_core.Maglev, {"m": -1.0}, "m"), (_core.FlexibleJoint, {"k": 0.0}, "k")]:
        with pytest.raises(errors.ParameterError, match=f"^{field}: "):
            ctor(**kw)
