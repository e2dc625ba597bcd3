"""One-sample actuator and sensor: the same effects, in the same order, as the loop applies."""

import numpy as np
import pytest

import adaptfuzz
from adaptfuzz import ParameterError
from adaptfuzz._core import Actuator, Lqr, Pendulum, Sensor, Settings, Signal


def _loop(actuator=None, sensor=None):
    c = Lqr(gains=[30.0, 5.0], setpoint=[0.0, 0.0])
    return adaptfuzz.simulate(plant=Pendulum(mc=1.0, mp=0.1, l=0.5), controller=c, reference=Signal.constant(0.0),
                              settings=Settings(ts=0.01, t_end=3.0, tracked=[0, 1]), x0=[0.2, 0.0], actuator=actuator,
                              sensor=sensor, steady_from=1.0)


def test_apply_reproduces_the_loops_actuator():
    act = Actuator(saturation=6.0, rate_limit=200.0, delay=3)
    r = _loop(actuator=act)
    assert r.ok
    applied = [act.apply(u, ts=0.01) for u in r.u_cmd]
    np.testing.assert_array_equal(applied, r.u)
    assert applied[:3] == [0.0, 0.0, 0.0] and max(abs(u) for u in applied) == 6.0
    act.reset()
    assert [act.apply(u, ts=0.01) for u in r.u_cmd] == applied


def test_measure_reproduces_the_loops_sensor():
    # u = -K y with K = [30, 5] on the measured state: the loop's u_cmd gives back what it measured
    sen = Sensor(noise_std=[0.01, 0.0], quantum=[0.0, 0.05], seed=7)
    r = _loop(sensor=sen)
    measured = np.array([sen.measure(x) for x in r.x])
    np.testing.assert_allclose(-(measured @ [30.0, 5.0]), r.u_cmd, rtol=0, atol=1e-12)
    assert np.all(np.abs(measured[:, 1] / 0.05 - np.round(measured[:, 1] / 0.05)) < 1e-9)
    sen.reset()
    np.testing.assert_array_equal(sen.measure(r.x[0]), measured[0])


def test_copies_keep_the_state_and_errors_name_the_argument():
    act = Actuator(delay=1)
    assert act.apply(1.0) == 0.0
    import copy
    assert copy.copy(act).apply(2.0) == 1.0        # the copy's delay line holds the 1.0 (tests/simulation/test_effect_state.py)
    act.reset()
    assert copy.copy(act).apply(2.0) == 0.0        # a reset actuator is at rest, and so is its copy
    with pytest.raises(ParameterError, match="ts: needed: the actuator has a rate limit"):
        Actuator(rate_limit=1.0).apply(1.0)
    with pytest.raises(ParameterError, match="u: must be finite, got NaN"):
        Actuator().apply(float("nan"))
    with pytest.raises(ParameterError, match=r"x: must have one value per noise_std entry \(2\), got 3"):
        Sensor(noise_std=[0.1, 0.1]).measure([0.0, 0.0, 0.0])
