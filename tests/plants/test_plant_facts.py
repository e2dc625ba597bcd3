"""The plant facts are the core plant's own (properties of `Plant`), a Python plant declares them as
constructor arguments, and `without_friction()` gives a plant of the same class."""

import math

import numpy as np
import pytest

from adaptfuzz import _core, errors

STRIBECK = _core.StribeckFriction(fc=0.1, fv=0.05, fs=0.02, vs=0.1)


def _lugre():
    return _core.LuGreFriction(fc=0.1, fv=0.05, fs=0.02, vs=0.1, sigma0=1e3, sigma1=1.0)


def test_the_models_state_their_facts():
    p = _core.Pendulum(friction=_lugre())
    assert (p.state_names, p.state_units) == (["angle", "angular velocity", "hinge bristle z"], ["rad", "rad/s", "rad"])
    assert (p.input_name, p.input_unit, p.tracked_states, p.wrapped_states) == ("u", "N", [0, 1], [])
    assert p.default_bounds == [(0, pytest.approx(math.pi / 2))]
    c = _core.CartPole(track=1.5)
    assert c.state_names == ["cart position", "cart velocity", "angle", "angular velocity"]
    assert (c.tracked_states, c.wrapped_states, c.default_bounds) == ([2, 3], [2], [(0, 1.5)])
    m = _core.DcMotor(la=0.0)
    assert (m.state_names, m.input_name, m.input_unit, m.default_bounds) == (["angle", "speed"], "voltage", "V", [])
    k = _core.CompanionPlant(a=[1.0, 2.0, 3.0], functions=["sin", "identity", "cube"], b=2.0)
    assert (k.state_names, k.tracked_states, k.input_unit) == (["x1", "x2", "x3"], [0, 1, 2], "")


@pytest.mark.parametrize("plant, bare", [
    (_core.Pendulum(mp=0.2, friction=_lugre()), _core.Pendulum(mp=0.2)),
    (_core.CartPole(wheel_friction=STRIBECK, hinge_friction=_lugre(), track=2.0), _core.CartPole(track=2.0)),
    (_core.DcMotor(j=0.02, friction=STRIBECK), _core.DcMotor(j=0.02)),
    (_core.CompanionPlant(a=[1.0, 2.0], functions=["sin", "identity"], b=2.0),
     _core.CompanionPlant(a=[1.0, 2.0], functions=["sin", "identity"], b=2.0)),
])
def test_without_friction_is_the_same_class_without_its_friction(plant, bare):
    copy = plant.without_friction()
    assert type(copy) is type(plant) and copy == bare and copy.dim == bare.dim
    x = np.linspace(0.1, 0.3, bare.dim)
    np.testing.assert_array_equal(copy.derivative(x, 0.5), bare.derivative(x, 0.5))


def test_a_python_plant_declares_its_facts():
    p = _core.PythonPlant(np.polyval, dim=3, state_names=["q", "dq", "i"], state_units=["rad", "rad/s", "A"],
                          input_name="voltage", input_unit="V", tracked=[0, 1], bounds=[(0, 2.0)], wrapped=[0])
    assert (p.state_names, p.state_units, p.input_name, p.input_unit) == (["q", "dq", "i"], ["rad", "rad/s", "A"], "voltage", "V")
    assert (p.tracked_states, p.default_bounds, p.wrapped_states) == ([0, 1], [(0, 2.0)], [0])
    assert p.without_friction() == p and type(p.without_friction()) is _core.PythonPlant
    d = _core.PythonPlant(np.polyval, dim=1)
    assert (d.state_names, d.state_units, d.input_name, d.input_unit) == (["x1"], [""], "u", "")
    assert (d.tracked_states, d.default_bounds, d.wrapped_states) == ([0], [], [])


@pytest.mark.parametrize("kw, msg", [
    (dict(state_names=["a"]), r"^state_names: must hold 2 strings \(dim\), got 1$"),
    (dict(state_units=["m", "m/s", "x"]), r"^state_units: must hold 2 strings \(dim\), got 3$"),
    (dict(tracked=[0, 2]), r"^tracked: must hold state indices below 2, got 2$"),
    (dict(tracked=[]), r"^tracked: must name at least one state$"),
    (dict(wrapped=[5]), r"^wrapped: must hold state indices below 2, got 5$"),
    (dict(bounds=[(0, 0.0)]), r"^bounds: must be \(state index below 2, bound > 0\) pairs, got \(0, 0\)$"),
    (dict(bounds=[(3, 1.0)]), r"^bounds: must be \(state index below 2, bound > 0\) pairs, got \(3, 1\)$"),
])
def test_a_python_plant_checks_its_facts(kw, msg):
    with pytest.raises(errors.ParameterError, match=msg):
        _core.PythonPlant(np.polyval, dim=2, **kw)
