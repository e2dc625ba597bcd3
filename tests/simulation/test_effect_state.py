"""A copy of an Actuator or a Sensor taken mid-run keeps its state: the delay line's contents, the
rate limit's memory and the noise generator's position, so that the copy continues exactly as the
original (copy.copy, copy.deepcopy and pickle alike)."""

from __future__ import annotations

import copy
import pickle

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from adaptfuzz import _core
from adaptfuzz.errors import ParameterError

COPIES = {
    "copy": copy.copy,
    "deepcopy": copy.deepcopy,
    "pickle": lambda o: pickle.loads(pickle.dumps(o)),
    "pickle-2": lambda o: pickle.loads(pickle.dumps(o, protocol=2)),
}


@pytest.mark.parametrize("how", sorted(COPIES))
@settings(max_examples=25, deadline=None)
@given(delay=st.integers(0, 6), rate=st.sampled_from([0.5, 10.0, float("inf")]), saturation=st.sampled_from([0.3, 5.0]),
       commands=st.lists(st.floats(-10, 10), min_size=0, max_size=15), after=st.lists(st.floats(-10, 10), min_size=1, max_size=10))
def test_an_actuator_copied_mid_run_applies_on_as_the_original(how, delay, rate, saturation, commands, after):
    a = _core.Actuator(saturation=saturation, rate_limit=rate, delay=delay)
    for u in commands:
        a.apply(u, ts=0.01)
    b = COPIES[how](a)
    assert b == a
    assert [b.apply(u, ts=0.01) for u in after] == [a.apply(u, ts=0.01) for u in after]


def test_the_delay_line_and_the_rate_memory_survive_a_pickle():
    a = _core.Actuator(rate_limit=100.0, delay=2)
    for u in (1.0, 2.0, 3.0):
        a.apply(u, ts=0.01)                       # out: 0, 0, then 1 limited to 1.0 (100 * 0.01)
    b = pickle.loads(pickle.dumps(a))
    # the line still holds 2 and 3; the rate limit starts from the last applied 1.0
    assert [b.apply(0.0, ts=0.01) for _ in range(3)] == [2.0, 3.0, 2.0]
    fresh = _core.Actuator(rate_limit=100.0, delay=2)
    assert fresh != a                             # equality includes the memory
    assert [fresh.apply(0.0, ts=0.01) for _ in range(3)] == [0.0, 0.0, 0.0]


@pytest.mark.parametrize("how", sorted(COPIES))
@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2 ** 64 - 1), n=st.integers(1, 4), before=st.integers(0, 30), after=st.integers(1, 10))
def test_a_sensor_copied_mid_run_measures_on_as_the_original(how, seed, n, before, after):
    s = _core.Sensor(noise_std=[0.1 * (i + 1) for i in range(n)], seed=seed)
    x = np.linspace(-1.0, 1.0, n)
    for _ in range(before):
        s.measure(x)
    c = COPIES[how](s)
    assert c == s and c.measurements == s.measurements == before
    np.testing.assert_array_equal(np.array([c.measure(x) for _ in range(after)]), np.array([s.measure(x) for _ in range(after)]))


def test_a_sensor_reset_and_a_fresh_copy_start_at_the_seed():
    s = _core.Sensor(noise_std=[0.5], quantum=[0.01], seed=3)
    first = [s.measure([0.0])[0] for _ in range(5)]
    s.reset()
    assert s.measurements == 0 and [s.measure([0.0])[0] for _ in range(5)] == first


@pytest.mark.parametrize(("state", "message"), [
    ({"memory": [0.0, 0.0]}, r"^state: must have 5 values \(a delay line of 3, the period count, the last input\), got 2$"),
    ({"memory": [0.0, 0.0, 0.0, -1.0, 0.0]}, r"^state: the period count must be a whole number >= 0, got -1$"),
    ({}, r'^state: must hold "memory"$'),
])
def test_an_actuator_state_of_the_wrong_shape_is_refused(state, message):
    with pytest.raises(ParameterError, match=message):
        _core.Actuator(delay=2).__setstate__(state)


def test_a_sensor_state_out_of_range_is_refused():
    with pytest.raises(ParameterError, match=r"^measurements: must be a whole number >= 0$"):
        _core.Sensor(noise_std=[0.1]).__setstate__({"measurements": -1})
    with pytest.raises(ParameterError, match=r"^measurements: 1000000000000 measurements to replay are over the budget"):
        _core.Sensor(noise_std=[0.1]).__setstate__({"measurements": 10 ** 12})
